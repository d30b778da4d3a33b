//! The studies built on the master: what a user does with many runs, one run's results or
//! another tool's. The core (loading, system, wiring, manipulator, execution, observer, output)
//! knows nothing of them.
//!
//! - [`campaign`]: many runs of one system over faults, times and seeds, into one table, and
//!   [`columnar`]: that table and the runs' traces as Parquet, [`journal`]: its rows as they
//!   come, for a killed campaign to resume;
//! - [`crosscheck`]: the FMI cross-check rules' files (reference options, input signals) and
//!   the comparison of results;
//! - [`tune`]: parameters by minimising a cost over repeated runs;
//! - [`plot`]: recorded columns as a PNG.

pub mod campaign;
pub mod columnar;
pub mod crosscheck;
pub mod journal;
pub mod plot;
pub mod tune;
