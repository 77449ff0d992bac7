//! A confidence interval of the mean of a quantity bounded in [lo, hi] (e.g. an asymmetry
//! index or a damage fraction in [0, 1]) that stays inside its bounds.
//!
//! Method: the t interval of the mean on the logit scale by the delta method, back-transformed.
//! With u = (x̄ − lo)/(hi − lo) the mean mapped to (0, 1) and s_u = sem/(hi − lo) its standard
//! error, logit u = ln(u/(1−u)) has standard error s_u/(u(1−u)) (first-order delta method), and
//! the interval is expit(logit u ± t_{(1+level)/2, n−1} · s_u/(u(1−u))) mapped back to [lo, hi].
//! It is asymmetric (longer away from the nearer bound) and never leaves (lo, hi); near the
//! middle it equals the plain t interval to first order. Where the logit is undefined — a
//! mean at a bound (every run there, sem = 0) — the interval is the plain t interval clamped to
//! the bounds (a single point when sem = 0).
//!
//! A quantity bounded below only ([lo, ∞): a magnitude such as |deflection|) uses the log
//! scale the same way: lo + exp(ln(x̄ − lo) ± t · sem/(x̄ − lo)), which stays above lo.

use super::describe::Describe;
use super::dist::{finite, t_critical, valid_level};

