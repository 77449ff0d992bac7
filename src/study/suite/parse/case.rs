//! The study a suite case runs: the TOML document a user would have written for it (its
//! `set` keys in their tables, the case's metrics and snapshots), and its plan, with errors
//! renamed to the keys the suite file writes.

use crate::study::keys::{Ctx, StudyError};
use crate::study::{Plan, StudyFile};
use std::path::{Path, PathBuf};

/// Everything a case's study is built from.
pub(super) struct CaseSpec<'a> {
    pub(super) dir: String,
    pub(super) scene: &'a str,
    pub(super) seeds: i64,
    pub(super) base_seed: i64,
    pub(super) timeout: Option<&'a toml::Value>,
    /// Full parameter keys (`scene.spacing`, `material.youngs_modulus`, `load`, ...) → value.
    pub(super) set: Vec<(String, toml::Value)>,
    pub(super) metrics: Vec<String>,
    pub(super) snapshots: Option<&'a toml::Value>,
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

/// Where a series level's generated keys came from, for error paths.
pub(super) struct Level<'a> {
    pub(super) index: usize,
    pub(super) refine: &'a str,
    /// δ fixed: `scene.spacing` came from the series' `horizon`.
    pub(super) horizon: bool,
}

/// Builds and plans a case's study. The outer error is a mistake in the file (always
/// reported); the inner one a refusal of the planned run before it starts (Δt above Δt_c
/// without opting in, a material the model rejects), which a `refused` case expects. Errors
/// name the key as the suite file writes it (`case.<name>.set.<key>`, `series.<name>.values[k]`).
pub(super) fn plan_case(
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
