//! The `[design]` table (SPEC §5 revision 2, issue 17 item 2): space-filling points over
//! parameter ranges, crossed with the `[grid]` axes, and bisection of a binary outcome's
//! bracket on one parameter.
//!
//! ```toml
//! [design]
//! kind = "sobol"                 # "grid" (default: the [grid] factorial only), "lhs", "sobol"
//! points = 16                    # space-filling points, crossed with every [grid] point
//! seed = 7                       # scramble seed (default: the low 32 bits of base_seed)
//! load = [1e6, 6e6]              # a uniform range [low, high] of a continuous parameter
//! "material.youngs_modulus" = { log = [1e10, 4e10] }   # a log-uniform range
//! bisection = { key = "load", tolerance = 0.05e6 }      # narrow a bracket (study::bisect)
//! ```
//!
//! `kind = "saltelli"` (issue 36, `study::saltelli`) samples the ranges and the seed for
//! variance-based sensitivity indices: `points` is the number N of base points, the study
//! runs N(d + 2) rows (d = ranges + the seed), N(2d + 2) with `second_order = true`;
//! `seed_input = false` keeps every run on seed index 0 (the seed is then no input);
//! `stable_width` (default 0.1) is the widest interval of an index still called stable. It
//! takes no `[grid]` axes, no bisection, and `seeds = 1`.
//!
//! Sobol points come from `crate::stats::sobol_point` (Owen-scrambled, random access by
//! index): point i depends only on (i, dimension, seed), so raising `points` keeps the old
//! points, their parameters and so their run keys. Use a power of two for the net property.
//! A Latin hypercube (`crate::stats::latin_hypercube`) is redrawn as a whole when `points`
//! changes: its old runs are then stale. Log ranges map u ∈ [0, 1) to lo·(hi/lo)^u, for
//! parameters a user scans over decades.

use crate::common::Value;
use crate::record::{MetricKind, MetricSet, metric_kind};
use crate::scene::Params;
use crate::stats::{
    DesignError, SOBOL_MAX_DIMS, SOBOL_MAX_POINTS, latin_hypercube, sobol_point, to_ranges,
};
use crate::study::file::spec::names;
use crate::study::keys::{Ctx, StudyError, type_name};

/// How the design points are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DesignKind {
    /// The full factorial of `[grid]` only.
    Grid,
    /// A Latin hypercube over the ranges.
    Lhs,
    /// Scrambled Sobol points over the ranges (extensible).
    Sobol,
    /// Saltelli's A, B, A_B^(i) rows over the ranges and the seed (study::saltelli).
    Saltelli,
}

impl DesignKind {
    /// `grid`, `lhs` or `sobol`.
    pub fn name(&self) -> &'static str {
        match self {
            DesignKind::Grid => "grid",
            DesignKind::Lhs => "lhs",
            DesignKind::Sobol => "sobol",
            DesignKind::Saltelli => "saltelli",
        }
    }
}

/// How a range is filled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RangeScale {
    /// x = lo + u·(hi − lo).
    Linear,
    /// x = lo·(hi/lo)^u (lo, hi > 0).
    Log,
}

/// One continuous parameter of a space-filling design.
#[derive(Debug, Clone, PartialEq)]
pub struct Range {
    /// Scene parameter key (aliases resolved: `load` → `loading.load`).
    pub key: String,
    /// Lower end.
    pub low: f64,
    /// Upper end.
    pub high: f64,
    /// Linear or log.
    pub scale: RangeScale,
}

/// Which groups of runs bisection narrows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BisectGroups {
    /// Only groups whose runs cannot depend on the seed (M = 0): there the bracket holds
    /// a change of the outcome (the threshold, if the outcome is monotone in the key).
    Deterministic,
    /// Also random groups whose pilot outcomes happen to separate in the key: a new point
    /// at the midpoint, with all pilot seeds, until the outcomes overlap (then the
    /// logistic fit takes over) or the bracket is narrow enough.
    Separated,
}

/// Bisection of a binary outcome's bracket on one parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Bisection {
    /// The parameter bisected (a grid axis or a design range).
    pub key: String,
    /// Stop when the bracket is at most this wide (in the key's unit).
    pub tolerance: f64,
    /// The binary metric (default `branched`).
    pub metric: String,
    /// Which groups are bisected.
    pub groups: BisectGroups,
}

