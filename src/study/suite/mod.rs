//! Suites (SPEC §7, issue 7): a convergence or a stability study is a list of small studies
//! that differ in scene and parameters, not a factorial grid. A suite file has a `[suite]`
//! table and either `[[series]]` (convergence: one parameter refined level by level) or
//! `[[case]]` (stability: one case per extreme setting, each with the outcome it must have).
//!
//! Every case or level becomes an ordinary [`StudyFile`] (so every key is checked the same way
//! and errors name `case.<name>.<key>`), stored under `<output>/cases/<name>/runs/` with the
//! same atomic per-run records as a study (resume after a kill). All runs of the suite go
//! through one rayon pool. The tables, figures and report are built by the report layer.

mod exec;
mod parse;

use crate::record::RunRecord;
use crate::study::keys::{Ctx, StudyError, name_rule, parse_toml, read_text, valid_name};
use crate::study::{Plan, StudyFile};
use std::path::{Path, PathBuf};

/// What a suite checks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SuiteKind {
    /// Error against run time as a parameter is refined (`[[series]]`).
    Convergence,
    /// Required outcomes of extreme cases (`[[case]]`).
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
    /// The name in suite files and tables.
    pub fn name(self) -> &'static str {
        match self {
            Expect::Stable => "stable",
            Expect::Refused => "refused",
            Expect::Unstable => "unstable",
            Expect::Conserves => "conserves",
        }
    }

    pub(crate) fn parse(s: &str) -> Option<Expect> {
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
    /// The case's name (a series level: `<series>-<k>`).
    pub name: String,
    /// Its scene.
    pub scene: String,
    /// What it is about.
    pub about: String,
    /// Stability: the outcome it must have.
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
    /// The series' name.
    pub name: String,
    /// Its scene.
    pub scene: String,
    /// What it is about.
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
    /// Seeds per level: above 1 (a random material), each level's value is the mean over its
    /// seeds and its error carries a confidence interval.
    pub seeds: u64,
}

/// A validated suite file.
#[derive(Debug, Clone)]
pub struct Suite {
    /// The file, as given.
    pub path: PathBuf,
    /// SHA-256 of the file's bytes.
    pub file_hash: String,
    /// `[suite] name`.
    pub name: String,
    /// Convergence or stability.
    pub kind: SuiteKind,
    /// `[suite] description`.
    pub description: String,
    /// Output folder (default `results/<name>`).
    pub output: PathBuf,
    /// Convergence: the error the recommendation must meet.
    pub target_error: f64,
    /// Stability: the bound on the energy error of a `conserves` case (the solver tests' 1e-3).
    pub energy_tolerance: f64,
    /// Stability: an `unstable` case must be caught within this many steps.
    pub unstable_within: u64,
    /// Every case (a series contributes one per level).
    pub cases: Vec<Case>,
    /// Convergence: the series.
    pub series: Vec<Series>,
}

/// A case with its stored runs (empty when refused).
#[derive(Debug, Clone)]
pub struct CaseResult<'a> {
    /// The case.
    pub case: &'a Case,
    /// Its stored records, in plan order.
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
pub(crate) const CASE_KEYS: [&str; 8] = [
    "name",
    "scene",
    "about",
    "expect",
    "seeds",
    "set",
    "metrics",
    "snapshots",
];
pub(crate) const SERIES_KEYS: [&str; 11] = [
    "seeds",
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
pub(crate) const HEALTH: [&str; 4] = [
    "energy_error",
    "max_displacement",
    "non_finite",
    "final_damage",
];
/// The parameters a series can refine.
pub(crate) const REFINABLE: [&str; 2] = ["scene.spacing", "scene.horizon_factor"];

/// Whether a TOML file is a suite (has a `[suite]` table) rather than a study.
pub fn is_suite(path: &Path) -> bool {
    std::fs::read_to_string(path)
        .ok()
        .and_then(|t| t.parse::<toml::Table>().ok())
        .is_some_and(|d| d.contains_key("suite"))
}

impl Suite {
    /// Reads and validates a suite file.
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

    /// Parses a suite from text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Suite, StudyError> {
        let doc = parse_toml(text, file)?;
        Suite::from_doc(&doc, file, crate::common::sha256_hex(text.as_bytes()))
    }

    /// A suite from a parsed TOML document.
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
}
