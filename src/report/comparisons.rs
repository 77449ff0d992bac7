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
pub use crate::report::comparison_rows::{
    OneSamplePair, Pair, PairTest, Row, RowKind, Side, Trend, WelchPair,
};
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

/// One-sample comparison of a random level's values with a deterministic level's exact value,
/// as b − a: the random level is b when `exact` is a, and the signs turn when it is a.
fn one_sample(random: &[f64], value: f64, exact: Side, level: f64) -> (Option<f64>, OneSamplePair) {
    let sign = if exact == Side::A { 1.0 } else { -1.0 };
    let t = one_sample_t(random, value, level);
    let sr = wilcoxon_signed_rank(random, value, SignedRankOptions::default());
    let (lo, hi) = (t.ci_low.map(|x| sign * x), t.ci_high.map(|x| sign * x));
    let (ci_low, ci_high) = if sign > 0.0 { (lo, hi) } else { (hi, lo) };
    let test = OneSamplePair {
        exact,
        ci_low,
        ci_high,
        t: t.t.map(|x| sign * x),
        p: t.p,
        wilcoxon_p: sr.p,
        // One-sample Hedges' g: (mean − exact)/s with the small-sample correction J(n − 1).
        hedges_g: match (t.diff, t.std, t.df) {
            (Some(d), Some(s), Some(df)) if s > 0.0 => hedges_j(df).map(|j| sign * j * d / s),
            _ => None,
        },
    };
    (t.diff.map(|d| sign * d), test)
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
        .map(|m| metric_rows(m.name, &contexts, level))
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
fn metric_rows(metric: &'static str, contexts: &[Context], level: f64) -> Vec<Row> {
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
        out.push(Row {
            metric,
            context: label(ctx),
            context_values: ctx.clone(),
            kind: RowKind::Trend(Trend {
                m_low: levels.first().map(|l| l.m),
                m_high: levels.last().map(|l| l.m),
                n: xy.len(),
                rho: s.rho,
                p: s.p,
            }),
        });
    }
    // Holm over the family of this metric's pair comparisons.
    let mut pairs: Vec<&mut Pair> = out
        .iter_mut()
        .filter_map(|r| match &mut r.kind {
            RowKind::Pair(p) => Some(p),
            RowKind::Trend(_) => None,
        })
        .collect();
    let pp = holm(&pairs.iter().map(|p| p.p()).collect::<Vec<_>>());
    let paired_p = |p: &Pair| match &p.test {
        PairTest::Welch(w) => w.paired_p,
        _ => None,
    };
    let pd = holm(&pairs.iter().map(|p| paired_p(p)).collect::<Vec<_>>());
    for (n, p) in pairs.iter_mut().enumerate() {
        p.p_holm = pp[n];
        if let PairTest::Welch(w) = &mut p.test {
            w.paired_p_holm = pd[n];
        }
    }
    out
}

/// Welch's comparison of two random levels, with the seed-paired t (common random numbers
/// pair the runs of one seed), Mann–Whitney and Hedges' g.
fn welch_pair(la: &Level, lb: &Level, level: f64) -> (Option<f64>, WelchPair) {
    let (a, b) = (&la.values, &lb.values);
    let w = welch(a, b, level);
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
    let u = mann_whitney(a, b);
    let test = WelchPair {
        ci_low: w.ci_low,
        ci_high: w.ci_high,
        t: w.t,
        df: w.df,
        p: w.p,
        paired_n: p.n_pairs,
        paired_diff: p.mean_diff,
        paired_t: p.t,
        paired_p: p.p,
        paired_p_holm: None,
        mwu_u: u.u_a,
        mwu_p: u.p,
        hedges_g: hedges_g(a, b).g,
    };
    (w.diff, test)
}

