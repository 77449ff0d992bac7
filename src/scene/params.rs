//! Named scene parameters: one registry of every key a scene accepts, its type, unit, range and
//! default, so that the CLI (`--set key=value`), study files and reports all speak the same
//! dotted names, and every bad value gets an error naming the key and the reason.

pub use crate::common::Value;
use std::collections::BTreeMap;

/// What a key accepts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    /// A finite number in [min, max]; `open_min` excludes min itself.
    Float {
        /// Lower bound.
        min: f64,
        /// Upper bound (inclusive).
        max: f64,
        /// Whether `min` itself is excluded.
        open_min: bool,
    },
    /// An integer in [min, max].
    Int {
        /// Lower bound (inclusive).
        min: i64,
        /// Upper bound (inclusive).
        max: i64,
    },
    /// true or false.
    Bool,
    /// One of a list of words.
    Choice(&'static [&'static str]),
}

/// One accepted key.
#[derive(Debug, Clone, Copy)]
pub struct ParamSpec {
    /// Dotted key, e.g. `material.youngs_modulus`.
    pub key: &'static str,
    /// SI unit, empty for a pure number.
    pub unit: &'static str,
    /// One line on what it is.
    pub doc: &'static str,
    /// What it accepts.
    pub kind: Kind,
}

/// A number > 0.
pub const POSITIVE: Kind = Kind::Float {
    min: 0.0,
    max: f64::INFINITY,
    open_min: true,
};
/// A number ≥ 0.
pub const NON_NEGATIVE: Kind = Kind::Float {
    min: 0.0,
    max: f64::INFINITY,
    open_min: false,
};

/// A parameter the scene cannot accept.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key}: {reason}")]
pub struct ParamError {
    /// The key, as the scene names it.
    pub key: String,
    /// Why it is refused.
    pub reason: String,
}

impl ParamError {
    /// An error of `key` for `reason`.
    pub fn new(key: &str, reason: impl Into<String>) -> ParamError {
        ParamError {
            key: key.to_string(),
            reason: reason.into(),
        }
    }
}

/// Short names accepted for the keys studies vary most.
pub const ALIASES: [(&str, &str); 2] = [("load", "loading.load"), ("M", "heterogeneity")];

/// The resolved parameters of one scene: its defaults with the user's overrides applied.
#[derive(Debug, Clone)]
pub struct Params {
    specs: &'static [ParamSpec],
    values: BTreeMap<&'static str, Value>,
}

impl PartialEq for Params {
    fn eq(&self, other: &Params) -> bool {
        self.values == other.values
    }
}

impl Params {
    /// Parameters of keys `specs` with the values `defaults` (every default must be a key of
    /// `specs`; checked in debug builds).
    pub fn new(specs: &'static [ParamSpec], defaults: &[(&'static str, Value)]) -> Params {
        let mut values = BTreeMap::new();
        for (k, v) in defaults {
            debug_assert!(
                specs.iter().any(|s| s.key == *k),
                "default for unknown key {k}"
            );
            values.insert(*k, v.clone());
        }
        Params { specs, values }
    }

    /// Every key these parameters accept.
    pub fn specs(&self) -> &'static [ParamSpec] {
        self.specs
    }

    /// All set values, sorted by key (the canonical form that run keys are hashed from).
    pub fn iter(&self) -> impl Iterator<Item = (&'static str, &Value)> {
        self.values.iter().map(|(k, v)| (*k, v))
    }

    fn spec(&self, key: &str) -> Result<&'static ParamSpec, ParamError> {
        let key = ALIASES
            .iter()
            .find(|(a, _)| *a == key)
            .map_or(key, |(_, k)| k);
        self.specs.iter().find(|s| s.key == key).ok_or_else(|| {
            let near = nearest(key, self.specs.iter().map(|s| s.key));
            ParamError::new(
                key,
                match near {
                    Some(n) => format!("unknown key for this scene; did you mean `{n}`?"),
                    None => "unknown key for this scene".to_string(),
                },
            )
        })
    }

    /// Sets a value after checking its type and range.
    pub fn set(&mut self, key: &str, value: Value) -> Result<(), ParamError> {
        let spec = self.spec(key)?;
        let value = check(spec, value)?;
        self.values.insert(spec.key, value);
        Ok(())
    }

    /// Parses `text` as the key's type (CLI `--set key=value`) and sets it.
    pub fn set_text(&mut self, key: &str, text: &str) -> Result<(), ParamError> {
        let spec = self.spec(key)?;
        let t = text.trim();
        let value = match spec.kind {
            Kind::Float { .. } => t
                .parse::<f64>()
                .map(Value::Float)
                .map_err(|_| ParamError::new(spec.key, format!("`{t}` is not a number")))?,
            Kind::Int { .. } => t
                .parse::<i64>()
                .map(Value::Int)
                .map_err(|_| ParamError::new(spec.key, format!("`{t}` is not an integer")))?,
            Kind::Bool => t
                .parse::<bool>()
                .map(Value::Bool)
                .map_err(|_| ParamError::new(spec.key, format!("`{t}` is not true or false")))?,
            Kind::Choice(_) => Value::Text(t.trim_matches('"').to_string()),
        };
        self.set(key, value)
    }

    /// A number. The scene's own code asks only for keys it declared with their type, so a
    /// wrong key or type here is a bug in the scene, not a user error: it panics.
    pub fn f64(&self, key: &str) -> f64 {
        match self.values.get(key) {
            Some(Value::Float(x)) => *x,
            Some(Value::Int(x)) => *x as f64,
            other => panic!("scene parameter {key} is not a number: {other:?}"),
        }
    }

    /// A float that may be left unset (derived defaults such as the thickness).
    pub fn opt_f64(&self, key: &str) -> Option<f64> {
        self.values.contains_key(key).then(|| self.f64(key))
    }

    /// An integer (panics like [`Params::f64`] on a key or type the scene did not declare).
    pub fn int(&self, key: &str) -> i64 {
        match self.values.get(key) {
            Some(Value::Int(x)) => *x,
            other => panic!("scene parameter {key} is not an integer: {other:?}"),
        }
    }

    /// A yes/no (panics like [`Params::f64`] on a key or type the scene did not declare).
    pub fn bool(&self, key: &str) -> bool {
        match self.values.get(key) {
            Some(Value::Bool(x)) => *x,
            other => panic!("scene parameter {key} is not a boolean: {other:?}"),
        }
    }

    /// A word (panics like [`Params::f64`] on a key or type the scene did not declare).
    pub fn text(&self, key: &str) -> &str {
        match self.values.get(key) {
            Some(Value::Text(x)) => x,
            other => panic!("scene parameter {key} is not text: {other:?}"),
        }
    }
}

