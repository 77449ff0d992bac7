//! Wilcoxon signed-rank test of one sample against an exact value (SPEC §5: a random
//! level against the deterministic run), with ties and zero differences.
//!
//! Differences d_i = x_i − μ₀ are ranked by |d_i| with average ranks for ties;
//! R⁺ (R⁻) is the rank sum of the positive (negative) differences.
//!
//! - **Zeros** (d_i = 0): [`ZeroMethod::Wilcox`] (default, scipy's) drops them before
//!   ranking; [`ZeroMethod::Pratt`] ranks them with the others and then leaves their ranks
//!   out of R⁺ and R⁻ (Pratt 1959; the normal approximation then uses Cureton's mean and
//!   variance, as scipy).
//! - **P-value** ([`SrMethod::Auto`], as `scipy.stats.wilcoxon(method="auto")` in SciPy
//!   1.17): with no ties and no zeros and n ≤ 50 the exact null distribution of R⁺; with
//!   ties or zeros and n ≤ 13 the exact permutation (sign-flip) distribution of R⁺ given
//!   the observed ranks, which is what SciPy's `PermutationMethod` enumerates there
//!   (2¹³ < its 9999 resamples); otherwise the normal approximation with the tie
//!   correction σ² = (n(n+1)(2n+1) − ½Σ(t³ − t))/24. n counts the finite differences,
//!   zeros included, as SciPy does.
//! - **Continuity correction**: off by default (`correction = False`, scipy's default);
//!   when on, z is moved ½/σ towards 0. It applies to the normal approximation only.
//!
//! The exact distributions are one computation: each non-zero difference contributes its
//! rank or nothing with probability ½, so the law of 2R⁺ (integers, even with half-integer
//! average ranks) is a subset-sum convolution, O(n³) — hand-written because no
//! crate offers the conditional (tied) signed-rank distribution. Probabilities are kept as
//! f64 and halved at each step (only sums of positive terms: no cancellation); tails are
//! summed directly. Beyond [`MAX_EXACT_N`] non-zero differences `Exact` falls back to the
//! normal approximation. Two-sided p = min(1, 2·min(P(R⁺ ≥ r⁺), P(R⁺ ≤ r⁺))).

use super::dist::{finite, normal_sf};
use super::rank::average_ranks;

/// How zero differences are treated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ZeroMethod {
    /// Drop zeros before ranking (Wilcoxon; scipy's default `zero_method="wilcox"`).
    #[default]
    Wilcox,
    /// Rank zeros with the other |d_i| but count them in neither R⁺ nor R⁻ (`"pratt"`).
    Pratt,
}

/// How the p-value is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SrMethod {
    /// As SciPy 1.17's `method="auto"` (see the module docs).
    #[default]
    Auto,
    /// The exact (conditional on ties and zeros) sign-flip distribution of R⁺; falls back
    /// to the normal approximation beyond [`MAX_EXACT_N`] differences. Without ties and
    /// zeros this is scipy's `method="exact"`; with them scipy's "exact" uses the untied
    /// distribution at a rounded statistic, and this the permutation distribution.
    Exact,
    /// Normal approximation with the tie (and Pratt zero) correction.
    Asymptotic,
}

/// Options of [`wilcoxon_signed_rank`]; `Default` is scipy's defaults.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SignedRankOptions {
    /// Treatment of zero differences.
    pub zero_method: ZeroMethod,
    /// Continuity correction of the normal approximation (scipy's `correction`).
    pub correction: bool,
    /// P-value method.
    pub method: SrMethod,
}

/// Result of a two-sided Wilcoxon signed-rank test of a sample against μ₀.
#[derive(Debug, Clone, PartialEq)]
pub struct SignedRank {
    /// Finite differences (zeros included).
    pub n: usize,
    /// Zero differences among them.
    pub n_zero: usize,
    /// Rank sum of the positive differences.
    pub r_plus: Option<f64>,
    /// Rank sum of the negative differences.
    pub r_minus: Option<f64>,
    /// min(R⁺, R⁻), the `statistic` of scipy's two-sided test.
    pub statistic: Option<f64>,
    /// Standardised statistic (R⁺ − E R⁺)/σ (continuity-corrected if asked; normal
    /// approximation only, signed like R⁺ − E R⁺).
    pub z: Option<f64>,
    /// Two-sided p-value.
    pub p: Option<f64>,
    /// Method actually used (`Exact` or `Asymptotic`).
    pub method: SrMethod,
    /// Whether the non-zero |d_i| (with Pratt: all |d_i|) have ties.
    pub ties: bool,
}

/// Largest number of non-zero differences for which the exact distribution is computed
/// (the convolution costs ~n³/3 ≈ 2·10⁷ operations at 400); beyond it the normal
/// approximation is within ~6e-4 of the exact p (scipy, n = 400, normal data).
pub const MAX_EXACT_N: usize = 400;

/// Largest n for which `Auto` uses the exact distribution without ties or zeros (scipy).
const AUTO_EXACT_N: usize = 50;

/// Largest n for which `Auto` uses the exact permutation distribution with ties or zeros
/// (scipy: 2ⁿ sign flips ≤ its 9999 resamples).
const AUTO_PERMUTATION_N: usize = 13;

