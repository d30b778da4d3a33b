//! `harness-worker`: started by the harness for each isolated component (`--isolate`, or the
//! SSD annotation `isolate="true"`), never by hand. Everything is in
//! `harness::loading::worker`.

fn main() {
    std::process::exit(harness::loading::worker::main());
}
