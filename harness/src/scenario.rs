//! Fault injection: a JSON scenario in libcosim's shape, applied at exact tick times.
//!
//! ```json
//! { "description": "tachometer 2 dies", "defaults": { "model": "sensors", "action": "override" },
//!   "events": [ { "time": 1.5, "variable": "tach2", "value": 0.0 },
//!               { "time": 3.0, "variable": "tach2", "action": "reset" } ],
//!   "end": 4.0 }
//! ```
//! `override` replaces a value, `bias` adds to it, `reset` removes the modification. On an input
//! the modification acts on what the FMU is given (connected or not); on an output, on what the
//! other FMUs and the observers see; on a parameter, `override` and `bias` set it once.

use crate::Error;
use serde::Deserialize;
use std::path::Path;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Action {
    Override(f64),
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
        let text = std::fs::read_to_string(path).map_err(|e| Error::Scenario { file: path.display().to_string(), message: e.to_string() })?;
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
            let value = || -> Result<f64, Error> {
                match &e.value {
                    Some(serde_json::Value::Number(n)) => n.as_f64().ok_or_else(|| bad(format!("event {index}: value {n} is not a number"))),
                    Some(serde_json::Value::Bool(b)) => Ok(*b as i32 as f64),
                    Some(other) => Err(bad(format!("event {index}: value {other} is neither a number nor true/false"))),
                    None => Err(bad(format!("event {index}: action \"{action}\" needs a value"))),
                }
            };
            let action = match action.as_str() {
                "override" => Action::Override(value()?),
                "bias" => Action::Bias(value()?),
                "reset" => Action::Reset,
                other => return Err(bad(format!("event {index}: action \"{other}\" is not override, bias or reset"))),
            };
            events.push(Event { time: e.time, model, variable, action, index });
        }
        events.sort_by(|a, b| a.time.total_cmp(&b.time));
        Ok(Scenario { file: file.to_string(), events, end: json.end })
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
        assert_eq!((s.events[0].model.as_str(), s.events[0].action), ("s", Action::Override(0.0)));
        assert_eq!((s.events[1].model.as_str(), s.events[1].action), ("m", Action::Bias(1.0)));
        assert_eq!(s.events[2].action, Action::Reset);
        assert_eq!(s.end, Some(4.0));
    }

    #[test]
    fn bad_scenarios_say_which_event_and_why() {
        let cases = [
            (r#"{"events": [{"time": 1, "variable": "a", "action": "override", "value": 1}]}"#, "event 1 has no model"),
            (r#"{"events": [{"time": 1, "model": "m", "variable": "a", "action": "zap", "value": 1}]}"#, "\"zap\" is not override"),
            (r#"{"events": [{"time": 1, "model": "m", "variable": "a", "action": "bias"}]}"#, "needs a value"),
            ("{\"events\": [\n{\"time\": }]}", "x.json: line 2"),
        ];
        for (text, message) in cases {
            let err = Scenario::parse(text, "x.json").unwrap_err().to_string();
            assert!(err.contains(message), "{err}");
        }
    }
}
