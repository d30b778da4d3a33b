//! Coupling: initialization and fixed-step stepping of a system on integer ticks.
//!
//! Time is `start + k·h` for the tick count k, never a running sum: 10 s at 1 ms is exactly
//! 10 000 steps and ends at exactly 10.0.
//!
//! | | Jacobi | Gauss-Seidel |
//! |---|---|---|
//! | inputs of step k→k+1 | outputs at t_k of every component | outputs at t_k+1 of the components earlier in the order, t_k of the rest |
//! | order | any (all read, then all step) | sources before sinks; a feedback loop is cut at a component without direct feedthrough |
//! | delay per connection | one step | none along the order, one step on the cut edge |
//! | same as | libcosim, fmpy `simulate_ssp` | the sequential master of most textbooks |
//!
//! A component with rate m > 1 steps once every m ticks with step m·h; its inputs are taken at
//! the start of its step and its outputs published at its end.

use crate::loading::calls::{self, Function};
use crate::loading::{self, Fmu, Instance, Isolation, SavedState, StepEnd, WorkerPool};
use crate::manipulator::{Condition, Manipulator, Scenario};
use crate::observer::{Column, EventLog, MemoryObserver, Observer, Probes};
use crate::system::{ParameterValue, System};
use crate::wiring::{apply_parameters, parameter_value, set_one, Network, Node, SavedNode};
use crate::Error;
use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    Jacobi,
    GaussSeidel,
}

impl Method {
    /// The word of the SSD annotation and the command line.
    pub fn parse(word: &str) -> Option<Method> {
        match word {
            "jacobi" => Some(Method::Jacobi),
            "gauss-seidel" => Some(Method::GaussSeidel),
            _ => None,
        }
    }

    pub fn as_str(self) -> &'static str {
        match self {
            Method::Jacobi => "jacobi",
            Method::GaussSeidel => "gauss-seidel",
        }
    }
}

/// The most steps a run takes unless the user raises the limit: more is almost always a wrong
/// step size (an FMU's 1e-5 s default over its 1e8 s stop time, say).
pub const DEFAULT_MAX_TICKS: u64 = 100_000_000;

/// What a caller may watch and change while a run goes on, from another thread or a signal
/// handler: set `stop` to a non-zero signal number to end the run at the next step boundary;
/// `tick` is the step in progress.
#[derive(Clone, Default, Debug)]
pub struct Control {
    pub stop: Arc<AtomicUsize>,
    pub tick: Arc<AtomicU64>,
}

#[derive(Clone, Debug)]
pub struct Settings {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
    pub method: Method,
    /// Rates by component name, over those in the system file.
    pub rates: Vec<(String, u32)>,
    /// Record every n-th tick (1: all), and the last.
    pub output_every: u64,
    /// Initialization: rounds of output-to-input propagation before giving up.
    pub max_init_iterations: usize,
    /// Refuse runs of more steps than this.
    pub max_ticks: u64,
    /// Cap on what each FMU archive unpacks to [bytes].
    pub max_unpacked_size: u64,
    /// Let NaN and infinite outputs through (else they stop the run, naming the producer).
    pub allow_non_finite: bool,
    /// Run every component in a worker process of its own (else those whose SSD annotation
    /// says `isolate="true"`).
    pub isolate: bool,
    /// Isolated components share this many worker processes (dealt to them in turn), instead
    /// of one each: `--isolate=group` gives one fewer than the cores (the master's).
    pub shared_workers: Option<usize>,
    /// A call to an isolated component that does not return within this long [s] kills its
    /// worker and ends the run (over the SSD annotation's `callTimeout`). Implies isolation.
    pub call_timeout: Option<f64>,
    /// The relative tolerance given to every FMU (FMI toleranceDefined); `None`: none given.
    pub tolerance: Option<f64>,
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub struct Ended {
    /// The last tick reached: the stop time's, or the one at which an FMU asked to end.
    pub tick: u64,
    /// Rows given to the observer.
    pub rows: u64,
    /// The instance that asked to end the simulation (FMI 3.0 terminateSimulation, FMI 2.0
    /// fmi2Discard with fmi2Terminated) and the last time it reached.
    pub requested_by: Option<(String, f64)>,
    /// The wall time this call spent initializing the FMUs (zero when they were initialized
    /// before it, or it went on from a pause): set-up, not stepping (`--timing`, issue #23).
    pub initialization: Duration,
}

impl Ended {
    fn at(tick: u64, rows: u64, requested_by: Option<(String, f64)>) -> Ended {
        Ended { tick, rows, requested_by, initialization: Duration::ZERO }
    }
}

impl Settings {
    pub fn new(start_time: f64, stop_time: f64, step_size: f64) -> Settings {
        Settings {
            start_time,
            stop_time,
            step_size,
            method: Method::Jacobi,
            rates: vec![],
            output_every: 1,
            max_init_iterations: 100,
            max_ticks: DEFAULT_MAX_TICKS,
            max_unpacked_size: loading::archive::DEFAULT_MAX_UNPACKED,
            allow_non_finite: false,
            isolate: false,
            shared_workers: None,
            call_timeout: None,
            tolerance: None,
        }
    }

