//! The `[grid]` table: the factorial axes, each a scene parameter and its list of values
//! (every value checked against the scene). `material.kernel = [...]` (a nested table in
//! TOML) and `"material.kernel" = [...]` (a quoted key) name the same axis; `load`, `M` and
//! `heterogeneity` are short names (`param_key`).

use super::overrides::{param_key, set_param};
use crate::common::Value;
use crate::scene::params::Params;
use crate::study::keys::{Ctx, StudyError, flatten_keys, type_name, value};

/// Grid axes in file order: (scene parameter key, values).
pub(super) type Axes = Vec<(String, Vec<Value>)>;

/// Reads `[grid]` (no axes without one); every value is tried on a copy of `params`.
pub(super) fn read_grid(
    ctx: &Ctx,
    table: Option<&toml::Table>,
    params: &Params,
) -> Result<Axes, StudyError> {
    let mut grid: Axes = Vec::new();
    let Some(t) = table else { return Ok(grid) };
    for (k, v) in flatten_keys(t) {
        let path = format!("grid.{k}");
        let pkey = param_key("grid", &k);
        let values = axis_values(ctx, &path, &pkey, v, params)?;
        if grid.iter().any(|(g, _)| *g == pkey) {
            return Err(ctx.err(&path, "this parameter is already a grid axis"));
        }
        grid.push((pkey, values));
    }
    Ok(grid)
}

/// One axis: a non-empty list, each value one the scene accepts for `pkey`.
fn axis_values(
    ctx: &Ctx,
    path: &str,
    pkey: &str,
    v: &toml::Value,
    params: &Params,
) -> Result<Vec<Value>, StudyError> {
    let arr = v.as_array().ok_or_else(|| {
        ctx.err(
            path,
            format!("expected a list of values, got {}", type_name(v)),
        )
    })?;
    if arr.is_empty() {
        return Err(ctx.err(path, "the list of values is empty"));
    }
    let mut probe = params.clone();
    let mut values = Vec::new();
    for (n, x) in arr.iter().enumerate() {
        set_param(ctx, &mut probe, &format!("{path}[{n}]"), pkey, x)?;
        values.push(value(x).unwrap_or(Value::Bool(false)));
    }
    Ok(values)
}
