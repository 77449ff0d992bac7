//! The heterogeneity of a run (SPEC §1.5): the keys of every model and the one place that
//! turns them into a [`HeterogeneityModel`]. A new model is its file in `crate::model` plus one
//! line in each `match` on [`ModelKind`] here and in the model layer (the compiler lists them).

use crate::common::{Key, NON_NEGATIVE, ParamSpec, Range, Value};
use crate::model::weibull::SHAPE_RANGE;
use crate::model::{
    BondSampling, CorrelatedField, Covariance, HeterogeneityModel, ModelKind, Quantile,
    StrengthSupport, WeibullStrength,
};
use crate::scene::{ParamError, Params};

/// `heterogeneity` (M).
pub const HETEROGENEITY: Key<f64> = Key::number(
    "heterogeneity",
    "",
    "M: the fraction of bonds pre-broken",
    Range::closed(0.0, 0.999_999),
);
/// `heterogeneity.model`.
pub const MODEL: Key<ModelKind> = Key::choice(
    "heterogeneity.model",
    "bonds: independent pre-broken bonds (the paper's); correlated: pre-broken where a Gaussian random field lies below its M-quantile; weibull: a Weibull critical stretch per bond or point (SPEC §1.5)",
);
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
/// `heterogeneity.weibull_shape`.
pub const WEIBULL_SHAPE: Key<f64> = Key::number(
    "heterogeneity.weibull_shape",
    "",
    "weibull: the shape k of the critical-stretch factor (scale chosen so that the mean fracture energy stays G0)",
    Range::closed(SHAPE_RANGE.0, SHAPE_RANGE.1),
);
/// `heterogeneity.weibull_support`.
pub const WEIBULL_SUPPORT: Key<StrengthSupport> = Key::choice(
    "heterogeneity.weibull_support",
    "weibull: one factor per bond, or per point averaged onto its bonds",
);

/// Every heterogeneity key.
pub(crate) const KEYS: &[ParamSpec] = &[
    HETEROGENEITY.spec,
    MODEL.spec,
    CORRELATION_LENGTH.spec,
    COVARIANCE.spec,
    SAMPLING.spec,
    QUANTILE.spec,
    WEIBULL_SHAPE.spec,
    WEIBULL_SUPPORT.spec,
];

/// The defaults: no heterogeneity, and each model's own defaults for when it is chosen.
pub(crate) fn defaults() -> Vec<(&'static str, Value)> {
    vec![
        HETEROGENEITY.with(0.0),
        MODEL.with(ModelKind::Bonds),
        COVARIANCE.with(Covariance::Exponential),
        SAMPLING.with(BondSampling::Midpoint),
        QUANTILE.with(Quantile::Empirical),
        WEIBULL_SHAPE.with(3.0),
        WEIBULL_SUPPORT.with(StrengthSupport::Bond),
    ]
}

/// A run's heterogeneity: the pre-broken fraction M and the model.
#[derive(Debug, Clone, PartialEq)]
pub struct Heterogeneity {
    /// M ∈ [0, 1).
    pub fraction: f64,
    /// The model and its parameters.
    pub model: HeterogeneityModel,
}

impl Heterogeneity {
    /// Reads `heterogeneity.*`; the correlation length defaults to `delta`, the run's horizon.
    pub fn read(p: &Params, delta: f64) -> Result<Heterogeneity, ParamError> {
        let model = match p.get(&MODEL)? {
            ModelKind::Bonds => HeterogeneityModel::Bonds,
            ModelKind::Correlated => HeterogeneityModel::Correlated(CorrelatedField {
                correlation_length: p.opt(&CORRELATION_LENGTH)?.unwrap_or(delta),
                covariance: p.get(&COVARIANCE)?,
                sampling: p.get(&SAMPLING)?,
                quantile: p.get(&QUANTILE)?,
            }),
            ModelKind::Weibull => HeterogeneityModel::Weibull(WeibullStrength {
                shape: p.get(&WEIBULL_SHAPE)?,
                support: p.get(&WEIBULL_SUPPORT)?,
            }),
        };
        Ok(Heterogeneity {
            fraction: p.get(&HETEROGENEITY)?,
            model,
        })
    }

    /// Whether every seed gives the same run ([`HeterogeneityModel::is_deterministic`]).
    pub fn is_deterministic(&self) -> bool {
        self.model.is_deterministic(self.fraction)
    }
}
