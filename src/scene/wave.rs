//! `wave`, a validation scene with an analytic answer (SPEC §2, §7): a plane longitudinal pulse
//! (initial velocity v₀ exp(−(x−x_c)²/(2w²)) in x, uniform in y) in a plate. The pulse splits
//! in two; the right-going one is tracked along the mid-height row by the position of its
//! velocity peak (parabolic sub-cell fit) at 20 % and 60 % of `end_time`. In the plate interior
//! the state is uniaxial strain in plane stress, so the speed is c_L = √(E/(ρ(1−ν²))) until
//! relief waves from the free top and bottom edges reach the mid-height row (keep
//! H/2 > c_L·end_time).

use crate::scene::dynamic;
use crate::scene::outcome::outcome;
use crate::scene::params::{POSITIVE, ParamSpec, Params};
use crate::scene::spec::{common_defaults, f, spec, with_common};
use crate::scene::{
    RunOutcome, RunRequest, Scene, SetupError, Status, Validation, setup,
};
use crate::solver::PdSystem;
use std::sync::OnceLock;

const OWN: &[ParamSpec] = &[
    spec(
        "loading.pulse_velocity",
        "m/s",
        "peak of the initial velocity pulse",
        POSITIVE,
    ),
    spec(
        "loading.pulse_width",
        "m",
        "standard deviation of the Gaussian pulse",
        POSITIVE,
    ),
    spec("loading.end_time", "s", "simulated time", POSITIVE),
];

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
            f("scene.length", 0.2),
            f("scene.height", 0.1),
            f("scene.spacing", 0.5e-3),
            f("loading.pulse_velocity", 0.1),
            f("loading.pulse_width", 4e-3),
            f("loading.end_time", 40e-6),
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
    let dx = setup::spacing(p);
    let nx = setup::cells(p, "scene.length", dx, 16)?;
    let ny = setup::cells(p, "scene.height", dx, 4)?;
    let mut sys = setup::homogeneous_system(&req, nx, ny, dx, Vec::new())?;
    let (v0, w) = (
        p.f64("loading.pulse_velocity"),
        p.f64("loading.pulse_width"),
    );
    let xc = 0.25 * nx as f64 * dx;
    sys.set_velocity(|x, _| (v0 * (-(x - xc).powi(2) / (2.0 * w * w)).exp(), 0.0));
    let end = p.f64("loading.end_time");
    let t1 = 0.2 * end;
    let mid = ny / 2;
    // Run to t1, measure, run to 3·t1, measure: the speed is the distance over the time.
    let d1 = dynamic::drive(&mut sys, t1, &[], req.deadline, None);
    let (s1, x1) = (sys.time(), peak_position(&sys, mid, xc));
    let d2 = dynamic::drive(&mut sys, 3.0 * t1, &[], req.deadline, None);
    let (s2, x2) = (sys.time(), peak_position(&sys, mid, xc));
    let d3 = dynamic::drive(&mut sys, end, &req.snapshots, req.deadline, None);
    let thickness = setup::thickness(p, dx);
    let mut out = outcome(
        &sys,
        None,
        thickness,
        0.0,
        d1.wall_s + d2.wall_s + d3.wall_s,
    );
    for d in [&d1, &d2, &d3] {
        if d.status != Status::Ok {
            out.status = d.status;
            out.message = d.message.clone();
        }
    }
    out.snapshots = d3.snapshots;
    out.damage_evaluations = d3.damage_evaluations;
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
