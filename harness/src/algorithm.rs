//! Initialization and fixed-step stepping of a system on integer ticks.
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

use crate::description::VarType;
use crate::fmu::{Fmu, Slave};
use crate::observer::Observer;
use crate::scenario::{Action, Scenario};
use crate::system::{ParameterValue, System};
use crate::Error;
use std::collections::HashMap;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    Jacobi,
    GaussSeidel,
}

#[derive(Clone, Debug)]
pub struct Settings {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
    pub method: Method,
    /// Rates by component name, over those in the system file.
    pub rates: Vec<(String, u32)>,
    /// Record every n-th tick (1: all).
    pub output_every: u64,
    /// Print the FMUs' log messages on stderr.
    pub echo_log: bool,
    /// Initialization: rounds of output-to-input propagation before giving up.
    pub max_init_iterations: usize,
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
            echo_log: true,
            max_init_iterations: 100,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Modifier {
    None,
    Override(f64),
    Bias(f64),
}

impl Modifier {
    #[inline]
    fn apply(self, x: f64) -> f64 {
        match self {
            Modifier::None => x,
            Modifier::Override(v) => v,
            Modifier::Bias(b) => x + b,
        }
    }
}

#[derive(Clone, Copy)]
struct Source {
    slot: usize,
    factor: f64,
    offset: f64,
}

/// The inputs and outputs of one type of one component.
#[derive(Default)]
struct Ports {
    in_vrs: Vec<u32>,
    /// Where each input comes from (`None`: unconnected, kept at `base`).
    sources: Vec<Option<Source>>,
    base: Vec<f64>,
    in_mods: Vec<Modifier>,
    in_buf: Vec<f64>,
    out_vrs: Vec<u32>,
    out_slots: Vec<usize>,
    out_mods: Vec<Modifier>,
    out_buf: Vec<f64>,
    int_scratch: Vec<i32>,
    bool_scratch: Vec<bool>,
}

const TYPES: [VarType; 3] = [VarType::Real, VarType::Integer, VarType::Boolean];

fn type_index(t: VarType) -> Option<usize> {
    TYPES.iter().position(|x| *x == t)
}

struct Node {
    slave: Slave,
    rate: u64,
    ports: [Ports; 3],
    /// 1 + the highest port type in use (1: Real only).
    types_used: usize,
}

impl Node {
    /// Whether the node starts a step at tick k (no division for the common rate 1).
    #[inline]
    fn starts(&self, k: u64) -> bool {
        self.rate == 1 || k % self.rate == 0
    }

    /// Whether a step of the node ends at tick k + 1.
    #[inline]
    fn ends(&self, k: u64) -> bool {
        self.rate == 1 || (k + 1) % self.rate == 0
    }

    fn set(slave: &mut Slave, ty: usize, p: &mut Ports) -> Result<(), Error> {
        match ty {
            0 => slave.set_real(&p.in_vrs, &p.in_buf),
            1 => {
                p.int_scratch.clear();
                p.int_scratch.extend(p.in_buf.iter().map(|v| v.round() as i32));
                slave.set_integer(&p.in_vrs, &p.int_scratch)
            }
            _ => {
                p.bool_scratch.clear();
                p.bool_scratch.extend(p.in_buf.iter().map(|v| *v != 0.0));
                slave.set_boolean(&p.in_vrs, &p.bool_scratch)
            }
        }
    }

    /// Set every input from the published values. With `TRACK`, returns whether any input
    /// changed (initialization); stepping does not need to know.
    #[inline]
    fn set_inputs<const TRACK: bool>(&mut self, values: &[f64]) -> Result<bool, Error> {
        let mut changed = false;
        for ty in 0..self.types_used {
            let p = &mut self.ports[ty];
            if p.in_vrs.is_empty() {
                continue;
            }
            for (i, (source, modifier)) in p.sources.iter().zip(&p.in_mods).enumerate() {
                let raw = match source {
                    Some(s) => values[s.slot] * s.factor + s.offset,
                    None => p.base[i],
                };
                let v = modifier.apply(raw);
                if TRACK {
                    changed |= v.to_bits() != p.in_buf[i].to_bits();
                }
                p.in_buf[i] = v;
            }
            Self::set(&mut self.slave, ty, p)?;
        }
        Ok(changed)
    }

