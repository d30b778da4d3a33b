//! One FMU instance in this process and its calls. Its log messages go to the `log` facade
//! (target `fmu::<instance>`, field `instance`), and the last ones are kept for error messages.

use super::description::VarType;
use super::fmu::{Api, Fmu};
use super::values::{SavedState, StepEnd, Value};
use crate::Error;
use fmi_types::{fmi2, fmi3, status};
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::Path;
use std::sync::Mutex;

type Handle = *mut c_void;

extern "C" {
    /// The C trampoline (fmi2_logger.c) that formats FMI 2.0's variadic message.
    fn harness_fmi2_logger(env: *mut c_void, instance: *const c_char, status: c_int, category: *const c_char, message: *const c_char, ...);
    #[link_name = "calloc"]
    fn libc_calloc(n: usize, size: usize) -> *mut c_void;
    #[link_name = "free"]
    fn libc_free(p: *mut c_void);
}

unsafe extern "C" fn allocate(n: usize, size: usize) -> *mut c_void {
    // SAFETY: calloc accepts any sizes and returns NULL when it cannot.
    unsafe { libc_calloc(n, size) }
}

unsafe extern "C" fn free(p: *mut c_void) {
    // SAFETY: the FMU frees what `allocate` gave it (FMI 2.0 contract).
    unsafe { libc_free(p) }
}

/// Called by the C trampoline with the formatted message.
#[no_mangle]
unsafe extern "C" fn harness_fmi2_log(
    env: *mut c_void,
    _instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: env is the LogContext we registered; the strings are the FMU's, NUL-terminated.
    let _ = std::panic::catch_unwind(|| unsafe { record(env, status, category, message) });
}

unsafe extern "C" fn fmi3_log(env: *mut c_void, status: c_int, category: *const c_char, message: *const c_char) {
    // SAFETY: as above.
    let _ = std::panic::catch_unwind(|| unsafe { record(env, status, category, message) });
}

/// # Safety
/// `env` is null or the instance's `LogContext`; the strings are null or NUL-terminated.
unsafe fn record(env: *mut c_void, status: c_int, category: *const c_char, message: *const c_char) {
    // SAFETY: the caller's contract.
    let Some(log) = (unsafe { (env as *const LogContext).as_ref() }) else { return };
    // SAFETY: the caller's contract.
    let text = |p: *const c_char| if p.is_null() { String::new() } else { unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned() };
    let line = format!("[{}] {} ({}): {}", log.instance, status::name(status), text(category), text(message));
    let level = match status {
        status::OK => log::Level::Info,
        status::WARNING | status::DISCARD => log::Level::Warn,
        _ => log::Level::Error,
    };
    log::log!(target: &log.target, level, instance = log.instance.as_str(); "{line}");
    let mut kept = log.messages.lock().unwrap_or_else(|e| e.into_inner());
    if kept.len() == 20 {
        kept.remove(0);
    }
    kept.push(line);
}

/// Where an instance's log goes: the instance name for the prefix, the last messages.
struct LogContext {
    instance: String,
    target: String,
    messages: Mutex<Vec<String>>,
}

/// Percent-encode a path as a file URI (FMI 2.0's fmuResourceLocation).
fn file_uri(path: &Path) -> String {
    let mut uri = String::from("file://");
    for byte in path.to_string_lossy().bytes() {
        match byte {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'/' | b'-' | b'_' | b'.' | b'~' => uri.push(byte as char),
            _ => uri.push_str(&format!("%{byte:02X}")),
        }
    }
    uri
}

/// Element types of FMI 3.0 arrays that a number (f64) holds exactly.
trait Native: Copy + Default {
    fn to_f64(self) -> f64;
    fn from_f64(x: f64) -> Self;
}

macro_rules! native {
    ($($t:ty),*) => {$(
        impl Native for $t {
            fn to_f64(self) -> f64 {
                self as f64
            }
            fn from_f64(x: f64) -> Self {
                x as $t
            }
        }
    )*};
}
native!(f32, i8, u8, i16, u16, i32, u32, i64, u64);

/// One FMU instance in this process.
pub(crate) struct Local {
    pub name: String,
    pub fmu: Fmu,
    handle: Handle,
    log: Box<LogContext>,
    /// Kept alive for FMI 2.0, which may keep the pointer.
    _callbacks: Option<Box<fmi2::CallbackFunctions>>,
    /// Boolean conversion buffers (FMI 2.0 int, FMI 3.0 byte), reused: no allocation per step;
    /// `flags2` also holds `get_numbers`' and `set_numbers`' Integers.
    flags2: Vec<c_int>,
    flags3: Vec<u8>,
    /// Enumeration buffer (FMI 3.0 Int64).
    wide: Vec<i64>,
    /// `get_numbers`' and `set_numbers`' Booleans and FMI 3.0 Enumerations (the typed calls
    /// use `flags2`, `flags3` and `wide` themselves).
    bools: Vec<bool>,
    longs: Vec<i64>,
    /// Raw room for any FMI 3.0 element type (8-byte aligned), reused: no allocation per step.
    raw: Vec<u64>,
    /// String and binary call buffers.
    pointers: Vec<*const c_char>,
    sizes: Vec<usize>,
    texts: Vec<CString>,
}

