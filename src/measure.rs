//! From a run to its metrics (SPEC §3): the glue between the scenes and [`crate::metrics`].
//!
//! [`CrackObserver`] samples the `load_damage` field during a run, at `metrics.sample_interval`
//! (plate, default 0.5 µs: the resolution of `branching_time` and of the speeds) or at every
//! load increment (beam), analyses it, keeps only the (time, branch count) and
//! (time, crack length) series, and stops the run when the crack has crossed the specimen.
//! [`RunMetrics::of`] then turns the outcome and the series into one value per metric.

use crate::metrics::{self, CrackGeometry, CrackMetrics, MirrorAxis};
use crate::scene::{CrackFrame, Mirror, Observer, Params, RunOutcome, Sample, SceneKind};
use crate::solver::DamageField;

/// The metrics' view of a solver damage field: `load_damage` with the point mask.
pub fn load_damage_field(d: &DamageField, dx: f64, x0: f64, y0: f64) -> crate::common::Field2D {
    crate::common::Field2D {
        nx: d.nx,
        ny: d.ny,
        dx,
        x0,
        y0,
        values: d.load_damage.clone(),
        present: d.present.clone(),
    }
}

pub fn geometry(frame: &CrackFrame, threshold: f64) -> CrackGeometry {
    CrackGeometry {
        notch_tip: frame.notch_tip,
        notch_half_width: frame.notch_half_width,
        direction: frame.nominal,
        positive_side: frame.positive_side,
        mirror_axis: match frame.mirror {
            Mirror::Horizontal(y) => MirrorAxis::Horizontal { y },
            Mirror::Vertical(x) => MirrorAxis::Vertical { x },
        },
        horizon: frame.horizon,
        threshold,
    }
}

/// Samples the crack during a run.
pub struct CrackObserver {
    threshold: f64,
    /// Set from the first sample (the scene knows its frame).
    frame: Option<(CrackFrame, CrackGeometry)>,
    /// Seconds between samples (dynamic) or 0 for every increment (quasi-static).
    sample_interval: f64,
    pub branch_history: Vec<(f64, usize)>,
    pub length_history: Vec<(f64, f64)>,
    pub last: Option<CrackMetrics>,
    pub samples: u64,
}

/// Fraction of a continuous disc family (radius δ = mΔx) beyond a straight line at distance
/// Δx/2 from its centre: the damage of a point beside a straight crack that runs between two
/// rows of points. 0.447 at m = 6, 0.394 at m = 3, 0.460 at m = 8.
fn beside_crack_damage(m: f64) -> f64 {
    let h = (0.5 / m).min(1.0);
    (h.acos() - h * (1.0 - h * h).sqrt()) / std::f64::consts::PI
}

/// The load-damage threshold of crack points for a run: `metrics.crack_threshold` is stated
/// for m = 6 (the paper's) and scaled by the damage a point beside a straight crack has at the
/// run's m against m = 6, so that the same crack is found at every m. A fixed 0.4 would lose
/// every crack below m ≈ 3.2, where that damage is under 0.4 (found by studies/convergence.toml).
/// At m = 6 it is the parameter itself.
pub fn crack_threshold(params: &Params) -> f64 {
    let m = params.f64("scene.horizon_factor");
    let t = params.f64("metrics.crack_threshold");
    if m == 6.0 {
        t
    } else {
        (t * beside_crack_damage(m) / beside_crack_damage(6.0)).min(1.0)
    }
}

impl CrackObserver {
    /// The observer a run of `kind` needs for `metrics`: None when the scene has no crack or
    /// no requested metric needs the history. The plate samples every
    /// `metrics.sample_interval` seconds, the beam at every load increment.
    pub fn for_run(kind: SceneKind, params: &Params, metrics: &MetricSet) -> Option<CrackObserver> {
        if !metrics.needs_history() {
            return None;
        }
        match kind {
            SceneKind::NotchedPlate => Some(CrackObserver::new(
                crack_threshold(params),
                params.f64("metrics.sample_interval"),
            )),
            SceneKind::ThreePointBending => Some(CrackObserver::new(crack_threshold(params), 0.0)),
            SceneKind::TensionPlate | SceneKind::Wave => None,
        }
    }

