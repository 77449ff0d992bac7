//! Tables, figures and report of a suite (SPEC §7, issue 7), from its stored runs only.
//!
//! Convergence: one row per series level and quantity (Δx, m, points, bonds, steps, wall s,
//! value, reference, error) in `convergence.parquet`; per series and quantity the observed
//! order (least-squares slope of log error against log of the refined parameter, and against
//! log wall time) and the recommendation — the cheapest level (bonds × steps) that meets the
//! target (the series' `target_error`, else the suite's), with every costlier level meeting it
//! too — in `orders.parquet`; the log–log figures; `report.md`.
//!
//! Stability: one row per case and seed in `stability.parquet` with its status, Δt/Δt_c,
//! energy error, max displacement, the non-finite flag, and whether the case has the outcome
//! it must have (`verdict`), with the reason.

use crate::figures::study::{McSeries, loglog_error, loglog_slope};
use crate::study::store::{MetricValue, RunRecord};
use crate::study::suite::{CaseResult, Expect, Suite, SuiteKind};
use crate::table::{Column, Table, write_parquet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

fn float(r: &RunRecord, name: &str) -> Option<f64> {
    match r.metric(name)? {
        MetricValue::Float(x) => Some(*x),
        MetricValue::Int(i) => Some(*i as f64),
        MetricValue::Bool(_) => None,
    }
}

fn flag(r: &RunRecord, name: &str) -> Option<bool> {
    match r.metric(name)? {
        MetricValue::Bool(b) => Some(*b),
        _ => None,
    }
}

/// Table metadata, as the study tables carry it.
fn metadata(suite: &Suite, command: &str) -> Vec<(String, String)> {
    crate::study::collect::table_metadata(
        [
            ("suite", suite.name.as_str().into()),
            ("suite_file_sha256", suite.file_hash.as_str().into()),
        ],
        command,
    )
}

/// The head of a suite's report: title, description, provenance, compute, one more line.
fn header(s: &mut String, kind: &str, suite: &Suite, command: &str, wall: f64, last: &str) {
    let _ = writeln!(s, "# {kind} suite `{}`\n", suite.name);
    if !suite.description.is_empty() {
        let _ = writeln!(s, "{}\n", suite.description);
    }
    let _ = writeln!(
        s,
        "- suite file: `{}` (sha256 {})\n- command: `{command}`\n- pdstudy {} ({})\n- compute: {wall:.1} s of run wall time in all\n- {last}\n",
        suite.path.display(),
        &suite.file_hash[..suite.file_hash.len().min(12)],
        env!("CARGO_PKG_VERSION"),
        env!("PDSTUDY_GIT_COMMIT"),
    );
}

fn fmt(x: Option<f64>) -> String {
    match x {
        Some(v) if v.is_finite() => {
            if v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e5) {
                format!("{v:.3e}")
            } else {
                format!("{v:.4}")
            }
        }
        _ => "–".into(),
    }
}

// ---------------------------------------------------------------------------------------
// Convergence

/// One level of one series for one quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvergenceRow {
    pub series: String,
    pub scene: String,
    pub quantity: String,
    pub refine: String,
    pub level: usize,
    pub spacing: f64,
    pub horizon_factor: f64,
    pub points: u64,
    pub bonds: u64,
    pub steps: u64,
    pub wall_s: f64,
    pub status: String,
    pub value: Option<f64>,
    pub reference: Option<f64>,
    /// |value − reference| / |reference| (relative) or |value − reference| (absolute, when the
    /// reference is 0); for `validation` |measured/expected − 1|.
    pub error: Option<f64>,
    /// The same with its sign: (value − reference)/|reference| (or unscaled), measured/expected − 1.
    pub signed_error: Option<f64>,
    pub error_kind: &'static str,
    /// The finest level of a quantity measured against the finest level.
    pub is_reference: bool,
}

/// Fitted orders and the recommendation of one series and quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderRow {
    pub series: String,
    pub quantity: String,
    pub refine: String,
    /// Slope of log error against log of the refined parameter (Δx or m).
    pub order: Option<f64>,
    /// Slope of log error against log wall time.
    pub order_wall: Option<f64>,
    pub fitted_levels: usize,
    pub target_error: f64,
    /// The cheapest level meeting the target: (level, Δx, m, wall s, error).
    pub recommended: Option<(usize, f64, f64, f64, f64)>,
}

