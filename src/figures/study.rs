//! Study figures (SPEC §6, §7): metrics against heterogeneity M with confidence-interval
//! error bars, branching probability against load, strip plots of per-group
//! distributions, Monte-Carlo error against run time, curves (beam force–displacement)
//! and log–log error against wall time with the fitted order.
//!
//! Every figure is 1200 × 760 px, PNG, or SVG when the path ends in `.svg`; text uses the
//! embedded font. Layout is computed here (no plotters mesh): the legend sits outside the
//! plot on the right, so it never hides data.
//!
//! Robustness: non-finite values, `None` and (on log axes) values ≤ 0 are skipped, never
//! drawn; a line is broken where a point is skipped. When nothing at all is drawable
//! (empty input, only NaN, …) the figure is still written: title, axis labels, an empty
//! frame and the words "no data". Errors are returned, never panics: an unsupported
//! extension ([`FigureError::UnsupportedFormat`]), a data range too wide for `f64`
//! arithmetic ([`FigureError::InvalidOptions`]), drawing, encoding or I/O failures.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontTransform;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::colormap::ColorMap;
use super::font::{FAMILY, ensure_font};
use super::nephogram::fmt_tick;
use super::{FigureError, ImageFormat};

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
    /// Number of values behind the point. Not drawn; a point without interval is drawn
    /// as a hollow marker.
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
    /// Group label under the strip, e.g. "M=0.025, load=2e6" (wrapped or rotated).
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

/// Means against heterogeneity M with CI error bars, one line per series (load level).
///
/// Series are offset by a few pixels in x (symmetrically about the true x) so that their
/// error bars do not hide each other; the axis keeps the true values. A point without
/// interval (n < 2) is a hollow marker.
pub fn metric_vs_m(
    series: &[CiSeries],
    title: &str,
    x_label: &str,
    y_label: &str,
    path: &Path,
) -> Result<(), FigureError> {
    ci_figure(series, title, x_label, y_label, None, path)
}

/// Branching probability against load, one line per M, with (Wilson) intervals.
///
/// Same drawing as [`metric_vs_m`]; the y axis is fixed (ticks 0 to 1, with a small
/// margin so that markers at 0 and 1 are whole); values outside are clipped.
pub fn probability_vs_load(
    series: &[CiSeries],
    title: &str,
    x_label: &str,
    y_label: &str,
    path: &Path,
) -> Result<(), FigureError> {
    ci_figure(series, title, x_label, y_label, Some((0.0, 1.0)), path)
}

/// Strip plot: one column of deterministically jittered dots per group, with the group
/// mean (black bar) and median (white diamond) marked and n under each label. Long labels
/// are wrapped at spaces, or written vertically when the columns are too narrow. An empty
/// group keeps its column (label and "n = 0").
pub fn strip_plot(
    groups: &[Group],
    title: &str,
    y_label: &str,
    path: &Path,
) -> Result<(), FigureError> {
    let format = ImageFormat::from_path(path)?;
    ensure_font()?;
    let mut cv = Canvas::new();
    let finite: Vec<Vec<f64>> = groups
        .iter()
        .map(|g| g.values.iter().copied().filter(|v| v.is_finite()).collect())
        .collect();
    let y_range = linear_range(finite.iter().flatten().copied())?;
    let ng = groups.len();
    let (y_range, ng) = match y_range {
        Some(r) if ng > 0 => (r, ng),
        _ => {
            no_data(&mut cv, title, "", y_label);
            return cv.render(format, path);
        }
    };
    let legend = vec![
        LegendEntry::new("mean", Swatch::HBar(BLACK.to_rgba())),
        LegendEntry::new(
            "median",
            Swatch::Marker(Marker::Diamond, BLACK.to_rgba(), false),
        ),
    ];
    let lw = legend_width(&legend);
    let y_axis = Axis::linear(y_range.0, y_range.1);
    let yt = y_axis.ticks(6);
    // Label layout: slot width from the provisional plot width.
    let left = left_margin(&yt, y_label);
    let plot_w = (W - PAD - lw - left).max(50);
    let slot = plot_w as f64 / ng as f64;
    let labels = layout_group_labels(groups, slot);
    let (_, line_h) = text_size("Ag", TICK);
    let label_h = match &labels {
        GroupLabels::Wrapped(l) => l.iter().map(|v| v.len()).max().unwrap_or(1) as i32 * line_h,
        GroupLabels::Vertical(l) => l
            .iter()
            .flatten()
            .map(|s| text_size(s, TICK).0)
            .max()
            .unwrap_or(0),
    };
    let (_, small_h) = text_size("n = 0", SMALL);
    let bottom_extra = label_h + small_h + 6;
    let plot = Rect {
        x0: left,
        y0: top_margin(),
        x1: left + plot_w,
        y1: H - PAD - bottom_extra - TICK_LEN - 8,
    };
    let fr = Frame {
        plot,
        x: Axis::linear(-0.5, ng as f64 - 0.5),
        y: y_axis,
    };
    draw_title(&mut cv, title);
    fr.grid(&mut cv, &Ticks::default(), &yt);
    fr.y_tick_labels(&mut cv, &yt);
    fr.y_label(&mut cv, y_label);

    for (gi, vals) in finite.iter().enumerate() {
        let cx = fr.px(gi as f64);
        // Slot separators.
        if gi > 0 {
            let sx = fr.px(gi as f64 - 0.5);
            cv.line(vec![(sx, plot.y0f()), (sx, plot.y1f())], GRID_MINOR, 1);
        }
        // Labels and n.
        let ly = plot.y1 + TICK_LEN + 6;
        match &labels {
            GroupLabels::Wrapped(l) => {
                for (k, line) in l[gi].iter().enumerate() {
                    cv.text(line, (cx, (ly + k as i32 * line_h) as f64), TICK, BLACK, CT);
                }
            }
            GroupLabels::Vertical(l) => {
                let nl = l[gi].len() as f64;
                for (k, line) in l[gi].iter().enumerate() {
                    let x = cx + (k as f64 - 0.5 * (nl - 1.0)) * line_h as f64;
                    cv.vtext(line, (x, ly as f64), TICK, BLACK);
                }
            }
        }
        let n_text = [format!("n = {}", vals.len()), vals.len().to_string()]
            .into_iter()
            .find(|t| text_size(t, SMALL).0 as f64 <= slot - 4.0);
        if let Some(t) = n_text {
            let y = (ly + label_h + 4) as f64;
            cv.text(&t, (cx, y), SMALL, RGBColor(90, 90, 90), CT);
        }
        if vals.is_empty() {
            continue;
        }
        let color = palette(gi);
        let jitter = (0.55 * slot).min(120.0);
        let r = if vals.len() > 300 { 2.0 } else { 4.0 };
        for (i, &v) in vals.iter().enumerate() {
            let off = ((i as f64 * 0.618_033_988_749_895 + 0.5) % 1.0 - 0.5) * jitter;
            let p = (cx + off, fr.py(v));
            if plot.contains(p) {
                cv.items.push(Item::Circle {
                    c: p,
                    r,
                    color: color.mix(0.55),
                    filled: true,
                    width: 1,
                });
            }
        }
        let mean = vals.iter().sum::<f64>() / vals.len() as f64;
        let half = (0.4 * slot).min(90.0);
        if mean.is_finite() {
            let y = fr.py(mean);
            cv.line(vec![(cx - half, y), (cx + half, y)], BLACK.to_rgba(), 3);
        }
        let med = median(vals);
        let p = (cx, fr.py(med));
        if plot.contains(p) {
            marker(&mut cv, Marker::Diamond, p, 7.0, BLACK.to_rgba(), false);
        }
    }
    fr.border(&mut cv);
    draw_legend(&mut cv, &plot, &legend);
    cv.render(format, path)
}

