//! Correlated pre-broken bonds (SPEC §1.5, revision 2): a bond is pre-broken where a stationary
//! Gaussian random field, read at the bond, lies below the M-quantile.
//!
//! A bond's value v is unit-variance N(0, 1) in both samplings:
//! - `Midpoint`: the field at the bond's midpoint. Midpoints of lattice bonds lie on the Δx/2
//!   grid, so the field is sampled there ((2n_x − 1) × (2n_y − 1) nodes). Bonds that share a
//!   midpoint (at m = 6 about 14 per midpoint: the offsets of one parity class) share a value,
//!   whatever λ: a flaw at a point cuts every bond centred on it. The bonds of one family have
//!   distinct midpoints.
//! - `EndPoints`: the mean of the field at the two end points (Shegufta & Zaiser), sampled on
//!   the point grid. Its variance is (1 + ρ(|ξ|))/2, so it is divided by √((1 + ρ(|ξ|))/2) to
//!   keep every bond N(0, 1) (otherwise long bonds would break less often).
//!
//! Threshold:
//! - `Empirical` (default): among the bonds that may be pre-broken (both ends present, not cut,
//!   not in a no-fail zone), the round(M·N) smallest values break, ties decided by bond order
//!   (j, i, k). The broken fraction is M to within 1/(2N) on every seed, so that studies over
//!   λ compare equal amounts of damage (with Φ⁻¹(M) the fraction of one seed scatters with the
//!   field's mean, by about √(M(1 − M)/N_eff), N_eff ≈ area/λ²);
//! - `Normal`: v < Φ⁻¹(M); each bond breaks with probability M, the fraction is M in
//!   expectation only.
//!
//! Both keep the nesting across M (the order of the values does not depend on M) and the field
//! does not depend on M, the load or the threads. λ → 0: the field becomes white noise on its
//! grid, so with `Midpoint` every bond of a family becomes independent (the family's broken count
//! tends to the independent model's binomial: variance 5.32 measured 5.32 at λ = Δx/10,
//! M = 5 %, m = 6), while
//! bonds of different points that share a midpoint stay identical; with `EndPoints` the bonds
//! of a family share the centre's value and keep a correlation ½ (the same count's variance is
//! 125.8, 24× the binomial, at λ = 0). Tests: `tests/heterogeneity.rs`.

use crate::common::{Key, NON_NEGATIVE, ParamError, ParamSpec, Params, Value};
use crate::model::heterogeneity::HeterogeneitySeed;
use crate::model::lattice::Lattice;
use crate::model::random_field::{self, Covariance, GaussianField};
use crate::model::{Horizon, ModelError, Offset};
use statrs::function::erf::erfc_inv;

/// Where a bond reads the field.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BondSampling {
    /// The field at the bond's midpoint (Δx/2 grid).
    Midpoint,
    /// The standardised mean of the field at the two end points.
    EndPoints,
}

// Study key `heterogeneity.sampling`.
crate::choices!(BondSampling {
    Midpoint = "midpoint",
    EndPoints = "endpoints",
});

/// Which M-quantile the bond values are cut at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Quantile {
    /// The empirical quantile over the bonds that may break: fraction M exactly.
    Empirical,
    /// Φ⁻¹(M): fraction M in expectation.
    Normal,
}

// Study key `heterogeneity.quantile`.
crate::choices!(Quantile {
    Empirical = "empirical",
    Normal = "normal",
});

/// Parameters of the correlated model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorrelatedField {
    /// λ, m (≥ 0; 0 is white noise on the sampling grid).
    pub correlation_length: f64,
    /// The covariance of the field.
    pub covariance: Covariance,
    /// Where a bond reads the field.
    pub sampling: BondSampling,
    /// How the M-quantile is taken.
    pub quantile: Quantile,
}

/// λ above this many lattice widths is refused: the field is then nearly constant over the
/// lattice and the torus would need to grow far beyond it to stay non-negative definite.
pub const MAX_LAMBDA_OVER_SIZE: f64 = 4.0;

/// `heterogeneity.correlation_length`.
pub const CORRELATION_LENGTH: Key<f64> = Key::number(
    "heterogeneity.correlation_length",
    "m",
    "correlated: the field's correlation length λ (default δ)",
    NON_NEGATIVE,
);
/// `heterogeneity.covariance`.
pub const COVARIANCE: Key<Covariance> = Key::choice(
    "heterogeneity.covariance",
    "correlated: exp(−r/λ) or exp(−r²/λ²)",
);
/// `heterogeneity.sampling`.
pub const SAMPLING: Key<BondSampling> = Key::choice(
    "heterogeneity.sampling",
    "correlated: a bond's value is the field at its midpoint, or the mean of its end points (rescaled to unit variance)",
);
/// `heterogeneity.quantile`.
pub const QUANTILE: Key<Quantile> = Key::choice(
    "heterogeneity.quantile",
    "correlated: empirical (exactly a fraction M broken) or normal (Φ⁻¹(M): M on average)",
);
/// The model's keys.
pub const KEYS: &[ParamSpec] = &[
    CORRELATION_LENGTH.spec,
    COVARIANCE.spec,
    SAMPLING.spec,
    QUANTILE.spec,
];

