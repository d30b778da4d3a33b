//! FMI 3.0: C types and the generic bodies of the co-simulation functions.
//! [`export_fmi3!`](crate::export_fmi3) stamps out every function of the FMI 3.0 API (the
//! model-exchange and scheduled-execution ones refuse with a message).

use crate::description::{self, FmiVersion};
use crate::fmi2::{categories, out, slice, slice_mut, string};
use crate::instance::{emit, guard, Failure, Instance, LogSink, Result, Scalar, State, Status};
use crate::Model;
use std::ffi::{c_char, c_void, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

pub type Fmi3Instance = *mut c_void;
pub type Fmi3FmuState = *mut c_void;
pub type Fmi3ValueReference = u32;
/// C99 `bool`; read as a byte so that a host's 2 is not undefined behaviour in Rust.
pub type Fmi3Boolean = u8;
pub type Fmi3Status = i32;
pub type Fmi3String = *const c_char;

/// `fmi3LogMessageCallback`.
pub type Fmi3LogMessage = unsafe extern "C" fn(*mut c_void, Fmi3Status, Fmi3String, Fmi3String);

fn ok(r: Result<()>) -> Result<Status> {
    r.map(|_| Status::Ok)
}

fn call<M: Model>(c: Fmi3Instance, function: &str, body: impl FnOnce(&mut Instance<M>) -> Result<Status>) -> Fmi3Status {
    guard::<M>(c, function, body) as Fmi3Status
}

fn check_counts(function: &str, n_vr: usize, n_values: usize) -> Result<()> {
    if n_vr == n_values {
        Ok(())
    } else {
        Err(Failure::error(format!(
            "{function}: {n_vr} value references but {n_values} values (these FMUs have scalars only)"
        )))
    }
}

/// # Safety
/// Arguments as in the FMI 3.0 standard; invalid ones are refused with a log message.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    instance_name: Fmi3String,
    token: Fmi3String,
    resource_path: Fmi3String,
    logging_on: Fmi3Boolean,
    event_mode_used: Fmi3Boolean,
    environment: *mut c_void,
    log_message: Option<Fmi3LogMessage>,
) -> Fmi3Instance {
    let sink = match log_message {
        Some(callback) => LogSink::Fmi3 { callback, environment },
        None => LogSink::None,
    };
    let attempt = catch_unwind(AssertUnwindSafe(|| -> std::result::Result<Fmi3Instance, (String, String)> {
        let name = string(instance_name, "instanceName").map_err(|f| (String::new(), f.message))?;
        let fail = |message: String| (name.clone(), message);
        if name.trim().is_empty() {
            return Err(fail("fmi3InstantiateCoSimulation: instanceName must not be empty".into()));
        }
        let given = string(token, "instantiationToken").map_err(|f| fail(f.message))?;
        let expected = description::token::<M>(FmiVersion::V3).map_err(fail)?;
        if given != expected {
            return Err(fail(format!(
                "fmi3InstantiateCoSimulation: instantiationToken {given} does not match {} ({expected})",
                M::NAME
            )));
        }
        if event_mode_used != 0 {
            return Err(fail("fmi3InstantiateCoSimulation: eventModeUsed requested, but hasEventMode is false".into()));
        }
        let resources = if resource_path.is_null() {
            None
        } else {
            Some(PathBuf::from(string(resource_path, "resourcePath").map_err(|f| fail(f.message))?))
        };
        let instance = Instance::<M>::new(&name, expected, sink, logging_on != 0, resources);
        instance.log(Status::Ok, "logEvents", "instantiated (FMI 3.0 co-simulation)");
        Ok(Box::into_raw(instance) as Fmi3Instance)
    }));
    match attempt {
        Ok(Ok(instance)) => instance,
        Ok(Err((name, message))) => {
            emit(sink, &CString::new(name).unwrap_or_default(), Status::Error, "logStatusError", &message);
            std::ptr::null_mut()
        }
        Err(_) => std::ptr::null_mut(),
    }
}

