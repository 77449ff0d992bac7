//! One damage field in, its crack metrics out: the pipeline of the module documentation
//! (crack points, the crack, cleaning, tip, skeleton, branches, directions, asymmetry).

use super::asymmetry::asymmetry_index;
use super::direction::{LineFit, fit_direction, lateral_offset};
use super::field::{CellGrid, CrackGeometry};
use super::{branching, crack, skeleton};
use crate::common::Field2D;

/// Direction of one counted branch of a branched crack.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchDirection {
    /// The branch's tip (skeleton end point), m.
    pub tip: (f64, f64),
    /// Angle (degrees, signed like `deflection_angle`) of the least-squares line along the
    /// branch, from where it leaves the crack to its tip; None when that fit is shorter than δ.
    pub angle: Option<f64>,
    /// atan(Δx / fit_length), degrees: the angle that one lattice spacing makes over the fit.
    pub angle_resolution: Option<f64>,
    /// Extent of the branch's points along its fitted line (m).
    pub fit_length: Option<f64>,
    /// Signed distance (m) of the tip from the notch axis, positive towards `positive_side`.
    pub lateral_offset: Option<f64>,
}

/// Metrics of one damage field. Lengths in m, angles in degrees, points as (x, y) in m.
#[derive(Debug, Clone, PartialEq)]
pub struct CrackMetrics {
    /// Number of lattice points in the crack (connected set with its bridged gaps, before
    /// hole filling).
    pub crack_points: usize,
    /// Length of the main path (0 without a crack); resolution `spacing`.
    pub crack_length: f64,
    /// Far end of the main path; resolution `spacing`.
    pub crack_tip: Option<(f64, f64)>,
    /// Signed angle of the trunk's least-squares line from the nominal direction; None when
    /// the trunk is shorter than δ.
    pub deflection_angle: Option<f64>,
    /// |deflection_angle|.
    pub abs_deflection: Option<f64>,
    /// Resolution of `deflection_angle`: atan(Δx / trunk_length), degrees.
    pub deflection_resolution: Option<f64>,
    /// Extent of the trunk along its fitted line (m), from where the crack leaves the notch to
    /// the branch point or the tip.
    pub trunk_length: Option<f64>,
    /// Where the crack leaves the notch: the first skeleton point of the main path.
    pub trunk_start: Option<(f64, f64)>,
    /// Signed distance (m) from the notch axis of the trunk's end (the crack tip, or the branch
    /// point of a branched crack), positive towards `positive_side`; resolution `spacing`.
    pub lateral_offset: Option<f64>,
    /// Number of branches (0 without a crack, 1 straight, 2 after one Y-split, ...).
    pub branch_count: usize,
    /// First split along the main path.
    pub branch_point: Option<(f64, f64)>,
    /// Tips of the counted branches, the main tip first.
    pub branch_tips: Vec<(f64, f64)>,
    /// With two or more branches, each branch's direction, in `branch_tips` order; empty for
    /// an unbranched crack (its direction is the trunk's).
    pub branches: Vec<BranchDirection>,
    /// Mirror asymmetry of the crack at scale `asymmetry_scale`, in [0, 1].
    pub asymmetry_index: Option<f64>,
    /// Length scale ℓ of the asymmetry index (m).
    pub asymmetry_scale: f64,
    /// Lattice spacing Δx (m), the resolution of lengths, positions and offsets (0 for a field
    /// that could not be analysed).
    pub spacing: f64,
}

impl CrackMetrics {
    /// The metrics of a field without a crack (scales and resolutions 0).
    pub fn no_crack() -> Self {
        Self {
            crack_points: 0,
            crack_length: 0.0,
            crack_tip: None,
            deflection_angle: None,
            abs_deflection: None,
            deflection_resolution: None,
            trunk_length: None,
            trunk_start: None,
            lateral_offset: None,
            branch_count: 0,
            branch_point: None,
            branch_tips: Vec::new(),
            branches: Vec::new(),
            asymmetry_index: None,
            asymmetry_scale: 0.0,
            spacing: 0.0,
        }
    }
}

