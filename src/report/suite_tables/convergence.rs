//! The convergence suite's tables, figures and report: one row per series level and quantity,
//! the observed orders and the recommendation per series and quantity.
//! (Longer than 500 lines: rows, orders, recommendation, figures and report text are one pass
//! over the same rows; the chart layers themselves are in `figures::chart`.)

use super::{float, fmt, header};
use crate::figures::chart::{Axis, Chart, Layer, Point, PowerFit, Series, convergence_layers};
use crate::report::ReportError;
use crate::study::suite::{CaseResult, Suite};
use crate::table::{Column, Table};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Values smaller than this in magnitude are zeros in round-off, not references for a
/// relative error (lengths in m, times in s, angles in degrees, energies in J).
const ROUNDOFF: f64 = 1e-12;

/// The confidence level of a convergence suite's intervals: a suite file has no
/// `confidence_level` key (its cases are studies at the default `[output]
/// confidence_level`, 0.95), so its intervals are at that default.
const SUITE_LEVEL: f64 = 0.95;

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
    /// Runs behind `value` (seeds of a random material; 1 otherwise).
    pub n: usize,
    /// CI of `signed_error` at [`SUITE_LEVEL`]: Welch on the level's and the reference's
    /// seeds (a one-sample t when one of them is a single run); None with one run each.
    pub signed_error_ci: Option<(f64, f64)>,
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
    /// Why no order is given, when none is.
    pub note: String,
}

