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

pub use fmi_types::status::{ERROR, OK};

pub fn dist() -> PathBuf {
    std::env::var_os("FMU_DIST").map(PathBuf::from).unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../dist"))
}

/// An extracted FMU with its binary loaded.
pub struct Fmu {
    pub lib: libloading::Library,
    /// GUID or instantiationToken.
    pub token: CString,
    vrs: HashMap<String, u32>,
    /// Every variable of the description, in order.
    pub variables: Vec<Variable>,
    /// The first item value of each enumeration type, and one past its last.
    pub enumerations: HashMap<String, (i64, i64)>,
    pub resources: CString,
    /// The default experiment's step size.
    pub step_size: f64,
    /// The extracted binary that `lib` is.
    pub binary: PathBuf,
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
        // SAFETY: our own FMU binary.
        let lib = unsafe { libloading::Library::new(&binary) }.unwrap();
        let resources = if version == "fmi2" {
            format!("file://{}/resources", dir.path().display())
        } else {
            format!("{}/resources/", dir.path().display())
        };
        let (variables, enumerations) = variables(&xml);
        let experiment = &xml[xml.find("<DefaultExperiment").unwrap()..];
        let step_size = attribute(&experiment[..experiment.find('>').unwrap()], "stepSize=\"").unwrap().parse().unwrap();
        Fmu {
            lib,
            token: CString::new(token).unwrap(),
            vrs,
            variables,
            enumerations,
            resources: CString::new(resources).unwrap(),
            step_size,
            binary,
            _dir: dir,
        }
    }

    /// Every model in `dist/<version>/`, by name.
    pub fn all(version: &str) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dist().join(version))
            .unwrap_or_else(|e| panic!("{}: {e} (run `make fmus`)", dist().join(version).display()))
            .filter_map(|e| e.ok()?.file_name().to_str()?.strip_suffix(".fmu").map(str::to_string))
            .collect();
        names.sort();
        names
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.vrs[name]
    }

    /// A function of the FMU's binary.
    ///
    /// # Safety
    /// `T` must be the function's true type.
    pub unsafe fn get<T: Copy>(&self, name: &str) -> T {
        // SAFETY: the caller's contract.
        *unsafe { self.lib.get::<T>(name.as_bytes()) }.unwrap_or_else(|e| panic!("{name}: {e}"))
    }
}

/// A variable as the C-ABI tests need it.
#[derive(Clone, Debug)]
pub struct Variable {
    pub name: String,
    pub vr: u32,
    /// Real, Integer, Boolean, Enumeration (FMI 2.0) or Float64, Int32, Boolean, Enumeration (3.0).
    pub ty: String,
    pub causality: String,
    pub declared_type: Option<String>,
    /// The declared `min` and `max`, where the description has them.
    pub min: Option<f64>,
    pub max: Option<f64>,
}

/// The variables and enumeration ranges of a model description, read with quick-xml.
fn variables(xml: &str) -> (Vec<Variable>, HashMap<String, (i64, i64)>) {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(xml);
    let (mut out, mut enums) = (Vec::new(), HashMap::new());
    let mut current: Option<Variable> = None;
    let mut enum_name: Option<String> = None;
    let attr = |e: &quick_xml::events::BytesStart, key: &str| {
        e.attributes().flatten().find(|a| a.key.as_ref() == key.as_bytes()).map(|a| a.unescape_value().unwrap().into_owned())
    };
    let number = |e: &quick_xml::events::BytesStart, key: &str| attr(e, key).map(|v| v.parse::<f64>().unwrap());
    loop {
        match reader.read_event().unwrap() {
            Event::Start(e) | Event::Empty(e) => {
                let tag = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                match tag.as_str() {
                    "SimpleType" | "EnumerationType" => enum_name = attr(&e, "name"),
                    "Item" => {
                        let v: i64 = attr(&e, "value").unwrap().parse().unwrap();
                        let range = enums.entry(enum_name.clone().unwrap()).or_insert((v, v + 1));
                        *range = (range.0.min(v), range.1.max(v + 1));
                    }
                    "ScalarVariable" => {
                        current = Some(Variable {
                            name: attr(&e, "name").unwrap(),
                            vr: attr(&e, "valueReference").unwrap().parse().unwrap(),
                            ty: String::new(),
                            causality: attr(&e, "causality").unwrap_or_else(|| "local".into()),
                            declared_type: None,
                            min: None,
                            max: None,
                        });
                    }
                    "Real" | "Integer" | "Boolean" | "Enumeration" if current.is_some() => {
                        let mut v = current.take().unwrap();
                        v.ty = tag;
                        v.declared_type = attr(&e, "declaredType");
                        (v.min, v.max) = (number(&e, "min"), number(&e, "max"));
                        out.push(v);
                    }
                    "Float64" | "Int32" | "Boolean" | "Enumeration" if attr(&e, "valueReference").is_some() => out.push(Variable {
                        name: attr(&e, "name").unwrap(),
                        vr: attr(&e, "valueReference").unwrap().parse().unwrap(),
                        ty: tag,
                        causality: attr(&e, "causality").unwrap_or_else(|| "local".into()),
                        declared_type: attr(&e, "declaredType"),
                        min: number(&e, "min"),
                        max: number(&e, "max"),
                    }),
                    _ => {}
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    (out, enums)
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
    // SAFETY: the caller's contract.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}
