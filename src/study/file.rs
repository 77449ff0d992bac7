//! The study file: `[study]`, `[scene]`, `[material]`, `[loading]`, `[solver]`, `[grid]`,
//! `[design]` (`design.rs`), `[metrics]`, `[output]`. Every key is checked; an unknown key is
//! an error with its path and the nearest valid name, a bad value one with the reason.
//!
//! Longer than 500 lines because every section is checked in one pass with one error context
//! (file, key path, nearest name); the `[design]` and seed rules parse in `design.rs` and
//! `seeds.rs`.

use crate::common::Value;
use crate::record::MetricSet;
use crate::record::{MetricKind, metric_kind};
use crate::scene::params::{Params, nearest};
use crate::scene::{Scene, SnapshotAt};
use crate::study::design::Design;
use crate::study::keys::{
    Ctx, StudyError, flatten_keys, name_rule, parse_toml, read_text, type_name, valid_name, value,
};
use crate::study::seeds::SeedRule;
use std::path::{Path, PathBuf};

/// A validated study.
#[derive(Debug, Clone)]
pub struct StudyFile {
    /// The file, as given.
    pub path: PathBuf,
    /// SHA-256 of the file's bytes (recorded in the outputs).
    pub file_hash: String,
    /// `[study] name`: a folder-safe name.
    pub name: String,
    /// The scene every run uses.
    pub scene: &'static dyn Scene,
    /// `[study] description`.
    pub description: String,
    /// Seeds every grid point starts with: all of them for a fixed number, the pilot n₀ for
    /// Stein's procedure ([`StudyFile::seed_rule`]).
    pub seeds: u64,
    /// `[study] seeds`: a fixed number or `{ pilot, max }` (study::seeds).
    pub seed_rule: SeedRule,
    /// Base seed of the heterogeneity draws.
    pub base_seed: u64,
    /// Output folder (default `results/<name>`).
    pub output: PathBuf,
    /// Per-run wall-time limit, s.
    pub run_timeout: Option<f64>,
    /// The scene's parameters with the study's fixed overrides.
    pub params: Params,
    /// Grid axes in file order: (scene parameter key, values). For the report layer the
    /// pipeline replaces them by every axis of the plan with the values it holds
    /// ([`StudyFile::with_axes`]).
    pub grid: Vec<(String, Vec<Value>)>,
    /// `[design]`: space-filling points over ranges, crossed with the grid, and bisection.
    pub design: Design,
    /// The requested metrics.
    pub metrics: MetricSet,
    /// `[output]`.
    pub output_options: OutputOptions,
}

/// The `[output]` table.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputOptions {
    /// Whether to draw figures.
    pub figures: bool,
    /// "png" (default) or "svg".
    pub figure_format: String,
    /// Field snapshots of the first seed of every grid point.
    pub snapshots: Vec<SnapshotAt>,
    /// Also write VTK files of the snapshots.
    pub vtk: bool,
    /// Confidence level of the intervals (default 0.95).
    pub confidence_level: f64,
    /// Target CI half-width per metric name: the Monte-Carlo error report, and the targets
    /// of `seeds = { pilot, max }`.
    pub target_ci: Vec<(String, f64)>,
    /// `threshold_probability`: a probability at which thresholds are reported beside 50 %.
    pub threshold_probability: Option<f64>,
    /// `threshold_key`: the parameter thresholds of yes/no metrics are on (default: the
    /// bisection key, else `loading.load` when it varies).
    pub threshold_key: Option<String>,
}

const SECTIONS: [&str; 10] = [
    "study",
    "scene",
    "material",
    "heterogeneity",
    "loading",
    "solver",
    "grid",
    "design",
    "metrics",
    "output",
];
const STUDY_KEYS: [&str; 7] = [
    "name",
    "scene",
    "description",
    "seeds",
    "base_seed",
    "output",
    "run_timeout_s",
];
const METRICS_KEYS: [&str; 3] = ["names", "crack_threshold", "sample_interval"];
const OUTPUT_KEYS: [&str; 8] = [
    "figures",
    "figure_format",
    "snapshots",
    "vtk",
    "confidence_level",
    "target_ci",
    "threshold_probability",
    "threshold_key",
];
const SEEDS_KEYS: [&str; 2] = ["pilot", "max"];

