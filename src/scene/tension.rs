//! `tension-plate`, a validation scene with an analytic answer (SPEC §2, §7): a free plate
//! pulled by σ on its top and bottom rows (body force σ/(rows·Δx)), relaxed to static
//! equilibrium by ADR. Away from the loaded edges the state is uniaxial stress, so the axial
//! strain is σ/E. Measured as the slope of u_y over the middle half of the height, averaged
//! over the middle half of the width.

use crate::common::{Key, POSITIVE, ParamSpec};
use crate::scene::outcome::outcome;
use crate::scene::params::Params;
use crate::scene::setup::Common;
use crate::scene::spec::{HEIGHT, LENGTH, SPACING, common_defaults, with_common};
use crate::scene::{ParamError, RunOutcome, RunRequest, Scene, SetupError, Status, Validation, setup};
use crate::solver::adr::Relaxation;
use std::sync::OnceLock;
use std::time::Instant;

const LOAD: Key<f64> = Key::number(
    "loading.load",
    "Pa",
    "traction σ on the top and bottom rows",
    POSITIVE,
);
const LOAD_ROWS: Key<i64> = Key::count(
    "loading.load_rows",
    "rows carrying the body force σ/(rows·Δx)",
    1,
    1000,
);
const ADR_TOLERANCE: Key<f64> = Key::number(
    "solver.adr_tolerance",
    "",
    "ADR residual ‖F_free‖ / ‖loads‖",
    POSITIVE,
);
const ADR_MAX_ITERATIONS: Key<i64> =
    Key::count("solver.adr_max_iterations", "ADR iterations allowed", 1, 100_000_000);

const OWN: &[ParamSpec] = &[
    LOAD.spec,
    LOAD_ROWS.spec,
    ADR_TOLERANCE.spec,
    ADR_MAX_ITERATIONS.spec,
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
            LENGTH.with(0.05),
            HEIGHT.with(0.1),
            SPACING.with(1e-3),
            LOAD.with(1.0e6),
            LOAD_ROWS.with(3),
            ADR_TOLERANCE.with(1e-6),
            ADR_MAX_ITERATIONS.with(200_000),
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
    let c = Common::read(p)?;
    let dx = c.dx;
    let nx = c.cells(&LENGTH, p.get(&LENGTH)?, 8)?;
    let ny = c.cells(&HEIGHT, p.get(&HEIGHT)?, 8)?;
    let rows = p.get(&LOAD_ROWS)? as usize;
    if 4 * rows >= ny {
        return Err(ParamError::new(
            LOAD_ROWS.name(),
            format!("{rows} rows leave no interior"),
        )
        .into());
    }
    let sigma = p.get(&LOAD)?;
    let tolerance = p.get(&ADR_TOLERANCE)?;
    let loads = setup::edge_traction(nx, ny, rows, sigma, dx);
    let mut sys = c.system(c.lattice(nx, ny)?, c.bond_rules(req.seed), loads, 0.0)?;
    let start = Instant::now();
    let mut relax = Relaxation::new(&sys, &[]);
    let r = relax.relax(&mut sys, tolerance, p.get(&ADR_MAX_ITERATIONS)? as u64);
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
    let thickness = c.thickness();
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
            tolerance
        ));
    }
    out.stop_reason = "equilibrium".into();
    Ok(out)
}
