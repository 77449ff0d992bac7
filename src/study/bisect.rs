//! Brackets of a yes/no outcome on one parameter, and the next bisection point (issue 17
//! item 3).
//!
//! Where the outcome is deterministic in the load (M = 0: no randomness), a logistic fit
//! separates perfectly and has no maximum; what the runs do tell is a bracket: the highest
//! load that does not branch and the lowest that does. The outcome changes inside; it is the
//! threshold only if the outcome is monotone in the load, which bisection assumes.
//! Bisection halves it: a run at the midpoint replaces one end, until the bracket is at most
//! the tolerance wide. Each step is planned from the stored runs, so it resumes.

/// What a set of (x, outcome) observations says about the x where the outcome turns on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bracket {
    /// No observations.
    Empty,
    /// Every 0 lies at or below every 1: the threshold is in [`low`, `high`], `low` the
    /// highest x with outcome 0 and `high` the lowest with outcome 1 (equal when both
    /// outcomes occur at that one x, and nowhere else mixed).
    Between {
        /// Highest x with outcome 0.
        low: f64,
        /// Lowest x with outcome 1.
        high: f64,
    },
    /// No outcome 1: the threshold lies above `low`, the highest x observed.
    Above {
        /// Highest x observed.
        low: f64,
    },
    /// Only outcomes 1: the threshold lies below `high`, the lowest x observed.
    Below {
        /// Lowest x observed.
        high: f64,
    },
    /// The outcomes overlap: a 1 below a 0. Every x below `lowest_one` gave 0 and every x
    /// above `highest_zero` gave 1.
    Overlap {
        /// Lowest x with outcome 1.
        lowest_one: f64,
        /// Highest x with outcome 0.
        highest_zero: f64,
    },
}

/// The bracket of `obs` (non-finite x ignored).
pub fn bracket(obs: &[(f64, bool)]) -> Bracket {
    let mut highest_zero: Option<f64> = None;
    let mut lowest_one: Option<f64> = None;
    for &(x, y) in obs.iter().filter(|(x, _)| x.is_finite()) {
        if y {
            lowest_one = Some(lowest_one.map_or(x, |m| m.min(x)));
        } else {
            highest_zero = Some(highest_zero.map_or(x, |m| m.max(x)));
        }
    }
    match (highest_zero, lowest_one) {
        (None, None) => Bracket::Empty,
        (Some(low), None) => Bracket::Above { low },
        (None, Some(high)) => Bracket::Below { high },
        (Some(low), Some(high)) if low <= high => Bracket::Between { low, high },
        (Some(h0), Some(l1)) => Bracket::Overlap {
            lowest_one: l1,
            highest_zero: h0,
        },
    }
}

impl Bracket {
    /// The two ends of a [`Bracket::Between`].
    pub fn ends(&self) -> Option<(f64, f64)> {
        match *self {
            Bracket::Between { low, high } => Some((low, high)),
            _ => None,
        }
    }

    /// The next bisection point: the midpoint of a bracket wider than `tolerance`.
    pub fn midpoint(&self, tolerance: f64) -> Option<f64> {
        let (lo, hi) = self.ends()?;
        (hi - lo > tolerance).then_some(0.5 * (lo + hi))
    }
}
