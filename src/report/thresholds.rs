//! `thresholds.parquet` (issue 17 item 3): the load (or another key) at which a yes/no
//! metric such as `branched` turns on, per value of the other grid axes.
//!
//! - Random groups (M > 0): a logistic regression of the outcome on the key (and on the
//!   design's other continuous ranges, e.g. a Sobol M, together), one observation per
//!   distinct run; the threshold x_p where P = p (50 % and `[output] threshold_probability`)
//!   with its delta-method CI (`crate::stats::LogitFit::threshold`, as R's `MASS::dose.p`).
//!   A joint fit reports x_p at five values across each other range, the rest at their
//!   midpoints.
//! - Deterministic groups (M = 0: no randomness, so no MLE): the bracket, the highest key
//!   value that does not turn on and the lowest that does (`crate::study::bracket`); the
//!   threshold lies inside (`level` 1) if the outcome is monotone in the key, which a
//!   deterministic run near its threshold need not be; `threshold` is its midpoint. Bisection
//!   (`[design] bisection`) narrows it. A random group whose outcomes separate has no MLE
//!   either: its bracket is reported with no level (it holds only for these seeds).
//!
//! `kind` says which a row is ([`Kind`]): "logistic" or "bracket" in the table.

use crate::common::Value;
use crate::record::Statistic;
use crate::report::groups::{Group, summarised};
use crate::stats::{FitError, Logistic, LogitFit, logistic};
use crate::study::{Bracket, StudyFile, bracket};
use crate::table::{Column, Table, TableError};

/// How a row's threshold was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// From a logistic fit of a random group (x_p with its delta-method CI), or the failed
    /// attempt at one (its note says why).
    Logistic,
    /// The bracket of the highest key value that did not turn on and the lowest that did.
    Bracket,
}

impl Kind {
    /// The `kind` value of `thresholds.parquet` and the report.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Logistic => "logistic",
            Kind::Bracket => "bracket",
        }
    }
}

/// One row of `thresholds.parquet`.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The yes/no metric.
    pub metric: String,
    /// The other axes' values of the group and, for a joint fit, the values of the other
    /// predictors at which the threshold is evaluated.
    pub context: Vec<(String, Value)>,
    /// P(outcome) at the threshold.
    pub probability: f64,
    /// The threshold (bracket: its midpoint; `None` where the runs do not bracket it).
    pub threshold: Option<f64>,
    /// Lower end of the CI, or the bracket's lower end.
    pub ci_low: Option<f64>,
    /// Upper end of the CI, or the bracket's upper end.
    pub ci_high: Option<f64>,
    /// Delta-method standard error (logistic rows).
    pub se: Option<f64>,
    /// Confidence of [ci_low, ci_high]: the study's level, 1 for a deterministic bracket,
    /// none for the bracket of separated random runs.
    pub level: Option<f64>,
    /// Observations (distinct runs with a value).
    pub n: usize,
    /// Of those, with outcome 1.
    pub n_ones: usize,
    /// A fit or a bracket.
    pub kind: Kind,
    /// The predictors of the fit, `+`-joined (the key first).
    pub predictors: String,
    /// Why a value is missing, or what to know about it.
    pub note: String,
}

/// A group's data and fit, for the figure.
#[derive(Debug, Clone)]
pub struct Fitted {
    /// The metric.
    pub metric: String,
    /// The group's label.
    pub label: String,
    /// Per design point: (key value, outcomes 1, observations, deterministic).
    pub data: Vec<(f64, u64, u64, bool)>,
    /// The logistic fit (random groups with an MLE).
    pub fit: Option<LogitFit>,
    /// For a joint fit: the other predictors' names and their (low, high) ranges.
    pub others: Vec<(String, f64, f64)>,
    /// Indices of this group's rows in the row list.
    pub rows: Vec<usize>,
}

/// The discrete axes' values of a group of grid points, and the points.
type Set<'a, 'b> = (Vec<(String, Value)>, Vec<&'a Group<'b>>);

