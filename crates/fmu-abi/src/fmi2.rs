//! FMI 2.0 co-simulation: the generic bodies of every function of the interface.
//! [`export_fmi2!`](crate::export_fmi2) stamps out the `#[no_mangle]` symbols for one model and
//! checks each against its `fmi_types::fmi2` signature at compile time.

use crate::call::guard;
use crate::description::{self, FmiVersion};
use crate::ffi::{categories, out, slice, slice_mut, string};
use crate::instance::{kinds, Failure, Instance, Kind, Result, Snapshot, State, Status};
use crate::logging::{emit, LogSink};
use crate::{handle, resource, Model};
use fmi_types::fmi2::{self, Boolean, CallbackFunctions, Component, FmuState, StatusKind};
use std::ffi::{c_char, c_int, c_uint, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

fn ok(r: Result<()>) -> Result<Status> {
    r.map(|_| Status::Ok)
}

/// # Safety
/// `c` must be a handle this library returned (or anything else, which is refused), used by
/// one thread at a time.
unsafe fn call<M: Model>(c: Component, function: &str, body: impl FnOnce(&mut Instance<M>) -> Result<Status>) -> fmi2::Status {
    // SAFETY: forwarded contract.
    unsafe { guard::<M>(c, function, body) as fmi2::Status }
}

// ---- instantiation -------------------------------------------------------------------------

/// # Safety
/// Arguments as in the FMI 2.0 standard; invalid ones are refused with a log message.
pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2::String,
    fmu_type: fmi2::Type,
    guid: fmi2::String,
    resource_location: fmi2::String,
    functions: *const CallbackFunctions,
    _visible: Boolean,
    logging_on: Boolean,
) -> Component {
    // SAFETY: a non-null callback struct is the host's, valid for the instance's lifetime.
    let Some(functions) = (unsafe { functions.as_ref() }) else {
        return std::ptr::null_mut();
    };
    let sink = match functions.logger {
        Some(callback) => LogSink::Fmi2 { callback, environment: functions.component_environment },
        None => LogSink::None,
    };
    let attempt = catch_unwind(AssertUnwindSafe(|| -> std::result::Result<Component, (String, String)> {
        // SAFETY: strings are NUL-terminated or NULL by the host's contract.
        let name = unsafe { string(instance_name, "instanceName") }.map_err(|f| (String::new(), f.message))?;
        let fail = |message: String| (name.clone(), message);
        if name.trim().is_empty() {
            return Err(fail("fmi2Instantiate: instanceName must not be empty".into()));
        }
        if fmu_type != fmi2::CO_SIMULATION {
            return Err(fail(format!("fmi2Instantiate: {} supports co-simulation only (fmuType = {fmu_type})", M::NAME)));
        }
        // SAFETY: as above.
        let given = unsafe { string(guid, "fmuGUID") }.map_err(|f| fail(f.message))?;
        let token = description::token::<M>(FmiVersion::V2).map_err(fail)?;
        if given != token {
            return Err(fail(format!("fmi2Instantiate: GUID {given} does not match {} ({token})", M::NAME)));
        }
        let resources = if resource_location.is_null() {
            None
        } else {
            // SAFETY: as above.
            let uri = unsafe { string(resource_location, "fmuResourceLocation") }.map_err(|f| fail(f.message))?;
            Some(resource::path_from_uri(&uri).map_err(|e| fail(format!("fmi2Instantiate: {e}")))?)
        };
        let instance = Instance::<M>::new(&name, FmiVersion::V2, token, sink, logging_on != 0, resources);
        instance.log(Status::Ok, "logEvents", "instantiated (FMI 2.0 co-simulation)");
        handle::register(instance)
            .ok_or_else(|| fail(format!("fmi2Instantiate: {} instances are alive, the most one library holds", handle::CAPACITY)))
    }));
    match attempt {
        Ok(Ok(component)) => component,
        Ok(Err((name, message))) => {
            emit(sink, &CString::new(name).unwrap_or_default(), Status::Error as c_int, "logStatusError", &message);
            std::ptr::null_mut()
        }
        Err(_) => std::ptr::null_mut(),
    }
}

/// Free an instance; a handle that is not live is ignored.
pub fn free_instance<M: Model>(c: Component) {
    if let Some(instance) = handle::release::<M>(c) {
        let _ = catch_unwind(AssertUnwindSafe(move || drop(instance)));
    }
}

// ---- bodies of the remaining functions -----------------------------------------------------

