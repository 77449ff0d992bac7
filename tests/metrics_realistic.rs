//! Crack metrics on realistic synthetic `load_damage` fields (SPEC §3 revision 2): bonds cut
//! across crack polylines on the real stencil with the solver's pre-broken bonds and damage
//! formula (`common/pd_damage.rs`), so a crack is a band two points wide at ≈ 0.45 with the
//! noise of the pre-broken bonds. Plate: 400 × 200, Δx = 0.25 mm, δ = 1.5 mm, notch tip
//! (0.05, 0.025), mirror axis y = H between rows 99 and 100. Beam: 600 × 100, Δx = 1 mm,
//! δ = 6 mm, slot 4 mm × 40 mm at x = 0.3 m (corners at x = 0.298 and 0.302 m), mirror axis
//! x = 0.3 m between columns 299 and 300.

#[path = "common/pd_damage.rs"]
mod pd_damage;

use pd_damage::{Damage, Diffuse, Specimen, load_damage};
use pdstudy::common::Field2D;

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
