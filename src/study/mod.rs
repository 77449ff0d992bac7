//! Studies (SPEC §4): a TOML file expands into a grid of runs, which are executed in parallel,
//! stored one by one as they finish, and collected into tables.
//!
//! [`file`] reads and validates the study file, [`plan`] expands it into runs with stable keys,
//! [`store`] keeps every finished run on disk atomically (resume), [`exec`] runs what is
//! missing, [`progress`] reports. The study layer knows scenes and parameters, never bonds.

pub mod collect;
pub mod exec;
pub mod file;
pub mod plan;
pub mod progress;
pub mod store;
pub mod suite;

pub use file::{StudyError, StudyFile};
pub use plan::{Plan, PlannedRun};