pub fn convergence_rows(suite: &Suite, results: &[CaseResult]) -> Vec<ConvergenceRow> {
    let mut rows = Vec::new();
    for series in &suite.series {
        let levels: Vec<(usize, &CaseResult)> = series
            .levels
            .iter()
            .enumerate()
            .map(|(k, &c)| (k, &results[c]))
            .collect();
        let geometry = |cr: &CaseResult| -> (f64, f64) {
            match &cr.case.planned {
                Ok((_, plan)) => plan.runs.first().map_or((f64::NAN, f64::NAN), |r| {
                    (
                        crate::scene::run::setup::spacing(&r.params),
                        r.params.f64("scene.horizon_factor"),
                    )
                }),
                Err(_) => (f64::NAN, f64::NAN),
            }
        };
        // The finest level: most points, then the largest m; only a run that ended `ok` can
        // be the reference (none: no errors against it, never a silent fallback).
        let finest = levels
            .iter()
            .filter_map(|(k, cr)| cr.records.first().map(|r| (*k, r, geometry(cr).1)))
            .filter(|(_, r, _)| r.status == "ok")
            .max_by(|a, b| {
                a.1.cost
                    .points
                    .cmp(&b.1.cost.points)
                    .then(a.2.total_cmp(&b.2))
            })
            .map(|(k, r, _)| (k, r));
        for q in &series.quantities {
            for (k, cr) in &levels {
                let (spacing, m) = geometry(cr);
                let Some(r) = cr.records.first() else {
                    rows.push(ConvergenceRow {
                        series: series.name.clone(),
                        scene: series.scene.clone(),
                        quantity: q.clone(),
                        refine: series.refine.clone(),
                        level: *k,
                        spacing,
                        horizon_factor: m,
                        points: 0,
                        bonds: 0,
                        steps: 0,
                        wall_s: 0.0,
                        status: "missing".into(),
                        value: None,
                        reference: None,
                        error: None,
                        signed_error: None,
                        error_kind: "relative",
                        is_reference: false,
                    });
                    continue;
                };
                let (value, reference, signed, kind, is_ref) = if q == "validation" {
                    let v = float(r, "validation_value");
                    let e = float(r, "validation_error");
                    let reference = match (v, e) {
                        (Some(v), Some(e)) if e > -1.0 => Some(v / (1.0 + e)),
                        _ => None,
                    };
                    (v, reference, e, "relative", false)
                } else {
                    let v = float(r, q);
                    let reference = finest.and_then(|(_, fr)| float(fr, q));
                    let is_ref = finest.is_some_and(|(fk, _)| fk == *k);
                    let (signed, kind) = match (v, reference) {
                        (Some(v), Some(rf)) if rf != 0.0 => (Some((v - rf) / rf.abs()), "relative"),
                        (Some(v), Some(rf)) => (Some(v - rf), "absolute"),
                        _ => (None, "relative"),
                    };
                    (v, reference, signed, kind, is_ref)
                };
                let error = signed.map(f64::abs);
                rows.push(ConvergenceRow {
                    series: series.name.clone(),
                    scene: series.scene.clone(),
                    quantity: q.clone(),
                    refine: series.refine.clone(),
                    level: *k,
                    spacing,
                    horizon_factor: m,
                    points: r.cost.points,
                    bonds: r.cost.bonds,
                    steps: r.cost.steps,
                    wall_s: r.cost.wall_s,
                    status: r.status.clone(),
                    value,
                    reference,
                    error,
                    signed_error: signed,
                    error_kind: kind,
                    is_reference: is_ref,
                });
            }
        }
    }
    rows
}