/// One row per series level and quantity; a level of several seeds is their mean.
pub fn convergence_rows<'a>(suite: &Suite, results: &'a [CaseResult]) -> Vec<ConvergenceRow> {
    let mut rows = Vec::new();
    for series in &suite.series {
        let levels: Vec<(usize, &'a CaseResult)> = series
            .levels
            .iter()
            .enumerate()
            .map(|(k, &c)| (k, &results[c]))
            .collect();
        let geometry = |cr: &CaseResult| -> (f64, f64) {
            match &cr.case.planned {
                Ok((_, plan)) => plan
                    .points
                    .first()
                    .and_then(|p| crate::scene::Scales::of(&p.params).ok())
                    .map_or((f64::NAN, f64::NAN), |s| (s.spacing, s.horizon_factor)),
                Err(_) => (f64::NAN, f64::NAN),
            }
        };
        // Each level's distinct `ok` runs (its seeds; one for a deterministic material).
        let runs = |cr: &'a CaseResult| -> Vec<&'a crate::record::RunRecord> {
            cr.records
                .iter()
                .filter(|r| r.is_ok() && r.copy_of.is_none())
                .collect()
        };
        // The finest level: most points, then the largest m; only a level with `ok` runs can
        // be the reference (none: no errors against it, never a silent fallback).
        let finest = levels
            .iter()
            .filter_map(|(k, cr)| {
                runs(cr)
                    .first()
                    .map(|r| (*k, *cr, r.cost.points, geometry(cr).1))
            })
            .max_by(|a, b| a.2.cmp(&b.2).then(a.3.total_cmp(&b.3)))
            .map(|(k, cr, _, _)| (k, cr));
        for q in &series.quantities {
            for (k, cr) in &levels {
                let (spacing, m) = geometry(cr);
                let mine = runs(cr);
                let Some(r) = mine.first().copied().or(cr.records.first()) else {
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
                        n: 0,
                        signed_error_ci: None,
                    });
                    continue;
                };
                let mean =
                    |v: &[f64]| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
                let (value, reference, signed, kind, is_ref, ci, n) = if q == "validation" {
                    let v = float(r, "validation_value");
                    let e = float(r, "validation_error");
                    let reference = match (v, e) {
                        (Some(v), Some(e)) if e > -1.0 => Some(v / (1.0 + e)),
                        _ => None,
                    };
                    (v, reference, e, "relative", false, None, 1)
                } else {
                    let vals: Vec<f64> = mine.iter().filter_map(|r| float(r, q)).collect();
                    let refs: Vec<f64> = finest
                        .map(|(_, fr)| runs(fr).iter().filter_map(|r| float(r, q)).collect())
                        .unwrap_or_default();
                    // A mean below ROUNDOFF in the quantity's unit (SI, or degrees) is a zero
                    // in round-off (the symmetric plate's deflection reads 1e-27°): relative to
                    // it, any level's error would read 1e27.
                    let zero = |x: Option<f64>| x.map(|x| if x.abs() < ROUNDOFF { 0.0 } else { x });
                    let (v, reference) = (zero(mean(&vals)), zero(mean(&refs)));
                    let is_ref = finest.is_some_and(|(fk, _)| fk == *k);
                    let (signed, kind, scale) = match (v, reference) {
                        (Some(v), Some(rf)) if rf != 0.0 => {
                            (Some((v - rf) / rf.abs()), "relative", rf.abs())
                        }
                        (Some(v), Some(rf)) => (Some(v - rf), "absolute", 1.0),
                        _ => (None, "relative", 1.0),
                    };
                    // The error of a mean over seeds has a CI: Welch for two random levels,
                    // one-sample t against a single (deterministic) reference run.
                    let ci = if is_ref {
                        None
                    } else if refs.len() >= 2 && vals.len() >= 2 {
                        let w = crate::stats::welch(&refs, &vals, SUITE_LEVEL);
                        w.ci_low.zip(w.ci_high)
                    } else if vals.len() >= 2 {
                        let t = crate::stats::one_sample_t(
                            &vals,
                            reference.unwrap_or(0.0),
                            SUITE_LEVEL,
                        );
                        t.ci_low.zip(t.ci_high)
                    } else {
                        None
                    };
                    let ci = ci.map(|(a, b)| (a / scale, b / scale));
                    (v, reference, signed, kind, is_ref, ci, vals.len())
                };
                let error = signed.map(f64::abs);
                let wall =
                    mine.iter().map(|r| r.cost.wall_s).sum::<f64>() / mine.len().max(1) as f64;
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
                    wall_s: wall,
                    status: r.status.name().to_string(),
                    value,
                    reference,
                    error,
                    signed_error: signed,
                    error_kind: kind,
                    is_reference: is_ref,
                    n,
                    signed_error_ci: ci,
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
            // An order is a slope of log error: it means something only where the error falls
            // monotonically as the parameter is refined (Δx down, m up). Where the error changes
            // sign or crosses zero between levels (tension at fixed m tends to the patch-test
            // error; a crack metric can cross its reference by accident) no order is defined.
            let mut along: Vec<&&ConvergenceRow> = usable.clone();
            along.sort_by(|a, b| {
                let (xa, xb) = (x(a), x(b));
                if series.refine == "scene.spacing" {
                    xb.total_cmp(&xa)
                } else {
                    xa.total_cmp(&xb)
                }
            });
            let errors: Vec<f64> = along.iter().map(|r| r.error.unwrap_or(0.0)).collect();
            let signs_agree = along
                .windows(2)
                .all(|w| w[0].signed_error.unwrap_or(0.0) * w[1].signed_error.unwrap_or(0.0) > 0.0);
            let monotone = errors.windows(2).all(|w| w[1] < w[0]) && signs_agree;
            let (order, order_wall, note) = if usable.len() < 2 {
                (
                    None,
                    None,
                    "no order: fewer than two levels with an error".to_string(),
                )
            } else if !monotone {
                (
                    None,
                    None,
                    "no order: the error does not fall monotonically, with one sign, as the level is refined"
                        .to_string(),
                )
            } else {
                (
                    slope(
                        &along
                            .iter()
                            .map(|r| (x(r), r.error.unwrap_or(0.0)))
                            .collect::<Vec<_>>(),
                    ),
                    slope(
                        &along
                            .iter()
                            .map(|r| (r.wall_s, r.error.unwrap_or(0.0)))
                            .collect::<Vec<_>>(),
                    ),
                    String::new(),
                )
            };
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
                note,
            });
        }
    }
    out
}