    /// Read every published output into `values`.
    #[inline]
    fn get_outputs(&mut self, values: &mut [f64]) -> Result<(), Error> {
        for ty in 0..self.types_used {
            let p = &mut self.ports[ty];
            if p.out_vrs.is_empty() {
                continue;
            }
            match ty {
                0 => self.slave.get_real(&p.out_vrs, &mut p.out_buf)?,
                1 => {
                    p.int_scratch.resize(p.out_vrs.len(), 0);
                    self.slave.get_integer(&p.out_vrs, &mut p.int_scratch)?;
                    p.out_buf.iter_mut().zip(&p.int_scratch).for_each(|(o, i)| *o = *i as f64);
                }
                _ => {
                    p.bool_scratch.resize(p.out_vrs.len(), false);
                    self.slave.get_boolean(&p.out_vrs, &mut p.bool_scratch)?;
                    p.out_buf.iter_mut().zip(&p.bool_scratch).for_each(|(o, b)| *o = *b as u8 as f64);
                }
            }
            for ((slot, modifier), raw) in p.out_slots.iter().zip(&p.out_mods).zip(&p.out_buf) {
                values[*slot] = modifier.apply(*raw);
            }
        }
        Ok(())
    }

    /// Only Real ports used: the Integer and Boolean ones are not even looked at.
    fn finish_wiring(&mut self) {
        self.types_used = (0..3).rev().find(|&t| !self.ports[t].in_vrs.is_empty() || !self.ports[t].out_vrs.is_empty()).map_or(1, |t| t + 1);
    }
}

/// What an observed column reads.
enum Probe {
    Slot(usize),
    Input { node: usize, ty: usize, index: usize },
}

/// A scenario event resolved against the system.
struct Resolved {
    tick: u64,
    node: usize,
    target: Target,
    action: Action,
}

enum Target {
    Input { ty: usize, index: usize },
    Output { ty: usize, index: usize },
    Parameter { vr: u32, ty: VarType },
}

/// A system ready to run: instances created, wiring resolved to value references and slots.
pub struct Simulation {
    nodes: Vec<Node>,
    names: Vec<String>,
    values: Vec<f64>,
    order: Vec<usize>,
    method: Method,
    start: f64,
    step: f64,
    ticks: u64,
    output_every: u64,
    max_init_iterations: usize,
    columns: Vec<String>,
    probes: Vec<Probe>,
    row: Vec<f64>,
    events: Vec<Resolved>,
    next_event: usize,
    initialized: bool,
}

fn config(message: String) -> Error {
    Error::Config(message)
}

impl Simulation {
    /// Load and instantiate every component, resolve connections, observed variables and
    /// scenario events. `observe`: "instance.variable" names; `None` means every output.
    pub fn new(system: &System, settings: &Settings, observe: Option<&[String]>, scenario: Option<&Scenario>) -> Result<Simulation, Error> {
        let (start, stop, step) = (settings.start_time, settings.stop_time, settings.step_size);
        if !(step > 0.0 && step.is_finite()) {
            return Err(config(format!("step size {step} s must be positive")));
        }
        if !(start.is_finite() && stop.is_finite() && stop >= start) {
            return Err(config(format!("stop time {stop} s must not be before start time {start} s")));
        }
        let n = (stop - start) / step;
        let ticks = n.round() as u64;
        if (n - ticks as f64).abs() > 1e-9 * n.max(1.0) {
            return Err(config(format!("the interval {start}..{stop} s is not a whole number of steps of {step} s")));
        }
        if system.components.is_empty() {
            return Err(Error::System { file: system.file.display().to_string(), line: None, message: "the system has no components".into() });
        }

        // Load each FMU once, instantiate each component.
        let mut loaded: HashMap<std::path::PathBuf, Fmu> = HashMap::new();
        let mut nodes = Vec::new();
        for c in &system.components {
            let fmu = match loaded.get(&c.path) {
                Some(f) => f.clone(),
                None => {
                    let f = Fmu::load(&c.path).map_err(|e| match e {
                        Error::Load { path, message } if c.line > 0 => Error::System {
                            file: system.file.display().to_string(),
                            line: Some(c.line),
                            message: format!("component \"{}\": {}: {message}", c.name, path.display()),
                        },
                        other => other,
                    })?;
                    loaded.insert(c.path.clone(), f.clone());
                    f
                }
            };
            let rate = settings.rates.iter().find(|(n, _)| *n == c.name).map(|(_, r)| *r).unwrap_or(c.rate).max(1) as u64;
            if ticks % rate != 0 {
                return Err(config(format!("component \"{}\": rate {rate} does not divide the {ticks} steps of the run", c.name)));
            }
            let slave = Slave::instantiate(&fmu, &c.name, settings.echo_log)?;
            nodes.push(Node { slave, rate, ports: Default::default(), types_used: 3 });
        }
        let names: Vec<String> = system.components.iter().map(|c| c.name.clone()).collect();
        let index_of = |name: &str| names.iter().position(|n| n == name);
        let sys_err = |line: usize, message: String| Error::System { file: system.file.display().to_string(), line: Some(line), message };

        // Connections -> slots and input sources.
        let mut slots: Vec<(usize, usize, usize)> = Vec::new(); // (node, ty, index in out_vrs)
        fn slot_for(nodes: &mut [Node], slots: &mut Vec<(usize, usize, usize)>, node: usize, ty: usize, vr: u32) -> usize {
            let p = &mut nodes[node].ports[ty];
            if let Some(i) = p.out_vrs.iter().position(|v| *v == vr) {
                return p.out_slots[i];
            }
            let slot = slots.len();
            slots.push((node, ty, p.out_vrs.len()));
            p.out_vrs.push(vr);
            p.out_slots.push(slot);
            p.out_mods.push(Modifier::None);
            p.out_buf.push(0.0);
            slot
        }
        fn add_input(p: &mut Ports, vr: u32, source: Option<Source>, base: f64) -> usize {
            p.in_vrs.push(vr);
            p.sources.push(source);
            p.base.push(base);
            p.in_mods.push(Modifier::None);
            p.in_buf.push(f64::NAN);
            p.in_vrs.len() - 1
        }
        for c in &system.connections {
            let (a, b) = (index_of(&c.from.0).unwrap_or(0), index_of(&c.to.0).unwrap_or(0));
            let info_a = nodes[a].slave.fmu.info.clone();
            let info_b = nodes[b].slave.fmu.info.clone();
            let va = info_a
                .variable(&c.from.1)
                .ok_or_else(|| sys_err(c.line, format!("connection from {}.{}: {} has no variable \"{}\"", c.from.0, c.from.1, c.from.0, c.from.1)))?;
            let vb = info_b
                .variable(&c.to.1)
                .ok_or_else(|| sys_err(c.line, format!("connection to {}.{}: {} has no variable \"{}\"", c.to.0, c.to.1, c.to.0, c.to.1)))?;
            if va.causality != "output" {
                return Err(sys_err(c.line, format!("{}.{} is a{} {}, not an output", c.from.0, c.from.1, if va.causality.starts_with(['a', 'e', 'i', 'o', 'u']) { "n" } else { "" }, va.causality)));
            }
            if vb.causality != "input" {
                return Err(sys_err(c.line, format!("{}.{} is a {}, not an input", c.to.0, c.to.1, vb.causality)));
            }
            if va.ty != vb.ty || va.ty == VarType::Other || va.is_array || vb.is_array {
                return Err(sys_err(
                    c.line,
                    format!("type mismatch: {}.{} is {}, {}.{} is {}", c.from.0, c.from.1, va.type_name, c.to.0, c.to.1, vb.type_name),
                ));
            }
            let ty = type_index(va.ty).unwrap_or(0);
            let slot = slot_for(&mut nodes, &mut slots, a, ty, va.vr);
            add_input(&mut nodes[b].ports[ty], vb.vr, Some(Source { slot, factor: c.factor, offset: c.offset }), 0.0);
        }

        // Parameter bindings, set before initialization.
        apply_parameters(system, &mut nodes)?;

        // Scenario events.
        let mut events = Vec::new();
        if let Some(s) = scenario {
            for e in &s.events {
                let bad = |m: String| Error::Scenario { file: s.file.clone(), message: format!("event {} (t = {} s): {m}", e.index, e.time) };
                let node = index_of(&e.model).ok_or_else(|| bad(format!("instance \"{}\" is not in the system (instances: {})", e.model, names.join(", "))))?;
                let info = nodes[node].slave.fmu.info.clone();
                let v = info.variable(&e.variable).ok_or_else(|| bad(format!("{} has no variable \"{}\"", e.model, e.variable)))?;
                let k = (e.time - start) / step;
                let tick = k.round();
                if tick < 0.0 || (k - tick).abs() > 1e-6 {
                    return Err(bad(format!("the time is not on the communication grid (start {start} s, step {step} s)")));
                }
                let ty = type_index(v.ty).ok_or_else(|| bad(format!("{}.{} has type {}, which cannot be modified", e.model, e.variable, v.type_name)))?;
                let target = match v.causality.as_str() {
                    "input" => {
                        let p = &mut nodes[node].ports[ty];
                        let index = match p.in_vrs.iter().position(|x| *x == v.vr) {
                            Some(i) => i,
                            None => add_input(p, v.vr, None, 0.0),
                        };
                        Target::Input { ty, index }
                    }
                    "output" => {
                        slot_for(&mut nodes, &mut slots, node, ty, v.vr);
                        let index = nodes[node].ports[ty].out_vrs.iter().position(|x| *x == v.vr).unwrap_or(0);
                        Target::Output { ty, index }
                    }
                    _ if matches!(e.action, Action::Reset) => return Err(bad(format!("reset applies to inputs and outputs; {} is a {}", e.variable, v.causality))),
                    _ => Target::Parameter { vr: v.vr, ty: v.ty },
                };
                events.push(Resolved { tick: tick as u64, node, target, action: e.action });
            }
        }

        // Observed columns.
        let mut columns = Vec::new();
        let mut probes = Vec::new();
        let wanted: Vec<String> = match observe {
            Some(list) => list.to_vec(),
            None => names
                .iter()
                .zip(&nodes)
                .flat_map(|(n, node)| {
                    node.slave.fmu.info.variables.iter().filter(|v| v.causality == "output" && type_index(v.ty).is_some() && !v.is_array).map(move |v| format!("{n}.{}", v.name))
                })
                .collect(),
        };
        for full in wanted {
            let (node, var) = names
                .iter()
                .enumerate()
                .filter(|(_, n)| full.starts_with(&format!("{n}.")))
                .max_by_key(|(_, n)| n.len())
                .map(|(i, n)| (i, full[n.len() + 1..].to_string()))
                .ok_or_else(|| config(format!("observed variable \"{full}\": no instance of that name")))?;
            let info = nodes[node].slave.fmu.info.clone();
            let v = info.variable(&var).ok_or_else(|| config(format!("observed variable \"{full}\": {} has no variable \"{var}\"", names[node])))?;
            let ty = type_index(v.ty).ok_or_else(|| config(format!("observed variable \"{full}\" has type {}, which cannot be recorded", v.type_name)))?;
            let probe = match v.causality.as_str() {
                "output" => Probe::Slot(slot_for(&mut nodes, &mut slots, node, ty, v.vr)),
                "input" => {
                    let p = &mut nodes[node].ports[ty];
                    let index = match p.in_vrs.iter().position(|x| *x == v.vr) {
                        Some(i) => i,
                        None => add_input(p, v.vr, None, 0.0),
                    };
                    Probe::Input { node, ty, index }
                }
                other => return Err(config(format!("observed variable \"{full}\" is a {other}; outputs and inputs can be observed"))),
            };
            columns.push(full);
            probes.push(probe);
        }

        for node in &mut nodes {
            node.finish_wiring();
        }
        let order = match settings.method {
            Method::Jacobi => (0..nodes.len()).collect(),
            Method::GaussSeidel => gauss_seidel_order(system, &nodes, &names)?,
        };
        let row = vec![0.0; probes.len()];
        Ok(Simulation {
            nodes,
            names,
            values: vec![0.0; slots.len()],
            order,
            method: settings.method,
            start,
            step,
            ticks,
            output_every: settings.output_every.max(1),
            max_init_iterations: settings.max_init_iterations,
            columns,
            probes,
            row,
            events,
            next_event: 0,
            initialized: false,
        })
    }

    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    pub fn time_at(&self, tick: u64) -> f64 {
        self.start + tick as f64 * self.step
    }