/// A study's design.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// How the points are chosen.
    pub kind: DesignKind,
    /// Space-filling points (0 for a grid design).
    pub points: usize,
    /// Scramble (Sobol) or draw (LHS) seed.
    pub seed: u64,
    /// The ranges, in the file's key order.
    pub ranges: Vec<Range>,
    /// Bisection, if asked for.
    pub bisection: Option<Bisection>,
    /// Saltelli: whether the heterogeneity seed is an input (the last one).
    pub seed_input: bool,
    /// Saltelli: also the B_A^(i) rows, for second-order indices.
    pub second_order: bool,
    /// Saltelli: the widest confidence interval of an index still called stable.
    pub stable_width: f64,
}

/// Default [`Design::stable_width`]: an interval of a tenth of the variance.
pub const DEFAULT_STABLE_WIDTH: f64 = 0.1;

impl Design {
    /// The design of a study without `[design]`: its grid.
    pub fn grid() -> Design {
        Design {
            kind: DesignKind::Grid,
            points: 0,
            seed: 0,
            ranges: Vec::new(),
            bisection: None,
            seed_input: true,
            second_order: false,
            stable_width: DEFAULT_STABLE_WIDTH,
        }
    }

    /// Inputs of a Saltelli design: the ranges, then the seed (when it is one).
    pub fn inputs(&self) -> usize {
        self.ranges.len() + usize::from(self.seed_input)
    }

    /// The base point and block of design row `row` of a Saltelli design.
    pub fn saltelli_role(&self, row: usize) -> (usize, crate::study::saltelli::Block) {
        crate::study::saltelli::role(row, self.inputs(), self.second_order)
    }

    /// The unit-cube rows of the design (all inputs, the seed's coordinate last).
    fn unit(&self) -> Result<Vec<Vec<f64>>, DesignError> {
        let dims = self.ranges.len();
        match self.kind {
            DesignKind::Grid => Ok(vec![Vec::new()]),
            DesignKind::Lhs => latin_hypercube(self.points, dims, self.seed),
            DesignKind::Sobol => (0..self.points)
                .map(|i| sobol_point(i, dims, self.seed as u32))
                .collect(),
            DesignKind::Saltelli => crate::study::saltelli::unit_rows(
                self.points,
                self.inputs(),
                self.second_order,
                self.seed as u32,
            ),
        }
    }

    /// The first seed index of each design row: a Saltelli row's seed column
    /// (`study::saltelli::seed_index`), else 0 (every point starts at seed 0).
    pub fn first_seeds(&self) -> Result<Vec<u64>, DesignError> {
        let unit = self.unit()?;
        Ok(unit
            .iter()
            .map(|u| match (self.kind, self.seed_input) {
                (DesignKind::Saltelli, true) => {
                    crate::study::saltelli::seed_index(u[self.ranges.len()])
                }
                _ => 0,
            })
            .collect())
    }

    /// The points in parameter units: one row per point, one value per range. A grid
    /// design has one empty point (the grid alone).
    pub fn values(&self) -> Result<Vec<Vec<f64>>, DesignError> {
        if self.kind == DesignKind::Grid {
            return Ok(vec![Vec::new()]);
        }
        let unit = self.unit()?;
        let lin: Vec<(f64, f64)> = self
            .ranges
            .iter()
            .map(|r| match r.scale {
                RangeScale::Linear => (r.low, r.high),
                RangeScale::Log => (r.low.ln(), r.high.ln()),
            })
            .collect();
        unit.iter()
            .map(|u| {
                let x = to_ranges(&u[..self.ranges.len()], &lin)?;
                Ok(x.iter()
                    .zip(&self.ranges)
                    .map(|(v, r)| match r.scale {
                        RangeScale::Linear => *v,
                        RangeScale::Log => v.exp().clamp(r.low.min(r.high), r.low.max(r.high)),
                    })
                    .collect())
            })
            .collect()
    }

    /// Whether `key` is one of the ranges.
    pub fn has_range(&self, key: &str) -> bool {
        self.ranges.iter().any(|r| r.key == key)
    }