/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn set_debug_logging<M: Model>(c: Component, on: Boolean, n: usize, cats: *const fmi2::String) -> fmi2::Status {
    // SAFETY: FMI 2.0 arguments (`cats` holds `n` strings) by the caller's contract.
    unsafe { call::<M>(c, "fmi2SetDebugLogging", |i| ok(i.set_debug_logging(on != 0, &categories(cats, n)?))) }
}

/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn setup_experiment<M: Model>(
    c: Component,
    tolerance_defined: Boolean,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: Boolean,
    stop_time: f64,
) -> fmi2::Status {
    let stop = (stop_time_defined != 0).then_some(stop_time);
    let tolerance = (tolerance_defined != 0).then_some(tolerance);
    // SAFETY: the handle is checked by `call`.
    unsafe { call::<M>(c, "fmi2SetupExperiment", |i| ok(i.setup_experiment(start_time, stop, tolerance))) }
}

/// The functions that take only the instance.
///
/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn lifecycle<M: Model>(c: Component, function: &str, body: fn(&mut Instance<M>) -> Result<()>) -> fmi2::Status {
    // SAFETY: the handle is checked by `call`.
    unsafe { call::<M>(c, function, |i| ok(body(i))) }
}

/// # Safety
/// FMI 2.0 arguments: `vr` and `value` hold `nvr` elements.
pub unsafe fn get<M: Model, K: Kind>(c: Component, function: &str, vr: *const c_uint, nvr: usize, value: *mut K::C) -> fmi2::Status {
    // SAFETY: both arrays hold `nvr` elements by the caller's contract; NULL is refused.
    unsafe { call::<M>(c, function, |i| ok(i.get::<K>(slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?))) }
}

/// # Safety
/// FMI 2.0 arguments: `vr` and `value` hold `nvr` elements.
pub unsafe fn set<M: Model, K: Kind>(c: Component, function: &str, vr: *const c_uint, nvr: usize, value: *const K::C) -> fmi2::Status {
    // SAFETY: as in `get`.
    unsafe { call::<M>(c, function, |i| ok(i.set::<K>(slice(vr, nvr, "vr")?, slice(value, nvr, "value")?))) }
}

/// fmi2GetString / fmi2SetString: these models have no String variables.
///
/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn strings<M: Model>(c: Component, function: &str, vr: *const c_uint, nvr: usize, get: bool) -> fmi2::Status {
    let states: &[State] = if get { &Instance::<M>::GET_STATES } else { &Instance::<M>::SET_STATES };
    // SAFETY: `vr` holds `nvr` elements by the caller's contract.
    unsafe { call::<M>(c, function, |i| ok(i.reject_type(function, slice(vr, nvr, "vr")?, "String", states))) }
}

/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn do_step<M: Model>(c: Component, t: f64, h: f64, _no_set_prior: Boolean) -> fmi2::Status {
    // SAFETY: the handle is checked by `call`.
    unsafe { call::<M>(c, "fmi2DoStep", |i| ok(i.do_step(t, h))) }
}

/// Write a snapshot into a host's state slot: a non-NULL state may be overwritten (FMI 2.0
/// §2.1.8), a NULL one gets a new box.
///
/// # Safety
/// A non-null `*slot` must be a state of this model from get or deserialize.
unsafe fn store<M: Model>(slot: &mut FmuState, snapshot: Box<Snapshot<M>>) {
    // SAFETY: a non-null slot holds a Box<Snapshot<M>> we gave out (caller's contract).
    match unsafe { (*slot as *mut Snapshot<M>).as_mut() } {
        Some(existing) => *existing = *snapshot,
        None => *slot = Box::into_raw(snapshot) as FmuState,
    }
}

/// # Safety
/// A non-null `state` must be a state of this model from get or deserialize.
unsafe fn snapshot<'a, M: Model>(state: FmuState) -> Result<&'a Snapshot<M>> {
    // SAFETY: the caller's contract.
    unsafe { (state as *const Snapshot<M>).as_ref() }.ok_or_else(|| Failure::error("FMUstate is NULL"))
}

/// fmi2GetFMUstate / fmi3GetFMUState.
///
/// # Safety
/// `state` is null or points to NULL or to a state from get or deserialize of this model.
pub unsafe fn get_fmu_state<M: Model>(c: Component, function: &str, state: *mut FmuState) -> c_int {
    // SAFETY: the pointers' validity is the caller's contract; NULL is refused.
    unsafe {
        call::<M>(c, function, |i| {
            let slot = out(state, "FMUstate")?;
            store(slot, i.snapshot()?);
            Ok(Status::Ok)
        })
    }
}

