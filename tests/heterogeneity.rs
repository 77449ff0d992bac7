//! Heterogeneity models beyond independent bonds (SPEC §1.5 revision 2, issue 16): the
//! correlated Gaussian field and the Weibull strength, tested with numbers.
//!
//! Reference values come from scipy 1.17.1 (the calls are quoted where used). Every tolerance
//! is 4 standard deviations of the estimator, derived in the comment above it; the draws are
//! deterministic, so a test that passes once passes always.
//!
//! One file for the task's tests (~580 lines): each test carries the derivation of its
//! tolerance, and they share the lattice and rule helpers.

mod common;

use pdstudy::model::StrengthModel;
use pdstudy::model::random_field::{self, Covariance};
use pdstudy::model::{
    BondRules, BondSampling, BondState, CorrelatedField, HeterogeneityModel, HeterogeneitySeed,
    Horizon, Lattice, Quantile, StrengthSupport, WeibullStrength,
};
use pdstudy::solver::Isa;
use std::collections::HashMap;

const DX: f64 = 1e-3;

fn seed(seed_index: u64) -> HeterogeneitySeed {
    HeterogeneitySeed {
        base_seed: 5,
        seed_index,
    }
}

fn correlated(m: f64, s: u64, field: CorrelatedField) -> BondRules {
    BondRules {
        heterogeneity: m,
        seed: seed(s),
        model: HeterogeneityModel::Correlated(field),
        ..BondRules::homogeneous()
    }
}

fn field(lambda: f64, cov: Covariance, sampling: BondSampling, q: Quantile) -> CorrelatedField {
    CorrelatedField {
        correlation_length: lambda,
        covariance: cov,
        sampling,
        quantile: q,
    }
}

/// Bond states in (j, i, k) order.
fn states(rules: &BondRules, lattice: &Lattice, horizon: &Horizon) -> Vec<BondState> {
    let mut v = Vec::new();
    rules
        .assign(lattice, horizon, |_, _, _, s| v.push(s))
        .unwrap();
    v
}

fn count(s: &[BondState], which: BondState) -> usize {
    s.iter().filter(|&&x| x == which).count()
}

// Empirical quantile: exactly round(M·N) of the N bonds that may break are pre-broken (cut and
// protected bonds excluded), for both samplings, at M = 2.5 %, 5 % and 20 %.
#[test]
fn empirical_quantile_breaks_exactly_m_of_the_open_bonds() {
    let lattice = Lattice::new(60, 40, DX, 6).unwrap();
    let horizon = Horizon::new(6.0, DX).unwrap();
    let mut no_fail = vec![false; lattice.cells()];
    for i in 0..60 {
        no_fail[lattice.index(i, 0)] = true;
    }
    let base = BondRules {
        no_fail,
        cuts: vec![pdstudy::model::Segment {
            a: (0.0, 0.0205),
            b: (0.03, 0.0205),
        }],
        ..BondRules::homogeneous()
    };
    let open = count(&states(&base, &lattice, &horizon), BondState::Intact);
    assert!(open > 100_000, "{open}");
    for sampling in [BondSampling::Midpoint, BondSampling::EndPoints] {
        for m in [0.025, 0.05, 0.2] {
            let f = field(
                6.0 * DX,
                Covariance::Exponential,
                sampling,
                Quantile::Empirical,
            );
            let rules = BondRules {
                no_fail: base.no_fail.clone(),
                cuts: base.cuts.clone(),
                ..correlated(m, 1, f)
            };
            let s = states(&rules, &lattice, &horizon);
            let intact = count(&s, BondState::Intact);
            assert_eq!(
                open - intact,
                (m * open as f64).round() as usize,
                "{sampling:?} {m}"
            );
            assert_eq!(
                count(&s, BondState::Unbreakable),
                count(&states(&base, &lattice, &horizon), BondState::Unbreakable)
            );
        }
    }
}

