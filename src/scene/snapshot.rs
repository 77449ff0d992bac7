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

    /// The first step n ≥ `from` at which [`Pending::due`] will be true, the time of step n
    /// being n·Δt as [`PdSystem::time`] computes it; `None` when no step or time is pending.
    /// Lets a driver run the steps before it as one fused [`PdSystem::run`].
    pub fn next_due(&self, from: u64, dt: f64) -> Option<u64> {
        let by_step = self.steps.first().map(|&s| s.max(from));
        let by_time = self.times.first().map(|&t| {
            let mut n = (t / dt).ceil().max(0.0) as u64;
            while n > 0 && (n - 1) as f64 * dt >= t {
                n -= 1;
            }
            while (n as f64) * dt < t {
                n += 1;
            }
            n.max(from)
        });
        match (by_step, by_time) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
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

#[cfg(test)]
mod tests {
    use super::{Pending, SnapshotAt};

    // `next_due` must name exactly the step at which stepping one by one would first find a
    // snapshot due, or a fused run would take it late (or step past it). Brute force over the
    // same n·Δt, with times that fall on, just below and just above whole steps.
    #[test]
    fn next_due_is_the_first_step_a_single_stepper_would_serve() {
        let dt = 9.746e-8;
        let req = [
            SnapshotAt::Step(7),
            SnapshotAt::Time(40.0 * dt),
            SnapshotAt::Time(40.0 * dt * (1.0 + 1e-15)),
            SnapshotAt::Time(41.3e-7),
            SnapshotAt::Step(45),
            SnapshotAt::Time(1e-6),
            SnapshotAt::Step(2),
        ];
        let (mut fused, mut single) = (Pending::new(&req), Pending::new(&req));
        let (mut taken_fused, mut taken_single) = (Vec::new(), Vec::new());
        for n in 1..=20u64 {
            if single.due(n, n as f64 * dt) {
                taken_single.push(n);
            }
        }
        let mut n = 1;
        while n <= 20 {
            let Some(s) = fused.next_due(n, dt) else {
                break;
            };
            if s > 20 {
                break;
            }
            assert!(fused.due(s, s as f64 * dt), "next_due said {s}");
            taken_fused.push(s);
            n = s + 1;
        }
        assert_eq!(taken_fused, taken_single);
        // And on to the end: the same steps, then nothing left.
        for n in 21..=200u64 {
            if single.due(n, n as f64 * dt) {
                taken_single.push(n);
            }
        }
        let mut n = 21;
        while let Some(s) = fused.next_due(n, dt) {
            assert!(fused.due(s, s as f64 * dt), "next_due said {s}");
            taken_fused.push(s);
            n = s + 1;
        }
        assert_eq!(taken_fused, taken_single);
        assert!(taken_single.len() >= 5, "{taken_single:?}");
    }
}