/// Thresholds of every yes/no metric of the study over its threshold key, and the data of
/// their figure. Empty when the study has no threshold key on its axes.
pub fn rows(study: &StudyFile, groups: &[Group]) -> (Vec<Row>, Vec<Fitted>) {
    let mut out = (Vec::new(), Vec::new());
    let Some(key) = study.threshold_key() else {
        return out;
    };
    let Some(kb) = study.grid.iter().position(|(k, _)| k == key) else {
        return out;
    };
    let others: Vec<(usize, String, f64, f64)> = study
        .design
        .ranges
        .iter()
        .filter(|r| r.key != key)
        .filter_map(|r| {
            let i = study.grid.iter().position(|(k, _)| *k == r.key)?;
            Some((i, r.key.clone(), r.low, r.high))
        })
        .collect();
    let discrete: Vec<usize> = (0..study.grid.len())
        .filter(|i| *i != kb && !others.iter().any(|o| o.0 == *i))
        .collect();
    // Groups of the discrete axes' values, in first-seen order.
    let mut sets: Vec<Set> = Vec::new();
    let mut at: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
    for g in groups {
        let ctx: Vec<(String, Value)> = discrete.iter().map(|&i| g.grid[i].clone()).collect();
        let id = crate::report::groups::label(&ctx);
        match at.get(&id) {
            Some(&k) => sets[k].1.push(g),
            None => {
                at.insert(id, sets.len());
                sets.push((ctx, vec![g]));
            }
        }
    }
    let level = study.output_options.confidence_level;
    let mut probs = vec![crate::stats::DEFAULT_THRESHOLD_P];
    if let Some(p) = study.output_options.threshold_probability
        && p != probs[0]
    {
        probs.push(p);
    }
    let predictors: Vec<&str> = std::iter::once(key)
        .chain(others.iter().map(|o| o.1.as_str()))
        .collect();
    let spec = Spec {
        kb,
        others: &others,
        probs: &probs,
        level,
        predictors: predictors.join(" + "),
    };
    let flags = summarised(study)
        .into_iter()
        .filter(|m| m.statistic == Statistic::Proportion);
    for metric in flags {
        for (ctx, members) in &sets {
            let f = group_rows(&spec, metric.name, ctx, members, &mut out.0);
            out.1.push(f);
        }
    }
    out
}

/// What every group shares.
struct Spec<'a> {
    kb: usize,
    others: &'a [(usize, String, f64, f64)],
    probs: &'a [f64],
    level: f64,
    predictors: String,
}

fn group_rows(
    s: &Spec,
    metric: &str,
    ctx: &[(String, Value)],
    members: &[&Group],
    rows: &mut Vec<Row>,
) -> Fitted {
    let mut y = Vec::new();
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); 1 + s.others.len()];
    let mut data = Vec::new();
    for g in members {
        let x = g.grid[s.kb].1.as_f64().unwrap_or(f64::NAN);
        let flags = g.flags(metric);
        data.push((
            x,
            flags.iter().filter(|b| **b).count() as u64,
            flags.len() as u64,
            g.deterministic,
        ));
        for f in flags {
            y.push(f);
            cols[0].push(x);
            for (j, o) in s.others.iter().enumerate() {
                cols[j + 1].push(g.grid[o.0].1.as_f64().unwrap_or(f64::NAN));
            }
        }
    }
    data.sort_by(|a, b| a.0.total_cmp(&b.0));
    let n = y.len();
    let n_ones = y.iter().filter(|b| **b).count();
    let base = Row {
        metric: metric.to_string(),
        context: ctx.to_vec(),
        probability: 0.5,
        threshold: None,
        ci_low: None,
        ci_high: None,
        se: None,
        level: None,
        n,
        n_ones,
        kind: Kind::Bracket,
        predictors: s.predictors.clone(),
        note: String::new(),
    };
    let first = rows.len();
    let mut fit = None;
    let deterministic = !members.is_empty() && members.iter().all(|g| g.deterministic);
    if deterministic {
        let obs: Vec<(f64, bool)> = cols[0].iter().copied().zip(y.iter().copied()).collect();
        for &p in s.probs {
            rows.push(bracket_row(&base, p, bracket(&obs), Some(1.0)));
        }
    } else {
        let preds: Vec<&[f64]> = cols.iter().map(|c| c.as_slice()).collect();
        match logistic(&y, &preds, s.level) {
            Ok(Logistic::Fit(f)) => {
                for &p in s.probs {
                    for at in evaluation_points(s.others) {
                        rows.push(logistic_row(&base, &f, p, &at, s, &cols[0]));
                    }
                }
                fit = Some(f);
            }
            Ok(Logistic::Separated(sep)) => {
                let obs: Vec<(f64, bool)> =
                    cols[0].iter().copied().zip(y.iter().copied()).collect();
                let b = bracket(&obs);
                let why = match (b, s.others.is_empty()) {
                    (Bracket::Overlap { .. }, true) => {
                        "separated with the outcome falling as the key grows"
                    }
                    (Bracket::Overlap { .. }, false) => {
                        "separated by the key together with the other predictors"
                    }
                    _ => "separated",
                };
                for &p in s.probs {
                    // Random runs: where the share of ones crosses p, not where the last zero
                    // and the first one fall (both can sit at one value run several times).
                    let shares = match b {
                        Bracket::Overlap { .. } => b,
                        _ => share_bracket(&obs, p),
                    };
                    let mut r = bracket_row(&base, p, shares, None);
                    r.note = format!(
                        "{why} ({:?}): no maximum-likelihood fit; between the largest value run \
                         whose share of ones is below p and the next, where it is p or more \
                         (these runs only; more seeds or points near it give a fit)",
                        sep.kind
                    );
                    rows.push(r);
                }
            }
            Err(e) => {
                for &p in s.probs {
                    rows.push(Row {
                        probability: p,
                        kind: Kind::Logistic,
                        note: fit_note(&e),
                        ..base.clone()
                    });
                }
            }
        }
    }
    Fitted {
        metric: metric.to_string(),
        label: crate::report::present::grid_label(ctx),
        data,
        fit,
        others: s.others.iter().map(|o| (o.1.clone(), o.2, o.3)).collect(),
        rows: (first..rows.len()).collect(),
    }
}

