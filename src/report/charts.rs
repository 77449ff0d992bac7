//! The study figures (SPEC §6), drawn by [`crate::figures::chart`]: each physical metric
//! against M with CI error bars (one series per value of the other axes), P(branched) against
//! load per M with Wilson intervals, strip plots of the runs per grid point, and the beam's
//! force–displacement curves — in `<output>/figures/`, the ones the report leads with; the
//! numerical-health metrics, the resolutions and the Monte-Carlo error against run time go to
//! `<output>/figures/more/`. A metric that is constant over the whole study gets no figure.
//!
//! Axes carry quantity and unit (`present.rs`), legends M in % and loads in MPa, every
//! interval its n; a deterministic grid point (one run, exact value) is one hollow marker
//! without an error bar; copies of a run are never drawn as runs.

use crate::figures::FigureError;
use crate::figures::chart::{
    Axis, Band, Chart, Color, CurveGroup, Interval, Layer, Point, RefLine, Series, StripChart,
    StripGroup,
};
use crate::record::{self, ChartRule, Statistic};
use crate::report::ReportError;
use crate::report::groups::{Group, summarised};
use crate::report::paper_values::{paper_values, sources};
use crate::report::present::{self, grid_label};
use crate::report::resolution::resolution;
use crate::report::summary::Row;
use crate::stats::{dominant_period, half_width_series, moving_mean};
use crate::study::StudyFile;
use std::collections::HashMap;
use std::path::Path;

const M: &str = "heterogeneity";
const LOAD: &str = "loading.load";

/// Fewest runs whose t interval a metric figure draws as an error bar.
pub const MIN_N_FOR_BAR: usize = 3;

/// A written figure: (title for the report, path relative to the study folder, main or more).
pub struct Written {
    /// What it shows.
    pub title: String,
    /// Relative to the study folder.
    pub path: String,
    /// One of the figures the report leads with.
    pub main: bool,
}

fn axis_index(study: &StudyFile, key: &str) -> Option<usize> {
    study.grid.iter().position(|(k, _)| k == key)
}

/// The abscissa of the metric figures: M when the grid varies it, else the first numeric grid
/// axis other than the load (e.g. the correlation length of a study at one M).
fn x_axis(study: &StudyFile) -> Option<(usize, &str)> {
    if let Some(i) = axis_index(study, M) {
        return Some((i, M));
    }
    study
        .grid
        .iter()
        .enumerate()
        .find(|(_, (k, v))| k != LOAD && v.first().is_some_and(|x| x.as_f64().is_some()))
        .map(|(i, (k, _))| (i, k.as_str()))
}

/// The grid values of a group without axis `skip`, as a legend writes them.
fn context(g: &Group, skip: usize) -> String {
    let rest: Vec<_> = g
        .grid
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != skip)
        .map(|(_, x)| x.clone())
        .collect();
    if rest.is_empty() {
        String::new()
    } else {
        grid_label(&rest)
    }
}

/// Stored value → shown value for `metric` at grid point `g`: its unit's scale and its
/// chart rule (a force per mm of the grid point's thickness).
fn scale(metric: &str, g: &Group) -> f64 {
    let Some(m) = record::metric(metric) else {
        return 1.0;
    };
    match m.chart {
        ChartRule::Scaled => m.unit.scale,
        ChartRule::PerMmOfThickness => m.unit.scale * 1e-3 / g.thickness,
    }
}

/// The summary row of a metric at a group as a chart point at abscissa `x`.
fn point(g: &Group, r: &Row, x: f64) -> Option<Point> {
    let k = scale(r.metric, g);
    let y = r.mean? * k;
    Some(if r.deterministic {
        Point::exact(x, y)
    } else {
        match (r.ci_low, r.ci_high) {
            // A t interval from two runs (t = 12.7 at 1 df) would set the axis and hide every
            // other point: below MIN_N_FOR_BAR a mean is drawn without a bar (the interval stays
            // in summary.parquet). Wilson intervals of proportions are bounded and always drawn.
            (Some(lo), Some(hi))
                if r.kind == Statistic::Proportion || r.n_valid >= MIN_N_FOR_BAR =>
            {
                Point::mean(x, y, lo * k, hi * k, r.n_valid)
            }
            _ => Point {
                n: r.n_valid,
                ..Point::plain(x, y)
            },
        }
    })
}

