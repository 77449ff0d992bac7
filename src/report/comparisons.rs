//! `comparisons.parquet` (SPEC §4–5): for each metric and each combination of the other grid
//! axes (e.g. each load), every pair of heterogeneity levels M_a < M_b: the difference of
//! means (b − a) with its Welch CI, Welch t and p, the paired t on runs paired by seed index
//! (common random numbers make them paired), Mann–Whitney U and p, Hedges' g, and Holm-adjusted
//! p over the family of all pairs of that metric; plus, per metric and combination, a
//! monotone-trend test of the metric against M (Spearman ρ and p) as rows with
//! `comparison = "trend"`.

use crate::common::Value;
use crate::report::groups::{Group, label, numeric, summarised};
use crate::stats::{hedges_g, holm, mann_whitney, paired, spearman, welch};
use crate::study::StudyFile;
use crate::table::{Column, Table, TableError};

#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub metric: String,
    pub comparison: &'static str,
    /// The other grid axes' values, e.g. "load=2000000".
    pub context: String,
    pub context_values: Vec<(String, Value)>,
    pub m_a: Option<f64>,
    pub m_b: Option<f64>,
    pub n_a: usize,
    pub n_b: usize,
    pub diff: Option<f64>,
    pub diff_ci_low: Option<f64>,
    pub diff_ci_high: Option<f64>,
    pub welch_t: Option<f64>,
    pub welch_df: Option<f64>,
    pub welch_p: Option<f64>,
    pub welch_p_holm: Option<f64>,
    pub paired_n: usize,
    pub paired_diff: Option<f64>,
    pub paired_t: Option<f64>,
    pub paired_p: Option<f64>,
    pub paired_p_holm: Option<f64>,
    pub mwu_u: Option<f64>,
    pub mwu_p: Option<f64>,
    pub hedges_g: Option<f64>,
    pub spearman_rho: Option<f64>,
    pub spearman_p: Option<f64>,
}

const M: &str = "heterogeneity";

pub fn rows(study: &StudyFile, groups: &[Group]) -> Vec<Row> {
    let Some(mi) = study.grid.iter().position(|(k, _)| k == M) else {
        return Vec::new();
    };
    let level = study.output_options.confidence_level;
    // Contexts: the other axes' values, in first-seen order.
    let mut contexts: Vec<Vec<(String, Value)>> = Vec::new();
    for g in groups {
        let c: Vec<(String, Value)> = g
            .grid
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != mi)
            .map(|(_, x)| x.clone())
            .collect();
        if !contexts.contains(&c) {
            contexts.push(c);
        }
    }
    let mut out = Vec::new();
    for (metric, _) in summarised(study) {
        let first = out.len();
        for ctx in &contexts {
            let mut levels: Vec<(f64, &Group)> = groups
                .iter()
                .filter(|g| {
                    let c: Vec<(String, Value)> = g
                        .grid
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| *i != mi)
                        .map(|(_, x)| x.clone())
                        .collect();
                    c == *ctx
                })
                .filter_map(|g| numeric(&g.grid[mi].1).map(|m| (m, g)))
                .collect();
            levels.sort_by(|a, b| a.0.total_cmp(&b.0));
            let vals =
                |g: &Group| -> Vec<f64> { g.runs.iter().filter_map(|r| r.value(metric)).collect() };
            for i in 0..levels.len() {
                for j in i + 1..levels.len() {
                    let (ma, ga) = levels[i];
                    let (mb, gb) = levels[j];
                    let (a, b) = (vals(ga), vals(gb));
                    let w = welch(&a, &b, level);
                    let pairs: Vec<(f64, f64)> = ga
                        .runs
                        .iter()
                        .filter_map(|ra| {
                            let rb = gb.runs.iter().find(|rb| rb.seed_index == ra.seed_index)?;
                            Some((ra.value(metric)?, rb.value(metric)?))
                        })
                        .collect();
                    let p = paired(&pairs, level);
                    let u = mann_whitney(&a, &b);
                    let g = hedges_g(&a, &b);
                    out.push(Row {
                        metric: metric.to_string(),
                        comparison: "pair",
                        context: label(ctx),
                        context_values: ctx.clone(),
                        m_a: Some(ma),
                        m_b: Some(mb),
                        n_a: a.len(),
                        n_b: b.len(),
                        diff: w.diff,
                        diff_ci_low: w.ci_low,
                        diff_ci_high: w.ci_high,
                        welch_t: w.t,
                        welch_df: w.df,
                        welch_p: w.p,
                        welch_p_holm: None,
                        paired_n: p.n_pairs,
                        paired_diff: p.mean_diff,
                        paired_t: p.t,
                        paired_p: p.p,
                        paired_p_holm: None,
                        mwu_u: u.u_a,
                        mwu_p: u.p,
                        hedges_g: g.g,
                        spearman_rho: None,
                        spearman_p: None,
                    });
                }
            }
            let xy: Vec<(f64, f64)> = levels
                .iter()
                .flat_map(|(m, g)| {
                    g.runs
                        .iter()
                        .filter_map(move |r| r.value(metric).map(|v| (*m, v)))
                })
                .collect();
            let s = spearman(&xy);
            out.push(Row {
                metric: metric.to_string(),
                comparison: "trend",
                context: label(ctx),
                context_values: ctx.clone(),
                m_a: levels.first().map(|l| l.0),
                m_b: levels.last().map(|l| l.0),
                n_a: xy.len(),
                n_b: 0,
                diff: None,
                diff_ci_low: None,
                diff_ci_high: None,
                welch_t: None,
                welch_df: None,
                welch_p: None,
                welch_p_holm: None,
                paired_n: 0,
                paired_diff: None,
                paired_t: None,
                paired_p: None,
                paired_p_holm: None,
                mwu_u: None,
                mwu_p: None,
                hedges_g: None,
                spearman_rho: s.rho,
                spearman_p: s.p,
            });
        }
        // Holm over the family of this metric's pair comparisons.
        let idx: Vec<usize> = (first..out.len())
            .filter(|&k| out[k].comparison == "pair")
            .collect();
        let wp = holm(&idx.iter().map(|&k| out[k].welch_p).collect::<Vec<_>>());
        let pp = holm(&idx.iter().map(|&k| out[k].paired_p).collect::<Vec<_>>());
        for (n, &k) in idx.iter().enumerate() {
            out[k].welch_p_holm = wp[n];
            out[k].paired_p_holm = pp[n];
        }
    }
    out
}

