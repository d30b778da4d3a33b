//! Use after free, under valgrind (Debian's package; `make test` installs it when missing): the
//! live-instance registry refuses calls on freed handles without reading freed memory, so
//! valgrind reports no invalid read and the program exits 0.

#[test]
fn calls_on_freed_instances_read_no_freed_memory() {
    let out = std::process::Command::new("valgrind")
        .args(["--error-exitcode=99", "--leak-check=no", "-q", env!("CARGO_BIN_EXE_use_after_free")])
        .output()
        .expect("valgrind must be installed (make test installs it)");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "valgrind: {stderr}");
    assert!(!stderr.contains("Invalid read"), "{stderr}");
}