    /// Whether component `c` runs in this process (else in a worker of its own: `isolate`, its
    /// annotation, or a call timeout, which only a worker can enforce).
    pub fn in_process(&self, c: &crate::system::Component) -> bool {
        !(self.isolate || c.isolate || self.call_timeout.or(c.call_timeout).is_some())
    }

    /// The times are numbers a run can take: a finite start and stop, the stop not before the
    /// start, a positive finite step and call timeout. [`Simulation::new`] checks them first.
    pub fn check_times(&self) -> Result<(), Error> {
        let (start, stop, step) = (self.start_time, self.stop_time, self.step_size);
        if !(step > 0.0 && step.is_finite()) {
            return Err(Error::Settings(format!("step size {step} s must be positive and finite")));
        }
        if let Some(t) = self.call_timeout.filter(|t| !(*t > 0.0 && t.is_finite())) {
            return Err(Error::Settings(format!("call timeout {t} s must be positive and finite")));
        }
        for (name, t) in [("start", start), ("stop", stop)] {
            if !t.is_finite() {
                return Err(Error::Settings(format!("{name} time {t} s is not a finite number")));
            }
        }
        if stop < start {
            return Err(Error::Settings(format!("stop time {stop} s must not be before start time {start} s")));
        }
        Ok(())
    }

    /// The system's own experiment: its DefaultExperiment and step, else from its FMUs'
    /// DefaultExperiments (the smallest step, the latest stop; descriptions only, no binary is
    /// loaded), else 0 to 1 s at 1 ms.
    pub fn for_system(system: &System) -> Result<Settings, Error> {
        let (mut fmu_step, mut fmu_stop): (Option<f64>, Option<f64>) = (None, None);
        if system.step_size.is_none() || system.stop_time.is_none() {
            let mut seen = Vec::new();
            for c in &system.components {
                if seen.contains(&&c.path) {
                    continue;
                }
                seen.push(&c.path);
                if let Some(e) = loading::read_description(&c.path)?.default_experiment {
                    fmu_step = e.step_size.map(|h| fmu_step.map_or(h, |m| m.min(h))).or(fmu_step);
                    fmu_stop = e.stop_time.map(|t| fmu_stop.map_or(t, |m| m.max(t))).or(fmu_stop);
                }
            }
        }
        let start = system.start_time.unwrap_or(0.0);
        let mut settings =
            Settings::new(start, system.stop_time.or(fmu_stop).unwrap_or(1.0), system.step_size.or(fmu_step).unwrap_or(1e-3));
        if let Some(word) = &system.algorithm {
            settings.method = Method::parse(word).ok_or_else(|| Error::System {
                file: system.file.display().to_string(),
                line: None,
                message: format!("the harness annotation's algorithm \"{word}\" is not jacobi or gauss-seidel"),
            })?;
        }
        Ok(settings)
    }
}

/// Where [`Simulation::run_until`] pauses: before a tick's scenario events and row.
pub enum Pause<'a> {
    At(u64),
    /// The first tick from `from` on at which the condition holds (none: the run ends).
    When {
        from: u64,
        condition: &'a Condition,
    },
}

impl Pause<'_> {
    #[inline]
    fn at(&self, tick: u64, network: &Network) -> bool {
        match self {
            Pause::At(k) => tick == *k,
            Pause::When { from, condition } => tick >= *from && condition.holds(network),
        }
    }
}

/// A paused run saved: every FMU's state (FMI get/set FMU state) and what the master holds
/// (published values, unconnected inputs, modifiers). [`Simulation::restore`] brings it back
/// as often as asked; [`Simulation::free`] gives the FMU states back.
pub struct Fork {
    pub tick: u64,
    states: Vec<SavedState>,
    nodes: Vec<SavedNode>,
    values: Vec<f64>,
    exact: Vec<loading::Value>,
}