/// Monte-Carlo CI half-width against cumulative wall time (log–log), one line per group,
/// with an optional dashed horizontal target line (skipped unless finite and > 0).
pub fn mc_error(
    series: &[McSeries],
    target: Option<f64>,
    title: &str,
    path: &Path,
) -> Result<(), FigureError> {
    let target = target.filter(|t| t.is_finite() && *t > 0.0);
    let mut legend: Vec<LegendEntry> = Vec::new();
    let lines = series
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let pts = s.points.iter().map(|&(x, y)| Some((x, y))).collect();
            let markers = s.points.len() <= 40;
            legend.push(LegendEntry::new(
                &s.label,
                Swatch::Line {
                    color: palette(k),
                    width: 2,
                    dashed: false,
                    marker: markers.then(|| marker_kind(k)),
                },
            ));
            XyLine {
                points: pts,
                color: palette(k),
                width: 2,
                marker: markers.then(|| marker_kind(k)),
                dashed: false,
            }
        })
        .collect::<Vec<_>>();
    let mut hlines = Vec::new();
    if let Some(t) = target {
        hlines.push(t);
        legend.push(LegendEntry::new(
            &format!("target {}", fmt_value(t)),
            Swatch::Line {
                color: BLACK.to_rgba(),
                width: 2,
                dashed: true,
                marker: None,
            },
        ));
    }
    if series.len() < 2 && target.is_none() {
        legend.clear();
    }
    xy_figure(
        XyFigure {
            title,
            x_label: "cumulative wall time (s)",
            y_label: "CI half-width (units of the metric)",
            log: true,
            lines,
            hlines,
            legend,
            note: None,
        },
        path,
    )
}

/// Curves, one line per entry (e.g. beam force–displacement per run). Curves with equal
/// labels form a group sharing one colour. Legend: one entry per curve when there are at
/// most 10 curves, else one per group (with the count) when there are at most 10 groups,
/// else none (colours then follow viridis along the input order, and a note gives the
/// number of curves). Lines are 1 px wide when there are more than 10 curves.
pub fn curves(
    series: &[Curve],
    title: &str,
    x_label: &str,
    y_label: &str,
    path: &Path,
) -> Result<(), FigureError> {
    let mut groups: Vec<(&str, usize)> = Vec::new();
    let group_of: Vec<usize> = series
        .iter()
        .map(|c| match groups.iter().position(|(l, _)| *l == c.label) {
            Some(g) => {
                groups[g].1 += 1;
                g
            }
            None => {
                groups.push((&c.label, 1));
                groups.len() - 1
            }
        })
        .collect();
    let many = series.len() > 10;
    let by_group = groups.len() <= 10;
    let color_of = |k: usize| -> RGBAColor {
        if !many {
            palette(k)
        } else if by_group {
            palette(group_of[k]).mix(0.75)
        } else {
            let t = k as f64 / (series.len() - 1).max(1) as f64;
            let [r, g, b] = ColorMap::Viridis.rgb(0.9 * t);
            RGBColor(r, g, b).mix(0.8)
        }
    };
    let width = if many { 1 } else { 2 };
    let lines = series
        .iter()
        .enumerate()
        .map(|(k, c)| XyLine {
            points: c.points.iter().map(|&p| Some(p)).collect(),
            color: color_of(k),
            width,
            marker: None,
            dashed: false,
        })
        .collect();
    let mut legend = Vec::new();
    let mut note = None;
    if !many {
        if series.len() > 1 {
            for (k, c) in series.iter().enumerate() {
                legend.push(LegendEntry::new(&c.label, line_swatch(color_of(k), 2)));
            }
        }
    } else if by_group {
        for (g, (label, count)) in groups.iter().enumerate() {
            let text = format!("{label} (×{count})");
            legend.push(LegendEntry::new(&text, line_swatch(palette(g), 2)));
        }
    } else {
        note = Some(format!("{} curves, coloured by order", series.len()));
    }
    xy_figure(
        XyFigure {
            title,
            x_label,
            y_label,
            log: false,
            lines,
            hlines: Vec::new(),
            legend,
            note,
        },
        path,
    )
}

/// Error against wall time of a convergence study (log–log), one line with markers per
/// series, the least-squares fit in log–log space as a thin dashed line, and the fitted
/// slope (observed order against wall time) in the legend: "label (slope -0.52)", or
/// "slope n/a" with fewer than two usable points.
pub fn loglog_error(
    series: &[McSeries],
    title: &str,
    x_label: &str,
    y_label: &str,
    path: &Path,
) -> Result<(), FigureError> {
    let mut lines = Vec::new();
    let mut legend = Vec::new();
    let mut any_fit = false;
    for (k, s) in series.iter().enumerate() {
        let color = palette(k);
        lines.push(XyLine {
            points: s.points.iter().map(|&p| Some(p)).collect(),
            color,
            width: 2,
            marker: Some(marker_kind(k)),
            dashed: false,
        });
        let slope = match loglog_fit(&s.points) {
            Some((slope, icpt, lx0, lx1)) => {
                any_fit = true;
                let f = |lx: f64| Some((10f64.powf(lx), 10f64.powf(icpt + slope * lx)));
                lines.push(XyLine {
                    points: vec![f(lx0), f(lx1)],
                    color: color.mix(0.8),
                    width: 1,
                    marker: None,
                    dashed: true,
                });
                format!("slope {slope:.2}")
            }
            None => "slope n/a".to_string(),
        };
        legend.push(LegendEntry::new(
            &format!("{} ({slope})", s.label),
            Swatch::Line {
                color,
                width: 2,
                dashed: false,
                marker: Some(marker_kind(k)),
            },
        ));
    }
    if any_fit {
        legend.push(LegendEntry::new(
            "least-squares fit",
            Swatch::Line {
                color: RGBColor(80, 80, 80).to_rgba(),
                width: 1,
                dashed: true,
                marker: None,
            },
        ));
    }
    xy_figure(
        XyFigure {
            title,
            x_label,
            y_label,
            log: true,
            lines,
            hlines: Vec::new(),
            legend,
            note: None,
        },
        path,
    )
}

/// Least-squares slope of log10(y) against log10(x) over the points with finite, positive
/// coordinates; `None` with fewer than two distinct x.
pub fn loglog_slope(points: &[(f64, f64)]) -> Option<f64> {
    loglog_fit(points).map(|(s, ..)| s)
}

/// (slope, intercept, min log x, max log x) of the log–log least-squares fit.
fn loglog_fit(points: &[(f64, f64)]) -> Option<(f64, f64, f64, f64)> {
    let lp: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| x.is_finite() && y.is_finite() && *x > 0.0 && *y > 0.0)
        .map(|(x, y)| (x.log10(), y.log10()))
        .collect();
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
    let lo = lp.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let hi = lp.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
    slope
        .is_finite()
        .then_some((slope, my - slope * mx, lo, hi))
}

// ---------------------------------------------------------------------------------------
// Figure kinds
// ---------------------------------------------------------------------------------------

