//! `three-point-bending` (paper §4.1, Fig 8, Table 1): a beam L × H on two supports `span`
//! apart, a notch slot of `notch_width` × `notch_length` at mid-span bottom made by deleting
//! points (the bonds that still cross it cut, `scene.cut_slot_bonds`), loaded by a prescribed
//! downward displacement of a patch at top centre.
//!
//! Boundary conditions: the load patch (top `patch_rows` rows, `patch_width` wide) gets
//! u_y = −d and u_x = 0 (a loading head that does not slide, which also removes the horizontal
//! rigid-body mode symmetrically); the support patches (bottom rows at x = L/2 ± span/2) get
//! u_y = 0 only (rollers). No-fail zones cover every point within δ of a patch (the paper's
//! remedy against failure at the loading points). The force is the reaction on the load patch,
//! in N through `thickness`.
//!
//! Drivers (`solver.method`): `newton` (the default) brings each increment of d to equilibrium
//! and breaks bonds only between equilibria (solver::quasi_static), following an unstable crack
//! jump at fixed displacement and recording it; `adr` does the same with adaptive dynamic
//! relaxation, for comparison; `explicit` moves the patch at `loading.velocity` in velocity
//! Verlet (solver::explicit), the paper's Δt-labelled figures' way. The crack is sampled at
//! every increment (or every `solver.sample_every` steps), whatever metrics the caller wants,
//! and the run ends when it reaches the region under the load patch (the stop rule), at
//! `max_displacement`, or when the force falls below `stop_force_fraction` of the peak.

