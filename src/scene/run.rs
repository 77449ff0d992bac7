//! Running a scene: the request, the sampling hook for metrics, and the outcome.

use crate::model::{HeterogeneitySeed, Material};
use crate::scene::snapshot::{Pending, Snapshot, SnapshotAt};
use crate::scene::{CrackFrame, ParamError, Params, SceneKind};
use crate::solver::{DamageField, Energies, PdSystem};
use std::time::Instant;

/// How a run ended (SPEC §3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Ok,
    Unstable,
    Failed,
    Timeout,
}

impl Status {
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Unstable => "unstable",
            Status::Failed => "failed",
            Status::Timeout => "timeout",
        }
    }
}

/// What an observer sees at a sample.
pub struct Sample<'a> {
    /// Step (dynamic) or load increment (quasi-static).
    pub step: u64,
    /// Simulated time (dynamic) or 0 (quasi-static).
    pub time: f64,
    pub system: &'a PdSystem,
    /// Quasi-static: (load-point displacement m, force N).
    pub load_point: Option<(f64, f64)>,
    /// The scene's crack frame, when it has one.
    pub frame: Option<CrackFrame>,
}

/// A hook called at regular samples (e.g. the crack metrics); it may stop the run.
pub trait Observer {
    /// Steps (dynamic) or increments (quasi-static) between samples, given Δt; 0 = never.
    fn interval(&self, dt: f64) -> u64;
    /// Returns `Some(reason)` to stop the run (e.g. the crack reached a boundary).
    fn observe(&mut self, sample: &Sample) -> Option<String>;
}

/// One run of one scene.
pub struct RunRequest<'a> {
    pub scene: SceneKind,
    pub params: &'a Params,
    pub seed: HeterogeneitySeed,
    pub snapshots: Vec<SnapshotAt>,
    /// Wall-clock limit: past it the run stops with `timeout`.
    pub deadline: Option<Instant>,
    pub observer: Option<&'a mut dyn Observer>,
}

/// Validation scenes compare one measured quantity with its analytic value.
#[derive(Debug, Clone, PartialEq)]
pub struct Validation {
    pub quantity: &'static str,
    pub measured: f64,
    pub expected: f64,
    /// measured/expected − 1.
    pub error: f64,
}

/// Where a run's wall time went (issue 8): building the system, time stepping or relaxation
/// (forces, integration, bond breaking), crack sampling (damage fields and metrics) and
/// snapshots. `wall_s` of the outcome is their sum less `setup_s`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Profile {
    pub setup_s: f64,
    pub solver_s: f64,
    pub sampling_s: f64,
    pub snapshot_s: f64,
}

/// Everything a run produced.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    pub status: Status,
    pub message: Option<String>,
    /// Why the run ended when it ended early but fine (crack at a boundary, force drop, ...).
    pub stop_reason: String,
    /// Steps (dynamic) or ADR iterations (quasi-static).
    pub steps: u64,
    /// Load increments (quasi-static).
    pub increments: u64,
    pub time: f64,
    pub dt: f64,
    pub dt_critical: f64,
    /// Δx/c_L.
    pub dt_wave: f64,
    pub wall_s: f64,
    pub profile: Profile,
    pub points: usize,
    pub bonds: u64,
    pub threads: usize,
    pub bond_updates_per_s: f64,
    /// Energies in J (per-thickness values × thickness).
    pub energies: Energies,
    pub energy_error: f64,
    pub initial_damage: f64,
    pub final_damage: Option<DamageField>,
    /// Quasi-static: (load-point displacement m, force N) per increment.
    pub curve: Vec<(f64, f64)>,
    pub peak_load: Option<f64>,
    pub displacement_at_peak: Option<f64>,
    pub validation: Option<Validation>,
    /// Largest |u| over the points at the end, m (over the finite values).
    pub max_displacement: f64,
    /// Whether any displacement, velocity or energy was NaN or infinite at the end.
    pub non_finite: bool,
    pub snapshots: Vec<Snapshot>,
    /// Damage-field evaluations the run made (snapshots and samples): 0 when none requested.
    pub damage_evaluations: u64,
    /// Whether ADR state was allocated (quasi-static scenes only).
    pub used_relaxation: bool,
    /// Whether the time integration carried damping terms.
    pub damped: bool,
    pub thickness: f64,
    pub frame: Option<CrackFrame>,
    /// Lattice geometry, for figures: nx, ny, Δx, centre of cell (0, 0).
    pub nx: usize,
    pub ny: usize,
    pub dx: f64,
    pub x0: f64,
    pub y0: f64,
    pub material: Material,
}

