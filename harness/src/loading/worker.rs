//! The worker side of an isolated instance: the `harness-worker` binary loads one FMU in its
//! own process and serves the master's calls over the [`Channel`] it was given as file
//! descriptor 3. Its log records go to stderr, one per line, which the master reads.
//!
//! The protocol, shared with the master's [`super::isolated`]: a request is an op byte and its
//! fields; a reply is `0` and the results, or `1` and a [`RemoteError`].

use super::channel::{Channel, Malformed, Overflow, Reader, Side, Writer};
use super::local::Local;
use super::{Fmu, SavedState, StepEnd, Value, VarType};
use crate::Error;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::PathBuf;

/// Request op bytes: the hot calls have their own, the rest are a postcard [`Call`].
pub(crate) mod op {
    pub const CALL: u8 = 0;
    pub const GET_NUMBERS: u8 = 1;
    pub const SET_NUMBERS: u8 = 2;
    pub const STEP: u8 = 3;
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
    /// Free the instance and end the process.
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

/// Log records as lines on stderr: `LEVEL<TAB>target<TAB>message`, a newline in the message
/// written as U+001F (the master turns it back).
struct PipeLog;

impl log::Log for PipeLog {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }

    fn log(&self, record: &log::Record) {
        let line = format!("{}\t{}\t{}\n", record.level(), record.target(), record.args().to_string().replace('\n', "\u{1f}"));
        let _ = std::io::stderr().lock().write_all(line.as_bytes());
    }

    fn flush(&self) {}
}

/// The worker's state: its instance, once there is one, and buffers reused from call to call
/// (no allocation per step).
struct Server {
    channel: Channel,
    local: Option<Local>,
    request: Vec<u8>,
    reply: Vec<u8>,
    vrs: Vec<u32>,
    numbers: Vec<f64>,
}

/// The worker's main: 0 when the master freed the instance.
pub fn main() -> i32 {
    // SAFETY: prctl with these arguments only sets a flag of this process: die with the parent.
    unsafe { libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL) };
    // The parent may have died before that: then this process belongs to someone else.
    let parent: Option<i32> = std::env::var("HARNESS_PARENT").ok().and_then(|p| p.parse().ok());
    // SAFETY: getppid has no preconditions.
    if parent.is_some_and(|p| p != unsafe { libc::getppid() }) {
        return 1;
    }
    // Ctrl-C is for the master, which stops the run at a step boundary and then frees us.
    // SAFETY: setting a signal's disposition to ignore.
    unsafe { libc::signal(libc::SIGINT, libc::SIG_IGN) };
    static PIPE_LOG: PipeLog = PipeLog;
    let _ = log::set_logger(&PIPE_LOG);
    log::set_max_level(log::LevelFilter::Trace);
    let channel = match Channel::open(CHANNEL_FD) {
        Ok(c) => c,
        Err(e) => {
            eprintln!(
                "harness-worker: cannot map the channel (file descriptor {CHANNEL_FD}): {e}; it is started by the harness, not by hand"
            );
            return 2;
        }
    };
    let mut server = Server { channel, local: None, request: Vec::new(), reply: Vec::new(), vrs: Vec::new(), numbers: Vec::new() };
    loop {
        while !server.channel.wait(Side::Worker, None) {}
        let (len, last) = server.serve();
        server.channel.post(Side::Worker, len);
        if last {
            drop(server.local.take());
            return 0;
        }
    }
}

impl Server {
    /// Serve the request in the channel, writing the reply in its place: the reply's length
    /// and whether this was the last request.
    fn serve(&mut self) -> (usize, bool) {
        let message = self.channel.message();
        self.request.clear();
        self.request.extend_from_slice(message);
        self.reply.clear();
        let mut free = false;
        let outcome = self.dispatch(&mut free);
        let mut w = Writer::new(self.channel.data());
        let written = match &outcome {
            Ok(()) => w.u8(0).and_then(|_| w.bytes(&self.reply)),
            Err(e) => w.u8(1).and_then(|_| w.value(e)),
        };
        if written.is_err() {
            let mut w = Writer::new(self.channel.data());
            let _ = w.u8(1).and_then(|_| w.value(&RemoteError::from(Overflow)));
            return (w.len(), free);
        }
        (w.len(), free)
    }

