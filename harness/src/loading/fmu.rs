//! An FMU archive unpacked into a private temporary directory (removed when the last instance
//! is gone), its parsed description and its loaded binary, with the function tables of its FMI
//! version; [`read_description`] reads only the XML, loading no binary.

use super::archive;
use super::description::{self, ModelInfo};
use crate::Error;
use fmi_types::{fmi2, fmi3};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Function pointers of one interface, loaded by name; `optional` ones may be missing.
macro_rules! api {
    ($name:ident { $($field:ident : $sym:literal : $ty:ty),* $(,)? } optional { $($ofield:ident : $osym:literal : $oty:ty),* $(,)? }) => {
        pub(crate) struct $name {
            $(pub(crate) $field: $ty,)*
            $(pub(crate) $ofield: Option<$oty>,)*
        }
        impl $name {
            /// # Safety
            /// The library must export these symbols with these types (the FMI headers, which
            /// `fmi_types` declares).
            unsafe fn load(lib: &libloading::Library, binary: &Path) -> Result<Self, Error> {
                Ok($name {
                    // SAFETY: the caller's contract: the symbol has the header's type.
                    $($field: *unsafe { lib.get::<$ty>(concat!($sym, "\0").as_bytes()) }.map_err(|_| Error::Load {
                        path: binary.to_path_buf(),
                        message: format!("does not export {}", $sym),
                    })?,)*
                    // SAFETY: as above.
                    $($ofield: unsafe { lib.get::<$oty>(concat!($osym, "\0").as_bytes()) }.ok().map(|s| *s),)*
                })
            }
        }
    };
}

api!(Fmi2Api {
    instantiate: "fmi2Instantiate": fmi2::Instantiate,
    free_instance: "fmi2FreeInstance": fmi2::FreeInstance,
    setup_experiment: "fmi2SetupExperiment": fmi2::SetupExperiment,
    enter_initialization_mode: "fmi2EnterInitializationMode": fmi2::ComponentCall,
    exit_initialization_mode: "fmi2ExitInitializationMode": fmi2::ComponentCall,
    terminate: "fmi2Terminate": fmi2::ComponentCall,
    get_real: "fmi2GetReal": fmi2::GetReal,
    set_real: "fmi2SetReal": fmi2::SetReal,
    get_integer: "fmi2GetInteger": fmi2::GetInteger,
    set_integer: "fmi2SetInteger": fmi2::SetInteger,
    get_boolean: "fmi2GetBoolean": fmi2::GetBoolean,
    set_boolean: "fmi2SetBoolean": fmi2::SetBoolean,
    do_step: "fmi2DoStep": fmi2::DoStep,
} optional {
    reset: "fmi2Reset": fmi2::ComponentCall,
    get_string: "fmi2GetString": fmi2::GetString,
    set_string: "fmi2SetString": fmi2::SetString,
    get_boolean_status: "fmi2GetBooleanStatus": fmi2::GetBooleanStatus,
    get_real_status: "fmi2GetRealStatus": fmi2::GetRealStatus,
    get_state: "fmi2GetFMUstate": fmi2::GetFmuState,
    set_state: "fmi2SetFMUstate": fmi2::SetFmuState,
    free_state: "fmi2FreeFMUstate": fmi2::FreeFmuState,
    serialized_state_size: "fmi2SerializedFMUstateSize": fmi2::SerializedFmuStateSize,
    serialize_state: "fmi2SerializeFMUstate": fmi2::SerializeFmuState,
    deserialize_state: "fmi2DeSerializeFMUstate": fmi2::DeSerializeFmuState,
});

