//! FMI 2.0 co-simulation: C types and the generic bodies of every function of the interface.
//! [`export_fmi2!`](crate::export_fmi2) stamps out the `#[no_mangle]` symbols for one model.

use crate::description::{self, FmiVersion};
use crate::instance::{emit, guard, Failure, Instance, LogSink, Result, Scalar, State, Status};
use crate::resource;
use crate::Model;
use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

pub type Fmi2Component = *mut c_void;
pub type Fmi2FmuState = *mut c_void;
pub type Fmi2ValueReference = c_uint;
pub type Fmi2Boolean = c_int;
pub type Fmi2Status = c_int;
pub type Fmi2String = *const c_char;

/// `fmi2CallbackLogger`: variadic, its message is a printf format.
pub type Fmi2Logger = unsafe extern "C" fn(*mut c_void, Fmi2String, Fmi2Status, Fmi2String, Fmi2String, ...);

/// `fmi2CallbackFunctions`.
#[repr(C)]
pub struct CallbackFunctions {
    pub logger: Option<Fmi2Logger>,
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, Fmi2Status)>,
    pub component_environment: *mut c_void,
}

pub const FMI2_CO_SIMULATION: c_int = 1;
/// fmi2StatusKind
pub const FMI2_LAST_SUCCESSFUL_TIME: c_int = 2;
pub const FMI2_TERMINATED: c_int = 3;

/// A C array argument as a slice: null is allowed only for an empty array.
///
/// # Safety
/// A non-null `ptr` must point to `n` valid elements.
pub unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T]> {
    if n == 0 {
        Ok(&[])
    } else if ptr.is_null() {
        Err(Failure::error(format!("{what} is NULL but {n} elements were announced")))
    } else {
        Ok(std::slice::from_raw_parts(ptr, n))
    }
}

/// # Safety
/// As [`slice`], for writing.
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T]> {
    if n == 0 {
        Ok(&mut [])
    } else if ptr.is_null() {
        Err(Failure::error(format!("{what} is NULL but {n} elements were announced")))
    } else {
        Ok(std::slice::from_raw_parts_mut(ptr, n))
    }
}

/// # Safety
/// A non-null `ptr` must be a NUL-terminated string.
pub unsafe fn string(ptr: *const c_char, what: &str) -> Result<String> {
    if ptr.is_null() {
        Err(Failure::error(format!("{what} is NULL")))
    } else {
        Ok(CStr::from_ptr(ptr).to_string_lossy().into_owned())
    }
}

/// # Safety
/// `ptr` must be null or point to a writable `T`.
pub unsafe fn out<'a, T>(ptr: *mut T, what: &str) -> Result<&'a mut T> {
    ptr.as_mut().ok_or_else(|| Failure::error(format!("{what} is NULL")))
}

/// Log categories passed to SetDebugLogging.
///
/// # Safety
/// `categories` must hold `n` strings.
pub unsafe fn categories(categories: *const *const c_char, n: usize) -> Result<Vec<String>> {
    slice(categories, n, "categories")?
        .iter()
        .map(|c| string(*c, "a log category"))
        .collect()
}

fn ok(r: Result<()>) -> Result<Status> {
    r.map(|_| Status::Ok)
}

fn call<M: Model>(c: Fmi2Component, function: &str, body: impl FnOnce(&mut Instance<M>) -> Result<Status>) -> Fmi2Status {
    guard::<M>(c, function, body) as Fmi2Status
}

// ---- instantiation -------------------------------------------------------------------------