pub fn order_rows(suite: &Suite, rows: &[ConvergenceRow]) -> Vec<OrderRow> {
    let mut out = Vec::new();
    for series in &suite.series {
        for q in &series.quantities {
            let mine: Vec<&ConvergenceRow> = rows
                .iter()
                .filter(|r| r.series == series.name && r.quantity == *q && r.status == "ok")
                .collect();
            let usable: Vec<&&ConvergenceRow> = mine
                .iter()
                .filter(|r| !r.is_reference && r.error.is_some_and(|e| e > 0.0))
                .collect();
            let x = |r: &ConvergenceRow| {
                if series.refine == "scene.spacing" {
                    r.spacing
                } else {
                    r.horizon_factor
                }
            };
            let order = loglog_slope(
                &usable
                    .iter()
                    .map(|r| (x(r), r.error.unwrap_or(0.0)))
                    .collect::<Vec<_>>(),
            );
            let order_wall = loglog_slope(
                &usable
                    .iter()
                    .map(|r| (r.wall_s, r.error.unwrap_or(0.0)))
                    .collect::<Vec<_>>(),
            );
            // The cheapest level (by work, bonds × steps: deterministic, unlike wall time on a
            // shared machine) that meets the target and from which every costlier level meets
            // it too: an error that dips below the target once, e.g. where it changes sign, is
            // not a setting to trust.
            let work = |r: &ConvergenceRow| r.bonds as f64 * r.steps as f64;
            let measured: Vec<&&ConvergenceRow> = mine.iter().filter(|r| !r.is_reference).collect();
            let meets = |r: &ConvergenceRow| r.error.is_some_and(|e| e <= series.target_error);
            let recommended = measured
                .iter()
                .filter(|r| meets(r))
                .filter(|r| {
                    measured
                        .iter()
                        .filter(|o| work(o) > work(r))
                        .all(|o| meets(o))
                })
                .min_by(|a, b| work(a).total_cmp(&work(b)))
                .map(|r| {
                    (
                        r.level,
                        r.spacing,
                        r.horizon_factor,
                        r.wall_s,
                        r.error.unwrap_or(0.0),
                    )
                });
            out.push(OrderRow {
                series: series.name.clone(),
                quantity: q.clone(),
                refine: series.refine.clone(),
                order,
                order_wall,
                fitted_levels: usable.len(),
                target_error: series.target_error,
                recommended,
            });
        }
    }
    out
}

fn convergence_table(rows: &[ConvergenceRow]) -> Result<Table, String> {
    let mut t = Table::new();
    let e = |e: crate::table::TableError| e.to_string();
    let s = |f: &dyn Fn(&ConvergenceRow) -> String| {
        Column::Str(rows.iter().map(|r| Some(f(r))).collect())
    };
    let fl = |f: &dyn Fn(&ConvergenceRow) -> Option<f64>| Column::F64(rows.iter().map(f).collect());
    let int = |f: &dyn Fn(&ConvergenceRow) -> u64| {
        Column::I64(rows.iter().map(|r| Some(f(r) as i64)).collect())
    };
    t.push("series", s(&|r| r.series.clone())).map_err(e)?;
    t.push("scene", s(&|r| r.scene.clone())).map_err(e)?;
    t.push("quantity", s(&|r| r.quantity.clone())).map_err(e)?;
    t.push("refine", s(&|r| r.refine.clone())).map_err(e)?;
    t.push("level", int(&|r| r.level as u64)).map_err(e)?;
    t.push("spacing", fl(&|r| Some(r.spacing))).map_err(e)?;
    t.push("horizon_factor", fl(&|r| Some(r.horizon_factor)))
        .map_err(e)?;
    t.push("horizon", fl(&|r| Some(r.spacing * r.horizon_factor)))
        .map_err(e)?;
    t.push("points", int(&|r| r.points)).map_err(e)?;
    t.push("bonds", int(&|r| r.bonds)).map_err(e)?;
    t.push("steps", int(&|r| r.steps)).map_err(e)?;
    t.push("wall_s", fl(&|r| Some(r.wall_s))).map_err(e)?;
    t.push("status", s(&|r| r.status.clone())).map_err(e)?;
    t.push("value", fl(&|r| r.value)).map_err(e)?;
    t.push("reference", fl(&|r| r.reference)).map_err(e)?;
    t.push("error", fl(&|r| r.error)).map_err(e)?;
    t.push("signed_error", fl(&|r| r.signed_error)).map_err(e)?;
    t.push("error_kind", s(&|r| r.error_kind.to_string()))
        .map_err(e)?;
    t.push(
        "is_reference",
        Column::Bool(rows.iter().map(|r| Some(r.is_reference)).collect()),
    )
    .map_err(e)?;
    Ok(t)
}

