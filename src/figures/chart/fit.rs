//! The power law of a convergence plot: the least-squares line of log10(y) against
//! log10(x), whose slope is the observed order (SPEC §7), and the layers that show it.
//!
//! Hand-written (a dozen lines of least squares): the figure module imports nothing of the
//! crate's statistics, and a regression crate would be a dependency for one mean and one
//! ratio.

use super::layer::{Color, Curve, Layer, Point, Series};

/// y = 10^intercept · x^slope, fitted over x in `x_min..=x_max`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerFit {
    /// Exponent (the slope in log–log space).
    pub slope: f64,
    /// log10 of the prefactor.
    pub intercept: f64,
    /// Smallest x of the fitted points.
    pub x_min: f64,
    /// Largest x of the fitted points.
    pub x_max: f64,
}

impl PowerFit {
    /// Least-squares fit of log10(y) on log10(x) over the points with finite, positive
    /// coordinates; `None` with fewer than two distinct x.
    pub fn of(points: &[(f64, f64)]) -> Option<Self> {
        let usable: Vec<(f64, f64)> = points
            .iter()
            .copied()
            .filter(|(x, y)| x.is_finite() && y.is_finite() && *x > 0.0 && *y > 0.0)
            .collect();
        let lp: Vec<(f64, f64)> = usable.iter().map(|(x, y)| (x.log10(), y.log10())).collect();
        if lp.len() < 2 {
            return None;
        }
        let n = lp.len() as f64;
        let mx = lp.iter().map(|p| p.0).sum::<f64>() / n;
        let my = lp.iter().map(|p| p.1).sum::<f64>() / n;
        let sxx: f64 = lp.iter().map(|p| (p.0 - mx).powi(2)).sum();
        let sxy: f64 = lp.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
        if sxx.is_nan() || sxx <= 1e-24 * (1.0 + mx * mx) {
            return None;
        }
        let slope = sxy / sxx;
        let x_min = usable.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
        let x_max = usable.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
        slope.is_finite().then_some(Self {
            slope,
            intercept: my - slope * mx,
            x_min,
            x_max,
        })
    }

    /// The fitted y at `x`.
    pub fn at(&self, x: f64) -> f64 {
        10f64.powf(self.intercept) * x.powf(self.slope)
    }

    /// The fitted line over the fitted x range, as a thin dashed curve.
    pub fn curve(&self, color: Color) -> Curve {
        Curve {
            label: String::new(),
            points: vec![
                (self.x_min, self.at(self.x_min)),
                (self.x_max, self.at(self.x_max)),
            ],
            color,
            dashed: true,
        }
    }
}

/// A convergence series on log–log axes: the points with markers, labelled
/// "label (slope -0.52)" (or "slope n/a" with fewer than two usable points), and its fitted
/// power law as a dashed line of the same colour.
pub fn convergence_layers(label: &str, points: &[(f64, f64)]) -> Vec<Layer> {
    let fit = PowerFit::of(points);
    let slope = match fit {
        Some(f) => format!("slope {:.2}", f.slope),
        None => "slope n/a".into(),
    };
    let mut out = vec![Layer::Series(Series::line(
        format!("{label} ({slope})"),
        points.iter().map(|&(x, y)| Point::plain(x, y)).collect(),
    ))];
    if let Some(f) = fit {
        out.push(Layer::Curve(f.curve(Color::Auto)));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_of_a_power_law() {
        // y = 3 x^-0.5 exactly: the fit recovers the exponent and the prefactor to rounding.
        let pts: Vec<(f64, f64)> = (1..6)
            .map(|k| {
                let x = 10f64.powi(k);
                (x, 3.0 * x.powf(-0.5))
            })
            .collect();
        let f = PowerFit::of(&pts).unwrap_or(PowerFit {
            slope: f64::NAN,
            intercept: f64::NAN,
            x_min: 0.0,
            x_max: 0.0,
        });
        assert!((f.slope + 0.5).abs() < 1e-12, "{}", f.slope);
        assert!((f.at(100.0) - 0.3).abs() < 1e-12);
        // Noisy points: the least-squares line in log–log space as numpy and scipy give it,
        // `np.polyfit(np.log10(x), np.log10(y), 1)` and `scipy.stats.linregress` of the
        // same: slope -0.49017752560714345, intercept -0.31791861305633257. The same sums in
        // another order: agreement to rounding (1e-12).
        let x = [1.0, 2.0, 4.0, 8.0, 16.0, 32.0];
        let y = [0.5, 0.31, 0.26, 0.17, 0.13, 0.085];
        let pts: Vec<(f64, f64)> = x.iter().copied().zip(y).collect();
        let f = PowerFit::of(&pts).unwrap_or(f);
        assert!(
            (f.slope + 0.490_177_525_607_143_45).abs() < 1e-12,
            "{}",
            f.slope
        );
        assert!((f.intercept + 0.317_918_613_056_332_57).abs() < 1e-12);
        assert_eq!((f.x_min, f.x_max), (1.0, 32.0));
        assert_eq!(PowerFit::of(&[(1.0, 1.0)]), None);
        assert_eq!(PowerFit::of(&[(1.0, 1.0), (1.0, 2.0)]), None);
        assert_eq!(PowerFit::of(&[(f64::NAN, 1.0), (-1.0, 2.0)]), None);
    }
}
