//! `harness run`'s supervisor: the run's rows kept whatever an in-process FMU does.
//!
//! Before any FMU is loaded the process forks (`harness::supervised` holds the shared memory
//! and the reasons). The child runs the simulation in a process group of its own, so that a
//! terminal's Ctrl-C reaches only the supervisor, and is killed if the supervisor dies. The
//! supervisor (the process the user started) writes each row the child publishes into the
//! output, forwards the first SIGINT/SIGTERM/SIGHUP (the run stops at its next step boundary),
//! and on a second one kills the child. However the child ends, the supervisor writes every
//! row it published, gives the file its name, removes the child's private temporary folder
//! (its unpacked FMUs), and, when the child died in an FMU call or never finished, names the
//! instance, the call and the time. No signal handler here does more than two atomic stores.

use anyhow::Result;
use harness::loading::calls::{self, Call};
use harness::observer::{Column, CsvObserver, Observer, Row, Writing};
use harness::output::Output;
use harness::supervised::{RowReader, RowSender, Shared};
use std::path::PathBuf;
use std::sync::atomic::{AtomicI32, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// Which process this is after [`fork`].
pub enum Role {
    /// The run's: observe into the sender (if the run has an output).
    Run(Option<RowSender>),
    /// The supervisor's, done: the run's exit status.
    Done(u8),
}

/// The status a supervised run ends with when an FMU ended its process (sysexits' EX_SOFTWARE).
pub const FMU_DIED: u8 = 70;

/// Fork the run off (see the module's comment); `output` is where its rows go.
pub fn fork(output: Option<Output>) -> Result<Role> {
    let shared = Shared::new()?;
    let private = tempfile::Builder::new().prefix("harness-run-").tempdir()?;
    // SAFETY: getpid has no preconditions.
    let supervisor = unsafe { libc::getpid() };
    // SAFETY: called before this process started any thread (no FMU is loaded yet, the logger
    // and the signal flags start none), so the child's copy of every lock is a free one.
    match unsafe { libc::fork() } {
        -1 => Err(std::io::Error::last_os_error().into()),
        0 => {
            // SAFETY: plain system calls on this process; PR_SET_PDEATHSIG takes a signal number.
            unsafe {
                libc::setpgid(0, 0);
                libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL);
                if libc::getppid() != supervisor {
                    // The supervisor died before the line above: nobody would keep the rows.
                    libc::_exit(1);
                }
            }
            // The supervisor's: neither the lock nor the folder is removed from here.
            let has_output = output.is_some();
            std::mem::forget(output);
            std::env::set_var("TMPDIR", private.path());
            std::mem::forget(private);
            // The calls are recorded for as long as this process lives.
            let shared: &'static Shared = Box::leak(Box::new(shared));
            // SAFETY: the record lives in a mapping that is never unmapped (leaked above).
            unsafe { calls::install(shared.calls()) };
            Ok(Role::Run(has_output.then(|| RowSender::new(shared))))
        }
        child => {
            // Also from this side, so no terminal signal reaches the child before its setpgid.
            // SAFETY: a plain system call on our child.
            unsafe { libc::setpgid(child, child) };
            let target = output.as_ref().map(|o| o.target().to_path_buf());
            let csv = output.map(|o| CsvObserver::create(o, Writing::Inline)).transpose()?;
            let code = Supervisor { child, reader: RowReader::new(shared), csv, target }.watch();
            drop(private);
            Ok(Role::Done(code))
        }
    }
}

/// Discards what a run without an output sends (it sends nothing).
struct Nowhere;

impl Observer for Nowhere {
    fn start(&mut self, _: &[Column]) -> Result<(), harness::Error> {
        Ok(())
    }
    fn observe(&mut self, _: f64, _: Row<'_>) -> Result<(), harness::Error> {
        Ok(())
    }
}

struct Supervisor {
    child: libc::pid_t,
    reader: RowReader,
    csv: Option<CsvObserver>,
    target: Option<PathBuf>,
}

