//! The study file: `[study]`, `[scene]`, `[material]`, `[heterogeneity]`, `[loading]`,
//! `[solver]`, `[grid]`, `[design]`, `[metrics]`, `[output]`. Every key is checked; an unknown
//! key is an error with its path and the nearest valid name, a bad value one with the reason.
//!
//! Each table is read by its own module beside this one (`file/`): `[study]` by
//! `study_table`, the parameter overrides by `overrides`, `[metrics]`, `[grid]` and
//! `[output]` by the modules of those names, `[design]` by `study::design`; this module
//! reads them in order (the overrides before `[metrics]` and `[grid]`, which are checked
//! against the parameters they set) and assembles the [`StudyFile`].

mod grid;
mod metrics;
mod output;
mod overrides;
mod section;
pub mod spec;
mod study_table;

pub use output::OutputOptions;
pub(crate) use overrides::param_key;

use crate::common::Value;
use crate::record::MetricSet;
use crate::scene::Scene;
use crate::scene::params::Params;
use crate::study::design::Design;
use crate::study::keys::{Ctx, StudyError, parse_toml, read_text};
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
        overrides::check_sections(&ctx, doc)?;
        let table = |name: &str| doc.get(name).and_then(toml::Value::as_table);
        let study = study_table::StudyTable::read(&ctx, table("study"))?;
        let mut params = study.scene.defaults();
        overrides::apply_overrides(&ctx, doc, &mut params)?;
        let metrics = metrics::read_metrics(&ctx, table("metrics"), &mut params)?;
        let grid = grid::read_grid(&ctx, table("grid"), &params)?;
        let out = output::read_output(&ctx, table("output"))?;
        let design = match table("design") {
            Some(t) => Design::parse(&ctx, t, &params, &grid, &metrics, study.base_seed)?,
            None => Design::grid(),
        };
        crate::study::design::check_saltelli_seeds(&ctx, &design, study.seed_rule)?;
        output::check_targets(&ctx, study.seed_rule, &out, &metrics)?;
        output::check_threshold_key(&ctx, &out, &grid, &design)?;
        Ok(StudyFile {
            path: PathBuf::from(file),
            file_hash,
            name: study.name,
            scene: study.scene,
            description: study.description,
            seeds: study.seed_rule.initial(),
            seed_rule: study.seed_rule,
            base_seed: study.base_seed,
            output: study.output,
            run_timeout: study.run_timeout,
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
