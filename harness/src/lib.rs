//! The master algorithm: couples FMI 2.0 / 3.0 co-simulation FMUs of any exporter.
//!
//! Its modules are the concepts a user names:
//! - [`fmu`]: load an FMU (unpack, read the description, load the binary) and call instances;
//! - [`system`]: what is connected to what: SSP 1.0 in and out, or a single FMU;
//! - [`algorithm`]: initialization and stepping on integer ticks, Jacobi or Gauss-Seidel,
//!   multi-rate;
//! - [`scenario`]: fault injection at exact tick times (libcosim's JSON: override, bias, reset);
//! - [`observer`]: what is recorded (CSV in the fmi-cross-check layout, memory) and [`plot`];
//! - [`tune`]: controller parameters by minimising a cost over repeated runs (EQ 22, EQ 24).

pub mod algorithm;
pub mod description;
pub mod fmu;
pub mod observer;
pub mod plot;
pub mod scenario;
pub mod system;
pub mod tune;
mod xml;

use std::path::PathBuf;

/// Everything that can go wrong, each naming what and where.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("{}: {message}", path.display())]
    Load { path: PathBuf, message: String },
    #[error("{file}: modelDescription.xml: {message}")]
    Description { file: String, message: String },
    #[error("{file}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    System { file: String, line: Option<usize>, message: String },
    #[error("{file}: {message}")]
    Scenario { file: String, message: String },
    #[error("instance \"{instance}\": {function} returned {status}{}{}",
        time.map(|t| format!(" at t = {t} s")).unwrap_or_default(),
        if log.is_empty() { String::new() } else { format!("; its log:\n  {}", log.join("\n  ")) })]
    Fmu { instance: String, function: String, status: String, time: Option<f64>, log: Vec<String> },
    #[error("{0}")]
    Config(String),
    #[error(transparent)]
    Io(#[from] std::io::Error),
}

impl Error {
    /// The same error, stamped with the simulation time it happened at.
    pub fn at(self, t: f64) -> Error {
        match self {
            Error::Fmu { instance, function, status, time: None, log } => Error::Fmu { instance, function, status, time: Some(t), log },
            Error::Config(m) => Error::Config(format!("at t = {t} s: {m}")),
            other => other,
        }
    }
}

pub type Result<T> = std::result::Result<T, Error>;