    /// Parses `[design]`; `params` are the study's parameters (to check the ranges), `grid`
    /// its axes, `metrics` the requested metrics, `base_seed` the default seed.
    pub(crate) fn parse(
        ctx: &Ctx,
        t: &toml::Table,
        params: &Params,
        grid: &[(String, Vec<Value>)],
        metrics: &MetricSet,
        base_seed: u64,
    ) -> Result<Design, StudyError> {
        let mut d = Design::grid();
        d.seed = base_seed & 0xffff_ffff;
        let mut points = None;
        let mut bisection = None;
        let mut saltelli_keys: Vec<String> = Vec::new();
        for (k, v) in t {
            let path = format!("design.{k}");
            match k.as_str() {
                "kind" => {
                    d.kind = match v.as_str() {
                        Some("grid") => DesignKind::Grid,
                        Some("lhs") => DesignKind::Lhs,
                        Some("sobol") => DesignKind::Sobol,
                        Some("saltelli") => DesignKind::Saltelli,
                        _ => {
                            return Err(ctx.err(
                                &path,
                                "expected \"grid\", \"lhs\", \"sobol\" or \"saltelli\"",
                            ));
                        }
                    }
                }
                "seed_input" | "second_order" => {
                    let b = v
                        .as_bool()
                        .ok_or_else(|| ctx.err(&path, "expected true or false"))?;
                    saltelli_keys.push(path.clone());
                    if k == "seed_input" {
                        d.seed_input = b;
                    } else {
                        d.second_order = b;
                    }
                }
                "stable_width" => {
                    d.stable_width =
                        number(v).filter(|w| *w > 0.0 && *w <= 1.0).ok_or_else(|| {
                            ctx.err(&path, "expected a width of an index interval in (0, 1]")
                        })?;
                    saltelli_keys.push(path.clone());
                }
                "points" => match v.as_integer() {
                    Some(n) if (1..=SOBOL_MAX_POINTS as i64).contains(&n) => {
                        points = Some(n as usize)
                    }
                    _ => {
                        return Err(ctx.err(
                            &path,
                            format!("expected a number of points from 1 to {SOBOL_MAX_POINTS}"),
                        ));
                    }
                },
                "seed" => match v.as_integer() {
                    Some(s) if (0..=u32::MAX as i64).contains(&s) => d.seed = s as u64,
                    _ => return Err(ctx.err(&path, "expected an integer from 0 to 4294967295")),
                },
                "bisection" => bisection = Some(v),
                _ => {
                    // `material = { youngs_modulus = [..] }` and `"material.youngs_modulus" =
                    // [..]` name the same range, as in [grid].
                    for (name, v) in range_leaves(k, v) {
                        let path = format!("design.{name}");
                        let key = crate::study::file::param_key("grid", &name);
                        let range = parse_range(ctx, &path, v)?;
                        for x in [range.0, range.1] {
                            let mut probe = params.clone();
                            probe.set(&key, Value::Float(x)).map_err(|e| {
                                ctx.err(&path, unknown_or(e.reason, &name, &key, params))
                            })?;
                        }
                        if grid.iter().any(|(g, _)| *g == key) || d.has_range(&key) {
                            return Err(ctx.err(&path, "this parameter is already a design axis"));
                        }
                        d.ranges.push(Range {
                            key,
                            low: range.0,
                            high: range.1,
                            scale: range.2,
                        });
                    }
                }
            }
        }
        match d.kind {
            DesignKind::Grid => {
                if let Some(r) = d.ranges.first() {
                    return Err(ctx.err(
                        &format!("design.{}", r.key),
                        "a range needs kind = \"lhs\" or \"sobol\" (a grid lists values in [grid])",
                    ));
                }
                if points.is_some() {
                    return Err(ctx.err(
                        "design.points",
                        "points need kind = \"lhs\" or \"sobol\" (a grid's points are [grid]'s)",
                    ));
                }
            }
            DesignKind::Lhs | DesignKind::Sobol | DesignKind::Saltelli => {
                d.points = points.ok_or_else(|| {
                    ctx.err("design.points", "is required for a space-filling design")
                })?;
                if d.ranges.is_empty() {
                    return Err(ctx.err(
                        "design",
                        "a space-filling design needs at least one range, e.g. load = [1e6, 6e6]",
                    ));
                }
            }
        }
        if d.kind == DesignKind::Saltelli {
            check_saltelli(ctx, &d, grid, bisection.is_some())?;
        } else if let Some(k) = saltelli_keys.first() {
            return Err(ctx.err(k, "belongs to kind = \"saltelli\""));
        }
        if let Some(v) = bisection {
            d.bisection = Some(parse_bisection(ctx, v, grid, &d, metrics)?);
        }
        d.values().map_err(|e| ctx.err("design", e.to_string()))?;
        Ok(d)
    }
}

