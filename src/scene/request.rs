//! One run's request: parameters, seed, snapshots, deadline, and an optional observer of the
//! crack samples the scene takes anyway (for its stop rule).

use crate::metrics::CrackMetrics;
use crate::model::HeterogeneitySeed;
use crate::scene::{Params, SnapshotAt};
use std::time::Instant;

/// What an observer sees at a crack sample.
pub struct CrackSample<'a> {
    /// Step (dynamic) or load increment (quasi-static).
    pub step: u64,
    /// Simulated time (dynamic) or 0 (quasi-static).
    pub time: f64,
    /// Whether the run is quasi-static (then `step` orders the samples, not `time`).
    pub quasi_static: bool,
    /// The crack measured on the `load_damage` field of this sample.
    pub crack: &'a CrackMetrics,
    /// Quasi-static: (load-point displacement m, force N).
    pub load_point: Option<(f64, f64)>,
}

/// Receives the crack samples of a run (e.g. to keep the branch-count and crack-length
/// histories). It cannot stop the run: the stop rule belongs to the scene.
pub trait Observer {
    /// Called at every crack sample, in order.
    fn observe(&mut self, sample: &CrackSample);
}

/// One run of one scene.
pub struct RunRequest<'a> {
    /// The resolved parameters.
    pub params: &'a Params,
    /// Which random field the run draws.
    pub seed: HeterogeneitySeed,
    /// The field snapshots to take.
    pub snapshots: Vec<SnapshotAt>,
    /// Wall-clock limit: past it the run stops with `timeout`.
    pub deadline: Option<Instant>,
    /// Who receives the crack samples, if anyone.
    pub observer: Option<&'a mut dyn Observer>,
}
