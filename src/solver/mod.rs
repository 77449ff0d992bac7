//! Time integration of the discretised model: the state ([`system`]), forces ([`force`], their
//! arithmetic [`pair_arith`], the instruction set they run on [`isa`]), velocity Verlet
//! (`verlet.rs`, [`PdSystem::step`], eq 19), energies ([`energy`]), damage ([`damage`]) and the
//! stable time step ([`timestep`]).
//!
//! The solver knows lattices, bonds and loads; it knows nothing of scenes, studies or files.

pub mod adr;
pub mod damage;
pub mod energy;
pub mod explicit;
pub mod force;
#[cfg(test)]
mod force_sum_tests;
pub mod isa;
#[cfg(test)]
mod isa_tests;
pub mod pair_arith;
pub mod quasi_static;
pub mod system;
pub mod timestep;
mod verlet;

pub use damage::DamageField;
pub use energy::Energies;
pub use force::ForceLoop;
pub use isa::Isa;
pub use system::{BodyLoad, Instability, PdSystem, SystemSpec};
