//! A parameter value: what a study file, a `--set key=value`, a grid axis and a stored run
//! record hold for one scene parameter.

use serde::{Deserialize, Serialize};
use std::fmt;

/// A parameter value. Stored untagged in run records (`0.05`, `3`, `true`, `"quadratic"`);
/// read back in the variant order (an integer that fits i64 stays an integer, a float a
/// float), as serde's untagged reader did but without its buffering and its error message
/// for every rejected variant (the cost of reading 10⁶ records).
#[derive(Debug, Clone, PartialEq, Serialize)]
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

impl<'de> Deserialize<'de> for Value {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = Value;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a yes/no, an integer, a number or a text")
            }
            fn visit_bool<E>(self, b: bool) -> Result<Value, E> {
                Ok(Value::Bool(b))
            }
            fn visit_i64<E>(self, i: i64) -> Result<Value, E> {
                Ok(Value::Int(i))
            }
            fn visit_u64<E>(self, u: u64) -> Result<Value, E> {
                Ok(i64::try_from(u).map_or(Value::Float(u as f64), Value::Int))
            }
            fn visit_f64<E>(self, x: f64) -> Result<Value, E> {
                Ok(Value::Float(x))
            }
            fn visit_str<E>(self, s: &str) -> Result<Value, E> {
                Ok(Value::Text(s.to_string()))
            }
            fn visit_string<E>(self, s: String) -> Result<Value, E> {
                Ok(Value::Text(s))
            }
        }
        d.deserialize_any(V)
    }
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

#[cfg(test)]
mod tests {
    use super::Value::{self, *};

    /// JSON and TOML read back to the variants the untagged reader gave; others refused.
    #[test]
    fn values_read_in_variant_order() {
        let json = |s: &str| serde_json::from_str::<Value>(s).ok();
        assert_eq!(json("true"), Some(Bool(true)));
        assert_eq!(json("-3"), Some(Int(-3)));
        assert_eq!(
            json("18446744073709551615"),
            Some(Float(1.8446744073709552e19))
        );
        assert_eq!(json("3.0"), Some(Float(3.0)));
        assert_eq!(json("\"quadratic\""), Some(Text("quadratic".into())));
        assert_eq!(json("[1]"), None);
        #[derive(serde::Deserialize)]
        struct W {
            x: Value,
        }
        let toml = |s: &str| toml::from_str::<W>(s).ok().map(|w| w.x);
        assert_eq!(toml("x = 3"), Some(Int(3)));
        assert_eq!(toml("x = 0.05"), Some(Float(0.05)));
        assert_eq!(toml("x = false"), Some(Bool(false)));
        assert_eq!(toml("x = 'conical'"), Some(Text("conical".into())));
        assert_eq!(toml("x = [1, 2]"), None);
        for v in [Bool(true), Int(7), Float(0.1), Text("a".into())] {
            let text = serde_json::to_string(&v).unwrap();
            assert_eq!(serde_json::from_str::<Value>(&text).unwrap(), v, "{text}");
        }
    }
}
