//! What a chart shows: plain-data layers (series of points with intervals, curves, bands,
//! reference lines, horizontal intervals), drawn in order, each with an optional legend
//! label. Non-finite coordinates are skipped (a line is broken there), never drawn.

/// Colour of a layer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Color {
    /// Data layers ([`Series`], [`CurveGroup`]) take the next palette colour in layer
    /// order; the others ([`Curve`], [`Band`], [`RefLine`], [`HInterval`]) take the colour
    /// of the last data layer before them (a fit follows the data it fits), black if none.
    #[default]
    Auto,
    /// Entry k of the palette (Tableau 10, cycled); data layers with it also take the
    /// k-th marker shape.
    Palette(usize),
    /// An explicit colour.
    Rgb([u8; 3]),
}

/// What is known about the spread of a [`Point`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Interval {
    /// No interval (e.g. a mean of fewer than two values): a marker without a bar.
    #[default]
    None,
    /// A confidence interval, drawn as an error bar from `low` to `high`.
    Ci {
        /// Lower end.
        low: f64,
        /// Upper end.
        high: f64,
    },
    /// One deterministic observation: the exact value, n = 1, no interval (SPEC §5).
    /// Drawn as a hollow marker, explained once in the legend.
    Exact,
}

/// One point of a [`Series`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Point {
    /// Abscissa.
    pub x: f64,
    /// Ordinate (a mean, a proportion, a single value).
    pub y: f64,
    /// The interval about `y`.
    pub interval: Interval,
    /// Number of observations behind the point (0: not stated); shown in the legend.
    pub n: usize,
}

impl Point {
    /// A point without interval or count (a scatter point, an error against run time).
    pub fn plain(x: f64, y: f64) -> Self {
        Self {
            x,
            y,
            interval: Interval::None,
            n: 0,
        }
    }

    /// A mean of `n` values with its confidence interval `low..high`.
    pub fn mean(x: f64, y: f64, low: f64, high: f64, n: usize) -> Self {
        Self {
            x,
            y,
            interval: Interval::Ci { low, high },
            n,
        }
    }

    /// One deterministic observation (n = 1, exact value, no interval).
    pub fn exact(x: f64, y: f64) -> Self {
        Self {
            x,
            y,
            interval: Interval::Exact,
            n: 1,
        }
    }
}

/// Points with markers, optionally joined by a line, each with its interval.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Legend label, e.g. "σ = 2 MPa"; the renderer appends "(n = …)" when the points
    /// state their counts. Empty: no legend entry.
    pub label: String,
    /// Points, in any order (a joining line follows increasing x).
    pub points: Vec<Point>,
    /// Colour (and marker shape).
    pub color: Color,
    /// Join the points with a line (false: a scatter).
    pub join: bool,
}

impl Series {
    /// A joined series with automatic colour.
    pub fn line(label: impl Into<String>, points: Vec<Point>) -> Self {
        Self {
            label: label.into(),
            points,
            color: Color::Auto,
            join: true,
        }
    }

    /// A scatter (markers only) with automatic colour.
    pub fn scatter(label: impl Into<String>, points: Vec<Point>) -> Self {
        Self {
            join: false,
            ..Self::line(label, points)
        }
    }
}

/// A line through points in the given order, without markers: a fitted curve.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Curve {
    /// Legend label; empty: no legend entry.
    pub label: String,
    /// `(x, y)` points in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub color: Color,
    /// Dashed rather than solid.
    pub dashed: bool,
}

/// Many curves of one group (e.g. the force–displacement curves of the runs at one M): one
/// colour, thin lines, one legend entry "label (k runs)".
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CurveGroup {
    /// Legend label of the group; empty: no legend entry.
    pub label: String,
    /// One `(x, y)` polyline per run.
    pub curves: Vec<Vec<(f64, f64)>>,
    /// Colour.
    pub color: Color,
}

/// A filled band between two curves over x, e.g. the confidence band of a fit.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Band {
    /// Legend label, e.g. "95 % CI of the fit"; "(n = …)" is appended when `n` > 0.
    pub label: String,
    /// `(x, low, high)`, in increasing x.
    pub points: Vec<(f64, f64, f64)>,
    /// Number of observations behind the band (0: not stated).
    pub n: usize,
    /// Colour (drawn translucent).
    pub color: Color,
}

/// A dashed horizontal line across the plot, e.g. a target CI half-width.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RefLine {
    /// Legend label; empty: no legend entry.
    pub label: String,
    /// Height.
    pub y: f64,
    /// Colour ([`Color::Auto`]: black unless a data layer precedes it).
    pub color: Color,
}

/// A horizontal interval at one height: a value with its CI along x, e.g. the load at which
/// P(branched) = 50 % with its confidence interval.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HInterval {
    /// Legend label; "(n = …)" is appended when `n` > 0.
    pub label: String,
    /// Height at which the interval is drawn (e.g. 0.5).
    pub y: f64,
    /// The estimate.
    pub x: f64,
    /// Lower end of the interval.
    pub low: f64,
    /// Upper end of the interval.
    pub high: f64,
    /// Number of observations behind the estimate (0: not stated).
    pub n: usize,
    /// Colour.
    pub color: Color,
}

/// One layer of a [`super::Chart`].
#[derive(Debug, Clone, PartialEq)]
pub enum Layer {
    /// Points with markers and intervals.
    Series(Series),
    /// A line without markers.
    Curve(Curve),
    /// A group of curves with one legend entry.
    Curves(CurveGroup),
    /// A filled band.
    Band(Band),
    /// A dashed horizontal reference line.
    RefLine(RefLine),
    /// A horizontal interval.
    HInterval(HInterval),
}

impl Layer {
    /// Whether this layer takes a palette colour of its own when its colour is automatic.
    pub(crate) fn is_data(&self) -> bool {
        matches!(self, Layer::Series(_) | Layer::Curves(_))
    }

    pub(crate) fn color(&self) -> Color {
        match self {
            Layer::Series(s) => s.color,
            Layer::Curve(c) => c.color,
            Layer::Curves(c) => c.color,
            Layer::Band(b) => b.color,
            Layer::RefLine(r) => r.color,
            Layer::HInterval(h) => h.color,
        }
    }

    /// Every (x, y) this layer draws, finite or not (the axes filter); a [`RefLine`]
    /// has none.
    pub(crate) fn extent_points(&self) -> Vec<(f64, f64)> {
        match self {
            Layer::Series(s) => s
                .points
                .iter()
                .filter(|p| p.x.is_finite() && p.y.is_finite())
                .flat_map(|p| {
                    let mut v = vec![(p.x, p.y)];
                    if let Interval::Ci { low, high } = p.interval {
                        v.extend([(p.x, low), (p.x, high)]);
                    }
                    v
                })
                .collect(),
            Layer::Curve(c) => c.points.clone(),
            Layer::Curves(g) => g.curves.iter().flatten().copied().collect(),
            Layer::Band(b) => b
                .points
                .iter()
                .flat_map(|&(x, lo, hi)| [(x, lo), (x, hi)])
                .collect(),
            // A reference line spans the plot: it constrains y only (see `super::axis`).
            Layer::RefLine(_) => Vec::new(),
            Layer::HInterval(h) => vec![(h.x, h.y), (h.low, h.y), (h.high, h.y)],
        }
    }
}
