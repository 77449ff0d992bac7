//! Crack metrics on painted damage fields with known answers (SPEC §3, §8): pure geometry.
//!
//! Fields are painted: every present point whose centre lies within a half-width of a
//! polyline gets `load_damage` = 1, all others 0 — not what PD produces, so these tests claim
//! only geometry (length and angle at any angle, branch counting, topology, robustness); the
//! claims about realistic fields (bands two points wide at ≈ 0.45 with the noise of pre-broken
//! bonds) are in `metrics_realistic.rs` and `metrics_detection.rs`. Two lattices:
//! - plate: 400 × 200, Δx = 0.25 mm, notch tip at the centre (0.05, 0.025), nominal +x,
//!   δ = 6Δx, mirror axis y = H = 0.025 m;
//! - beam: 600 × 100, Δx = 1 mm, notch slot 4 mm × 40 mm at mid-span (160 points deleted),
//!   tip (0.3, 0.04), nominal up, δ = 6Δx, mirror axis x = L/2 = 0.3 m.

use pdstudy::common::Field2D;
use pdstudy::metrics::{
    CrackGeometry, CrackMetrics, MirrorAxis, analyze_crack, asymmetry_index, branching_time,
    rayleigh_ratio, rayleigh_speed, speed_ratio, wave_speeds,
};

const PLATE_DX: f64 = 0.25e-3;
const BEAM_DX: f64 = 1e-3;
/// Half-width of painted cracks: 1.5 Δx (a band three to four points wide).
const HALF_WIDTH: f64 = 1.5;

fn plate_field() -> Field2D {
    Field2D::zeros(400, 200, PLATE_DX, 0.5 * PLATE_DX, 0.5 * PLATE_DX)
}

fn plate_geometry() -> CrackGeometry {
    CrackGeometry::plate(0.05, 0.025, 6.0 * PLATE_DX)
}

fn beam_field() -> Field2D {
    let mut f = Field2D::zeros(600, 100, BEAM_DX, 0.5 * BEAM_DX, 0.5 * BEAM_DX);
    f.present = vec![true; 600 * 100];
    for j in 0..40 {
        for i in 298..302 {
            f.present[j * 600 + i] = false;
        }
    }
    f
}

fn beam_geometry() -> CrackGeometry {
    CrackGeometry::beam(0.6, 0.04, 0.004, 6.0 * BEAM_DX)
}