/// A system ready to run: instances created, wiring resolved to value references and slots.
pub struct Simulation {
    network: Network,
    order: Vec<usize>,
    /// Sources before sinks (the Gauss-Seidel order, or the system's where there is none).
    init_order: Vec<usize>,
    method: Method,
    start: f64,
    step: f64,
    ticks: u64,
    output_every: u64,
    max_init_iterations: usize,
    tolerance: Option<f64>,
    probes: Probes,
    events: Option<EventLog>,
    manipulator: Manipulator,
    initialized: bool,
    /// The tick a paused run stopped at, before that tick's events and row.
    paused: Option<u64>,
    control: Control,
}

impl Simulation {
    /// Load and instantiate every component, resolve connections, observed variables and
    /// scenario events. `observe`: "instance.variable" names; `None` means every output.
    pub fn new(system: &System, settings: &Settings, observe: Option<&[String]>, scenario: Option<&Scenario>) -> Result<Simulation, Error> {
        settings.check_times()?;
        let (start, stop, step) = (settings.start_time, settings.stop_time, settings.step_size);
        let n = (stop - start) / step;
        if n > settings.max_ticks as f64 + 0.5 {
            return Err(Error::Settings(format!(
                "the run has {n:.3e} steps ({start}..{stop} s at {step} s), more than the limit of {} (a wrong step size? raise `max_ticks`)",
                settings.max_ticks
            )));
        }
        let ticks = n.round() as u64;
        if (n - ticks as f64).abs() > 1e-9 * n.max(1.0) {
            return Err(Error::Settings(format!("the interval {start}..{stop} s is not a whole number of steps of {step} s")));
        }

        if system.components.is_empty() {
            return Err(Error::System {
                file: system.file.display().to_string(),
                line: None,
                message: "the system has no components".into(),
            });
        }
        for (name, _) in &settings.rates {
            if !system.components.iter().any(|c| c.name == *name) {
                return Err(Error::Settings(format!("rate for \"{name}\": no such instance in the system")));
            }
        }
        if let Some(s) = scenario {
            if let Some(late) = s.events.iter().find(|e| e.time.is_some_and(|t| t > stop + 1e-9 * step)) {
                return Err(Error::Scenario {
                    file: s.file.clone(),
                    message: format!("event {} ({}) is after the stop time {stop} s: it would never happen", late.index, late.trigger()),
                });
            }
        }

        let control = Control::default();
        // Load each FMU once, instantiate each component.
        let mut loaded: HashMap<std::path::PathBuf, Fmu> = HashMap::new();
        let mut nodes = Vec::new();
        let mut pool = settings.shared_workers.map(WorkerPool::new);
        for c in &system.components {
            let at_line = |e: Error| match e {
                Error::Load { path, message } if c.line > 0 => Error::System {
                    file: system.file.display().to_string(),
                    line: Some(c.line),
                    message: format!("component \"{}\": {}: {message}", c.name, path.display()),
                },
                other => other,
            };
            let rate = settings.rates.iter().find(|(n, _)| *n == c.name).map(|(_, r)| *r).unwrap_or(c.rate).max(1) as u64;
            if !ticks.is_multiple_of(rate) {
                return Err(Error::Settings(format!("component \"{}\": rate {rate} does not divide the {ticks} steps of the run", c.name)));
            }
            let timeout = settings.call_timeout.or(c.call_timeout);
            let instance = if !settings.in_process(c) {
                let call_timeout = timeout.map(|s| Duration::try_from_secs_f64(s).unwrap_or(Duration::MAX));
                let isolation = Isolation { call_timeout, max_unpacked: settings.max_unpacked_size, stop: Some(control.stop.clone()) };
                match pool.as_mut() {
                    Some(pool) => Instance::isolated_in(pool, &c.path, &c.name, &isolation).map_err(at_line)?,
                    None => Instance::isolated(&c.path, &c.name, &isolation).map_err(at_line)?,
                }
            } else {
                let fmu = match loaded.get(&c.path) {
                    Some(f) => f.clone(),
                    None => {
                        // A library constructor that kills the process is named to a supervisor.
                        let _loading = calls::enter(calls::register(&c.name), 0, Function::Load);
                        let f = Fmu::load_with_limit(&c.path, settings.max_unpacked_size).map_err(at_line)?;
                        loaded.insert(c.path.clone(), f.clone());
                        f
                    }
                };
                Instance::instantiate(&fmu, &c.name)?
            };
            let mut node = Node::new(instance, rate);
            node.allow_non_finite = settings.allow_non_finite;
            nodes.push(node);
        }
        let mut network = Network::new(system, nodes)?;
        apply_parameters(system, &mut network.nodes)?;
        let manipulator = match scenario {
            Some(s) => Manipulator::new(s, &mut network, start, step)?,
            None => Manipulator::default(),
        };
        let probes = Probes::new(observe, &mut network)?;
        network.finish();
        // Initialization propagates along sources-before-sinks whatever the algorithm, so that a
        // chain of any length settles in one round (a feedthrough cycle falls back to the
        // system's order and to as many rounds as it needs).
        let (order, init_order) = match settings.method {
            Method::Jacobi => (
                (0..network.nodes.len()).collect(),
                gauss_seidel_order(system, &network).unwrap_or_else(|_| (0..network.nodes.len()).collect()),
            ),
            Method::GaussSeidel => {
                let order = gauss_seidel_order(system, &network)?;
                (order.clone(), order)
            }
        };
        Ok(Simulation {
            network,
            order,
            init_order,
            method: settings.method,
            start,
            step,
            ticks,
            output_every: settings.output_every.max(1),
            max_init_iterations: settings.max_init_iterations,
            tolerance: settings.tolerance,
            probes,
            events: None,
            manipulator,
            initialized: false,
            paused: None,
            control,
        })
    }