    /// The Gauss-Seidel order, by instance name.
    pub fn order(&self) -> Vec<&str> {
        self.order.iter().map(|i| self.names[*i].as_str()).collect()
    }

    /// Enter initialization, propagate outputs to inputs until nothing changes, exit.
    pub fn initialize(&mut self) -> Result<(), Error> {
        let t0 = self.start;
        let stop = Some(self.time_at(self.ticks));
        for node in &mut self.nodes {
            node.slave.enter_initialization_mode(t0, stop).map_err(|e| e.at(t0))?;
            // An unconnected input (observed, or modified by the scenario) keeps the value the
            // FMU has now: its start value or a parameter binding's.
            for (ty, p) in node.ports.iter_mut().enumerate() {
                for i in 0..p.in_vrs.len() {
                    if p.sources[i].is_none() {
                        p.base[i] = get_one(&mut node.slave, p.in_vrs[i], TYPES[ty]).map_err(|e| e.at(t0))?;
                    }
                }
            }
        }
        let mut converged = false;
        for _ in 0..self.max_init_iterations.max(1) {
            for node in &mut self.nodes {
                node.get_outputs(&mut self.values).map_err(|e| e.at(t0))?;
            }
            let mut changed = false;
            for node in &mut self.nodes {
                changed |= node.set_inputs::<true>(&self.values).map_err(|e| e.at(t0))?;
            }
            if !changed {
                converged = true;
                break;
            }
        }
        if !converged {
            let looping: Vec<String> = self
                .nodes
                .iter()
                .zip(&self.names)
                .flat_map(|(node, name)| {
                    node.ports[0].in_vrs.iter().filter_map(move |vr| node.slave.fmu.info.variables.iter().find(|v| v.vr == *vr && v.causality == "input").map(|v| format!("{name}.{}", v.name)))
                })
                .collect();
            return Err(config(format!(
                "initialization: the outputs did not settle after {} rounds of propagation: an algebraic loop that does not converge (inputs: {})",
                self.max_init_iterations,
                looping.join(", ")
            )));
        }
        for node in &mut self.nodes {
            node.slave.exit_initialization_mode().map_err(|e| e.at(t0))?;
        }
        for node in &mut self.nodes {
            node.get_outputs(&mut self.values).map_err(|e| e.at(t0))?;
        }
        self.initialized = true;
        Ok(())
    }

