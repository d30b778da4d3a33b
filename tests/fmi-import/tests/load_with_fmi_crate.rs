//! The packaged FMUs load and run through the `fmi` crate (rust-fmi), an importer written
//! independently of this project. TwoMass with F = 0 and an initial velocity on mass 2 must
//! keep its momentum m1 z1' + m2 z2' = m2 v0 (no external force), and FMI 2.0 and 3.0 must agree.
//!
//! Known limitation of `fmi` 0.8 (fmi-schema 0.8): its strict FMI 3.0 schema has no `unit`
//! attribute on Float64 variables, so it refuses every FMI 3.0 FMU that declares units (ours,
//! and the Modelica Reference FMUs), although fmpy's XSD validation accepts them. The FMI 3.0
//! run therefore gives it a copy of the FMU whose variables carry no `unit` attribute; the
//! binary, the instantiationToken and everything else are unchanged.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation as _, Common as _};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation as _, Common as _, Fmi3Model as _, GetSet as _};
use fmi::traits::FmiImport as _;
use std::collections::HashMap;
use std::path::PathBuf;

fn fmu(version: &str) -> PathBuf {
    let dist = std::env::var_os("FMU_DIST")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../dist")));
    dist.join(version).join("TwoMass.fmu")
}

const V0: f64 = 0.5;
const M1: f64 = 1.0;
const M2: f64 = 0.1;
const STEPS: usize = 2000;

/// (z1_dot, z2_dot, x2) after each 1 ms step, through FMI 2.0.
fn run_fmi2() -> Vec<[f64; 3]> {
    let import: Fmi2Import = fmi::import::from_path(fmu("fmi2")).unwrap();
    let vr: HashMap<String, u32> = import.model_description().get_model_variables().map(|v| (v.name.clone(), v.value_reference)).collect();
    let mut cs = import.instantiate_cs("two_mass", false, true).unwrap();
    cs.setup_experiment(None, 0.0, None).unwrap();
    cs.set_real(&[vr["z2_dot_0"]], &[V0]).unwrap();
    cs.enter_initialization_mode().unwrap();
    cs.exit_initialization_mode().unwrap();
    let outputs = [vr["z1_dot"], vr["z2_dot"], vr["x2"]];
    (0..STEPS)
        .map(|k| {
            cs.do_step(k as f64 * 1e-3, 1e-3, true).unwrap();
            let mut v = [0.0; 3];
            cs.get_real(&outputs, &mut v).unwrap();
            v
        })
        .collect()
}

/// A copy of an FMU with the `unit` attributes of its variables removed (see the module docs).
fn without_variable_units(path: &std::path::Path, out: &std::path::Path) {
    use std::io::{Read, Write};
    let mut source = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    let mut target = zip::ZipWriter::new(std::fs::File::create(out).unwrap());
    for i in 0..source.len() {
        let mut entry = source.by_index(i).unwrap();
        let mut data = Vec::new();
        entry.read_to_end(&mut data).unwrap();
        let options = zip::write::SimpleFileOptions::default();
        if entry.is_dir() {
            target.add_directory(entry.name(), options).unwrap();
            continue;
        }
        if entry.name() == "modelDescription.xml" {
            let xml = String::from_utf8(data).unwrap();
            let stripped: Vec<String> = xml
                .lines()
                .map(|line| match (line.trim_start().starts_with("<Float64"), line.find(" unit=\"")) {
                    (true, Some(at)) => {
                        let end = at + 7 + line[at + 7..].find('"').unwrap() + 1;
                        format!("{}{}", &line[..at], &line[end..])
                    }
                    _ => line.to_string(),
                })
                .collect();
            data = stripped.join("\n").into_bytes();
        }
        target.start_file(entry.name(), options.unix_permissions(0o755)).unwrap();
        target.write_all(&data).unwrap();
    }
    target.finish().unwrap();
}