    /// The handles to stop the run and to watch its progress (see [`Control`]).
    pub fn control(&self) -> Control {
        self.control.clone()
    }

    pub fn columns(&self) -> &[Column] {
        &self.probes.columns
    }

    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    pub fn time_at(&self, tick: u64) -> f64 {
        // A tick fits an i64 (a run's tick count comes from an f64 quotient), and the signed
        // conversion is one instruction where the unsigned one is a branch and several.
        self.start + tick as i64 as f64 * self.step
    }

    /// The tick of `time`, if it is on the grid and within the run.
    pub fn tick_of(&self, time: f64) -> Option<u64> {
        crate::manipulator::grid_tick(time, self.start, self.step).filter(|k| *k <= self.ticks)
    }

    /// The Gauss-Seidel order, by instance name.
    pub fn order(&self) -> Vec<&str> {
        self.order.iter().map(|i| self.network.names[*i].as_str()).collect()
    }

    /// Enter initialization, propagate outputs to inputs until nothing changes, exit.
    pub fn initialize(&mut self) -> Result<(), Error> {
        let t0 = self.start;
        let stop = Some(self.time_at(self.ticks));
        for node in &mut self.network.nodes {
            node.instance.enter_initialization_mode(t0, stop, self.tolerance).map_err(|e| e.at(t0))?;
            // An unconnected input (observed, or modified by the scenario) keeps the value the
            // FMU has now: its start value or a parameter binding's.
            node.read_bases().map_err(|e| e.at(t0))?;
        }
        let network = &mut self.network;
        let mut converged = false;
        for node in &mut network.nodes {
            node.get_outputs(&mut network.values, &mut network.exact).map_err(|e| e.at(t0))?;
        }
        let mut moving = vec![false; network.nodes.len()];
        for _ in 0..self.max_init_iterations.max(1) {
            for &i in &self.init_order {
                let node = &mut network.nodes[i];
                moving[i] = node.set_inputs::<true>(&network.values, &network.exact).map_err(|e| e.at(t0))?;
                node.get_outputs(&mut network.values, &mut network.exact).map_err(|e| e.at(t0))?;
            }
            if !moving.contains(&true) {
                converged = true;
                break;
            }
        }
        if !converged {
            // The inputs of the components whose inputs still changed in the last round.
            let mut looping: Vec<String> = network
                .nodes
                .iter()
                .zip(&network.names)
                .zip(&moving)
                .filter(|(_, m)| **m)
                .flat_map(|((node, name), _)| node.input_names().into_iter().map(move |v| format!("{name}.{v}")))
                .collect();
            if looping.len() > 10 {
                let more = looping.len() - 10;
                looping.truncate(10);
                looping.push(format!("and {more} more"));
            }
            return Err(Error::Algorithm {
                time: Some(t0),

                message: format!(
                    "initialization: the outputs did not settle after {} rounds of propagation: an algebraic loop that does not converge (inputs: {})",
                    self.max_init_iterations,
                    looping.join(", ")
                ),
            });
        }
        for node in &mut network.nodes {
            node.instance.exit_initialization_mode().map_err(|e| e.at(t0))?;
        }
        for node in &mut network.nodes {
            node.get_outputs(&mut network.values, &mut network.exact).map_err(|e| e.at(t0))?;
        }
        self.initialized = true;
        Ok(())
    }

    /// Log every change of these discrete variables ("instance.variable") from the next run on.
    pub fn watch_events(&mut self, names: &[String]) -> Result<(), Error> {
        self.events = if names.is_empty() { None } else { Some(EventLog::new(names, &mut self.network)?) };
        Ok(())
    }

    /// The event log of the run so far (empty when nothing is watched).
    pub fn events(&self) -> Option<&EventLog> {
        self.events.as_ref()
    }

