//! Loading FMI 2.0 and 3.0 co-simulation FMUs of any exporter, and calling their instances.
//!
//! An [`Fmu`] is an archive unpacked into a private temporary directory (removed when the last
//! instance is gone), its parsed description and its loaded binary. A [`Slave`] is one
//! instance; its log messages go to stderr prefixed with the instance name, and the last ones
//! are kept for error messages.

use crate::description::{self, ModelInfo};
use crate::Error;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

type Handle = *mut c_void;

// ---- FMI 2.0 -------------------------------------------------------------------------------

#[repr(C)]
struct Fmi2Callbacks {
    logger: unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...),
    allocate: unsafe extern "C" fn(usize, usize) -> *mut c_void,
    free: unsafe extern "C" fn(*mut c_void),
    step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    env: *mut c_void,
}

extern "C" {
    fn harness_fmi2_logger(env: *mut c_void, instance: *const c_char, status: c_int, category: *const c_char, message: *const c_char, ...);
}

unsafe extern "C" fn allocate(n: usize, size: usize) -> *mut c_void {
    libc_calloc(n, size)
}

unsafe extern "C" fn free(p: *mut c_void) {
    libc_free(p)
}

extern "C" {
    #[link_name = "calloc"]
    fn libc_calloc(n: usize, size: usize) -> *mut c_void;
    #[link_name = "free"]
    fn libc_free(p: *mut c_void);
}

/// Called by the C trampoline with the formatted message.
#[no_mangle]
unsafe extern "C" fn harness_fmi2_log(env: *mut c_void, _instance: *const c_char, status: c_int, category: *const c_char, message: *const c_char) {
    let _ = std::panic::catch_unwind(|| record(env, status, category, message));
}

unsafe extern "C" fn fmi3_log(env: *mut c_void, status: c_int, category: *const c_char, message: *const c_char) {
    let _ = std::panic::catch_unwind(|| record(env, status, category, message));
}

unsafe fn record(env: *mut c_void, status: c_int, category: *const c_char, message: *const c_char) {
    let Some(log) = (env as *const LogContext).as_ref() else { return };
    let text = |p: *const c_char| if p.is_null() { String::new() } else { CStr::from_ptr(p).to_string_lossy().into_owned() };
    let line = format!("[{}] {} ({}): {}", log.instance, status_name(status), text(category), text(message));
    if log.echo {
        eprintln!("{line}");
    }
    let mut kept = log.messages.lock().unwrap_or_else(|e| e.into_inner());
    if kept.len() == 20 {
        kept.remove(0);
    }
    kept.push(line);
}

fn status_name(status: c_int) -> &'static str {
    ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"].get(status as usize).copied().unwrap_or("?")
}

/// Where an instance's log goes: the instance name for the prefix, the last messages.
struct LogContext {
    instance: String,
    echo: bool,
    messages: Mutex<Vec<String>>,
}

macro_rules! api {
    ($name:ident { $($field:ident : $sym:literal : $ty:ty),* $(,)? } optional { $($ofield:ident : $osym:literal : $oty:ty),* $(,)? }) => {
        struct $name {
            $($field: $ty,)*
            $($ofield: Option<$oty>,)*
        }
        impl $name {
            /// # Safety
            /// The library must export these symbols with these types (the FMI headers).
            unsafe fn load(lib: &libloading::Library, binary: &Path) -> Result<Self, Error> {
                Ok($name {
                    $($field: *lib.get::<$ty>(concat!($sym, "\0").as_bytes()).map_err(|_| Error::Load {
                        path: binary.to_path_buf(),
                        message: format!("does not export {}", $sym),
                    })?,)*
                    $($ofield: lib.get::<$oty>(concat!($osym, "\0").as_bytes()).ok().map(|s| *s),)*
                })
            }
        }
    };
}

