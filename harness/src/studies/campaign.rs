//! Fault campaigns (intervention at scale): one system, many runs, each the healthy system with
//! a fault (or, with `pairs`, two faults on different variables) injected at a time or when a
//! condition first holds, over seeds; one row of metrics per run. The faults are taken from
//! the FMUs' own fault enumerations (every input named `fault*` whose enumeration has a `none`
//! item: each other item is a fault) unless the spec lists them. Runs are spread over threads,
//! one [`Simulation`] per thread (its FMUs loaded once, reset between runs); the table is in the
//! runs' order whatever the threads, so it is the same byte for byte on 1 and on N threads.
//!
//! Forking: the runs of one seed share their healthy prefixes. One walk of the healthy run goes
//! through the seed's fault times in order: paused at each and saved there (every FMU's state by
//! FMI get/set FMU state, and the master's values: [`Simulation::fork`]), each run of that time
//! restores it and runs only its suffix, and the walk goes on from it to the next time, and at
//! last to the end as the seed's healthy run. So a seed's prefixes cost one healthy run, however
//! many fault times (a condition's runs share a walk of their own). The arithmetic is the same
//! as a full run's, so the rows are the same byte for byte (tested).

use super::columnar::{Column, Kind};
use crate::execution::{Fork, Pause, Settings, Simulation};
use crate::loading::{self, Causality, ModelInfo, VarType};
use crate::manipulator::{Action, Event, EventValue, Scenario};
use crate::observer::MemoryObserver;
use crate::system::{ParameterValue, System};
use crate::Error;
use serde::Deserialize;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// One injected fault: `instance.variable` overridden with `item` from the run's fault time on.
#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct Fault {
    pub instance: String,
    pub variable: String,
    pub item: String,
}

impl Fault {
    pub fn label(&self) -> String {
        format!("{}.{}={}", self.instance, self.variable, self.item)
    }
}

/// How a metric reduces a recorded column to one number.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reduce {
    /// The value at the end of the run.
    Final,
    Max,
    Min,
    MaxAbs,
    /// The first time the column differs from its value at the start (−1: never).
    FirstChange,
}

#[derive(Clone, Debug, PartialEq, Deserialize)]
pub struct Metric {
    pub name: String,
    /// The recorded `instance.variable`.
    pub of: String,
    pub reduce: Reduce,
}

/// What a campaign runs (JSON): the system (relative to the spec's folder), the faults (absent:
/// every fault of every FMU), the fault times, the seeds and the variables they set, overrides
/// for every run, the metrics, and whether each seed also runs healthy.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    pub system: PathBuf,
    #[serde(default)]
    pub faults: Option<Vec<Fault>>,
    pub times: Vec<f64>,
    #[serde(default)]
    pub seeds: Vec<i64>,
    #[serde(default)]
    pub seed_variables: Vec<String>,
    #[serde(default)]
    pub set: Vec<(String, String)>,
    pub metrics: Vec<Metric>,
    #[serde(default)]
    pub healthy: bool,
    /// Also every pair of the faults on different variables, both at the same time.
    #[serde(default)]
    pub pairs: bool,
    /// Triggers besides `times`: each fault also when a condition ("arm.theta_2 > 0.3") first
    /// holds.
    #[serde(default)]
    pub conditions: Vec<String>,
    /// The spec as written (for the provenance).
    #[serde(skip)]
    pub source: serde_json::Value,
    /// The file it was read from (for messages).
    #[serde(skip)]
    pub file: PathBuf,
}

impl Spec {
    pub fn read(path: &Path) -> Result<Spec, Error> {
        let text = std::fs::read_to_string(path).map_err(Error::io("reading", path))?;
        let bad = |e: serde_json::Error| Error::Settings(format!("campaign {}: {e}", path.display()));
        let source: serde_json::Value = serde_json::from_str(&text).map_err(bad)?;
        let mut spec: Spec = serde_json::from_value(source.clone()).map_err(bad)?;
        (spec.source, spec.file) = (source, path.to_path_buf());
        if spec.system.is_relative() {
            spec.system = path.parent().unwrap_or(Path::new(".")).join(&spec.system);
        }
        // A metric's name is a column of the CSV header: a comma, a quote or a line break in it
        // would split the header.
        let unfit = |name: &str| name.is_empty() || name.contains([',', '"']) || name.chars().any(char::is_control);
        if spec.metrics.is_empty() || spec.times.iter().any(|t| !t.is_finite()) || spec.metrics.iter().any(|m| unfit(&m.name)) {
            return Err(Error::Settings(format!(
                "campaign {}: give at least one metric (its name without commas, quotes or control characters such as a line break), and finite fault times",
                path.display()
            )));
        }
        Ok(spec)
    }
}

