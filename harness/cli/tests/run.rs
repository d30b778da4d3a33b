//! The harness binary end to end on the packaged test FMUs (`make fmus` builds them): exact
//! ticks, Jacobi against Gauss-Seidel, multi-rate, connections with a linear transformation,
//! scenarios, and every kind of bad input.

use harness::system::{ParameterValue, System};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::Command;

fn dist(version: &str, model: &str) -> PathBuf {
    let root = std::env::var_os("FMU_DIST").map(PathBuf::from).unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../dist"));
    let path = root.join(version).join(format!("{model}.fmu"));
    assert!(path.exists(), "{} is missing: run `make fmus`", path.display());
    path.canonicalize().unwrap()
}

struct Run {
    ok: bool,
    stderr: String,
    csv: Vec<Vec<String>>,
}

impl Run {
    /// The column `name` as numbers.
    fn column(&self, name: &str) -> Vec<f64> {
        let i =
            self.csv[0].iter().position(|c| c == &format!("\"{name}\"")).unwrap_or_else(|| panic!("no column {name}: {:?}", self.csv[0]));
        self.csv[1..].iter().map(|r| r[i].parse().unwrap()).collect()
    }
}

fn harness(dir: &Path, args: &[&str]) -> Run {
    let csv = dir.join("out.csv");
    let _ = std::fs::remove_file(&csv);
    // The systems of these tests point at dist/ from a temporary folder: allowed here, refused
    // by default (tested in harness/cli/tests/hostile.rs).
    let out = Command::new(env!("CARGO_BIN_EXE_harness"))
        .arg("run")
        .args(args)
        .arg("--output")
        .arg(&csv)
        .args(["--quiet", "--allow-outside-sources"])
        .output()
        .unwrap();

    let text = std::fs::read_to_string(&csv).unwrap_or_default();
    Run {
        ok: out.status.success(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        csv: text.lines().map(|l| l.split(',').map(str::to_string).collect()).collect(),
    }
}

/// A system written by the library's own SSD writer (connectors from the FMUs' descriptions).
fn ssd(dir: &Path, system: System, stop: f64) -> PathBuf {
    let mut system = system;
    system.stop_time = Some(stop);
    system.start_time = Some(0.0);
    let path = dir.join("system.ssd");
    std::fs::write(&path, system.to_ssd().unwrap()).unwrap();
    path
}

fn new_system(dir: &Path) -> System {
    System::new("t", dir)
}

fn params<'a>(values: &[(&'a str, f64)]) -> Vec<(&'a str, ParameterValue)> {
    values.iter().map(|(n, v)| (*n, ParameterValue::Real(*v))).collect()
}

/// The 1-based line of the first line of `path` that contains `needle`.
fn line_of(path: &Path, needle: &str) -> usize {
    std::fs::read_to_string(path).unwrap().lines().position(|l| l.contains(needle)).unwrap() + 1
}

fn scenario(dir: &Path, json: &str) -> PathBuf {
    let path = dir.join("scenario.json");
    std::fs::write(&path, json).unwrap();
    path
}

