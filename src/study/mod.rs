//! Studies (SPEC §4): a TOML file expands into a grid of runs, which are executed in parallel,
//! stored one by one as they finish, and read back in plan order.
//!
//! [`file`] reads and validates the study file ([`keys`] holds what study and suite files
//! share), [`plan`] expands it into runs with stable keys, [`exec`] runs what is missing and
//! stores every record at once (resume), [`records`] reads them back, [`suite`] does the same
//! for convergence and stability suites, [`progress`] reports. The study layer knows scenes,
//! parameters and records; it knows nothing of bonds, statistics, tables or figures.

pub mod exec;
pub mod file;
pub mod keys;
pub mod plan;
mod progress;
pub mod records;
mod shard;
pub mod suite;

pub use exec::{Executed, OnOutcome, run_plan};
pub use file::{OutputOptions, StudyFile};
pub use keys::StudyError;
pub use plan::{GridPoint, Plan, PlannedRun};
pub use records::records;
pub use shard::Shard;
