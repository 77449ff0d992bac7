//! The figure of a yes/no metric against the threshold key (issue 17 item 3): per group (M
//! level), the proportion at every design point with its Wilson interval (an exact, hollow
//! point where the runs are deterministic), the fitted logistic curve with its pointwise
//! Wald band, and the threshold's CI (or the bracket) as a horizontal interval at its
//! probability. Drawn with the chart API of `crate::figures::chart`.

use crate::figures::FigureError;
use crate::figures::chart::{Axis, Band, Chart, Curve, HInterval, Key, Layer, Point, Series};
use crate::report::present;
use crate::report::thresholds::{Fitted, Kind, Row};
use crate::stats::{LogitFit, wilson, z_critical};
use std::path::Path;

/// Points of a fitted curve across the data's range.
const CURVE_POINTS: usize = 121;

fn sigmoid(t: f64) -> f64 {
    if t >= 0.0 {
        1.0 / (1.0 + (-t).exp())
    } else {
        let e = t.exp();
        e / (1.0 + e)
    }
}

/// η(x) and its standard error √(gᵀΣg), g = (1, x, others…), of a fit.
fn linear_predictor(f: &LogitFit, x: f64, others: &[f64]) -> (f64, f64) {
    let g: Vec<f64> = std::iter::once(1.0)
        .chain(std::iter::once(x))
        .chain(others.iter().copied())
        .collect();
    let eta: f64 = f
        .coefficients
        .iter()
        .zip(&g)
        .map(|(c, v)| c.estimate * v)
        .sum();
    let mut var = 0.0;
    for (i, gi) in g.iter().enumerate() {
        for (j, gj) in g.iter().enumerate() {
            var += gi * f.cov[i][j] * gj;
        }
    }
    (eta, var.max(0.0).sqrt())
}

/// Band points (x, low, high).
type Band3 = Vec<(f64, f64, f64)>;

/// The fitted P(x) and its band over [lo, hi] with the other predictors at `others`.
pub fn curve_and_band(f: &LogitFit, lo: f64, hi: f64, others: &[f64]) -> (Vec<(f64, f64)>, Band3) {
    let z = z_critical(f.level).unwrap_or(f64::NAN);
    let mut curve = Vec::with_capacity(CURVE_POINTS);
    let mut band = Vec::with_capacity(CURVE_POINTS);
    for k in 0..CURVE_POINTS {
        let x = lo + (hi - lo) * k as f64 / (CURVE_POINTS - 1) as f64;
        let (eta, se) = linear_predictor(f, x, others);
        curve.push((x, sigmoid(eta)));
        band.push((x, sigmoid(eta - z * se), sigmoid(eta + z * se)));
    }
    (curve, band)
}

/// Vertical step (in P) between the threshold intervals of successive groups: every group's
/// interval sits at its probability, shifted by its rank so that intervals at the same level
/// (all at P = 0.5) do not hide one another.
const INTERVAL_STEP: f64 = 0.04;

