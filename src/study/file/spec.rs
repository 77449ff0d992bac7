//! Every table and key of a study file that is not a scene parameter, with its type, default,
//! allowed values and meaning. The readers beside this module check a table's keys against
//! these lists ([`names`]), so a key is accepted exactly when it is listed here, and the key
//! reference (`docs/reference.md`, `pdstudy docs`) is generated from the same lists.

/// One key of a study-file table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FileKey {
    /// The table's key path: `study`, `study.seeds`, `design.bisection`, ...
    pub table: &'static str,
    /// The key; `<parameter>` stands for any scene parameter key.
    pub key: &'static str,
    /// What it holds: `string`, `integer`, `number`, `true/false`, `list`, `table`, ...
    pub kind: &'static str,
    /// Its value when it is left out (`required` when it cannot be).
    pub default: &'static str,
    /// What is accepted.
    pub allowed: &'static str,
    /// What it does.
    pub doc: &'static str,
}

/// Stands for any scene parameter key in [`FILE_KEYS`].
pub const ANY_PARAMETER: &str = "<parameter>";

/// Every table a study file may have, with what it holds, in the order a file usually
/// writes them.
pub const TABLES: &[(&str, &str)] = &[
    (
        "study",
        "what the study is: its name, scene, seeds and output folder (required)",
    ),
    (
        "scene",
        "fixed values of the scene's `scene.*` keys (geometry, resolution, horizon)",
    ),
    ("material", "fixed values of the `material.*` keys"),
    (
        "heterogeneity",
        "fixed values of the `heterogeneity.*` keys (the model and its parameters; M itself is `material.heterogeneity` or a [grid] axis)",
    ),
    ("loading", "fixed values of the scene's `loading.*` keys"),
    ("solver", "fixed values of the `solver.*` keys"),
    (
        "grid",
        "the factorial axes: each a scene parameter and its list of values; every combination is run",
    ),
    (
        "design",
        "space-filling points over parameter ranges (Sobol, Latin hypercube, Saltelli), crossed with the grid, and bisection of a threshold",
    ),
    (
        "metrics",
        "the metrics to compute and the two parameters of the crack measures",
    ),
    (
        "output",
        "figures, snapshots, VTK files, the confidence level, Monte-Carlo error targets and threshold options",
    ),
];

