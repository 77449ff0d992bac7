//! Direction of a crack path: a least-squares line along its skeleton points (SPEC §3,
//! revision 2), with the angle's lattice resolution.
//!
//! The line is the total-least-squares line (principal axis) of the path's points, each
//! weighted by the path length it stands for (half of each adjacent step), so diagonal
//! staircase steps of √2Δx are not under-weighted against straight ones. It is oriented from
//! the first point to the last, and its angle is measured from the nominal direction towards
//! the positive side.
//!
//! Resolution: the angle that one lattice spacing of lateral offset makes over the fitted
//! length L (the extent of the points along the line), atan(Δx / L). A skeleton lies within
//! its band, i.e. within about half a spacing of the crack's centre line on either side, so a
//! straight crack's fitted angle is off by at most ≈ 1.5·Δx/L rad in the worst case (a
//! least-squares slope moves by at most h·Σ|u|/Σu² ≈ 3h/L for residuals bounded by h = Δx/2,
//! points spread evenly over L) and typically by much less; an angle smaller than the
//! resolution is not resolved by the lattice.

/// A fitted direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LineFit {
    /// Signed angle from the nominal direction (degrees, positive towards the positive side).
    pub angle: f64,
    /// Extent of the points along the line (m).
    pub length: f64,
    /// atan(Δx / length) in degrees.
    pub resolution: f64,
}

/// Fits the direction of `path` (ordered points, m). `direction` and `side` are unit vectors;
/// None for fewer than two distinct points, a fitted length below `min_length`, or non-finite
/// input.
pub(crate) fn fit_direction(
    path: &[(f64, f64)],
    direction: (f64, f64),
    side: (f64, f64),
    dx: f64,
    min_length: f64,
) -> Option<LineFit> {
    if path.len() < 2 || !(dx.is_finite() && dx > 0.0) {
        return None;
    }
    let step = |k: usize| {
        let (a, b) = (path[k - 1], path[k]);
        (b.0 - a.0).hypot(b.1 - a.1)
    };
    let n = path.len();
    let weight = |k: usize| {
        let before = if k > 0 { step(k) } else { 0.0 };
        let after = if k + 1 < n { step(k + 1) } else { 0.0 };
        0.5 * (before + after)
    };
    let (mut sw, mut sx, mut sy) = (0.0, 0.0, 0.0);
    for (k, p) in path.iter().enumerate() {
        let w = weight(k);
        sw += w;
        sx += w * p.0;
        sy += w * p.1;
    }
    if !(sw > 0.0 && sw.is_finite()) {
        return None;
    }
    let (cx, cy) = (sx / sw, sy / sw);
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for (k, p) in path.iter().enumerate() {
        let w = weight(k);
        let (u, v) = (p.0 - cx, p.1 - cy);
        sxx += w * u * u;
        sxy += w * u * v;
        syy += w * v * v;
    }
    let phi = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    let mut u = (phi.cos(), phi.sin());
    let (first, last) = (path[0], path[n - 1]);
    if (last.0 - first.0) * u.0 + (last.1 - first.1) * u.1 < 0.0 {
        u = (-u.0, -u.1);
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in path {
        let t = (p.0 - cx) * u.0 + (p.1 - cy) * u.1;
        lo = lo.min(t);
        hi = hi.max(t);
    }
    let length = hi - lo;
    if !(length.is_finite() && length >= min_length && length > 0.0) {
        return None;
    }
    let along = u.0 * direction.0 + u.1 * direction.1;
    let across = u.0 * side.0 + u.1 * side.1;
    let angle = across.atan2(along).to_degrees();
    let resolution = (dx / length).atan().to_degrees();
    (angle.is_finite() && resolution.is_finite()).then_some(LineFit {
        angle,
        length,
        resolution,
    })
}

/// Signed distance (m) of `p` from the line through `origin` along `direction`, positive
/// towards `side` (both unit vectors, `side` normal to `direction`).
pub(crate) fn lateral_offset(p: (f64, f64), origin: (f64, f64), side: (f64, f64)) -> Option<f64> {
    let d = (p.0 - origin.0) * side.0 + (p.1 - origin.1) * side.1;
    d.is_finite().then_some(d)
}
