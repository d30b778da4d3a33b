//! FMI 3.0: the generic bodies of the co-simulation functions. [`export_fmi3!`](crate::export_fmi3)
//! stamps out every function of the FMI 3.0 API (the model-exchange and scheduled-execution ones
//! refuse with a message), each checked against its `fmi_types::fmi3` signature.

use crate::call::guard;
use crate::description::{self, FmiVersion};
use crate::ffi::{categories, out, slice, slice_mut, string};
use crate::instance::{kinds, Failure, Instance, Kind, Result, State, Status};
use crate::logging::{emit, LogSink};
use crate::{handle, Model};
use fmi_types::fmi3::{self, Boolean, InstanceEnvironment, LogMessageCallback};
use std::ffi::{c_int, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

pub use kinds::{Float64 as Float64Kind, Int32 as Int32Kind, Int64 as Int64Kind};
pub type BooleanKind = kinds::Fmi3Boolean;

fn ok(r: Result<()>) -> Result<Status> {
    r.map(|_| Status::Ok)
}

/// # Safety
/// As `fmi2::call`.
unsafe fn call<M: Model>(c: fmi3::Instance, function: &str, body: impl FnOnce(&mut Instance<M>) -> Result<Status>) -> fmi3::Status {
    // SAFETY: forwarded contract.
    unsafe { guard::<M>(c, function, body) as fmi3::Status }
}

fn check_counts(function: &str, n_vr: usize, n_values: usize) -> Result<()> {
    if n_vr == n_values {
        Ok(())
    } else {
        Err(Failure::error(format!("{function}: {n_vr} value references but {n_values} values (these FMUs have scalars only)")))
    }
}

/// # Safety
/// Arguments as in the FMI 3.0 standard; invalid ones are refused with a log message.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    instance_name: fmi3::String,
    token: fmi3::String,
    resource_path: fmi3::String,
    logging_on: Boolean,
    event_mode_used: Boolean,
    environment: InstanceEnvironment,
    log_message: Option<LogMessageCallback>,
) -> fmi3::Instance {
    let sink = match log_message {
        Some(callback) => LogSink::Fmi3 { callback, environment },
        None => LogSink::None,
    };
    let attempt = catch_unwind(AssertUnwindSafe(|| -> std::result::Result<fmi3::Instance, (String, String)> {
        // SAFETY: strings are NUL-terminated or NULL by the host's contract.
        let name = unsafe { string(instance_name, "instanceName") }.map_err(|f| (String::new(), f.message))?;
        let fail = |message: String| (name.clone(), message);
        if name.trim().is_empty() {
            return Err(fail("fmi3InstantiateCoSimulation: instanceName must not be empty".into()));
        }
        // SAFETY: as above.
        let given = unsafe { string(token, "instantiationToken") }.map_err(|f| fail(f.message))?;
        let expected = description::token::<M>(FmiVersion::V3).map_err(fail)?;
        if given != expected {
            return Err(fail(format!("fmi3InstantiateCoSimulation: instantiationToken {given} does not match {} ({expected})", M::NAME)));
        }
        if event_mode_used != 0 {
            return Err(fail("fmi3InstantiateCoSimulation: eventModeUsed requested, but hasEventMode is false".into()));
        }
        let resources = if resource_path.is_null() {
            None
        } else {
            // SAFETY: as above.
            Some(PathBuf::from(unsafe { string(resource_path, "resourcePath") }.map_err(|f| fail(f.message))?))
        };
        let instance = Instance::<M>::new(&name, FmiVersion::V3, expected, sink, logging_on != 0, resources);
        instance.log(Status::Ok, "logEvents", "instantiated (FMI 3.0 co-simulation)");
        handle::register(instance).ok_or_else(|| {
            fail(format!("fmi3InstantiateCoSimulation: {} instances are alive, the most one library holds", handle::CAPACITY))
        })
    }));
    match attempt {
        Ok(Ok(instance)) => instance,
        Ok(Err((name, message))) => {
            emit(sink, &CString::new(name).unwrap_or_default(), Status::Error as c_int, "logStatusError", &message);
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
    instance_name: fmi3::String,
    interface: &str,
    environment: InstanceEnvironment,
    log_message: Option<LogMessageCallback>,
) -> fmi3::Instance {
    if let Some(callback) = log_message {
        // SAFETY: NULL or a string by the caller's contract.
        let name = unsafe { string(instance_name, "instanceName") }.unwrap_or_default();
        let message = format!("{} is a co-simulation FMU; {interface} is not supported", M::NAME);
        let sink = LogSink::Fmi3 { callback, environment };
        emit(sink, &CString::new(name).unwrap_or_default(), Status::Error as c_int, "logStatusError", &message);
    }
    std::ptr::null_mut()
}

/// # Safety
/// FMI 3.0 arguments.
pub unsafe fn set_debug_logging<M: Model>(c: fmi3::Instance, on: Boolean, n: usize, cats: *const fmi3::String) -> fmi3::Status {
    // SAFETY: `cats` holds `n` strings by the caller's contract.
    unsafe { call::<M>(c, "fmi3SetDebugLogging", |i| ok(i.set_debug_logging(on != 0, &categories(cats, n)?))) }
}

/// # Safety
/// FMI 3.0 arguments.
pub unsafe fn enter_initialization_mode<M: Model>(
    c: fmi3::Instance,
    tolerance_defined: Boolean,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: Boolean,
    stop_time: f64,
) -> fmi3::Status {
    let stop = (stop_time_defined != 0).then_some(stop_time);
    let tolerance = (tolerance_defined != 0).then_some(tolerance);
    // SAFETY: the handle is checked by `call`.
    unsafe {
        call::<M>(c, "fmi3EnterInitializationMode", |i| {
            i.setup_experiment(start_time, stop, tolerance)?;
            ok(i.enter_initialization_mode())
        })
    }
}

/// The functions that take only the instance.
///
/// # Safety
/// FMI 3.0 arguments.
pub unsafe fn lifecycle<M: Model>(c: fmi3::Instance, function: &str, body: fn(&mut Instance<M>) -> Result<()>) -> fmi3::Status {
    // SAFETY: the handle is checked by `call`.
    unsafe { call::<M>(c, function, |i| ok(body(i))) }
}

/// # Safety
/// FMI 3.0 arguments.
pub unsafe fn get<M: Model, K: Kind>(
    c: fmi3::Instance,
    function: &str,
    vr: *const u32,
    nvr: usize,
    v: *mut K::C,
    nv: usize,
) -> fmi3::Status {
    // SAFETY: the arrays hold `nvr` / `nv` elements by the caller's contract; NULL is refused.
    unsafe {
        call::<M>(c, function, |i| {
            check_counts(function, nvr, nv)?;
            ok(i.get::<K>(slice(vr, nvr, "valueReferences")?, slice_mut(v, nv, "values")?))
        })
    }
}

/// # Safety
/// FMI 3.0 arguments.
pub unsafe fn set<M: Model, K: Kind>(
    c: fmi3::Instance,
    function: &str,
    vr: *const u32,
    nvr: usize,
    v: *const K::C,
    nv: usize,
) -> fmi3::Status {
    // SAFETY: as in `get`.
    unsafe {
        call::<M>(c, function, |i| {
            check_counts(function, nvr, nv)?;
            ok(i.set::<K>(slice(vr, nvr, "valueReferences")?, slice(v, nv, "values")?))
        })
    }
}

/// Get or set of a type these models have no variables of (Float32, Int8, ..., Binary, Clock).
///
/// # Safety
/// FMI 3.0 arguments.
pub unsafe fn other_type<M: Model>(
    c: fmi3::Instance,
    function: &str,
    type_name: &str,
    vr: *const u32,
    nvr: usize,
    get: bool,
) -> fmi3::Status {
    let states: &[State] = if get { &Instance::<M>::GET_STATES } else { &Instance::<M>::SET_STATES };
    // SAFETY: `vr` holds `nvr` elements by the caller's contract.
    unsafe { call::<M>(c, function, |i| ok(i.reject_type(function, slice(vr, nvr, "valueReferences")?, type_name, states))) }
}

/// # Safety
/// FMI 3.0 arguments; all four output pointers must be writable.
pub unsafe fn do_step<M: Model>(
    c: fmi3::Instance,
    t: f64,
    h: f64,
    event_handling_needed: *mut Boolean,
    terminate_simulation: *mut Boolean,
    early_return: *mut Boolean,
    last_successful_time: *mut f64,
) -> fmi3::Status {
    // SAFETY: the out pointers are writable by the caller's contract; NULL is refused.
    unsafe {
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
}

/// # Safety
/// `n` writable.
pub unsafe fn number_of_dependencies<M: Model>(c: fmi3::Instance, _vr: u32, n: *mut usize) -> fmi3::Status {
    // SAFETY: the caller's contract.
    unsafe {
        call::<M>(c, "fmi3GetNumberOfVariableDependencies", |_| {
            let _ = out(n, "nDependencies")?;
            Err(Failure::error("not supported: providesPerElementDependencies is false (see the ModelStructure)"))
        })
    }
}

/// Exports every FMI 3.0 function for a model; see [`crate::export_fmu!`].
#[macro_export]
macro_rules! export_fmi3 {
    ($m:ty) => {
        const _: () = {
            use ::std::ffi::{c_char, c_void};
            use $crate::fmi2 as f2;
            use $crate::fmi3 as f3;
            use $crate::fmi_types::fmi3::{self as t, Boolean as B, FmuState as S, Instance as I, LogMessageCallback, Status as R, String as Str};
            use $crate::instance::Instance;
            type Vr = u32;
            type Env = *mut c_void;

            $crate::__export_fn!(fmi3GetVersion: t::GetVersion = () -> *const c_char { c"3.0".as_ptr() });
            $crate::__export_fn!(fmi3SetDebugLogging: t::SetDebugLogging = (c: I, on: B, n: usize, cats: *const Str) -> R {
                f3::set_debug_logging::<$m>(c, on, n, cats)
            });
            $crate::__export_fn!(fmi3InstantiateModelExchange: t::InstantiateModelExchange =
                (name: Str, _token: Str, _res: Str, _vis: B, _log: B, env: Env, log_message: Option<LogMessageCallback>) -> I {
                f3::refuse_instantiation::<$m>(name, "model exchange", env, log_message)
            });
            $crate::__export_fn!(fmi3InstantiateCoSimulation: t::InstantiateCoSimulation = (
                name: Str, token: Str, res: Str, _vis: B, log: B, event_mode_used: B, _early_return_allowed: B,
                _required: *const Vr, _n_required: usize, env: Env, log_message: Option<LogMessageCallback>,
                _intermediate: Option<t::IntermediateUpdateCallback>
            ) -> I {
                f3::instantiate_co_simulation::<$m>(name, token, res, log, event_mode_used, env, log_message)
            });
            $crate::__export_fn!(fmi3InstantiateScheduledExecution: t::InstantiateScheduledExecution = (
                name: Str, _token: Str, _res: Str, _vis: B, _log: B, env: Env, log_message: Option<LogMessageCallback>,
                _clock_update: Option<t::ClockUpdateCallback>, _lock: Option<t::LockPreemptionCallback>, _unlock: Option<t::UnlockPreemptionCallback>
            ) -> I {
                f3::refuse_instantiation::<$m>(name, "scheduled execution", env, log_message)
            });
            $crate::__export_fn!(fmi3FreeInstance: t::FreeInstance = (c: I) { f2::free_instance::<$m>(c) });
            $crate::__export_fn!(fmi3EnterInitializationMode: t::EnterInitializationMode =
                (c: I, tol_def: B, tol: f64, start: f64, stop_def: B, stop: f64) -> R {
                f3::enter_initialization_mode::<$m>(c, tol_def, tol, start, stop_def, stop)
            });
            $crate::__export_fn!(fmi3ExitInitializationMode: t::InstanceCall = (c: I) -> R {
                f3::lifecycle::<$m>(c, "fmi3ExitInitializationMode", Instance::exit_initialization_mode)
            });
            $crate::__export_fn!(fmi3Terminate: t::InstanceCall = (c: I) -> R { f3::lifecycle::<$m>(c, "fmi3Terminate", Instance::terminate) });
            $crate::__export_fn!(fmi3Reset: t::InstanceCall = (c: I) -> R { f3::lifecycle::<$m>(c, "fmi3Reset", Instance::reset) });

            $crate::__export_fn!(fmi3GetFloat64: t::Getter<f64> = (c: I, vr: *const Vr, n: usize, v: *mut f64, nv: usize) -> R {
                f3::get::<$m, f3::Float64Kind>(c, "fmi3GetFloat64", vr, n, v, nv)
            });
            $crate::__export_fn!(fmi3GetInt32: t::Getter<i32> = (c: I, vr: *const Vr, n: usize, v: *mut i32, nv: usize) -> R {
                f3::get::<$m, f3::Int32Kind>(c, "fmi3GetInt32", vr, n, v, nv)
            });
            $crate::__export_fn!(fmi3GetInt64: t::Getter<i64> = (c: I, vr: *const Vr, n: usize, v: *mut i64, nv: usize) -> R {
                f3::get::<$m, f3::Int64Kind>(c, "fmi3GetInt64", vr, n, v, nv)
            });
            $crate::__export_fn!(fmi3GetBoolean: t::Getter<B> = (c: I, vr: *const Vr, n: usize, v: *mut B, nv: usize) -> R {
                f3::get::<$m, f3::BooleanKind>(c, "fmi3GetBoolean", vr, n, v, nv)
            });
            $crate::__export_fn!(fmi3SetFloat64: t::Setter<f64> = (c: I, vr: *const Vr, n: usize, v: *const f64, nv: usize) -> R {
                f3::set::<$m, f3::Float64Kind>(c, "fmi3SetFloat64", vr, n, v, nv)
            });
            $crate::__export_fn!(fmi3SetInt32: t::Setter<i32> = (c: I, vr: *const Vr, n: usize, v: *const i32, nv: usize) -> R {
                f3::set::<$m, f3::Int32Kind>(c, "fmi3SetInt32", vr, n, v, nv)
            });
            $crate::__export_fn!(fmi3SetInt64: t::Setter<i64> = (c: I, vr: *const Vr, n: usize, v: *const i64, nv: usize) -> R {
                f3::set::<$m, f3::Int64Kind>(c, "fmi3SetInt64", vr, n, v, nv)
            });
            $crate::__export_fn!(fmi3SetBoolean: t::Setter<B> = (c: I, vr: *const Vr, n: usize, v: *const B, nv: usize) -> R {
                f3::set::<$m, f3::BooleanKind>(c, "fmi3SetBoolean", vr, n, v, nv)
            });
            $crate::__fmi3_other!($m, get, fmi3GetFloat32, f32, "Float32");
            $crate::__fmi3_other!($m, get, fmi3GetInt8, i8, "Int8");
            $crate::__fmi3_other!($m, get, fmi3GetUInt8, u8, "UInt8");
            $crate::__fmi3_other!($m, get, fmi3GetInt16, i16, "Int16");
            $crate::__fmi3_other!($m, get, fmi3GetUInt16, u16, "UInt16");
            $crate::__fmi3_other!($m, get, fmi3GetUInt32, u32, "UInt32");
            $crate::__fmi3_other!($m, get, fmi3GetUInt64, u64, "UInt64");
            $crate::__fmi3_other!($m, get, fmi3GetString, Str, "String");
            $crate::__fmi3_other!($m, set, fmi3SetFloat32, f32, "Float32");
            $crate::__fmi3_other!($m, set, fmi3SetInt8, i8, "Int8");
            $crate::__fmi3_other!($m, set, fmi3SetUInt8, u8, "UInt8");
            $crate::__fmi3_other!($m, set, fmi3SetInt16, i16, "Int16");
            $crate::__fmi3_other!($m, set, fmi3SetUInt16, u16, "UInt16");
            $crate::__fmi3_other!($m, set, fmi3SetUInt32, u32, "UInt32");
            $crate::__fmi3_other!($m, set, fmi3SetUInt64, u64, "UInt64");
            $crate::__fmi3_other!($m, set, fmi3SetString, Str, "String");
            $crate::__export_fn!(fmi3GetBinary: t::GetBinary = (c: I, vr: *const Vr, n: usize, _sizes: *mut usize, _v: *mut t::Binary, _nv: usize) -> R {
                f3::other_type::<$m>(c, "fmi3GetBinary", "Binary", vr, n, true)
            });
            $crate::__export_fn!(fmi3SetBinary: t::SetBinary = (c: I, vr: *const Vr, n: usize, _sizes: *const usize, _v: *const t::Binary, _nv: usize) -> R {
                f3::other_type::<$m>(c, "fmi3SetBinary", "Binary", vr, n, false)
            });
            $crate::__export_fn!(fmi3GetClock: t::GetClock = (c: I, vr: *const Vr, n: usize, _v: *mut B) -> R {
                f3::other_type::<$m>(c, "fmi3GetClock", "Clock", vr, n, true)
            });
            $crate::__export_fn!(fmi3SetClock: t::SetClock = (c: I, vr: *const Vr, n: usize, _v: *const B) -> R {
                f3::other_type::<$m>(c, "fmi3SetClock", "Clock", vr, n, false)
            });

            $crate::__export_fn!(fmi3GetNumberOfVariableDependencies: t::GetNumberOfVariableDependencies = (c: I, vr: Vr, n: *mut usize) -> R {
                f3::number_of_dependencies::<$m>(c, vr, n)
            });
            $crate::__export_fn!(fmi3GetVariableDependencies: t::GetVariableDependencies =
                (c: I, _dependent: Vr, _ei: *mut usize, _ind: *mut Vr, _eii: *mut usize, _kinds: *mut i32, _n: usize) -> R {
                f2::unsupported::<$m>(c, "fmi3GetVariableDependencies", "providesPerElementDependencies is false (see the ModelStructure)")
            });

            $crate::__export_fn!(fmi3GetFMUState: t::GetFmuState = (c: I, s: *mut S) -> R { f2::get_fmu_state::<$m>(c, "fmi3GetFMUState", s) });
            $crate::__export_fn!(fmi3SetFMUState: t::SetFmuState = (c: I, s: S) -> R { f2::set_fmu_state::<$m>(c, "fmi3SetFMUState", s) });
            $crate::__export_fn!(fmi3FreeFMUState: t::FreeFmuState = (c: I, s: *mut S) -> R { f2::free_fmu_state::<$m>(c, "fmi3FreeFMUState", s) });
            $crate::__export_fn!(fmi3SerializedFMUStateSize: t::SerializedFmuStateSize = (c: I, s: S, size: *mut usize) -> R {
                f2::serialized_size::<$m>(c, "fmi3SerializedFMUStateSize", s, size)
            });
            $crate::__export_fn!(fmi3SerializeFMUState: t::SerializeFmuState = (c: I, s: S, bytes: *mut u8, size: usize) -> R {
                f2::serialize::<$m>(c, "fmi3SerializeFMUState", s, bytes, size)
            });
            $crate::__export_fn!(fmi3DeserializeFMUState: t::DeserializeFmuState = (c: I, bytes: *const u8, size: usize, s: *mut S) -> R {
                f2::deserialize::<$m>(c, "fmi3DeserializeFMUState", bytes, size, s)
            });

            $crate::__fmi3_refuse!($m, fmi3GetDirectionalDerivative: t::Derivative = (_u: *const Vr, _nu: usize, _k: *const Vr, _nk: usize, _seed: *const f64, _ns: usize, _sens: *mut f64, _nsens: usize)
                "providesDirectionalDerivatives is false");
            $crate::__fmi3_refuse!($m, fmi3GetAdjointDerivative: t::Derivative = (_u: *const Vr, _nu: usize, _k: *const Vr, _nk: usize, _seed: *const f64, _ns: usize, _sens: *mut f64, _nsens: usize)
                "providesAdjointDerivatives is false");
            $crate::__fmi3_refuse!($m, fmi3EnterConfigurationMode: t::InstanceCall = () "no structural parameters");
            $crate::__fmi3_refuse!($m, fmi3ExitConfigurationMode: t::InstanceCall = () "no structural parameters");
            $crate::__fmi3_refuse!($m, fmi3GetIntervalDecimal: t::GetIntervalDecimal = (_vr: *const Vr, _n: usize, _i: *mut f64, _q: *mut i32) "no clocks");
            $crate::__fmi3_refuse!($m, fmi3GetIntervalFraction: t::GetIntervalFraction = (_vr: *const Vr, _n: usize, _counters: *mut u64, _r: *mut u64, _q: *mut i32) "no clocks");
            $crate::__fmi3_refuse!($m, fmi3GetShiftDecimal: t::GetShiftDecimal = (_vr: *const Vr, _n: usize, _s: *mut f64) "no clocks");
            $crate::__fmi3_refuse!($m, fmi3GetShiftFraction: t::GetShiftFraction = (_vr: *const Vr, _n: usize, _counters: *mut u64, _r: *mut u64) "no clocks");
            $crate::__fmi3_refuse!($m, fmi3SetIntervalDecimal: t::SetIntervalDecimal = (_vr: *const Vr, _n: usize, _i: *const f64) "no clocks");
            $crate::__fmi3_refuse!($m, fmi3SetIntervalFraction: t::SetIntervalFraction = (_vr: *const Vr, _n: usize, _counters: *const u64, _r: *const u64) "no clocks");
            $crate::__fmi3_refuse!($m, fmi3SetShiftDecimal: t::SetShiftDecimal = (_vr: *const Vr, _n: usize, _s: *const f64) "no clocks");
            $crate::__fmi3_refuse!($m, fmi3SetShiftFraction: t::SetShiftFraction = (_vr: *const Vr, _n: usize, _counters: *const u64, _r: *const u64) "no clocks");
            $crate::__fmi3_refuse!($m, fmi3EvaluateDiscreteStates: t::InstanceCall = () "hasEventMode is false");
            $crate::__fmi3_refuse!($m, fmi3UpdateDiscreteStates: t::UpdateDiscreteStates = (_need: *mut B, _term: *mut B, _nom: *mut B, _val: *mut B, _next_def: *mut B, _next: *mut f64)
                "hasEventMode is false");
            $crate::__fmi3_refuse!($m, fmi3EnterEventMode: t::InstanceCall = () "hasEventMode is false");
            $crate::__fmi3_refuse!($m, fmi3EnterStepMode: t::InstanceCall = () "hasEventMode is false: the FMU is in step mode after initialization");

            $crate::__fmi3_refuse!($m, fmi3EnterContinuousTimeMode: t::InstanceCall = () "model exchange");
            $crate::__fmi3_refuse!($m, fmi3CompletedIntegratorStep: t::CompletedIntegratorStep = (_no_prior: B, _enter: *mut B, _term: *mut B) "model exchange");
            $crate::__fmi3_refuse!($m, fmi3SetTime: t::SetTime = (_t: f64) "model exchange");
            $crate::__fmi3_refuse!($m, fmi3SetContinuousStates: t::SetContinuousStates = (_x: *const f64, _n: usize) "model exchange");
            $crate::__fmi3_refuse!($m, fmi3GetContinuousStateDerivatives: t::GetStates = (_dx: *mut f64, _n: usize) "model exchange");
            $crate::__fmi3_refuse!($m, fmi3GetEventIndicators: t::GetStates = (_z: *mut f64, _n: usize) "model exchange");
            $crate::__fmi3_refuse!($m, fmi3GetContinuousStates: t::GetStates = (_x: *mut f64, _n: usize) "model exchange");
            $crate::__fmi3_refuse!($m, fmi3GetNominalsOfContinuousStates: t::GetStates = (_x: *mut f64, _n: usize) "model exchange");
            $crate::__fmi3_refuse!($m, fmi3GetNumberOfEventIndicators: t::GetCount = (_n: *mut usize) "model exchange");
            $crate::__fmi3_refuse!($m, fmi3GetNumberOfContinuousStates: t::GetCount = (_n: *mut usize) "model exchange");

            $crate::__fmi3_refuse!($m, fmi3GetOutputDerivatives: t::GetOutputDerivatives = (_vr: *const Vr, _n: usize, _o: *const i32, _v: *mut f64, _nv: usize)
                "maxOutputDerivativeOrder is 0");
            $crate::__export_fn!(fmi3DoStep: t::DoStep = (c: I, t: f64, h: f64, _no_prior: B, event: *mut B, term: *mut B, early: *mut B, last: *mut f64) -> R {
                f3::do_step::<$m>(c, t, h, event, term, early, last)
            });
            $crate::__fmi3_refuse!($m, fmi3ActivateModelPartition: t::ActivateModelPartition = (_clock: Vr, _t: f64) "scheduled execution");
        };
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_other {
    ($m:ty, get, $name:ident, $t:ty, $tn:literal) => {
        $crate::__export_fn!($name: $crate::fmi_types::fmi3::Getter<$t> = (c: *mut ::std::ffi::c_void, vr: *const u32, n: usize, _v: *mut $t, _nv: usize) -> i32 {
            $crate::fmi3::other_type::<$m>(c, stringify!($name), $tn, vr, n, true)
        });
    };
    ($m:ty, set, $name:ident, $t:ty, $tn:literal) => {
        $crate::__export_fn!($name: $crate::fmi_types::fmi3::Setter<$t> = (c: *mut ::std::ffi::c_void, vr: *const u32, n: usize, _v: *const $t, _nv: usize) -> i32 {
            $crate::fmi3::other_type::<$m>(c, stringify!($name), $tn, vr, n, false)
        });
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_refuse {
    ($m:ty, $name:ident: $ty:ty = ( $($arg:ident : $t:ty),* ) $what:literal) => {
        $crate::__export_fn!($name: $ty = (c: *mut ::std::ffi::c_void $(, $arg: $t)*) -> i32 {
            $( let _ = $arg; )*
            $crate::fmi2::unsupported::<$m>(c, stringify!($name), $what)
        });
    };
}
