//! What one metric is (SPEC §3): its column name, how a reader sees it, how it is typed and
//! summarised, what kind of result it is, how finely it is resolved and how its value comes
//! from a finished run. The metrics themselves are the entries of [`crate::record::METRICS`].

use crate::record::{Finished, MetricValue};

/// How a metric is typed in the tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MetricKind {
    /// A number (f64).
    Float,
    /// A count (i64).
    Int,
    /// A yes/no, summarised as a proportion.
    Bool,
}

/// The unit a metric is stored in (SI) and the unit a reader sees it in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    /// The stored unit: SI, `1` for a pure number.
    pub si: &'static str,
    /// The unit shown after the label, empty for a pure number.
    pub shown: &'static str,
    /// Stored value × `scale` = shown value.
    pub scale: f64,
}

impl Unit {
    /// Lengths and positions, shown in mm.
    pub const MM: Unit = Unit::new("m", "mm", 1e3);
    /// Angles, stored and shown in degrees.
    pub const DEGREE: Unit = Unit::new("°", "°", 1.0);
    /// Times, shown in µs.
    pub const MICROSECOND: Unit = Unit::new("s", "µs", 1e6);
    /// Speeds.
    pub const M_PER_S: Unit = Unit::new("m/s", "m/s", 1.0);
    /// Energies, shown in mJ.
    pub const MILLIJOULE: Unit = Unit::new("J", "mJ", 1e3);
    /// A pure number (a count, a ratio, an index, a proportion).
    pub const ONE: Unit = Unit::new("1", "", 1.0);

    /// A unit stored in `si`, shown in `shown` after multiplying by `scale`.
    pub const fn new(si: &'static str, shown: &'static str, scale: f64) -> Unit {
        Unit { si, shown, scale }
    }
}

/// How a grid point's runs of a metric are summarised (`summary.parquet`'s `kind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Statistic {
    /// The mean with a t interval (numbers and counts).
    Mean,
    /// The proportion of yes with a Wilson interval.
    Proportion,
    /// Not summarised: a constant of the parameters, kept in `runs.parquet` only.
    None,
}

impl Statistic {
    /// The name in `summary.parquet`.
    pub fn name(self) -> &'static str {
        match self {
            Statistic::Mean => "mean",
            Statistic::Proportion => "proportion",
            Statistic::None => "none",
        }
    }
}

/// What kind of result a metric is: a finding leads the report and the main figures; the
/// others are reported as what they are, never as findings.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MetricClass {
    /// A crack or physical result.
    Finding,
    /// Numerical health of the run (energy balance, non-finite values, ...).
    Health,
    /// The resolution of another metric, run by run.
    Resolution,
    /// A control: a value set by construction or by the parameters (initial damage ≈ M,
    /// the material's Rayleigh speed), or a validation scene's check.
    Control,
}

/// The smallest difference of a metric that the lattice and the sampling can tell apart
/// (SPEC §3 revision 2): a difference below it is "below resolution", never a finding.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resolution {
    /// No lattice resolution (counts, proportions, indices, energies, loads).
    None,
    /// Depends on the run (the fitted length of an angle, the sampling of a speed): carried
    /// by the named metric, which a study requesting this one records too.
    Carried(&'static str),
    /// A ratio to the Rayleigh speed: the named metric's resolution (m/s) over c_R.
    CarriedOverRayleigh(&'static str),
    /// The lattice spacing Δx (lengths, positions, offsets).
    Spacing,
    /// The crack sampling interval (times).
    SampleInterval,
    /// The force curve's sample interval at its peak (the load-point displacement there).
    PeakInterval,
}

impl Resolution {
    /// The metric that carries the resolution run by run, if one does.
    pub fn carrier(self) -> Option<&'static str> {
        match self {
            Resolution::Carried(m) | Resolution::CarriedOverRayleigh(m) => Some(m),
            _ => None,
        }
    }
}

/// How a figure turns a stored value into the value it draws, beyond the unit's scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChartRule {
    /// Stored value × the unit's scale.
    Scaled,
    /// A force over the whole thickness drawn per mm of thickness (the grid point's).
    PerMmOfThickness,
}

/// The value of a metric for a finished run: None where undefined. Non-finite numbers are
/// stored as undefined ([`crate::record::MetricValues`]).
pub type ValueFn = fn(&Finished) -> Option<MetricValue>;

/// One metric (SPEC §3): everything records, reports and figures need to know of it.
#[derive(Debug, Clone, Copy)]
pub struct MetricDef {
    /// Its column name.
    pub name: &'static str,
    /// What a reader calls it, without the unit ("crack length").
    pub label: &'static str,
    /// Stored and shown unit.
    pub unit: Unit,
    /// Its table type.
    pub kind: MetricKind,
    /// How its runs are summarised.
    pub statistic: Statistic,
    /// What kind of result it is.
    pub class: MetricClass,
    /// Whether it needs the crack's history (the samples during the run), not just its end.
    pub needs_history: bool,
    /// How finely it is resolved.
    pub resolution: Resolution,
    /// How figures draw it.
    pub chart: ChartRule,
    /// The range its values cannot leave (an index or a fraction in [0, 1]): its mean's
    /// interval is then bounded too ([`crate::stats::bounded_mean_ci`]); `None`: unbounded.
    pub bounds: Option<(f64, f64)>,
    /// Its value from a finished run.
    pub value: ValueFn,
    /// What it measures, in one or two sentences citing SPEC §3 (`docs/metrics.md`).
    pub definition: &'static str,
}

impl MetricDef {
    /// A metric summarised by its kind (yes/no as a proportion, numbers by their mean), from
    /// its final state, without a resolution, drawn at its unit's scale.
    pub const fn new(
        name: &'static str,
        label: &'static str,
        unit: Unit,
        kind: MetricKind,
        class: MetricClass,
        value: ValueFn,
    ) -> MetricDef {
        MetricDef {
            name,
            label,
            unit,
            kind,
            statistic: match kind {
                MetricKind::Bool => Statistic::Proportion,
                _ => Statistic::Mean,
            },
            class,
            needs_history: false,
            resolution: Resolution::None,
            chart: ChartRule::Scaled,
            bounds: None,
            value,
            definition: "",
        }
    }

    /// The same, with its definition.
    pub const fn defined(self, definition: &'static str) -> MetricDef {
        MetricDef { definition, ..self }
    }

    /// The same, resolved by `r`.
    pub const fn resolved(self, r: Resolution) -> MetricDef {
        MetricDef {
            resolution: r,
            ..self
        }
    }

    /// The same, measured on the crack's history.
    pub const fn from_history(self) -> MetricDef {
        MetricDef {
            needs_history: true,
            ..self
        }
    }

    /// The same, summarised by `s`.
    pub const fn summarised(self, s: Statistic) -> MetricDef {
        MetricDef {
            statistic: s,
            ..self
        }
    }

    /// The same, with values in `[lo, hi]`.
    pub const fn bounded(self, lo: f64, hi: f64) -> MetricDef {
        MetricDef {
            bounds: Some((lo, hi)),
            ..self
        }
    }

    /// The same, drawn by `c`.
    pub const fn charted(self, c: ChartRule) -> MetricDef {
        MetricDef { chart: c, ..self }
    }

    /// The axis label of a figure: the label and the shown unit ("crack length (mm)").
    pub fn axis_label(&self) -> String {
        if self.unit.shown.is_empty() {
            self.label.to_string()
        } else {
            format!("{} ({})", self.label, self.unit.shown)
        }
    }
}
