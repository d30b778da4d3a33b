//! `cargo run -p xtask -- crosscheck-artefacts DIST OUT`: every packaged FMU in the FMI
//! cross-check layout, its reference result made by the harness.
//!
//! `OUT/fmus/{2.0,3.0}/cs/{linux64,x86_64-linux}/SelfRepairingArm/<version>/<Model>/` holds
//! `<Model>.fmu` (a copy that carries its reference result and an HTML page in
//! `documentation/`), `<Model>_in.csv`, `<Model>_ref.csv`, `<Model>_ref.opt` and `README.md`.
//!
//! The inputs are what the model sees in the first shipped system that has it (its instance's
//! inputs recorded there), so that the reference is a run of the report's experiments; a model
//! no system has gets a ramp from 0 to 1 on each Real input. The reference is the harness
//! running the FMU alone on those inputs with its default parameters (as any importer would),
//! at the system's step, the tolerance given being the model's own `rtol` default.

use anyhow::{bail, Context, Result};
use harness::loading::{self, Causality, ModelInfo, VarInfo, VarType};
use harness::studies::crosscheck::{html_escape, RefOpt, MAX_CSV_BYTES};
use harness::system::System;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::Command;

const TOOL: &str = "SelfRepairingArm";
/// The rules recommend at most 10 variables in a reference.
const MAX_REFERENCE_VARIABLES: usize = 10;

/// Where an FMU's inputs come from: a shipped system and the instance of the model in it.
struct Source {
    system: PathBuf,
    instance: String,
    start: f64,
    stop: f64,
    step: f64,
}

fn harness_binary() -> PathBuf {
    crate::library_path("x").with_file_name("harness")
}

fn run_harness(args: &[&std::ffi::OsStr]) -> Result<()> {
    let out = Command::new(harness_binary()).arg("run").args(args).output().context("running the harness (cargo build --release first)")?;
    if !out.status.success() {
        bail!("harness {:?} failed: {}", args, String::from_utf8_lossy(&out.stderr));
    }
    Ok(())
}

/// A variable the rules' CSV can hold: a scalar number, Boolean or enumeration.
fn recordable(v: &VarInfo) -> bool {
    !v.is_array() && !matches!(v.ty, VarType::String | VarType::Binary | VarType::Other)
}

fn first_system_with(model: &str) -> Result<Option<Source>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(crate::workspace_root().join("systems"))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "ssd"))
        .collect();
    files.sort();
    for file in files {
        let system = System::read(&file)?;
        if let Some(c) = system.components.iter().find(|c| c.path.file_stem().is_some_and(|s| s == model)) {
            let settings = harness::execution::Settings::for_system(&system)?;
            return Ok(Some(Source {
                system: file.clone(),
                instance: c.name.clone(),
                start: settings.start_time,
                stop: settings.stop_time,
                step: settings.step_size,
            }));
        }
    }
    Ok(None)
}

/// Run `args` writing `csv`, again with every n-th row when it is over the rules' size cap.
fn run_within_cap(args: &[&std::ffi::OsStr], csv: &Path) -> Result<u64> {
    let mut every = 1u64;
    loop {
        let every_text = every.to_string();
        let mut all: Vec<&std::ffi::OsStr> = args.to_vec();
        all.extend([std::ffi::OsStr::new("--output-every"), every_text.as_ref(), "--output".as_ref(), csv.as_os_str(), "--quiet".as_ref()]);
        run_harness(&all)?;
        let size = std::fs::metadata(csv)?.len();
        if size <= MAX_CSV_BYTES {
            return Ok(every);
        }
        // Rows are of about equal length: thin by the excess, with a margin.
        every = ((size as f64 / MAX_CSV_BYTES as f64) * every as f64 * 1.05).ceil() as u64;
    }
}

/// The inputs file: the instance's inputs as the system gave them, names made bare.
fn record_inputs(source: &Source, inputs: &[&VarInfo], path: &Path) -> Result<u64> {
    let observe = inputs.iter().map(|v| format!("{}.{}", source.instance, v.name)).collect::<Vec<_>>().join(",");
    let raw = path.with_extension("system.csv");
    let every = run_within_cap(&[source.system.as_os_str(), "--observe".as_ref(), observe.as_ref()], &raw)?;
    let text = std::fs::read_to_string(&raw)?;
    let (header, rows) = text.split_once('\n').context("an empty record")?;
    let bare = header.replace(&format!("\"{}.", source.instance), "\"");
    std::fs::write(path, format!("{bare}\n{rows}"))?;
    std::fs::remove_file(&raw)?;
    Ok(every)
}

/// A ramp from 0 to 1 over the run on each Real input, 0 on the others.
fn ramp_inputs(inputs: &[&VarInfo], start: f64, stop: f64, path: &Path) -> Result<()> {
    let header: Vec<String> = std::iter::once("\"time\"".to_string()).chain(inputs.iter().map(|v| format!("\"{}\"", v.name))).collect();
    let row = |t: f64, x: f64| {
        std::iter::once(format!("{t:?}"))
            .chain(inputs.iter().map(|v| if matches!(v.ty, VarType::Real | VarType::Float32) { format!("{x:?}") } else { "0".into() }))
            .collect::<Vec<_>>()
            .join(",")
    };
    std::fs::write(path, format!("{}\n{}\n{}\n", header.join(","), row(start, 0.0), row(stop, 1.0)))?;
    Ok(())
}

/// The model's own integrator tolerance (its `rtol` parameter's start), or 1e-6 for a model
/// that does not integrate (then unused).
fn tolerance(info: &ModelInfo) -> f64 {
    info.variable("rtol").and_then(|v| v.start.as_deref()).and_then(|s| s.trim().parse().ok()).unwrap_or(1e-6)
}