pub(super) fn table(rows: &[ConvergenceRow]) -> Result<Table, ReportError> {
    let mut t = Table::new();
    let s = |f: &dyn Fn(&ConvergenceRow) -> String| {
        Column::Str(rows.iter().map(|r| Some(f(r))).collect())
    };
    let fl = |f: &dyn Fn(&ConvergenceRow) -> Option<f64>| Column::F64(rows.iter().map(f).collect());
    let int = |f: &dyn Fn(&ConvergenceRow) -> u64| {
        Column::I64(rows.iter().map(|r| Some(f(r) as i64)).collect())
    };
    t.push("series", s(&|r| r.series.clone()))?;
    t.push("scene", s(&|r| r.scene.clone()))?;
    t.push("quantity", s(&|r| r.quantity.clone()))?;
    t.push("refine", s(&|r| r.refine.clone()))?;
    t.push("level", int(&|r| r.level as u64))?;
    t.push("spacing", fl(&|r| Some(r.spacing)))?;
    t.push("horizon_factor", fl(&|r| Some(r.horizon_factor)))?;
    t.push("horizon", fl(&|r| Some(r.spacing * r.horizon_factor)))?;
    t.push("points", int(&|r| r.points))?;
    t.push("bonds", int(&|r| r.bonds))?;
    t.push("steps", int(&|r| r.steps))?;
    t.push("wall_s", fl(&|r| Some(r.wall_s)))?;
    t.push("status", s(&|r| r.status.clone()))?;
    t.push("value", fl(&|r| r.value))?;
    t.push("reference", fl(&|r| r.reference))?;
    t.push("error", fl(&|r| r.error))?;
    t.push("signed_error", fl(&|r| r.signed_error))?;
    t.push("error_kind", s(&|r| r.error_kind.to_string()))?;
    t.push(
        "is_reference",
        Column::Bool(rows.iter().map(|r| Some(r.is_reference)).collect()),
    )?;
    t.push("n", int(&|r| r.n as u64))?;
    t.push(
        "signed_error_ci_low",
        fl(&|r| r.signed_error_ci.map(|c| c.0)),
    )?;
    t.push(
        "signed_error_ci_high",
        fl(&|r| r.signed_error_ci.map(|c| c.1)),
    )?;
    Ok(t)
}

pub(super) fn orders_table(rows: &[OrderRow]) -> Result<Table, ReportError> {
    let mut t = Table::new();
    let s =
        |f: &dyn Fn(&OrderRow) -> String| Column::Str(rows.iter().map(|r| Some(f(r))).collect());
    let fl = |f: &dyn Fn(&OrderRow) -> Option<f64>| Column::F64(rows.iter().map(f).collect());
    t.push("series", s(&|r| r.series.clone()))?;
    t.push("quantity", s(&|r| r.quantity.clone()))?;
    t.push("refine", s(&|r| r.refine.clone()))?;
    t.push("order", fl(&|r| r.order))?;
    t.push("order_wall", fl(&|r| r.order_wall))?;
    t.push(
        "fitted_levels",
        Column::I64(rows.iter().map(|r| Some(r.fitted_levels as i64)).collect()),
    )?;
    t.push("target_error", fl(&|r| Some(r.target_error)))?;
    t.push(
        "recommended_level",
        Column::I64(
            rows.iter()
                .map(|r| r.recommended.map(|x| x.0 as i64))
                .collect(),
        ),
    )?;
    t.push("recommended_spacing", fl(&|r| r.recommended.map(|x| x.1)))?;
    t.push(
        "recommended_horizon_factor",
        fl(&|r| r.recommended.map(|x| x.2)),
    )?;
    t.push("recommended_wall_s", fl(&|r| r.recommended.map(|x| x.3)))?;
    t.push("recommended_error", fl(&|r| r.recommended.map(|x| x.4)))?;
    t.push("note", s(&|r| r.note.clone()))?;
    Ok(t)
}

