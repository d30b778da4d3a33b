//! The master algorithm: couples FMI 2.0 / 3.0 co-simulation FMUs of any exporter. Vendor-
//! neutral: nothing here knows the report's models.
//!
//! Its modules are the concepts a user names:
//! - [`loading`]: an FMU (unpack, read the description, load the binary) and its instances;
//! - [`system`]: what is connected to what: SSP 1.0 in and out, or a single FMU;
//! - [`wiring`]: the system resolved to value references and value slots;
//! - [`manipulator`]: intervention: fault injection at exact tick times (libcosim's JSON
//!   scenarios: override, bias, reset);
//! - [`execution`]: initialization and stepping on integer ticks, Jacobi or Gauss-Seidel,
//!   multi-rate;
//! - [`observer`]: what is recorded (CSV in the fmi-cross-check layout, memory);
//! - [`output`]: where a result file is written, so that it never destroys anything;
//! - [`supervised`]: a run's rows and FMI calls in memory shared with a supervising process;
//! - [`units`]: unit definitions and the conversion a connection between two units makes.
//!
//! On top of it, apart: the [`studies`] (campaigns and their Parquet tables, cross-checks,
//! tuning, plots), which the core never imports.
//!
//! Messages go through the `log` facade: the FMUs' own messages with target `fmu::<instance>`
//! and the instance as a key-value field, the harness's with target `harness`.

pub mod error;
pub mod execution;
pub mod loading;
pub mod manipulator;
pub mod observer;
pub mod output;
pub mod studies;
pub mod supervised;
pub mod system;
pub mod units;
pub mod wiring;

pub use error::{Error, Result};
