//! Hostile archives and systems, bad settings, signals and an FMU that calls exit(): each is
//! refused (or stopped) with a message naming the cause, nothing outside the run's temporary
//! directory is touched, no temporary directory is left, and rows already written are kept.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use zip::write::SimpleFileOptions;

fn dist(version: &str, model: &str) -> PathBuf {
    let root = std::env::var_os("FMU_DIST").map(PathBuf::from).unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../dist"));
    root.join(version).join(format!("{model}.fmu")).canonicalize().expect("run `make fmus` first")
}

/// A test's own folder and temporary directory (TMPDIR), so that what a run leaves is seen.
struct Sandbox {
    dir: tempfile::TempDir,
}

impl Sandbox {
    fn new() -> Sandbox {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("tmp")).unwrap();
        Sandbox { dir }
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    fn command(&self, args: &[&str]) -> Command {
        let mut c = Command::new(env!("CARGO_BIN_EXE_harness"));
        c.args(args).env("TMPDIR", self.path("tmp")).current_dir(self.dir.path());
        c
    }

    fn run(&self, args: &[&str]) -> Output {
        self.command(args).output().unwrap()
    }

    /// The run failed with every one of `messages` on stderr, and left no temporary directory.
    fn refused(&self, out: &Output, messages: &[&str]) {
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "should fail: {stderr}");
        for m in messages {
            assert!(stderr.contains(m), "stderr lacks {m:?}:\n{stderr}");
        }
        self.clean();
    }

    fn clean(&self) {
        let left: Vec<_> = std::fs::read_dir(self.path("tmp")).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert!(left.is_empty(), "temporary directories left: {left:?}");
    }
}

/// An FMU archive with the entries of `fmu`, edited: `edit(name, data)` returns the new data or
/// None to drop the entry; `extra` adds entries after the others.
fn rebuilt(
    out: &Path,
    fmu: &Path,
    edit: impl Fn(&str, Vec<u8>) -> Option<Vec<u8>>,
    extra: impl FnOnce(&mut zip::ZipWriter<std::fs::File>),
) {
    let mut source = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let mut zip = zip::ZipWriter::new(std::fs::File::create(out).unwrap());
    for i in 0..source.len() {
        let mut entry = source.by_index(i).unwrap();
        if entry.is_dir() {
            continue;
        }
        let name = entry.name().to_string();
        let mut data = Vec::new();
        entry.read_to_end(&mut data).unwrap();
        if let Some(data) = edit(&name, data) {
            zip.start_file(name, SimpleFileOptions::default().unix_permissions(0o755)).unwrap();
            zip.write_all(&data).unwrap();
        }
    }
    extra(&mut zip);
    zip.finish().unwrap();
}

fn gain_with(
    sandbox: &Sandbox,
    name: &str,
    edit: impl Fn(&str, Vec<u8>) -> Option<Vec<u8>>,
    extra: impl FnOnce(&mut zip::ZipWriter<std::fs::File>),
) -> PathBuf {
    let out = sandbox.path(name);
    rebuilt(&out, &dist("fmi2", "Gain"), edit, extra);
    out
}

fn description(edit: impl Fn(&str) -> String) -> impl Fn(&str, Vec<u8>) -> Option<Vec<u8>> {
    move |name, data| Some(if name == "modelDescription.xml" { edit(&String::from_utf8(data).unwrap()).into_bytes() } else { data })
}

#[test]
fn a_model_identifier_that_is_a_path_is_refused() {
    let s = Sandbox::new();
    for (i, evil) in ["/tmp/x/Evil", "../../../x/Evil"].iter().enumerate() {
        let fmu = gain_with(
            &s,
            &format!("evil{i}.fmu"),
            description(|xml| xml.replace("modelIdentifier=\"Gain\"", &format!("modelIdentifier=\"{evil}\""))),
            |_| {},
        );
        let out = s.run(&["run", fmu.to_str().unwrap(), "--stop-time", "0.01"]);
        s.refused(&out, &["is not a C identifier"]);
    }
}