api!(Fmi2Api {
    instantiate: "fmi2Instantiate": unsafe extern "C" fn(*const c_char, c_int, *const c_char, *const c_char, *const Fmi2Callbacks, c_int, c_int) -> Handle,
    free_instance: "fmi2FreeInstance": unsafe extern "C" fn(Handle),
    setup_experiment: "fmi2SetupExperiment": unsafe extern "C" fn(Handle, c_int, f64, f64, c_int, f64) -> c_int,
    enter_initialization_mode: "fmi2EnterInitializationMode": unsafe extern "C" fn(Handle) -> c_int,
    exit_initialization_mode: "fmi2ExitInitializationMode": unsafe extern "C" fn(Handle) -> c_int,
    terminate: "fmi2Terminate": unsafe extern "C" fn(Handle) -> c_int,
    get_real: "fmi2GetReal": unsafe extern "C" fn(Handle, *const u32, usize, *mut f64) -> c_int,
    set_real: "fmi2SetReal": unsafe extern "C" fn(Handle, *const u32, usize, *const f64) -> c_int,
    get_integer: "fmi2GetInteger": unsafe extern "C" fn(Handle, *const u32, usize, *mut c_int) -> c_int,
    set_integer: "fmi2SetInteger": unsafe extern "C" fn(Handle, *const u32, usize, *const c_int) -> c_int,
    get_boolean: "fmi2GetBoolean": unsafe extern "C" fn(Handle, *const u32, usize, *mut c_int) -> c_int,
    set_boolean: "fmi2SetBoolean": unsafe extern "C" fn(Handle, *const u32, usize, *const c_int) -> c_int,
    do_step: "fmi2DoStep": unsafe extern "C" fn(Handle, f64, f64, c_int) -> c_int,
} optional {
    reset: "fmi2Reset": unsafe extern "C" fn(Handle) -> c_int,
    get_state: "fmi2GetFMUstate": unsafe extern "C" fn(Handle, *mut Handle) -> c_int,
    set_state: "fmi2SetFMUstate": unsafe extern "C" fn(Handle, Handle) -> c_int,
    free_state: "fmi2FreeFMUstate": unsafe extern "C" fn(Handle, *mut Handle) -> c_int,
});

api!(Fmi3Api {
    instantiate: "fmi3InstantiateCoSimulation": unsafe extern "C" fn(
        *const c_char, *const c_char, *const c_char, u8, u8, u8, u8, *const u32, usize, *mut c_void,
        Option<unsafe extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char)>, *mut c_void,
    ) -> Handle,
    free_instance: "fmi3FreeInstance": unsafe extern "C" fn(Handle),
    enter_initialization_mode: "fmi3EnterInitializationMode": unsafe extern "C" fn(Handle, u8, f64, f64, u8, f64) -> c_int,
    exit_initialization_mode: "fmi3ExitInitializationMode": unsafe extern "C" fn(Handle) -> c_int,
    terminate: "fmi3Terminate": unsafe extern "C" fn(Handle) -> c_int,
    get_float64: "fmi3GetFloat64": unsafe extern "C" fn(Handle, *const u32, usize, *mut f64, usize) -> c_int,
    set_float64: "fmi3SetFloat64": unsafe extern "C" fn(Handle, *const u32, usize, *const f64, usize) -> c_int,
    get_int32: "fmi3GetInt32": unsafe extern "C" fn(Handle, *const u32, usize, *mut i32, usize) -> c_int,
    set_int32: "fmi3SetInt32": unsafe extern "C" fn(Handle, *const u32, usize, *const i32, usize) -> c_int,
    get_boolean: "fmi3GetBoolean": unsafe extern "C" fn(Handle, *const u32, usize, *mut u8, usize) -> c_int,
    set_boolean: "fmi3SetBoolean": unsafe extern "C" fn(Handle, *const u32, usize, *const u8, usize) -> c_int,
    do_step: "fmi3DoStep": unsafe extern "C" fn(Handle, f64, f64, u8, *mut u8, *mut u8, *mut u8, *mut f64) -> c_int,
} optional {
    reset: "fmi3Reset": unsafe extern "C" fn(Handle) -> c_int,
    get_state: "fmi3GetFMUState": unsafe extern "C" fn(Handle, *mut Handle) -> c_int,
    set_state: "fmi3SetFMUState": unsafe extern "C" fn(Handle, Handle) -> c_int,
    free_state: "fmi3FreeFMUState": unsafe extern "C" fn(Handle, *mut Handle) -> c_int,
});

enum Api {
    V2(Fmi2Api),
    V3(Fmi3Api),
}

/// The unpacked archive and the loaded binary; shared by the instances.
struct Loaded {
    api: Api,
    // Dropped after `api` (field order): the functions must not outlive the library, nor the
    // library its directory.
    _lib: libloading::Library,
    dir: tempfile::TempDir,
}

/// A loaded FMU, ready to instantiate.
#[derive(Clone)]
pub struct Fmu {
    pub info: Arc<ModelInfo>,
    pub path: PathBuf,
    loaded: Arc<Loaded>,
}