/// Errors before a run can start (bad parameters): reported as `failed` by the study layer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SetupError {
    #[error("{0}")]
    Param(#[from] ParamError),
    #[error("{0}")]
    Model(#[from] crate::model::ModelError),
}

pub fn run(req: RunRequest) -> Result<RunOutcome, SetupError> {
    match req.scene {
        SceneKind::NotchedPlate => crate::scene::plate::run(req),
        SceneKind::ThreePointBending => crate::scene::beam::run(req),
        SceneKind::TensionPlate => crate::scene::validation::run_tension(req),
        SceneKind::Wave => crate::scene::validation::run_wave(req),
    }
}

/// Parameters every scene turns into the same things.
pub(crate) mod setup {
    use super::*;
    use crate::model::{CriticalStretch, Kernel, Lattice, PlaneMode};

    pub fn material(p: &Params) -> Result<Material, SetupError> {
        let m = Material {
            density: p.f64("material.density"),
            youngs_modulus: p.f64("material.youngs_modulus"),
            fracture_energy: p.f64("material.fracture_energy"),
            poisson_ratio: p.f64("material.poisson_ratio"),
            kernel: Kernel::parse(p.text("material.kernel")).unwrap_or(Kernel::Quadratic),
            plane: if p.text("material.plane") == "strain" {
                PlaneMode::Strain
            } else {
                PlaneMode::Stress
            },
            critical_stretch: if p.text("material.critical_stretch") == "paper-eq14" {
                CriticalStretch::PaperEq14
            } else {
                CriticalStretch::Consistent
            },
        };
        m.validate()?;
        Ok(m)
    }

    /// Effective Δx.
    pub fn spacing(p: &Params) -> f64 {
        p.f64("scene.spacing") / p.f64("scene.resolution")
    }

    /// Number of cells along an extent; the extent must hold at least `min` cells.
    pub fn cells(p: &Params, key: &str, dx: f64, min: usize) -> Result<usize, SetupError> {
        let n = (p.f64(key) / dx).round();
        if n < min as f64 || n > 1e6 {
            return Err(ParamError::new(
                key,
                format!(
                    "{} m at Δx = {dx:e} m gives {n} points; need {min} to 1e6",
                    p.f64(key)
                ),
            )
            .into());
        }
        Ok(n as usize)
    }

    pub fn lattice(p: &Params, nx: usize, ny: usize, dx: f64) -> Result<Lattice, SetupError> {
        let m = p.f64("scene.horizon_factor");
        Ok(Lattice::new(nx, ny, dx, m.floor() as usize)?)
    }

    /// Sets Δt from solver.dt or solver.dt_factor (SPEC §1.7).
    pub fn time_step(sys: &mut PdSystem, p: &Params) -> Result<(), SetupError> {
        let allow = p.bool("solver.allow_unstable_dt");
        let dt = match p.opt_f64("solver.dt") {
            Some(dt) => dt,
            None => {
                let f = p.f64("solver.dt_factor");
                if f > 1.0 && !allow {
                    return Err(ParamError::new(
                        "solver.dt_factor",
                        format!(
                            "{f} puts Δt = {:.4e} s above the critical Δt_c = {:.4e} s \
                             (set solver.allow_unstable_dt = true to run it anyway)",
                            f * sys.critical_time_step(),
                            sys.critical_time_step()
                        ),
                    )
                    .into());
                }
                f * sys.critical_time_step()
            }
        };
        sys.set_time_step(dt, allow)?;
        Ok(())
    }

    /// A traction σ pulling the top and bottom edges outward, as the body force σ/(rows·Δx)
    /// on the `rows` outermost rows at each end (SPEC §2), so the force per unit length of edge
    /// is σ.
    pub fn edge_traction(
        nx: usize,
        ny: usize,
        rows: usize,
        sigma: f64,
        dx: f64,
    ) -> Vec<crate::solver::BodyLoad> {
        let b = sigma / (rows as f64 * dx);
        let mut loads = Vec::with_capacity(2 * rows * nx);
        for j in 0..rows {
            for i in 0..nx {
                loads.push(crate::solver::BodyLoad {
                    i,
                    j,
                    bx: 0.0,
                    by: -b,
                });
                loads.push(crate::solver::BodyLoad {
                    i,
                    j: ny - 1 - j,
                    bx: 0.0,
                    by: b,
                });
            }
        }
        loads
    }

    pub fn thickness(p: &Params, dx: f64) -> f64 {
        p.opt_f64("scene.thickness").unwrap_or(dx)
    }
}

/// The dynamic driver shared by the plate and the wave scenes: steps to the absolute simulated
/// time `end_time`, serving
/// snapshots and the observer, stopping early on instability, a stop request or the deadline.
pub(crate) struct Dynamic {
    pub status: Status,
    pub message: Option<String>,
    pub stop_reason: String,
    pub snapshots: Vec<Snapshot>,
    pub damage_evaluations: u64,
    pub wall_s: f64,
    pub profile: Profile,
}

pub(crate) fn drive_dynamic(
    sys: &mut PdSystem,
    frame: Option<CrackFrame>,
    end_time: f64,
    snapshots: &[SnapshotAt],
    deadline: Option<Instant>,
    mut observer: Option<&mut dyn Observer>,
) -> Dynamic {
    let start = Instant::now();
    let dt = sys.time_step();
    let total = (end_time / dt).ceil() as u64;
    let first = sys.steps() + 1;
    let interval = observer.as_ref().map_or(0, |o| o.interval(dt));
    let mut pending = Pending::new(snapshots);
    let mut out = Dynamic {
        status: Status::Ok,
        message: None,
        stop_reason: "end time".to_string(),
        snapshots: Vec::new(),
        damage_evaluations: 0,
        wall_s: 0.0,
        profile: Profile::default(),
    };
    if first == 1 && pending.due(0, 0.0) {
        let t = Instant::now();
        out.snapshots.push(Snapshot::take(sys, 0, 0.0));
        out.profile.snapshot_s += t.elapsed().as_secs_f64();
        out.damage_evaluations += 1;
    }
    for n in first..=total {
        let t0 = Instant::now();
        let stepped = sys.step();
        out.profile.solver_s += t0.elapsed().as_secs_f64();
        if let Err(e) = stepped {
            out.status = Status::Unstable;
            out.message = Some(e.to_string());
            out.stop_reason = "unstable".into();
            break;
        }
        let t = sys.time();
        if !pending.is_empty() && pending.due(n, t) {
            let t0 = Instant::now();
            out.snapshots.push(Snapshot::take(sys, n, t));
            out.profile.snapshot_s += t0.elapsed().as_secs_f64();
            out.damage_evaluations += 1;
        }
        if interval > 0
            && n.is_multiple_of(interval)
            && let Some(o) = observer.as_deref_mut()
        {
            out.damage_evaluations += 1;
            let s = Sample {
                step: n,
                time: t,
                system: sys,
                load_point: None,
                frame,
            };
            let t0 = Instant::now();
            let stop = o.observe(&s);
            out.profile.sampling_s += t0.elapsed().as_secs_f64();
            if let Some(reason) = stop {
                out.stop_reason = reason;
                break;
            }
        }
        if n % 64 == 0 && deadline.is_some_and(|d| Instant::now() >= d) {
            out.status = Status::Timeout;
            out.message = Some(format!("wall-time limit reached at step {n} of {total}"));
            out.stop_reason = "timeout".into();
            break;
        }
    }
    if pending.want_final && out.status != Status::Unstable {
        out.snapshots
            .push(Snapshot::take(sys, sys.steps(), sys.time()));
        out.damage_evaluations += 1;
    }
    out.wall_s = start.elapsed().as_secs_f64();
    out
}

/// The outcome fields every scene fills the same way.
pub(crate) fn outcome(
    sys: &PdSystem,
    frame: Option<CrackFrame>,
    thickness: f64,
    initial_damage: f64,
    wall_s: f64,
) -> RunOutcome {
    let e = sys.energies();
    let t = thickness;
    let energies = Energies {
        kinetic: e.kinetic * t,
        elastic: e.elastic * t,
        external_work: e.external_work * t,
        dissipated: e.dissipated * t,
    };
    let steps = sys.steps();
    let bonds = sys.directed_bonds();
    let finite = |x: f64| if x.is_finite() { x } else { f64::NAN };
    let (mut max_displacement, mut non_finite) = (0.0f64, false);
    for p in 0..sys.ux.len() {
        let u = sys.ux[p].hypot(sys.uy[p]);
        if u.is_finite() {
            max_displacement = max_displacement.max(u);
        } else {
            non_finite = true;
        }
        non_finite |= !(sys.vx[p].is_finite() && sys.vy[p].is_finite());
    }
    non_finite |= ![e.kinetic, e.elastic, e.external_work, e.dissipated]
        .iter()
        .all(|v| v.is_finite());
    RunOutcome {
        status: Status::Ok,
        message: None,
        stop_reason: String::new(),
        steps,
        increments: 0,
        time: sys.time(),
        dt: sys.time_step(),
        dt_critical: sys.critical_time_step(),
        dt_wave: sys.wave_transit_step(),
        wall_s,
        profile: Profile::default(),
        points: sys.point_count(),
        bonds,
        threads: rayon::current_num_threads(),
        bond_updates_per_s: if wall_s > 0.0 {
            bonds as f64 * steps as f64 / wall_s
        } else {
            0.0
        },
        energy_error: finite(e.balance_error(sys.start_energy())),
        energies,
        initial_damage,
        final_damage: None,
        curve: Vec::new(),
        peak_load: None,
        displacement_at_peak: None,
        validation: None,
        max_displacement,
        non_finite,
        snapshots: Vec::new(),
        damage_evaluations: 0,
        used_relaxation: false,
        damped: sys.damping() > 0.0,
        thickness,
        frame,
        nx: sys.lattice.nx,
        ny: sys.lattice.ny,
        dx: sys.lattice.dx,
        x0: sys.lattice.x0,
        y0: sys.lattice.y0,
        material: sys.material.clone(),
    }
}

/// A run's size before running it, for `pdstudy run --dry-run`.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    pub points: usize,
    pub bonds: u64,
    pub dt: f64,
    /// Steps (dynamic) or a rough count of ADR iterations (quasi-static).
    pub steps: u64,
    pub unit: &'static str,
}