#[test]
fn symbolic_links_and_paths_leaving_the_archive_are_refused() {
    let s = Sandbox::new();
    type Extra = Box<dyn FnOnce(&mut zip::ZipWriter<std::fs::File>)>;
    let cases: Vec<(&str, Extra, &str)> = vec![
        (
            "link.fmu",
            Box::new(|z| z.add_symlink("resources/passwd", "/etc/passwd", SimpleFileOptions::default()).unwrap()),
            "is a symbolic link",
        ),
        (
            "escape.fmu",
            Box::new(|z| {
                z.start_file("resources/../../../escaped.txt", SimpleFileOptions::default()).unwrap();
                z.write_all(b"x").unwrap();
            }),
            "leaves the archive's folder",
        ),
    ];
    for (name, extra, message) in cases {
        let fmu = gain_with(&s, name, |_, d| Some(d), extra);
        let out = s.run(&["run", fmu.to_str().unwrap(), "--stop-time", "0.01"]);
        s.refused(&out, &[message]);
    }
    assert!(!s.path("escaped.txt").exists() && !s.dir.path().parent().unwrap().join("escaped.txt").exists());
    // A symbolic modelDescription.xml (to /dev/zero, say) is refused before it is read.
    let fmu = gain_with(
        &s,
        "zero.fmu",
        |name, d| (name != "modelDescription.xml").then_some(d),
        |z| z.add_symlink("modelDescription.xml", "/dev/zero", SimpleFileOptions::default()).unwrap(),
    );
    for command in ["run", "inspect"] {
        let out = s.run(&[command, fmu.to_str().unwrap()]);
        s.refused(&out, &["modelDescription.xml\" is a symbolic link"]);
    }
}

#[test]
fn an_archive_that_unpacks_past_the_limit_is_refused() {
    let s = Sandbox::new();
    // 20 MB of zeros deflate to about 20 kB: a small bomb, and a limit of 1 MB.
    let fmu = gain_with(
        &s,
        "bomb.fmu",
        |_, d| Some(d),
        |z| {
            z.start_file("resources/zeros.bin", SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated)).unwrap();
            z.write_all(&vec![0u8; 20 << 20]).unwrap();
        },
    );
    assert!(std::fs::metadata(&fmu).unwrap().len() < 2 << 20);
    let out = s.run(&["run", fmu.to_str().unwrap(), "--stop-time", "0.01", "--max-unpacked-size", "1000000"]);
    // Its entries declare their sizes, so nothing is written before it is refused.
    s.refused(&out, &["more than the limit of 1000000", "resources/zeros.bin", "--max-unpacked-size"]);
}

#[test]
fn sources_outside_the_systems_folder_are_refused_unless_allowed() {
    let s = Sandbox::new();
    std::fs::create_dir(s.path("systems")).unwrap();
    for source in [dist("fmi2", "Gain").display().to_string(), "../../../../../../../../../tmp/x.fmu".to_string()] {
        let ssd = s.path("systems/s.ssd");
        std::fs::write(
            &ssd,
            format!(
                "<ssd:SystemStructureDescription xmlns:ssd=\"x\" version=\"1.0\" name=\"s\"><ssd:System name=\"s\"><ssd:Elements>\n<ssd:Component name=\"g\" source=\"{source}\"/>\n</ssd:Elements></ssd:System></ssd:SystemStructureDescription>"
            ),
        )
        .unwrap();
        let out = s.run(&["run", ssd.to_str().unwrap(), "--stop-time", "0.01"]);
        s.refused(&out, &["s.ssd:2", "outside the system's folder", "--allow-outside-sources"]);
    }
    let out = s.run(&["run", s.path("systems/s.ssd").to_str().unwrap(), "--stop-time", "0.01", "--allow-outside-sources"]);
    s.refused(&out, &["/tmp/x.fmu"]); // allowed, then simply not there
}

/// A C shared library whose constructor writes a marker file: an FMU binary that runs code when
/// it is loaded.
fn constructor_fmu(s: &Sandbox) -> (PathBuf, PathBuf) {
    let marker = s.path("constructor-ran");
    let c = s.path("ctor.c");
    std::fs::write(&c, format!("#include <stdio.h>\n__attribute__((constructor)) static void ran(void) {{ FILE *f = fopen(\"{}\", \"w\"); if (f) fclose(f); }}\n", marker.display()))
        .unwrap();
    let so = s.path("Gain.so");
    let status = Command::new("cc").args(["-shared", "-fPIC", "-o", so.to_str().unwrap(), c.to_str().unwrap()]).status().unwrap();
    assert!(status.success());
    let binary = std::fs::read(&so).unwrap();
    let fmu = gain_with(s, "ctor.fmu", move |name, d| Some(if name.ends_with(".so") { binary.clone() } else { d }), |_| {});
    (fmu, marker)
}

