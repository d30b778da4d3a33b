//! `harness run --output` never destroys anything: a device node is written to, not replaced;
//! an input of the run, a folder, a FIFO or a symbolic link is refused by name; a link left at
//! the `.partial` name is removed, not followed; a second writer of one output is refused while
//! the first holds it. Every target is made by the test in its own folder (the device nodes by
//! `mknod` there), never a system path.

use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn dist(version: &str, model: &str) -> PathBuf {
    let root = std::env::var_os("FMU_DIST").map(PathBuf::from).unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../dist"));
    let path = root.join(version).join(format!("{model}.fmu"));
    assert!(path.exists(), "{} is missing: run `make fmus`", path.display());
    path.canonicalize().unwrap()
}

/// TwoMass for 0.1 s, its results to `output`, with `extra` arguments.
fn run(output: &Path, extra: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_harness"))
        .arg("run")
        .arg(dist("fmi2", "TwoMass"))
        .args(["--stop-time", "0.1", "--quiet", "--output"])
        .arg(output)
        .args(extra)
        .output()
        .unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// A character device node `major:minor` at `path`, or `None` where this process may not make
/// one (not root).
fn device(path: &Path, major: u32, minor: u32) -> Option<()> {
    let c = CString::new(path.to_str().unwrap()).unwrap();
    // SAFETY: mknod on a NUL-terminated path inside the test's own temporary folder.
    let made = unsafe { libc::mknod(c.as_ptr(), libc::S_IFCHR | 0o666, libc::makedev(major, minor)) };
    (made == 0).then_some(())
}

fn is_char_device(path: &Path) -> bool {
    use std::os::unix::fs::FileTypeExt;
    std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_char_device())
}

