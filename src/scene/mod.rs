//! Scenes: a geometry with its loading and default parameters (SPEC §2).
//!
//! - `notched-plate`: the paper's §4.2 plate, dynamic step traction;
//! - `three-point-bending`: the paper's §4.1 beam, quasi-static by adaptive dynamic relaxation;
//! - `tension-plate`: uniaxial tension to static equilibrium, for validation (ε = σ/E);
//! - `wave`: a plane longitudinal pulse, for validation (c_L = √(E/(ρ(1−ν²)))).
//!
//! A scene turns its [`Params`] into a [`crate::solver::PdSystem`] and a driver, runs it, and
//! returns a [`RunOutcome`]. It computes only what its driver and the caller's requests need.

pub mod beam;
pub mod params;
pub mod plate;
pub mod run;
pub mod snapshot;
pub mod specs;
pub mod validation;
pub mod warnings;

pub use params::{ParamError, Params, Value};
pub use run::{Observer, RunOutcome, RunRequest, Sample, Status};
pub use snapshot::{Snapshot, SnapshotAt};

use std::fmt;

/// The built-in scenes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SceneKind {
    NotchedPlate,
    ThreePointBending,
    TensionPlate,
    Wave,
}

impl SceneKind {
    pub const ALL: [SceneKind; 4] = [
        SceneKind::NotchedPlate,
        SceneKind::ThreePointBending,
        SceneKind::TensionPlate,
        SceneKind::Wave,
    ];

    pub fn name(self) -> &'static str {
        match self {
            SceneKind::NotchedPlate => "notched-plate",
            SceneKind::ThreePointBending => "three-point-bending",
            SceneKind::TensionPlate => "tension-plate",
            SceneKind::Wave => "wave",
        }
    }

    /// Parses a scene name; the error lists the valid names and the nearest one.
    pub fn parse(name: &str) -> Result<SceneKind, ParamError> {
        SceneKind::ALL
            .iter()
            .copied()
            .find(|k| k.name() == name)
            .ok_or_else(|| {
                let names: Vec<&str> = SceneKind::ALL.iter().map(|k| k.name()).collect();
                let hint = params::nearest(name, names.iter().copied())
                    .map(|n| format!("; did you mean `{n}`?"))
                    .unwrap_or_default();
                ParamError::new(
                    "study.scene",
                    format!(
                        "unknown scene `{name}` (built in: {}){hint}",
                        names.join(", ")
                    ),
                )
            })
    }

    /// The scene's parameters at their defaults (the paper's values for the paper's scenes).
    pub fn defaults(self) -> Params {
        specs::defaults(self)
    }
}

impl fmt::Display for SceneKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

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
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mirror {
    Horizontal(f64),
    Vertical(f64),
}
