//! Reading a suite file's cases and series into studies: the key checks on top of the study
//! file's ([`Ctx`]), the TOML document each case's study is built from, and its plan.

use crate::record::MetricSet;
use crate::study::keys::{Ctx, StudyError, flatten_keys};
use crate::study::suite::{CASE_KEYS, Case, Expect, HEALTH, REFINABLE, SERIES_KEYS, Series, Suite};
use crate::study::{Plan, StudyFile};
use std::path::{Path, PathBuf};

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

/// Everything a case's study is built from.
struct CaseSpec<'a> {
    dir: String,
    scene: &'a str,
    seeds: i64,
    base_seed: i64,
    timeout: Option<&'a toml::Value>,
    /// Full parameter keys (`scene.spacing`, `material.youngs_modulus`, `load`, ...) → value.
    set: Vec<(String, toml::Value)>,
    metrics: Vec<String>,
    snapshots: Option<&'a toml::Value>,
}

/// The study a case runs, as the TOML document a user would have written for it.
fn case_doc(spec: &CaseSpec, output: &Path) -> toml::Table {
    let mut d = toml::Table::new();
    let mut st = toml::Table::new();
    st.insert("name".into(), spec.dir.clone().into());
    st.insert("scene".into(), spec.scene.into());
    st.insert("seeds".into(), spec.seeds.into());
    st.insert("base_seed".into(), spec.base_seed.into());
    let out = output.join("cases").join(&spec.dir);
    st.insert("output".into(), out.display().to_string().into());
    if let Some(t) = spec.timeout {
        st.insert("run_timeout_s".into(), t.clone());
    }
    d.insert("study".into(), st.into());
    for (k, v) in &spec.set {
        let (sec, key) = match k.split_once('.') {
            Some((s, rest)) => (s.to_string(), rest.to_string()),
            // Study files' short names (set_table allows only these bare keys).
            None if k == "load" => ("loading".into(), "load".into()),
            None => ("material".into(), "heterogeneity".into()),
        };
        let tab = d
            .entry(sec)
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        if let Some(tab) = tab.as_table_mut() {
            tab.insert(key, v.clone());
        }
    }
    // Added to what `set` put there (e.g. `metrics.crack_threshold`), never replacing it.
    let names: Vec<toml::Value> = spec.metrics.iter().map(|n| n.clone().into()).collect();
    if let Some(m) = d
        .entry("metrics")
        .or_insert_with(|| toml::Value::Table(toml::Table::new()))
        .as_table_mut()
    {
        m.insert("names".into(), names.into());
    }
    if let Some(s) = spec.snapshots {
        let mut o = toml::Table::new();
        o.insert("snapshots".into(), s.clone());
        d.insert("output".into(), o.into());
    }
    d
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
        let seeds = match t.get("seeds") {
            None => 1,
            Some(toml::Value::Integer(i)) if *i >= 1 => *i,
            Some(_) => return Err(ctx.err(&format!("{at}.seeds"), "expected an integer ≥ 1")),
        };
        let mut metrics = ctx.strings(t, at, "metrics")?.unwrap_or_default();
        for h in HEALTH {
            if !metrics.iter().any(|m| m == h) {
                metrics.push(h.to_string());
            }
        }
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
        let seeds = match t.get("seeds") {
            None => 1,
            Some(toml::Value::Integer(i)) if *i >= 1 => *i as u64,
            Some(_) => return Err(ctx.err(&format!("{at}.seeds"), "expected an integer ≥ 1")),
        };
        let scene = ctx
            .text(t, at, "scene")?
            .ok_or_else(|| ctx.err(&format!("{at}.scene"), "is required"))?;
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
        let horizon =
            match t.get("horizon") {
                None => None,
                Some(_) if refine != "scene.horizon_factor" => {
                    return Err(ctx.err(
                    &format!("{at}.horizon"),
                    "holds δ fixed while m is refined: only with refine = \"scene.horizon_factor\"",
                ));
                }
                Some(v) => Some(number(v).filter(|x| x.is_finite() && *x > 0.0).ok_or_else(
                    || ctx.err(&format!("{at}.horizon"), "expected a positive length in m"),
                )?),
            };
        let quantities = ctx
            .strings(t, at, "quantities")?
            .unwrap_or_else(|| vec!["validation".into()]);
        let mut metrics: Vec<String> = Vec::new();
        for q in &quantities {
            if q == "validation" {
                metrics.extend(["validation_value".into(), "validation_error".into()]);
            } else {
                MetricSet::parse([q.as_str()])
                    .map_err(|e| ctx.err(&format!("{at}.quantities"), e.to_string()))?;
                metrics.push(q.clone());
            }
        }
        for h in HEALTH {
            if !metrics.iter().any(|m| m == h) {
                metrics.push(h.to_string());
            }
        }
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

/// Where a series level's generated keys came from, for error paths.
struct Level<'a> {
    index: usize,
    refine: &'a str,
    /// δ fixed: `scene.spacing` came from the series' `horizon`.
    horizon: bool,
}

/// Builds and plans a case's study. The outer error is a mistake in the file (always
/// reported); the inner one a refusal of the planned run before it starts (Δt above Δt_c
/// without opting in, a material the model rejects), which a `refused` case expects. Errors
/// name the key as the suite file writes it (`case.<name>.set.<key>`, `series.<name>.values[k]`).
fn plan_case(
    ctx: &Ctx,
    spec: &CaseSpec,
    output: &Path,
    at: &str,
    level: Option<Level>,
) -> Result<Result<(StudyFile, Plan), StudyError>, StudyError> {
    let doc = case_doc(spec, output);
    let rename = |mut e: StudyError| {
        e.file = ctx.file.to_string();
        let key = e.key.clone();
        let param = key.split('[').next().unwrap_or(&key).to_string();
        e.key = if let Some(rest) = key.strip_prefix("study.") {
            format!("{at}.{rest}")
        } else if key.starts_with("metrics.names") {
            format!("{at}.metrics")
        } else if key.starts_with("output.snapshots") {
            format!("{at}.snapshots")
        } else if let Some(l) = level.as_ref().filter(|l| param == l.refine) {
            format!("{at}.values[{}]", l.index)
        } else if level.as_ref().is_some_and(|l| l.horizon) && param == "scene.spacing" {
            format!("{at}.horizon")
        } else {
            // Back to the short name the file used, if it used one.
            let short = match param.as_str() {
                "loading.load" => Some("load"),
                "heterogeneity" | "material.heterogeneity" => spec
                    .set
                    .iter()
                    .find(|(k, _)| k == "M" || k == "heterogeneity")
                    .map(|(k, _)| k.as_str()),
                _ => None,
            }
            .filter(|s| spec.set.iter().any(|(k, _)| k == s));
            format!("{at}.set.{}", short.unwrap_or(&key))
        };
        e
    };
    let mut study = StudyFile::from_doc(&doc, ctx.file, "", String::new()).map_err(rename)?;
    study.path = PathBuf::from(ctx.file);
    Ok(Plan::expand(&study)
        .map_err(rename)
        .map(|plan| (study, plan)))
}
