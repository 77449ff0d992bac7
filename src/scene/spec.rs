//! The parameter keys every scene shares (geometry scale, material, heterogeneity, time step)
//! with their defaults, as typed constants: a scene reads `p.get(&YOUNGS_MODULUS)`, so the
//! key's text lives here once (the heterogeneity models' keys in `heterogeneity.rs`). Each
//! scene adds its own keys in its file ([`with_common`]).

use crate::common::{FRACTION, Key, POSITIVE, ParamSpec, Range, Value};
use crate::model::{CriticalStretch, Kernel, PlaneMode};
use crate::scene::heterogeneity;
use crate::solver::ForceLoop;

/// `scene.length`.
pub const LENGTH: Key<f64> = Key::number("scene.length", "m", "extent in x", POSITIVE);
/// `scene.height`.
pub const HEIGHT: Key<f64> = Key::number("scene.height", "m", "extent in y", POSITIVE);
/// `scene.spacing`.
pub const SPACING: Key<f64> = Key::number(
    "scene.spacing",
    "m",
    "lattice spacing Δx at resolution 1",
    POSITIVE,
);
/// `scene.resolution`.
pub const RESOLUTION: Key<f64> = Key::number(
    "scene.resolution",
    "",
    "refinement factor: Δx = spacing / resolution (0.25 = four times coarser)",
    Range::closed(0.01, 16.0),
);
/// `scene.horizon_factor`.
pub const HORIZON_FACTOR: Key<f64> = Key::number(
    "scene.horizon_factor",
    "",
    "m = δ/Δx",
    Range::closed(1.0, 60.0),
);
/// `scene.thickness`.
pub const THICKNESS: Key<f64> = Key::number(
    "scene.thickness",
    "m",
    "out-of-plane thickness, only to report N and J (default Δx)",
    POSITIVE,
);
/// `material.density`.
pub const DENSITY: Key<f64> = Key::number("material.density", "kg/m³", "ρ", POSITIVE);
/// `material.youngs_modulus`.
pub const YOUNGS_MODULUS: Key<f64> = Key::number("material.youngs_modulus", "Pa", "E", POSITIVE);
/// `material.fracture_energy`.
pub const FRACTURE_ENERGY: Key<f64> =
    Key::number("material.fracture_energy", "J/m²", "G0", POSITIVE);
/// `material.poisson_ratio`.
pub const POISSON_RATIO: Key<f64> = Key::number(
    "material.poisson_ratio",
    "",
    "ν: must be 1/3 (plane stress) or 1/4 (plane strain)",
    Range::closed(-1.0, 0.5),
);
/// `material.kernel`.
pub const KERNEL: Key<Kernel> = Key::choice("material.kernel", "micromodulus shape");
/// `material.plane`.
pub const PLANE: Key<PlaneMode> = Key::choice("material.plane", "2D idealisation");
/// `material.critical_stretch`.
pub const CRITICAL_STRETCH: Key<CriticalStretch> = Key::choice(
    "material.critical_stretch",
    "s0 rule: consistent (SPEC §1.3) or the paper's eq 14",
);
/// `solver.dt_factor`.
pub const DT_FACTOR: Key<f64> = Key::number(
    "solver.dt_factor",
    "",
    "Δt = dt_factor · Δt_c when solver.dt is not set",
    Range::open_below(0.0, 100.0),
);
/// `solver.dt`.
pub const DT: Key<f64> = Key::number(
    "solver.dt",
    "s",
    "explicit time step (overrides dt_factor)",
    POSITIVE,
);
/// `solver.allow_unstable_dt`.
pub const ALLOW_UNSTABLE_DT: Key<bool> = Key::flag(
    "solver.allow_unstable_dt",
    "accept Δt above Δt_c (stability checks only)",
);
/// `solver.force_loop`.
pub const FORCE_LOOP: Key<ForceLoop> = Key::choice(
    "solver.force_loop",
    "force loop: exact (correctly rounded √ and ÷; every committed result) or fast (1/|ξ+η| by Newton, equal to round-off, ~1.5× faster)",
);
/// `metrics.crack_threshold`: the crack-point threshold of scenes with a crack (scaled with m:
/// [`crate::scene::crack_threshold`]).
pub const CRACK_THRESHOLD: Key<f64> = Key::number(
    "metrics.crack_threshold",
    "",
    "load damage from which a point is a crack point, at m = 6 (scaled with m: see scene::crack_threshold)",
    FRACTION,
);

/// `metrics.sample_interval`: the crack-sample interval of dynamic scenes with a crack.
pub const SAMPLE_INTERVAL: Key<f64> = Key::number(
    "metrics.sample_interval",
    "s",
    "time between crack samples (the resolution of branching time and speeds)",
    POSITIVE,
);

/// Keys every scene has.
const COMMON: &[ParamSpec] = &[
    LENGTH.spec,
    HEIGHT.spec,
    SPACING.spec,
    RESOLUTION.spec,
    HORIZON_FACTOR.spec,
    THICKNESS.spec,
    DENSITY.spec,
    YOUNGS_MODULUS.spec,
    FRACTURE_ENERGY.spec,
    POISSON_RATIO.spec,
    KERNEL.spec,
    PLANE.spec,
    CRITICAL_STRETCH.spec,
    DT_FACTOR.spec,
    DT.spec,
    ALLOW_UNSTABLE_DT.spec,
    FORCE_LOOP.spec,
];

/// The shared keys' defaults for a material of density ρ, Young's modulus E and fracture
/// energy G0 (ν = 1/3 plane stress, quadratic kernel, consistent s0, M = 0, m = 6, Δt = 0.7 Δt_c).
pub(crate) fn common_defaults(rho: f64, e: f64, g: f64) -> Vec<(&'static str, Value)> {
    let mut d = vec![
        DENSITY.with(rho),
        YOUNGS_MODULUS.with(e),
        FRACTURE_ENERGY.with(g),
        POISSON_RATIO.with(1.0 / 3.0),
        KERNEL.with(Kernel::Quadratic),
        PLANE.with(PlaneMode::Stress),
        CRITICAL_STRETCH.with(CriticalStretch::Consistent),
        RESOLUTION.with(1.0),
        HORIZON_FACTOR.with(6.0),
        DT_FACTOR.with(0.7),
        ALLOW_UNSTABLE_DT.with(false),
        FORCE_LOOP.with(ForceLoop::Exact),
    ];
    d.extend(heterogeneity::defaults());
    d
}

/// The shared keys followed by a scene's own, for [`crate::scene::Scene::specs`] (kept in a
/// `OnceLock` by each scene so that [`crate::scene::Params`] can hold a `'static` list).
pub(crate) fn with_common(own: &[ParamSpec]) -> Vec<ParamSpec> {
    COMMON
        .iter()
        .chain(heterogeneity::keys())
        .copied()
        .chain(own.iter().copied())
        .collect()
}