#[test]
fn a_device_node_is_written_to_and_stays_a_device() {
    let dir = tempfile::tempdir().unwrap();
    let (null, full) = (dir.path().join("null"), dir.path().join("full"));
    if device(&null, 1, 3).is_none() || device(&full, 1, 7).is_none() {
        eprintln!("skipped: mknod needs root");
        return;
    }
    let out = run(&null, &[]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(is_char_device(&null), "the null device was replaced");
    // /dev/full fails the first write: loudly, and it stays a device too.
    let out = run(&full, &[]);
    assert!(!out.status.success());
    assert!(stderr(&out).contains("No space left on device"), "{}", stderr(&out));
    assert!(is_char_device(&full), "the full device was replaced");
    assert!(!dir.path().join("null.partial").exists() && !dir.path().join(".null.lock").exists());
}

#[test]
fn an_input_of_the_run_is_refused_as_the_output_and_left_as_it_was() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    std::fs::write(&input, "\"time\",\"F\"\n0,0\n1,1\n").unwrap();
    let options = dir.path().join("r.opt");
    std::fs::write(&options, "StartTime, 0\nStopTime, 0.1\nStepSize, 0.001\nRelTol, 1e-6\n").unwrap();
    let scenario = dir.path().join("s.json");
    std::fs::write(&scenario, r#"{"events": [{"time": 0.05, "model": "TwoMass", "variable": "F", "action": "override", "value": 1}]}"#)
        .unwrap();
    for (target, flag) in [(&input, "--input"), (&options, "--ref-opt"), (&scenario, "--scenario")] {
        let before = std::fs::read(target).unwrap();
        let out = run(target, &[flag, target.to_str().unwrap()]);
        assert!(!out.status.success(), "{flag}");
        let message = stderr(&out);
        assert!(message.contains("is the same file as the run's input"), "{flag}: {message}");
        assert_eq!(std::fs::read(target).unwrap(), before, "{flag}: the input changed");
    }
    // The FMU itself, through a link to it.
    let link = dir.path().join("fmu-link.csv");
    std::os::unix::fs::symlink(dist("fmi2", "TwoMass"), &link).unwrap();
    let out = run(&link, &["--force"]);
    assert!(stderr(&out).contains("is the same file as the run's input"), "{}", stderr(&out));
}

#[test]
fn a_folder_a_fifo_or_a_link_is_refused_and_a_link_at_the_partial_name_is_not_followed() {
    let dir = tempfile::tempdir().unwrap();
    let out = run(dir.path(), &[]);
    assert!(stderr(&out).contains("is a folder"), "{}", stderr(&out));
    let fifo = dir.path().join("fifo.csv");
    let c = CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: mkfifo on a NUL-terminated path inside the test's own folder.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    let out = run(&fifo, &[]);
    assert!(stderr(&out).contains("is a FIFO"), "{}", stderr(&out));

    let precious = dir.path().join("system.ssd");
    std::fs::write(&precious, "<ssd/>").unwrap();
    let link = dir.path().join("link.csv");
    std::os::unix::fs::symlink(&precious, &link).unwrap();
    let out = run(&link, &[]);
    assert!(stderr(&out).contains("is a symbolic link"), "{}", stderr(&out));
    // A link planted at `<output>.partial`: removed, and the file it points to untouched.
    std::os::unix::fs::symlink(&precious, dir.path().join("o.csv.partial")).unwrap();
    let out = run(&dir.path().join("o.csv"), &[]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(std::fs::read_to_string(&precious).unwrap(), "<ssd/>");
    assert!(std::fs::read_to_string(dir.path().join("o.csv")).unwrap().starts_with("\"time\""));
}

#[test]
fn a_second_writer_of_one_output_is_refused_while_the_first_holds_it() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("same.csv");
    // The first writer: this process, holding the output as a run does.
    let first = harness::output::Output::create(&target, Default::default()).unwrap();
    let out = run(&target, &[]);
    assert!(!out.status.success());
    assert!(stderr(&out).contains("another process is writing it"), "{}", stderr(&out));
    assert!(!target.exists(), "the second writer wrote");
    drop(first);
    let out = run(&target, &[]);
    assert!(out.status.success(), "once the first has let go: {}", stderr(&out));
}

#[test]
fn a_plot_is_written_beside_and_renamed_and_never_onto_an_input() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("p.png");
    let out = run(&dir.path().join("o.csv"), &["--plot", png.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    assert!(left.iter().all(|n| n == "p.png" || n == "o.csv"), "{left:?}");
    let input = dir.path().join("in.csv");
    std::fs::write(&input, "\"time\",\"F\"\n0,0\n1,1\n").unwrap();
    let out = run(&dir.path().join("o2.csv"), &["--input", input.to_str().unwrap(), "--plot", input.to_str().unwrap()]);
    assert!(stderr(&out).contains("is the same file as the run's input"), "{}", stderr(&out));
    assert_eq!(std::fs::read_to_string(&input).unwrap(), "\"time\",\"F\"\n0,0\n1,1\n");
}

#[test]
fn a_cross_check_report_is_written_whole_and_never_through_a_link_or_onto_its_fmu() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = dir.path().join("TwoMass.fmu");
    std::fs::copy(dist("fmi2", "TwoMass"), &fmu).unwrap();
    let crosscheck = |report: &Path| {
        Command::new(env!("CARGO_BIN_EXE_harness"))
            .arg("crosscheck")
            .arg(&fmu)
            .args(["--stop-time", "0.05", "--tools", "harness", "--report"])
            .arg(report)
            .output()
            .unwrap()
    };
    // A clean folder: the report's pages, and nothing half-written beside them.
    let report = dir.path().join("report");
    let out = crosscheck(&report);
    assert!(out.status.success(), "{}", stderr(&out));
    let mut left: Vec<String> = std::fs::read_dir(&report).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    left.sort();
    assert_eq!(left, ["crosscheck_peers.py", "report.html", "report.json", "report.md"], "{left:?}");
    // A page that is a link to something precious: refused, and what it points to kept.
    let precious = dir.path().join("precious.txt");
    std::fs::write(&precious, "keep").unwrap();
    std::fs::remove_file(report.join("report.md")).unwrap();
    std::os::unix::fs::symlink(&precious, report.join("report.md")).unwrap();
    let out = crosscheck(&report);
    assert!(!out.status.success() && stderr(&out).contains("report.md") && stderr(&out).contains("symbolic link"), "{}", stderr(&out));
    assert_eq!(std::fs::read_to_string(&precious).unwrap(), "keep");
    // A page that is the FMU under test (a hard link): refused naming both.
    std::fs::remove_file(report.join("report.md")).unwrap();
    std::fs::remove_file(report.join("report.json")).unwrap();
    std::fs::hard_link(&fmu, report.join("report.json")).unwrap();
    let before = std::fs::read(&fmu).unwrap();
    let out = crosscheck(&report);
    assert!(stderr(&out).contains("is the same file as the run's input"), "{}", stderr(&out));
    assert_eq!(std::fs::read(&fmu).unwrap(), before, "the FMU is as it was");
}
