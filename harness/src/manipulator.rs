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

use crate::loading::{Causality, VarType};
use crate::wiring::{get_one, set_one, type_index, Modifier, Network};
use crate::Error;
use serde::Deserialize;
use std::path::Path;

/// An event's value: a number, or an enumeration item's name (resolved against the FMU).
#[derive(Clone, Debug, PartialEq)]
pub enum EventValue {
    Number(f64),
    Item(String),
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
                    Some(serde_json::Value::Number(n)) => {
                        n.as_f64().map(EventValue::Number).ok_or_else(|| bad(format!("event {index}: value {n} is not a number")))
                    }
                    Some(serde_json::Value::Bool(b)) => Ok(EventValue::Number(*b as i32 as f64)),
                    Some(serde_json::Value::String(item)) => Ok(EventValue::Item(item.clone())),
                    Some(other) => Err(bad(format!("event {index}: value {other} is neither a number, true/false nor an item name"))),
                    None => Err(bad(format!("event {index}: action \"{action}\" needs a value"))),
                }
            };
            let action = match action.as_str() {
                "override" => Action::Override(value()?),
                "bias" => match value()? {
                    EventValue::Number(b) => Action::Bias(b),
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

/// Where a resolved event acts.
enum Target {
    Input { ty: usize, index: usize },
    Output { ty: usize, index: usize },
    Parameter { vr: u32, ty: VarType },
}

/// A scenario event resolved against the network.
struct Resolved {
    tick: u64,
    node: usize,
    target: Target,
    modifier: Modifier,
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
    /// (adding unconnected inputs and unpublished outputs to the network as needed).
    pub fn new(scenario: &Scenario, network: &mut Network, start: f64, step: f64) -> Result<Manipulator, Error> {
        let mut events = Vec::new();
        for e in &scenario.events {
            let bad =
                |m: String| Error::Scenario { file: scenario.file.clone(), message: format!("event {} (t = {} s): {m}", e.index, e.time) };
            let node = network
                .index(&e.model)
                .ok_or_else(|| bad(format!("instance \"{}\" is not in the system (instances: {})", e.model, network.names.join(", "))))?;
            let v = network.variable(node, &e.variable).ok_or_else(|| bad(format!("{} has no variable \"{}\"", e.model, e.variable)))?;
            let k = (e.time - start) / step;
            let tick = k.round();
            if tick < 0.0 || (k - tick).abs() > 1e-6 {
                return Err(bad(format!("the time is not on the communication grid (start {start} s, step {step} s)")));
            }
            let ty = type_index(v.ty)
                .ok_or_else(|| bad(format!("{}.{} has type {}, which cannot be modified", e.model, e.variable, v.type_name)))?;
            let number = |value: &EventValue| -> Result<f64, Error> {
                match value {
                    EventValue::Number(x) => Ok(*x),
                    EventValue::Item(item) => {
                        let info = network.nodes[node].instance.fmu.info.clone();
                        let en = info
                            .enumeration(&v)
                            .ok_or_else(|| bad(format!("{}.{} is not an enumeration: \"{item}\" names nothing", e.model, e.variable)))?;
                        en.value_of(item)
                            .map(|x| x as f64)
                            .ok_or_else(|| bad(format!("\"{item}\" is not an item of {} ({})", en.name, en.listing())))
                    }
                }
            };
            let (modifier, bias) = match &e.action {
                Action::Override(value) => (Modifier::Override(number(value)?), false),
                Action::Bias(b) => (Modifier::Bias(*b), true),
                Action::Reset => (Modifier::None, false),
            };
            let target = match v.causality {
                Causality::Input => Target::Input { ty, index: network.nodes[node].ports[ty].input(v.vr) },
                Causality::Output => {
                    network.output_slot(node, ty, v.vr);
                    let index = network.nodes[node].ports[ty].out_vrs.iter().position(|x| *x == v.vr).unwrap_or(0);
                    Target::Output { ty, index }
                }
                other if matches!(e.action, Action::Reset) => {
                    return Err(bad(format!("reset applies to inputs and outputs; {} is a {other}", e.variable)))
                }
                _ => Target::Parameter { vr: v.vr, ty: v.ty },
            };
            events.push(Resolved { tick: tick as u64, node, target, modifier, bias });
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
            match e.target {
                Target::Input { ty, index } => node.ports[ty].in_mods[index] = e.modifier,
                Target::Output { ty, index } => {
                    let p = &mut node.ports[ty];
                    p.out_mods[index] = e.modifier;
                    network.values[p.out_slots[index]] = e.modifier.apply(p.out_buf[index]);
                }
                Target::Parameter { vr, ty } => {
                    let value = if e.bias { e.modifier.apply(get_one(&mut node.instance, vr, ty)?) } else { e.modifier.apply(0.0) };
                    set_one(&mut node.instance, vr, ty, value)?;
                }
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
        assert_eq!((s.events[0].model.as_str(), &s.events[0].action), ("s", &Action::Override(EventValue::Number(0.0))));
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