// Φ⁻¹(M) threshold at λ = 0 (white noise on the Δx/2 grid): each bond breaks with probability
// M, bonds sharing a midpoint together. With groups of g bonds per midpoint, independent across
// midpoints, Var(fraction) = M(1 − M)·Σg²/N² (counted here), about 14× the binomial M(1−M)/N at
// m = 6. Tolerance 4 SD of one seed. Φ⁻¹(0.05) = -1.6448536269514729 (scipy.stats.norm.ppf).
#[test]
fn normal_quantile_fraction_is_m_in_expectation() {
    let lattice = Lattice::new(80, 80, DX, 6).unwrap();
    let horizon = Horizon::new(6.0, DX).unwrap();
    assert!((CorrelatedField::normal_threshold(0.05) - -1.6448536269514729).abs() < 1e-12);
    let mut groups: HashMap<(usize, usize), f64> = HashMap::new();
    let mut n = 0.0;
    BondRules::homogeneous()
        .assign(&lattice, &horizon, |k, i, j, s| {
            if s == BondState::Intact {
                let o = horizon.half[k];
                let mid = ((2 * i as i64 + o.a as i64) as usize, 2 * j + o.b as usize);
                *groups.entry(mid).or_default() += 1.0;
                n += 1.0;
            }
        })
        .unwrap();
    let g2: f64 = groups.values().map(|g| g * g).sum();
    let m = 0.05;
    let sd = (m * (1.0 - m) * g2).sqrt() / n;
    assert!(g2 / n > 10.0, "bonds per midpoint (weighted): {}", g2 / n);
    let gone = count(
        &states(&BondRules::homogeneous(), &lattice, &horizon),
        BondState::Broken,
    );
    for s in 0..3 {
        let f = field(
            0.0,
            Covariance::Exponential,
            BondSampling::Midpoint,
            Quantile::Normal,
        );
        let st = states(&correlated(m, s, f), &lattice, &horizon);
        let frac = (count(&st, BondState::Broken) - gone) as f64 / n;
        assert!(
            (frac - m).abs() < 4.0 * sd,
            "seed {s}: {frac} vs {m} ± {sd}"
        );
    }
}

// Common random numbers: for one seed the bonds broken at M = 2.5 % are among those broken at
// 5 %, for every covariance, sampling and quantile; the field does not depend on M.
#[test]
fn bonds_broken_at_lower_m_are_a_subset() {
    let lattice = Lattice::new(50, 30, DX, 6).unwrap();
    let horizon = Horizon::new(6.0, DX).unwrap();
    for cov in [Covariance::Exponential, Covariance::Gaussian] {
        for sampling in [BondSampling::Midpoint, BondSampling::EndPoints] {
            for q in [Quantile::Empirical, Quantile::Normal] {
                for s in 0..2 {
                    let f = field(3.0 * DX, cov, sampling, q);
                    let lo = states(&correlated(0.025, s, f), &lattice, &horizon);
                    let hi = states(&correlated(0.05, s, f), &lattice, &horizon);
                    let (mut nlo, mut nhi) = (0, 0);
                    for (a, b) in lo.iter().zip(&hi) {
                        nlo += (*a == BondState::Broken) as usize;
                        nhi += (*b == BondState::Broken) as usize;
                        assert!(*a != BondState::Broken || *b == BondState::Broken);
                    }
                    assert!(nhi > nlo, "{cov:?} {sampling:?} {q:?}: {nlo} {nhi}");
                }
            }
        }
    }
}

/// Ĉ(h) = mean of Z(x)·Z(x + h) over the grid, for the lag (hx, hy) in cells.
fn empirical_covariance(f: &random_field::GaussianField, hx: usize, hy: usize) -> f64 {
    let mut s = 0.0;
    let mut n = 0.0;
    for j in 0..f.ny - hy {
        for i in 0..f.nx - hx {
            s += f.at(i, j) * f.at(i + hx, j + hy);
            n += 1.0;
        }
    }
    s / n
}

