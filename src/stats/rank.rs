//! Rank statistics: average ranks, Mann–Whitney U, Spearman ρ.

use super::dist::{finite, normal_sf, t_two_sided_p};

/// Ranks 1..=n of `xs` with ties given their average rank (as
/// `scipy.stats.rankdata(xs, method='average')`), plus the sizes of the tie groups
/// (groups of size ≥ 2 only). Values are compared with `f64::total_cmp`.
pub fn average_ranks(xs: &[f64]) -> (Vec<f64>, Vec<usize>) {
    let mut idx: Vec<usize> = (0..xs.len()).collect();
    idx.sort_by(|&i, &j| xs[i].total_cmp(&xs[j]));
    let mut ranks = vec![0.0; xs.len()];
    let mut ties = Vec::new();
    let mut start = 0;
    while start < idx.len() {
        let mut end = start + 1;
        while end < idx.len() && xs[idx[end]] == xs[idx[start]] {
            end += 1;
        }
        // positions start..end (0-based) share ranks start+1..=end; average = (start+1+end)/2
        let r = 0.5 * ((start + 1 + end) as f64);
        for &i in &idx[start..end] {
            ranks[i] = r;
        }
        if end - start >= 2 {
            ties.push(end - start);
        }
        start = end;
    }
    (ranks, ties)
}

/// How the Mann–Whitney p-value is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MwMethod {
    /// scipy's `method='auto'`: exact when there are no ties and at least one sample has
    /// at most 8 values, asymptotic otherwise (with the same fallbacks as `Exact`).
    Auto,
    /// Exact null distribution of U (falls back to asymptotic when there are ties, when
    /// the counts could overflow, C(n_a+n_b, n_a) > 1e36, or when n_a·n_b > 10⁶).
    Exact,
    /// Normal approximation with tie and continuity correction.
    Asymptotic,
}

/// Result of a two-sided Mann–Whitney U test of a against b.
#[derive(Debug, Clone, PartialEq)]
pub struct MannWhitney {
    /// Finite values in a.
    pub n_a: usize,
    /// Finite values in b.
    pub n_b: usize,
    /// U of sample a: R_a − n_a(n_a+1)/2 = #{(i,j): a_i > b_j} + ½#{a_i = b_j}
    /// (the `statistic` of `scipy.stats.mannwhitneyu(a, b)`).
    pub u_a: Option<f64>,
    /// U of sample b = n_a·n_b − u_a.
    pub u_b: Option<f64>,
    /// u_a/(n_a·n_b) = P(A > B) + ½P(A = B), the common-language effect size
    /// (> 0.5 means a tends to be larger).
    pub prob_a_greater: Option<f64>,
    /// Standardised statistic (max(U_a, U_b) − n_a n_b/2 − ½)/σ (asymptotic method only).
    pub z: Option<f64>,
    /// Two-sided p-value.
    pub p: Option<f64>,
    /// Method actually used (`Exact` or `Asymptotic`).
    pub method: MwMethod,
    /// Whether the pooled sample has ties.
    pub ties: bool,
}

/// [`mann_whitney_with`] using [`MwMethod::Auto`], like `scipy.stats.mannwhitneyu(a, b)`.
pub fn mann_whitney(a: &[f64], b: &[f64]) -> MannWhitney {
    mann_whitney_with(a, b, MwMethod::Auto)
}

/// Two-sided Mann–Whitney U test, as `scipy.stats.mannwhitneyu(a, b, method=...)`
/// (`use_continuity=True`).
///
/// Asymptotic: z = (U − n_a n_b/2 − ½)/σ with U = max(U_a, U_b) and
/// σ² = n_a n_b/12·((N+1) − Σ(t³−t)/(N(N−1))), p = min(1, 2·(1 − Φ(z))).
/// Exact: p = min(1, 2·P(U ≥ max(U_a, U_b))) under the permutation distribution.
/// Non-finite values are ignored; an empty group → all statistics `None`. When every
/// value is tied σ = 0: z is `None` and p = 1 (every permutation gives the same U).
pub fn mann_whitney_with(a: &[f64], b: &[f64], method: MwMethod) -> MannWhitney {
    let a: Vec<f64> = a.iter().copied().filter(|x| x.is_finite()).collect();
    let b: Vec<f64> = b.iter().copied().filter(|x| x.is_finite()).collect();
    let (na, nb) = (a.len(), b.len());
    let mut out = MannWhitney {
        n_a: na,
        n_b: nb,
        u_a: None,
        u_b: None,
        prob_a_greater: None,
        z: None,
        p: None,
        method: MwMethod::Asymptotic,
        ties: false,
    };
    if na == 0 || nb == 0 {
        return out;
    }
    let pooled: Vec<f64> = a.iter().chain(b.iter()).copied().collect();
    let (ranks, ties) = average_ranks(&pooled);
    out.ties = !ties.is_empty();
    let r_a: f64 = ranks[..na].iter().sum();
    let (naf, nbf) = (na as f64, nb as f64);
    let u_a = r_a - naf * (naf + 1.0) / 2.0;
    let u_b = naf * nbf - u_a;
    out.u_a = finite(u_a);
    out.u_b = finite(u_b);
    out.prob_a_greater = finite(u_a / (naf * nbf));
    let u = u_a.max(u_b);

    let want_exact = match method {
        MwMethod::Auto => !out.ties && (na <= 8 || nb <= 8),
        MwMethod::Exact => !out.ties,
        MwMethod::Asymptotic => false,
    };
    if want_exact {
        // u is an integer when there are no ties.
        if let Some(sf) = exact_sf(na, nb, u.round() as usize) {
            out.method = MwMethod::Exact;
            out.p = finite((2.0 * sf).clamp(0.0, 1.0));
            return out;
        }
    }
    out.method = MwMethod::Asymptotic;
    let n = naf + nbf;
    let tie_term: f64 = ties
        .iter()
        .map(|&t| {
            let t = t as f64;
            t * t * t - t
        })
        .sum();
    let var = naf * nbf / 12.0 * ((n + 1.0) - tie_term / (n * (n - 1.0)));
    if !(var > 0.0 && var.is_finite()) {
        // Every value tied (or n = 2 with a tie): the statistic cannot vary.
        out.p = Some(1.0);
        return out;
    }
    let z = (u - naf * nbf / 2.0 - 0.5) / var.sqrt();
    out.z = finite(z);
    out.p = out.z.and_then(normal_sf).map(|s| (2.0 * s).clamp(0.0, 1.0));
    out
}

