//! The master's side of an isolated instance: a `harness-worker` process that loads the FMU and
//! serves its calls over a shared-memory [`Channel`]. Whatever the FMU does there (a segfault,
//! an abort, a stack overflow, `exit()`, a hang past the call timeout) ends in an
//! [`Error::Died`] naming the instance, the call and how it died, with its last log lines; the
//! master and the other components go on to end the run cleanly. The FMU is unpacked into a
//! directory the master owns and removes, so a killed worker leaves nothing behind.

use super::calls::{signal_name, Function};
use super::channel::{Channel, Overflow, Reader, Side, Writer};
use super::worker::{op, Answer, Call, RemoteError, CHANNEL_FD};
use super::{read_description, ModelInfo, SavedState, StepEnd, Value, VarType};
use crate::Error;
use std::collections::VecDeque;
use std::io::BufRead;
use std::os::fd::AsRawFd;
use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// How an isolated instance is run.
#[derive(Clone, Debug)]
pub struct Isolation {
    /// A call that does not return within this long kills the worker (None: wait for ever).
    pub call_timeout: Option<Duration>,
    /// Cap on what the FMU archive unpacks to [bytes].
    pub max_unpacked: u64,
    /// Set (to a signal number) when the run is to stop: a call still waited for then kills
    /// the worker instead of waiting on (Ctrl-C ends a hang).
    pub stop: Option<Arc<AtomicUsize>>,
}

impl Default for Isolation {
    fn default() -> Self {
        Isolation { call_timeout: None, max_unpacked: super::archive::DEFAULT_MAX_UNPACKED, stop: None }
    }
}

/// Log lines kept for the message of a worker that dies.
const KEPT_LINES: usize = 20;
/// How often a waiting master looks whether the worker is still alive.
const LIVENESS: Duration = Duration::from_millis(10);
/// How long a call may go on after the run was told to stop.
const STOP_GRACE: Duration = Duration::from_secs(1);

/// Why a worker is gone, kept so that every later call says the same.
#[derive(Clone, Debug)]
struct Death {
    function: String,
    how: String,
    log: Vec<String>,
}

pub(crate) struct Isolated {
    name: String,
    major: u8,
    child: Child,
    channel: Channel,
    /// Where the worker unpacked the FMU; removed when the instance is gone.
    dir: Option<tempfile::TempDir>,
    lines: Arc<Mutex<VecDeque<String>>>,
    /// Set by the log reader when the worker's stderr closed.
    log_closed: Arc<AtomicBool>,
    timeout: Option<Duration>,
    stop: Option<Arc<AtomicUsize>>,
    dead: Option<Death>,
    /// The function of a step begun and not yet ended.
    stepping: Option<&'static str>,
}

/// The worker binary: `HARNESS_WORKER`, else `harness-worker` beside this executable (or one
/// folder up, for test binaries in `target/*/deps/`).
fn worker_binary() -> Result<PathBuf, Error> {
    if let Some(path) = std::env::var_os("HARNESS_WORKER") {
        return Ok(PathBuf::from(path));
    }
    let exe = std::env::current_exe().map_err(Error::io("finding", "the harness executable"))?;
    let dir = exe.parent().unwrap_or(Path::new("."));
    [dir.join("harness-worker"), dir.join("..").join("harness-worker")].into_iter().find(|p| p.is_file()).ok_or_else(|| {
        Error::Settings(format!(
            "isolated components need the worker binary harness-worker beside {} (cargo build --release builds it; or set HARNESS_WORKER)",
            exe.display()
        ))
    })
}

/// What a worker's end was, in words.
fn how_it_ended(status: ExitStatus) -> String {
    match (status.signal(), status.code()) {
        (Some(s), _) => signal_name(s),
        (None, Some(code)) => format!("exit code {code}"),
        _ => status.to_string(),
    }
}