    fn sample_events(&mut self, tick: u64) {
        let time = self.time_at(tick);
        if let Some(log) = &mut self.events {
            log.sample(time, &self.network);
        }
    }

    fn observe(&mut self, tick: u64, observer: &mut dyn Observer) -> Result<(), Error> {
        let time = self.time_at(tick);
        self.network.read_rows().map_err(|e| e.at(time))?;
        observer.observe(time, self.probes.read(&self.network))
    }

    /// One communication step from tick `k` to `k + 1`. Scenario events of tick k were applied
    /// before it (and before tick k was observed), so a row shows what holds from its time on.
    /// The step is finished by every component also when one asks to end the simulation; the
    /// first to ask is returned, with the last time it reached.
    // Never inlined: `bench/budget.py` counts the stepping's instructions from this symbol (a
    // call a tick; it was not inlined anyway).
    #[inline(never)]
    fn step(&mut self, k: u64) -> Result<Option<(usize, f64)>, Error> {
        // Outputs are read at the step's end: their errors carry that time.
        let (t, t1) = (self.time_at(k), self.time_at(k + 1));
        let network = &mut self.network;
        let mut ask = None;
        match self.method {
            Method::Jacobi => {
                // The published values change only in the second loop: every component reads
                // t_k's. Isolated components step in parallel between the two loops.
                let mut running = false;
                for (i, node) in network.nodes.iter_mut().enumerate() {
                    if node.starts(k) {
                        node.set_inputs::<false>(&network.values, &network.exact).map_err(|e| e.at(t))?;
                        match node.instance.begin_step(t, node.rate as f64 * self.step).map_err(|e| e.at(t))? {
                            Some(StepEnd::Terminate { at }) => ask = ask.or(Some((i, at))),
                            Some(StepEnd::Done) => {}
                            None => running = true,
                        }
                    }
                }
                if running {
                    // Every worker's queued sets and steps sent before any is waited for.
                    for node in network.nodes.iter_mut() {
                        node.instance.post();
                    }
                }
                for (i, node) in network.nodes.iter_mut().enumerate() {
                    if running && node.starts(k) && node.instance.is_isolated() {
                        if let StepEnd::Terminate { at } = node.instance.end_step().map_err(|e| e.at(t))? {
                            // The first in node order, also before one in this process.
                            if ask.is_none_or(|(j, _)| i < j) {
                                ask = Some((i, at));
                            }
                        }
                    }
                    if node.ends(k) {
                        node.get_outputs(&mut network.values, &mut network.exact).map_err(|e| e.at(t1))?;
                    }
                }
            }
            Method::GaussSeidel => {
                for &i in &self.order {
                    let node = &mut network.nodes[i];
                    if node.starts(k) {
                        node.set_inputs::<false>(&network.values, &network.exact).map_err(|e| e.at(t))?;
                        if let StepEnd::Terminate { at } = node.instance.do_step(t, node.rate as f64 * self.step).map_err(|e| e.at(t))? {
                            ask = ask.or(Some((i, at)));
                        }
                    }
                    if node.ends(k) {
                        node.get_outputs(&mut network.values, &mut network.exact).map_err(|e| e.at(t1))?;
                    }
                }
            }
        }
        Ok(ask)
    }

    /// Initialize (unless done) and run to the stop time, or to where an FMU asks to end the
    /// simulation, recording into `observer`; a paused run goes on from where it stopped. On
    /// error the observer is finished first, so what was recorded is kept.
    pub fn run(&mut self, observer: &mut dyn Observer, progress: impl FnMut(u64, u64)) -> Result<Ended, Error> {
        self.advance(observer, None, progress)
    }

    /// Run as [`Simulation::run`] does, but pause at the tick `pause` names, before its scenario
    /// events and its row (`Ended::tick` is that tick, [`Simulation::paused`] says so): then
    /// [`Simulation::fork`] saves it, or `run` goes on. A run the pause never comes to ends as
    /// `run` would.
    pub fn run_until(&mut self, observer: &mut dyn Observer, pause: &Pause) -> Result<Ended, Error> {
        self.advance(observer, Some(pause), |_, _| {})
    }

    /// The tick a paused run stopped at.
    pub fn paused(&self) -> Option<u64> {
        self.paused
    }

