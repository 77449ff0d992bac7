//! What several layers share, and nothing else: the lattice field type that the metrics and
//! the figures both read ([`Field2D`]), the one atomic file writer ([`write_atomic`]), the
//! one hash ([`sha256_hex`]), the parameter value ([`Value`]), the typed parameter keys
//! ([`Key`], [`ParamSpec`]), their registry ([`Params`]) and the named choices ([`Choice`]).
//!
//! This module imports nothing of the crate: every other layer may use it.

mod choice;
mod field;
mod fs;
mod hash;
mod param;
pub mod params;
mod value;

pub use choice::Choice;
pub use field::Field2D;
pub use fs::{IoError, write_atomic, write_atomic_with};
pub use hash::sha256_hex;
pub use param::{FRACTION, Key, Kind, NON_NEGATIVE, POSITIVE, ParamSpec, ParamType, Range};
pub use params::{ParamError, Params};
pub use value::Value;