fn platform_dir(fmi_major: u8) -> &'static str {
    if fmi_major == 2 {
        "linux64"
    } else {
        "x86_64-linux"
    }
}

impl Fmu {
    /// Unpack `path` into a private temporary directory, read its description, load its binary.
    pub fn load(path: &Path) -> Result<Fmu, Error> {
        let load_error = |message: String| Error::Load { path: path.to_path_buf(), message };
        let file = std::fs::File::open(path).map_err(|e| load_error(e.to_string()))?;
        let mut archive = zip::ZipArchive::new(file).map_err(|e| load_error(format!("not a zip archive: {e}")))?;
        let dir = tempfile::Builder::new().prefix("harness-fmu-").tempdir().map_err(|e| load_error(e.to_string()))?;
        archive.extract(dir.path()).map_err(|e| load_error(format!("cannot unpack: {e}")))?;
        let mut xml = String::new();
        std::fs::File::open(dir.path().join("modelDescription.xml"))
            .and_then(|mut f| f.read_to_string(&mut xml))
            .map_err(|e| load_error(format!("no readable modelDescription.xml: {e}")))?;
        let info = description::parse(&xml, &path.display().to_string())?;
        let platform = platform_dir(info.fmi_major);
        let binary = dir.path().join("binaries").join(platform).join(format!("{}.so", info.model_identifier));
        if !binary.exists() {
            let present: Vec<String> = std::fs::read_dir(dir.path().join("binaries"))
                .map(|d| d.filter_map(|e| e.ok()).map(|e| e.file_name().to_string_lossy().into_owned()).collect())
                .unwrap_or_default();
            return Err(load_error(format!(
                "has no binary binaries/{platform}/{}.so (platforms present: {})",
                info.model_identifier,
                if present.is_empty() { "none".into() } else { present.join(", ") }
            )));
        }
        // Safety: loading an FMU binary runs its initialisers, which is what every importer does.
        let lib = unsafe { libloading::Library::new(&binary) }.map_err(|e| Error::Load { path: binary.clone(), message: e.to_string() })?;
        let api = unsafe {
            if info.fmi_major == 2 {
                Api::V2(Fmi2Api::load(&lib, &binary)?)
            } else {
                Api::V3(Fmi3Api::load(&lib, &binary)?)
            }
        };
        Ok(Fmu { info: Arc::new(info), path: path.to_path_buf(), loaded: Arc::new(Loaded { api, _lib: lib, dir }) })
    }

    fn resources(&self) -> PathBuf {
        self.loaded.dir.path().join("resources")
    }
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
pub struct Slave {
    pub name: String,
    pub fmu: Fmu,
    handle: Handle,
    log: Box<LogContext>,
    /// Kept alive for FMI 2.0, which may keep the pointer.
    _callbacks: Option<Box<Fmi2Callbacks>>,
    /// Boolean conversion buffers (FMI 2.0 int, FMI 3.0 byte), reused: no allocation per step.
    flags2: Vec<c_int>,
    flags3: Vec<u8>,
}

// One instance is used by one thread at a time, as FMI requires.
unsafe impl Send for Slave {}

impl Slave {
    pub fn instantiate(fmu: &Fmu, name: &str, echo_log: bool) -> Result<Slave, Error> {
        let log = Box::new(LogContext { instance: name.to_string(), echo: echo_log, messages: Mutex::new(Vec::new()) });
        let env = &*log as *const LogContext as *mut c_void;
        let c_name = CString::new(name).map_err(|_| Error::Config(format!("instance name {name:?} contains NUL")))?;
        let token = CString::new(fmu.info.token.clone()).unwrap_or_default();
        let mut callbacks = None;
        let handle = unsafe {
            match &fmu.loaded.api {
                Api::V2(api) => {
                    let cb = Box::new(Fmi2Callbacks { logger: harness_fmi2_logger, allocate, free, step_finished: None, env });
                    let uri = CString::new(file_uri(&fmu.resources())).unwrap_or_default();
                    let h = (api.instantiate)(c_name.as_ptr(), 1, token.as_ptr(), uri.as_ptr(), &*cb, 0, 0);
                    callbacks = Some(cb);
                    h
                }
                Api::V3(api) => {
                    let path = CString::new(format!("{}/", fmu.resources().display())).unwrap_or_default();
                    (api.instantiate)(c_name.as_ptr(), token.as_ptr(), path.as_ptr(), 0, 0, 0, 0, std::ptr::null(), 0, env, Some(fmi3_log), std::ptr::null_mut())
                }
            }
        };
        let slave = Slave { name: name.to_string(), fmu: fmu.clone(), handle, log, _callbacks: callbacks, flags2: Vec::new(), flags3: Vec::new() };
        if handle.is_null() {
            return Err(slave.failure("instantiate", 3));
        }
        Ok(slave)
    }