/// What a Saltelli design cannot be combined with.
fn check_saltelli(
    ctx: &Ctx,
    d: &Design,
    grid: &[(String, Vec<Value>)],
    bisection: bool,
) -> Result<(), StudyError> {
    if let Some((k, _)) = grid.first() {
        return Err(ctx.err(
            &format!("grid.{k}"),
            "a saltelli design draws every input from its [design] range; give this \
             parameter a range there, or one fixed value in its own table",
        ));
    }
    if bisection {
        return Err(ctx.err(
            "design.bisection",
            "a saltelli design has no groups to bisect",
        ));
    }
    let dims = 2 * d.inputs();
    if dims > SOBOL_MAX_DIMS {
        return Err(ctx.err(
            "design",
            format!(
                "{} inputs need {dims} Sobol dimensions; the generator has {SOBOL_MAX_DIMS}",
                d.inputs()
            ),
        ));
    }
    if d.points < 2 {
        return Err(ctx.err(
            "design.points",
            "a saltelli design needs at least 2 base points (use a power of two, e.g. 256)",
        ));
    }
    Ok(())
}

/// Refuses a Saltelli design with other than one seed per row: the seed is its input.
pub(crate) fn check_saltelli_seeds(
    ctx: &Ctx,
    d: &Design,
    rule: crate::study::SeedRule,
) -> Result<(), StudyError> {
    if d.kind == DesignKind::Saltelli && rule != crate::study::SeedRule::Fixed(1) {
        return Err(ctx.err(
            "study.seeds",
            "a saltelli design gives each row its own seed (the seed is one of its inputs): \
             use seeds = 1 and raise design.points for more runs",
        ));
    }
    Ok(())
}

/// The ranges under a key: itself, or the leaves of a nested table (a `{ log = .. }` table
/// is one range).
fn range_leaves<'a>(key: &str, v: &'a toml::Value) -> Vec<(String, &'a toml::Value)> {
    match v {
        toml::Value::Table(t) if !t.contains_key("log") => t
            .iter()
            .flat_map(|(k, inner)| range_leaves(&format!("{key}.{k}"), inner))
            .collect(),
        _ => vec![(key.to_string(), v)],
    }
}

/// A range's refusal; an unknown key gets the nearest design key or scene parameter.
fn unknown_or(reason: String, name: &str, key: &str, params: &Params) -> String {
    if !reason.starts_with("unknown key") {
        return reason;
    }
    let near = crate::scene::params::nearest(name, names("design").into_iter())
        .or_else(|| crate::scene::params::nearest(key, params.specs().iter().map(|s| s.key)));
    match near {
        Some(n) => {
            format!("neither a design key nor a parameter of this scene; did you mean `{n}`?")
        }
        None => "neither a design key nor a parameter of this scene".into(),
    }
}

fn number(v: &toml::Value) -> Option<f64> {
    v.as_float()
        .or_else(|| v.as_integer().map(|i| i as f64))
        .filter(|x| x.is_finite())
}