/// Model exchange and scheduled execution are not offered: log why and return NULL.
///
/// # Safety
/// `instance_name` must be null or a string.
pub unsafe fn refuse_instantiation<M: Model>(
    instance_name: Fmi3String,
    interface: &str,
    environment: *mut c_void,
    log_message: Option<Fmi3LogMessage>,
) -> Fmi3Instance {
    if let Some(callback) = log_message {
        let name = string(instance_name, "instanceName").unwrap_or_default();
        let message = format!("{} is a co-simulation FMU; {interface} is not supported", M::NAME);
        let sink = LogSink::Fmi3 { callback, environment };
        emit(sink, &CString::new(name).unwrap_or_default(), Status::Error, "logStatusError", &message);
    }
    std::ptr::null_mut()
}

/// # Safety
/// FMI 3.0 arguments.
pub unsafe fn set_debug_logging<M: Model>(c: Fmi3Instance, on: Fmi3Boolean, n: usize, cats: *const Fmi3String) -> Fmi3Status {
    call::<M>(c, "fmi3SetDebugLogging", |i| ok(i.set_debug_logging(on != 0, &categories(cats, n)?)))
}

pub fn enter_initialization_mode<M: Model>(
    c: Fmi3Instance,
    start_time: f64,
    stop_time_defined: Fmi3Boolean,
    stop_time: f64,
) -> Fmi3Status {
    call::<M>(c, "fmi3EnterInitializationMode", |i| {
        i.setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time))?;
        ok(i.enter_initialization_mode())
    })
}

pub fn exit_initialization_mode<M: Model>(c: Fmi3Instance) -> Fmi3Status {
    call::<M>(c, "fmi3ExitInitializationMode", |i| ok(i.exit_initialization_mode()))
}

pub fn terminate<M: Model>(c: Fmi3Instance) -> Fmi3Status {
    call::<M>(c, "fmi3Terminate", |i| ok(i.terminate()))
}

pub fn reset<M: Model>(c: Fmi3Instance) -> Fmi3Status {
    call::<M>(c, "fmi3Reset", |i| ok(i.reset()))
}

/// # Safety
/// FMI 3.0 arguments.
pub unsafe fn get<M: Model, T: Scalar>(c: Fmi3Instance, function: &str, vr: *const u32, nvr: usize, v: *mut T, nv: usize) -> Fmi3Status {
    call::<M>(c, function, |i| {
        check_counts(function, nvr, nv)?;
        ok(i.get(slice(vr, nvr, "valueReferences")?, slice_mut(v, nv, "values")?))
    })
}

/// # Safety
/// FMI 3.0 arguments.
pub unsafe fn set<M: Model, T: Scalar>(c: Fmi3Instance, function: &str, vr: *const u32, nvr: usize, v: *const T, nv: usize) -> Fmi3Status {
    call::<M>(c, function, |i| {
        check_counts(function, nvr, nv)?;
        ok(i.set(slice(vr, nvr, "valueReferences")?, slice(v, nv, "values")?))
    })
}

/// # Safety
/// FMI 3.0 arguments.
pub unsafe fn get_boolean<M: Model>(c: Fmi3Instance, vr: *const u32, nvr: usize, v: *mut Fmi3Boolean, nv: usize) -> Fmi3Status {
    call::<M>(c, "fmi3GetBoolean", |i| {
        check_counts("fmi3GetBoolean", nvr, nv)?;
        let mut flags = vec![false; nvr];
        i.get(slice(vr, nvr, "valueReferences")?, &mut flags)?;
        for (value, flag) in slice_mut(v, nv, "values")?.iter_mut().zip(flags) {
            *value = flag as u8;
        }
        Ok(Status::Ok)
    })
}

/// # Safety
/// FMI 3.0 arguments.
pub unsafe fn set_boolean<M: Model>(c: Fmi3Instance, vr: *const u32, nvr: usize, v: *const Fmi3Boolean, nv: usize) -> Fmi3Status {
    call::<M>(c, "fmi3SetBoolean", |i| {
        check_counts("fmi3SetBoolean", nvr, nv)?;
        let flags: Vec<bool> = slice(v, nv, "values")?.iter().map(|b| *b != 0).collect();
        ok(i.set(slice(vr, nvr, "valueReferences")?, &flags))
    })
}

