//! The tables of a study file as a whole, and the fixed overrides of the scene's parameters:
//! `[scene]`, `[material]`, `[heterogeneity]`, `[loading]`, `[solver]` set `<table>.<key>`
//! (`material.heterogeneity` is the short `heterogeneity`); a key the scene does not have is
//! refused with the nearest parameter name.

use super::spec::table_names;
use crate::scene::params::{Params, nearest};
use crate::study::keys::{Ctx, StudyError, type_name, value};

/// The tables whose keys are scene parameters, in the order they are applied.
const OVERRIDES: [&str; 5] = ["scene", "material", "heterogeneity", "loading", "solver"];

/// Refuses a top-level key that is not a known table, or a known one that is not a table.
pub(super) fn check_sections(ctx: &Ctx, doc: &toml::Table) -> Result<(), StudyError> {
    let sections = table_names();
    for (k, v) in doc {
        if !sections.contains(&k.as_str()) {
            return Err(ctx.unknown(k, &sections));
        }
        if !v.is_table() {
            return Err(ctx.err(k, format!("must be a table ([{k}]), got {}", type_name(v))));
        }
    }
    Ok(())
}

/// Study-file section and key → scene parameter key.
pub(crate) fn param_key(section: &str, key: &str) -> String {
    match (section, key) {
        ("material", "heterogeneity") | ("grid", "heterogeneity") | ("grid", "M") => {
            "heterogeneity".into()
        }
        ("grid", "load") => "loading.load".into(),
        ("grid", k) => k.to_string(),
        (s, k) => format!("{s}.{k}"),
    }
}

/// Applies the fixed overrides of every parameter table of `doc` to `params`.
pub(super) fn apply_overrides(
    ctx: &Ctx,
    doc: &toml::Table,
    params: &mut Params,
) -> Result<(), StudyError> {
    for sec in OVERRIDES {
        let Some(t) = doc.get(sec).and_then(toml::Value::as_table) else {
            continue;
        };
        for (k, v) in t {
            set_param(ctx, params, &format!("{sec}.{k}"), &param_key(sec, k), v)?;
        }
    }
    Ok(())
}

/// Applies a value to the parameters, reporting errors under the file's key path.
pub(super) fn set_param(
    ctx: &Ctx,
    params: &mut Params,
    path: &str,
    pkey: &str,
    v: &toml::Value,
) -> Result<(), StudyError> {
    let val = value(v).ok_or_else(|| {
        ctx.err(
            path,
            format!("expected a single value, got {}", type_name(v)),
        )
    })?;
    params.set(pkey, val).map_err(|e| {
        if e.reason.starts_with("unknown key") {
            let valid: Vec<&str> = params.specs().iter().map(|s| s.key).collect();
            let hint = nearest(pkey, valid.iter().copied())
                .map(|n| format!("; did you mean `{n}`?"))
                .unwrap_or_default();
            ctx.err(path, format!("not a parameter of this scene{hint}"))
        } else {
            ctx.err(path, e.reason)
        }
    })
}
