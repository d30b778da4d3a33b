//! The version-independent FMU instance: the FMI state machine, checked get/set by value
//! reference, stepping, FMU state and logging. `fmi2` and `fmi3` only translate C calls to it.
//!
//! Errors in a caller's arguments (unknown value reference, NaN, a call out of order) are
//! checked before anything is written, so such a call has no effect and leaves the state as it
//! was. A model that fails (or panics) while initializing or stepping puts the instance into
//! the `Error` state, from which only get, reset and free are allowed.

use crate::description::FmiVersion;
use crate::logging::{category_bit, emit, LogSink, LOG_ALL, LOG_CALLS, LOG_CATEGORIES, LOG_ERROR};
use crate::variable::{Access, Causality, Variability, Variable};
use crate::Model;
use serde::{Deserialize, Serialize};
use std::ffi::{c_int, CString};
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

/// How a get/set call of one C type reaches the variables: FMI 2.0 Integer also reads
/// enumerations, FMI 3.0 reads them as Int64; Booleans are `int` in FMI 2.0 and `bool` in 3.0.
pub trait Kind {
    /// The element type of the C array.
    type C: Copy + std::fmt::Debug;
    const TYPE: &'static str;
    /// "get <TYPE>" and "set <TYPE>", for messages without allocating per call.
    const GET: &'static str;
    const SET: &'static str;
    /// This kind's bit in [`Permits`].
    const BIT: u8;
    fn accepts<M>(access: &Access<M>, version: FmiVersion) -> bool;
    /// Only called where `accepts` holds.
    fn read<M>(access: &Access<M>, model: &mut M) -> Self::C;
    /// Why `value` may not be written to the variable, if it may not.
    fn invalid<M>(_var: &Variable<M>, _value: Self::C) -> Option<String> {
        None
    }
    fn write<M>(access: &Access<M>, model: &mut M, value: Self::C);
    /// The independent variable `time`, where this type can hold it.
    fn time(_time: f64) -> Option<Self::C> {
        None
    }
}

pub mod kinds {
    //! The C types of get/set calls.
    use super::*;

    pub struct Float64;
    pub struct Int32;
    pub struct Int64;
    pub struct Fmi2Boolean;
    pub struct Fmi3Boolean;

    fn not_an_item<M>(access: &Access<M>, value: i64) -> Option<String> {
        match access {
            Access::Enumeration { ty, .. } if ty.item(value).is_none() => {
                Some(format!("{value} is not an item of enumeration {} ({})", ty.name, ty.listing()))
            }
            _ => None,
        }
    }

    impl Kind for Float64 {
        type C = f64;
        const TYPE: &'static str = "Float64";
        const GET: &'static str = "get Float64";
        const SET: &'static str = "set Float64";
        const BIT: u8 = 1;
        fn accepts<M>(access: &Access<M>, _: FmiVersion) -> bool {
            matches!(access, Access::Float64(_))
        }
        fn read<M>(access: &Access<M>, model: &mut M) -> f64 {
            if let Access::Float64(f) = access {
                *f(model)
            } else {
                f64::NAN
            }
        }
        fn invalid<M>(var: &Variable<M>, value: f64) -> Option<String> {
            if !value.is_finite() {
                return Some(format!("{value} is not finite"));
            }
            var.out_of_range(value)
        }
        fn write<M>(access: &Access<M>, model: &mut M, value: f64) {
            if let Access::Float64(f) = access {
                *f(model) = value;
            }
        }
        fn time(time: f64) -> Option<f64> {
            Some(time)
        }
    }

    impl Kind for Int32 {
        type C = i32;
        const TYPE: &'static str = "Int32";
        const GET: &'static str = "get Int32";
        const SET: &'static str = "set Int32";
        const BIT: u8 = 1 << 1;
        fn accepts<M>(access: &Access<M>, version: FmiVersion) -> bool {
            matches!(access, Access::Int32(_)) || (version == FmiVersion::V2 && matches!(access, Access::Enumeration { .. }))
        }
        fn read<M>(access: &Access<M>, model: &mut M) -> i32 {
            match access {
                Access::Int32(f) => *f(model),
                Access::Enumeration { get, .. } => get(model) as i32,
                _ => 0,
            }
        }
        fn invalid<M>(var: &Variable<M>, value: i32) -> Option<String> {
            not_an_item(&var.access, value as i64).or_else(|| var.out_of_range(value as f64))
        }
        fn write<M>(access: &Access<M>, model: &mut M, value: i32) {
            match access {
                Access::Int32(f) => *f(model) = value,
                Access::Enumeration { set, .. } => set(model, value as i64),
                _ => {}
            }
        }
    }

