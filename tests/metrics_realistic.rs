//! Crack metrics on realistic synthetic `load_damage` fields (SPEC §3 revision 2): bonds cut
//! across crack polylines on the real stencil with the solver's pre-broken bonds and damage
//! formula (`common/pd_damage.rs`), so a crack is a band two points wide at ≈ 0.45 with the
//! noise of the pre-broken bonds. Plate: 400 × 200, Δx = 0.25 mm, δ = 1.5 mm, notch tip
//! (0.05, 0.025), mirror axis y = H between rows 99 and 100. Beam: 600 × 100, Δx = 1 mm,
//! δ = 6 mm, slot 4 mm × 40 mm at x = 0.3 m (corners at x = 0.298 and 0.302 m), mirror axis
//! x = 0.3 m between columns 299 and 300.

#[path = "common/pd_damage.rs"]
mod pd_damage;

use pd_damage::{Damage, Diffuse, Specimen, along, load_damage};
use pdstudy::common::Field2D;
use pdstudy::metrics::{CrackGeometry, CrackMetrics, analyze_crack, exceeds_resolution};

const HETEROGENEITY: [f64; 3] = [0.0, 0.05, 0.2];

fn plate_geometry() -> CrackGeometry {
    CrackGeometry::plate(0.05, 0.025, 1.5e-3)
}

fn beam_geometry() -> CrackGeometry {
    CrackGeometry::beam(0.6, 0.04, 0.004, 6e-3)
}

/// Damage at heterogeneity `m` (seed index 1), with diffuse damage at M ≥ 20 %: one bond in
/// ten within δ of the crack broken besides those that cross it.
fn damage(cracks: Vec<Vec<(f64, f64)>>, m: f64, delta: f64) -> Damage {
    Damage {
        cracks,
        heterogeneity: m,
        seed: 1,
        diffuse: (m >= 0.2).then_some(Diffuse {
            probability: 0.1,
            width: delta,
        }),
        opening: None,
    }
}

fn plate(cracks: Vec<Vec<(f64, f64)>>, m: f64) -> CrackMetrics {
    let s = Specimen::plate();
    let f = load_damage(&s, &damage(cracks, m, s.delta()));
    analyze_crack(&f, &plate_geometry())
}

fn beam(cracks: Vec<Vec<(f64, f64)>>, m: f64) -> CrackMetrics {
    let s = Specimen::beam();
    let f = load_damage(&s, &damage(cracks, m, s.delta()));
    analyze_crack(&f, &beam_geometry())
}