fn orders_table(rows: &[OrderRow]) -> Result<Table, String> {
    let mut t = Table::new();
    let e = |e: crate::table::TableError| e.to_string();
    let s =
        |f: &dyn Fn(&OrderRow) -> String| Column::Str(rows.iter().map(|r| Some(f(r))).collect());
    let fl = |f: &dyn Fn(&OrderRow) -> Option<f64>| Column::F64(rows.iter().map(f).collect());
    t.push("series", s(&|r| r.series.clone())).map_err(e)?;
    t.push("quantity", s(&|r| r.quantity.clone())).map_err(e)?;
    t.push("refine", s(&|r| r.refine.clone())).map_err(e)?;
    t.push("order", fl(&|r| r.order)).map_err(e)?;
    t.push("order_wall", fl(&|r| r.order_wall)).map_err(e)?;
    t.push(
        "fitted_levels",
        Column::I64(rows.iter().map(|r| Some(r.fitted_levels as i64)).collect()),
    )
    .map_err(e)?;
    t.push("target_error", fl(&|r| Some(r.target_error)))
        .map_err(e)?;
    t.push(
        "recommended_level",
        Column::I64(
            rows.iter()
                .map(|r| r.recommended.map(|x| x.0 as i64))
                .collect(),
        ),
    )
    .map_err(e)?;
    t.push("recommended_spacing", fl(&|r| r.recommended.map(|x| x.1)))
        .map_err(e)?;
    t.push(
        "recommended_horizon_factor",
        fl(&|r| r.recommended.map(|x| x.2)),
    )
    .map_err(e)?;
    t.push("recommended_wall_s", fl(&|r| r.recommended.map(|x| x.3)))
        .map_err(e)?;
    t.push("recommended_error", fl(&|r| r.recommended.map(|x| x.4)))
        .map_err(e)?;
    Ok(t)
}

/// Figures: for the validation series together and for each crack series alone, error against
/// wall time and against the refined parameter (log–log, fitted slopes in the legend).
fn convergence_figures(
    folder: &Path,
    suite: &Suite,
    rows: &[ConvergenceRow],
) -> Result<Vec<PathBuf>, String> {
    let dir = folder.join("figures");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut written = Vec::new();
    let points = |s: &str, q: &str, x: &dyn Fn(&ConvergenceRow) -> f64| -> Vec<(f64, f64)> {
        rows.iter()
            .filter(|r| r.series == s && r.quantity == q && !r.is_reference && r.status == "ok")
            .filter_map(|r| r.error.map(|e| (x(r), e)))
            .collect()
    };
    let wall = |r: &ConvergenceRow| r.wall_s;
    let refined = |r: &ConvergenceRow| {
        if r.refine == "scene.spacing" {
            r.spacing
        } else {
            r.horizon_factor
        }
    };
    let x_name = |refine: &str| {
        if refine == "scene.spacing" {
            ("dx", "Δx (m), m fixed")
        } else {
            ("m", "m = δ/Δx, δ fixed")
        }
    };
    // (file stem, title, x label, series)
    let mut figs: Vec<(String, String, String, Vec<McSeries>)> = Vec::new();
    let validation: Vec<_> = suite
        .series
        .iter()
        .filter(|s| s.quantities.iter().any(|q| q == "validation"))
        .collect();
    if !validation.is_empty() {
        let mk = |x: &dyn Fn(&ConvergenceRow) -> f64, only: Option<&str>| -> Vec<McSeries> {
            validation
                .iter()
                .filter(|s| only.is_none_or(|o| s.refine == o))
                .map(|s| McSeries {
                    label: s.name.clone(),
                    points: points(&s.name, "validation", x),
                })
                .filter(|m| !m.points.is_empty())
                .collect()
        };
        figs.push((
            "error_vs_wall_validation".into(),
            "Validation error against run time".into(),
            "wall time per run (s)".into(),
            mk(&wall, None),
        ));
        for refine in ["scene.spacing", "scene.horizon_factor"] {
            let (stem, xl) = x_name(refine);
            figs.push((
                format!("error_vs_{stem}_validation"),
                "Validation error against the refined parameter".into(),
                xl.into(),
                mk(&refined, Some(refine)),
            ));
        }
    }
    for s in &suite.series {
        let metrics: Vec<&String> = s.quantities.iter().filter(|q| *q != "validation").collect();
        if metrics.is_empty() {
            continue;
        }
        let mk = |x: &dyn Fn(&ConvergenceRow) -> f64| -> Vec<McSeries> {
            metrics
                .iter()
                .map(|q| McSeries {
                    label: q.to_string(),
                    points: points(&s.name, q, x),
                })
                .filter(|m| !m.points.is_empty())
                .collect()
        };
        figs.push((
            format!("error_vs_wall_{}", s.name),
            format!("{}: error against the finest level, vs run time", s.name),
            "wall time per run (s)".into(),
            mk(&wall),
        ));
        let (stem, xl) = x_name(&s.refine);
        figs.push((
            format!("error_vs_{stem}_{}", s.name),
            format!("{}: error against the finest level", s.name),
            xl.into(),
            mk(&refined),
        ));
    }
    for (name, title, xl, series) in figs {
        if series.is_empty() {
            continue;
        }
        let path = dir.join(format!("{name}.png"));
        loglog_error(&series, &title, &xl, "error", &path).map_err(|e| e.to_string())?;
        written.push(path);
    }
    Ok(written)
}