api!(Fmi3Api {
    instantiate: "fmi3InstantiateCoSimulation": fmi3::InstantiateCoSimulation,
    free_instance: "fmi3FreeInstance": fmi3::FreeInstance,
    enter_initialization_mode: "fmi3EnterInitializationMode": fmi3::EnterInitializationMode,
    exit_initialization_mode: "fmi3ExitInitializationMode": fmi3::InstanceCall,
    terminate: "fmi3Terminate": fmi3::InstanceCall,
    get_float64: "fmi3GetFloat64": fmi3::Getter<f64>,
    set_float64: "fmi3SetFloat64": fmi3::Setter<f64>,
    get_int32: "fmi3GetInt32": fmi3::Getter<i32>,
    set_int32: "fmi3SetInt32": fmi3::Setter<i32>,
    get_boolean: "fmi3GetBoolean": fmi3::Getter<fmi3::Boolean>,
    set_boolean: "fmi3SetBoolean": fmi3::Setter<fmi3::Boolean>,
    do_step: "fmi3DoStep": fmi3::DoStep,
} optional {
    get_int64: "fmi3GetInt64": fmi3::Getter<i64>,
    set_int64: "fmi3SetInt64": fmi3::Setter<i64>,
    get_float32: "fmi3GetFloat32": fmi3::Getter<f32>,
    set_float32: "fmi3SetFloat32": fmi3::Setter<f32>,
    get_int8: "fmi3GetInt8": fmi3::Getter<i8>,
    set_int8: "fmi3SetInt8": fmi3::Setter<i8>,
    get_uint8: "fmi3GetUInt8": fmi3::Getter<u8>,
    set_uint8: "fmi3SetUInt8": fmi3::Setter<u8>,
    get_int16: "fmi3GetInt16": fmi3::Getter<i16>,
    set_int16: "fmi3SetInt16": fmi3::Setter<i16>,
    get_uint16: "fmi3GetUInt16": fmi3::Getter<u16>,
    set_uint16: "fmi3SetUInt16": fmi3::Setter<u16>,
    get_uint32: "fmi3GetUInt32": fmi3::Getter<u32>,
    set_uint32: "fmi3SetUInt32": fmi3::Setter<u32>,
    get_uint64: "fmi3GetUInt64": fmi3::Getter<u64>,
    set_uint64: "fmi3SetUInt64": fmi3::Setter<u64>,
    get_string: "fmi3GetString": fmi3::Getter<fmi3::String>,
    set_string: "fmi3SetString": fmi3::Setter<fmi3::String>,
    get_binary: "fmi3GetBinary": fmi3::GetBinary,
    set_binary: "fmi3SetBinary": fmi3::SetBinary,
    reset: "fmi3Reset": fmi3::InstanceCall,
    get_state: "fmi3GetFMUState": fmi3::GetFmuState,
    set_state: "fmi3SetFMUState": fmi3::SetFmuState,
    free_state: "fmi3FreeFMUState": fmi3::FreeFmuState,
    serialized_state_size: "fmi3SerializedFMUStateSize": fmi3::SerializedFmuStateSize,
    serialize_state: "fmi3SerializeFMUState": fmi3::SerializeFmuState,
    deserialize_state: "fmi3DeserializeFMUState": fmi3::DeserializeFmuState,
});

pub(crate) enum Api {
    V2(Fmi2Api),
    V3(Fmi3Api),
}

/// The unpacked archive and the loaded binary; shared by the instances.
pub(crate) struct Loaded {
    pub(crate) api: Api,
    // Dropped after `api` (field order): the functions must not outlive the library, nor the
    // library its directory.
    _lib: libloading::Library,
    pub(crate) dir: Unpacked,
}

/// Where an FMU is unpacked: a temporary directory of its own, or one its owner removes (an
/// isolated instance's, which the master removes after the worker is gone).
pub(crate) enum Unpacked {
    Own(tempfile::TempDir),
    Given(PathBuf),
}

impl Unpacked {
    fn path(&self) -> &Path {
        match self {
            Unpacked::Own(d) => d.path(),
            Unpacked::Given(p) => p,
        }
    }
}

/// A loaded FMU, ready to instantiate.
#[derive(Clone)]
pub struct Fmu {
    pub info: Arc<ModelInfo>,
    pub path: PathBuf,
    pub(crate) loaded: Arc<Loaded>,
}

fn platform_dir(fmi_major: u8) -> &'static str {
    if fmi_major == 2 {
        "linux64"
    } else {
        "x86_64-linux"
    }
}