use crate::model::{BondRules, HeterogeneitySeed, Segment};
use crate::scene::crack::{CrackFrame, CrackWatch, Mirror, NotchShape};
use crate::scene::outcome::outcome;
use crate::scene::params::{Kind, NON_NEGATIVE, POSITIVE, ParamSpec, Params, Value};
use crate::scene::spec::{CRACK_THRESHOLD, FRACTION, common_defaults, f, spec, with_common};
use crate::scene::{
    Estimate, ParamError, Profile, RunOutcome, RunRequest, Scene, SetupError, SnapshotAt,
    crack_threshold, setup,
};
use crate::solver::adr::Prescribed;
use crate::solver::quasi_static::{Control, QuasiStatic};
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
        "scene.cut_slot_bonds",
        "",
        "cut the bonds that cross the notch slot (δ spans the 4 mm slot; Peridigm and PeriLab filter them out too)",
        Kind::Bool,
    ),
    spec(
        "solver.method",
        "",
        "newton: each increment to equilibrium by Newton with CG on the bond stiffness, bonds broken between equilibria (the default); adr: adaptive dynamic relaxation, for comparison; explicit: the load patch moved at loading.velocity in velocity Verlet",
        Kind::Choice(&["newton", "adr", "explicit"]),
    ),
    spec(
        "solver.tolerance",
        "",
        "newton: ‖r_free‖₁ of an equilibrium ≤ tolerance × |load-patch force| (so the force carries at most this relative error)",
        POSITIVE,
    ),
    spec(
        "solver.max_iterations",
        "",
        "newton: CG iterations allowed per equilibrium",
        Kind::Int {
            min: 1,
            max: 100_000_000,
        },
    ),
    spec(
        "solver.coarse_spacing",
        "",
        "newton: cells between the coarse-correction nodes of the preconditioner",
        Kind::Int { min: 2, max: 64 },
    ),
    spec(
        "solver.recycled",
        "",
        "newton: earlier corrections reused to start each solve (0: none, the default; they can re-inject the swing of loose fragments on heterogeneous lattices)",
        Kind::Int { min: 0, max: 64 },
    ),
    spec(
        "loading.velocity",
        "m/s",
        "explicit: the load patch's speed",
        POSITIVE,
    ),
    spec(
        "solver.damping",
        "kg/(m³·s)",
        "explicit: damping C of eq 19 (0: undamped)",
        NON_NEGATIVE,
    ),
    spec(
        "solver.sample_every",
        "",
        "explicit: steps between crack samples and force records",
        Kind::Int {
            min: 1,
            max: 1_000_000,
        },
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
            // To complete fracture: the crack reaches the load region at about 1.03 mm of
            // load-point displacement (Δx = 2 mm, newton); after the peak the force falls to
            // ~16 % and rises again as the halves arch, so no force-drop stop by default.
            f("loading.max_displacement", 2e-3),
            f("loading.stop_force_fraction", 0.0),
            ("scene.cut_slot_bonds", Value::Bool(true)),
            ("solver.method", Value::Text("newton".into())),
            f("solver.tolerance", 1e-3),
            ("solver.max_iterations", Value::Int(20_000)),
            ("solver.coarse_spacing", Value::Int(3)),
            ("solver.recycled", Value::Int(0)),
            f("loading.velocity", 3e-3),
            f("solver.damping", 0.0),
            ("solver.sample_every", Value::Int(200)),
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
        let mut b = build(&req)?;
        // Measured on the paper beam (issue 15; median runs of studies/paper-beam.toml and
        // paper-beam-2mm.toml): the crack reaches the load region after 1.03 mm of load-point
        // displacement at Δx = 1 mm, m = 6 (34 Newton force evaluations per increment,
        // 17 387 over 513 increments), and after 0.75 mm at Δx = 2 mm, m = 3 (24 per
        // increment, 9 018 over 375); the finer calibration serves Δx below 1.5 mm. ADR: about
        // 450 iterations per increment up to the peak; the explicit ramp: its time steps.
        let fine = setup::spacing(params) < 1.5e-3;
        let (travel, per_increment) = if fine { (1.03e-3, 34) } else { (0.75e-3, 24) };
        let travel = params.f64("loading.max_displacement").min(travel);
        let step = params.f64("loading.displacement_increment");
        let inc = ((travel / step).ceil() as u64).max(1);
        let sys = &mut b.system;
        let (steps, unit, each) = match params.text("solver.method") {
            "adr" | "explicit" => {
                let (steps, unit) = if params.text("solver.method") == "adr" {
                    (inc * 450, "ADR iterations (rough: measured on the paper's beam)")
                } else {
                    let t = travel / params.f64("loading.velocity") / sys.time_step();
                    (t.ceil() as u64, "time steps")
                };
                // An ADR iteration and an explicit step are a force pass and a sweep of the
                // point arrays, as a Verlet step is.
                let each = setup::time_one_thread(3, || {
                    let _ = sys.step();
                });
                (steps, unit, each)
            }
            _ => {
                // A Newton force evaluation is a residual pass or a stiffness product with its
                // share of the preconditioner: timed as the first increment of the driver from
                // rest, over its evaluations.
                let thickness = setup::thickness(params, sys.lattice.dx);
                let (fixed, loads) = (b.fixed.clone(), b.load_points);
                let probe = drive::settings(params, thickness);
                let schedule = crate::solver::quasi_static::Schedule {
                    step,
                    max_displacement: step,
                    stop_force_fraction: 0.0,
                    direction: (0.0, -1.0),
                };
                let mut evaluations = 0;
                let t = setup::time_one_thread(0, || {
                    if let Ok(qs) = QuasiStatic::new(sys, &fixed, loads, probe.clone())
                        && let Ok(run) = qs.run(sys, &schedule, |_, _| Control::Continue)
                    {
                        evaluations = run.force_evaluations;
                    }
                });
                // A first increment that failed to set up or converge times nothing: no
                // estimate of the time rather than a time per evaluation of nothing.
                let each = if evaluations > 0 {
                    t / evaluations as f64
                } else {
                    f64::NAN
                };
                let n = inc * per_increment;
                (n, "force evaluations (measured: 24–34 per increment)", each)
            }
        };
        Ok(Estimate {
            points: sys.point_count(),
            bonds: sys.directed_bonds(),
            dt: sys.time_step(),
            steps,
            unit,
            seconds: each.is_finite().then_some(each * steps as f64),
        })
    }

    fn warnings(&self, p: &Params) -> Vec<String> {
        let mut w = Vec::new();
        let (m, dx) = (p.f64("scene.horizon_factor"), setup::spacing(p));
        let width = p.f64("scene.notch_width");
        if width > 0.0 && m * dx > width && !p.bool("scene.cut_slot_bonds") {
            w.push(format!(
                "the horizon δ = {:.3e} m is wider than the notch slot ({width:.3e} m): bonds \
                 span the slot and tie its faces together (scene.cut_slot_bonds = true cuts them)",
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
    // δ spans the slot: its bonds would tie the faces together; cut every bond crossing the
    // slot's axis from the bottom edge to the notch tip (the slot's points are deleted anyway).
    let cuts = if p.bool("scene.cut_slot_bonds") && notch > 0.0 {
        vec![Segment {
            a: (0.5 * l, -dx),
            b: (0.5 * l, notch),
        }]
    } else {
        Vec::new()
    };
    let damping = if p.text("solver.method") == "explicit" {
        p.f64("solver.damping")
    } else {
        0.0
    };
    let mut system = PdSystem::new(SystemSpec {
        lattice,
        horizon_factor: m,
        material: setup::material(p)?,
        bonds: BondRules {
            heterogeneity: p.f64("heterogeneity"),
            seed: req.seed,
            no_fail,
            cuts,
            model: setup::heterogeneity_model(p),
        },
        loads: Vec::new(),
        damping,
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

mod drive;

use drive::{drive_explicit, drive_quasi_static};

fn load_to_fracture(req: RunRequest) -> Result<RunOutcome, SetupError> {
    let p = req.params;
    let t_setup = Instant::now();
    let Beam {
        system: mut sys,
        frame,
        fixed,
        load_points,
    } = build(&req)?;
    let explicit = p.text("solver.method") == "explicit";
    for s in &req.snapshots {
        if let (SnapshotAt::Time(_), false) = (s, explicit) {
            return Err(ParamError::new(
                "output.snapshots",
                "the quasi-static beam takes snapshots at load increments (numbers) or `final`, not at times",
            )
            .into());
        }
    }
    let setup_s = t_setup.elapsed().as_secs_f64();
    let start = Instant::now();
    let thickness = setup::thickness(p, sys.lattice.dx);
    let initial_damage = sys.damage().mean_damage();
    let mut watch = CrackWatch::new(frame, crack_threshold(p), req.observer);
    let d = if explicit {
        drive_explicit(&mut sys, &fixed, load_points, p, thickness, &req.snapshots, req.deadline, &mut watch)?
    } else {
        drive_quasi_static(&mut sys, &fixed, load_points, p, thickness, &req.snapshots, req.deadline, &mut watch)?
    };
    let wall_s = start.elapsed().as_secs_f64();
    let mut out = outcome(&sys, Some(frame), thickness, initial_damage, wall_s);
    if let Some((w, u, dis, damped)) = d.energies {
        out.energies.external_work = w;
        out.energies.elastic = u;
        out.energies.dissipated = dis;
        out.energies.kinetic = if explicit { out.energies.kinetic } else { 0.0 };
        out.damped_energy = Some(damped);
    }
    out.energy_error = d.energy_error.unwrap_or(f64::NAN);
    out.steps = d.steps;
    out.increments = d.increments;
    out.time = d.time;
    out.bond_updates_per_s = if wall_s > 0.0 {
        out.bonds as f64 * d.steps as f64 / wall_s
    } else {
        0.0
    };
    out.status = d.status;
    out.message = d.message;
    out.stop_reason = d.stop_reason;
    let peak = d.peak;
    out.peak_load = peak.map(|p| p.1).filter(|f| *f > 0.0);
    out.displacement_at_peak = peak.filter(|p| p.1 > 0.0).map(|p| p.0);
    out.curve = d.curve;
    out.snapshots = d.snapshots;
    out.damage_evaluations = d.damage_evaluations;
    out.used_relaxation = d.used_relaxation;
    out.profile = Profile {
        setup_s,
        solver_s: (wall_s - d.sampling_s - d.snapshot_s).max(0.0),
        sampling_s: d.sampling_s,
        snapshot_s: d.snapshot_s,
    };
    out.crack = Some(watch.measure(&sys));
    out.final_damage = Some(sys.damage());
    Ok(out)
}