/// Each component's model description, in the system's order (an FMU used twice read once).
pub fn descriptions(system: &System) -> Result<Vec<ModelInfo>, Error> {
    let mut read: Vec<(&Path, ModelInfo)> = Vec::new();
    for c in &system.components {
        if !read.iter().any(|(p, _)| *p == c.path) {
            read.push((&c.path, loading::read_description(&c.path)?));
        }
    }
    Ok(system.components.iter().filter_map(|c| read.iter().find(|(p, _)| *p == c.path).map(|(_, i)| i.clone())).collect())
}

/// Every fault the system's FMUs declare (`infos`: [`descriptions`]): per component, each input
/// named `fault*` of an enumeration with a `none` item, each of its other items.
pub fn every_fault(system: &System, infos: &[ModelInfo]) -> Vec<Fault> {
    let mut faults = Vec::new();
    for (component, info) in system.components.iter().zip(infos) {
        for v in info.variables.iter().filter(|v| v.causality == Causality::Input && v.ty == VarType::Enumeration) {
            let Some(e) = info.enumeration(v).filter(|_| v.name.starts_with("fault")) else { continue };
            if e.items.iter().any(|(name, _)| name == "none") {
                let items = e.items.iter().filter(|(name, _)| name != "none");
                faults.extend(items.map(|(item, _)| Fault {
                    instance: component.name.clone(),
                    variable: v.name.clone(),
                    item: item.clone(),
                }));
            }
        }
    }
    faults
}

/// When a run's faults happen.
#[derive(Clone, Debug, PartialEq)]
pub enum Trigger {
    At(f64),
    /// The first tick at which the condition holds (never: the run stays healthy).
    When(String),
}

impl Trigger {
    /// As the table's `time` column shows it.
    fn text(&self) -> String {
        match self {
            Trigger::At(t) => format!("{t:?}"),
            Trigger::When(c) => csv_field(c),
        }
    }
}

/// One run of a campaign: its faults and when they happen (none: healthy), with a seed.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    pub faults: Vec<Fault>,
    pub trigger: Option<Trigger>,
    pub seed: Option<i64>,
}

impl Run {
    /// The run's fault, time and seed, as the table's columns show them.
    pub fn label(&self) -> String {
        let fault =
            if self.faults.is_empty() { "none".to_string() } else { self.faults.iter().map(Fault::label).collect::<Vec<_>>().join("+") };
        let time = self.trigger.as_ref().map_or(String::new(), Trigger::text);
        let seed = self.seed.map_or(String::new(), |s| s.to_string());
        format!("{},{time},{seed}", csv_field(&fault))
    }

    fn scenario(&self) -> Scenario {
        let (time, when) = match &self.trigger {
            Some(Trigger::At(t)) => (Some(*t), None),
            Some(Trigger::When(c)) => (None, Some(c.clone())),
            None => (None, None),
        };
        let events = self.faults.iter().map(|f| Event {
            time,
            when: when.clone(),
            model: f.instance.clone(),
            variable: f.variable.clone(),
            action: Action::Override(EventValue::Item(f.item.clone())),
            index: 1,
        });
        Scenario { file: "campaign".into(), events: events.collect(), end: None }
    }
}

/// The runs in table order: per seed, the healthy run (if asked), each fault at each time and
/// on each condition, then (with `pairs`) each pair of faults on different variables likewise.
/// How many runs [`runs`] makes, counted without making them (a spec may ask for more than
/// memory holds).
pub fn count(spec: &Spec, faults: &[Fault]) -> u128 {
    let mut sets = faults.len() as u128;
    if spec.pairs {
        for (i, a) in faults.iter().enumerate() {
            sets += faults[i + 1..].iter().filter(|b| (&a.instance, &a.variable) != (&b.instance, &b.variable)).count() as u128;
        }
    }
    let triggers = (spec.times.len() + spec.conditions.len()) as u128;
    (spec.seeds.len().max(1) as u128) * (sets * triggers + u128::from(spec.healthy))
}