    fn advance(&mut self, observer: &mut dyn Observer, pause: Option<&Pause>, mut progress: impl FnMut(u64, u64)) -> Result<Ended, Error> {
        observer.start(&self.probes.columns)?;
        // Conditions and scenarios may have come since the last run.
        self.network.plan_reads(self.output_every);
        let (mut rows, mut initialization) = (0, Duration::ZERO);
        let result = (|| {
            let from = match self.paused.take() {
                Some(k) => k,
                None => {
                    if !self.initialized {
                        let clock = Instant::now();
                        self.initialize()?;
                        initialization = clock.elapsed();
                    }
                    if let Some(log) = &mut self.events {
                        log.restart();
                    }
                    if pause.is_some_and(|p| p.at(0, &self.network)) {
                        self.paused = Some(0);
                        return Ok(Ended::at(0, rows, None));
                    }
                    0
                }
            };
            // Arriving at tick `from`: its events, then its row (the first, every n-th, the last).
            if from == 0 || self.manipulator.pending() {
                self.manipulator.apply(from, &mut self.network).map_err(|e| e.at(self.time_at(from)))?;
            }
            self.sample_events(from);
            if from.is_multiple_of(self.output_every) || from == self.ticks {
                self.observe(from, observer)?;
                rows += 1;
            }
            // Countdowns instead of a division per tick.
            let every = (self.ticks / 200).max(1);
            let (mut to_output, mut to_progress) = (self.output_every - from % self.output_every, every - from % every);
            for k in from..self.ticks {
                let signal = self.control.stop.load(Ordering::Relaxed);
                if signal != 0 {
                    return Err(Error::Interrupted { signal: signal as i32, time: self.time_at(k) });
                }
                self.control.tick.store(k, Ordering::Relaxed);
                let ask = self.step(k)?;
                if ask.is_none() && pause.is_some_and(|p| p.at(k + 1, &self.network)) {
                    self.paused = Some(k + 1);
                    return Ok(Ended::at(k + 1, rows, None));
                }
                if self.manipulator.pending() {
                    let t = self.time_at(k + 1);
                    self.manipulator.apply(k + 1, &mut self.network).map_err(|e| e.at(t))?;
                }
                to_output -= 1;
                self.sample_events(k + 1);
                if let Some((node, at)) = ask {
                    // The step reached its end (or the FMU says where it stopped short: then
                    // t_k, already recorded, is the last common time).
                    let t = self.time_at(k + 1);
                    let reached = (at - t).abs() <= 1e-6 * self.step;
                    if reached {
                        self.observe(k + 1, observer)?;
                        rows += 1;
                    }
                    let last = if reached { k + 1 } else { k };
                    return Ok(Ended::at(last, rows, Some((self.network.names[node].clone(), at))));
                }
                if to_output == 0 {
                    to_output = self.output_every;
                    self.observe(k + 1, observer)?;
                    rows += 1;
                }
                to_progress -= 1;
                if to_progress == 0 {
                    to_progress = every;
                    progress(k + 1, self.ticks);
                }
            }
            // The end of the run is always recorded, whatever `output_every`.
            if from < self.ticks && to_output != self.output_every {
                self.observe(self.ticks, observer)?;
                rows += 1;
            }
            Ok(Ended::at(self.ticks, rows, None))
        })();
        let finished = observer.finish();
        match (result, finished) {
            (Ok(ended), Ok(())) => Ok(Ended { initialization, ..ended }),
            (Err(e), _) | (Ok(_), Err(e)) => Err(e),
        }
    }

    /// Save the paused run (every FMU must be able to get and set its state).
    pub fn fork(&mut self) -> Result<Fork, Error> {
        let tick = self.paused.ok_or_else(|| Error::Settings("fork: the run is not paused (run_until first)".into()))?;
        let mut states = Vec::with_capacity(self.network.nodes.len());
        for node in &mut self.network.nodes {
            match node.instance.get_state() {
                Ok(state) => states.push(state),
                Err(e) => {
                    for (node, state) in self.network.nodes.iter_mut().zip(states) {
                        // Freeing is best effort: the error that matters is the one above.
                        let _ = node.instance.free_state(state);
                    }
                    return Err(e);
                }
            }
        }
        Ok(Fork {
            tick,
            states,
            nodes: self.network.nodes.iter().map(Node::save).collect(),
            values: self.network.values.clone(),
            exact: self.network.exact.clone(),
        })
    }

