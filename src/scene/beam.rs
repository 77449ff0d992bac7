//! `three-point-bending` (paper §4.1, Fig 8, Table 1): a beam L × H on two supports `span`
//! apart, a notch slot of `notch_width` × `notch_length` at mid-span bottom made by deleting
//! points, loaded quasi-static by a prescribed downward displacement of a patch at top centre.
//!
//! Boundary conditions: the load patch (top `patch_rows` rows, `patch_width` wide) gets
//! u_y = −d and u_x = 0 (a loading head that does not slide, which also removes the horizontal
//! rigid-body mode symmetrically); the support patches (bottom rows at x = L/2 ± span/2) get
//! u_y = 0 only (rollers). No-fail zones cover every point within δ of a patch (the paper's
//! remedy against failure at the loading points). Each increment of d is relaxed to
//! equilibrium by ADR (solver::adr); the force is the sum of the reactions on the load patch,
//! in N through `thickness`. The run stops when the force has fallen below
//! `stop_force_fraction` of the peak, at `max_displacement`, or when the crack has crossed the beam
//! (sampled at every increment, whatever metrics the caller wants).

use crate::model::{BondRules, HeterogeneitySeed};
use crate::scene::crack::{CrackFrame, CrackWatch, Mirror, NotchShape};
use crate::scene::outcome::outcome;
use crate::scene::params::{Kind, NON_NEGATIVE, POSITIVE, ParamSpec, Params, Value};
use crate::scene::snapshot::Pending;
use crate::scene::spec::{CRACK_THRESHOLD, FRACTION, common_defaults, f, spec, with_common};
use crate::scene::{
    Estimate, ParamError, Profile, RunOutcome, RunRequest, Scene, SetupError, Snapshot, SnapshotAt,
    Status, crack_threshold, setup,
};
use crate::solver::adr::{Prescribed, Relaxation};
use crate::solver::{PdSystem, SystemSpec};
use std::sync::OnceLock;
use std::time::Instant;

const OWN: &[ParamSpec] = &[
    CRACK_THRESHOLD,
    spec("scene.span", "m", "distance between the supports", POSITIVE),
    spec(
        "scene.notch_length",
        "m",
        "notch depth from the bottom at mid-span",
        NON_NEGATIVE,
    ),
    spec(
        "scene.notch_width",
        "m",
        "notch slot width (points removed)",
        NON_NEGATIVE,
    ),
    spec(
        "scene.patch_width",
        "m",
        "width of the load and support patches",
        POSITIVE,
    ),
    spec(
        "scene.patch_rows",
        "",
        "rows of points in the load and support patches",
        Kind::Int { min: 1, max: 100 },
    ),
    spec(
        "scene.no_fail",
        "",
        "no-fail zones within δ of the load and support patches",
        Kind::Bool,
    ),
    spec(
        "loading.displacement_increment",
        "m",
        "prescribed load-point displacement per increment",
        POSITIVE,
    ),
    spec(
        "loading.max_displacement",
        "m",
        "stop at this load-point displacement",
        POSITIVE,
    ),
    spec(
        "loading.stop_force_fraction",
        "",
        "stop once the force falls below this fraction of the peak",
        FRACTION,
    ),
    spec(
        "solver.adr_tolerance",
        "",
        "ADR residual ‖F_free‖ / ‖reactions‖ per increment",
        POSITIVE,
    ),
    spec(
        "solver.adr_max_iterations",
        "",
        "ADR iterations allowed per increment",
        Kind::Int {
            min: 1,
            max: 100_000_000,
        },
    ),
    spec(
        "solver.adr_extrapolate",
        "",
        "start an increment from the linear extrapolation of the last two equilibria while the force rises (up to the peak)",
        Kind::Bool,
    ),
];

/// The paper's three-point-bending beam (§4.1).
pub struct ThreePointBending;

