//! `comparisons.parquet` (SPEC §4–5): for each metric and each combination of the other grid
//! axes (e.g. each load), every pair of heterogeneity levels M_a < M_b, and a monotone-trend
//! test of the metric against M (`comparison = "trend"`).
//!
//! Which test a pair gets depends on what its levels are (SPEC §5: a copy is not a replicate):
//! - two random levels (`test = "welch"`): the difference of means (b − a) with its Welch CI,
//!   Welch t and p, the paired t on runs paired by seed index (common random numbers make them
//!   paired), Mann–Whitney U and p, Hedges' g;
//! - a random level against a deterministic one (`test = "one-sample t"`; M = 0 is one run with
//!   an exact value): the one-sample t of the random level's runs against the exact value (its
//!   difference, CI and p), the Wilcoxon signed-rank test against it (scipy's defaults: zeros
//!   dropped, no continuity correction, exact for small n), and the one-sample Hedges' g;
//! - two deterministic levels (`test = "exact"`): the exact difference, no test.
//!
//! `p` is the primary test's p (Welch or one-sample t) and `p_holm` its Holm adjustment over
//! the family of the metric's pairs. Each pair carries the metric's resolution (the coarser of
//! the two levels', `resolution.rs`) and `below_resolution` when |difference| is smaller: such
//! a difference is not a finding, whatever its p. Trend rows (Spearman ρ of the metric against
//! M) count each distinct run once.

use crate::common::Value;
use crate::report::groups::{Group, label, summarised};
use crate::report::resolution::{coarser, resolution};
use crate::stats::{
    SignedRankOptions, hedges_g, hedges_j, holm, mann_whitney, one_sample_t, paired, spearman,
    welch, wilcoxon_signed_rank,
};
use crate::study::StudyFile;
use crate::table::{Column, Table, TableError};
use rayon::prelude::*;
use std::collections::HashMap;

/// One comparison row.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Metric.
    pub metric: String,
    /// `pair` or `trend`.
    pub comparison: &'static str,
    /// The primary test: `welch`, `one-sample t`, `exact` (pairs) or `spearman` (trend).
    pub test: &'static str,
    /// The other grid axes' values, e.g. "load=2000000".
    pub context: String,
    /// The same as (key, value).
    pub context_values: Vec<(String, Value)>,
    /// M of the first level (the smallest, for a trend).
    pub m_a: Option<f64>,
    /// M of the second level (the largest, for a trend).
    pub m_b: Option<f64>,
    /// Distinct runs with a value at level a (for a trend: all levels).
    pub n_a: usize,
    /// Distinct runs with a value at level b.
    pub n_b: usize,
    /// Whether level a is one deterministic run.
    pub deterministic_a: bool,
    /// Whether level b is one deterministic run.
    pub deterministic_b: bool,
    /// b − a.
    pub diff: Option<f64>,
    /// CI of b − a.
    pub diff_ci_low: Option<f64>,
    /// CI of b − a.
    pub diff_ci_high: Option<f64>,
    /// The primary test's two-sided p.
    pub p: Option<f64>,
    /// Holm-adjusted `p` over the metric's pairs.
    pub p_holm: Option<f64>,
    /// Welch t (two random levels).
    pub welch_t: Option<f64>,
    /// Welch df.
    pub welch_df: Option<f64>,
    /// Welch p.
    pub welch_p: Option<f64>,
    /// One-sample t (a random level against an exact value).
    pub one_sample_t: Option<f64>,
    /// Seed-paired runs (two random levels).
    pub paired_n: usize,
    /// Mean paired difference.
    pub paired_diff: Option<f64>,
    /// Paired t.
    pub paired_t: Option<f64>,
    /// Paired p.
    pub paired_p: Option<f64>,
    /// Holm-adjusted paired p.
    pub paired_p_holm: Option<f64>,
    /// Mann–Whitney U of level a (two random levels).
    pub mwu_u: Option<f64>,
    /// Mann–Whitney p.
    pub mwu_p: Option<f64>,
    /// Wilcoxon signed-rank p against the exact value (one-sample rows).
    pub wilcoxon_p: Option<f64>,
    /// Hedges' g (b − a), one-sample for one-sample rows.
    pub hedges_g: Option<f64>,
    /// The metric's resolution for this pair.
    pub resolution: Option<f64>,
    /// |diff| below the resolution.
    pub below_resolution: Option<bool>,
    /// Spearman ρ (trend rows).
    pub spearman_rho: Option<f64>,
    /// Spearman p (trend rows).
    pub spearman_p: Option<f64>,
}