#[test]
fn synthetic_bands_look_like_pd_output() {
    // Quantity: load_damage of the two rows beside a straight crack between rows 99 and 100,
    // and of the next rows. Reference: the fraction of a horizon disc beyond a line at Δx/2
    // (0.447) and 3Δx/2 (0.342) from its centre (measure::beside_crack_damage), which the
    // volume-corrected lattice reproduces to 0.005 (its discretisation error at m = 6).
    // At M = 20 % the mean stays within 0.005 of the M = 0 value (load damage is relative to
    // the bonds intact at t = 0) and the scatter is that of the pre-broken bonds,
    // σ ≈ p(1 − p)/(1 − M)·√(M(1 − M)(1/C + 1/(N − C))) ≈ 0.024 (C ≈ 50 crossing of N ≈ 112
    // bonds, p = 0.447): checked within [0.012, 0.04].
    let s = Specimen::plate();
    let crack = vec![vec![(0.05, 0.025), (0.08, 0.025)]];
    let clean = load_damage(&s, &damage(crack.clone(), 0.0, s.delta()));
    let at = |f: &Field2D, i: usize, j: usize| f.values[j * f.nx + i];
    assert!(
        (at(&clean, 280, 99) - 0.447).abs() < 0.005,
        "{}",
        at(&clean, 280, 99)
    );
    assert!((at(&clean, 280, 100) - 0.447).abs() < 0.005);
    assert!(
        (at(&clean, 280, 98) - 0.342).abs() < 0.005,
        "{}",
        at(&clean, 280, 98)
    );
    let noisy = load_damage(
        &s,
        &Damage {
            diffuse: None,
            ..damage(crack, 0.2, s.delta())
        },
    );
    let band: Vec<f64> = (220..310)
        .flat_map(|i| [at(&noisy, i, 99), at(&noisy, i, 100)])
        .collect();
    let n = band.len() as f64;
    let mean = band.iter().sum::<f64>() / n;
    let sd = (band.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    assert!((mean - at(&clean, 280, 99)).abs() < 0.005, "mean {mean}");
    assert!((0.012..0.04).contains(&sd), "sd {sd}");
}

#[test]
fn straight_cracks_off_the_axis_are_symmetric() {
    // Quantity: asymmetry_index at ℓ = δ of a plate crack that leaves the notch tip and runs
    // parallel to the axis 0, 1, 2, 3 rows off it (M = 0, 5 %, 20 %). Reference: 0 (its band's
    // mirror image lies within ℓ of the band up to 3.5 rows off, asymmetry.rs). Tolerance:
    // 0.05. Four and five rows off, the definition gives 0.56 (only the near row matched) and
    // 1 (M = 0; ±0.1 for the 1 mm ramp from the notch tip, matched).
    for m in HETEROGENEITY {
        for rows in 0..=3 {
            let y = 0.025 + rows as f64 * 0.25e-3;
            let r = plate(vec![vec![(0.05, 0.025), (0.051, y), (0.08, y)]], m);
            let a = r.asymmetry_index.unwrap();
            assert!(a < 0.05, "M {m}, {rows} rows: {a}");
            assert_eq!(r.asymmetry_scale, 1.5e-3);
        }
    }
    for (rows, expected) in [(4.0, 0.5625), (5.0, 1.0)] {
        let y = 0.025 + rows * 0.25e-3;
        let a = plate(vec![vec![(0.05, 0.025), (0.051, y), (0.08, y)]], 0.0)
            .asymmetry_index
            .unwrap();
        assert!((a - expected).abs() < 0.1, "{rows} rows: {a} vs {expected}");
    }
}

#[test]
fn branches_symmetric_and_one_sided() {
    // Quantity: asymmetry_index at ℓ = δ of a plate crack along the axis for 10 mm that splits
    // at ±30° (arms 20 mm), and of the same with one arm only, or with one arm and the trunk
    // running on straight (a branch on one side only). Reference: 0 for the symmetric split,
    // 1 for the one-sided ones less the part of the arm within ≈ ℓ of the axis, whose mirror
    // image is still matched (≈ 2 mm of 20 mm, weighted by its small distance from the axis:
    // a few per cent). Tolerances: < 0.05 and > 0.8 (M = 0, 5 %, 20 %).
    let p = (0.06, 0.025);
    let up = along(p, (1.0, 0.0), (0.0, 1.0), 30.0, 0.02);
    let down = along(p, (1.0, 0.0), (0.0, 1.0), -30.0, 0.02);
    let trunk = vec![(0.05, 0.025), p];
    for m in HETEROGENEITY {
        let sym = plate(vec![trunk.clone(), vec![p, up], vec![p, down]], m);
        assert_eq!(sym.branch_count, 2, "M {m}: {sym:?}");
        let a = sym.asymmetry_index.unwrap();
        assert!(a < 0.05, "M {m} symmetric: {a}");
        let kink = plate(vec![trunk.clone(), vec![p, up]], m);
        let a = kink.asymmetry_index.unwrap();
        assert!(a > 0.8, "M {m} one arm: {a}");
        let split = plate(vec![vec![(0.05, 0.025), (0.08, 0.025)], vec![p, up]], m);
        assert_eq!(split.branch_count, 2, "M {m}: {split:?}");
        let a = split.asymmetry_index.unwrap();
        assert!(a > 0.8, "M {m} one branch: {a}");
    }
}

#[test]
fn beam_crack_from_a_slot_corner_reads_below_resolution() {
    // Quantity: deflection_angle of a straight crack leaving the left slot corner (0.298, 0.04)
    // upwards over 32 mm (M = 0, 5 %, 20 %). Reference: 0° (the old chord from the slot centre
    // read atan(2/32) = 3.6°). Tolerance: its resolution atan(Δx / trunk_length) ≈ 2°; the
    // lateral offset is the corner's −2 mm within Δx, the asymmetry 0 within 0.05.
    for m in HETEROGENEITY {
        let r = beam(vec![vec![(0.298, 0.04), (0.298, 0.072)]], m);
        let angle = r.deflection_angle.expect("angle");
        let res = r.deflection_resolution.unwrap();
        assert!(angle.abs() < res, "M {m}: {angle}° vs resolution {res}°");
        assert_eq!(
            exceeds_resolution(r.deflection_angle, r.deflection_resolution),
            Some(false)
        );
        assert!((res - (1e-3 / r.trunk_length.unwrap()).atan().to_degrees()).abs() < 1e-12);
        // The fit spans most of the 32 mm (the band's last few spacings at the tip are less
        // damaged and not on the skeleton's main path).
        assert!(r.trunk_length.unwrap() > 0.75 * 0.032, "{r:?}");
        let offset = r.lateral_offset.unwrap();
        assert!(
            (offset + 0.002).abs() <= r.spacing,
            "M {m}: offset {offset}"
        );
        assert!(r.asymmetry_index.unwrap() < 0.05, "M {m}: {r:?}");
        assert_eq!(r.branch_count, 1);
    }
}

#[test]
fn inclined_cracks_are_measured_to_their_resolution() {
    // Quantity: deflection_angle of straight cracks at 5°, 10°, 20° towards +x (beam, from the
    // right slot corner, 32 mm) and towards ±y (plate, from the notch tip, 30 mm), M = 0, 5 %,
    // 20 %. Reference: the drawn angle. Tolerance: 1.5 × the resolution, i.e. 1.5·Δx/L rad:
    // the skeleton lies within Δx/2 of the band's centre line, and a least-squares slope moves
    // by at most h·Σ|u|/Σu² = 3h/L for residuals within ±h spread evenly over L (h = Δx/2).
    let mut worst: f64 = 0.0;
    for m in HETEROGENEITY {
        for deg in [5.0, 10.0, 20.0] {
            let c = (0.302, 0.04);
            let end = along(c, (0.0, 1.0), (1.0, 0.0), deg, 0.032);
            let r = beam(vec![vec![c, end]], m);
            let (a, res) = (
                r.deflection_angle.unwrap(),
                r.deflection_resolution.unwrap(),
            );
            assert!(
                (a - deg).abs() <= 1.5 * res,
                "beam M {m} {deg}°: {a} ± {res}"
            );
            worst = worst.max((a - deg).abs() / res);
            for sign in [1.0, -1.0] {
                let end = along((0.05, 0.025), (1.0, 0.0), (0.0, 1.0), sign * deg, 0.03);
                let r = plate(vec![vec![(0.05, 0.025), end]], m);
                let (a, res) = (
                    r.deflection_angle.unwrap(),
                    r.deflection_resolution.unwrap(),
                );
                assert!(
                    (a - sign * deg).abs() <= 1.5 * res,
                    "plate M {m} {}°: {a} ± {res}",
                    sign * deg
                );
                worst = worst.max((a - sign * deg).abs() / res);
            }
        }
    }
    println!("worst |error| / resolution: {worst:.3}");
}

#[test]
fn branched_crack_reports_trunk_and_every_branch() {
    // Quantity: trunk and branch angles of a plate crack that runs 10 mm along the axis and
    // splits at +30° and −30° (arms 20 mm), and of one split at +30° and −15°. Reference: the
    // drawn angles; the trunk 0°, never one arm's (the old chord to the "main" tip read the
    // arm). Tolerance: 1.5 × each fit's resolution (see inclined_cracks_...). The lateral
    // offset of a branched crack is the branch point's: within Δx of the axis.
    let p = (0.06, 0.025);
    let arm = |deg: f64| vec![p, along(p, (1.0, 0.0), (0.0, 1.0), deg, 0.02)];
    for m in HETEROGENEITY {
        for (a1, a2) in [(30.0, -30.0), (30.0, -15.0)] {
            let r = plate(vec![vec![(0.05, 0.025), p], arm(a1), arm(a2)], m);
            assert_eq!(r.branch_count, 2, "M {m}: {r:?}");
            let trunk = r.deflection_angle.unwrap();
            assert!(
                trunk.abs() <= 1.5 * r.deflection_resolution.unwrap(),
                "M {m}: {r:?}"
            );
            assert_eq!(r.branches.len(), 2);
            let mut got: Vec<(f64, f64)> = r
                .branches
                .iter()
                .map(|b| (b.angle.unwrap(), b.angle_resolution.unwrap()))
                .collect();
            got.sort_by(|x, y| x.0.total_cmp(&y.0));
            for ((angle, res), drawn) in got.iter().zip([a2, a1]) {
                assert!(
                    (angle - drawn).abs() <= 1.5 * res,
                    "M {m}: {angle} vs {drawn} ± {res}"
                );
            }
            assert!(r.lateral_offset.unwrap().abs() <= r.spacing, "M {m}: {r:?}");
            // Each branch's tip offset has the sign of its angle.
            for b in &r.branches {
                assert_eq!(b.lateral_offset.unwrap() > 0.0, b.angle.unwrap() > 0.0);
            }
        }
    }
}
