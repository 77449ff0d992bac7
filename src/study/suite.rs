//! Suites (SPEC §7, issue 7): a convergence or a stability study is a list of small studies
//! that differ in scene and parameters, not a factorial grid. A suite file has a `[suite]`
//! table and either `[[series]]` (convergence: one parameter refined level by level) or
//! `[[case]]` (stability: one case per extreme setting, each with the outcome it must have).
//!
//! Every case or level becomes an ordinary [`StudyFile`] (so every key is checked the same way
//! and errors name `case.<name>.<key>`), stored under `<output>/cases/<name>/runs/` with the
//! same atomic per-run records as a study (resume after a kill). All runs of the suite go
//! through one rayon pool. The tables, figures and report are built by `report::suite`.

use crate::measure::MetricSet;
use crate::study::exec::execute;
use crate::study::file::{Ctx, flatten_keys, name_rule, parse_toml, read_text, valid_name};
use crate::study::progress::Progress;
use crate::study::store::{RunRecord, Store};
use crate::study::{Plan, StudyError, StudyFile};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SuiteKind {
    Convergence,
    Stability,
}

/// The outcome a stability case must have (issue 7, "required outcome").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Expect {
    /// Status `ok` (ends at its end time or a physical stop), every value finite.
    Stable,
    /// Refused before running (e.g. Δt above Δt_c without opting in).
    Refused,
    /// Marked `unstable` within `unstable_within` steps.
    Unstable,
    /// `ok`, and the energy balance error within `energy_tolerance`.
    Conserves,
}

impl Expect {
    pub fn name(self) -> &'static str {
        match self {
            Expect::Stable => "stable",
            Expect::Refused => "refused",
            Expect::Unstable => "unstable",
            Expect::Conserves => "conserves",
        }
    }

    fn parse(s: &str) -> Option<Expect> {
        Some(match s {
            "stable" => Expect::Stable,
            "refused" => Expect::Refused,
            "unstable" => Expect::Unstable,
            "conserves" => Expect::Conserves,
            _ => return None,
        })
    }
}

/// One case (stability) or one level of a series (convergence).
#[derive(Debug, Clone)]
pub struct Case {
    pub name: String,
    pub scene: String,
    pub about: String,
    pub expect: Option<Expect>,
    /// The refined parameter and its value at this level (convergence).
    pub level: Option<(String, f64)>,
    /// Index into [`Suite::series`].
    pub series: Option<usize>,
    /// The case as a study and its plan, or why it was refused before running.
    pub planned: Result<(StudyFile, Plan), StudyError>,
}

/// A convergence series: the levels of one refined parameter.
#[derive(Debug, Clone)]
pub struct Series {
    pub name: String,
    pub scene: String,
    pub about: String,
    /// `scene.spacing` or `scene.horizon_factor`.
    pub refine: String,
    /// δ held fixed while m is refined (Δx = δ/m), m.
    pub horizon: Option<f64>,
    /// `validation` (the scene's analytic answer) or metric names (against the finest level).
    pub quantities: Vec<String>,
    /// Indices into [`Suite::cases`], in the file's order.
    pub levels: Vec<usize>,
    /// The error the recommendation must meet (the suite's unless the series sets one).
    pub target_error: f64,
}

#[derive(Debug, Clone)]
pub struct Suite {
    pub path: PathBuf,
    pub file_hash: String,
    pub name: String,
    pub kind: SuiteKind,
    pub description: String,
    pub output: PathBuf,
    /// Convergence: the error the recommendation must meet.
    pub target_error: f64,
    /// Stability: the bound on the energy error of a `conserves` case (the solver tests' 1e-3).
    pub energy_tolerance: f64,
    /// Stability: an `unstable` case must be caught within this many steps.
    pub unstable_within: u64,
    pub cases: Vec<Case>,
    pub series: Vec<Series>,
}

/// A case with its stored runs (empty when refused).
#[derive(Debug, Clone)]
pub struct CaseResult<'a> {
    pub case: &'a Case,
    pub records: Vec<RunRecord>,
}

const SUITE_KEYS: [&str; 9] = [
    "name",
    "kind",
    "description",
    "base_seed",
    "output",
    "run_timeout_s",
    "target_error",
    "energy_tolerance",
    "unstable_within",
];
const CASE_KEYS: [&str; 8] = [
    "name",
    "scene",
    "about",
    "expect",
    "seeds",
    "set",
    "metrics",
    "snapshots",
];
const SERIES_KEYS: [&str; 10] = [
    "name",
    "target_error",
    "scene",
    "about",
    "quantities",
    "refine",
    "values",
    "horizon",
    "set",
    "snapshots",
];
/// What every case records besides its own metrics: the numerical health of the run.
const HEALTH: [&str; 4] = [
    "energy_error",
    "max_displacement",
    "non_finite",
    "final_damage",
];
/// The parameters a series can refine.
const REFINABLE: [&str; 2] = ["scene.spacing", "scene.horizon_factor"];

