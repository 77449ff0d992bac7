//! Crack metrics measured on lattice damage fields (SPEC §3).
//!
//! Every metric is a function of one `load_damage` field ([`Field2D`]) and a description
//! of where the crack starts and which way it is expected to run ([`CrackGeometry`]), or of a
//! time series of such results. The definitions, and why they are what they are:
//!
//! - **Crack points** are present points with `load_damage` ≥ threshold (default 0.4). A
//!   point next to a clean straight crack loses about 45 % of its (volume-weighted) bonds at
//!   m = 6, the next row about 34 %, so 0.4 marks the two rows that straddle a sharp crack and
//!   leaves out the diffuse damage around it. A real crack is therefore a band at least two
//!   points wide.
//! - **The crack** is the set of crack points 8-connected to the notch tip. The seeds are the
//!   crack points within `notch_half_width + 2·Δx` of the tip: the tip may lie between points
//!   (plate: its nearest points are 0.71·Δx away) or on the end face of a slot (beam: the slot
//!   corners are 2 mm from the tip). If the seeds fall into several components (a point of
//!   noise damage next to the notch), the largest is the crack. Damage not connected to it
//!   (isolated broken-bond clusters, cracks elsewhere) is not "the crack"; every metric below
//!   uses the crack only.
//! - **Cleaning for the geometry** (not for the asymmetry index, which uses the crack as is):
//!   one-point-wide chains hanging from the crack by a single neighbour are removed, up to
//!   k ≈ δ/Δx points each (a PD crack is at least two points wide, so these are noise hairs;
//!   see `crack.rs`), and holes smaller than a horizon disc (π δ²) are filled, since PD cannot
//!   resolve a fragment smaller than its horizon. Larger holes (real fragments) are kept.
//! - **`crack_tip`**: the end of the longest shortest path in the crack from the notch tip,
//!   located robustly as a weighted centroid of the last 4·Δx of that path (see `crack.rs`).
//! - **`crack_length`** (m): length of the main path, from the notch tip along the crack's
//!   centre line (its topology-preserving skeleton, `skeleton.rs`) to the skeleton point
//!   nearest the crack tip and on to the crack tip, measured by chords over k ≈ δ/Δx skeleton
//!   steps so the 8-neighbour staircase does not over-count (8 % at 22.5°). On painted bands
//!   3–4 points wide it is within 1.5·Δx of the painted length at every angle (tests).
//! - **`deflection_angle`** (degrees, signed): the angle from the nominal direction to the
//!   chord from the notch tip to the crack tip, positive towards `positive_side` (beam: +x,
//!   plate: +y). The chord (not the local tangent at the tip) is what the paper reports
//!   ("deflects about 7° to the right") and is insensitive to the ragged last horizon of the
//!   crack. None when there is no crack or the chord is shorter than a horizon: a shorter
//!   crack has no direction PD resolves. **`abs_deflection`** = |angle|.
//! - **`branch_count`**: 0 without a crack, otherwise 1 plus the number of secondary skeleton
//!   branches that protrude at least 2δ beyond the crack at their junction (elder rule, see
//!   `branching.rs`): spurs of ragged bands and of wide damaged zones do not protrude, real
//!   branches do. **`branch_point`**: the junction on the main path nearest the notch where a
//!   counted branch leaves it. A medial-axis junction sits slightly ahead of where the centre
//!   lines of the arms meet: for arms of half-width w at ±α, w(1 − sin α)/(sin α (1 + sin α))
//!   ahead (0.67w for ±30°). **`branch_tips`**: the skeleton end points of the counted
//!   branches, the longest first.
//! - **`branching_time`** ([`branching_time`]): first sample time from which the count stays
//!   ≥ 2 until the end; `branched` is `branching_time.is_some()`.
//! - **`asymmetry_index`** ([`asymmetry_index`]): mirror asymmetry of the crack (the connected
//!   set, before cleaning) about the mirror axis: 0 for a mirror-symmetric crack, 1 for a
//!   one-sided one; None without a crack. The crack rather than all crack points, so that
//!   diffuse damage elsewhere does not dilute the crack's own asymmetry.
//! - **Crack speeds** ([`crack_speeds`]) from the (time, crack_length) history, and the
//!   Rayleigh speed ([`rayleigh_speed`]) to normalise them.
//!
//! Nothing here panics: an inconsistent field is analysed as a field without a crack, and a
//! fully fragmented field (every point a crack point) gives finite answers. The cost is linear
//! in the crack area: about 12–35 ms for a fully damaged 400 × 200 field in a dev build at
//! opt-level 2, well under 1 ms for a single crack.

mod asymmetry;
mod branching;
mod crack;
mod field;
mod rayleigh;
mod skeleton;
mod speed;

pub use asymmetry::asymmetry_index;
pub use branching::branching_time;
pub use field::{CrackGeometry, DEFAULT_CRACK_THRESHOLD, MirrorAxis};
pub use rayleigh::{WaveSpeeds, rayleigh_ratio, rayleigh_speed, wave_speeds};
pub use speed::{CrackSpeeds, crack_speeds, speed_ratio};

use crate::common::Field2D;
use field::CellGrid;