fn convergence_report(
    suite: &Suite,
    rows: &[ConvergenceRow],
    orders: &[OrderRow],
    figures: &[PathBuf],
    folder: &Path,
    command: &str,
) -> String {
    let mut s = String::new();
    let wall: f64 = {
        let mut seen = std::collections::HashSet::new();
        rows.iter()
            .filter(|r| seen.insert((r.series.clone(), r.level)))
            .map(|r| r.wall_s)
            .sum()
    };
    header(
        &mut s,
        "Convergence",
        suite,
        command,
        wall,
        &format!(
            "target error of the recommendation: {} unless a series sets its own",
            suite.target_error
        ),
    );
    let _ = writeln!(
        s,
        "How to read it: `error` is |measured/analytic − 1| for `validation` (the scene's analytic \
         answer) and |value − finest|/|finest| for a crack metric, measured against the finest level \
         of its series (which is the reference and has no error of its own). `order` is the \
         least-squares slope of log error against log Δx (error ∝ Δx^order) or against log m; \
         `order vs wall` the slope against log wall time (how fast the error falls per unit of compute). \
         The recommendation is the cheapest level (by bonds × steps) whose error meets the \
         target and from which every costlier level meets it too.\n"
    );
    let _ = writeln!(s, "## Orders and recommendations\n");
    let _ = writeln!(
        s,
        "| series | quantity | refined | order | order vs wall | levels fitted | target | recommended (cheapest level from which on the target holds) |"
    );
    let _ = writeln!(s, "| --- | --- | --- | --- | --- | --- | --- | --- |");
    for o in orders {
        let rec = match o.recommended {
            Some((k, dx, m, w, e)) => {
                format!("level {k}: Δx = {dx:.3e} m, m = {m}, {w:.2} s, error {e:.2e}")
            }
            None => "none of the levels (refine further)".into(),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            o.series,
            o.quantity,
            o.refine,
            fmt(o.order),
            fmt(o.order_wall),
            o.fitted_levels,
            o.target_error,
            rec
        );
    }
    let _ = writeln!(s, "\n## Levels\n");
    let _ = writeln!(
        s,
        "| series | quantity | level | Δx m | m | points | bonds | steps | wall s | status | value | reference | error (signed) |"
    );
    let _ = writeln!(
        s,
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    );
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {}{} | {:.3e} | {} | {} | {} | {} | {:.2} | {} | {} | {} | {} |",
            r.series,
            r.quantity,
            r.level,
            if r.is_reference { " (reference)" } else { "" },
            r.spacing,
            r.horizon_factor,
            r.points,
            r.bonds,
            r.steps,
            r.wall_s,
            r.status,
            fmt(r.value),
            fmt(r.reference),
            if r.is_reference {
                "–".into()
            } else {
                fmt(r.signed_error)
            },
        );
    }
    for sr in &suite.series {
        if !sr.about.is_empty() {
            let _ = writeln!(s, "\n- `{}`: {}", sr.name, sr.about);
        }
    }
    let _ = writeln!(s, "\n## Figures\n");
    for f in figures {
        let rel = f.strip_prefix(folder).unwrap_or(f);
        let _ = writeln!(s, "- `{}`", rel.display());
    }
    let _ = writeln!(
        s,
        "\nTables: `convergence.parquet` (the levels above), `orders.parquet` (orders and recommendations)."
    );
    s
}

