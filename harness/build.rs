fn main() {
    cc::Build::new().file("src/loading/fmi2_logger.c").compile("harness_fmi2_logger");
    println!("cargo:rerun-if-changed=src/loading/fmi2_logger.c");
    // The commit a campaign's provenance names (none outside a git checkout).
    if let Ok(out) = std::process::Command::new("git").args(["rev-parse", "HEAD"]).output() {
        if out.status.success() {
            println!("cargo:rustc-env=HARNESS_COMMIT={}", String::from_utf8_lossy(&out.stdout).trim());
            for watched in ["../.git/HEAD", "../.git/refs/heads"] {
                if std::path::Path::new(watched).exists() {
                    println!("cargo:rerun-if-changed={watched}");
                }
            }
        }
    }
}
