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
//! - [`observer`]: what is recorded (CSV in the fmi-cross-check layout, memory) and [`plot`];
//! - [`output`]: where a result file is written, so that it never destroys anything;
//! - [`crosscheck`]: the FMI cross-check rules' files (reference options, input signals);
//! - [`tune`]: parameters by minimising a cost over repeated runs;
//! - [`campaign`]: many runs of one system over faults, times and seeds, into one table, and
//!   [`columnar`]: that table and the runs' traces as Parquet;
//! - [`units`]: unit definitions and the conversion a connection between two units makes.
//!
//! Messages go through the `log` facade: the FMUs' own messages with target `fmu::<instance>`
//! and the instance as a key-value field, the harness's with target `harness`.

pub mod campaign;
pub mod columnar;
pub mod crosscheck;
pub mod error;
pub mod execution;
pub mod loading;
pub mod manipulator;
pub mod observer;
pub mod output;
pub mod plot;
pub mod supervised;
pub mod system;
pub mod tune;
pub mod units;
pub mod wiring;

pub use error::{Error, Result};
