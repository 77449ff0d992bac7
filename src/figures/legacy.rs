//! TO BE REMOVED once `src/report/figures.rs` and `src/report/suite.rs` use [`super::chart`]:
//! the study-figure functions as they were called before the charts moved onto plotters'
//! chart builder, now thin adapters over [`super::chart`]. Same signatures; the drawing is
//! the new renderer's.

use std::path::Path;

use super::FigureError;
use super::chart::{
    Axis, Chart, Color, CurveGroup, Interval, Layer, Point, PowerFit, RefLine, Series, StripChart,
    StripGroup, convergence_layers,
};

/// One point of a [`CiSeries`]: a mean with its confidence interval.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CiPoint {
    /// Abscissa (heterogeneity M, load, …).
    pub x: f64,
    /// Mean (or proportion); `None` or non-finite: the point is skipped.
    pub mean: Option<f64>,
    /// Lower end of the interval; `None` (e.g. n < 2): no lower bar.
    pub low: Option<f64>,
    /// Upper end of the interval; `None`: no upper bar.
    pub high: Option<f64>,
    /// Number of values behind the point (shown in the legend).
    pub n: usize,
}

/// A line of means with interval error bars, e.g. one load level.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CiSeries {
    /// Legend label, e.g. "load = 2 MPa".
    pub label: String,
    /// Points, in any order (drawn sorted by x).
    pub points: Vec<CiPoint>,
}

/// The values of one group of a [`strip_plot`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Group {
    /// Group label under the strip.
    pub label: String,
    /// Values; non-finite values are skipped (and not counted in n).
    pub values: Vec<f64>,
}

/// Error against cumulative wall time: `(cumulative wall time in s, error)` points.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct McSeries {
    /// Legend label.
    pub label: String,
    /// `(cumulative wall time (s), CI half-width or error)`; points with a non-finite or
    /// non-positive coordinate are skipped (log–log axes).
    pub points: Vec<(f64, f64)>,
}

/// One curve (e.g. one run's beam force–displacement curve).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Curve {
    /// Label; curves with equal labels form a group (one colour, one legend entry).
    pub label: String,
    /// `(x, y)` points, drawn in the given order; non-finite points break the line.
    pub points: Vec<(f64, f64)>,
}

fn point(p: &CiPoint) -> Point {
    let y = p.mean.unwrap_or(f64::NAN);
    let interval = match (p.low, p.high) {
        (None, None) => Interval::None,
        (low, high) => Interval::Ci {
            low: low.unwrap_or(y),
            high: high.unwrap_or(y),
        },
    };
    Point {
        x: p.x,
        y,
        interval,
        n: p.n,
    }
}

fn ci_chart(series: &[CiSeries], title: &str, x: Axis, y: Axis) -> Chart {
    let mut chart = Chart::new(title, x, y);
    for s in series {
        let pts = s.points.iter().map(point).collect();
        chart
            .layers
            .push(Layer::Series(Series::line(&s.label, pts)));
    }
    chart
}

/// Means against heterogeneity M with CI error bars, one line per series (load level).
pub fn metric_vs_m(
    series: &[CiSeries],
    title: &str,
    x_label: &str,
    y_label: &str,
    path: &Path,
) -> Result<(), FigureError> {
    ci_chart(series, title, Axis::linear(x_label), Axis::linear(y_label)).write(path)
}

/// Branching probability against load, one line per M, with (Wilson) intervals; the y axis
/// always shows 0 to 1.
pub fn probability_vs_load(
    series: &[CiSeries],
    title: &str,
    x_label: &str,
    y_label: &str,
    path: &Path,
) -> Result<(), FigureError> {
    let y = Axis::linear(y_label).including(&[0.0, 1.0]);
    ci_chart(series, title, Axis::linear(x_label), y).write(path)
}

/// Strip plot: one column of jittered dots per group, mean and median marked, n per group.
pub fn strip_plot(
    groups: &[Group],
    title: &str,
    y_label: &str,
    path: &Path,
) -> Result<(), FigureError> {
    let groups = groups
        .iter()
        .map(|g| StripGroup {
            label: g.label.clone(),
            values: g.values.clone(),
        })
        .collect();
    StripChart::new(title, Axis::linear(y_label), groups).write(path)
}

/// Monte-Carlo CI half-width against cumulative wall time (log–log), one line per group,
/// with an optional dashed horizontal target line (skipped unless finite and > 0).
pub fn mc_error(
    series: &[McSeries],
    target: Option<f64>,
    title: &str,
    path: &Path,
) -> Result<(), FigureError> {
    let mut chart = Chart::new(
        title,
        Axis::log("cumulative wall time (s)"),
        Axis::log("CI half-width (units of the metric)"),
    );
    for s in series {
        let pts = s.points.iter().map(|&(x, y)| Point::plain(x, y)).collect();
        chart
            .layers
            .push(Layer::Series(Series::line(&s.label, pts)));
    }
    if let Some(t) = target.filter(|t| t.is_finite() && *t > 0.0) {
        chart.layers.push(Layer::RefLine(RefLine {
            label: format!("target {}", super::text::fmt_value(t)),
            y: t,
            color: Color::Rgb([0, 0, 0]),
        }));
    }
    chart.write(path)
}

/// Curves (e.g. beam force–displacement per run); curves with equal labels form a group
/// with one colour and one legend entry.
pub fn curves(
    series: &[Curve],
    title: &str,
    x_label: &str,
    y_label: &str,
    path: &Path,
) -> Result<(), FigureError> {
    let mut groups: Vec<CurveGroup> = Vec::new();
    for c in series {
        match groups.iter_mut().find(|g| g.label == c.label) {
            Some(g) => g.curves.push(c.points.clone()),
            None => groups.push(CurveGroup {
                label: c.label.clone(),
                curves: vec![c.points.clone()],
                color: Color::Auto,
            }),
        }
    }
    let mut chart = Chart::new(title, Axis::linear(x_label), Axis::linear(y_label));
    chart.layers = groups.into_iter().map(Layer::Curves).collect();
    chart.write(path)
}

/// Error against wall time of a convergence study (log–log), with the fitted power law per
/// series and its slope in the legend.
pub fn loglog_error(
    series: &[McSeries],
    title: &str,
    x_label: &str,
    y_label: &str,
    path: &Path,
) -> Result<(), FigureError> {
    let mut chart = Chart::new(title, Axis::log(x_label), Axis::log(y_label));
    for s in series {
        chart.layers.extend(convergence_layers(&s.label, &s.points));
    }
    if series.iter().any(|s| PowerFit::of(&s.points).is_some()) {
        chart.note = "dashed: least-squares power law".into();
    }
    chart.write(path)
}

/// Least-squares slope of log10(y) against log10(x) over the points with finite, positive
/// coordinates; `None` with fewer than two distinct x.
pub fn loglog_slope(points: &[(f64, f64)]) -> Option<f64> {
    PowerFit::of(points).map(|f| f.slope)
}
