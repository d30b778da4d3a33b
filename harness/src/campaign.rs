//! Fault campaigns (intervention at scale): one system, many runs, each the healthy system with
//! a fault (or, with `pairs`, two faults on different variables) injected at a time, over seeds;
//! one row of metrics per run. The faults are taken from
//! the FMUs' own fault enumerations (every input named `fault*` whose enumeration has a `none`
//! item: each other item is a fault) unless the spec lists them. Runs are spread over threads,
//! one [`Simulation`] per thread (its FMUs loaded once, reset between runs); the table is in the
//! runs' order whatever the threads, so it is the same byte for byte on 1 and on N threads.

use crate::execution::{Settings, Simulation};
use crate::loading::{self, Causality, VarType};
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
}

impl Spec {
    pub fn read(path: &Path) -> Result<Spec, Error> {
        let text = std::fs::read_to_string(path).map_err(Error::io("reading", path))?;
        let mut spec: Spec = serde_json::from_str(&text).map_err(|e| Error::Settings(format!("campaign {}: {e}", path.display())))?;
        if spec.system.is_relative() {
            spec.system = path.parent().unwrap_or(Path::new(".")).join(&spec.system);
        }
        if spec.metrics.is_empty() || spec.times.iter().any(|t| !t.is_finite()) {
            return Err(Error::Settings(format!("campaign {}: give at least one metric, and finite fault times", path.display())));
        }
        Ok(spec)
    }
}

/// Every fault the system's FMUs declare: per component, each input named `fault*` of an
/// enumeration with a `none` item, each of its other items.
pub fn every_fault(system: &System) -> Result<Vec<Fault>, Error> {
    let mut faults = Vec::new();
    for component in &system.components {
        let info = loading::read_description(&component.path)?;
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
    Ok(faults)
}

/// One run of a campaign: its faults (none: healthy) at a time, with a seed.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    pub faults: Vec<Fault>,
    pub time: f64,
    pub seed: Option<i64>,
}