    /// The error for a call that returned `status`, with the instance's last log messages.
    fn failure(&self, function: &str, status: c_int) -> Error {
        let messages = self.log.messages.lock().map(|m| m.clone()).unwrap_or_default();
        Error::Fmu {
            instance: self.name.clone(),
            function: function.to_string(),
            status: status_name(status).to_string(),
            time: None,
            log: messages,
        }
    }

    #[inline]
    fn check(&self, function: &str, status: c_int) -> Result<(), Error> {
        if status <= 1 {
            Ok(())
        } else {
            Err(self.failure(function, status))
        }
    }

    pub fn fmi_major(&self) -> u8 {
        self.fmu.info.fmi_major
    }

    pub fn enter_initialization_mode(&mut self, start: f64, stop: Option<f64>) -> Result<(), Error> {
        unsafe {
            match &self.fmu.loaded.api {
                Api::V2(api) => {
                    let (defined, stop) = (stop.is_some() as c_int, stop.unwrap_or(0.0));
                    self.check("fmi2SetupExperiment", (api.setup_experiment)(self.handle, 0, 0.0, start, defined, stop))?;
                    self.check("fmi2EnterInitializationMode", (api.enter_initialization_mode)(self.handle))
                }
                Api::V3(api) => {
                    let (defined, stop) = (stop.is_some() as u8, stop.unwrap_or(0.0));
                    self.check("fmi3EnterInitializationMode", (api.enter_initialization_mode)(self.handle, 0, 0.0, start, defined, stop))
                }
            }
        }
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), Error> {
        let (function, status) = unsafe {
            match &self.fmu.loaded.api {
                Api::V2(api) => ("fmi2ExitInitializationMode", (api.exit_initialization_mode)(self.handle)),
                Api::V3(api) => ("fmi3ExitInitializationMode", (api.exit_initialization_mode)(self.handle)),
            }
        };
        self.check(function, status)
    }

    pub fn terminate(&mut self) -> Result<(), Error> {
        let (function, status) = unsafe {
            match &self.fmu.loaded.api {
                Api::V2(api) => ("fmi2Terminate", (api.terminate)(self.handle)),
                Api::V3(api) => ("fmi3Terminate", (api.terminate)(self.handle)),
            }
        };
        self.check(function, status)
    }

    pub fn reset(&mut self) -> Result<(), Error> {
        let (function, reset) = match &self.fmu.loaded.api {
            Api::V2(api) => ("fmi2Reset", api.reset),
            Api::V3(api) => ("fmi3Reset", api.reset),
        };
        let reset = reset.ok_or_else(|| Error::Config(format!("{}: the FMU does not export {function}", self.name)))?;
        self.check(function, unsafe { reset(self.handle) })
    }

    #[inline]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), Error> {
        debug_assert_eq!(vrs.len(), values.len());
        let status = unsafe {
            match &self.fmu.loaded.api {
                Api::V2(api) => (api.set_real)(self.handle, vrs.as_ptr(), vrs.len(), values.as_ptr()),
                Api::V3(api) => (api.set_float64)(self.handle, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()),
            }
        };
        self.check("set Real/Float64", status)
    }