pub fn runs(spec: &Spec, faults: &[Fault]) -> Vec<Run> {
    let seeds: Vec<Option<i64>> = if spec.seeds.is_empty() { vec![None] } else { spec.seeds.iter().copied().map(Some).collect() };
    let mut sets: Vec<Vec<Fault>> = faults.iter().map(|f| vec![f.clone()]).collect();
    if spec.pairs {
        for (i, a) in faults.iter().enumerate() {
            let apart = |b: &&Fault| (&a.instance, &a.variable) != (&b.instance, &b.variable);
            sets.extend(faults[i + 1..].iter().filter(apart).map(|b| vec![a.clone(), b.clone()]));
        }
    }
    let triggers: Vec<Trigger> =
        spec.times.iter().map(|t| Trigger::At(*t)).chain(spec.conditions.iter().map(|c| Trigger::When(c.clone()))).collect();
    let mut out = Vec::new();
    for seed in seeds {
        if spec.healthy {
            out.push(Run { faults: Vec::new(), trigger: None, seed });
        }
        for set in &sets {
            out.extend(triggers.iter().map(|trigger| Run { faults: set.clone(), trigger: Some(trigger.clone()), seed }));
        }
    }
    out
}

fn reduce(kind: Reduce, time: &[f64], values: &[f64]) -> f64 {
    let first = values.first().copied().unwrap_or(f64::NAN);
    match kind {
        Reduce::Final => values.last().copied().unwrap_or(f64::NAN),
        Reduce::Max => values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        Reduce::Min => values.iter().copied().fold(f64::INFINITY, f64::min),
        Reduce::MaxAbs => values.iter().map(|v| v.abs()).fold(0.0, f64::max),
        Reduce::FirstChange => values.iter().position(|v| *v != first).map_or(-1.0, |i| time[i]),
    }
}

fn metrics(spec: &Spec, record: &MemoryObserver) -> Result<Vec<f64>, Error> {
    let metric = |m: &Metric| {
        let series = record.series(&m.of).ok_or_else(|| Error::Settings(format!("metric {}: {} is not recorded", m.name, m.of)))?;
        Ok(reduce(m.reduce, &record.time, &series))
    };
    spec.metrics.iter().map(metric).collect()
}

/// A fresh run of `seed` on the thread's simulation: reset, the spec's values, the seed.
fn begin(simulation: &mut Simulation, system: &System, spec: &Spec, seed: Option<i64>) -> Result<(), Error> {
    simulation.reset(system)?;
    apply(simulation, spec, seed)
}

/// What every run would trip on, said once before any run (callers of [`execute`] check first;
/// the CLI does, before it lists the runs or opens a journal): a fault time that is not a tick of
/// the run (or is past its end, where the "fault" run would be a healthy one), a metric named
/// twice, a `set` value or a seed its variable cannot take (each set once on a simulation of
/// its own), a metric of a variable the system lacks.
pub fn check(spec: &Spec, system: &System, settings: &Settings) -> Result<(), Error> {
    let bad = |message: String| Error::Settings(format!("campaign {}: {message}", spec.file.display()));
    let (start, stop, step) = (settings.start_time, settings.stop_time, settings.step_size);
    if let Some(t) = spec.times.iter().find(|&&t| !(start..=stop).contains(&t) || crate::manipulator::grid_tick(t, start, step).is_none()) {
        return Err(bad(format!("fault time {t} s is not a tick of the run ({start} to {stop} s at {step} s)")));
    }
    if let Some((_, m)) = spec.metrics.iter().enumerate().find(|(i, m)| spec.metrics[..*i].iter().any(|n| n.name == m.name)) {
        return Err(bad(format!("two metrics are named \"{}\": the table's columns would be ambiguous", m.name)));
    }
    let observe: Vec<String> = spec.metrics.iter().map(|m| m.of.clone()).collect();
    let mut simulation = Simulation::new(system, settings, Some(&observe), None)?;
    for seed in spec.seeds.iter().copied().map(Some).chain([None]) {
        apply(&mut simulation, spec, seed).map_err(|e| bad(format!("{}{e}", seed.map(|s| format!("seed {s}: ")).unwrap_or_default())))?;
    }
    Ok(())
}

/// The spec's values and the seed, on a simulation before its run.
fn apply(simulation: &mut Simulation, spec: &Spec, seed: Option<i64>) -> Result<(), Error> {
    for (name, value) in &spec.set {
        let (instance, variable) = split(name)?;
        simulation.set(instance, variable, &ParameterValue::parse_cli(value))?;
    }
    if let Some(seed) = seed {
        for name in &spec.seed_variables {
            let (instance, variable) = split(name)?;
            simulation.set(instance, variable, &ParameterValue::Integer(i128::from(seed)))?;
        }
    }
    Ok(())
}

