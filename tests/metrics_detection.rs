//! Crack detection at high heterogeneity (issue 13, item 2: beam seeds 2 and 3 at M = 20 %
//! of results/paper-beam reported a 7 mm crack where the others have ~30 mm).
//!
//! The cause, read from the baseline run of seed 2 (and the same in seed 3): the crack is a
//! band two points wide whose `load_damage` scatters around 0.43 (0.37–0.50; one band point
//! in five below the 0.4 threshold), and in a few rows both band points fall below the
//! threshold (rows 51 and 58 of seed 2, 0.38–0.39; row 49 of seed 3). The 8-connected crack
//! then ends at the first such row: 7.3 mm and 7.2 mm of a crack that runs 40 mm. The fix
//! (`metrics/crack.rs`): a gap of at most two weak points (≥ 0.75 × threshold) between crack
//! points is bridged.

#[path = "common/pd_damage.rs"]
mod pd_damage;

use pd_damage::{Damage, Specimen, load_damage};
use pdstudy::common::Field2D;
use pdstudy::metrics::{CrackGeometry, analyze_crack};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};

const THRESHOLD: f64 = 0.4;

fn beam_geometry() -> CrackGeometry {
    CrackGeometry::beam(0.6, 0.04, 0.004, 6e-3)
}

/// Farthest distance from `tip` of the crack points 8-connected to those within `radius` of
/// it: the crack detection before the gap bridging, for comparison.
fn reach_8_connected(f: &Field2D, tip: (f64, f64), radius: f64) -> f64 {
    let (nx, ny) = (f.nx as i64, f.ny as i64);
    let crack = |i: i64, j: i64| {
        let k = (j * nx + i) as usize;
        f.is_present(k) && f.values[k] >= THRESHOLD
    };
    let mut seen = vec![false; f.values.len()];
    let mut stack = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let (x, y) = f.cell_centre(i as usize, j as usize);
            if crack(i, j) && (x - tip.0).hypot(y - tip.1) <= radius {
                seen[(j * nx + i) as usize] = true;
                stack.push((i, j));
            }
        }
    }
    let mut far: f64 = 0.0;
    while let Some((i, j)) = stack.pop() {
        let (x, y) = f.cell_centre(i as usize, j as usize);
        far = far.max((x - tip.0).hypot(y - tip.1));
        for (di, dj) in [
            (1, 0),
            (1, 1),
            (0, 1),
            (-1, 1),
            (-1, 0),
            (-1, -1),
            (0, -1),
            (1, -1),
        ] {
            let (a, b) = (i + di, j + dj);
            if a >= 0 && b >= 0 && a < nx && b < ny && !seen[(b * nx + a) as usize] && crack(a, b) {
                seen[(b * nx + a) as usize] = true;
                stack.push((a, b));
            }
        }
    }
    far
}

/// Rows `j_lo..j_hi` in which no point of columns `i_lo..i_hi` reaches the threshold.
fn gap_rows(f: &Field2D, (i_lo, i_hi): (usize, usize), (j_lo, j_hi): (usize, usize)) -> Vec<usize> {
    (j_lo..j_hi)
        .filter(|&j| (i_lo..i_hi).all(|i| f.values[j * f.nx + i] < THRESHOLD))
        .collect()
}

/// A crack from the slot end upwards to y = 82 mm, wandering by up to ±Δx/2 every 2 mm around
/// x = 0.299 m (ChaCha8, `seed`): a PD crack does not follow a lattice line.
fn wandering_crack(seed: u64) -> Vec<(f64, f64)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut path = vec![(0.299, 0.04)];
    for k in 1..=21 {
        let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        path.push((0.299 + (u - 0.5) * 1e-3, 0.04 + 0.002 * k as f64));
    }
    path
}