/// g1 (k = 2) -> g2 (k = 3) -> g3 (k = 1), g1.u stepped from 1 to 5 at t = 0.5 s.
fn chain(dir: &Path, version: &str) -> (PathBuf, PathBuf) {
    let gain = dist(version, "Gain");
    let gain = gain.to_str().unwrap();
    let system = ssd(
        dir,
        new_system(dir)
            .component("g1", gain, &params(&[("k", 2.0), ("u", 1.0)]))
            .component("g2", gain, &params(&[("k", 3.0)]))
            .component("g3", gain, &[])
            .connect("g1.y", "g2.u")
            .connect("g2.y", "g3.u"),
        1.0,
    );
    let step = scenario(dir, r#"{"events": [{"time": 0.5, "model": "g1", "variable": "u", "action": "override", "value": 5}]}"#);
    (system, step)
}

#[test]
fn ten_seconds_at_one_millisecond_are_exactly_10000_steps_ending_at_10() {
    let dir = tempfile::tempdir().unwrap();
    let run = harness(dir.path(), &[dist("fmi2", "Gain").to_str().unwrap(), "--stop-time", "10", "--step-size", "0.001"]);
    assert!(run.ok, "{}", run.stderr);
    assert_eq!(run.csv.len(), 10_002, "header + 10001 rows");
    assert_eq!(run.csv[0], vec!["\"time\"", "\"y\""], "a single FMU's names are bare");
    assert_eq!(run.csv.last().unwrap()[0], "10.0");
    assert_eq!(run.csv[5001][0], "5.0");
}

#[test]
fn jacobi_delays_each_connection_by_one_step_and_gauss_seidel_does_not() {
    for version in ["fmi2", "fmi3"] {
        let dir = tempfile::tempdir().unwrap();
        let (system, step) = chain(dir.path(), version);
        let args = |algorithm: &'static str| {
            vec![
                system.to_str().unwrap().to_string(),
                "--algorithm".into(),
                algorithm.into(),
                "--scenario".into(),
                step.to_str().unwrap().into(),
            ]
        };
        let jacobi = harness(dir.path(), &args("jacobi").iter().map(String::as_str).collect::<Vec<_>>());
        assert!(jacobi.ok, "{}", jacobi.stderr);
        let gs = harness(dir.path(), &args("gauss-seidel").iter().map(String::as_str).collect::<Vec<_>>());
        assert!(gs.ok, "{}", gs.stderr);
        // Rows 500..=503 are t = 0.5 .. 0.503 s. Initialization made the chain consistent: 2, 6, 6.
        let rows = |run: &Run, name: &str| run.column(name)[500..504].to_vec();
        assert_eq!(rows(&jacobi, "g1.y"), [2.0, 10.0, 10.0, 10.0]);
        assert_eq!(rows(&jacobi, "g2.y"), [6.0, 6.0, 30.0, 30.0]);
        assert_eq!(rows(&jacobi, "g3.y"), [6.0, 6.0, 6.0, 30.0]);
        assert_eq!(rows(&gs, "g1.y"), [2.0, 10.0, 10.0, 10.0]);
        assert_eq!(rows(&gs, "g2.y"), [6.0, 30.0, 30.0, 30.0]);
        assert_eq!(rows(&gs, "g3.y"), [6.0, 30.0, 30.0, 30.0]);
    }
}

#[test]
fn a_slow_component_steps_every_nth_tick_and_publishes_at_the_end_of_its_step() {
    let dir = tempfile::tempdir().unwrap();
    let (system, step) = chain(dir.path(), "fmi2");
    let run = harness(dir.path(), &[system.to_str().unwrap(), "--scenario", step.to_str().unwrap(), "--rate", "g2=4"]);
    assert!(run.ok, "{}", run.stderr);
    // g2 steps at ticks 500, 504, ...: at tick 500 it reads g1.y = 2 (the Jacobi value at
    // t = 0.5), at 504 it reads 10; each result appears at the end of its 4-tick step.
    let g2 = run.column("g2.y");
    assert_eq!(&g2[500..510], &[6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 6.0, 30.0, 30.0]);
}

#[test]
fn linear_transformations_and_output_modifiers_act_on_what_others_see() {
    let dir = tempfile::tempdir().unwrap();
    let gain = dist("fmi3", "Gain");
    let gain = gain.to_str().unwrap();
    let system = ssd(
        dir.path(),
        new_system(dir.path())
            .component("a", gain, &params(&[("u", 1.0)]))
            .component("b", gain, &[])
            .connect_linear("a.y", "b.u", 2.0, 0.5),
        0.1,
    );
    let events = scenario(
        dir.path(),
        r#"{"defaults": {"model": "a", "variable": "y"}, "events": [
            {"time": 0.02, "action": "bias", "value": 1},
            {"time": 0.05, "action": "reset"}]}"#,
    );
    let run = harness(dir.path(), &[system.to_str().unwrap(), "--scenario", events.to_str().unwrap(), "--step-size", "0.01"]);
    assert!(run.ok, "{}", run.stderr);
    assert_eq!(run.column("a.y"), [1.0, 1.0, 2.0, 2.0, 2.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]);
    // b.y = 2 a.y + 0.5, one step later (Jacobi).
    assert_eq!(run.column("b.y"), [2.5, 2.5, 2.5, 4.5, 4.5, 4.5, 2.5, 2.5, 2.5, 2.5, 2.5]);
}

