//! The master's side of an isolated instance: a `harness-worker` process that loads the FMU and
//! serves its calls over a shared-memory [`Channel`]. Whatever the FMU does there (a segfault,
//! an abort, a stack overflow, `exit()`, a hang past the call timeout) ends in an
//! [`Error::Died`] naming the instance, the call and how it died, with its last log lines; the
//! master and the other components go on to end the run cleanly. The FMU is unpacked into a
//! directory the master owns and removes, so a killed worker leaves nothing behind.

use super::calls::{how_it_ended, Function};
use super::channel::{Channel, Overflow, Reader, Side, Writer};
use super::description::{ModelInfo, VarType};
use super::fmu::read_description;
use super::protocol::{Answer, Call, Op, RemoteError, CHANNEL_FD};
use super::values::{SavedState, StepEnd, Value};
use crate::Error;
use std::collections::VecDeque;
use std::io::BufRead;
use std::os::fd::AsRawFd;
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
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

/// Why a worker is gone, kept so that every later call of its members says the same.
#[derive(Clone, Debug)]
struct Death {
    /// The member whose call it was in.
    instance: String,
    function: String,
    how: String,
    log: Vec<String>,
}

/// What a call queued in a request gives back.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Reply {
    /// Nothing (a set).
    Nothing,
    /// How a step ended, kept for its member's `end_step`.
    Step,
    /// Numbers the member read after its last step, read again after this one (its
    /// `reads[i]`), kept for when it asks.
    Prefetch(usize),
    /// Read by the caller (the request's last call).
    Caller,
}

/// Numbers a member read after a step: which, and (once prefetched) their values.
#[derive(Clone, Debug, Default)]
struct Read {
    ty: u8,
    vrs: Vec<u32>,
    values: Vec<f64>,
    /// The values were read after the member's latest step and nothing was set since.
    fresh: bool,
}

/// An instance a worker hosts.
struct Member {
    name: String,
    major: u8,
    /// How its step in the last reply ended, for its `end_step`.
    step: Option<StepEnd>,
    /// What it read after its previous step, prefetched with the next (so that a member whose
    /// reads repeat, as a run's do, steps and is read in one round trip).
    reads: Vec<Read>,
    /// What it has read since its latest step (the next step's prefetch).
    read_now: Vec<Read>,
}

impl Member {
    /// Its prefetched values of these numbers, if fresh (each serves one read).
    fn prefetched(&mut self, ty: u8, vrs: &[u32], out: &mut [f64]) -> bool {
        match self.reads.iter_mut().find(|r| r.fresh && r.ty == ty && r.vrs == vrs && r.values.len() == out.len()) {
            Some(read) => {
                read.fresh = false;
                out.copy_from_slice(&read.values);
                true
            }
            None => false,
        }
    }

    /// Note a read for the next step's prefetch.
    fn note_read(&mut self, ty: u8, vrs: &[u32], n: usize) {
        if self.read_now.len() < 64 && !self.read_now.iter().any(|r| r.ty == ty && r.vrs == vrs) {
            self.read_now.push(Read { ty, vrs: vrs.to_vec(), values: vec![0.0; n], fresh: false });
        }
    }

    /// Anything set or called may change its outputs: no prefetched value holds.
    fn stale(&mut self) {
        self.reads.iter_mut().for_each(|r| r.fresh = false);
    }
}

/// A call in the request being written.
#[derive(Clone, Copy, Debug)]
struct Queued {
    member: u32,
    function: Function,
    reply: Reply,
}

/// One worker process and its channel, shared by the isolated instances it hosts (its
/// members: one, or a group). Sets and steps are queued in the channel's data area and go
/// with the next call that needs an answer (or [`Worker::post`]): one round trip serves every
/// member's step.
pub(crate) struct Worker {
    child: Child,
    channel: Channel,
    lines: Arc<Mutex<VecDeque<String>>>,
    /// Set by the log reader when the worker's stderr closed.
    log_closed: Arc<AtomicBool>,
    stop: Option<Arc<AtomicUsize>>,
    dead: Option<Death>,
    /// The instances it hosts, by member index.
    members: Vec<Member>,
    /// Their names, for the log reader.
    names: Arc<Mutex<Vec<String>>>,
    /// The calls written after the request's count, and their bytes.
    queued: Vec<Queued>,
    len: usize,
    /// The request was handed over and its reply not yet read.
    posted: bool,
}

