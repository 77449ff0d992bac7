//! The crack as a scene sees it: where it starts and how it is judged ([`CrackFrame`]), the
//! load-damage threshold of crack points at the run's m ([`crack_threshold`]), and the
//! sampling that serves the scene's stop rule and, on the side, an observer's histories
//! ([`CrackWatch`]).

use crate::common::Field2D;
use crate::metrics::{self, CrackGeometry, CrackMetrics, MirrorAxis};
use crate::scene::spec::{CRACK_THRESHOLD, HORIZON_FACTOR};
use crate::scene::{CrackSample, Observer, ParamError, Params};
use crate::solver::PdSystem;

/// Where the crack starts and how its direction and symmetry are judged (SPEC §3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrackFrame {
    /// The notch tip, m.
    pub notch_tip: (f64, f64),
    /// Half-width of the notch end, m (beam slot: 2 mm; a bond-cut notch: 0).
    pub notch_half_width: f64,
    /// Unit vector of the nominal crack direction (beam: up; plate: +x).
    pub nominal: (f64, f64),
    /// Unit vector towards which a deflection counts as positive (beam: +x; plate: +y).
    pub positive_side: (f64, f64),
    /// Mirror axis: `Horizontal(y)` for the plate, `Vertical(x)` for the beam.
    pub mirror: Mirror,
    /// δ, m.
    pub horizon: f64,
    /// The crack has crossed the specimen when a crack tip leaves this box (x_max, y_min,
    /// y_max), m: the plate's free edges less δ, the beam's top less its no-fail zone.
    pub arrival: (f64, f64, f64),
    /// The region where the crack runs, for figures: (x_min, x_max, y_min, y_max), m (the
    /// beam's ligament, the plate's half beyond the notch).
    pub view: (f64, f64, f64, f64),
    /// The notch, drawn apart from the crack in figures.
    pub notch: NotchShape,
}

/// The shape of a notch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NotchShape {
    /// A slot of deleted points: the rectangle (x_min, x_max, y_min, y_max), m.
    Slot(f64, f64, f64, f64),
    /// A cut of bonds along the segment from `.0` to `.1`, m.
    Cut((f64, f64), (f64, f64)),
}

/// The mirror axis of a crack frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mirror {
    /// The line y = value.
    Horizontal(f64),
    /// The line x = value.
    Vertical(f64),
}

impl CrackFrame {
    /// The metrics' description of this frame at a crack-point threshold.
    pub fn geometry(&self, threshold: f64) -> CrackGeometry {
        CrackGeometry {
            notch_tip: self.notch_tip,
            notch_half_width: self.notch_half_width,
            direction: self.nominal,
            positive_side: self.positive_side,
            mirror_axis: match self.mirror {
                Mirror::Horizontal(y) => MirrorAxis::Horizontal { y },
                Mirror::Vertical(x) => MirrorAxis::Vertical { x },
            },
            horizon: self.horizon,
            threshold,
        }
    }

    /// Whether a crack tip (main or branch) has left the arrival box.
    fn arrived(&self, m: &CrackMetrics) -> bool {
        let (x_max, y_min, y_max) = self.arrival;
        m.crack_tip
            .iter()
            .chain(m.branch_tips.iter())
            .any(|&(x, y)| x >= x_max || y <= y_min || y >= y_max)
    }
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
pub fn crack_threshold(params: &Params) -> Result<f64, ParamError> {
    let m = params.get(&HORIZON_FACTOR)?;
    let t = params.get(&CRACK_THRESHOLD)?;
    Ok(if m == 6.0 {
        t
    } else {
        (t * beside_crack_damage(m) / beside_crack_damage(6.0)).min(1.0)
    })
}

/// The `load_damage` field of the system's current state.
fn load_damage(sys: &PdSystem) -> Field2D {
    let d = sys.damage();
    Field2D {
        nx: d.nx,
        ny: d.ny,
        dx: sys.lattice.dx,
        x0: sys.lattice.x0,
        y0: sys.lattice.y0,
        values: d.load_damage,
        present: d.present,
    }
}

/// Measures the crack of a run as it goes: the scene calls [`CrackWatch::sample`] at its own
/// interval (the plate every `metrics.sample_interval`, the beam every load increment) whatever
/// the caller asked for, so its stop rule never depends on the requested metrics; the observer,
/// if any, sees every sample.
pub(crate) struct CrackWatch<'a> {
    frame: CrackFrame,
    geometry: CrackGeometry,
    observer: Option<&'a mut dyn Observer>,
    /// Samples taken so far.
    pub samples: u64,
}

impl<'a> CrackWatch<'a> {
    pub fn new(frame: CrackFrame, threshold: f64, observer: Option<&'a mut dyn Observer>) -> Self {
        CrackWatch {
            frame,
            geometry: frame.geometry(threshold),
            observer,
            samples: 0,
        }
    }

    /// Measures the crack of the current state, shows it to the observer, and returns whether
    /// it has crossed the specimen (the stop rule).
    pub fn sample(
        &mut self,
        sys: &PdSystem,
        step: u64,
        time: f64,
        load_point: Option<(f64, f64)>,
    ) -> bool {
        let m = metrics::analyze_crack(&load_damage(sys), &self.geometry);
        self.samples += 1;
        if let Some(o) = self.observer.as_deref_mut() {
            o.observe(&CrackSample {
                step,
                time,
                quasi_static: load_point.is_some(),
                crack: &m,
                load_point,
            });
        }
        self.frame.arrived(&m)
    }

    /// The crack of the final state.
    pub fn measure(&self, sys: &PdSystem) -> CrackMetrics {
        metrics::analyze_crack(&load_damage(sys), &self.geometry)
    }
}