fn ci_figure(
    series: &[CiSeries],
    title: &str,
    x_label: &str,
    y_label: &str,
    y_fixed: Option<(f64, f64)>,
    path: &Path,
) -> Result<(), FigureError> {
    let format = ImageFormat::from_path(path)?;
    ensure_font()?;
    let mut cv = Canvas::new();
    // Drawable points per series, sorted by x; `None` breaks the line.
    let pts: Vec<Vec<&CiPoint>> = series
        .iter()
        .map(|s| {
            let mut v: Vec<&CiPoint> = s.points.iter().filter(|p| p.x.is_finite()).collect();
            v.sort_by(|a, b| a.x.total_cmp(&b.x));
            v
        })
        .collect();
    let ok = |v: Option<f64>| v.filter(|v| v.is_finite());
    let drawable = pts.iter().flatten().filter(|p| ok(p.mean).is_some());
    let x_range = linear_range(drawable.clone().map(|p| p.x))?;
    let y_range = match y_fixed {
        Some((lo, hi)) => {
            let m = 0.03 * (hi - lo);
            Some((lo - m, hi + m))
        }
        None => linear_range(
            drawable
                .clone()
                .flat_map(|p| [ok(p.mean), ok(p.low), ok(p.high)])
                .flatten(),
        )?,
    };
    let (Some(xr), Some(yr)) = (x_range, y_range) else {
        no_data(&mut cv, title, x_label, y_label);
        return cv.render(format, path);
    };
    let drawable_series: Vec<usize> = (0..series.len())
        .filter(|&k| pts[k].iter().any(|p| ok(p.mean).is_some()))
        .collect();
    let legend: Vec<LegendEntry> = if drawable_series.len() > 1 {
        drawable_series
            .iter()
            .map(|&k| {
                LegendEntry::new(
                    &series[k].label,
                    Swatch::Line {
                        color: palette(k),
                        width: 2,
                        dashed: false,
                        marker: Some(marker_kind(k)),
                    },
                )
            })
            .collect()
    } else {
        Vec::new()
    };
    let x_axis = Axis::linear(xr.0, xr.1);
    let y_axis = Axis::linear(yr.0, yr.1);
    let yt = match y_fixed {
        Some((lo, hi)) => Ticks::fixed_linear(lo, hi, 5),
        None => y_axis.ticks(6),
    };
    let fr = Frame::new(x_axis, y_axis, &yt, y_label, &legend);
    let xt = fr.x_ticks(8);
    fr.draw_axes(&mut cv, title, x_label, y_label, &xt, &yt);

    // Pixel offsets so that error bars of different series at one x stay apart.
    let mut xs: Vec<f64> = drawable.map(|p| fr.px(p.x)).collect();
    xs.sort_by(f64::total_cmp);
    let min_gap = xs
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 1.0)
        .fold(fr.plot.w() as f64, f64::min);
    let ns = drawable_series.len().max(1) as f64;
    let step = if ns > 1.0 {
        (0.5 * min_gap / ns).min(9.0)
    } else {
        0.0
    };
    for (slot, &k) in drawable_series.iter().enumerate() {
        let off = (slot as f64 - 0.5 * (ns - 1.0)) * step;
        let color = palette(k);
        let mk = marker_kind(k);
        let mut line: Vec<Option<(f64, f64)>> = Vec::new();
        for p in &pts[k] {
            match ok(p.mean) {
                Some(m) => line.push(Some((fr.px(p.x) + off, fr.py(m)))),
                None => line.push(None),
            }
        }
        for run in split_runs(&line) {
            for seg in clip_polyline(&run, &fr.plot) {
                cv.line(seg, color, 2);
            }
        }
        for p in &pts[k] {
            let Some(m) = ok(p.mean) else { continue };
            let x = fr.px(p.x) + off;
            let ym = fr.py(m);
            let (lo, hi) = (ok(p.low), ok(p.high));
            for end in [lo, hi].into_iter().flatten() {
                let ye = fr.py(end);
                for seg in clip_polyline(&[(x, ym), (x, ye)], &fr.plot) {
                    cv.line(seg, color, 2);
                }
                if fr.plot.contains((x, ye)) {
                    cv.line(vec![(x - 5.0, ye), (x + 5.0, ye)], color, 2);
                }
            }
            if fr.plot.contains((x, ym)) {
                let has_ci = lo.is_some() || hi.is_some();
                marker(&mut cv, mk, (x, ym), 5.0, color, has_ci);
            }
        }
    }
    fr.border(&mut cv);
    draw_legend(&mut cv, &fr.plot, &legend);
    cv.render(format, path)
}

struct XyLine {
    points: Vec<Option<(f64, f64)>>,
    color: RGBAColor,
    width: u32,
    marker: Option<Marker>,
    dashed: bool,
}

struct XyFigure<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    log: bool,
    lines: Vec<XyLine>,
    hlines: Vec<f64>,
    legend: Vec<LegendEntry>,
    note: Option<String>,
}

/// Lines (linear or log–log) plus horizontal dashed reference lines.
fn xy_figure(fig: XyFigure<'_>, path: &Path) -> Result<(), FigureError> {
    let format = ImageFormat::from_path(path)?;
    ensure_font()?;
    let mut cv = Canvas::new();
    let usable = |v: f64| v.is_finite() && (!fig.log || v > 0.0);
    let all = || {
        fig.lines
            .iter()
            .flat_map(|l| l.points.iter().flatten())
            .filter(|(x, y)| usable(*x) && usable(*y))
    };
    let (xr, yr) = if fig.log {
        (
            log_range(all().map(|p| p.0))?,
            log_range(all().map(|p| p.1).chain(fig.hlines.iter().copied()))?,
        )
    } else {
        (
            linear_range(all().map(|p| p.0))?,
            linear_range(all().map(|p| p.1).chain(fig.hlines.iter().copied()))?,
        )
    };
    let (Some(xr), Some(yr)) = (xr, yr) else {
        no_data(&mut cv, fig.title, fig.x_label, fig.y_label);
        return cv.render(format, path);
    };
    let mk = |lo, hi| Axis {
        lo,
        hi,
        log: fig.log,
    };
    let (x_axis, y_axis) = (mk(xr.0, xr.1), mk(yr.0, yr.1));
    let yt = y_axis.ticks(6);
    let fr = Frame::new(x_axis, y_axis, &yt, fig.y_label, &fig.legend);
    let xt = fr.x_ticks(8);
    fr.draw_axes(&mut cv, fig.title, fig.x_label, fig.y_label, &xt, &yt);
    if let Some(note) = &fig.note {
        cv.text(
            note,
            (fr.plot.x1f() - 8.0, fr.plot.y0f() + 8.0),
            SMALL,
            RGBColor(70, 70, 70),
            Pos::new(HPos::Right, VPos::Top),
        );
    }
    for &h in &fig.hlines {
        let Some(y) = fr.y.plot_coord(h).map(|v| fr.py_plot(v)) else {
            continue;
        };
        let run = [(fr.plot.x0f(), y), (fr.plot.x1f(), y)];
        for seg in clip_polyline(&run, &fr.plot) {
            for d in dashes(&seg, 10.0, 6.0) {
                cv.line(d, BLACK.to_rgba(), 2);
            }
        }
    }
    for l in &fig.lines {
        let px: Vec<Option<(f64, f64)>> = l
            .points
            .iter()
            .map(|p| p.and_then(|(x, y)| fr.map(x, y)))
            .collect();
        for run in split_runs(&px) {
            if run.len() == 1 && l.marker.is_none() && fr.plot.contains(run[0]) {
                // An isolated point (single-point curve, or between two gaps): a dot.
                cv.items.push(Item::Circle {
                    c: run[0],
                    r: l.width as f64 + 1.5,
                    color: l.color,
                    filled: true,
                    width: 1,
                });
            }
            for seg in clip_polyline(&run, &fr.plot) {
                if l.dashed {
                    for d in dashes(&seg, 8.0, 5.0) {
                        cv.line(d, l.color, l.width);
                    }
                } else {
                    cv.line(seg, l.color, l.width);
                }
            }
        }
        if let Some(m) = l.marker {
            for p in px.iter().flatten() {
                if fr.plot.contains(*p) {
                    marker(&mut cv, m, *p, 4.5, l.color, true);
                }
            }
        }
    }
    fr.border(&mut cv);
    draw_legend(&mut cv, &fr.plot, &fig.legend);
    cv.render(format, path)
}