/// Wire every fault and condition of the campaign into a thread's simulation before its first
/// run, so that every run (full or forked) steps the same network.
fn prepare(simulation: &mut Simulation, runs: &[Run], spec: &Spec) -> Result<(), Error> {
    let mut all = Run { faults: Vec::new(), trigger: None, seed: None };
    for f in runs.iter().flat_map(|r| &r.faults) {
        if !all.faults.contains(f) {
            all.faults.push(f.clone());
        }
    }
    simulation.set_scenario(&all.scenario())?;
    for c in &spec.conditions {
        simulation.condition(c)?;
    }
    Ok(())
}

/// One run from the start.
fn full_run(simulation: &mut Simulation, system: &System, spec: &Spec, run: &Run, traces: bool) -> Outcome {
    let clock = std::time::Instant::now();
    let mut record = MemoryObserver::default();
    let result = (|| {
        begin(simulation, system, spec, run.seed)?;
        simulation.set_scenario(&run.scenario())?;
        simulation.run(&mut record, |_, _| {})?;
        metrics(spec, &record)
    })();
    Outcome {
        metrics: result.map_err(|e| e.to_string()),
        fault_time: simulation.scenario_began(),
        wall: clock.elapsed().as_secs_f64(),
        trace: traces.then_some(record),
    }
}

/// The runs of one unit from one walk of the healthy run (see the module's documentation): for
/// each group in turn, the walk goes on healthy from the last fork to the group's trigger, is
/// saved there, and each of the group's runs restores that and runs its suffix; a group without
/// a trigger (the seed's healthy run) is the walk going on to the end. Each run's outcome goes
/// to `deliver` as it ends, in the unit's order; `None` when the walk cannot go on (run or be
/// saved): the caller runs the runs not delivered whole.
fn forked_runs(
    simulation: &mut Simulation,
    system: &System,
    spec: &Spec,
    unit: &[Vec<&Run>],
    traces: bool,
    mut deliver: impl FnMut(Outcome),
) -> Option<()> {
    begin(simulation, system, spec, unit.first()?.first()?.seed).ok()?;
    simulation.set_scenario(&Scenario::default()).ok()?;
    let (mut prefix, mut fork) = (MemoryObserver::default(), None::<Fork>);
    for (k, group) in unit.iter().enumerate() {
        let clock = std::time::Instant::now();
        if let Some(fork) = &fork {
            // Back to the walk's last pause, healthy.
            simulation.set_scenario(&Scenario::default()).ok()?;
            simulation.restore(fork).ok()?;
        }
        let condition;
        let pause = match &group.first()?.trigger {
            Some(Trigger::At(t)) => Pause::At(simulation.tick_of(*t)?),
            Some(Trigger::When(text)) => {
                condition = simulation.condition(text).ok()?;
                Pause::When { from: 0, condition: &condition }
            }
            None => {
                // The healthy run: the walk to the end.
                let result = simulation.run(&mut prefix, |_, _| {}).and_then(|_| metrics(spec, &prefix));
                let (wall, trace) = (clock.elapsed().as_secs_f64(), traces.then(|| std::mem::take(&mut prefix)));
                deliver(Outcome { metrics: result.map_err(|e| e.to_string()), fault_time: None, wall, trace });
                continue;
            }
        };
        // Two triggers on one tick pause once.
        if !matches!(pause, Pause::At(tick) if simulation.paused() == Some(tick)) {
            simulation.run_until(&mut prefix, &pause).ok()?;
        }
        if simulation.paused().is_none() {
            // The walk ended before the trigger (a condition that never held, an FMU that ended
            // the run): every run left is the healthy run, which the walk was.
            let left = unit[k..].iter().map(Vec::len).sum::<usize>();
            let share = clock.elapsed().as_secs_f64() / left as f64;
            let metrics = metrics(spec, &prefix).map_err(|e| e.to_string());
            let trace = traces.then_some(prefix);
            for _ in 0..left {
                deliver(Outcome { metrics: metrics.clone(), fault_time: None, wall: share, trace: trace.clone() });
            }
            break;
        }
        if let Some(old) = fork.replace(simulation.fork().ok()?) {
            // A state not given back is the FMU's memory until the instance is freed.
            let _ = simulation.free(old);
        }
        let (share, saved) = (clock.elapsed().as_secs_f64() / group.len() as f64, fork.as_ref()?);
        for run in group {
            let clock = std::time::Instant::now();
            let mut record = prefix.clone();
            let result = simulation
                .set_scenario(&run.scenario())
                .and_then(|()| simulation.restore(saved))
                .and_then(|()| simulation.run(&mut record, |_, _| {}))
                .and_then(|_| metrics(spec, &record));
            let failed = result.is_err();
            deliver(Outcome {
                metrics: result.map_err(|e| e.to_string()),
                fault_time: simulation.scenario_began(),
                wall: share + clock.elapsed().as_secs_f64(),
                trace: traces.then_some(record),
            });
            if failed {
                // It may have left the FMUs unusable (a worker that died): the runs left are
                // run whole, on FMUs loaded afresh.
                return None;
            }
        }
    }
    if let Some(fork) = fork {
        let _ = simulation.free(fork);
    }
    Some(())
}