    /// Back to `fork` (made by this simulation), paused, with the scenario set since (whose
    /// timed events must not be before the fork; its conditions are watched from the fork on).
    pub fn restore(&mut self, fork: &Fork) -> Result<(), Error> {
        let t = self.time_at(fork.tick);
        let changed = |what: &str| {
            Error::Settings(format!(
                "restore: {what} changed since the fork (a scenario or condition on a variable the forked run did not wire)"
            ))
        };
        for ((node, state), saved) in self.network.nodes.iter_mut().zip(&fork.states).zip(&fork.nodes) {
            node.instance.set_state(state).map_err(|e| e.at(t))?;
            if !node.load(saved) {
                return Err(changed(&format!("the ports of {}", node.instance.name)));
            }
        }
        if self.network.values.len() != fork.values.len() || self.network.exact.len() != fork.exact.len() {
            return Err(changed("the published outputs"));
        }

        self.network.values.clone_from(&fork.values);
        self.network.exact.clone_from(&fork.exact);
        self.manipulator.rewind();
        self.manipulator.seek(fork.tick).map_err(|m| Error::Settings(format!("restore: {m}")))?;
        self.initialized = true;
        self.paused = Some(fork.tick);
        Ok(())
    }

    /// Give the fork's FMU states back.
    pub fn free(&mut self, fork: Fork) -> Result<(), Error> {
        for (node, state) in self.network.nodes.iter_mut().zip(fork.states) {
            node.instance.free_state(state)?;
        }
        Ok(())
    }

    /// The time the scenario's first event took effect in the last run.
    pub fn scenario_began(&self) -> Option<f64> {
        self.manipulator.first_applied().map(|k| self.time_at(k))
    }

    /// How many Float64 values a step reads from each instance, where the last run left the
    /// others to the observer's rows (`None`: every one it publishes). See
    /// [`Network::plan_reads`](crate::wiring::Network::plan_reads).
    pub fn step_reads(&self) -> Vec<Option<usize>> {
        self.network.nodes.iter().map(|n| n.step_reads()).collect()
    }

    /// Resolve a condition ("instance.output > 0.3") against this system, for [`Pause::When`].
    pub fn condition(&mut self, text: &str) -> Result<Condition, Error> {
        Condition::parse(text, &mut self.network).map_err(Error::Settings)
    }

    /// Back to the state after `new`: every instance reset (fmi2Reset / fmi3Reset, no reload),
    /// the system's parameter bindings set again, the scenario rewound. Then `set` overrides
    /// and `run` (which initializes) can start a fresh run.
    pub fn reset(&mut self, system: &System) -> Result<(), Error> {
        for node in &mut self.network.nodes {
            node.instance.reset()?;
            node.clear_inputs();
            // The last run's scenario overrides and biases end with it.
            node.clear_modifiers();
        }
        apply_parameters(system, &mut self.network.nodes)?;
        self.network.values.iter_mut().for_each(|v| *v = 0.0);
        self.network.exact.iter_mut().for_each(|v| *v = loading::Value::Number(0.0));
        self.manipulator.rewind();
        self.initialized = false;
        self.paused = None;
        Ok(())
    }

    /// Replace the scenario (after `new` or `reset`): its events resolved against this network.
    pub fn set_scenario(&mut self, scenario: &Scenario) -> Result<(), Error> {
        self.manipulator = Manipulator::new(scenario, &mut self.network, self.start, self.step)?;
        Ok(())
    }

    /// Set `instance.variable` before initialization (after `new` or `reset`).
    pub fn set(&mut self, instance: &str, variable: &str, value: &ParameterValue) -> Result<(), Error> {
        let node = self.network.node(instance)?;
        let v =
            self.network.variable(node, variable).ok_or_else(|| Error::Settings(format!("{instance} has no variable \"{variable}\"")))?;
        let value = parameter_value(&v, &self.network.nodes[node].instance.info, value)
            .map_err(|m| Error::Settings(format!("{instance}.{variable}: {m}")))?;
        set_one(&mut self.network.nodes[node].instance, &v, &value)
    }

    /// Terminate every instance (after a successful run).
    pub fn terminate(&mut self) -> Result<(), Error> {
        let t = self.time_at(self.ticks);
        for node in &mut self.network.nodes {
            node.instance.terminate().map_err(|e| e.at(t))?;
        }
        Ok(())
    }
}

