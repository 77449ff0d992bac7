//! Reading a suite file's cases and series into studies: the key checks on top of the study
//! file's ([`Ctx`]), a case's keys, a series' refinement and quantities; the study each case
//! runs is built and planned in `case`.

mod case;

use crate::record::MetricSet;
use crate::study::keys::{Ctx, StudyError, flatten_keys};
use crate::study::suite::{CASE_KEYS, Case, Expect, HEALTH, REFINABLE, SERIES_KEYS, Series, Suite};
use case::{CaseSpec, Level, plan_case};

pub(super) fn number(v: &toml::Value) -> Option<f64> {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

/// The suite's checks on top of the study file's key-path errors (study::file::Ctx; a suite's
/// key paths are written out in full, so its prefix is empty).
impl Ctx<'_> {
    pub(super) fn keys(&self, t: &toml::Table, at: &str, valid: &[&str]) -> Result<(), StudyError> {
        match t.keys().find(|k| !valid.contains(&k.as_str())) {
            Some(k) => Err(self.unknown(&format!("{at}.{k}"), valid)),
            None => Ok(()),
        }
    }

    pub(super) fn text(
        &self,
        t: &toml::Table,
        at: &str,
        k: &str,
    ) -> Result<Option<String>, StudyError> {
        match t.get(k) {
            None => Ok(None),
            Some(toml::Value::String(s)) => Ok(Some(s.clone())),
            Some(_) => Err(self.err(&format!("{at}.{k}"), "expected a string")),
        }
    }

    pub(super) fn positive(
        &self,
        t: &toml::Table,
        at: &str,
        k: &str,
        default: f64,
    ) -> Result<f64, StudyError> {
        match t.get(k) {
            None => Ok(default),
            Some(v) => number(v)
                .filter(|x| x.is_finite() && *x > 0.0)
                .ok_or_else(|| self.err(&format!("{at}.{k}"), "expected a positive number")),
        }
    }

    fn strings(
        &self,
        t: &toml::Table,
        at: &str,
        k: &str,
    ) -> Result<Option<Vec<String>>, StudyError> {
        let Some(v) = t.get(k) else { return Ok(None) };
        let path = format!("{at}.{k}");
        let arr = v
            .as_array()
            .filter(|a| !a.is_empty())
            .ok_or_else(|| self.err(&path, "expected a non-empty list of strings"))?;
        arr.iter()
            .map(|x| {
                x.as_str()
                    .map(str::to_string)
                    .ok_or_else(|| self.err(&path, "expected a list of strings"))
            })
            .collect::<Result<Vec<_>, _>>()
            .map(Some)
    }
}

/// The `set` table of a case: full parameter keys, one value each (a quoted dotted key or a
/// nested table, as in a study's `[grid]`).
fn set_table(
    ctx: &Ctx,
    t: &toml::Table,
    at: &str,
) -> Result<Vec<(String, toml::Value)>, StudyError> {
    let Some(v) = t.get("set") else {
        return Ok(Vec::new());
    };
    let tab = v.as_table().ok_or_else(|| {
        ctx.err(
            &format!("{at}.set"),
            "expected a table of parameter = value",
        )
    })?;
    let out: Vec<(String, toml::Value)> = flatten_keys(tab)
        .into_iter()
        .map(|(k, v)| (k, v.clone()))
        .collect();
    for (k, _) in &out {
        let sec = k.split('.').next().unwrap_or("");
        if !k.contains('.') && !["load", "M", "heterogeneity"].contains(&k.as_str()) {
            return Err(ctx.err(
                &format!("{at}.set.{k}"),
                "not a parameter key: a full key such as scene.spacing, or one of the short names load, M, heterogeneity",
            ));
        }
        if k.contains('.')
            && ![
                "scene",
                "material",
                "heterogeneity",
                "loading",
                "solver",
                "metrics",
            ]
            .contains(&sec)
        {
            return Err(ctx.err(
                &format!("{at}.set.{k}"),
                "not a parameter key: they start with scene., material., heterogeneity., loading., solver. or metrics.",
            ));
        }
    }
    Ok(out)
}

