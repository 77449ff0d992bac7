//! Mirror asymmetry of a crack-point indicator.
//!
//! A = Σ_p |c(p) − c(p′)| / Σ_p (c(p) + c(p′)), summed over all lattice cells p, where p′ is
//! the mirror cell of p and c ∈ {0, 1}. A mirror cell outside the lattice counts as c = 0.
//! A = 0 for a mirror-symmetric pattern, A = 1 when no crack point has a crack point as its
//! mirror image (one-sided), and in between the fraction of crack points without a mirror
//! partner (exactly so when all mirror cells lie inside the lattice). Undefined (None) when
//! there is no crack point at all.
//!
//! Mirror cells on the lattice: for the axis x = a the mirror of column i is column
//! i′ = S − i with S = 2(a − x0)/Δx. S is an integer when the axis runs through a column of
//! points (S even; column S/2 is its own mirror) or midway between two columns (S odd; e.g.
//! the beam, 600 columns, a = L/2: S = 599). Any other axis position is snapped to the nearest
//! such line (S rounded to the nearest integer, halves away from zero), which moves it by at
//! most Δx/4. Rows and a horizontal axis y = a likewise (the plate, 200 rows, a = H: S = 199).

use super::field::MirrorAxis;
use crate::common::Field2D;

/// Asymmetry index of the row-major indicator `crack` (one entry per field cell; cells that
/// are not present are treated as not crack) about `axis`. None when the field is
/// inconsistent, `crack` has the wrong length, the axis is not finite, or there is no crack
/// point.
pub fn asymmetry_index(field: &Field2D, crack: &[bool], axis: MirrorAxis) -> Option<f64> {
    if !field.is_consistent() || crack.len() != field.values.len() {
        return None;
    }
    let (nx, ny) = (field.nx, field.ny);
    let (a, origin, n_axis) = match axis {
        MirrorAxis::Vertical { x } => (x, field.x0, nx),
        MirrorAxis::Horizontal { y } => (y, field.y0, ny),
    };
    let s = (2.0 * (a - origin) / field.dx).round();
    if !s.is_finite() || s.abs() > 4.0 * (n_axis as f64 + 1.0) {
        // Axis far outside the lattice: every mirror cell is outside.
        return any_crack(field, crack).then_some(1.0);
    }
    let s = s as i64;
    let c = |k: usize| crack[k] && field.is_present(k);
    let mirror = |m: usize| -> Option<usize> {
        let mm = s - m as i64;
        (mm >= 0 && (mm as usize) < n_axis).then_some(mm as usize)
    };
    let (mut num, mut den) = (0usize, 0usize);
    for j in 0..ny {
        for i in 0..nx {
            let k = j * nx + i;
            let here = c(k);
            let there = match axis {
                MirrorAxis::Vertical { .. } => mirror(i).is_some_and(|im| c(j * nx + im)),
                MirrorAxis::Horizontal { .. } => mirror(j).is_some_and(|jm| c(jm * nx + i)),
            };
            num += usize::from(here != there);
            den += usize::from(here) + usize::from(there);
        }
    }
    (den > 0).then(|| num as f64 / den as f64)
}

fn any_crack(field: &Field2D, crack: &[bool]) -> bool {
    crack
        .iter()
        .enumerate()
        .any(|(k, &v)| v && field.is_present(k))
}
