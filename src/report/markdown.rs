//! `report.md`: what was run, the tables a reader needs, plain-language findings with their
//! p-values, the Monte-Carlo error against run time, and links to the figures.

use crate::common::Value;
use crate::record::{self, MetricClass};
use crate::report::Collected;
use crate::report::comparisons::{self, Pair, Trend};
use crate::report::groups::Group;
use crate::report::present::{self, grid_label, number};
use crate::report::summary;
use crate::study::{DesignKind, StudyFile};
use std::collections::HashMap;
use std::fmt::Write;

fn num(v: Option<f64>) -> String {
    match v {
        None => "–".into(),
        Some(0.0) => "0".into(),
        Some(x) if x.abs() >= 1e4 || x.abs() < 1e-3 => format!("{x:.3e}"),
        Some(x) => format!("{x:.4}"),
    }
}

/// Text in a Markdown table cell: a `|` (as in "|deflection|") would end the cell.
fn cell(text: &str) -> String {
    text.replace('|', "\\|")
}

fn p(v: Option<f64>) -> String {
    match v {
        None => "–".into(),
        Some(x) if x < 1e-4 => format!("{x:.1e}"),
        Some(x) => format!("{x:.4}"),
    }
}

/// Rows of one metric's summary table shown in the report; the rest are in
/// `summary.parquet`. A design of 10⁴ grid points would otherwise write 10⁵ table lines
/// (a 24 MB report nobody reads); the committed studies have at most 66 points.
const SHOWN_POINTS: usize = 100;

/// Trend lines of one metric shown in the findings (one per context of the other axes);
/// the rest are tallied in one line.
const SHOWN_TRENDS: usize = 40;

/// Rows of the table of significant pairs shown; the rest are in `comparisons.parquet`.
const SHOWN_PAIRS: usize = 200;