/// Whether a TOML file is a suite (has a `[suite]` table) rather than a study.
pub fn is_suite(path: &Path) -> bool {
    std::fs::read_to_string(path)
        .ok()
        .and_then(|t| t.parse::<toml::Table>().ok())
        .is_some_and(|d| d.contains_key("suite"))
}

fn number(v: &toml::Value) -> Option<f64> {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

/// The suite's checks on top of the study file's key-path errors (study::file::Ctx; a suite's
/// key paths are written out in full, so its prefix is empty).
impl Ctx<'_> {
    fn keys(&self, t: &toml::Table, at: &str, valid: &[&str]) -> Result<(), StudyError> {
        match t.keys().find(|k| !valid.contains(&k.as_str())) {
            Some(k) => Err(self.unknown(&format!("{at}.{k}"), valid)),
            None => Ok(()),
        }
    }

    fn text(&self, t: &toml::Table, at: &str, k: &str) -> Result<Option<String>, StudyError> {
        match t.get(k) {
            None => Ok(None),
            Some(toml::Value::String(s)) => Ok(Some(s.clone())),
            Some(_) => Err(self.err(&format!("{at}.{k}"), "expected a string")),
        }
    }

    fn positive(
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
        if k.contains('.') && !["scene", "material", "loading", "solver", "metrics"].contains(&sec)
        {
            return Err(ctx.err(
                &format!("{at}.set.{k}"),
                "not a parameter key: they start with scene., material., loading., solver. or metrics.",
            ));
        }
    }
    Ok(out)
}

impl Suite {
    pub fn load(path: &Path) -> Result<Suite, StudyError> {
        Suite::load_at(path, None)
    }

    /// Loads a suite file; with `folder`, its results are looked for there (a kept copy read
    /// by `pdstudy collect`), whatever the file's `output` says.
    pub fn load_at(path: &Path, folder: Option<&Path>) -> Result<Suite, StudyError> {
        let file = path.display().to_string();
        let (text, hash) = read_text(path)?;
        let mut doc = parse_toml(&text, &file)?;
        if let Some(f) = folder
            && let Some(toml::Value::Table(t)) = doc.get_mut("suite")
        {
            t.insert("output".into(), f.display().to_string().into());
        }
        let mut s = Suite::from_doc(&doc, &file, hash)?;
        s.path = path.to_path_buf();
        Ok(s)
    }

    pub fn parse(text: &str, file: &str) -> Result<Suite, StudyError> {
        let doc = parse_toml(text, file)?;
        Suite::from_doc(&doc, file, crate::common::sha256_hex(text.as_bytes()))
    }

    pub fn from_doc(doc: &toml::Table, file: &str, file_hash: String) -> Result<Suite, StudyError> {
        let ctx = Ctx { file, prefix: "" };
        ctx.keys(doc, "", &["suite", "case", "series"])
            .map_err(|mut e| {
                e.key = e.key.trim_start_matches('.').to_string();
                e
            })?;
        let suite = doc
            .get("suite")
            .and_then(|v| v.as_table())
            .ok_or_else(|| ctx.err("suite", "the [suite] table is missing"))?;
        ctx.keys(suite, "suite", &SUITE_KEYS)?;
        let name = ctx
            .text(suite, "suite", "name")?
            .ok_or_else(|| ctx.err("suite.name", "is required"))?;
        if !valid_name(&name) {
            return Err(ctx.err("suite.name", name_rule(&name)));
        }
        let kind = match ctx.text(suite, "suite", "kind")?.as_deref() {
            Some("convergence") => SuiteKind::Convergence,
            Some("stability") => SuiteKind::Stability,
            Some(k) => {
                return Err(ctx.err(
                    "suite.kind",
                    format!("`{k}` is not `convergence` or `stability`"),
                ));
            }
            None => {
                return Err(ctx.err("suite.kind", "is required: `convergence` or `stability`"));
            }
        };
        let target_error = ctx.positive(suite, "suite", "target_error", 0.01)?;
        let energy_tolerance = ctx.positive(suite, "suite", "energy_tolerance", 1e-3)?;
        let unstable_within = ctx
            .positive(suite, "suite", "unstable_within", 50.0)?
            .round() as u64;
        let base_seed = match suite.get("base_seed") {
            None => 1,
            Some(toml::Value::Integer(i)) if *i >= 0 => *i,
            Some(_) => return Err(ctx.err("suite.base_seed", "expected a non-negative integer")),
        };
        let timeout = suite.get("run_timeout_s");
        if timeout.is_some() {
            ctx.positive(suite, "suite", "run_timeout_s", 1.0)?;
        }
        let output = ctx
            .text(suite, "suite", "output")?
            .map(PathBuf::from)
            .unwrap_or_else(|| PathBuf::from("results").join(&name));
        let description = ctx.text(suite, "suite", "description")?.unwrap_or_default();
        let (list, other) = match kind {
            SuiteKind::Convergence => ("series", "case"),
            SuiteKind::Stability => ("case", "series"),
        };
        if doc.contains_key(other) {
            return Err(ctx.err(
                other,
                format!("this suite's kind lists [[{list}]], not [[{other}]]"),
            ));
        }
        let items = doc
            .get(list)
            .and_then(|v| v.as_array())
            .filter(|a| !a.is_empty())
            .ok_or_else(|| ctx.err(list, format!("at least one [[{list}]] is required")))?;
        let mut s = Suite {
            path: PathBuf::from(file),
            file_hash,
            name,
            kind,
            description,
            output,
            target_error,
            energy_tolerance,
            unstable_within,
            cases: Vec::new(),
            series: Vec::new(),
        };
        let mut names = std::collections::HashSet::new();
        for (n, item) in items.iter().enumerate() {
            let t = item
                .as_table()
                .ok_or_else(|| ctx.err(&format!("{list}[{n}]"), "expected a table"))?;
            let cname = ctx
                .text(t, &format!("{list}[{n}]"), "name")?
                .ok_or_else(|| ctx.err(&format!("{list}[{n}].name"), "is required"))?;
            if !valid_name(&cname) {
                return Err(ctx.err(&format!("{list}[{n}].name"), name_rule(&cname)));
            }
            if !names.insert(cname.clone()) {
                return Err(ctx.err(&format!("{list}.{cname}"), "the name is used twice"));
            }
            let at = format!("{list}.{cname}");
            match kind {
                SuiteKind::Stability => s.add_case(&ctx, t, &at, cname, base_seed, timeout)?,
                SuiteKind::Convergence => s.add_series(&ctx, t, &at, cname, base_seed, timeout)?,
            }
        }
        Ok(s)
    }