/// Workers that isolated components share: at most `size`, each component dealt to the next
/// in turn (`--isolate=group`).
pub struct WorkerPool {
    size: usize,
    workers: Vec<Arc<Mutex<Worker>>>,
    dealt: usize,
}

impl WorkerPool {
    pub fn new(size: usize) -> WorkerPool {
        WorkerPool { size: size.max(1), workers: Vec::new(), dealt: 0 }
    }

    /// The worker the next component goes to (started when first needed).
    fn next(&mut self, isolation: &Isolation) -> Result<Arc<Mutex<Worker>>, Error> {
        let k = self.dealt % self.size;
        self.dealt += 1;
        if k == self.workers.len() {
            self.workers.push(Arc::new(Mutex::new(Worker::spawn(isolation)?)));
        }
        Ok(self.workers[k].clone())
    }

    /// Workers started so far.
    pub fn len(&self) -> usize {
        self.workers.len()
    }

    pub fn is_empty(&self) -> bool {
        self.workers.is_empty()
    }
}

/// An isolated instance: a member of a worker.
pub(crate) struct Isolated {
    name: String,
    major: u8,
    member: u32,
    worker: Arc<Mutex<Worker>>,
    /// Where the worker unpacked the FMU; removed when the instance is gone.
    dir: Option<tempfile::TempDir>,
    timeout: Option<Duration>,
    /// A step begun and not yet ended.
    stepping: bool,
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

/// The FMI function a call is, for messages.
fn call_function(call: &Call) -> Function {
    match call {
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
    }
}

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

/// A worker's stderr line (`LEVEL\tTARGET\tMESSAGE`, or anything else) as a record of one of
/// the worker's instances (`names`): its target (`fmu::<instance>`) and text. Always under one
/// of their names: a worker (an FMU's code) cannot speak as the master ("harness") or as an
/// instance of another worker. The worker's own records (the FMU's log callback) already start
/// with `[<instance>]`; anything else it prints is shown after its instances' names, a target it
/// claims kept in the text: `[m] [harness] …`.
fn record_of(line: &str, names: &[String]) -> (log::Level, String, String) {
    let own = |t: &str| t.strip_prefix("fmu::").is_some_and(|n| names.iter().any(|m| m == n));
    let who = names.join("+");
    let first = format!("fmu::{}", names.first().map_or("?", String::as_str));
    let mut parts = line.splitn(3, '\t');
    match (parts.next().and_then(|l| l.parse::<log::Level>().ok()), parts.next(), parts.next()) {
        (Some(level), Some(t), Some(m)) if own(t) => (level, t.to_string(), m.replace('\u{1f}', "\n")),
        (Some(level), Some(t), Some(m)) => (level, first, format!("[{who}] [{t}] {}", m.replace('\u{1f}', "\n"))),
        _ => (log::Level::Warn, first, format!("[{who}] {line}")),
    }
}

/// Read a worker's stderr: its log records into the `log` facade (under their instance's
/// target, see [`record_of`]), anything else (a crash report, an FMU's own prints) as
/// warnings; the last lines kept.
fn read_log(
    stderr: std::process::ChildStderr,
    names: Arc<Mutex<Vec<String>>>,
    lines: Arc<Mutex<VecDeque<String>>>,
    closed: Arc<AtomicBool>,
) {
    let mut reader = std::io::BufReader::new(stderr);
    let mut raw = Vec::new();
    let mut total = 0u64;
    let mut silenced = false;
    while bounded_line(&mut reader, &mut raw, &mut total) {
        let names = names.lock().map(|n| n.clone()).unwrap_or_default();
        if total > MAX_LOG_TOTAL {
            if !silenced {
                let target = format!("fmu::{}", names.first().map_or("?", String::as_str));
                log::warn!(target: &target, "more than {} MiB on its stderr: the rest is not shown", MAX_LOG_TOTAL >> 20);
                silenced = true;
            }
            continue;
        }
        let (level, target, message) = record_of(&String::from_utf8_lossy(&raw), &names);
        log::log!(target: &target, level, "{message}");
        let mut kept = lines.lock().unwrap_or_else(|e| e.into_inner());
        if kept.len() == KEPT_LINES {
            kept.pop_front();
        }
        kept.push_back(message);
    }
    closed.store(true, Ordering::Release);
}

/// The name of a queued call's member, and of the call.
fn describe(members: &[Member], q: &Queued) -> (String, String) {
    match members.get(q.member as usize) {
        Some(m) => (m.name.clone(), q.function.name(m.major)),
        None => ("?".into(), q.function.name(3)),
    }
}

/// The lock on a worker: a member that panicked while holding it left nothing half-done that
/// matters (the next request starts from the count).
fn lock(worker: &Mutex<Worker>) -> std::sync::MutexGuard<'_, Worker> {
    worker.lock().unwrap_or_else(|e| e.into_inner())
}