pub struct ReportInput<'a> {
    pub study: &'a StudyFile,
    pub collected: &'a Collected,
    pub groups: &'a [Group<'a>],
    pub summary: &'a [summary::Row],
    pub comparisons: &'a [comparisons::Row],
    pub statuses: Vec<(String, usize)>,
    pub wall_total: f64,
    pub figures: Vec<crate::report::charts::Written>,
    /// Field figures under `figures/snapshots/`, relative paths.
    pub snapshots: Vec<String>,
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
            let (_, _, symbol, _) = present::axis(k);
            format!(
                "{symbol} (`{k}`) ∈ {{{}}}",
                v.iter()
                    .map(|x| present::axis_value(k, x))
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

    if s.design.kind == DesignKind::Saltelli {
        let _ = writeln!(
            o,
            "A Saltelli design runs each row once at its own point of the input space: it asks \
             which input drives each metric (the Sobol indices below), not how levels of M \
             compare, so per-point comparisons, summaries and charts are left out. Every run's \
             values are in `runs.parquet`, every point's in `summary.parquet`.\n"
        );
        return o;
    }
    let physical = |m: &str| record::metric(m).is_some_and(|d| d.class == MetricClass::Finding);
    let _ = writeln!(o, "## Findings\n");
    let _ = writeln!(
        o,
        "Physical metrics only (numerical health and controls follow in their own section). \
         Every run counts once: a deterministic grid point (M = 0) is one run with an exact value, \
         its seeds' records are copies, and a level is compared with it by a one-sample test. \
         A difference smaller than the metric's resolution (the angle one Δx makes over the \
         fitted length, one Δx for lengths and offsets, the sample interval for times, the \
         curve's sample interval at the peak for the peak's displacement) is reported as below \
         resolution, not as an effect.\n"
    );
    findings(&mut o, r, &physical);
    let main: Vec<&crate::report::charts::Written> = r.figures.iter().filter(|f| f.main).collect();
    if !main.is_empty() {
        let _ = writeln!(o, "## Figures\n");
        let _ = writeln!(
            o,
            "The physical metrics against the study's axes (means with their intervals, n in \
             the legends), the runs of each grid point and, for a beam, the force against the \
             load-point displacement; the numerical health is under \"More figures\" below.\n"
        );
        for f in main {
            let _ = writeln!(o, "![{}]({})\n", f.title, f.path);
        }
    }
    let _ = writeln!(o, "## Numerical health and controls\n");
    let _ = writeln!(
        o,
        "Not findings: the energy balance error, the largest displacement, non-finite values, the \
         metrics' resolutions, the initial damage (≈ M by construction) and the material's \
         Rayleigh speed. Their summaries are below and in `summary.parquet`.\n"
    );
    let _ = writeln!(
        o,
        "All pairs, tests, effect sizes and resolutions: `comparisons.parquet`.\n"
    );

    let _ = writeln!(o, "## Summary per metric\n");
    let _ = writeln!(
        o,
        "Mean with its confidence interval, the CI half-width (the Monte-Carlo error), the metric's \
         resolution, the compute time spent on the grid point and how many seeds in all would halve \
         the half-width. Proportions (`branched`) use the Wilson interval. A deterministic point \
         is one run: its value is exact, with no interval. n counts distinct runs. Everything: \
         `summary.parquet`.\n"
    );
    let mut metrics: Vec<&str> = Vec::new();
    for row in r.summary {
        if !metrics.contains(&row.metric) {
            metrics.push(row.metric);
        }
    }
    // One label per grid point, looked up by index (10⁴ grid points × 16 metrics of rows).
    let labels: HashMap<usize, String> = r
        .groups
        .iter()
        .map(|g| (g.point, grid_label(&g.grid)))
        .collect();
    for m in metrics {
        let shown = present::metric(m);
        let _ = writeln!(o, "### {} (`{m}`)\n", shown.label);
        let _ = writeln!(
            o,
            "| grid point | n valid / n | mean | CI | half-width | resolution | median | wall s | seeds to halve |"
        );
        let num = |v: Option<f64>| v.map_or("–".into(), |x| present::sig(x * shown.scale, 4));
        let _ = writeln!(o, "| --- | --- | --- | --- | --- | --- | --- | --- | --- |");
        let rows: Vec<&summary::Row> = r.summary.iter().filter(|x| x.metric == m).collect();
        for row in rows.iter().take(SHOWN_POINTS) {
            let g = labels.get(&row.point).map_or("", String::as_str);
            let ci = if row.deterministic {
                "exact (one deterministic run)".to_string()
            } else {
                format!("[{}, {}]", num(row.ci_low), num(row.ci_high))
            };
            let _ = writeln!(
                o,
                "| {g} | {} / {} | {} | {ci} | {} | {} | {} | {:.1} | {} |",
                row.n_valid,
                row.n,
                num(row.mean),
                num(row.half_width),
                num(row.resolution),
                num(row.median),
                row.wall_s,
                row.seeds_to_halve.map_or("–".into(), |x| x.to_string())
            );
        }
        if rows.len() > SHOWN_POINTS {
            let _ = writeln!(
                o,
                "\n({} more grid points in `summary.parquet`)",
                rows.len() - SHOWN_POINTS
            );
        }
        let _ = writeln!(o);
    }
    if !r.snapshots.is_empty() {
        let _ = writeln!(o, "## Field snapshots\n");
        let _ = writeln!(
            o,
            "Damage (a) and horizontal displacement (b) at the study's snapshot times, for the seed \
             with the median and the seed with the largest |deflection| of each grid point (one run \
             where the point is deterministic), cropped to where the crack runs, the notch outlined \
             in magenta:\n"
        );
        for p in &r.snapshots {
            let _ = writeln!(o, "- [{p}]({p})");
        }
        let _ = writeln!(o);
    }
    let more: Vec<&crate::report::charts::Written> = r.figures.iter().filter(|f| !f.main).collect();
    if !more.is_empty() {
        let _ = writeln!(o, "## More figures\n");
        let _ = writeln!(
            o,
            "Numerical health, resolutions and the Monte-Carlo error against run time, in `figures/more/`:\n"
        );
        for f in more {
            let _ = writeln!(o, "- [{}]({})", f.title, f.path);
        }
        let _ = writeln!(o);
    }
    o
}