/// # Safety
/// Arguments as in the FMI 2.0 standard; invalid ones are refused with a log message.
pub unsafe fn instantiate<M: Model>(
    instance_name: Fmi2String,
    fmu_type: c_int,
    guid: Fmi2String,
    resource_location: Fmi2String,
    functions: *const CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let Some(functions) = functions.as_ref() else {
        return std::ptr::null_mut();
    };
    let sink = match functions.logger {
        Some(callback) => LogSink::Fmi2 { callback, environment: functions.component_environment },
        None => LogSink::None,
    };
    let attempt = catch_unwind(AssertUnwindSafe(|| -> std::result::Result<Fmi2Component, (String, String)> {
        let name = string(instance_name, "instanceName").map_err(|f| (String::new(), f.message))?;
        let fail = |message: String| (name.clone(), message);
        if name.trim().is_empty() {
            return Err(fail("fmi2Instantiate: instanceName must not be empty".into()));
        }
        if fmu_type != FMI2_CO_SIMULATION {
            return Err(fail(format!(
                "fmi2Instantiate: {} supports co-simulation only (fmuType = {fmu_type})",
                M::NAME
            )));
        }
        let given = string(guid, "fmuGUID").map_err(|f| fail(f.message))?;
        let token = description::token::<M>(FmiVersion::V2).map_err(fail)?;
        if given != token {
            return Err(fail(format!("fmi2Instantiate: GUID {given} does not match {} ({token})", M::NAME)));
        }
        let resources = if resource_location.is_null() {
            None
        } else {
            let uri = string(resource_location, "fmuResourceLocation").map_err(|f| fail(f.message))?;
            Some(resource::path_from_uri(&uri).map_err(|e| fail(format!("fmi2Instantiate: {e}")))?)
        };
        let instance = Instance::<M>::new(&name, token, sink, logging_on != 0, resources);
        instance.log(Status::Ok, "logEvents", "instantiated (FMI 2.0 co-simulation)");
        Ok(Box::into_raw(instance) as Fmi2Component)
    }));
    match attempt {
        Ok(Ok(component)) => component,
        Ok(Err((name, message))) => {
            emit(sink, &CString::new(name).unwrap_or_default(), Status::Error, "logStatusError", &message);
            std::ptr::null_mut()
        }
        Err(_) => std::ptr::null_mut(),
    }
}

/// # Safety
/// `c` must be null or a handle from [`instantiate`] that has not been freed.
pub unsafe fn free_instance<M: Model>(c: Fmi2Component) {
    if let Some(instance) = Instance::<M>::from_handle(c) {
        let _ = catch_unwind(AssertUnwindSafe(|| Box::from_raw(instance as *mut Instance<M>).free()));
    }
}

// ---- bodies of the remaining functions -----------------------------------------------------

/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn set_debug_logging<M: Model>(c: Fmi2Component, on: Fmi2Boolean, n: usize, cats: *const Fmi2String) -> Fmi2Status {
    call::<M>(c, "fmi2SetDebugLogging", |i| ok(i.set_debug_logging(on != 0, &categories(cats, n)?)))
}

/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn setup_experiment<M: Model>(
    c: Fmi2Component,
    _tolerance_defined: Fmi2Boolean,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: Fmi2Boolean,
    stop_time: f64,
) -> Fmi2Status {
    call::<M>(c, "fmi2SetupExperiment", |i| ok(i.setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time))))
}

pub fn enter_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    call::<M>(c, "fmi2EnterInitializationMode", |i| ok(i.enter_initialization_mode()))
}

pub fn exit_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    call::<M>(c, "fmi2ExitInitializationMode", |i| ok(i.exit_initialization_mode()))
}

pub fn terminate<M: Model>(c: Fmi2Component) -> Fmi2Status {
    call::<M>(c, "fmi2Terminate", |i| ok(i.terminate()))
}

pub fn reset<M: Model>(c: Fmi2Component) -> Fmi2Status {
    call::<M>(c, "fmi2Reset", |i| ok(i.reset()))
}

/// # Safety
/// FMI 2.0 arguments: `vr` and `value` hold `nvr` elements.
pub unsafe fn get<M: Model, T: Scalar>(c: Fmi2Component, function: &str, vr: *const c_uint, nvr: usize, value: *mut T) -> Fmi2Status {
    call::<M>(c, function, |i| ok(i.get(slice(vr, nvr, "vr")?, slice_mut(value, nvr, "value")?)))
}

/// # Safety
/// FMI 2.0 arguments: `vr` and `value` hold `nvr` elements.
pub unsafe fn set<M: Model, T: Scalar>(c: Fmi2Component, function: &str, vr: *const c_uint, nvr: usize, value: *const T) -> Fmi2Status {
    call::<M>(c, function, |i| ok(i.set(slice(vr, nvr, "vr")?, slice(value, nvr, "value")?)))
}