/// Study-file section and key → scene parameter key.
pub(crate) fn param_key(section: &str, key: &str) -> String {
    match (section, key) {
        ("material", "heterogeneity") | ("grid", "heterogeneity") | ("grid", "M") => {
            "heterogeneity".into()
        }
        ("grid", "load") => "loading.load".into(),
        ("grid", k) => k.to_string(),
        (s, k) => format!("{s}.{k}"),
    }
}

/// Applies a value to the parameters, reporting errors under the file's key path.
fn set_param(
    ctx: &Ctx,
    params: &mut Params,
    path: &str,
    pkey: &str,
    v: &toml::Value,
) -> Result<(), StudyError> {
    let val = value(v).ok_or_else(|| {
        ctx.err(
            path,
            format!("expected a single value, got {}", type_name(v)),
        )
    })?;
    params.set(pkey, val).map_err(|e| {
        if e.reason.starts_with("unknown key") {
            let valid: Vec<&str> = params.specs().iter().map(|s| s.key).collect();
            let hint = nearest(pkey, valid.iter().copied())
                .map(|n| format!("; did you mean `{n}`?"))
                .unwrap_or_default();
            ctx.err(path, format!("not a parameter of this scene{hint}"))
        } else {
            ctx.err(path, e.reason)
        }
    })
}

impl StudyFile {
    /// Reads and validates a study file.
    pub fn load(path: &Path) -> Result<StudyFile, StudyError> {
        let (text, hash) = read_text(path)?;
        let mut s = StudyFile::parse(&text, &path.display().to_string())?;
        s.path = path.to_path_buf();
        s.file_hash = hash;
        Ok(s)
    }