/// One series of a metric against grid axis `xi` per value of the other axes.
fn series_against(
    groups: &[Group],
    rows: &[Row],
    metric: &str,
    xi: usize,
    pct: f64,
) -> Vec<Series> {
    let (_, xs, _, _) = present::axis(
        &groups
            .first()
            .map_or(String::new(), |g| g.grid[xi].0.clone()),
    );
    // The metric's row of each grid point, found once (a search per point is quadratic in
    // the grid points: 10⁴ of them in a large design).
    let mut of_point: HashMap<usize, &Row> = HashMap::new();
    for r in rows.iter().filter(|r| r.metric == metric) {
        of_point.entry(r.point).or_insert(r);
    }
    let mut out: Vec<Series> = Vec::new();
    for g in groups {
        let Some(xv) = g.grid[xi].1.as_f64() else {
            continue;
        };
        let Some(r) = of_point.get(&g.point) else {
            continue;
        };
        let Some(p) = point(g, r, xv * xs) else {
            continue;
        };
        let label = match context(g, xi) {
            // One series: the legend says what its points are.
            c if c.is_empty() => match r.kind {
                Statistic::Proportion => format!("fraction of runs ± {pct:.0} % CI"),
                _ => format!("mean ± {pct:.0} % CI"),
            },
            c => c,
        };
        match out.iter_mut().find(|s| s.label == label) {
            Some(s) => s.points.push(p),
            None => out.push(Series::line(label, vec![p])),
        }
    }
    out
}

/// Most grid points drawn one by one, as a strip of runs each (the strip chart) or a line
/// each (the Monte-Carlo error against run time): a design of 10⁴ grid points would make
/// 10⁴ unreadable strips and lines (and a minute of drawing); its runs are in runs.parquet.
pub const MAX_GRID_POINTS_DRAWN: usize = 100;

/// Most points of a series drawn with their error bars: past this (a Sobol design of 2 500
/// loads) the bars cover the means; the intervals stay in summary.parquet.
const MAX_BARS: usize = 40;

/// Draws a chart whose longest series has more than [`MAX_BARS`] points as a scatter of its
/// means, without error bars or joining lines (a line through 2 500 noisy means is a
/// smear); returns that length when it did.
fn without_bars_if_crowded(chart: &mut Chart) -> Option<usize> {
    let series = chart.layers.iter_mut().filter_map(|l| match l {
        Layer::Series(s) => Some(s),
        _ => None,
    });
    let mut series: Vec<&mut Series> = series.collect();
    let most = series.iter().map(|s| s.points.len()).max()?;
    if most <= MAX_BARS {
        return None;
    }
    for s in series.iter_mut() {
        s.join = false;
    }
    for p in series.iter_mut().flat_map(|s| s.points.iter_mut()) {
        if matches!(p.interval, Interval::Ci { .. }) {
            p.interval = Interval::None;
        }
    }
    Some(most)
}

/// Most series a metric figure draws: past this the colours and markers repeat and the lines
/// cannot be told apart.
const MAX_SERIES: usize = 8;

/// The numeric axis other than `skip` with the most distinct values over the grid points,
/// if it has more than one.
fn crowding_axis<'s>(
    study: &'s StudyFile,
    groups: &[Group],
    skip: usize,
) -> Option<(usize, &'s str)> {
    (0..study.grid.len())
        .filter(|&i| i != skip)
        .filter_map(|i| {
            let mut v: Vec<f64> = groups.iter().filter_map(|g| g.grid[i].1.as_f64()).collect();
            v.sort_by(f64::total_cmp);
            v.dedup();
            (v.len() > 1).then_some((v.len(), i))
        })
        .max()
        .map(|(_, i)| (i, study.grid[i].0.as_str()))
}

/// The series of a metric's main figure and the axis they are drawn against: the metric
/// against M (or the study's first numeric axis), one series per value of the other axes.
/// A design over a continuous range (a Sobol load) makes one series per design value, more
/// than anyone can tell apart: the metric is then drawn against that range, one series per
/// level of the others (per M). A yes/no metric has that figure already (`_vs_load`), so
/// it gets none here.
fn metric_series<'s>(
    study: &'s StudyFile,
    groups: &[Group],
    rows: &[Row],
    metric: &str,
    is_flag: bool,
) -> Option<(Vec<Series>, &'s str)> {
    let pct = 100.0 * study.output_options.confidence_level;
    let (mi, key) = x_axis(study)?;
    let s = series_against(groups, rows, metric, mi, pct);
    if s.len() <= MAX_SERIES {
        return Some((s, key));
    }
    let (ai, akey) = crowding_axis(study, groups, mi)?;
    if is_flag && akey == LOAD {
        return None;
    }
    let t = series_against(groups, rows, metric, ai, pct);
    Some(if t.len() <= MAX_SERIES {
        (t, akey)
    } else {
        (s, key)
    })
}

