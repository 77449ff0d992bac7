//! One value per metric of a finished run (SPEC §3), from its outcome and, where needed, its
//! crack history.

use crate::metrics;
use crate::record::{CrackHistory, MetricValue};
use crate::scene::RunOutcome;

/// One value per metric (SPEC §3); None where undefined.
#[derive(Debug, Clone, PartialEq)]
pub struct RunMetrics {
    /// Length of the main crack path, m.
    pub crack_length: Option<f64>,
    /// The main crack tip, m.
    pub crack_tip: Option<(f64, f64)>,
    /// Signed deflection from the nominal direction, degrees.
    pub deflection_angle: Option<f64>,
    /// |deflection_angle|, degrees.
    pub abs_deflection: Option<f64>,
    /// The angle one Δx makes over the fitted trunk, degrees: deflections below it are not
    /// resolved by the lattice.
    pub deflection_resolution: Option<f64>,
    /// Signed distance of the trunk's end (tip, or branch point) from the notch axis, m.
    pub lateral_offset: Option<f64>,
    /// Branches at the end (0 without a crack).
    pub branch_count: Option<i64>,
    /// Whether the crack branched (from the history).
    pub branched: Option<bool>,
    /// First time from which the branch count stays ≥ 2, s.
    pub branching_time: Option<f64>,
    /// Where the first counted branch leaves the main path, m.
    pub branch_point: Option<(f64, f64)>,
    /// With two or more branches: the largest and the smallest branch angle, degrees.
    pub branch_angles: Option<(f64, f64)>,
    /// The coarser of the two branch angles' resolutions, degrees.
    pub branch_angle_resolution: Option<f64>,
    /// Mirror asymmetry of the crack, in [0, 1].
    pub asymmetry_index: Option<f64>,
    /// Largest crack speed, m/s.
    pub max_crack_speed: Option<f64>,
    /// Mean crack speed, m/s.
    pub mean_crack_speed: Option<f64>,
    /// Resolution of the largest speed, m/s.
    pub max_speed_resolution: Option<f64>,
    /// Resolution of the mean speed, m/s.
    pub mean_speed_resolution: Option<f64>,
    /// max_crack_speed / c_R.
    pub max_speed_ratio: Option<f64>,
    /// mean_crack_speed / c_R.
    pub mean_speed_ratio: Option<f64>,
    /// The material's Rayleigh speed c_R, m/s.
    pub rayleigh_speed: Option<f64>,
    /// Quasi-static: the largest force, N.
    pub peak_load: Option<f64>,
    /// Quasi-static: the load-point displacement at the peak, m.
    pub displacement_at_peak: Option<f64>,
    /// Energy of the bonds at the moment they broke, J.
    pub dissipated_energy: f64,
    /// The energy balance error (SPEC §1.8).
    pub energy_error: Option<f64>,
    /// Quasi-static: the energy that left between equilibria (crack jumps, ADR damping), J.
    pub damped_energy: Option<f64>,
    /// Mean `damage` at t = 0.
    pub initial_damage: f64,
    /// Mean `damage` at the end.
    pub final_damage: Option<f64>,
    /// Largest |u| at the end, m.
    pub max_displacement: f64,
    /// Any NaN or infinity in the final state or energies.
    pub non_finite: bool,
    /// Validation scenes: the measured quantity (strain, wave speed) and measured/expected − 1.
    pub validation_value: Option<f64>,
    /// Validation scenes: measured/expected − 1.
    pub validation_error: Option<f64>,
}

