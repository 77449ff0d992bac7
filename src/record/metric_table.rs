//! Every metric a study can ask for (SPEC §3), one entry each: records, reports and figures
//! read what a metric is from here. Adding a metric is one entry: its name, label, unit,
//! kind, class, resolution and the function of the finished run that gives its value. The
//! order is the order of `runs.parquet`'s columns when a study asks for every metric.

use crate::record::MetricKind::{Bool, Float, Int};
use crate::record::MetricValue;
use crate::record::metric_def::MetricClass::{Control, Finding, Health, Resolution};
use crate::record::metric_def::Resolution::{
    Carried, CarriedOverRayleigh, PeakInterval, SampleInterval, Spacing,
};
use crate::record::metric_def::{ChartRule, MetricDef, Statistic, Unit};

const MM: Unit = Unit::MM;
const DEG: Unit = Unit::DEGREE;
const ONE: Unit = Unit::ONE;
const M_S: Unit = Unit::M_PER_S;
const MJ: Unit = Unit::MILLIJOULE;
/// A force of the whole thickness, N; figures draw it per mm of thickness.
const NEWTON: Unit = Unit::new("N", "N per mm of thickness", 1.0);
/// The validation scenes' quantity: an axial strain (1) or a wave speed (m/s).
const VALIDATED: Unit = Unit::new(
    "the validated quantity's (strain: 1, wave speed: m/s)",
    "",
    1.0,
);

/// A number, if defined (non-finite numbers are dropped where values are stored).
fn num(x: Option<f64>) -> Option<MetricValue> {
    x.map(MetricValue::Float)
}

