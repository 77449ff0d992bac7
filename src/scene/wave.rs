//! `wave`, a validation scene with an analytic answer (SPEC §2, §7): a plane longitudinal pulse
//! (initial velocity v₀ exp(−(x−x_c)²/(2w²)) in x, uniform in y) in a plate. The pulse splits
//! in two; the right-going one is tracked along the mid-height row by the position of its
//! velocity peak (parabolic sub-cell fit) at 20 % and 60 % of `end_time`. In the plate interior
//! the state is uniaxial strain in plane stress, so the speed is c_L = √(E/(ρ(1−ν²))) until
//! relief waves from the free top and bottom edges reach the mid-height row (keep
//! H/2 > c_L·end_time).

use crate::common::{Key, POSITIVE, ParamSpec};
use crate::scene::dynamic;
use crate::scene::outcome::outcome;
use crate::scene::params::Params;
use crate::scene::sampler::Sampler;
use crate::scene::setup::Common;
use crate::scene::spec::{HEIGHT, LENGTH, SPACING, common_defaults, with_common};
use crate::scene::{RunOutcome, RunRequest, Scene, SetupError, Status, Validation};
use crate::solver::PdSystem;
use std::sync::OnceLock;

const PULSE_VELOCITY: Key<f64> = Key::number(
    "loading.pulse_velocity",
    "m/s",
    "peak of the initial velocity pulse",
    POSITIVE,
);
const PULSE_WIDTH: Key<f64> = Key::number(
    "loading.pulse_width",
    "m",
    "standard deviation of the Gaussian pulse",
    POSITIVE,
);
const END_TIME: Key<f64> = Key::number("loading.end_time", "s", "simulated time", POSITIVE);

const OWN: &[ParamSpec] = &[PULSE_VELOCITY.spec, PULSE_WIDTH.spec, END_TIME.spec];

/// A plane longitudinal pulse (validation: c_L).
pub struct Wave;

impl Scene for Wave {
    fn name(&self) -> &'static str {
        "wave"
    }

    fn specs(&self) -> &'static [ParamSpec] {
        static SPECS: OnceLock<Vec<ParamSpec>> = OnceLock::new();
        SPECS.get_or_init(|| with_common(OWN))
    }

    fn defaults(&self) -> Params {
        let mut d = common_defaults(2460.0, 13.3e9, 85.0);
        d.extend([
            LENGTH.with(0.2),
            HEIGHT.with(0.1),
            SPACING.with(0.5e-3),
            PULSE_VELOCITY.with(0.1),
            PULSE_WIDTH.with(4e-3),
            END_TIME.with(40e-6),
        ]);
        Params::new(self.specs(), &d)
    }

    fn has_crack(&self) -> bool {
        false
    }

    fn run(&self, req: RunRequest) -> Result<RunOutcome, SetupError> {
        propagate(req)
    }
}

/// Position of the velocity peak right of `x_min` on row j (parabolic fit), m.
fn peak_position(sys: &PdSystem, j: usize, x_min: f64) -> Option<f64> {
    let l = &sys.lattice;
    let i0 = ((x_min - l.x0) / l.dx).ceil().max(1.0) as usize;
    let v = |i: usize| sys.velocity(i, j).0;
    let best = (i0..l.nx - 1).max_by(|&a, &b| v(a).total_cmp(&v(b)))?;
    if best == 0 || best + 1 >= l.nx {
        return None;
    }
    let (a, b, c) = (v(best - 1), v(best), v(best + 1));
    let den = a - 2.0 * b + c;
    let shift = if den != 0.0 { 0.5 * (a - c) / den } else { 0.0 };
    Some(l.position(best, j).0 + shift.clamp(-1.0, 1.0) * l.dx)
}

fn propagate(req: RunRequest) -> Result<RunOutcome, SetupError> {
    let p = req.params;
    let c = Common::read(p)?;
    let nx = c.cells(&LENGTH, p.get(&LENGTH)?, 16)?;
    let ny = c.cells(&HEIGHT, p.get(&HEIGHT)?, 4)?;
    let (v0, w, end) = (p.get(&PULSE_VELOCITY)?, p.get(&PULSE_WIDTH)?, p.get(&END_TIME)?);
    let mut sys = c.system(c.lattice(nx, ny)?, c.bond_rules(req.seed), Vec::new(), 0.0)?;
    let dx = c.dx;
    let xc = 0.25 * nx as f64 * dx;
    sys.set_velocity(|x, _| (v0 * (-(x - xc).powi(2) / (2.0 * w * w)).exp(), 0.0));
    let t1 = 0.2 * end;
    let mid = ny / 2;
    // Run to t1, measure, run to 3·t1, measure: the speed is the distance over the time. The
    // snapshots are of the last segment only.
    let mut none = Sampler::new(&[], None, req.deadline);
    let d1 = dynamic::drive(&mut sys, t1, 0.0, &mut none);
    let (s1, x1) = (sys.time(), peak_position(&sys, mid, xc));
    let d2 = dynamic::drive(&mut sys, 3.0 * t1, 0.0, &mut none);
    let (s2, x2) = (sys.time(), peak_position(&sys, mid, xc));
    let mut sampler = Sampler::new(&req.snapshots, None, req.deadline);
    let d3 = dynamic::drive(&mut sys, end, 0.0, &mut sampler);
    let mut out = outcome(
        &sys,
        None,
        c.thickness(),
        0.0,
        d1.wall_s + d2.wall_s + d3.wall_s,
    );
    for d in [&d1, &d2, &d3] {
        if d.status != Status::Ok {
            out.status = d.status;
            out.message = d.message.clone();
        }
    }
    out.damage_evaluations = sampler.evaluations;
    out.snapshots = sampler.taken;
    out.stop_reason = "end time".into();
    let expected = sys.material.longitudinal_wave_speed();
    if let (Some(a), Some(b)) = (x1, x2) {
        let c = (b - a) / (s2 - s1);
        out.validation = Some(Validation {
            quantity: "longitudinal wave speed",
            measured: c,
            expected,
            error: c / expected - 1.0,
        });
    }
    Ok(out)
}
