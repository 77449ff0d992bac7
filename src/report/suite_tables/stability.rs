//! The stability suite's table and report: one row per case and seed with its status, Δt/Δt_c,
//! energy error, max displacement, the non-finite flag, and whether the case has the outcome
//! it must have.

use super::{flag, float, fmt, header};
use crate::report::ReportError;
use crate::scene::Status;
use crate::study::suite::{CaseResult, Expect, Suite};
use crate::table::{Column, Table};
use std::fmt::Write as _;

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
            let ok = r.is_ok();
            let (pass, why) = match expect {
                Expect::Stable => (
                    ok && non_finite == Some(false),
                    if ok {
                        format!("ok, ended by: {}", r.stop_reason)
                    } else {
                        format!(
                            "status {} ({})",
                            r.status.name(),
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
                    let caught =
                        r.status == Status::Unstable && r.cost.steps <= suite.unstable_within;
                    (
                        caught,
                        if r.status == Status::Unstable {
                            format!(
                                "marked unstable at step {} (required within {})",
                                r.cost.steps, suite.unstable_within
                            )
                        } else {
                            format!("status {}, not marked unstable", r.status.name())
                        },
                    )
                }
                Expect::Refused => (
                    false,
                    format!(
                        "ran (status {}) although it should be refused",
                        r.status.name()
                    ),
                ),
            };
            rows.push(StabilityRow {
                case: c.name.clone(),
                scene: c.scene.clone(),
                about: c.about.clone(),
                expect: expect.name(),
                seed_index: Some(r.seed_index),
                status: r.status.name().to_string(),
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

pub(super) fn table(rows: &[StabilityRow]) -> Result<Table, ReportError> {
    let mut t = Table::new();
    let s = |f: &dyn Fn(&StabilityRow) -> Option<String>| Column::Str(rows.iter().map(f).collect());
    let fl = |f: &dyn Fn(&StabilityRow) -> Option<f64>| Column::F64(rows.iter().map(f).collect());
    let int = |f: &dyn Fn(&StabilityRow) -> Option<u64>| {
        Column::I64(rows.iter().map(|r| f(r).map(|x| x as i64)).collect())
    };
    t.push("case", s(&|r| Some(r.case.clone())))?;
    t.push("scene", s(&|r| Some(r.scene.clone())))?;
    t.push("about", s(&|r| Some(r.about.clone())))?;
    t.push("expect", s(&|r| Some(r.expect.to_string())))?;
    t.push("seed_index", int(&|r| r.seed_index))?;
    t.push("status", s(&|r| Some(r.status.clone())))?;
    t.push("stop_reason", s(&|r| Some(r.stop_reason.clone())))?;
    t.push("message", s(&|r| r.message.clone()))?;
    t.push("steps", int(&|r| r.steps))?;
    t.push("increments", int(&|r| r.increments))?;
    t.push("dt", fl(&|r| r.dt))?;
    t.push("dt_critical", fl(&|r| r.dt_critical))?;
    t.push(
        "dt_ratio",
        fl(&|r| match (r.dt, r.dt_critical) {
            (Some(a), Some(b)) if b > 0.0 => Some(a / b),
            _ => None,
        }),
    )?;
    t.push("wall_s", fl(&|r| r.wall_s))?;
    t.push("energy_error", fl(&|r| r.energy_error))?;
    t.push("max_displacement", fl(&|r| r.max_displacement))?;
    t.push(
        "non_finite",
        Column::Bool(rows.iter().map(|r| r.non_finite).collect()),
    )?;
    t.push("final_damage", fl(&|r| r.final_damage))?;
    t.push(
        "verdict",
        s(&|r| Some(if r.pass { "pass" } else { "fail" }.to_string())),
    )?;
    t.push("why", s(&|r| Some(r.why.clone())))?;
    Ok(t)
}

pub(super) fn report(suite: &Suite, rows: &[StabilityRow], command: &str) -> String {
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
