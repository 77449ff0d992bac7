//! The study figures (SPEC §6): each metric against M with CI error bars (one line per value of
//! the other axes), branching probability against load per M, per-group distributions, the
//! Monte-Carlo error against run time, and the beam's force–displacement curves. Written to
//! `<output>/figures/`; the report links them.

use crate::figures::{self, CiPoint, CiSeries, Curve, Group as FigGroup, McSeries};
use crate::report::ReportError;
use crate::report::groups::{Group, label, summarised};
use crate::report::summary::Row;
use crate::stats::half_width_series;
use crate::study::StudyFile;
use std::path::Path;

const M: &str = "heterogeneity";
const LOAD: &str = "loading.load";

fn axis(study: &StudyFile, key: &str) -> Option<usize> {
    study.grid.iter().position(|(k, _)| k == key)
}

/// The grid without one axis, as a label.
fn context(g: &Group, skip: usize) -> String {
    let rest: Vec<_> = g
        .grid
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != skip)
        .map(|(_, x)| x.clone())
        .collect();
    label(&rest)
}

/// Series of one metric against the axis `x`: one series per value of the other axes.
fn series(groups: &[Group], rows: &[Row], metric: &str, x: usize) -> Vec<CiSeries> {
    let mut out: Vec<CiSeries> = Vec::new();
    for g in groups {
        let Some(xv) = g.grid[x].1.as_f64() else {
            continue;
        };
        let Some(r) = rows
            .iter()
            .find(|r| r.point == g.point && r.metric == metric)
        else {
            continue;
        };
        let lbl = context(g, x);
        let p = CiPoint {
            x: xv,
            mean: r.mean,
            low: r.ci_low,
            high: r.ci_high,
            n: r.n_valid,
        };
        match out.iter_mut().find(|s| s.label == lbl) {
            Some(s) => s.points.push(p),
            None => out.push(CiSeries {
                label: lbl,
                points: vec![p],
            }),
        }
    }
    out
}

/// Writes every figure the study's axes allow; returns (title, path relative to `folder`).
pub fn write(
    folder: &Path,
    study: &StudyFile,
    groups: &[Group],
    rows: &[Row],
) -> Result<Vec<(String, String)>, ReportError> {
    let dir = folder.join("figures");
    crate::report::create_dir(&dir)?;
    let mut made = Vec::new();
    let mut put = |title: String,
                   name: String,
                   r: Result<(), figures::FigureError>|
     -> Result<(), ReportError> {
        r?;
        made.push((title, format!("figures/{name}")));
        Ok(())
    };
    let ext = study.output_options.figure_format.as_str();
    let level = study.output_options.confidence_level;
    let pct = 100.0 * level;
    for (metric, is_flag) in summarised(study) {
        // A metric the scene never defines (e.g. the beam's peak load in a plate study) gets
        // no empty figures.
        if !groups
            .iter()
            .any(|g| g.runs.iter().any(|r| r.metric(metric).is_some()))
        {
            continue;
        }
        if let Some(mi) = axis(study, M) {
            let s = series(groups, rows, metric, mi);
            let title = format!("{metric} against M ({pct:.0} % CI)");
            let name = format!("{metric}_vs_M.{ext}");
            put(
                title.clone(),
                name.clone(),
                figures::metric_vs_m(&s, &title, "heterogeneity M", metric, &dir.join(&name)),
            )?;
        }
        if is_flag {
            if let Some(li) = axis(study, LOAD) {
                let s = series(groups, rows, metric, li);
                let title = format!("{metric}: probability against load (Wilson {pct:.0} % CI)");
                let name = format!("{metric}_vs_load.{ext}");
                put(
                    title.clone(),
                    name.clone(),
                    figures::probability_vs_load(
                        &s,
                        &title,
                        "load σ (Pa)",
                        "probability",
                        &dir.join(&name),
                    ),
                )?;
            }
            continue;
        }
        let strips: Vec<FigGroup> = groups
            .iter()
            .map(|g| FigGroup {
                label: label(&g.grid),
                values: g.values(metric),
            })
            .collect();
        let title = format!("{metric}: distribution per grid point");
        let name = format!("{metric}_strip.{ext}");
        put(
            title.clone(),
            name.clone(),
            figures::strip_plot(&strips, &title, metric, &dir.join(&name)),
        )?;
        // A deterministic point has no Monte-Carlo error: more seeds are the same run.
        let mc: Vec<McSeries> = groups
            .iter()
            .filter(|g| !g.deterministic)
            .map(|g| {
                let runs: Vec<(f64, f64)> = g
                    .distinct()
                    .map(|r| (r.value(metric).unwrap_or(f64::NAN), r.cost.wall_s))
                    .collect();
                McSeries {
                    label: label(&g.grid),
                    points: half_width_series(&runs, level)
                        .iter()
                        .filter_map(|p| p.half_width.map(|h| (p.cum_wall_s, h)))
                        .collect(),
                }
            })
            .collect();
        let target = study
            .output_options
            .target_ci
            .iter()
            .find(|(m, _)| m == metric)
            .map(|(_, h)| *h);
        let title = format!("{metric}: Monte-Carlo error against run time");
        let name = format!("{metric}_mc_error.{ext}");
        put(
            title.clone(),
            name.clone(),
            figures::mc_error(&mc, target, &title, &dir.join(&name)),
        )?;
    }
    let curves: Vec<Curve> = groups
        .iter()
        .flat_map(|g| {
            g.distinct().filter(|r| !r.curve.is_empty()).map(|r| Curve {
                label: label(&g.grid),
                points: r.curve.iter().map(|(d, f)| (d * 1e3, *f)).collect(),
            })
        })
        .collect();
    if !curves.is_empty() {
        let title = "force against load-point displacement".to_string();
        let name = format!("force_displacement.{ext}");
        put(
            title.clone(),
            name.clone(),
            figures::curves(
                &curves,
                &title,
                "displacement (mm)",
                "force (N)",
                &dir.join(&name),
            ),
        )?;
    }
    Ok(made)
}