    #[inline]
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), Error> {
        debug_assert_eq!(vrs.len(), values.len());
        let status = unsafe {
            match &self.fmu.loaded.api {
                Api::V2(api) => (api.get_real)(self.handle, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()),
                Api::V3(api) => (api.get_float64)(self.handle, vrs.as_ptr(), vrs.len(), values.as_mut_ptr(), values.len()),
            }
        };
        self.check("get Real/Float64", status)
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), Error> {
        let status = unsafe {
            match &self.fmu.loaded.api {
                Api::V2(api) => (api.set_integer)(self.handle, vrs.as_ptr(), vrs.len(), values.as_ptr()),
                Api::V3(api) => (api.set_int32)(self.handle, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()),
            }
        };
        self.check("set Integer/Int32", status)
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<(), Error> {
        let status = unsafe {
            match &self.fmu.loaded.api {
                Api::V2(api) => (api.get_integer)(self.handle, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()),
                Api::V3(api) => (api.get_int32)(self.handle, vrs.as_ptr(), vrs.len(), values.as_mut_ptr(), values.len()),
            }
        };
        self.check("get Integer/Int32", status)
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), Error> {
        let status = unsafe {
            match &self.fmu.loaded.api {
                Api::V2(api) => {
                    self.flags2.clear();
                    self.flags2.extend(values.iter().map(|b| *b as c_int));
                    (api.set_boolean)(self.handle, vrs.as_ptr(), vrs.len(), self.flags2.as_ptr())
                }
                Api::V3(api) => {
                    self.flags3.clear();
                    self.flags3.extend(values.iter().map(|b| *b as u8));
                    (api.set_boolean)(self.handle, vrs.as_ptr(), vrs.len(), self.flags3.as_ptr(), self.flags3.len())
                }
            }
        };
        self.check("set Boolean", status)
    }

    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<(), Error> {
        let status = unsafe {
            match &self.fmu.loaded.api {
                Api::V2(api) => {
                    self.flags2.resize(vrs.len(), 0);
                    let s = (api.get_boolean)(self.handle, vrs.as_ptr(), vrs.len(), self.flags2.as_mut_ptr());
                    values.iter_mut().zip(&self.flags2).for_each(|(o, x)| *o = *x != 0);
                    s
                }
                Api::V3(api) => {
                    self.flags3.resize(vrs.len(), 0);
                    let s = (api.get_boolean)(self.handle, vrs.as_ptr(), vrs.len(), self.flags3.as_mut_ptr(), self.flags3.len());
                    values.iter_mut().zip(&self.flags3).for_each(|(o, x)| *o = *x != 0);
                    s
                }
            }
        };
        self.check("get Boolean", status)
    }

    #[inline]
    pub fn do_step(&mut self, time: f64, step: f64) -> Result<(), Error> {
        let (function, status) = unsafe {
            match &self.fmu.loaded.api {
                Api::V2(api) => ("fmi2DoStep", (api.do_step)(self.handle, time, step, 1)),
                Api::V3(api) => {
                    let (mut event, mut terminate, mut early, mut last) = (0u8, 0u8, 0u8, 0.0);
                    let s = (api.do_step)(self.handle, time, step, 1, &mut event, &mut terminate, &mut early, &mut last);
                    if s <= 1 && terminate != 0 {
                        return Err(Error::Config(format!("{} asked to terminate the simulation at t = {last} s", self.name)));
                    }
                    ("fmi3DoStep", s)
                }
            }
        };
        self.check(function, status)
    }

    /// Save the instance's state (needs canGetAndSetFMUstate).
    pub fn get_state(&mut self) -> Result<SavedState, Error> {
        let getter = match &self.fmu.loaded.api {
            Api::V2(api) => api.get_state,
            Api::V3(api) => api.get_state,
        };
        let getter = getter
            .filter(|_| self.fmu.info.can_get_and_set_state)
            .ok_or_else(|| Error::Config(format!("{}: the FMU cannot get and set its state", self.name)))?;
        let mut state = std::ptr::null_mut();
        self.check("get FMU state", unsafe { getter(self.handle, &mut state) })?;
        Ok(SavedState(state))
    }

    pub fn set_state(&mut self, state: &SavedState) -> Result<(), Error> {
        let setter = match &self.fmu.loaded.api {
            Api::V2(api) => api.set_state,
            Api::V3(api) => api.set_state,
        };
        let setter = setter.ok_or_else(|| Error::Config(format!("{}: the FMU cannot set its state", self.name)))?;
        self.check("set FMU state", unsafe { setter(self.handle, state.0) })
    }

    pub fn free_state(&mut self, mut state: SavedState) {
        let freer = match &self.fmu.loaded.api {
            Api::V2(api) => api.free_state,
            Api::V3(api) => api.free_state,
        };
        if let Some(f) = freer {
            unsafe { f(self.handle, &mut state.0) };
        }
    }
}

/// An FMU state saved by [`Slave::get_state`]; give it back to [`Slave::free_state`].
pub struct SavedState(Handle);

impl Drop for Slave {
    fn drop(&mut self) {
        if self.handle.is_null() {
            return;
        }
        unsafe {
            match &self.fmu.loaded.api {
                Api::V2(api) => (api.free_instance)(self.handle),
                Api::V3(api) => (api.free_instance)(self.handle),
            }
        }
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