/// Metrics of one damage field. Lengths in m, angles in degrees, points as (x, y) in m.
#[derive(Debug, Clone, PartialEq)]
pub struct CrackMetrics {
    /// Number of lattice points in the crack (connected set, before hole filling).
    pub crack_points: usize,
    /// Length of the main path (0 without a crack).
    pub crack_length: f64,
    /// Far end of the main path.
    pub crack_tip: Option<(f64, f64)>,
    /// Signed deflection of the notch-tip → crack-tip chord from the nominal direction.
    pub deflection_angle: Option<f64>,
    /// |deflection_angle|.
    pub abs_deflection: Option<f64>,
    /// Number of branches (0 without a crack, 1 straight, 2 after one Y-split, ...).
    pub branch_count: usize,
    /// First split along the main path.
    pub branch_point: Option<(f64, f64)>,
    /// Tips of the counted branches, the main tip first.
    pub branch_tips: Vec<(f64, f64)>,
    /// Mirror asymmetry of the crack, in [0, 1].
    pub asymmetry_index: Option<f64>,
}

impl CrackMetrics {
    /// The metrics of a field without a crack.
    pub fn no_crack() -> Self {
        Self {
            crack_points: 0,
            crack_length: 0.0,
            crack_tip: None,
            deflection_angle: None,
            abs_deflection: None,
            branch_count: 0,
            branch_point: None,
            branch_tips: Vec::new(),
            asymmetry_index: None,
        }
    }
}

/// Measures the crack of `field` (see the module documentation for the definitions).
pub fn analyze_crack(field: &Field2D, geometry: &CrackGeometry) -> CrackMetrics {
    let Some(lat) = CellGrid::of(field) else {
        return CrackMetrics::no_crack();
    };
    let dx = lat.dx;
    let delta = if geometry.horizon.is_finite() && geometry.horizon > 0.0 {
        geometry.horizon
    } else {
        0.0
    };
    let half_width = if geometry.notch_half_width.is_finite() {
        geometry.notch_half_width.max(0.0)
    } else {
        0.0
    };

    let mask = crack::crack_mask(field, &lat, geometry.threshold);
    let seed_radius = half_width + 2.0 * dx;
    let (mut member, cells) = crack::connected_crack(&lat, &mask, geometry.notch_tip, seed_radius);
    drop(mask);
    if cells.is_empty() {
        return CrackMetrics::no_crack();
    }
    let crack_points = cells.len();

    let mut indicator = vec![false; field.values.len()];
    for &p in &cells {
        indicator[lat.field_index(p)] = true;
    }
    let asymmetry = asymmetry_index(field, &indicator, geometry.mirror_axis);
    drop(indicator);

    let k = branching::chord_steps(delta, dx);
    let max_hole = (std::f64::consts::PI * (delta / dx).powi(2))
        .floor()
        .max(4.0) as usize;
    let mut cells = crack::trim_hanging_chains(
        &lat,
        &mut member,
        &cells,
        k,
        geometry.notch_tip,
        seed_radius,
    );
    crack::fill_small_holes(&lat, &mut member, &mut cells, max_hole);
    let edge = crack::distance_to_edge(&lat, &cells);
    let Some(tip) = crack::crack_tip(
        &lat,
        &member,
        &cells,
        geometry.notch_tip,
        seed_radius,
        4.0 * dx,
        &edge,
    ) else {
        return CrackMetrics {
            crack_points,
            asymmetry_index: asymmetry,
            ..CrackMetrics::no_crack()
        };
    };
    let skeleton = skeleton::thin(&lat, &mut member, &cells);
    // Inscribed radius at each skeleton point: distance to the nearest non-crack centre less
    // half a spacing (the band's edge lies between the centres).
    let radius: Vec<f64> = skeleton
        .iter()
        .map(|&p| (f64::from(edge[p]) / 1000.0 - 0.5).max(0.0) * dx)
        .collect();
    drop(edge);
    let prune = (2.0 * delta).max(2.0 * dx);
    let Some(b) =
        branching::analyse_skeleton(&lat, &skeleton, &radius, geometry.notch_tip, tip, prune, k)
    else {
        return CrackMetrics {
            crack_points,
            asymmetry_index: asymmetry,
            ..CrackMetrics::no_crack()
        };
    };

    let deflection = deflection_angle(geometry, tip, delta.max(dx));
    CrackMetrics {
        crack_points,
        crack_length: b.length,
        crack_tip: Some(tip),
        deflection_angle: deflection,
        abs_deflection: deflection.map(f64::abs),
        branch_count: b.count,
        branch_point: b.branch_point,
        branch_tips: b.tips,
        asymmetry_index: asymmetry,
    }
}

/// Signed angle (degrees) from the nominal direction to the chord notch tip → `tip`,
/// positive towards the positive side; None for a chord shorter than `min_chord` or a
/// degenerate direction.
fn deflection_angle(geometry: &CrackGeometry, tip: (f64, f64), min_chord: f64) -> Option<f64> {
    let (tx, ty) = geometry.notch_tip;
    let v = (tip.0 - tx, tip.1 - ty);
    let chord = v.0.hypot(v.1);
    if !chord.is_finite() || chord < min_chord {
        return None;
    }
    let (Some(d), Some(s)) = (unit(geometry.direction), unit(geometry.positive_side)) else {
        return None;
    };
    let along = v.0 * d.0 + v.1 * d.1;
    let across = v.0 * s.0 + v.1 * s.1;
    let angle = across.atan2(along).to_degrees();
    angle.is_finite().then_some(angle)
}

/// The unit vector along v, if v is finite and non-zero.
fn unit(v: (f64, f64)) -> Option<(f64, f64)> {
    let n = v.0.hypot(v.1);
    (n > 0.0 && n.is_finite()).then(|| (v.0 / n, v.1 / n))
}