// The sampled field has the target covariance at lags 0, λ/2, λ and 2λ, along x and y, for both
// covariances (512 × 512 grid, h = 1 mm, λ = 4 mm, 4 seeds). Tolerance: for a zero-mean Gaussian
// field, Var Ĉ(h) = N⁻² Σ_{x,y} [C(x−y)² + C(x−y+h)C(x−y−h)] (Isserlis) ≤ N⁻¹ Σ_r [C(r)² +
// C(r+h)C(r−h)] over all lags r (edges only lower it): an effective sample size N/Σ ≈ N/(πλ²/2)
// for the exponential. 4 SD of the mean of the seeds. The torus needs no clipping.
#[test]
fn field_covariance_matches_the_target_at_lambda_halves_one_and_two() {
    let (n, lambda, seeds) = (512usize, 4.0 * DX, 4u64);
    for cov in [Covariance::Exponential, Covariance::Gaussian] {
        let fields: Vec<_> = (0..seeds)
            .map(|s| random_field::sample(n, n, DX, cov, lambda, seed(s).field_key()).unwrap())
            .collect();
        for f in &fields {
            assert!(f.embedding.min_eigenvalue >= -1e-10, "{:?}", f.embedding);
            assert!(f.embedding.clipped < 1e-12, "{:?}", f.embedding);
        }
        for lag in [0usize, 2, 4, 8] {
            let h = lag as f64 * DX;
            let c = |x: f64, y: f64| cov.correlation((x * x + y * y).sqrt() * DX, lambda);
            // Σ_r over |r| ≤ 60 cells (C(60 mm) < e^-15 for both).
            let mut sum = 0.0;
            for ry in -60i32..=60 {
                for rx in -60i32..=60 {
                    let (x, y) = (rx as f64, ry as f64);
                    let l = lag as f64;
                    sum += c(x, y).powi(2) + c(x + l, y) * c(x - l, y);
                }
            }
            let target = cov.correlation(h, lambda);
            for (hx, hy) in [(lag, 0), (0, lag)] {
                let npairs = ((n - hx) * (n - hy)) as f64;
                let sd = (sum / npairs / seeds as f64).sqrt();
                let est = fields
                    .iter()
                    .map(|f| empirical_covariance(f, hx, hy))
                    .sum::<f64>()
                    / seeds as f64;
                assert!(
                    (est - target).abs() < 4.0 * sd,
                    "{cov:?} lag ({hx}, {hy}): {est:.4} vs {target:.4} ± {sd:.4}"
                );
            }
        }
    }
}

/// Broken-bond count of each point of a sparse sub-lattice (every `step` points, full families).
fn family_counts(st: &[BondState], lattice: &Lattice, horizon: &Horizon, step: usize) -> Vec<f64> {
    let nk = horizon.half.len();
    let broken = |k: usize, i: i64, j: i64| {
        st[(j as usize * lattice.nx + i as usize) * nk + k] == BondState::Broken
    };
    let r = horizon.radius;
    let mut out = Vec::new();
    for j in (r..lattice.ny - r).step_by(step) {
        for i in (r..lattice.nx - r).step_by(step) {
            let (i, j) = (i as i64, j as i64);
            let mut c = 0.0;
            for (k, o) in horizon.half.iter().enumerate() {
                c += broken(k, i, j) as u8 as f64;
                c += broken(k, i - o.a as i64, j - o.b as i64) as u8 as f64;
            }
            out.push(c);
        }
    }
    out
}

/// Mean and variance about the known mean `mu` of many seeds' family counts.
fn count_moments(f: CorrelatedField, step: usize, seeds: u64, mu: f64) -> (f64, f64, usize) {
    let lattice = Lattice::new(120, 120, DX, 6).unwrap();
    let horizon = Horizon::new(6.0, DX).unwrap();
    let counts: Vec<f64> = (0..seeds)
        .flat_map(|s| {
            family_counts(
                &states(&correlated(0.05, s, f), &lattice, &horizon),
                &lattice,
                &horizon,
                step,
            )
        })
        .collect();
    let n = counts.len() as f64;
    let mean = counts.iter().sum::<f64>() / n;
    let var = counts.iter().map(|c| (c - mu).powi(2)).sum::<f64>() / n;
    (mean, var, counts.len())
}

// λ < Δx with midpoint sampling tends to the independent model at the scale of a family:
// the bonds of one point have distinct midpoints, at least Δx/2 apart, so their correlation is
// at most ρ(Δx/2) = e^-5 = 0.0067 at λ = Δx/10, and a point's broken count tends to
// Binomial(112, M): mean 5.6, variance 5.32, μ₄ = 88.711 (scipy.stats.binom(112, 0.05)
// .stats('mvsk')). Points 7 apart (> δ) share no midpoint, so their counts are independent; the
// variance about the known mean has SD σ²√((μ₄/σ⁴ − 1)/N) = σ²√(2.134/N). The correlations left
// add ≈ 4·0.0067·φ(t)²/(M(1−M)) ≈ 0.6 % (first order in ρ), inside the tolerance. At λ = 2Δx
// the same count is overdispersed (the sensitivity check).
#[test]
fn small_lambda_midpoint_families_tend_to_the_independent_model() {
    let f = field(
        0.1 * DX,
        Covariance::Exponential,
        BondSampling::Midpoint,
        Quantile::Normal,
    );
    let (mean, var, n) = count_moments(f, 7, 20, 5.6);
    let nf = n as f64;
    assert!(n > 4000, "{n}");
    assert!((mean - 5.6).abs() < 4.0 * (5.32 / nf).sqrt(), "mean {mean}");
    assert!(
        (var / 5.32 - 1.0).abs() < 4.0 * (2.134 / nf).sqrt(),
        "var {var} vs 5.32"
    );
    let wide = field(
        2.0 * DX,
        Covariance::Exponential,
        BondSampling::Midpoint,
        Quantile::Normal,
    );
    let (_, var_wide, _) = count_moments(wide, 7, 20, 5.6);
    assert!(var_wide > 3.0 * 5.32, "λ = 2Δx: {var_wide}");
}