/// The interval of the mean of `d` (a [`Describe`] of the sample) for a quantity bounded in
/// `[lo, hi]`, at `d.level`: `(low, high)`, or `None` where the t interval is undefined
/// (n < 2, invalid level, lo ≥ hi).
pub fn bounded_mean_ci(d: &Describe, (lo, hi): (f64, f64)) -> Option<(f64, f64)> {
    let (mean, sem) = (d.mean?, d.sem?);
    let usable = lo < hi && lo.is_finite() && !hi.is_nan() && valid_level(d.level);
    if !usable || d.n < 2 {
        return None;
    }
    let t = t_critical(d.level, d.n as f64 - 1.0)?;
    if hi == f64::INFINITY {
        let a = mean - lo;
        if a <= 0.0 || sem == 0.0 {
            let h = t * sem;
            return Some((finite((mean - h).max(lo))?, finite(mean + h)?));
        }
        let se = sem / a;
        return Some((
            finite(lo + a * (-t * se).exp())?,
            finite(lo + a * (t * se).exp())?,
        ));
    }
    let w = hi - lo;
    let u = (mean - lo) / w;
    let su = sem / w;
    if u <= 0.0 || u >= 1.0 || su == 0.0 {
        let h = t * sem;
        return Some((
            finite((mean - h).clamp(lo, hi))?,
            finite((mean + h).clamp(lo, hi))?,
        ));
    }
    let logit = (u / (1.0 - u)).ln();
    let se = su / (u * (1.0 - u));
    let expit = |z: f64| 1.0 / (1.0 + (-z).exp());
    Some((
        finite(lo + w * expit(logit - t * se))?,
        finite(lo + w * expit(logit + t * se))?,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::describe_at;

    // Ten asymmetry indices near 0: x̄ = 0.05, s = 0.0527 (sem 0.01667). The plain t interval
    // (t₉ = 2.2622) is 0.05 ± 0.0377 = [0.0123, 0.0877]; on the logit scale
    // logit 0.05 = −2.9444, se = 0.01667/(0.05·0.95) = 0.3509, so
    // expit(−2.9444 ± 0.7938) = [0.0232, 0.1043], inside (0, 1) and shifted away from 0.
    #[test]
    fn logit_interval_of_a_mean_near_zero() {
        let xs = [0.0, 0.0, 0.0, 0.0, 0.1, 0.1, 0.1, 0.1, 0.1, 0.0];
        let d = describe_at(&xs, 0.95);
        assert!((d.mean.unwrap() - 0.05).abs() < 1e-12);
        let (a, b) = bounded_mean_ci(&d, (0.0, 1.0)).unwrap();
        let se = d.sem.unwrap() / (0.05 * 0.95);
        let t = 2.262_157_162_8;
        let expit = |z: f64| 1.0 / (1.0 + (-z).exp());
        let logit = (0.05f64 / 0.95).ln();
        assert!((a - expit(logit - t * se)).abs() < 1e-9);
        assert!((b - expit(logit + t * se)).abs() < 1e-9);
        assert!((a - 0.02324).abs() < 1e-4, "{a}");
        assert!((b - 0.10427).abs() < 1e-4, "{b}");
        // Nine zeros and 0.3: the plain interval is [−0.038, 0.138]; the logit one
        // [0.0030, 0.2416] stays above 0.
        let wide = describe_at(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.3], 0.95);
        assert!(wide.ci_low.unwrap() < 0.0);
        let (a, b) = bounded_mean_ci(&wide, (0.0, 1.0)).unwrap();
        assert!(
            (a - 0.002994).abs() < 1e-5 && (b - 0.24159).abs() < 1e-4,
            "[{a}, {b}]"
        );
    }

    // Near the middle the logit interval is the t interval to first order: at x̄ = 1/2 the
    // upper end is 1/2 + tanh(2h)/2 with h = t·sem, i.e. 1/2 + h − (4/3)h³ + …
    #[test]
    fn logit_interval_is_the_t_interval_in_the_middle() {
        let xs = [0.49, 0.51, 0.5, 0.48, 0.52];
        let d = describe_at(&xs, 0.95);
        let (a, b) = bounded_mean_ci(&d, (0.0, 1.0)).unwrap();
        let h = 0.5 * (d.ci_high.unwrap() - d.ci_low.unwrap());
        assert!((b - (0.5 + 0.5 * (2.0 * h).tanh())).abs() < 1e-12);
        assert!(
            (a - d.ci_low.unwrap()).abs() < 1.5 * h.powi(3),
            "{a} {:?}",
            d.ci_low
        );
        assert!((b - d.ci_high.unwrap()).abs() < 1.5 * h.powi(3));
    }

    // A magnitude in [0, ∞): ten values 0, …, 0, 3 (x̄ = 0.3, sem = 0.3, t₉ = 2.2622): the
    // plain interval [−0.379, 0.979] crosses 0; on the log scale 0.3·exp(∓2.2622) =
    // [0.0312, 2.881] stays above it.
    #[test]
    fn log_interval_of_a_magnitude() {
        let d = describe_at(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 3.0], 0.95);
        assert!((d.sem.unwrap() - 0.3).abs() < 1e-12);
        let (a, b) = bounded_mean_ci(&d, (0.0, f64::INFINITY)).unwrap();
        let t: f64 = 2.262_157_162_8;
        assert!((a - 0.3 * (-t).exp()).abs() < 1e-9 && (b - 0.3 * t.exp()).abs() < 1e-9);
        assert!(
            (a - 0.03122).abs() < 1e-4 && (b - 2.8811).abs() < 1e-3,
            "[{a}, {b}]"
        );
    }

    // Every run at a bound: the interval is that point; other bounds are mapped linearly.
    #[test]
    fn at_a_bound_and_other_bounds() {
        let d = describe_at(&[0.0, 0.0, 0.0], 0.95);
        assert_eq!(bounded_mean_ci(&d, (0.0, 1.0)), Some((0.0, 0.0)));
        let d = describe_at(&[1.0, 1.0], 0.95);
        assert_eq!(bounded_mean_ci(&d, (0.0, 1.0)), Some((1.0, 1.0)));
        // [0, 100] %: the same interval as [0, 1] scaled by 100.
        let xs = [0.0, 0.0, 0.0, 0.0, 0.1, 0.1, 0.1, 0.1, 0.1, 0.0];
        let (a1, b1) = bounded_mean_ci(&describe_at(&xs, 0.95), (0.0, 1.0)).unwrap();
        let pct: Vec<f64> = xs.iter().map(|x| 100.0 * x).collect();
        let (a, b) = bounded_mean_ci(&describe_at(&pct, 0.95), (0.0, 100.0)).unwrap();
        assert!((a - 100.0 * a1).abs() < 1e-9 && (b - 100.0 * b1).abs() < 1e-9);
        // One run: no interval.
        assert_eq!(
            bounded_mean_ci(&describe_at(&[0.2], 0.95), (0.0, 1.0)),
            None
        );
    }
}
