//! The rows of `comparisons.parquet` as types (SPEC §4–5): a pair of heterogeneity levels,
//! compared by the test its levels allow (Welch, one-sample t, or exact), or the monotone
//! trend over every level (Spearman). Each kind carries the fields it has; the names
//! `pair`/`trend` and `welch`/`one-sample t`/`exact`/`spearman` exist only in the table.

use crate::common::Value;

/// What a row compares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Comparison {
    /// Two heterogeneity levels.
    Pair,
    /// The metric against M over every level.
    Trend,
}

impl Comparison {
    /// The name in `comparisons.parquet`'s `comparison` column.
    pub fn name(self) -> &'static str {
        match self {
            Comparison::Pair => "pair",
            Comparison::Trend => "trend",
        }
    }
}

/// A row's primary test.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Test {
    /// Welch's two-sample t (two random levels).
    Welch,
    /// The one-sample t against a deterministic level's exact value.
    OneSampleT,
    /// Two deterministic levels: the exact difference, no test.
    Exact,
    /// Spearman's ρ of the metric against M (trends).
    Spearman,
}

impl Test {
    /// The name in `comparisons.parquet`'s `test` column.
    pub fn name(self) -> &'static str {
        match self {
            Test::Welch => "welch",
            Test::OneSampleT => "one-sample t",
            Test::Exact => "exact",
            Test::Spearman => "spearman",
        }
    }
}

/// One comparison of one metric in one context (the other grid axes' values).
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The metric.
    pub metric: &'static str,
    /// The other grid axes' values, e.g. "load=2000000".
    pub context: String,
    /// The same as (key, value).
    pub context_values: Vec<(String, Value)>,
    /// A pair or a trend, with what it measured.
    pub kind: RowKind,
}

/// A pair or a trend.
#[derive(Debug, Clone, PartialEq)]
pub enum RowKind {
    /// Two levels M_a < M_b.
    Pair(Pair),
    /// Every level.
    Trend(Trend),
}

impl Row {
    /// What it compares.
    pub fn comparison(&self) -> Comparison {
        match self.kind {
            RowKind::Pair(_) => Comparison::Pair,
            RowKind::Trend(_) => Comparison::Trend,
        }
    }

    /// Its primary test.
    pub fn test(&self) -> Test {
        match &self.kind {
            RowKind::Pair(p) => p.test.test(),
            RowKind::Trend(_) => Test::Spearman,
        }
    }

    /// The pair, if it is one.
    pub fn pair(&self) -> Option<&Pair> {
        match &self.kind {
            RowKind::Pair(p) => Some(p),
            RowKind::Trend(_) => None,
        }
    }

    /// The trend, if it is one.
    pub fn trend(&self) -> Option<&Trend> {
        match &self.kind {
            RowKind::Trend(t) => Some(t),
            RowKind::Pair(_) => None,
        }
    }

    /// The primary test's two-sided p (none for an exact pair).
    pub fn p(&self) -> Option<f64> {
        match &self.kind {
            RowKind::Pair(p) => p.p(),
            RowKind::Trend(t) => t.p,
        }
    }
}

/// Two heterogeneity levels of one context, a the smaller M.
#[derive(Debug, Clone, PartialEq)]
pub struct Pair {
    /// M of level a.
    pub m_a: f64,
    /// M of level b.
    pub m_b: f64,
    /// Distinct runs with a value at level a.
    pub n_a: usize,
    /// Distinct runs with a value at level b.
    pub n_b: usize,
    /// b − a.
    pub diff: Option<f64>,
    /// The metric's resolution for this pair (the coarser of the two levels').
    pub resolution: Option<f64>,
    /// The primary test's p, Holm-adjusted over the metric's pairs.
    pub p_holm: Option<f64>,
    /// The test the levels allow, with its results.
    pub test: PairTest,
}

impl Pair {
    /// The primary test's two-sided p.
    pub fn p(&self) -> Option<f64> {
        match &self.test {
            PairTest::Welch(w) => w.p,
            PairTest::OneSample(o) => o.p,
            PairTest::Exact => None,
        }
    }

    /// The CI of b − a (none for an exact pair).
    pub fn ci(&self) -> (Option<f64>, Option<f64>) {
        match &self.test {
            PairTest::Welch(w) => (w.ci_low, w.ci_high),
            PairTest::OneSample(o) => (o.ci_low, o.ci_high),
            PairTest::Exact => (None, None),
        }
    }

    /// Whether level a and level b are each one deterministic run.
    pub fn deterministic(&self) -> (bool, bool) {
        match &self.test {
            PairTest::Welch(_) => (false, false),
            PairTest::OneSample(o) => (o.exact == Side::A, o.exact == Side::B),
            PairTest::Exact => (true, true),
        }
    }

    /// Hedges' g of b − a (one-sample for a one-sample pair).
    pub fn hedges_g(&self) -> Option<f64> {
        match &self.test {
            PairTest::Welch(w) => w.hedges_g,
            PairTest::OneSample(o) => o.hedges_g,
            PairTest::Exact => None,
        }
    }

    /// Whether |b − a| is below the resolution: then not a finding, whatever its p.
    pub fn below_resolution(&self) -> Option<bool> {
        self.diff.zip(self.resolution).map(|(d, r)| d.abs() < r)
    }

    /// What a significant difference means against the metric's resolution r: a finding only
    /// when its whole CI lies outside the band (−r, r); a point estimate beyond r whose CI
    /// reaches into the band is not resolved (the lattice cannot tell it from no change).
    pub fn verdict(&self) -> Verdict {
        if self.below_resolution() == Some(true) {
            return Verdict::BelowResolution;
        }
        match (self.resolution, self.ci()) {
            (Some(r), (Some(lo), Some(hi))) if lo < r && hi > -r => Verdict::NotResolved,
            _ => Verdict::Finding,
        }
    }
}

