//! pdstudy: Monte-Carlo parameter studies of crack propagation and branching in heterogeneous
//! rock-like materials, on a 2D bond-based peridynamics solver.
//!
//! The crate reads top-down as a pipeline, and imports only go downward:
//!
//! - [`common`]: what several layers share (the lattice field, the atomic writer, the hash,
//!   the parameter value);
//! - [`model`] (material, lattice, bonds) → [`solver`] (forces, time integration, relaxation,
//!   energy, damage): the physics, which knows nothing of files;
//! - [`metrics`] (crack measures on damage fields) and [`stats`] (statistics on numbers):
//!   leaves that import nothing of the project but [`common`];
//! - [`figures`] (charts, nephograms, VTK) and [`table`] (typed tables and Parquet): the
//!   renderers, plain data in, files out;
//! - [`scene`]: a load case turned into a system, a driver and a stop rule;
//! - [`record`]: what one run produced, as stored;
//! - [`study`]: study and suite files, plans, execution, stored records read back;
//! - [`report`]: tables, findings, figures and reports from records;
//! - [`pipeline`]: the commands, the only module that joins study and report;
//! - [`bench`]: the force-loop benchmark of `pdstudy bench`.
//!
//! The `pdstudy` binary (`src/main.rs`, `src/cli/`) parses arguments and prints.

#![warn(missing_docs)]

pub mod bench;
pub mod common;
pub mod figures;
pub mod metrics;
pub mod model;
pub mod pipeline;
pub mod record;
mod report;
pub mod scene;
pub mod solver;
pub mod stats;
pub mod study;
pub mod table;