fn pair_row(
    metric: &'static str,
    ctx: &[(String, Value)],
    la: &Level,
    lb: &Level,
    level: f64,
) -> Row {
    let (a, b) = (&la.values, &lb.values);
    let (diff, test) = match (la.group.deterministic, lb.group.deterministic) {
        (false, false) => {
            let (d, w) = welch_pair(la, lb, level);
            (d, PairTest::Welch(Box::new(w)))
        }
        (true, false) => match a.first() {
            Some(&exact) => {
                let (d, o) = one_sample(b, exact, Side::A, level);
                (d, PairTest::OneSample(o))
            }
            None => (None, PairTest::OneSample(OneSamplePair::none(Side::A))),
        },
        (false, true) => match b.first() {
            Some(&exact) => {
                let (d, o) = one_sample(a, exact, Side::B, level);
                (d, PairTest::OneSample(o))
            }
            None => (None, PairTest::OneSample(OneSamplePair::none(Side::B))),
        },
        (true, true) => (
            a.first().zip(b.first()).map(|(x, y)| y - x),
            PairTest::Exact,
        ),
    };
    Row {
        metric,
        context: label(ctx),
        context_values: ctx.to_vec(),
        kind: RowKind::Pair(Pair {
            m_a: la.m,
            m_b: lb.m,
            n_a: a.len(),
            n_b: b.len(),
            diff,
            resolution: coarser(la.resolution, lb.resolution),
            p_holm: None,
            test,
        }),
    }
}

