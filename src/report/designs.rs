//! The response analysis of a study's design beside the pairwise comparisons (issue 17):
//! `seeds.parquet` (Stein studies), `thresholds.parquet`, `regression.parquet`, the
//! threshold figures, and the report's section on them. [`write`] is called once from
//! [`crate::report::write_study`].

use crate::report::groups::Group;
use crate::report::present::{self, grid_label};
use crate::report::{ReportError, regression, seeds_table, threshold_chart, thresholds};
use crate::study::{Plan, StudyFile};
use crate::table::write_parquet;
use std::fmt::Write as _;
use std::path::Path;

/// What [`write`] wrote.
pub struct Written {
    /// The report's section (Markdown), empty when there is nothing to say.
    pub markdown: String,
}

/// Rows shown in the report's tables (all are in the Parquet files).
const SHOWN: usize = 40;

/// Writes the design tables and figures of a study into `folder`.
pub fn write(
    folder: &Path,
    study: &StudyFile,
    plan: &Plan,
    groups: &[Group],
    meta: &[(String, String)],
) -> Result<Written, ReportError> {
    let srows = seeds_table::rows(study, plan, groups);
    if !srows.is_empty() {
        let t = seeds_table::table(study, groups, &srows)?;
        write_parquet(&t, meta, &folder.join("seeds.parquet"))?;
    }
    let (trows, fitted) = thresholds::rows(study, groups);
    write_parquet(
        &thresholds::table(study, &trows)?,
        meta,
        &folder.join("thresholds.parquet"),
    )?;
    let rrows = regression::rows(study, groups);
    write_parquet(
        &regression::table(&rrows)?,
        meta,
        &folder.join("regression.parquet"),
    )?;
    let mut figures = Vec::new();
    // A Saltelli design's rows are single runs scattered over every input: drawn against the
    // load they are a wall of yes/no points; its thresholds stay in the table.
    if study.output_options.figures
        && study.design.kind != crate::study::DesignKind::Saltelli
        && !trows.is_empty()
        && let Some(key) = study.threshold_key()
    {
        let dir = folder.join("figures");
        crate::report::create_dir(&dir)?;
        figures = threshold_chart::write(
            &dir,
            &study.output_options.figure_format,
            key,
            &fitted,
            &trows,
            study.output_options.confidence_level,
            &crate::report::present::scene_line(study),
        )?;
    }
    let mut md = String::new();
    seeds_md(&mut md, study, groups, &srows);
    thresholds_md(&mut md, study, &trows, &figures);
    regression_md(&mut md, &rrows);
    Ok(Written { markdown: md })
}

fn num(x: Option<f64>) -> String {
    x.map_or("–".into(), |v| format!("{v:.4}"))
}

fn sci(x: Option<f64>) -> String {
    x.map_or("–".into(), |v| format!("{v:.4e}"))
}