/// Builds the scene's system (without running it) to size the run.
pub fn estimate(kind: SceneKind, params: &Params) -> Result<Estimate, SetupError> {
    let seed = HeterogeneitySeed {
        base_seed: 0,
        seed_index: 0,
    };
    let req = RunRequest {
        scene: kind,
        params,
        seed,
        snapshots: Vec::new(),
        deadline: None,
        observer: None,
    };
    let (sys, steps, unit) = match kind {
        SceneKind::NotchedPlate => {
            let (sys, _) = crate::scene::plate::build(&req)?;
            let n = (params.f64("loading.end_time") / sys.time_step()).ceil() as u64;
            (sys, n, "steps")
        }
        SceneKind::ThreePointBending => {
            let b = crate::scene::beam::build(&req)?;
            // Measured at the paper's resolution (results/paper-beam): the force falls below a
            // quarter of its peak after 98–112 increments of 2 µm, at 400–480 ADR iterations per
            // increment with the elastic extrapolation (solver::adr). Increments scale with
            // 2 µm / displacement_increment; the stop comes at about 0.22 mm.
            let inc_all = (params.f64("loading.max_displacement")
                / params.f64("loading.displacement_increment"))
            .ceil() as u64;
            let inc =
                inc_all.min((0.22e-3 / params.f64("loading.displacement_increment")).ceil() as u64);
            (
                b.system,
                inc.max(1) * 450,
                "ADR iterations (rough: measured on the paper's beam; the run stops when the force drops)",
            )
        }
        SceneKind::TensionPlate | SceneKind::Wave => {
            return Ok(Estimate {
                points: 0,
                bonds: 0,
                dt: 0.0,
                steps: 0,
                unit: "(validation scene: not estimated)",
            });
        }
    };
    Ok(Estimate {
        points: sys.point_count(),
        bonds: sys.directed_bonds(),
        dt: sys.time_step(),
        steps,
        unit,
    })
}