    impl Kind for Int64 {
        type C = i64;
        const TYPE: &'static str = "Int64";
        const GET: &'static str = "get Int64";
        const SET: &'static str = "set Int64";
        const BIT: u8 = 1 << 2;
        fn accepts<M>(access: &Access<M>, version: FmiVersion) -> bool {
            version == FmiVersion::V3 && matches!(access, Access::Enumeration { .. })
        }
        fn read<M>(access: &Access<M>, model: &mut M) -> i64 {
            match access {
                Access::Enumeration { get, .. } => get(model),
                _ => 0,
            }
        }
        fn invalid<M>(var: &Variable<M>, value: i64) -> Option<String> {
            not_an_item(&var.access, value)
        }
        fn write<M>(access: &Access<M>, model: &mut M, value: i64) {
            if let Access::Enumeration { set, .. } = access {
                set(model, value)
            }
        }
    }

    macro_rules! boolean_kind {
        ($kind:ident, $c:ty, $bit:expr) => {
            impl Kind for $kind {
                type C = $c;
                const TYPE: &'static str = "Boolean";
                const GET: &'static str = "get Boolean";
                const SET: &'static str = "set Boolean";
                const BIT: u8 = $bit;
                fn accepts<M>(access: &Access<M>, _: FmiVersion) -> bool {
                    matches!(access, Access::Boolean(_))
                }
                fn read<M>(access: &Access<M>, model: &mut M) -> $c {
                    match access {
                        Access::Boolean(f) => *f(model) as $c,
                        _ => 0,
                    }
                }
                fn write<M>(access: &Access<M>, model: &mut M, value: $c) {
                    if let Access::Boolean(f) = access {
                        *f(model) = value != 0;
                    }
                }
            }
        };
    }
    boolean_kind!(Fmi2Boolean, c_int, 1 << 3);
    boolean_kind!(Fmi3Boolean, u8, 1 << 4);
}

/// What set may do with each variable (value reference − 1), a byte each: the kinds of call that
/// reach it ([`Kind::BIT`]) and whether it may be set before and after initialization. Worked
/// out once from the table, so that a set's checks read a byte per value, not the variable's
/// row (which the writes read after them); a refused call is explained from the row (the same
/// rules).
struct Permits(Vec<u8>);

const SET_BEFORE_INIT: u8 = 1 << 6;
const SET_AFTER_INIT: u8 = 1 << 7;

impl Permits {
    fn of<M>(vars: &[Variable<M>], version: FmiVersion) -> Permits {
        use kinds::*;
        Permits(
            vars.iter()
                .map(|v| {
                    let a = &v.access;
                    let kinds = [
                        (Float64::accepts(a, version), Float64::BIT),
                        (Int32::accepts(a, version), Int32::BIT),
                        (Int64::accepts(a, version), Int64::BIT),
                        (Fmi2Boolean::accepts(a, version), Fmi2Boolean::BIT),
                        (Fmi3Boolean::accepts(a, version), Fmi3Boolean::BIT),
                    ];
                    let (before, after) = settable(v);
                    kinds.iter().filter(|(accepts, _)| *accepts).fold(0, |bits, (_, bit)| bits | bit)
                        | if before { SET_BEFORE_INIT } else { 0 }
                        | if after { SET_AFTER_INIT } else { 0 }
                })
                .collect(),
        )
    }

    /// The permits of `vr`; none for 0 (time) and for an unknown reference.
    #[inline]
    fn at(&self, vr: u32) -> u8 {
        (vr as usize).checked_sub(1).and_then(|i| self.0.get(i)).copied().unwrap_or(0)
    }
}