/// # Safety
/// `state` must be NULL or come from get or deserialize of this model.
pub unsafe fn set_fmu_state<M: Model>(c: Component, function: &str, state: FmuState) -> c_int {
    // SAFETY: the caller's contract.
    unsafe { call::<M>(c, function, |i| ok(i.restore(snapshot(state)?))) }
}

/// # Safety
/// `state` must be null or point to NULL or to a state from get or deserialize.
pub unsafe fn free_fmu_state<M: Model>(c: Component, function: &str, state: *mut FmuState) -> c_int {
    // SAFETY: the caller's contract; the box is ours and is dropped once (the slot is nulled).
    unsafe {
        call::<M>(c, function, |_| {
            if let Some(slot) = state.as_mut() {
                if !slot.is_null() {
                    drop(Box::from_raw(*slot as *mut Snapshot<M>));
                    *slot = std::ptr::null_mut();
                }
            }
            Ok(Status::Ok)
        })
    }
}

/// # Safety
/// As [`set_fmu_state`]; `size` writable.
pub unsafe fn serialized_size<M: Model>(c: Component, function: &str, state: FmuState, size: *mut usize) -> c_int {
    // SAFETY: the caller's contract.
    unsafe {
        call::<M>(c, function, |i| {
            *out(size, "size")? = i.serialize(snapshot(state)?)?.len();
            Ok(Status::Ok)
        })
    }
}

/// # Safety
/// As [`set_fmu_state`]; `bytes` holds `size` writable bytes.
pub unsafe fn serialize<M: Model>(c: Component, function: &str, state: FmuState, bytes: *mut u8, size: usize) -> c_int {
    // SAFETY: the caller's contract; we write at most `size` bytes.
    unsafe {
        call::<M>(c, function, |i| {
            let data = i.serialize(snapshot(state)?)?;
            if size < data.len() {
                return Err(Failure::error(format!("buffer of {size} bytes is too small for {} bytes", data.len())));
            }
            slice_mut(bytes, data.len(), "serializedState")?.copy_from_slice(&data);
            Ok(Status::Ok)
        })
    }
}

/// # Safety
/// `bytes` holds `size` bytes; `state` is writable.
pub unsafe fn deserialize<M: Model>(c: Component, function: &str, bytes: *const u8, size: usize, state: *mut FmuState) -> c_int {
    // SAFETY: the caller's contract.
    unsafe {
        call::<M>(c, function, |i| {
            let snapshot = i.deserialize(slice(bytes, size, "serializedState")?)?;
            store(out(state, "FMUstate")?, snapshot);
            Ok(Status::Ok)
        })
    }
}

/// A function whose capability is declared false in the model description.
///
/// # Safety
/// FMI arguments.
pub unsafe fn unsupported<M: Model>(c: Component, function: &str, capability: &str) -> c_int {
    // SAFETY: the handle is checked by `call`.
    unsafe { call::<M>(c, function, |_| Err(Failure::error(format!("not supported: {capability}")))) }
}

/// # Safety
/// `value` writable.
pub unsafe fn get_real_status<M: Model>(c: Component, kind: StatusKind, value: *mut f64) -> fmi2::Status {
    // SAFETY: the caller's contract; NULL is refused.
    unsafe {
        call::<M>(c, "fmi2GetRealStatus", |i| {
            if kind != fmi2::LAST_SUCCESSFUL_TIME {
                return Err(Failure::error(format!("status kind {kind} has no Real value")));
            }
            *out(value, "value")? = i.time();
            Ok(Status::Ok)
        })
    }
}

/// # Safety
/// `value` writable.
pub unsafe fn get_boolean_status<M: Model>(c: Component, kind: StatusKind, value: *mut Boolean) -> fmi2::Status {
    // SAFETY: the caller's contract; NULL is refused.
    unsafe {
        call::<M>(c, "fmi2GetBooleanStatus", |i| {
            if kind != fmi2::TERMINATED {
                return Err(Failure::error(format!("status kind {kind} has no Boolean value")));
            }
            *out(value, "value")? = (i.state == State::Terminated) as Boolean;
            Ok(Status::Ok)
        })
    }
}

pub use kinds::{Float64 as RealKind, Int32 as IntegerKind};
pub type BooleanKind = kinds::Fmi2Boolean;
/// For the macro: `c_char` buffers of the state functions are bytes.
pub type Bytes = c_char;