/// The model description of an FMU, read from the archive without unpacking it or loading its
/// binary (what `inspect` and SSP export need).
pub fn read_description(path: &Path) -> Result<ModelInfo, Error> {
    let mut zip = archive::open(path)?;
    description::parse(&archive::description_text(path, &mut zip)?, &path.display().to_string())
}

/// The machine an ELF shared library is for, if it is not this one (x86-64, 64 bit, little
/// endian): dlopen's own message for a foreign binary says only "No such file".
fn foreign_elf(binary: &Path) -> Option<String> {
    let mut header = [0u8; 20];
    std::fs::File::open(binary).ok()?.read_exact(&mut header).ok()?;
    if &header[..4] != b"\x7fELF" {
        return Some("it is not an ELF shared library".into());
    }
    let machine = u16::from_le_bytes([header[18], header[19]]);
    let name = match machine {
        0x3e => return (header[4] != 2).then(|| "it is a 32-bit ELF library".into()),
        0x03 => "x86 (32 bit)",
        0x28 => "ARM (32 bit)",
        0xb7 => "AArch64",
        0xf3 => "RISC-V",
        _ => "another machine",
    };
    Some(format!("it is an ELF library for {name} (e_machine 0x{machine:x}), not x86-64"))
}

/// dlopen's message, with what usually fixes it.
fn load_hint(message: &str) -> String {
    if message.contains("undefined symbol: Py") || message.contains("undefined symbol: _Py") {
        format!("{message} (the binary needs libpython loaded in the host: run with LD_PRELOAD=<path of libpython3.x.so>, as pythonfmu's FMUs do)")
    } else {
        message.to_string()
    }
}

impl Fmu {
    /// Unpack `path` into a private temporary directory, read its description, load its binary
    /// (at most [`archive::DEFAULT_MAX_UNPACKED`] bytes unpacked).
    pub fn load(path: &Path) -> Result<Fmu, Error> {
        Self::load_with_limit(path, archive::DEFAULT_MAX_UNPACKED)
    }

    /// As [`Fmu::load`], with a cap on the bytes unpacked.
    pub fn load_with_limit(path: &Path, max_unpacked: u64) -> Result<Fmu, Error> {
        let dir = tempfile::Builder::new().prefix("harness-fmu-").tempdir().map_err(Error::io("creating a directory for", path))?;
        Self::load_unpacked(path, Unpacked::Own(dir), max_unpacked)
    }

    /// As [`Fmu::load_with_limit`], unpacked into `dir` (empty), which the caller removes.
    pub fn load_into(path: &Path, dir: &Path, max_unpacked: u64) -> Result<Fmu, Error> {
        Self::load_unpacked(path, Unpacked::Given(dir.to_path_buf()), max_unpacked)
    }

    fn load_unpacked(path: &Path, dir: Unpacked, max_unpacked: u64) -> Result<Fmu, Error> {
        let load_error = |message: String| Error::Load { path: path.to_path_buf(), message };
        let mut zip = archive::open(path)?;
        let info = description::parse(&archive::description_text(path, &mut zip)?, &path.display().to_string())?;
        let platform = platform_dir(info.fmi_major);
        archive::unpack(path, &mut zip, dir.path(), max_unpacked, |p| archive::fmu_part(p, platform))?;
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
        if let Some(why) = foreign_elf(&binary) {
            return Err(load_error(format!("binaries/{platform}/{}.so cannot be loaded here: {why}", info.model_identifier)));
        }
        // SAFETY: loading an FMU binary runs its initialisers, which is what every importer does.
        let lib = unsafe { libloading::Library::new(&binary) }
            .map_err(|e| Error::Load { path: binary.clone(), message: load_hint(&e.to_string()) })?;
        // SAFETY: an FMU of this version exports these symbols with the header's types.
        let api = unsafe {
            if info.fmi_major == 2 {
                Api::V2(Fmi2Api::load(&lib, &binary)?)
            } else {
                Api::V3(Fmi3Api::load(&lib, &binary)?)
            }
        };
        Ok(Fmu { info: Arc::new(info), path: path.to_path_buf(), loaded: Arc::new(Loaded { api, _lib: lib, dir }) })
    }

    pub(crate) fn resources(&self) -> PathBuf {
        self.loaded.dir.path().join("resources")
    }
}