    fn dispatch(&mut self, free: &mut bool) -> Result<(), RemoteError> {
        let Server { local, request, reply, vrs, numbers, .. } = self;
        let malformed = |_: Malformed| RemoteError::Other("a malformed request".into());
        let fmu = |e: Error| RemoteError::from(&e);
        let mut r = Reader::new(request);
        let op = r.u8().map_err(malformed)?;
        if op == op::CALL {
            let call: Call = r.value().map_err(malformed)?;
            let answer = call_one(local, call, free).map_err(fmu)?;
            reply.extend(postcard::to_allocvec(&answer).map_err(|e| RemoteError::Other(e.to_string()))?);
            return Ok(());
        }
        let local = local.as_mut().ok_or_else(|| RemoteError::Other("the worker has no instance yet".into()))?;
        match op {
            op::GET_NUMBERS => {
                let ty = var_type(r.u8().map_err(malformed)?)?;
                r.u32s(vrs).map_err(malformed)?;
                numbers.resize(r.u32().map_err(malformed)? as usize, 0.0);
                local.get_numbers(ty, vrs, numbers).map_err(fmu)?;
                reply.extend_from_slice(&(numbers.len() as u32).to_le_bytes());
                numbers.iter().for_each(|x| reply.extend_from_slice(&x.to_le_bytes()));
            }
            op::SET_NUMBERS => {
                let ty = var_type(r.u8().map_err(malformed)?)?;
                r.u32s(vrs).map_err(malformed)?;
                r.f64s(numbers).map_err(malformed)?;
                local.set_numbers(ty, vrs, numbers).map_err(fmu)?;
            }
            op::STEP => {
                let (time, step) = (r.f64().map_err(malformed)?, r.f64().map_err(malformed)?);
                match local.do_step(time, step).map_err(fmu)? {
                    StepEnd::Done => reply.push(0),
                    StepEnd::Terminate { at } => {
                        reply.push(1);
                        reply.extend_from_slice(&at.to_le_bytes());
                    }
                }
            }
            other => return Err(RemoteError::Other(format!("unknown request {other}"))),
        }
        Ok(())
    }
}

/// A call off the hot path.
fn call_one(slot: &mut Option<Local>, call: Call, free: &mut bool) -> Result<Answer, Error> {
    if let Call::Instantiate { fmu, dir, name, max_unpacked } = call {
        let loaded = Fmu::load_into(&fmu, &dir, max_unpacked)?;
        *slot = Some(Local::instantiate(&loaded, &name)?);
        return Ok(Answer::Done);
    }
    let Some(local) = slot.as_mut() else { return Err(Error::Settings("the worker has no instance yet".into())) };
    Ok(match call {
        Call::Instantiate { .. } => unreachable!("handled above"),
        Call::EnterInitializationMode { start, stop, tolerance } => {
            local.enter_initialization_mode(start, stop, tolerance).map(|_| Answer::Done)?
        }
        Call::ExitInitializationMode => local.exit_initialization_mode().map(|_| Answer::Done)?,
        Call::Terminate => local.terminate().map(|_| Answer::Done)?,
        Call::Reset => local.reset().map(|_| Answer::Done)?,
        Call::GetValues { ty, vrs, n } => {
            let mut out = vec![Value::default(); n];
            local.get_values(ty, &vrs, &mut out)?;
            Answer::Values(out)
        }
        Call::SetValues { ty, vrs, values } => local.set_values(ty, &vrs, &values).map(|_| Answer::Done)?,
        Call::GetState => Answer::State(local.get_state()?.0),
        Call::SetState(id) => local.set_state(&SavedState(id)).map(|_| Answer::Done)?,
        Call::FreeState(id) => local.free_state(SavedState(id)).map(|_| Answer::Done)?,
        Call::SerializeState(id) => Answer::Bytes(local.serialize_state(&SavedState(id))?),
        Call::DeserializeState(bytes) => Answer::State(local.deserialize_state(&bytes)?.0),
        Call::Free => {
            *free = true;
            Answer::Done
        }
    })
}

fn var_type(byte: u8) -> Result<VarType, RemoteError> {
    VarType::ALL.get(byte as usize).copied().ok_or_else(|| RemoteError::Other(format!("unknown variable type {byte}")))
}

impl From<Overflow> for RemoteError {
    fn from(_: Overflow) -> RemoteError {
        RemoteError::Other("the message is larger than the channel (64 MiB)".into())
    }
}