/// Largest n_a·n_b for the exact distribution (memory/time bound); beyond it the
/// normal approximation is used, which is then very accurate.
const MAX_EXACT_CELLS: usize = 1_000_000;

/// P(U ≥ u) under H0 for sample sizes (m, n) without ties, from the generating function
/// Π_{i=1..m} (1 − q^{n+i})/(1 − q^i) (Gaussian binomial), in exact i128 arithmetic.
/// `None` when the total count C(m+n, m) could exceed 1e36.
fn exact_sf(m: usize, n: usize, u: usize) -> Option<f64> {
    let (m, n) = (m.min(n), m.max(n));
    let ln_total = statrs::function::gamma::ln_gamma((m + n) as f64 + 1.0)
        - statrs::function::gamma::ln_gamma(m as f64 + 1.0)
        - statrs::function::gamma::ln_gamma(n as f64 + 1.0);
    if !(ln_total.is_finite() && ln_total < 36.0 * std::f64::consts::LN_10) {
        return None;
    }
    let max_u = m.checked_mul(n)?;
    if max_u > MAX_EXACT_CELLS {
        return None;
    }
    if u > max_u {
        return Some(0.0);
    }
    // c holds the coefficients of the polynomial; degree grows to m·n.
    let mut c: Vec<i128> = vec![0; max_u + 1];
    c[0] = 1;
    for i in 1..=m {
        let deg_new = i * n;
        // multiply by (1 − q^{n+i}): c[k] −= c[k − (n+i)], high to low degree; terms above
        // deg_new are not needed (the exact division below only looks downwards)
        let s = n + i;
        if s <= deg_new {
            for k in (s..=deg_new).rev() {
                let v = c[k - s];
                c[k] = c[k].checked_sub(v)?;
            }
        }
        // divide by (1 − q^i): c[k] += c[k − i], low to high degree
        for k in i..=deg_new {
            let v = c[k - i];
            c[k] = c[k].checked_add(v)?;
        }
    }
    let total: i128 = c.iter().sum();
    let tail: i128 = c[u..].iter().sum();
    if total <= 0 || tail < 0 {
        return None;
    }
    finite(tail as f64 / total as f64)
}

/// Spearman rank correlation with its two-sided p-value.
#[derive(Debug, Clone, PartialEq)]
pub struct Spearman {
    /// Complete (both finite) pairs used.
    pub n: usize,
    /// ρ = Pearson correlation of the average ranks (n ≥ 3, neither variable constant).
    pub rho: Option<f64>,
    /// Two-sided p from t = ρ√((n−2)/(1−ρ²)) with n − 2 df (`scipy.stats.spearmanr`);
    /// |ρ| = 1 gives p = 0 (the limit t → ∞).
    pub p: Option<f64>,
}

/// Spearman ρ of the pairs `(x_i, y_i)` (e.g. x = heterogeneity M, y = a metric), with
/// ties given average ranks, as `scipy.stats.spearmanr(x, y)`. Pairs with a non-finite
/// member are dropped. n < 3 or a constant x or y → `None`.
pub fn spearman(pairs: &[(f64, f64)]) -> Spearman {
    let (x, y): (Vec<f64>, Vec<f64>) = pairs
        .iter()
        .copied()
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .unzip();
    let n = x.len();
    let mut out = Spearman {
        n,
        rho: None,
        p: None,
    };
    if n < 3 {
        return out;
    }
    let (rx, _) = average_ranks(&x);
    let (ry, _) = average_ranks(&y);
    let mean = (n as f64 + 1.0) / 2.0; // mean of average ranks is always (n+1)/2
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in rx.iter().zip(&ry) {
        let (dx, dy) = (a - mean, b - mean);
        sxy += dx * dy;
        sxx += dx * dx;
        syy += dy * dy;
    }
    if !(sxx > 0.0 && syy > 0.0) {
        return out;
    }
    let rho = (sxy / (sxx * syy).sqrt()).clamp(-1.0, 1.0);
    out.rho = finite(rho);
    let df = n as f64 - 2.0;
    out.p = if (1.0 - rho.abs()) <= 0.0 {
        Some(0.0)
    } else {
        let t = rho * (df / ((1.0 - rho) * (1.0 + rho))).sqrt();
        t_two_sided_p(t, df)
    };
    out
}
