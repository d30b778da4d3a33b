//! Intervention: fault injection from a JSON scenario in libcosim's shape, applied at exact
//! tick times.
//!
//! ```json
//! { "description": "tachometer 2 dies", "defaults": { "model": "sensors", "action": "override" },
//!   "events": [ { "time": 1.5, "variable": "fault_tach_2", "value": "zero" },
//!               { "time": 3.0, "variable": "fault_tach_2", "action": "reset" } ],
//!   "end": 4.0 }
//! ```
//! An event may instead happen when a condition first holds: `"when": "arm.theta_2 > 0.3"`
//! (an output, then `<`, `<=`, `>`, `>=`, `==` or `!=`, then a number, true/false or an
//! item name), checked at every tick from its `time` on (default: the start); it happens once.
//!
//! `override` replaces a value, `bias` adds to it, `reset` removes the modification. On an input
//! the modification acts on what the FMU is given (connected or not); on an output, on what the
//! other FMUs and the observers see; on a parameter, `override` and `bias` set it once. A value
//! is a number, true/false, or the name of an item of the variable's enumeration.

use crate::loading::{Causality, Value, VarInfo, VarType, Variability};
use crate::system::ParameterValue;
use crate::wiring::{get_one, is_exact, parameter_value, set_one, ExactModifier, Modifier, Network};
use crate::Error;
use serde::Deserialize;
use std::path::Path;

/// An event's value: a number (a whole one kept exact, for Int64 and UInt64), or text: an
/// enumeration item's name, a String's value, a Binary's hex bytes (resolved against the FMU).
#[derive(Clone, Debug, PartialEq)]
pub enum EventValue {
    Number(f64),
    Integer(i128),
    Item(String),
}