fn expect_failure(run: &Run, messages: &[&str]) {
    assert!(!run.ok, "the run should fail");
    for m in messages {
        assert!(run.stderr.contains(m), "stderr lacks {m:?}:\n{}", run.stderr);
    }
}

#[test]
fn malformed_system_xml_names_the_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.ssd");
    std::fs::write(&path, "<ssd:SystemStructureDescription xmlns:ssd=\"x\">\n<ssd:System name=\"s\">\n<ssd:Elements>\n</ssd:System>\n")
        .unwrap();
    let run = harness(dir.path(), &[path.to_str().unwrap()]);
    expect_failure(&run, &["bad.ssd", "line 4", "not well-formed"]);
}

#[test]
fn bad_times_are_refused_with_what_is_wrong_and_export_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let (system, _) = chain(dir.path(), "fmi2");
    let system = system.to_str().unwrap();
    // A negative number is the option's value (refused for what it is), not an unknown flag.
    for (args, message) in [
        (&["--step-size", "-1e-3"][..], "step size -0.001 s must be positive and finite"),
        (&["--step-size", "nan"][..], "step size NaN s must be positive and finite"),
        (&["--stop-time", "-1"][..], "stop time -1 s must not be before start time 0 s"),
        (&["--stop-time", "inf"][..], "stop time inf s is not a finite number"),
        (&["--start-time", "nan"][..], "start time NaN s is not a finite number"),
    ] {
        let run = harness(dir.path(), &[&[system][..], args].concat());
        expect_failure(&run, &[message]);
        assert!(run.csv.is_empty(), "{args:?}: no CSV for a run that never started");
    }
    let ssp = dir.path().join("bad.ssp");
    for (args, message) in [(["--stop-time", "nan"], "stop time NaN s is not a finite number"), (["--step-size", "-1"], "step size -1 s")] {
        let out = Command::new(env!("CARGO_BIN_EXE_harness"))
            .args(["export-ssp", system, ssp.to_str().unwrap(), "--allow-outside-sources"])
            .args(args)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && stderr.contains("exporting") && stderr.contains(message), "{args:?}: {stderr}");
        assert!(!ssp.exists(), "{args:?}: no archive with a DefaultExperiment no master can run");
    }
}

#[test]
fn a_count_of_zero_is_refused_by_the_option_parser() {
    // Zero threads, starts or repeats did nothing (or said why wrongly: "no feasible design in
    // 0 starts, widen the bounds?").
    for args in [
        &["campaign", "spec.json", "--threads", "0"][..],
        &["design", "--starts", "0"][..],
        &["design", "--best", "0"][..],
        &["plan", "--problem", "p.json", "--repeat", "0"][..],
        &["tune", "s.ssd", "--param", "a.b=1:0:2", "--cost", "eq24", "--columns", "a.c", "--max-evaluations", "0"][..],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_harness")).args(args).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && stderr.contains("invalid value '0'") && stderr.contains("0 is not in 1.."), "{args:?}: {stderr}");
    }
}

#[test]
fn a_missing_file_is_named_with_the_reason_once() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nope.ssd");
    let run = harness(dir.path(), &[missing.to_str().unwrap()]);
    expect_failure(&run, &["opening", "nope.ssd", "No such file or directory"]);
    assert_eq!(run.stderr.matches("No such file or directory").count(), 1, "{}", run.stderr);
}

/// A copy of `fmu` with its modelDescription edited or its binaries removed.
fn tampered(dir: &Path, fmu: &Path, edit: impl Fn(&str) -> String, keep_binaries: bool) -> PathBuf {
    let mut source = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let out = dir.join(fmu.file_name().unwrap());
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&out).unwrap());
    for i in 0..source.len() {
        let mut entry = source.by_index(i).unwrap();
        if entry.is_dir() || (!keep_binaries && entry.name().starts_with("binaries/")) {
            continue;
        }
        let mut data = Vec::new();
        entry.read_to_end(&mut data).unwrap();
        if entry.name() == "modelDescription.xml" {
            data = edit(&String::from_utf8(data).unwrap()).into_bytes();
        }
        zip.start_file(entry.name(), zip::write::SimpleFileOptions::default()).unwrap();
        zip.write_all(&data).unwrap();
    }
    zip.finish().unwrap();
    out
}