/// A frame with title, axis labels and "no data" in the middle.
fn no_data(cv: &mut Canvas, title: &str, x_label: &str, y_label: &str) {
    draw_title(cv, title);
    let left = PAD + text_size("Ag", LABEL).1 + 60;
    let plot = Rect {
        x0: left,
        y0: top_margin(),
        x1: W - PAD - 20,
        y1: H - bottom_margin(),
    };
    let fr = Frame {
        plot,
        x: Axis::linear(0.0, 1.0),
        y: Axis::linear(0.0, 1.0),
    };
    fr.x_label(cv, x_label);
    fr.y_label(cv, y_label);
    fr.border(cv);
    let c = (
        0.5 * (plot.x0f() + plot.x1f()),
        0.5 * (plot.y0f() + plot.y1f()),
    );
    cv.text("no data", c, TITLE, RGBColor(120, 120, 120), CC);
}

// ---------------------------------------------------------------------------------------
// Layout, axes and ticks
// ---------------------------------------------------------------------------------------

const W: i32 = 1200;
const H: i32 = 760;
const PAD: i32 = 16;
const TITLE: f64 = 26.0;
const LABEL: f64 = 21.0;
const TICK: f64 = 17.0;
const SMALL: f64 = 15.0;
const LEGEND: f64 = 17.0;
const TICK_LEN: i32 = 6;
const GRID: RGBAColor = RGBAColor(215, 215, 215, 1.0);
const GRID_MINOR: RGBAColor = RGBAColor(236, 236, 236, 1.0);
const CT: Pos = Pos {
    h_pos: HPos::Center,
    v_pos: VPos::Top,
};
const CC: Pos = Pos {
    h_pos: HPos::Center,
    v_pos: VPos::Center,
};

#[derive(Debug, Clone, Copy)]
struct Rect {
    x0: i32,
    y0: i32,
    x1: i32,
    y1: i32,
}

impl Rect {
    fn x0f(&self) -> f64 {
        self.x0 as f64
    }
    fn x1f(&self) -> f64 {
        self.x1 as f64
    }
    fn y0f(&self) -> f64 {
        self.y0 as f64
    }
    fn y1f(&self) -> f64 {
        self.y1 as f64
    }
    fn w(&self) -> i32 {
        self.x1 - self.x0
    }
    fn contains(&self, (x, y): (f64, f64)) -> bool {
        x >= self.x0f() - 0.5
            && x <= self.x1f() + 0.5
            && y >= self.y0f() - 0.5
            && y <= self.y1f() + 0.5
    }
}

/// One axis; `lo`/`hi` are in plot space (log10 of the value on a log axis).
#[derive(Debug, Clone, Copy)]
struct Axis {
    lo: f64,
    hi: f64,
    log: bool,
}

impl Axis {
    fn linear(lo: f64, hi: f64) -> Self {
        Self { lo, hi, log: false }
    }

    /// Value → plot space; `None` for values that cannot be drawn.
    fn plot_coord(&self, v: f64) -> Option<f64> {
        if !v.is_finite() || (self.log && v <= 0.0) {
            None
        } else if self.log {
            Some(v.log10())
        } else {
            Some(v)
        }
    }

    fn ticks(&self, target: usize) -> Ticks {
        if self.log {
            Ticks::log(self.lo, self.hi, target)
        } else {
            Ticks::linear(self.lo, self.hi, target)
        }
    }
}

/// Tick positions in plot space: labelled major ticks and unlabelled minor ones.
#[derive(Debug, Clone, Default)]
struct Ticks {
    major: Vec<(f64, String)>,
    minor: Vec<f64>,
}

fn nice_step(span: f64, target: usize) -> f64 {
    let raw = span / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    let m = if f < 1.5 {
        1.0
    } else if f < 3.0 {
        2.0
    } else if f < 7.0 {
        5.0
    } else {
        10.0
    };
    m * mag
}

impl Ticks {
    fn linear(lo: f64, hi: f64, target: usize) -> Self {
        let step = nice_step(hi - lo, target);
        let mut major = Vec::new();
        if step.is_finite() && step > 0.0 {
            let k0 = (lo / step).ceil();
            for k in 0..200 {
                let v = (k0 + k as f64) * step;
                if v > hi + 1e-9 * step {
                    break;
                }
                major.push((v, fmt_tick(v, step)));
            }
        }
        Self {
            major,
            minor: Vec::new(),
        }
    }

    /// Ticks from `lo` to `hi` in `n` equal steps (fixed axes such as probabilities).
    fn fixed_linear(lo: f64, hi: f64, n: usize) -> Self {
        let step = (hi - lo) / n as f64;
        let major = (0..=n)
            .map(|k| {
                let v = lo + k as f64 * step;
                (v, fmt_tick(v, step))
            })
            .collect();
        Self {
            major,
            minor: Vec::new(),
        }
    }

    /// Log axis, `lo`/`hi` in decades.
    fn log(lo: f64, hi: f64, target: usize) -> Self {
        let e0 = lo.ceil() as i64;
        let e1 = hi.floor() as i64;
        let in_range = |v: f64| v >= lo - 1e-9 && v <= hi + 1e-9;
        if e1 - e0 + 1 >= 3 {
            let count = (e1 - e0 + 1) as usize;
            let stride = count.div_ceil(target.max(1)).max(1) as i64;
            let major = (e0..=e1)
                .filter(|e| (e - e0) % stride == 0)
                .map(|e| (e as f64, pow10_label(e)))
                .collect();
            let mut minor = Vec::new();
            for e in (lo.floor() as i64)..=e1 {
                if stride > 1 {
                    if (e - e0).rem_euclid(stride) != 0 && in_range(e as f64) {
                        minor.push(e as f64);
                    }
                    continue;
                }
                for k in 2..=9 {
                    let v = e as f64 + (k as f64).log10();
                    if in_range(v) {
                        minor.push(v);
                    }
                }
            }
            return Self { major, minor };
        }
        // Fewer than three decades labelled: mantissa ticks 1-2-5, then 1..9.
        for set in [
            &[1.0, 2.0, 5.0][..],
            &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
        ] {
            let mut major = Vec::new();
            let mut minor = Vec::new();
            for e in (lo.floor() as i64)..=(hi.ceil() as i64) {
                for k in 1..=9 {
                    let m = k as f64;
                    let v = e as f64 + m.log10();
                    if !in_range(v) {
                        continue;
                    }
                    if set.contains(&m) {
                        major.push((v, fmt_tick(m * 10f64.powi(e as i32), 10f64.powi(e as i32))));
                    } else {
                        minor.push(v);
                    }
                }
            }
            if major.len() >= 3 {
                return Self { major, minor };
            }
        }
        // Very narrow: linear ticks in value space.
        let (vlo, vhi) = (10f64.powf(lo), 10f64.powf(hi));
        let lin = Self::linear(vlo, vhi, target.min(5));
        let major = lin
            .major
            .into_iter()
            .filter(|(v, _)| *v > 0.0)
            .map(|(v, s)| (v.log10(), s))
            .collect();
        Self {
            major,
            minor: Vec::new(),
        }
    }