pub fn table(study: &StudyFile, rows: &[Row]) -> Result<Table, TableError> {
    let mut t = Table::new();
    let s = |g: &dyn Fn(&Row) -> String| Column::Str(rows.iter().map(|r| Some(g(r))).collect());
    let f = |g: &dyn Fn(&Row) -> Option<f64>| Column::F64(rows.iter().map(g).collect());
    let i =
        |g: &dyn Fn(&Row) -> usize| Column::I64(rows.iter().map(|r| Some(g(r) as i64)).collect());
    t.push("metric", s(&|r| r.metric.clone()))?;
    t.push("comparison", s(&|r| r.comparison.to_string()))?;
    t.push("context", s(&|r| r.context.clone()))?;
    for (key, _) in study.grid.iter().filter(|(k, _)| k != M) {
        t.push(
            key,
            Column::F64(
                rows.iter()
                    .map(|r| {
                        r.context_values
                            .iter()
                            .find(|(k, _)| k == key)
                            .and_then(|(_, v)| numeric(v))
                    })
                    .collect(),
            ),
        )?;
    }
    t.push("m_a", f(&|r| r.m_a))?;
    t.push("m_b", f(&|r| r.m_b))?;
    t.push("n_a", i(&|r| r.n_a))?;
    t.push("n_b", i(&|r| r.n_b))?;
    t.push("diff_b_minus_a", f(&|r| r.diff))?;
    t.push("diff_ci_low", f(&|r| r.diff_ci_low))?;
    t.push("diff_ci_high", f(&|r| r.diff_ci_high))?;
    t.push("welch_t", f(&|r| r.welch_t))?;
    t.push("welch_df", f(&|r| r.welch_df))?;
    t.push("welch_p", f(&|r| r.welch_p))?;
    t.push("welch_p_holm", f(&|r| r.welch_p_holm))?;
    t.push("paired_n", i(&|r| r.paired_n))?;
    t.push("paired_diff", f(&|r| r.paired_diff))?;
    t.push("paired_t", f(&|r| r.paired_t))?;
    t.push("paired_p", f(&|r| r.paired_p))?;
    t.push("paired_p_holm", f(&|r| r.paired_p_holm))?;
    t.push("mann_whitney_u", f(&|r| r.mwu_u))?;
    t.push("mann_whitney_p", f(&|r| r.mwu_p))?;
    t.push("hedges_g", f(&|r| r.hedges_g))?;
    t.push("spearman_rho", f(&|r| r.spearman_rho))?;
    t.push("spearman_p", f(&|r| r.spearman_p))?;
    Ok(t)
}