/// The model's defaults: exponential covariance, midpoint sampling, the empirical quantile (λ
/// defaults to the run's δ, [`CorrelatedField::read`]).
pub fn defaults() -> Vec<(&'static str, Value)> {
    vec![
        COVARIANCE.with(Covariance::Exponential),
        SAMPLING.with(BondSampling::Midpoint),
        QUANTILE.with(Quantile::Empirical),
    ]
}

impl CorrelatedField {
    /// The model of a run's `heterogeneity.*` keys; λ defaults to `delta`, the run's horizon.
    pub fn read(p: &Params, delta: f64) -> Result<CorrelatedField, ParamError> {
        Ok(CorrelatedField {
            correlation_length: p.opt(&CORRELATION_LENGTH)?.unwrap_or(delta),
            covariance: p.get(&COVARIANCE)?,
            sampling: p.get(&SAMPLING)?,
            quantile: p.get(&QUANTILE)?,
        })
    }

    /// Exponential covariance, midpoint sampling, empirical quantile.
    pub fn exponential(correlation_length: f64) -> CorrelatedField {
        CorrelatedField {
            correlation_length,
            covariance: Covariance::Exponential,
            sampling: BondSampling::Midpoint,
            quantile: Quantile::Empirical,
        }
    }

    /// Checks λ against the lattice.
    pub fn validate(&self, lattice: &Lattice) -> Result<(), ModelError> {
        let l = self.correlation_length;
        let size = lattice.nx.max(lattice.ny) as f64 * lattice.dx;
        if !(l.is_finite() && l >= 0.0 && l <= MAX_LAMBDA_OVER_SIZE * size) {
            return Err(ModelError::invalid(
                "heterogeneity.correlation_length",
                format!(
                    "must lie in [0, {MAX_LAMBDA_OVER_SIZE} × the lattice size = {:.4e} m], \
                     got {l}",
                    MAX_LAMBDA_OVER_SIZE * size
                ),
            ));
        }
        Ok(())
    }

    /// The field of this seed on the grid the sampling needs.
    pub fn bond_field(
        &self,
        lattice: &Lattice,
        horizon: &Horizon,
        seed: HeterogeneitySeed,
    ) -> Result<BondField, ModelError> {
        self.validate(lattice)?;
        let (nx, ny, h) = match self.sampling {
            BondSampling::Midpoint => (2 * lattice.nx - 1, 2 * lattice.ny - 1, 0.5 * lattice.dx),
            BondSampling::EndPoints => (lattice.nx, lattice.ny, lattice.dx),
        };
        let field = random_field::sample(
            nx,
            ny,
            h,
            self.covariance,
            self.correlation_length,
            seed.field_key(),
        )?;
        let norm = horizon
            .half
            .iter()
            .map(|o| match self.sampling {
                BondSampling::Midpoint => 1.0,
                BondSampling::EndPoints => {
                    let rho = self
                        .covariance
                        .correlation(o.length, self.correlation_length);
                    1.0 / (2.0 * (1.0 + rho)).sqrt()
                }
            })
            .collect();
        Ok(BondField {
            field,
            sampling: self.sampling,
            norm,
        })
    }

    /// Φ⁻¹(M) (−∞ at M = 0).
    pub fn normal_threshold(m: f64) -> f64 {
        -std::f64::consts::SQRT_2 * erfc_inv(2.0 * m)
    }
}

/// A sampled field and how bonds read it.
#[derive(Debug, Clone)]
pub struct BondField {
    /// The field on its sampling grid.
    pub field: GaussianField,
    /// Where a bond reads it.
    pub sampling: BondSampling,
    /// Per half-stencil offset: the factor that makes a bond's value unit-variance.
    norm: Vec<f64>,
}

impl BondField {
    /// The N(0, 1) value of the bond from interior cell (i, j) along offset k = `o`.
    #[inline]
    pub fn value(&self, i: usize, j: usize, k: usize, o: &Offset) -> f64 {
        let (qi, qj) = ((i as isize + o.a as isize) as usize, j + o.b as usize);
        match self.sampling {
            BondSampling::Midpoint => self.field.at(i + qi, j + qj),
            BondSampling::EndPoints => (self.field.at(i, j) + self.field.at(qi, qj)) * self.norm[k],
        }
    }
}

/// The cut of the empirical quantile: bonds with value below `value` break, and of those equal
/// to it the first `ties` in bond order (values compared by `f64::total_cmp` throughout).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct EmpiricalCut {
    pub value: f64,
    pub ties: usize,
}

impl EmpiricalCut {
    /// The cut that breaks round(M·N) of `values` (N = values.len()); reorders `values`.
    pub(crate) fn new(values: &mut [f64], m: f64) -> EmpiricalCut {
        let n = values.len();
        let broken = ((m * n as f64).round() as usize).min(n);
        if broken == 0 {
            return EmpiricalCut {
                value: f64::NEG_INFINITY,
                ties: 0,
            };
        }
        let (below, nth, _) = values.select_nth_unstable_by(broken - 1, f64::total_cmp);
        let t = *nth;
        let less = below.iter().filter(|v| v.total_cmp(&t).is_lt()).count();
        EmpiricalCut {
            value: t,
            ties: broken - less,
        }
    }
}
