//! The version-independent FMU instance: the FMI state machine, checked get/set by value
//! reference, stepping, FMU state and logging. `fmi2` and `fmi3` only translate C calls to it.
//!
//! Errors in a caller's arguments (unknown value reference, NaN, a call out of order) are
//! checked before anything is written, so such a call has no effect and leaves the state as it
//! was. A model that fails (or panics) while initializing or stepping puts the instance into
//! the `Error` state, from which only get, reset and free are allowed.

use crate::variable::{Access, Causality, Variability, Variable};
use crate::Model;
use serde::{Deserialize, Serialize};
use std::ffi::{c_int, c_void, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

/// The states of the FMI 2.0 / 3.0 co-simulation state machines that this ABI supports
/// (no event mode, no configuration mode).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    /// FMI 2.0 "slaveInitialized" / "stepComplete", FMI 3.0 "Step Mode".
    StepMode,
    StepFailed,
    Terminated,
    Error,
}

/// Status of a call, ordered by severity (the same codes in FMI 2.0 and 3.0).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// Why a call failed: its status and a message for the log.
#[derive(Debug)]
pub struct Failure {
    pub status: Status,
    pub message: String,
}

impl Failure {
    pub fn error(message: impl Into<String>) -> Self {
        Failure { status: Status::Error, message: message.into() }
    }
}

pub type Result<T> = std::result::Result<T, Failure>;

/// The log categories every FMU declares (name, description).
pub const LOG_CATEGORIES: [(&str, &str); 4] = [
    ("logEvents", "Initialization, reset and termination"),
    ("logStatusWarning", "Calls that returned a warning"),
    ("logStatusError", "Calls that returned an error; always logged"),
    ("logCalls", "Every call of the FMI interface"),
];
const LOG_ALL: u8 = 0b1111;
const LOG_ERROR: u8 = 0b0100;
const LOG_CALLS: u8 = 0b1000;

fn category_bit(name: &str) -> Option<u8> {
    LOG_CATEGORIES.iter().position(|(n, _)| *n == name).map(|i| 1 << i)
}

/// The host's logger. FMI 2.0's is variadic and takes the instance name; FMI 3.0's does not.
#[derive(Clone, Copy)]
pub enum LogSink {
    None,
    Fmi2 { callback: crate::fmi2::Fmi2Logger, environment: *mut c_void },
    Fmi3 { callback: crate::fmi3::Fmi3LogMessage, environment: *mut c_void },
}

/// Send one message to the host's logger. FMI 2.0's logger is variadic: the message goes in as
/// the argument of a "%s" format, never as the format itself. FMI 3.0's logger has no instance
/// name, so the message starts with it.
pub fn emit(sink: LogSink, instance_name: &CString, status: Status, category: &str, message: &str) {
    let category = CString::new(category).unwrap_or_default();
    match sink {
        LogSink::None => {}
        LogSink::Fmi2 { callback, environment } => {
            let message = CString::new(message.replace('\0', "")).unwrap_or_default();
            // Safety: the host gave us this callback for exactly this use.
            unsafe {
                callback(environment, instance_name.as_ptr(), status as c_int, category.as_ptr(), c"%s".as_ptr(), message.as_ptr())
            }
        }
        LogSink::Fmi3 { callback, environment } => {
            let text = format!("{}: {message}", instance_name.to_string_lossy());
            let message = CString::new(text.replace('\0', "")).unwrap_or_default();
            // Safety: as above.
            unsafe { callback(environment, status as c_int, category.as_ptr(), message.as_ptr()) }
        }
    }
}

/// A model type plus the C-string conversions a scalar type needs for get/set.
pub trait Scalar: Copy + std::fmt::Debug {
    const TYPE: &'static str;
    /// "get <TYPE>" and "set <TYPE>", for messages without allocating per call.
    const GET: &'static str;
    const SET: &'static str;
    fn field<M>(access: &Access<M>) -> Option<&(dyn Fn(&mut M) -> &mut Self + Send + Sync)>;
    /// The independent variable `time`, where this type can hold it.
    fn from_time(_time: f64) -> Option<Self> {
        None
    }
    fn is_valid(self) -> bool {
        true
    }
}

