//! The mean of a sampled signal over one period of its oscillation: the dominant period of a
//! ringing signal (first peak of the autocorrelation of the signal less its slow trend) and
//! the centred moving mean over that many samples, which cancels a sinusoid of that period
//! exactly and leaves a linear trend unchanged. Used to show an undamped explicit run's force
//! through its elastic ringing.

/// The centred moving mean of `ys` over `window` samples (an odd window is centred on the
/// sample; an even one spans one more sample on the right half-weighted at both ends, so that
/// it still covers exactly `window` sample intervals). Near the ends the window is shortened
/// symmetrically (down to the sample itself at the first and last).
pub fn moving_mean(ys: &[f64], window: usize) -> Vec<f64> {
    let n = ys.len();
    if window <= 1 || n == 0 {
        return ys.to_vec();
    }
    // Prefix sums for O(n).
    let mut pre = Vec::with_capacity(n + 1);
    pre.push(0.0);
    for y in ys {
        pre.push(pre.last().copied().unwrap_or(0.0) + y);
    }
    let sum = |a: usize, b: usize| pre[b + 1] - pre[a]; // a..=b
    (0..n)
        .map(|i| {
            let h = (window / 2).min(i).min(n - 1 - i);
            if window % 2 == 1 || h < window / 2 {
                // Odd, or shortened at an end: the symmetric 2h + 1 samples.
                sum(i - h, i + h) / (2 * h + 1) as f64
            } else {
                // Even window w = 2h: samples i−h..=i+h with the two ends at weight ½.
                (sum(i - h, i + h) - 0.5 * (ys[i - h] + ys[i + h])) / window as f64
            }
        })
        .collect()
}

/// The dominant period (in samples) of the oscillation of `ys` about its slow trend: the lag
/// of the highest autocorrelation peak after its first zero crossing, among lags up to a
/// quarter of the length. `None` when the signal is too short (fewer than 16 samples) or has
/// no oscillation (the residual is zero, or its autocorrelation never crosses zero).
pub fn dominant_period(ys: &[f64]) -> Option<usize> {
    let n = ys.len();
    if n < 16 {
        return None;
    }
    // Slow trend: a moving mean over a tenth of the signal.
    let trend = moving_mean(ys, (n / 10).max(3) | 1);
    let r: Vec<f64> = ys.iter().zip(&trend).map(|(y, t)| y - t).collect();
    let var: f64 = r.iter().map(|x| x * x).sum();
    if var <= 0.0 || !var.is_finite() {
        return None;
    }
    let acf = |lag: usize| {
        r[..n - lag]
            .iter()
            .zip(&r[lag..])
            .map(|(a, b)| a * b)
            .sum::<f64>()
            / var
    };
    let max_lag = n / 4;
    let mut lag = 1;
    while lag < max_lag && acf(lag) > 0.0 {
        lag += 1;
    }
    if lag >= max_lag {
        return None;
    }
    let (mut best, mut best_v) = (None, 0.0);
    for l in lag..max_lag {
        let v = acf(l);
        if v > best_v {
            best_v = v;
            best = Some(l);
        } else if best.is_some() && v < 0.0 {
            break; // past the first positive lobe
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    // A ramp with a sine of period 40 samples and amplitude 20 on it (ringing on a loading
    // curve): the period is found, and the moving mean over it returns the ramp to 1e-9
    // (the sum of a sinusoid over whole periods is zero; a centred mean keeps a line).
    #[test]
    fn the_mean_over_one_period_removes_a_sine() {
        let ys: Vec<f64> = (0..2000)
            .map(|i| 0.1 * i as f64 + 20.0 * (2.0 * PI * i as f64 / 40.0).sin())
            .collect();
        assert_eq!(dominant_period(&ys), Some(40));
        let m = moving_mean(&ys, 40);
        for (i, v) in m.iter().enumerate().skip(20).take(1960) {
            assert!((v - 0.1 * i as f64).abs() < 1e-9, "{i}: {v}");
        }
        // An odd period: 37 samples.
        let ys: Vec<f64> = (0..2000)
            .map(|i| 5.0 + 3.0 * (2.0 * PI * i as f64 / 37.0).sin())
            .collect();
        assert_eq!(dominant_period(&ys), Some(37));
        let m = moving_mean(&ys, 37);
        assert!(m[100..1900].iter().all(|v| (v - 5.0).abs() < 1e-9));
    }

    #[test]
    fn no_oscillation_no_period() {
        let line: Vec<f64> = (0..500).map(|i| i as f64).collect();
        assert_eq!(dominant_period(&line), None);
        assert_eq!(dominant_period(&[1.0; 10]), None);
        assert_eq!(moving_mean(&[1.0, 2.0, 3.0], 1), vec![1.0, 2.0, 3.0]);
        // Ends shorten symmetrically: the first and last samples are their own mean.
        let m = moving_mean(&[0.0, 1.0, 2.0, 3.0, 4.0], 3);
        assert_eq!(m, vec![0.0, 1.0, 2.0, 3.0, 4.0]);
    }
}