fn split(name: &str) -> Result<(&str, &str), Error> {
    name.split_once('.').ok_or_else(|| Error::Settings(format!("\"{name}\" is not instance.variable")))
}

/// The outcome of one run: its metrics or what went wrong (the campaign goes on), when its
/// faults took effect, its wall time [s] (a forked run's includes its share of the walk to its fork),
/// and with [`Options::traces`] its record (the metrics' columns at every step), which only
/// the `done` callback of [`execute`] sees.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub metrics: Result<Vec<f64>, String>,
    pub fault_time: Option<f64>,
    pub wall: f64,
    pub trace: Option<MemoryObserver>,
}

/// Why the runs cannot fork (an FMU that cannot get and set its state), or `None`.
pub fn cannot_fork(system: &System, infos: &[ModelInfo]) -> Option<String> {
    let (c, _) = system.components.iter().zip(infos).find(|(_, info)| !info.can_get_and_set_state)?;
    Some(format!("{} ({}) cannot get and set its FMU state", c.name, c.path.display()))
}

/// A thread's piece of work: groups of runs, each group forked from one pause of one walk of
/// the healthy run ([`forked_runs`]); without forking, one run.
type Unit = Vec<Vec<usize>>;

/// The units: per seed, one walk through its timed triggers in time order (each trigger's runs
/// a group) and on to the end as the seed's healthy run; one walk per seed and condition. A
/// walk's prefixes are run once, whatever the number of triggers. With fewer walks than
/// threads, each is cut into pieces (runs of consecutive groups, or of one group's runs) so
/// that every thread has work.
fn units(runs: &[Run], skip: &[bool], fork: bool, threads: usize) -> Vec<Unit> {
    let todo = runs.iter().enumerate().filter(|(i, _)| !skip.get(*i).copied().unwrap_or(false));
    if !fork {
        return todo.map(|(i, _)| vec![vec![i]]).collect();
    }
    // A walk's key: the seed, and the condition of a condition's walk.
    type Key = (Option<i64>, Option<String>);
    let walk_of = |r: &Run| match &r.trigger {
        Some(Trigger::When(c)) => (r.seed, Some(c.clone())),
        _ => (r.seed, None),
    };
    let mut walks: Vec<(Key, Unit)> = Vec::new();
    for (i, run) in todo {
        let key = walk_of(run);
        let walk = match walks.iter().position(|(k, _)| *k == key) {
            Some(w) => &mut walks[w].1,
            None => {
                walks.push((key, Vec::new()));
                &mut walks.last_mut().expect("just pushed").1
            }
        };
        match walk.iter_mut().find(|g| runs[g[0]].trigger == run.trigger) {
            Some(group) => group.push(i),
            None => walk.push(vec![i]),
        }
    }
    // Timed triggers in time order, the healthy run last.
    let order = |g: &Vec<usize>| match runs[g[0]].trigger {
        Some(Trigger::At(t)) => t,
        _ => f64::INFINITY,
    };
    let pieces = threads.max(1).div_ceil(walks.len().max(1));
    let mut out = Vec::new();
    for (_, mut walk) in walks {
        walk.sort_by(|a, b| order(a).total_cmp(&order(b)));
        if walk.len() >= pieces {
            out.extend(walk.chunks(walk.len().div_ceil(pieces)).map(<[Vec<usize>]>::to_vec));
        } else {
            let per = pieces.div_ceil(walk.len());
            out.extend(walk.iter().flat_map(|g| g.chunks(g.len().div_ceil(per)).map(|c| vec![c.to_vec()])));
        }
    }
    out
}