    pub fn new(threshold: f64, sample_interval: f64) -> CrackObserver {
        CrackObserver {
            threshold,
            frame: None,
            sample_interval,
            branch_history: Vec::new(),
            length_history: Vec::new(),
            last: None,
            samples: 0,
        }
    }

    fn arrived(frame: &CrackFrame, m: &CrackMetrics) -> bool {
        let (x_max, y_min, y_max) = frame.arrival;
        m.crack_tip
            .iter()
            .chain(m.branch_tips.iter())
            .any(|&(x, y)| x >= x_max || y <= y_min || y >= y_max)
    }
}

impl Observer for CrackObserver {
    fn interval(&self, dt: f64) -> u64 {
        if self.sample_interval > 0.0 {
            ((self.sample_interval / dt).round() as u64).max(1)
        } else {
            1
        }
    }

    fn observe(&mut self, s: &Sample) -> Option<String> {
        if self.frame.is_none() {
            let f = s.frame?;
            self.frame = Some((f, geometry(&f, self.threshold)));
        }
        let (frame, geom) = self.frame.as_ref()?;
        let sys = s.system;
        let field = load_damage_field(
            &sys.damage(),
            sys.lattice.dx,
            sys.lattice.x0,
            sys.lattice.y0,
        );
        let m = metrics::analyze_crack(&field, geom);
        let arrived = Self::arrived(frame, &m);
        // Quasi-static runs have no time: the increment number orders the series.
        let t = if self.sample_interval > 0.0 {
            s.time
        } else {
            s.step as f64
        };
        self.branch_history.push((t, m.branch_count));
        self.length_history.push((t, m.crack_length));
        self.samples += 1;
        self.last = Some(m);
        arrived.then(|| "crack reached the boundary".to_string())
    }
}

/// Every metric a study can ask for (SPEC §3), by its column name.
pub const METRICS: [&str; 26] = [
    "crack_length",
    "crack_tip_x",
    "crack_tip_y",
    "deflection_angle",
    "abs_deflection",
    "branch_count",
    "branched",
    "branching_time",
    "branch_point_x",
    "branch_point_y",
    "asymmetry_index",
    "max_crack_speed",
    "mean_crack_speed",
    "max_speed_ratio",
    "mean_speed_ratio",
    "peak_load",
    "displacement_at_peak",
    "dissipated_energy",
    "energy_error",
    "initial_damage",
    "final_damage",
    "rayleigh_speed",
    "max_displacement",
    "non_finite",
    "validation_value",
    "validation_error",
];

/// Metrics that need the crack sampled during the run (a time history), not just at the end.
const HISTORY: [&str; 6] = [
    "branched",
    "branching_time",
    "max_crack_speed",
    "mean_crack_speed",
    "max_speed_ratio",
    "mean_speed_ratio",
];

/// The metrics requested for a run; what they need decides what the run samples.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MetricSet {
    names: Vec<&'static str>,
}

impl MetricSet {
    pub fn all() -> MetricSet {
        MetricSet {
            names: METRICS.to_vec(),
        }
    }

    /// Parses metric names; an unknown one is an error naming the nearest valid name.
    pub fn parse<'a>(names: impl IntoIterator<Item = &'a str>) -> Result<MetricSet, String> {
        let mut out = Vec::new();
        for n in names {
            let n = n.trim();
            match METRICS.iter().find(|m| **m == n) {
                Some(m) => {
                    if !out.contains(m) {
                        out.push(*m)
                    }
                }
                None => {
                    let hint = crate::scene::params::nearest(n, METRICS.iter().copied())
                        .map(|h| format!("; did you mean `{h}`?"))
                        .unwrap_or_default();
                    return Err(format!("unknown metric `{n}`{hint}"));
                }
            }
        }
        Ok(MetricSet { names: out })
    }

    pub fn names(&self) -> &[&'static str] {
        &self.names
    }

    pub fn contains(&self, name: &str) -> bool {
        self.names.contains(&name)
    }

    /// Whether the run must sample the crack during its course (a [`CrackObserver`]); the other
    /// crack metrics come from the final damage field alone.
    pub fn needs_history(&self) -> bool {
        self.names.iter().any(|n| HISTORY.contains(n))
    }
}