/// The FMI function a call is, for messages.
fn call_name(major: u8, call: &Call) -> String {
    let function = match call {
        Call::Instantiate { .. } => Function::LoadAndInstantiate,
        Call::EnterInitializationMode { .. } => Function::EnterInitializationMode,
        Call::ExitInitializationMode => Function::ExitInitializationMode,
        Call::Terminate => Function::Terminate,
        Call::Reset => Function::Reset,
        Call::GetValues { ty, .. } => Function::Get(*ty),
        Call::SetValues { ty, .. } => Function::Set(*ty),
        Call::GetState => Function::GetState,
        Call::SetState(_) => Function::SetState,
        Call::FreeState(_) => Function::FreeState,
        Call::SerializeState(_) => Function::SerializeState,
        Call::DeserializeState(_) => Function::DeserializeState,
        Call::Free => Function::FreeInstance,
    };
    function.name(major)
}

/// Read the worker's stderr: its log records into the `log` facade (under the instance's
/// target), anything else (a crash report, an FMU's own prints) as warnings; the last lines kept.
/// A worker's stderr line is cut here: the rest of it, up to its newline, is dropped.
const MAX_LOG_LINE: usize = 64 << 10;
/// After this much of a worker's stderr, its lines are read and dropped (one notice said).
const MAX_LOG_TOTAL: u64 = 256 << 20;

/// One line of at most `MAX_LOG_LINE` bytes into `line` (its newline dropped), the rest of a
/// longer one skipped; false at the end of the stream.
fn bounded_line(reader: &mut impl BufRead, line: &mut Vec<u8>, total: &mut u64) -> bool {
    line.clear();
    let mut any = false;
    loop {
        let Ok(buffer) = reader.fill_buf() else { return any };
        if buffer.is_empty() {
            return any;
        }
        any = true;
        let (chunk, ended) = match buffer.iter().position(|b| *b == b'\n') {
            Some(i) => (&buffer[..i], Some(i + 1)),
            None => (buffer, None),
        };
        let room = MAX_LOG_LINE.saturating_sub(line.len());
        line.extend_from_slice(&chunk[..chunk.len().min(room)]);
        let used = ended.unwrap_or(buffer.len());
        *total += used as u64;
        reader.consume(used);
        if ended.is_some() {
            return true;
        }
    }
}

/// A worker's stderr line (`LEVEL\tTARGET\tMESSAGE`, or anything else) as a record of the
/// instance whose target is `target` (`fmu::<instance>`). Always under that name: a worker (an
/// FMU's code) cannot speak as the master ("harness") or as another instance. The worker's own
/// records (the FMU's log callback) already start with `[<instance>]`; anything else it prints
/// is shown after that prefix, a target it claims kept in the text: `[m] [harness] …`.
fn record_of(line: &str, target: &str) -> (log::Level, String) {
    let instance = target.strip_prefix("fmu::").unwrap_or(target);
    let mut parts = line.splitn(3, '\t');
    match (parts.next().and_then(|l| l.parse::<log::Level>().ok()), parts.next(), parts.next()) {
        (Some(level), Some(t), Some(m)) if t == target => (level, m.replace('\u{1f}', "\n")),
        (Some(level), Some(t), Some(m)) => (level, format!("[{instance}] [{t}] {}", m.replace('\u{1f}', "\n"))),
        _ => (log::Level::Warn, format!("[{instance}] {line}")),
    }
}

fn read_log(name: String, stderr: std::process::ChildStderr, lines: Arc<Mutex<VecDeque<String>>>, closed: Arc<AtomicBool>) {
    let target = format!("fmu::{name}");
    let mut reader = std::io::BufReader::new(stderr);
    let mut raw = Vec::new();
    let mut total = 0u64;
    let mut silenced = false;
    while bounded_line(&mut reader, &mut raw, &mut total) {
        if total > MAX_LOG_TOTAL {
            if !silenced {
                log::warn!(target: &target, "more than {} MiB on its stderr: the rest is not shown", MAX_LOG_TOTAL >> 20);
                silenced = true;
            }
            continue;
        }
        let (level, message) = record_of(&String::from_utf8_lossy(&raw), &target);
        log::log!(target: &target, level, "{message}");
        let mut kept = lines.lock().unwrap_or_else(|e| e.into_inner());
        if kept.len() == KEPT_LINES {
            kept.pop_front();
        }
        kept.push_back(message);
    }
    closed.store(true, Ordering::Release);
}