impl Supervisor {
    /// Write rows until the child ended, then the rest: the exit status.
    fn watch(mut self) -> u8 {
        let (count, last) = (Arc::new(AtomicUsize::new(0)), Arc::new(AtomicI32::new(0)));
        for signal in [libc::SIGINT, libc::SIGTERM, libc::SIGHUP] {
            let (count, last) = (count.clone(), last.clone());
            // SAFETY: the action is two atomic stores, async-signal-safe.
            let registered = unsafe {
                signal_hook::low_level::register(signal, move || {
                    last.store(signal, Ordering::SeqCst);
                    count.fetch_add(1, Ordering::SeqCst);
                })
            };
            if let Err(e) = registered {
                eprintln!("warning: no handler for signal {signal} ({e}): it ends the supervisor and the run");
            }
        }
        let (mut handled, mut nap) = (0, Duration::from_micros(200));
        let mut failure: Option<harness::Error> = None;
        let mut killed_by: Option<i32> = None;
        let end = loop {
            let drained = self.drain(&mut failure);
            if let Some(end) = self.ended(false) {
                break end;
            }
            if failure.is_some() {
                // The rows cannot be written: the run stops here.
                self.kill();
            }
            let signals = count.load(Ordering::SeqCst);
            if signals > handled {
                handled = signals;
                let signal = last.load(Ordering::SeqCst);
                if signals == 1 {
                    // The run stops at its next step boundary, its rows kept.
                    // SAFETY: a plain system call on our child.
                    unsafe { libc::kill(self.child, signal) };
                } else {
                    killed_by = Some(signal);
                    self.kill();
                }
            }
            if drained {
                nap = Duration::from_micros(200);
            } else {
                std::thread::sleep(nap);
                nap = (nap * 2).min(Duration::from_millis(5));
            }
        };
        self.drain(&mut failure);
        let received = self.reader.received();
        let call = self.reader.shared().call_record().under_way();
        let time = self.reader.shared().call_record().time();
        let kept = match (&self.target, received.started) {
            (Some(target), true) => format!("; the {} rows before it are in {}", received.rows, target.display()),
            _ => String::new(),
        };
        // The file reaches its name with every row published, unless nothing was started.
        let committed = match self.csv.as_mut() {
            Some(csv) if received.started => {
                if !received.ended {
                    if let Err(e) = csv.finish() {
                        failure.get_or_insert(e);
                    }
                }
                csv.commit()
            }
            _ => Ok(()),
        };
        if !received.started {
            if let Some(csv) = self.csv.take() {
                csv.abandon();
            }
        }
        if let Err(e) = committed {
            failure.get_or_insert(e);
        }
        if let Some(e) = failure {
            eprintln!("error: {}", crate::in_flags(&e.to_string()));
            return 1;
        }
        if let Some(signal) = killed_by {
            let during =
                call.map(|c| format!(" while instance \"{}\" was in {} at t = {} s", c.instance, c.function, c.time)).unwrap_or_default();
            eprintln!("error: a second signal{during}: the run was ended at once{kept} (--isolate or --call-timeout end a hung FMU's call by themselves)");
            return (128 + signal) as u8;
        }
        let how = calls::how_it_ended(end);
        match (end.code(), call) {
            // The run ended by itself (its messages are its own): its status.
            (Some(code), None) if received.ended || !received.started => code.clamp(0, 255) as u8,
            (_, Some(Call { instance, function, time })) => {
                eprintln!(
                    "error: instance \"{instance}\" died ({how}) in {function} at t = {time} s, and the run with it (it ran in the harness's process){kept}; --isolate runs each FMU in a worker of its own, where such an end is an error message and the other FMUs go on"
                );
                FMU_DIED
            }
            (_, None) => {
                eprintln!("error: the run's process ended ({how}) outside any FMU call, after t = {time} s{kept}");
                FMU_DIED
            }
        }
    }

    /// The rows published so far written; a failure kept (the first).
    fn drain(&mut self, failure: &mut Option<harness::Error>) -> bool {
        if failure.is_some() {
            return false;
        }
        let to: &mut dyn Observer = match self.csv.as_mut() {
            Some(csv) => csv,
            None => &mut Nowhere,
        };
        match self.reader.drain(to) {
            Ok(any) => any,
            Err(e) => {
                *failure = Some(e);
                false
            }
        }
    }

    /// How the child ended, if it has (`block`: wait for it).
    fn ended(&self, block: bool) -> Option<std::process::ExitStatus> {
        let mut status = 0;
        // SAFETY: waitpid on our own child with a valid status pointer.
        let pid = unsafe { libc::waitpid(self.child, &mut status, if block { 0 } else { libc::WNOHANG }) };
        if pid != self.child {
            return None;
        }
        Some(std::os::unix::process::ExitStatusExt::from_raw(status))
    }

    fn kill(&self) {
        // SAFETY: a plain system call on our child (not yet reaped, so the pid is still ours).
        unsafe { libc::kill(self.child, libc::SIGKILL) };
    }
}