/// The same through FMI 3.0.
fn run_fmi3() -> Vec<[f64; 3]> {
    let dir = tempfile::tempdir().unwrap();
    let copy = dir.path().join("TwoMass.fmu");
    without_variable_units(&fmu("fmi3"), &copy);
    let import: Fmi3Import = fmi::import::from_path(&copy).unwrap();
    let vr: HashMap<String, u32> =
        import.model_description().model_variables.iter_abstract().map(|v| (v.name().to_string(), v.value_reference())).collect();
    let mut cs = import.instantiate_cs("two_mass", false, true, false, false, &[]).unwrap();
    cs.set_float64(&[vr["z2_dot_0"]], &[V0]).unwrap();
    cs.enter_initialization_mode(None, 0.0, None).unwrap();
    cs.exit_initialization_mode().unwrap();
    let outputs = [vr["z1_dot"], vr["z2_dot"], vr["x2"]];
    let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
    (0..STEPS)
        .map(|k| {
            cs.do_step(k as f64 * 1e-3, 1e-3, true, &mut event, &mut terminate, &mut early, &mut last).unwrap();
            assert!(!event && !terminate && !early);
            assert!((last - (k + 1) as f64 * 1e-3).abs() < 1e-12);
            let mut v = [0.0; 3];
            cs.get_float64(&outputs, &mut v).unwrap();
            v
        })
        .collect()
}

#[test]
fn two_mass_runs_through_the_fmi_crate_and_conserves_momentum() {
    let fmi2 = run_fmi2();
    let fmi3 = run_fmi3();
    assert_eq!(fmi2, fmi3, "FMI 2.0 and 3.0 run the same model");
    for [v1, v2, _] in &fmi2 {
        let momentum = M1 * v1 + M2 * v2;
        assert!((momentum - M2 * V0).abs() < 1e-9, "momentum {momentum}");
    }
    assert!(fmi2.iter().any(|[_, _, x2]| x2.abs() > 0.01), "the masses oscillate");
}

/// Every packaged FMU's file names in `dist/<version>`.
fn all(version: &str) -> Vec<PathBuf> {
    let dir = fmu(version).parent().unwrap().to_path_buf();
    let mut paths: Vec<PathBuf> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "fmu")).collect();
    paths.sort();
    paths
}

#[test]
fn every_fmi2_fmu_instantiates_initializes_and_steps_through_the_fmi_crate() {
    use fmi::fmi2::schema::ScalarVariableElement;
    for path in all("fmi2") {
        let import: Fmi2Import = fmi::import::from_path(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let reals: Vec<u32> = import
            .model_description()
            .get_model_variables()
            .filter(|v| matches!(v.elem, ScalarVariableElement::Real(_)))
            .map(|v| v.value_reference)
            .collect();
        let mut cs = import.instantiate_cs("every", false, true).unwrap();
        cs.setup_experiment(None, 0.0, None).unwrap();
        cs.enter_initialization_mode().unwrap();
        cs.exit_initialization_mode().unwrap();
        for k in 0..10 {
            cs.do_step(k as f64 * 1e-3, 1e-3, true).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        }
        let mut values = vec![f64::NAN; reals.len()];
        cs.get_real(&reals, &mut values).unwrap();
        assert!(values.iter().all(|v| v.is_finite()), "{}", path.display());
        cs.terminate().unwrap();
    }
}

#[test]
fn every_fmi3_fmu_instantiates_initializes_and_steps_through_the_fmi_crate() {
    for path in all("fmi3") {
        let dir = tempfile::tempdir().unwrap();
        let copy = dir.path().join(path.file_name().unwrap());
        without_variable_units(&path, &copy);
        let import: Fmi3Import = fmi::import::from_path(&copy).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let reals: Vec<u32> = import.model_description().model_variables.float64().into_iter().map(|v| v.value_reference).collect();
        let mut cs = import.instantiate_cs("every", false, true, false, false, &[]).unwrap();
        cs.enter_initialization_mode(None, 0.0, None).unwrap();
        cs.exit_initialization_mode().unwrap();
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        for k in 0..10 {
            cs.do_step(k as f64 * 1e-3, 1e-3, true, &mut event, &mut terminate, &mut early, &mut last)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        }
        let mut values = vec![f64::NAN; reals.len()];
        cs.get_float64(&reals, &mut values).unwrap();
        assert!(values.iter().all(|v| v.is_finite()), "{}", path.display());
    }
}