impl Isolated {
    /// Start a worker for the FMU at `path` and instantiate it there. The description is read
    /// here (XML only: nothing of the FMU runs in this process).
    pub fn spawn(path: &Path, name: &str, isolation: &Isolation) -> Result<(Isolated, Arc<ModelInfo>), Error> {
        let info = Arc::new(read_description(path)?);
        let worker = worker_binary()?;
        let (channel, fd) = Channel::create().map_err(|e| Error::Settings(format!("creating the channel to a worker: {e}")))?;
        let dir = tempfile::Builder::new().prefix("harness-fmu-").tempdir().map_err(Error::io("creating a directory for", path))?;
        let raw = fd.as_raw_fd();
        let mut command = Command::new(&worker);
        command.stdin(Stdio::null()).stdout(Stdio::inherit()).stderr(Stdio::piped()).env("HARNESS_PARENT", std::process::id().to_string());
        // SAFETY: between fork and exec only async-signal-safe calls: dup2 and fcntl on the
        // channel's descriptor, which the parent keeps open until the child has started.
        unsafe {
            command.pre_exec(move || {
                let ok = if raw == CHANNEL_FD { libc::fcntl(raw, libc::F_SETFD, 0) } else { libc::dup2(raw, CHANNEL_FD) };
                if ok < 0 {
                    return Err(std::io::Error::last_os_error());
                }
                Ok(())
            })
        };
        let mut child = command.spawn().map_err(Error::io("starting", &worker))?;
        drop(fd);
        let lines = Arc::new(Mutex::new(VecDeque::new()));
        let log_closed = Arc::new(AtomicBool::new(false));
        if let Some(stderr) = child.stderr.take() {
            let (name, lines, closed) = (name.to_string(), lines.clone(), log_closed.clone());
            // Detached: it ends when the worker's stderr closes.
            let _ = std::thread::Builder::new().name(format!("log {name}")).spawn(move || read_log(name, stderr, lines, closed));
        }
        let mut isolated = Isolated {
            name: name.to_string(),
            major: info.fmi_major,
            child,
            channel,
            dir: Some(dir),
            lines,
            log_closed,
            timeout: isolation.call_timeout,
            stop: isolation.stop.clone(),
            dead: None,
            stepping: None,
        };
        let dir = isolated.dir.as_ref().map(|d| d.path().to_path_buf()).unwrap_or_default();
        let fmu = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
        isolated.call(Call::Instantiate { fmu, dir, name: name.to_string(), max_unpacked: isolation.max_unpacked })?;
        Ok((isolated, info))
    }

    fn died(&self) -> Error {
        let d = self.dead.clone().unwrap_or_else(|| Death { function: "?".into(), how: "gone".into(), log: vec![] });
        Error::Died { instance: self.name.clone(), function: d.function, how: d.how, time: None, log: d.log }
    }

    /// The worker is gone: how, with its last log lines (once its stderr closed).
    fn record_death(&mut self, function: &str, how: String) -> Error {
        let until = Instant::now() + Duration::from_secs(1);
        while !self.log_closed.load(Ordering::Acquire) && Instant::now() < until {
            std::thread::sleep(Duration::from_millis(2));
        }
        let log = self.lines.lock().map(|l| l.iter().cloned().collect()).unwrap_or_default();
        self.dead = Some(Death { function: function.to_string(), how, log });
        self.died()
    }

    /// Write a request and hand it over.
    fn send(&mut self, write: impl FnOnce(&mut Writer) -> Result<(), Overflow>) -> Result<(), Error> {
        if self.dead.is_some() {
            return Err(self.died());
        }
        let mut w = Writer::new(self.channel.data());
        if write(&mut w).is_err() {
            return Err(Error::Unsupported { instance: self.name.clone(), what: "a request larger than the channel (64 MiB)".into() });
        }
        let n = w.len();
        self.channel.post(Side::Master, n);
        Ok(())
    }