// ---------------------------------------------------------------------------------------
// Stability

#[derive(Debug, Clone, PartialEq)]
pub struct StabilityRow {
    pub case: String,
    pub scene: String,
    pub about: String,
    pub expect: &'static str,
    pub seed_index: Option<u64>,
    pub status: String,
    pub stop_reason: String,
    pub message: Option<String>,
    pub steps: Option<u64>,
    pub increments: Option<u64>,
    pub dt: Option<f64>,
    pub dt_critical: Option<f64>,
    pub wall_s: Option<f64>,
    pub energy_error: Option<f64>,
    pub max_displacement: Option<f64>,
    pub non_finite: Option<bool>,
    pub final_damage: Option<f64>,
    pub pass: bool,
    pub why: String,
}

impl StabilityRow {
    /// The row of a case that has no run to show: refused before running, or not run yet.
    fn not_run(
        c: &crate::study::suite::Case,
        seed_index: Option<u64>,
        status: &str,
        stop_reason: &str,
        message: Option<String>,
        pass: bool,
        why: &str,
    ) -> StabilityRow {
        StabilityRow {
            case: c.name.clone(),
            scene: c.scene.clone(),
            about: c.about.clone(),
            expect: c.expect.unwrap_or(Expect::Stable).name(),
            seed_index,
            status: status.into(),
            stop_reason: stop_reason.into(),
            message,
            steps: None,
            increments: None,
            dt: None,
            dt_critical: None,
            wall_s: None,
            energy_error: None,
            max_displacement: None,
            non_finite: None,
            final_damage: None,
            pass,
            why: why.into(),
        }
    }
}

pub fn stability_rows(suite: &Suite, results: &[CaseResult]) -> Vec<StabilityRow> {
    let mut rows = Vec::new();
    for cr in results {
        let c = cr.case;
        let expect = c.expect.unwrap_or(Expect::Stable);
        if let Err(e) = &c.planned {
            let (pass, why) = if expect == Expect::Refused {
                (true, "refused, as required")
            } else {
                (false, "refused, but it should have run")
            };
            rows.push(StabilityRow::not_run(
                c,
                None,
                "refused",
                "refused before running",
                Some(format!("{}: {}", e.key, e.reason)),
                pass,
                why,
            ));
            continue;
        }
        let planned_runs = c.planned.as_ref().map_or(0, |(_, p)| p.runs.len());
        for seed in cr.records.len()..planned_runs {
            rows.push(StabilityRow::not_run(
                c,
                Some(seed as u64),
                "missing",
                "not run yet",
                None,
                false,
                "no stored run (run the suite, then collect)",
            ));
        }
        for r in &cr.records {
            let non_finite = flag(r, "non_finite");
            let energy = float(r, "energy_error");
            let ok = r.status == "ok";
            let (pass, why) = match expect {
                Expect::Stable => (
                    ok && non_finite == Some(false),
                    if ok {
                        format!("ok, ended by: {}", r.stop_reason)
                    } else {
                        format!(
                            "status {} ({})",
                            r.status,
                            r.message.clone().unwrap_or_default()
                        )
                    },
                ),
                Expect::Conserves => {
                    let within = energy.is_some_and(|e| e <= suite.energy_tolerance);
                    (
                        ok && within && non_finite == Some(false),
                        format!(
                            "energy error {} against the bound {}",
                            fmt(energy),
                            suite.energy_tolerance
                        ),
                    )
                }
                Expect::Unstable => {
                    let caught = r.status == "unstable" && r.cost.steps <= suite.unstable_within;
                    (
                        caught,
                        if r.status == "unstable" {
                            format!(
                                "marked unstable at step {} (required within {})",
                                r.cost.steps, suite.unstable_within
                            )
                        } else {
                            format!("status {}, not marked unstable", r.status)
                        },
                    )
                }
                Expect::Refused => (
                    false,
                    format!("ran (status {}) although it should be refused", r.status),
                ),
            };
            rows.push(StabilityRow {
                case: c.name.clone(),
                scene: c.scene.clone(),
                about: c.about.clone(),
                expect: expect.name(),
                seed_index: Some(r.seed_index),
                status: r.status.clone(),
                stop_reason: r.stop_reason.clone(),
                message: r.message.clone(),
                steps: Some(r.cost.steps),
                increments: Some(r.cost.increments),
                dt: Some(r.cost.dt),
                dt_critical: Some(r.cost.dt_critical),
                wall_s: Some(r.cost.wall_s),
                energy_error: energy,
                max_displacement: float(r, "max_displacement"),
                non_finite,
                final_damage: float(r, "final_damage"),
                pass,
                why,
            });
        }
    }
    rows
}