fn seg_dist(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (vx, vy) = (b.0 - a.0, b.1 - a.1);
    let l2 = vx * vx + vy * vy;
    let t = if l2 > 0.0 {
        (((p.0 - a.0) * vx + (p.1 - a.1) * vy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p.0 - a.0 - t * vx).hypot(p.1 - a.1 - t * vy)
}

/// Sets damage 1 at present points within `hw` (m) of the polyline `pts`.
fn paint(f: &mut Field2D, pts: &[(f64, f64)], hw: f64) {
    for s in pts.windows(2) {
        let (a, b) = (s[0], s[1]);
        let lo = |u: f64, v: f64, o: f64| (((u.min(v) - hw - o) / f.dx).floor().max(0.0)) as usize;
        let hi = |u: f64, v: f64, o: f64, n: usize| {
            (((u.max(v) + hw - o) / f.dx).ceil().max(0.0) as usize).min(n - 1)
        };
        let (i0, i1) = (lo(a.0, b.0, f.x0), hi(a.0, b.0, f.x0, f.nx));
        let (j0, j1) = (lo(a.1, b.1, f.y0), hi(a.1, b.1, f.y0, f.ny));
        for j in j0..=j1 {
            for i in i0..=i1 {
                let k = j * f.nx + i;
                if f.is_present(k) && seg_dist(f.cell_centre(i, j), a, b) <= hw {
                    f.values[k] = 1.0;
                }
            }
        }
    }
}

/// Point at distance `len` from `from` along nominal direction `dir` rotated by `deg` towards
/// `side`.
fn along(from: (f64, f64), dir: (f64, f64), side: (f64, f64), deg: f64, len: f64) -> (f64, f64) {
    let (c, s) = (deg.to_radians().cos(), deg.to_radians().sin());
    (
        from.0 + len * (c * dir.0 + s * side.0),
        from.1 + len * (c * dir.1 + s * side.1),
    )
}

/// Deterministic xorshift64* generator, uniform in [0, 1).
struct XorShift(u64);
impl XorShift {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Sets isolated random points to damage 1 with probability `p`.
fn add_noise(f: &mut Field2D, p: f64, seed: u64) {
    let mut rng = XorShift(seed);
    for k in 0..f.values.len() {
        if rng.next() < p && f.is_present(k) {
            f.values[k] = 1.0;
        }
    }
}

fn dist(a: (f64, f64), b: (f64, f64)) -> f64 {
    (a.0 - b.0).hypot(a.1 - b.1)
}

fn assert_finite(m: &CrackMetrics) {
    assert!(m.crack_length.is_finite() && m.crack_length >= 0.0, "{m:?}");
    for v in [m.deflection_angle, m.abs_deflection].into_iter().flatten() {
        assert!(v.is_finite() && v.abs() <= 180.0, "{m:?}");
    }
    if let Some(a) = m.asymmetry_index {
        assert!((0.0..=1.0).contains(&a), "{m:?}");
    }
    for p in m
        .crack_tip
        .iter()
        .chain(m.branch_point.iter())
        .chain(&m.branch_tips)
    {
        assert!(p.0.is_finite() && p.1.is_finite(), "{m:?}");
    }
    assert_eq!(m.branch_tips.len(), m.branch_count, "{m:?}");
}

const ANGLES: [f64; 7] = [-45.0, -30.0, -10.0, 0.0, 10.0, 30.0, 45.0];

/// Straight cracks: |angle error| < 1°, length within 2Δx of the painted length, count 1.
fn check_straight(field: fn() -> Field2D, geo: &CrackGeometry, len: f64, noise: Option<u64>) {
    for deg in ANGLES {
        let mut f = field();
        let end = along(geo.notch_tip, geo.direction, geo.positive_side, deg, len);
        let hw = HALF_WIDTH * f.dx;
        paint(&mut f, &[geo.notch_tip, end], hw);
        let clean = analyze_crack(&f, geo);
        assert_finite(&clean);
        let angle = clean.deflection_angle.expect("angle defined");
        assert!((angle - deg).abs() < 1.0, "{deg}°: angle {angle}");
        assert!(
            (clean.crack_length - len).abs() <= 2.0 * f.dx,
            "{deg}°: length {} vs {len}",
            clean.crack_length
        );
        assert_eq!(clean.branch_count, 1, "{deg}°: {clean:?}");
        assert!(clean.branch_point.is_none());
        if let Some(seed) = noise {
            add_noise(&mut f, 0.05, seed);
            let noisy = analyze_crack(&f, geo);
            assert_finite(&noisy);
            assert_eq!(noisy.branch_count, 1, "{deg}° + noise: {noisy:?}");
            let a = noisy.deflection_angle.expect("angle defined");
            assert!((a - angle).abs() < 1.0, "{deg}° + noise: {a} vs {angle}");
        }
    }
}

#[test]
fn plate_straight_cracks_angle_length() {
    // Reference: painted angle (tolerance 1°) and length 30 mm = 120Δx (tolerance 2Δx; 45° stays 3.8 mm inside the edge).
    check_straight(plate_field, &plate_geometry(), 0.030, None);
}

#[test]
fn beam_straight_cracks_angle_length() {
    // Reference: painted angle (1°), length 50 mm = 50Δx (2Δx); positive = towards +x.
    check_straight(beam_field, &beam_geometry(), 0.050, None);
}

#[test]
fn sign_conventions() {
    // Plate: a crack towards +y has a positive angle; beam: a crack towards +x is positive.
    let g = plate_geometry();
    let mut f = plate_field();
    paint(&mut f, &[g.notch_tip, (0.08, 0.035)], HALF_WIDTH * PLATE_DX);
    let a = analyze_crack(&f, &g).deflection_angle.unwrap();
    let reference = (0.010f64).atan2(0.030).to_degrees();
    assert!((a - reference).abs() < 1.0 && a > 0.0, "{a} vs {reference}");
    let g = beam_geometry();
    let mut f = beam_field();
    paint(&mut f, &[g.notch_tip, (0.31, 0.09)], HALF_WIDTH * BEAM_DX);
    let a = analyze_crack(&f, &g).deflection_angle.unwrap();
    let reference = (0.010f64).atan2(0.050).to_degrees();
    assert!((a - reference).abs() < 1.0 && a > 0.0, "{a} vs {reference}");
}

#[test]
fn noise_does_not_change_straight_cracks() {
    // 5 % isolated noise points: same count (1) and angle within 1° of the clean field.
    check_straight(
        plate_field,
        &plate_geometry(),
        0.030,
        Some(0x9E37_79B9_7F4A_7C15),
    );
    check_straight(
        beam_field,
        &beam_geometry(),
        0.050,
        Some(0xD1B5_4A32_D192_ED03),
    );
}

#[test]
fn curved_crack_length() {
    // Quarter circle of radius 20 mm from the tip, bending towards +y: arc length
    // π/2 · 20 mm = 31.42 mm (tolerance 2Δx); chord angle 45° (tolerance 1°).
    let g = plate_geometry();
    let mut f = plate_field();
    let r = 0.020;
    let centre = (g.notch_tip.0, g.notch_tip.1 + r);
    let pts: Vec<(f64, f64)> = (0..=90)
        .map(|k| {
            let th = (k as f64).to_radians();
            (centre.0 + r * th.sin(), centre.1 - r * th.cos())
        })
        .collect();
    paint(&mut f, &pts, HALF_WIDTH * PLATE_DX);
    let m = analyze_crack(&f, &g);
    let arc = 0.5 * std::f64::consts::PI * r;
    assert!(
        (m.crack_length - arc).abs() <= 2.0 * PLATE_DX,
        "{m:?} vs {arc}"
    );
    assert!((m.deflection_angle.unwrap() - 45.0).abs() < 1.0, "{m:?}");
    assert_eq!(m.branch_count, 1);
}

fn y_branch(f: &mut Field2D, g: &CrackGeometry, trunk: f64, arms: &[f64], arm: f64) {
    let hw = HALF_WIDTH * f.dx;
    let p = along(g.notch_tip, g.direction, g.positive_side, 0.0, trunk);
    paint(f, &[g.notch_tip, p], hw);
    for &deg in arms {
        let e = along(p, g.direction, g.positive_side, deg, arm);
        paint(f, &[p, e], hw);
    }
}

#[test]
fn single_y_branch_plate() {
    // Trunk 15 mm, arms ±30° of 20 mm: count 2, branch point within 2Δx of (0.065, 0.025).
    let g = plate_geometry();
    let mut f = plate_field();
    y_branch(&mut f, &g, 0.015, &[-30.0, 30.0], 0.020);
    let m = analyze_crack(&f, &g);
    assert_finite(&m);
    assert_eq!(m.branch_count, 2, "{m:?}");
    let bp = m.branch_point.expect("branch point");
    assert!(dist(bp, (0.065, 0.025)) <= 2.0 * PLATE_DX, "{bp:?}");
    // Main tip is one of the arm ends (within 2Δx).
    let ends = [-30.0f64, 30.0].map(|d| along((0.065, 0.025), (1.0, 0.0), (0.0, 1.0), d, 0.020));
    let tip = m.crack_tip.unwrap();
    assert!(
        ends.iter().any(|&e| dist(e, tip) <= 2.0 * PLATE_DX),
        "{tip:?}"
    );
    // With 5 % noise: still 2 branches, branch point within 2Δx.
    add_noise(&mut f, 0.05, 12345);
    let n = analyze_crack(&f, &g);
    assert_eq!(n.branch_count, 2, "{n:?}");
    assert!(dist(n.branch_point.unwrap(), (0.065, 0.025)) <= 2.0 * PLATE_DX);
}

#[test]
fn single_y_branch_beam() {
    // Trunk 20 mm up, arms ±30° of 25 mm: count 2, branch point within 2Δx of (0.3, 0.06).
    let g = beam_geometry();
    let mut f = beam_field();
    y_branch(&mut f, &g, 0.020, &[-30.0, 30.0], 0.025);
    let m = analyze_crack(&f, &g);
    assert_eq!(m.branch_count, 2, "{m:?}");
    assert!(
        dist(m.branch_point.unwrap(), (0.3, 0.06)) <= 2.0 * BEAM_DX,
        "{m:?}"
    );
}

#[test]
fn double_branch_three_tips() {
    // Arms at −35°, 0°, +35° from one split: count ≥ 3 (painted: 3).
    let g = plate_geometry();
    let mut f = plate_field();
    y_branch(&mut f, &g, 0.015, &[-35.0, 0.0, 35.0], 0.020);
    let m = analyze_crack(&f, &g);
    assert!(m.branch_count >= 3, "{m:?}");
    // Two successive splits (trunk, Y, then one arm splits again): count 3.
    let mut f = plate_field();
    let p = (0.060, 0.025);
    let a = along(p, (1.0, 0.0), (0.0, 1.0), 30.0, 0.012);
    let b = along(p, (1.0, 0.0), (0.0, 1.0), -30.0, 0.025);
    let a1 = along(a, (1.0, 0.0), (0.0, 1.0), 60.0, 0.012);
    let a2 = along(a, (1.0, 0.0), (0.0, 1.0), 0.0, 0.012);
    let hw = HALF_WIDTH * PLATE_DX;
    paint(&mut f, &[g.notch_tip, p, b], hw);
    paint(&mut f, &[p, a, a1], hw);
    paint(&mut f, &[a, a2], hw);
    let m = analyze_crack(&f, &g);
    assert_eq!(m.branch_count, 3, "{m:?}");
    assert!(dist(m.branch_point.unwrap(), p) <= 2.0 * PLATE_DX, "{m:?}");
}

#[test]
fn ragged_bands_with_noise() {
    // Jittered polylines (±1Δx every 2.5 mm), half-width drawn per segment in [1, 3]Δx,
    // 5 % noise, angle drawn in [−30°, 30°]: count 1 and angle within 1° of the painted one;
    // with a side branch of 15 mm at +50° from mid-length: count 2, branch point within 5Δx
    // (the medial-axis junction of arms of half-width w = 3Δx meeting at 50° lies up to
    // w(1 − sin α)/(sin α (1 + sin α)) = 2.9Δx ahead, α = 25°, plus 2Δx of raggedness).
    // 12 deterministic trials.
    let g = plate_geometry();
    let mut rng = XorShift(0x5DEE_CE66_D1CE_4E5B);
    for trial in 0..12 {
        let deg = (rng.next() - 0.5) * 60.0;
        let mut f = plate_field();
        let mut prev = g.notch_tip;
        for q in 1..=12 {
            let base = along(
                g.notch_tip,
                g.direction,
                g.positive_side,
                deg,
                0.0025 * q as f64,
            );
            let jitter = (rng.next() - 0.5) * 2.0 * PLATE_DX;
            let pt = (base.0, base.1 + jitter);
            let hw = (1.0 + 2.0 * rng.next()) * PLATE_DX;
            paint(&mut f, &[prev, pt], hw);
            prev = pt;
        }
        add_noise(&mut f, 0.05, 1000 + trial);
        let m = analyze_crack(&f, &g);
        assert_eq!(m.branch_count, 1, "trial {trial} ({deg}°): {m:?}");
        let a = m.deflection_angle.unwrap();
        assert!((a - deg).abs() < 1.0, "trial {trial}: {a} vs {deg}");
        let mid = along(g.notch_tip, g.direction, g.positive_side, deg, 0.015);
        let end = along(mid, g.direction, g.positive_side, deg + 50.0, 0.015);
        paint(&mut f, &[mid, end], 1.5 * PLATE_DX);
        let m = analyze_crack(&f, &g);
        assert_eq!(m.branch_count, 2, "trial {trial} ({deg}°) + branch: {m:?}");
        let bp = m.branch_point.unwrap();
        assert!(
            dist(bp, mid) <= 5.0 * PLATE_DX,
            "trial {trial}: {bp:?} vs {mid:?}"
        );
    }
}

#[test]
fn wide_damaged_zone_spurs_do_not_count() {
    // A damaged disc of radius 40Δx at the tip with 5 % noise on its ragged edge: 1 branch;
    // with one crack of 20 mm leaving it: still 1; with a second one: 2. Edge bumps grow
    // skeleton spurs to the disc centre, but none protrudes beyond the disc.
    let g = plate_geometry();
    let mut f = plate_field();
    let r = 40.0 * PLATE_DX;
    for j in 0..f.ny {
        for i in 0..f.nx {
            if dist(f.cell_centre(i, j), g.notch_tip) <= r {
                f.values[j * f.nx + i] = 1.0;
            }
        }
    }
    add_noise(&mut f, 0.05, 4242);
    let m = analyze_crack(&f, &g);
    assert_finite(&m);
    assert_eq!(m.branch_count, 1, "{m:?}");
    paint(
        &mut f,
        &[g.notch_tip, (0.05 + r + 0.020, 0.025 - 0.008)],
        1.5 * PLATE_DX,
    );
    let m = analyze_crack(&f, &g);
    assert_eq!(m.branch_count, 1, "{m:?}");
    paint(
        &mut f,
        &[g.notch_tip, (0.05 + r + 0.015, 0.025 + 0.012)],
        1.5 * PLATE_DX,
    );
    let m = analyze_crack(&f, &g);
    assert_eq!(m.branch_count, 2, "{m:?}");
}

#[test]
fn noise_next_to_the_notch_is_not_the_crack() {
    // A separate noise point within the seed disc of the tip: the largest seeded component is
    // the crack, the result is that of the clean field.
    let g = plate_geometry();
    let mut f = plate_field();
    let end = along(g.notch_tip, g.direction, g.positive_side, -20.0, 0.025);
    paint(&mut f, &[g.notch_tip, end], 1.5 * PLATE_DX);
    let clean = analyze_crack(&f, &g);
    // Cell (198, 101): centre (0.04963, 0.02538), 1.6Δx from the tip, not touching the band.
    assert!(f.values[101 * 400 + 198] == 0.0);
    f.values[101 * 400 + 198] = 1.0;
    let m = analyze_crack(&f, &g);
    assert_eq!(m.branch_count, clean.branch_count);
    assert_eq!(m.crack_tip, clean.crack_tip);
    assert_eq!(m.crack_length, clean.crack_length);
}

#[test]
fn no_crack() {
    // Undamaged fields: count 0, length 0, angle None, asymmetry None.
    for (f, g) in [
        (plate_field(), plate_geometry()),
        (beam_field(), beam_geometry()),
    ] {
        let m = analyze_crack(&f, &g);
        let expected = CrackMetrics {
            spacing: f.dx,
            asymmetry_scale: g.horizon,
            ..CrackMetrics::no_crack()
        };
        assert_eq!(m, expected);
        assert_eq!(m.branch_count, 0);
        assert_eq!(m.crack_length, 0.0);
        assert!(m.deflection_angle.is_none() && m.crack_tip.is_none());
    }
    // Damage far from the tip is not the crack.
    let mut f = plate_field();
    paint(&mut f, &[(0.08, 0.01), (0.09, 0.04)], HALF_WIDTH * PLATE_DX);
    assert_eq!(analyze_crack(&f, &plate_geometry()).branch_count, 0);
    // A crack shorter than a horizon exists (count 1) but has no defined angle.
    let mut f = plate_field();
    paint(
        &mut f,
        &[(0.05, 0.025), (0.0505, 0.0252)],
        HALF_WIDTH * PLATE_DX,
    );
    let m = analyze_crack(&f, &plate_geometry());
    assert_eq!(m.branch_count, 1);
    assert!(m.deflection_angle.is_none(), "{m:?}");
}

#[test]
fn asymmetry_mirror_images_and_one_sided() {
    // Exact mirror images (crack ∪ its mirror about y = H, resp. x = L/2): A = 0 exactly.
    let g = plate_geometry();
    let mut f = plate_field();
    paint(
        &mut f,
        &[g.notch_tip, (0.07, 0.03), (0.09, 0.045)],
        HALF_WIDTH * PLATE_DX,
    );
    let (nx, ny) = (f.nx, f.ny);
    for j in 0..ny {
        for i in 0..nx {
            // Axis y = H lies between rows 99 and 100: mirror row 199 − j.
            let v = f.values[j * nx + i].max(f.values[(ny - 1 - j) * nx + i]);
            f.values[j * nx + i] = v;
        }
    }
    let m = analyze_crack(&f, &g);
    assert_eq!(m.asymmetry_index, Some(0.0), "{m:?}");
    assert_eq!(m.branch_count, 2, "{m:?}");

    let g = beam_geometry();
    let mut f = beam_field();
    paint(
        &mut f,
        &[g.notch_tip, (0.31, 0.07), (0.33, 0.095)],
        HALF_WIDTH * BEAM_DX,
    );
    for j in 0..100 {
        for i in 0..600 {
            let v = f.values[j * 600 + i].max(f.values[j * 600 + 599 - i]);
            f.values[j * 600 + i] = v;
        }
    }
    assert_eq!(analyze_crack(&f, &g).asymmetry_index, Some(0.0));

    // One-sided: a crack entirely above an axis placed 5 mm below it: A = 1 exactly.
    let mut g = plate_geometry();
    g.mirror_axis = MirrorAxis::Horizontal { y: 0.020 };
    let mut f = plate_field();
    paint(&mut f, &[g.notch_tip, (0.08, 0.035)], HALF_WIDTH * PLATE_DX);
    assert_eq!(analyze_crack(&f, &g).asymmetry_index, Some(1.0));
    // The same through the indicator function, and a partial case with exact counts: ten
    // points in row 150 (columns 200–209) and five in its mirror row 49 (columns 200–204), all
    // 50.5 rows from the axis (equal weights).
    // Scale 0: a mirror cell must touch a crack cell, so row 150's columns 200–205 are matched
    // (205 touches 204), 206–209 are not: 4 of 15 unmatched. Scale 2Δx: cell gaps up to 2,
    // columns up to 204 + 1 + 2 = 207 are matched: 2 of 15.
    let mut ind = vec![false; 400 * 200];
    for i in 0..10 {
        ind[150 * 400 + 200 + i] = true;
    }
    let axis = MirrorAxis::Horizontal { y: 0.025 };
    assert_eq!(asymmetry_index(&f, &ind, axis, 6.0 * PLATE_DX), Some(1.0));
    for i in 0..5 {
        ind[49 * 400 + 200 + i] = true;
    }
    assert_eq!(asymmetry_index(&f, &ind, axis, 0.0), Some(4.0 / 15.0));
    assert_eq!(
        asymmetry_index(&f, &ind, axis, 2.0 * PLATE_DX),
        Some(2.0 / 15.0)
    );
    assert_eq!(
        asymmetry_index(&f, &vec![false; 400 * 200], axis, PLATE_DX),
        None
    );
}

#[test]
fn asymmetry_axis_on_a_row_and_the_cell_gap() {
    // Axis through row 100 (y = y0 + 100Δx): row 100 is its own mirror and lies on the axis
    // (weight 0): A = 0. A second point 10 rows up, (7, 110), mirrors to (7, 90), whose cell is
    // 9 cells from the crack cell (7, 100): matched exactly from ℓ = 9Δx on (A = 0), unmatched
    // below (A = 10/10 = 1: the only weight is its own). Moved 3 columns sideways, (10, 110)
    // mirrors 3 columns and 10 rows from (7, 100): cell gap √(2² + 9²) = 9.22 cells.
    let f = plate_field();
    let axis = MirrorAxis::Horizontal {
        y: f.y0 + 100.0 * PLATE_DX,
    };
    let mut ind = vec![false; 400 * 200];
    ind[100 * 400 + 7] = true;
    assert_eq!(asymmetry_index(&f, &ind, axis, 0.0), Some(0.0));
    ind[110 * 400 + 7] = true;
    assert_eq!(asymmetry_index(&f, &ind, axis, 9.0 * PLATE_DX), Some(0.0));
    assert_eq!(asymmetry_index(&f, &ind, axis, 8.99 * PLATE_DX), Some(1.0));
    ind[110 * 400 + 7] = false;
    ind[110 * 400 + 10] = true;
    let gap = (4.0f64 + 81.0).sqrt();
    assert_eq!(asymmetry_index(&f, &ind, axis, gap * PLATE_DX), Some(0.0));
    assert_eq!(
        asymmetry_index(&f, &ind, axis, (gap - 0.01) * PLATE_DX),
        Some(1.0)
    );
}

#[test]
fn fragmented_fields_are_finite() {
    // Every point damaged, a checkerboard, random 60 %: finite answers, no panic.
    let fields: Vec<(Field2D, CrackGeometry)> = {
        let mut v = Vec::new();
        for (mk, g) in [
            (plate_field as fn() -> Field2D, plate_geometry()),
            (beam_field, beam_geometry()),
        ] {
            let mut all = mk();
            all.values.iter_mut().for_each(|x| *x = 1.0);
            let mut checker = mk();
            let nx = checker.nx;
            for (k, x) in checker.values.iter_mut().enumerate() {
                *x = if (k % nx + k / nx) % 2 == 0 { 1.0 } else { 0.0 };
            }
            let mut random = mk();
            add_noise(&mut random, 0.6, 777);
            v.extend([(all, g.clone()), (checker, g.clone()), (random, g)]);
        }
        v
    };
    for (f, g) in &fields {
        let m = analyze_crack(f, g);
        assert_finite(&m);
        assert!(m.branch_count >= 1, "{m:?}");
        assert!(m.crack_length > 0.0);
    }
}

#[test]
fn degenerate_inputs_do_not_panic() {
    let g = plate_geometry();
    let bad = [
        Field2D::new(0, 0, PLATE_DX, 0.0, 0.0, vec![]),
        Field2D::new(3, 3, PLATE_DX, 0.0, 0.0, vec![1.0; 4]),
        Field2D::new(3, 3, 0.0, 0.0, 0.0, vec![1.0; 9]),
        Field2D::new(3, 3, f64::NAN, 0.0, 0.0, vec![1.0; 9]),
        Field2D::new(usize::MAX, 2, 1.0, 0.0, 0.0, vec![]),
    ];
    for f in &bad {
        assert_eq!(analyze_crack(f, &g), CrackMetrics::no_crack());
    }
    // Tiny fields, NaN damage, tip outside, NaN geometry.
    let mut f = Field2D::new(1, 1, 1.0, 0.0, 0.0, vec![1.0]);
    let mut g1 = CrackGeometry::plate(0.0, 0.0, 6.0);
    assert_eq!(analyze_crack(&f, &g1).branch_count, 1);
    f.values[0] = f64::NAN;
    assert_eq!(analyze_crack(&f, &g1).branch_count, 0);
    let f = Field2D::new(5, 2, 1.0, 0.0, 0.0, vec![1.0; 10]);
    g1.notch_tip = (f64::NAN, 1.0);
    assert_eq!(analyze_crack(&f, &g1).branch_count, 0);
    g1.notch_tip = (1e300, -1e300);
    assert_eq!(analyze_crack(&f, &g1).branch_count, 0);
    g1.notch_tip = (0.0, 0.0);
    g1.horizon = f64::NAN;
    g1.direction = (0.0, 0.0);
    g1.mirror_axis = MirrorAxis::Vertical { x: f64::INFINITY };
    let m = analyze_crack(&f, &g1);
    assert_finite(&m);
    assert!(m.deflection_angle.is_none());
}

#[test]
fn random_small_fields_do_not_panic() {
    // 2000 random fields 1–16 × 1–16 with random damage, deleted points, tips (inside and
    // outside), horizons (0 to 20Δx), thresholds and axes: finite answers, no panic.
    let mut rng = XorShift(0xA076_1D64_78BD_642F);
    for _ in 0..2000 {
        let nx = 1 + (rng.next() * 16.0) as usize;
        let ny = 1 + (rng.next() * 16.0) as usize;
        let p = rng.next();
        let mut f = Field2D::zeros(nx, ny, 1e-3, 0.5e-3, 0.5e-3);
        for v in f.values.iter_mut() {
            *v = if rng.next() < p { rng.next() } else { 0.0 };
        }
        if rng.next() < 0.5 {
            f.present = (0..nx * ny).map(|_| rng.next() < 0.9).collect();
        }
        let tip = (
            (rng.next() * 1.4 - 0.2) * nx as f64 * 1e-3,
            rng.next() * ny as f64 * 1e-3,
        );
        let mut g = if rng.next() < 0.5 {
            CrackGeometry::beam(nx as f64 * 1e-3, tip.1, 2e-3, rng.next() * 20e-3)
        } else {
            CrackGeometry::plate(tip.0, tip.1, rng.next() * 20e-3)
        };
        g.notch_tip = tip;
        g.threshold = rng.next();
        let m = analyze_crack(&f, &g);
        assert_finite(&m);
    }
}

#[test]
fn branching_time_from_series() {
    // Branch appears at snapshot 3 (t = 3 µs) and persists: exactly 3e-6.
    let series: Vec<(f64, usize)> = [0, 1, 1, 2, 2, 3, 2]
        .iter()
        .enumerate()
        .map(|(k, &c)| (k as f64 * 1e-6, c))
        .collect();
    assert_eq!(branching_time(&series), Some(3e-6));
    // 2 then back to 1 then 2 again: the last onset (t = 5 µs).
    let series = [
        (0.0, 1),
        (1e-6, 2),
        (2e-6, 2),
        (3e-6, 1),
        (4e-6, 1),
        (5e-6, 2),
        (6e-6, 2),
    ];
    assert_eq!(branching_time(&series), Some(5e-6));
    // Ends unbranched, empty, unsorted input.
    assert_eq!(branching_time(&[(0.0, 2), (1.0, 1)]), None);
    assert_eq!(branching_time(&[]), None);
    assert_eq!(branching_time(&[(2.0, 2), (0.0, 1), (1.0, 2)]), Some(1.0));

    // From fields: the Y-branch painted into the snapshots from t = 2 on.
    let g = plate_geometry();
    let mut counts = Vec::new();
    for k in 0..5 {
        let mut f = plate_field();
        let len = 0.010 + 0.005 * k as f64;
        if k < 2 {
            paint(
                &mut f,
                &[g.notch_tip, (0.05 + len, 0.025)],
                HALF_WIDTH * PLATE_DX,
            );
        } else {
            y_branch(&mut f, &g, 0.015, &[-30.0, 30.0], len - 0.005);
        }
        counts.push((k as f64 * 2e-6, analyze_crack(&f, &g).branch_count));
    }
    assert_eq!(branching_time(&counts), Some(4e-6), "{counts:?}");
}

#[test]
fn rayleigh_speed_classical_values() {
    // ν = 1/4 plane strain: c_R/c_S = 0.9194 (exact root √(2 − 2/√3) = 0.919402), to 1e-3.
    let (e, rho) = (13.3e9, 2460.0);
    let w = wave_speeds(e, rho, 0.25, false).unwrap();
    assert!((w.rayleigh / w.shear - 0.9194).abs() < 1e-3);
    assert!((w.rayleigh / w.shear - (2.0 - 2.0 / 3f64.sqrt()).sqrt()).abs() < 1e-12);
    // c_L/c_S = √3 in plane strain at ν = 1/4.
    assert!((w.longitudinal / w.shear - 3f64.sqrt()).abs() < 1e-12);
    // Plane stress ν = 1/3: η = (1 − ν)/2 = 1/3, the same cubic, so c_R = 0.919402·c_S with
    // c_S = √(E/(2ρ(1+ν))) = √(13.3e9/6560) = 1423.88 m/s: c_R = 1309.12 m/s (to 0.01 m/s).
    let c_r = rayleigh_speed(e, rho, 1.0 / 3.0, true).unwrap();
    let c_s = (13.3e9f64 / 6560.0).sqrt();
    assert!((c_r - 0.919_402_4 * c_s).abs() < 0.01, "{c_r}");
    assert!((c_r - 1309.12).abs() < 0.01, "{c_r}");
    // The root satisfies the unsquared Rayleigh equation (2 − ξ)² = 4√(1 − ξ)√(1 − ηξ)
    // for a range of η, and lies within 0.5 % of Bergmann's c_R/c_S ≈ (0.87 + 1.12ν)/(1 + ν)
    // (plane strain).
    for nu in [0.0, 0.1, 0.2, 0.3, 0.4, 0.45] {
        let eta = (1.0 - 2.0 * nu) / (2.0 * (1.0 - nu));
        let r = rayleigh_ratio(eta).unwrap();
        let xi = r * r;
        let res = (2.0 - xi).powi(2) - 4.0 * (1.0 - xi).sqrt() * (1.0 - eta * xi).sqrt();
        assert!(res.abs() < 1e-12, "ν = {nu}: residual {res}");
        let bergmann = (0.87 + 1.12 * nu) / (1.0 + nu);
        assert!(
            (r / bergmann - 1.0).abs() < 5e-3,
            "ν = {nu}: {r} vs {bergmann}"
        );
    }
    assert!(rayleigh_speed(e, rho, 0.5, false).is_none());
    assert!(rayleigh_speed(-1.0, rho, 0.25, false).is_none());
    assert!(rayleigh_speed(e, f64::NAN, 0.25, true).is_none());
}

/// The speed ratio to c_R is the speed over c_R, None without either.
#[test]
fn speed_ratio_is_the_speed_over_the_rayleigh_speed() {
    let c_r = rayleigh_speed(13.3e9, 2460.0, 1.0 / 3.0, true);
    let ratio = speed_ratio(Some(800.0), c_r).unwrap();
    assert!((ratio - 800.0 / c_r.unwrap()).abs() < 1e-15);
    assert_eq!(speed_ratio(None, c_r), None);
    assert_eq!(speed_ratio(Some(800.0), None), None);
}