/// Exports the FMI 2.0 co-simulation functions for a model; see [`crate::export_fmu!`]. Each
/// symbol is checked against its `fmi_types::fmi2` signature.
#[macro_export]
macro_rules! export_fmi2 {
    ($m:ty) => {
        const _: () = {
            use ::std::ffi::{c_char, c_int, c_uint};
            use $crate::fmi2 as f2;
            use $crate::fmi_types::fmi2::{self as t, Boolean as B, CallbackFunctions, Component as C, FmuState as S, Status as R, String as Str};
            use $crate::instance::Instance;

            $crate::__export_fn!(fmi2GetTypesPlatform: t::GetTypesPlatform = () -> *const c_char { c"default".as_ptr() });
            $crate::__export_fn!(fmi2GetVersion: t::GetVersion = () -> *const c_char { c"2.0".as_ptr() });
            $crate::__export_fn!(fmi2SetDebugLogging: t::SetDebugLogging = (c: C, on: B, n: usize, cats: *const Str) -> R {
                f2::set_debug_logging::<$m>(c, on, n, cats)
            });
            $crate::__export_fn!(fmi2Instantiate: t::Instantiate = (name: Str, ty: c_int, guid: Str, res: Str, cb: *const CallbackFunctions, vis: B, log: B) -> C {
                f2::instantiate::<$m>(name, ty, guid, res, cb, vis, log)
            });
            $crate::__export_fn!(fmi2FreeInstance: t::FreeInstance = (c: C) { f2::free_instance::<$m>(c) });
            $crate::__export_fn!(fmi2SetupExperiment: t::SetupExperiment = (c: C, tol_def: B, tol: f64, start: f64, stop_def: B, stop: f64) -> R {
                f2::setup_experiment::<$m>(c, tol_def, tol, start, stop_def, stop)
            });
            $crate::__export_fn!(fmi2EnterInitializationMode: t::ComponentCall = (c: C) -> R {
                f2::lifecycle::<$m>(c, "fmi2EnterInitializationMode", Instance::enter_initialization_mode)
            });
            $crate::__export_fn!(fmi2ExitInitializationMode: t::ComponentCall = (c: C) -> R {
                f2::lifecycle::<$m>(c, "fmi2ExitInitializationMode", Instance::exit_initialization_mode)
            });
            $crate::__export_fn!(fmi2Terminate: t::ComponentCall = (c: C) -> R { f2::lifecycle::<$m>(c, "fmi2Terminate", Instance::terminate) });
            $crate::__export_fn!(fmi2Reset: t::ComponentCall = (c: C) -> R { f2::lifecycle::<$m>(c, "fmi2Reset", Instance::reset) });
            $crate::__export_fn!(fmi2GetReal: t::GetReal = (c: C, vr: *const c_uint, n: usize, v: *mut f64) -> R {
                f2::get::<$m, f2::RealKind>(c, "fmi2GetReal", vr, n, v)
            });
            $crate::__export_fn!(fmi2GetInteger: t::GetInteger = (c: C, vr: *const c_uint, n: usize, v: *mut c_int) -> R {
                f2::get::<$m, f2::IntegerKind>(c, "fmi2GetInteger", vr, n, v)
            });
            $crate::__export_fn!(fmi2GetBoolean: t::GetBoolean = (c: C, vr: *const c_uint, n: usize, v: *mut B) -> R {
                f2::get::<$m, f2::BooleanKind>(c, "fmi2GetBoolean", vr, n, v)
            });
            $crate::__export_fn!(fmi2GetString: t::GetString = (c: C, vr: *const c_uint, n: usize, _v: *mut Str) -> R {
                f2::strings::<$m>(c, "fmi2GetString", vr, n, true)
            });
            $crate::__export_fn!(fmi2SetReal: t::SetReal = (c: C, vr: *const c_uint, n: usize, v: *const f64) -> R {
                f2::set::<$m, f2::RealKind>(c, "fmi2SetReal", vr, n, v)
            });
            $crate::__export_fn!(fmi2SetInteger: t::SetInteger = (c: C, vr: *const c_uint, n: usize, v: *const c_int) -> R {
                f2::set::<$m, f2::IntegerKind>(c, "fmi2SetInteger", vr, n, v)
            });
            $crate::__export_fn!(fmi2SetBoolean: t::SetBoolean = (c: C, vr: *const c_uint, n: usize, v: *const B) -> R {
                f2::set::<$m, f2::BooleanKind>(c, "fmi2SetBoolean", vr, n, v)
            });
            $crate::__export_fn!(fmi2SetString: t::SetString = (c: C, vr: *const c_uint, n: usize, _v: *const Str) -> R {
                f2::strings::<$m>(c, "fmi2SetString", vr, n, false)
            });
            $crate::__export_fn!(fmi2GetFMUstate: t::GetFmuState = (c: C, s: *mut S) -> R { f2::get_fmu_state::<$m>(c, "fmi2GetFMUstate", s) });
            $crate::__export_fn!(fmi2SetFMUstate: t::SetFmuState = (c: C, s: S) -> R { f2::set_fmu_state::<$m>(c, "fmi2SetFMUstate", s) });
            $crate::__export_fn!(fmi2FreeFMUstate: t::FreeFmuState = (c: C, s: *mut S) -> R { f2::free_fmu_state::<$m>(c, "fmi2FreeFMUstate", s) });
            $crate::__export_fn!(fmi2SerializedFMUstateSize: t::SerializedFmuStateSize = (c: C, s: S, size: *mut usize) -> R {
                f2::serialized_size::<$m>(c, "fmi2SerializedFMUstateSize", s, size)
            });
            $crate::__export_fn!(fmi2SerializeFMUstate: t::SerializeFmuState = (c: C, s: S, bytes: *mut c_char, size: usize) -> R {
                f2::serialize::<$m>(c, "fmi2SerializeFMUstate", s, bytes as *mut u8, size)
            });
            $crate::__export_fn!(fmi2DeSerializeFMUstate: t::DeSerializeFmuState = (c: C, bytes: *const c_char, size: usize, s: *mut S) -> R {
                f2::deserialize::<$m>(c, "fmi2DeSerializeFMUstate", bytes as *const u8, size, s)
            });
            $crate::__export_fn!(fmi2GetDirectionalDerivative: t::GetDirectionalDerivative =
                (c: C, _u: *const c_uint, _nu: usize, _k: *const c_uint, _nk: usize, _dk: *const f64, _du: *mut f64) -> R {
                f2::unsupported::<$m>(c, "fmi2GetDirectionalDerivative", "providesDirectionalDerivative is false")
            });
            $crate::__export_fn!(fmi2SetRealInputDerivatives: t::SetRealInputDerivatives = (c: C, _vr: *const c_uint, _n: usize, _o: *const c_int, _v: *const f64) -> R {
                f2::unsupported::<$m>(c, "fmi2SetRealInputDerivatives", "canInterpolateInputs is false")
            });
            $crate::__export_fn!(fmi2GetRealOutputDerivatives: t::GetRealOutputDerivatives = (c: C, _vr: *const c_uint, _n: usize, _o: *const c_int, _v: *mut f64) -> R {
                f2::unsupported::<$m>(c, "fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder is 0")
            });
            $crate::__export_fn!(fmi2DoStep: t::DoStep = (c: C, t: f64, h: f64, no_prior: B) -> R { f2::do_step::<$m>(c, t, h, no_prior) });
            $crate::__export_fn!(fmi2CancelStep: t::ComponentCall = (c: C) -> R {
                f2::unsupported::<$m>(c, "fmi2CancelStep", "canRunAsynchronuously is false")
            });
            $crate::__export_fn!(fmi2GetStatus: t::GetStatus = (c: C, _kind: c_int, _v: *mut R) -> R {
                f2::unsupported::<$m>(c, "fmi2GetStatus", "canRunAsynchronuously is false: no pending step")
            });
            $crate::__export_fn!(fmi2GetRealStatus: t::GetRealStatus = (c: C, kind: c_int, v: *mut f64) -> R { f2::get_real_status::<$m>(c, kind, v) });
            $crate::__export_fn!(fmi2GetIntegerStatus: t::GetIntegerStatus = (c: C, _kind: c_int, _v: *mut c_int) -> R {
                f2::unsupported::<$m>(c, "fmi2GetIntegerStatus", "no Integer status kinds")
            });
            $crate::__export_fn!(fmi2GetBooleanStatus: t::GetBooleanStatus = (c: C, kind: c_int, v: *mut B) -> R { f2::get_boolean_status::<$m>(c, kind, v) });
            $crate::__export_fn!(fmi2GetStringStatus: t::GetStringStatus = (c: C, _kind: c_int, _v: *mut Str) -> R {
                f2::unsupported::<$m>(c, "fmi2GetStringStatus", "canRunAsynchronuously is false: no pending status")
            });
        };
    };
}