impl Suite {
    pub(super) fn add_case(
        &mut self,
        ctx: &Ctx,
        t: &toml::Table,
        at: &str,
        name: String,
        base_seed: i64,
        timeout: Option<&toml::Value>,
    ) -> Result<(), StudyError> {
        ctx.keys(t, at, &CASE_KEYS)?;
        let scene = ctx
            .text(t, at, "scene")?
            .ok_or_else(|| ctx.err(&format!("{at}.scene"), "is required"))?;
        let expect_text = ctx
            .text(t, at, "expect")?
            .unwrap_or_else(|| "stable".into());
        let expect = Expect::parse(&expect_text).ok_or_else(|| {
            ctx.err(
                &format!("{at}.expect"),
                format!("`{expect_text}` is not one of stable, refused, unstable, conserves"),
            )
        })?;
        let seeds = seeds(ctx, t, at)?;
        let metrics = with_health(ctx.strings(t, at, "metrics")?.unwrap_or_default());
        MetricSet::parse(metrics.iter().map(String::as_str))
            .map_err(|e| ctx.err(&format!("{at}.metrics"), e.to_string()))?;
        let spec = CaseSpec {
            dir: name.clone(),
            scene: &scene,
            seeds,
            base_seed,
            timeout,
            set: set_table(ctx, t, at)?,
            metrics,
            snapshots: t.get("snapshots"),
        };
        let planned = plan_case(ctx, &spec, &self.output, at, None)?;
        if let Err(e) = &planned
            && expect != Expect::Refused
        {
            return Err(e.clone());
        }
        self.cases.push(Case {
            name,
            scene,
            about: ctx.text(t, at, "about")?.unwrap_or_default(),
            expect: Some(expect),
            level: None,
            series: None,
            planned,
        });
        Ok(())
    }

    pub(super) fn add_series(
        &mut self,
        ctx: &Ctx,
        t: &toml::Table,
        at: &str,
        name: String,
        base_seed: i64,
        timeout: Option<&toml::Value>,
    ) -> Result<(), StudyError> {
        ctx.keys(t, at, &SERIES_KEYS)?;
        let seeds = seeds(ctx, t, at)? as u64;
        let scene = ctx
            .text(t, at, "scene")?
            .ok_or_else(|| ctx.err(&format!("{at}.scene"), "is required"))?;
        let (refine, values, horizon) = refinement(ctx, t, at)?;
        let quantities = ctx
            .strings(t, at, "quantities")?
            .unwrap_or_else(|| vec!["validation".into()]);
        let metrics = with_health(quantity_metrics(ctx, &quantities, at)?);
        let set = set_table(ctx, t, at)?;
        if set
            .iter()
            .any(|(k, _)| *k == refine || (horizon.is_some() && k == "scene.spacing"))
        {
            return Err(ctx.err(
                &format!("{at}.set"),
                format!("sets `{refine}`, which the series refines"),
            ));
        }
        let si = self.series.len();
        let mut levels = Vec::new();
        for (k, v) in values.iter().enumerate() {
            let mut set = set.clone();
            set.push((refine.clone(), toml::Value::Float(*v)));
            if let Some(d) = horizon {
                set.push(("scene.spacing".into(), toml::Value::Float(d / v)));
            }
            let spec = CaseSpec {
                dir: format!("{name}-{k}"),
                scene: &scene,
                seeds: seeds as i64,
                base_seed,
                timeout,
                set,
                metrics: metrics.clone(),
                snapshots: t.get("snapshots"),
            };
            let level = Level {
                index: k,
                refine: &refine,
                horizon: horizon.is_some(),
            };
            let planned = Ok(plan_case(ctx, &spec, &self.output, at, Some(level))??);
            levels.push(self.cases.len());
            self.cases.push(Case {
                name: spec.dir.clone(),
                scene: scene.clone(),
                about: ctx.text(t, at, "about")?.unwrap_or_default(),
                expect: None,
                level: Some((refine.clone(), *v)),
                series: Some(si),
                planned,
            });
        }
        let target_error = ctx.positive(t, at, "target_error", self.target_error)?;
        self.series.push(Series {
            seeds,
            target_error,
            name,
            scene,
            about: ctx.text(t, at, "about")?.unwrap_or_default(),
            refine,
            horizon,
            quantities,
            levels,
        });
        Ok(())
    }
}