impl Scene for ThreePointBending {
    fn name(&self) -> &'static str {
        "three-point-bending"
    }

    fn specs(&self) -> &'static [ParamSpec] {
        static SPECS: OnceLock<Vec<ParamSpec>> = OnceLock::new();
        SPECS.get_or_init(|| with_common(OWN))
    }

    /// Paper §4.1, Table 1.
    fn defaults(&self) -> Params {
        let mut d = common_defaults(2483.0, 7.2e9, 23.0);
        d.extend([
            f("scene.length", 0.6),
            f("scene.height", 0.1),
            f("scene.spacing", 1e-3),
            f("scene.span", 0.5),
            f("scene.notch_length", 0.04),
            f("scene.notch_width", 0.004),
            f("scene.patch_width", 0.007),
            ("scene.patch_rows", Value::Int(3)),
            ("scene.no_fail", Value::Bool(true)),
            f("metrics.crack_threshold", 0.4),
            f("loading.displacement_increment", 2e-6),
            f("loading.max_displacement", 1e-3),
            f("loading.stop_force_fraction", 0.25),
            f("solver.adr_tolerance", 1e-3),
            ("solver.adr_max_iterations", Value::Int(20_000)),
            ("solver.adr_extrapolate", Value::Bool(true)),
        ]);
        Params::new(self.specs(), &d)
    }

    fn has_crack(&self) -> bool {
        true
    }

    fn run(&self, req: RunRequest) -> Result<RunOutcome, SetupError> {
        load_to_fracture(req)
    }

    fn estimate(&self, params: &Params) -> Result<Estimate, SetupError> {
        let req = RunRequest {
            params,
            seed: HeterogeneitySeed {
                base_seed: 0,
                seed_index: 0,
            },
            snapshots: Vec::new(),
            deadline: None,
            observer: None,
        };
        let b = build(&req)?;
        // Measured at the paper's resolution (results/paper-beam): the force falls below a
        // quarter of its peak after 98–112 increments of 2 µm, at 400–480 ADR iterations per
        // increment with the elastic extrapolation (solver::adr). Increments scale with
        // 2 µm / displacement_increment; the stop comes at about 0.22 mm.
        let inc_all = (params.f64("loading.max_displacement")
            / params.f64("loading.displacement_increment"))
        .ceil() as u64;
        let inc =
            inc_all.min((0.22e-3 / params.f64("loading.displacement_increment")).ceil() as u64);
        Ok(Estimate {
            points: b.system.point_count(),
            bonds: b.system.directed_bonds(),
            dt: b.system.time_step(),
            steps: inc.max(1) * 450,
            unit: "ADR iterations (rough: measured on the paper's beam; the run stops when the force drops)",
        })
    }

    fn warnings(&self, p: &Params) -> Vec<String> {
        let mut w = Vec::new();
        let (m, dx) = (p.f64("scene.horizon_factor"), setup::spacing(p));
        let width = p.f64("scene.notch_width");
        if width > 0.0 && m * dx > width {
            w.push(format!(
                "the horizon δ = {:.3e} m is wider than the notch slot ({width:.3e} m): bonds \
                 span the slot and tie its faces together (weakly, through the kernel's tail)",
                m * dx
            ));
        }
        w
    }
}

/// The beam's system, crack frame and prescribed points.
pub struct Beam {
    /// The solver system, Δt set.
    pub system: PdSystem,
    /// Where the crack starts and how it is judged.
    pub frame: CrackFrame,
    /// The load patch (first) and the supports.
    pub fixed: Vec<Prescribed>,
    /// Number of leading entries of `fixed` that are the load patch.
    pub load_points: usize,
}