impl Row {
    fn empty(metric: &str, comparison: &'static str, test: &'static str) -> Row {
        Row {
            metric: metric.to_string(),
            comparison,
            test,
            context: String::new(),
            context_values: Vec::new(),
            m_a: None,
            m_b: None,
            n_a: 0,
            n_b: 0,
            deterministic_a: false,
            deterministic_b: false,
            diff: None,
            diff_ci_low: None,
            diff_ci_high: None,
            p: None,
            p_holm: None,
            welch_t: None,
            welch_df: None,
            welch_p: None,
            one_sample_t: None,
            paired_n: 0,
            paired_diff: None,
            paired_t: None,
            paired_p: None,
            paired_p_holm: None,
            mwu_u: None,
            mwu_p: None,
            wilcoxon_p: None,
            hedges_g: None,
            resolution: None,
            below_resolution: None,
            spearman_rho: None,
            spearman_p: None,
        }
    }
}

const M: &str = "heterogeneity";

/// A context (the other axes' values) and its levels: (M, grid point), sorted by M.
type Context<'g, 'a> = (Vec<(String, Value)>, Vec<(f64, &'g Group<'a>)>);

/// The grid values of a group without axis `skip`.
fn context_of(g: &Group, skip: usize) -> Vec<(String, Value)> {
    g.grid
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != skip)
        .map(|(_, x)| x.clone())
        .collect()
}

/// One-sample comparison of a random level's values with a deterministic level's exact value;
/// `sign` = +1 when the random level is b (b − a = mean − exact), −1 when it is a.
fn one_sample(row: &mut Row, random: &[f64], exact: f64, sign: f64, level: f64) {
    let t = one_sample_t(random, exact, level);
    let sr = wilcoxon_signed_rank(random, exact, SignedRankOptions::default());
    row.diff = t.diff.map(|d| sign * d);
    let (lo, hi) = (t.ci_low.map(|x| sign * x), t.ci_high.map(|x| sign * x));
    (row.diff_ci_low, row.diff_ci_high) = if sign > 0.0 { (lo, hi) } else { (hi, lo) };
    row.one_sample_t = t.t.map(|x| sign * x);
    row.p = t.p;
    row.wilcoxon_p = sr.p;
    // One-sample Hedges' g: (mean − exact)/s with the small-sample correction J(n − 1).
    row.hedges_g = match (t.diff, t.std, t.df) {
        (Some(d), Some(s), Some(df)) if s > 0.0 => hedges_j(df).map(|j| sign * j * d / s),
        _ => None,
    };
}