fn seeds_md(md: &mut String, study: &StudyFile, groups: &[Group], rows: &[seeds_table::Row]) {
    if rows.is_empty() {
        return;
    }
    let reached = rows.iter().filter(|r| r.reached).count();
    let capped = rows.iter().filter(|r| r.capped).count();
    let pending = rows.iter().filter(|r| r.stage != "complete").count();
    let _ = writeln!(
        md,
        "\n## Seeds to a target half-width (Stein's two-stage procedure)\n\n\
         A pilot of n₀ seeds per grid point, then n = max(n₀, ⌈(t·s₀/h)²⌉) in all, capped at \
         `max`; the half-width reached is t_{{n₀−1}}·s₀/√n (`seeds.parquet`). {reached} of {} \
         grid point × metric rows meet their target, {capped} capped by `max`, {pending} not \
         complete yet.\n",
        rows.len()
    );
    let _ = writeln!(
        md,
        "| grid point | metric | target | pilot s₀ | needed | planned | run | mean | half-width | reached | capped |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    );
    for r in rows.iter().take(SHOWN) {
        let g = groups
            .iter()
            .find(|g| g.point == r.point)
            .map(|g| grid_label(&g.grid))
            .unwrap_or_default();
        let _ = writeln!(
            md,
            "| {g} | {} | {} | {} | {} | {} | {} | {} | {}{} | {} | {} |",
            present::metric_name(&r.metric),
            present::metric_value(&r.metric, r.target),
            shown(&r.metric, r.s0),
            r.needed.map_or("–".into(), |n| n.to_string()),
            r.planned,
            r.stored,
            shown(&r.metric, r.mean),
            shown(&r.metric, r.half_width),
            if r.deterministic { " (exact)" } else { "" },
            if r.reached { "yes" } else { "no" },
            if r.capped { "yes" } else { "no" },
        );
    }
    if rows.len() > SHOWN {
        let _ = writeln!(
            md,
            "\n({} more rows in `seeds.parquet`)",
            rows.len() - SHOWN
        );
    }
    let _ = study;
}

fn thresholds_md(
    md: &mut String,
    study: &StudyFile,
    rows: &[thresholds::Row],
    figures: &[(String, String)],
) {
    if rows.is_empty() {
        return;
    }
    let key = study.threshold_key().unwrap_or_default();
    let _ = writeln!(
        md,
        "\n## Thresholds on `{key}`\n\n\
         Logistic rows: the value where the fitted probability is p, with its delta-method \
         {:.0} % CI. Bracket rows: the highest value that did not turn on and the lowest that \
         did; for deterministic runs (level 1) the threshold lies inside if the outcome is \
         monotone in the key, which bisection assumes and runs on both sides must confirm \
         (`thresholds.parquet`, in SI units).\n",
        100.0 * study.output_options.confidence_level
    );
    let _ = writeln!(
        md,
        "| metric | group | p | kind | threshold | CI / bracket | n | note |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- |"
    );
    for r in rows.iter().take(SHOWN) {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | [{}, {}] | {} | {} |",
            present::metric_name(&r.metric),
            grid_label(&r.context),
            r.probability,
            r.kind.name(),
            on_axis(key, r.threshold),
            on_axis(key, r.ci_low),
            on_axis(key, r.ci_high),
            r.n,
            r.note
        );
    }
    if rows.len() > SHOWN {
        let _ = writeln!(
            md,
            "\n({} more rows in `thresholds.parquet`)",
            rows.len() - SHOWN
        );
    }
    for (title, name) in figures {
        let _ = writeln!(md, "\n![{title}](figures/{name})");
    }
}

fn regression_md(md: &mut String, rows: &[regression::Row]) {
    if rows.is_empty() {
        return;
    }
    let _ = writeln!(
        md,
        "\n## Response regression on the design parameters\n\n\
         Each metric on every numeric axis (main effects; OLS for numbers, logistic for \
         yes/no), one observation per distinct run (`regression.parquet`).\n\n\
         | metric | model | term | estimate | CI | p | n | R² | note |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    );
    for r in rows.iter().take(4 * SHOWN) {
        let c = r.coefficient.as_ref();
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | [{}, {}] | {} | {} | {} | {} |",
            r.metric,
            r.model,
            r.term,
            sci(c.map(|c| c.estimate)),
            sci(c.and_then(|c| c.ci_low)),
            sci(c.and_then(|c| c.ci_high)),
            c.and_then(|c| c.p)
                .map_or("–".into(), |p| format!("{p:.2e}")),
            r.n,
            num(r.r_squared),
            r.note
        );
    }
}

/// A stored (SI) value of a metric in its shown unit, or "–".
fn shown(metric: &str, v: Option<f64>) -> String {
    v.map_or("–".into(), |x| present::metric_value(metric, x))
}

/// A value of the design key as a reader writes it ("2.51 MPa"), or "–".
fn on_axis(key: &str, v: Option<f64>) -> String {
    v.map_or("–".into(), |x| {
        let (_, scale, _, unit) = present::axis(key);
        format!("{}{unit}", present::sig(x * scale, 4))
    })
}
