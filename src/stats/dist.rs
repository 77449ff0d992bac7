//! Distribution helpers (Student t, standard normal) built on `statrs` special functions.
//!
//! Every function validates its arguments and returns `None` instead of panicking.
//!
//! Student t: the CDF is statrs' regularized incomplete beta,
//! P(|T| ≥ t) = I_{ν/(ν+t²)}(ν/2, ½) (via `checked_beta_reg`, which never panics and runs
//! a bounded continued fraction; the argument pair is chosen so that statrs never forms
//! 1 − x itself, which cost up to 1e-8 near t = 0). Quantiles are found by a bracketed,
//! safeguarded Newton iteration on that function in log t.
//! `statrs::distribution::StudentsT::inverse_cdf` is *not* used: in statrs 0.19.1 it
//! panics for p = 1e-300 (ν = 1), does not terminate for ν = 1e8, returns 1.2208 instead
//! of 1.2816 for ν = 1e7, p = 0.9, and is far off for ν ≤ 0.001. For ν > 10⁴, where the
//! continued fraction loses accuracy (1e-10 at ν = 1e5, 1e-6 at ν = 1e10), the
//! Cornish–Fisher expansion t = z + g₁(z)/ν + … + g₄(z)/ν⁴ is used instead while
//! t²/ν ≤ 0.02, for the quantile and, inverted, for the p-value. Checked against
//! `scipy.stats.t` on a grid ν ∈ [0.5, 1e15], p ∈ [1e-20, 1 − 1e-14]: worst relative
//! error ~1e-10 (SciPy itself overflows or loses digits in some far tails checked).
//!
//! Normal: the tail is ½·Q(½, z²/2) (statrs' incomplete gamma, ~1e-14) because statrs'
//! `erfc` is only good to ~1e-10; the quantile uses statrs' `erfc_inv` (~1e-16).

use statrs::distribution::{Continuous, StudentsT};
use statrs::function::beta::{checked_beta_reg, checked_ln_beta};
use statrs::function::erf::erfc_inv;
use statrs::function::gamma::{checked_gamma_lr, checked_gamma_ur};

/// `Some(x)` when `x` is finite, `None` otherwise (NaN or ±∞ never leave this module).
pub(crate) fn finite(x: f64) -> Option<f64> {
    if x.is_finite() { Some(x) } else { None }
}

/// `true` for a confidence level usable for an interval: finite and strictly in (0, 1).
pub fn valid_level(level: f64) -> bool {
    level.is_finite() && level > 0.0 && level < 1.0
}

/// Above this many degrees of freedom the Cornish–Fisher expansion replaces the
/// incomplete-beta evaluation.
const DF_EXPANSION: f64 = 1e4;

/// The expansion is used for ν > DF_EXPANSION while t²/ν ≤ 0.02 (its error grows with
/// t²/ν: 1e-10 at 0.02, 3e-6 at 0.14); beyond that p underflows or ν ≤ 7e4, where the
/// incomplete beta is still good to ~1e-10.
fn use_expansion(t: f64, df: f64) -> bool {
    df > DF_EXPANSION && t * t <= 0.02 * df
}

fn valid_df(df: f64) -> bool {
    !df.is_nan() && df > 0.0
}

/// I_x(a, b) given both x and y = 1 − x (each computed without cancellation): the
/// continued fraction is evaluated on whichever side statrs would not reflect, so statrs
/// never forms 1 − x itself.
fn beta_reg_xy(a: f64, b: f64, x: f64, y: f64) -> Option<f64> {
    let v = if x < (a + 1.0) / (a + b + 2.0) {
        checked_beta_reg(a, b, x.clamp(0.0, 1.0)).ok()?
    } else {
        1.0 - checked_beta_reg(b, a, y.clamp(0.0, 1.0)).ok()?
    };
    finite(v.clamp(0.0, 1.0))
}

/// Upper tail P(T ≥ x) for x ≥ 0 and ν ≤ DF_EXPANSION: ½·I_{ν/(ν+x²)}(ν/2, ½).
fn t_sf_beta(x: f64, df: f64) -> Option<f64> {
    if x == 0.0 {
        return Some(0.5);
    }
    // r = ν/(ν+x²) and 1 − r = x²/(ν+x²) without overflow of x² or cancellation
    let w = df.sqrt() / x; // √ν/x
    let (r, one_minus_r) = if w <= 1.0 {
        let w2 = w * w;
        if w2 <= 1e-300 {
            // r underflows: use the leading term I_r(a, ½) = r^a/(a·B(a, ½))·(1 + O(r)),
            // in logs with ln r = ln ν − 2 ln x (relative error < 1e-300)
            let a = 0.5 * df;
            let ln_r = df.ln() - 2.0 * x.ln();
            let ln_ib = a * ln_r - a.ln() - checked_ln_beta(a, 0.5).ok()?;
            return finite(0.5 * ln_ib.exp().min(1.0));
        }
        (w2 / (1.0 + w2), 1.0 / (1.0 + w2))
    } else {
        let v2 = 1.0 / (w * w); // x²/ν
        (1.0 / (1.0 + v2), v2 / (1.0 + v2))
    };
    beta_reg_xy(0.5 * df, 0.5, r, one_minus_r).map(|ib| 0.5 * ib)
}