// SAFETY: one instance is used by one thread at a time, as FMI requires; the handle and the
// logger context move with it.
unsafe impl Send for Local {}

/// The body of a call on either API version: `$api` is bound to the version's function table.
macro_rules! on_api {
    ($table:expr, $api:ident => $v2:expr, $v3:expr) => {
        match $table {
            Api::V2($api) => $v2,
            Api::V3($api) => $v3,
        }
    };
}

impl Local {
    pub fn instantiate(fmu: &Fmu, name: &str) -> Result<Local, Error> {
        let log = Box::new(LogContext { instance: name.to_string(), target: format!("fmu::{name}"), messages: Mutex::new(Vec::new()) });
        let env = &*log as *const LogContext as *mut c_void;
        let c_name = CString::new(name).map_err(|_| Error::Settings(format!("instance name {name:?} contains NUL")))?;
        let token = CString::new(fmu.info.token.clone()).unwrap_or_default();
        let mut callbacks = None;
        // SAFETY: every pointer passed lives until the call returns; the callbacks and the log
        // context live as long as the instance (they are its fields).
        let handle = unsafe {
            on_api!(&fmu.loaded.api, api => {
                let cb = Box::new(fmi2::CallbackFunctions {
                    logger: Some(harness_fmi2_logger),
                    allocate_memory: Some(allocate),
                    free_memory: Some(free),
                    step_finished: None,
                    component_environment: env,
                });
                let uri = CString::new(file_uri(&fmu.resources())).unwrap_or_default();
                let h = (api.instantiate)(c_name.as_ptr(), fmi2::CO_SIMULATION, token.as_ptr(), uri.as_ptr(), &*cb, 0, 0);
                callbacks = Some(cb);
                h
            }, {
                let path = CString::new(format!("{}/", fmu.resources().display())).unwrap_or_default();
                (api.instantiate)(c_name.as_ptr(), token.as_ptr(), path.as_ptr(), 0, 0, 0, 0, std::ptr::null(), 0, env, Some(fmi3_log), None)
            })
        };
        let instance = Local {
            name: name.to_string(),
            fmu: fmu.clone(),
            handle,
            log,
            _callbacks: callbacks,
            flags2: Vec::new(),
            flags3: Vec::new(),
            wide: Vec::new(),
            bools: Vec::new(),
            longs: Vec::new(),
            raw: Vec::new(),
            pointers: Vec::new(),
            sizes: Vec::new(),
            texts: Vec::new(),
        };
        if handle.is_null() {
            return Err(instance.failure("instantiate", status::ERROR));
        }
        Ok(instance)
    }

    /// The error for a call that returned `status`, with the instance's last log messages.
    fn failure(&self, function: &str, status: c_int) -> Error {
        let messages = self.log.messages.lock().map(|m| m.clone()).unwrap_or_default();
        Error::Fmu {
            instance: self.name.clone(),
            function: function.to_string(),
            status: status::name(status).to_string(),
            time: None,
            log: messages,
        }
    }

    #[inline]
    fn check(&self, function: &str, status: c_int) -> Result<(), Error> {
        if status <= status::WARNING {
            Ok(())
        } else {
            Err(self.failure(function, status))
        }
    }

    fn unsupported(&self, what: String) -> Error {
        Error::Unsupported { instance: self.name.clone(), what }
    }

    pub fn fmi_major(&self) -> u8 {
        self.fmu.info.fmi_major
    }

    /// `tolerance`: the relative tolerance the FMU's integrator is given (toleranceDefined).
    pub fn enter_initialization_mode(&mut self, start: f64, stop: Option<f64>, tolerance: Option<f64>) -> Result<(), Error> {
        let (defined, stop) = (stop.is_some(), stop.unwrap_or(0.0));
        let (tolerance_defined, tolerance) = (tolerance.is_some(), tolerance.unwrap_or(0.0));
        // SAFETY: a live handle of this API (every call below: the handle is ours until Drop).
        unsafe {
            on_api!(&self.fmu.loaded.api, api => {
                self.check(
                    "fmi2SetupExperiment",
                    (api.setup_experiment)(self.handle, tolerance_defined as c_int, tolerance, start, defined as c_int, stop),
                )?;
                self.check("fmi2EnterInitializationMode", (api.enter_initialization_mode)(self.handle))
            }, self.check(
                "fmi3EnterInitializationMode",
                (api.enter_initialization_mode)(self.handle, tolerance_defined as u8, tolerance, start, defined as u8, stop),
            ))
        }
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), Error> {
        // SAFETY: a live handle.
        let (function, status) = unsafe {
            on_api!(&self.fmu.loaded.api, api => ("fmi2ExitInitializationMode", (api.exit_initialization_mode)(self.handle)),
                ("fmi3ExitInitializationMode", (api.exit_initialization_mode)(self.handle)))
        };
        self.check(function, status)
    }

