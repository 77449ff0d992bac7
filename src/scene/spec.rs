//! The parameter keys every scene shares (geometry scale, material, heterogeneity, time step)
//! and their defaults; each scene adds its own keys in its file ([`with_common`]).

use crate::model::weibull::SHAPE_RANGE;
use crate::model::{BondSampling, Covariance, HeterogeneityModel, Quantile, StrengthSupport};
use crate::scene::params::{Kind, NON_NEGATIVE, POSITIVE, ParamSpec, Value};
use crate::solver::ForceLoop;

/// A parameter spec (a `const fn`, so that scenes can list theirs in constants).
pub(crate) const fn spec(
    key: &'static str,
    unit: &'static str,
    doc: &'static str,
    kind: Kind,
) -> ParamSpec {
    ParamSpec {
        key,
        unit,
        doc,
        kind,
    }
}

/// A number in (0, 1].
pub(crate) const FRACTION: Kind = Kind::Float {
    min: 0.0,
    max: 1.0,
    open_min: true,
};

/// Keys every scene has.
const COMMON: &[ParamSpec] = &[
    spec("scene.length", "m", "extent in x", POSITIVE),
    spec("scene.height", "m", "extent in y", POSITIVE),
    spec(
        "scene.spacing",
        "m",
        "lattice spacing Δx at resolution 1",
        POSITIVE,
    ),
    spec(
        "scene.resolution",
        "",
        "refinement factor: Δx = spacing / resolution (0.25 = four times coarser)",
        Kind::Float {
            min: 0.01,
            max: 16.0,
            open_min: false,
        },
    ),
    spec(
        "scene.horizon_factor",
        "",
        "m = δ/Δx",
        Kind::Float {
            min: 1.0,
            max: 60.0,
            open_min: false,
        },
    ),
    spec(
        "scene.thickness",
        "m",
        "out-of-plane thickness, only to report N and J (default Δx)",
        POSITIVE,
    ),
    spec("material.density", "kg/m³", "ρ", POSITIVE),
    spec("material.youngs_modulus", "Pa", "E", POSITIVE),
    spec("material.fracture_energy", "J/m²", "G0", POSITIVE),
    spec(
        "material.poisson_ratio",
        "",
        "ν: must be 1/3 (plane stress) or 1/4 (plane strain)",
        Kind::Float {
            min: -1.0,
            max: 0.5,
            open_min: false,
        },
    ),
    spec(
        "material.kernel",
        "",
        "micromodulus shape",
        Kind::Choice(&["quadratic", "constant", "conical"]),
    ),
    spec(
        "material.plane",
        "",
        "2D idealisation",
        Kind::Choice(&["stress", "strain"]),
    ),
    spec(
        "material.critical_stretch",
        "",
        "s0 rule: consistent (SPEC §1.3) or the paper's eq 14",
        Kind::Choice(&["consistent", "paper-eq14"]),
    ),
    spec(
        "heterogeneity",
        "",
        "M: the fraction of bonds pre-broken",
        Kind::Float {
            min: 0.0,
            max: 0.999_999,
            open_min: false,
        },
    ),
    spec(
        "heterogeneity.model",
        "",
        "bonds: independent pre-broken bonds (the paper's); correlated: pre-broken where a Gaussian random field lies below its M-quantile; weibull: a Weibull critical stretch per bond or point (SPEC §1.5)",
        Kind::Choice(&HeterogeneityModel::NAMES),
    ),
    spec(
        "heterogeneity.correlation_length",
        "m",
        "correlated: the field's correlation length λ (default δ)",
        NON_NEGATIVE,
    ),
    spec(
        "heterogeneity.covariance",
        "",
        "correlated: exp(−r/λ) or exp(−r²/λ²)",
        Kind::Choice(&Covariance::NAMES),
    ),
    spec(
        "heterogeneity.sampling",
        "",
        "correlated: a bond's value is the field at its midpoint, or the mean of its end points (rescaled to unit variance)",
        Kind::Choice(&BondSampling::NAMES),
    ),
    spec(
        "heterogeneity.quantile",
        "",
        "correlated: empirical (exactly a fraction M broken) or normal (Φ⁻¹(M): M on average)",
        Kind::Choice(&Quantile::NAMES),
    ),
    spec(
        "heterogeneity.weibull_shape",
        "",
        "weibull: the shape k of the critical-stretch factor (scale chosen so that the mean fracture energy stays G0)",
        Kind::Float {
            min: SHAPE_RANGE.0,
            max: SHAPE_RANGE.1,
            open_min: false,
        },
    ),
    spec(
        "heterogeneity.weibull_support",
        "",
        "weibull: one factor per bond, or per point averaged onto its bonds",
        Kind::Choice(&StrengthSupport::NAMES),
    ),
    spec(
        "solver.dt_factor",
        "",
        "Δt = dt_factor · Δt_c when solver.dt is not set",
        Kind::Float {
            min: 0.0,
            max: 100.0,
            open_min: true,
        },
    ),
    spec(
        "solver.dt",
        "s",
        "explicit time step (overrides dt_factor)",
        POSITIVE,
    ),
    spec(
        "solver.allow_unstable_dt",
        "",
        "accept Δt above Δt_c (stability checks only)",
        Kind::Bool,
    ),
    spec(
        "solver.force_loop",
        "",
        "force loop: exact (correctly rounded √ and ÷; every committed result) or fast (1/|ξ+η| by Newton, equal to round-off, ~1.5× faster)",
        Kind::Choice(&ForceLoop::NAMES),
    ),
];