/// Cornish–Fisher expansion of the t quantile in powers of 1/ν, and its z-derivative.
fn cornish_fisher(z: f64, df: f64) -> (f64, f64) {
    let z2 = z * z;
    let g1 = z * (z2 + 1.0) / 4.0;
    let g2 = z * ((5.0 * z2 + 16.0) * z2 + 3.0) / 96.0;
    let g3 = z * (((3.0 * z2 + 19.0) * z2 + 17.0) * z2 - 15.0) / 384.0;
    let g4 = z * ((((79.0 * z2 + 776.0) * z2 + 1482.0) * z2 - 1920.0) * z2 - 945.0) / 92160.0;
    let d1 = (3.0 * z2 + 1.0) / 4.0;
    let d2 = ((25.0 * z2 + 48.0) * z2 + 3.0) / 96.0;
    let d3 = (((21.0 * z2 + 95.0) * z2 + 51.0) * z2 - 15.0) / 384.0;
    let d4 = ((((711.0 * z2 + 5432.0) * z2 + 7410.0) * z2 - 5760.0) * z2 - 945.0) / 92160.0;
    let v = 1.0 / df;
    let t = z + v * (g1 + v * (g2 + v * (g3 + v * g4)));
    let dt = 1.0 + v * (d1 + v * (d2 + v * (d3 + v * d4)));
    (t, dt)
}

/// Upper-tail standard normal quantile: z with P(Z ≥ z) = alpha, alpha ∈ (0, 1).
fn z_upper(alpha: f64) -> Option<f64> {
    if !(alpha > 0.0 && alpha < 1.0) {
        return None;
    }
    finite(std::f64::consts::SQRT_2 * erfc_inv(2.0 * alpha))
}

thread_local! {
    /// The t quantiles computed on this thread, by (alpha, df) bits.
    static T_QUANTILES: std::cell::RefCell<std::collections::HashMap<(u64, u64), Option<f64>>> =
        std::cell::RefCell::new(std::collections::HashMap::new());
}

/// x ≥ 0 with P(T ≥ x) = alpha, alpha ∈ (0, ½]. Memoised (a pure function, so the values
/// are the same bits): the report of a study of 10⁴ grid points asks for the same few
/// quantiles (one confidence level, n − 1 degrees of freedom) 10⁵ times, and each costs a
/// root search over the incomplete beta function.
fn t_upper_quantile(alpha: f64, df: f64) -> Option<f64> {
    let key = (alpha.to_bits(), df.to_bits());
    if let Some(q) = T_QUANTILES.with(|m| m.borrow().get(&key).copied()) {
        return q;
    }
    let q = t_upper_quantile_uncached(alpha, df);
    T_QUANTILES.with(|m| {
        let mut m = m.borrow_mut();
        // Bounded: a pathological caller (every df distinct) cannot grow it without end.
        if m.len() >= 4096 {
            m.clear();
        }
        m.insert(key, q);
    });
    q
}

fn t_upper_quantile_uncached(alpha: f64, df: f64) -> Option<f64> {
    if alpha >= 0.5 {
        return Some(0.0);
    }
    let z = z_upper(alpha)?;
    if use_expansion(z, df) {
        return finite(cornish_fisher(z, df).0);
    }
    // Solve g(u) = ln sf(e^u) − ln alpha = 0 for u = ln x; g is decreasing, and nearly
    // linear in the power-law tail, so Newton in u converges fast.
    let ln_alpha = alpha.ln();
    // An unrepresentable tail (None) is treated as lying above the root; the final check
    // below rejects a "root" that is only the edge of the representable range.
    let g = |u: f64| -> f64 {
        match t_sf_beta(u.exp(), df) {
            Some(s) if s > 0.0 => s.ln() - ln_alpha,
            _ => f64::NEG_INFINITY,
        }
    };
    let dist = StudentsT::new(0.0, 1.0, df).ok()?;
    // start from the normal quantile
    let mut u = z.max(1e-300).ln();
    let (mut lo, mut hi) = (f64::NAN, f64::NAN);
    let mut gu = g(u);
    // bracket the root: lo with g ≥ 0, hi with g < 0
    let mut step = 1.0;
    const U_MIN: f64 = -745.0; // e^u stays a positive f64
    const U_MAX: f64 = 709.0;
    for _ in 0..200 {
        let next = if gu >= 0.0 {
            lo = u;
            if hi.is_finite() {
                break;
            }
            (u + step).min(U_MAX)
        } else {
            hi = u;
            if lo.is_finite() {
                break;
            }
            (u - step).max(U_MIN)
        };
        if next == u {
            return None; // the quantile is not representable
        }
        u = next;
        step *= 2.0;
        gu = g(u);
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return None;
    }
    // safeguarded Newton on [lo, hi]
    u = 0.5 * (lo + hi);
    for _ in 0..200 {
        let gu = g(u);
        if gu >= 0.0 {
            lo = u;
        } else {
            hi = u;
        }
        if hi - lo <= 1e-15 * u.abs().max(1.0) {
            break;
        }
        let x = u.exp();
        let Some(s) = t_sf_beta(x, df) else {
            u = 0.5 * (lo + hi);
            continue;
        };
        // d/du ln sf(e^u) = −x·pdf(x)/sf(x)
        let slope = -x * dist.pdf(x) / s;
        let newton = u - gu / slope;
        let next = if newton.is_finite() && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - u).abs() <= 1e-16 * u.abs().max(1.0) {
            u = next;
            break;
        }
        u = next;
    }
    if g(u).abs() > 1e-9 {
        return None;
    }
    finite(u.exp())
}