/// Every comparison row of the study (empty without a heterogeneity axis).
pub fn rows(study: &StudyFile, groups: &[Group]) -> Vec<Row> {
    let Some(mi) = study.grid.iter().position(|(k, _)| k == M) else {
        return Vec::new();
    };
    let level = study.output_options.confidence_level;
    // Contexts: the other axes' values, in first-seen order, each with its levels sorted by
    // M. Each group's context is found once, by its Debug text (exact for floats): a design
    // has up to 10⁴ grid points.
    let mut contexts: Vec<Context> = Vec::new();
    let mut index: HashMap<String, usize> = HashMap::new();
    for g in groups {
        let c = context_of(g, mi);
        let i = *index.entry(format!("{c:?}")).or_insert_with(|| {
            contexts.push((c, Vec::new()));
            contexts.len() - 1
        });
        if let Some(m) = g.grid[mi].1.as_f64() {
            contexts[i].1.push((m, g));
        }
    }
    for (_, levels) in &mut contexts {
        levels.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    // One metric's family of rows per task (Holm is per metric), in metric order.
    summarised(study)
        .par_iter()
        .map(|(metric, _)| metric_rows(metric, &contexts, level))
        .collect::<Vec<Vec<Row>>>()
        .concat()
}

/// One level of one context for one metric: its values read once (a level takes part in
/// every pair of its context and in the trend).
struct Level<'g, 'a> {
    /// Its M.
    m: f64,
    group: &'g Group<'a>,
    /// Usable values of the distinct runs, in seed order.
    values: Vec<f64>,
    /// (seed index, value) of the distinct runs, in seed order.
    by_seed: Vec<(u64, Option<f64>)>,
    /// The metric's resolution at this grid point.
    resolution: Option<f64>,
}

/// A metric's level at grid point `g` of heterogeneity `m`.
fn level_of<'g, 'a>(metric: &str, m: f64, g: &'g Group<'a>) -> Level<'g, 'a> {
    let by_seed: Vec<(u64, Option<f64>)> = g
        .distinct()
        .map(|r| (r.seed_index(), r.value(metric)))
        .collect();
    Level {
        m,
        group: g,
        values: by_seed.iter().filter_map(|x| x.1).collect(),
        by_seed,
        resolution: resolution(metric, g),
    }
}

/// The pair and trend rows of one metric over every context, with Holm's adjustment over
/// the metric's pairs.
fn metric_rows(metric: &str, contexts: &[Context], level: f64) -> Vec<Row> {
    let mut out = Vec::new();
    for (ctx, groups) in contexts {
        let levels: Vec<Level> = groups
            .iter()
            .map(|&(m, g)| level_of(metric, m, g))
            .collect();
        for i in 0..levels.len() {
            for j in i + 1..levels.len() {
                out.push(pair_row(metric, ctx, &levels[i], &levels[j], level));
            }
        }
        // Spearman over the distinct runs: a deterministic level contributes one value.
        let xy: Vec<(f64, f64)> = levels
            .iter()
            .flat_map(|l| l.values.iter().map(move |&v| (l.m, v)))
            .collect();
        let s = spearman(&xy);
        let mut row = Row::empty(metric, "trend", "spearman");
        row.context = label(ctx);
        row.context_values = ctx.clone();
        row.m_a = levels.first().map(|l| l.m);
        row.m_b = levels.last().map(|l| l.m);
        row.n_a = xy.len();
        row.spearman_rho = s.rho;
        row.spearman_p = s.p;
        row.p = s.p;
        out.push(row);
    }
    // Holm over the family of this metric's pair comparisons.
    let idx: Vec<usize> = (0..out.len())
        .filter(|&k| out[k].comparison == "pair")
        .collect();
    let pp = holm(&idx.iter().map(|&k| out[k].p).collect::<Vec<_>>());
    let pd = holm(&idx.iter().map(|&k| out[k].paired_p).collect::<Vec<_>>());
    for (n, &k) in idx.iter().enumerate() {
        out[k].p_holm = pp[n];
        out[k].paired_p_holm = pd[n];
    }
    out
}

fn pair_row(metric: &str, ctx: &[(String, Value)], la: &Level, lb: &Level, level: f64) -> Row {
    let (ga, gb) = (la.group, lb.group);
    let (ma, mb) = (la.m, lb.m);
    let (a, b) = (&la.values, &lb.values);
    let test = match (ga.deterministic, gb.deterministic) {
        (false, false) => "welch",
        (true, true) => "exact",
        _ => "one-sample t",
    };
    let mut row = Row::empty(metric, "pair", test);
    row.context = label(ctx);
    row.context_values = ctx.to_vec();
    row.m_a = Some(ma);
    row.m_b = Some(mb);
    row.n_a = a.len();
    row.n_b = b.len();
    row.deterministic_a = ga.deterministic;
    row.deterministic_b = gb.deterministic;
    match (ga.deterministic, gb.deterministic) {
        (false, false) => {
            let w = welch(a, b, level);
            row.diff = w.diff;
            row.diff_ci_low = w.ci_low;
            row.diff_ci_high = w.ci_high;
            row.welch_t = w.t;
            row.welch_df = w.df;
            row.welch_p = w.p;
            row.p = w.p;
            // b's run of each seed (the first, as a seed has one distinct run per point).
            let mut of_seed: HashMap<u64, Option<f64>> = HashMap::new();
            for &(seed, v) in &lb.by_seed {
                of_seed.entry(seed).or_insert(v);
            }
            let pairs: Vec<(f64, f64)> = la
                .by_seed
                .iter()
                .filter_map(|&(seed, va)| Some((va?, (*of_seed.get(&seed)?)?)))
                .collect();
            let p = paired(&pairs, level);
            row.paired_n = p.n_pairs;
            row.paired_diff = p.mean_diff;
            row.paired_t = p.t;
            row.paired_p = p.p;
            let u = mann_whitney(a, b);
            row.mwu_u = u.u_a;
            row.mwu_p = u.p;
            row.hedges_g = hedges_g(a, b).g;
        }
        (true, false) => {
            if let Some(&exact) = a.first() {
                one_sample(&mut row, b, exact, 1.0, level);
            }
        }
        (false, true) => {
            if let Some(&exact) = b.first() {
                one_sample(&mut row, a, exact, -1.0, level);
            }
        }
        (true, true) => {
            if let (Some(x), Some(y)) = (a.first(), b.first()) {
                row.diff = Some(y - x);
            }
        }
    }
    row.resolution = coarser(la.resolution, lb.resolution);
    row.below_resolution = row.diff.zip(row.resolution).map(|(d, r)| d.abs() < r);
    row
}

/// The comparisons table.
pub fn table(study: &StudyFile, rows: &[Row]) -> Result<Table, TableError> {
    let mut t = Table::new();
    let s = |g: &dyn Fn(&Row) -> String| Column::Str(rows.iter().map(|r| Some(g(r))).collect());
    let f = |g: &dyn Fn(&Row) -> Option<f64>| Column::F64(rows.iter().map(g).collect());
    let i =
        |g: &dyn Fn(&Row) -> usize| Column::I64(rows.iter().map(|r| Some(g(r) as i64)).collect());
    let b = |g: &dyn Fn(&Row) -> Option<bool>| Column::Bool(rows.iter().map(g).collect());
    t.push("metric", s(&|r| r.metric.clone()))?;
    t.push("comparison", s(&|r| r.comparison.to_string()))?;
    t.push("test", s(&|r| r.test.to_string()))?;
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
                            .and_then(|(_, v)| v.as_f64())
                    })
                    .collect(),
            ),
        )?;
    }
    t.push("m_a", f(&|r| r.m_a))?;
    t.push("m_b", f(&|r| r.m_b))?;
    t.push("n_a", i(&|r| r.n_a))?;
    t.push("n_b", i(&|r| r.n_b))?;
    t.push("deterministic_a", b(&|r| Some(r.deterministic_a)))?;
    t.push("deterministic_b", b(&|r| Some(r.deterministic_b)))?;
    t.push("diff_b_minus_a", f(&|r| r.diff))?;
    t.push("diff_ci_low", f(&|r| r.diff_ci_low))?;
    t.push("diff_ci_high", f(&|r| r.diff_ci_high))?;
    t.push("p", f(&|r| r.p))?;
    t.push("p_holm", f(&|r| r.p_holm))?;
    t.push("welch_t", f(&|r| r.welch_t))?;
    t.push("welch_df", f(&|r| r.welch_df))?;
    t.push("welch_p", f(&|r| r.welch_p))?;
    t.push("one_sample_t", f(&|r| r.one_sample_t))?;
    t.push("paired_n", i(&|r| r.paired_n))?;
    t.push("paired_diff", f(&|r| r.paired_diff))?;
    t.push("paired_t", f(&|r| r.paired_t))?;
    t.push("paired_p", f(&|r| r.paired_p))?;
    t.push("paired_p_holm", f(&|r| r.paired_p_holm))?;
    t.push("mann_whitney_u", f(&|r| r.mwu_u))?;
    t.push("mann_whitney_p", f(&|r| r.mwu_p))?;
    t.push("wilcoxon_p", f(&|r| r.wilcoxon_p))?;
    t.push("hedges_g", f(&|r| r.hedges_g))?;
    t.push("resolution", f(&|r| r.resolution))?;
    t.push("below_resolution", b(&|r| r.below_resolution))?;
    t.push("spearman_rho", f(&|r| r.spearman_rho))?;
    t.push("spearman_p", f(&|r| r.spearman_p))?;
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::HeterogeneitySeed;
    use crate::record::{CompactRecord, Cost, MetricValue, RunRecord, Texts};
    use crate::scene::Status;
    use crate::study::{PlacedRecord, PlannedRun};

    fn rec(seed: u64, value: f64, copy_of: Option<u64>) -> RunRecord {
        RunRecord {
            key: format!("k{seed}"),
            study: "t".into(),
            index: seed,
            point: 0,
            grid: Vec::new(),
            seed_index: seed,
            base_seed: 1,
            status: Status::Ok,
            message: None,
            stop_reason: String::new(),
            metrics: vec![("crack_length".into(), Some(MetricValue::Float(value)))],
            cost: Cost::none(1),
            curve: Vec::new(),
            version: String::new(),
            provenance: Default::default(),
            shard: None,
            copy_of,
        }
    }

    /// The planned runs and compact records of `recs`, for [`placed`].
    fn compact(recs: &[RunRecord]) -> (Vec<PlannedRun>, Vec<CompactRecord>) {
        let mut texts = Texts::default();
        recs.iter()
            .map(|r| {
                let run = PlannedRun {
                    index: r.index as usize,
                    point: 0,
                    seed_index: r.seed_index,
                    seed: HeterogeneitySeed {
                        base_seed: r.base_seed,
                        seed_index: r.seed_index,
                    },
                    key: r.key.clone(),
                };
                (run, CompactRecord::new(r.clone(), &mut texts))
            })
            .unzip()
    }

    fn placed<'a>(c: &'a (Vec<PlannedRun>, Vec<CompactRecord>)) -> Vec<PlacedRecord<'a>> {
        c.0.iter()
            .zip(&c.1)
            .map(|(run, rec)| PlacedRecord::new(run, rec, rec.copy_of))
            .collect()
    }

    fn group<'a>(m: f64, runs: Vec<PlacedRecord<'a>>, deterministic: bool) -> Group<'a> {
        Group {
            point: 0,
            grid: vec![("heterogeneity".into(), Value::Float(m))],
            planned: runs.len(),
            runs,
            deterministic,
            spacing: 1e-3,
            sample_interval: None,
            thickness: 1e-3,
            rayleigh_speed: None,
        }
    }

    // A random level against a deterministic one is a one-sample test of the random runs
    // against the exact value; the copies of the deterministic run count for nothing.
    // Reference (scipy 1.17): ttest_1samp([1.2, 1.5, 0.9, 1.4, 1.3], 1.0) gives t =
    // 2.525343242128887, p = 0.0649859103421206, CI of the mean − 1 [−0.02585251909870223,
    // 0.5458525190987022]; wilcoxon([0.2, 0.5, −0.1, 0.4, 0.3]) gives p = 0.125 (exact).
    #[test]
    fn a_deterministic_level_is_one_exact_value() {
        let zero = [
            rec(0, 1.0, None),
            rec(1, 1.0, Some(0)),
            rec(2, 1.0, Some(0)),
        ];
        let b = [1.2, 1.5, 0.9, 1.4, 1.3];
        let random: Vec<RunRecord> = b
            .iter()
            .enumerate()
            .map(|(k, &v)| rec(k as u64, v, None))
            .collect();
        let (zero, random) = (compact(&zero), compact(&random));
        let ga = group(0.0, placed(&zero), true);
        let gb = group(0.05, placed(&random), false);
        let pair = |(ma, a): (f64, &Group), (mb, b): (f64, &Group)| {
            let m = "crack_length";
            pair_row(m, &[], &level_of(m, ma, a), &level_of(m, mb, b), 0.95)
        };
        let r = pair((0.0, &ga), (0.05, &gb));
        assert_eq!(r.test, "one-sample t");
        assert_eq!((r.n_a, r.n_b), (1, 5));
        assert!((r.diff.unwrap() - 0.26).abs() < 1e-12);
        assert!((r.one_sample_t.unwrap() - 2.525343242128887).abs() < 1e-9);
        assert!((r.p.unwrap() - 0.0649859103421206).abs() < 1e-9);
        assert!((r.diff_ci_low.unwrap() + 0.02585251909870223).abs() < 1e-9);
        assert!((r.diff_ci_high.unwrap() - 0.5458525190987022).abs() < 1e-9);
        assert!((r.wilcoxon_p.unwrap() - 0.125).abs() < 1e-12);
        assert!(r.welch_p.is_none() && r.mwu_p.is_none() && r.paired_p.is_none());
        // The same pair the other way round: b − a changes sign, the p does not.
        let s = pair((0.0, &gb), (0.05, &ga));
        assert!((s.diff.unwrap() + 0.26).abs() < 1e-12);
        assert!((s.diff_ci_low.unwrap() + 0.5458525190987022).abs() < 1e-9);
        assert!((s.p.unwrap() - r.p.unwrap()).abs() < 1e-15);
        // Resolution Δx = 1 mm against a difference of 0.26 (m): resolved.
        assert_eq!(r.below_resolution, Some(false));
        // Two deterministic levels: the exact difference, no test.
        let other = compact(&[rec(0, 1.5, None)]);
        let gc = group(0.1, placed(&other), true);
        let e = pair((0.0, &ga), (0.1, &gc));
        assert_eq!((e.test, e.diff, e.p), ("exact", Some(0.5), None));
    }

    // A speed ratio v/c_R is resolved to its speed's resolution over c_R: runs whose largest
    // speed is known to 100 and 140 m/s at c_R = 1309.1 m/s give the ratio a resolution of
    // 120/1309.1 = 0.0917, not 120 (the m/s of the speed read as a ratio).
    #[test]
    fn a_speed_ratio_is_resolved_in_units_of_the_rayleigh_speed() {
        let run = |seed: u64, q: f64| {
            let mut r = rec(seed, 0.0, None);
            r.metrics = vec![
                ("max_speed_ratio".into(), Some(MetricValue::Float(0.5))),
                ("max_speed_resolution".into(), Some(MetricValue::Float(q))),
            ];
            r
        };
        let c = compact(&[run(0, 100.0), run(1, 140.0)]);
        let mut g = group(0.05, placed(&c), false);
        assert_eq!(
            resolution("max_speed_ratio", &g),
            None,
            "no c_R, no resolution"
        );
        g.rayleigh_speed = Some(1309.1);
        let q = resolution("max_speed_ratio", &g).unwrap();
        assert!((q - 120.0 / 1309.1).abs() < 1e-15, "ratio resolution {q}");
        // The speed itself keeps its resolution in m/s.
        assert!((resolution("max_crack_speed", &g).unwrap() - 120.0).abs() < 1e-12);
    }

    /// A beam run's force curve, sampled every `du` (m) up to a peak at `peak` and on beyond it
    /// at `after` (a cut-back increment), with `displacement_at_peak` read off it.
    fn beam_run(seed: u64, du: f64, peak: f64, after: f64, copy_of: Option<u64>) -> RunRecord {
        let n = (peak / du).round() as usize;
        let mut curve: Vec<(f64, f64)> = (0..=n).map(|k| (k as f64 * du, k as f64)).collect();
        curve.push((n as f64 * du + after, n as f64 - 3.0));
        curve.push((n as f64 * du + 2.0 * after, 1.0));
        let mut r = rec(seed, 0.0, copy_of);
        r.metrics = vec![(
            "displacement_at_peak".into(),
            Some(MetricValue::Float(n as f64 * du)),
        )];
        r.curve = curve;
        r
    }

    // The load-point displacement at the peak is known to one load increment: the peak lies
    // within the increment either side of the sample that carries it. With 2 µm increments
    // (the 1 mm beam study's), a difference of 0.4 µm between levels is below resolution and
    // one of 4 µm (two increments) is not.
    #[test]
    fn the_peak_displacement_is_resolved_to_one_load_increment() {
        let m = "displacement_at_peak";
        let du = 2e-6;
        // One run cut its increment to 1 µm after the peak: the coarser neighbour (2 µm)
        // counts. The copy's 10 µm increments count for nothing, nor do those of a run with a
        // curve but no value (failed, or a peak ≤ 0).
        let mut failed = beam_run(3, 10e-6, 130e-6, 10e-6, None);
        failed.metrics = vec![("displacement_at_peak".into(), None)];
        let a = compact(&[
            beam_run(0, du, 130e-6, du, None),
            beam_run(1, du, 130e-6, 0.5 * du, None),
            beam_run(2, 10e-6, 130e-6, 10e-6, Some(0)),
            failed,
        ]);
        let ga = group(0.0, placed(&a), false);
        assert!((resolution(m, &ga).unwrap() - du).abs() < 1e-18);
        let near = compact(&[
            beam_run(0, 0.4e-6, 130.4e-6, du, None),
            beam_run(1, 0.4e-6, 130.4e-6, du, None),
        ]);
        let far = compact(&[
            beam_run(0, du, 134e-6, du, None),
            beam_run(1, du, 134e-6, du, None),
        ]);
        let (gn, gf) = (
            group(0.025, placed(&near), false),
            group(0.2, placed(&far), false),
        );
        let row = |g: &Group, mb: f64| {
            pair_row(m, &[], &level_of(m, 0.0, &ga), &level_of(m, mb, g), 0.95)
        };
        let r = row(&gn, 0.025);
        assert!((r.diff.unwrap() - 0.4e-6).abs() < 1e-15);
        assert!((r.resolution.unwrap() - du).abs() < 1e-18);
        assert_eq!(r.below_resolution, Some(true));
        let r = row(&gf, 0.2);
        assert!((r.diff.unwrap() - 4e-6).abs() < 1e-15);
        assert_eq!(r.below_resolution, Some(false));
    }
}
