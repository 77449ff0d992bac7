//! The parameter registry of every scene, with the paper's defaults.

use crate::scene::SceneKind;
use crate::scene::params::{Kind, NON_NEGATIVE, POSITIVE, ParamSpec, Params, Value};
use std::sync::OnceLock;

const fn spec(key: &'static str, unit: &'static str, doc: &'static str, kind: Kind) -> ParamSpec {
    ParamSpec {
        key,
        unit,
        doc,
        kind,
    }
}

const FRACTION: Kind = Kind::Float {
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

const CRACK: [ParamSpec; 1] = [spec(
    "metrics.crack_threshold",
    "",
    "load damage from which a point is a crack point, at m = 6 (scaled with m: see measure::crack_threshold)",
    FRACTION,
)];

const PLATE: &[ParamSpec] = &[
    CRACK[0],
    spec(
        "metrics.sample_interval",
        "s",
        "time between crack samples (the resolution of branching time and speeds)",
        POSITIVE,
    ),
    spec(
        "scene.notch_length",
        "m",
        "notch from the left edge along mid-height",
        NON_NEGATIVE,
    ),
    spec(
        "loading.load",
        "Pa",
        "step traction σ on top and bottom",
        NON_NEGATIVE,
    ),
    spec(
        "loading.load_rows",
        "",
        "rows carrying the body force σ/(rows·Δx)",
        Kind::Int { min: 1, max: 1000 },
    ),
    spec("loading.end_time", "s", "simulated time", POSITIVE),
    spec(
        "scene.no_fail",
        "",
        "protect bonds of the loaded rows from pre-breaking and failure",
        Kind::Bool,
    ),
];

const BEAM: &[ParamSpec] = &[
    CRACK[0],
    spec("scene.span", "m", "distance between the supports", POSITIVE),
    spec(
        "scene.notch_length",
        "m",
        "notch depth from the bottom at mid-span",
        NON_NEGATIVE,
    ),
    spec(
        "scene.notch_width",
        "m",
        "notch slot width (points removed)",
        NON_NEGATIVE,
    ),
    spec(
        "scene.patch_width",
        "m",
        "width of the load and support patches",
        POSITIVE,
    ),
    spec(
        "scene.patch_rows",
        "",
        "rows of points in the load and support patches",
        Kind::Int { min: 1, max: 100 },
    ),
    spec(
        "scene.no_fail",
        "",
        "no-fail zones within δ of the load and support patches",
        Kind::Bool,
    ),
    spec(
        "loading.displacement_increment",
        "m",
        "prescribed load-point displacement per increment",
        POSITIVE,
    ),
    spec(
        "loading.max_displacement",
        "m",
        "stop at this load-point displacement",
        POSITIVE,
    ),
    spec(
        "loading.stop_force_fraction",
        "",
        "stop once the force falls below this fraction of the peak",
        FRACTION,
    ),
    spec(
        "solver.adr_tolerance",
        "",
        "ADR residual ‖F_free‖ / ‖reactions‖ per increment",
        POSITIVE,
    ),
    spec(
        "solver.adr_max_iterations",
        "",
        "ADR iterations allowed per increment",
        Kind::Int {
            min: 1,
            max: 100_000_000,
        },
    ),
    spec(
        "solver.adr_extrapolate",
        "",
        "start an increment from the linear extrapolation of the last two equilibria while the force rises (up to the peak)",
        Kind::Bool,
    ),
];

const TENSION: &[ParamSpec] = &[
    spec(
        "loading.load",
        "Pa",
        "traction σ on the top and bottom rows",
        POSITIVE,
    ),
    spec(
        "loading.load_rows",
        "",
        "rows carrying the body force σ/(rows·Δx)",
        Kind::Int { min: 1, max: 1000 },
    ),
    spec(
        "solver.adr_tolerance",
        "",
        "ADR residual ‖F_free‖ / ‖loads‖",
        POSITIVE,
    ),
    spec(
        "solver.adr_max_iterations",
        "",
        "ADR iterations allowed",
        Kind::Int {
            min: 1,
            max: 100_000_000,
        },
    ),
];

const WAVE: &[ParamSpec] = &[
    spec(
        "loading.pulse_velocity",
        "m/s",
        "peak of the initial velocity pulse",
        POSITIVE,
    ),
    spec(
        "loading.pulse_width",
        "m",
        "standard deviation of the Gaussian pulse",
        POSITIVE,
    ),
    spec("loading.end_time", "s", "simulated time", POSITIVE),
];

fn registry(kind: SceneKind) -> &'static [ParamSpec] {
    static CELLS: [OnceLock<Vec<ParamSpec>>; 4] = [
        OnceLock::new(),
        OnceLock::new(),
        OnceLock::new(),
        OnceLock::new(),
    ];
    let (i, own) = match kind {
        SceneKind::NotchedPlate => (0, PLATE),
        SceneKind::ThreePointBending => (1, BEAM),
        SceneKind::TensionPlate => (2, TENSION),
        SceneKind::Wave => (3, WAVE),
    };
    CELLS[i].get_or_init(|| COMMON.iter().chain(own).copied().collect())
}

