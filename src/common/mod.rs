//! What several layers share, and nothing else: the lattice field type that the metrics and
//! the figures both read ([`Field2D`]), the one atomic file writer ([`write_atomic`]), the
//! one hash ([`sha256_hex`]) and the parameter value ([`Value`]).
//!
//! This module imports nothing of the crate: every other layer may use it.

mod field;
mod fs;
mod hash;
mod value;

pub use field::Field2D;
pub use fs::{IoError, write_atomic, write_atomic_with};
pub use hash::sha256_hex;
pub use value::Value;