/// The runs in table order: per seed, the healthy run (if asked), each fault at each time, then
/// (with `pairs`) each pair of faults on different variables at each time.
pub fn runs(spec: &Spec, faults: &[Fault]) -> Vec<Run> {
    let seeds: Vec<Option<i64>> = if spec.seeds.is_empty() { vec![None] } else { spec.seeds.iter().copied().map(Some).collect() };
    let mut sets: Vec<Vec<Fault>> = faults.iter().map(|f| vec![f.clone()]).collect();
    if spec.pairs {
        for (i, a) in faults.iter().enumerate() {
            let apart = |b: &&Fault| (&a.instance, &a.variable) != (&b.instance, &b.variable);
            sets.extend(faults[i + 1..].iter().filter(apart).map(|b| vec![a.clone(), b.clone()]));
        }
    }
    let mut out = Vec::new();
    for seed in seeds {
        if spec.healthy {
            out.push(Run { faults: Vec::new(), time: f64::NAN, seed });
        }
        for set in &sets {
            out.extend(spec.times.iter().map(|&time| Run { faults: set.clone(), time, seed }));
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

/// One run on a thread's simulation (reused for its runs): reset, the run's values, its faults.
fn one_run(simulation: &mut Simulation, system: &System, spec: &Spec, run: &Run) -> Result<Vec<f64>, Error> {
    simulation.reset(system)?;
    for (name, value) in &spec.set {
        let (instance, variable) = split(name)?;
        simulation.set(instance, variable, &ParameterValue::parse_cli(value))?;
    }
    if let Some(seed) = run.seed {
        for name in &spec.seed_variables {
            let (instance, variable) = split(name)?;
            simulation.set(instance, variable, &ParameterValue::Integer(i128::from(seed)))?;
        }
    }
    let events = run.faults.iter().map(|f| Event {
        time: run.time,
        model: f.instance.clone(),
        variable: f.variable.clone(),
        action: Action::Override(EventValue::Item(f.item.clone())),
        index: 1,
    });
    simulation.set_scenario(&Scenario { file: "campaign".into(), events: events.collect(), end: None })?;
    let mut record = MemoryObserver::default();
    simulation.run(&mut record, |_, _| {})?;
    spec.metrics
        .iter()
        .map(|m| {
            let series = record.series(&m.of).ok_or_else(|| Error::Settings(format!("metric {}: {} is not recorded", m.name, m.of)))?;
            Ok(reduce(m.reduce, &record.time, &series))
        })
        .collect()
}

fn split(name: &str) -> Result<(&str, &str), Error> {
    name.split_once('.').ok_or_else(|| Error::Settings(format!("\"{name}\" is not instance.variable")))
}

/// The outcome of one run: its metrics, or what went wrong (the campaign goes on).
pub type Outcome = Result<Vec<f64>, String>;

/// Run every run of the campaign on `threads` threads; `progress(done, total)` after each.
pub fn execute(
    system: &System,
    settings: &Settings,
    spec: &Spec,
    runs: &[Run],
    threads: usize,
    progress: impl Fn(usize, usize) + Sync,
) -> Result<Vec<Outcome>, Error> {
    let observe: Vec<String> = spec.metrics.iter().map(|m| m.of.clone()).collect();
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Outcome>>> = Mutex::new(vec![None; runs.len()]);
    let failure: Mutex<Option<Error>> = Mutex::new(None);
    std::thread::scope(|scope| {
        for _ in 0..threads.max(1) {
            scope.spawn(|| {
                let mut simulation = match Simulation::new(system, settings, Some(&observe), None) {
                    Ok(simulation) => simulation,
                    Err(e) => {
                        failure.lock().unwrap_or_else(|p| p.into_inner()).get_or_insert(e);
                        return;
                    }
                };
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= runs.len() {
                        break;
                    }
                    let outcome = one_run(&mut simulation, system, spec, &runs[i]).map_err(|e| e.to_string());
                    results.lock().unwrap_or_else(|p| p.into_inner())[i] = Some(outcome);
                    progress(done.fetch_add(1, Ordering::Relaxed) + 1, runs.len());
                }
            });
        }
    });
    if let Some(e) = failure.into_inner().unwrap_or_else(|p| p.into_inner()) {
        return Err(e);
    }
    Ok(results.into_inner().unwrap_or_else(|p| p.into_inner()).into_iter().map(|o| o.unwrap_or_else(|| Err("not run".into()))).collect())
}

/// The table as CSV: run, fault, time, seed, each metric, error (empty when the run finished).
pub fn table(spec: &Spec, runs: &[Run], outcomes: &[Outcome]) -> String {
    let mut out = String::from("run,fault,time,seed");
    for m in &spec.metrics {
        out.push(',');
        out.push_str(&m.name);
    }
    out.push_str(",error\n");
    for (i, (run, outcome)) in runs.iter().zip(outcomes).enumerate() {
        let fault =
            if run.faults.is_empty() { "none".to_string() } else { run.faults.iter().map(Fault::label).collect::<Vec<_>>().join("+") };
        let time = if run.time.is_finite() { format!("{:?}", run.time) } else { String::new() };
        let seed = run.seed.map_or(String::new(), |s| s.to_string());
        out.push_str(&format!("{i},{fault},{time},{seed}"));
        match outcome {
            Ok(values) => {
                for v in values {
                    out.push_str(&format!(",{v:?}"));
                }
                out.push_str(",\n");
            }
            Err(e) => {
                out.push_str(&",".repeat(spec.metrics.len()));
                out.push_str(&format!(",\"{}\"\n", e.replace('"', "'")));
            }
        }
    }
    out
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
            r#"{"system": "s.ssd", "times": [1.0, 2.0], "seeds": [7, 8], "healthy": true,
                "metrics": [{"name": "m", "of": "a.b", "reduce": "final"}]}"#,
        )
        .unwrap();
        let f = |item: &str| Fault { instance: "j".into(), variable: "fault_A".into(), item: item.into() };
        let list = runs(&spec, &[f("x"), f("y")]);
        assert_eq!(list.len(), 2 * (1 + 2 * 2));
        assert_eq!((list[0].faults.clone(), list[0].seed), (vec![], Some(7)));
        assert_eq!((list[1].faults.clone(), list[1].time, list[2].time), (vec![f("x")], 1.0, 2.0));
        assert_eq!((list[5].faults.clone(), list[5].seed), (vec![], Some(8)));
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