    fn apply_events(&mut self, tick: u64) -> Result<(), Error> {
        while let Some(e) = self.events.get(self.next_event).filter(|e| e.tick == tick) {
            let modifier = match e.action {
                Action::Override(v) => Modifier::Override(v),
                Action::Bias(b) => Modifier::Bias(b),
                Action::Reset => Modifier::None,
            };
            let node = &mut self.nodes[e.node];
            match e.target {
                Target::Input { ty, index } => node.ports[ty].in_mods[index] = modifier,
                Target::Output { ty, index } => {
                    let p = &mut node.ports[ty];
                    p.out_mods[index] = modifier;
                    self.values[p.out_slots[index]] = modifier.apply(p.out_buf[index]);
                }
                Target::Parameter { vr, ty } => {
                    let value = match e.action {
                        Action::Override(v) => v,
                        Action::Bias(b) => get_one(&mut node.slave, vr, ty)? + b,
                        Action::Reset => unreachable!("refused when the scenario was resolved"),
                    };
                    set_one(&mut node.slave, vr, ty, value)?;
                }
            }
            self.next_event += 1;
        }
        Ok(())
    }

    fn observe(&mut self, tick: u64, observer: &mut dyn Observer) -> Result<(), Error> {
        for (value, probe) in self.row.iter_mut().zip(&self.probes) {
            *value = match *probe {
                Probe::Slot(slot) => self.values[slot],
                Probe::Input { node, ty, index } => {
                    let p = &self.nodes[node].ports[ty];
                    match p.sources[index] {
                        Some(s) => p.in_mods[index].apply(self.values[s.slot] * s.factor + s.offset),
                        None => p.in_mods[index].apply(p.base[index]),
                    }
                }
            };
        }
        observer.observe(self.time_at(tick), &self.row)
    }

