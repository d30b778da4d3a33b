//! Nothing to see: this crate exists for its Cargo.toml, which turns on in the default build
//! the features that `cargo build --workspace` adds, so that both build the shared crates once.