/// Every key of the tables above that is not a scene parameter (the parameter tables
/// `[scene]` … `[solver]` take the scene's keys: the scene sections of the reference).
pub const FILE_KEYS: &[FileKey] = &[
    FileKey {
        table: "study",
        key: "name",
        kind: "string",
        default: "required",
        allowed: "letters, digits, `-`, `_`, `.`; starting with a letter or digit",
        doc: "the study's name; its folder is `results/<name>` unless `output` says otherwise",
    },
    FileKey {
        table: "study",
        key: "scene",
        kind: "string",
        default: "required",
        allowed: "a built-in scene (`notched-plate`, `three-point-bending`, `tension-plate`, `wave`) or a specimen file `*.toml` (docs/specimens.md)",
        doc: "the scene every run uses",
    },
    FileKey {
        table: "study",
        key: "description",
        kind: "string",
        default: "empty",
        allowed: "any text",
        doc: "the question the study asks; heads the report",
    },
    FileKey {
        table: "study",
        key: "seeds",
        kind: "integer or table",
        default: "1",
        allowed: "an integer ≥ 1, or `{ pilot = n₀, max = N }` ([study.seeds])",
        doc: "seed indices 0..seeds at every grid point (common random numbers), or Stein's two-stage procedure to `[output] target_ci`",
    },
    FileKey {
        table: "study",
        key: "base_seed",
        kind: "integer",
        default: "1",
        allowed: "≥ 0",
        doc: "base seed of the heterogeneity draws (and of a design's scramble seed)",
    },
    FileKey {
        table: "study",
        key: "output",
        kind: "string",
        default: "`results/<name>`",
        allowed: "a folder path, relative to the current folder",
        doc: "where the runs, tables, report and figures go",
    },
    FileKey {
        table: "study",
        key: "run_timeout_s",
        kind: "number",
        default: "none",
        allowed: "> 0",
        doc: "wall-time limit of one run, s; a run past it is stored with status `timeout`",
    },
    FileKey {
        table: "study.seeds",
        key: "pilot",
        kind: "integer",
        default: "required",
        allowed: "≥ 2",
        doc: "pilot seeds n₀ every grid point runs first",
    },
    FileKey {
        table: "study.seeds",
        key: "max",
        kind: "integer",
        default: "required",
        allowed: "≥ pilot",
        doc: "most seeds a grid point may get; the second stage is n = max(n₀, ⌈(t·s₀/h)²⌉), capped here",
    },
    FileKey {
        table: "grid",
        key: ANY_PARAMETER,
        kind: "list",
        default: "no axes",
        allowed: "a non-empty list of values the parameter accepts; `load` and `M` are short for `loading.load` and `heterogeneity`",
        doc: "one axis of the full factorial; `material.kernel = [...]` and `\"material.kernel\" = [...]` name the same axis",
    },
    FileKey {
        table: "design",
        key: "kind",
        kind: "string",
        default: "`grid`",
        allowed: "`grid`, `lhs`, `sobol`, `saltelli`",
        doc: "how design points are chosen: the [grid] factorial only, a Latin hypercube, Owen-scrambled Sobol points, or Saltelli's rows for sensitivity indices",
    },
    FileKey {
        table: "design",
        key: "points",
        kind: "integer",
        default: "required for `lhs`, `sobol`, `saltelli`",
        allowed: "1 to 65536 (saltelli: ≥ 2); a power of two for Sobol's net property",
        doc: "space-filling points, each crossed with every [grid] point; for `saltelli` the N base points (N(d + 2) runs)",
    },
    FileKey {
        table: "design",
        key: "seed",
        kind: "integer",
        default: "the low 32 bits of `base_seed`",
        allowed: "0 to 4294967295",
        doc: "scramble (Sobol, Saltelli) or draw (LHS) seed",
    },
    FileKey {
        table: "design",
        key: ANY_PARAMETER,
        kind: "range",
        default: "no ranges",
        allowed: "`[low, high]` (uniform) or `{ log = [low, high] }` (log-uniform, low > 0), both ends values the parameter accepts",
        doc: "a continuous parameter the space-filling points fill",
    },
    FileKey {
        table: "design",
        key: "bisection",
        kind: "table",
        default: "none",
        allowed: "[design.bisection]",
        doc: "narrows the bracket of a yes/no outcome's switch on one parameter",
    },
    FileKey {
        table: "design",
        key: "seed_input",
        kind: "true/false",
        default: "true",
        allowed: "true, false (`saltelli` only)",
        doc: "whether the heterogeneity seed is an input of the sensitivity analysis; false keeps every run on seed index 0",
    },
    FileKey {
        table: "design",
        key: "second_order",
        kind: "true/false",
        default: "false",
        allowed: "true, false (`saltelli` only)",
        doc: "also the B_A^(i) rows and second-order indices S2: N(2d + 2) runs",
    },
    FileKey {
        table: "design",
        key: "stable_width",
        kind: "number",
        default: "0.1",
        allowed: "(0, 1] (`saltelli` only)",
        doc: "the widest confidence interval of an index still called stable",
    },
    FileKey {
        table: "design.bisection",
        key: "key",
        kind: "string",
        default: "required",
        allowed: "a [grid] axis with at least two numbers, or a design range",
        doc: "the parameter bisected",
    },
    FileKey {
        table: "design.bisection",
        key: "tolerance",
        kind: "number",
        default: "required",
        allowed: "> 0, in the key's unit",
        doc: "stop when the bracket is at most this wide",
    },
    FileKey {
        table: "design.bisection",
        key: "metric",
        kind: "string",
        default: "`branched`",
        allowed: "a yes/no metric the study computes",
        doc: "the outcome whose switch is bracketed",
    },
    FileKey {
        table: "design.bisection",
        key: "groups",
        kind: "string",
        default: "`deterministic`",
        allowed: "`deterministic`, `separated`",
        doc: "bisect only groups whose runs cannot depend on the seed (M = 0), or also random groups whose pilot outcomes separate",
    },
    FileKey {
        table: "metrics",
        key: "names",
        kind: "list",
        default: "every metric",
        allowed: "metric names (docs/metrics.md)",
        doc: "the metrics to compute; a metric whose resolution another metric carries brings that one too",
    },
    FileKey {
        table: "metrics",
        key: "crack_threshold",
        kind: "number",
        default: "the scene's `metrics.crack_threshold`",
        allowed: "(0, 1]",
        doc: "sets the scene parameter `metrics.crack_threshold`",
    },
    FileKey {
        table: "metrics",
        key: "sample_interval",
        kind: "number",
        default: "the scene's `metrics.sample_interval`",
        allowed: "> 0, s",
        doc: "sets the scene parameter `metrics.sample_interval`",
    },
    FileKey {
        table: "output",
        key: "figures",
        kind: "true/false",
        default: "true",
        allowed: "true, false",
        doc: "draw the study figures",
    },
    FileKey {
        table: "output",
        key: "figure_format",
        kind: "string",
        default: "`png`",
        allowed: "`png`, `svg`",
        doc: "the figures' format",
    },
    FileKey {
        table: "output",
        key: "snapshots",
        kind: "list",
        default: "none",
        allowed: "times (`\"50us\"`), steps or load increments (`1200`), `\"final\"`",
        doc: "field snapshots of the median and the most deflected seed of every grid point, drawn under `figures/snapshots/`",
    },
    FileKey {
        table: "output",
        key: "vtk",
        kind: "true/false",
        default: "false",
        allowed: "true, false",
        doc: "also write the snapshots as VTK files",
    },
    FileKey {
        table: "output",
        key: "confidence_level",
        kind: "number",
        default: "0.95",
        allowed: "(0, 1)",
        doc: "confidence level of every interval",
    },
    FileKey {
        table: "output",
        key: "target_ci",
        kind: "table",
        default: "none",
        allowed: "`{ metric = half-width }`, metrics the study computes, half-widths > 0 in the metric's stored unit",
        doc: "Monte-Carlo error targets: the seeds each would need, and the targets of `seeds = { pilot, max }`",
    },
    FileKey {
        table: "output",
        key: "threshold_probability",
        kind: "number",
        default: "none",
        allowed: "(0, 1)",
        doc: "a probability at which thresholds are reported beside 50 %",
    },
    FileKey {
        table: "output",
        key: "threshold_key",
        kind: "string",
        default: "the bisection key, else `loading.load` when it varies",
        allowed: "a [grid] axis or a design range",
        doc: "the parameter thresholds of yes/no metrics are on",
    },
];

/// The keys of `table` (without the `<parameter>` placeholder), for the readers' unknown-key
/// checks.
pub(crate) fn names(table: &str) -> Vec<&'static str> {
    FILE_KEYS
        .iter()
        .filter(|k| k.table == table && k.key != ANY_PARAMETER)
        .map(|k| k.key)
        .collect()
}

/// The tables a study file may have.
pub(crate) fn table_names() -> Vec<&'static str> {
    TABLES.iter().map(|(t, _)| *t).collect()
}
