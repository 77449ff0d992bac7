//! The `[output]` table: figures, snapshots, VTK, the confidence level, the Monte-Carlo
//! error targets and the threshold options; and the checks that tie it to the rest of the
//! study (targets of Stein's procedure, the threshold key's axis).

use super::grid::Axes;
use super::overrides::param_key;
use super::section::number;
use super::spec::names;
use crate::record::{MetricKind, MetricSet, metric_kind};
use crate::scene::SnapshotAt;
use crate::study::design::Design;
use crate::study::keys::{Ctx, StudyError, type_name};
use crate::study::seeds::SeedRule;

/// The `[output]` table.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputOptions {
    /// Whether to draw figures.
    pub figures: bool,
    /// "png" (default) or "svg".
    pub figure_format: String,
    /// Field snapshots of the first seed of every grid point.
    pub snapshots: Vec<SnapshotAt>,
    /// Also write VTK files of the snapshots.
    pub vtk: bool,
    /// Confidence level of the intervals (default 0.95).
    pub confidence_level: f64,
    /// Target CI half-width per metric name: the Monte-Carlo error report, and the targets
    /// of `seeds = { pilot, max }`.
    pub target_ci: Vec<(String, f64)>,
    /// `threshold_probability`: a probability at which thresholds are reported beside 50 %.
    pub threshold_probability: Option<f64>,
    /// `threshold_key`: the parameter thresholds of yes/no metrics are on (default: the
    /// bisection key, else `loading.load` when it varies).
    pub threshold_key: Option<String>,
}

impl Default for OutputOptions {
    /// What a study without `[output]` gets.
    fn default() -> Self {
        OutputOptions {
            figures: true,
            figure_format: "png".into(),
            snapshots: Vec::new(),
            vtk: false,
            confidence_level: 0.95,
            target_ci: Vec::new(),
            threshold_probability: None,
            threshold_key: None,
        }
    }
}

/// Reads `[output]` (the defaults without one).
pub(super) fn read_output(
    ctx: &Ctx,
    table: Option<&toml::Table>,
) -> Result<OutputOptions, StudyError> {
    let mut out = OutputOptions::default();
    for (k, v) in table.into_iter().flatten() {
        let path = format!("output.{k}");
        let err = |reason: &str| ctx.err(&path, reason);
        match k.as_str() {
            "figures" => out.figures = boolean(ctx, &path, v)?,
            "vtk" => out.vtk = boolean(ctx, &path, v)?,
            "snapshots" => out.snapshots = snapshots(ctx, &path, v)?,
            "figure_format" => match v.as_str() {
                Some(f @ ("png" | "svg")) => out.figure_format = f.to_string(),
                _ => return Err(err("expected \"png\" or \"svg\"")),
            },
            "confidence_level" => out.confidence_level = confidence(ctx, &path, v)?,
            "target_ci" => out.target_ci = target_ci(ctx, &path, v)?,
            "threshold_probability" => {
                let p = v.as_float().filter(|p| *p > 0.0 && *p < 1.0);
                out.threshold_probability =
                    Some(p.ok_or_else(|| err("expected a probability in (0, 1)"))?);
            }
            "threshold_key" => {
                let k = v.as_str().ok_or_else(|| err("expected a parameter key"))?;
                out.threshold_key = Some(param_key("grid", k));
            }
            _ => return Err(ctx.unknown(&path, &names("output"))),
        }
    }
    Ok(out)
}

fn boolean(ctx: &Ctx, path: &str, v: &toml::Value) -> Result<bool, StudyError> {
    v.as_bool().ok_or_else(|| {
        ctx.err(
            path,
            format!("expected true or false, got {}", type_name(v)),
        )
    })
}

/// `snapshots = ["50us", 1200, "final"]`: times, steps or the end (`SnapshotAt::parse`).
fn snapshots(ctx: &Ctx, path: &str, v: &toml::Value) -> Result<Vec<SnapshotAt>, StudyError> {
    let arr = v
        .as_array()
        .ok_or_else(|| ctx.err(path, "expected a list such as [\"50us\", 1200, \"final\"]"))?;
    let mut out = Vec::new();
    for (n, x) in arr.iter().enumerate() {
        let at = format!("{path}[{n}]");
        let text = match x {
            toml::Value::String(s) => s.clone(),
            toml::Value::Integer(i) if *i >= 0 => i.to_string(),
            other => {
                return Err(ctx.err(
                    &at,
                    format!("expected a step or a time, got {}", type_name(other)),
                ));
            }
        };
        out.push(SnapshotAt::parse(&text).map_err(|e| ctx.err(&at, e))?);
    }
    Ok(out)
}

/// `confidence_level`: a number in (0, 1).
fn confidence(ctx: &Ctx, path: &str, v: &toml::Value) -> Result<f64, StudyError> {
    let c = v
        .as_float()
        .ok_or_else(|| ctx.err(path, "expected a number in (0, 1)"))?;
    if !(c > 0.0 && c < 1.0) {
        return Err(ctx.err(path, format!("{c} is not in (0, 1)")));
    }
    Ok(c)
}

/// `target_ci = { metric = half-width }`: known metrics, positive half-widths.
fn target_ci(ctx: &Ctx, path: &str, v: &toml::Value) -> Result<Vec<(String, f64)>, StudyError> {
    let t = v
        .as_table()
        .ok_or_else(|| ctx.err(path, "expected a table of metric = half-width"))?;
    let mut out = Vec::new();
    for (m, h) in t {
        let p = format!("{path}.{m}");
        MetricSet::parse([m.as_str()]).map_err(|e| ctx.err(&p, e.to_string()))?;
        let h = number(h)
            .filter(|h| *h > 0.0)
            .ok_or_else(|| ctx.err(&p, "expected a positive half-width"))?;
        out.push((m.clone(), h));
    }
    Ok(out)
}

/// Stein's procedure needs a target half-width for at least one metric the study computes,
/// and a mean to aim at: a yes/no metric is a proportion with a Wilson interval, not a mean.
pub(super) fn check_targets(
    ctx: &Ctx,
    rule: SeedRule,
    out: &OutputOptions,
    metrics: &MetricSet,
) -> Result<(), StudyError> {
    let SeedRule::ToTarget { .. } = rule else {
        return Ok(());
    };
    if out.target_ci.is_empty() {
        return Err(ctx.err(
            "study.seeds",
            "seeds = { pilot, max } needs [output] target_ci = { metric = half-width }",
        ));
    }
    for (m, _) in &out.target_ci {
        let path = format!("output.target_ci.{m}");
        if !metrics.contains(m) {
            return Err(ctx.err(&path, "not among the study's [metrics] names"));
        }
        if metric_kind(m) == MetricKind::Bool {
            return Err(ctx.err(
                &path,
                "a yes/no metric is a proportion; Stein's procedure targets the CI of a mean",
            ));
        }
    }
    Ok(())
}

/// `threshold_key` must be an axis the study varies: a `[grid]` axis or a design range.
pub(super) fn check_threshold_key(
    ctx: &Ctx,
    out: &OutputOptions,
    grid: &Axes,
    design: &Design,
) -> Result<(), StudyError> {
    match &out.threshold_key {
        Some(k) if !grid.iter().any(|(g, _)| g == k) && !design.has_range(k) => Err(ctx.err(
            "output.threshold_key",
            format!("{k} is neither a [grid] axis nor a design range"),
        )),
        _ => Ok(()),
    }
}
