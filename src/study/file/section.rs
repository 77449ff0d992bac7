//! One table of a study file read with its key path: the unknown-key check with the nearest
//! valid name, and typed reads whose errors name `<table>.<key>` and the type found.

use crate::study::keys::{Ctx, StudyError, type_name};

/// A table of the study file (`[study]`, `[output]`, ...) and the name errors put before
/// its keys.
pub(super) struct Section<'a> {
    pub(super) ctx: &'a Ctx<'a>,
    /// The table's key path (`study`, `study.seeds`).
    pub(super) name: &'a str,
    pub(super) table: &'a toml::Table,
}

impl Section<'_> {
    /// `<table>.<key>`.
    pub(super) fn path(&self, key: &str) -> String {
        format!("{}.{key}", self.name)
    }

    /// An error at `<table>.<key>`.
    pub(super) fn err(&self, key: &str, reason: impl Into<String>) -> StudyError {
        self.ctx.err(&self.path(key), reason)
    }

    /// Refuses the first key (in key order) that is not in `valid`, naming the nearest.
    pub(super) fn only(&self, valid: &[&str]) -> Result<(), StudyError> {
        match self.table.keys().find(|k| !valid.contains(&k.as_str())) {
            Some(k) => Err(self.ctx.unknown(&self.path(k), valid)),
            None => Ok(()),
        }
    }

    /// A string, if the key is there.
    pub(super) fn string(&self, key: &str) -> Result<Option<String>, StudyError> {
        match self.table.get(key) {
            None => Ok(None),
            Some(toml::Value::String(s)) => Ok(Some(s.clone())),
            Some(v) => Err(self.err(key, format!("expected a string, got {}", type_name(v)))),
        }
    }

    /// A string that must be there.
    pub(super) fn required_string(&self, key: &str) -> Result<String, StudyError> {
        self.string(key)?
            .ok_or_else(|| self.err(key, "is required"))
    }

    /// An integer of at least `min`, if the key is there.
    pub(super) fn int(&self, key: &str, min: i64) -> Result<Option<i64>, StudyError> {
        match self.table.get(key) {
            None => Ok(None),
            Some(toml::Value::Integer(i)) if *i >= min => Ok(Some(*i)),
            Some(toml::Value::Integer(i)) => {
                Err(self.err(key, format!("must be at least {min}, got {i}")))
            }
            Some(v) => Err(self.err(key, format!("expected an integer, got {}", type_name(v)))),
        }
    }
}

/// A TOML number, integer or float, as f64.
pub(super) fn number(v: &toml::Value) -> Option<f64> {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}
