//! Which FMI call is under way, where another process can read it after this one died.
//!
//! A [`Function`] names an FMI function whatever the version (`fmi2DoStep`, `fmi3GetFloat64`),
//! for the messages of both backends. A [`CallRecord`] is a few words in memory shared with a
//! supervising process (`harness run` forks one before it loads any FMU): before every call of
//! an in-process instance the instance's slot and the function are stored there, and cleared
//! when it returns, so that when an FMU kills the process (a segfault, an abort, its own
//! `exit()`) or hangs it, the supervisor names the instance, the call and the time. Plain
//! relaxed stores: the supervisor reads them only after the process ended (`waitpid` orders
//! them) or was stopped, and nothing on this side waits for it. Without a record installed (a
//! library user, a campaign, a worker) a call costs one load of a null pointer.

use super::description::VarType;
use std::sync::atomic::{AtomicPtr, AtomicU32, AtomicU64, Ordering};

/// An FMI function, named for either version by [`Function::name`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Function {
    /// Loading the FMU's library (its constructors run).
    Load,
    Instantiate,
    /// A worker's first call: unpacking and loading the FMU, then Instantiate.
    LoadAndInstantiate,
    EnterInitializationMode,
    ExitInitializationMode,
    DoStep,
    Get(VarType),
    Set(VarType),
    Terminate,
    Reset,
    GetState,
    SetState,
    FreeState,
    SerializeState,
    DeserializeState,
    FreeInstance,
}

impl Function {
    const PLAIN: [Function; 14] = [
        Function::Load,
        Function::Instantiate,
        Function::LoadAndInstantiate,
        Function::EnterInitializationMode,
        Function::ExitInitializationMode,
        Function::DoStep,
        Function::Terminate,
        Function::Reset,
        Function::GetState,
        Function::SetState,
        Function::FreeState,
        Function::SerializeState,
        Function::DeserializeState,
        Function::FreeInstance,
    ];

    /// The function as FMI version `major` spells it (FMI 2.0 "FMUstate", FMI 3.0 "FMUState";
    /// FMI 2.0's enumerations through its Integer functions, FMI 3.0's through Int64).
    pub fn name(self, major: u8) -> String {
        let state = |verb: &str| if major == 2 { format!("fmi2{verb}FMUstate") } else { format!("fmi3{verb}FMUState") };
        let get_set = |verb: &str, ty: VarType| {
            let kind = match (major, ty) {
                (2, VarType::Real) => "Real",
                (2, VarType::Integer | VarType::Enumeration) => "Integer",
                (_, VarType::Enumeration) => "Int64",
                (_, t) => t.name(),
            };
            format!("fmi{major}{verb}{kind}")
        };
        match self {
            Function::Load => "loading the FMU's library".into(),
            Function::Instantiate => format!("fmi{major}Instantiate{}", if major == 3 { "CoSimulation" } else { "" }),
            Function::LoadAndInstantiate => format!("loading the FMU and {}", Function::Instantiate.name(major)),
            Function::EnterInitializationMode => format!("fmi{major}EnterInitializationMode"),
            Function::ExitInitializationMode => format!("fmi{major}ExitInitializationMode"),
            Function::DoStep => format!("fmi{major}DoStep"),
            Function::Get(ty) => get_set("Get", ty),
            Function::Set(ty) => get_set("Set", ty),
            Function::Terminate => format!("fmi{major}Terminate"),
            Function::Reset => format!("fmi{major}Reset"),
            Function::GetState => state("Get"),
            Function::SetState => state("Set"),
            Function::FreeState => state("Free"),
            Function::SerializeState => state("Serialize"),
            // FMI 2.0 spells this one "DeSerialize".
            Function::DeserializeState if major == 2 => "fmi2DeSerializeFMUstate".into(),
            Function::DeserializeState => state("Deserialize"),
            Function::FreeInstance => format!("fmi{major}FreeInstance"),
        }
    }

    /// A nonzero code for the record: the plain functions 1.., a get or set 64 + 2 × type (+ 1
    /// for a set).
    fn code(self) -> u32 {
        match self {
            Function::Get(ty) => 64 + 2 * ty as u32,
            Function::Set(ty) => 65 + 2 * ty as u32,
            plain => 1 + Self::PLAIN.iter().position(|f| *f == plain).unwrap_or(0) as u32,
        }
    }

    fn from_code(code: u32) -> Option<Function> {
        match code {
            64.. => {
                let ty = *VarType::ALL.get(((code - 64) / 2) as usize)?;
                Some(if code.is_multiple_of(2) { Function::Get(ty) } else { Function::Set(ty) })
            }
            1.. => Self::PLAIN.get(code as usize - 1).copied(),
            0 => None,
        }
    }
}

/// The name of a signal, for messages about a process's end.
pub fn signal_name(signal: i32) -> String {
    let name = match signal {
        libc::SIGSEGV => "SIGSEGV",
        libc::SIGABRT => "SIGABRT",
        libc::SIGBUS => "SIGBUS",
        libc::SIGILL => "SIGILL",
        libc::SIGFPE => "SIGFPE",
        libc::SIGKILL => "SIGKILL",
        libc::SIGTERM => "SIGTERM",
        libc::SIGPIPE => "SIGPIPE",
        libc::SIGTRAP => "SIGTRAP",
        other => return format!("signal {other}"),
    };
    name.to_string()
}

/// How a process ended, in words: its signal's name, or its exit code (a worker's, a
/// supervised run's).
pub fn how_it_ended(status: std::process::ExitStatus) -> String {
    use std::os::unix::process::ExitStatusExt;
    match (status.signal(), status.code()) {
        (Some(s), _) => signal_name(s),
        (None, Some(code)) => format!("exit code {code}"),
        _ => status.to_string(),
    }
}