/// Every metric, in column order.
pub static METRICS: &[MetricDef] = &[
    MetricDef::new("crack_length", "crack length", MM, Float, Finding, |r| {
        num(r.crack().map(|c| c.crack_length))
    })
    .resolved(Spacing)
    .defined("Longest path through the crack (crack points, load damage ≥ the crack threshold, 8-connected to the notch tip) from the notch tip (SPEC §3)."),
    MetricDef::new("crack_tip_x", "crack tip x", MM, Float, Finding, |r| {
        num(r.crack().and_then(|c| c.crack_tip).map(|p| p.0))
    })
    .resolved(Spacing)
    .defined("x of the crack tip, the far end of the longest path from the notch tip (SPEC §3)."),
    MetricDef::new("crack_tip_y", "crack tip y", MM, Float, Finding, |r| {
        num(r.crack().and_then(|c| c.crack_tip).map(|p| p.1))
    })
    .resolved(Spacing)
    .defined("y of the crack tip, the far end of the longest path from the notch tip (SPEC §3)."),
    MetricDef::new(
        "deflection_angle",
        "deflection of the trunk",
        DEG,
        Float,
        Finding,
        |r| num(r.crack().and_then(|c| c.deflection_angle)),
    )
    .resolved(Carried("deflection_resolution"))
    .defined("Signed angle of a least-squares line along the crack's trunk (from where it leaves the notch to the branch point or tip) to the nominal direction; plate: positive towards +y, beam: towards +x (SPEC §3 rev. 2)."),
    MetricDef::new(
        "abs_deflection",
        "|deflection| of the trunk",
        DEG,
        Float,
        Finding,
        |r| num(r.crack().and_then(|c| c.abs_deflection)),
    )
    .resolved(Carried("deflection_resolution"))
    .defined("|deflection_angle| (SPEC §3).")
    .bounded(0.0, f64::INFINITY),
    // The angle one Δx makes over the fitted trunk: deflections below it are not resolved.
    MetricDef::new(
        "deflection_resolution",
        "resolution of the deflection",
        DEG,
        Float,
        Resolution,
        |r| num(r.crack().and_then(|c| c.deflection_resolution)),
    )
    .defined("The angle one lattice spacing Δx makes over the fitted trunk's length: deflections below it are not resolved (SPEC §3 rev. 2)."),
    // Signed distance of the trunk's end (tip, or branch point) from the notch axis.
    MetricDef::new(
        "lateral_offset",
        "lateral offset of the trunk's end",
        MM,
        Float,
        Finding,
        |r| num(r.crack().and_then(|c| c.lateral_offset)),
    )
    .resolved(Spacing)
    .defined("Signed distance of the trunk's end (tip, or branch point) from the notch axis (SPEC §3 rev. 2)."),
    MetricDef::new(
        "abs_lateral_offset",
        "|lateral offset| of the trunk's end",
        MM,
        Float,
        Finding,
        |r| num(r.crack().and_then(|c| c.lateral_offset).map(f64::abs)),
    )
    .resolved(Spacing)
    .defined("|lateral_offset| (SPEC §3 rev. 2).")
    .bounded(0.0, f64::INFINITY),
    // Branches at the end (0 without a crack): a count, summarised by its mean.
    MetricDef::new(
        "branch_count",
        "branches at the end",
        ONE,
        Int,
        Finding,
        |r| r.crack().map(|c| MetricValue::Int(c.branch_count as i64)),
    )
    .defined("Branches at the end: endpoints of the thinned crack skeleton other than the root, spurs shorter than about 2δ pruned (straight crack 1, one Y-split 2, no crack 0) (SPEC §3)."),
    // Branching is a property of the history: without samples it is undefined.
    MetricDef::new("branched", "P(branched)", ONE, Bool, Finding, |r| {
        r.has_history()
            .then(|| MetricValue::Bool(r.branch_onset().is_some()))
    })
    .from_history()
    .defined("Whether the branch count reaches and stays ≥ 2 from some crack sample on; undefined without crack samples (SPEC §3)."),
    // The first time from which the branch count stays ≥ 2 (dynamic runs only).
    MetricDef::new(
        "branching_time",
        "branching time",
        Unit::MICROSECOND,
        Float,
        Finding,
        |r| num(r.branch_onset().filter(|_| r.dynamic())),
    )
    .resolved(SampleInterval)
    .from_history()
    .defined("First sample time from which the branch count stays ≥ 2; dynamic runs only, null if the crack never branches (SPEC §3)."),
    // Where the first counted branch leaves the main path.
    MetricDef::new(
        "branch_point_x",
        "branch point x",
        MM,
        Float,
        Finding,
        |r| num(r.crack().and_then(|c| c.branch_point).map(|p| p.0)),
    )
    .resolved(Spacing)
    .defined("x where the first counted branch leaves the main path (SPEC §3)."),
    MetricDef::new(
        "branch_point_y",
        "branch point y",
        MM,
        Float,
        Finding,
        |r| num(r.crack().and_then(|c| c.branch_point).map(|p| p.1)),
    )
    .resolved(Spacing)
    .defined("y where the first counted branch leaves the main path (SPEC §3)."),
    MetricDef::new(
        "branch_angle_high",
        "largest branch angle",
        DEG,
        Float,
        Finding,
        |r| num(r.branch_angles().map(|a| a.high)),
    )
    .resolved(Carried("branch_angle_resolution"))
    .defined("Largest of a branched crack's branch angles, each a least-squares line along the branch (SPEC §3 rev. 2)."),
    MetricDef::new(
        "branch_angle_low",
        "smallest branch angle",
        DEG,
        Float,
        Finding,
        |r| num(r.branch_angles().map(|a| a.low)),
    )
    .resolved(Carried("branch_angle_resolution"))
    .defined("Smallest of a branched crack's branch angles, each a least-squares line along the branch (SPEC §3 rev. 2)."),
    MetricDef::new(
        "branch_angle_resolution",
        "resolution of the branch angles",
        DEG,
        Float,
        Resolution,
        |r| num(r.branch_angles().and_then(|a| a.resolution)),
    )
    .defined("The coarser of the two extreme branches' angle resolutions (the angle one Δx makes over the branch's fitted length) (SPEC §3 rev. 2)."),
    MetricDef::new(
        "asymmetry_index",
        "asymmetry index (0 symmetric, 1 one-sided)",
        ONE,
        Float,
        Finding,
        |r| num(r.crack().and_then(|c| c.asymmetry_index)),
    )
    .defined("Crack points compared with their mirror image about the notch axis at a length scale δ: 0 mirror-symmetric, 1 a branch on one side only (SPEC §3 rev. 2).")
    .bounded(0.0, 1.0),
    MetricDef::new(
        "max_crack_speed",
        "largest crack speed",
        M_S,
        Float,
        Finding,
        |r| num(r.speeds().and_then(|s| s.max_crack_speed)),
    )
    .resolved(Carried("max_speed_resolution"))
    .from_history()
    .defined("Largest crack-tip speed of the tip history, fitted over a crack advance of at least 2δ (SPEC §3 rev. 2)."),
    MetricDef::new(
        "mean_crack_speed",
        "mean crack speed",
        M_S,
        Float,
        Finding,
        |r| num(r.speeds().and_then(|s| s.mean_crack_speed)),
    )
    .resolved(Carried("mean_speed_resolution"))
    .from_history()
    .defined("Mean crack-tip speed over the tip history, fitted over a crack advance of at least 2δ (SPEC §3 rev. 2)."),
    MetricDef::new(
        "max_speed_resolution",
        "resolution of the largest speed",
        M_S,
        Float,
        Resolution,
        |r| num(r.speeds().and_then(|s| s.max_speed_resolution)),
    )
    .from_history()
    .defined("The bound on the fastest window's slope from the sampling interval τ and Δx (a least-squares slope of onsets within ±(v·τ + Δx)/2): differences below it are not resolved (SPEC §3 rev. 2)."),
    MetricDef::new(
        "mean_speed_resolution",
        "resolution of the mean speed",
        M_S,
        Float,
        Resolution,
        |r| num(r.speeds().and_then(|s| s.mean_speed_resolution)),
    )
    .from_history()
    .defined("(Δx + v·τ)/T: the mean speed's uncertainty from its end points, uncertain by Δx in length and τ in time, over the growth time T (SPEC §3 rev. 2)."),
    MetricDef::new(
        "max_speed_ratio",
        "largest crack speed / Rayleigh speed",
        ONE,
        Float,
        Finding,
        |r| {
            let v = r.speeds().and_then(|s| s.max_crack_speed);
            num(crate::metrics::speed_ratio(v, r.rayleigh_speed()))
        },
    )
    .resolved(CarriedOverRayleigh("max_speed_resolution"))
    .from_history()
    .defined("max_crack_speed / c_R, the material's Rayleigh speed (SPEC §3)."),
    MetricDef::new(
        "mean_speed_ratio",
        "mean crack speed / Rayleigh speed",
        ONE,
        Float,
        Finding,
        |r| {
            let v = r.speeds().and_then(|s| s.mean_crack_speed);
            num(crate::metrics::speed_ratio(v, r.rayleigh_speed()))
        },
    )
    .resolved(CarriedOverRayleigh("mean_speed_resolution"))
    .from_history()
    .defined("mean_crack_speed / c_R, the material's Rayleigh speed (SPEC §3)."),
    // Quasi-static: the largest force of the curve.
    MetricDef::new("peak_load", "peak load", NEWTON, Float, Finding, |r| {
        num(r.outcome.peak_load)
    })
    .charted(ChartRule::PerMmOfThickness)
    .defined("Quasi-static scenes: the largest force of the force–displacement curve, over the whole thickness (SPEC §3)."),
    MetricDef::new(
        "displacement_at_peak",
        "load-point displacement at the peak",
        MM,
        Float,
        Finding,
        |r| num(r.outcome.displacement_at_peak),
    )
    .resolved(PeakInterval)
    .defined("Quasi-static scenes: the load-point displacement at the peak load (SPEC §3)."),
    // Energy of the bonds at the moment they broke.
    MetricDef::new(
        "dissipated_energy",
        "dissipated energy",
        MJ,
        Float,
        Finding,
        |r| num(Some(r.outcome.energies.dissipated)),
    )
    .defined("Energy the bonds held when they broke, summed over the run (SPEC §3, §1.8)."),
    // The energy balance error (SPEC §1.8).
    MetricDef::new(
        "energy_error",
        "energy balance error (relative)",
        ONE,
        Float,
        Health,
        |r| num(Some(r.outcome.energy_error)),
    )
    .defined("Relative energy balance error of the run: numerical health, not a finding (SPEC §1.8, §3 rev. 2)."),
    // Quasi-static: the energy that left between equilibria (crack jumps, ADR damping).
    MetricDef::new(
        "damped_energy",
        "energy released between equilibria",
        MJ,
        Float,
        Health,
        |r| num(r.outcome.damped_energy),
    )
    .defined("Quasi-static scenes: the energy that left between equilibria (crack jumps, the fictitious damping of ADR), kept apart from the energy balance (SPEC §3 rev. 2)."),
    // Mean `damage` at t = 0: ≈ M by construction.
    MetricDef::new(
        "initial_damage",
        "initial damage (mean)",
        ONE,
        Float,
        Control,
        |r| num(Some(r.outcome.initial_damage)),
    )
    .defined("Mean damage at t = 0: ≈ M by construction, a control (SPEC §3).")
    .bounded(0.0, 1.0),
    MetricDef::new(
        "final_damage",
        "final damage (mean)",
        ONE,
        Float,
        Health,
        |r| num(r.outcome.final_damage.as_ref().map(|d| d.mean_damage())),
    )
    .defined("Mean damage of the final state.")
    .bounded(0.0, 1.0),
    // The material's c_R: the same for every run of a grid point, so not summarised.
    MetricDef::new(
        "rayleigh_speed",
        "Rayleigh speed",
        M_S,
        Float,
        Control,
        |r| num(r.rayleigh_speed()),
    )
    .summarised(Statistic::None)
    .defined("The material's Rayleigh wave speed c_R: a constant of the parameters, not summarised (SPEC §3)."),
    MetricDef::new(
        "max_displacement",
        "largest |u| at the end",
        MM,
        Float,
        Health,
        |r| num(Some(r.outcome.max_displacement)),
    )
    .defined("Largest displacement magnitude |u| of the final state: numerical health."),
    // Any NaN or infinity in the final state or energies.
    MetricDef::new(
        "non_finite",
        "P(non-finite values)",
        ONE,
        Bool,
        Health,
        |r| Some(MetricValue::Bool(r.outcome.non_finite)),
    )
    .defined("Whether any NaN or infinity appeared in the final state or the energies (an `unstable` run, SPEC §3)."),
    // Validation scenes: the measured quantity (strain, wave speed).
    MetricDef::new(
        "validation_value",
        "validation quantity",
        VALIDATED,
        Float,
        Health,
        |r| num(r.outcome.validation.as_ref().map(|v| v.measured)),
    )
    .defined("Validation scenes: the measured quantity (tension-plate: the axial strain; wave: the wave speed) (SPEC §2)."),
    // Validation scenes: measured/expected − 1.
    MetricDef::new(
        "validation_error",
        "validation error (relative)",
        ONE,
        Float,
        Health,
        |r| num(r.outcome.validation.as_ref().map(|v| v.error)),
    )
    .defined("Validation scenes: measured / expected − 1 (tension-plate: ε = σ/E; wave: c_L) (SPEC §2)."),
    // Specimen files (SPEC §2.1): the separate cracks of the final state, longest first.
    MetricDef::new("crack_count", "separate cracks", ONE, Int, Finding, |r| {
        r.specimen()
            .map(|s| MetricValue::Int(s.pieces.len() as i64))
    })
    .defined("Specimen files: the separate cracks (connected sets of crack points) of the final state (SPEC §2.1)."),
    MetricDef::new(
        "longest_crack_length",
        "length of the longest crack",
        MM,
        Float,
        Finding,
        |r| num(r.longest_piece().map(|p| p.length)),
    )
    .resolved(Spacing)
    .defined("Specimen files: the length of the longest separate crack (SPEC §2.1)."),
    MetricDef::new(
        "longest_crack_angle",
        "direction of the longest crack (from +x)",
        DEG,
        Float,
        Finding,
        |r| num(r.longest_piece().map(|p| p.angle)),
    )
    .resolved(Carried("crack_angle_resolution"))
    .defined("Specimen files: the direction of the longest crack from +x, a least-squares line along it (SPEC §2.1)."),
    MetricDef::new(
        "crack_angle_resolution",
        "resolution of the longest crack's direction",
        DEG,
        Float,
        Resolution,
        |r| num(r.longest_piece().map(|p| p.angle_resolution)),
    )
    .defined("Specimen files: the angle one Δx makes over the longest crack's fitted length (SPEC §3 rev. 2)."),
    MetricDef::new(
        "longest_crack_branches",
        "branches of the longest crack",
        ONE,
        Int,
        Finding,
        |r| {
            r.longest_piece()
                .map(|p| MetricValue::Int(p.branches as i64))
        },
    )
    .defined("Specimen files: branches of the longest crack, counted as branch_count is (SPEC §2.1, §3)."),
    // Against the specimen's reference line ([axis]: a Brazilian disc's loaded diameter).
    MetricDef::new(
        "crack_axis_angle",
        "angle of the longest crack to the reference line",
        DEG,
        Float,
        Finding,
        |r| num(r.longest_piece().and_then(|p| p.axis_angle)),
    )
    .resolved(Carried("crack_angle_resolution"))
    .defined("Specimen files: angle of the longest crack to the specimen's reference line (`[axis]`, e.g. a Brazilian disc's loaded diameter) (SPEC §2.1)."),
    MetricDef::new(
        "crack_axis_offset",
        "RMS distance of the longest crack from the reference line",
        MM,
        Float,
        Finding,
        |r| num(r.longest_piece().and_then(|p| p.axis_offset)),
    )
    .resolved(Spacing)
    .defined("Specimen files: RMS distance of the longest crack's points from the reference line (SPEC §2.1)."),
    // The cracks leaving the watched flaw tips: the mean kink angle over the tips that have one.
    MetricDef::new(
        "kink_angle",
        "direction of the cracks from the flaw tips, whole trunk (mean)",
        DEG,
        Float,
        Finding,
        |r| {
            num(r
                .kinks()
                .map(|k| k.iter().map(|k| k.angle).sum::<f64>() / k.len() as f64))
        },
    )
    .resolved(Carried("kink_resolution"))
    .defined("Specimen files: the direction of the whole trunk of the crack leaving each watched flaw tip, averaged over the tips that have one (SPEC §2.1)."),
    MetricDef::new(
        "kink_resolution",
        "resolution of the kink angle (coarsest tip)",
        DEG,
        Float,
        Resolution,
        |r| {
            num(r
                .kinks()
                .map(|k| k.iter().map(|k| k.resolution).fold(0.0, f64::max)))
        },
    )
    .defined("Specimen files: the angle one Δx makes over the shortest fitted kink, the coarsest tip's (SPEC §3 rev. 2)."),
    // The direction at δ to 3δ from the tip: what a fracture criterion predicts.
    MetricDef::new(
        "initial_kink_angle",
        "initial kink angle at the flaw tips, δ–3δ (mean)",
        DEG,
        Float,
        Finding,
        |r| {
            let k: Vec<(f64, f64)> = r.kinks()?.iter().filter_map(|k| k.initial).collect();
            num((!k.is_empty()).then(|| k.iter().map(|k| k.0).sum::<f64>() / k.len() as f64))
        },
    )
    .resolved(Carried("initial_kink_resolution"))
    .defined("Specimen files: the crack's direction between δ and 3δ from each watched flaw tip (what a fracture criterion predicts), averaged over the tips (SPEC §2.1)."),
    MetricDef::new(
        "initial_kink_resolution",
        "resolution of the initial kink angle",
        DEG,
        Float,
        Resolution,
        |r| {
            let k: Vec<(f64, f64)> = r.kinks()?.iter().filter_map(|k| k.initial).collect();
            num(k.iter().map(|k| k.1).reduce(f64::max))
        },
    )
    .defined("Specimen files: the resolution of the initial kink angle, the coarsest tip's (SPEC §3 rev. 2)."),
    MetricDef::new(
        "kinked_tips",
        "flaw tips with a crack",
        ONE,
        Int,
        Finding,
        |r| {
            r.specimen()
                .map(|s| MetricValue::Int(s.kinks.iter().filter(|k| k.is_some()).count() as i64))
        },
    )
    .defined("Specimen files: watched flaw tips from which a crack leaves (SPEC §2.1)."),
    // Where damage by loading first appeared.
    MetricDef::new("initiation_x", "initiation x", MM, Float, Finding, |r| {
        num(r.specimen().and_then(|s| s.initiation).map(|p| p.0))
    })
    .resolved(Spacing)
    .defined("Specimen files: x where damage by loading first appeared (SPEC §2.1)."),
    MetricDef::new("initiation_y", "initiation y", MM, Float, Finding, |r| {
        num(r.specimen().and_then(|s| s.initiation).map(|p| p.1))
    })
    .resolved(Spacing)
    .defined("Specimen files: y where damage by loading first appeared (SPEC §2.1)."),
    MetricDef::new(
        "initiation_offset",
        "distance of the initiation from the reference line",
        MM,
        Float,
        Finding,
        |r| num(r.specimen().and_then(|s| s.initiation_offset)),
    )
    .resolved(Spacing)
    .defined("Specimen files: distance of the initiation point from the reference line (SPEC §2.1)."),
    // The opening probe ([[probe]] kind = "opening", a CMOD).
    MetricDef::new(
        "opening_at_peak",
        "opening at the peak load",
        MM,
        Float,
        Finding,
        |r| num(r.specimen().and_then(|s| s.opening_at_peak)),
    )
    .defined("Specimen files: the opening probe's value (`[[probe]] kind = \"opening\"`, a CMOD) at the peak load (SPEC §2.1)."),
    MetricDef::new("max_opening", "largest opening", MM, Float, Finding, |r| {
        num(r.specimen().and_then(|s| s.max_opening))
    })
    .defined("Specimen files: the largest value of the opening probe over the run (SPEC §2.1)."),
];