impl Worker {
    /// Start a worker process (no instance yet).
    fn spawn(isolation: &Isolation) -> Result<Worker, Error> {
        let worker = worker_binary()?;
        let (channel, fd) = Channel::create().map_err(|e| Error::Settings(format!("creating the channel to a worker: {e}")))?;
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
        let names = Arc::new(Mutex::new(Vec::new()));
        if let Some(stderr) = child.stderr.take() {
            let (names, lines, closed) = (names.clone(), lines.clone(), log_closed.clone());
            // Detached: it ends when the worker's stderr closes.
            let name = format!("log worker {}", child.id());
            let _ = std::thread::Builder::new().name(name).spawn(move || read_log(stderr, names, lines, closed));
        }
        Ok(Worker {
            child,
            channel,
            lines,
            log_closed,
            stop: isolation.stop.clone(),
            dead: None,
            members: Vec::new(),
            names,
            queued: Vec::new(),
            len: 0,
            posted: false,
        })
    }

    /// A new member's index.
    fn join(&mut self, name: &str, major: u8) -> u32 {
        self.members.push(Member { name: name.to_string(), major, step: None, reads: Vec::new(), read_now: Vec::new() });
        self.names.lock().unwrap_or_else(|e| e.into_inner()).push(name.to_string());
        (self.members.len() - 1) as u32
    }

    fn died(&self) -> Error {
        let d = self.dead.clone().unwrap_or_else(|| Death { instance: "?".into(), function: "?".into(), how: "gone".into(), log: vec![] });
        Error::Died { instance: d.instance, function: d.function, how: d.how, time: None, log: d.log }
    }

    /// The name of a queued call, and its member's.
    fn describe(&self, q: &Queued) -> (String, String) {
        describe(&self.members, q)
    }

    /// The worker is gone while serving the request: how, naming the call it was in (its
    /// progress word), with its last log lines (once its stderr closed).
    fn record_death(&mut self, how: String) -> Error {
        let until = Instant::now() + Duration::from_secs(1);
        while !self.log_closed.load(Ordering::Acquire) && Instant::now() < until {
            std::thread::sleep(Duration::from_millis(2));
        }
        let log = self.lines.lock().map(|l| l.iter().cloned().collect()).unwrap_or_default();
        let part = (self.channel.progress() as usize).min(self.queued.len().saturating_sub(1));
        let (instance, function) = self.queued.get(part).map(|q| self.describe(q)).unwrap_or_else(|| ("?".into(), "?".into()));
        self.dead = Some(Death { instance, function, how, log });
        self.queued.clear();
        self.len = 0;
        self.posted = false;
        self.died()
    }

    /// Queue a call for `member`: written after the calls before it, sent with the next call
    /// that needs an answer. A request that would not fit goes first.
    fn queue(
        &mut self,
        op: Op,
        member: u32,
        function: Function,
        reply: Reply,
        timeout: Option<Duration>,
        write: impl Fn(&mut Writer) -> Result<(), Overflow>,
    ) -> Result<(), Error> {
        if self.dead.is_some() {
            return Err(self.died());
        }
        if self.posted {
            self.collect(timeout)?;
        }
        for attempt in 0..2 {
            let mut w = Writer::new(&mut self.channel.data()[4 + self.len..]);
            let written = w.u8(op as u8).and_then(|_| w.u32(member)).and_then(|_| write(&mut w));
            let n = w.len();
            match written {
                Ok(()) => {
                    self.len += n;
                    self.queued.push(Queued { member, function, reply });
                    return Ok(());
                }
                Err(Overflow) if attempt == 0 && !self.queued.is_empty() => {
                    self.post();
                    self.collect(timeout)?;
                }
                Err(Overflow) => break,
            }
        }
        let name = self.members.get(member as usize).map(|m| m.name.clone()).unwrap_or_default();
        Err(Error::Unsupported { instance: name, what: "a request larger than the channel (64 MiB)".into() })
    }