/// Whether `var` may be set (before initialization, after it): an input always, a parameter
/// before and a tunable one after too, anything else before if it has a start value.
fn settable<M>(var: &Variable<M>) -> (bool, bool) {
    match var.causality {
        Causality::Input => (true, true),
        Causality::Parameter => (true, var.variability == Variability::Tunable),
        _ => (var.has_start(), false),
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

/// One FMU instance.
pub struct Instance<M: Model> {
    pub name: String,
    pub(crate) c_name: CString,
    pub version: FmiVersion,
    /// GUID (FMI 2.0) or instantiationToken (FMI 3.0) this instance was created with.
    token: String,
    vars: Vec<Variable<M>>,
    permits: Permits,
    model: M,
    time: f64,
    start_time: f64,
    pub state: State,
    /// A value was set since the outputs were last computed.
    dirty: bool,
    logger: LogSink,
    pub(crate) log_mask: u8,
    pub resource_dir: Option<PathBuf>,
}

// SAFETY: the logger environment is an opaque pointer the host gave us for use from any thread;
// FMI allows calls from any thread as long as one instance is not used by two at once.
unsafe impl<M: Model> Send for Instance<M> {}

impl<M: Model> Instance<M> {
    pub fn new(
        name: &str,
        version: FmiVersion,
        token: String,
        logger: LogSink,
        logging_on: bool,
        resource_dir: Option<PathBuf>,
    ) -> Box<Self> {
        let mut model = M::new();
        let _ = model.initialize();
        model.update_outputs();
        let vars = M::variables();
        Box::new(Instance {
            name: name.to_string(),
            c_name: CString::new(name.replace('\0', "")).unwrap_or_default(),
            version,
            token,
            permits: Permits::of(&vars, version),
            vars,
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

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn token(&self) -> &str {
        &self.token
    }

    // ---- logging ---------------------------------------------------------------------------

    pub fn log(&self, status: Status, category: &str, message: &str) {
        let enabled = category_bit(category).is_none_or(|bit| self.log_mask & bit != 0);
        if enabled || status >= Status::Error {
            emit(self.logger, &self.c_name, status as c_int, category, message);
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

    /// `tolerance`: the importer's relative tolerance (toleranceDefined), which is the
    /// experiment's: it becomes the model's integrator tolerance, its `rtol` parameter (every
    /// model that integrates has one), over that parameter's value.
    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>, tolerance: Option<f64>) -> Result<()> {
        self.require("setup experiment", &[State::Instantiated])?;
        if !start_time.is_finite() {
            return Err(Failure::error(format!("start time {start_time} is not finite")));
        }
        if let Some(stop) = stop_time {
            if !(stop >= start_time) {
                return Err(Failure::error(format!("stop time {stop} is before start time {start_time}")));
            }
        }
        let rtol = self.vars.iter().find(|v| v.name == crate::variable::RTOL && v.causality == Causality::Parameter);
        match (tolerance, rtol) {
            (Some(tol), Some(var @ Variable { access: Access::Float64(field), .. }))
                if tol.is_finite() && var.out_of_range(tol).is_none() =>
            {
                *field(&mut self.model) = tol;
                self.log(Status::Ok, "logEvents", &format!("rtol = {tol}: the importer's tolerance"));
            }
            (Some(tol), Some(var)) => {
                let (min, max) = var.range.unwrap_or((0.0, 0.0));
                self.log(
                    Status::Warning,
                    "logStatusWarning",
                    &format!("tolerance {tol} left unused: rtol is declared within [{min}, {max}]"),
                )
            }
            // A model without an integrator has no use for it.
            _ => {}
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
        self.model = M::new();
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
            return Err(Failure::error(format!("do step: communication point {current_time} and step size {step} must be finite")));
        }
        if step <= 0.0 {
            return Err(Failure::error(format!("do step: step size {step} must be positive")));
        }
        let tolerance = 1e-9 * self.time.abs().max(1.0);
        if (current_time - self.time).abs() > tolerance {
            return Err(Failure::error(format!("do step: communication point {current_time} does not match the FMU's time {}", self.time)));
        }
        // A step the model refuses up front changes nothing (the instance stays in step mode).
        self.model.check_step(current_time, step).map_err(|m| Failure::error(format!("do step: {m}")))?;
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

    fn refresh(&mut self) -> Result<()> {
        if self.dirty {
            if self.before_initialization() {
                self.model.initialize().map_err(|m| Failure::error(format!("initialization failed: {m}")))?;
            }
            self.model.update_outputs();
            self.dirty = false;
        }
        Ok(())
    }

    pub const GET_STATES: [State; 5] = [State::InitializationMode, State::StepMode, State::StepFailed, State::Terminated, State::Error];
    pub const SET_STATES: [State; 3] = [State::Instantiated, State::InitializationMode, State::StepMode];

    /// The variable at `vr`, checked to be of kind `K`.
    fn typed<K: Kind>(&self, vr: u32) -> Result<&Variable<M>> {
        typed::<M, K>(&self.vars, self.version, vr)
    }

    pub fn get<K: Kind>(&mut self, vrs: &[u32], values: &mut [K::C]) -> Result<()> {
        self.require(K::GET, &Self::GET_STATES)?;
        if vrs.len() != values.len() {
            return Err(Failure::error(format!("get {}: {} value references but room for {} values", K::TYPE, vrs.len(), values.len())));
        }
        // One pass: a bad reference fails the call, and what was written before it is only
        // the caller's buffer (the instance is unchanged).
        self.refresh()?;
        // The variable's row is read anyway (its accessor), so its type is checked there: the
        // permits would be a second load.
        for (vr, value) in vrs.iter().zip(values.iter_mut()) {
            *value = if *vr == 0 {
                K::time(self.time).ok_or_else(|| Failure::error(format!("value reference 0 (time) is not of type {}", K::TYPE)))?
            } else {
                let var = typed::<M, K>(&self.vars, self.version, *vr)?;
                K::read(&var.access, &mut self.model)
            };
        }
        Ok(())
    }

    /// Why `var` cannot be set now, if it cannot.
    fn refuse_set(&self, vr: u32, var: &Variable<M>) -> Option<String> {
        let (before, after) = settable(var);
        let ok = if self.before_initialization() { before } else { after };
        (!ok).then(|| {
            format!(
                "variable \"{}\" (vr {vr}, causality {:?}, variability {:?}) cannot be set in state {:?}",
                var.name, var.causality, var.variability, self.state
            )
        })
    }

    fn before_initialization(&self) -> bool {
        matches!(self.state, State::Instantiated | State::InitializationMode)
    }

    /// The permit a set needs in the current state.
    fn settable_bit(&self) -> u8 {
        if self.before_initialization() {
            SET_BEFORE_INIT
        } else {
            SET_AFTER_INIT
        }
    }

    pub fn set<K: Kind>(&mut self, vrs: &[u32], values: &[K::C]) -> Result<()> {
        self.require(K::SET, &Self::SET_STATES)?;
        if vrs.len() != values.len() {
            return Err(Failure::error(format!("set {}: {} value references but {} values", K::TYPE, vrs.len(), values.len())));
        }
        // Check everything first so that a refused call changes nothing.
        let settable = self.settable_bit();
        for (vr, value) in vrs.iter().zip(values) {
            let permits = self.permits.at(*vr);
            if permits & K::BIT == 0 || permits & settable == 0 || K::invalid(&self.vars[*vr as usize - 1], *value).is_some() {
                return Err(self.refusal::<K>(*vr, *value));
            }
        }
        for (vr, value) in vrs.iter().zip(values) {
            K::write(&self.vars[*vr as usize - 1].access, &mut self.model, *value);
        }
        self.dirty = true;
        Ok(())
    }

    /// Why `value` cannot be set at `vr` (the permits said it cannot).
    #[cold]
    fn refusal<K: Kind>(&self, vr: u32, value: K::C) -> Failure {
        if vr == 0 {
            return Failure::error("value reference 0 is the independent variable time and cannot be set");
        }
        let var = match self.typed::<K>(vr) {
            Ok(var) => var,
            Err(failure) => return failure,
        };
        if let Some(why) = self.refuse_set(vr, var) {
            return Failure::error(why);
        }
        match K::invalid(var, value) {
            Some(why) => Failure::error(format!("value for variable \"{}\" (vr {vr}): {why}", var.name)),
            None => Failure::error(format!("variable \"{}\" (vr {vr}) cannot be set", var.name)),
        }
    }

    /// Get or set of a type this ABI's models never have (FMI 2.0 String, FMI 3.0 Float32, ...):
    /// an empty call is fine, any value reference is an error naming the variable.
    pub fn reject_type(&self, function: &str, vrs: &[u32], type_name: &str, allowed: &[State]) -> Result<()> {
        self.require(function, allowed)?;
        match vrs.first() {
            None => Ok(()),
            Some(0) => Err(Failure::error(format!("{function}: value reference 0 (time) is not of type {type_name}"))),
            Some(&vr) => {
                let var = lookup(&self.vars, vr)?;
                Err(Failure::error(format!(
                    "{function}: variable \"{}\" (vr {vr}) is of type {}, not {type_name}",
                    var.name,
                    var.access.type_name()
                )))
            }
        }
    }

    // ---- FMU state -------------------------------------------------------------------------

    const STATE_STATES: [State; 5] =
        [State::Instantiated, State::InitializationMode, State::StepMode, State::StepFailed, State::Terminated];

    pub fn snapshot(&self) -> Result<Box<Snapshot<M>>> {
        self.require("get FMU state", &Self::STATE_STATES)?;
        Ok(Box::new(Snapshot {
            model: self.model.clone(),
            time: self.time,
            start_time: self.start_time,
            state: self.state,
            dirty: self.dirty,
        }))
    }

    pub fn restore(&mut self, snapshot: &Snapshot<M>) -> Result<()> {
        self.require("set FMU state", &Self::STATE_STATES)?;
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
        postcard::to_stdvec(&(&self.token, snapshot)).map_err(|e| Failure::error(format!("cannot serialize the FMU state: {e}")))
    }

    pub fn deserialize(&self, bytes: &[u8]) -> Result<Box<Snapshot<M>>> {
        let (token, snapshot): (String, Snapshot<M>) = postcard::from_bytes(bytes)
            .map_err(|e| Failure::error(format!("serialized FMU state of {} bytes is not valid: {e}", bytes.len())))?;
        if token != self.token {
            return Err(Failure::error(format!("serialized FMU state belongs to an FMU with token {token}, not {}", self.token)));
        }
        Ok(Box::new(snapshot))
    }
}

/// The variable at `vr`, checked to be of kind `K`.
#[inline]
fn typed<M, K: Kind>(vars: &[Variable<M>], version: FmiVersion, vr: u32) -> Result<&Variable<M>> {
    let var = lookup(vars, vr)?;
    if K::accepts(&var.access, version) {
        Ok(var)
    } else {
        Err(Failure::error(format!("variable \"{}\" (vr {vr}) is of type {}, not {}", var.name, var.access.type_name(), K::TYPE)))
    }
}

#[inline]
fn lookup<M>(vars: &[Variable<M>], vr: u32) -> Result<&Variable<M>> {
    (vr as usize).checked_sub(1).and_then(|i| vars.get(i)).ok_or_else(|| Failure::error(format!("unknown value reference {vr}")))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{DefaultExperiment, Variable};

    use crate::testing::Mode;

    /// A variable of every causality, variability and type the tables have.
    #[derive(Clone, Default, Serialize, Deserialize)]
    struct Every {
        x: [f64; 4],
        n: [i32; 2],
        b: [bool; 2],
        mode: [Mode; 3],
    }

    impl Model for Every {
        const NAME: &'static str = "Every";
        const DESCRIPTION: &'static str = "test model";
        const DEFAULT_EXPERIMENT: DefaultExperiment = crate::testing::EXPERIMENT;

        fn variables() -> Vec<Variable<Self>> {
            type V = Variable<Every>;
            vec![
                V::parameter("fixed", 0.0, "m", "a fixed parameter", |m| &mut m.x[0]).within((-10.0, 10.0)),
                V::parameter("tuned", 0.0, "m", "a tunable parameter", |m| &mut m.x[1]).within((-10.0, 10.0)).tunable(),
                V::input("u", 0.0, "N", "an input", |m| &mut m.x[2]),
                V::output("y", "m", "an output", |m| &mut m.x[3]),
                V::integer_parameter("n", 0, "a count", |m| &mut m.n[0]).within((0.0, 100.0)),
                V::integer_output("count", "a counted output", |m| &mut m.n[1]),
                V::boolean_parameter("on", false, "a switch", |m| &mut m.b[0]),
                V::boolean_output("flag", "a flag", |m| &mut m.b[1]),
                V::enumeration_parameter("design", Mode::Slow, "a design", |m| &mut m.mode[0]),
                V::enumeration_input("mode", Mode::Slow, "a mode", |m| &mut m.mode[1]),
                V::enumeration_output("state", "a state", |m| &mut m.mode[2]),
            ]
        }

        fn do_step(&mut self, _: f64, _: f64) -> std::result::Result<(), String> {
            Ok(())
        }
    }

    /// Whether set of kind K may reach `vr` in the instance's state by the variable's row (the
    /// rules `Permits` packs).
    fn by_row<K: Kind>(i: &Instance<Every>, vr: u32) -> bool {
        vr != 0 && i.typed::<K>(vr).is_ok_and(|var| i.refuse_set(vr, var).is_none())
    }

    fn by_permits<K: Kind>(i: &Instance<Every>, vr: u32) -> bool {
        let permits = i.permits.at(vr);
        permits & K::BIT != 0 && permits & i.settable_bit() != 0
    }

    #[test]
    fn the_permits_of_set_are_the_rules_of_the_variables_rows() {
        use kinds::*;
        for version in [FmiVersion::V2, FmiVersion::V3] {
            let mut i = Instance::<Every>::new("every", version, String::new(), LogSink::None, false, None);
            let mut allowed = 0;
            for state in [State::Instantiated, State::InitializationMode, State::StepMode, State::Terminated] {
                i.state = state;
                for vr in 0..=13 {
                    let pairs = [
                        (by_row::<Float64>(&i, vr), by_permits::<Float64>(&i, vr)),
                        (by_row::<Int32>(&i, vr), by_permits::<Int32>(&i, vr)),
                        (by_row::<Int64>(&i, vr), by_permits::<Int64>(&i, vr)),
                        (by_row::<Fmi2Boolean>(&i, vr), by_permits::<Fmi2Boolean>(&i, vr)),
                        (by_row::<Fmi3Boolean>(&i, vr), by_permits::<Fmi3Boolean>(&i, vr)),
                    ];
                    for (kind, (row, permits)) in pairs.iter().enumerate() {
                        assert_eq!(row, permits, "{version:?}, {state:?}, vr {vr}, kind {kind}");
                        allowed += usize::from(*row);
                    }
                }
            }
            // Not vacuous: before initialization (two states) fixed, tuned, u, n, design, mode
            // and on (the enumerations as Int32 in FMI 2 and Int64 in 3; the Boolean by both
            // Boolean kinds): 8 each. After it tuned, u and mode (3), in step mode and after
            // termination alike: which state allows a set at all is `require`'s.
            assert_eq!(allowed, 2 * 8 + 3 + 3, "{version:?}");
        }
    }

    #[test]
    fn a_refused_set_changes_nothing_and_says_why() {
        let mut i = Instance::<Every>::new("every", FmiVersion::V2, String::new(), LogSink::None, false, None);
        let cases: [(&[u32], &[f64], &str); 4] = [
            (&[3, 0], &[1.0, 2.0], "value reference 0 is the independent variable time"),
            (&[3, 99], &[1.0, 2.0], "unknown value reference 99"),
            (&[3, 5], &[1.0, 2.0], "variable \"n\" (vr 5) is of type Int32, not Float64"),
            (&[3, 3], &[1.0, f64::NAN], "value for variable \"u\" (vr 3): NaN is not finite"),
        ];
        for (vrs, values, message) in cases {
            let failure = i.set::<kinds::Float64>(vrs, values).unwrap_err();
            assert!(failure.message.contains(message), "{}", failure.message);
            assert_eq!(i.model.x[2], 0.0, "nothing written");
        }
        i.state = State::StepMode;
        let failure = i.set::<kinds::Float64>(&[1], &[1.0]).unwrap_err();
        assert!(
            failure.message.contains("variable \"fixed\" (vr 1, causality Parameter, variability Fixed) cannot be set"),
            "{}",
            failure.message
        );
        i.set::<kinds::Float64>(&[2, 3], &[4.0, 5.0]).unwrap();
        assert_eq!((i.model.x[1], i.model.x[2]), (4.0, 5.0));
        // Beyond the declared range, in step mode as before initialization: refused by name.
        let failure = i.set::<kinds::Float64>(&[2, 3], &[10.5, 6.0]).unwrap_err();
        assert!(
            failure.message.contains("value for variable \"tuned\" (vr 2): 10.5 is outside its declared range [-10, 10]"),
            "{}",
            failure.message
        );
        assert_eq!((i.model.x[1], i.model.x[2]), (4.0, 5.0), "nothing written");
        i.set::<kinds::Float64>(&[2], &[-10.0]).unwrap();
        i.state = State::InitializationMode;
        let failure = i.set::<kinds::Int32>(&[5], &[101]).unwrap_err();
        assert!(failure.message.contains("variable \"n\" (vr 5): 101 is outside its declared range [0, 100]"), "{}", failure.message);
    }
}
