//! The worker side of isolated instances: the `harness-worker` binary loads FMUs in its own
//! process (one, or a group of them) and serves the master's calls over the [`Channel`] it was
//! given as file descriptor 3. Its log records go to stderr, one per line, which the master
//! reads.
//!
//! The protocol it speaks with the master's [`super::isolated`] is [`super::protocol`].

use super::channel::{Channel, Malformed, Overflow, Reader, Side, Writer};
use super::fmu::Fmu;
use super::local::Local;
use super::protocol::{var_type, Answer, Call, Op, RemoteError, CHANNEL_FD};
use super::values::{SavedState, StepEnd, Value};
use crate::Error;
use std::io::Write;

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

/// The worker's state: its instances (by member index; `None` before it is made and once
/// freed), and buffers reused from call to call (no allocation per step).
struct Server {
    channel: Channel,
    members: Vec<Option<Local>>,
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
    let mut server = Server { channel, members: Vec::new(), request: Vec::new(), reply: Vec::new(), vrs: Vec::new(), numbers: Vec::new() };
    loop {
        while !server.channel.wait(Side::Worker, None) {}
        let (len, last) = server.serve();
        server.channel.post(Side::Worker, len);
        if last {
            server.members.clear();
            return 0;
        }
    }
}

impl Server {
    /// Serve the request in the channel, writing the reply in its place: the reply's length
    /// and whether this was the last request (every member freed).
    fn serve(&mut self) -> (usize, bool) {
        let message = self.channel.message();
        self.request.clear();
        self.request.extend_from_slice(message);
        self.reply.clear();
        let mut free = false;
        let outcome = self.dispatch_all(&mut free);
        let last = free && self.members.iter().all(Option::is_none);
        let mut w = Writer::new(self.channel.data());
        let written = match &outcome {
            Ok(()) => w.u8(0).and_then(|_| w.bytes(&self.reply)),
            Err((part, e)) => w.u8(1).and_then(|_| w.u32(*part)).and_then(|_| w.value(e)),
        };
        let len = w.len();
        if written.is_err() {
            let part = outcome.err().map_or(0, |(part, _)| part);
            let mut w = Writer::new(self.channel.data());
            let _ = w.u8(1).and_then(|_| w.u32(part)).and_then(|_| w.value(&RemoteError::from(Overflow)));
            return (w.len(), last);
        }
        (len, last)
    }

    /// Every call of the request, in order; the first that fails ends it (its index kept).
    fn dispatch_all(&mut self, free: &mut bool) -> Result<(), (u32, RemoteError)> {
        let request = std::mem::take(&mut self.request);
        let mut r = Reader::new(&request);
        let count = r.u32().map_err(|_| (0, RemoteError::Other("a malformed request".into())))?;
        let mut outcome = Ok(());
        for part in 0..count {
            self.channel.set_progress(part);
            if let Err(e) = self.dispatch(&mut r, free) {
                outcome = Err((part, e));
                break;
            }
        }
        self.request = request;
        outcome
    }

    fn dispatch(&mut self, r: &mut Reader<'_>, free: &mut bool) -> Result<(), RemoteError> {
        let Server { members, reply, vrs, numbers, .. } = self;
        let malformed = |_: Malformed| RemoteError::Other("a malformed request".into());
        let fmu = |e: Error| RemoteError::from(&e);
        let op = Op::from_byte(r.u8().map_err(malformed)?)?;
        let member = r.u32().map_err(malformed)? as usize;
        if op == Op::Call {
            let call: Call = r.value().map_err(malformed)?;
            if member >= members.len() {
                members.resize_with(member + 1, || None);
            }
            let answer = call_one(&mut members[member], call, free).map_err(fmu)?;
            reply.extend(postcard::to_allocvec(&answer).map_err(|e| RemoteError::Other(e.to_string()))?);
            return Ok(());
        }
        let local = members
            .get_mut(member)
            .and_then(Option::as_mut)
            .ok_or_else(|| RemoteError::Other(format!("the worker has no instance {member}")))?;
        match op {
            Op::GetNumbers => {
                let ty = var_type(r.u8().map_err(malformed)?)?;
                r.u32s(vrs).map_err(malformed)?;
                numbers.resize(r.u32().map_err(malformed)? as usize, 0.0);
                local.get_numbers(ty, vrs, numbers).map_err(fmu)?;
                reply.extend_from_slice(&(numbers.len() as u32).to_le_bytes());
                numbers.iter().for_each(|x| reply.extend_from_slice(&x.to_le_bytes()));
            }
            Op::SetNumbers => {
                let ty = var_type(r.u8().map_err(malformed)?)?;
                r.u32s(vrs).map_err(malformed)?;
                r.f64s(numbers).map_err(malformed)?;
                local.set_numbers(ty, vrs, numbers).map_err(fmu)?;
            }
            Op::Step => {
                let (time, step) = (r.f64().map_err(malformed)?, r.f64().map_err(malformed)?);
                match local.do_step(time, step).map_err(fmu)? {
                    StepEnd::Done => reply.push(0),
                    StepEnd::Terminate { at } => {
                        reply.push(1);
                        reply.extend_from_slice(&at.to_le_bytes());
                    }
                }
            }
            Op::Call => {}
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
    if let Call::Free = call {
        // This member's instance freed; the worker ends once every member's is.
        *free = true;
        *slot = None;
        return Ok(Answer::Done);
    }
    let Some(local) = slot.as_mut() else { return Err(Error::Settings("the worker has no instance yet".into())) };
    Ok(match call {
        // Both served above.
        Call::Instantiate { .. } | Call::Free => Answer::Done,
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
    })
}
