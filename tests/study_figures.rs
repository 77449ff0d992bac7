//! Study figures (SPEC §6) of every kind on synthetic data, PNG and SVG, with degenerate inputs
//! (NaN, None, single points, empty groups, 40 curves), drawn with `figures::chart` through the
//! small compositions below (the shapes the first round's figure functions had). The chart API
//! itself: `figures_charts.rs` (pixels) and `figures_gallery.rs`.
//!
//! Set `PDSTUDY_FIG_DIR` to keep the files for inspection (default: a temp dir, removed).

#[path = "common/fig_dir.rs"]
mod fig_dir;
use fig_dir::Dir;
use std::path::Path;

use pdstudy::figures::FigureError;
use shapes::{
    CiPoint, CiSeries, Curve, Group, McSeries, curves, loglog_error, loglog_slope, mc_error,
    metric_vs_m, probability_vs_load, strip_plot,
};

/// The first round's figure shapes, composed from the chart API.
#[allow(dead_code)]
mod shapes {

    use std::path::Path;

    use pdstudy::figures::FigureError;
    use pdstudy::figures::chart::{
        Axis, Chart, Color, CurveGroup, Interval, Layer, Point, PowerFit, RefLine, Series,
        StripChart, StripGroup, convergence_layers,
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
                resolution: None,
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
                label: format!("target {t:.3e}"),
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
}

/// PNG signature and IHDR size 1200 × 760.
fn check_png(p: &Path) {
    let b = std::fs::read(p).unwrap_or_else(|e| panic!("{p:?}: {e}"));
    assert!(b.len() > 2000, "{p:?}: only {} bytes", b.len());
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "{p:?}: PNG signature");
    assert_eq!(&b[12..16], b"IHDR", "{p:?}: IHDR");
    let w = u32::from_be_bytes([b[16], b[17], b[18], b[19]]);
    let h = u32::from_be_bytes([b[20], b[21], b[22], b[23]]);
    assert_eq!((w, h), pdstudy::figures::chart::DEFAULT_SIZE, "{p:?}: size");
    // The atomic writer's temporary files are `.<name>.<pid>.<n>.tmp` beside the target.
    let dir = p.parent().unwrap_or(Path::new("."));
    let left = std::fs::read_dir(dir)
        .map(|d| {
            d.flatten()
                .any(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        })
        .unwrap_or(true);
    assert!(!left, "temporary file left behind in {dir:?}");
}

fn check_svg(p: &Path, title: &str) {
    let s = std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{p:?}: {e}"));
    assert!(s.starts_with("<svg"), "{p:?}: not an SVG");
    assert!(s.contains(title), "{p:?}: title {title:?} missing");
    assert!(!s.contains("NaN"), "{p:?}: NaN coordinates in SVG");
    assert!(s.trim_end().ends_with("</svg>"));
}

fn ci_point(x: f64, mean: f64, half: f64, n: usize) -> CiPoint {
    CiPoint {
        x,
        mean: Some(mean),
        low: Some(mean - half),
        high: Some(mean + half),
        n,
    }
}

fn metric_series() -> Vec<CiSeries> {
    let ms = [0.0, 0.025, 0.05, 0.1, 0.2];
    let mut out: Vec<CiSeries> = [1.0e6, 2.0e6, 3.0e6]
        .iter()
        .enumerate()
        .map(|(k, &load)| CiSeries {
            label: format!("load = {} MPa", load / 1e6),
            points: ms
                .iter()
                .map(|&m| ci_point(m, 0.02 + 0.05 * m + 0.004 * k as f64, 0.003 + 0.01 * m, 20))
                .collect(),
        })
        .collect();
    // Degenerate entries: NaN mean, None mean, interval missing (n = 1), NaN x,
    // non-finite interval end.
    out[0].points[2].mean = Some(f64::NAN);
    out[1].points[3].mean = None;
    out[2].points[1].low = None;
    out[2].points[1].high = None;
    out[2].points[1].n = 1;
    out[2].points.push(ci_point(f64::NAN, 1.0, 0.1, 3));
    out[1].points[0].high = Some(f64::INFINITY);
    out.push(CiSeries {
        label: "load = 4 MPa (one seed point)".into(),
        points: vec![ci_point(0.05, 0.035, 0.004, 5)],
    });
    out.push(CiSeries {
        label: "all NaN".into(),
        points: vec![CiPoint {
            x: 0.1,
            mean: Some(f64::NAN),
            ..CiPoint::default()
        }],
    });
    out
}

#[test]
fn metric_vs_m_png_svg_and_degenerate() -> Result<(), FigureError> {
    let d = Dir::new("studyfig", "metric");
    let s = metric_series();
    let title = "crack length against M";
    metric_vs_m(
        &s,
        title,
        "heterogeneity M (-)",
        "crack length (m)",
        &d.path("metric.png"),
    )?;
    check_png(&d.path("metric.png"));
    metric_vs_m(
        &s,
        title,
        "heterogeneity M (-)",
        "crack length (m)",
        &d.path("metric.svg"),
    )?;
    check_svg(&d.path("metric.svg"), title);
    // Single series, single point: no legend, still a figure.
    metric_vs_m(
        &s[3..4],
        "one point",
        "M (-)",
        "v (m)",
        &d.path("single.png"),
    )?;
    check_png(&d.path("single.png"));
    // Empty and all-NaN: a "no data" figure.
    metric_vs_m(&[], "empty", "M (-)", "v (m)", &d.path("empty.png"))?;
    check_png(&d.path("empty.png"));
    metric_vs_m(&s[4..], "nan", "M (-)", "v (m)", &d.path("nan.svg"))?;
    check_svg(&d.path("nan.svg"), "no data");
    // Unsupported extension: an error, no file.
    let bad = d.path("metric.jpg");
    assert!(matches!(
        metric_vs_m(&s, title, "x", "y", &bad),
        Err(FigureError::UnsupportedFormat(_))
    ));
    assert!(!bad.exists());
    // Extreme range: an error or a figure, never a panic.
    let huge = vec![CiSeries {
        label: "huge".into(),
        points: vec![ci_point(0.0, -1e308, 0.0, 2), ci_point(1.0, 1e308, 0.0, 2)],
    }];
    let _ = metric_vs_m(&huge, "huge", "x", "y", &d.path("huge.png"));
    Ok(())
}

#[test]
fn probability_vs_load_png_svg() -> Result<(), FigureError> {
    let d = Dir::new("studyfig", "prob");
    let loads = [1.0e6, 1.5e6, 2.0e6, 2.5e6, 3.0e6];
    let mut s: Vec<CiSeries> = [0.0, 0.025, 0.05, 0.1]
        .iter()
        .map(|&m| CiSeries {
            label: format!("M = {m}"),
            points: loads
                .iter()
                .map(|&l| {
                    let p = (1.0 / (1.0 + (-(l - 2.0e6 + 4e6 * m) / 3e5f64).exp())).clamp(0.0, 1.0);
                    let half = 0.15 * (p * (1.0 - p)).sqrt() + 0.03;
                    CiPoint {
                        x: l,
                        mean: Some(p),
                        low: Some((p - half).max(0.0)),
                        high: Some((p + half).min(1.0)),
                        n: 30,
                    }
                })
                .collect(),
        })
        .collect();
    s[0].points[4].mean = Some(f64::NAN);
    s[3].points[0].low = None;
    let title = "branching probability against load";
    let y = "P(branching) (-)";
    probability_vs_load(&s, title, "applied stress σ (Pa)", y, &d.path("prob.png"))?;
    check_png(&d.path("prob.png"));
    probability_vs_load(&s, title, "applied stress σ (Pa)", y, &d.path("prob.svg"))?;
    check_svg(&d.path("prob.svg"), title);
    probability_vs_load(&[], "empty", "load (Pa)", y, &d.path("empty.png"))?;
    check_png(&d.path("empty.png"));
    Ok(())
}

#[test]
fn strip_plot_png_svg_and_degenerate() -> Result<(), FigureError> {
    let d = Dir::new("studyfig", "strip");
    let mut groups: Vec<Group> = Vec::new();
    for (k, m) in [0.0, 0.025, 0.05, 0.1].iter().enumerate() {
        for load in ["1e6", "2e6"] {
            let n = 10 + 7 * k;
            let values = (0..n)
                .map(|i| {
                    let u = ((i * 7919 + k * 104_729) % 1000) as f64 / 1000.0;
                    0.02 + m * 0.3 + 0.01 * (u - 0.5) + if load == "2e6" { 0.01 } else { 0.0 }
                })
                .collect();
            groups.push(Group {
                label: format!("M={m}, load={load}"),
                values,
            });
        }
    }
    groups[1].values.push(f64::NAN);
    groups[2].values.push(f64::INFINITY);
    groups.push(Group {
        label: "empty group".into(),
        values: vec![],
    });
    groups.push(Group {
        label: "single".into(),
        values: vec![0.03],
    });
    let title = "crack length per group";
    strip_plot(&groups, title, "crack length (m)", &d.path("strip.png"))?;
    check_png(&d.path("strip.png"));
    strip_plot(&groups, title, "crack length (m)", &d.path("strip.svg"))?;
    check_svg(&d.path("strip.svg"), title);
    // Few groups: horizontal (wrapped) labels.
    strip_plot(
        &groups[..3],
        "three groups",
        "crack length (m)",
        &d.path("few.png"),
    )?;
    check_png(&d.path("few.png"));
    // Many groups with long labels: vertical labels.
    let many: Vec<Group> = (0..24)
        .map(|k| Group {
            label: format!("M={}, load={}e6, horizon factor 3", k % 6, k / 6),
            values: (0..15).map(|i| (i * k) as f64 % 7.0).collect(),
        })
        .collect();
    strip_plot(&many, "24 groups", "value (-)", &d.path("many.png"))?;
    check_png(&d.path("many.png"));
    strip_plot(&[], "no groups", "value (-)", &d.path("none.png"))?;
    check_png(&d.path("none.png"));
    let empty = vec![Group::default(), Group::default()];
    strip_plot(&empty, "empty groups", "value (-)", &d.path("empty.svg"))?;
    check_svg(&d.path("empty.svg"), "no data");
    Ok(())
}

fn mc_series() -> Vec<McSeries> {
    let mut out: Vec<McSeries> = (0..3)
        .map(|k| McSeries {
            label: format!("M = {}, load = {}e6", [0.0, 0.05, 0.1][k], k + 1),
            points: (2..=40)
                .map(|n| {
                    let t = n as f64 * (3.0 + k as f64);
                    (t, (0.02 + 0.01 * k as f64) / (n as f64).sqrt())
                })
                .collect(),
        })
        .collect();
    out[0].points[5] = (f64::NAN, 0.01);
    out[1].points[7] = (10.0, -1.0);
    out[2].points[3] = (0.0, 0.01);
    out.push(McSeries {
        label: "single point".into(),
        points: vec![(50.0, 0.004)],
    });
    out
}

#[test]
fn mc_error_png_svg_and_degenerate() -> Result<(), FigureError> {
    let d = Dir::new("studyfig", "mc");
    let s = mc_series();
    let title = "Monte-Carlo error against run time";
    mc_error(&s, Some(0.003), title, &d.path("mc.png"))?;
    check_png(&d.path("mc.png"));
    mc_error(&s, Some(0.003), title, &d.path("mc.svg"))?;
    check_svg(&d.path("mc.svg"), title);
    mc_error(&s[3..], None, "single", &d.path("single.png"))?;
    check_png(&d.path("single.png"));
    mc_error(
        &s[..1],
        Some(f64::NAN),
        "nan target",
        &d.path("nan_target.png"),
    )?;
    check_png(&d.path("nan_target.png"));
    mc_error(&[], None, "empty", &d.path("empty.png"))?;
    check_png(&d.path("empty.png"));
    // Only the target, no Monte-Carlo point: a "no data" figure.
    mc_error(&[], Some(0.01), "target only", &d.path("target_only.png"))?;
    check_png(&d.path("target_only.png"));
    Ok(())
}

#[test]
fn curves_40_runs_and_few() -> Result<(), FigureError> {
    let d = Dir::new("studyfig", "curves");
    let mk = |k: usize, label: String| Curve {
        label,
        points: (0..=200)
            .map(|i| {
                let u = i as f64 * 5e-6;
                let peak = 1.0 + 0.01 * k as f64;
                let f = if u < 4e-4 {
                    peak * 2e4 * u * (1.0 - u / 8e-4) * 1e3
                } else {
                    (peak * 6e3 - (u - 4e-4) * 2e7 * (1.0 + 0.02 * k as f64)).max(0.0)
                };
                (u * 1e3, f)
            })
            .collect(),
    };
    let mut grouped: Vec<Curve> = (0..40)
        .map(|k| mk(k, format!("M = {}", [0.0, 0.025, 0.05, 0.1][k % 4])))
        .collect();
    grouped[3].points[50] = (f64::NAN, 1.0);
    grouped[4].points[80].1 = f64::INFINITY;
    grouped.push(Curve {
        label: "M = 0".into(),
        points: vec![(0.5, 3000.0)],
    });
    let title = "beam force against displacement";
    let (x, y) = ("mid-span displacement (mm)", "force (N)");
    curves(&grouped, title, x, y, &d.path("grouped.png"))?;
    check_png(&d.path("grouped.png"));
    curves(&grouped, title, x, y, &d.path("grouped.svg"))?;
    check_svg(&d.path("grouped.svg"), title);
    let distinct: Vec<Curve> = (0..40).map(|k| mk(k, format!("run {k}"))).collect();
    curves(&distinct, "40 distinct runs", x, y, &d.path("distinct.png"))?;
    check_png(&d.path("distinct.png"));
    let few: Vec<Curve> = (0..4).map(|k| mk(3 * k, format!("seed {k}"))).collect();
    curves(&few, "four runs", x, y, &d.path("few.png"))?;
    check_png(&d.path("few.png"));
    curves(&[], "empty", x, y, &d.path("empty.png"))?;
    check_png(&d.path("empty.png"));
    curves(&grouped[40..], "one point", x, y, &d.path("one.png"))?;
    check_png(&d.path("one.png"));
    Ok(())
}

#[test]
fn loglog_error_slopes() -> Result<(), FigureError> {
    let d = Dir::new("studyfig", "loglog");
    let conv = |label: &str, order: f64, c: f64| McSeries {
        label: label.into(),
        points: (0..6)
            .map(|k| {
                let t = 0.5 * 4f64.powi(k);
                (t, c * t.powf(order))
            })
            .collect(),
    };
    let mut s = vec![
        conv("wave speed", -0.5, 0.2),
        conv("elastic displacement", -1.0, 0.05),
        conv("crack length", -0.33, 0.4),
    ];
    assert!((loglog_slope(&s[0].points).unwrap_or(0.0) + 0.5).abs() < 1e-9);
    s[2].points[2].1 = f64::NAN;
    s.push(McSeries {
        label: "one refinement".into(),
        points: vec![(3.0, 0.01)],
    });
    let title = "discretisation error against wall time";
    let (x, y) = ("wall time (s)", "relative error (-)");
    loglog_error(&s, title, x, y, &d.path("loglog.png"))?;
    check_png(&d.path("loglog.png"));
    loglog_error(&s, title, x, y, &d.path("loglog.svg"))?;
    check_svg(&d.path("loglog.svg"), title);
    let svg = std::fs::read_to_string(d.path("loglog.svg")).unwrap_or_default();
    assert!(
        svg.contains("slope -0.50"),
        "slope of the first series in the legend"
    );
    assert!(svg.contains("slope -1.00"));
    assert!(svg.contains("slope n/a"));
    // Narrow range (less than a decade) and single series.
    let narrow = vec![McSeries {
        label: "narrow".into(),
        points: vec![(2.0, 0.3), (3.0, 0.25), (4.5, 0.2)],
    }];
    loglog_error(&narrow, "narrow", x, y, &d.path("narrow.png"))?;
    check_png(&d.path("narrow.png"));
    loglog_error(&[], "empty", x, y, &d.path("empty.png"))?;
    check_png(&d.path("empty.png"));
    Ok(())
}