/// How a campaign runs: threads, whether runs fork from a shared prefix, whether each run's
/// record goes to the `done` callback.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    pub threads: usize,
    pub fork: bool,
    pub traces: bool,
}

/// Run the runs not marked in `skip` (done before: a resumed campaign), `threads` at a time;
/// `done(run, outcome)` after each, in the order they finish. [`check`] the spec first: a
/// spec every run trips on otherwise ends in an error in every row.
pub fn execute(
    system: &System,
    settings: &Settings,
    spec: &Spec,
    runs: &[Run],
    skip: &[bool],
    options: Options,
    done: impl Fn(usize, &Outcome) + Sync,
) -> Result<Vec<Option<Outcome>>, Error> {
    let observe: Vec<String> = spec.metrics.iter().map(|m| m.of.clone()).collect();
    let units = units(runs, skip, options.fork, options.threads);
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Outcome>>> = Mutex::new(vec![None; runs.len()]);
    let failure: Mutex<Option<Error>> = Mutex::new(None);
    std::thread::scope(|scope| {
        for _ in 0..options.threads.clamp(1, units.len().max(1)) {
            scope.spawn(|| {
                let fresh =
                    || Simulation::new(system, settings, Some(&observe), None).and_then(|mut s| prepare(&mut s, runs, spec).map(|()| s));
                let give_up = |e: Error| {
                    failure.lock().unwrap_or_else(|p| p.into_inner()).get_or_insert(e);
                };
                let mut simulation = match fresh() {
                    Ok(simulation) => simulation,
                    Err(e) => return give_up(e),
                };
                while let Some(unit) = units.get(next.fetch_add(1, Ordering::Relaxed)) {
                    let order: Vec<usize> = unit.iter().flatten().copied().collect();
                    let delivered = std::cell::Cell::new(0);
                    let deliver = |mut outcome: Outcome| {
                        let i = order[delivered.replace(delivered.get() + 1)];
                        done(i, &outcome);
                        // The record has been handed on: a campaign's traces are not all kept.
                        outcome.trace = None;
                        results.lock().unwrap_or_else(|p| p.into_inner())[i] = Some(outcome);
                    };
                    // A run that failed may have left its FMUs unusable (an isolated worker that
                    // died, an FMU in its error state): the next run gets them loaded afresh, so
                    // that a failure is its own run's only.
                    let renew = |simulation: &mut Simulation| match fresh() {
                        Ok(s) => {
                            *simulation = s;
                            true
                        }
                        Err(e) => {
                            give_up(e);
                            false
                        }
                    };
                    if options.fork {
                        let groups: Vec<Vec<&Run>> = unit.iter().map(|g| g.iter().map(|i| &runs[*i]).collect()).collect();
                        // A walk that cannot go on leaves its runs not delivered to be run whole.
                        let walked = forked_runs(&mut simulation, system, spec, &groups, options.traces, deliver);
                        if walked.is_none() && !renew(&mut simulation) {
                            return;
                        }
                    }
                    for i in order[delivered.get()..].iter().copied() {
                        let outcome = full_run(&mut simulation, system, spec, &runs[i], options.traces);
                        let failed = outcome.metrics.is_err();
                        deliver(outcome);
                        if failed && !renew(&mut simulation) {
                            return;
                        }
                    }
                }
            });
        }
    });
    if let Some(e) = failure.into_inner().unwrap_or_else(|p| p.into_inner()) {
        return Err(e);
    }
    Ok(results.into_inner().unwrap_or_else(|p| p.into_inner()))
}

/// A CSV field: quoted when it holds a comma or a quote.
fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// The table's first line: run, fault, time (or condition), seed, fault_time (when the faults
/// took effect), each metric, error, and with `wall` the run's wall time [s].
pub fn header(spec: &Spec, wall: bool) -> String {
    let mut out = String::from("run,fault,time,seed,fault_time");
    for m in &spec.metrics {
        out.push(',');
        out.push_str(&m.name);
    }
    out.push_str(if wall { ",error,wall_s\n" } else { ",error\n" });
    out
}

/// One line of the table (see [`header`]).
pub fn row(spec: &Spec, index: usize, run: &Run, outcome: &Outcome, wall: bool) -> String {
    let fault_time = outcome.fault_time.map_or(String::new(), |t| format!("{t:?}"));
    let mut out = format!("{index},{},{fault_time}", run.label());
    match &outcome.metrics {
        Ok(values) => {
            for v in values {
                out.push_str(&format!(",{v:?}"));
            }
            out.push(',');
        }
        Err(e) => {
            out.push_str(&",".repeat(spec.metrics.len()));
            out.push(',');
            out.push_str(&csv_field(&e.replace('\n', " ")));
        }
    }
    if wall {
        out.push_str(&format!(",{:.4}", outcome.wall));
    }
    out.push('\n');
    out
}