fn stability_table(rows: &[StabilityRow]) -> Result<Table, String> {
    let mut t = Table::new();
    let e = |e: crate::table::TableError| e.to_string();
    let s = |f: &dyn Fn(&StabilityRow) -> Option<String>| Column::Str(rows.iter().map(f).collect());
    let fl = |f: &dyn Fn(&StabilityRow) -> Option<f64>| Column::F64(rows.iter().map(f).collect());
    let int = |f: &dyn Fn(&StabilityRow) -> Option<u64>| {
        Column::I64(rows.iter().map(|r| f(r).map(|x| x as i64)).collect())
    };
    t.push("case", s(&|r| Some(r.case.clone()))).map_err(e)?;
    t.push("scene", s(&|r| Some(r.scene.clone()))).map_err(e)?;
    t.push("about", s(&|r| Some(r.about.clone()))).map_err(e)?;
    t.push("expect", s(&|r| Some(r.expect.to_string())))
        .map_err(e)?;
    t.push("seed_index", int(&|r| r.seed_index)).map_err(e)?;
    t.push("status", s(&|r| Some(r.status.clone())))
        .map_err(e)?;
    t.push("stop_reason", s(&|r| Some(r.stop_reason.clone())))
        .map_err(e)?;
    t.push("message", s(&|r| r.message.clone())).map_err(e)?;
    t.push("steps", int(&|r| r.steps)).map_err(e)?;
    t.push("increments", int(&|r| r.increments)).map_err(e)?;
    t.push("dt", fl(&|r| r.dt)).map_err(e)?;
    t.push("dt_critical", fl(&|r| r.dt_critical)).map_err(e)?;
    t.push(
        "dt_ratio",
        fl(&|r| match (r.dt, r.dt_critical) {
            (Some(a), Some(b)) if b > 0.0 => Some(a / b),
            _ => None,
        }),
    )
    .map_err(e)?;
    t.push("wall_s", fl(&|r| r.wall_s)).map_err(e)?;
    t.push("energy_error", fl(&|r| r.energy_error)).map_err(e)?;
    t.push("max_displacement", fl(&|r| r.max_displacement))
        .map_err(e)?;
    t.push(
        "non_finite",
        Column::Bool(rows.iter().map(|r| r.non_finite).collect()),
    )
    .map_err(e)?;
    t.push("final_damage", fl(&|r| r.final_damage)).map_err(e)?;
    t.push(
        "verdict",
        s(&|r| Some(if r.pass { "pass" } else { "fail" }.to_string())),
    )
    .map_err(e)?;
    t.push("why", s(&|r| Some(r.why.clone()))).map_err(e)?;
    Ok(t)
}

