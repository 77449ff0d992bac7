//! The `[metrics]` table: `names` (the metrics to compute, default all) and the two
//! parameters of the crack measures, `crack_threshold` and `sample_interval`, which are scene
//! parameters `metrics.<key>`.

use super::overrides::set_param;
use super::spec::names;
use crate::record::MetricSet;
use crate::scene::params::Params;
use crate::study::keys::{Ctx, StudyError};

/// Reads `[metrics]` (all metrics without one); its parameters go into `params`.
pub(super) fn read_metrics(
    ctx: &Ctx,
    table: Option<&toml::Table>,
    params: &mut Params,
) -> Result<MetricSet, StudyError> {
    let mut metrics = MetricSet::all();
    for (k, v) in table.into_iter().flatten() {
        let path = format!("metrics.{k}");
        match k.as_str() {
            "names" => metrics = metric_names(ctx, &path, v)?,
            "crack_threshold" | "sample_interval" => set_param(ctx, params, &path, &path, v)?,
            _ => return Err(ctx.unknown(&path, &names("metrics"))),
        }
    }
    Ok(metrics)
}

/// `names = ["crack_length", ...]`: a non-empty list of known metric names.
fn metric_names(ctx: &Ctx, path: &str, v: &toml::Value) -> Result<MetricSet, StudyError> {
    let arr = v
        .as_array()
        .ok_or_else(|| ctx.err(path, "expected a list of metric names"))?;
    let names: Vec<&str> = arr
        .iter()
        .map(|x| {
            x.as_str()
                .ok_or_else(|| ctx.err(path, "expected a list of strings"))
        })
        .collect::<Result<_, _>>()?;
    if names.is_empty() {
        return Err(ctx.err(path, "the list of metrics is empty"));
    }
    MetricSet::parse(names).map_err(|e| ctx.err(path, e.to_string()))
}
