//! Crack speeds fitted over ≥ 2δ of advance (SPEC §3 revision 2) on synthetic length
//! histories: the plate's lattice (Δx = 0.25 mm, δ = 6Δx = 1.5 mm, so windows of ≥ 3 mm) and
//! its sampling (0.5 µs, `metrics.sample_interval`). The material's Rayleigh speed is
//! c_R = 1309.12 m/s (E = 13.3 GPa, ρ = 2460 kg/m³, ν = 1/3, plane stress; checked in
//! `metrics_synthetic.rs`).

use pdstudy::metrics::{SpeedFit, fit_crack_speeds, rayleigh_speed};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};

const DX: f64 = 0.25e-3;
const DELTA: f64 = 6.0 * DX;
const DT: f64 = 0.5e-6;

fn fit() -> SpeedFit {
    SpeedFit::for_horizon(DELTA, DX)
}

/// Samples every `DT` from `t_from` over `n` samples of a length `length(t)`, rounded down
/// to whole lattice spacings as a lattice measurement is (the 1e-9 keeps exact multiples
/// from flooring one step low).
fn quantised(n: usize, t_from: f64, length: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
    (0..n)
        .map(|k| {
            let t = t_from + k as f64 * DT;
            (t, (length(t) / DX + 1e-9).floor() * DX)
        })
        .collect()
}

#[test]
fn constant_speed_within_five_percent() {
    // Quantity: max and mean crack speed of a Δx-quantised history at constant v, growth from
    // t = 5 µs to 45 µs, then idle. Reference: v. Tolerance: 5 % (the requirement), and the
    // error within each estimate's stated resolution (the bound h·Σ|u|/Σu² of the module
    // docs, which holds because onsets lie within one sampling delay of the true history).
    // Speeds 400–1200 m/s (0.8–2.4 Δx per sample) and four phases of the lattice against the
    // front.
    for v in [400.0, 800.0, 1200.0] {
        for phase in [0.0, 0.25, 0.5, 0.75] {
            let h = quantised(121, phase * DT, |t| v * (t - 5e-6).clamp(0.0, 40e-6));
            let s = fit_crack_speeds(&h, &fit());
            let max = s.max_crack_speed.expect("max defined");
            let mean = s.mean_crack_speed.expect("mean defined");
            let (rmax, rmean) = (
                s.max_speed_resolution.unwrap(),
                s.mean_speed_resolution.unwrap(),
            );
            assert!(
                (max / v - 1.0).abs() < 0.05,
                "v {v} phase {phase}: max {max}"
            );
            assert!(
                (mean / v - 1.0).abs() < 0.05,
                "v {v} phase {phase}: mean {mean}"
            );
            assert!((max - v).abs() <= rmax, "v {v}: max {max} ± {rmax}");
            assert!((mean - v).abs() <= rmean, "v {v}: mean {mean} ± {rmean}");
            // Every window spans at least 2δ of advance.
            assert!(
                s.windows
                    .iter()
                    .all(|w| w.advance >= 2.0 * DELTA * (1.0 - 1e-9))
            );
            assert!(!s.windows.is_empty());
        }
    }
}

#[test]
fn accelerating_crack_tracks_v_of_t() {
    // Quantity: the window speeds of a quantised history with v(t) = v0 + a·t, v0 = 200 m/s,
    // a = 20 m/s per µs (to 1000 m/s in 40 µs). Reference: v at each window's mean onset time.
    // Tolerance, per window: its resolution (sampling and lattice) plus the bias of a straight
    // fit to a parabola, (a/2)·Σu³/Σu² ≤ a·duration/4 (u: onset times less their mean). The
    // maximum is the last window's speed, close to v at its time.
    let (v0, a) = (200.0, 20.0e6);
    let h = quantised(81, 0.0, |t| v0 * t + 0.5 * a * t * t);
    let s = fit_crack_speeds(&h, &fit());
    assert!(s.windows.len() > 10, "{}", s.windows.len());
    let mut worst: f64 = 0.0;
    for w in &s.windows {
        let truth = v0 + a * w.time;
        let tol = w.resolution + 0.25 * a * w.duration;
        assert!(
            (w.speed - truth).abs() <= tol,
            "t = {:.2e}: {} vs {truth} ± {tol}",
            w.time,
            w.speed
        );
        worst = worst.max((w.speed / truth - 1.0).abs());
    }
    // The windows follow the acceleration: speeds rise from ≈ 300 m/s to ≈ 1000 m/s.
    let first = s.windows.first().unwrap();
    let last = s.windows.last().unwrap();
    assert!(
        first.speed < 450.0 && last.speed > 850.0,
        "{first:?} {last:?}"
    );
    assert!(worst < 0.15, "worst relative error {worst}");
}

/// A front at constant speed `v` whose measured length is the last "landing" it has passed:
/// landings are spaced by 1 to 6 lattice spacings (ChaCha8, `seed`), as when the detected
/// crack jumps across clusters of pre-broken bonds and then waits for the front.
fn jumping(v: f64, seed: u64) -> Vec<(f64, f64)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut landings = vec![0.0];
    while *landings.last().unwrap() < v * 60e-6 + 10.0 * DX {
        let step = 1 + rng.next_u64() % 6;
        landings.push(landings.last().unwrap() + step as f64 * DX);
    }
    (0..121)
        .map(|k| {
            let t = k as f64 * DT;
            let front = v * (t - 5e-6).clamp(0.0, 50e-6);
            let l = landings
                .iter()
                .copied()
                .filter(|&x| x <= front + 1e-12)
                .fold(0.0, f64::max);
            (t, l)
        })
        .collect()
}

