//! How a reader sees metrics and grid axes: a quantity with its unit and the factor from the
//! stored SI value ("branching time (µs)", × 10⁶), and grid values written as a paper would
//! ("M = 2.5 %", "σ = 2 MPa"). Tables keep SI units; figures and report text use these.

use crate::common::Value;
use crate::record::{self, MetricClass};

/// A metric as a figure shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct Shown {
    /// Axis label: quantity and unit.
    pub label: String,
    /// Stored value × `scale` = shown value.
    pub scale: f64,
    /// A physical result (main figures), rather than numerical health, a resolution or a
    /// control (figures in `figures/more/`).
    pub physical: bool,
}

/// The presentation of a metric, from its table entry ([`crate::record::METRICS`]); a name
/// that is no metric is a plain "value".
pub fn metric(name: &str) -> Shown {
    match record::metric(name) {
        Some(m) => Shown {
            label: m.axis_label(),
            scale: m.unit.scale,
            physical: m.class == MetricClass::Finding,
        },
        None => Shown {
            label: "value".into(),
            scale: 1.0,
            physical: false,
        },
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

/// A scene in words: "three-point bending beam", "notched plate".
pub fn scene_words(name: &str) -> String {
    match name {
        "three-point-bending" => "three-point bending beam".to_string(),
        "notched-plate" => "notched plate".to_string(),
        "tension-plate" => "plate in tension".to_string(),
        "wave" => "wave in a bar".to_string(),
        other => other.replace('-', " "),
    }
}

/// What a study's runs are, as a figure's subtitle says it: the specimen in words, its
/// lattice spacing and horizon factor (unless a grid axis varies them) and a driver other than
/// the default: "three-point bending beam, Δx = 2 mm, m = 3, explicit dynamics".
pub fn scene_line(study: &crate::study::StudyFile) -> String {
    let mut parts = vec![scene_words(study.scene.name())];
    let varied = |k: &str| study.grid.iter().any(|(g, _)| g == k);
    // The lattice spacing a run uses is scene.spacing / scene.resolution (scene::setup).
    let number_of = |k: &str| study.params.value(k).and_then(Value::as_f64);
    let spacing = number_of("scene.spacing")
        .filter(|_| !varied("scene.spacing") && !varied("scene.resolution"))
        .map(|s| s / number_of("scene.resolution").unwrap_or(1.0));
    if let Some(dx) = spacing {
        parts.push(grid_value("scene.spacing", &Value::Float(dx)));
    }
    if let Some(v) = study
        .params
        .value("scene.horizon_factor")
        .filter(|_| !varied("scene.horizon_factor"))
    {
        parts.push(grid_value("scene.horizon_factor", v));
    }
    if let Some(Value::Text(m)) = study.params.value("solver.method")
        && m == "explicit"
        && !varied("solver.method")
    {
        parts.push("explicit dynamics".into());
    }
    parts.join(", ")
}

/// A number to `sig` significant figures, without trailing zeros: 2.35, 0.0412, 1200.
pub fn sig(x: f64, sig: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return if x == 0.0 { "0".into() } else { x.to_string() };
    }
    let mag = x.abs().log10().floor() as i32;
    if !(-4..9).contains(&mag) {
        // Far from 1: scientific notation, 1.5e-7.
        let s = format!("{:.*e}", sig.saturating_sub(1), x);
        return match s.split_once('e') {
            Some((m, exp)) if m.contains('.') => {
                format!("{}e{exp}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => s,
        };
    }
    let dec = (sig as i32 - 1 - mag).max(0) as usize;
    if mag + 1 > sig as i32 {
        // More integer digits than significant figures: round to tens, hundreds, …
        let f = 10f64.powi(mag + 1 - sig as i32);
        return format!("{:.0}", (x / f).round() * f);
    }
    let s = format!("{x:.dec$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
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

/// The unit a metric is shown in, with the space it takes after a number: " mm", "°", "".
fn unit_suffix(name: &str) -> String {
    match record::metric(name).map(|m| m.unit.shown) {
        None | Some("") => String::new(),
        Some("°") => "°".into(),
        Some(u) => format!(" {u}"),
    }
}

/// A metric's name as a reader reads it: its label ("crack length"), the column name for
/// what is no metric.
pub fn metric_name(name: &str) -> String {
    record::metric(name).map_or_else(|| name.to_string(), |m| m.label.to_string())
}

/// A stored (SI) value of a metric in the unit a reader sees, to three significant figures:
/// `0.25 mm`, `1.36°`, `88.2 µs`, `0.41`.
pub fn metric_value(name: &str, x: f64) -> String {
    format!("{}{}", sig(x * metric(name).scale, 3), unit_suffix(name))
}

/// A stored (SI) interval of a metric in the unit a reader sees: `[0.66, 1.9] mm`.
pub fn metric_interval(name: &str, low: f64, high: f64) -> String {
    let s = metric(name).scale;
    format!(
        "[{}, {}]{}",
        sig(low * s, 3),
        sig(high * s, 3),
        unit_suffix(name)
    )
}

/// A stored value of grid axis `key` as a reader writes it, without the symbol: `2.5 %`,
/// `2 MPa`.
pub fn axis_value(key: &str, v: &Value) -> String {
    let (_, scale, _, unit) = axis(key);
    match v {
        Value::Float(_) | Value::Int(_) => {
            format!("{}{unit}", number(v.as_f64().unwrap_or(f64::NAN) * scale))
        }
        Value::Bool(b) => b.to_string(),
        Value::Text(t) => t.clone(),
    }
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
        assert_eq!(sig(1.23456, 3), "1.23");
        assert_eq!(sig(0.041234, 2), "0.041");
        assert_eq!(sig(1234.5, 3), "1230");
        assert_eq!(sig(2.0, 3), "2");
        assert_eq!(number(1200.0), "1200");
        assert_eq!(metric("branching_time").scale, 1e6);
    }

    #[test]
    fn metric_values_read_in_their_shown_units() {
        assert_eq!(sig(0.07361, 3), "0.0736");
        assert_eq!(sig(13.25, 3), "13.2");
        assert_eq!(sig(2500.0, 3), "2500");
        assert_eq!(sig(-1.0, 3), "-1");
        assert_eq!(sig(1.5e-7, 2), "1.5e-7");
        assert_eq!(metric_value("abs_lateral_offset", 0.0013), "1.3 mm");
        assert_eq!(metric_value("abs_deflection", 1.3575), "1.36°");
        assert_eq!(metric_value("branching_time", 88.2e-6), "88.2 µs");
        assert_eq!(
            metric_interval("abs_lateral_offset", 6.623e-4, 0.0019),
            "[0.662, 1.9] mm"
        );
        assert_eq!(metric_name("crack_length"), "crack length");
        assert_eq!(axis_value("heterogeneity", &Value::Float(0.025)), "2.5 %");
        assert_eq!(axis_value("loading.load", &Value::Float(2e6)), "2 MPa");
    }

    #[test]
    fn the_subtitle_names_the_spacing_the_runs_use() {
        let text = "[study]\nname = \"t\"\nscene = \"notched-plate\"\noutput = \"out\"\n\
                    [scene]\nresolution = 0.5\n[grid]\nheterogeneity = [0.0, 0.05]\n";
        let s = crate::study::StudyFile::parse(text, "t.toml").unwrap();
        assert_eq!(scene_line(&s), "notched plate, Δx = 0.5 mm, m = 6");
    }
}
