//! Validation scenes with analytic answers (SPEC §2, §7).
//!
//! - `tension-plate`: a free plate pulled by σ on its top and bottom rows (body force
//!   σ/(rows·Δx)), relaxed to static equilibrium by ADR. Away from the loaded edges the
//!   state is uniaxial stress, so the axial strain is σ/E. Measured as the slope of u_y over
//!   the middle half of the height, averaged over the middle half of the width.
//! - `wave`: a plane longitudinal pulse (initial velocity v₀ exp(−(x−x_c)²/(2w²)) in x,
//!   uniform in y) in a plate. The pulse splits in two; the right-going one is tracked along
//!   the mid-height row by the position of its velocity peak (parabolic sub-cell fit) at 20 %
//!   and 60 % of `end_time`. In the plate interior the state is uniaxial strain in plane
//!   stress, so the speed is c_L = √(E/(ρ(1−ν²))) until relief waves from the free top and
//!   bottom edges reach the mid-height row (keep H/2 > c_L·end_time).

use crate::model::BondRules;
use crate::scene::ParamError;
use crate::scene::run::{
    RunOutcome, RunRequest, SetupError, Status, Validation, drive_dynamic, outcome, setup,
};
use crate::solver::adr::Relaxation;
use crate::solver::{BodyLoad, PdSystem, SystemSpec};
use std::time::Instant;

fn homogeneous_system(
    req: &RunRequest,
    nx: usize,
    ny: usize,
    dx: f64,
    loads: Vec<BodyLoad>,
) -> Result<PdSystem, SetupError> {
    let p = req.params;
    let mut sys = PdSystem::new(SystemSpec {
        lattice: setup::lattice(p, nx, ny, dx)?,
        horizon_factor: p.f64("scene.horizon_factor"),
        material: setup::material(p)?,
        bonds: BondRules {
            heterogeneity: p.f64("heterogeneity"),
            seed: req.seed,
            ..BondRules::homogeneous()
        },
        loads,
        damping: 0.0,
    })?;
    setup::time_step(&mut sys, p)?;
    Ok(sys)
}

pub fn run_tension(req: RunRequest) -> Result<RunOutcome, SetupError> {
    let p = req.params;
    let dx = setup::spacing(p);
    let nx = setup::cells(p, "scene.length", dx, 8)?;
    let ny = setup::cells(p, "scene.height", dx, 8)?;
    let rows = p.int("loading.load_rows") as usize;
    if 4 * rows >= ny {
        return Err(ParamError::new(
            "loading.load_rows",
            format!("{rows} rows leave no interior"),
        )
        .into());
    }
    let sigma = p.f64("loading.load");
    let loads = setup::edge_traction(nx, ny, rows, sigma, dx);
    let mut sys = homogeneous_system(&req, nx, ny, dx, loads)?;
    let start = Instant::now();
    let mut relax = Relaxation::new(&sys, &[]);
    let r = relax.relax(
        &mut sys,
        p.f64("solver.adr_tolerance"),
        p.int("solver.adr_max_iterations") as u64,
    );
    // Slope of u_y between the rows at 1/4 and 3/4 of the height, middle half of the width.
    let (j1, j2) = (ny / 4, ny - 1 - ny / 4);
    let cols: Vec<usize> = (nx / 4..nx - nx / 4).collect();
    let strain = cols
        .iter()
        .map(|&i| (sys.displacement(i, j2).1 - sys.displacement(i, j1).1) / ((j2 - j1) as f64 * dx))
        .sum::<f64>()
        / cols.len() as f64;
    let expected = sigma / sys.material.youngs_modulus;
    let wall_s = start.elapsed().as_secs_f64();
    let thickness = setup::thickness(p, dx);
    let mut out = outcome(&sys, None, thickness, 0.0, wall_s);
    out.steps = relax.iterations;
    out.used_relaxation = true;
    out.bond_updates_per_s = out.bonds as f64 * relax.iterations as f64 / wall_s.max(1e-9);
    out.validation = Some(Validation {
        quantity: "axial strain",
        measured: strain,
        expected,
        error: strain / expected - 1.0,
    });
    // Static: the work of constant loads is b·u; K is fictitious.
    out.energies.kinetic = 0.0;
    let w: f64 = sys
        .loads
        .iter()
        .flatten()
        .map(|&(q, bx, by)| (bx * sys.ux[q] + by * sys.uy[q]) * dx * dx)
        .sum::<f64>()
        * thickness;
    out.energies.external_work = w;
    // At equilibrium U = W/2 (Clapeyron).
    out.energy_error = if w > 0.0 {
        (0.5 * w - out.energies.elastic).abs() / (0.5 * w)
    } else {
        0.0
    };
    if !r.converged {
        out.status = if r.residual.is_finite() {
            Status::Ok
        } else {
            Status::Unstable
        };
        out.message = Some(format!(
            "ADR stopped at residual {:.3e} after {} iterations (tolerance {:e})",
            r.residual,
            r.iterations,
            p.f64("solver.adr_tolerance")
        ));
    }
    out.stop_reason = "equilibrium".into();
    Ok(out)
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

pub fn run_wave(req: RunRequest) -> Result<RunOutcome, SetupError> {
    let p = req.params;
    let dx = setup::spacing(p);
    let nx = setup::cells(p, "scene.length", dx, 16)?;
    let ny = setup::cells(p, "scene.height", dx, 4)?;
    let mut sys = homogeneous_system(&req, nx, ny, dx, Vec::new())?;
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
    let d1 = drive_dynamic(&mut sys, None, t1, &[], req.deadline, None);
    let (s1, x1) = (sys.time(), peak_position(&sys, mid, xc));
    let d2 = drive_dynamic(&mut sys, None, 3.0 * t1, &[], req.deadline, None);
    let (s2, x2) = (sys.time(), peak_position(&sys, mid, xc));
    let d3 = drive_dynamic(&mut sys, None, end, &req.snapshots, req.deadline, None);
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