/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn get_boolean<M: Model>(c: Fmi2Component, vr: *const c_uint, nvr: usize, value: *mut Fmi2Boolean) -> Fmi2Status {
    call::<M>(c, "fmi2GetBoolean", |i| {
        let mut flags = vec![false; nvr];
        i.get(slice(vr, nvr, "vr")?, &mut flags)?;
        for (v, f) in slice_mut(value, nvr, "value")?.iter_mut().zip(flags) {
            *v = f as Fmi2Boolean;
        }
        Ok(Status::Ok)
    })
}

/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn set_boolean<M: Model>(c: Fmi2Component, vr: *const c_uint, nvr: usize, value: *const Fmi2Boolean) -> Fmi2Status {
    call::<M>(c, "fmi2SetBoolean", |i| {
        let flags: Vec<bool> = slice(value, nvr, "value")?.iter().map(|v| *v != 0).collect();
        ok(i.set(slice(vr, nvr, "vr")?, &flags))
    })
}

/// fmi2GetString / fmi2SetString: these models have no String variables.
///
/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn strings<M: Model>(c: Fmi2Component, function: &str, vr: *const c_uint, nvr: usize, get: bool) -> Fmi2Status {
    call::<M>(c, function, |i| {
        let states: &[State] = if get { &Instance::<M>::GET_STATES } else { &Instance::<M>::SET_STATES };
        ok(i.reject_type(function, slice(vr, nvr, "vr")?, "String", states))
    })
}

/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn do_step<M: Model>(c: Fmi2Component, t: f64, h: f64, _no_set_prior: Fmi2Boolean) -> Fmi2Status {
    call::<M>(c, "fmi2DoStep", |i| ok(i.do_step(t, h)))
}

/// # Safety
/// FMI 2.0 arguments.
pub unsafe fn get_fmu_state<M: Model>(c: Fmi2Component, function: &str, state: *mut Fmi2FmuState) -> Fmi2Status {
    call::<M>(c, function, |i| {
        let slot = out(state, "FMUstate")?;
        let snapshot = i.snapshot()?;
        match (*slot as *mut crate::instance::Snapshot<M>).as_mut() {
            Some(existing) => *existing = *snapshot, // FMI: a non-NULL state may be overwritten
            None => *slot = Box::into_raw(snapshot) as Fmi2FmuState,
        }
        Ok(Status::Ok)
    })
}

/// # Safety
/// `state` must come from get or deserialize of this model.
pub unsafe fn set_fmu_state<M: Model>(c: Fmi2Component, function: &str, state: Fmi2FmuState) -> Fmi2Status {
    call::<M>(c, function, |i| {
        let snapshot = (state as *const crate::instance::Snapshot<M>)
            .as_ref()
            .ok_or_else(|| Failure::error("FMUstate is NULL"))?;
        ok(i.restore(snapshot))
    })
}

/// # Safety
/// `state` must be null or point to a state from get or deserialize.
pub unsafe fn free_fmu_state<M: Model>(c: Fmi2Component, function: &str, state: *mut Fmi2FmuState) -> Fmi2Status {
    call::<M>(c, function, |_| {
        if let Some(slot) = state.as_mut() {
            if !slot.is_null() {
                drop(Box::from_raw(*slot as *mut crate::instance::Snapshot<M>));
                *slot = std::ptr::null_mut();
            }
        }
        Ok(Status::Ok)
    })
}

/// # Safety
/// As [`set_fmu_state`]; `size` writable.
pub unsafe fn serialized_size<M: Model>(c: Fmi2Component, function: &str, state: Fmi2FmuState, size: *mut usize) -> Fmi2Status {
    call::<M>(c, function, |i| {
        let snapshot = (state as *const crate::instance::Snapshot<M>)
            .as_ref()
            .ok_or_else(|| Failure::error("FMUstate is NULL"))?;
        *out(size, "size")? = i.serialize(snapshot)?.len();
        Ok(Status::Ok)
    })
}