    /// Parses a study from text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<StudyFile, StudyError> {
        let doc = parse_toml(text, file)?;
        StudyFile::from_doc(&doc, file, "", crate::common::sha256_hex(text.as_bytes()))
    }

    /// A study from a parsed TOML document; `prefix` goes before every key path in errors
    /// (a suite's case: `case.<name>.`), `file_hash` identifies the file it came from.
    pub fn from_doc(
        doc: &toml::Table,
        file: &str,
        prefix: &str,
        file_hash: String,
    ) -> Result<StudyFile, StudyError> {
        let ctx = Ctx { file, prefix };
        for (k, v) in doc {
            if !SECTIONS.contains(&k.as_str()) {
                return Err(ctx.unknown(k, &SECTIONS));
            }
            if !v.is_table() {
                return Err(ctx.err(k, format!("must be a table ([{k}]), got {}", type_name(v))));
            }
        }
        let table = |name: &str| doc.get(name).and_then(|v| v.as_table());
        let study =
            table("study").ok_or_else(|| ctx.err("study", "the [study] table is missing"))?;
        for k in study.keys() {
            if !STUDY_KEYS.contains(&k.as_str()) {
                return Err(ctx.unknown(&format!("study.{k}"), &STUDY_KEYS));
            }
        }
        let get_str = |t: &toml::Table, sec: &str, k: &str| -> Result<Option<String>, StudyError> {
            match t.get(k) {
                None => Ok(None),
                Some(toml::Value::String(s)) => Ok(Some(s.clone())),
                Some(v) => Err(ctx.err(
                    &format!("{sec}.{k}"),
                    format!("expected a string, got {}", type_name(v)),
                )),
            }
        };
        let get_int =
            |t: &toml::Table, sec: &str, k: &str, min: i64| -> Result<Option<i64>, StudyError> {
                match t.get(k) {
                    None => Ok(None),
                    Some(toml::Value::Integer(i)) if *i >= min => Ok(Some(*i)),
                    Some(toml::Value::Integer(i)) => Err(ctx.err(
                        &format!("{sec}.{k}"),
                        format!("must be at least {min}, got {i}"),
                    )),
                    Some(v) => Err(ctx.err(
                        &format!("{sec}.{k}"),
                        format!("expected an integer, got {}", type_name(v)),
                    )),
                }
            };
        let name =
            get_str(study, "study", "name")?.ok_or_else(|| ctx.err("study.name", "is required"))?;
        if !valid_name(&name) {
            return Err(ctx.err("study.name", name_rule(&name)));
        }
        let scene_name = get_str(study, "study", "scene")?
            .ok_or_else(|| ctx.err("study.scene", "is required"))?;
        let scene =
            crate::scene::find(&scene_name).map_err(|e| ctx.err("study.scene", e.reason))?;
        let seed_rule = match study.get("seeds") {
            Some(toml::Value::Table(t)) => parse_seeds(&ctx, t)?,
            _ => SeedRule::Fixed(get_int(study, "study", "seeds", 1)?.unwrap_or(1) as u64),
        };
        let seeds = seed_rule.initial();
        let base_seed = get_int(study, "study", "base_seed", 0)?.unwrap_or(1) as u64;
        let output = get_str(study, "study", "output")?
            .map(PathBuf::from)
            .unwrap_or_else(|| PathBuf::from("results").join(&name));
        let run_timeout = match study.get("run_timeout_s") {
            None => None,
            Some(v) => match v.as_float().or_else(|| v.as_integer().map(|i| i as f64)) {
                Some(x) if x > 0.0 && x.is_finite() => Some(x),
                _ => {
                    return Err(ctx.err(
                        "study.run_timeout_s",
                        "must be a positive number of seconds",
                    ));
                }
            },
        };
        let mut params = scene.defaults();
        for sec in ["scene", "material", "heterogeneity", "loading", "solver"] {
            if let Some(t) = table(sec) {
                for (k, v) in t {
                    let path = format!("{sec}.{k}");
                    set_param(&ctx, &mut params, &path, &param_key(sec, k), v)?;
                }
            }
        }
        // [metrics]
        let mut metrics = MetricSet::all();
        if let Some(t) = table("metrics") {
            for (k, v) in t {
                let path = format!("metrics.{k}");
                match k.as_str() {
                    "names" => {
                        let arr = v
                            .as_array()
                            .ok_or_else(|| ctx.err(&path, "expected a list of metric names"))?;
                        let names: Vec<&str> = arr
                            .iter()
                            .map(|x| {
                                x.as_str()
                                    .ok_or_else(|| ctx.err(&path, "expected a list of strings"))
                            })
                            .collect::<Result<_, _>>()?;
                        if names.is_empty() {
                            return Err(ctx.err(&path, "the list of metrics is empty"));
                        }
                        metrics =
                            MetricSet::parse(names).map_err(|e| ctx.err(&path, e.to_string()))?;
                    }
                    "crack_threshold" | "sample_interval" => {
                        set_param(&ctx, &mut params, &path, &path, v)?;
                    }
                    _ => return Err(ctx.unknown(&path, &METRICS_KEYS)),
                }
            }
        }
        // [grid]
        let mut grid = Vec::new();
        if let Some(t) = table("grid") {
            // `material.kernel = [...]` is a nested table in TOML; `"material.kernel" = [...]`
            // a quoted key: both name the same axis.
            let axes = flatten_keys(t);
            for (k, v) in axes {
                let k = &k;
                let path = format!("grid.{k}");
                let arr = v.as_array().ok_or_else(|| {
                    ctx.err(
                        &path,
                        format!("expected a list of values, got {}", type_name(v)),
                    )
                })?;
                if arr.is_empty() {
                    return Err(ctx.err(&path, "the list of values is empty"));
                }
                let pkey = param_key("grid", k);
                let mut vals = Vec::new();
                let mut probe = params.clone();
                for (n, x) in arr.iter().enumerate() {
                    set_param(&ctx, &mut probe, &format!("{path}[{n}]"), &pkey, x)?;
                    vals.push(value(x).unwrap_or(Value::Bool(false)));
                }
                let canonical = pkey;
                if grid
                    .iter()
                    .any(|(g, _): &(String, Vec<Value>)| *g == canonical)
                {
                    return Err(ctx.err(&path, "this parameter is already a grid axis"));
                }
                grid.push((canonical, vals));
            }
        }
        // [output]
        let mut out = OutputOptions {
            figures: true,
            figure_format: "png".into(),
            snapshots: Vec::new(),
            vtk: false,
            confidence_level: 0.95,
            target_ci: Vec::new(),
            threshold_probability: None,
            threshold_key: None,
        };
        if let Some(t) = table("output") {
            for (k, v) in t {
                let path = format!("output.{k}");
                match k.as_str() {
                    "figures" | "vtk" => {
                        let b = v.as_bool().ok_or_else(|| {
                            ctx.err(
                                &path,
                                format!("expected true or false, got {}", type_name(v)),
                            )
                        })?;
                        if k == "figures" {
                            out.figures = b
                        } else {
                            out.vtk = b
                        }
                    }
                    "snapshots" => {
                        let arr = v.as_array().ok_or_else(|| {
                            ctx.err(&path, "expected a list such as [\"50us\", 1200, \"final\"]")
                        })?;
                        for (n, x) in arr.iter().enumerate() {
                            let text = match x {
                                toml::Value::String(s) => s.clone(),
                                toml::Value::Integer(i) if *i >= 0 => i.to_string(),
                                other => {
                                    return Err(ctx.err(
                                        &format!("{path}[{n}]"),
                                        format!(
                                            "expected a step or a time, got {}",
                                            type_name(other)
                                        ),
                                    ));
                                }
                            };
                            out.snapshots.push(
                                SnapshotAt::parse(&text)
                                    .map_err(|e| ctx.err(&format!("{path}[{n}]"), e))?,
                            );
                        }
                    }
                    "figure_format" => match v.as_str() {
                        Some(f @ ("png" | "svg")) => out.figure_format = f.to_string(),
                        _ => return Err(ctx.err(&path, "expected \"png\" or \"svg\"")),
                    },
                    "confidence_level" => {
                        let c = v
                            .as_float()
                            .ok_or_else(|| ctx.err(&path, "expected a number in (0, 1)"))?;
                        if !(c > 0.0 && c < 1.0) {
                            return Err(ctx.err(&path, format!("{c} is not in (0, 1)")));
                        }
                        out.confidence_level = c;
                    }
                    "target_ci" => {
                        let t = v.as_table().ok_or_else(|| {
                            ctx.err(&path, "expected a table of metric = half-width")
                        })?;
                        for (m, h) in t {
                            let p = format!("{path}.{m}");
                            MetricSet::parse([m.as_str()])
                                .map_err(|e| ctx.err(&p, e.to_string()))?;
                            let h = h
                                .as_float()
                                .or_else(|| h.as_integer().map(|i| i as f64))
                                .filter(|h| *h > 0.0)
                                .ok_or_else(|| ctx.err(&p, "expected a positive half-width"))?;
                            out.target_ci.push((m.clone(), h));
                        }
                    }
                    "threshold_probability" => {
                        let p = v
                            .as_float()
                            .filter(|p| *p > 0.0 && *p < 1.0)
                            .ok_or_else(|| ctx.err(&path, "expected a probability in (0, 1)"))?;
                        out.threshold_probability = Some(p);
                    }
                    "threshold_key" => {
                        let k = v
                            .as_str()
                            .ok_or_else(|| ctx.err(&path, "expected a parameter key"))?;
                        out.threshold_key = Some(param_key("grid", k));
                    }
                    _ => return Err(ctx.unknown(&path, &OUTPUT_KEYS)),
                }
            }
        }
        let design = match table("design") {
            Some(t) => Design::parse(&ctx, t, &params, &grid, &metrics, base_seed)?,
            None => Design::grid(),
        };
        check_targets(&ctx, seed_rule, &out, &metrics)?;
        if let Some(k) = &out.threshold_key
            && !grid.iter().any(|(g, _)| g == k)
            && !design.has_range(k)
        {
            return Err(ctx.err(
                "output.threshold_key",
                format!("{k} is neither a [grid] axis nor a design range"),
            ));
        }
        let description = get_str(study, "study", "description")?.unwrap_or_default();
        Ok(StudyFile {
            path: PathBuf::from(file),
            file_hash,
            name,
            scene,
            description,
            seeds,
            seed_rule,
            base_seed,
            output,
            run_timeout,
            params,
            grid,
            design,
            metrics,
            output_options: out,
        })
    }

    /// The same study with `axes` as its grid: what the report layer reads, which lists every
    /// axis of the plan (grid, design ranges) with the values the plan holds.
    pub fn with_axes(&self, axes: Vec<(String, Vec<Value>)>) -> StudyFile {
        StudyFile {
            grid: axes,
            ..self.clone()
        }
    }

    /// The parameter thresholds of yes/no metrics are on: `[output] threshold_key`, else the
    /// bisection key, else `loading.load` when it is an axis of the grid or the design.
    pub fn threshold_key(&self) -> Option<&str> {
        if let Some(k) = &self.output_options.threshold_key {
            return Some(k);
        }
        if let Some(b) = &self.design.bisection {
            return Some(&b.key);
        }
        let load = "loading.load";
        (self.grid.iter().any(|(k, _)| k == load) || self.design.has_range(load)).then_some(load)
    }
}