/// One value per metric (SPEC §3); None where undefined.
#[derive(Debug, Clone, PartialEq)]
pub struct RunMetrics {
    pub crack_length: Option<f64>,
    pub crack_tip: Option<(f64, f64)>,
    pub deflection_angle: Option<f64>,
    pub abs_deflection: Option<f64>,
    pub branch_count: Option<i64>,
    pub branched: Option<bool>,
    pub branching_time: Option<f64>,
    pub branch_point: Option<(f64, f64)>,
    pub asymmetry_index: Option<f64>,
    pub max_crack_speed: Option<f64>,
    pub mean_crack_speed: Option<f64>,
    pub max_speed_ratio: Option<f64>,
    pub mean_speed_ratio: Option<f64>,
    pub rayleigh_speed: Option<f64>,
    pub peak_load: Option<f64>,
    pub displacement_at_peak: Option<f64>,
    pub dissipated_energy: f64,
    pub energy_error: Option<f64>,
    pub initial_damage: f64,
    /// Mean `damage` at the end.
    pub final_damage: Option<f64>,
    /// Largest |u| at the end, m.
    pub max_displacement: f64,
    /// Any NaN or infinity in the final state or energies.
    pub non_finite: bool,
    /// Validation scenes: the measured quantity (strain, wave speed) and measured/expected − 1.
    pub validation_value: Option<f64>,
    pub validation_error: Option<f64>,
}

impl RunMetrics {
    /// Metrics of a finished run. `crack` is the observer of the run, if one sampled it; the
    /// final crack is analysed from the final damage field either way.
    pub fn of(out: &RunOutcome, crack: Option<&CrackObserver>, threshold: f64) -> RunMetrics {
        let fin: Option<CrackMetrics> = match (&out.frame, &out.final_damage) {
            (Some(frame), Some(d)) => Some(metrics::analyze_crack(
                &load_damage_field(d, out.dx, out.x0, out.y0),
                &geometry(frame, threshold),
            )),
            _ => None,
        };
        let dynamic = out.increments == 0;
        let mat = &out.material;
        let rayleigh = metrics::rayleigh_speed(
            mat.youngs_modulus,
            mat.density,
            mat.plane.poisson_ratio(),
            mat.plane == crate::model::PlaneMode::Stress,
        );
        let (branching_time, speeds) = match crack {
            Some(c) => {
                let bt = metrics::branching_time(&c.branch_history);
                let sp = dynamic.then(|| {
                    metrics::crack_speeds(
                        &c.length_history,
                        3,
                        out.frame.map_or(0.0, |f| f.horizon),
                    )
                });
                (bt, sp)
            }
            None => (None, None),
        };
        let has_history = crack.is_some_and(|c| !c.branch_history.is_empty());
        let crack_length = fin.as_ref().map(|m| m.crack_length);
        RunMetrics {
            crack_length,
            crack_tip: fin.as_ref().and_then(|m| m.crack_tip),
            deflection_angle: fin.as_ref().and_then(|m| m.deflection_angle),
            abs_deflection: fin.as_ref().and_then(|m| m.abs_deflection),
            branch_count: fin.as_ref().map(|m| m.branch_count as i64),
            // Branching is a property of the history: without samples it is undefined.
            branched: has_history.then_some(branching_time.is_some()),
            branching_time: if dynamic { branching_time } else { None },
            branch_point: fin.as_ref().and_then(|m| m.branch_point),
            asymmetry_index: fin.as_ref().and_then(|m| m.asymmetry_index),
            max_crack_speed: speeds.and_then(|s| s.max_crack_speed),
            mean_crack_speed: speeds.and_then(|s| s.mean_crack_speed),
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
            initial_damage: out.initial_damage,
            final_damage: out.final_damage.as_ref().map(|d| d.mean_damage()),
            max_displacement: out.max_displacement,
            non_finite: out.non_finite,
            validation_value: out.validation.as_ref().map(|v| v.measured),
            validation_error: out.validation.as_ref().map(|v| v.error),
        }
    }
}
