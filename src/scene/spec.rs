//! The parameter keys every scene shares (geometry scale, material, heterogeneity, time step)
//! and their defaults; each scene adds its own keys in its file ([`with_common`]).

use crate::scene::params::{Kind, POSITIVE, ParamSpec, Value};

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
        "M: probability that a bond is pre-broken",
        Kind::Float {
            min: 0.0,
            max: 0.999_999,
            open_min: false,
        },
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
        f("scene.resolution", 1.0),
        f("scene.horizon_factor", 6.0),
        f("solver.dt_factor", 0.7),
        ("solver.allow_unstable_dt", Value::Bool(false)),
    ]
}

/// The shared keys followed by a scene's own, for [`crate::scene::Scene::specs`] (kept in a
/// `OnceLock` by each scene so that [`crate::scene::Params`] can hold a `'static` list).
pub(crate) fn with_common(own: &[ParamSpec]) -> Vec<ParamSpec> {
    COMMON.iter().chain(own).copied().collect()
}