/// The chart of one metric: every group's data, fit and threshold. The legend has one entry
/// per group (its points; its fit and threshold interval take its colour) and one key per
/// kind of mark, so it stays short with many groups; a fit's band is drawn only when one
/// group is shown (several bands overlap past reading).
pub fn chart(
    metric: &str,
    key: &str,
    fitted: &[&Fitted],
    rows: &[Row],
    level: f64,
    subtitle: &str,
) -> Chart {
    let pct = 100.0 * level;
    // The key in the unit a reader uses (σ in MPa), as the other study figures.
    let (x_label, sx, symbol, _) = present::axis(key);
    let mut c = Chart::new(
        format!("P({metric}) against {symbol} and the threshold"),
        Axis::linear(x_label),
        Axis::linear(format!("P({metric})")).including(&[0.0, 1.0]),
    )
    .subtitled(subtitle);
    let with_bands = fitted.iter().filter(|f| f.fit.is_some()).count() == 1;
    let (mut any_fit, mut any_joint, mut any_ci, mut any_bracket) = (false, false, false, false);
    let groups = fitted.len();
    for (gk, f) in fitted.iter().enumerate() {
        let points: Vec<Point> = f
            .data
            .iter()
            .filter(|(_, _, n, _)| *n > 0)
            .map(|&(x, k, n, det)| {
                let x = x * sx;
                let p = k as f64 / n as f64;
                if det {
                    return Point::exact(x, p);
                }
                let w = wilson(k, n, level);
                match (w.ci_low, w.ci_high) {
                    (Some(lo), Some(hi)) => Point::mean(x, p, lo, hi, n as usize),
                    _ => Point::plain(x, p),
                }
            })
            .collect();
        let label = if f.label == "all runs" {
            format!("fraction of runs ± {pct:.0} % Wilson CI")
        } else {
            f.label.clone()
        };
        c = c.with(Layer::Series(Series::scatter(label, points)));
        let xs = f.data.iter().map(|d| d.0).filter(|x| x.is_finite());
        let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
        if let Some(fit) = &f.fit
            && lo < hi
        {
            if f.others.is_empty() {
                any_fit = true;
                let (curve, band) = curve_and_band(fit, lo, hi, &[]);
                let curve = curve.into_iter().map(|(x, y)| (x * sx, y)).collect();
                if with_bands {
                    let band = band.into_iter().map(|(x, a, b)| (x * sx, a, b)).collect();
                    c = c.with(Layer::Band(Band {
                        label: format!("fit's {pct:.0} % band"),
                        points: band,
                        ..Band::default()
                    }));
                }
                c = c.with(Layer::Curve(Curve {
                    points: curve,
                    ..Curve::default()
                }));
            } else {
                // A joint fit: the curve at the ends (dashed) and the middle of the first
                // other range.
                any_joint = true;
                let (name, a, b) = &f.others[0];
                let (_, so, osym, ounit) = present::axis(name);
                let mids: Vec<f64> = f.others.iter().map(|o| 0.5 * (o.1 + o.2)).collect();
                for (k, v) in [*a, 0.5 * (a + b), *b].into_iter().enumerate() {
                    let mut at = mids.clone();
                    at[0] = v;
                    let (curve, _) = curve_and_band(fit, lo, hi, &at);
                    let curve = curve.into_iter().map(|(x, y)| (x * sx, y)).collect();
                    c = c.with(Layer::Curve(Curve {
                        label: if groups == 1 {
                            format!("fit at {osym} = {}{ounit}", present::sig(v * so, 3))
                        } else {
                            String::new()
                        },
                        points: curve,
                        dashed: k != 1,
                        ..Curve::default()
                    }));
                }
            }
        }
        let shift = INTERVAL_STEP * (gk as f64 - 0.5 * (groups as f64 - 1.0));
        for &i in &f.rows {
            let r = &rows[i];
            if let (Some(x), Some(low), Some(high)) = (r.threshold, r.ci_low, r.ci_high) {
                if r.kind == Kind::Bracket {
                    any_bracket = true;
                } else {
                    any_ci = true;
                }
                c = c.with(Layer::HInterval(HInterval {
                    y: r.probability + shift,
                    x: x * sx,
                    low: low * sx,
                    high: high * sx,
                    ..HInterval::default()
                }));
            }
        }
    }
    if any_fit {
        c.keys.push(Key::Line("logistic fit".into()));
    }
    if any_joint && groups > 1 {
        c.keys
            .push(Key::Line("joint fit (dashed: range ends)".into()));
    }
    let at = rows
        .iter()
        .map(|r| r.probability)
        .next()
        .map_or(String::new(), |p| format!(" at P = {}", present::sig(p, 2)));
    match (any_ci, any_bracket) {
        (true, true) => c
            .keys
            .push(Key::Interval(format!("threshold CI or bracket{at}"))),
        (true, false) => c
            .keys
            .push(Key::Interval(format!("threshold {pct:.0} % CI{at}"))),
        (false, true) => c
            .keys
            .push(Key::Interval(format!("loads bracketing the crossing{at}"))),
        _ => {}
    }
    if groups > 1 && (any_ci || any_bracket) {
        c.note = "intervals shifted in P to show each".into();
    }
    c
}

/// Writes one chart per yes/no metric into `dir` as `<metric>_threshold.<ext>`; returns
/// (title, file name).
pub fn write(
    dir: &Path,
    ext: &str,
    key: &str,
    fitted: &[Fitted],
    rows: &[Row],
    level: f64,
    subtitle: &str,
) -> Result<Vec<(String, String)>, FigureError> {
    let mut metrics: Vec<&str> = Vec::new();
    for f in fitted {
        if !metrics.contains(&f.metric.as_str()) {
            metrics.push(&f.metric);
        }
    }
    let mut out = Vec::new();
    for m in metrics {
        let mine: Vec<&Fitted> = fitted.iter().filter(|f| f.metric == m).collect();
        let c = chart(m, key, &mine, rows, level, subtitle);
        let name = format!("{m}_threshold.{ext}");
        c.write(&dir.join(&name))?;
        out.push((c.title.clone(), name));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::{Logistic, logistic};

    /// The fitted curve of the figure passes through p at x_p, and its band holds the
    /// curve, narrowest near the data's centre: on `tests/stats_regression.rs`' Y1 data,
    /// whose x₅₀ = 2.625050446061207 (statsmodels, delta method).
    #[test]
    fn the_curve_passes_through_the_threshold_inside_its_band() {
        let x: Vec<f64> = (0..36).map(|i| 1.5 + 0.25 * (i / 4) as f64).collect();
        let y: Vec<bool> = "000000000000001000000111111111111111"
            .bytes()
            .map(|b| b == b'1')
            .collect();
        let Ok(Logistic::Fit(f)) = logistic(&y, &[&x], 0.95) else {
            panic!("fit");
        };
        let x50 = 2.625050446061207;
        let (curve, band) = curve_and_band(&f, x50, x50 + 1.0, &[]);
        assert!((curve[0].1 - 0.5).abs() < 1e-9, "{}", curve[0].1);
        for ((cx, p), (bx, lo, hi)) in curve.iter().zip(&band) {
            assert_eq!(cx, bx);
            assert!(lo <= p && p <= hi, "{cx}: {lo} {p} {hi}");
        }
        // At x₅₀ the band is σ(±z·se_η): se_η = |β₁|·se(x₅₀) = 7.56431201865562 ×
        // 0.09097751068916946 by the delta method, so the band is
        // σ(±1.959963984540054 × 0.68818277...) = [0.2061, 0.7939].
        let se_eta: f64 = 7.56431201865562 * 0.09097751068916946;
        let z = 1.959963984540054;
        let lo = 1.0 / (1.0 + (z * se_eta).exp());
        assert!((band[0].1 - lo).abs() < 1e-8, "{} vs {lo}", band[0].1);
        assert!((band[0].2 - (1.0 - lo)).abs() < 1e-8);
    }
}
