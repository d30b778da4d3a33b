//! One FMU instance and its calls. Its log messages go to the `log` facade (target
//! `fmu::<instance>`, field `instance`), and the last ones are kept for error messages.

use super::{Api, Fmu};
use crate::Error;
use fmi_types::{fmi2, status};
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

/// One FMU instance.
pub struct Instance {
    pub name: String,
    pub fmu: Fmu,
    handle: Handle,
    log: Box<LogContext>,
    /// Kept alive for FMI 2.0, which may keep the pointer.
    _callbacks: Option<Box<fmi2::CallbackFunctions>>,
    /// Boolean conversion buffers (FMI 2.0 int, FMI 3.0 byte), reused: no allocation per step.
    flags2: Vec<c_int>,
    flags3: Vec<u8>,
    /// Enumeration buffer (FMI 3.0 Int64).
    wide: Vec<i64>,
}

// SAFETY: one instance is used by one thread at a time, as FMI requires; the handle and the
// logger context move with it.
unsafe impl Send for Instance {}

/// The body of a call on either API version: `$api` is bound to the version's function table.
macro_rules! on_api {
    ($table:expr, $api:ident => $v2:expr, $v3:expr) => {
        match $table {
            Api::V2($api) => $v2,
            Api::V3($api) => $v3,
        }
    };
}

impl Instance {
    pub fn instantiate(fmu: &Fmu, name: &str) -> Result<Instance, Error> {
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
        let instance = Instance {
            name: name.to_string(),
            fmu: fmu.clone(),
            handle,
            log,
            _callbacks: callbacks,
            flags2: Vec::new(),
            flags3: Vec::new(),
            wide: Vec::new(),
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

    pub fn enter_initialization_mode(&mut self, start: f64, stop: Option<f64>) -> Result<(), Error> {
        let (defined, stop) = (stop.is_some(), stop.unwrap_or(0.0));
        // SAFETY: a live handle of this API (every call below: the handle is ours until Drop).
        unsafe {
            on_api!(&self.fmu.loaded.api, api => {
                self.check("fmi2SetupExperiment", (api.setup_experiment)(self.handle, 0, 0.0, start, defined as c_int, stop))?;
                self.check("fmi2EnterInitializationMode", (api.enter_initialization_mode)(self.handle))
            }, self.check("fmi3EnterInitializationMode", (api.enter_initialization_mode)(self.handle, 0, 0.0, start, defined as u8, stop)))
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

    #[inline]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), Error> {
        debug_assert_eq!(vrs.len(), values.len());
        // SAFETY: a live handle; both slices hold vrs.len() elements.
        let status = unsafe {
            on_api!(&self.fmu.loaded.api, api => (api.set_real)(self.handle, vrs.as_ptr(), vrs.len(), values.as_ptr()),
                (api.set_float64)(self.handle, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()))
        };
        self.check("set Real/Float64", status)
    }

    #[inline]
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

    #[inline]
    pub fn do_step(&mut self, time: f64, step: f64) -> Result<(), Error> {
        // SAFETY: a live handle; the FMI 3.0 out arguments are locals.
        let (function, status) = unsafe {
            on_api!(&self.fmu.loaded.api, api => ("fmi2DoStep", (api.do_step)(self.handle, time, step, 1)), {
                let (mut event, mut terminate, mut early, mut last) = (0u8, 0u8, 0u8, 0.0);
                let s = (api.do_step)(self.handle, time, step, 1, &mut event, &mut terminate, &mut early, &mut last);
                if s <= status::WARNING && terminate != 0 {
                    return Err(Error::Algorithm { time: Some(last), message: format!("{} asked to terminate the simulation", self.name) });
                }
                ("fmi3DoStep", s)
            })
        };
        self.check(function, status)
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
        Ok(SavedState(state))
    }

    pub fn set_state(&mut self, state: &SavedState) -> Result<(), Error> {
        let setter = on_api!(&self.fmu.loaded.api, api => api.set_state, api.set_state);
        let setter = setter.ok_or_else(|| self.unsupported("the FMU cannot set its state".into()))?;
        // SAFETY: a live handle and a state this instance gave out.
        self.check("set FMU state", unsafe { setter(self.handle, state.0) })
    }

    pub fn free_state(&mut self, mut state: SavedState) {
        if let Some(f) = on_api!(&self.fmu.loaded.api, api => api.free_state, api.free_state) {
            // SAFETY: a live handle and a state this instance gave out, freed once (moved in).
            unsafe { f(self.handle, &mut state.0) };
        }
    }
}

/// An FMU state saved by [`Instance::get_state`]; give it back to [`Instance::free_state`].
pub struct SavedState(Handle);

impl Drop for Instance {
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