// End-point means do not tend to independent bonds: at λ = 0 every bond of a family shares the
// centre's value, v = (Z_p + Z_q)/√2, pairwise correlation ½. Then count | Z_p ~ Binomial(112,
// Φ(√2 t − Z_p)): variance 125.779 (= 112·M(1−M) + 112·111·(Φ₂(t, t; ½) − M²), Φ₂ =
// 0.012189428767174992 from scipy.stats.multivariate_normal), μ₄/σ⁴ − 1 = 17.412 (scipy.integrate
// .quad of the binomial moments over Z_p). Points 13 apart (> 2δ) share no end point.
#[test]
fn endpoint_means_keep_the_family_correlated_at_lambda_zero() {
    let f = field(
        0.0,
        Covariance::Exponential,
        BondSampling::EndPoints,
        Quantile::Normal,
    );
    let (_, var, n) = count_moments(f, 13, 40, 5.6);
    let nf = n as f64;
    assert!(n > 2000, "{n}");
    assert!(
        (var / 125.779 - 1.0).abs() < 4.0 * (17.412 / nf).sqrt(),
        "var {var} vs 125.779"
    );
}

fn weibull(m: f64, shape: f64, support: StrengthSupport, s: u64) -> BondRules {
    BondRules {
        heterogeneity: m,
        seed: seed(s),
        model: HeterogeneityModel::Weibull(WeibullStrength { shape, support }),
        ..BondRules::homogeneous()
    }
}

/// X of every present pair, and each point's number of bonds.
fn strengths(w: &WeibullStrength, lattice: &Lattice, horizon: &Horizon) -> (Vec<f64>, Vec<f64>) {
    let mut x = Vec::new();
    let mut degree = vec![0.0; lattice.nx * lattice.ny];
    w.assign(lattice, horizon, seed(0), &mut |k, i, j, v| {
        let o = horizon.half[k];
        x.push(v);
        degree[j * lattice.nx + i] += 1.0;
        degree[(j + o.b as usize) * lattice.nx + (i as i64 + o.a as i64) as usize] += 1.0;
    });
    (x, degree)
}

// Per-bond Weibull X: independent, mean ηΓ(1+1/k), variance η²(Γ(1+2/k) − Γ(1+1/k)²) with
// η = Γ(1+2/k)^-½ (E[X²] = 1). scipy.stats.weibull_min(c=k, scale=η).stats('mvsk'):
// k = 1.5: mean 0.8273230360504449, var 0.3155365940202743, μ₄ 0.4371232520496137;
// k = 3: 0.939850719605366, 0.11668062485727548, 0.03715992293611174;
// k = 6: 0.9817385845172835, 0.036189351670000564, 0.0039754422076247785.
// Tolerances: 4 SD of the sample mean (σ/√N) and of the variance about the known mean
// (√((μ₄ − σ⁴)/N)).
#[test]
fn weibull_bond_strengths_have_the_stated_mean_and_variance() {
    let lattice = Lattice::new(60, 60, DX, 6).unwrap();
    let horizon = Horizon::new(6.0, DX).unwrap();
    let refs = [
        (
            1.5,
            0.8273230360504449,
            0.3155365940202743,
            0.4371232520496137,
        ),
        (
            3.0,
            0.939850719605366,
            0.11668062485727548,
            0.03715992293611174,
        ),
        (
            6.0,
            0.9817385845172835,
            0.036189351670000564,
            0.0039754422076247785,
        ),
    ];
    for (k, mean, var, mu4) in refs {
        let w = WeibullStrength {
            shape: k,
            support: StrengthSupport::Bond,
        };
        let (m_formula, v_formula) = w.bond_moments();
        assert!((m_formula - mean).abs() < 1e-12 && (v_formula - var).abs() < 1e-12);
        let (x, _) = strengths(&w, &lattice, &horizon);
        let n = x.len() as f64;
        let m = x.iter().sum::<f64>() / n;
        let v = x.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
        assert!((m - mean).abs() < 4.0 * (var / n).sqrt(), "k {k}: mean {m}");
        assert!(
            (v - var).abs() < 4.0 * ((mu4 - var * var) / n).sqrt(),
            "k {k}: var {v}"
        );
    }
}

