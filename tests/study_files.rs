//! Bad study files (issue 5): each gives an error naming the file, the key path and the reason.

use pdstudy::study::{Plan, StudyFile};

const GOOD: &str = r#"
[study]
name = "t"
scene = "notched-plate"
seeds = 2
[scene]
resolution = 0.25
[grid]
heterogeneity = [0.0, 0.05]
load = [1e6, 2e6]
"#;

/// Parses and expands; returns the error text.
fn error_of(text: &str) -> String {
    match StudyFile::parse(text, "bad.toml").and_then(|s| Plan::expand(&s).map(|_| ())) {
        Ok(()) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

fn with(replace: &str, by: &str) -> String {
    assert!(GOOD.contains(replace), "{replace}");
    GOOD.replace(replace, by)
}

#[test]
fn the_good_file_expands_to_the_full_factorial() {
    let s = StudyFile::parse(GOOD, "good.toml").unwrap();
    let p = Plan::expand(&s).unwrap();
    assert_eq!(p.runs.len(), 2 * 2 * 2);
    assert_eq!(p.points.len(), 4);
    // Common random numbers: seed index i is the same random field at every grid point.
    let seeds: Vec<u64> = p.runs.iter().map(|r| r.seed_index).collect();
    assert_eq!(seeds, vec![0, 1, 0, 1, 0, 1, 0, 1]);
    // Keys are unique, except that the seeds of an M = 0 point share one: nothing is random
    // there, so the run is done once (2 M = 0 points × 2 seeds → 2 keys, plus 4 for M > 0).
    let keys: std::collections::HashSet<&str> = p.runs.iter().map(|r| r.key.as_str()).collect();
    assert_eq!(keys.len(), 6, "keys");
    for pair in p.runs.chunks(2) {
        let point = p.point_of(&pair[0]);
        let m0 = point
            .params
            .get(&pdstudy::scene::heterogeneity::HETEROGENEITY)
            == Ok(0.0);
        assert_eq!(point.deterministic, m0);
        assert_eq!(pair[0].key == pair[1].key, m0, "{:?}", point.values);
    }
    // The same file gives the same keys; a changed parameter gives new keys.
    let again = Plan::expand(&StudyFile::parse(GOOD, "good.toml").unwrap()).unwrap();
    assert_eq!(again.runs[3].key, p.runs[3].key);
    let changed = Plan::expand(
        &StudyFile::parse(&with("resolution = 0.25", "resolution = 0.3"), "x").unwrap(),
    )
    .unwrap();
    assert!(changed.runs.iter().all(|r| !keys.contains(r.key.as_str())));
}

#[test]
fn bad_files_name_file_key_and_reason() {
    let cases: Vec<(String, &str, &str)> = vec![
        (
            with("seeds = 2", "seeds = 2\nname2 = "),
            "bad.toml: line",
            "TOML syntax error",
        ),
        (
            with("[grid]", "[grids]"),
            "bad.toml: grids:",
            "did you mean `grid`?",
        ),
        (
            with("seeds = 2", "seed = 2"),
            "study.seed:",
            "did you mean `seeds`?",
        ),
        (
            with("seeds = 2", "seeds = \"two\""),
            "study.seeds:",
            "expected an integer",
        ),
        (with("seeds = 2", "seeds = 0"), "study.seeds:", "at least 1"),
        (
            with(
                "resolution = 0.25",
                "resolution = 0.25\n[material]\nyoungs_modulus = -7e9",
            ),
            "material.youngs_modulus:",
            "outside the allowed range",
        ),
        (
            with("heterogeneity = [0.0, 0.05]", "heterogeneity = [0.0, 1.2]"),
            "grid.heterogeneity[1]:",
            "outside the allowed range",
        ),
        (
            with(
                "resolution = 0.25",
                "resolution = 0.25\n[material]\npoisson_ratio = 0.25",
            ),
            "material.poisson_ratio:",
            "ν = 1/3",
        ),
        (
            with("load = [1e6, 2e6]", "load = []"),
            "grid.load:",
            "empty",
        ),
        (
            with("load = [1e6, 2e6]", "load = [\"high\"]"),
            "grid.load[0]:",
            "expected a number",
        ),
        (
            with("scene = \"notched-plate\"", "scene = \"notched-plat\""),
            "study.scene:",
            "did you mean `notched-plate`?",
        ),
        (
            format!("{GOOD}[metrics]\nnames = [\"brnch_count\"]\n"),
            "metrics.names:",
            "did you mean `branch_count`?",
        ),
        (
            with(
                "resolution = 0.25",
                "resolution = 0.25\n[solver]\ndt_factor = 1.5",
            ),
            "solver.dt_factor:",
            "critical time step",
        ),
        (
            with("resolution = 0.25", "lenght = 0.1"),
            "scene.lenght:",
            "did you mean `scene.length`?",
        ),
        (
            with("resolution = 0.25", "horizon_factor = 0.5"),
            "scene.horizon_factor:",
            "outside the allowed range",
        ),
        (
            "[scene]\nresolution = 0.25\n".to_string(),
            "bad.toml: study:",
            "missing",
        ),
        (with("name = \"t\"\n", ""), "study.name:", "required"),
        (
            format!("{GOOD}[output]\nconfidence_level = 1.5\n"),
            "output.confidence_level:",
            "not in (0, 1)",
        ),
        (
            format!("{GOOD}[output]\nsnapshots = [\"soon\"]\n"),
            "output.snapshots[0]:",
            "neither a step number",
        ),
        (
            with(
                "load = [1e6, 2e6]",
                "load = [1e6]\n\"loading.load\" = [2e6]",
            ),
            "grid.loading.load:",
            "already a grid axis",
        ),
        (
            with("resolution = 0.25", "resolution = [0.25]"),
            "scene.resolution:",
            "expected a single value",
        ),
        (
            with("[grid]", "[grid]\nmaterial.kernel = [\"cubic\"]"),
            "grid.material.kernel[0]:",
            "`quadratic`",
        ),
    ];
    for (text, key, reason) in &cases {
        let e = error_of(text);
        assert!(
            e.contains(key) && e.contains(reason),
            "expected `{key}` … `{reason}`, got: {e}"
        );
        assert!(e.starts_with("bad.toml: "), "{e}");
    }
    assert!(cases.len() >= 15);
}