/// The significance level α = 1 − `level` of a confidence level, to 12 decimals: a level
/// written 0.95 means α = 0.05, not the 0.050000000000000044 of the subtraction (a p-value
/// or a count of α·n falling between the two would otherwise be judged by the round-off).
pub fn significance(level: f64) -> f64 {
    ((1.0 - level) * 1e12).round() / 1e12
}

/// The trend and pair findings of the metrics `keep` selects, at the study's significance
/// level α = 1 − `output_options.confidence_level`.
fn findings(o: &mut String, r: &ReportInput, keep: &dyn Fn(&str) -> bool) {
    let alpha = significance(r.study.output_options.confidence_level);
    let a = number(alpha);
    let trends: Vec<(&comparisons::Row, &Trend)> = r
        .comparisons
        .iter()
        .filter_map(|x| Some((x, x.trend()?)))
        .filter(|(x, t)| t.rho.is_some() && keep(x.metric))
        .collect();
    if trends.is_empty() {
        let _ = writeln!(
            o,
            "No trend against M could be tested (the study has no `heterogeneity` axis, or too few valid runs).\n"
        );
    }
    // The pairs of each (metric, context), indexed once (a design has 10⁴ contexts).
    let mut pairs_of: HashMap<(&str, &str), Vec<&Pair>> = HashMap::new();
    for x in r.comparisons {
        if let Some(p) = x.pair() {
            pairs_of
                .entry((x.metric, x.context.as_str()))
                .or_default()
                .push(p);
        }
    }
    const VERBS: [&str; 4] = [
        "changes with M by less than its resolution",
        "rises with M",
        "falls with M",
        "shows no significant monotone trend with M",
    ];
    // Rows are metric-major: one block of trend lines per metric, the excess tallied.
    for block in trends.chunk_by(|a, b| a.0.metric == b.0.metric) {
        let mut more = [0usize; 4];
        for (shown, (x, t)) in block.iter().enumerate() {
            let rho = t.rho.unwrap_or(0.0);
            let sig = t.p.is_some_and(|q| q < alpha);
            // The largest difference between the level means against the resolution.
            let pairs = pairs_of
                .get(&(x.metric, x.context.as_str()))
                .map_or(&[][..], Vec::as_slice);
            let spread = pairs
                .iter()
                .filter_map(|p| p.diff.map(f64::abs))
                .fold(None, |m: Option<f64>, d| Some(m.map_or(d, |m| m.max(d))));
            let res = pairs
                .iter()
                .filter_map(|p| p.resolution)
                .fold(None, |m: Option<f64>, d| Some(m.map_or(d, |m| m.max(d))));
            let below = matches!((spread, res), (Some(d), Some(q)) if d < q);
            let verb = match (sig, rho > 0.0, below) {
                (true, _, true) => 0,
                (true, true, false) => 1,
                (true, false, false) => 2,
                (false, _, _) => 3,
            };
            if shown >= SHOWN_TRENDS {
                more[verb] += 1;
                continue;
            }
            let tail = match (below, spread, res) {
                (true, Some(d), Some(q)) => format!(
                    " (largest difference between levels {}: below its resolution, {})",
                    present::metric_value(x.metric, d),
                    present::metric_value(x.metric, q)
                ),
                _ => String::new(),
            };
            let _ = writeln!(
                o,
                "- {} (`{}`) {} ({}): Spearman ρ = {:.3}, p = {}, n = {} distinct runs{tail}",
                present::metric_name(x.metric),
                x.metric,
                VERBS[verb],
                grid_label(&x.context_values),
                rho,
                p(t.p),
                t.n
            );
        }
        let n_more: usize = more.iter().sum();
        if n_more > 0 {
            let parts: Vec<String> = VERBS
                .iter()
                .zip(more)
                .filter(|(_, n)| *n > 0)
                .map(|(v, n)| format!("{v} in {n}"))
                .collect();
            // Each line is its own test at p < α, not adjusted over the contexts: among many
            // contexts a fraction α shows a "trend" by chance alone.
            let _ = writeln!(
                o,
                "- {} (`{}`), {n_more} more contexts (all in `comparisons.parquet`): {}; each at \
                 p < {a} unadjusted, so about {:.0} of these {n_more} would show a trend by \
                 chance alone",
                present::metric_name(block[0].0.metric),
                block[0].0.metric,
                parts.join("; "),
                alpha * n_more as f64
            );
        }
    }
    let sig: Vec<(&comparisons::Row, &Pair)> = r
        .comparisons
        .iter()
        .filter_map(|x| Some((x, x.pair()?)))
        .filter(|(x, p)| keep(x.metric) && p.p_holm.is_some_and(|q| q < alpha))
        .collect();
    let _ = writeln!(o);
    if sig.is_empty() {
        let _ = writeln!(
            o,
            "No pair of heterogeneity levels differs at Holm-adjusted p < {a}.\n"
        );
        return;
    }
    let _ = writeln!(
        o,
        "Pairs of heterogeneity levels that differ at Holm-adjusted p < {a} (the test each row \
         names; difference b − a with its CI, in the metric's unit; Hedges' g; one-sample rows \
         also give the Wilcoxon signed-rank p). A difference is a finding only when its whole CI \
         lies outside the metric's resolution band (−r, r); one whose CI reaches into the band \
         is not resolved:\n"
    );
    let _ = writeln!(
        o,
        "| metric | context | M_a → M_b | test | n_a, n_b | difference (CI) | p (Holm) | Wilcoxon p | Hedges g | resolution | verdict |"
    );
    let _ = writeln!(
        o,
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    );
    for (x, pr) in sig.iter().take(SHOWN_PAIRS) {
        let (da, db) = pr.deterministic();
        let n = |det: bool, n: usize| {
            if det {
                "1 (exact)".to_string()
            } else {
                n.to_string()
            }
        };
        let verdict = pr.verdict().name();
        let wilcoxon = match &pr.test {
            comparisons::PairTest::OneSample(t) => t.wilcoxon_p,
            _ => None,
        };
        let m = x.metric;
        let difference = match (pr.diff, pr.ci()) {
            (Some(d), (Some(lo), Some(hi))) => format!(
                "{} {}",
                present::sig(d * present::metric(m).scale, 3),
                present::metric_interval(m, lo, hi)
            ),
            (Some(d), _) if matches!(pr.test, comparisons::PairTest::Exact) => {
                format!("{} (exact)", present::metric_value(m, d))
            }
            (Some(d), _) => present::metric_value(m, d),
            _ => "–".into(),
        };
        let level = |x: f64| present::axis_value("heterogeneity", &Value::Float(x));
        let _ = writeln!(
            o,
            "| {} | {} | {} → {} | {} | {}, {} | {difference} | {} ({}) | {} | {} | {} | {verdict} |",
            cell(&present::metric_name(m)),
            grid_label(&x.context_values),
            level(pr.m_a),
            level(pr.m_b),
            x.test().name(),
            n(da, pr.n_a),
            n(db, pr.n_b),
            p(pr.p()),
            p(pr.p_holm),
            p(wilcoxon),
            num(pr.hedges_g()),
            pr.resolution
                .map_or("–".into(), |q| present::metric_value(m, q)),
        );
    }
    if sig.len() > SHOWN_PAIRS {
        let _ = writeln!(
            o,
            "\n({} more pairs at Holm-adjusted p < {a} in `comparisons.parquet`)",
            sig.len() - SHOWN_PAIRS
        );
    }
    let _ = writeln!(o);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::comparisons::{OneSamplePair, Pair, PairTest, Row, RowKind, Side, Trend};

    /// A study at `level` with a heterogeneity axis.
    fn study(level: &str) -> StudyFile {
        let text = format!(
            "[study]\nname = \"t\"\nscene = \"notched-plate\"\noutput = \"out\"\n\
             [grid]\nheterogeneity = [0.0, 0.05]\n[output]\nconfidence_level = {level}\n"
        );
        StudyFile::parse(&text, "t.toml").unwrap()
    }

    /// The report of `rows` (no runs, no tables) of a study at `level`.
    fn report(level: &str, rows: &[Row]) -> String {
        let s = study(level);
        let c = Collected {
            planned: 0,
            stored: 0,
            missing: 0,
            stale: 0,
            failed: 0,
            other_physics: 0,
            path: "runs.parquet".into(),
        };
        render(&ReportInput {
            study: &s,
            collected: &c,
            groups: &[],
            summary: &[],
            comparisons: rows,
            statuses: Vec::new(),
            wall_total: 0.0,
            figures: Vec::new(),
            snapshots: Vec::new(),
            command: "test",
        })
    }

    // A pair at Holm-adjusted p = 0.07 and a rising trend at p = 0.07 (a crack 2 mm longer at
    // M = 5 % than at M = 0, Δx = 0.25 mm): findings at the confidence level 0.90 (α = 0.10),
    // not at 0.95 (α = 0.05). The α printed is the study's.
    #[test]
    fn findings_are_judged_at_the_studys_confidence_level() {
        let row = |kind| Row {
            metric: "crack_length",
            context: "all runs".into(),
            context_values: Vec::new(),
            kind,
        };
        let rows = [
            row(RowKind::Pair(Pair {
                m_a: 0.0,
                m_b: 0.05,
                n_a: 1,
                n_b: 10,
                diff: Some(2e-3),
                resolution: Some(0.25e-3),
                p_holm: Some(0.07),
                test: PairTest::OneSample(OneSamplePair {
                    p: Some(0.07),
                    ..OneSamplePair::none(Side::A)
                }),
            })),
            row(RowKind::Trend(Trend {
                m_low: Some(0.0),
                m_high: Some(0.05),
                n: 11,
                rho: Some(0.55),
                p: Some(0.07),
            })),
        ];
        let at90 = report("0.90", &rows);
        assert!(at90.contains("- confidence level 90 %"), "{at90}");
        assert!(
            at90.contains(
                "- crack length (`crack_length`) rises with M (all runs): Spearman ρ = 0.550, p = 0.0700"
            ),
            "{at90}"
        );
        assert!(
            at90.contains("Pairs of heterogeneity levels that differ at Holm-adjusted p < 0.1 "),
            "{at90}"
        );
        assert!(
            at90.contains(
                "| crack length | all runs | 0 % → 5 % | one-sample t | 1 (exact), 10 | 2 mm |"
            ),
            "{at90}"
        );
        assert!(!at90.contains("0.05 "), "no α of 0.05 left: {at90}");
        let at95 = report("0.95", &rows);
        assert!(
            at95.contains("(`crack_length`) shows no significant monotone trend with M"),
            "{at95}"
        );
        assert!(
            at95.contains("No pair of heterogeneity levels differs at Holm-adjusted p < 0.05."),
            "{at95}"
        );
        assert!(!at95.contains("| crack length |"), "{at95}");
    }

    #[test]
    fn alpha_is_the_decimal_complement_of_the_level() {
        assert_eq!(significance(0.95), 0.05);
        assert_eq!(significance(0.9), 0.1);
        assert_eq!(significance(0.99), 0.01);
        assert_eq!(number(significance(0.9)), "0.1");
    }
}