/// Builds the beam without running it.
pub fn build(req: &RunRequest) -> Result<Beam, SetupError> {
    let p = req.params;
    let dx = setup::spacing(p);
    let nx = setup::cells(p, "scene.length", dx, 8)?;
    let ny = setup::cells(p, "scene.height", dx, 8)?;
    let (l, h) = (nx as f64 * dx, ny as f64 * dx);
    let span = p.f64("scene.span");
    if span >= l {
        return Err(ParamError::new(
            "scene.span",
            format!("{span} m does not fit in the beam length {l} m"),
        )
        .into());
    }
    let (notch, width) = (p.f64("scene.notch_length"), p.f64("scene.notch_width"));
    if notch >= h {
        return Err(ParamError::new(
            "scene.notch_length",
            format!("{notch} m cuts through the beam height {h} m"),
        )
        .into());
    }
    let rows = p.int("scene.patch_rows") as usize;
    if 2 * rows >= ny {
        return Err(ParamError::new("scene.patch_rows", format!("{rows} rows do not fit")).into());
    }
    let half = 0.5 * p.f64("scene.patch_width");
    let mut lattice = setup::lattice(p, nx, ny, dx)?;
    // Cell centres strictly inside the slot (a 4 × 40 mm slot at 1 mm removes 160 points).
    let eps = 1e-9 * dx;
    lattice.delete_where(|x, y| (x - 0.5 * l).abs() < 0.5 * width - eps && y < notch - eps);
    let in_patch = |i: usize, cx: f64| {
        let (x, _) = lattice.position(i, 0);
        (x - cx).abs() <= half + eps
    };
    let mut fixed = Vec::new();
    for j in ny - rows..ny {
        for i in 0..nx {
            if in_patch(i, 0.5 * l) {
                fixed.push(Prescribed {
                    i,
                    j,
                    ux: Some(0.0),
                    uy: Some(0.0),
                });
            }
        }
    }
    let load_points = fixed.len();
    for cx in [0.5 * (l - span), 0.5 * (l + span)] {
        for j in 0..rows {
            for i in 0..nx {
                if in_patch(i, cx) {
                    fixed.push(Prescribed {
                        i,
                        j,
                        ux: None,
                        uy: Some(0.0),
                    });
                }
            }
        }
    }
    if load_points == 0 || fixed.len() == load_points {
        return Err(ParamError::new(
            "scene.patch_width",
            format!("{} m holds no lattice point at Δx = {dx:e} m", 2.0 * half),
        )
        .into());
    }
    let m = p.f64("scene.horizon_factor");
    let delta = m * dx;
    let mut no_fail = Vec::new();
    if p.bool("scene.no_fail") {
        no_fail = vec![false; lattice.cells()];
        let r = m.floor() as isize;
        for f in &fixed {
            for dj in -r..=r {
                for di in -r..=r {
                    let (i, j) = (f.i as isize + di, f.j as isize + dj);
                    if i < 0 || j < 0 || i >= nx as isize || j >= ny as isize {
                        continue;
                    }
                    if ((di * di + dj * dj) as f64).sqrt() * dx <= delta * (1.0 + 1e-12) {
                        no_fail[lattice.index(i as usize, j as usize)] = true;
                    }
                }
            }
        }
    }
    let mut system = PdSystem::new(SystemSpec {
        lattice,
        horizon_factor: m,
        material: setup::material(p)?,
        bonds: BondRules {
            heterogeneity: p.f64("heterogeneity"),
            seed: req.seed,
            no_fail,
            cuts: Vec::new(),
            model: setup::heterogeneity_model(p),
        },
        loads: Vec::new(),
        damping: 0.0,
    })?;
    setup::time_step(&mut system, p)?;
    let frame = CrackFrame {
        notch_tip: (0.5 * l, notch),
        notch_half_width: 0.5 * width,
        nominal: (0.0, 1.0),
        positive_side: (1.0, 0.0),
        mirror: Mirror::Vertical(0.5 * l),
        horizon: delta,
        // Below the load patch's no-fail zone (δ under the patch), one cell of margin.
        arrival: (
            f64::INFINITY,
            f64::NEG_INFINITY,
            h - rows as f64 * dx - delta - dx,
        ),
        // The ligament and its neighbourhood: a square of the beam's height about mid-span.
        view: (0.5 * l - 0.6 * h, 0.5 * l + 0.6 * h, 0.0, h),
        notch: NotchShape::Slot(0.5 * l - 0.5 * width, 0.5 * l + 0.5 * width, 0.0, notch),
    };
    Ok(Beam {
        system,
        frame,
        fixed,
        load_points,
    })
}

