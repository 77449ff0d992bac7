//! The paper's numbers that study figures mark as references, in one small table
//! (`/work/shared/paper.txt`): the three-point bending beam's trunk deflection, "about 7° to
//! the right" at M = 2.5 % (Fig 10) and "approximately 10° to the left" at M = 5 % (Fig 11),
//! straight along the load at M = 0 (Fig 9). Right (+x) is a positive deflection
//! (`paper_figures.rs`' verdicts).

/// One value the paper states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperValue {
    /// The scene it belongs to.
    pub scene: &'static str,
    /// The metric (`record::METRICS`).
    pub metric: &'static str,
    /// The heterogeneity M (fraction) it was stated at.
    pub m: f64,
    /// The value, in the metric's shown unit.
    pub value: f64,
    /// Where the paper says it.
    pub source: &'static str,
}

const fn v(metric: &'static str, m: f64, value: f64, source: &'static str) -> PaperValue {
    PaperValue {
        scene: "three-point-bending",
        metric,
        m,
        value,
        source,
    }
}

/// Every value the study figures mark.
pub const PAPER_VALUES: &[PaperValue] = &[
    v("deflection_angle", 0.0, 0.0, "Fig 9"),
    v("deflection_angle", 0.025, 7.0, "Fig 10"),
    v("deflection_angle", 0.05, -10.0, "Fig 11"),
    v("abs_deflection", 0.0, 0.0, "Fig 9"),
    v("abs_deflection", 0.025, 7.0, "Fig 10"),
    v("abs_deflection", 0.05, 10.0, "Fig 11"),
];

/// The paper's values of `metric` for `scene`.
pub fn paper_values(scene: &str, metric: &str) -> Vec<PaperValue> {
    PAPER_VALUES
        .iter()
        .filter(|p| p.scene == scene && p.metric == metric)
        .copied()
        .collect()
}

/// "Figs 9–11" for the sources of `values`.
pub fn sources(values: &[PaperValue]) -> String {
    let mut n: Vec<&str> = values
        .iter()
        .map(|p| p.source.trim_start_matches("Fig "))
        .collect();
    n.dedup();
    match n.as_slice() {
        [] => String::new(),
        [one] => format!("Fig {one}"),
        [first, .., last] => format!("Figs {first}–{last}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_beams_deflections() {
        let a = paper_values("three-point-bending", "abs_deflection");
        assert_eq!(a.len(), 3);
        assert_eq!(a[1].value, 7.0);
        assert_eq!(a[2].value, 10.0);
        assert_eq!(sources(&a), "Figs 9–11");
        assert!(paper_values("notched-plate", "abs_deflection").is_empty());
    }
}
