//! Runs grouped by grid point, in seed order: what every table and figure of a study reads.

use crate::common::Value;
use crate::record::{self, MetricDef, Statistic};
use crate::study::{PlacedRecord, Plan, StudyFile};

/// The runs of one grid point.
pub struct Group<'a> {
    /// Index of the grid point.
    pub point: usize,
    /// (axis key, value) of the grid point.
    pub grid: Vec<(String, Value)>,
    /// Stored records of this grid point in seed order (missing runs left out).
    pub runs: Vec<PlacedRecord<'a>>,
    /// Planned runs of this grid point.
    pub planned: usize,
    /// Whether its runs cannot depend on the seed: one run, the other seeds' records copies
    /// of it (SPEC §5). Such a point is one observation with an exact value.
    pub deterministic: bool,
    /// The lattice spacing Δx of its runs, m: the resolution of lengths and positions.
    pub spacing: f64,
    /// The crack sampling interval of its runs, s, if the scene has one: the resolution of
    /// branching times.
    pub sample_interval: Option<f64>,
    /// The out-of-plane thickness that turned its forces into N, m (default Δx).
    pub thickness: f64,
    /// The material's Rayleigh speed c_R, m/s: the unit of the crack-speed ratios, and so what
    /// turns a speed's resolution into a ratio's.
    pub rayleigh_speed: Option<f64>,
}

impl<'a> Group<'a> {
    /// The distinct runs: every stored record that is not a copy of another (a deterministic
    /// point has one). Statistics count these, never the copies.
    pub fn distinct(&self) -> impl Iterator<Item = PlacedRecord<'a>> + '_ {
        self.runs.iter().copied().filter(|r| r.copy_of.is_none())
    }

    /// A metric's usable values over the distinct runs, in seed order.
    pub fn values(&self, metric: &str) -> Vec<f64> {
        self.distinct().filter_map(|r| r.value(metric)).collect()
    }

    /// A yes/no metric over the distinct runs, in seed order.
    pub fn flags(&self, metric: &str) -> Vec<bool> {
        self.distinct().filter_map(|r| r.flag(metric)).collect()
    }
}

/// `load=2000000, heterogeneity=0.05`: the short label of a grid point.
pub fn label(grid: &[(String, Value)]) -> String {
    if grid.is_empty() {
        return "all runs".into();
    }
    grid.iter()
        .map(|(k, v)| {
            let short = k.rsplit('.').next().unwrap_or(k);
            let val = match v {
                Value::Float(x) => format!("{x}"),
                Value::Int(i) => i.to_string(),
                Value::Bool(b) => b.to_string(),
                Value::Text(t) => t.clone(),
            };
            format!("{short}={val}")
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The records of a plan (in plan order, None where missing) grouped by grid point.
pub fn groups<'a>(plan: &Plan, recs: &[Option<PlacedRecord<'a>>]) -> Vec<Group<'a>> {
    let mut out: Vec<Group> = plan
        .points
        .iter()
        .map(|p| {
            // A grid point's parameters were checked when the plan was made.
            let scales = crate::scene::Scales::of(&p.params).ok();
            Group {
                point: p.index,
                grid: p.values.clone(),
                runs: Vec::new(),
                planned: 0,
                deterministic: p.deterministic,
                spacing: scales.map_or(f64::NAN, |s| s.spacing),
                sample_interval: scales.and_then(|s| s.sample_interval),
                thickness: scales.map_or(f64::NAN, |s| s.thickness),
                rayleigh_speed: crate::scene::rayleigh_speed(&p.params),
            }
        })
        .collect();
    for (run, rec) in plan.runs.iter().zip(recs) {
        let g = &mut out[run.point];
        g.planned += 1;
        if let Some(r) = rec {
            g.runs.push(*r);
        }
    }
    out
}

/// The study's metrics that are summarised (numbers by their mean, yes/no as proportions),
/// in the study's order.
pub fn summarised(study: &StudyFile) -> Vec<&'static MetricDef> {
    study
        .metrics
        .names()
        .iter()
        .filter_map(|m| record::metric(m))
        .filter(|m| m.statistic != Statistic::None)
        .collect()
}