impl Scalar for f64 {
    const TYPE: &'static str = "Float64";
    const GET: &'static str = "get Float64";
    const SET: &'static str = "set Float64";
    fn field<M>(access: &Access<M>) -> Option<&(dyn Fn(&mut M) -> &mut f64 + Send + Sync)> {
        match access {
            Access::Float64(f) => Some(f.as_ref()),
            _ => None,
        }
    }
    fn from_time(time: f64) -> Option<Self> {
        Some(time)
    }
    fn is_valid(self) -> bool {
        self.is_finite()
    }
}

impl Scalar for i32 {
    const TYPE: &'static str = "Int32";
    const GET: &'static str = "get Int32";
    const SET: &'static str = "set Int32";
    fn field<M>(access: &Access<M>) -> Option<&(dyn Fn(&mut M) -> &mut i32 + Send + Sync)> {
        match access {
            Access::Int32(f) => Some(f.as_ref()),
            _ => None,
        }
    }
}

impl Scalar for bool {
    const TYPE: &'static str = "Boolean";
    const GET: &'static str = "get Boolean";
    const SET: &'static str = "set Boolean";
    fn field<M>(access: &Access<M>) -> Option<&(dyn Fn(&mut M) -> &mut bool + Send + Sync)> {
        match access {
            Access::Boolean(f) => Some(f.as_ref()),
            _ => None,
        }
    }
}

/// What an FMU state holds: everything that a step depends on.
#[derive(Clone, Serialize, Deserialize)]
pub struct Snapshot<M> {
    model: M,
    time: f64,
    start_time: f64,
    state: State,
    dirty: bool,
}

const MAGIC: u64 = 0x464d_5541_4249_2d31; // "FMUABI-1"

/// One FMU instance.
pub struct Instance<M: Model> {
    magic: u64,
    pub name: String,
    pub(crate) c_name: CString,
    /// GUID (FMI 2.0) or instantiationToken (FMI 3.0) this instance was created with.
    token: String,
    vars: Vec<Variable<M>>,
    model: M,
    time: f64,
    start_time: f64,
    pub state: State,
    /// A value was set since the outputs were last computed.
    dirty: bool,
    logger: LogSink,
    log_mask: u8,
    pub resource_dir: Option<PathBuf>,
}

// The logger environment is an opaque pointer the host gave us; FMI allows calls from any
// thread as long as one instance is not used by two threads at once.
unsafe impl<M: Model> Send for Instance<M> {}

impl<M: Model> Instance<M> {
    pub fn new(name: &str, token: String, logger: LogSink, logging_on: bool, resource_dir: Option<PathBuf>) -> Box<Self> {
        let mut model = M::default();
        let _ = model.initialize();
        model.update_outputs();
        Box::new(Instance {
            magic: MAGIC,
            name: name.to_string(),
            c_name: CString::new(name.replace('\0', "")).unwrap_or_default(),
            token,
            vars: M::variables(),
            model,
            time: 0.0,
            start_time: 0.0,
            state: State::Instantiated,
            dirty: false,
            logger,
            log_mask: if logging_on { LOG_ALL & !LOG_CALLS } else { LOG_ERROR },
            resource_dir,
        })
    }

    /// The instance behind a C handle, or `None` for a null or foreign pointer.
    ///
    /// # Safety
    /// `ptr` must be null or a pointer returned by this crate's instantiate functions.
    pub unsafe fn from_handle<'a>(ptr: *mut c_void) -> Option<&'a mut Self> {
        let inst = (ptr as *mut Self).as_mut()?;
        (inst.magic == MAGIC).then_some(inst)
    }