#[test]
fn an_fmu_without_a_binary_for_this_platform_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = tampered(dir.path(), &dist("fmi2", "Gain"), str::to_string, false);
    let run = harness(dir.path(), &[fmu.to_str().unwrap()]);
    expect_failure(&run, &["Gain.fmu", "has no binary binaries/linux64/Gain.so", "platforms present: none"]);
}

#[test]
fn a_model_description_missing_what_is_required_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = tampered(dir.path(), &dist("fmi2", "Gain"), |xml| xml.replacen(" valueReference=\"4\"", "", 1), true);
    let run = harness(dir.path(), &[fmu.to_str().unwrap()]);
    expect_failure(&run, &["modelDescription.xml", "variable \"u\" has no valueReference"]);
}

#[test]
fn a_connection_to_an_unknown_variable_names_file_line_and_variable() {
    let dir = tempfile::tempdir().unwrap();
    let gain = dist("fmi2", "Gain");
    let gain = gain.to_str().unwrap();
    let system = ssd(dir.path(), new_system(dir.path()).component("a", gain, &[]).component("b", gain, &[]).connect("a.y", "b.nope"), 1.0);
    let run = harness(dir.path(), &[system.to_str().unwrap()]);
    let line = line_of(&system, "endConnector=\"nope\"");
    expect_failure(&run, &[&format!("system.ssd:{line}"), "b has no variable \"nope\""]);
}

#[test]
fn a_type_mismatch_in_a_connection_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let boolean_input = tampered(
        dir.path(),
        &dist("fmi2", "Gain"),
        |xml| {
            let at = xml.find("name=\"u\"").unwrap();
            let (head, tail) = xml.split_at(at);
            format!("{head}{}", tail.replacen("<Real start=\"0\"/>", "<Boolean start=\"false\"/>", 1))
        },
        true,
    );
    let system = ssd(
        dir.path(),
        new_system(dir.path())
            .component("a", dist("fmi3", "Gain").to_str().unwrap(), &[])
            .component("b", boolean_input.to_str().unwrap(), &[])
            .connect("a.y", "b.u"),
        1.0,
    );
    let run = harness(dir.path(), &[system.to_str().unwrap()]);
    let line = line_of(&system, "<ssd:Connection ");
    expect_failure(&run, &[&format!("system.ssd:{line}"), "type mismatch: a.y is Float64, b.u is Boolean"]);
}

#[test]
fn a_feedthrough_cycle_is_an_algebraic_loop_for_gauss_seidel_and_a_non_converging_one_for_jacobi() {
    let dir = tempfile::tempdir().unwrap();
    let gain = dist("fmi2", "Gain");
    let gain = gain.to_str().unwrap();
    let system = ssd(
        dir.path(),
        new_system(dir.path())
            .component("a", gain, &params(&[("k", 2.0)]))
            .component("b", gain, &params(&[("k", 1.0)]))
            .connect("a.y", "b.u")
            .connect_linear("b.y", "a.u", 1.0, 1.0),
        1.0,
    );
    let gs = harness(dir.path(), &[system.to_str().unwrap(), "--algorithm", "gauss-seidel"]);
    expect_failure(&gs, &["algebraic loop", "a, b", "cycle of direct feedthrough"]);
    let jacobi = harness(dir.path(), &[system.to_str().unwrap()]);
    expect_failure(&jacobi, &["initialization", "did not settle after 100 rounds", "a.u", "b.u", "results up to the failure are in"]);
    // A failing initialization ends as a run's failure does: the CSV has its header and no
    // rows, under its own name.
    assert_eq!(jacobi.csv, [["\"time\"", "\"a.y\"", "\"b.y\""]]);
    assert!(!dir.path().join("out.csv.partial").exists());
}

