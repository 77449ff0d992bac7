//! `tension-plate`, a validation scene with an analytic answer (SPEC §2, §7): a free plate
//! pulled by σ on its top and bottom rows (body force σ/(rows·Δx)), relaxed to static
//! equilibrium by ADR. Away from the loaded edges the state is uniaxial stress, so the axial
//! strain is σ/E. Measured as the slope of u_y over the middle half of the height, averaged
//! over the middle half of the width.

use crate::scene::outcome::outcome;
use crate::scene::params::{Kind, POSITIVE, ParamSpec, Params, Value};
use crate::scene::spec::{common_defaults, f, spec, with_common};
use crate::scene::{
    ParamError, RunOutcome, RunRequest, Scene, SetupError, Status, Validation, setup,
};
use crate::solver::adr::Relaxation;
use std::sync::OnceLock;
use std::time::Instant;

const OWN: &[ParamSpec] = &[
    spec(
        "loading.load",
        "Pa",
        "traction σ on the top and bottom rows",
        POSITIVE,
    ),
    spec(
        "loading.load_rows",
        "",
        "rows carrying the body force σ/(rows·Δx)",
        Kind::Int { min: 1, max: 1000 },
    ),
    spec(
        "solver.adr_tolerance",
        "",
        "ADR residual ‖F_free‖ / ‖loads‖",
        POSITIVE,
    ),
    spec(
        "solver.adr_max_iterations",
        "",
        "ADR iterations allowed",
        Kind::Int {
            min: 1,
            max: 100_000_000,
        },
    ),
];

/// Uniaxial tension to equilibrium (validation: ε = σ/E).
pub struct TensionPlate;

impl Scene for TensionPlate {
    fn name(&self) -> &'static str {
        "tension-plate"
    }

    fn specs(&self) -> &'static [ParamSpec] {
        static SPECS: OnceLock<Vec<ParamSpec>> = OnceLock::new();
        SPECS.get_or_init(|| with_common(OWN))
    }

    fn defaults(&self) -> Params {
        let mut d = common_defaults(2460.0, 13.3e9, 85.0);
        d.extend([
            f("scene.length", 0.05),
            f("scene.height", 0.1),
            f("scene.spacing", 1e-3),
            f("loading.load", 1.0e6),
            ("loading.load_rows", Value::Int(3)),
            f("solver.adr_tolerance", 1e-6),
            ("solver.adr_max_iterations", Value::Int(200_000)),
        ]);
        Params::new(self.specs(), &d)
    }

    fn has_crack(&self) -> bool {
        false
    }

    fn run(&self, req: RunRequest) -> Result<RunOutcome, SetupError> {
        relax_to_equilibrium(req)
    }
}

fn relax_to_equilibrium(req: RunRequest) -> Result<RunOutcome, SetupError> {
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
    let mut sys = setup::homogeneous_system(&req, nx, ny, dx, loads)?;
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
