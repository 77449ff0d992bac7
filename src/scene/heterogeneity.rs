//! The heterogeneity of a run (SPEC §1.5): M, the model's name, and the one place that turns
//! them into a [`HeterogeneityModel`]. Each model declares and reads its own keys in its file
//! in `crate::model`; a new model is that file plus one line in each `match` on [`ModelKind`]
//! (the compiler lists them) and one line in [`keys`] and [`defaults`] here.

use crate::common::{Key, ParamSpec, Range, Value};
use crate::model::{
    CorrelatedField, HeterogeneityModel, ModelKind, WeibullStrength, correlated, weibull,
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
/// Every heterogeneity key: M, the model, and each model's own (one line per model).
pub(crate) fn keys() -> impl Iterator<Item = &'static ParamSpec> {
    const OWN: &[ParamSpec] = &[HETEROGENEITY.spec, MODEL.spec];
    OWN.iter().chain(correlated::KEYS).chain(weibull::KEYS)
}

/// The defaults: no heterogeneity, and each model's own defaults for when it is chosen.
pub(crate) fn defaults() -> Vec<(&'static str, Value)> {
    let mut d = vec![HETEROGENEITY.with(0.0), MODEL.with(ModelKind::Bonds)];
    d.extend(correlated::defaults());
    d.extend(weibull::defaults());
    d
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
            ModelKind::Correlated => {
                HeterogeneityModel::Correlated(CorrelatedField::read(p, delta)?)
            }
            ModelKind::Weibull => HeterogeneityModel::Weibull(WeibullStrength::read(p)?),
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