    /// Hand the queued calls over (nothing if none, or already handed).
    fn post(&mut self) {
        if self.posted || self.queued.is_empty() || self.dead.is_some() {
            return;
        }
        let count = (self.queued.len() as u32).to_le_bytes();
        self.channel.data()[..4].copy_from_slice(&count);
        self.channel.post(Side::Master, 4 + self.len);
        self.posted = true;
    }

    /// Wait for the reply to the request handed over, every step's end kept; where the last
    /// call's own reply starts (after the status byte and the calls before it).
    fn collect(&mut self, timeout: Option<Duration>) -> Result<usize, Error> {
        if !self.posted {
            return Ok(1);
        }
        self.wait(timeout)?;
        let queued = std::mem::take(&mut self.queued);
        self.len = 0;
        self.posted = false;
        let members = &self.members;
        let mut r = Reader::new(self.channel.message());
        let malformed = |q: &Queued, _: ()| {
            let (instance, function) = describe(members, q);
            Error::Unsupported { instance, what: format!("{function}: the worker's reply is malformed") }
        };
        let first = queued.first().copied().unwrap_or(Queued { member: 0, function: Function::DoStep, reply: Reply::Nothing });
        if r.u8().map_err(|_| malformed(&first, ()))? != 0 {
            let part = r.u32().map_err(|_| malformed(&first, ()))? as usize;
            let failed = queued.get(part).copied().unwrap_or(first);
            let remote = r.value::<RemoteError>().map_err(|_| malformed(&failed, ()))?;
            return Err(Error::from(remote));
        }
        let mut steps = Vec::new();
        let mut prefetched = Vec::new();
        for q in &queued {
            match q.reply {
                Reply::Nothing => {}
                Reply::Step => {
                    let end = match r.u8() {
                        Ok(0) => StepEnd::Done,
                        Ok(_) => StepEnd::Terminate { at: r.f64().map_err(|_| malformed(q, ()))? },
                        Err(_) => return Err(malformed(q, ())),
                    };
                    steps.push((q.member, end));
                }
                Reply::Prefetch(i) => {
                    let mut values = Vec::new();
                    r.f64s(&mut values).map_err(|_| malformed(q, ()))?;
                    prefetched.push((q.member, i, values));
                }
                Reply::Caller => break,
            }
        }
        let at = r.position();
        for (member, end) in steps {
            if let Some(m) = self.members.get_mut(member as usize) {
                m.step = Some(end);
            }
        }
        for (member, i, values) in prefetched {
            if let Some(read) = self.members.get_mut(member as usize).and_then(|m| m.reads.get_mut(i)) {
                if read.values.len() == values.len() {
                    read.values = values;
                    read.fresh = true;
                }
            }
        }
        Ok(at)
    }

    /// Wait for the worker's reply: a death, a timeout or a stop of the run ends the worker.
    fn wait(&mut self, timeout: Option<Duration>) -> Result<(), Error> {
        let started = Instant::now();
        let mut stopping = None;
        loop {
            if self.channel.wait(Side::Master, Some(LIVENESS)) {
                return Ok(());
            }
            if let Ok(Some(status)) = self.child.try_wait() {
                // It may have answered just before it ended.
                if self.channel.wait(Side::Master, Some(Duration::ZERO)) {
                    return Ok(());
                }
                return Err(self.record_death(how_it_ended(status)));
            }
            let signal = self.stop.as_ref().map_or(0, |s| s.load(Ordering::Relaxed));
            if signal != 0 && stopping.is_none() {
                stopping = Some(Instant::now());
            }
            // A stop lets the call finish if it does within a second (the run then ends at the
            // step boundary); a call that hangs is killed.
            let why = match (timeout, stopping) {
                (_, Some(since)) if since.elapsed() > STOP_GRACE => Some(format!("killed: the run was stopped by signal {signal}")),
                (Some(limit), _) if started.elapsed() > limit => Some(format!("killed: no answer within {} s", limit.as_secs_f64())),
                _ => None,
            };
            if let Some(why) = why {
                let _ = self.child.kill();
                let _ = self.child.wait();
                return Err(self.record_death(why));
            }
        }
    }