    /// Invalidate the handle before it is dropped, so a use after free is caught by the magic.
    pub fn free(mut self: Box<Self>) {
        self.magic = 0;
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn token(&self) -> &str {
        &self.token
    }

    // ---- logging ---------------------------------------------------------------------------

    pub fn log(&self, status: Status, category: &str, message: &str) {
        let enabled = category_bit(category).map_or(true, |bit| self.log_mask & bit != 0);
        if enabled || status >= Status::Error {
            emit(self.logger, &self.c_name, status, category, message);
        }
    }

    /// fmi2SetDebugLogging / fmi3SetDebugLogging: no categories means all of them, except that
    /// `logCalls` (one message per call, slow) is only switched on when named. Instantiating
    /// with loggingOn enables every category but `logCalls`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Result<()> {
        let mut mask = 0u8;
        if categories.is_empty() {
            mask = LOG_ALL & !LOG_CALLS;
        }
        for category in categories {
            mask |= category_bit(category).ok_or_else(|| {
                let known: Vec<_> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                Failure::error(format!("unknown log category \"{category}\" (known: {})", known.join(", ")))
            })?;
        }
        self.log_mask = if on { self.log_mask | mask } else { self.log_mask & !mask };
        Ok(())
    }

    // ---- state machine ---------------------------------------------------------------------