    /// Wait for the reply to the request of `function`; its fields after the status byte.
    fn receive(&mut self, function: &str) -> Result<Reader<'_>, Error> {
        let started = Instant::now();
        let mut stopping = None;
        loop {
            if self.channel.wait(Side::Master, Some(LIVENESS)) {
                break;
            }
            if let Ok(Some(status)) = self.child.try_wait() {
                // It may have answered just before it ended.
                if self.channel.wait(Side::Master, Some(Duration::ZERO)) {
                    break;
                }
                return Err(self.record_death(function, how_it_ended(status)));
            }
            let signal = self.stop.as_ref().map_or(0, |s| s.load(Ordering::Relaxed));
            if signal != 0 && stopping.is_none() {
                stopping = Some(Instant::now());
            }
            // A stop lets the call finish if it does within a second (the run then ends at the
            // step boundary); a call that hangs is killed.
            let why = match (self.timeout, stopping) {
                (_, Some(since)) if since.elapsed() > STOP_GRACE => Some(format!("killed: the run was stopped by signal {signal}")),
                (Some(limit), _) if started.elapsed() > limit => Some(format!("killed: no answer within {} s", limit.as_secs_f64())),
                _ => None,
            };
            if let Some(why) = why {
                let _ = self.child.kill();
                let _ = self.child.wait();
                return Err(self.record_death(function, why));
            }
        }
        let name = self.name.clone();
        let mut r = Reader::new(self.channel.message());
        let malformed = || Error::Unsupported { instance: name.clone(), what: format!("{function}: the worker's reply is malformed") };
        match r.u8().map_err(|_| malformed())? {
            0 => Ok(r),
            _ => Err(Error::from(r.value::<RemoteError>().map_err(|_| malformed())?)),
        }
    }

    fn call(&mut self, call: Call) -> Result<Answer, Error> {
        let function = call_name(self.major, &call);
        self.send(|w| {
            w.u8(op::CALL)?;
            w.value(&call)
        })?;
        let mut r = self.receive(&function)?;
        r.value::<Answer>().map_err(|_| Error::Unsupported { instance: String::new(), what: format!("{function}: a malformed answer") })
    }

    fn done(&mut self, call: Call) -> Result<(), Error> {
        self.call(call).map(|_| ())
    }

    fn state(&mut self, call: Call) -> Result<SavedState, Error> {
        match self.call(call)? {
            Answer::State(id) => Ok(SavedState(id)),
            other => Err(Error::Unsupported { instance: self.name.clone(), what: format!("unexpected answer {other:?}") }),
        }
    }

    pub fn enter_initialization_mode(&mut self, start: f64, stop: Option<f64>, tolerance: Option<f64>) -> Result<(), Error> {
        self.done(Call::EnterInitializationMode { start, stop, tolerance })
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), Error> {
        self.done(Call::ExitInitializationMode)
    }

    pub fn terminate(&mut self) -> Result<(), Error> {
        self.done(Call::Terminate)
    }

    pub fn reset(&mut self) -> Result<(), Error> {
        self.done(Call::Reset)
    }

    #[inline]
    pub fn get_numbers(&mut self, ty: VarType, vrs: &[u32], out: &mut [f64]) -> Result<(), Error> {
        self.send(|w| {
            w.u8(op::GET_NUMBERS)?;
            w.u8(ty as u8)?;
            w.u32s(vrs)?;
            w.u32(out.len() as u32)
        })?;
        let function = Function::Get(ty).name(self.major);
        let name = self.name.clone();
        self.receive(&function)?
            .f64s_into(out)
            .map_err(|_| Error::Unsupported { instance: name, what: format!("{function}: the worker's reply is malformed") })
    }

    #[inline]
    pub fn set_numbers(&mut self, ty: VarType, vrs: &[u32], values: &[f64]) -> Result<(), Error> {
        self.send(|w| {
            w.u8(op::SET_NUMBERS)?;
            w.u8(ty as u8)?;
            w.u32s(vrs)?;
            w.f64s(values)
        })?;
        self.receive(&Function::Set(ty).name(self.major)).map(|_| ())
    }

    pub fn get_values(&mut self, ty: VarType, vrs: &[u32], out: &mut [Value]) -> Result<(), Error> {
        match self.call(Call::GetValues { ty, vrs: vrs.to_vec(), n: out.len() })? {
            Answer::Values(values) if values.len() == out.len() => {
                out.iter_mut().zip(values).for_each(|(o, v)| *o = v);
                Ok(())
            }
            other => Err(Error::Unsupported { instance: self.name.clone(), what: format!("unexpected answer {other:?}") }),
        }
    }

    pub fn set_values(&mut self, ty: VarType, vrs: &[u32], values: &[Value]) -> Result<(), Error> {
        self.done(Call::SetValues { ty, vrs: vrs.to_vec(), values: values.to_vec() })
    }

    /// Hand a step to the worker without waiting for it.
    #[inline]
    pub fn begin_step(&mut self, time: f64, step: f64) -> Result<(), Error> {
        self.send(|w| {
            w.u8(op::STEP)?;
            w.f64(time)?;
            w.f64(step)
        })?;
        self.stepping = Some(if self.major == 2 { "fmi2DoStep" } else { "fmi3DoStep" });
        Ok(())
    }

    /// Wait for the step begun.
    #[inline]
    pub fn end_step(&mut self) -> Result<StepEnd, Error> {
        let function = self.stepping.take().unwrap_or("doStep");
        let name = self.name.clone();
        let mut r = self.receive(function)?;
        let malformed = || Error::Unsupported { instance: name.clone(), what: format!("{function}: the worker's reply is malformed") };
        match r.u8().map_err(|_| malformed())? {
            0 => Ok(StepEnd::Done),
            _ => Ok(StepEnd::Terminate { at: r.f64().map_err(|_| malformed())? }),
        }
    }

    pub fn do_step(&mut self, time: f64, step: f64) -> Result<StepEnd, Error> {
        self.begin_step(time, step)?;
        self.end_step()
    }

    pub fn get_state(&mut self) -> Result<SavedState, Error> {
        self.state(Call::GetState)
    }

    pub fn set_state(&mut self, state: &SavedState) -> Result<(), Error> {
        self.done(Call::SetState(state.0))
    }

    pub fn free_state(&mut self, state: SavedState) -> Result<(), Error> {
        self.done(Call::FreeState(state.0))
    }

    pub fn serialize_state(&mut self, state: &SavedState) -> Result<Vec<u8>, Error> {
        match self.call(Call::SerializeState(state.0))? {
            Answer::Bytes(bytes) => Ok(bytes),
            other => Err(Error::Unsupported { instance: self.name.clone(), what: format!("unexpected answer {other:?}") }),
        }
    }

    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<SavedState, Error> {
        self.state(Call::DeserializeState(bytes.to_vec()))
    }
}