/// Two-sided Wilcoxon signed-rank test of `xs` against the exact value `mu0` (as
/// `scipy.stats.wilcoxon(numpy.asarray(xs) - mu0, zero_method=..., correction=...,
/// method=...)`).
///
/// Non-finite values are ignored. Degenerate inputs give `None` statistics and p, never
/// NaN: fewer than 2 finite values, a non-finite `mu0`, or no non-zero difference (all
/// values equal μ₀).
pub fn wilcoxon_signed_rank(xs: &[f64], mu0: f64, opts: SignedRankOptions) -> SignedRank {
    let d: Vec<f64> = if mu0.is_finite() {
        xs.iter()
            .filter(|x| x.is_finite())
            .map(|x| x - mu0)
            .filter(|d| d.is_finite())
            .collect()
    } else {
        Vec::new()
    };
    let n = d.len();
    let n_zero = d.iter().filter(|&&v| v == 0.0).count();
    let mut out = SignedRank {
        n,
        n_zero,
        r_plus: None,
        r_minus: None,
        statistic: None,
        z: None,
        p: None,
        method: SrMethod::Asymptotic,
        ties: false,
    };
    if n < 2 || n_zero == n {
        return out;
    }
    // the values that are ranked: Wilcox drops zeros, Pratt keeps them
    let ranked: Vec<f64> = match opts.zero_method {
        ZeroMethod::Wilcox => d.iter().copied().filter(|&v| v != 0.0).collect(),
        ZeroMethod::Pratt => d.clone(),
    };
    let abs: Vec<f64> = ranked.iter().map(|v| v.abs()).collect();
    let (ranks, _) = average_ranks(&abs);
    // tie groups among the non-zero |d| (zeros are not part of the tie correction)
    let nonzero_abs: Vec<f64> = abs.iter().copied().filter(|&a| a != 0.0).collect();
    let (_, ties) = average_ranks(&nonzero_abs);
    out.ties = !ties.is_empty();
    let (mut r_plus, mut r_minus) = (0.0, 0.0);
    // doubled ranks of the non-zero differences (integers: average ranks are k/2)
    let mut twice: Vec<usize> = Vec::with_capacity(ranks.len());
    for (v, r) in ranked.iter().zip(&ranks) {
        if *v > 0.0 {
            r_plus += r;
        } else if *v < 0.0 {
            r_minus += r;
        } else {
            continue;
        }
        twice.push((2.0 * r).round() as usize);
    }
    out.r_plus = finite(r_plus);
    out.r_minus = finite(r_minus);
    out.statistic = finite(r_plus.min(r_minus));

    let use_exact = match opts.method {
        SrMethod::Auto => {
            if out.ties || n_zero > 0 {
                n <= AUTO_PERMUTATION_N
            } else {
                n <= AUTO_EXACT_N
            }
        }
        SrMethod::Exact => true,
        SrMethod::Asymptotic => false,
    };
    if use_exact
        && twice.len() <= MAX_EXACT_N
        && let Some(p) = exact_two_sided(&twice, (2.0 * r_plus).round() as usize)
    {
        out.method = SrMethod::Exact;
        out.p = Some(p);
        return out;
    }

    // normal approximation (scipy's _wilcoxon_statistic)
    let count = ranked.len() as f64;
    let mut mean = count * (count + 1.0) / 4.0;
    let mut var24 = count * (count + 1.0) * (2.0 * count + 1.0);
    if opts.zero_method == ZeroMethod::Pratt {
        // Cureton (1967): the zeros' ranks 1..n_zero are never counted
        let z0 = n_zero as f64;
        mean -= z0 * (z0 + 1.0) / 4.0;
        var24 -= z0 * (z0 + 1.0) * (2.0 * z0 + 1.0);
    }
    let tie_term: f64 = ties
        .iter()
        .map(|&t| {
            let t = t as f64;
            t * t * t - t
        })
        .sum();
    let var = (var24 - 0.5 * tie_term) / 24.0;
    if !(var > 0.0 && var.is_finite()) {
        return out;
    }
    let se = var.sqrt();
    let mut z = (r_plus - mean) / se;
    if opts.correction {
        z -= z.signum() * 0.5 / se;
    }
    out.method = SrMethod::Asymptotic;
    out.z = finite(z);
    out.p = out
        .z
        .and_then(|z| normal_sf(z.abs()))
        .map(|s| (2.0 * s).clamp(0.0, 1.0));
    out
}

/// Two-sided p of the observed 2R⁺ = `obs` under independent ½-probability inclusion of
/// each doubled rank in `twice` (the sign-flip distribution).
fn exact_two_sided(twice: &[usize], obs: usize) -> Option<f64> {
    let total: usize = twice.iter().sum();
    if obs > total {
        return None;
    }
    let mut pmf = vec![0.0f64; total + 1];
    pmf[0] = 1.0;
    let mut top = 0;
    for &r in twice {
        // pmf'(k) = ½·pmf(k) + ½·pmf(k − r), high to low so pmf(k − r) is still old
        for k in (0..=top + r).rev() {
            let keep = if k <= top { pmf[k] } else { 0.0 };
            let add = if k >= r && k - r <= top {
                pmf[k - r]
            } else {
                0.0
            };
            pmf[k] = 0.5 * (keep + add);
        }
        top += r;
    }
    let upper: f64 = pmf[obs..].iter().sum();
    let lower: f64 = pmf[..=obs].iter().sum();
    finite((2.0 * upper.min(lower)).clamp(0.0, 1.0))
}
