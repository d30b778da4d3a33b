//! The protocol between the master's [`super::isolated`] and a worker ([`super::worker`]) over
//! their [`super::channel`].
//!
//! A request is a count and that many calls, each an [`Op`] byte, the member instance it is for
//! (u32) and its fields, served in order (the channel's progress word says which); a reply is
//! `0` and each call's results one after another, or `1`, the index of the call that failed and
//! a [`RemoteError`]. The hot calls (get/set numbers, a step) are raw little-endian fields; the
//! rest is a postcard [`Call`] and its [`Answer`]. So the master can send the sets and steps of
//! every member with the call that needs an answer: a group steps in one round trip.

use super::channel::Overflow;
use super::description::VarType;
use super::values::Value;
use crate::Error;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// What a call in a request is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub(crate) enum Op {
    /// A postcard [`Call`].
    Call = 0,
    /// Type byte, value references, count: the numbers back.
    GetNumbers = 1,
    /// Type byte, value references, numbers.
    SetNumbers = 2,
    /// Time and step size: how the step ended back.
    Step = 3,
}

impl Op {
    pub(crate) fn from_byte(byte: u8) -> Result<Op, RemoteError> {
        [Op::Call, Op::GetNumbers, Op::SetNumbers, Op::Step]
            .get(byte as usize)
            .copied()
            .ok_or_else(|| RemoteError::Other(format!("unknown request {byte}")))
    }
}

/// The file descriptor the channel arrives on.
pub(crate) const CHANNEL_FD: i32 = 3;

/// The calls off the hot path.
#[derive(Debug, Serialize, Deserialize)]
pub(crate) enum Call {
    /// Unpack `fmu` into `dir` (the master's, which it removes), load it, instantiate.
    Instantiate {
        fmu: PathBuf,
        dir: PathBuf,
        name: String,
        max_unpacked: u64,
    },
    EnterInitializationMode {
        start: f64,
        stop: Option<f64>,
        tolerance: Option<f64>,
    },
    ExitInitializationMode,
    Terminate,
    Reset,
    GetValues {
        ty: VarType,
        vrs: Vec<u32>,
        n: usize,
    },
    SetValues {
        ty: VarType,
        vrs: Vec<u32>,
        values: Vec<Value>,
    },
    GetState,
    SetState(u64),
    FreeState(u64),
    SerializeState(u64),
    DeserializeState(Vec<u8>),
    /// Free the member's instance (the process ends once every member's is freed).
    Free,
}

/// What a [`Call`] gives back.
#[derive(Debug, Serialize, Deserialize)]
pub(crate) enum Answer {
    Done,
    Values(Vec<Value>),
    State(u64),
    Bytes(Vec<u8>),
}

/// An error of the worker, as it crosses to the master.
#[derive(Debug, Serialize, Deserialize)]
pub(crate) enum RemoteError {
    Fmu { instance: String, function: String, status: String, log: Vec<String> },
    Unsupported { instance: String, what: String },
    Load { path: PathBuf, message: String },
    Description { file: String, message: String },
    Other(String),
}

impl From<&Error> for RemoteError {
    fn from(e: &Error) -> RemoteError {
        match e {
            Error::Fmu { instance, function, status, log, .. } => {
                RemoteError::Fmu { instance: instance.clone(), function: function.clone(), status: status.clone(), log: log.clone() }
            }
            Error::Unsupported { instance, what } => RemoteError::Unsupported { instance: instance.clone(), what: what.clone() },
            Error::Load { path, message } => RemoteError::Load { path: path.clone(), message: message.clone() },
            Error::Description { file, message } => RemoteError::Description { file: file.clone(), message: message.clone() },
            other => RemoteError::Other(other.to_string()),
        }
    }
}

impl From<RemoteError> for Error {
    fn from(e: RemoteError) -> Error {
        match e {
            RemoteError::Fmu { instance, function, status, log } => Error::Fmu { instance, function, status, time: None, log },
            RemoteError::Unsupported { instance, what } => Error::Unsupported { instance, what },
            RemoteError::Load { path, message } => Error::Load { path, message },
            RemoteError::Description { file, message } => Error::Description { file, message },
            RemoteError::Other(message) => Error::Settings(message),
        }
    }
}

/// A variable type from its byte in a request (its place in `VarType::ALL`).
pub(crate) fn var_type(byte: u8) -> Result<VarType, RemoteError> {
    VarType::ALL.get(byte as usize).copied().ok_or_else(|| RemoteError::Other(format!("unknown variable type {byte}")))
}

impl From<Overflow> for RemoteError {
    fn from(_: Overflow) -> RemoteError {
        RemoteError::Other("the message is larger than the channel (64 MiB)".into())
    }
}
