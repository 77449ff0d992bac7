//! One value per metric of a finished run (SPEC §3), from its outcome and, where needed, its
//! crack history: every entry of [`METRICS`] evaluated once ([`MetricValues`]), and the same
//! values as typed fields for the readers that name them (the scene command's line, its
//! `summary.json`, the paper figures' verdicts).

use crate::record::{CrackHistory, Finished, METRICS, MetricValue, metric};
use crate::scene::RunOutcome;

/// The value of every metric of [`METRICS`] for one run, in table order; None where
/// undefined or not finite.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricValues {
    values: Vec<Option<MetricValue>>,
}

impl MetricValues {
    /// Every metric of a finished run. `crack` is the history the run's observer kept, if one
    /// was needed; the final crack is the one the scene measured.
    pub fn of(out: &RunOutcome, crack: Option<&CrackHistory>) -> MetricValues {
        let run = Finished::new(out, crack);
        let finite = |v: MetricValue| match v {
            MetricValue::Float(x) if !x.is_finite() => None,
            v => Some(v),
        };
        MetricValues {
            values: METRICS
                .iter()
                .map(|m| (m.value)(&run).and_then(finite))
                .collect(),
        }
    }

    /// The value of the metric called `name`; None where undefined, not finite, or no metric.
    pub fn get(&self, name: &str) -> Option<&MetricValue> {
        let i = METRICS.iter().position(|m| m.name == name)?;
        self.values.get(i)?.as_ref()
    }

    /// The value of a metric the code names ([`RunMetrics`]'s fields): a name that is no
    /// metric of the table is a mistake of the code, caught by any test that builds them.
    fn named(&self, name: &str) -> Option<&MetricValue> {
        debug_assert!(metric(name).is_some(), "`{name}` is no metric of the table");
        self.get(name)
    }

    fn float(&self, name: &str) -> Option<f64> {
        match *self.named(name)? {
            MetricValue::Float(x) => Some(x),
            MetricValue::Int(i) => Some(i as f64),
            MetricValue::Bool(_) => None,
        }
    }

    fn int(&self, name: &str) -> Option<i64> {
        match *self.named(name)? {
            MetricValue::Int(i) => Some(i),
            _ => None,
        }
    }

    fn flag(&self, name: &str) -> Option<bool> {
        match *self.named(name)? {
            MetricValue::Bool(b) => Some(b),
            _ => None,
        }
    }
}

/// The metrics of a run as typed fields (SPEC §3), read off its [`MetricValues`]; None
/// where undefined, NaN for an always-defined number that was not finite.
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
    /// Every metric's value, the fields' source.
    pub values: MetricValues,
}

impl RunMetrics {
    /// Metrics of a finished run. `crack` is the history the run's observer kept, if one was
    /// needed; the final crack is the one the scene measured.
    pub fn of(out: &RunOutcome, crack: Option<&CrackHistory>) -> RunMetrics {
        let v = MetricValues::of(out, crack);
        let f = |n: &str| v.float(n);
        let pair = |x: &str, y: &str| f(x).zip(f(y));
        let always = |n: &str| f(n).unwrap_or(f64::NAN);
        RunMetrics {
            crack_length: f("crack_length"),
            crack_tip: pair("crack_tip_x", "crack_tip_y"),
            deflection_angle: f("deflection_angle"),
            abs_deflection: f("abs_deflection"),
            deflection_resolution: f("deflection_resolution"),
            lateral_offset: f("lateral_offset"),
            branch_count: v.int("branch_count"),
            branched: v.flag("branched"),
            branching_time: f("branching_time"),
            branch_point: pair("branch_point_x", "branch_point_y"),
            branch_angles: pair("branch_angle_high", "branch_angle_low"),
            branch_angle_resolution: f("branch_angle_resolution"),
            asymmetry_index: f("asymmetry_index"),
            max_crack_speed: f("max_crack_speed"),
            mean_crack_speed: f("mean_crack_speed"),
            max_speed_resolution: f("max_speed_resolution"),
            mean_speed_resolution: f("mean_speed_resolution"),
            max_speed_ratio: f("max_speed_ratio"),
            mean_speed_ratio: f("mean_speed_ratio"),
            rayleigh_speed: f("rayleigh_speed"),
            peak_load: f("peak_load"),
            displacement_at_peak: f("displacement_at_peak"),
            dissipated_energy: always("dissipated_energy"),
            energy_error: f("energy_error"),
            damped_energy: f("damped_energy"),
            initial_damage: always("initial_damage"),
            final_damage: f("final_damage"),
            max_displacement: always("max_displacement"),
            non_finite: v.flag("non_finite").unwrap_or(true),
            validation_value: f("validation_value"),
            validation_error: f("validation_error"),
            values: v,
        }
    }
}

/// The value of a named metric ([`METRICS`]); None where undefined, not finite, or not a
/// metric.
pub fn metric_value(m: &RunMetrics, name: &str) -> Option<MetricValue> {
    m.values.get(name).cloned()
}
