//! The crack's history during a run: the (time, branch count) and (time, crack length) series
//! that branching time and crack speeds are measured from. Kept only when a requested metric
//! needs it.

use crate::scene::{CrackSample, Observer};

/// Receives a run's crack samples and keeps the two series.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CrackHistory {
    /// (time s, or load increment for quasi-static runs; branch count).
    pub branch_history: Vec<(f64, usize)>,
    /// (time s, or load increment; crack length m).
    pub length_history: Vec<(f64, f64)>,
}

impl CrackHistory {
    /// An empty history.
    pub fn new() -> CrackHistory {
        CrackHistory::default()
    }
}

impl Observer for CrackHistory {
    fn observe(&mut self, s: &CrackSample) {
        // Quasi-static runs have no time: the increment number orders the series.
        let t = if s.quasi_static {
            s.step as f64
        } else {
            s.time
        };
        self.branch_history.push((t, s.crack.branch_count));
        self.length_history.push((t, s.crack.crack_length));
    }
}