/// Get or set of a type these models have no variables of (Float32, Int8, ..., Binary, Clock).
///
/// # Safety
/// FMI 3.0 arguments.
pub unsafe fn other_type<M: Model>(c: Fmi3Instance, function: &str, type_name: &str, vr: *const u32, nvr: usize, get: bool) -> Fmi3Status {
    call::<M>(c, function, |i| {
        let states: &[State] = if get { &Instance::<M>::GET_STATES } else { &Instance::<M>::SET_STATES };
        ok(i.reject_type(function, slice(vr, nvr, "valueReferences")?, type_name, states))
    })
}

/// # Safety
/// FMI 3.0 arguments; all four output pointers must be writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    c: Fmi3Instance,
    t: f64,
    h: f64,
    event_handling_needed: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    early_return: *mut Fmi3Boolean,
    last_successful_time: *mut f64,
) -> Fmi3Status {
    call::<M>(c, "fmi3DoStep", |i| {
        let event = out(event_handling_needed, "eventHandlingNeeded")?;
        let stop = out(terminate_simulation, "terminateSimulation")?;
        let early = out(early_return, "earlyReturn")?;
        let last = out(last_successful_time, "lastSuccessfulTime")?;
        let result = i.do_step(t, h);
        (*event, *stop, *early, *last) = (0, 0, 0, i.time());
        ok(result)
    })
}

