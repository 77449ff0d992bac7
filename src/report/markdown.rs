//! `report.md`: what was run, the tables a reader needs, plain-language findings with their
//! p-values, the Monte-Carlo error against run time, and links to the figures.

use crate::report::Collected;
use crate::report::comparisons;
use crate::report::groups::{Group, label};
use crate::report::summary;
use crate::study::StudyFile;
use std::fmt::Write;

fn num(v: Option<f64>) -> String {
    match v {
        None => "–".into(),
        Some(0.0) => "0".into(),
        Some(x) if x.abs() >= 1e4 || x.abs() < 1e-3 => format!("{x:.3e}"),
        Some(x) => format!("{x:.4}"),
    }
}

fn p(v: Option<f64>) -> String {
    match v {
        None => "–".into(),
        Some(x) if x < 1e-4 => format!("{x:.1e}"),
        Some(x) => format!("{x:.4}"),
    }
}

pub struct ReportInput<'a> {
    pub study: &'a StudyFile,
    pub collected: &'a Collected,
    pub groups: &'a [Group<'a>],
    pub summary: &'a [summary::Row],
    pub comparisons: &'a [comparisons::Row],
    pub statuses: Vec<(String, usize)>,
    pub wall_total: f64,
    pub figures: Vec<(String, String)>,
    pub command: &'a str,
}

