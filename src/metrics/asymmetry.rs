//! Mirror asymmetry of a crack at a length scale ℓ (SPEC §3, revision 2).
//!
//! A crack point p is *matched* when its mirror image p′ lies within ℓ of the crack, distances
//! being taken between lattice cells (each point stands for its Δx × Δx cell, SPEC §1.1): the
//! cell of p′ is within ℓ of the cell of some crack point q, i.e.
//! max(|a| − 1, 0)² + max(|b| − 1, 0)² ≤ (ℓ/Δx)² for the lattice offset (a, b) from q to p′.
//! The index is the unmatched fraction of the crack, each point weighted by its distance d(p)
//! from the mirror axis:
//!
//! A = Σ_{p unmatched} d(p) / Σ_p d(p) ∈ [0, 1]   (A = 0 when every point lies on the axis),
//!
//! 0 when every point has a mirror partner within ℓ (mirror-symmetric at that scale), 1 when
//! none has (one-sided). The weight is the lever arm of a point's asymmetry: a point on the
//! axis is its own mirror image and says nothing about the crack's symmetry, so a trunk along
//! the axis neither counts as symmetric evidence nor dilutes a branch: a crack that runs along
//! the axis and then turns to one side reads ≈ 1 (only the first ≈ ℓ of the turned part,
//! whose mirror image is still within ℓ of the crack, is matched), a symmetric split reads 0.
//! Undefined (None) without a crack point.
//!
//! Why a scale: compared cell by cell, a straight crack one row off the axis has no point on
//! its mirror image (A ≈ 1) although nothing about it is asymmetric that the horizon resolves.
//! At scale ℓ a straight crack parallel to the axis is symmetric while its band's mirror image
//! lies within ℓ of the band: a band two points wide whose centre line is o from the axis is
//! fully matched for 2o ≤ ℓ + Δx, only its near row matched for 2o ≤ ℓ + 2Δx (A =
//! (o + Δx/2)/(2o)) and unmatched beyond. With the pipeline's ℓ = δ = 6Δx a crack up to 3.5
//! rows off the axis is symmetric (A = 0), 4 rows off reads 0.56 and 5 rows off 1. The
//! resolution of the index is its length scale ℓ.
//!
//! Mirror cells on the lattice: for the axis x = a the mirror of column i is column
//! i′ = S − i with S = 2(a − x0)/Δx. S is an integer when the axis runs through a column of
//! points (S even; column S/2 is its own mirror) or midway between two columns (S odd; e.g.
//! the beam, 600 columns, a = L/2: S = 599). Any other axis position is snapped to the nearest
//! such line (S rounded to the nearest integer, halves away from zero), which moves it by at
//! most Δx/4. Rows and a horizontal axis y = a likewise (the plate, 200 rows, a = H: S = 199).
//! A mirror image outside the lattice is matched only by crack points within ℓ of it.
//!
//! Cost: one prefix sum per lattice row, then for every crack point one lookup per row within
//! ℓ + Δx of its mirror image: O(lattice + points · ℓ/Δx). The sums are integers (twice the
//! distances in lattice units), so the index does not depend on summation order. Hand-written rather than an image
//! crate's distance transform: a disc query on row prefix sums is a few lines and needs no
//! image buffer or conversion.

use super::field::MirrorAxis;
use crate::common::Field2D;

/// Asymmetry index at length scale `scale` (m) of the row-major indicator `crack` (one entry
/// per field cell; cells that are not present are treated as not crack) about `axis`. A
/// non-finite or negative scale is taken as 0 (mirror cells must touch crack cells). None when
/// the field is inconsistent, `crack` has the wrong length, the axis is not finite, or there
/// is no crack point.
pub fn asymmetry_index(
    field: &Field2D,
    crack: &[bool],
    axis: MirrorAxis,
    scale: f64,
) -> Option<f64> {
    if !field.is_consistent() || crack.len() != field.values.len() {
        return None;
    }
    let (nx, ny) = (field.nx, field.ny);
    let (a, origin, n_axis) = match axis {
        MirrorAxis::Vertical { x } => (x, field.x0, nx),
        MirrorAxis::Horizontal { y } => (y, field.y0, ny),
    };
    let c = |k: usize| crack[k] && field.is_present(k);
    let points: Vec<(i64, i64)> = (0..nx * ny)
        .filter(|&k| c(k))
        .map(|k| ((k % nx) as i64, (k / nx) as i64))
        .collect();
    if points.is_empty() {
        return None;
    }
    let s = (2.0 * (a - origin) / field.dx).round();
    if !s.is_finite() || s.abs() > 4.0 * (n_axis as f64 + 1.0) {
        // Axis far outside the lattice: every mirror image is far from the crack.
        return Some(1.0);
    }
    let s = s as i64;
    // Scale in lattice units, capped at the lattice's diagonal (beyond it everything matches).
    let diagonal = (nx + ny) as f64;
    let l = if scale.is_finite() && scale > 0.0 {
        (scale / field.dx).min(diagonal)
    } else {
        0.0
    };
    // Row offsets b with a cell gap of at most l: |b| ≤ ⌊l⌋ + 1; half-width of the allowed
    // columns in row b: 1 + ⌊√(l² − (|b| − 1)²)⌋ (cell gaps, see the module documentation).
    // The 1e-9 keeps offsets exactly at ℓ matched despite rounding of ℓ/Δx.
    let reach = l.floor() as i64 + 1;
    let half_width: Vec<i64> = (0..=reach)
        .map(|b| {
            let g = (b - 1).max(0) as f64;
            1 + ((l * l - g * g).max(0.0).sqrt() + 1e-9).floor() as i64
        })
        .collect();
    // prefix[j * (nx + 1) + i] = crack points in row j, columns < i.
    let mut prefix = vec![0u32; ny * (nx + 1)];
    for j in 0..ny {
        let row = j * (nx + 1);
        for i in 0..nx {
            prefix[row + i + 1] = prefix[row + i] + u32::from(c(j * nx + i));
        }
    }
    let any_in_row = |j: i64, lo: i64, hi: i64| -> bool {
        if j < 0 || j >= ny as i64 {
            return false;
        }
        let (lo, hi) = (lo.max(0), hi.min(nx as i64 - 1));
        if lo > hi {
            return false;
        }
        let row = j as usize * (nx + 1);
        prefix[row + hi as usize + 1] > prefix[row + lo as usize]
    };
    // Twice the distance from the axis in lattice units, |2i − S| (an integer).
    let lever = |i: i64, j: i64| match axis {
        MirrorAxis::Vertical { .. } => (2 * i - s).unsigned_abs(),
        MirrorAxis::Horizontal { .. } => (2 * j - s).unsigned_abs(),
    };
    let (mut unmatched, mut total) = (0u64, 0u64);
    for &(i, j) in &points {
        let (mi, mj) = match axis {
            MirrorAxis::Vertical { .. } => (s - i, j),
            MirrorAxis::Horizontal { .. } => (i, s - j),
        };
        let rows = (mj - reach).max(0)..=(mj + reach).min(ny as i64 - 1);
        let matched = rows.into_iter().any(|r| {
            let hw = half_width[(r - mj).unsigned_abs() as usize];
            any_in_row(r, mi - hw, mi + hw)
        });
        let d = lever(i, j);
        total += d;
        if !matched {
            unmatched += d;
        }
    }
    Some(if total > 0 {
        unmatched as f64 / total as f64
    } else {
        0.0
    })
}