/// # Safety
/// FMI 3.0 arguments.
pub unsafe fn get_fmu_state<M: Model>(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status {
    crate::fmi2::get_fmu_state::<M>(c, "fmi3GetFMUState", state)
}

/// # Safety
/// FMI 3.0 arguments.
pub unsafe fn set_fmu_state<M: Model>(c: Fmi3Instance, state: Fmi3FmuState) -> Fmi3Status {
    crate::fmi2::set_fmu_state::<M>(c, "fmi3SetFMUState", state)
}

/// # Safety
/// FMI 3.0 arguments.
pub unsafe fn free_fmu_state<M: Model>(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status {
    crate::fmi2::free_fmu_state::<M>(c, "fmi3FreeFMUState", state)
}

/// # Safety
/// FMI 3.0 arguments.
pub unsafe fn serialized_size<M: Model>(c: Fmi3Instance, state: Fmi3FmuState, size: *mut usize) -> Fmi3Status {
    crate::fmi2::serialized_size::<M>(c, "fmi3SerializedFMUStateSize", state, size)
}

/// # Safety
/// FMI 3.0 arguments.
pub unsafe fn serialize<M: Model>(c: Fmi3Instance, state: Fmi3FmuState, bytes: *mut u8, size: usize) -> Fmi3Status {
    crate::fmi2::serialize::<M>(c, "fmi3SerializeFMUState", state, bytes as *mut c_char, size)
}

/// # Safety
/// FMI 3.0 arguments.
pub unsafe fn deserialize<M: Model>(c: Fmi3Instance, bytes: *const u8, size: usize, state: *mut Fmi3FmuState) -> Fmi3Status {
    crate::fmi2::deserialize::<M>(c, "fmi3DeserializeFMUState", bytes as *const c_char, size, state)
}

/// A function whose capability is declared false (or not offered) by these FMUs.
pub fn unsupported<M: Model>(c: Fmi3Instance, function: &str, capability: &str) -> Fmi3Status {
    call::<M>(c, function, |_| Err(Failure::error(format!("not supported: {capability}"))))
}

/// # Safety
/// `n` writable.
pub unsafe fn number_of_dependencies<M: Model>(c: Fmi3Instance, _vr: u32, n: *mut usize) -> Fmi3Status {
    call::<M>(c, "fmi3GetNumberOfVariableDependencies", |_| {
        let _ = out(n, "nDependencies")?;
        Err(Failure::error("not supported: providesPerElementDependencies is false (see the ModelStructure)"))
    })
}

/// Exports every FMI 3.0 function for a model; see [`crate::export_fmu!`].
#[macro_export]
macro_rules! export_fmi3 {
    ($m:ty) => {
        const _: () = {
            use ::std::ffi::{c_char, c_void};
            use $crate::fmi3::{self as f3, Fmi3Boolean as B, Fmi3FmuState as S, Fmi3Instance as I, Fmi3LogMessage, Fmi3Status as R, Fmi3String as Str};
            type Vr = u32;
            type Cb = *mut c_void;

            #[no_mangle]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                c"3.0".as_ptr()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetDebugLogging(c: I, on: B, n: usize, cats: *const Str) -> R {
                f3::set_debug_logging::<$m>(c, on, n, cats)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(name: Str, _token: Str, _res: Str, _vis: B, _log: B, env: Cb, log_message: Option<Fmi3LogMessage>) -> I {
                f3::refuse_instantiation::<$m>(name, "model exchange", env, log_message)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                name: Str, token: Str, res: Str, _vis: B, log: B, event_mode_used: B, _early_return_allowed: B,
                _required: *const Vr, _n_required: usize, env: Cb, log_message: Option<Fmi3LogMessage>, _intermediate: *mut c_void,
            ) -> I {
                f3::instantiate_co_simulation::<$m>(name, token, res, log, event_mode_used, env, log_message)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                name: Str, _token: Str, _res: Str, _vis: B, _log: B, env: Cb, log_message: Option<Fmi3LogMessage>,
                _clock_update: *mut c_void, _lock: *mut c_void, _unlock: *mut c_void,
            ) -> I {
                f3::refuse_instantiation::<$m>(name, "scheduled execution", env, log_message)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeInstance(c: I) {
                $crate::fmi2::free_instance::<$m>(c)
            }
            #[no_mangle]
            pub extern "C" fn fmi3EnterInitializationMode(c: I, _tol_def: B, _tol: f64, start: f64, stop_def: B, stop: f64) -> R {
                f3::enter_initialization_mode::<$m>(c, start, stop_def, stop)
            }
            #[no_mangle]
            pub extern "C" fn fmi3ExitInitializationMode(c: I) -> R {
                f3::exit_initialization_mode::<$m>(c)
            }
            #[no_mangle]
            pub extern "C" fn fmi3Terminate(c: I) -> R {
                f3::terminate::<$m>(c)
            }
            #[no_mangle]
            pub extern "C" fn fmi3Reset(c: I) -> R {
                f3::reset::<$m>(c)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat64(c: I, vr: *const Vr, n: usize, v: *mut f64, nv: usize) -> R {
                f3::get::<$m, f64>(c, "fmi3GetFloat64", vr, n, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt32(c: I, vr: *const Vr, n: usize, v: *mut i32, nv: usize) -> R {
                f3::get::<$m, i32>(c, "fmi3GetInt32", vr, n, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBoolean(c: I, vr: *const Vr, n: usize, v: *mut B, nv: usize) -> R {
                f3::get_boolean::<$m>(c, vr, n, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat64(c: I, vr: *const Vr, n: usize, v: *const f64, nv: usize) -> R {
                f3::set::<$m, f64>(c, "fmi3SetFloat64", vr, n, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt32(c: I, vr: *const Vr, n: usize, v: *const i32, nv: usize) -> R {
                f3::set::<$m, i32>(c, "fmi3SetInt32", vr, n, v, nv)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBoolean(c: I, vr: *const Vr, n: usize, v: *const B, nv: usize) -> R {
                f3::set_boolean::<$m>(c, vr, n, v, nv)
            }
            $crate::__fmi3_other!($m, get, fmi3GetFloat32, f32, "Float32");
            $crate::__fmi3_other!($m, get, fmi3GetInt8, i8, "Int8");
            $crate::__fmi3_other!($m, get, fmi3GetUInt8, u8, "UInt8");
            $crate::__fmi3_other!($m, get, fmi3GetInt16, i16, "Int16");
            $crate::__fmi3_other!($m, get, fmi3GetUInt16, u16, "UInt16");
            $crate::__fmi3_other!($m, get, fmi3GetUInt32, u32, "UInt32");
            $crate::__fmi3_other!($m, get, fmi3GetInt64, i64, "Int64");
            $crate::__fmi3_other!($m, get, fmi3GetUInt64, u64, "UInt64");
            $crate::__fmi3_other!($m, get, fmi3GetString, Str, "String");
            $crate::__fmi3_other!($m, set, fmi3SetFloat32, f32, "Float32");
            $crate::__fmi3_other!($m, set, fmi3SetInt8, i8, "Int8");
            $crate::__fmi3_other!($m, set, fmi3SetUInt8, u8, "UInt8");
            $crate::__fmi3_other!($m, set, fmi3SetInt16, i16, "Int16");
            $crate::__fmi3_other!($m, set, fmi3SetUInt16, u16, "UInt16");
            $crate::__fmi3_other!($m, set, fmi3SetUInt32, u32, "UInt32");
            $crate::__fmi3_other!($m, set, fmi3SetInt64, i64, "Int64");
            $crate::__fmi3_other!($m, set, fmi3SetUInt64, u64, "UInt64");
            $crate::__fmi3_other!($m, set, fmi3SetString, Str, "String");
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBinary(c: I, vr: *const Vr, n: usize, _sizes: *mut usize, _v: *mut *const u8, _nv: usize) -> R {
                f3::other_type::<$m>(c, "fmi3GetBinary", "Binary", vr, n, true)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBinary(c: I, vr: *const Vr, n: usize, _sizes: *const usize, _v: *const *const u8, _nv: usize) -> R {
                f3::other_type::<$m>(c, "fmi3SetBinary", "Binary", vr, n, false)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetClock(c: I, vr: *const Vr, n: usize, _v: *mut B) -> R {
                f3::other_type::<$m>(c, "fmi3GetClock", "Clock", vr, n, true)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetClock(c: I, vr: *const Vr, n: usize, _v: *const B) -> R {
                f3::other_type::<$m>(c, "fmi3SetClock", "Clock", vr, n, false)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(c: I, vr: Vr, n: *mut usize) -> R {
                f3::number_of_dependencies::<$m>(c, vr, n)
            }
            $crate::__fmi3_refuse!($m, fmi3GetVariableDependencies(_dependent: Vr, _ei: *mut usize, _ind: *mut Vr, _eii: *mut usize, _kinds: *mut i32, _n: usize)
                "providesPerElementDependencies is false (see the ModelStructure)");

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFMUState(c: I, s: *mut S) -> R {
                f3::get_fmu_state::<$m>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFMUState(c: I, s: S) -> R {
                f3::set_fmu_state::<$m>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeFMUState(c: I, s: *mut S) -> R {
                f3::free_fmu_state::<$m>(c, s)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(c: I, s: S, size: *mut usize) -> R {
                f3::serialized_size::<$m>(c, s, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializeFMUState(c: I, s: S, bytes: *mut u8, size: usize) -> R {
                f3::serialize::<$m>(c, s, bytes, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(c: I, bytes: *const u8, size: usize, s: *mut S) -> R {
                f3::deserialize::<$m>(c, bytes, size, s)
            }

            $crate::__fmi3_refuse!($m, fmi3GetDirectionalDerivative(_u: *const Vr, _nu: usize, _k: *const Vr, _nk: usize, _seed: *const f64, _ns: usize, _sens: *mut f64, _nsens: usize)
                "providesDirectionalDerivatives is false");
            $crate::__fmi3_refuse!($m, fmi3GetAdjointDerivative(_u: *const Vr, _nu: usize, _k: *const Vr, _nk: usize, _seed: *const f64, _ns: usize, _sens: *mut f64, _nsens: usize)
                "providesAdjointDerivatives is false");
            $crate::__fmi3_refuse!($m, fmi3EnterConfigurationMode() "no structural parameters");
            $crate::__fmi3_refuse!($m, fmi3ExitConfigurationMode() "no structural parameters");
            $crate::__fmi3_refuse!($m, fmi3GetIntervalDecimal(_vr: *const Vr, _n: usize, _i: *mut f64, _q: *mut i32) "no clocks");
            $crate::__fmi3_refuse!($m, fmi3GetIntervalFraction(_vr: *const Vr, _n: usize, _c: *mut u64, _r: *mut u64, _q: *mut i32) "no clocks");
            $crate::__fmi3_refuse!($m, fmi3GetShiftDecimal(_vr: *const Vr, _n: usize, _s: *mut f64) "no clocks");
            $crate::__fmi3_refuse!($m, fmi3GetShiftFraction(_vr: *const Vr, _n: usize, _c: *mut u64, _r: *mut u64) "no clocks");
            $crate::__fmi3_refuse!($m, fmi3SetIntervalDecimal(_vr: *const Vr, _n: usize, _i: *const f64) "no clocks");
            $crate::__fmi3_refuse!($m, fmi3SetIntervalFraction(_vr: *const Vr, _n: usize, _c: *const u64, _r: *const u64) "no clocks");
            $crate::__fmi3_refuse!($m, fmi3SetShiftDecimal(_vr: *const Vr, _n: usize, _s: *const f64) "no clocks");
            $crate::__fmi3_refuse!($m, fmi3SetShiftFraction(_vr: *const Vr, _n: usize, _c: *const u64, _r: *const u64) "no clocks");
            $crate::__fmi3_refuse!($m, fmi3EvaluateDiscreteStates() "hasEventMode is false");
            $crate::__fmi3_refuse!($m, fmi3UpdateDiscreteStates(_need: *mut B, _term: *mut B, _nom: *mut B, _val: *mut B, _next_def: *mut B, _next: *mut f64)
                "hasEventMode is false");
            $crate::__fmi3_refuse!($m, fmi3EnterEventMode() "hasEventMode is false");
            $crate::__fmi3_refuse!($m, fmi3EnterStepMode() "hasEventMode is false: the FMU is in step mode after initialization");

            $crate::__fmi3_refuse!($m, fmi3EnterContinuousTimeMode() "model exchange");
            $crate::__fmi3_refuse!($m, fmi3CompletedIntegratorStep(_no_prior: B, _enter: *mut B, _term: *mut B) "model exchange");
            $crate::__fmi3_refuse!($m, fmi3SetTime(_t: f64) "model exchange");
            $crate::__fmi3_refuse!($m, fmi3SetContinuousStates(_x: *const f64, _n: usize) "model exchange");
            $crate::__fmi3_refuse!($m, fmi3GetContinuousStateDerivatives(_dx: *mut f64, _n: usize) "model exchange");
            $crate::__fmi3_refuse!($m, fmi3GetEventIndicators(_z: *mut f64, _n: usize) "model exchange");
            $crate::__fmi3_refuse!($m, fmi3GetContinuousStates(_x: *mut f64, _n: usize) "model exchange");
            $crate::__fmi3_refuse!($m, fmi3GetNominalsOfContinuousStates(_x: *mut f64, _n: usize) "model exchange");
            $crate::__fmi3_refuse!($m, fmi3GetNumberOfEventIndicators(_n: *mut usize) "model exchange");
            $crate::__fmi3_refuse!($m, fmi3GetNumberOfContinuousStates(_n: *mut usize) "model exchange");

            $crate::__fmi3_refuse!($m, fmi3GetOutputDerivatives(_vr: *const Vr, _n: usize, _o: *const i32, _v: *mut f64, _nv: usize) "maxOutputDerivativeOrder is 0");
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DoStep(c: I, t: f64, h: f64, _no_prior: B, event: *mut B, term: *mut B, early: *mut B, last: *mut f64) -> R {
                f3::do_step::<$m>(c, t, h, event, term, early, last)
            }
            $crate::__fmi3_refuse!($m, fmi3ActivateModelPartition(_clock: Vr, _t: f64) "scheduled execution");
        };
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_other {
    ($m:ty, get, $name:ident, $t:ty, $tn:literal) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name(c: *mut ::std::ffi::c_void, vr: *const u32, n: usize, _v: *mut $t, _nv: usize) -> i32 {
            $crate::fmi3::other_type::<$m>(c, stringify!($name), $tn, vr, n, true)
        }
    };
    ($m:ty, set, $name:ident, $t:ty, $tn:literal) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name(c: *mut ::std::ffi::c_void, vr: *const u32, n: usize, _v: *const $t, _nv: usize) -> i32 {
            $crate::fmi3::other_type::<$m>(c, stringify!($name), $tn, vr, n, false)
        }
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_refuse {
    ($m:ty, $name:ident ( $($arg:ident : $t:ty),* ) $what:literal) => {
        #[no_mangle]
        pub extern "C" fn $name(c: *mut ::std::ffi::c_void, $($arg: $t),*) -> i32 {
            $( let _ = $arg; )*
            $crate::fmi3::unsupported::<$m>(c, stringify!($name), $what)
        }
    };
}
