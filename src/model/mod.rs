//! The discretised material: what exists before time integration starts.
//!
//! [`lattice`] holds the points, [`horizon`] the family stencil with its volume correction,
//! [`material`] the bond law, [`bonds`] the initial state of every bond (notches, random
//! pre-breaking, no-fail zones). Heterogeneity (SPEC §1.5): independent draws
//! ([`heterogeneity`]), a correlated Gaussian field ([`random_field`], [`correlated`]) or a
//! Weibull strength per bond ([`weibull`]). Nothing here knows about files, studies or time.

pub mod bonds;
pub mod correlated;
pub mod heterogeneity;
pub mod horizon;
pub mod lattice;
pub mod material;
pub mod notch;
pub mod random_field;
pub mod strength;
pub mod weibull;

pub use bonds::{BondRules, BondState, HeterogeneityModel, ModelKind};
pub use correlated::{BondSampling, CorrelatedField, Quantile};
pub use heterogeneity::HeterogeneitySeed;
pub use horizon::{Horizon, Offset};
pub use lattice::Lattice;
pub use material::{BondLaw, CriticalStretch, Kernel, Material, PlaneMode};
pub use notch::Segment;
pub use random_field::Covariance;
pub use strength::StrengthModel;
pub use weibull::{StrengthSupport, WeibullStrength};

/// A parameter the model cannot accept. `key` is the dotted study-file name of the parameter.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key}: {reason}")]
pub struct ModelError {
    /// The study key of the parameter.
    pub key: String,
    /// Why it is refused.
    pub reason: String,
}

impl ModelError {
    /// An error of `key` for `reason`.
    pub fn invalid(key: &str, reason: String) -> ModelError {
        ModelError {
            key: key.to_string(),
            reason,
        }
    }
}