fn load_to_fracture(req: RunRequest) -> Result<RunOutcome, SetupError> {
    let p = req.params;
    let t_setup = Instant::now();
    let Beam {
        system: mut sys,
        frame,
        fixed,
        load_points,
    } = build(&req)?;
    for s in &req.snapshots {
        if let SnapshotAt::Time(_) = s {
            return Err(ParamError::new(
                "output.snapshots",
                "the quasi-static beam takes snapshots at load increments (numbers) or `final`, not at times",
            )
            .into());
        }
    }
    let mut profile = Profile {
        setup_s: t_setup.elapsed().as_secs_f64(),
        ..Default::default()
    };
    let start = Instant::now();
    let thickness = setup::thickness(p, sys.lattice.dx);
    let area = sys.lattice.dx * sys.lattice.dx;
    let initial_damage = sys.damage().mean_damage();
    let mut relax = Relaxation::new(&sys, &fixed);
    let step = p.f64("loading.displacement_increment");
    let max_d = p.f64("loading.max_displacement");
    let tol = p.f64("solver.adr_tolerance");
    let max_it = p.int("solver.adr_max_iterations") as u64;
    let extrapolate = p.bool("solver.adr_extrapolate");
    let stop_fraction = p.f64("loading.stop_force_fraction");
    let mut watch = CrackWatch::new(frame, crack_threshold(p), req.observer);
    let mut pending = Pending::new(&req.snapshots);
    let mut snapshots = Vec::new();
    let mut damage_evaluations = 0;
    let mut curve = Vec::new();
    let (mut peak, mut d_peak) = (0.0f64, 0.0);
    let mut status = Status::Ok;
    let mut message = None;
    let mut stop_reason = "maximum displacement".to_string();
    let mut unconverged = 0u64;
    let mut work = 0.0;
    let mut n = 0u64;
    while (n as f64 + 1.0) * step <= max_d * (1.0 + 1e-12) {
        n += 1;
        let d = n as f64 * step;
        if extrapolate {
            // While the force rises (SPEC §1.7 path before the peak); never after it.
            let rising = match curve.as_slice() {
                [.., (_, a), (_, b)] => b > a && d_peak == curve[curve.len() - 1].0,
                _ => true,
            };
            relax.predict(&mut sys, rising);
        }
        relax.prescribe(
            &mut sys,
            |k| (k < load_points).then_some(0.0),
            |k| Some(if k < load_points { -d } else { 0.0 }),
        );
        let t0 = Instant::now();
        let r = relax.relax(&mut sys, tol, max_it);
        profile.solver_s += t0.elapsed().as_secs_f64();
        if !r.residual.is_finite() {
            status = Status::Unstable;
            message = Some(format!("ADR residual not finite at increment {n}"));
            stop_reason = "unstable".into();
            break;
        }
        if !r.converged {
            unconverged += 1;
        }
        // Internal force on the load patch, upward: the machine's force, in N.
        let force = relax.force_y(&sys, |k| k < load_points) * area * thickness;
        let prev = curve.last().copied().unwrap_or((0.0, 0.0));
        work += 0.5 * (force + prev.1) * (d - prev.0);
        curve.push((d, force));
        if force > peak {
            peak = force;
            d_peak = d;
        }
        if pending.due(n, 0.0) {
            let t0 = Instant::now();
            snapshots.push(Snapshot::take(&sys, n, 0.0));
            profile.snapshot_s += t0.elapsed().as_secs_f64();
            damage_evaluations += 1;
        }
        damage_evaluations += 1;
        let t0 = Instant::now();
        let arrived = watch.sample(&sys, n, 0.0, Some((d, force)));
        profile.sampling_s += t0.elapsed().as_secs_f64();
        if arrived {
            stop_reason = "crack reached the boundary".to_string();
            break;
        }
        if peak > 0.0 && force < stop_fraction * peak && d > d_peak {
            stop_reason = format!("force below {stop_fraction} × peak");
            break;
        }
        if req.deadline.is_some_and(|t| Instant::now() >= t) {
            status = Status::Timeout;
            message = Some(format!("wall-time limit reached at increment {n}"));
            stop_reason = "timeout".into();
            break;
        }
    }
    if unconverged > 0 && message.is_none() {
        message = Some(format!(
            "{unconverged} of {n} increments did not reach the ADR tolerance {tol:e} in {max_it} iterations"
        ));
    }
    if pending.want_final {
        let t0 = Instant::now();
        snapshots.push(Snapshot::take(&sys, n, 0.0));
        profile.snapshot_s += t0.elapsed().as_secs_f64();
        damage_evaluations += 1;
    }
    let wall_s = start.elapsed().as_secs_f64();
    let mut out = outcome(&sys, Some(frame), thickness, initial_damage, wall_s);
    // Quasi-static: the work is ∫F dd of the curve; K is fictitious and not part of the balance.
    out.energies.external_work = work;
    out.energies.kinetic = 0.0;
    let held = out.energies.elastic + out.energies.dissipated;
    out.energy_error = if work > 0.0 {
        (work - held).abs() / work
    } else {
        0.0
    };
    out.steps = relax.iterations;
    out.increments = n;
    out.time = 0.0;
    out.bond_updates_per_s = if wall_s > 0.0 {
        out.bonds as f64 * relax.iterations as f64 / wall_s
    } else {
        0.0
    };
    out.status = status;
    out.message = message;
    out.stop_reason = stop_reason;
    out.curve = curve;
    out.peak_load = (peak > 0.0).then_some(peak);
    out.displacement_at_peak = (peak > 0.0).then_some(d_peak);
    out.snapshots = snapshots;
    out.damage_evaluations = damage_evaluations;
    out.used_relaxation = true;
    out.profile = profile;
    out.crack = Some(watch.measure(&sys));
    out.final_damage = Some(sys.damage());
    Ok(out)
}