    pub fn terminate(&mut self) -> Result<(), Error> {
        // SAFETY: a live handle.
        let (function, status) = unsafe {
            on_api!(&self.fmu.loaded.api, api => ("fmi2Terminate", (api.terminate)(self.handle)), ("fmi3Terminate", (api.terminate)(self.handle)))
        };
        self.check(function, status)
    }

    pub fn reset(&mut self) -> Result<(), Error> {
        let (function, reset) = on_api!(&self.fmu.loaded.api, api => ("fmi2Reset", api.reset), ("fmi3Reset", api.reset));
        let reset = reset.ok_or_else(|| self.unsupported(format!("the FMU does not export {function}")))?;
        // SAFETY: a live handle.
        self.check(function, unsafe { reset(self.handle) })
    }

    #[inline(always)]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), Error> {
        debug_assert_eq!(vrs.len(), values.len());
        // SAFETY: a live handle; both slices hold vrs.len() elements.
        let status = unsafe {
            on_api!(&self.fmu.loaded.api, api => (api.set_real)(self.handle, vrs.as_ptr(), vrs.len(), values.as_ptr()),
                (api.set_float64)(self.handle, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()))
        };
        self.check("set Real/Float64", status)
    }

    #[inline(always)]
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), Error> {
        debug_assert_eq!(vrs.len(), values.len());
        // SAFETY: as in set_real.
        let status = unsafe {
            on_api!(&self.fmu.loaded.api, api => (api.get_real)(self.handle, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()),
                (api.get_float64)(self.handle, vrs.as_ptr(), vrs.len(), values.as_mut_ptr(), values.len()))
        };
        self.check("get Real/Float64", status)
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), Error> {
        // SAFETY: as in set_real.
        let status = unsafe {
            on_api!(&self.fmu.loaded.api, api => (api.set_integer)(self.handle, vrs.as_ptr(), vrs.len(), values.as_ptr()),
                (api.set_int32)(self.handle, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()))
        };
        self.check("set Integer/Int32", status)
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), Error> {
        // SAFETY: as in set_real.
        let status = unsafe {
            on_api!(&self.fmu.loaded.api, api => (api.get_integer)(self.handle, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()),
                (api.get_int32)(self.handle, vrs.as_ptr(), vrs.len(), values.as_mut_ptr(), values.len()))
        };
        self.check("get Integer/Int32", status)
    }

    /// Enumerations: FMI 2.0 through fmi2SetInteger, FMI 3.0 through fmi3SetInt64.
    pub fn set_enumeration(&mut self, vrs: &[u32], values: &[i64]) -> Result<(), Error> {
        match &self.fmu.loaded.api {
            Api::V2(api) => {
                self.flags2.clear();
                self.flags2.extend(values.iter().map(|v| *v as c_int));
                // SAFETY: as in set_real.
                let status = unsafe { (api.set_integer)(self.handle, vrs.as_ptr(), vrs.len(), self.flags2.as_ptr()) };
                self.check("fmi2SetInteger (Enumeration)", status)
            }
            Api::V3(api) => {
                let set = api.set_int64.ok_or_else(|| self.unsupported("the FMU does not export fmi3SetInt64 (Enumeration)".into()))?;
                // SAFETY: as in set_real.
                let status = unsafe { set(self.handle, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) };
                self.check("fmi3SetInt64 (Enumeration)", status)
            }
        }
    }

    pub fn get_enumeration(&mut self, vrs: &[u32], values: &mut [i64]) -> Result<(), Error> {
        match &self.fmu.loaded.api {
            Api::V2(api) => {
                self.flags2.resize(vrs.len(), 0);
                // SAFETY: as in set_real.
                let status = unsafe { (api.get_integer)(self.handle, vrs.as_ptr(), vrs.len(), self.flags2.as_mut_ptr()) };
                values.iter_mut().zip(&self.flags2).for_each(|(o, x)| *o = *x as i64);
                self.check("fmi2GetInteger (Enumeration)", status)
            }
            Api::V3(api) => {
                let get = api.get_int64.ok_or_else(|| self.unsupported("the FMU does not export fmi3GetInt64 (Enumeration)".into()))?;
                self.wide.resize(vrs.len(), 0);
                // SAFETY: as in set_real.
                let status = unsafe { get(self.handle, vrs.as_ptr(), vrs.len(), self.wide.as_mut_ptr(), self.wide.len()) };
                values.copy_from_slice(&self.wide);
                self.check("fmi3GetInt64 (Enumeration)", status)
            }
        }
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), Error> {
        // SAFETY: as in set_real; the conversion buffers hold vrs.len() elements.
        let status = unsafe {
            on_api!(&self.fmu.loaded.api, api => {
                self.flags2.clear();
                self.flags2.extend(values.iter().map(|b| *b as c_int));
                (api.set_boolean)(self.handle, vrs.as_ptr(), vrs.len(), self.flags2.as_ptr())
            }, {
                self.flags3.clear();
                self.flags3.extend(values.iter().map(|b| *b as u8));
                (api.set_boolean)(self.handle, vrs.as_ptr(), vrs.len(), self.flags3.as_ptr(), self.flags3.len())
            })
        };
        self.check("set Boolean", status)
    }

    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<(), Error> {
        // SAFETY: as in set_boolean.
        let status = unsafe {
            on_api!(&self.fmu.loaded.api, api => {
                self.flags2.resize(vrs.len(), 0);
                let s = (api.get_boolean)(self.handle, vrs.as_ptr(), vrs.len(), self.flags2.as_mut_ptr());
                values.iter_mut().zip(&self.flags2).for_each(|(o, x)| *o = *x != 0);
                s
            }, {
                self.flags3.resize(vrs.len(), 0);
                let s = (api.get_boolean)(self.handle, vrs.as_ptr(), vrs.len(), self.flags3.as_mut_ptr(), self.flags3.len());
                values.iter_mut().zip(&self.flags3).for_each(|(o, x)| *o = *x != 0);
                s
            })
        };
        self.check("get Boolean", status)
    }

    #[inline(always)]
    pub fn do_step(&mut self, time: f64, step: f64) -> Result<StepEnd, Error> {
        match &self.fmu.loaded.api {
            Api::V2(api) => {
                // SAFETY: a live handle.
                let s = unsafe { (api.do_step)(self.handle, time, step, 1) };
                if s == status::DISCARD {
                    if let Some(at) = self.fmi2_terminated(api) {
                        return Ok(StepEnd::Terminate { at: at.unwrap_or(time + step) });
                    }
                }
                self.check("fmi2DoStep", s).map(|_| StepEnd::Done)
            }
            Api::V3(api) => {
                let (mut event, mut terminate, mut early, mut last) = (0u8, 0u8, 0u8, time + step);
                // SAFETY: a live handle; the out arguments are locals.
                let s = unsafe { (api.do_step)(self.handle, time, step, 1, &mut event, &mut terminate, &mut early, &mut last) };
                self.check("fmi3DoStep", s)?;
                // Without an early return the step reached its end, whatever lastSuccessfulTime says
                // (the harness does not allow early returns; fmpy reads it the same way).
                Ok(if terminate != 0 { StepEnd::Terminate { at: if early != 0 { last } else { time + step } } } else { StepEnd::Done })
            }
        }
    }

    /// After fmi2Discard: `Some(last successful time, if it says)` when the FMU asks to end
    /// the simulation (fmi2GetBooleanStatus(fmi2Terminated)), `None` for a plain discard.
    #[cold]
    fn fmi2_terminated(&self, api: &super::fmu::Fmi2Api) -> Option<Option<f64>> {
        let get = api.get_boolean_status?;
        let mut terminated = 0;
        // SAFETY: a live handle and a local out argument.
        let s = unsafe { get(self.handle, fmi2::TERMINATED, &mut terminated) };
        if s > status::WARNING || terminated == 0 {
            return None;
        }
        let mut last = f64::NAN;
        let known = api.get_real_status.is_some_and(|f| {
            // SAFETY: as above.
            unsafe { f(self.handle, fmi2::LAST_SUCCESSFUL_TIME, &mut last) <= status::WARNING }
        });
        Some(known.then_some(last))
    }

    fn no_type(&self, ty: VarType) -> Error {
        self.unsupported(format!("FMI {}.0 has no {} variables", self.fmi_major(), ty.name()))
    }

    /// An FMI 3.0 getter of element type `T` into numbers. `n` values in all (arrays count
    /// their elements).
    ///
    /// # Safety
    /// `f` must be this instance's function of type `T`.
    unsafe fn get3<T: Native>(&mut self, f: Option<fmi3::Getter<T>>, name: &str, vrs: &[u32], out: &mut [f64]) -> Result<(), Error> {
        let f = f.ok_or_else(|| self.unsupported(format!("the FMU does not export {name}")))?;
        self.raw.resize(out.len(), 0);
        let p = self.raw.as_mut_ptr() as *mut T;
        // SAFETY: raw holds out.len() elements of 8 bytes, room for as many T (size <= 8, align
        // <= 8); f is the FMU's getter of T (caller's contract).
        let s = unsafe { f(self.handle, vrs.as_ptr(), vrs.len(), p, out.len()) };
        self.check(name, s)?;
        for (i, o) in out.iter_mut().enumerate() {
            // SAFETY: the getter wrote out.len() values of T.
            *o = unsafe { *p.add(i) }.to_f64();
        }
        Ok(())
    }

    /// # Safety
    /// `f` must be this instance's setter of type `T`.
    unsafe fn set3<T: Native>(&mut self, f: Option<fmi3::Setter<T>>, name: &str, vrs: &[u32], values: &[f64]) -> Result<(), Error> {
        let f = f.ok_or_else(|| self.unsupported(format!("the FMU does not export {name}")))?;
        self.raw.resize(values.len(), 0);
        let p = self.raw.as_mut_ptr() as *mut T;
        for (i, v) in values.iter().enumerate() {
            // SAFETY: raw holds values.len() slots of 8 bytes (see get3).
            unsafe { *p.add(i) = T::from_f64(*v) };
        }
        // SAFETY: f is the FMU's setter of T; p holds values.len() values.
        let s = unsafe { f(self.handle, vrs.as_ptr(), vrs.len(), p, values.len()) };
        self.check(name, s)
    }

    /// Get variables of one type that numbers hold exactly (every type but Int64, UInt64,
    /// String and Binary); `out` has one slot per value (array elements included).
    /// `call` with the reused buffer `pick` names, emptied, which is put back afterwards: the
    /// typed calls' conversions allocate nothing per step.
    fn with_buffer<T, R>(&mut self, pick: fn(&mut Local) -> &mut Vec<T>, call: impl FnOnce(&mut Local, &mut Vec<T>) -> R) -> R {
        let mut buffer = std::mem::take(pick(self));
        buffer.clear();
        let r = call(self, &mut buffer);
        *pick(self) = buffer;
        r
    }

    pub fn get_numbers(&mut self, ty: VarType, vrs: &[u32], out: &mut [f64]) -> Result<(), Error> {
        match (&self.fmu.loaded.api, ty) {
            (_, VarType::Real) => self.get_real(vrs, out),
            (Api::V2(_), VarType::Integer | VarType::Enumeration) | (Api::V3(_), VarType::Integer) => self.with_buffer(
                |l| &mut l.flags2,
                |l, ints| {
                    ints.resize(out.len(), 0);
                    let r = l.get_integer(vrs, ints);
                    out.iter_mut().zip(ints.iter()).for_each(|(o, i)| *o = *i as f64);
                    r
                },
            ),
            (_, VarType::Boolean) => self.with_buffer(
                |l| &mut l.bools,
                |l, flags| {
                    flags.resize(out.len(), false);
                    let r = l.get_boolean(vrs, flags);
                    out.iter_mut().zip(flags.iter()).for_each(|(o, b)| *o = *b as u8 as f64);
                    r
                },
            ),
            (Api::V3(_), VarType::Enumeration) => self.with_buffer(
                |l| &mut l.longs,
                |l, wide| {
                    wide.resize(out.len(), 0);
                    let r = l.get_enumeration(vrs, wide);
                    out.iter_mut().zip(wide.iter()).for_each(|(o, i)| *o = *i as f64);
                    r
                },
            ),
            (Api::V3(api), _) => {
                let (f32_, i8_, u8_, i16_, u16_, u32_) =
                    (api.get_float32, api.get_int8, api.get_uint8, api.get_int16, api.get_uint16, api.get_uint32);
                // SAFETY: each getter is the FMU's function of its type.
                unsafe {
                    match ty {
                        VarType::Float32 => self.get3(f32_, "fmi3GetFloat32", vrs, out),
                        VarType::Int8 => self.get3(i8_, "fmi3GetInt8", vrs, out),
                        VarType::UInt8 => self.get3(u8_, "fmi3GetUInt8", vrs, out),
                        VarType::Int16 => self.get3(i16_, "fmi3GetInt16", vrs, out),
                        VarType::UInt16 => self.get3(u16_, "fmi3GetUInt16", vrs, out),
                        VarType::UInt32 => self.get3(u32_, "fmi3GetUInt32", vrs, out),
                        _ => Err(self.no_type(ty)),
                    }
                }
            }
            (Api::V2(_), _) => Err(self.no_type(ty)),
        }
    }

    /// Set variables of one type from numbers (already checked to fit the type).
    pub fn set_numbers(&mut self, ty: VarType, vrs: &[u32], values: &[f64]) -> Result<(), Error> {
        match (&self.fmu.loaded.api, ty) {
            (_, VarType::Real) => self.set_real(vrs, values),
            (Api::V2(_), VarType::Integer | VarType::Enumeration) | (Api::V3(_), VarType::Integer) => self.with_buffer(
                |l| &mut l.flags2,
                |l, ints| {
                    ints.extend(values.iter().map(|v| *v as c_int));
                    l.set_integer(vrs, ints)
                },
            ),
            (_, VarType::Boolean) => self.with_buffer(
                |l| &mut l.bools,
                |l, flags| {
                    flags.extend(values.iter().map(|v| *v != 0.0));
                    l.set_boolean(vrs, flags)
                },
            ),
            (Api::V3(_), VarType::Enumeration) => self.with_buffer(
                |l| &mut l.longs,
                |l, wide| {
                    wide.extend(values.iter().map(|v| *v as i64));
                    l.set_enumeration(vrs, wide)
                },
            ),
            (Api::V3(api), _) => {
                let (f32_, i8_, u8_, i16_, u16_, u32_) =
                    (api.set_float32, api.set_int8, api.set_uint8, api.set_int16, api.set_uint16, api.set_uint32);
                // SAFETY: each setter is the FMU's function of its type.
                unsafe {
                    match ty {
                        VarType::Float32 => self.set3(f32_, "fmi3SetFloat32", vrs, values),
                        VarType::Int8 => self.set3(i8_, "fmi3SetInt8", vrs, values),
                        VarType::UInt8 => self.set3(u8_, "fmi3SetUInt8", vrs, values),
                        VarType::Int16 => self.set3(i16_, "fmi3SetInt16", vrs, values),
                        VarType::UInt16 => self.set3(u16_, "fmi3SetUInt16", vrs, values),
                        VarType::UInt32 => self.set3(u32_, "fmi3SetUInt32", vrs, values),
                        _ => Err(self.no_type(ty)),
                    }
                }
            }
            (Api::V2(_), _) => Err(self.no_type(ty)),
        }
    }

    /// Get Int64, UInt64 (exactly), String or Binary variables; `out` has one slot per value.
    /// Strings and binaries are copied into the slots' own buffers (reused across calls).
    pub fn get_values(&mut self, ty: VarType, vrs: &[u32], out: &mut [Value]) -> Result<(), Error> {
        let n = out.len();
        match (&self.fmu.loaded.api, ty) {
            (Api::V3(api), VarType::Int64 | VarType::UInt64) => {
                let name = if ty == VarType::Int64 { "fmi3GetInt64" } else { "fmi3GetUInt64" };
                self.raw.resize(n, 0);
                let s = match (ty, api.get_int64, api.get_uint64) {
                    // SAFETY: f is the FMU's fmi3GetInt64; raw holds n 8-byte values, and i64 and
                    // u64 share size and alignment (every bit pattern is both).
                    (VarType::Int64, Some(f), _) => unsafe {
                        f(self.handle, vrs.as_ptr(), vrs.len(), self.raw.as_mut_ptr().cast::<i64>(), n)
                    },
                    // SAFETY: f is the FMU's fmi3GetUInt64; raw holds n values.
                    (VarType::UInt64, _, Some(f)) => unsafe { f(self.handle, vrs.as_ptr(), vrs.len(), self.raw.as_mut_ptr(), n) },
                    _ => return Err(self.unsupported(format!("the FMU does not export {name}"))),
                };
                self.check(name, s)?;
                for (o, r) in out.iter_mut().zip(&self.raw) {
                    *o = Value::Integer(if ty == VarType::Int64 { *r as i64 as i128 } else { *r as i128 });
                }
                Ok(())
            }
            (_, VarType::String) => {
                self.pointers.clear();
                self.pointers.resize(n, std::ptr::null());
                // SAFETY: a live handle; pointers holds n slots for the FMU's strings.
                let s = unsafe {
                    on_api!(&self.fmu.loaded.api, api => match api.get_string {
                        Some(f) => f(self.handle, vrs.as_ptr(), vrs.len(), self.pointers.as_mut_ptr()),
                        None => return Err(self.unsupported("the FMU does not export fmi2GetString".into())),
                    }, match api.get_string {
                        Some(f) => f(self.handle, vrs.as_ptr(), vrs.len(), self.pointers.as_mut_ptr(), n),
                        None => return Err(self.unsupported("the FMU does not export fmi3GetString".into())),
                    })
                };
                self.check("get String", s)?;
                for (o, p) in out.iter_mut().zip(&self.pointers) {
                    // SAFETY: the FMU's strings are NUL-terminated and valid until its next call.
                    let text = if p.is_null() { "".into() } else { unsafe { CStr::from_ptr(*p) }.to_string_lossy() };
                    match o {
                        Value::Text(t) => {
                            t.clear();
                            t.push_str(&text);
                        }
                        other => *other = Value::Text(text.into_owned()),
                    }
                }
                Ok(())
            }
            (Api::V3(api), VarType::Binary) => {
                let f = api.get_binary.ok_or_else(|| self.unsupported("the FMU does not export fmi3GetBinary".into()))?;
                self.pointers.clear();
                self.pointers.resize(n, std::ptr::null());
                self.sizes.clear();
                self.sizes.resize(n, 0);
                // SAFETY: a live handle; sizes and pointers hold n slots.
                let s = unsafe {
                    f(self.handle, vrs.as_ptr(), vrs.len(), self.sizes.as_mut_ptr(), self.pointers.as_mut_ptr() as *mut *const u8, n)
                };
                self.check("fmi3GetBinary", s)?;
                for ((o, p), size) in out.iter_mut().zip(&self.pointers).zip(&self.sizes) {
                    // SAFETY: the FMU's bytes, `size` of them, valid until its next call.
                    let bytes = if p.is_null() { &[][..] } else { unsafe { std::slice::from_raw_parts(*p as *const u8, *size) } };
                    match o {
                        Value::Bytes(b) => {
                            b.clear();
                            b.extend_from_slice(bytes);
                        }
                        other => *other = Value::Bytes(bytes.to_vec()),
                    }
                }
                Ok(())
            }
            _ => Err(self.no_type(ty)),
        }
    }

    /// Set Int64, UInt64, String or Binary variables (Int64/UInt64 already checked to fit).
    pub fn set_values(&mut self, ty: VarType, vrs: &[u32], values: &[Value]) -> Result<(), Error> {
        let n = values.len();
        match (&self.fmu.loaded.api, ty) {
            (Api::V3(api), VarType::Int64 | VarType::UInt64) => {
                let name = if ty == VarType::Int64 { "fmi3SetInt64" } else { "fmi3SetUInt64" };
                self.raw.clear();
                self.raw.extend(values.iter().map(|v| match v {
                    Value::Integer(i) => *i as u64,
                    other => other.number().unwrap_or(0.0) as i64 as u64,
                }));
                let s = match (ty, api.set_int64, api.set_uint64) {
                    // SAFETY: f is the FMU's fmi3SetInt64; raw holds n 8-byte values, read as i64
                    // (the same size and alignment: each value's two's complement bits).
                    (VarType::Int64, Some(f), _) => unsafe { f(self.handle, vrs.as_ptr(), vrs.len(), self.raw.as_ptr().cast::<i64>(), n) },
                    // SAFETY: f is the FMU's fmi3SetUInt64; raw holds n values.
                    (VarType::UInt64, _, Some(f)) => unsafe { f(self.handle, vrs.as_ptr(), vrs.len(), self.raw.as_ptr(), n) },
                    _ => return Err(self.unsupported(format!("the FMU does not export {name}"))),
                };
                self.check(name, s)
            }
            (_, VarType::String) => {
                self.texts.clear();
                for v in values {
                    let text = match v {
                        Value::Text(t) => t.as_str(),
                        _ => "",
                    };
                    self.texts.push(CString::new(text.replace('\0', "")).unwrap_or_default());
                }
                self.pointers.clear();
                self.pointers.extend(self.texts.iter().map(|t| t.as_ptr()));
                // SAFETY: a live handle; the strings live until the call returns.
                let s = unsafe {
                    on_api!(&self.fmu.loaded.api, api => match api.set_string {
                        Some(f) => f(self.handle, vrs.as_ptr(), vrs.len(), self.pointers.as_ptr()),
                        None => return Err(self.unsupported("the FMU does not export fmi2SetString".into())),
                    }, match api.set_string {
                        Some(f) => f(self.handle, vrs.as_ptr(), vrs.len(), self.pointers.as_ptr(), n),
                        None => return Err(self.unsupported("the FMU does not export fmi3SetString".into())),
                    })
                };
                self.check("set String", s)
            }
            (Api::V3(api), VarType::Binary) => {
                let f = api.set_binary.ok_or_else(|| self.unsupported("the FMU does not export fmi3SetBinary".into()))?;
                let empty: &[u8] = &[];
                let bytes: Vec<&[u8]> = values
                    .iter()
                    .map(|v| match v {
                        Value::Bytes(b) => b.as_slice(),
                        _ => empty,
                    })
                    .collect();
                self.sizes.clear();
                self.sizes.extend(bytes.iter().map(|b| b.len()));
                let pointers: Vec<*const u8> = bytes.iter().map(|b| b.as_ptr()).collect();
                // SAFETY: a live handle; the bytes live until the call returns.
                let s = unsafe { f(self.handle, vrs.as_ptr(), vrs.len(), self.sizes.as_ptr(), pointers.as_ptr(), n) };
                self.check("fmi3SetBinary", s)
            }
            _ => Err(self.no_type(ty)),
        }
    }

    /// Save the instance's state (needs canGetAndSetFMUstate).
    pub fn get_state(&mut self) -> Result<SavedState, Error> {
        let getter = on_api!(&self.fmu.loaded.api, api => api.get_state, api.get_state);
        let getter = getter
            .filter(|_| self.fmu.info.can_get_and_set_state)
            .ok_or_else(|| self.unsupported("the FMU cannot get and set its state".into()))?;
        let mut state = std::ptr::null_mut();
        // SAFETY: a live handle; `state` is a local out argument.
        self.check("get FMU state", unsafe { getter(self.handle, &mut state) })?;
        Ok(SavedState(state as usize as u64))
    }

    pub fn set_state(&mut self, state: &SavedState) -> Result<(), Error> {
        let setter = on_api!(&self.fmu.loaded.api, api => api.set_state, api.set_state);
        let setter = setter.ok_or_else(|| self.unsupported("the FMU cannot set its state".into()))?;
        // SAFETY: a live handle and a state this instance gave out.
        self.check("set FMU state", unsafe { setter(self.handle, state.0 as usize as Handle) })
    }

    /// The bytes of a saved state (needs canSerializeFMUstate).
    pub fn serialize_state(&mut self, state: &SavedState) -> Result<Vec<u8>, Error> {
        let cannot = || self.unsupported("the FMU cannot serialize its state".into());
        if !self.fmu.info.can_serialize_state {
            return Err(cannot());
        }
        let raw = state.0 as usize as Handle;
        let (mut n, mut bytes) = (0usize, Vec::new());
        // SAFETY: a live handle, a state this instance gave out, a local out argument; `bytes`
        // holds the n bytes the FMU asked for.
        unsafe {
            on_api!(&self.fmu.loaded.api, api => {
                let (Some(size), Some(write)) = (api.serialized_state_size, api.serialize_state) else { return Err(cannot()) };
                self.check("fmi2SerializedFMUstateSize", size(self.handle, raw, &mut n))?;
                bytes.resize(n, 0);
                self.check("fmi2SerializeFMUstate", write(self.handle, raw, bytes.as_mut_ptr() as *mut c_char, n))?;
            }, {
                let (Some(size), Some(write)) = (api.serialized_state_size, api.serialize_state) else { return Err(cannot()) };
                self.check("fmi3SerializedFMUStateSize", size(self.handle, raw, &mut n))?;
                bytes.resize(n, 0);
                self.check("fmi3SerializeFMUState", write(self.handle, raw, bytes.as_mut_ptr(), n))?;
            })
        }
        Ok(bytes)
    }

    /// A state from bytes that [`Local::serialize_state`] gave.
    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<SavedState, Error> {
        let cannot = || self.unsupported("the FMU cannot serialize its state".into());
        if !self.fmu.info.can_serialize_state {
            return Err(cannot());
        }
        let mut state = std::ptr::null_mut();
        // SAFETY: a live handle; the bytes live for the call; `state` is a local out argument.
        let status = unsafe {
            on_api!(&self.fmu.loaded.api, api => match api.deserialize_state {
                Some(read) => read(self.handle, bytes.as_ptr() as *const c_char, bytes.len(), &mut state),
                None => return Err(cannot()),
            }, match api.deserialize_state {
                Some(read) => read(self.handle, bytes.as_ptr(), bytes.len(), &mut state),
                None => return Err(cannot()),
            })
        };
        self.check("deserialize FMU state", status)?;
        Ok(SavedState(state as usize as u64))
    }

    pub fn free_state(&mut self, state: SavedState) -> Result<(), Error> {
        if let Some(f) = on_api!(&self.fmu.loaded.api, api => api.free_state, api.free_state) {
            let mut raw = state.0 as usize as Handle;
            // SAFETY: a live handle and a state this instance gave out, freed once (moved in).
            self.check("free FMU state", unsafe { f(self.handle, &mut raw) })?;
        }
        Ok(())
    }
}

impl Drop for Local {
    fn drop(&mut self) {
        if self.handle.is_null() {
            return;
        }
        // SAFETY: a live handle, freed once.
        unsafe { on_api!(&self.fmu.loaded.api, api => (api.free_instance)(self.handle), (api.free_instance)(self.handle)) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_uris_are_percent_encoded() {
        assert_eq!(file_uri(Path::new("/tmp/a b/résources")), "file:///tmp/a%20b/r%C3%A9sources");
    }
}
