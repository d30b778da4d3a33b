//! Packaging of this workspace's FMUs, and the files generated from them.
//!
//! - `cargo run -p xtask -- package [DIST]` reads each built library's model description from
//!   the library itself (`fmu_abi_model_description`, so the packaged XML is exactly what the
//!   binary checks the GUID against) and writes `DIST/fmi2/<Model>.fmu` and `DIST/fmi3/<Model>.fmu`;
//! - `descriptions` writes the same XML to `modeldescriptions/`;
//! - `systems [--check]` writes (or compares) `systems/*.ssd` from `systems.rs`;
//! - `crosscheck-artefacts [DIST] [OUT]` writes every FMU in the fmi-cross-check layout, with
//!   its reference result made by the harness (`crosscheck.rs`).
//!
//! The FMUs are the workspace's cdylib crates under `fmus/`, as `cargo metadata` lists them:
//! adding an FMU crate to the workspace is all it takes to package it.

mod crosscheck;
mod systems;

use anyhow::{bail, Context, Result};
use std::ffi::{c_char, c_int};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The FMU libraries' names (Cargo turns `two-mass` into `libtwo_mass.so`): every cdylib of a
/// workspace package under `fmus/`.
fn libraries() -> Result<Vec<String>> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let out = std::process::Command::new(cargo)
        .args(["metadata", "--format-version", "1", "--no-deps"])
        .current_dir(workspace_root())
        .output()
        .context("running cargo metadata")?;
    if !out.status.success() {
        bail!("cargo metadata failed: {}", String::from_utf8_lossy(&out.stderr));
    }
    let metadata: serde_json::Value = serde_json::from_slice(&out.stdout)?;
    let fmus = workspace_root().join("fmus");
    let mut names = Vec::new();
    for package in metadata["packages"].as_array().context("cargo metadata has no packages")? {
        let manifest = Path::new(package["manifest_path"].as_str().unwrap_or_default());
        if !manifest.starts_with(&fmus) {
            continue;
        }
        for target in package["targets"].as_array().into_iter().flatten() {
            if target["crate_types"].as_array().into_iter().flatten().any(|k| k == "cdylib") {
                names.push(target["name"].as_str().unwrap_or_default().replace('-', "_"));
            }
        }
    }
    names.sort();
    Ok(names)
}

struct Platform {
    major: c_int,
    dir: &'static str,
    binaries: &'static str,
}

const PLATFORMS: [Platform; 2] = [
    Platform { major: 2, dir: "fmi2", binaries: "binaries/linux64" },
    Platform { major: 3, dir: "fmi3", binaries: "binaries/x86_64-linux" },
];

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

fn library_path(name: &str) -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| workspace_root().join("target"));
    target.join("release").join(format!("lib{name}.so"))
}

/// The model description a built library generates for FMI `major`.
fn description(library: &Path, major: c_int) -> Result<String> {
    type Describe = unsafe extern "C" fn(c_int, *mut c_char, usize) -> usize;
    // SAFETY: loading our own FMU library, whose initialisers do nothing.
    let lib = unsafe { libloading::Library::new(library) }.with_context(|| format!("loading {}", library.display()))?;
    // SAFETY: fmu-abi exports this symbol with this type (export_fmu!).
    let describe: libloading::Symbol<Describe> = unsafe { lib.get(b"fmu_abi_model_description") }
        .with_context(|| format!("{} does not export fmu_abi_model_description", library.display()))?;
    // SAFETY: a NULL buffer asks for the size only.
    let needed = unsafe { describe(major, std::ptr::null_mut(), 0) };
    if needed == 0 {
        bail!("{} could not generate its FMI {major} model description", library.display());
    }
    let mut buffer = vec![0u8; needed];
    // SAFETY: the buffer holds the `needed` bytes asked for.
    unsafe { describe(major, buffer.as_mut_ptr() as *mut c_char, buffer.len()) };
    buffer.pop(); // the NUL
    Ok(String::from_utf8(buffer)?)
}

fn model_identifier(xml: &str) -> Result<String> {
    let start = xml.find("modelIdentifier=\"").context("no modelIdentifier")? + "modelIdentifier=\"".len();
    let len = xml[start..].find('"').context("unterminated modelIdentifier")?;
    Ok(xml[start..start + len].to_string())
}

fn package(dist: &Path) -> Result<()> {
    for name in libraries()? {
        let library = library_path(&name);
        if !library.exists() {
            bail!("{} is missing: run `cargo build --release` first", library.display());
        }
        let binary = std::fs::read(&library)?;
        for platform in &PLATFORMS {
            let xml = description(&library, platform.major)?;
            let model = model_identifier(&xml)?;
            let out_dir = dist.join(platform.dir);
            std::fs::create_dir_all(&out_dir)?;
            let path = out_dir.join(format!("{model}.fmu"));
            let mut zip = zip::ZipWriter::new(std::fs::File::create(&path)?);
            let deflate = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
            zip.start_file("modelDescription.xml", deflate)?;
            zip.write_all(xml.as_bytes())?;
            zip.add_directory(format!("{}/", platform.binaries), deflate)?;
            zip.start_file(format!("{}/{model}.so", platform.binaries), deflate.unix_permissions(0o755))?;
            zip.write_all(&binary)?;
            zip.finish()?;
            println!("{} ({} kB)", path.display(), std::fs::metadata(&path)?.len() / 1024);
            if platform.major == 2 {
                // The shipped systems' copy, inside their folder (see systems.rs).
                let copies = workspace_root().join("systems").join("fmus");
                std::fs::create_dir_all(&copies)?;
                std::fs::copy(&path, copies.join(format!("{model}.fmu")))?;
            }
        }
    }
    Ok(())
}

fn descriptions(root: &Path) -> Result<()> {
    for name in libraries()? {
        let library = library_path(&name);
        for platform in &PLATFORMS {
            let xml = description(&library, platform.major)?;
            let path = root.join(platform.dir).join(format!("{}.xml", model_identifier(&xml)?));
            std::fs::create_dir_all(path.parent().unwrap())?;
            std::fs::write(&path, xml)?;
            println!("{}", path.display());
        }
    }
    Ok(())
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("package") => package(&args.get(1).map(PathBuf::from).unwrap_or_else(|| workspace_root().join("dist"))),
        Some("descriptions") => descriptions(&workspace_root().join("modeldescriptions")),
        Some("systems") => {
            let check = args.get(1).map(String::as_str) == Some("--check");
            let differing = systems::write(&workspace_root().join("systems"), check)?;
            if !differing.is_empty() {
                bail!("{} differ from what xtask/src/systems.rs writes; run `cargo run -p xtask -- systems`", differing.join(", "));
            }
            Ok(())
        }
        Some("crosscheck-artefacts") => {
            let dist = args.get(1).map(PathBuf::from).unwrap_or_else(|| workspace_root().join("dist"));
            crosscheck::write(&dist, &args.get(2).map(PathBuf::from).unwrap_or_else(|| workspace_root().join("out").join("crosscheck")))
        }
        _ => bail!("usage: cargo run -p xtask -- package [DIST] | descriptions | systems [--check] | crosscheck-artefacts [DIST] [OUT]"),
    }
}