/// Periods of an explicit run's observed ringing its force is averaged over.
const RINGING_PERIODS: usize = 3;

/// The index of grid axis `key`.
fn mi_of(study: &StudyFile, key: &str) -> usize {
    axis_index(study, key).unwrap_or(0)
}

/// The references a verdict on `metric` rests on, added to its chart against grid axis `xi`:
/// the band [0, resolution] of a magnitude (|deflection|, |offset|: a value inside it is not
/// resolved), the mean resolution of the grid points at each abscissa; and, against M, the
/// paper's values for the study's scene (`paper_values.rs`).
fn references(chart: &mut Chart, study: &StudyFile, groups: &[Group], metric: &str, xi: usize) {
    let (_, xs, _, _) = present::axis(&study.grid.get(xi).map_or(String::new(), |a| a.0.clone()));
    if metric.starts_with("abs_") {
        let mut at: Vec<(f64, f64, usize)> = Vec::new();
        for g in groups {
            let (Some(x), Some(q)) = (g.grid[xi].1.as_f64(), resolution(metric, g)) else {
                continue;
            };
            let (x, q) = (x * xs, q * scale(metric, g));
            match at
                .iter_mut()
                .find(|(a, _, _)| (*a - x).abs() <= 1e-9 * x.abs().max(1.0))
            {
                Some(e) => {
                    e.1 += q;
                    e.2 += 1;
                }
                None => at.push((x, q, 1)),
            }
        }
        at.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut pts: Vec<(f64, f64, f64)> =
            at.iter().map(|&(x, q, n)| (x, 0.0, q / n as f64)).collect();
        if pts.len() == 1 {
            // One abscissa: a band of a visible width around it.
            let (x, lo, hi) = pts[0];
            let w = 0.05 * x.abs().max(1.0);
            pts = vec![(x - w, lo, hi), (x + w, lo, hi)];
        }
        if !pts.is_empty() {
            chart.layers.insert(
                0,
                Layer::Band(Band {
                    label: "[0, resolution]: not resolved".into(),
                    points: pts,
                    n: 0,
                    color: Color::Rgb([120, 120, 120]),
                }),
            );
        }
    }
    if study.grid.get(xi).is_some_and(|a| a.0 == M) {
        let paper = paper_values(study.scene.name(), metric);
        if !paper.is_empty() {
            let pts = paper
                .iter()
                .map(|p| Point::plain(p.m * xs, p.value))
                .collect();
            chart.layers.push(Layer::Series(Series {
                color: Color::Rgb([0, 0, 0]),
                ..Series::scatter(format!("the paper ({})", sources(&paper)), pts)
            }));
        }
    }
}

/// Whether a metric takes more than one value over the study (a constant gets no figure).
fn varies(groups: &[Group], metric: &str) -> bool {
    let mut first: Option<f64> = None;
    for v in groups.iter().flat_map(|g| g.values(metric)) {
        match first {
            None => first = Some(v),
            Some(f) if (v - f).abs() > 1e-12 * f.abs().max(1e-300) => return true,
            _ => {}
        }
    }
    false
}