fn check(spec: &ParamSpec, value: Value) -> Result<Value, ParamError> {
    let bad = |why: String| ParamError::new(spec.key, why);
    match (spec.kind, value) {
        (Kind::Float { min, max, open_min }, v @ (Value::Float(_) | Value::Int(_))) => {
            let x = match v {
                Value::Float(x) => x,
                Value::Int(i) => i as f64,
                _ => unreachable!(),
            };
            let low_ok = if open_min { x > min } else { x >= min };
            if !x.is_finite() || !low_ok || x > max {
                let lo = if open_min { "(" } else { "[" };
                return Err(bad(format!(
                    "{x} is outside the allowed range {lo}{min}, {max}] {}",
                    spec.unit
                )));
            }
            Ok(Value::Float(x))
        }
        (Kind::Int { min, max }, Value::Int(i)) => {
            if i < min || i > max {
                return Err(bad(format!("{i} is outside [{min}, {max}]")));
            }
            Ok(Value::Int(i))
        }
        (Kind::Bool, Value::Bool(b)) => Ok(Value::Bool(b)),
        (Kind::Choice(names), Value::Text(t)) => {
            if names.contains(&t.as_str()) {
                Ok(Value::Text(t))
            } else {
                Err(bad(format!(
                    "`{t}` is not one of {}",
                    names
                        .iter()
                        .map(|n| format!("`{n}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                )))
            }
        }
        (kind, v) => Err(bad(format!(
            "expected {}, got {v}",
            match kind {
                Kind::Float { .. } => "a number",
                Kind::Int { .. } => "an integer",
                Kind::Bool => "true or false",
                Kind::Choice(_) => "a string",
            }
        ))),
    }
}

/// The candidate closest to `key` by edit distance, if it is close enough to be a typo.
pub fn nearest<'a>(key: &str, candidates: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        // Compare against the whole key and against its last component.
        let tail = c.rsplit('.').next().unwrap_or(c);
        let d = levenshtein(key, c).min(levenshtein(key, tail));
        if best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.filter(|(d, _)| *d <= key.len().max(3) / 2 + 1)
        .map(|(_, c)| c)
}

fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    static SPECS: [ParamSpec; 2] = [
        ParamSpec {
            key: "material.youngs_modulus",
            unit: "Pa",
            doc: "",
            kind: POSITIVE,
        },
        ParamSpec {
            key: "material.kernel",
            unit: "",
            doc: "",
            kind: Kind::Choice(&["quadratic", "constant"]),
        },
    ];

    #[test]
    fn errors_name_the_key_and_the_reason() {
        let mut p = Params::new(&SPECS, &[("material.youngs_modulus", Value::Float(1.0))]);
        let e = p
            .set("material.youngs_modulus", Value::Float(-1.0))
            .unwrap_err();
        assert_eq!(e.key, "material.youngs_modulus");
        assert!(e.reason.contains("outside"), "{e}");
        let e = p
            .set("material.youngs_modulu", Value::Float(1.0))
            .unwrap_err();
        assert!(
            e.reason.contains("did you mean `material.youngs_modulus`"),
            "{e}"
        );
        let e = p.set_text("material.kernel", "cubic").unwrap_err();
        assert!(e.reason.contains("`quadratic`"), "{e}");
        assert!(p.set_text("material.youngs_modulus", "7.2e9").is_ok());
        assert_eq!(p.f64("material.youngs_modulus"), 7.2e9);
    }
}
