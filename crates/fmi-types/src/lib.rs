//! The C types and function signatures of the FMI 2.0 co-simulation API and of the FMI 3.0 API,
//! declared once. The exporter (`fmu-abi`) checks its symbols against them at compile time; the
//! importer (`harness`) and the C-ABI tests load symbols with them.

pub mod fmi2;
pub mod fmi3;

/// Status codes, the same numbers in FMI 2.0 (`fmi2Status`) and FMI 3.0 (`fmi3Status`).
pub mod status {
    use std::ffi::c_int;
    pub const OK: c_int = 0;
    pub const WARNING: c_int = 1;
    pub const DISCARD: c_int = 2;
    pub const ERROR: c_int = 3;
    pub const FATAL: c_int = 4;
    /// FMI 2.0 only (asynchronous steps).
    pub const PENDING: c_int = 5;

    /// The status's name as the standards spell it.
    pub fn name(status: c_int) -> &'static str {
        ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"].get(status as usize).copied().unwrap_or("unknown status")
    }
}