impl EventValue {
    pub fn as_parameter(&self) -> ParameterValue {
        match self {
            EventValue::Number(x) => ParameterValue::Real(*x),
            EventValue::Integer(i) => ParameterValue::Integer(*i),
            EventValue::Item(text) => ParameterValue::Enumeration(text.clone()),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    Override(EventValue),
    Bias(f64),
    Reset,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// When it happens; with `when`, the earliest time it may (`None`: from the start).
    pub time: Option<f64>,
    /// A condition: the event happens at the first tick (from `time` on) where it holds.
    pub when: Option<String>,
    pub model: String,
    pub variable: String,
    pub action: Action,
    /// Position in the file (1-based), for messages.
    pub index: usize,
}

impl Event {
    /// When it happens, for messages: "t = 1.5 s", "when arm.theta_2 > 0.3 (from t = 1 s)".
    pub fn trigger(&self) -> String {
        match (&self.when, self.time) {
            (None, Some(t)) => format!("t = {t} s"),
            (Some(c), Some(t)) => format!("when {c} (from t = {t} s)"),
            (Some(c), None) => format!("when {c}"),
            (None, None) => "at the start".into(),
        }
    }
}

#[derive(Clone, Debug, Default)]
pub struct Scenario {
    pub file: String,
    pub events: Vec<Event>,
    pub end: Option<f64>,
}

#[derive(Deserialize, Default)]
struct Defaults {
    model: Option<String>,
    variable: Option<String>,
    action: Option<String>,
}

#[derive(Deserialize)]
struct EventJson {
    time: Option<f64>,
    when: Option<String>,
    model: Option<String>,
    variable: Option<String>,
    action: Option<String>,
    value: Option<serde_json::Value>,
}

#[derive(Deserialize)]
struct FileJson {
    #[serde(default)]
    defaults: Defaults,
    events: Vec<EventJson>,
    end: Option<f64>,
}

impl Scenario {
    pub fn read(path: &Path) -> Result<Scenario, Error> {
        let metadata = std::fs::metadata(path).map_err(Error::io("opening", path))?;
        if !metadata.is_file() {
            return Err(Error::Scenario {
                file: path.display().to_string(),
                message: "is not a regular file (a directory, a FIFO or a device)".into(),
            });
        }
        let text = std::fs::read_to_string(path).map_err(Error::io("reading", path))?;
        Self::parse(&text, &path.display().to_string())
    }

    pub fn parse(text: &str, file: &str) -> Result<Scenario, Error> {
        let bad = |message: String| Error::Scenario { file: file.to_string(), message };
        let json: FileJson = serde_json::from_str(text).map_err(|e| bad(format!("line {}: {e}", e.line())))?;
        let mut events = Vec::new();
        for (i, e) in json.events.into_iter().enumerate() {
            let index = i + 1;
            let field = |own: Option<String>, default: &Option<String>, what: &str| {
                own.or_else(|| default.clone()).ok_or_else(|| bad(format!("event {index} has no {what} (and defaults give none)")))
            };
            let model = field(e.model, &json.defaults.model, "model")?;
            let variable = field(e.variable, &json.defaults.variable, "variable")?;
            let action = field(e.action, &json.defaults.action, "action")?;
            match (e.time, &e.when) {
                (Some(t), _) if !t.is_finite() => return Err(bad(format!("event {index}: time {t} is not finite"))),
                (None, None) => return Err(bad(format!("event {index} has neither a time nor a condition (\"when\")"))),
                _ => {}
            }
            let value = || -> Result<EventValue, Error> {
                match &e.value {
                    Some(serde_json::Value::Number(n)) => match (n.as_i64(), n.as_u64(), n.as_f64()) {
                        (Some(i), _, _) => Ok(EventValue::Integer(i as i128)),
                        (_, Some(u), _) => Ok(EventValue::Integer(u as i128)),
                        (_, _, Some(x)) => Ok(EventValue::Number(x)),
                        _ => Err(bad(format!("event {index}: value {n} is not a number"))),
                    },
                    Some(serde_json::Value::Bool(b)) => Ok(EventValue::Integer(*b as i128)),
                    Some(serde_json::Value::String(item)) => Ok(EventValue::Item(item.clone())),
                    Some(other) => Err(bad(format!("event {index}: value {other} is neither a number, true/false nor an item name"))),
                    None => Err(bad(format!("event {index}: action \"{action}\" needs a value"))),
                }
            };
            let action = match action.as_str() {
                "override" => Action::Override(value()?),
                "bias" => match value()? {
                    EventValue::Number(b) => Action::Bias(b),
                    EventValue::Integer(b) => Action::Bias(b as f64),
                    EventValue::Item(item) => return Err(bad(format!("event {index}: a bias needs a number, not \"{item}\""))),
                },
                "reset" => Action::Reset,
                other => return Err(bad(format!("event {index}: action \"{other}\" is not override, bias or reset"))),
            };
            events.push(Event { time: e.time, when: e.when, model, variable, action, index });
        }
        Ok(Scenario { end: json.end, ..Scenario::from_events(file, events) })
    }

    /// A scenario of these events, put in time order (a condition's earliest time; none: the
    /// start); events at one time keep their order.
    pub fn from_events(file: &str, mut events: Vec<Event>) -> Scenario {
        events.sort_by(|a, b| a.time.unwrap_or(f64::NEG_INFINITY).total_cmp(&b.time.unwrap_or(f64::NEG_INFINITY)));
        Scenario { file: file.to_string(), events, end: None }
    }

    /// This scenario and another's events (such as an input table's), in time order; an event
    /// keeps its index in its own file, which messages name.
    pub fn merged(self, other: Scenario) -> Scenario {
        let file = format!("{} and {}", self.file, other.file);
        let end = self.end.or(other.end);
        let mut events = self.events;
        events.extend(other.events);
        Scenario { end, ..Scenario::from_events(&file, events) }
    }
}

/// Where a resolved event acts: values `index..index + count` of a port, or a parameter (its
/// description boxed: it is ten times the other targets' size).
enum Target {
    Input { port: usize, index: usize, count: usize },
    Output { port: usize, index: usize, count: usize },
    ExactInput { port: usize, index: usize, count: usize },
    ExactOutput { port: usize, index: usize, count: usize },
    Parameter { var: Box<VarInfo> },
}

/// What a resolved event does.
enum Change {
    Number(Modifier),
    Exact(ExactModifier),
}

/// A scenario event resolved against the network.
struct Resolved {
    tick: u64,
    node: usize,
    target: Target,
    change: Change,
    /// For a parameter: bias (add to the current value) rather than override.
    bias: bool,
    when: Option<Condition>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Comparison {
    Less,
    LessOrEqual,
    Greater,
    GreaterOrEqual,
    Equal,
    NotEqual,
}

/// `instance.output OP value`, resolved to the output's slot: what a scenario's `when` and a
/// campaign's condition test, on what the other components see of the output.
#[derive(Clone, Debug)]
pub struct Condition {
    pub text: String,
    slot: usize,
    comparison: Comparison,
    value: f64,
}

impl Condition {
    /// Resolve `text` against the network (publishing the output if nobody reads it yet).
    pub fn parse(text: &str, network: &mut Network) -> Result<Condition, String> {
        const OPERATORS: [(&str, Comparison); 6] = [
            ("<=", Comparison::LessOrEqual),
            (">=", Comparison::GreaterOrEqual),
            ("==", Comparison::Equal),
            ("!=", Comparison::NotEqual),
            ("<", Comparison::Less),
            (">", Comparison::Greater),
        ];
        let bad = |why: String| format!("condition \"{text}\": {why}");
        let (at, op, comparison) = OPERATORS
            .iter()
            .filter_map(|(op, c)| text.find(op).map(|at| (at, *op, *c)))
            .min_by_key(|(at, op, _)| (*at, std::cmp::Reverse(op.len())))
            .ok_or_else(|| bad("no comparison (<, <=, >, >=, == or !=)".into()))?;
        let (name, value) = (text[..at].trim(), text[at + op.len()..].trim());
        let (node, variable) = network
            .split(name)
            .ok_or_else(|| bad(format!("\"{name}\" is not instance.variable of this system ({})", network.names.join(", "))))?;
        let target = network.target(node, &variable).map_err(&bad)?;
        let var = &target.var;
        if var.causality != Causality::Output || is_exact(var.ty) || var.ty == VarType::Other || target.count != 1 {
            return Err(bad(format!("{name} must be one output of a type a number holds (it is a {} {})", var.causality, var.type_name)));
        }
        let info = network.nodes[node].instance.info.clone();
        let value = parameter_value(var, &info, &ParameterValue::parse_cli(value)).map_err(&bad)?;
        let value = value.number().ok_or_else(|| bad(format!("{} is not a number", value.text())))?;
        let slot = network.publish(node, &target.var.clone(), target.total) + target.first;
        network.read_between_rows(slot);
        Ok(Condition { text: text.to_string(), slot, comparison, value })
    }

    #[inline]
    pub fn holds(&self, network: &Network) -> bool {
        let x = network.values[self.slot];
        match self.comparison {
            Comparison::Less => x < self.value,
            Comparison::LessOrEqual => x <= self.value,
            Comparison::Greater => x > self.value,
            Comparison::GreaterOrEqual => x >= self.value,
            Comparison::Equal => x == self.value,
            Comparison::NotEqual => x != self.value,
        }
    }
}

/// A scenario resolved against a system: events sorted by tick, the next one to reach, the
/// conditional events reached and waiting for their condition, and when the first took effect.
#[derive(Default)]
pub struct Manipulator {
    events: Vec<Resolved>,
    next: usize,
    armed: Vec<usize>,
    first_applied: Option<u64>,
}

impl Manipulator {
    /// Resolve every event to a tick of the grid `start + k·step` and to the ports it changes
    /// (adding unconnected inputs and unpublished outputs to the network as needed). An event
    /// on a whole array changes every element; on `y[2]`, that one.
    pub fn new(scenario: &Scenario, network: &mut Network, start: f64, step: f64) -> Result<Manipulator, Error> {
        let mut events = Vec::new();
        for e in &scenario.events {
            let bad =
                |m: String| Error::Scenario { file: scenario.file.clone(), message: format!("event {} ({}): {m}", e.index, e.trigger()) };
            let node = network
                .index(&e.model)
                .ok_or_else(|| bad(format!("instance \"{}\" is not in the system (instances: {})", e.model, network.names.join(", "))))?;
            let target = network.target(node, &e.variable).map_err(&bad)?;
            let v = &target.var;
            let tick = grid_tick(e.time.unwrap_or(start), start, step)
                .ok_or_else(|| bad(format!("the time is not on the communication grid (start {start} s, step {step} s)")))?;
            if v.ty == VarType::Other {
                return Err(bad(format!("{}.{} has type {}, which cannot be modified", e.model, e.variable, v.type_name)));
            }
            let info = network.nodes[node].instance.info.clone();
            let exact = is_exact(v.ty);
            let change = match &e.action {
                Action::Override(value) => {
                    let value =
                        parameter_value(v, &info, &value.as_parameter()).map_err(|m| bad(format!("{}.{}: {m}", e.model, e.variable)))?;
                    match (exact, value.number()) {
                        (false, Some(x)) => Change::Number(Modifier::Override(x)),
                        _ => Change::Exact(ExactModifier::Override(value)),
                    }
                }
                Action::Bias(_) if matches!(v.ty, VarType::String | VarType::Binary | VarType::Boolean | VarType::Enumeration) => {
                    return Err(bad(format!("a bias applies to numbers; {}.{} is {}", e.model, e.variable, v.type_name)))
                }
                Action::Bias(b) if exact => Change::Exact(ExactModifier::Bias(*b)),
                Action::Bias(b) => Change::Number(Modifier::Bias(*b)),
                Action::Reset if exact => Change::Exact(ExactModifier::None),
                Action::Reset => Change::Number(Modifier::None),
            };
            let (first, count) = (target.first, target.count);
            let n = &mut network.nodes[node];
            let target = match v.causality {
                Causality::Input if exact => {
                    let port = n.exact_port(v.ty);
                    Target::ExactInput { port, index: n.exact_ports[port].input(v.vr, target.total) + first, count }
                }
                Causality::Input => {
                    let port = n.number_port(v.ty);
                    Target::Input { port, index: n.ports[port].input(v.vr, target.total) + first, count }
                }
                Causality::Output => {
                    network.publish(node, v, target.total);
                    let n = &network.nodes[node];
                    if exact {
                        let port = n.exact_ports.iter().position(|p| p.ty == Some(v.ty)).unwrap_or(0);
                        Target::ExactOutput { port, index: n.exact_ports[port].output(v.vr).unwrap_or(0) + first, count }
                    } else {
                        let port = n.ports.iter().position(|p| p.ty == Some(v.ty)).unwrap_or(0);
                        Target::Output { port, index: n.ports[port].output(v.vr).unwrap_or(0) + first, count }
                    }
                }
                other if matches!(e.action, Action::Reset) => {
                    return Err(bad(format!("reset applies to inputs and outputs; {} is a {other}", e.variable)))
                }
                _ if v.is_array() => return Err(bad(format!("{} is an array parameter, which a scenario cannot set", e.variable))),
                // Events apply after initialization, where FMI lets only tunable ones change:
                // said here, not by the FMU at the event's tick with the run half done.
                _ if v.variability != Variability::Tunable => {
                    return Err(bad(format!(
                        "{}.{} is a {} {}, which cannot change during a run (set it before the run: `set` or the system's bindings)",
                        e.model,
                        e.variable,
                        v.variability.as_str(),
                        v.causality
                    )))
                }
                _ => Target::Parameter { var: Box::new(v.clone()) },
            };
            let when = e.when.as_deref().map(|text| Condition::parse(text, network)).transpose().map_err(&bad)?;
            events.push(Resolved { tick, node, target, change, bias: matches!(e.action, Action::Bias(_)), when });
        }
        Ok(Manipulator { events, next: 0, armed: Vec::new(), first_applied: None })
    }

    /// Whether events remain (a cheap check before `apply` on every tick).
    #[inline]
    pub fn pending(&self) -> bool {
        self.next < self.events.len() || !self.armed.is_empty()
    }

    /// Apply the events of tick `tick`, and the conditional events whose condition now holds.
    pub fn apply(&mut self, tick: u64, network: &mut Network) -> Result<(), Error> {
        while let Some(e) = self.events.get(self.next).filter(|e| e.tick == tick) {
            if e.when.is_some() {
                self.armed.push(self.next);
            } else {
                change(e, network)?;
                self.first_applied.get_or_insert(tick);
            }
            self.next += 1;
        }
        let mut i = 0;
        while i < self.armed.len() {
            let e = &self.events[self.armed[i]];
            if e.when.as_ref().is_some_and(|c| c.holds(network)) {
                change(e, network)?;
                self.armed.remove(i);
                self.first_applied.get_or_insert(tick);
            } else {
                i += 1;
            }
        }
        Ok(())
    }

    /// Go on from tick `tick` of a run whose earlier ticks were run without this scenario (a
    /// fork): its conditional events from before are armed; a timed one there is an error.
    pub fn seek(&mut self, tick: u64) -> Result<(), String> {
        while let Some(e) = self.events.get(self.next).filter(|e| e.tick < tick) {
            if e.when.is_none() {
                return Err(format!("an event at tick {} is before the fork's tick {tick}", e.tick));
            }
            self.armed.push(self.next);
            self.next += 1;
        }
        Ok(())
    }

    /// The first tick at which an event took effect in this run.
    pub fn first_applied(&self) -> Option<u64> {
        self.first_applied
    }

    /// Back to the first event (a new run).
    pub fn rewind(&mut self) {
        self.next = 0;
        self.armed.clear();
        self.first_applied = None;
    }
}

/// The tick of `time` on the grid `start + k·step` (within 1e-6 of a step), if it is on it.
pub fn grid_tick(time: f64, start: f64, step: f64) -> Option<u64> {
    let k = (time - start) / step;
    let tick = k.round();
    (tick >= 0.0 && (k - tick).abs() <= 1e-6).then_some(tick as u64)
}

/// Make event `e`'s change.
fn change(e: &Resolved, network: &mut Network) -> Result<(), Error> {
    let node = &mut network.nodes[e.node];
    match (&e.target, &e.change) {
        (&Target::Input { port, index, count }, Change::Number(m)) => node.ports[port].set_modifiers(index, count, m),
        (&Target::ExactInput { port, index, count }, Change::Exact(m)) => node.exact_ports[port].set_modifiers(index, count, m),
        (&Target::Output { port, index, count }, Change::Number(m)) => {
            let p = &mut node.ports[port];
            for i in index..index + count {
                p.out_mods[i] = *m;
                network.values[p.out_slots[i]] = m.apply(p.out_buf[i]);
            }
        }
        (&Target::ExactOutput { port, index, count }, Change::Exact(m)) => {
            let p = &mut node.exact_ports[port];
            for i in index..index + count {
                p.out_mods[i] = m.clone();
                m.apply_to(&p.out_buf[i], &mut network.exact[p.out_slots[i]]);
            }
        }
        (Target::Parameter { var }, change) => {
            let value = match change {
                Change::Number(m) if e.bias => match get_one(&mut node.instance, var)? {
                    Value::Number(x) => Value::Number(m.apply(x)),
                    other => other,
                },
                Change::Number(m) => Value::Number(m.apply(0.0)),
                Change::Exact(m) => {
                    let current = get_one(&mut node.instance, var)?;
                    let mut out = Value::Number(0.0);
                    m.apply_to(&current, &mut out);
                    out
                }
            };
            set_one(&mut node.instance, var, &value)?;
        }
        _ => unreachable!("a change is resolved for its target's kind"),
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_fill_events_and_events_are_sorted() {
        let s = Scenario::parse(
            r#"{"defaults": {"model": "s", "action": "override"},
                "events": [{"time": 2, "variable": "b", "action": "reset"},
                           {"time": 1.5, "variable": "a", "value": 0},
                           {"time": 1.5, "model": "m", "variable": "f", "action": "bias", "value": true}], "end": 4}"#,
            "x.json",
        )
        .unwrap();
        assert_eq!(s.events.len(), 3);
        assert_eq!((s.events[0].model.as_str(), &s.events[0].action), ("s", &Action::Override(EventValue::Integer(0))));
        assert_eq!((s.events[1].model.as_str(), &s.events[1].action), ("m", &Action::Bias(1.0)));
        assert_eq!(s.events[2].action, Action::Reset);
        assert_eq!(s.end, Some(4.0));
        // A condition instead of a time: from the start, or from a time on; first in order.
        let s = Scenario::parse(
            r#"{"events": [{"time": 1, "model": "m", "variable": "a", "action": "reset"},
                           {"when": "p.x > 2", "model": "m", "variable": "b", "action": "reset"}]}"#,
            "x.json",
        )
        .unwrap();
        assert_eq!((s.events[0].time, s.events[0].when.as_deref()), (None, Some("p.x > 2")));
        assert_eq!((s.events[0].trigger(), s.events[1].trigger()), ("when p.x > 2".to_string(), "t = 1 s".to_string()));
    }

    #[test]
    fn bad_scenarios_say_which_event_and_why() {
        let cases = [
            (r#"{"events": [{"time": 1, "variable": "a", "action": "override", "value": 1}]}"#, "event 1 has no model"),
            (r#"{"events": [{"time": 1, "model": "m", "variable": "a", "action": "zap", "value": 1}]}"#, "\"zap\" is not override"),
            (r#"{"events": [{"time": 1, "model": "m", "variable": "a", "action": "bias"}]}"#, "needs a value"),
            (r#"{"events": [{"time": 1, "model": "m", "variable": "a", "action": "bias", "value": "zero"}]}"#, "a bias needs a number"),
            (r#"{"events": [{"model": "m", "variable": "a", "action": "reset"}]}"#, "event 1 has neither a time nor a condition"),
            ("{\"events\": [\n{\"time\": }]}", "x.json: line 2"),
        ];
        for (text, message) in cases {
            let err = Scenario::parse(text, "x.json").unwrap_err().to_string();
            assert!(err.contains(message), "{err}");
        }
    }
}