/// Shard `index` of `count` (`--shard I/N`, 0 ≤ I < N): the I-th of N contiguous blocks of the
/// runs in table order, so that a seed's runs of one trigger mostly stay together and fork
/// from one prefix. The shards of a campaign hold every run once.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(text: &str) -> Result<Shard, String> {
        let parsed = text.split_once('/').and_then(|(i, n)| Some((i.trim().parse().ok()?, n.trim().parse().ok()?)));
        match parsed {
            Some((index, count)) if index < count => Ok(Shard { index, count }),
            _ => Err(format!("\"{text}\" is not I/N with 0 <= I < N (a Slurm array: $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT)")),
        }
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl Shard {
    /// The runs of this shard among `total`.
    pub fn runs(&self, total: usize) -> std::ops::Range<usize> {
        total * self.index / self.count..total * (self.index + 1) / self.count
    }
}

/// The table's columns (see [`header`]) with their units, from the FMUs' model descriptions:
/// a metric has the unit of the variable it reduces (seconds for `first_change`), and names the
/// items of an enumeration it holds the value of.
pub fn columns(spec: &Spec, system: &System, infos: &[ModelInfo], wall: bool) -> Vec<Column> {
    let column = Column::new;
    let mut out = vec![
        column("run", Kind::Integer, "", "the run's number in the campaign's table order (0-based)"),
        column("fault", Kind::Text, "", "the injected faults as instance.variable=item, a pair joined by +; none: the healthy run"),
        column("time", Kind::Text, "s", "the trigger: the fault time [s], or the condition that sets the faults off; empty: healthy"),
        column("seed", Kind::Integer, "", "the seed given to the spec's seed_variables"),
        column("fault_time", Kind::Number, "s", "when the faults took effect; empty: never"),
    ];
    for m in &spec.metrics {
        let variable = variable_of(system, infos, &m.of);
        let unit = match (m.reduce, variable) {
            (Reduce::FirstChange, _) => "s".to_string(),
            (_, Some((_, v))) => v.unit.clone().unwrap_or_default(),
            (_, None) => String::new(),
        };
        let items = match (m.reduce, variable) {
            (Reduce::Final, Some((info, v))) => info.enumeration(v).map(|e| {
                let items: Vec<String> = e.items.iter().map(|(n, k)| format!("{k} = {n}")).collect();
                format!(" (enumeration {}: {})", e.name, items.join(", "))
            }),
            _ => None,
        };
        let how = match m.reduce {
            Reduce::Final => "the final value",
            Reduce::Max => "the maximum",
            Reduce::Min => "the minimum",
            Reduce::MaxAbs => "the largest magnitude",
            Reduce::FirstChange => "the first time [s] it changes (-1: never)",
        };
        out.push(column(&m.name, Kind::Number, &unit, &format!("{how} of {}{}", m.of, items.unwrap_or_default())));
    }
    out.push(column("error", Kind::Text, "", "what ended the run early, if anything (its metrics are then empty)"));
    if wall {
        out.push(column("wall_s", Kind::Number, "s", "the run's wall time (a forked run's includes its share of the walk to its fork)"));
    }
    out
}

/// The model description and variable `instance.variable` names (`infos` in the system's order).
pub fn variable_of<'a>(system: &System, infos: &'a [ModelInfo], name: &str) -> Option<(&'a ModelInfo, &'a loading::VarInfo)> {
    let (instance, variable) = split(name).ok()?;
    let (_, info) = system.components.iter().zip(infos).find(|(c, _)| c.name == instance)?;
    Some((info, info.variable(variable)?))
}