/// Whether a measured value is larger than its resolution: `Some(false)` means "below the
/// lattice resolution" (an effect the lattice does not resolve), None when either is unknown.
pub fn exceeds_resolution(value: Option<f64>, resolution: Option<f64>) -> Option<bool> {
    match (value, resolution) {
        (Some(v), Some(r)) if v.is_finite() && r.is_finite() => Some(v.abs() > r),
        _ => None,
    }
}

/// Measures the crack of `field` with the asymmetry at the horizon's scale (ℓ = δ, the
/// pipeline's default); see the module documentation for the definitions.
pub fn analyze_crack(field: &Field2D, geometry: &CrackGeometry) -> CrackMetrics {
    analyze_crack_at_scale(field, geometry, geometry.horizon)
}

/// Measures the crack of `field`, its asymmetry at length scale `asymmetry_scale` (m; a
/// non-finite or negative value is taken as 0).
pub fn analyze_crack_at_scale(
    field: &Field2D,
    geometry: &CrackGeometry,
    asymmetry_scale: f64,
) -> CrackMetrics {
    let Some(lat) = CellGrid::of(field) else {
        return CrackMetrics::no_crack();
    };
    let dx = lat.dx;
    let scale = if asymmetry_scale.is_finite() {
        asymmetry_scale.max(0.0)
    } else {
        0.0
    };
    let empty = CrackMetrics {
        asymmetry_scale: scale,
        spacing: dx,
        ..CrackMetrics::no_crack()
    };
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
    let weak = crack::weak_mask(field, &lat, geometry.threshold);
    let seed_radius = half_width + 2.0 * dx;
    let (mut member, cells) =
        crack::connected_crack(&lat, &mask, &weak, geometry.notch_tip, seed_radius);
    drop((mask, weak));
    if cells.is_empty() {
        return empty;
    }
    let crack_points = cells.len();

    let mut indicator = vec![false; field.values.len()];
    for &p in &cells {
        indicator[lat.field_index(p)] = true;
    }
    let asymmetry = asymmetry_index(field, &indicator, geometry.mirror_axis, scale);
    drop(indicator);
    let partial = CrackMetrics {
        crack_points,
        asymmetry_index: asymmetry,
        ..empty
    };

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
        return partial;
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
        return partial;
    };

    let (dir, side) = match (unit(geometry.direction), unit(geometry.positive_side)) {
        (Some(d), Some(s)) => (Some(d), Some(s)),
        _ => (None, None),
    };
    let min_fit = delta.max(dx);
    let fit =
        |path: &[(f64, f64)]| -> Option<LineFit> { fit_direction(path, dir?, side?, dx, min_fit) };
    let trunk_end = b.split_index.map_or(b.main_path.len(), |s| s + 1);
    let trunk = fit(&b.main_path[..trunk_end.min(b.main_path.len())]);
    let offset = |p: (f64, f64)| side.and_then(|s| lateral_offset(p, geometry.notch_tip, s));
    let branches = b
        .branch_paths
        .iter()
        .zip(&b.tips)
        .map(|(path, &t)| {
            let f = fit(path);
            BranchDirection {
                tip: t,
                angle: f.map(|f| f.angle),
                angle_resolution: f.map(|f| f.resolution),
                fit_length: f.map(|f| f.length),
                lateral_offset: offset(t),
            }
        })
        .collect();
    let deflection = trunk.map(|f| f.angle);
    CrackMetrics {
        crack_points,
        crack_length: b.length,
        crack_tip: Some(tip),
        deflection_angle: deflection,
        abs_deflection: deflection.map(f64::abs),
        deflection_resolution: trunk.map(|f| f.resolution),
        trunk_length: trunk.map(|f| f.length),
        trunk_start: b.main_path.first().copied(),
        lateral_offset: offset(b.branch_point.unwrap_or(tip)),
        branch_count: b.count,
        branch_point: b.branch_point,
        branch_tips: b.tips,
        branches,
        asymmetry_index: asymmetry,
        asymmetry_scale: scale,
        spacing: dx,
    }
}

/// The unit vector along v, if v is finite and non-zero.
fn unit(v: (f64, f64)) -> Option<(f64, f64)> {
    let n = v.0.hypot(v.1);
    (n > 0.0 && n.is_finite()).then(|| (v.0 / n, v.1 / n))
}
