//! Weibull bond strength (SPEC §1.5, revision 2): a critical stretch s_c = s0·X per bond.
//!
//! A bond's fracture energy is ∝ c(ξ)·s_c² (eq 12), so the mean fracture energy stays G0 when
//! E[X²] = 1. For X Weibull with shape k and scale η, E[X^n] = ηⁿ Γ(1 + n/k), hence
//! - per bond (X drawn for each bond): η = Γ(1 + 2/k)^{-1/2};
//! - per point (X_p drawn for each point, a bond takes X = (X_p + X_q)/2):
//!   E[X²] = (E[X_p²] + E[X_p]²)/2 = η²(Γ₂ + Γ₁²)/2 with Γₙ = Γ(1 + n/k), hence
//!   η = (2/(Γ₂ + Γ₁²))^{1/2}. Bonds of one point then share half of their strength.
//!
//! X = η(−ln(1 − u))^{1/k} from one uniform u per bond or point (inverse CDF, so that for one
//! seed the strengths at two shapes are monotone transforms of each other: common random
//! numbers across k).
//!
//! Limitation (Jones et al. 2020, Procedia Struct. Integrity 28, 1856): k and η here are the
//! bond-level distribution. With overlapping horizons (m > 1) a specimen's strength is not
//! Weibull with the same k: a point's ~112 bonds share its load, which averages their spread
//! (spurious toughening), and no weakest-link size scaling is applied. The specimen-level
//! spread is therefore an output of a study, not an input; do not read k as a measured rock
//! Weibull modulus.
//!
//! Random numbers: per bond, [`crate::model::HeterogeneitySeed::strength_draws`] (the bond
//! layout of the pre-broken draws with the key tag `pdstudy-W-v1`, independent of them); per
//! point, the tag `pdstudy-P-v1`, stream (j << 32) | i, the first u64 of the stream.

use crate::common::{Key, ParamError, ParamSpec, Params, Range, Value};
use crate::model::heterogeneity::HeterogeneitySeed;
use crate::model::lattice::Lattice;
use crate::model::strength::StrengthModel;
use crate::model::{Horizon, ModelError};
use statrs::function::gamma::gamma;

/// Which entity draws a strength.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StrengthSupport {
    /// One X per bond (independent bonds).
    Bond,
    /// One X per point; a bond takes the mean of its two end points.
    Point,
}

// Study key `heterogeneity.weibull_support`.
crate::choices!(StrengthSupport {
    Bond = "bond",
    Point = "point",
});

/// Weibull-distributed critical stretch s_c = s0·X with E[X²] = 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeibullStrength {
    /// Weibull shape (modulus) k > 0 of X (per bond, or per point).
    pub shape: f64,
    /// One factor per bond, or per point averaged onto bonds.
    pub support: StrengthSupport,
}

/// Shapes outside this range are refused: below 0.5 E[X²] needs Γ(5) and X spans ten decades
/// (bonds that break at rest); above 200 X is constant to 0.3 % (use the `bonds` model).
pub const SHAPE_RANGE: (f64, f64) = (0.5, 200.0);

/// `heterogeneity.weibull_shape`.
pub const SHAPE: Key<f64> = Key::number(
    "heterogeneity.weibull_shape",
    "",
    "weibull: the shape k of the critical-stretch factor (scale chosen so that the mean fracture energy stays G0)",
    Range::closed(SHAPE_RANGE.0, SHAPE_RANGE.1),
);
/// `heterogeneity.weibull_support`.
pub const SUPPORT: Key<StrengthSupport> = Key::choice(
    "heterogeneity.weibull_support",
    "weibull: one factor per bond, or per point averaged onto its bonds",
);
/// The model's keys.
pub const KEYS: &[ParamSpec] = &[SHAPE.spec, SUPPORT.spec];

/// The model's defaults: k = 3, one factor per bond.
pub fn defaults() -> Vec<(&'static str, Value)> {
    vec![SHAPE.with(3.0), SUPPORT.with(StrengthSupport::Bond)]
}

impl WeibullStrength {
    /// The model of a run's `heterogeneity.weibull_*` keys.
    pub fn read(p: &Params) -> Result<WeibullStrength, ParamError> {
        Ok(WeibullStrength {
            shape: p.get(&SHAPE)?,
            support: p.get(&SUPPORT)?,
        })
    }