    /// One communication step from tick `k` to `k + 1`. Scenario events of tick k were applied
    /// before it (and before tick k was observed), so a row shows what holds from its time on.
    #[inline]
    fn step(&mut self, k: u64) -> Result<(), Error> {
        let t = self.time_at(k);
        match self.method {
            Method::Jacobi => {
                for node in &mut self.nodes {
                    if node.starts(k) {
                        node.set_inputs::<false>(&self.values).map_err(|e| e.at(t))?;
                    }
                }
                for node in &mut self.nodes {
                    if node.starts(k) {
                        node.slave.do_step(t, node.rate as f64 * self.step).map_err(|e| e.at(t))?;
                    }
                }
                for node in &mut self.nodes {
                    if node.ends(k) {
                        node.get_outputs(&mut self.values).map_err(|e| e.at(t))?;
                    }
                }
            }
            Method::GaussSeidel => {
                for &i in &self.order {
                    let node = &mut self.nodes[i];
                    if node.starts(k) {
                        node.set_inputs::<false>(&self.values).map_err(|e| e.at(t))?;
                        node.slave.do_step(t, node.rate as f64 * self.step).map_err(|e| e.at(t))?;
                    }
                    if node.ends(k) {
                        node.get_outputs(&mut self.values).map_err(|e| e.at(t))?;
                    }
                }
            }
        }
        Ok(())
    }