// Per-point X_p (k = 3, η = (2/(Γ₂ + Γ₁²))^½ = 1.0846019835382539), a bond takes
// (X_p + X_q)/2: mean ηΓ₁ = 0.9685273495070286, variance σ_p²/2 with σ_p² = 0.12390954651378024,
// μ₄,p = 0.04190702655822406 (scipy.stats.weibull_min(c=3, scale=η).stats('mvsk')), and
// E[X²] = 1. Bonds share points: with d_p the degree of point p and N bonds,
// Var(mean) = σ_p² Σd_p²/(4N²); the variance about the known mean is
// ¼[N⁻¹Σ_p d_p D_p² + 2N⁻¹Σ_b D_pD_q] (D = X_p − μ), whose terms are uncorrelated, so
// Var = (μ₄ − σ⁴)Σd_p²/(16N²) + σ⁴/(4N). 4 SD each.
#[test]
fn weibull_point_strengths_average_onto_bonds() {
    let lattice = Lattice::new(60, 60, DX, 6).unwrap();
    let horizon = Horizon::new(6.0, DX).unwrap();
    let w = WeibullStrength {
        shape: 3.0,
        support: StrengthSupport::Point,
    };
    assert!((w.scale() - 1.0846019835382539).abs() < 1e-12);
    let (mean, var_p, mu4) = (0.9685273495070286, 0.12390954651378024, 0.04190702655822406);
    let (x, degree) = strengths(&w, &lattice, &horizon);
    let n = x.len() as f64;
    let d2: f64 = degree.iter().map(|d| d * d).sum();
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
    let x2 = x.iter().map(|x| x * x).sum::<f64>() / n;
    let sd_m = (var_p * d2 / (4.0 * n * n)).sqrt();
    let sd_v = ((mu4 - var_p * var_p) * d2 / (16.0 * n * n) + var_p * var_p / (4.0 * n)).sqrt();
    assert!((m - mean).abs() < 4.0 * sd_m, "mean {m} ± {sd_m}");
    assert!((v - 0.5 * var_p).abs() < 4.0 * sd_v, "var {v} ± {sd_v}");
    // E[X²] = Var + mean² = 1 by construction of η; the sample within the same two SDs.
    assert!(
        (x2 - 1.0).abs() < 4.0 * (sd_v + 2.0 * mean * sd_m),
        "E[X²] {x2}"
    );
}

// The solver reads each bond's own critical stretch: under a uniform isotropic strain ε = s0
// every bond has stretch ε, and exactly the bonds with s0·X ≤ ε break in the first force pass
// (bonds within 1e-3·ε of their threshold, where the f32 storage of |ξ|(1 + s_c) decides, are
// skipped). For k = 3 about P(X ≤ 1) = 1 − exp(−η⁻³) = 0.576 of them break.
#[test]
fn each_bond_breaks_at_its_own_critical_stretch() {
    let n = 30;
    let rules = weibull(0.0, 3.0, StrengthSupport::Bond, 0);
    let mut sys = common::plate(n, 3.0, rules.clone(), Vec::new());
    let eps = sys.law.s0;
    sys.set_time_step(1e-15, false).unwrap();
    sys.set_displacement(|x, y| (eps * x, eps * y));
    sys.step().unwrap();
    let w = rules.strength().unwrap();
    let (mut checked, mut broken, mut skipped) = (0, 0, 0);
    w.assign(&sys.lattice, &sys.horizon, seed(0), &mut |k, i, j, x| {
        let sc = sys.law.s0 * x;
        if (sc - eps).abs() < 1e-3 * eps {
            skipped += 1;
            return;
        }
        let state = sys.bond_state(k, i, j);
        assert_eq!(
            state == BondState::Broken,
            sc < eps,
            "bond ({k}, {i}, {j}): X = {x}"
        );
        checked += 1;
        broken += (state == BondState::Broken) as usize;
    });
    let frac = broken as f64 / checked as f64;
    let expected = 1.0 - (-(1.0f64 / 1.0524885592881628).powi(3)).exp();
    assert!(checked > 2000, "{checked}");
    // Binomial: 4·√(p(1−p)/N) < 0.045 at N > 2000.
    assert!((frac - expected).abs() < 0.045, "{frac} vs {expected}");
    let by_load = sys.broken_by_load() as usize;
    assert!(
        by_load >= broken && by_load <= broken + skipped,
        "{by_load} {broken} {skipped}"
    );
}