#[test]
fn a_scenario_naming_a_missing_instance_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (system, _) = chain(dir.path(), "fmi2");
    let events =
        scenario(dir.path(), r#"{"events": [{"time": 0.1, "model": "ghost", "variable": "u", "action": "override", "value": 1}]}"#);
    let run = harness(dir.path(), &[system.to_str().unwrap(), "--scenario", events.to_str().unwrap()]);
    expect_failure(&run, &["scenario.json", "event 1 (t = 0.1 s)", "instance \"ghost\" is not in the system (instances: g1, g2, g3)"]);
    let off_grid =
        scenario(dir.path(), r#"{"events": [{"time": 0.0005, "model": "g1", "variable": "u", "action": "override", "value": 1}]}"#);
    let run = harness(dir.path(), &[system.to_str().unwrap(), "--scenario", off_grid.to_str().unwrap()]);
    expect_failure(&run, &["not on the communication grid"]);
    // A fixed parameter cannot change once initialized: refused before the run, not by the FMU
    // at the event's tick. A tunable one (the gain k) changes there.
    let fixed =
        scenario(dir.path(), r#"{"events": [{"time": 0.1, "model": "g1", "variable": "fail_at_time", "action": "override", "value": 5}]}"#);
    let run = harness(dir.path(), &[system.to_str().unwrap(), "--scenario", fixed.to_str().unwrap()]);
    expect_failure(&run, &["event 1 (t = 0.1 s): g1.fail_at_time is a fixed parameter, which cannot change during a run"]);
    assert!(run.csv.len() <= 1, "no rows: {:?}", run.csv.get(1));
    let tunable = scenario(dir.path(), r#"{"events": [{"time": 0.1, "model": "g1", "variable": "k", "action": "override", "value": 3}]}"#);
    let run = harness(dir.path(), &[system.to_str().unwrap(), "--scenario", tunable.to_str().unwrap()]);
    assert!(run.ok, "{}", run.stderr);
    // g1.y = k u with u = 1: 2 through the event's row (its outputs were read at the step
    // before), 3 once the FMU has stepped with the new k.
    let y = run.column("g1.y");
    assert!(y[..=100].iter().all(|v| *v == 2.0) && y[101..].iter().all(|v| *v == 3.0), "{:?}", &y[95..105]);
}

#[test]
fn an_fmu_error_at_half_a_second_stops_the_run_and_keeps_the_results() {
    for (version, hook, what) in [("fmi2", "fail_at_time", "fail_at_time = 0.5 s reached"), ("fmi3", "panic_at_time", "the model panicked")]
    {
        let dir = tempfile::tempdir().unwrap();
        let gain = dist(version, "Gain");
        let gain = gain.to_str().unwrap();
        let system = ssd(
            dir.path(),
            new_system(dir.path())
                .component("source", gain, &params(&[("u", 1.0)]))
                .component("faulty", gain, &params(&[(hook, 0.5)]))
                .connect("source.y", "faulty.u"),
            1.0,
        );
        let run = harness(dir.path(), &[system.to_str().unwrap()]);
        expect_failure(&run, &["instance \"faulty\"", "DoStep returned Error at t = 0.5 s", what, "results up to the failure are in"]);
        // Rows for t = 0 .. 0.5 s were written before the failing step.
        assert_eq!(run.csv.len(), 502, "{}", run.stderr);
        assert_eq!(run.csv.last().unwrap()[0], "0.5");
    }
}

#[test]
fn inspect_lists_variables_and_capabilities_and_export_writes_an_ssp_that_runs_the_same() {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_harness")).args(["inspect", dist("fmi3", "TwoMass").to_str().unwrap()]).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    assert!(text.contains("TwoMass (FMI 3.0 co-simulation") && text.contains("canGetAndSetFMUstate=true"), "{text}");
    assert!(text.lines().any(|l| l.starts_with("K_nl") && l.contains("50")), "{text}");

    let (system, step) = chain(dir.path(), "fmi2");
    let ssp = dir.path().join("chain.ssp");
    let export = Command::new(env!("CARGO_BIN_EXE_harness"))
        .args(["export-ssp", system.to_str().unwrap(), ssp.to_str().unwrap(), "--allow-outside-sources"])
        .output()
        .unwrap();
    assert!(export.status.success(), "{}", String::from_utf8_lossy(&export.stderr));
    let a = harness(dir.path(), &[system.to_str().unwrap(), "--scenario", step.to_str().unwrap()]);
    let b = harness(dir.path(), &[ssp.to_str().unwrap(), "--scenario", step.to_str().unwrap()]);
    assert!(a.ok && b.ok, "{}{}", a.stderr, b.stderr);
    assert_eq!(a.csv, b.csv);
}

fn systems(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../systems").join(name)
}

#[test]
fn tune_moves_a_parameter_within_its_bounds_and_refuses_a_window_outside_the_run() {
    let system = systems("example2_ofsmc.ssd");
    let tune = |window: &[&str]| {
        let args = [system.to_str().unwrap(), "--param", "ofsmc.W_11=1.9:1:3", "--cost", "eq24", "--columns", "plant.q1"];
        let out = Command::new(env!("CARGO_BIN_EXE_harness"))
            .arg("tune")
            .args(args)
            .args(["--stop-time", "4", "--max-evaluations", "3", "--window"])
            .args(window)
            .output()
            .unwrap();
        (out.status.success(), String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned())
    };
    let (ok, stdout, stderr) = tune(&["2", "4"]);
    assert!(ok, "{stderr}");
    // A few Nelder-Mead runs ("about" the budget): the best point found, inside [1, 3], and
    // a cost no higher than the start's.
    let rerun = stdout.lines().find_map(|l| l.strip_prefix("rerun with: --set ofsmc.W_11=")).unwrap_or_else(|| panic!("{stdout}"));
    let tuned: f64 = rerun.trim().parse().unwrap();
    let costs = stdout.lines().find_map(|l| l.strip_prefix("cost: ")).unwrap_or_else(|| panic!("{stdout}"));
    let [start, end]: [f64; 2] =
        costs.split(" after ").next().unwrap().split(" -> ").map(|c| c.parse().unwrap()).collect::<Vec<_>>().try_into().unwrap();
    assert!((1.0..=3.0).contains(&tuned) && start > 0.0 && end <= start, "{stdout}");
    // t0 after tf integrated nothing (a cost of 0, "tuned"); past the stop, less than it said.
    for window in [["3", "1"], ["0", "20"], ["-1", "2"]] {
        let (ok, _, stderr) = tune(&window);
        assert!(!ok && stderr.contains("the cost window must be t0 < tf within the run, 0 to 4 s"), "{window:?}: {stderr}");
    }
}

#[test]
fn crosscheck_refuses_a_band_or_step_no_comparison_can_use_before_it_writes_a_report() {
    let dir = tempfile::tempdir().unwrap();
    let system = systems("example1_pd.ssd");
    for (args, message) in [
        (&["--rtol", "-1"][..], "the agreement band must be finite and not negative"),
        (&["--atol", "nan"][..], "the agreement band must be finite and not negative"),
        (&["--step-size", "-1"][..], "step size -1 s must be positive and finite"),
        // A count of rows: a negative one compared without any shift.
        (&["--max-shift=-5"][..], "invalid value '-5'"),
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_harness"))
            .current_dir(dir.path())
            .args(["crosscheck", system.to_str().unwrap(), "--tools", "harness", "--stop-time", "0.1"])
            .args(args)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && stderr.contains(message), "{args:?}: {stderr}");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0, "{args:?}: no report folder");
    }
}

#[test]
fn enumeration_items_are_named_in_scenarios_settings_and_inspect_and_numbers_stay_valid() {
    let dir = tempfile::tempdir().unwrap();
    let system = systems("fdi_hydraulic.ssd");
    let run_with = |value: &str, sets: &[&str]| {
        let events = scenario(
            dir.path(),
            &format!(
                r#"{{"events": [{{"time": 0.5, "model": "sensors", "variable": "fault_tach_2", "action": "override", "value": {value}}}]}}"#
            ),
        );
        let mut args = vec![
            system.to_str().unwrap(),
            "--algorithm",
            "gauss-seidel",
            "--stop-time",
            "0.8",
            "--observe",
            "sensors.tach_2,plant.theta_2",
        ];
        let events = events.to_str().unwrap().to_string();
        args.extend(["--scenario", &events]);
        for s in sets {
            args.extend(["--set", s]);
        }
        harness(dir.path(), &args)
    };
    let by_name = run_with("\"zero\"", &["reference.profile=cubic"]);
    let by_number = run_with("2", &["reference.profile=3"]);
    assert!(by_name.ok && by_number.ok, "{}{}", by_name.stderr, by_number.stderr);
    assert_eq!(by_name.csv, by_number.csv, "an item's name and its value are the same");
    assert!(by_name.column("sensors.tach_2")[501..].iter().all(|v| *v == 0.0), "the tachometer reads zero after the fault");
    let wrong = run_with("\"broken\"", &[]);
    expect_failure(&wrong, &["\"broken\" is not an item of SensorFault (0 none, 1 stuck, 2 zero, 3 bias_jump, 4 noise_increase)"]);
    let wrong_set = run_with("2", &["reference.profile=wobbly"]);
    expect_failure(&wrong_set, &["reference.profile", "\"wobbly\" is not an item of Profile"]);

    let out =
        Command::new(env!("CARGO_BIN_EXE_harness")).args(["inspect", dist("fmi3", "JointSensors").to_str().unwrap()]).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("enumeration SensorFault: 0 none, 1 stuck, 2 zero, 3 bias_jump, 4 noise_increase"), "{text}");
    assert!(
        text.lines().any(|l| l.starts_with("fault_tach_2") && l.contains("Enumeration(SensorFault)") && l.contains(" none ")),
        "{text}"
    );
}

#[test]
fn fmu_messages_go_to_the_log_with_the_instance_as_target() {
    let dir = tempfile::tempdir().unwrap();
    let gain = dist("fmi2", "Gain");
    let gain = gain.to_str().unwrap();
    let system = ssd(
        dir.path(),
        new_system(dir.path())
            .component("quiet", gain, &[])
            .component("faulty", gain, &params(&[("fail_at_time", 0.1)]))
            .connect("quiet.y", "faulty.u"),
        1.0,
    );
    let run = |filter: &str| {
        Command::new(env!("CARGO_BIN_EXE_harness"))
            .args(["--log", filter, "run", system.to_str().unwrap(), "--allow-outside-sources"])
            .output()
            .unwrap()
    };
    let shown = String::from_utf8_lossy(&run("fmu::faulty=error").stderr).into_owned();
    assert!(shown.lines().any(|l| l.starts_with("[faulty] Error (logStatusError): fmi2DoStep")), "{shown}");
    let hidden = String::from_utf8_lossy(&run("off").stderr).into_owned();
    assert!(!hidden.lines().any(|l| l.starts_with("[faulty]")), "{hidden}");
    assert!(
        hidden.contains("error: instance \"faulty\": fmi2DoStep returned Error at t = 0.1 s"),
        "the error itself is always reported: {hidden}"
    );
}

#[test]
fn every_writer_gives_the_same_csv_also_of_a_run_that_fails() {
    // `--writer`: the FDI example (95 columns, 4001 rows: twelve batches for the thread), and
    // a Gain pair whose second fails at 10 s (10 001 rows, past the first batch): each CSV is
    // byte for byte the one formatted in the stepping thread, and the failing run keeps every
    // row up to the failure.
    let dir = tempfile::tempdir().unwrap();
    let gain = dist("fmi2", "Gain");
    let failing = ssd(
        dir.path(),
        new_system(dir.path())
            .component("source", gain.to_str().unwrap(), &params(&[("u", 1.0)]))
            .component("faulty", gain.to_str().unwrap(), &params(&[("fail_at_time", 10.0)]))
            .connect("source.y", "faulty.u"),
        20.0,
    );
    let (fdi, tach) = (systems("fdi_ekf.ssd"), systems("tach2_dead.json"));
    for (args, rows, ok) in
        [(vec![fdi.to_str().unwrap(), "--scenario", tach.to_str().unwrap()], 4001, true), (vec![failing.to_str().unwrap()], 10_001, false)]
    {
        let texts: Vec<Vec<Vec<String>>> = ["inline", "thread", "auto"]
            .iter()
            .map(|writer| {
                let run = harness(dir.path(), &[&args[..], &["--writer", writer]].concat());
                assert_eq!(run.ok, ok, "{writer}: {}", run.stderr);
                assert_eq!(run.csv.len(), rows + 1, "{writer}: {}", run.stderr);
                run.csv
            })
            .collect();
        assert!(texts.iter().all(|t| *t == texts[0]), "{}: the writers' CSVs differ", args[0]);
    }
}