impl RunMetrics {
    /// Metrics of a finished run. `crack` is the history the run's observer kept, if one was
    /// needed; the final crack is the one the scene measured.
    pub fn of(out: &RunOutcome, crack: Option<&CrackHistory>) -> RunMetrics {
        let fin = out.crack.as_ref();
        let dynamic = out.increments == 0;
        let mat = &out.material;
        let rayleigh = metrics::rayleigh_speed(
            mat.youngs_modulus,
            mat.density,
            mat.plane.poisson_ratio(),
            mat.plane == crate::model::PlaneMode::Stress,
        );
        // Speeds are fitted over windows of at least 2δ of crack advance (SPEC §3 revision 2);
        // a quasi-static history is ordered by increment, not time, and has no speed.
        let fit = metrics::SpeedFit::for_horizon(out.frame.map_or(0.0, |f| f.horizon), out.dx);
        let (branching_time, speeds) = match crack {
            Some(c) => {
                let bt = metrics::branching_time(&c.branch_history);
                let sp = dynamic.then(|| metrics::fit_crack_speeds(&c.length_history, &fit));
                (bt, sp)
            }
            None => (None, None),
        };
        let speeds = speeds.as_ref();
        // The two branches that bound the crack's spread: the largest and smallest angle.
        let angles: Vec<(f64, Option<f64>)> = fin
            .map(|m| {
                m.branches
                    .iter()
                    .filter_map(|b| b.angle.map(|a| (a, b.angle_resolution)))
                    .collect()
            })
            .unwrap_or_default();
        let high = angles.iter().copied().max_by(|a, b| a.0.total_cmp(&b.0));
        let low = angles.iter().copied().min_by(|a, b| a.0.total_cmp(&b.0));
        let (branch_angles, branch_angle_resolution) = match (high, low) {
            (Some(h), Some(l)) if angles.len() >= 2 => (
                Some((h.0, l.0)),
                h.1.zip(l.1).map(|(a, b)| a.max(b)).or(h.1).or(l.1),
            ),
            _ => (None, None),
        };
        let has_history = crack.is_some_and(|c| !c.branch_history.is_empty());
        let crack_length = fin.map(|m| m.crack_length);
        RunMetrics {
            crack_length,
            crack_tip: fin.and_then(|m| m.crack_tip),
            deflection_angle: fin.and_then(|m| m.deflection_angle),
            abs_deflection: fin.and_then(|m| m.abs_deflection),
            deflection_resolution: fin.and_then(|m| m.deflection_resolution),
            lateral_offset: fin.and_then(|m| m.lateral_offset),
            branch_count: fin.map(|m| m.branch_count as i64),
            // Branching is a property of the history: without samples it is undefined.
            branched: has_history.then_some(branching_time.is_some()),
            branching_time: if dynamic { branching_time } else { None },
            branch_point: fin.and_then(|m| m.branch_point),
            branch_angles,
            branch_angle_resolution,
            asymmetry_index: fin.and_then(|m| m.asymmetry_index),
            max_crack_speed: speeds.and_then(|s| s.max_crack_speed),
            mean_crack_speed: speeds.and_then(|s| s.mean_crack_speed),
            max_speed_resolution: speeds.and_then(|s| s.max_speed_resolution),
            mean_speed_resolution: speeds.and_then(|s| s.mean_speed_resolution),
            max_speed_ratio: metrics::speed_ratio(speeds.and_then(|s| s.max_crack_speed), rayleigh),
            mean_speed_ratio: metrics::speed_ratio(
                speeds.and_then(|s| s.mean_crack_speed),
                rayleigh,
            ),
            rayleigh_speed: rayleigh,
            peak_load: out.peak_load,
            displacement_at_peak: out.displacement_at_peak,
            dissipated_energy: out.energies.dissipated,
            energy_error: out.energy_error.is_finite().then_some(out.energy_error),
            damped_energy: out.damped_energy,
            initial_damage: out.initial_damage,
            final_damage: out.final_damage.as_ref().map(|d| d.mean_damage()),
            max_displacement: out.max_displacement,
            non_finite: out.non_finite,
            validation_value: out.validation.as_ref().map(|v| v.measured),
            validation_error: out.validation.as_ref().map(|v| v.error),
        }
    }
}

fn f(v: Option<f64>) -> Option<MetricValue> {
    v.filter(|x| x.is_finite()).map(MetricValue::Float)
}

/// The value of a named metric ([`crate::record::METRICS`]); None where undefined or not finite.
pub fn metric_value(m: &RunMetrics, name: &str) -> Option<MetricValue> {
    match name {
        "crack_length" => f(m.crack_length),
        "crack_tip_x" => f(m.crack_tip.map(|p| p.0)),
        "crack_tip_y" => f(m.crack_tip.map(|p| p.1)),
        "deflection_angle" => f(m.deflection_angle),
        "abs_deflection" => f(m.abs_deflection),
        "deflection_resolution" => f(m.deflection_resolution),
        "lateral_offset" => f(m.lateral_offset),
        "abs_lateral_offset" => f(m.lateral_offset.map(f64::abs)),
        "branch_count" => m.branch_count.map(MetricValue::Int),
        "branched" => m.branched.map(MetricValue::Bool),
        "branching_time" => f(m.branching_time),
        "branch_point_x" => f(m.branch_point.map(|p| p.0)),
        "branch_point_y" => f(m.branch_point.map(|p| p.1)),
        "branch_angle_high" => f(m.branch_angles.map(|a| a.0)),
        "branch_angle_low" => f(m.branch_angles.map(|a| a.1)),
        "branch_angle_resolution" => f(m.branch_angle_resolution),
        "asymmetry_index" => f(m.asymmetry_index),
        "max_crack_speed" => f(m.max_crack_speed),
        "mean_crack_speed" => f(m.mean_crack_speed),
        "max_speed_resolution" => f(m.max_speed_resolution),
        "mean_speed_resolution" => f(m.mean_speed_resolution),
        "max_speed_ratio" => f(m.max_speed_ratio),
        "mean_speed_ratio" => f(m.mean_speed_ratio),
        "peak_load" => f(m.peak_load),
        "displacement_at_peak" => f(m.displacement_at_peak),
        "dissipated_energy" => f(Some(m.dissipated_energy)),
        "energy_error" => f(m.energy_error),
        "damped_energy" => f(m.damped_energy),
        "initial_damage" => f(Some(m.initial_damage)),
        "final_damage" => f(m.final_damage),
        "rayleigh_speed" => f(m.rayleigh_speed),
        "max_displacement" => f(Some(m.max_displacement)),
        "non_finite" => Some(MetricValue::Bool(m.non_finite)),
        "validation_value" => f(m.validation_value),
        "validation_error" => f(m.validation_error),
        _ => None,
    }
}