/// Sources before sinks (Kahn's algorithm on the connection graph, O(components +
/// connections)). A feedback loop is cut at its first component, in the system's order, whose
/// outputs do not depend directly on its inputs (a plant); a loop of direct-feedthrough
/// components is an algebraic loop: an error.
fn gauss_seidel_order(system: &System, network: &Network) -> Result<Vec<usize>, Error> {
    let n = network.names.len();
    let index: HashMap<&str, usize> = network.names.iter().enumerate().map(|(i, name)| (name.as_str(), i)).collect();
    let mut edges = vec![Vec::new(); n];
    let mut in_degree = vec![0usize; n];
    let mut seen = std::collections::HashSet::new();
    for c in &system.connections {
        let (a, b) = (index.get(c.from.0.as_str()).copied().unwrap_or(0), index.get(c.to.0.as_str()).copied().unwrap_or(0));
        if a != b && seen.insert((a, b)) {
            edges[a].push(b);
            in_degree[b] += 1;
        }
    }
    let feedthrough: Vec<bool> = network
        .nodes
        .iter()
        .map(|node| {
            let info = &node.instance.info;
            info.variables.iter().filter(|v| v.causality == loading::Causality::Output).any(|v| info.has_feedthrough(v.vr))
        })
        .collect();
    let mut placed = vec![false; n];
    let mut order = Vec::with_capacity(n);
    // Ready nodes in system order; `cut` scans once for loop cuts, `scan` once for ready nodes.
    let mut ready = std::collections::BTreeSet::new();
    ready.extend((0..n).filter(|&j| in_degree[j] == 0));
    let mut cut = 0;
    while order.len() < n {
        let next = match ready.pop_first() {
            Some(j) => j,
            None => {
                while cut < n && (placed[cut] || feedthrough[cut]) {
                    cut += 1;
                }
                if cut == n {
                    let remaining: Vec<&str> = (0..n).filter(|&j| !placed[j]).map(|j| network.names[j].as_str()).collect();
                    return Err(Error::System {
                        file: system.file.display().to_string(),
                        line: None,
                        message: format!(
                            "algebraic loop: the connections between {} form a cycle of direct feedthrough, which Gauss-Seidel cannot order (use Jacobi, or break the loop)",
                            remaining.join(", ")
                        ),
                    });
                }
                cut
            }
        };
        placed[next] = true;
        order.push(next);
        for &b in &edges[next] {
            in_degree[b] -= 1;
            if in_degree[b] == 0 && !placed[b] {
                ready.insert(b);
            }
        }
    }
    Ok(order)
}

/// What [`jacobi_step`] found for a system that needs Gauss-Seidel.
#[derive(Clone, Debug, PartialEq)]
pub struct JacobiStep {
    /// The largest step `h / 2^k` at which Jacobi stays stable over the horizon.
    pub step: f64,
    /// The step above it and how it failed (none: the system's own step is stable).
    pub unstable: Option<(f64, String)>,
}

/// The largest step `h / 2^k` (k ≤ `halvings`) at which the system under Jacobi stays stable
/// over its first `horizon` seconds, `h` being `settings`' step. Stable: the run ends without an
/// error (a NaN or infinite output is one) and no output leaves ten times the largest magnitude
/// it has in the Gauss-Seidel run at `h`, plus 1. A divergence (libcosim's step underflow, the
/// 7e6 rad ecos ends at) is far outside; a Jacobi run merely one step late is well within.
/// Halving assumes that a step below a stable one is stable too.
pub fn jacobi_step(system: &System, settings: &Settings, horizon: f64, halvings: u32) -> Result<JacobiStep, Error> {
    let h = settings.step_size;
    let stop = (settings.start_time + (horizon / h).round().max(1.0) * h).min(settings.stop_time);
    let run = |method: Method, step: f64| -> Result<MemoryObserver, Error> {
        let mut s = settings.clone();
        (s.method, s.step_size, s.stop_time) = (method, step, stop);
        let mut simulation = Simulation::new(system, &s, None, None)?;
        let mut record = MemoryObserver::default();
        simulation.run(&mut record, |_, _| {})?;
        Ok(record)
    };
    let reference = run(Method::GaussSeidel, h)?;
    let largest: Vec<f64> =
        (0..reference.columns.len()).map(|c| reference.rows().map(|r| r[c].abs()).filter(|x| x.is_finite()).fold(0.0, f64::max)).collect();
    let bound: Vec<f64> = largest.iter().map(|m| 10.0 * m + 1.0).collect();
    let mut unstable = None;
    for k in 0..=halvings {
        let step = h / f64::from(1u32 << k);
        let why = match run(Method::Jacobi, step) {
            Err(e) => e.to_string(),
            Ok(record) => {
                let outside = record
                    .rows()
                    .zip(&record.time)
                    .find_map(|(row, t)| row.iter().zip(&bound).position(|(x, b)| !(x.abs() <= *b)).map(|c| (c, *t, row[c])));
                match outside {
                    None => return Ok(JacobiStep { step, unstable }),
                    Some((c, t, x)) => {
                        format!("{} reached {x:.3e} at t = {t} s; under Gauss-Seidel |x| <= {:.3e}", record.columns[c], largest[c])
                    }
                }
            }
        };
        unstable = Some((step, why));
    }
    Err(Error::Algorithm {
        time: None,
        message: format!(
            "Jacobi is not stable down to a step of {} s: {}",
            h / f64::from(1u32 << halvings),
            unstable.map(|u| u.1).unwrap_or_default()
        ),
    })
}