    pub fn require(&self, function: &str, allowed: &[State]) -> Result<()> {
        if allowed.contains(&self.state) {
            Ok(())
        } else {
            Err(Failure::error(format!("{function}: illegal call sequence: not allowed in state {:?}", self.state)))
        }
    }

    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Result<()> {
        self.require("setup experiment", &[State::Instantiated])?;
        if !start_time.is_finite() {
            return Err(Failure::error(format!("start time {start_time} is not finite")));
        }
        if let Some(stop) = stop_time {
            if !(stop >= start_time) {
                return Err(Failure::error(format!("stop time {stop} is before start time {start_time}")));
            }
        }
        self.start_time = start_time;
        self.time = start_time;
        self.model.set_start_time(start_time);
        self.dirty = true;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> Result<()> {
        self.require("enter initialization mode", &[State::Instantiated])?;
        self.state = State::InitializationMode;
        self.dirty = true;
        self.log(Status::Ok, "logEvents", "entered initialization mode");
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        self.require("exit initialization mode", &[State::InitializationMode])?;
        if let Err(message) = self.model.initialize() {
            self.state = State::Error;
            return Err(Failure::error(format!("initialization failed: {message}")));
        }
        self.model.update_outputs();
        self.dirty = false;
        self.time = self.start_time;
        self.state = State::StepMode;
        self.log(Status::Ok, "logEvents", "exited initialization mode");
        Ok(())
    }

    pub fn terminate(&mut self) -> Result<()> {
        self.require("terminate", &[State::InitializationMode, State::StepMode, State::StepFailed])?;
        self.state = State::Terminated;
        self.log(Status::Ok, "logEvents", "terminated");
        Ok(())
    }

    /// Back to the state right after instantiation, time included.
    pub fn reset(&mut self) -> Result<()> {
        self.model = M::default();
        let _ = self.model.initialize();
        self.model.update_outputs();
        self.time = 0.0;
        self.start_time = 0.0;
        self.dirty = false;
        self.state = State::Instantiated;
        self.log(Status::Ok, "logEvents", "reset");
        Ok(())
    }

    pub fn do_step(&mut self, current_time: f64, step: f64) -> Result<()> {
        self.require("do step", &[State::StepMode])?;
        if !current_time.is_finite() || !step.is_finite() {
            return Err(Failure::error(format!(
                "do step: communication point {current_time} and step size {step} must be finite"
            )));
        }
        if step <= 0.0 {
            return Err(Failure::error(format!("do step: step size {step} must be positive")));
        }
        let tolerance = 1e-9 * self.time.abs().max(1.0);
        if (current_time - self.time).abs() > tolerance {
            return Err(Failure::error(format!(
                "do step: communication point {current_time} does not match the FMU's time {}",
                self.time
            )));
        }
        if let Err(message) = self.model.do_step(current_time, step) {
            self.state = State::Error;
            return Err(Failure::error(format!("step from t = {current_time} s failed: {message}")));
        }
        self.time = current_time + step;
        self.model.update_outputs();
        self.dirty = false;
        Ok(())
    }

    // ---- variables -------------------------------------------------------------------------

    fn variable(&self, vr: u32) -> Result<&Variable<M>> {
        lookup(&self.vars, vr)
    }

    fn refresh(&mut self) -> Result<()> {
        if self.dirty {
            if matches!(self.state, State::Instantiated | State::InitializationMode) {
                self.model
                    .initialize()
                    .map_err(|m| Failure::error(format!("initialization failed: {m}")))?;
            }
            self.model.update_outputs();
            self.dirty = false;
        }
        Ok(())
    }

    pub const GET_STATES: [State; 5] =
        [State::InitializationMode, State::StepMode, State::StepFailed, State::Terminated, State::Error];
    pub const SET_STATES: [State; 3] = [State::Instantiated, State::InitializationMode, State::StepMode];

    pub fn get<T: Scalar>(&mut self, vrs: &[u32], values: &mut [T]) -> Result<()> {
        self.require(T::GET, &Self::GET_STATES)?;
        if vrs.len() != values.len() {
            return Err(Failure::error(format!(
                "get {}: {} value references but room for {} values",
                T::TYPE,
                vrs.len(),
                values.len()
            )));
        }
        self.refresh()?;
        for (vr, value) in vrs.iter().zip(values.iter_mut()) {
            *value = if *vr == 0 {
                T::from_time(self.time)
                    .ok_or_else(|| Failure::error(format!("value reference 0 (time) is not of type {}", T::TYPE)))?
            } else {
                let var = lookup(&self.vars, *vr)?;
                let field = T::field(&var.access).ok_or_else(|| {
                    Failure::error(format!("variable \"{}\" (vr {vr}) is not of type {}", var.name, T::TYPE))
                })?;
                *field(&mut self.model)
            };
        }
        Ok(())
    }

    /// Why `var` cannot be set now, if it cannot.
    fn refuse_set(&self, vr: u32, var: &Variable<M>) -> Option<String> {
        let before_init = matches!(self.state, State::Instantiated | State::InitializationMode);
        let ok = match var.causality {
            Causality::Input => true,
            Causality::Parameter => before_init || var.variability == Variability::Tunable,
            _ => before_init && var.has_start(),
        };
        (!ok).then(|| {
            format!(
                "variable \"{}\" (vr {vr}, causality {:?}, variability {:?}) cannot be set in state {:?}",
                var.name, var.causality, var.variability, self.state
            )
        })
    }

    pub fn set<T: Scalar>(&mut self, vrs: &[u32], values: &[T]) -> Result<()> {
        self.require(T::SET, &Self::SET_STATES)?;
        if vrs.len() != values.len() {
            return Err(Failure::error(format!(
                "set {}: {} value references but {} values",
                T::TYPE,
                vrs.len(),
                values.len()
            )));
        }
        // Check everything first so that a refused call changes nothing.
        for (vr, value) in vrs.iter().zip(values) {
            if *vr == 0 {
                return Err(Failure::error("value reference 0 is the independent variable time and cannot be set"));
            }
            let var = self.variable(*vr)?;
            if T::field(&var.access).is_none() {
                return Err(Failure::error(format!("variable \"{}\" (vr {vr}) is not of type {}", var.name, T::TYPE)));
            }
            if let Some(why) = self.refuse_set(*vr, var) {
                return Err(Failure::error(why));
            }
            if !value.is_valid() {
                return Err(Failure::error(format!("value {value:?} for variable \"{}\" (vr {vr}) is not finite", var.name)));
            }
        }
        for (vr, value) in vrs.iter().zip(values) {
            let var = &self.vars[*vr as usize - 1];
            if let Some(field) = T::field(&var.access) {
                *field(&mut self.model) = *value;
            }
        }
        self.dirty = true;
        Ok(())
    }

    /// Get or set of a type this ABI's models never have (FMI 2.0 String, FMI 3.0 Float32, ...):
    /// an empty call is fine, any value reference is an error naming the variable.
    pub fn reject_type(&self, function: &str, vrs: &[u32], type_name: &str, allowed: &[State]) -> Result<()> {
        self.require(function, allowed)?;
        match vrs.first() {
            None => Ok(()),
            Some(0) => Err(Failure::error(format!("{function}: value reference 0 (time) is not of type {type_name}"))),
            Some(&vr) => {
                let var = self.variable(vr)?;
                Err(Failure::error(format!(
                    "{function}: variable \"{}\" (vr {vr}) is of type {}, not {type_name}",
                    var.name,
                    var.access.type_name()
                )))
            }
        }
    }

    // ---- FMU state -------------------------------------------------------------------------

    pub fn snapshot(&self) -> Result<Box<Snapshot<M>>> {
        self.require(
            "get FMU state",
            &[State::Instantiated, State::InitializationMode, State::StepMode, State::StepFailed, State::Terminated],
        )?;
        Ok(Box::new(Snapshot {
            model: self.model.clone(),
            time: self.time,
            start_time: self.start_time,
            state: self.state,
            dirty: self.dirty,
        }))
    }

    pub fn restore(&mut self, snapshot: &Snapshot<M>) -> Result<()> {
        self.require(
            "set FMU state",
            &[State::Instantiated, State::InitializationMode, State::StepMode, State::StepFailed, State::Terminated],
        )?;
        self.model = snapshot.model.clone();
        self.time = snapshot.time;
        self.start_time = snapshot.start_time;
        self.state = snapshot.state;
        self.dirty = snapshot.dirty;
        Ok(())
    }

    /// The serialized form: the instantiation token (so a state of another model or version is
    /// refused) followed by the snapshot.
    pub fn serialize(&self, snapshot: &Snapshot<M>) -> Result<Vec<u8>> {
        postcard::to_stdvec(&(&self.token, snapshot))
            .map_err(|e| Failure::error(format!("cannot serialize the FMU state: {e}")))
    }

    pub fn deserialize(&self, bytes: &[u8]) -> Result<Box<Snapshot<M>>> {
        let (token, snapshot): (String, Snapshot<M>) = postcard::from_bytes(bytes)
            .map_err(|e| Failure::error(format!("serialized FMU state of {} bytes is not valid: {e}", bytes.len())))?;
        if token != self.token {
            return Err(Failure::error(format!(
                "serialized FMU state belongs to an FMU with token {token}, not {}",
                self.token
            )));
        }
        Ok(Box::new(snapshot))
    }
}

fn lookup<M>(vars: &[Variable<M>], vr: u32) -> Result<&Variable<M>> {
    (vr as usize)
        .checked_sub(1)
        .and_then(|i| vars.get(i))
        .ok_or_else(|| Failure::error(format!("unknown value reference {vr}")))
}

/// Run one exported call on an instance: catch unwinding, log the failure, return the status.
/// A panic puts the instance into the `Error` state.
pub fn guard<M: Model>(handle: *mut c_void, function: &str, call: impl FnOnce(&mut Instance<M>) -> Result<Status>) -> Status {
    // Safety: the host passes back the handle we returned; the magic check rejects the rest.
    let Some(instance) = (unsafe { Instance::<M>::from_handle(handle) }) else {
        return Status::Error;
    };
    if instance.log_mask & LOG_CALLS != 0 {
        instance.log(Status::Ok, "logCalls", function);
    }
    match catch_unwind(AssertUnwindSafe(|| call(&mut *instance))) {
        Ok(Ok(status)) => status,
        Ok(Err(failure)) => {
            let category = if failure.status >= Status::Error { "logStatusError" } else { "logStatusWarning" };
            instance.log(failure.status, category, &format!("{function}: {}", failure.message));
            failure.status
        }
        Err(payload) => {
            instance.state = State::Error;
            let message = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            instance.log(Status::Error, "logStatusError", &format!("{function}: the model panicked: {message}"));
            Status::Error
        }
    }
}