    fn add_case(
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
            .map_err(|e| ctx.err(&format!("{at}.metrics"), e))?;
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

    fn add_series(
        &mut self,
        ctx: &Ctx,
        t: &toml::Table,
        at: &str,
        name: String,
        base_seed: i64,
        timeout: Option<&toml::Value>,
    ) -> Result<(), StudyError> {
        ctx.keys(t, at, &SERIES_KEYS)?;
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
                    .map_err(|e| ctx.err(&format!("{at}.quantities"), e))?;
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
                seeds: 1,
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

    /// Every planned run of the suite with the case it belongs to.
    fn runs(&self) -> Vec<(usize, &StudyFile, &crate::study::PlannedRun)> {
        let mut out = Vec::new();
        for (c, case) in self.cases.iter().enumerate() {
            if let Ok((study, plan)) = &case.planned {
                for r in &plan.runs {
                    out.push((c, study, r));
                }
            }
        }
        out
    }

    /// Runs everything not stored yet (one pool, one progress bar); returns (ran, not ok).
    pub fn execute(&self) -> Result<(usize, usize), String> {
        let mut stores = Vec::new();
        for case in &self.cases {
            stores.push(match &case.planned {
                Ok((study, _)) => Some(Store::open(&study.output)?),
                Err(_) => None,
            });
        }
        let done: Vec<_> = stores
            .iter()
            .map(|s| s.as_ref().map(|s| s.all().0).unwrap_or_default())
            .collect();
        let todo: Vec<_> = self
            .runs()
            .into_iter()
            .filter(|(c, _, r)| done[*c].get(&r.key).is_none_or(|d| d.status == "timeout"))
            .collect();
        let mut keys = std::collections::HashSet::new();
        let todo: Vec<_> = todo
            .into_iter()
            .filter(|(c, _, r)| keys.insert((*c, r.key.as_str())))
            .collect();
        let progress = Progress::new(todo.len() as u64, &self.name);
        let results: Vec<Result<bool, String>> = todo
            .par_iter()
            .map(|(c, study, run)| {
                let rec = execute(study, run, None);
                let bad = rec.status != "ok";
                progress.done(bad);
                let store = stores[*c].as_ref().ok_or("no store")?;
                store.put(&rec).map(|_| bad)
            })
            .collect();
        progress.finish();
        let mut failed = 0;
        for r in results {
            failed += usize::from(r?);
        }
        Ok((todo.len(), failed))
    }

    /// Each case with its stored runs, in plan order.
    pub fn results(&self) -> Result<Vec<CaseResult<'_>>, String> {
        let mut out = Vec::new();
        for case in &self.cases {
            let records = match &case.planned {
                Ok((study, plan)) => {
                    let store = Store::open(&study.output)?;
                    let (recs, _) = crate::study::collect::records(plan, &store);
                    recs.into_iter().flatten().collect()
                }
                Err(_) => Vec::new(),
            };
            out.push(CaseResult { case, records });
        }
        Ok(out)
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
