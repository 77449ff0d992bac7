//! pdstudy: Monte-Carlo parameter studies of crack propagation and branching in heterogeneous
//! rock-like materials, on a 2D bond-based peridynamics solver.
//!
//! The crate reads top-down as a pipeline: [`model`] (material, lattice, bonds) → [`solver`]
//! (forces, time integration, energy, damage) → [`metrics`] (crack measures) → [`stats`].

pub mod bench;
pub mod cli;
pub mod common;
pub mod figures;
pub mod measure;
pub mod metrics;
pub mod model;
pub mod report;
pub mod scene;
pub mod solver;
pub mod stats;
pub mod study;
pub mod table;
