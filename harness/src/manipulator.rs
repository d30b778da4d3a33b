//! Intervention: fault injection from a JSON scenario in libcosim's shape, applied at exact
//! tick times.
//!
//! ```json
//! { "description": "tachometer 2 dies", "defaults": { "model": "sensors", "action": "override" },
//!   "events": [ { "time": 1.5, "variable": "fault_tach_2", "value": "zero" },
//!               { "time": 3.0, "variable": "fault_tach_2", "action": "reset" } ],
//!   "end": 4.0 }
//! ```
//! `override` replaces a value, `bias` adds to it, `reset` removes the modification. On an input
//! the modification acts on what the FMU is given (connected or not); on an output, on what the
//! other FMUs and the observers see; on a parameter, `override` and `bias` set it once. A value
//! is a number, true/false, or the name of an item of the variable's enumeration.

use crate::loading::{Causality, Value, VarInfo, VarType};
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
    fn as_parameter(&self) -> ParameterValue {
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
    pub time: f64,
    pub model: String,
    pub variable: String,
    pub action: Action,
    /// Position in the file (1-based), for messages.
    pub index: usize,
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
    time: f64,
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
            if !e.time.is_finite() {
                return Err(bad(format!("event {index}: time {} is not finite", e.time)));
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
            events.push(Event { time: e.time, model, variable, action, index });
        }
        events.sort_by(|a, b| a.time.total_cmp(&b.time));
        Ok(Scenario { file: file.to_string(), events, end: json.end })
    }
}

/// Where a resolved event acts: values `index..index + count` of a port, or a parameter.
enum Target {
    Input { port: usize, index: usize, count: usize },
    Output { port: usize, index: usize, count: usize },
    ExactInput { port: usize, index: usize, count: usize },
    ExactOutput { port: usize, index: usize, count: usize },
    Parameter { var: VarInfo },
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
}

/// A scenario resolved against a system: events sorted by tick, the next one to apply.
#[derive(Default)]
pub struct Manipulator {
    events: Vec<Resolved>,
    next: usize,
}

impl Manipulator {
    /// Resolve every event to a tick of the grid `start + k·step` and to the ports it changes
    /// (adding unconnected inputs and unpublished outputs to the network as needed). An event
    /// on a whole array changes every element; on `y[2]`, that one.
    pub fn new(scenario: &Scenario, network: &mut Network, start: f64, step: f64) -> Result<Manipulator, Error> {
        let mut events = Vec::new();
        for e in &scenario.events {
            let bad =
                |m: String| Error::Scenario { file: scenario.file.clone(), message: format!("event {} (t = {} s): {m}", e.index, e.time) };
            let node = network
                .index(&e.model)
                .ok_or_else(|| bad(format!("instance \"{}\" is not in the system (instances: {})", e.model, network.names.join(", "))))?;
            let target = network.target(node, &e.variable).map_err(&bad)?;
            let v = &target.var;
            let k = (e.time - start) / step;
            let tick = k.round();
            if tick < 0.0 || (k - tick).abs() > 1e-6 {
                return Err(bad(format!("the time is not on the communication grid (start {start} s, step {step} s)")));
            }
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
                _ => Target::Parameter { var: v.clone() },
            };
            events.push(Resolved { tick: tick as u64, node, target, change, bias: matches!(e.action, Action::Bias(_)) });
        }
        Ok(Manipulator { events, next: 0 })
    }

    /// Whether events remain (a cheap check before `apply` on every tick).
    #[inline]
    pub fn pending(&self) -> bool {
        self.next < self.events.len()
    }

    /// Apply the events of tick `tick`.
    pub fn apply(&mut self, tick: u64, network: &mut Network) -> Result<(), Error> {
        while let Some(e) = self.events.get(self.next).filter(|e| e.tick == tick) {
            let node = &mut network.nodes[e.node];
            match (&e.target, &e.change) {
                (&Target::Input { port, index, count }, Change::Number(m)) => node.ports[port].in_mods[index..index + count].fill(*m),
                (&Target::ExactInput { port, index, count }, Change::Exact(m)) => {
                    node.exact_ports[port].in_mods[index..index + count].fill(m.clone())
                }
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
            self.next += 1;
        }
        Ok(())
    }

    /// Back to the first event (a new run).
    pub fn rewind(&mut self) {
        self.next = 0;
    }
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
    }

    #[test]
    fn bad_scenarios_say_which_event_and_why() {
        let cases = [
            (r#"{"events": [{"time": 1, "variable": "a", "action": "override", "value": 1}]}"#, "event 1 has no model"),
            (r#"{"events": [{"time": 1, "model": "m", "variable": "a", "action": "zap", "value": 1}]}"#, "\"zap\" is not override"),
            (r#"{"events": [{"time": 1, "model": "m", "variable": "a", "action": "bias"}]}"#, "needs a value"),
            (r#"{"events": [{"time": 1, "model": "m", "variable": "a", "action": "bias", "value": "zero"}]}"#, "a bias needs a number"),
            ("{\"events\": [\n{\"time\": }]}", "x.json: line 2"),
        ];
        for (text, message) in cases {
            let err = Scenario::parse(text, "x.json").unwrap_err().to_string();
            assert!(err.contains(message), "{err}");
        }
    }
}