    /// Keeps every k-th label so that labels of width `w_px` at spacing `gap_px` fit.
    fn thinned(&self, label_w: i32, gap_px: f64) -> Self {
        if self.major.len() < 3 || gap_px <= 0.0 {
            return self.clone();
        }
        let need = label_w as f64 * 1.3;
        let k = (need / gap_px).ceil().max(1.0) as usize;
        if k <= 1 {
            return self.clone();
        }
        let major = self
            .major
            .iter()
            .enumerate()
            .filter(|(i, _)| i % k == 0)
            .map(|(_, t)| t.clone())
            .collect();
        let minor = self
            .major
            .iter()
            .enumerate()
            .filter(|(i, _)| i % k != 0)
            .map(|(_, t)| t.0)
            .chain(self.minor.iter().copied())
            .collect();
        Self { major, minor }
    }
}

fn pow10_label(e: i64) -> String {
    let sup: String = e
        .to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect();
    format!("10{sup}")
}

/// A value for a legend, with about three significant digits.
fn fmt_value(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let step = 10f64.powf(v.abs().log10().floor() - 2.0);
    fmt_tick(v, step)
}

fn check_span(lo: f64, hi: f64) -> Result<(), FigureError> {
    if (hi - lo).is_finite() && (0.5 * (hi + lo)).is_finite() {
        Ok(())
    } else {
        Err(FigureError::InvalidOptions(format!(
            "data range {lo} .. {hi} is too wide to plot"
        )))
    }
}

/// Padded range of the finite values; `None` when there are none.
fn linear_range(values: impl Iterator<Item = f64>) -> Result<Option<(f64, f64)>, FigureError> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return Ok(None);
    }
    check_span(lo, hi)?;
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(hi.abs()) || span == 0.0 {
        let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return Ok(Some((lo - d, hi + d)));
    }
    let (a, b) = (lo - 0.05 * span, hi + 0.05 * span);
    check_span(a, b)?;
    Ok(Some((a, b)))
}

/// Padded range in decades of the finite positive values; `None` when there are none.
fn log_range(values: impl Iterator<Item = f64>) -> Result<Option<(f64, f64)>, FigureError> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && *v > 0.0).map(f64::log10) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return Ok(None);
    }
    let span = hi - lo;
    if span < 1e-9 {
        return Ok(Some((lo - 0.5, hi + 0.5)));
    }
    let pad = (0.05 * span).max(0.05);
    Ok(Some((lo - pad, hi + pad)))
}

fn text_size(text: &str, size: f64) -> (i32, i32) {
    (FAMILY, size)
        .into_font()
        .box_size(text)
        .map(|(w, h)| (w as i32, h as i32))
        .unwrap_or_else(|_| {
            (
                (0.6 * size * text.chars().count() as f64) as i32,
                size as i32,
            )
        })
}

/// `text`, shortened with "…" to at most `max_w` pixels.
fn ellipsize(text: &str, size: f64, max_w: i32) -> String {
    if text_size(text, size).0 <= max_w {
        return text.to_string();
    }
    // Measuring is per character: cut absurdly long texts first.
    let chars: Vec<char> = text.chars().take(400).collect();
    let mut n = chars.len();
    while n > 0 {
        n -= 1;
        let s: String = chars[..n].iter().collect::<String>() + "…";
        if text_size(&s, size).0 <= max_w {
            return s;
        }
    }
    "…".into()
}

fn top_margin() -> i32 {
    PAD + text_size("Ag", TITLE).1 + 18
}

fn bottom_margin() -> i32 {
    PAD + text_size("Ag", LABEL).1 + 10 + text_size("0", TICK).1 + TICK_LEN + 8
}

fn left_margin(yt: &Ticks, y_label: &str) -> i32 {
    let wt = yt
        .major
        .iter()
        .map(|(_, s)| text_size(s, TICK).0)
        .max()
        .unwrap_or(0);
    let lab = if y_label.is_empty() {
        0
    } else {
        text_size("Ag", LABEL).1 + 14
    };
    PAD + lab + wt + TICK_LEN + 8
}

struct Frame {
    plot: Rect,
    x: Axis,
    y: Axis,
}

impl Frame {
    fn new(x: Axis, y: Axis, yt: &Ticks, y_label: &str, legend: &[LegendEntry]) -> Self {
        let left = left_margin(yt, y_label);
        let right = W - PAD - legend_width(legend).max(20);
        let plot = Rect {
            x0: left,
            y0: top_margin(),
            x1: right.max(left + 50),
            y1: H - bottom_margin(),
        };
        Self { plot, x, y }
    }

    fn px_plot(&self, v: f64) -> f64 {
        self.plot.x0f() + (v - self.x.lo) / (self.x.hi - self.x.lo) * self.plot.w() as f64
    }

    fn py_plot(&self, v: f64) -> f64 {
        self.plot.y1f()
            - (v - self.y.lo) / (self.y.hi - self.y.lo) * (self.plot.y1 - self.plot.y0) as f64
    }

    /// Pixel x of a linear-axis value.
    fn px(&self, v: f64) -> f64 {
        self.px_plot(v)
    }

    /// Pixel y of a linear-axis value.
    fn py(&self, v: f64) -> f64 {
        self.py_plot(v)
    }

    /// Data point → pixel, `None` if it cannot be drawn on these axes.
    fn map(&self, x: f64, y: f64) -> Option<(f64, f64)> {
        Some((
            self.px_plot(self.x.plot_coord(x)?),
            self.py_plot(self.y.plot_coord(y)?),
        ))
    }

    fn x_ticks(&self, target: usize) -> Ticks {
        let t = self.x.ticks(target);
        let w = t
            .major
            .iter()
            .map(|(_, s)| text_size(s, TICK).0)
            .max()
            .unwrap_or(0);
        let gap = if t.major.len() >= 2 {
            self.px_plot(t.major[1].0) - self.px_plot(t.major[0].0)
        } else {
            0.0
        };
        t.thinned(w, gap)
    }

    fn draw_axes(
        &self,
        cv: &mut Canvas,
        title: &str,
        x_label: &str,
        y_label: &str,
        xt: &Ticks,
        yt: &Ticks,
    ) {
        draw_title(cv, title);
        self.grid(cv, xt, yt);
        self.y_tick_labels(cv, yt);
        let y = self.plot.y1f() + (TICK_LEN + 5) as f64;
        for (v, s) in &xt.major {
            cv.text(s, (self.px_plot(*v), y), TICK, BLACK, CT);
        }
        self.x_label(cv, x_label);
        self.y_label(cv, y_label);
    }