#[test]
fn synthetic_gaps_in_the_band_keep_the_crack() {
    // Quantity: crack_length of a 42 mm wandering beam crack at M = 20 % (the pre-broken bonds
    // of base seed 2024, seed index 2, the run's own) that has opened little: crossing bonds
    // break only where the opening stretches them beyond s0 (W = w/s0 = 15 mm), so the band
    // sits at ≈ 0.42 like the run's (0.43) and some rows have no point above the threshold.
    // Reference: the same crack wide open at M = 0 (no gaps), measured the same way.
    // Tolerance: 3Δx (each tip is located within ≈ 1.5Δx of the band's end, crack.rs).
    let s = Specimen::beam();
    let path = wandering_crack(2);
    let reference = analyze_crack(
        &load_damage(&s, &Damage::crack(path.clone(), 0.0, 2)),
        &beam_geometry(),
    );
    let field = load_damage(
        &s,
        &Damage {
            opening: Some(0.015),
            ..Damage::crack(path, 0.2, 2)
        },
    );
    // The cause is present: rows without a crack point across the band, and the 8-connected
    // crack stops at the first of them.
    let gaps = gap_rows(&field, (294, 305), (41, 80));
    assert!(
        !gaps.is_empty(),
        "no gap row: the field does not reproduce the case"
    );
    let reach = reach_8_connected(&field, (0.3, 0.04), 0.004);
    assert!(
        reach < 0.5 * reference.crack_length,
        "8-connected reach {reach}"
    );
    let m = analyze_crack(&field, &beam_geometry());
    assert!(
        (m.crack_length - reference.crack_length).abs() <= 3.0 * s.dx(),
        "{} vs {} (gaps at rows {gaps:?}, 8-connected reach {reach})",
        m.crack_length,
        reference.crack_length
    );
    assert!(reference.crack_length > 0.035, "{reference:?}");
    assert_eq!(m.branch_count, 1, "{m:?}");
    assert!(m.asymmetry_index.unwrap() < 0.05, "{m:?}");
}

/// The committed crop of the baseline run's field (tests/data, see its header).
fn captured_field() -> Field2D {
    let text = include_str!("data/beam-m20-s2-load-damage.txt");
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let head: Vec<usize> = lines
        .next()
        .unwrap()
        .split_whitespace()
        .skip(1)
        .step_by(2)
        .map(|v| v.parse().unwrap())
        .collect();
    let (i0, nx, j0, ny) = (head[0], head[1], head[2], head[3]);
    let dx = 1e-3;
    let mut f = Field2D::zeros(nx, ny, dx, (i0 as f64 + 0.5) * dx, (j0 as f64 + 0.5) * dx);
    f.present = vec![true; nx * ny];
    for (j, line) in lines.enumerate() {
        for (i, v) in line.split_whitespace().enumerate() {
            match v {
                "-" => f.present[j * nx + i] = false,
                _ => f.values[j * nx + i] = v.parse().unwrap(),
            }
        }
    }
    f
}

#[test]
fn captured_beam_seed_2_keeps_its_crack() {
    // Quantity: crack_length of the baseline run's final field (M = 20 %, seed index 2),
    // cropped to columns 284–315 (symmetric about x = L/2) and rows 28–99. Reference: the
    // band of points ≥ 0.4 runs from the slot end (row 40) to row 80 (y = 80.5 mm): 40 mm
    // above the notch tip; the old detection reported 7.27 mm. Tolerance: 3Δx (tip located to
    // ≈ 1.5Δx at each end). The crack runs straight up: deflection below its resolution,
    // asymmetry < 0.05, one branch.
    let f = captured_field();
    assert!(f.is_consistent());
    // Crop-relative indices: column i − 284, row j − 28.
    assert_eq!(
        gap_rows(&f, (296 - 284, 303 - 284), (41 - 28, 80 - 28)),
        vec![51 - 28, 58 - 28]
    );
    let reach = reach_8_connected(&f, (0.3, 0.04), 0.004);
    assert!(reach < 0.012, "8-connected reach {reach}");
    let m = analyze_crack(&f, &beam_geometry());
    assert!((m.crack_length - 0.040).abs() <= 0.003, "{m:?}");
    let angle = m.deflection_angle.unwrap();
    assert!(angle.abs() < m.deflection_resolution.unwrap(), "{m:?}");
    assert!(m.asymmetry_index.unwrap() < 0.05, "{m:?}");
    assert_eq!(m.branch_count, 1, "{m:?}");
}
