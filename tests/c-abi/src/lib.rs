//! Helpers for calling a packaged FMU's C ABI directly, as a (possibly faulty) host would:
//! extract the .fmu, load its binary, and capture its log with a C logger.

use std::collections::HashMap;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::io::Read;
use std::path::{Path, PathBuf};

/// The C logger's per-test buffer (logger.c).
#[repr(C)]
pub struct LogBuffer {
    text: [u8; 65536],
    len: usize,
    pub count: c_int,
    pub last_status: c_int,
}

impl LogBuffer {
    pub fn new() -> Box<Self> {
        Box::new(LogBuffer { text: [0; 65536], len: 0, count: 0, last_status: -1 })
    }
    pub fn text(&self) -> String {
        String::from_utf8_lossy(&self.text[..self.len]).into_owned()
    }
    pub fn env(&mut self) -> *mut c_void {
        self as *mut Self as *mut c_void
    }
}

extern "C" {
    pub fn fmi2_test_logger(env: *mut c_void, instance: *const c_char, status: c_int, category: *const c_char, message: *const c_char, ...);
    pub fn fmi3_test_logger(env: *mut c_void, status: c_int, category: *const c_char, message: *const c_char);
}

/// `fmi2CallbackFunctions` as a host lays it out.
#[repr(C)]
pub struct Fmi2Callbacks {
    pub logger: unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...),
    pub allocate: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    pub env: *mut c_void,
}

pub const OK: c_int = 0;
pub const ERROR: c_int = 3;

pub fn dist() -> PathBuf {
    std::env::var_os("FMU_DIST")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../dist"))
}

/// An extracted FMU with its binary loaded.
pub struct Fmu {
    pub lib: libloading::Library,
    /// GUID or instantiationToken.
    pub token: CString,
    vrs: HashMap<String, u32>,
    pub resources: CString,
    _dir: tempfile::TempDir,
}

impl Fmu {
    /// Load `dist/<version>/<model>.fmu` (version "fmi2" or "fmi3").
    pub fn load(version: &str, model: &str) -> Fmu {
        let path = dist().join(version).join(format!("{model}.fmu"));
        let file = std::fs::File::open(&path).unwrap_or_else(|e| panic!("{}: {e} (run `make fmus`)", path.display()));
        let mut zip = zip::ZipArchive::new(file).unwrap();
        let dir = tempfile::tempdir().unwrap();
        zip.extract(dir.path()).unwrap();
        let mut xml = String::new();
        std::fs::File::open(dir.path().join("modelDescription.xml")).unwrap().read_to_string(&mut xml).unwrap();
        let token_attr = if version == "fmi2" { "guid=\"" } else { "instantiationToken=\"" };
        let token = attribute(&xml, token_attr).unwrap();
        let mut vrs = HashMap::new();
        for chunk in xml.split("name=\"").skip(1) {
            let name = &chunk[..chunk.find('"').unwrap()];
            if let Some(vr) = attribute(chunk, "valueReference=\"") {
                vrs.insert(name.to_string(), vr.parse().unwrap());
            }
        }
        let platform = if version == "fmi2" { "linux64" } else { "x86_64-linux" };
        let binary = dir.path().join("binaries").join(platform).join(format!("{model}.so"));
        // Safety: our own FMU binary.
        let lib = unsafe { libloading::Library::new(&binary) }.unwrap();
        let resources = if version == "fmi2" {
            format!("file://{}/resources", dir.path().display())
        } else {
            format!("{}/resources/", dir.path().display())
        };
        Fmu { lib, token: CString::new(token).unwrap(), vrs, resources: CString::new(resources).unwrap(), _dir: dir }
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.vrs[name]
    }

    /// A function of the FMU's binary.
    ///
    /// # Safety
    /// `T` must be the function's true type.
    pub unsafe fn get<T: Copy>(&self, name: &str) -> T {
        *self.lib.get::<T>(name.as_bytes()).unwrap_or_else(|e| panic!("{name}: {e}"))
    }
}

fn attribute(text: &str, key: &str) -> Option<String> {
    let start = text.find(key)? + key.len();
    // Only within the current element.
    if text[..start].contains('>') && key == "valueReference=\"" {
        return None;
    }
    let len = text[start..].find('"')?;
    Some(text[start..start + len].to_string())
}

pub fn cstr(s: &str) -> CString {
    CString::new(s).unwrap()
}

/// # Safety
/// `p` must be a NUL-terminated string.
pub unsafe fn string(p: *const c_char) -> String {
    CStr::from_ptr(p).to_string_lossy().into_owned()
}