fn stability_report(suite: &Suite, rows: &[StabilityRow], command: &str) -> String {
    let mut s = String::new();
    let wall: f64 = rows.iter().filter_map(|r| r.wall_s).sum();
    let passed = rows.iter().filter(|r| r.pass).count();
    header(
        &mut s,
        "Stability",
        suite,
        command,
        wall,
        &format!(
            "**{passed} of {} rows have the outcome their case requires**",
            rows.len()
        ),
    );
    let _ = writeln!(
        s,
        "How to read it: `expect` is the outcome a case must have — `stable` (status ok, ended at \
         its end time or by a physical stop, every value finite), `refused` (rejected before \
         running), `unstable` (marked unstable within {} steps), `conserves` (ok and the energy \
         balance error within {}). Δt/Δt_c is against the Silling–Askari bound; the sharp Verlet \
         limit of these lattices is 1.5–1.7 Δt_c, so Δt = 1.1 Δt_c opted in is stable and 2 Δt_c is \
         not. `max |u|` and `non-finite` show that no NaN or infinity reached the tables: \
         non-finite values are stored as null and flagged.\n",
        suite.unstable_within, suite.energy_tolerance
    );
    let _ = writeln!(
        s,
        "| case | scene | expect | status | stop | steps | Δt/Δt_c | energy error | max \\|u\\| m | non-finite | verdict | why |"
    );
    let _ = writeln!(
        s,
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    );
    for r in rows {
        let ratio = match (r.dt, r.dt_critical) {
            (Some(a), Some(b)) if b > 0.0 => Some(a / b),
            _ => None,
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | **{}** | {} |",
            r.case,
            r.scene,
            r.expect,
            r.status,
            r.stop_reason,
            r.steps.map_or("–".into(), |x| x.to_string()),
            fmt(ratio),
            fmt(r.energy_error),
            fmt(r.max_displacement),
            r.non_finite.map_or("–".into(), |b| b.to_string()),
            if r.pass { "pass" } else { "fail" },
            r.why.replace('|', "\\|"),
        );
    }
    let _ = writeln!(s, "\nCases:\n");
    for r in rows.iter().filter(|r| r.seed_index.unwrap_or(0) == 0) {
        let msg = r
            .message
            .as_deref()
            .map(|m| format!(" Message: {m}"))
            .unwrap_or_default();
        let _ = writeln!(s, "- `{}`: {}.{}", r.case, r.about, msg.replace('|', "\\|"));
    }
    let _ = writeln!(s, "\nTable: `stability.parquet`.");
    s
}

// ---------------------------------------------------------------------------------------

/// What [`write`] produced.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    pub tables: Vec<PathBuf>,
    pub report: PathBuf,
    /// Stability: rows without the required outcome; convergence: 0.
    pub failed_checks: usize,
    pub rows: usize,
}

/// Writes the suite's tables, figures and report into its output folder.
pub fn write(suite: &Suite, results: &[CaseResult], command: &str) -> Result<Written, String> {
    let folder = &suite.output;
    std::fs::create_dir_all(folder).map_err(|e| format!("{}: {e}", folder.display()))?;
    let meta = metadata(suite, command);
    let put = |t: &Table, name: &str| -> Result<PathBuf, String> {
        let p = folder.join(name);
        write_parquet(t, &meta, &p).map_err(|e| e.to_string())?;
        Ok(p)
    };
    let (tables, text, failed, n) = match suite.kind {
        SuiteKind::Convergence => {
            let rows = convergence_rows(suite, results);
            let orders = order_rows(suite, &rows);
            let a = put(&convergence_table(&rows)?, "convergence.parquet")?;
            let b = put(&orders_table(&orders)?, "orders.parquet")?;
            let figs = convergence_figures(folder, suite, &rows)?;
            let text = convergence_report(suite, &rows, &orders, &figs, folder, command);
            (vec![a, b], text, 0, rows.len())
        }
        SuiteKind::Stability => {
            let rows = stability_rows(suite, results);
            let a = put(&stability_table(&rows)?, "stability.parquet")?;
            let failed = rows.iter().filter(|r| !r.pass).count();
            (
                vec![a],
                stability_report(suite, &rows, command),
                failed,
                rows.len(),
            )
        }
    };
    let report = folder.join("report.md");
    crate::cli::scene::write_atomic(&report, text.as_bytes()).map_err(|e| e.to_string())?;
    Ok(Written {
        tables,
        report,
        failed_checks: failed,
        rows: n,
    })
}