/// The crack-point threshold of scenes with a crack (scaled with m: `crack_threshold`).
pub(crate) const CRACK_THRESHOLD: ParamSpec = spec(
    "metrics.crack_threshold",
    "",
    "load damage from which a point is a crack point, at m = 6 (scaled with m: see scene::crack_threshold)",
    FRACTION,
);

/// A float default.
pub(crate) fn f(k: &'static str, v: f64) -> (&'static str, Value) {
    (k, Value::Float(v))
}

/// The shared keys' defaults for a material of density ρ, Young's modulus E and fracture
/// energy G0 (ν = 1/3 plane stress, quadratic kernel, consistent s0, M = 0, m = 6, Δt = 0.7 Δt_c).
pub(crate) fn common_defaults(rho: f64, e: f64, g: f64) -> Vec<(&'static str, Value)> {
    vec![
        f("material.density", rho),
        f("material.youngs_modulus", e),
        f("material.fracture_energy", g),
        f("material.poisson_ratio", 1.0 / 3.0),
        ("material.kernel", Value::Text("quadratic".into())),
        ("material.plane", Value::Text("stress".into())),
        (
            "material.critical_stretch",
            Value::Text("consistent".into()),
        ),
        f("heterogeneity", 0.0),
        ("heterogeneity.model", Value::Text("bonds".into())),
        (
            "heterogeneity.covariance",
            Value::Text("exponential".into()),
        ),
        ("heterogeneity.sampling", Value::Text("midpoint".into())),
        ("heterogeneity.quantile", Value::Text("empirical".into())),
        f("heterogeneity.weibull_shape", 3.0),
        ("heterogeneity.weibull_support", Value::Text("bond".into())),
        f("scene.resolution", 1.0),
        f("scene.horizon_factor", 6.0),
        f("solver.dt_factor", 0.7),
        ("solver.allow_unstable_dt", Value::Bool(false)),
        ("solver.force_loop", Value::Text("exact".into())),
    ]
}

/// The shared keys followed by a scene's own, for [`crate::scene::Scene::specs`] (kept in a
/// `OnceLock` by each scene so that [`crate::scene::Params`] can hold a `'static` list).
pub(crate) fn with_common(own: &[ParamSpec]) -> Vec<ParamSpec> {
    COMMON.iter().chain(own).copied().collect()
}