/// Displacements (as bits), bonds broken and the dissipated energy after `steps` steps of a
/// plate with a strong shear velocity, built and run on `threads` threads (with the portable
/// force loop when `portable`).
/// What [`run_bits`] compares.
type RunBits = (Vec<u64>, u64, u64, Vec<BondState>);

fn run_bits(rules: &BondRules, threads: usize, steps: u64, portable: bool) -> RunBits {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut sys = common::plate(40, 3.0, rules.clone(), Vec::new());
        if portable {
            sys.force_isa(Isa::portable());
        }
        let initial: Vec<BondState> = (0..sys.horizon.half.len())
            .flat_map(|k| (0..40).flat_map(move |j| (0..40).map(move |i| (k, i, j))))
            .map(|(k, i, j)| sys.bond_state(k, i, j))
            .collect();
        let l = 40.0 * DX;
        sys.set_velocity(|x, y| (20.0 * (6.0 * x / l).sin() * (y / l - 0.5), 0.0));
        sys.run(steps).unwrap();
        let mut u = Vec::new();
        for j in 0..40 {
            for i in 0..40 {
                let (a, b) = sys.displacement(i, j);
                u.extend([a.to_bits(), b.to_bits()]);
            }
        }
        (
            u,
            sys.broken_by_load(),
            sys.energies().dissipated.to_bits(),
            initial,
        )
    })
}

// Deterministic: the correlated states and a Weibull run (bonds breaking on the per-pair path)
// are bit-identical on 1 and 2 threads, on a rerun and with the portable force loop.
#[test]
fn same_numbers_on_one_and_two_threads_and_on_a_rerun() {
    let f = field(
        4.0 * DX,
        Covariance::Gaussian,
        BondSampling::Midpoint,
        Quantile::Empirical,
    );
    for rules in [
        correlated(0.05, 2, f),
        weibull(0.02, 1.5, StrengthSupport::Bond, 2),
        weibull(0.0, 3.0, StrengthSupport::Point, 2),
    ] {
        let one = run_bits(&rules, 1, 60, false);
        let two = run_bits(&rules, 2, 60, false);
        let again = run_bits(&rules, 2, 60, false);
        let portable = run_bits(&rules, 2, 60, true);
        assert!(one.1 > 0, "{:?}: no bond broke", rules.model);
        assert!(one == two && two == again, "{:?}", rules.model);
        assert!(
            portable == one,
            "{:?}: SIMD and portable loops differ",
            rules.model
        );
    }
}

// Bad parameters are errors naming the study key, never panics.
#[test]
fn bad_parameters_are_errors() {
    let lattice = Lattice::new(20, 20, DX, 3).unwrap();
    let horizon = Horizon::new(3.0, DX).unwrap();
    let bad = |rules: BondRules| {
        rules
            .assign(&lattice, &horizon, |_, _, _, _| {})
            .unwrap_err()
            .key
    };
    for lambda in [-1e-3, f64::NAN, f64::INFINITY, 1.0] {
        let f = field(
            lambda,
            Covariance::Exponential,
            BondSampling::Midpoint,
            Quantile::Empirical,
        );
        assert_eq!(
            bad(correlated(0.05, 0, f)),
            "heterogeneity.correlation_length"
        );
    }
    for k in [0.0, 0.1, -2.0, f64::NAN, 1e6] {
        assert_eq!(
            bad(weibull(0.0, k, StrengthSupport::Bond, 0)),
            "heterogeneity.weibull_shape"
        );
    }
    use pdstudy::common::Choice;
    assert_eq!(Covariance::from_name("matern"), None);
    assert_eq!(
        Covariance::from_name("gaussian"),
        Some(Covariance::Gaussian)
    );
}
