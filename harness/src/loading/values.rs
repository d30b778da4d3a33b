//! What an instance's calls take and give beside plain numbers, in either backend (in process
//! or isolated): values of any type, how a step ended, a saved FMU state. Apart from
//! `instance`, so that the backends do not import the instance that holds them.

use serde::{Deserialize, Serialize};

/// A value outside the f64 fast path: exact 64-bit integers, strings, binaries (and numbers,
/// where one API takes any type).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Value {
    Number(f64),
    Integer(i128),
    Text(String),
    Bytes(Vec<u8>),
}

impl Default for Value {
    fn default() -> Value {
        Value::Number(0.0)
    }
}

impl Value {
    /// The value as text, for messages.
    pub fn text(&self) -> String {
        match self {
            Value::Number(x) => x.to_string(),
            Value::Integer(i) => i.to_string(),
            Value::Text(t) => format!("{t:?}"),
            Value::Bytes(b) => format!("0x{}", b.iter().map(|x| format!("{x:02x}")).collect::<String>()),
        }
    }

    /// The value as a number, where it is one.
    pub fn number(&self) -> Option<f64> {
        match self {
            Value::Number(x) => Some(*x),
            Value::Integer(i) => Some(*i as f64),
            _ => None,
        }
    }
}

/// How a step ended: done, or done with the FMU asking to end the simulation at `at` (FMI 3.0
/// `terminateSimulation`, FMI 2.0 `fmi2Discard` with `fmi2Terminated`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum StepEnd {
    Done,
    Terminate { at: f64 },
}

/// An FMU state saved by `Instance::get_state`; give it back to `Instance::free_state`.
#[derive(Debug, PartialEq, Eq)]
pub struct SavedState(pub(crate) u64);