/// # Safety
/// As [`set_fmu_state`]; `bytes` holds `size` writable bytes.
pub unsafe fn serialize<M: Model>(c: Fmi2Component, function: &str, state: Fmi2FmuState, bytes: *mut c_char, size: usize) -> Fmi2Status {
    call::<M>(c, function, |i| {
        let snapshot = (state as *const crate::instance::Snapshot<M>)
            .as_ref()
            .ok_or_else(|| Failure::error("FMUstate is NULL"))?;
        let data = i.serialize(snapshot)?;
        if size < data.len() {
            return Err(Failure::error(format!("buffer of {size} bytes is too small for {} bytes", data.len())));
        }
        let target = slice_mut(bytes as *mut u8, data.len(), "serializedState")?;
        target.copy_from_slice(&data);
        Ok(Status::Ok)
    })
}

/// # Safety
/// `bytes` holds `size` bytes; `state` is writable.
pub unsafe fn deserialize<M: Model>(c: Fmi2Component, function: &str, bytes: *const c_char, size: usize, state: *mut Fmi2FmuState) -> Fmi2Status {
    call::<M>(c, function, |i| {
        let snapshot = i.deserialize(slice(bytes as *const u8, size, "serializedState")?)?;
        let slot = out(state, "FMUstate")?;
        match (*slot as *mut crate::instance::Snapshot<M>).as_mut() {
            Some(existing) => *existing = *snapshot,
            None => *slot = Box::into_raw(snapshot) as Fmi2FmuState,
        }
        Ok(Status::Ok)
    })
}

/// A function whose capability is declared false in the model description.
pub fn unsupported<M: Model>(c: Fmi2Component, function: &str, capability: &str) -> Fmi2Status {
    call::<M>(c, function, |_| Err(Failure::error(format!("not supported: {capability}"))))
}

/// # Safety
/// `value` writable.
pub unsafe fn get_real_status<M: Model>(c: Fmi2Component, kind: c_int, value: *mut f64) -> Fmi2Status {
    call::<M>(c, "fmi2GetRealStatus", |i| {
        if kind != FMI2_LAST_SUCCESSFUL_TIME {
            return Err(Failure::error(format!("status kind {kind} has no Real value")));
        }
        *out(value, "value")? = i.time();
        Ok(Status::Ok)
    })
}

/// # Safety
/// `value` writable.
pub unsafe fn get_boolean_status<M: Model>(c: Fmi2Component, kind: c_int, value: *mut Fmi2Boolean) -> Fmi2Status {
    call::<M>(c, "fmi2GetBooleanStatus", |i| {
        if kind != FMI2_TERMINATED {
            return Err(Failure::error(format!("status kind {kind} has no Boolean value")));
        }
        *out(value, "value")? = (i.state == State::Terminated) as Fmi2Boolean;
        Ok(Status::Ok)
    })
}

