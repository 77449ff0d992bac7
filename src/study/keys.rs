//! The parts of reading a TOML study or suite file that both share: the error that names the
//! file, the key path and the reason; the key-path context; name rules; key flattening; TOML
//! parsing with line numbers; reading the file with its hash.

use crate::common::{Value, sha256_hex};
use crate::scene::params::nearest;
use std::path::Path;

/// A study-file error: the file, the key path and the reason (exit code 2).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}: {key}: {reason}")]
pub struct StudyError {
    /// The file, as given.
    pub file: String,
    /// The key path, as the file writes it (`grid.load[2]`, `case.x.set.solver.dt`).
    pub key: String,
    /// Why it is refused.
    pub reason: String,
}

/// Names a key path in errors: the file and a prefix put before every key. Shared with the
/// suite files (study::suite), which add their own checks to it.
pub(crate) struct Ctx<'a> {
    pub(crate) file: &'a str,
    /// Put before every key path (empty for a study file).
    pub(crate) prefix: &'a str,
}

/// A name that can be a folder: letters, digits, '-', '_' or '.', starting with a letter or
/// digit (so never `.` or `..`, which would put results outside their folder).
pub(crate) fn valid_name(s: &str) -> bool {
    s.chars().next().is_some_and(|c| c.is_ascii_alphanumeric())
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
}

/// Why a name is not [`valid_name`].
pub(crate) fn name_rule(name: &str) -> String {
    format!("`{name}` must be letters, digits, '-', '_' or '.', starting with a letter or digit")
}

/// The leaves of a TOML table as dotted keys: `"material.kernel" = x` and
/// `material = { kernel = x }` both give `material.kernel`.
pub(crate) fn flatten_keys(t: &toml::Table) -> Vec<(String, &toml::Value)> {
    fn walk<'a>(prefix: &str, t: &'a toml::Table, out: &mut Vec<(String, &'a toml::Value)>) {
        for (k, v) in t {
            let key = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            match v {
                toml::Value::Table(inner) => walk(&key, inner, out),
                _ => out.push((key, v)),
            }
        }
    }
    let mut out = Vec::new();
    walk("", t, &mut out);
    out
}

impl Ctx<'_> {
    pub(crate) fn err(&self, key: &str, reason: impl Into<String>) -> StudyError {
        StudyError {
            file: self.file.to_string(),
            key: format!("{}{key}", self.prefix),
            reason: reason.into(),
        }
    }

    pub(crate) fn unknown(&self, key: &str, valid: &[&str]) -> StudyError {
        let tail = key.rsplit('.').next().unwrap_or(key);
        let hint = nearest(tail, valid.iter().copied())
            .map(|n| format!("; did you mean `{n}`?"))
            .unwrap_or_default();
        self.err(key, format!("unknown key{hint}"))
    }
}

/// A TOML scalar as a parameter value (None for lists, tables, dates).
pub(crate) fn value(v: &toml::Value) -> Option<Value> {
    match v {
        toml::Value::Float(x) => Some(Value::Float(*x)),
        toml::Value::Integer(i) => Some(Value::Int(*i)),
        toml::Value::Boolean(b) => Some(Value::Bool(*b)),
        toml::Value::String(s) => Some(Value::Text(s.clone())),
        _ => None,
    }
}

/// "a string", "a list", ... for error messages.
pub(crate) fn type_name(v: &toml::Value) -> &'static str {
    match v {
        toml::Value::String(_) => "a string",
        toml::Value::Integer(_) => "an integer",
        toml::Value::Float(_) => "a number",
        toml::Value::Boolean(_) => "a boolean",
        toml::Value::Datetime(_) => "a date",
        toml::Value::Array(_) => "a list",
        toml::Value::Table(_) => "a table",
    }
}

/// Parses TOML text; a syntax error names its line.
pub fn parse_toml(text: &str, file: &str) -> Result<toml::Table, StudyError> {
    text.parse().map_err(|e: toml::de::Error| {
        let at = e
            .span()
            .map(|s| {
                let line = text[..s.start.min(text.len())].matches('\n').count() + 1;
                format!("line {line}")
            })
            .unwrap_or_else(|| "syntax".into());
        StudyError {
            file: file.to_string(),
            key: at,
            reason: format!("TOML syntax error: {}", e.message()),
        }
    })
}

/// A study or suite file's text and the SHA-256 of its bytes; errors name the file.
pub(crate) fn read_text(path: &Path) -> Result<(String, String), StudyError> {
    let file = path.display().to_string();
    let ctx = Ctx {
        file: &file,
        prefix: "",
    };
    let bytes =
        std::fs::read(path).map_err(|e| ctx.err("-", format!("cannot read the file: {e}")))?;
    let hash = sha256_hex(&bytes);
    let text = String::from_utf8(bytes).map_err(|_| ctx.err("-", "the file is not UTF-8"))?;
    Ok((text, hash))
}