fn fit_note(e: &FitError) -> String {
    format!("no logistic fit: {e}")
}

/// The values of the other predictors at which a joint fit's threshold is reported: five
/// across each range with the others at their midpoints (one empty point without others).
fn evaluation_points(others: &[(usize, String, f64, f64)]) -> Vec<Vec<(String, f64)>> {
    if others.is_empty() {
        return vec![Vec::new()];
    }
    let mid: Vec<f64> = others.iter().map(|o| 0.5 * (o.2 + o.3)).collect();
    let mut out = Vec::new();
    for (j, o) in others.iter().enumerate() {
        for k in 0..5 {
            let v = o.2 + (o.3 - o.2) * k as f64 / 4.0;
            out.push(
                others
                    .iter()
                    .enumerate()
                    .map(|(i, oi)| (oi.1.clone(), if i == j { v } else { mid[i] }))
                    .collect(),
            );
        }
    }
    out
}

fn logistic_row(
    base: &Row,
    f: &LogitFit,
    p: f64,
    at: &[(String, f64)],
    s: &Spec,
    x: &[f64],
) -> Row {
    let vals: Vec<f64> = at.iter().map(|(_, v)| *v).collect();
    let mut context = base.context.clone();
    context.extend(at.iter().map(|(k, v)| (k.clone(), Value::Float(*v))));
    let mut r = Row {
        probability: p,
        kind: Kind::Logistic,
        level: Some(s.level),
        context,
        ..base.clone()
    };
    match f.threshold(p, &vals) {
        Some(t) => {
            r.threshold = Some(t.x);
            r.se = Some(t.se);
            r.ci_low = t.ci_low;
            r.ci_high = t.ci_high;
            let (lo, hi) = x
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(*v), b.max(*v))
                });
            let mut notes = Vec::new();
            if f.coefficients[1].estimate < 0.0 {
                notes.push("the probability falls as the key grows".to_string());
            }
            if t.x < lo || t.x > hi {
                notes.push(format!(
                    "extrapolated: outside the observed range [{lo}, {hi}]"
                ));
            }
            r.note = notes.join("; ");
        }
        None => r.note = "no threshold: the fitted slope is 0".into(),
    }
    r
}

/// Where the share of ones among the runs at each value of the key crosses p (the outcome
/// rising with the key): between the largest value below the first one whose share is p or
/// more, and that one. Separated random runs can have zeros and ones at the same value (9 of
/// 10 seeds on), where the last-zero/first-one bracket of deterministic runs is a point.
fn share_bracket(obs: &[(f64, bool)], p: f64) -> Bracket {
    let mut at: Vec<(f64, usize, usize)> = Vec::new();
    let mut sorted: Vec<(f64, bool)> = obs.iter().copied().filter(|(x, _)| x.is_finite()).collect();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (x, y) in sorted {
        match at.last_mut() {
            Some(last) if last.0 == x => {
                last.1 += 1;
                last.2 += y as usize;
            }
            _ => at.push((x, 1, y as usize)),
        }
    }
    let first = at.iter().position(|&(_, n, k)| k as f64 >= p * n as f64);
    match first {
        None if at.is_empty() => Bracket::Empty,
        None => Bracket::Above {
            low: at[at.len() - 1].0,
        },
        Some(0) => Bracket::Below { high: at[0].0 },
        Some(i) => Bracket::Between {
            low: at[i - 1].0,
            high: at[i].0,
        },
    }
}