    fn grid(&self, cv: &mut Canvas, xt: &Ticks, yt: &Ticks) {
        let p = self.plot;
        let (y0, y1, x0, x1) = (p.y0f(), p.y1f(), p.x0f(), p.x1f());
        for &v in &xt.minor {
            let x = self.px_plot(v);
            cv.line(vec![(x, y0), (x, y1)], GRID_MINOR, 1);
            cv.line(vec![(x, y1), (x, y1 + 3.0)], BLACK.to_rgba(), 1);
        }
        for &v in &yt.minor {
            let y = self.py_plot(v);
            cv.line(vec![(x0, y), (x1, y)], GRID_MINOR, 1);
            cv.line(vec![(x0 - 3.0, y), (x0, y)], BLACK.to_rgba(), 1);
        }
        for (v, _) in &xt.major {
            let x = self.px_plot(*v);
            cv.line(vec![(x, y0), (x, y1)], GRID, 1);
            cv.line(vec![(x, y1), (x, y1 + TICK_LEN as f64)], BLACK.to_rgba(), 1);
        }
        for (v, _) in &yt.major {
            let y = self.py_plot(*v);
            cv.line(vec![(x0, y), (x1, y)], GRID, 1);
            cv.line(vec![(x0 - TICK_LEN as f64, y), (x0, y)], BLACK.to_rgba(), 1);
        }
    }

    fn y_tick_labels(&self, cv: &mut Canvas, yt: &Ticks) {
        let x = self.plot.x0f() - (TICK_LEN + 5) as f64;
        for (v, s) in &yt.major {
            cv.text(
                s,
                (x, self.py_plot(*v)),
                TICK,
                BLACK,
                Pos::new(HPos::Right, VPos::Center),
            );
        }
    }

    fn x_label(&self, cv: &mut Canvas, label: &str) {
        if label.is_empty() {
            return;
        }
        let text = ellipsize(label, LABEL, self.plot.w());
        let y = (H - PAD) as f64;
        let cx = 0.5 * (self.plot.x0f() + self.plot.x1f());
        cv.text(
            &text,
            (cx, y),
            LABEL,
            BLACK,
            Pos::new(HPos::Center, VPos::Bottom),
        );
    }

    fn y_label(&self, cv: &mut Canvas, label: &str) {
        if label.is_empty() {
            return;
        }
        let text = ellipsize(label, LABEL, self.plot.y1 - self.plot.y0);
        let cy = 0.5 * (self.plot.y0f() + self.plot.y1f());
        cv.vtext_centered(&text, (PAD as f64, cy), LABEL);
    }

    fn border(&self, cv: &mut Canvas) {
        let p = self.plot;
        cv.items.push(Item::Rect {
            a: (p.x0, p.y0),
            b: (p.x1, p.y1),
            color: BLACK.to_rgba(),
        });
    }
}

fn draw_title(cv: &mut Canvas, title: &str) {
    if title.is_empty() {
        return;
    }
    let text = ellipsize(title, TITLE, W - 2 * PAD);
    cv.text(&text, ((W / 2) as f64, PAD as f64), TITLE, BLACK, CT);
}

// ---------------------------------------------------------------------------------------
// Group labels of the strip plot
// ---------------------------------------------------------------------------------------

enum GroupLabels {
    /// Lines of each label, horizontal.
    Wrapped(Vec<Vec<String>>),
    /// Lines of each label, vertical (reading upwards), side by side.
    Vertical(Vec<Vec<String>>),
}

fn layout_group_labels(groups: &[Group], slot: f64) -> GroupLabels {
    let max_w = (slot - 6.0).max(1.0) as i32;
    let mut wrapped = Vec::with_capacity(groups.len());
    let mut fits = true;
    for g in groups {
        let lines = wrap(&g.label, TICK, max_w);
        if lines.len() > 3 || lines.iter().any(|l| text_size(l, TICK).0 > max_w) {
            fits = false;
            break;
        }
        wrapped.push(lines);
    }
    if fits {
        return GroupLabels::Wrapped(wrapped);
    }
    // Vertical: as many side-by-side lines as the column allows, each at most
    // VLABEL_MAX long; what still does not fit is cut with "…".
    let line_h = text_size("Ag", TICK).1.max(1);
    let max_lines = (((slot - 4.0) / line_h as f64).floor() as usize).clamp(1, 3);
    GroupLabels::Vertical(
        groups
            .iter()
            .map(|g| {
                // Balanced: the fewest lines of at most VLABEL_MAX, about equally long.
                let total = text_size(&g.label, TICK).0;
                for nl in 1..=max_lines {
                    let w = (total as f64 / nl as f64 * 1.1) as i32 + 4;
                    let lines = wrap(&g.label, TICK, w.min(VLABEL_MAX));
                    if lines.len() <= nl && lines.iter().all(|l| text_size(l, TICK).0 <= VLABEL_MAX)
                    {
                        return lines;
                    }
                }
                let mut lines = wrap(&g.label, TICK, VLABEL_MAX);
                if lines.len() > max_lines {
                    let rest = lines[max_lines - 1..].join(" ");
                    lines.truncate(max_lines - 1);
                    lines.push(rest);
                }
                lines
                    .iter()
                    .map(|l| ellipsize(l, TICK, VLABEL_MAX))
                    .collect()
            })
            .collect(),
    )
}

/// Longest vertical group label (px).
const VLABEL_MAX: i32 = 230;

/// Greedy word wrap at spaces (a word longer than the width stays on its own line).
fn wrap(text: &str, size: f64, max_w: i32) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut cur = String::new();
    for word in text.split_whitespace() {
        let trial = if cur.is_empty() {
            word.to_string()
        } else {
            format!("{cur} {word}")
        };
        if cur.is_empty() || text_size(&trial, size).0 <= max_w {
            cur = trial;
        } else {
            lines.push(std::mem::take(&mut cur));
            cur = word.to_string();
        }
    }
    if !cur.is_empty() || lines.is_empty() {
        lines.push(cur);
    }
    lines
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    }
}

// ---------------------------------------------------------------------------------------
// Styles, markers, legend
// ---------------------------------------------------------------------------------------

/// Tableau-10 colours (grey replaced by black, since grey means "no value" elsewhere).
const PALETTE: [(u8, u8, u8); 10] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (30, 30, 30),
    (188, 189, 34),
    (23, 190, 207),
];