    /// Initialize (unless done) and run to the stop time, recording into `observer`. On error
    /// the observer is finished first, so what was recorded is kept.
    pub fn run(&mut self, observer: &mut dyn Observer, mut progress: impl FnMut(u64, u64)) -> Result<(), Error> {
        observer.start(&self.columns)?;
        let result = (|| {
            if !self.initialized {
                self.initialize()?;
            }
            self.apply_events(0).map_err(|e| e.at(self.start))?;
            self.observe(0, observer)?;
            // Countdowns instead of a division per tick.
            let every = (self.ticks / 200).max(1);
            let (mut to_output, mut to_progress) = (self.output_every, every);
            for k in 0..self.ticks {
                self.step(k)?;
                if self.next_event < self.events.len() {
                    let t = self.time_at(k + 1);
                    self.apply_events(k + 1).map_err(|e| e.at(t))?;
                }
                to_output -= 1;
                if to_output == 0 {
                    to_output = self.output_every;
                    self.observe(k + 1, observer)?;
                }
                to_progress -= 1;
                if to_progress == 0 {
                    to_progress = every;
                    progress(k + 1, self.ticks);
                }
            }
            Ok(())
        })();
        let finished = observer.finish();
        result.and(finished)
    }

    /// Back to the state after `new`: every instance reset (fmi2Reset / fmi3Reset, no reload),
    /// the system's parameter bindings set again, the scenario rewound. Then `set` overrides
    /// and `run` (which initializes) can start a fresh run.
    pub fn reset(&mut self, system: &System) -> Result<(), Error> {
        for node in &mut self.nodes {
            node.slave.reset()?;
            for p in &mut node.ports {
                p.in_buf.iter_mut().for_each(|v| *v = f64::NAN);
            }
        }
        apply_parameters(system, &mut self.nodes)?;
        self.values.iter_mut().for_each(|v| *v = 0.0);
        self.next_event = 0;
        self.initialized = false;
        Ok(())
    }

    /// Set `instance.variable` before initialization (after `new` or `reset`).
    pub fn set(&mut self, instance: &str, variable: &str, value: f64) -> Result<(), Error> {
        let node = self
            .names
            .iter()
            .position(|n| n == instance)
            .ok_or_else(|| config(format!("no instance \"{instance}\" (instances: {})", self.names.join(", "))))?;
        let info = self.nodes[node].slave.fmu.info.clone();
        let v = info.variable(variable).ok_or_else(|| config(format!("{instance} has no variable \"{variable}\"")))?;
        set_one(&mut self.nodes[node].slave, v.vr, v.ty, value)
    }