/// `seeds`: an integer ≥ 1 (default 1).
fn seeds(ctx: &Ctx, t: &toml::Table, at: &str) -> Result<i64, StudyError> {
    match t.get("seeds") {
        None => Ok(1),
        Some(toml::Value::Integer(i)) if *i >= 1 => Ok(*i),
        Some(_) => Err(ctx.err(&format!("{at}.seeds"), "expected an integer ≥ 1")),
    }
}

/// `metrics` with the health metrics every case records added (study::suite::HEALTH).
fn with_health(mut metrics: Vec<String>) -> Vec<String> {
    for h in HEALTH {
        if !metrics.iter().any(|m| m == h) {
            metrics.push(h.to_string());
        }
    }
    metrics
}

/// A series' `refine` (the key refined), its `values` (at least two positive levels) and
/// `horizon` (δ held fixed, only when the horizon factor m is refined).
fn refinement(
    ctx: &Ctx,
    t: &toml::Table,
    at: &str,
) -> Result<(String, Vec<f64>, Option<f64>), StudyError> {
    let refine = ctx.text(t, at, "refine")?.ok_or_else(|| {
        ctx.err(
            &format!("{at}.refine"),
            "is required: scene.spacing or scene.horizon_factor",
        )
    })?;
    if !REFINABLE.contains(&refine.as_str()) {
        return Err(ctx.err(
            &format!("{at}.refine"),
            format!("`{refine}` is not scene.spacing or scene.horizon_factor"),
        ));
    }
    let vpath = format!("{at}.values");
    let values: Vec<f64> = t
        .get("values")
        .and_then(|v| v.as_array())
        .filter(|a| a.len() >= 2)
        .ok_or_else(|| ctx.err(&vpath, "expected a list of at least two levels"))?
        .iter()
        .map(|v| {
            number(v)
                .filter(|x| x.is_finite() && *x > 0.0)
                .ok_or_else(|| ctx.err(&vpath, "expected positive numbers"))
        })
        .collect::<Result<_, _>>()?;
    let horizon = match t.get("horizon") {
        None => None,
        Some(_) if refine != "scene.horizon_factor" => {
            return Err(ctx.err(
                &format!("{at}.horizon"),
                "holds δ fixed while m is refined: only with refine = \"scene.horizon_factor\"",
            ));
        }
        Some(v) => Some(
            number(v)
                .filter(|x| x.is_finite() && *x > 0.0)
                .ok_or_else(|| {
                    ctx.err(&format!("{at}.horizon"), "expected a positive length in m")
                })?,
        ),
    };
    Ok((refine, values, horizon))
}

/// The metrics a series' `quantities` need: `validation` is the validation value and its
/// error; any other is a metric name.
fn quantity_metrics(ctx: &Ctx, quantities: &[String], at: &str) -> Result<Vec<String>, StudyError> {
    let mut metrics: Vec<String> = Vec::new();
    for q in quantities {
        if q == "validation" {
            metrics.extend(["validation_value".into(), "validation_error".into()]);
        } else {
            MetricSet::parse([q.as_str()])
                .map_err(|e| ctx.err(&format!("{at}.quantities"), e.to_string()))?;
            metrics.push(q.clone());
        }
    }
    Ok(metrics)
}