/// `[study] seeds = { pilot = n₀, max = N }`.
fn parse_seeds(ctx: &Ctx, t: &toml::Table) -> Result<SeedRule, StudyError> {
    for k in t.keys() {
        if !SEEDS_KEYS.contains(&k.as_str()) {
            return Err(ctx.unknown(&format!("study.seeds.{k}"), &SEEDS_KEYS));
        }
    }
    let int = |k: &str| -> Result<u64, StudyError> {
        match t.get(k) {
            Some(toml::Value::Integer(i)) if *i >= 2 => Ok(*i as u64),
            Some(_) => Err(ctx.err(
                &format!("study.seeds.{k}"),
                "expected an integer of at least 2 (Stein's pilot needs two values for its SD)",
            )),
            None => Err(ctx.err(
                &format!("study.seeds.{k}"),
                "is required: seeds = { pilot = 10, max = 200 }",
            )),
        }
    };
    let (pilot, max) = (int("pilot")?, int("max")?);
    if max < pilot {
        return Err(ctx.err(
            "study.seeds.max",
            format!("{max} is below the pilot's {pilot} seeds"),
        ));
    }
    Ok(SeedRule::ToTarget { pilot, max })
}

/// Stein's procedure needs a target half-width for at least one metric the study computes,
/// and a mean to aim at: a yes/no metric is a proportion with a Wilson interval, not a mean.
fn check_targets(
    ctx: &Ctx,
    rule: SeedRule,
    out: &OutputOptions,
    metrics: &MetricSet,
) -> Result<(), StudyError> {
    let SeedRule::ToTarget { .. } = rule else {
        return Ok(());
    };
    if out.target_ci.is_empty() {
        return Err(ctx.err(
            "study.seeds",
            "seeds = { pilot, max } needs [output] target_ci = { metric = half-width }",
        ));
    }
    for (m, _) in &out.target_ci {
        let path = format!("output.target_ci.{m}");
        if !metrics.contains(m) {
            return Err(ctx.err(&path, "not among the study's [metrics] names"));
        }
        if metric_kind(m) == MetricKind::Bool {
            return Err(ctx.err(
                &path,
                "a yes/no metric is a proportion; Stein's procedure targets the CI of a mean",
            ));
        }
    }
    Ok(())
}
