//! The `[study]` table: name, scene, description, seeds (a number or Stein's
//! `{ pilot, max }`, study::seeds), base seed, output folder and per-run time limit.

use super::section::{Section, number};
use super::spec::names;
use crate::scene::Scene;
use crate::study::keys::{Ctx, StudyError, name_rule, valid_name};
use crate::study::seeds::SeedRule;
use std::path::PathBuf;

/// What `[study]` says, checked.
pub(super) struct StudyTable {
    pub(super) name: String,
    pub(super) scene: &'static dyn Scene,
    pub(super) description: String,
    pub(super) seed_rule: SeedRule,
    pub(super) base_seed: u64,
    pub(super) output: PathBuf,
    pub(super) run_timeout: Option<f64>,
}

impl StudyTable {
    /// Reads `[study]` (`None`: the table is missing, an error).
    pub(super) fn read(ctx: &Ctx, table: Option<&toml::Table>) -> Result<StudyTable, StudyError> {
        let table = table.ok_or_else(|| ctx.err("study", "the [study] table is missing"))?;
        let s = Section {
            ctx,
            name: "study",
            table,
        };
        s.only(&names("study"))?;
        let name = s.required_string("name")?;
        if !valid_name(&name) {
            return Err(s.err("name", name_rule(&name)));
        }
        let scene_name = s.required_string("scene")?;
        let scene = crate::scene::find(&scene_name).map_err(|e| s.err("scene", e.reason))?;
        let seed_rule = seed_rule(&s)?;
        let base_seed = s.int("base_seed", 0)?.unwrap_or(1) as u64;
        let output = s
            .string("output")?
            .map(PathBuf::from)
            .unwrap_or_else(|| PathBuf::from("results").join(&name));
        Ok(StudyTable {
            run_timeout: run_timeout(&s)?,
            description: s.string("description")?.unwrap_or_default(),
            name,
            scene,
            seed_rule,
            base_seed,
            output,
        })
    }
}

/// `seeds = n` (default 1) or `seeds = { pilot = n₀, max = N }`.
fn seed_rule(s: &Section) -> Result<SeedRule, StudyError> {
    match s.table.get("seeds") {
        Some(toml::Value::Table(t)) => stein_seeds(s.ctx, t),
        _ => Ok(SeedRule::Fixed(s.int("seeds", 1)?.unwrap_or(1) as u64)),
    }
}

/// `run_timeout_s`: a positive number of seconds, if given.
fn run_timeout(s: &Section) -> Result<Option<f64>, StudyError> {
    let Some(v) = s.table.get("run_timeout_s") else {
        return Ok(None);
    };
    match number(v) {
        Some(x) if x > 0.0 && x.is_finite() => Ok(Some(x)),
        _ => Err(s.err("run_timeout_s", "must be a positive number of seconds")),
    }
}

/// `[study] seeds = { pilot = n₀, max = N }`.
fn stein_seeds(ctx: &Ctx, table: &toml::Table) -> Result<SeedRule, StudyError> {
    let s = Section {
        ctx,
        name: "study.seeds",
        table,
    };
    s.only(&names("study.seeds"))?;
    let int = |k: &str| -> Result<u64, StudyError> {
        match table.get(k) {
            Some(toml::Value::Integer(i)) if *i >= 2 => Ok(*i as u64),
            Some(_) => Err(s.err(
                k,
                "expected an integer of at least 2 (Stein's pilot needs two values for its SD)",
            )),
            None => Err(s.err(k, "is required: seeds = { pilot = 10, max = 200 }")),
        }
    };
    let (pilot, max) = (int("pilot")?, int("max")?);
    if max < pilot {
        return Err(s.err("max", format!("{max} is below the pilot's {pilot} seeds")));
    }
    Ok(SeedRule::ToTarget { pilot, max })
}
