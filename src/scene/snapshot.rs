//! Field snapshots at requested times, for figures and VTK files. Taken only when requested.

use crate::solver::PdSystem;

/// When to take a snapshot: a step (dynamic runs) or load increment (quasi-static runs), or a
/// simulated time in seconds (dynamic runs: the first step at or after it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SnapshotAt {
    /// A step (dynamic) or load increment (quasi-static).
    Step(u64),
    /// A simulated time, s.
    Time(f64),
    /// The state at the end of the run.
    Final,
}

impl SnapshotAt {
    /// Parses `1200` (a step), `41.3us`, `4.1e-5s` or `final`.
    pub fn parse(text: &str) -> Result<SnapshotAt, String> {
        let t = text.trim();
        if t == "final" {
            return Ok(SnapshotAt::Final);
        }
        let num = |s: &str, scale: f64| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x >= 0.0)
                .map(|x| SnapshotAt::Time(x * scale))
                .ok_or_else(|| format!("`{text}` is not a time"))
        };
        if let Some(s) = t.strip_suffix("us") {
            return num(s, 1e-6);
        }
        if let Some(s) = t.strip_suffix("ms") {
            return num(s, 1e-3);
        }
        if let Some(s) = t.strip_suffix('s') {
            return num(s, 1.0);
        }
        t.parse::<u64>().map(SnapshotAt::Step).map_err(|_| {
            format!("`{text}` is neither a step number, a time (41.3us, 4e-5s) nor `final`")
        })
    }
}

/// Fields over the interior cells, row-major (j·nx + i).
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// Step (dynamic) or load increment (quasi-static).
    pub step: u64,
    /// Simulated time, s (0 for quasi-static runs).
    pub time: f64,
    /// `damage` (pre-broken bonds count as broken, SPEC §1.4).
    pub damage: Vec<f64>,
    /// `load_damage` (only bonds broken by loading).
    pub load_damage: Vec<f64>,
    /// Horizontal displacement, m.
    pub ux: Vec<f64>,
    /// Vertical displacement, m.
    pub uy: Vec<f64>,
    /// Whether each cell carries a point.
    pub present: Vec<bool>,
}

impl Snapshot {
    /// The fields of the system's current state.
    pub fn take(sys: &PdSystem, step: u64, time: f64) -> Snapshot {
        let d = sys.damage();
        let l = &sys.lattice;
        let mut ux = vec![0.0; l.nx * l.ny];
        let mut uy = vec![0.0; l.nx * l.ny];
        for j in 0..l.ny {
            for i in 0..l.nx {
                let (a, b) = sys.displacement(i, j);
                ux[j * l.nx + i] = a;
                uy[j * l.nx + i] = b;
            }
        }
        Snapshot {
            step,
            time,
            damage: d.damage,
            load_damage: d.load_damage,
            ux,
            uy,
            present: d.present,
        }
    }
}

/// The requests still to be served, in order.
pub(crate) struct Pending {
    steps: Vec<u64>,
    times: Vec<f64>,
    pub want_final: bool,
}

impl Pending {
    pub fn new(req: &[SnapshotAt]) -> Pending {
        let mut steps: Vec<u64> = Vec::new();
        let mut times: Vec<f64> = Vec::new();
        let mut want_final = false;
        for r in req {
            match *r {
                SnapshotAt::Step(s) => steps.push(s),
                SnapshotAt::Time(t) => times.push(t),
                SnapshotAt::Final => want_final = true,
            }
        }
        steps.sort_unstable();
        steps.dedup();
        times.sort_by(f64::total_cmp);
        Pending {
            steps,
            times,
            want_final,
        }
    }

    pub fn is_empty(&self) -> bool {
        self.steps.is_empty() && self.times.is_empty() && !self.want_final
    }

    /// Whether a snapshot is due at this step/time; consumes the requests it serves.
    pub fn due(&mut self, step: u64, time: f64) -> bool {
        let mut due = false;
        while self.steps.first().is_some_and(|&s| s <= step) {
            self.steps.remove(0);
            due = true;
        }
        while self.times.first().is_some_and(|&t| t <= time) {
            self.times.remove(0);
            due = true;
        }
        due
    }
}