/// `[lo, hi]` or `{ log = [lo, hi] }`.
fn parse_range(
    ctx: &Ctx,
    path: &str,
    v: &toml::Value,
) -> Result<(f64, f64, RangeScale), StudyError> {
    let pair = |a: &toml::Value, at: &str| -> Result<(f64, f64), StudyError> {
        let arr = a.as_array().filter(|a| a.len() == 2).ok_or_else(|| {
            ctx.err(
                at,
                format!("expected a range [low, high], got {}", type_name(a)),
            )
        })?;
        match (number(&arr[0]), number(&arr[1])) {
            (Some(lo), Some(hi)) if lo < hi => Ok((lo, hi)),
            (Some(lo), Some(hi)) => Err(ctx.err(at, format!("low {lo} is not below high {hi}"))),
            _ => Err(ctx.err(at, "expected two numbers")),
        }
    };
    match v {
        toml::Value::Table(t) => {
            if let Some(k) = t.keys().find(|k| *k != "log") {
                return Err(ctx.unknown(&format!("{path}.{k}"), &["log"]));
            }
            let inner = t
                .get("log")
                .ok_or_else(|| ctx.err(path, "expected [low, high] or { log = [low, high] }"))?;
            let at = format!("{path}.log");
            let (lo, hi) = pair(inner, &at)?;
            if lo <= 0.0 {
                return Err(ctx.err(&at, "a log range needs low > 0"));
            }
            Ok((lo, hi, RangeScale::Log))
        }
        _ => pair(v, path).map(|(lo, hi)| (lo, hi, RangeScale::Linear)),
    }
}

fn parse_bisection(
    ctx: &Ctx,
    v: &toml::Value,
    grid: &[(String, Vec<Value>)],
    d: &Design,
    metrics: &MetricSet,
) -> Result<Bisection, StudyError> {
    let path = "design.bisection";
    let t = v.as_table().ok_or_else(|| {
        ctx.err(
            path,
            "expected a table such as { key = \"load\", tolerance = 0.05e6 }",
        )
    })?;
    let keys = names(path);
    for k in t.keys() {
        if !keys.contains(&k.as_str()) {
            return Err(ctx.unknown(&format!("{path}.{k}"), &keys));
        }
    }
    let key = t
        .get("key")
        .and_then(|k| k.as_str())
        .map(|k| crate::study::file::param_key("grid", k))
        .ok_or_else(|| ctx.err(&format!("{path}.key"), "is required (a parameter key)"))?;
    let on_grid = grid
        .iter()
        .find(|(g, _)| *g == key)
        .map(|(_, vals)| vals.iter().filter_map(Value::as_f64).count());
    match on_grid {
        Some(n) if n >= 2 => {}
        Some(_) => {
            return Err(ctx.err(
                &format!("{path}.key"),
                format!("the [grid] axis {key} needs at least two numbers to start a bracket"),
            ));
        }
        None if d.has_range(&key) => {}
        None => {
            return Err(ctx.err(
                &format!("{path}.key"),
                format!("{key} is neither a [grid] axis nor a design range"),
            ));
        }
    }
    if let Some(r) = d.ranges.iter().find(|r| r.key != key) {
        return Err(ctx.err(
            &format!("{path}.key"),
            format!(
                "bisection on {key} groups runs by the other parameters, so they must be \
                 [grid] axes; {} is a design range",
                r.key
            ),
        ));
    }
    let tolerance = t
        .get("tolerance")
        .and_then(number)
        .filter(|x| *x > 0.0)
        .ok_or_else(|| {
            ctx.err(
                &format!("{path}.tolerance"),
                "is required: a positive width in the key's unit",
            )
        })?;
    let metric = match t.get("metric") {
        None => "branched".to_string(),
        Some(m) => m
            .as_str()
            .ok_or_else(|| ctx.err(&format!("{path}.metric"), "expected a metric name"))?
            .to_string(),
    };
    if metric_kind(&metric) != MetricKind::Bool || !metrics.contains(&metric) {
        return Err(ctx.err(
            &format!("{path}.metric"),
            format!("{metric} must be a yes/no metric the study computes (e.g. branched)"),
        ));
    }
    let groups = match t.get("groups").map(|g| g.as_str()) {
        None | Some(Some("deterministic")) => BisectGroups::Deterministic,
        Some(Some("separated")) => BisectGroups::Separated,
        _ => {
            return Err(ctx.err(
                &format!("{path}.groups"),
                "expected \"deterministic\" or \"separated\"",
            ));
        }
    };
    Ok(Bisection {
        key,
        tolerance,
        metric,
        groups,
    })
}
