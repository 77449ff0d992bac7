//! A parameter value: what a study file, a `--set key=value`, a grid axis and a stored run
//! record hold for one scene parameter.

use serde::{Deserialize, Serialize};
use std::fmt;

/// A parameter value. Stored untagged in run records (`0.05`, `3`, `true`, `"quadratic"`);
/// the variant order is the order in which serde tries them on reading, so an integer stays
/// an integer and a float a float.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Value {
    /// true or false.
    Bool(bool),
    /// An integer.
    Int(i64),
    /// A number.
    Float(f64),
    /// A word from a list of choices.
    Text(String),
}

impl Value {
    /// The value as a number (integers too), if it is one.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Float(x) => Some(*x),
            Value::Int(i) => Some(*i as f64),
            _ => None,
        }
    }
}

impl fmt::Display for Value {
    /// The canonical text that run keys are hashed from: `{:?}` keeps a float recognisable
    /// (1.0, not 1) and round-trips exactly; text is quoted.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Float(x) => write!(f, "{x:?}"),
            Value::Int(x) => write!(f, "{x}"),
            Value::Bool(x) => write!(f, "{x}"),
            Value::Text(x) => write!(f, "\"{x}\""),
        }
    }
}
