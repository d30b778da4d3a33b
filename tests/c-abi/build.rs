// The test logger is C, as in a real host: it formats FMI 2.0's variadic message with
// vsnprintf, so a message passed as the format (instead of through "%s") would show.
fn main() {
    cc::Build::new().file("logger.c").compile("test_logger");
    println!("cargo:rerun-if-changed=logger.c");
}