    /// Terminate every instance (after a successful run).
    pub fn terminate(&mut self) -> Result<(), Error> {
        let t = self.time_at(self.ticks);
        for node in &mut self.nodes {
            node.slave.terminate().map_err(|e| e.at(t))?;
        }
        Ok(())
    }
}

/// Set every component's parameter bindings (in the instantiated state).
fn apply_parameters(system: &System, nodes: &mut [Node]) -> Result<(), Error> {
    let sys_err = |line: usize, message: String| Error::System { file: system.file.display().to_string(), line: Some(line), message };
    for (c, node) in system.components.iter().zip(nodes.iter_mut()) {
        for (name, value) in &c.parameters {
            let info = node.slave.fmu.info.clone();
            let v = info.variable(name).ok_or_else(|| {
                sys_err(c.line, format!("component \"{}\": parameter binding names \"{name}\", which {} does not have", c.name, info.model_name))
            })?;
            let number = match value {
                ParameterValue::Real(r) => *r,
                ParameterValue::Integer(i) => *i as f64,
                ParameterValue::Boolean(b) => *b as u8 as f64,
                ParameterValue::String(_) => return Err(sys_err(c.line, format!("{}.{name}: String parameters are not supported", c.name))),
            };
            set_one(&mut node.slave, v.vr, v.ty, number).map_err(|e| sys_err(c.line, format!("setting {}.{name} = {number}: {e}", c.name)))?;
        }
    }
    Ok(())
}

fn set_one(slave: &mut Slave, vr: u32, ty: VarType, value: f64) -> Result<(), Error> {
    match ty {
        VarType::Real => slave.set_real(&[vr], &[value]),
        VarType::Integer => slave.set_integer(&[vr], &[value.round() as i32]),
        VarType::Boolean => slave.set_boolean(&[vr], &[value != 0.0]),
        VarType::Other => Err(Error::Config(format!("value reference {vr} has a type the harness cannot set"))),
    }
}

fn get_one(slave: &mut Slave, vr: u32, ty: VarType) -> Result<f64, Error> {
    match ty {
        VarType::Real => {
            let mut v = [0.0];
            slave.get_real(&[vr], &mut v)?;
            Ok(v[0])
        }
        VarType::Integer => {
            let mut v = [0];
            slave.get_integer(&[vr], &mut v)?;
            Ok(v[0] as f64)
        }
        VarType::Boolean => {
            let mut v = [false];
            slave.get_boolean(&[vr], &mut v)?;
            Ok(v[0] as u8 as f64)
        }
        VarType::Other => Err(Error::Config(format!("value reference {vr} has a type the harness cannot get"))),
    }
}

/// Sources before sinks (Kahn's algorithm on the connection graph). A feedback loop is cut at
/// its first component, in the system's order, whose outputs do not depend directly on its
/// inputs (a plant); a loop of direct-feedthrough components is an algebraic loop: an error.
fn gauss_seidel_order(system: &System, nodes: &[Node], names: &[String]) -> Result<Vec<usize>, Error> {
    let n = names.len();
    let index = |name: &str| names.iter().position(|x| x == name).unwrap_or(0);
    let mut edges = vec![Vec::new(); n];
    for c in &system.connections {
        let (a, b) = (index(&c.from.0), index(&c.to.0));
        if a != b && !edges[a].contains(&b) {
            edges[a].push(b);
        }
    }
    let feedthrough: Vec<bool> = nodes
        .iter()
        .map(|node| {
            let info = &node.slave.fmu.info;
            info.variables.iter().filter(|v| v.causality == "output").any(|v| info.has_feedthrough(v.vr))
        })
        .collect();
    let mut placed = vec![false; n];
    let mut order = Vec::with_capacity(n);
    while order.len() < n {
        let in_degree = |j: usize| (0..n).filter(|&i| !placed[i] && edges[i].contains(&j)).count();
        let next = (0..n)
            .find(|&j| !placed[j] && in_degree(j) == 0)
            .or_else(|| (0..n).find(|&j| !placed[j] && !feedthrough[j]));
        match next {
            Some(j) => {
                placed[j] = true;
                order.push(j);
            }
            None => {
                let remaining: Vec<&str> = (0..n).filter(|&j| !placed[j]).map(|j| names[j].as_str()).collect();
                return Err(Error::System {
                    file: system.file.display().to_string(),
                    line: None,
                    message: format!(
                        "algebraic loop: the connections between {} form a cycle of direct feedthrough, which Gauss-Seidel cannot order (use Jacobi, or break the loop)",
                        remaining.join(", ")
                    ),
                });
            }
        }
    }
    Ok(order)
}
