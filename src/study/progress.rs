//! What the runner tells while it runs: how many runs it is about to do and each one finished.
//! The study layer only reports ([`Progress`]); the command line draws a bar or log lines
//! (`src/cli/progress.rs`), a library caller may count or ignore them ([`Silent`]).

/// Receives the runner's progress. Called from the runs' threads: it must be `Sync`.
pub trait Progress: Sync {
    /// `total` runs of `label` (a study, its shard, or a suite) are about to run.
    fn started(&self, _label: &str, _total: u64) {}
    /// One run finished and its record was stored; `failed` when it did not end `ok`.
    fn finished(&self, _failed: bool) {}
    /// The runs of the last [`Progress::started`] are all done.
    fn done(&self) {}
}

/// Progress nobody watches.
pub struct Silent;

impl Progress for Silent {}