fn f(k: &'static str, v: f64) -> (&'static str, Value) {
    (k, Value::Float(v))
}

fn material(rho: f64, e: f64, g: f64) -> Vec<(&'static str, Value)> {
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

pub(crate) fn defaults(kind: SceneKind) -> Params {
    let mut d = match kind {
        // Paper §4.2, Table 2.
        SceneKind::NotchedPlate => {
            let mut d = material(2460.0, 13.3e9, 85.0);
            d.extend([
                f("scene.length", 0.1),
                f("scene.height", 0.05),
                f("scene.spacing", 0.25e-3),
                f("scene.notch_length", 0.05),
                f("loading.load", 1.0e6),
                ("loading.load_rows", Value::Int(3)),
                f("loading.end_time", 300e-6),
                ("scene.no_fail", Value::Bool(false)),
                f("metrics.crack_threshold", 0.4),
                f("metrics.sample_interval", 0.5e-6),
            ]);
            d
        }
        // Paper §4.1, Table 1.
        SceneKind::ThreePointBending => {
            let mut d = material(2483.0, 7.2e9, 23.0);
            d.extend([
                f("scene.length", 0.6),
                f("scene.height", 0.1),
                f("scene.spacing", 1e-3),
                f("scene.span", 0.5),
                f("scene.notch_length", 0.04),
                f("scene.notch_width", 0.004),
                f("scene.patch_width", 0.007),
                ("scene.patch_rows", Value::Int(3)),
                ("scene.no_fail", Value::Bool(true)),
                f("metrics.crack_threshold", 0.4),
                f("loading.displacement_increment", 2e-6),
                f("loading.max_displacement", 1e-3),
                f("loading.stop_force_fraction", 0.25),
                f("solver.adr_tolerance", 1e-3),
                ("solver.adr_max_iterations", Value::Int(20_000)),
                ("solver.adr_extrapolate", Value::Bool(true)),
            ]);
            d
        }
        SceneKind::TensionPlate => {
            let mut d = material(2460.0, 13.3e9, 85.0);
            d.extend([
                f("scene.length", 0.05),
                f("scene.height", 0.1),
                f("scene.spacing", 1e-3),
                f("loading.load", 1.0e6),
                ("loading.load_rows", Value::Int(3)),
                f("solver.adr_tolerance", 1e-6),
                ("solver.adr_max_iterations", Value::Int(200_000)),
            ]);
            d
        }
        SceneKind::Wave => {
            let mut d = material(2460.0, 13.3e9, 85.0);
            d.extend([
                f("scene.length", 0.2),
                f("scene.height", 0.1),
                f("scene.spacing", 0.5e-3),
                f("loading.pulse_velocity", 0.1),
                f("loading.pulse_width", 4e-3),
                f("loading.end_time", 40e-6),
            ]);
            d
        }
    };
    d.sort_by_key(|(k, _)| *k);
    Params::new(registry(kind), &d)
}