fn bracket_row(base: &Row, p: f64, b: Bracket, level: Option<f64>) -> Row {
    let mut r = Row {
        probability: p,
        kind: Kind::Bracket,
        level,
        ..base.clone()
    };
    match b {
        Bracket::Between { low, high } => {
            r.threshold = Some(0.5 * (low + high));
            r.ci_low = Some(low);
            r.ci_high = Some(high);
            if level.is_some() {
                r.note = "deterministic: the outcome changes in [ci_low, ci_high] (the threshold, if the \
                          outcome is monotone in the key); threshold is its midpoint"
                    .into();
            }
        }
        Bracket::Above { low } => {
            r.ci_low = Some(low);
            r.note = "never on: the threshold lies above the highest value run".into();
        }
        Bracket::Below { high } => {
            r.ci_high = Some(high);
            r.note = "always on: the threshold lies below the lowest value run".into();
        }
        Bracket::Overlap {
            lowest_one,
            highest_zero,
        } => {
            r.ci_low = Some(lowest_one);
            r.ci_high = Some(highest_zero);
            r.note = "not monotone in the key: the outcome switches more than once between \
                      ci_low and ci_high"
                .into();
        }
        Bracket::Empty => r.note = "no observations".into(),
    }
    r
}

/// The table: metric, the other axes (one column each), probability, threshold, ci_low,
/// ci_high, se, level, n, n_ones, kind, predictors, note.
pub fn table(study: &StudyFile, rows: &[Row]) -> Result<Table, TableError> {
    let mut t = Table::new();
    let s = |g: &dyn Fn(&Row) -> String| Column::Str(rows.iter().map(|r| Some(g(r))).collect());
    let f = |g: &dyn Fn(&Row) -> Option<f64>| Column::F64(rows.iter().map(g).collect());
    let i =
        |g: &dyn Fn(&Row) -> usize| Column::I64(rows.iter().map(|r| Some(g(r) as i64)).collect());
    t.push("metric", s(&|r| r.metric.clone()))?;
    let key = study.threshold_key().unwrap_or_default();
    for (k, vals) in study.grid.iter().filter(|(k, _)| k != key) {
        let get = |r: &Row| {
            r.context
                .iter()
                .find(|(c, _)| c == k)
                .map(|(_, v)| v.clone())
        };
        let col = match vals.first() {
            Some(Value::Text(_)) => Column::Str(
                rows.iter()
                    .map(|r| match get(r) {
                        Some(Value::Text(t)) => Some(t),
                        _ => None,
                    })
                    .collect(),
            ),
            Some(Value::Bool(_)) => Column::Bool(
                rows.iter()
                    .map(|r| match get(r) {
                        Some(Value::Bool(b)) => Some(b),
                        _ => None,
                    })
                    .collect(),
            ),
            _ => Column::F64(
                rows.iter()
                    .map(|r| get(r).and_then(|v| v.as_f64()))
                    .collect(),
            ),
        };
        t.push(k, col)?;
    }
    t.push("key", s(&|_| key.to_string()))?;
    t.push("probability", f(&|r| Some(r.probability)))?;
    t.push("threshold", f(&|r| r.threshold))?;
    t.push("ci_low", f(&|r| r.ci_low))?;
    t.push("ci_high", f(&|r| r.ci_high))?;
    t.push("se", f(&|r| r.se))?;
    t.push("level", f(&|r| r.level))?;
    t.push("n", i(&|r| r.n))?;
    t.push("n_ones", i(&|r| r.n_ones))?;
    t.push("kind", s(&|r| r.kind.name().to_string()))?;
    t.push("predictors", s(&|r| r.predictors.clone()))?;
    t.push("note", s(&|r| r.note.clone()))?;
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::share_bracket;
    use crate::study::Bracket;

    // 10 seeds at 2 MPa all off, 9 of 10 on at 4 MPa (the plate at M = 5 %): P = ½ is
    // crossed between 2 and 4, not at 4 (where the last zero and the first one both fall).
    #[test]
    fn the_share_of_ones_brackets_a_separated_random_threshold() {
        let mut obs: Vec<(f64, bool)> = (0..10).map(|_| (2.0, false)).collect();
        obs.extend((0..10).map(|k| (4.0, k != 3)));
        assert!(
            matches!(share_bracket(&obs, 0.5), Bracket::Between { low, high } if low == 2.0 && high == 4.0)
        );
        // p above the largest share: above the highest value run.
        assert!(matches!(share_bracket(&obs, 0.95), Bracket::Above { low } if low == 4.0));
        // Every share ≥ p: below the lowest.
        assert!(
            matches!(share_bracket(&[(1.0, true), (2.0, true)], 0.5), Bracket::Below { high } if high == 1.0)
        );
        assert!(matches!(share_bracket(&[], 0.5), Bracket::Empty));
    }
}
