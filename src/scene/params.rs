//! The parameter registry a scene's keys live in (`crate::common::params`), under the name the
//! scenes and study files use.

pub use crate::common::params::{ALIASES, ParamError, Params, nearest};
pub use crate::common::{Choice, Key, Kind, NON_NEGATIVE, POSITIVE, ParamSpec, ParamType, Value};
