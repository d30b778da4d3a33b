//! Loading FMI 2.0 and 3.0 co-simulation FMUs of any exporter.
//!
//! An [`Fmu`] is an archive unpacked into a private temporary directory (removed when the last
//! instance is gone), its parsed description and its loaded binary. An [`Instance`] is one
//! instantiation of it. [`read_description`] reads only the XML, loading no binary.

pub mod archive;
pub mod calls;
mod channel;
pub mod description;
mod fmu;
mod instance;
mod isolated;
mod local;
mod protocol;
mod values;
pub mod worker;

pub use description::{Causality, ModelInfo, VarInfo, VarType, Variability};
pub use fmu::{read_description, Fmu};
pub use instance::{Instance, SavedState, StepEnd, Value};
pub use isolated::{Isolation, WorkerPool};