/// Instance names the record keeps (a larger system's later instances are named by number).
pub const NAMES: usize = 256;
/// Bytes of an instance's name kept (longer names are cut).
pub const NAME_BYTES: usize = 64;

/// The call under way, in shared memory (zeroed: nothing under way, no name).
#[repr(C)]
pub struct CallRecord {
    /// `slot << 32 | function code << 8 | FMI version`; 0 while no call is under way.
    under_way: AtomicU64,
    /// The simulation time the call is made at (f64 bits).
    time: AtomicU64,
    /// Instances registered (the next slot).
    count: AtomicU32,
    lengths: [AtomicU32; NAMES],
    /// Each name's bytes, eight to a word (little-endian).
    names: [[AtomicU64; NAME_BYTES / 8]; NAMES],
}

/// A call read from a record: who, what, when.
#[derive(Clone, Debug, PartialEq)]
pub struct Call {
    pub instance: String,
    pub function: String,
    pub time: f64,
}

impl CallRecord {
    /// The call that was under way, if one was (read once the writing process ended).
    pub fn under_way(&self) -> Option<Call> {
        let word = self.under_way.load(Ordering::Acquire);
        let function = Function::from_code(((word >> 8) & 0xff_ffff) as u32)?;
        let slot = (word >> 32) as usize;
        let instance = match (self.names.get(slot), self.lengths.get(slot)) {
            (Some(words), Some(len)) => {
                let bytes: Vec<u8> = words.iter().flat_map(|w| w.load(Ordering::Acquire).to_le_bytes()).collect();
                String::from_utf8_lossy(&bytes[..(len.load(Ordering::Acquire) as usize).min(NAME_BYTES)]).into_owned()
            }
            _ => format!("#{slot}"),
        };
        Some(Call { instance, function: function.name((word & 0xff) as u8), time: f64::from_bits(self.time.load(Ordering::Acquire)) })
    }

    /// The simulation time last recorded (the start time before any step).
    pub fn time(&self) -> f64 {
        f64::from_bits(self.time.load(Ordering::Acquire))
    }
}

/// The record of this process, if a supervisor installed one.
static RECORD: AtomicPtr<CallRecord> = AtomicPtr::new(std::ptr::null_mut());

/// Record this process's calls in `record` from now on.
///
/// # Safety
/// `record` must stay valid (mapped, not moved) for the rest of the process's life.
pub unsafe fn install(record: *mut CallRecord) {
    RECORD.store(record, Ordering::Release);
}

fn record() -> Option<&'static CallRecord> {
    // SAFETY: `install`'s contract: a record, once installed, lives as long as the process.
    unsafe { RECORD.load(Ordering::Relaxed).as_ref() }
}

/// The slot an instance's calls are recorded under: its name kept, if a record is installed.
pub fn register(name: &str) -> u32 {
    static NEXT: AtomicU32 = AtomicU32::new(0);
    let slot = NEXT.fetch_add(1, Ordering::Relaxed);
    if let Some(r) = record() {
        let s = slot as usize;
        if let (Some(len), Some(words)) = (r.lengths.get(s), r.names.get(s)) {
            let n = name.len().min(NAME_BYTES);
            let mut bytes = [0u8; NAME_BYTES];
            bytes[..n].copy_from_slice(&name.as_bytes()[..n]);
            for (word, chunk) in words.iter().zip(bytes.chunks_exact(8)) {
                word.store(u64::from_le_bytes(chunk.try_into().unwrap_or_default()), Ordering::Relaxed);
            }
            len.store(n as u32, Ordering::Release);
        }
        r.count.fetch_max(slot + 1, Ordering::Relaxed);
    }
    slot
}

/// Stores the simulation time calls are made at from now on.
#[inline(always)]
pub fn at_time(time: f64) {
    if let Some(r) = record() {
        r.time.store(time.to_bits(), Ordering::Relaxed);
    }
}

/// A call under way until dropped.
#[must_use]
pub struct UnderWay(bool);

/// Says that instance `slot` (of FMI version `major`) is in `function` until the result is dropped.
#[inline(always)]
pub fn enter(slot: u32, major: u8, function: Function) -> UnderWay {
    match record() {
        Some(r) => {
            r.under_way.store((slot as u64) << 32 | (function.code() as u64) << 8 | major as u64, Ordering::Relaxed);
            UnderWay(true)
        }
        None => UnderWay(false),
    }
}

impl Drop for UnderWay {
    #[inline(always)]
    fn drop(&mut self) {
        if self.0 {
            if let Some(r) = record() {
                r.under_way.store(0, Ordering::Relaxed);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_function_survives_its_code_and_is_named_for_both_versions() {
        let all = Function::PLAIN.into_iter().chain(VarType::ALL.into_iter().flat_map(|t| [Function::Get(t), Function::Set(t)]));
        for f in all {
            assert_eq!(Function::from_code(f.code()), Some(f));
            assert!(f.code() < 1 << 24);
        }
        assert_eq!(Function::from_code(0), None);
        assert_eq!(Function::Get(VarType::Real).name(2), "fmi2GetReal");
        assert_eq!(Function::Set(VarType::Enumeration).name(3), "fmi3SetInt64");
        assert_eq!(Function::DeserializeState.name(2), "fmi2DeSerializeFMUstate");
        assert_eq!(Function::GetState.name(3), "fmi3GetFMUState");
        assert_eq!(Function::LoadAndInstantiate.name(3), "loading the FMU and fmi3InstantiateCoSimulation");
    }
}