/// Exports the FMI 2.0 co-simulation functions for a model; see [`crate::export_fmu!`].
#[macro_export]
macro_rules! export_fmi2 {
    ($m:ty) => {
        const _: () = {
            use ::std::ffi::{c_char, c_int, c_uint};
            use $crate::fmi2::{self as f2, CallbackFunctions, Fmi2Boolean as B, Fmi2Component as C, Fmi2FmuState as S, Fmi2Status as R, Fmi2String as Str};

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                c"default".as_ptr()
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                c"2.0".as_ptr()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(c: C, on: B, n: usize, cats: *const Str) -> R {
                f2::set_debug_logging::<$m>(c, on, n, cats)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(name: Str, ty: c_int, guid: Str, res: Str, cb: *const CallbackFunctions, vis: B, log: B) -> C {
                f2::instantiate::<$m>(name, ty, guid, res, cb, vis, log)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: C) {
                f2::free_instance::<$m>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(c: C, tol_def: B, tol: f64, start: f64, stop_def: B, stop: f64) -> R {
                f2::setup_experiment::<$m>(c, tol_def, tol, start, stop_def, stop)
            }
            #[no_mangle]
            pub extern "C" fn fmi2EnterInitializationMode(c: C) -> R {
                f2::enter_initialization_mode::<$m>(c)
            }
            #[no_mangle]
            pub extern "C" fn fmi2ExitInitializationMode(c: C) -> R {
                f2::exit_initialization_mode::<$m>(c)
            }
            #[no_mangle]
            pub extern "C" fn fmi2Terminate(c: C) -> R {
                f2::terminate::<$m>(c)
            }
            #[no_mangle]
            pub extern "C" fn fmi2Reset(c: C) -> R {
                f2::reset::<$m>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(c: C, vr: *const c_uint, n: usize, v: *mut f64) -> R {
                f2::get::<$m, f64>(c, "fmi2GetReal", vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(c: C, vr: *const c_uint, n: usize, v: *mut c_int) -> R {
                f2::get::<$m, i32>(c, "fmi2GetInteger", vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(c: C, vr: *const c_uint, n: usize, v: *mut B) -> R {
                f2::get_boolean::<$m>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(c: C, vr: *const c_uint, n: usize, _v: *mut Str) -> R {
                f2::strings::<$m>(c, "fmi2GetString", vr, n, true)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(c: C, vr: *const c_uint, n: usize, v: *const f64) -> R {
                f2::set::<$m, f64>(c, "fmi2SetReal", vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(c: C, vr: *const c_uint, n: usize, v: *const c_int) -> R {
                f2::set::<$m, i32>(c, "fmi2SetInteger", vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(c: C, vr: *const c_uint, n: usize, v: *const B) -> R {
                f2::set_boolean::<$m>(c, vr, n, v)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(c: C, vr: *const c_uint, n: usize, _v: *const Str) -> R {
                f2::strings::<$m>(c, "fmi2SetString", vr, n, false)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: C, s: *mut S) -> R {
                f2::get_fmu_state::<$m>(c, "fmi2GetFMUstate", s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: C, s: S) -> R {
                f2::set_fmu_state::<$m>(c, "fmi2SetFMUstate", s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: C, s: *mut S) -> R {
                f2::free_fmu_state::<$m>(c, "fmi2FreeFMUstate", s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: C, s: S, size: *mut usize) -> R {
                f2::serialized_size::<$m>(c, "fmi2SerializedFMUstateSize", s, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(c: C, s: S, bytes: *mut c_char, size: usize) -> R {
                f2::serialize::<$m>(c, "fmi2SerializeFMUstate", s, bytes, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(c: C, bytes: *const c_char, size: usize, s: *mut S) -> R {
                f2::deserialize::<$m>(c, "fmi2DeSerializeFMUstate", bytes, size, s)
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetDirectionalDerivative(c: C, _u: *const c_uint, _nu: usize, _k: *const c_uint, _nk: usize, _dk: *const f64, _du: *mut f64) -> R {
                f2::unsupported::<$m>(c, "fmi2GetDirectionalDerivative", "providesDirectionalDerivative is false")
            }
            #[no_mangle]
            pub extern "C" fn fmi2SetRealInputDerivatives(c: C, _vr: *const c_uint, _n: usize, _o: *const c_int, _v: *const f64) -> R {
                f2::unsupported::<$m>(c, "fmi2SetRealInputDerivatives", "canInterpolateInputs is false")
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetRealOutputDerivatives(c: C, _vr: *const c_uint, _n: usize, _o: *const c_int, _v: *mut f64) -> R {
                f2::unsupported::<$m>(c, "fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder is 0")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(c: C, t: f64, h: f64, no_prior: B) -> R {
                f2::do_step::<$m>(c, t, h, no_prior)
            }
            #[no_mangle]
            pub extern "C" fn fmi2CancelStep(c: C) -> R {
                f2::unsupported::<$m>(c, "fmi2CancelStep", "canRunAsynchronuously is false")
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetStatus(c: C, _kind: c_int, _v: *mut R) -> R {
                f2::unsupported::<$m>(c, "fmi2GetStatus", "canRunAsynchronuously is false: no pending step")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(c: C, kind: c_int, v: *mut f64) -> R {
                f2::get_real_status::<$m>(c, kind, v)
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetIntegerStatus(c: C, _kind: c_int, _v: *mut c_int) -> R {
                f2::unsupported::<$m>(c, "fmi2GetIntegerStatus", "no Integer status kinds")
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(c: C, kind: c_int, v: *mut B) -> R {
                f2::get_boolean_status::<$m>(c, kind, v)
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetStringStatus(c: C, _kind: c_int, _v: *mut Str) -> R {
                f2::unsupported::<$m>(c, "fmi2GetStringStatus", "canRunAsynchronuously is false: no pending status")
            }
        };
    };
}