/// Writes every figure the study's axes allow.
pub fn write(
    folder: &Path,
    study: &StudyFile,
    groups: &[Group],
    rows: &[Row],
) -> Result<Vec<Written>, ReportError> {
    let dir = folder.join("figures");
    let more = dir.join("more");
    crate::report::create_dir(&dir)?;
    let mut made = Vec::new();
    let ext = study.output_options.figure_format.as_str();
    let pct = 100.0 * study.output_options.confidence_level;
    let subtitle = present::scene_line(study);
    let mut put = |title: String,
                   name: String,
                   main: bool,
                   draw: &dyn Fn(&Path) -> Result<(), FigureError>|
     -> Result<(), ReportError> {
        let (d, rel) = if main {
            (&dir, format!("figures/{name}"))
        } else {
            crate::report::create_dir(&more)?;
            (&more, format!("figures/more/{name}"))
        };
        draw(&d.join(&name))?;
        made.push(Written {
            title,
            path: rel,
            main,
        });
        Ok(())
    };
    for def in summarised(study) {
        let (metric, is_flag) = (def.name, def.statistic == Statistic::Proportion);
        let shown = present::metric(metric);
        // A metric the scene never defines (e.g. the beam's peak load in a plate study), or
        // one that never changes, gets no figure.
        if !varies(groups, metric) {
            continue;
        }
        if let Some((s, key)) = metric_series(study, groups, rows, metric, is_flag) {
            let (xl, _, symbol, _) = present::axis(key);
            let against = if key == LOAD {
                format!("load {symbol}")
            } else {
                symbol.to_string()
            };
            let title = format!("{} against {against} ({pct:.0} % CI)", shown.label);
            let mut chart = s.into_iter().fold(
                Chart::new(title.clone(), Axis::linear(xl), Axis::linear(&shown.label))
                    .subtitled(subtitle.clone()),
                |c, s| c.with(Layer::Series(s)),
            );
            if let Some(most) = without_bars_if_crowded(&mut chart) {
                chart.note =
                    format!("means of {most} design points a series (CIs in summary.parquet)");
            } else if !is_flag {
                chart.note = match def.bounds {
                    Some((_, hi)) if hi.is_finite() => {
                        format!("CI: t on logit scale; none for n < {MIN_N_FOR_BAR}")
                    }
                    Some(_) => format!("CI: t on log scale; none for n < {MIN_N_FOR_BAR}"),
                    None => format!("CI: t interval; none for n < {MIN_N_FOR_BAR}"),
                };
            }
            if key == M || key == "heterogeneity.correlation_length" {
                references(&mut chart, study, groups, metric, mi_of(study, key));
            }
            let suffix = if key == M {
                "M"
            } else {
                key.rsplit('.').next().unwrap_or(key)
            };
            put(
                title,
                format!("{metric}_vs_{suffix}.{ext}"),
                shown.physical,
                &|p| chart.write(p),
            )?;
        }
        if is_flag {
            if let Some(li) = axis_index(study, LOAD) {
                let s = series_against(groups, rows, metric, li, pct);
                let (xl, _, _, _) = present::axis(LOAD);
                let title = format!("{} against load (Wilson {pct:.0} % CI)", shown.label);
                let mut chart = s.into_iter().fold(
                    Chart::new(
                        title.clone(),
                        Axis::linear(xl),
                        Axis::linear(&shown.label).including(&[0.0, 1.0]),
                    )
                    .subtitled(subtitle.clone()),
                    |c, s| c.with(Layer::Series(s)),
                );
                // P(branched) is known at the loads that were run only: points, never a line
                // through loads that were not run.
                for l in chart.layers.iter_mut() {
                    if let Layer::Series(s) = l {
                        s.join = false;
                    }
                }
                chart.note = match without_bars_if_crowded(&mut chart) {
                    Some(most) => {
                        format!("no bars: CIs in summary.parquet ({most} points a series)")
                    }
                    None => "Wilson CI, at the loads run".to_string(),
                };
                put(
                    title,
                    format!("{metric}_vs_load.{ext}"),
                    shown.physical,
                    &|p| chart.write(p),
                )?;
            }
            continue;
        }
        if groups.len() > MAX_GRID_POINTS_DRAWN {
            continue;
        }
        let strips: Vec<StripGroup> = groups
            .iter()
            .map(|g| {
                let k = scale(metric, g);
                StripGroup {
                    label: grid_label(&g.grid),
                    values: g.values(metric).iter().map(|v| v * k).collect(),
                    resolution: resolution(metric, g).map(|q| q * k),
                }
            })
            .collect();
        let title = format!("{}: the runs of each grid point", shown.label);
        let strip = StripChart::new(title.clone(), Axis::linear(&shown.label), strips);
        put(
            title,
            format!("{metric}_strip.{ext}"),
            shown.physical,
            &|p| strip.write(p),
        )?;
        // The Monte-Carlo error against run time: how the CI narrows as seeds accumulate.
        let target = study
            .output_options
            .target_ci
            .iter()
            .find(|(m, _)| m == metric)
            .map(|(_, h)| *h * shown.scale);
        let mut chart = Chart::new(
            format!("{}: CI half-width against run time", shown.label),
            Axis::log("cumulative run time (s)"),
            Axis::log(format!("CI half-width of the mean, {}", shown.label)),
        )
        .subtitled(subtitle.clone());
        for g in groups.iter().filter(|g| !g.deterministic) {
            let k = scale(metric, g);
            let runs: Vec<(f64, f64)> = g
                .distinct()
                .map(|r| (r.value(metric).unwrap_or(f64::NAN), r.cost().wall_s))
                .collect();
            let pts: Vec<Point> = half_width_series(&runs, study.output_options.confidence_level)
                .iter()
                .filter_map(|p| p.half_width.map(|h| Point::plain(p.cum_wall_s, h * k)))
                .collect();
            if !pts.is_empty() {
                chart = chart.with(Layer::Series(Series::line(grid_label(&g.grid), pts)));
            }
        }
        if let Some(t) = target {
            chart = chart.with(Layer::RefLine(RefLine {
                label: "target half-width".into(),
                y: t,
                ..RefLine::default()
            }));
        }
        let title = chart.title.clone();
        put(title, format!("{metric}_mc_error.{ext}"), false, &|p| {
            chart.write(p)
        })?;
    }
    // The beam's force–displacement curves, one colour per grid point: `ok` runs only, as the
    // statistics (an unstable run's last states are not a response of the beam). An explicit
    // (undamped) run rings elastically about its response: its force is drawn as the moving
    // mean over RINGING_PERIODS periods of the ringing it shows (whole periods cancel that
    // oscillation exactly; three also average the broadband rest of the sampled ringing), its
    // raw force faint behind.
    let explicit = matches!(
        study.params.value("solver.method"),
        Some(crate::common::Value::Text(m)) if m == "explicit"
    );
    let mut curves: Vec<CurveGroup> = Vec::new();
    let mut on_top: Vec<CurveGroup> = Vec::new();
    let mut raw: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut periods_mm: Vec<f64> = Vec::new();
    for g in groups {
        let k = 1e-3 / g.thickness;
        let mut c: Vec<Vec<(f64, f64)>> = g
            .distinct()
            .filter(|r| r.is_ok() && !r.curve().is_empty())
            .map(|r| r.curve().iter().map(|(d, f)| (d * 1e3, f * k)).collect())
            .collect();
        if c.is_empty() {
            continue;
        }
        if explicit {
            for curve in c.iter_mut() {
                let (dd, ys): (Vec<f64>, Vec<f64>) = curve.iter().copied().unzip();
                if let Some(l) = dominant_period(&ys) {
                    let step = (dd[dd.len() - 1] - dd[0]) / (dd.len() - 1) as f64;
                    periods_mm.push(l as f64 * step);
                    raw.push(std::mem::take(curve));
                    let w = RINGING_PERIODS * l;
                    *curve = dd.into_iter().zip(moving_mean(&ys, w)).collect();
                }
            }
        }
        let group = CurveGroup {
            label: grid_label(&g.grid),
            curves: c,
            color: Color::Palette(curves.len()),
        };
        // A deterministic point's single curve vanished under the 40 of the levels drawn
        // after it: drawn again last, without a second legend entry.
        if g.deterministic {
            on_top.push(CurveGroup {
                label: String::new(),
                ..group.clone()
            });
        }
        curves.push(group);
    }
    curves.extend(on_top);
    if !curves.is_empty() {
        let title = "force against load-point displacement".to_string();
        let mut y_label = "force (N per mm of thickness)".to_string();
        let mut chart = Chart::new(
            title.clone(),
            Axis::linear("load-point displacement (mm)"),
            Axis::linear(""),
        )
        .subtitled(subtitle.clone());
        if !raw.is_empty() {
            periods_mm.sort_by(f64::total_cmp);
            let p = periods_mm[periods_mm.len() / 2];
            let v = match study.params.value("loading.velocity") {
                Some(x) => x.as_f64(),
                None => None,
            };
            let period = match v.filter(|v| *v > 0.0) {
                Some(v) => format!("{} µs", present::sig(p * 1e-3 / v * 1e6, 2)),
                None => format!("{} mm of displacement", present::sig(p, 2)),
            };
            y_label =
                format!("force (N/mm), mean over {RINGING_PERIODS} ringing periods of {period}");
            chart = chart.with(Layer::Curves(CurveGroup {
                label: "raw force (undamped ringing)".into(),
                curves: raw,
                color: Color::Rgb([215, 215, 215]),
            }));
        }
        chart.y = Axis::linear(y_label);
        let chart = curves
            .into_iter()
            .fold(chart, |c, g| c.with(Layer::Curves(g)));
        put(title, format!("force_displacement.{ext}"), true, &|p| {
            chart.write(p)
        })?;
    }
    Ok(made)
}