    /// Checks the shape.
    pub fn validate(&self) -> Result<(), ModelError> {
        let k = self.shape;
        if !(k.is_finite() && (SHAPE_RANGE.0..=SHAPE_RANGE.1).contains(&k)) {
            return Err(ModelError::invalid(
                "heterogeneity.weibull_shape",
                format!(
                    "must lie in [{}, {}], got {k}",
                    SHAPE_RANGE.0, SHAPE_RANGE.1
                ),
            ));
        }
        Ok(())
    }

    /// Scale η of the drawn X (per bond or per point) that makes E[X_bond²] = 1.
    pub fn scale(&self) -> f64 {
        let (g1, g2) = gammas(self.shape);
        match self.support {
            StrengthSupport::Bond => 1.0 / g2.sqrt(),
            StrengthSupport::Point => (2.0 / (g2 + g1 * g1)).sqrt(),
        }
    }

    /// X for the uniform u ∈ [0, 1): η(−ln(1 − u))^{1/k}.
    #[inline]
    pub fn factor(&self, u: f64, scale: f64) -> f64 {
        scale * (-(1.0 - u).ln()).powf(1.0 / self.shape)
    }

    /// Mean and variance of a bond's X (the two moments a sample is tested against).
    pub fn bond_moments(&self) -> (f64, f64) {
        let (g1, g2) = gammas(self.shape);
        let eta = self.scale();
        let (mean, var) = (eta * g1, eta * eta * (g2 - g1 * g1));
        match self.support {
            StrengthSupport::Bond => (mean, var),
            // Mean of two independent draws: same mean, half the variance.
            StrengthSupport::Point => (mean, 0.5 * var),
        }
    }

    /// X_p of every interior cell (`j·nx + i`), present or not.
    fn point_factors(&self, lattice: &Lattice, seed: HeterogeneitySeed, eta: f64) -> Vec<f64> {
        let mut g = seed.point_draws();
        let mut x = Vec::with_capacity(lattice.nx * lattice.ny);
        for j in 0..lattice.ny {
            for i in 0..lattice.nx {
                x.push(self.factor(g.draw(i, j), eta));
            }
        }
        x
    }
}

impl StrengthModel for WeibullStrength {
    fn assign(
        &self,
        lattice: &Lattice,
        horizon: &Horizon,
        seed: HeterogeneitySeed,
        set: &mut dyn FnMut(usize, usize, usize, f64),
    ) {
        let eta = self.scale();
        let w = lattice.width() as isize;
        match self.support {
            StrengthSupport::Bond => {
                let mut g = seed.strength_draws();
                let mut u = vec![0.0; horizon.half.len()];
                for j in 0..lattice.ny {
                    for i in 0..lattice.nx {
                        let p = lattice.index(i, j);
                        if !lattice.is_present(p) {
                            continue;
                        }
                        g.draws(i, j, &horizon.half, &mut u);
                        for (k, o) in horizon.half.iter().enumerate() {
                            let q = (p as isize + o.b as isize * w + o.a as isize) as usize;
                            if lattice.is_present(q) {
                                set(k, i, j, self.factor(u[k], eta));
                            }
                        }
                    }
                }
            }
            StrengthSupport::Point => {
                let x = self.point_factors(lattice, seed, eta);
                let nx = lattice.nx as isize;
                for j in 0..lattice.ny {
                    for i in 0..lattice.nx {
                        let p = lattice.index(i, j);
                        if !lattice.is_present(p) {
                            continue;
                        }
                        let xp = x[j * lattice.nx + i];
                        for (k, o) in horizon.half.iter().enumerate() {
                            let q = (p as isize + o.b as isize * w + o.a as isize) as usize;
                            if lattice.is_present(q) {
                                let iq =
                                    (j as isize + o.b as isize) * nx + i as isize + o.a as isize;
                                set(k, i, j, 0.5 * (xp + x[iq as usize]));
                            }
                        }
                    }
                }
            }
        }
    }
}

/// (Γ(1 + 1/k), Γ(1 + 2/k)).
fn gammas(k: f64) -> (f64, f64) {
    (gamma(1.0 + 1.0 / k), gamma(1.0 + 2.0 / k))
}