/// `documentation/index.html`: the packaged FMU's own page (the model, its variables) with a
/// section on how its reference result (beside it) was made.
fn documentation(fmu: &Path, how: &str, reference: &str) -> Result<String> {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu)?)?;
    let mut page = String::new();
    archive
        .by_name("documentation/index.html")
        .with_context(|| format!("{} has no documentation/index.html: package it again", fmu.display()))?
        .read_to_string(&mut page)?;
    let section = format!(
        "<h2>Reference result</h2>\n<p>{}</p>\n<p>It is <a href=\"{reference}\">{reference}</a>, beside this page.</p>\n",
        html_escape(how)
    );
    let at = page.rfind("</body>").context("the FMU's page has no </body>")?;
    page.insert_str(at, &section);
    Ok(page)
}

/// A copy of `fmu` with `extra` files added, or replacing the entries of their names.
fn with_files(fmu: &Path, out: &Path, extra: &[(String, Vec<u8>)]) -> Result<()> {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu)?)?;
    let mut zip = zip::ZipWriter::new(std::fs::File::create(out)?);
    for i in 0..archive.len() {
        let entry = archive.by_index_raw(i)?;
        if extra.iter().any(|(name, _)| name == entry.name()) {
            continue;
        }
        zip.raw_copy_file(entry)?;
    }
    let deflate = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    for (name, bytes) in extra {
        zip.start_file(name.as_str(), deflate)?;
        zip.write_all(bytes)?;
    }
    zip.finish()?;
    Ok(())
}

fn model_names(dist: &Path) -> Result<Vec<String>> {
    let mut names: Vec<String> = std::fs::read_dir(dist.join("fmi2"))
        .with_context(|| format!("{}: run `make fmus` first", dist.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "fmu"))
        .filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .collect();
    names.sort();
    Ok(names)
}

pub fn write(dist: &Path, out: &Path) -> Result<()> {
    let version = env!("CARGO_PKG_VERSION");
    for model in model_names(dist)? {
        let source = first_system_with(&model)?;
        for (major, platform) in [(2, "linux64"), (3, "x86_64-linux")] {
            let fmu = dist.join(format!("fmi{major}")).join(format!("{model}.fmu"));
            let info = loading::read_description(&fmu)?;
            let dir = out.join("fmus").join(format!("{major}.0")).join("cs").join(platform).join(TOOL).join(version).join(&model);
            std::fs::create_dir_all(&dir)?;
            let inputs: Vec<&VarInfo> = info.variables.iter().filter(|v| v.causality == Causality::Input && recordable(v)).collect();
            let outputs: Vec<&VarInfo> =
                info.variables.iter().filter(|v| v.causality == Causality::Output && recordable(v)).take(MAX_REFERENCE_VARIABLES).collect();
            let (start, stop, step) = source.as_ref().map(|s| (s.start, s.stop, s.step)).unwrap_or((0.0, 1.0, 1e-3));
            let in_csv = dir.join(format!("{model}_in.csv"));
            let inputs_from = match (&source, inputs.is_empty()) {
                (_, true) => "It has no inputs.".to_string(),
                (Some(s), false) => {
                    let every = record_inputs(s, &inputs, &in_csv)?;
                    let name = s.system.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
                    format!("Its inputs are those instance `{}` of `systems/{name}` receives there, every {every}. step.", s.instance)
                }
                (None, false) => {
                    ramp_inputs(&inputs, start, stop, &in_csv)?;
                    "No shipped system has it: each Real input ramps from 0 to 1 over the run, the others stay 0.".to_string()
                }
            };
            let opt = RefOpt { start_time: start, stop_time: stop, step_size: step, rel_tol: tolerance(&info), abs_tol: None };
            let opt_path = dir.join(format!("{model}_ref.opt"));
            std::fs::write(&opt_path, opt.to_text())?;
            let ref_csv = dir.join(format!("{model}_ref.csv"));
            let observe = outputs.iter().map(|v| v.name.as_str()).collect::<Vec<_>>().join(",");
            let mut args: Vec<&std::ffi::OsStr> =
                vec![fmu.as_os_str(), "--ref-opt".as_ref(), opt_path.as_os_str(), "--observe".as_ref(), observe.as_ref()];
            if !inputs.is_empty() {
                args.extend(["--input".as_ref(), in_csv.as_os_str()]);
            }
            let every = run_within_cap(&args, &ref_csv)?;
            let how = format!(
                "The harness ran the FMU alone from {start} s to {stop} s at a communication step of {step} s, the FMU given the relative tolerance {}, its parameters at their defaults; every {every}. point is recorded. {inputs_from}",
                opt.rel_tol
            );
            let mut reference = Vec::new();
            std::fs::File::open(&ref_csv)?.read_to_end(&mut reference)?;
            let page = documentation(&fmu, &how, &format!("{model}_ref.csv"))?;
            with_files(
                &fmu,
                &dir.join(format!("{model}.fmu")),
                &[("documentation/index.html".into(), page.into_bytes()), (format!("documentation/{model}_ref.csv"), reference)],
            )?;
            let input_arg = if inputs.is_empty() { String::new() } else { format!(" --input {model}_in.csv") };
            std::fs::write(
                dir.join("README.md"),
                format!(
                    "# {model}\n\n{}\n\n{how}\n\nTo reproduce: `harness run {model}.fmu{input_arg} --ref-opt {model}_ref.opt --observe {observe} --output-every {every} --output out.csv`.\n",
                    info.description.as_deref().unwrap_or("")
                ),
            )?;
            println!("{}", dir.display());
        }
    }
    Ok(())
}