/// A pair's difference judged against the metric's resolution ([`Pair::verdict`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// |b − a| is smaller than the resolution.
    BelowResolution,
    /// |b − a| exceeds the resolution, but its CI reaches into the band (−r, r).
    NotResolved,
    /// The CI lies outside the resolution band (or the metric has no resolution).
    Finding,
}

impl Verdict {
    /// The verdict as the report and `comparisons.parquet` write it.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::BelowResolution => "below resolution",
            Verdict::NotResolved => "not resolved (CI reaches the resolution band)",
            Verdict::Finding => "finding",
        }
    }
}

/// The test of a pair and what it measured.
#[derive(Debug, Clone, PartialEq)]
pub enum PairTest {
    /// Two random levels (boxed: the largest kind by far).
    Welch(Box<WelchPair>),
    /// A random level against a deterministic level's exact value.
    OneSample(OneSamplePair),
    /// Two deterministic levels: the exact difference, no test.
    Exact,
}

impl PairTest {
    /// The test's name.
    pub fn test(&self) -> Test {
        match self {
            PairTest::Welch(_) => Test::Welch,
            PairTest::OneSample(_) => Test::OneSampleT,
            PairTest::Exact => Test::Exact,
        }
    }
}

/// Two random levels: Welch's difference of means, the seed-paired t, Mann–Whitney, Hedges' g.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WelchPair {
    /// Welch CI of b − a.
    pub ci_low: Option<f64>,
    /// Welch CI of b − a.
    pub ci_high: Option<f64>,
    /// Welch t.
    pub t: Option<f64>,
    /// Welch df.
    pub df: Option<f64>,
    /// Welch p.
    pub p: Option<f64>,
    /// Seed-paired runs.
    pub paired_n: usize,
    /// Mean paired difference.
    pub paired_diff: Option<f64>,
    /// Paired t.
    pub paired_t: Option<f64>,
    /// Paired p.
    pub paired_p: Option<f64>,
    /// Holm-adjusted paired p over the metric's pairs.
    pub paired_p_holm: Option<f64>,
    /// Mann–Whitney U of level a.
    pub mwu_u: Option<f64>,
    /// Mann–Whitney p.
    pub mwu_p: Option<f64>,
    /// Hedges' g (b − a).
    pub hedges_g: Option<f64>,
}

/// Which level of a pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// Level a (the smaller M).
    A,
    /// Level b.
    B,
}

/// A random level against a deterministic level's exact value.
#[derive(Debug, Clone, PartialEq)]
pub struct OneSamplePair {
    /// The deterministic level.
    pub exact: Side,
    /// CI of b − a.
    pub ci_low: Option<f64>,
    /// CI of b − a.
    pub ci_high: Option<f64>,
    /// One-sample t, signed as b − a.
    pub t: Option<f64>,
    /// One-sample t p.
    pub p: Option<f64>,
    /// Wilcoxon signed-rank p against the exact value.
    pub wilcoxon_p: Option<f64>,
    /// One-sample Hedges' g, signed as b − a.
    pub hedges_g: Option<f64>,
}

impl OneSamplePair {
    /// Nothing measured (the deterministic level has no value).
    pub fn none(exact: Side) -> OneSamplePair {
        OneSamplePair {
            exact,
            ci_low: None,
            ci_high: None,
            t: None,
            p: None,
            wilcoxon_p: None,
            hedges_g: None,
        }
    }
}

/// Spearman's ρ of the metric against M over every level of a context, each distinct run
/// once.
#[derive(Debug, Clone, PartialEq)]
pub struct Trend {
    /// The smallest M.
    pub m_low: Option<f64>,
    /// The largest M.
    pub m_high: Option<f64>,
    /// Distinct runs with a value, over all levels.
    pub n: usize,
    /// Spearman ρ.
    pub rho: Option<f64>,
    /// Spearman p.
    pub p: Option<f64>,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The beam's |lateral offset| at M = 20 % against M = 0 (results/paper-beam): 1.3 mm
    /// with CI [0.66, 1.9] mm against a 1 mm resolution.
    fn offset_pair(diff: f64, lo: f64, hi: f64) -> Pair {
        Pair {
            m_a: 0.0,
            m_b: 0.2,
            n_a: 1,
            n_b: 10,
            diff: Some(diff),
            resolution: Some(1e-3),
            p_holm: Some(0.01),
            test: PairTest::OneSample(OneSamplePair {
                ci_low: Some(lo),
                ci_high: Some(hi),
                p: Some(0.001),
                ..OneSamplePair::none(Side::A)
            }),
        }
    }

    #[test]
    fn a_finding_needs_its_whole_interval_outside_the_resolution_band() {
        let overlaps = offset_pair(1.3e-3, 0.66e-3, 1.9e-3);
        assert_eq!(overlaps.verdict(), Verdict::NotResolved);
        let clear = offset_pair(1.3e-3, 1.05e-3, 1.55e-3);
        assert_eq!(clear.verdict(), Verdict::Finding);
        let negative = offset_pair(-1.3e-3, -1.55e-3, -1.05e-3);
        assert_eq!(negative.verdict(), Verdict::Finding);
        let below = offset_pair(0.8e-3, 0.5e-3, 1.1e-3);
        assert_eq!(below.verdict(), Verdict::BelowResolution);
        // A metric without a resolution (the peak load) is judged by its test alone.
        let peak = Pair {
            resolution: None,
            ..offset_pair(-0.92, -1.14, -0.70)
        };
        assert_eq!(peak.verdict(), Verdict::Finding);
    }
}