/// Least-squares slope of log error against log x (None with fewer than two usable points).
fn slope(points: &[(f64, f64)]) -> Option<f64> {
    PowerFit::of(points).map(|f| f.slope)
}

/// One line of a convergence figure: its label, its (x, error) points, and whether an order is
/// defined for it (then the fitted power law is drawn and its slope given in the legend).
struct McSeries {
    label: String,
    points: Vec<(f64, f64)>,
    ordered: bool,
}

/// Figures: for the validation series together and for each crack series alone, error against
/// wall time and against the refined parameter (log–log; the fitted slope in the legend only
/// where an order is defined).
pub(super) fn figures(
    folder: &Path,
    suite: &Suite,
    rows: &[ConvergenceRow],
    orders: &[OrderRow],
) -> Result<Vec<PathBuf>, ReportError> {
    let ordered = |series: &str, q: &str| {
        orders
            .iter()
            .any(|o| o.series == series && o.quantity == q && o.note.is_empty())
    };
    let dir = folder.join("figures");
    crate::report::create_dir(&dir)?;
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
            r.spacing * 1e3
        } else {
            r.horizon_factor
        }
    };
    let x_name = |refine: &str| {
        if refine == "scene.spacing" {
            ("dx", "Δx (mm), m = δ/Δx fixed")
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
                    ordered: ordered(&s.name, "validation"),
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
                    label: crate::report::present::metric(q).label.to_string(),
                    points: points(&s.name, q, x),
                    ordered: ordered(&s.name, q),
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
        let mut chart = Chart::new(
            title,
            Axis::log(xl),
            Axis::log("error against the reference (relative)"),
        )
        .subtitled("each series' error relative to its finest level");
        for m in &series {
            if m.ordered {
                chart.layers.extend(convergence_layers(&m.label, &m.points));
            } else {
                chart = chart.with(Layer::Series(Series::line(
                    format!("{} (no order)", m.label),
                    m.points.iter().map(|&(x, y)| Point::plain(x, y)).collect(),
                )));
            }
        }
        chart.note = match (
            series.iter().any(|m| m.ordered),
            series.iter().any(|m| !m.ordered),
        ) {
            (true, true) => "dashed: power-law fit; no order: not monotone".into(),
            (true, false) => "dashed: least-squares power law".into(),
            (false, true) => "no order: error not monotone".into(),
            (false, false) => String::new(),
        };
        chart.write(&path)?;
        written.push(path);
    }
    Ok(written)
}

pub(super) fn report(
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
         An order is fitted only where the error falls monotonically, with one sign, as the level \
         is refined; elsewhere the table says that no order is defined. A level of a random \
         material (M > 0) is the mean over its seeds (n), and its error carries a {:.0} % \
         interval. The recommendation is the cheapest level (by bonds × steps) whose error meets \
         the target and from which every costlier level meets it too.\n",
        100.0 * SUITE_LEVEL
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
            if o.note.is_empty() {
                fmt(o.order)
            } else {
                o.note.clone()
            },
            fmt(o.order_wall),
            o.fitted_levels,
            o.target_error,
            rec
        );
    }
    let _ = writeln!(s, "\n## Levels\n");
    let _ = writeln!(
        s,
        "| series | quantity | level | Δx m | m | points | bonds | steps | wall s per run | status | n | value | reference | error (signed) [{:.0} % CI] |",
        100.0 * SUITE_LEVEL
    );
    let _ = writeln!(
        s,
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    );
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {}{} | {:.3e} | {} | {} | {} | {} | {:.2} | {} | {} | {} | {} | {} |",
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
            r.n,
            fmt(r.value),
            fmt(r.reference),
            if r.is_reference {
                "–".into()
            } else {
                match r.signed_error_ci {
                    Some((a, b)) => format!(
                        "{} [{}, {}]",
                        fmt(r.signed_error),
                        fmt(Some(a)),
                        fmt(Some(b))
                    ),
                    None => fmt(r.signed_error),
                }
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