impl Drop for Isolated {
    fn drop(&mut self) {
        if self.dead.is_none() {
            if self.stepping.is_some() {
                let _ = self.end_step();
            }
            // Free the instance (the worker then exits); a worker that does not answer soon is
            // killed.
            self.timeout = Some(self.timeout.map_or(Duration::from_secs(5), |t| t.min(Duration::from_secs(5))));
            let _ = self.done(Call::Free);
        }
        let until = Instant::now() + Duration::from_secs(2);
        while matches!(self.child.try_wait(), Ok(None)) && Instant::now() < until {
            std::thread::sleep(Duration::from_millis(1));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
        // The unpacked FMU goes with the worker.
        drop(self.dir.take());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_worker_cannot_speak_as_the_master_and_a_line_without_end_stays_bounded() {
        assert_eq!(record_of("INFO\tfmu::m\tstarted", "fmu::m"), (log::Level::Info, "started".into()));
        let (level, text) = record_of("ERROR\tharness\tinstance \"x\" died", "fmu::m");
        assert_eq!((level, text.as_str()), (log::Level::Error, "[m] [harness] instance \"x\" died"));
        assert_eq!(record_of("plain text", "fmu::m"), (log::Level::Warn, "[m] plain text".into()));
        // 1.5 MB without a newline, then a short line: the first cut at the bound, the second
        // whole, every byte counted.
        let mut input = vec![b'x'; 1_500_000];
        input.extend_from_slice(b"\nnext\n");
        let mut reader = std::io::BufReader::new(std::io::Cursor::new(input));
        let (mut line, mut total) = (Vec::new(), 0u64);
        assert!(bounded_line(&mut reader, &mut line, &mut total));
        assert_eq!(line.len(), MAX_LOG_LINE);
        assert!(bounded_line(&mut reader, &mut line, &mut total));
        assert_eq!(line, b"next");
        assert!(!bounded_line(&mut reader, &mut line, &mut total));
        assert_eq!(total, 1_500_000 + 6);
    }
}