fn palette(k: usize) -> RGBAColor {
    let (r, g, b) = PALETTE[k % PALETTE.len()];
    RGBColor(r, g, b).to_rgba()
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Marker {
    Circle,
    Square,
    Triangle,
    Diamond,
    TriangleDown,
}

fn marker_kind(k: usize) -> Marker {
    [
        Marker::Circle,
        Marker::Square,
        Marker::Triangle,
        Marker::Diamond,
        Marker::TriangleDown,
    ][k % 5]
}

/// A marker at pixel `c`; `filled == false`: white inside, coloured outline.
fn marker(cv: &mut Canvas, m: Marker, (x, y): (f64, f64), r: f64, color: RGBAColor, filled: bool) {
    let poly = |pts: &[(f64, f64)]| -> Vec<(f64, f64)> {
        pts.iter()
            .map(|(dx, dy)| (x + dx * r, y + dy * r))
            .collect()
    };
    let pts = match m {
        Marker::Circle => {
            if !filled {
                cv.items.push(Item::Circle {
                    c: (x, y),
                    r,
                    color: WHITE.to_rgba(),
                    filled: true,
                    width: 1,
                });
            }
            cv.items.push(Item::Circle {
                c: (x, y),
                r,
                color,
                filled,
                width: 2,
            });
            return;
        }
        Marker::Square => poly(&[(-0.85, -0.85), (0.85, -0.85), (0.85, 0.85), (-0.85, 0.85)]),
        Marker::Triangle => poly(&[(0.0, -1.2), (1.1, 0.8), (-1.1, 0.8)]),
        Marker::TriangleDown => poly(&[(0.0, 1.2), (1.1, -0.8), (-1.1, -0.8)]),
        Marker::Diamond => poly(&[(0.0, -1.25), (1.0, 0.0), (0.0, 1.25), (-1.0, 0.0)]),
    };
    let fill = if filled { color } else { WHITE.to_rgba() };
    cv.items.push(Item::Polygon {
        pts: pts.clone(),
        color: fill,
    });
    let mut outline = pts;
    if let Some(&first) = outline.first() {
        outline.push(first);
    }
    cv.line(outline, color, if filled { 1 } else { 2 });
}

enum Swatch {
    Line {
        color: RGBAColor,
        width: u32,
        dashed: bool,
        marker: Option<Marker>,
    },
    Marker(Marker, RGBAColor, bool),
    HBar(RGBAColor),
}

fn line_swatch(color: RGBAColor, width: u32) -> Swatch {
    Swatch::Line {
        color,
        width,
        dashed: false,
        marker: None,
    }
}

struct LegendEntry {
    label: String,
    swatch: Swatch,
}

impl LegendEntry {
    fn new(label: &str, swatch: Swatch) -> Self {
        Self {
            label: ellipsize(label, LEGEND, LEGEND_TEXT_MAX),
            swatch,
        }
    }
}

const LEGEND_TEXT_MAX: i32 = 280;
const SWATCH_W: i32 = 36;

/// Width reserved right of the plot for the legend (0 without entries).
fn legend_width(entries: &[LegendEntry]) -> i32 {
    let tw = entries.iter().map(|e| text_size(&e.label, LEGEND).0).max();
    match tw {
        Some(tw) => 18 + 10 + SWATCH_W + 8 + tw + 10,
        None => 0,
    }
}

fn draw_legend(cv: &mut Canvas, plot: &Rect, entries: &[LegendEntry]) {
    if entries.is_empty() {
        return;
    }
    let row = (text_size("Ag", LEGEND).1 as f64 * 1.55).round() as i32;
    let max_rows = ((plot.y1 - plot.y0 - 16) / row).max(1) as usize;
    let (shown, rest) = if entries.len() > max_rows {
        (max_rows - 1, entries.len() + 1 - max_rows)
    } else {
        (entries.len(), 0)
    };
    let x0 = plot.x1 + 18;
    let w = legend_width(entries) - 18;
    let rows = shown + usize::from(rest > 0);
    let y0 = plot.y0;
    let h = rows as i32 * row + 12;
    cv.items.push(Item::FilledRect {
        a: (x0, y0),
        b: (x0 + w, y0 + h),
        color: WHITE.to_rgba(),
    });
    cv.items.push(Item::Rect {
        a: (x0, y0),
        b: (x0 + w, y0 + h),
        color: RGBColor(170, 170, 170).to_rgba(),
    });
    for (i, e) in entries.iter().take(shown).enumerate() {
        let cy = (y0 + 6 + i as i32 * row + row / 2) as f64;
        let sx0 = (x0 + 10) as f64;
        let sx1 = sx0 + SWATCH_W as f64;
        let mid = 0.5 * (sx0 + sx1);
        match e.swatch {
            Swatch::Line {
                color,
                width,
                dashed,
                marker: m,
            } => {
                let seg = vec![(sx0, cy), (sx1, cy)];
                if dashed {
                    for d in dashes(&seg, 8.0, 5.0) {
                        cv.line(d, color, width);
                    }
                } else {
                    cv.line(seg, color, width);
                }
                if let Some(m) = m {
                    marker(cv, m, (mid, cy), 4.5, color, true);
                }
            }
            Swatch::Marker(m, color, filled) => marker(cv, m, (mid, cy), 6.0, color, filled),
            Swatch::HBar(color) => cv.line(vec![(sx0 + 4.0, cy), (sx1 - 4.0, cy)], color, 3),
        }
        cv.text(
            &e.label,
            (sx1 + 8.0, cy),
            LEGEND,
            BLACK,
            Pos::new(HPos::Left, VPos::Center),
        );
    }
    if rest > 0 {
        let cy = (y0 + 6 + shown as i32 * row + row / 2) as f64;
        cv.text(
            &format!("… and {rest} more"),
            ((x0 + 10) as f64, cy),
            LEGEND,
            RGBColor(80, 80, 80),
            Pos::new(HPos::Left, VPos::Center),
        );
    }
}

// ---------------------------------------------------------------------------------------
// Geometry: runs, clipping, dashes
// ---------------------------------------------------------------------------------------

/// Splits a sequence at `None` into runs of consecutive points.
fn split_runs(pts: &[Option<(f64, f64)>]) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut cur = Vec::new();
    for p in pts {
        match p {
            Some(p) if p.0.is_finite() && p.1.is_finite() => cur.push(*p),
            _ => {
                if !cur.is_empty() {
                    runs.push(std::mem::take(&mut cur));
                }
            }
        }
    }
    if !cur.is_empty() {
        runs.push(cur);
    }
    runs
}

/// Liang–Barsky clip of one segment to `r`.
fn clip_segment(a: (f64, f64), b: (f64, f64), r: &Rect) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - r.x0f()),
        (dx, r.x1f() - a.0),
        (-dy, a.1 - r.y0f()),
        (dy, r.y1f() - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return None;
            }
        }
    }
    Some((
        (a.0 + t0 * dx, a.1 + t0 * dy),
        (a.0 + t1 * dx, a.1 + t1 * dy),
    ))
}

/// The parts of a polyline inside `r`.
fn clip_polyline(run: &[(f64, f64)], r: &Rect) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for w in run.windows(2) {
        match clip_segment(w[0], w[1], r) {
            Some((a, b)) => {
                if cur.last() != Some(&a) && !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                }
                if cur.is_empty() {
                    cur.push(a);
                }
                cur.push(b);
            }
            None => {
                if !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                }
            }
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// Dashes (`on` px drawn, `off` px gap) along a polyline.
fn dashes(run: &[(f64, f64)], on: f64, off: f64) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let mut drawing = true;
    let mut left = on;
    for w in run.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        if len.is_nan() || len <= 0.0 {
            continue;
        }
        let mut t = 0.0;
        while t < len {
            let step = left.min(len - t);
            let p0 = (a.0 + (b.0 - a.0) * t / len, a.1 + (b.1 - a.1) * t / len);
            let t2 = t + step;
            let p1 = (a.0 + (b.0 - a.0) * t2 / len, a.1 + (b.1 - a.1) * t2 / len);
            if drawing {
                if cur.is_empty() {
                    cur.push(p0);
                }
                cur.push(p1);
            }
            left -= step;
            t = t2;
            if left <= 1e-9 {
                if drawing && !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                }
                drawing = !drawing;
                left = if drawing { on } else { off };
            }
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