#[test]
fn jumping_front_stays_below_rayleigh() {
    // Quantity: max crack speed of a front at 0.75 c_R = 982 m/s whose measured length jumps
    // by 1–6Δx (ten seeds). Reference: the true speed; the old estimator (largest growth over
    // 3 samples, what the pipeline used) reads above c_R on these histories. Tolerance: the
    // stated resolution of the max, which the true speed must lie within, and below c_R.
    let c_r = rayleigh_speed(13.3e9, 2460.0, 1.0 / 3.0, true).unwrap();
    let v = 0.75 * c_r;
    let mut old_above = 0;
    for seed in 0..10 {
        let h = jumping(v, seed);
        let s = fit_crack_speeds(&h, &fit());
        let max = s.max_crack_speed.unwrap();
        let res = s.max_speed_resolution.unwrap();
        assert!(max < c_r, "seed {seed}: {max} ≥ c_R {c_r}");
        assert!((max - v).abs() <= res, "seed {seed}: {max} vs {v} ± {res}");
        let mean = s.mean_crack_speed.unwrap();
        assert!(
            (mean - v).abs() <= s.mean_speed_resolution.unwrap(),
            "seed {seed}: mean {mean}"
        );
        old_above += usize::from(three_sample_max(&h) > c_r);
    }
    assert!(
        old_above >= 9,
        "old estimator above c_R in {old_above} of 10"
    );
}

#[test]
fn initiation_end_and_degenerate_histories() {
    // Growth at 800 m/s from 5 µs: the measured length first exceeds its initial value by more
    // than δ = 1.5 mm at t = 7.5 µs (2.0 mm; at 7 µs 1.6 mm is measured as 1.5 mm), which is
    // initiation; growth stops at 45 µs (the first sample at the largest length).
    let h = quantised(121, 0.0, |t| 800.0 * (t - 5e-6).clamp(0.0, 40e-6));
    let s = fit_crack_speeds(&h, &fit());
    assert!((s.initiation_time.unwrap() - 7.5e-6).abs() < 1e-12, "{s:?}");
    assert!((s.end_time.unwrap() - 45e-6).abs() < 1e-12, "{s:?}");
    // Shuffled input changes nothing (samples are taken in time order), nor does a later drop
    // of the measured length (another branch becoming the main one, at 50 µs): the fit uses
    // the running maximum.
    let mut shuffled = h.clone();
    shuffled.reverse();
    shuffled[10].1 = 0.0;
    let mut with_drop = h.clone();
    with_drop[100].1 -= 5.0 * DX;
    let s_drop = fit_crack_speeds(&with_drop, &fit());
    assert_eq!(fit_crack_speeds(&shuffled, &fit()).max_crack_speed, {
        let mut h2 = h.clone();
        h2[110].1 = 0.0; // the same sample, now at its place in time
        fit_crack_speeds(&h2, &fit()).max_crack_speed
    });
    assert_eq!(s_drop.max_crack_speed, s.max_crack_speed);
    // A crack that grows by less than 2δ after initiation (to 4 mm in 13.5 µs, initiation at
    // 1.75 mm): a mean, no max.
    let short = quantised(28, 0.0, |t| 300.0 * t);
    let s = fit_crack_speeds(&short, &fit());
    assert!(
        s.max_crack_speed.is_none() && s.mean_crack_speed.is_some(),
        "{s:?}"
    );
    // Nothing to fit: empty, one sample, flat, non-finite entries; bad parameters.
    let none = |h: &[(f64, f64)]| {
        let s = fit_crack_speeds(h, &fit());
        s.max_crack_speed.is_none() && s.mean_crack_speed.is_none() && s.windows.is_empty()
    };
    assert!(none(&[]));
    assert!(none(&[(0.0, 1.0)]));
    assert!(none(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)]));
    assert!(none(&[(f64::NAN, 1.0), (0.0, 0.0), (1.0, f64::INFINITY)]));
    let bad = SpeedFit {
        min_advance: f64::NAN,
        onset_length: -1.0,
        spacing: f64::INFINITY,
    };
    let s = fit_crack_speeds(&h, &bad);
    for v in [
        s.max_crack_speed,
        s.mean_crack_speed,
        s.max_speed_resolution,
    ]
    .into_iter()
    .flatten()
    {
        assert!(v.is_finite(), "{s:?}");
    }
    // Same history, same numbers.
    assert_eq!(fit_crack_speeds(&h, &fit()), fit_crack_speeds(&h, &fit()));
}

/// The first round's estimator, for the comparison above: the largest growth of the measured
/// length over three consecutive samples divided by their time span.
fn three_sample_max(h: &[(f64, f64)]) -> f64 {
    h.windows(3)
        .map(|w| (w[2].1 - w[0].1) / (w[2].0 - w[0].0))
        .fold(0.0, f64::max)
}