    /// Queue a call that needs an answer, send the request, and wait: where its reply starts.
    fn ask(
        &mut self,
        op: Op,
        member: u32,
        function: Function,
        timeout: Option<Duration>,
        write: impl Fn(&mut Writer) -> Result<(), Overflow>,
    ) -> Result<usize, Error> {
        self.queue(op, member, function, Reply::Caller, timeout, write)?;
        self.post();
        self.collect(timeout)
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        // Every member freed its instance (the worker then exits); one that did not is killed.
        let until = Instant::now() + Duration::from_secs(2);
        while matches!(self.child.try_wait(), Ok(None)) && Instant::now() < until {
            std::thread::sleep(Duration::from_millis(1));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Isolated {
    /// Start a worker of its own for the FMU at `path` and instantiate it there.
    pub fn spawn(path: &Path, name: &str, isolation: &Isolation) -> Result<(Isolated, Arc<ModelInfo>), Error> {
        let worker = Arc::new(Mutex::new(Worker::spawn(isolation)?));
        Self::spawn_in(worker, path, name, isolation)
    }

    /// Instantiate the FMU at `path` in the next worker of `pool`.
    pub fn spawn_in_pool(
        pool: &mut WorkerPool,
        path: &Path,
        name: &str,
        isolation: &Isolation,
    ) -> Result<(Isolated, Arc<ModelInfo>), Error> {
        let worker = pool.next(isolation)?;
        Self::spawn_in(worker, path, name, isolation)
    }

    /// Instantiate the FMU at `path` in `worker`. The description is read here (XML only:
    /// nothing of the FMU runs in this process).
    fn spawn_in(worker: Arc<Mutex<Worker>>, path: &Path, name: &str, isolation: &Isolation) -> Result<(Isolated, Arc<ModelInfo>), Error> {
        let info = Arc::new(read_description(path)?);
        let dir = tempfile::Builder::new().prefix("harness-fmu-").tempdir().map_err(Error::io("creating a directory for", path))?;
        let member = lock(&worker).join(name, info.fmi_major);
        let mut isolated = Isolated {
            name: name.to_string(),
            major: info.fmi_major,
            member,
            worker,
            dir: Some(dir),
            timeout: isolation.call_timeout,
            stepping: false,
        };
        let dir = isolated.dir.as_ref().map(|d| d.path().to_path_buf()).unwrap_or_default();
        let fmu = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
        isolated.call(Call::Instantiate { fmu, dir, name: name.to_string(), max_unpacked: isolation.max_unpacked })?;
        Ok((isolated, info))
    }

    fn malformed(&self, function: &str) -> Error {
        Error::Unsupported { instance: self.name.clone(), what: format!("{function}: the worker's reply is malformed") }
    }

    fn call(&mut self, call: Call) -> Result<Answer, Error> {
        let function = call_function(&call);
        let mut worker = lock(&self.worker);
        if let Some(m) = worker.members.get_mut(self.member as usize) {
            m.stale();
        }
        let at = worker.ask(Op::Call, self.member, function, self.timeout, |w| w.value(&call))?;
        Reader::new(&worker.channel.message()[at..]).value::<Answer>().map_err(|_| self.malformed(&function.name(self.major)))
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

    /// Read numbers: prefetched with the member's step where it read the same after its
    /// previous one (no round trip), else asked for.
    #[inline]
    pub fn get_numbers(&mut self, ty: VarType, vrs: &[u32], out: &mut [f64]) -> Result<(), Error> {
        let function = Function::Get(ty);
        let mut worker = lock(&self.worker);
        if worker.posted {
            worker.collect(self.timeout)?;
        }
        if let Some(m) = worker.members.get_mut(self.member as usize) {
            m.note_read(ty as u8, vrs, out.len());
            if m.prefetched(ty as u8, vrs, out) {
                return Ok(());
            }
        }
        let at = worker.ask(Op::GetNumbers, self.member, function, self.timeout, |w| {
            w.u8(ty as u8)?;
            w.u32s(vrs)?;
            w.u32(out.len() as u32)
        })?;
        Reader::new(&worker.channel.message()[at..]).f64s_into(out).map_err(|_| self.malformed(&function.name(self.major)))
    }

    /// Queued: it goes with the member's step (or the next call that needs an answer).
    #[inline]
    pub fn set_numbers(&mut self, ty: VarType, vrs: &[u32], values: &[f64]) -> Result<(), Error> {
        let mut worker = lock(&self.worker);
        if let Some(m) = worker.members.get_mut(self.member as usize) {
            m.stale();
        }
        worker.queue(Op::SetNumbers, self.member, Function::Set(ty), Reply::Nothing, self.timeout, |w| {
            w.u8(ty as u8)?;
            w.u32s(vrs)?;
            w.f64s(values)
        })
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

    /// Queue a step: [`Isolated::post`] (or the next call that needs an answer) sends it, so
    /// that the workers step while the master goes on; [`Isolated::end_step`] says how it
    /// ended.
    #[inline]
    pub fn begin_step(&mut self, time: f64, step: f64) -> Result<(), Error> {
        let mut worker = lock(&self.worker);
        worker.queue(Op::Step, self.member, Function::DoStep, Reply::Step, self.timeout, |w| {
            w.f64(time)?;
            w.f64(step)
        })?;
        self.stepping = true;
        // What the member read after its last step is read after this one in the same request.
        let Some(m) = worker.members.get_mut(self.member as usize) else { return Ok(()) };
        m.stale();
        std::mem::swap(&mut m.reads, &mut m.read_now);
        m.read_now.clear();
        let reads = std::mem::take(&mut m.reads);
        let mut queued = Ok(());
        for (i, read) in reads.iter().enumerate() {
            let ty = VarType::ALL.get(read.ty as usize).copied().unwrap_or(VarType::Real);
            queued = worker.queue(Op::GetNumbers, self.member, Function::Get(ty), Reply::Prefetch(i), self.timeout, |w| {
                w.u8(read.ty)?;
                w.u32s(&read.vrs)?;
                w.u32(read.values.len() as u32)
            });
            if queued.is_err() {
                break;
            }
        }
        if let Some(m) = worker.members.get_mut(self.member as usize) {
            m.reads = reads;
        }
        queued
    }

    /// Send what this member's worker has queued, without waiting.
    #[inline]
    pub fn post(&mut self) {
        lock(&self.worker).post();
    }

    /// Wait for the step begun.
    #[inline]
    pub fn end_step(&mut self) -> Result<StepEnd, Error> {
        let mut worker = lock(&self.worker);
        if !self.stepping {
            return Ok(StepEnd::Done);
        }
        self.stepping = false;
        worker.post();
        worker.collect(self.timeout)?;
        worker
            .members
            .get_mut(self.member as usize)
            .and_then(|m| m.step.take())
            .ok_or_else(|| self.malformed(&Function::DoStep.name(self.major)))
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
        if self.stepping {
            let _ = self.end_step();
        }
        // Free the instance (the worker exits once every member has); a worker that does not
        // answer soon is killed.
        self.timeout = Some(self.timeout.map_or(Duration::from_secs(5), |t| t.min(Duration::from_secs(5))));
        if lock(&self.worker).dead.is_none() {
            let _ = self.done(Call::Free);
        }
        // The unpacked FMU goes with the instance (the worker, with its last member).
        drop(self.dir.take());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_worker_cannot_speak_as_the_master_and_a_line_without_end_stays_bounded() {
        let m = ["m".to_string()];
        assert_eq!(record_of("INFO\tfmu::m\tstarted", &m), (log::Level::Info, "fmu::m".into(), "started".into()));
        let (level, target, text) = record_of("ERROR\tharness\tinstance \"x\" died", &m);
        assert_eq!((level, target.as_str(), text.as_str()), (log::Level::Error, "fmu::m", "[m] [harness] instance \"x\" died"));
        assert_eq!(record_of("plain text", &m), (log::Level::Warn, "fmu::m".into(), "[m] plain text".into()));
        // In a group, each member speaks as itself, and none as another worker's instance.
        let group = ["a".to_string(), "b".to_string()];
        assert_eq!(record_of("WARN\tfmu::b\tlate", &group), (log::Level::Warn, "fmu::b".into(), "late".into()));
        assert_eq!(record_of("WARN\tfmu::c\tforged", &group).2, "[a+b] [fmu::c] forged");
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