/// The comparisons table: one row per [`Row`], a column for every field any kind has (null
/// where a kind has none; counts 0, flags false).
pub fn table(study: &StudyFile, rows: &[Row]) -> Result<Table, TableError> {
    let mut t = Table::new();
    let s = |g: &dyn Fn(&Row) -> String| Column::Str(rows.iter().map(|r| Some(g(r))).collect());
    let f = |g: &dyn Fn(&Row) -> Option<f64>| Column::F64(rows.iter().map(g).collect());
    let i =
        |g: &dyn Fn(&Row) -> usize| Column::I64(rows.iter().map(|r| Some(g(r) as i64)).collect());
    let b = |g: &dyn Fn(&Row) -> Option<bool>| Column::Bool(rows.iter().map(g).collect());
    // A pair's field, none for a trend.
    let pf = |g: &dyn Fn(&Pair) -> Option<f64>| f(&|r| r.pair().and_then(g));
    let welch = |g: &dyn Fn(&WelchPair) -> Option<f64>| {
        pf(&|p| match &p.test {
            PairTest::Welch(w) => g(w),
            _ => None,
        })
    };
    let one = |g: &dyn Fn(&OneSamplePair) -> Option<f64>| {
        pf(&|p| match &p.test {
            PairTest::OneSample(o) => g(o),
            _ => None,
        })
    };
    let tf = |g: &dyn Fn(&Trend) -> Option<f64>| f(&|r| r.trend().and_then(g));
    let det = |r: &Row| r.pair().map_or((false, false), Pair::deterministic);
    t.push("metric", s(&|r| r.metric.to_string()))?;
    t.push("comparison", s(&|r| r.comparison().name().to_string()))?;
    t.push("test", s(&|r| r.test().name().to_string()))?;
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
    t.push(
        "m_a",
        f(&|r| match &r.kind {
            RowKind::Pair(p) => Some(p.m_a),
            RowKind::Trend(t) => t.m_low,
        }),
    )?;
    t.push(
        "m_b",
        f(&|r| match &r.kind {
            RowKind::Pair(p) => Some(p.m_b),
            RowKind::Trend(t) => t.m_high,
        }),
    )?;
    t.push(
        "n_a",
        i(&|r| match &r.kind {
            RowKind::Pair(p) => p.n_a,
            RowKind::Trend(t) => t.n,
        }),
    )?;
    t.push("n_b", i(&|r| r.pair().map_or(0, |p| p.n_b)))?;
    t.push("deterministic_a", b(&|r| Some(det(r).0)))?;
    t.push("deterministic_b", b(&|r| Some(det(r).1)))?;
    t.push("diff_b_minus_a", pf(&|p| p.diff))?;
    t.push("diff_ci_low", pf(&|p| p.ci().0))?;
    t.push("diff_ci_high", pf(&|p| p.ci().1))?;
    t.push("p", f(&|r| r.p()))?;
    t.push("p_holm", pf(&|p| p.p_holm))?;
    t.push("welch_t", welch(&|w| w.t))?;
    t.push("welch_df", welch(&|w| w.df))?;
    t.push("welch_p", welch(&|w| w.p))?;
    t.push("one_sample_t", one(&|o| o.t))?;
    t.push(
        "paired_n",
        i(&|r| match r.pair().map(|p| &p.test) {
            Some(PairTest::Welch(w)) => w.paired_n,
            _ => 0,
        }),
    )?;
    t.push("paired_diff", welch(&|w| w.paired_diff))?;
    t.push("paired_t", welch(&|w| w.paired_t))?;
    t.push("paired_p", welch(&|w| w.paired_p))?;
    t.push("paired_p_holm", welch(&|w| w.paired_p_holm))?;
    t.push("mann_whitney_u", welch(&|w| w.mwu_u))?;
    t.push("mann_whitney_p", welch(&|w| w.mwu_p))?;
    t.push("wilcoxon_p", one(&|o| o.wilcoxon_p))?;
    t.push("hedges_g", pf(&|p| p.hedges_g()))?;
    t.push("resolution", pf(&|p| p.resolution))?;
    t.push(
        "below_resolution",
        b(&|r| r.pair().and_then(Pair::below_resolution)),
    )?;
    t.push(
        "verdict",
        s(&|r| {
            r.pair()
                .map_or(String::new(), |p| p.verdict().name().to_string())
        }),
    )?;
    t.push("spearman_rho", tf(&|t| t.rho))?;
    t.push("spearman_p", tf(&|t| t.p))?;
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::HeterogeneitySeed;
    use crate::record::{CompactRecord, Cost, MetricValue, RunRecord, Texts};
    use crate::report::comparison_rows::{Comparison, Test};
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
        let row = pair((0.0, &ga), (0.05, &gb));
        assert_eq!(
            (row.comparison(), row.test()),
            (Comparison::Pair, Test::OneSampleT)
        );
        let r = row.pair().unwrap();
        let PairTest::OneSample(o) = &r.test else {
            panic!("{r:?}")
        };
        assert_eq!((r.n_a, r.n_b), (1, 5));
        assert_eq!(r.deterministic(), (true, false));
        assert!((r.diff.unwrap() - 0.26).abs() < 1e-12);
        assert!((o.t.unwrap() - 2.525343242128887).abs() < 1e-9);
        assert!((r.p().unwrap() - 0.0649859103421206).abs() < 1e-9);
        assert!((r.ci().0.unwrap() + 0.02585251909870223).abs() < 1e-9);
        assert!((r.ci().1.unwrap() - 0.5458525190987022).abs() < 1e-9);
        assert!((o.wilcoxon_p.unwrap() - 0.125).abs() < 1e-12);
        // The same pair the other way round: b − a changes sign, the p does not.
        let row = pair((0.0, &gb), (0.05, &ga));
        let s = row.pair().unwrap();
        assert_eq!(s.deterministic(), (false, true));
        assert!((s.diff.unwrap() + 0.26).abs() < 1e-12);
        assert!((s.ci().0.unwrap() + 0.5458525190987022).abs() < 1e-9);
        assert!((s.p().unwrap() - r.p().unwrap()).abs() < 1e-15);
        // Resolution Δx = 1 mm against a difference of 0.26 (m): resolved.
        assert_eq!(r.below_resolution(), Some(false));
        // Two deterministic levels: the exact difference, no test.
        let other = compact(&[rec(0, 1.5, None)]);
        let gc = group(0.1, placed(&other), true);
        let row = pair((0.0, &ga), (0.1, &gc));
        let e = row.pair().unwrap();
        assert_eq!(row.test(), Test::Exact);
        assert_eq!(
            (e.diff, e.p(), e.deterministic()),
            (Some(0.5), None, (true, true))
        );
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
            let r = pair_row(m, &[], &level_of(m, 0.0, &ga), &level_of(m, mb, g), 0.95);
            r.pair().cloned().unwrap()
        };
        let r = row(&gn, 0.025);
        assert!((r.diff.unwrap() - 0.4e-6).abs() < 1e-15);
        assert!((r.resolution.unwrap() - du).abs() < 1e-18);
        assert_eq!(r.below_resolution(), Some(true));
        let r = row(&gf, 0.2);
        assert!((r.diff.unwrap() - 4e-6).abs() < 1e-15);
        assert_eq!(r.below_resolution(), Some(false));
    }
}
