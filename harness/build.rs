fn main() {
    cc::Build::new().file("src/loading/fmi2_logger.c").compile("harness_fmi2_logger");
    println!("cargo:rerun-if-changed=src/loading/fmi2_logger.c");
}
