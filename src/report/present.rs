//! How a reader sees metrics and grid axes: a quantity with its unit and the factor from the
//! stored SI value ("branching time (µs)", × 10⁶), and grid values written as a paper would
//! ("M = 2.5 %", "σ = 2 MPa"). Tables keep SI units; figures and report text use these.

use crate::common::Value;

/// A metric as a figure shows it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shown {
    /// Axis label: quantity and unit.
    pub label: &'static str,
    /// Stored value × `scale` = shown value.
    pub scale: f64,
    /// A physical result (main figures), rather than numerical health, a resolution or a
    /// control (figures in `figures/more/`).
    pub physical: bool,
}

const fn shown(label: &'static str, scale: f64, physical: bool) -> Shown {
    Shown {
        label,
        scale,
        physical,
    }
}

/// The presentation of a metric (every name of [`crate::record::METRICS`]).
pub fn metric(name: &str) -> Shown {
    match name {
        "crack_length" => shown("crack length (mm)", 1e3, true),
        "crack_tip_x" => shown("crack tip x (mm)", 1e3, true),
        "crack_tip_y" => shown("crack tip y (mm)", 1e3, true),
        "deflection_angle" => shown("deflection of the trunk (°)", 1.0, true),
        "abs_deflection" => shown("|deflection| of the trunk (°)", 1.0, true),
        "deflection_resolution" => shown("resolution of the deflection (°)", 1.0, false),
        "lateral_offset" => shown("lateral offset of the trunk's end (mm)", 1e3, true),
        "abs_lateral_offset" => shown("|lateral offset| of the trunk's end (mm)", 1e3, true),
        "branch_count" => shown("branches at the end", 1.0, true),
        "branched" => shown("P(branched)", 1.0, true),
        "branching_time" => shown("branching time (µs)", 1e6, true),
        "branch_point_x" => shown("branch point x (mm)", 1e3, true),
        "branch_point_y" => shown("branch point y (mm)", 1e3, true),
        "branch_angle_high" => shown("largest branch angle (°)", 1.0, true),
        "branch_angle_low" => shown("smallest branch angle (°)", 1.0, true),
        "branch_angle_resolution" => shown("resolution of the branch angles (°)", 1.0, false),
        "asymmetry_index" => shown("asymmetry index (0 symmetric, 1 one-sided)", 1.0, true),
        "max_crack_speed" => shown("largest crack speed (m/s)", 1.0, true),
        "mean_crack_speed" => shown("mean crack speed (m/s)", 1.0, true),
        "max_speed_resolution" => shown("resolution of the largest speed (m/s)", 1.0, false),
        "mean_speed_resolution" => shown("resolution of the mean speed (m/s)", 1.0, false),
        "max_speed_ratio" => shown("largest crack speed / Rayleigh speed", 1.0, true),
        "mean_speed_ratio" => shown("mean crack speed / Rayleigh speed", 1.0, true),
        "peak_load" => shown("peak load (N per mm of thickness)", 1.0, true),
        "displacement_at_peak" => shown("load-point displacement at the peak (mm)", 1e3, true),
        "dissipated_energy" => shown("dissipated energy (mJ)", 1e3, true),
        "energy_error" => shown("energy balance error (relative)", 1.0, false),
        "damped_energy" => shown("energy released between equilibria (mJ)", 1e3, false),
        "initial_damage" => shown("initial damage (mean)", 1.0, false),
        "final_damage" => shown("final damage (mean)", 1.0, false),
        "rayleigh_speed" => shown("Rayleigh speed (m/s)", 1.0, false),
        "max_displacement" => shown("largest |u| at the end (mm)", 1e3, false),
        "non_finite" => shown("P(non-finite values)", 1.0, false),
        "validation_value" => shown("validation quantity", 1.0, false),
        "validation_error" => shown("validation error (relative)", 1.0, false),
        _ => shown("value", 1.0, false),
    }
}

/// A grid axis as a figure shows it: (axis label, factor, short symbol for legends and titles,
/// unit after the value).
pub fn axis(key: &str) -> (String, f64, String, String) {
    match key {
        "heterogeneity" => ("heterogeneity M (%)".into(), 100.0, "M".into(), " %".into()),
        "loading.load" => ("load σ (MPa)".into(), 1e-6, "σ".into(), " MPa".into()),
        "heterogeneity.correlation_length" => (
            "correlation length λ (mm)".into(),
            1e3,
            "λ".into(),
            " mm".into(),
        ),
        "heterogeneity.weibull_shape" => ("Weibull shape k".into(), 1.0, "k".into(), String::new()),
        "scene.spacing" => ("Δx (mm)".into(), 1e3, "Δx".into(), " mm".into()),
        "scene.horizon_factor" => ("m = δ/Δx".into(), 1.0, "m".into(), String::new()),
        other => {
            let short = other.rsplit('.').next().unwrap_or(other).to_string();
            (short.clone(), 1.0, short, String::new())
        }
    }
}

/// A number without trailing zeros: 2.5, 0.025, 1200, 1.5e-5.
pub fn number(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if x.abs() >= 1e5 || x.abs() < 1e-3 {
        return format!("{x:e}");
    }
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

/// One grid value as a reader writes it: `M = 2.5 %`, `σ = 2 MPa`, `kernel = conical`.
pub fn grid_value(key: &str, v: &Value) -> String {
    let (_, scale, symbol, unit) = axis(key);
    match v {
        Value::Float(_) | Value::Int(_) => {
            let x = v.as_f64().unwrap_or(f64::NAN) * scale;
            format!("{symbol} = {}{unit}", number(x))
        }
        Value::Bool(b) => format!("{symbol} = {b}"),
        // The load convention names itself (SPEC §2): "traction", "per-row".
        Value::Text(t) if key == "loading.body_force" => t.clone(),
        Value::Text(t) => format!("{symbol} = {t}"),
    }
}

/// A grid point (or part of one) as a reader writes it: `M = 2.5 %, σ = 2 MPa`.
pub fn grid_label(grid: &[(String, Value)]) -> String {
    if grid.is_empty() {
        return "all runs".into();
    }
    grid.iter()
        .map(|(k, v)| grid_value(k, v))
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_values_read_as_in_a_paper() {
        let g = vec![
            ("heterogeneity".to_string(), Value::Float(0.025)),
            ("loading.load".to_string(), Value::Float(2e6)),
        ];
        assert_eq!(grid_label(&g), "M = 2.5 %, σ = 2 MPa");
        let bf = (
            "loading.body_force".to_string(),
            Value::Text("per-row".into()),
        );
        assert_eq!(grid_label(&[g[0].clone(), bf]), "M = 2.5 %, per-row");
        assert_eq!(
            grid_value("material.kernel", &Value::Text("conical".into())),
            "kernel = conical"
        );
        assert_eq!(number(0.5), "0.5");
        assert_eq!(number(1200.0), "1200");
        assert_eq!(metric("branching_time").scale, 1e6);
    }
}
