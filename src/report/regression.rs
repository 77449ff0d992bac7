//! `regression.parquet` (issue 17 item 3): every metric regressed on the design parameters,
//! for any design, beside the pairwise comparisons.
//!
//! One fit per metric over every distinct run (a deterministic point counts once): least
//! squares (`crate::stats::ols`, t-based CIs, as statsmodels' `OLS`) for numbers, a logistic
//! regression (`crate::stats::logistic`, Wald CIs, as statsmodels' `Logit`) for yes/no
//! metrics. The predictors are the numeric axes of the plan that take at least two values
//! (grid axes, design ranges, bisection points included), main effects only, in axis order;
//! text and yes/no axes are left out (a dummy coding would need a reference level the study
//! does not name). Where a fit is impossible (too few runs, a constant predictor, separated
//! outcomes) the metric has one row with the reason.

use crate::record::Statistic;
use crate::report::groups::{Group, summarised};
use crate::stats::{Coefficient, Logistic, logistic, ols};
use crate::study::StudyFile;
use crate::table::{Column, Table, TableError};

/// One coefficient of one metric's fit.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The metric.
    pub metric: String,
    /// "ols" or "logistic".
    pub model: &'static str,
    /// "intercept" or the parameter key (empty on a row that explains a missing fit).
    pub term: String,
    /// The coefficient (per unit of the parameter).
    pub coefficient: Option<Coefficient>,
    /// Observations used.
    pub n: usize,
    /// Residual degrees of freedom (OLS).
    pub df_resid: Option<usize>,
    /// R² (OLS).
    pub r_squared: Option<f64>,
    /// Confidence level of the CIs.
    pub level: f64,
    /// Why there is no fit.
    pub note: String,
}

/// A fit's coefficients, residual df, R² and observations used.
type Fit = (Vec<Coefficient>, Option<usize>, Option<f64>, usize);

/// The numeric axes of the study that take at least two values: (axis index, key).
fn predictors<'a>(study: &'a StudyFile, groups: &[Group]) -> Vec<(usize, &'a str)> {
    study
        .grid
        .iter()
        .enumerate()
        .filter(|(i, _)| {
            let mut first: Option<f64> = None;
            let mut varies = false;
            for g in groups {
                match g.grid[*i].1.as_f64() {
                    Some(x) if first.is_some_and(|f| f != x) => varies = true,
                    Some(x) => first = first.or(Some(x)),
                    None => return false,
                }
            }
            varies
        })
        .map(|(i, (k, _))| (i, k.as_str()))
        .collect()
}

/// The rows of every metric's fit.
pub fn rows(study: &StudyFile, groups: &[Group]) -> Vec<Row> {
    let level = study.output_options.confidence_level;
    let preds = predictors(study, groups);
    let mut out = Vec::new();
    for m in summarised(study) {
        let (metric, is_flag) = (m.name, m.statistic == Statistic::Proportion);
        let mut cols: Vec<Vec<f64>> = vec![Vec::new(); preds.len()];
        let mut y = Vec::new();
        let mut flags = Vec::new();
        for g in groups {
            let xs: Vec<f64> = preds
                .iter()
                .map(|(i, _)| g.grid[*i].1.as_f64().unwrap_or(f64::NAN))
                .collect();
            let n = if is_flag {
                let f = g.flags(metric);
                let n = f.len();
                flags.extend(f);
                n
            } else {
                let v = g.values(metric);
                let n = v.len();
                y.extend(v);
                n
            };
            for (c, x) in cols.iter_mut().zip(&xs) {
                c.extend(std::iter::repeat_n(*x, n));
            }
        }
        let slices: Vec<&[f64]> = cols.iter().map(|c| c.as_slice()).collect();
        let base = Row {
            metric: metric.to_string(),
            model: if is_flag { "logistic" } else { "ols" },
            term: String::new(),
            coefficient: None,
            n: if is_flag { flags.len() } else { y.len() },
            df_resid: None,
            r_squared: None,
            level,
            note: String::new(),
        };
        if base.n == 0 {
            continue;
        }
        let terms = std::iter::once("intercept").chain(preds.iter().map(|(_, k)| *k));
        let fitted: Result<Fit, String> = if is_flag {
            match logistic(&flags, &slices, level) {
                Ok(Logistic::Fit(f)) => Ok((f.coefficients, None, None, f.n)),
                Ok(Logistic::Separated(s)) => Err(format!(
                    "separated ({:?}): no maximum-likelihood fit; see thresholds.parquet",
                    s.kind
                )),
                Err(e) => Err(format!("no fit: {e}")),
            }
        } else {
            ols(&y, &slices, level)
                .map(|f| (f.coefficients, Some(f.df_resid), f.r_squared, f.n))
                .map_err(|e| format!("no fit: {e}"))
        };
        match fitted {
            Ok((coefs, df, r2, n)) => {
                for (term, c) in terms.zip(coefs) {
                    out.push(Row {
                        term: term.to_string(),
                        coefficient: Some(c),
                        n,
                        df_resid: df,
                        r_squared: r2,
                        ..base.clone()
                    });
                }
            }
            Err(note) => out.push(Row { note, ..base }),
        }
    }
    out
}

/// The table: metric, model, term, estimate, se, ci_low, ci_high, stat, p, n, df_resid,
/// r_squared, level, note.
pub fn table(rows: &[Row]) -> Result<Table, TableError> {
    let mut t = Table::new();
    let s = |g: &dyn Fn(&Row) -> String| Column::Str(rows.iter().map(|r| Some(g(r))).collect());
    let f = |g: &dyn Fn(&Row) -> Option<f64>| Column::F64(rows.iter().map(g).collect());
    let c = |g: &dyn Fn(&Coefficient) -> Option<f64>| {
        Column::F64(
            rows.iter()
                .map(|r| r.coefficient.as_ref().and_then(g))
                .collect(),
        )
    };
    t.push("metric", s(&|r| r.metric.clone()))?;
    t.push("model", s(&|r| r.model.to_string()))?;
    t.push("term", s(&|r| r.term.clone()))?;
    t.push("estimate", c(&|c| Some(c.estimate)))?;
    t.push("se", c(&|c| Some(c.se)))?;
    t.push("ci_low", c(&|c| c.ci_low))?;
    t.push("ci_high", c(&|c| c.ci_high))?;
    t.push("stat", c(&|c| c.stat))?;
    t.push("p", c(&|c| c.p))?;
    t.push(
        "n",
        Column::I64(rows.iter().map(|r| Some(r.n as i64)).collect()),
    )?;
    t.push(
        "df_resid",
        Column::I64(rows.iter().map(|r| r.df_resid.map(|d| d as i64)).collect()),
    )?;
    t.push("r_squared", f(&|r| r.r_squared))?;
    t.push("level", f(&|r| Some(r.level)))?;
    t.push("note", s(&|r| r.note.clone()))?;
    Ok(t)
}