pub fn render(r: &ReportInput) -> String {
    let s = r.study;
    let c = r.collected;
    let mut o = String::new();
    let _ = writeln!(o, "# Study `{}`\n", s.name);
    if !s.description.is_empty() {
        let _ = writeln!(o, "{}\n", s.description);
    }
    let _ = writeln!(o, "## What was run\n");
    let _ = writeln!(
        o,
        "- scene `{}`, study file `{}` (SHA-256 `{}`)",
        s.scene,
        s.path.display(),
        s.file_hash
    );
    let _ = writeln!(
        o,
        "- pdstudy {}, command `{}`",
        env!("CARGO_PKG_VERSION"),
        r.command
    );
    let axes: Vec<String> = s
        .grid
        .iter()
        .map(|(k, v)| {
            format!(
                "`{k}` ∈ {{{}}}",
                v.iter()
                    .map(|x| x.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })
        .collect();
    let _ = writeln!(
        o,
        "- grid: {} ({} points) × {} seeds (base seed {}, common random numbers across grid points)",
        if axes.is_empty() {
            "none".into()
        } else {
            axes.join(" × ")
        },
        r.groups.len(),
        s.seeds,
        s.base_seed
    );
    let st: Vec<String> = r.statuses.iter().map(|(k, n)| format!("{n} {k}")).collect();
    let _ = writeln!(
        o,
        "- runs: {} planned, {} stored ({}), {} missing",
        c.planned,
        c.stored,
        st.join(", "),
        c.missing
    );
    // Copies (the seeds of an M = 0 point share one run) cost nothing: count runs done.
    let done = r
        .groups
        .iter()
        .flat_map(|g| g.runs.iter())
        .filter(|x| x.copy_of.is_none())
        .count();
    let per = if done > 0 {
        r.wall_total / done as f64
    } else {
        0.0
    };
    let _ = writeln!(
        o,
        "- compute: {:.1} s of run wall time in all, {done} runs done ({} shared by the seeds of M = 0), {:.2} s per run done",
        r.wall_total,
        c.stored.saturating_sub(done),
        per
    );
    let _ = writeln!(
        o,
        "- confidence level {:.0} % (t-based intervals; Wilson for proportions)\n",
        100.0 * s.output_options.confidence_level
    );

    let _ = writeln!(o, "## Findings\n");
    let trends: Vec<&comparisons::Row> = r
        .comparisons
        .iter()
        .filter(|x| x.comparison == "trend" && x.spearman_rho.is_some())
        .collect();
    if trends.is_empty() {
        let _ = writeln!(
            o,
            "No trend against M could be tested (the study has no `heterogeneity` axis, or too few valid runs).\n"
        );
    }
    for t in &trends {
        let rho = t.spearman_rho.unwrap_or(0.0);
        let sig = t.spearman_p.is_some_and(|q| q < 0.05);
        let verb = match (sig, rho > 0.0) {
            (true, true) => "rises with M",
            (true, false) => "falls with M",
            (false, _) => "shows no significant monotone trend with M",
        };
        let _ = writeln!(
            o,
            "- `{}` {verb} ({}): Spearman ρ = {:.3}, p = {}, n = {}",
            t.metric,
            t.context,
            rho,
            p(t.spearman_p),
            t.n_a
        );
    }
    let sig: Vec<&comparisons::Row> = r
        .comparisons
        .iter()
        .filter(|x| x.comparison == "pair" && x.welch_p_holm.is_some_and(|q| q < 0.05))
        .collect();
    let _ = writeln!(o);
    if sig.is_empty() {
        let _ = writeln!(
            o,
            "No pair of heterogeneity levels differs at Holm-adjusted p < 0.05 (Welch).\n"
        );
    } else {
        let _ = writeln!(
            o,
            "Pairs of heterogeneity levels that differ at Holm-adjusted p < 0.05 (Welch):\n"
        );
        let _ = writeln!(
            o,
            "| metric | context | M_a → M_b | difference (CI) | Welch p (Holm) | paired p (Holm) | Hedges g |"
        );
        let _ = writeln!(o, "| --- | --- | --- | --- | --- | --- | --- |");
        for x in sig {
            let _ = writeln!(
                o,
                "| {} | {} | {} → {} | {} [{}, {}] | {} ({}) | {} ({}) | {} |",
                x.metric,
                x.context,
                num(x.m_a),
                num(x.m_b),
                num(x.diff),
                num(x.diff_ci_low),
                num(x.diff_ci_high),
                p(x.welch_p),
                p(x.welch_p_holm),
                p(x.paired_p),
                p(x.paired_p_holm),
                num(x.hedges_g)
            );
        }
        let _ = writeln!(o);
    }
    let _ = writeln!(
        o,
        "All pairs, tests and effect sizes: `comparisons.parquet`.\n"
    );

    let _ = writeln!(o, "## Summary per metric\n");
    let _ = writeln!(
        o,
        "Mean with its confidence interval, the CI half-width (the Monte-Carlo error), the compute time \
         spent on the grid point and how many seeds in all would halve the half-width. Proportions \
         (`branched`) use the Wilson interval. Everything: `summary.parquet`.\n"
    );
    let mut metrics: Vec<&str> = Vec::new();
    for row in r.summary {
        if !metrics.contains(&row.metric.as_str()) {
            metrics.push(&row.metric);
        }
    }
    for m in metrics {
        let _ = writeln!(o, "### `{m}`\n");
        let _ = writeln!(
            o,
            "| grid point | n valid / n | mean | CI | half-width | median | wall s | seeds to halve |"
        );
        let _ = writeln!(o, "| --- | --- | --- | --- | --- | --- | --- | --- |");
        for row in r.summary.iter().filter(|x| x.metric == m) {
            let g = r
                .groups
                .iter()
                .find(|g| g.point == row.point)
                .map(|g| label(&g.grid))
                .unwrap_or_default();
            let _ = writeln!(
                o,
                "| {g} | {} / {} | {} | [{}, {}] | {} | {} | {:.1} | {} |",
                row.n_valid,
                row.n,
                num(row.mean),
                num(row.ci_low),
                num(row.ci_high),
                num(row.half_width),
                num(row.median),
                row.wall_s,
                row.seeds_to_halve.map_or("–".into(), |x| x.to_string())
            );
        }
        let _ = writeln!(o);
    }
    if !r.figures.is_empty() {
        let _ = writeln!(o, "## Figures\n");
        for (title, path) in &r.figures {
            let _ = writeln!(o, "- [{title}]({path})");
        }
        let _ = writeln!(o);
    }
    o
}