// ---------------------------------------------------------------------------------------
// Display list and rendering
// ---------------------------------------------------------------------------------------

enum Item {
    Line {
        pts: Vec<(i32, i32)>,
        color: RGBAColor,
        width: u32,
    },
    Polygon {
        pts: Vec<(f64, f64)>,
        color: RGBAColor,
    },
    Circle {
        c: (f64, f64),
        r: f64,
        color: RGBAColor,
        filled: bool,
        width: u32,
    },
    Rect {
        a: (i32, i32),
        b: (i32, i32),
        color: RGBAColor,
    },
    FilledRect {
        a: (i32, i32),
        b: (i32, i32),
        color: RGBAColor,
    },
    Text {
        text: String,
        at: (i32, i32),
        size: f64,
        color: RGBColor,
        pos: Pos,
        vertical: bool,
    },
}

/// A backend-independent list of drawing operations in pixel coordinates.
struct Canvas {
    items: Vec<Item>,
}

fn ipt((x, y): (f64, f64)) -> (i32, i32) {
    (x.round() as i32, y.round() as i32)
}

fn draw_err<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> FigureError {
    FigureError::Draw(e.to_string())
}

impl Canvas {
    fn new() -> Self {
        Self { items: Vec::new() }
    }

    fn line(&mut self, pts: Vec<(f64, f64)>, color: RGBAColor, width: u32) {
        let mut p: Vec<(i32, i32)> = Vec::with_capacity(pts.len());
        for q in pts {
            if !(q.0.is_finite() && q.1.is_finite()) {
                continue;
            }
            let q = ipt(q);
            if p.last() != Some(&q) {
                p.push(q);
            }
        }
        if p.len() == 1 {
            p.push(p[0]);
        }
        if !p.is_empty() {
            self.items.push(Item::Line {
                pts: p,
                color,
                width,
            });
        }
    }

    fn text(&mut self, text: &str, at: (f64, f64), size: f64, color: RGBColor, pos: Pos) {
        if text.is_empty() {
            return;
        }
        self.items.push(Item::Text {
            text: text.to_string(),
            at: ipt(at),
            size,
            color,
            pos,
            vertical: false,
        });
    }

    /// Vertical text reading upwards whose end is at `at` (it hangs below `at`),
    /// centred on `at.0`: group labels under a plot.
    fn vtext(&mut self, text: &str, (x, y): (f64, f64), size: f64, color: RGBColor) {
        if text.is_empty() {
            return;
        }
        // Rotated by 270°: the text's right end at the anchor, reading bottom to top.
        let h = text_size("Ag", size).1 as f64;
        self.items.push(Item::Text {
            text: text.to_string(),
            at: ipt((x - 0.5 * h, y)),
            size,
            color,
            pos: Pos::new(HPos::Right, VPos::Top),
            vertical: true,
        });
    }

    /// Vertical text reading upwards, centred on `at.1`, left edge at `at.0`.
    fn vtext_centered(&mut self, text: &str, at: (f64, f64), size: f64) {
        self.items.push(Item::Text {
            text: text.to_string(),
            at: ipt(at),
            size,
            color: BLACK,
            pos: Pos::new(HPos::Center, VPos::Top),
            vertical: true,
        });
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError> {
        root.fill(&WHITE).map_err(draw_err)?;
        for item in &self.items {
            match item {
                Item::Line { pts, color, width } => root
                    .draw(&PathElement::new(pts.clone(), color.stroke_width(*width)))
                    .map_err(draw_err)?,
                Item::Polygon { pts, color } => root
                    .draw(&Polygon::new(
                        pts.iter().map(|&p| ipt(p)).collect::<Vec<_>>(),
                        color.filled(),
                    ))
                    .map_err(draw_err)?,
                Item::Circle {
                    c,
                    r,
                    color,
                    filled,
                    width,
                } => {
                    let style = if *filled {
                        color.filled()
                    } else {
                        color.stroke_width(*width)
                    };
                    root.draw(&Circle::new(ipt(*c), r.round().max(1.0) as i32, style))
                        .map_err(draw_err)?
                }
                Item::Rect { a, b, color } => root
                    .draw(&Rectangle::new([*a, *b], color.stroke_width(1)))
                    .map_err(draw_err)?,
                Item::FilledRect { a, b, color } => root
                    .draw(&Rectangle::new([*a, *b], color.filled()))
                    .map_err(draw_err)?,
                Item::Text {
                    text,
                    at,
                    size,
                    color,
                    pos,
                    vertical,
                } => {
                    let mut font = (FAMILY, *size).into_font();
                    if *vertical {
                        font = font.transform(FontTransform::Rotate270);
                    }
                    let style = TextStyle::from(font).color(color).pos(*pos);
                    root.draw_text(text, &style, *at).map_err(draw_err)?
                }
            }
        }
        Ok(())
    }

    /// The same rendering (PNG/SVG, atomic write) as the nephograms.
    fn render(&self, format: ImageFormat, path: &Path) -> Result<(), FigureError> {
        super::nephogram::render(self, format, path)
    }
}

impl super::nephogram::Scene for Canvas {
    fn size(&self) -> (u32, u32) {
        (W as u32, H as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), FigureError> {
        // The inherent method: the canvas's recorded items onto the backend.
        Canvas::draw(self, root)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_of_power_law() {
        let pts: Vec<(f64, f64)> = (1..6)
            .map(|k| {
                let x = 10f64.powi(k);
                (x, 3.0 * x.powf(-0.5))
            })
            .collect();
        let s = loglog_slope(&pts).unwrap_or(f64::NAN);
        assert!((s + 0.5).abs() < 1e-12, "{s}");
        assert_eq!(loglog_slope(&[(1.0, 1.0)]), None);
        assert_eq!(loglog_slope(&[(1.0, 1.0), (1.0, 2.0)]), None);
        assert_eq!(loglog_slope(&[(f64::NAN, 1.0), (-1.0, 2.0)]), None);
    }

    #[test]
    fn clipping_and_dashes() {
        let r = Rect {
            x0: 0,
            y0: 0,
            x1: 10,
            y1: 10,
        };
        let c = clip_polyline(&[(-5.0, 5.0), (5.0, 5.0), (15.0, 5.0)], &r);
        assert_eq!(c, vec![vec![(0.0, 5.0), (5.0, 5.0), (10.0, 5.0)]]);
        assert!(clip_polyline(&[(-5.0, -5.0), (-1.0, -1.0)], &r).is_empty());
        let d = dashes(&[(0.0, 0.0), (30.0, 0.0)], 8.0, 5.0);
        assert_eq!(d.len(), 3);
    }

    #[test]
    fn ticks() {
        let t = Ticks::linear(0.0, 1.0, 5);
        let labels: Vec<&str> = t.major.iter().map(|(_, s)| s.as_str()).collect();
        assert_eq!(labels, ["0", "0.2", "0.4", "0.6", "0.8", "1"]);
        let t = Ticks::log(-3.2, 1.1, 8);
        let labels: Vec<&str> = t.major.iter().map(|(_, s)| s.as_str()).collect();
        assert_eq!(labels, ["10⁻³", "10⁻²", "10⁻¹", "10⁰", "10¹"]);
        let t = Ticks::log(0.1, 0.9, 8);
        assert!(t.major.len() >= 3);
        assert_eq!(median(&[3.0, 1.0, 2.0, 10.0]), 2.5);
    }
}