/// Quantile (inverse CDF) of Student's t with `df` degrees of freedom at probability `p`
/// (as `scipy.stats.t.ppf(p, df)`). `None` when `p ∉ (0, 1)`, `df` is not positive, or
/// the quantile overflows; an infinite `df` gives the normal quantile.
pub fn t_quantile(p: f64, df: f64) -> Option<f64> {
    if !(p.is_finite() && p > 0.0 && p < 1.0 && valid_df(df)) {
        return None;
    }
    if df.is_infinite() {
        return normal_quantile(p);
    }
    if p > 0.5 {
        t_upper_quantile(1.0 - p, df)
    } else {
        t_upper_quantile(p, df).map(|x| -x)
    }
}

/// Two-sided critical value t* with P(|T| ≤ t*) = `level` (i.e. `t.ppf((1+level)/2, df)`,
/// computed from the tail (1 − level)/2 without cancellation).
pub fn t_critical(level: f64, df: f64) -> Option<f64> {
    if !valid_level(level) || !valid_df(df) {
        return None;
    }
    if df.is_infinite() {
        return z_critical(level);
    }
    t_upper_quantile(0.5 * (1.0 - level), df)
}

/// Two-sided p-value P(|T| ≥ |t|) for Student's t with `df` degrees of freedom
/// (as `2*scipy.stats.t.sf(abs(t), df)`). `None` for non-finite `t` or invalid `df`.
pub fn t_two_sided_p(t: f64, df: f64) -> Option<f64> {
    if !t.is_finite() || !valid_df(df) {
        return None;
    }
    let t = t.abs();
    if df.is_infinite() {
        return normal_two_sided_p(t);
    }
    if use_expansion(t, df) {
        // invert the Cornish–Fisher expansion for z, then p = 2·P(Z ≥ z)
        let mut z = t;
        for _ in 0..50 {
            let (tz, dtz) = cornish_fisher(z, df);
            let next = z - (tz - t) / dtz;
            if !next.is_finite() {
                return None;
            }
            let done = (next - z).abs() <= 1e-15 * next.abs().max(1e-300);
            z = next;
            if done {
                break;
            }
        }
        return normal_two_sided_p(z);
    }
    t_sf_beta(t, df).map(|s| (2.0 * s).clamp(0.0, 1.0))
}

/// Quantile of the standard normal distribution; `None` when `p ∉ (0, 1)`.
pub fn normal_quantile(p: f64) -> Option<f64> {
    if !(p.is_finite() && p > 0.0 && p < 1.0) {
        return None;
    }
    if p > 0.5 {
        z_upper(1.0 - p)
    } else {
        z_upper(p).map(|z| -z)
    }
}

/// Two-sided critical value z* of the standard normal for a confidence `level`.
pub fn z_critical(level: f64) -> Option<f64> {
    if !valid_level(level) {
        return None;
    }
    z_upper(0.5 * (1.0 - level))
}

/// Upper tail P(Z ≥ z) of the standard normal (z may be ±∞; NaN gives `None`).
///
/// Computed as ½·Q(½, z²/2) with statrs' regularized incomplete gamma (accurate to
/// ~1e-14; statrs' `erfc` is only good to ~1e-10).
pub fn normal_sf(z: f64) -> Option<f64> {
    if z.is_nan() {
        return None;
    }
    let q = 0.5 * z * z;
    if q.is_infinite() || q > 800.0 {
        return Some(if z > 0.0 { 0.0 } else { 1.0 });
    }
    if q <= 0.0 {
        return Some(0.5);
    }
    let v = if z > 0.0 {
        0.5 * checked_gamma_ur(0.5, q).ok()?
    } else {
        0.5 + 0.5 * checked_gamma_lr(0.5, q).ok()?
    };
    finite(v.clamp(0.0, 1.0))
}

/// Two-sided p-value 2·P(Z ≥ |z|) of the standard normal; `None` for non-finite `z`.
pub fn normal_two_sided_p(z: f64) -> Option<f64> {
    if !z.is_finite() {
        return None;
    }
    normal_sf(z.abs()).map(|s| (2.0 * s).clamp(0.0, 1.0))
}