/// Where the results came from: the harness (version, commit), the spec as written, every
/// component's FMU and instantiation token, the seeds, the number of runs.
pub fn provenance(spec: &Spec, system: &System, infos: &[ModelInfo], runs: usize) -> serde_json::Value {
    let components: Vec<serde_json::Value> = system
        .components
        .iter()
        .zip(infos)
        .map(|(c, info)| {
            serde_json::json!({
                "instance": c.name, "fmu": c.source, "model": info.model_name, "fmiVersion": info.fmi_major,
                "instantiationToken": info.token,
            })
        })
        .collect();
    serde_json::json!({
        "harness": env!("CARGO_PKG_VERSION"),
        "commit": option_env!("HARNESS_COMMIT").unwrap_or("unknown"),
        "system": system.file.display().to_string(),
        "spec": spec.source,
        "seeds": spec.seeds,
        "runs": runs,
        "components": components,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reductions_of_a_series() {
        let (t, v) = ([0.0, 1.0, 2.0, 3.0], [1.0, 1.0, -4.0, 2.0]);
        assert_eq!(reduce(Reduce::Final, &t, &v), 2.0);
        assert_eq!(reduce(Reduce::Max, &t, &v), 2.0);
        assert_eq!(reduce(Reduce::Min, &t, &v), -4.0);
        assert_eq!(reduce(Reduce::MaxAbs, &t, &v), 4.0);
        assert_eq!(reduce(Reduce::FirstChange, &t, &v), 2.0);
        assert_eq!(reduce(Reduce::FirstChange, &t, &[1.0; 4]), -1.0);
    }

    #[test]
    fn runs_are_per_seed_healthy_then_each_fault_at_each_time() {
        let spec: Spec = serde_json::from_str(
            r#"{"system": "s.ssd", "times": [1.0, 2.0], "conditions": ["a.y > 1"], "seeds": [7, 8], "healthy": true,
                "metrics": [{"name": "m", "of": "a.b", "reduce": "final"}]}"#,
        )
        .unwrap();
        let f = |item: &str| Fault { instance: "j".into(), variable: "fault_A".into(), item: item.into() };
        let list = runs(&spec, &[f("x"), f("y")]);
        assert_eq!(list.len(), 2 * (1 + 2 * 3));
        assert_eq!((list[0].faults.clone(), list[0].seed, list[0].trigger.clone()), (vec![], Some(7), None));
        let triggers: Vec<_> = list[1..4].iter().map(|r| r.trigger.clone().unwrap()).collect();
        assert_eq!(triggers, [Trigger::At(1.0), Trigger::At(2.0), Trigger::When("a.y > 1".into())]);
        assert!(list[1..4].iter().all(|r| r.faults == [f("x")]));
        assert_eq!((list[7].faults.clone(), list[7].seed), (vec![], Some(8)));
        // Forking: one walk per seed through its times (a group per time) to its healthy run,
        // one per seed and condition; cut into pieces when there are fewer walks than threads.
        // Runs done before are left out.
        let mut skip = vec![false; list.len()];
        skip[4] = true;
        let walks = [vec![vec![1], vec![2, 5], vec![0]], vec![vec![3, 6]]];
        assert_eq!(units(&list[..7], &skip, true, 1), walks);
        assert_eq!(units(&list[..7], &skip, true, 2), walks);
        let pieces = [vec![vec![1], vec![2, 5]], vec![vec![0]], vec![vec![3]], vec![vec![6]]];
        assert_eq!(units(&list[..7], &skip, true, 4), pieces);
        assert_eq!(units(&list[..7], &skip, false, 1), [0, 1, 2, 3, 5, 6].map(|i| vec![vec![i]]));
        // Times out of order are walked in order; both seeds' walks apart.
        let later_first = Spec { times: vec![2.0, 1.0], conditions: vec![], ..spec };
        let list = runs(&later_first, &[f("x")]);
        assert_eq!(units(&list, &[], true, 1), [vec![vec![2], vec![1], vec![0]], vec![vec![5], vec![4], vec![3]]]);
    }

    #[test]
    fn pairs_are_of_faults_on_different_variables() {
        let spec: Spec = serde_json::from_str(
            r#"{"system": "s.ssd", "times": [1.0], "pairs": true, "metrics": [{"name": "m", "of": "a.b", "reduce": "final"}]}"#,
        )
        .unwrap();
        let f = |variable: &str, item: &str| Fault { instance: "j".into(), variable: variable.into(), item: item.into() };
        let (a, b, c) = (f("fault_A", "x"), f("fault_A", "y"), f("fault_B", "x"));
        let list = runs(&spec, &[a.clone(), b.clone(), c.clone()]);
        // Three singles, then a+c and b+c (a+b would set fault_A twice).
        let sets: Vec<Vec<Fault>> = list.into_iter().map(|r| r.faults).collect();
        assert_eq!(sets, vec![vec![a.clone()], vec![b.clone()], vec![c.clone()], vec![a, c.clone()], vec![b, c]]);
    }
}