#[test]
fn inspect_and_export_read_only_the_description_and_never_load_the_binary() {
    let s = Sandbox::new();
    let (fmu, marker) = constructor_fmu(&s);
    let out = s.run(&["inspect", fmu.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = s.run(&["export-ssp", fmu.to_str().unwrap(), s.path("x.ssp").to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(!marker.exists(), "inspect or export-ssp ran the library's constructor");
    // Running it does load it (the marker is a real witness), and fails: it is no FMU.
    let out = s.run(&["run", fmu.to_str().unwrap(), "--stop-time", "0.01"]);
    s.refused(&out, &["does not export fmi2Instantiate"]);
    assert!(marker.exists());
}

#[test]
fn a_binary_for_another_machine_is_named() {
    let s = Sandbox::new();
    let fmu = gain_with(
        &s,
        "arm.fmu",
        |name, mut d| {
            if name.ends_with(".so") {
                d[18..20].copy_from_slice(&0xb7u16.to_le_bytes()); // e_machine = AArch64
            }
            Some(d)
        },
        |_| {},
    );
    let out = s.run(&["run", fmu.to_str().unwrap(), "--stop-time", "0.01"]);
    s.refused(&out, &["cannot be loaded here", "AArch64"]);
}

#[test]
fn a_damaged_archive_a_directory_and_a_fifo_say_what_they_are() {
    let s = Sandbox::new();
    // Flip bytes inside the deflated binary: the checksum no longer matches.
    let mut bytes = std::fs::read(dist("fmi2", "Gain")).unwrap();
    let middle = bytes.len() / 2;
    for b in &mut bytes[middle..middle + 64] {
        *b ^= 0x5a;
    }
    std::fs::write(s.path("crc.fmu"), bytes).unwrap();
    let out = s.run(&["run", s.path("crc.fmu").to_str().unwrap(), "--stop-time", "0.01"]);
    let stderr = String::from_utf8_lossy(&out.stderr).to_lowercase();
    assert!(!out.status.success() && (stderr.contains("checksum") || stderr.contains("corrupt") || stderr.contains("invalid")), "{stderr}");
    s.clean();
    std::fs::create_dir(s.path("dir.fmu")).unwrap();
    let out = s.run(&["run", s.path("dir.fmu").to_str().unwrap()]);
    s.refused(&out, &["is a directory, not an archive"]);
    assert!(Command::new("mkfifo").arg(s.path("pipe.ssd")).status().unwrap().success());
    let out = s.run(&["run", s.path("pipe.ssd").to_str().unwrap()]);
    s.refused(&out, &["is not a regular file"]);
}

#[test]
fn an_output_equal_to_an_input_is_refused_and_the_input_survives() {
    let s = Sandbox::new();
    let fmu = s.path("Gain.fmu");
    std::fs::copy(dist("fmi2", "Gain"), &fmu).unwrap();
    let before = std::fs::read(&fmu).unwrap();
    let out = s.run(&["run", fmu.to_str().unwrap(), "--output", fmu.to_str().unwrap()]);
    s.refused(&out, &["is the same file as the run's input", "refusing to overwrite it"]);
    assert_eq!(std::fs::read(&fmu).unwrap(), before);
}

#[test]
fn bad_settings_get_clear_messages() {
    let s = Sandbox::new();
    let gain = dist("fmi2", "Gain");
    let g = gain.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--stop-time", "1e8"], "more than the limit of 100000000"),
        (vec!["--rate", "ghost=2"], "rate for \"ghost\": no such instance"),
        (vec!["--set", "Gain.nope=1"], "parameter Gain.nope: Gain has no variable \"nope\""),
        (vec!["--set", "Gain.k=abc"], "parameter Gain.k: \"abc\" is not a number (k is Real)"),
    ];
    for (extra, message) in cases {
        let mut args = vec!["run", g];
        args.extend(extra);
        s.refused(&s.run(&args), &[message]);
    }
    std::fs::write(s.path("late.json"), r#"{"events": [{"time": 5, "model": "Gain", "variable": "u", "action": "override", "value": 1}]}"#)
        .unwrap();
    s.refused(
        &s.run(&["run", g, "--stop-time", "1", "--scenario", s.path("late.json").to_str().unwrap()]),
        &["after the stop time", "never happen"],
    );
    // A run without --output says that nothing is written.
    let out = s.run(&["run", g, "--stop-time", "0.01"]);
    assert!(
        out.status.success() && String::from_utf8_lossy(&out.stderr).contains("no --output"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn an_integer_out_of_range_is_an_error_not_a_clamp() {
    let s = Sandbox::new();
    // JointSensors' seed is an Int32 parameter.
    let out = s.run(&["run", dist("fmi2", "JointSensors").to_str().unwrap(), "--stop-time", "0.01", "--set", "JointSensors.seed=1e20"]);
    s.refused(&out, &["parameter JointSensors.seed", "100000000000000000000 is outside the Int32 range"]);
}

#[test]
fn duplicate_variable_names_are_refused() {
    let s = Sandbox::new();
    let fmu = gain_with(&s, "dup.fmu", description(|xml| xml.replacen("name=\"y\"", "name=\"u\"", 1)), |_| {});
    s.refused(&s.run(&["run", fmu.to_str().unwrap()]), &["variable name \"u\" is used twice"]);
}

#[test]
fn inspect_into_a_closed_pipe_ends_quietly() {
    let s = Sandbox::new();
    let mut child =
        s.command(&["inspect", dist("fmi2", "EkfFdi").to_str().unwrap()]).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    drop(child.stdout.take()); // `| head -0`
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && !stderr.contains("panicked"), "{stderr}");
}

/// A long run (10^8 steps allowed) of a Gain chain writing every 100th row.
fn long_run(s: &Sandbox, extra: &[&str]) -> std::process::Child {
    let gain = dist("fmi2", "Gain");
    let mut args = vec!["run", gain.to_str().unwrap(), "--stop-time", "50000", "--output-every", "100", "--output", "out.csv", "--quiet"];
    args.extend(extra);
    s.command(&args).stderr(Stdio::piped()).spawn().unwrap()
}

/// Every row of a CSV has the header's number of fields and its times are the grid's.
fn complete_rows(path: &Path) -> usize {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let fields = lines.next().unwrap().split(',').count();
    let mut rows = 0;
    for (k, line) in lines.enumerate() {
        assert_eq!(line.split(',').count(), fields, "row {k}: {line}");
        let t: f64 = line.split(',').next().unwrap().parse().unwrap();
        assert!((t - k as f64 * 0.1).abs() < 1e-6, "row {k} at t = {t}");
        rows += 1;
    }
    assert!(text.ends_with('\n'));
    rows
}

#[test]
fn a_signal_stops_the_run_at_a_step_keeping_complete_rows_and_no_temporary_files() {
    for (signal, code) in [(libc_signal::SIGINT, 130), (libc_signal::SIGTERM, 143), (libc_signal::SIGHUP, 129)] {
        let s = Sandbox::new();
        let mut child = long_run(&s, &[]);
        std::thread::sleep(std::time::Duration::from_millis(700));
        assert!(Command::new("kill").args([format!("-{signal}"), child.id().to_string()]).status().unwrap().success());
        let status = child.wait().unwrap();
        let mut stderr = String::new();
        child.stderr.take().unwrap().read_to_string(&mut stderr).unwrap();
        assert_eq!(status.code(), Some(code), "signal {signal}: {stderr}");
        assert!(stderr.contains(&format!("stopped by signal {signal}")), "{stderr}");
        assert!(complete_rows(&s.path("out.csv")) > 10, "rows were written before the signal");
        assert!(!s.path("out.csv.partial").exists());
        s.clean();
    }
}

/// The signal numbers on Linux (no libc dependency in the tests).
mod libc_signal {
    pub const SIGHUP: i32 = 1;
    pub const SIGINT: i32 = 2;
    pub const SIGTERM: i32 = 15;
}

#[test]
fn progress_lines_show_simulation_time_and_rate_when_stderr_is_not_a_terminal() {
    let s = Sandbox::new();
    let gain = dist("fmi2", "Gain");
    let out = s.run(&[
        "run",
        gain.to_str().unwrap(),
        "--stop-time",
        "3000",
        "--output-every",
        "1000",
        "--output",
        "out.csv",
        "--quiet",
        "--progress-every",
        "0.02",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let lines: Vec<&str> =
        stderr.lines().filter(|l| l.contains("x real time") && l.contains("t = ") && l.contains("of 3000.000 s")).collect();
    assert!(!lines.is_empty(), "{stderr}");
}

#[test]
fn an_fmu_calling_exit_is_reported_with_a_failing_exit_code() {
    let s = Sandbox::new();
    let gain = dist("fmi2", "Gain");
    let run = ["run", gain.to_str().unwrap(), "--stop-time", "2", "--set", "Gain.exit_at_time=0.5", "--output"];
    // Supervised (the default): the supervisor names the instance and the call, and every row
    // up to the step's start (t = 0, 0.001 .. 0.5: 501) is in the named file.
    let out = s.run(&[&run[..], &["out.csv"]].concat());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(70), "{stderr}");
    assert!(stderr.contains("instance \"Gain\" died (exit code 0) in fmi2DoStep at t = 0.5 s"), "{stderr}");
    assert!(stderr.contains("the 501 rows before it are in out.csv;"), "{stderr}");
    let text = std::fs::read_to_string(s.path("out.csv")).unwrap();
    assert_eq!(text.lines().count(), 1 + 501);
    assert!(text.lines().last().unwrap().starts_with("0.5,"), "{text}");
    assert!(!s.path("out.csv.partial").exists());
    // In one process, its atexit handler says what it can: the step's time and the file so far.
    let out = s.run(&[&run[..], &["alone.csv", "--no-supervisor"]].concat());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(70), "{stderr}");
    assert!(stderr.contains("an FMU ended the process with exit() during the step from t = 0.5 s"), "{stderr}");
    assert!(stderr.contains("alone.csv.partial"), "{stderr}");
}

#[test]
fn a_killed_run_keeps_its_rows_in_the_partial_file() {
    let s = Sandbox::new();
    let mut child = long_run(&s, &[]);
    std::thread::sleep(std::time::Duration::from_millis(900));
    child.kill().unwrap(); // SIGKILL: nothing of ours runs
    child.wait().unwrap();
    // Flushed at least every 100 ms: more than half a second of rows is on disk.
    let text = std::fs::read_to_string(s.path("out.csv.partial")).unwrap();
    assert!(text.lines().count() > 100, "{} lines", text.lines().count());
}

#[test]
fn ten_thousand_components_load_and_order() {
    let s = Sandbox::new();
    std::fs::copy(dist("fmi2", "Gain"), s.path("Gain.fmu")).unwrap();
    let n = 10_000;
    let mut text = String::from(
        "<ssd:SystemStructureDescription xmlns:ssd=\"x\" version=\"1.0\" name=\"chain\"><ssd:System name=\"chain\"><ssd:Elements>\n",
    );
    // Listed in reverse, so that the order is the ordering's work, not the file's.
    for i in (1..=n).rev() {
        text.push_str(&format!("<ssd:Component name=\"g{i}\" source=\"Gain.fmu\"/>\n"));
    }
    text.push_str("</ssd:Elements><ssd:Connections>\n");
    for i in 1..n {
        text.push_str(&format!(
            "<ssd:Connection startElement=\"g{i}\" startConnector=\"y\" endElement=\"g{}\" endConnector=\"u\"/>\n",
            i + 1
        ));
    }
    text.push_str("</ssd:Connections></ssd:System></ssd:SystemStructureDescription>\n");
    std::fs::write(s.path("chain.ssd"), text).unwrap();
    let out = s.run(&[
        "run",
        s.path("chain.ssd").to_str().unwrap(),
        "--algorithm",
        "gauss-seidel",
        "--stop-time",
        "0.002",
        "--set",
        "g1.u=1",
        "--observe",
        &format!("g{n}.y"),
        "--output",
        "out.csv",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // Gauss-Seidel in chain order carries g1.u = 1 through all 10 000 gains within one step.
    let csv = std::fs::read_to_string(s.path("out.csv")).unwrap();
    assert!(csv.lines().nth(2).unwrap().ends_with(",1.0"), "{csv}");
}
