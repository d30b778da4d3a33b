//! Packaging of this workspace's FMUs, and the files generated from them.
//!
//! - `cargo run -p xtask -- package [DIST]` reads each built library's model description from
//!   the library itself (`fmu_abi_model_description`, so the packaged XML is exactly what the
//!   binary checks the GUID against) and writes `DIST/fmi2/<Model>.fmu` and `DIST/fmi3/<Model>.fmu`;
//! - `descriptions` writes the same XML to `modeldescriptions/`;
//! - `systems [--check]` writes (or compares) `systems/*.ssd` from `systems.rs`;
//! - `crosscheck-artefacts [DIST] [OUT]` writes every FMU in the fmi-cross-check layout, with
//!   its reference result made by the harness (`crosscheck.rs`);
//! - `docs [--check]` writes (or compares) every FMU's page `docs/fmus/<Model>.md`, the page that
//!   `package` also puts into each archive as `documentation/index.html` (`docs.rs`).
//!
//! The FMUs are the workspace's cdylib crates under `fmus/`, as `cargo metadata` lists them:
//! adding an FMU crate to the workspace is all it takes to package it.

mod crosscheck;
mod docs;
mod systems;

use anyhow::{bail, Context, Result};
use std::ffi::{c_char, c_int};
use std::io::Write;
use std::path::{Path, PathBuf};

/// An FMU crate: its library's name (Cargo turns `two-mass` into `libtwo_mass.so`) and its
/// folder.
struct Library {
    name: String,
    dir: PathBuf,
}

/// Every cdylib of a workspace package under `fmus/`.
fn libraries() -> Result<Vec<Library>> {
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
    let mut libraries = Vec::new();
    for package in metadata["packages"].as_array().context("cargo metadata has no packages")? {
        let manifest = Path::new(package["manifest_path"].as_str().unwrap_or_default());
        if !manifest.starts_with(&fmus) {
            continue;
        }
        for target in package["targets"].as_array().into_iter().flatten() {
            if target["crate_types"].as_array().into_iter().flatten().any(|k| k == "cdylib") {
                libraries.push(Library {
                    name: target["name"].as_str().unwrap_or_default().replace('-', "_"),
                    dir: manifest.parent().unwrap_or(&fmus).to_path_buf(),
                });
            }
        }
    }
    libraries.sort_by(|a, b| a.name.cmp(&b.name));
    Ok(libraries)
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

/// The FMU's page (Markdown) from one version's description and its crate's text.
fn page(library: &Library, xml: &str) -> Result<(String, String)> {
    let info = harness::loading::description::parse(xml, &library.name)?;
    let crate_path = library.dir.strip_prefix(workspace_root()).unwrap_or(&library.dir).display().to_string();
    Ok((info.model_name.clone(), docs::model_page(&info, &docs::model_text(&library.dir)?, &crate_path)))
}

fn package(dist: &Path) -> Result<()> {
    for lib in libraries()? {
        let library = library_path(&lib.name);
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
            let (title, markdown) = page(&lib, &xml)?;
            zip.start_file("documentation/index.html", deflate)?;
            zip.write_all(docs::html(&markdown, &title).as_bytes())?;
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
    for lib in libraries()? {
        let library = library_path(&lib.name);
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

/// `docs/fmus/<Model>.md` from the FMI 3.0 descriptions; with `check`, the names of those that
/// differ (or are missing) instead.
fn model_pages(root: &Path, check: bool) -> Result<Vec<String>> {
    let mut differing = Vec::new();
    std::fs::create_dir_all(root)?;
    for lib in libraries()? {
        let library = library_path(&lib.name);
        if !library.exists() {
            bail!("{} is missing: run `cargo build --release` first", library.display());
        }
        let (model, markdown) = page(&lib, &description(&library, 3)?)?;
        let path = root.join(format!("{model}.md"));
        if check {
            if std::fs::read_to_string(&path).ok().as_deref() != Some(markdown.as_str()) {
                differing.push(path.display().to_string());
            }
        } else {
            std::fs::write(&path, markdown)?;
            println!("{}", path.display());
        }
    }
    Ok(differing)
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
        Some("docs") => {
            let check = args.get(1).map(String::as_str) == Some("--check");
            let differing = model_pages(&workspace_root().join("docs").join("fmus"), check)?;
            if !differing.is_empty() {
                bail!("{} differ from the FMUs' descriptions and crate texts; run `make docs-pages`", differing.join(", "));
            }
            Ok(())
        }
        Some("crosscheck-artefacts") => {
            let dist = args.get(1).map(PathBuf::from).unwrap_or_else(|| workspace_root().join("dist"));
            crosscheck::write(&dist, &args.get(2).map(PathBuf::from).unwrap_or_else(|| workspace_root().join("out").join("crosscheck")))
        }
        _ => bail!("usage: cargo run -p xtask -- package [DIST] | descriptions | systems [--check] | crosscheck-artefacts [DIST] [OUT] | docs [--check]"),
    }
}
