//! Lattice-size scaling (issue 15): the force pass and the quasi-static driver on beams of the
//! paper's proportions (6 : 1, span 5/6 of the length, notch 0.4 H, m = 6) from 10⁴ to 10⁷
//! points. Per size: force pass and stiffness product (ns per point, 1 and all threads), bytes
//! per directed bond (bond state and all solver arrays), and the driver's first increment from
//! rest (force evaluations, ns per point and evaluation). `cargo bench --bench scaling`
//! (`-- --min 1e5 --max 1e6` for part of the range). Timings are wall clock on a shared machine: best of a few
//! repetitions.
//!
//! `cargo bench --bench scaling -- --beam 2e-3 [--tol 1e-3] [--adr] [--cut-slot] [--step 2e-6]
//! [--to 2e-3] [--curve FILE]`
//! instead runs the paper beam at that spacing to complete fracture (the scene's stop: the crack reaches the
//! region under the load patch) with the quasi-static driver (or today's ADR at that
//! tolerance) and prints its cost row (increments, force evaluations, peak, wall time), and the
//! force–displacement curve to FILE. `-- --beam 2e-3 --explicit 3e-3 [--to 2e-4]` runs the
//! explicit ramp at that load-point speed (m/s) instead.

use pdstudy::measure::CrackObserver;
use pdstudy::model::{BondRules, HeterogeneitySeed, Segment};
use pdstudy::scene::beam::build;
use pdstudy::scene::{Observer, RunRequest, Sample, SceneKind};
use pdstudy::solver::explicit::Ramp;
use pdstudy::solver::quasi_static::{
    Control, Event, Method, QuasiStatic, Schedule, Settings, Stiffness,
};
use pdstudy::solver::{PdSystem, SystemSpec};
use std::time::Instant;

fn beam(points: f64) -> pdstudy::scene::beam::Beam {
    // nx·ny = points with nx = 6 ny; H = 0.1 m, so Δx = 0.1/ny.
    let ny = (points / 6.0).sqrt().round();
    beam_at(0.1 / ny)
}

fn beam_at(dx: f64) -> pdstudy::scene::beam::Beam {
    let mut p = SceneKind::ThreePointBending.defaults();
    p.set_text("scene.spacing", &format!("{dx:e}")).unwrap();
    build(&RunRequest {
        scene: SceneKind::ThreePointBending,
        params: &p,
        seed: HeterogeneitySeed {
            base_seed: 1,
            seed_index: 0,
        },
        snapshots: vec![],
        deadline: None,
        observer: None,
    })
    .unwrap()
}

fn best(rounds: usize, mut f: impl FnMut()) -> f64 {
    (0..rounds)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn arg<T: std::str::FromStr>(args: &[String], name: &str) -> Option<T> {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|s| s.parse().ok())
}

/// The beam rebuilt with the bonds across the notch slot cut (a segment on the slot's axis from
/// the bottom edge to the notch tip, `BondRules::cuts`), the no-fail zones as the scene makes
/// them (every point within δ of a prescribed point).
fn cut_slot(b: &mut pdstudy::scene::beam::Beam, notch: f64) {
    let sys = &b.system;
    let l = sys.lattice.clone();
    let (dx, m) = (l.dx, sys.horizon.factor);
    let delta = m * dx;
    let mut no_fail = vec![false; l.cells()];
    let r = m.floor() as isize;
    for f in &b.fixed {
        for dj in -r..=r {
            for di in -r..=r {
                let (i, j) = (f.i as isize + di, f.j as isize + dj);
                if i < 0 || j < 0 || i >= l.nx as isize || j >= l.ny as isize {
                    continue;
                }
                if ((di * di + dj * dj) as f64).sqrt() * dx <= delta * (1.0 + 1e-12) {
                    no_fail[l.index(i as usize, j as usize)] = true;
                }
            }
        }
    }
    let x = 0.5 * l.nx as f64 * dx;
    b.system = PdSystem::new(SystemSpec {
        lattice: l,
        horizon_factor: m,
        material: sys.material.clone(),
        bonds: BondRules {
            heterogeneity: 0.0,
            seed: HeterogeneitySeed {
                base_seed: 1,
                seed_index: 0,
            },
            no_fail,
            cuts: vec![Segment {
                a: (x, 0.0),
                b: (x, notch),
            }],
        },
        loads: Vec::new(),
        damping: 0.0,
    })
    .unwrap();
}

/// The paper beam to complete fracture: one cost row.
fn beam_run(args: &[String], dx: f64) {
    let tol: f64 = arg(args, "--tol").unwrap_or(1e-3);
    let mut b = beam_at(dx);
    if args.iter().any(|a| a == "--cut-slot") {
        cut_slot(&mut b, 0.04);
    }
    let mut settings = Settings::new(dx);
    settings.tolerance = tol;
    let name = if args.iter().any(|a| a == "--adr") {
        settings.method = Method::Adr {
            tolerance: tol,
            max_iterations: 20_000,
            extrapolate: true,
        };
        "adr"
    } else {
        "newton"
    };
    let qs = QuasiStatic::new(&b.system, &b.fixed, b.load_points, settings).unwrap();
    let sched = Schedule {
        step: arg(args, "--step").unwrap_or(2e-6),
        max_displacement: arg(args, "--to").unwrap_or(2e-3),
        stop_force_fraction: 0.0,
        direction: (0.0, -1.0),
    };
    let mut crack = CrackObserver::new(0.4, 0.0);
    let frame = b.frame;
    let t = Instant::now();
    let run = qs
        .run(&mut b.system, &sched, |sys, inc| {
            let s = Sample {
                step: inc.index,
                time: 0.0,
                system: sys,
                load_point: Some((inc.displacement, inc.force)),
                frame: Some(frame),
            };
            match crack.observe(&s) {
                Some(r) => Control::Stop(r),
                None => Control::Continue,
            }
        })
        .unwrap();
    let wall = t.elapsed().as_secs_f64();
    let (peak, d_peak) = run.peak.unwrap_or((0.0, 0.0));
    let last = run.increments.last();
    let unstable = run
        .increments
        .iter()
        .filter(|i| {
            i.events
                .iter()
                .any(|e| matches!(e, Event::UnstableGrowth { .. }))
        })
        .count();
    let cuts = run
        .increments
        .iter()
        .flat_map(|i| &i.events)
        .filter(|e| matches!(e, Event::StepCut { .. }))
        .count();
    let unconverged = run
        .increments
        .iter()
        .flat_map(|i| &i.events)
        .filter(|e| matches!(e, Event::Unconverged { .. }))
        .count();
    println!(
        "| driver | Δx m | tolerance | increments | force evaluations | peak N | at m | wall s | \
         final d m | unstable increments | step cuts | unconverged | damped J | balance error | stop |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    println!(
        "| {name} | {dx:e} | {tol:e} | {} | {} | {peak:.4} | {d_peak:.4e} | {wall:.1} | {:.4e} | \
         {unstable} | {cuts} | {unconverged} | {:.3e} | {:.2e} | {:?} |",
        run.increments.len(),
        run.force_evaluations,
        last.map_or(0.0, |i| i.displacement),
        last.map_or(0.0, |i| i.damped_energy),
        last.and_then(|i| i.balance_error()).unwrap_or(f64::NAN),
        run.stop
    );
    if let Some(path) = arg::<String>(args, "--curve") {
        let mut text =
            String::from("displacement_m,force_N,force_evaluations,rounds,bonds_broken\n");
        for i in &run.increments {
            text += &format!(
                "{:e},{:e},{},{},{}\n",
                i.displacement, i.force, i.force_evaluations, i.rounds, i.bonds_broken
            );
        }
        std::fs::write(&path, text).unwrap();
    }
}

/// The paper beam under the explicit ramp at `velocity` (m/s), to `--to` metres of load-point
/// displacement or until the crack reaches the load patch region: one cost row.
fn ramp_run(args: &[String], dx: f64, velocity: f64) {
    let mut b = beam_at(dx);
    let to: f64 = arg(args, "--to").unwrap_or(2e-3);
    let ramp = Ramp {
        velocity,
        direction: (0.0, -1.0),
        max_displacement: to,
        stop_force_fraction: 0.0,
        sample_every: 200,
        thickness: dx,
    };
    let mut crack = CrackObserver::new(0.4, 0.0);
    let frame = b.frame;
    let (fixed, lp) = (b.fixed.clone(), b.load_points);
    let t = Instant::now();
    let run = b
        .system
        .run_ramp(&fixed, lp, &ramp, |sys, s| {
            let sample = Sample {
                step: s.step,
                time: s.time,
                system: sys,
                load_point: Some((s.displacement, s.force)),
                frame: Some(frame),
            };
            match crack.observe(&sample) {
                Some(r) => Control::Stop(r),
                None => Control::Continue,
            }
        })
        .unwrap();
    let wall = t.elapsed().as_secs_f64();
    let (peak, d_peak) = run.peak.unwrap_or((0.0, 0.0));
    let dt = b.system.time_step();
    println!("| driver | Δx m | velocity m/s | Δt s | steps | peak N | at m | wall s | stop |");
    println!("|---|---|---|---|---|---|---|---|---|");
    println!(
        "| explicit | {dx:e} | {velocity:e} | {dt:.4e} | {} | {peak:.4} | {d_peak:.4e} | {wall:.1} | {:?} |",
        run.steps, run.stop
    );
    if let Some(path) = arg::<String>(args, "--curve") {
        let mut text =
            String::from("time_s,displacement_m,force_N,kinetic_J,work_J,dissipated_J\n");
        for s in &run.samples {
            text += &format!(
                "{:e},{:e},{:e},{:e},{:e},{:e}\n",
                s.time, s.displacement, s.force, s.kinetic, s.external_work, s.dissipated
            );
        }
        std::fs::write(&path, text).unwrap();
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let (Some(dx), Some(v)) = (arg::<f64>(&args, "--beam"), arg::<f64>(&args, "--explicit")) {
        ramp_run(&args, dx, v);
        return;
    }
    if let Some(dx) = arg::<f64>(&args, "--beam") {
        beam_run(&args, dx);
        return;
    }
    let max: f64 = arg(&args, "--max").unwrap_or(1e7);
    let threads = rayon::current_num_threads();
    println!(
        "| points | directed bonds | state B/bond | all B/bond | force pass ns/pt 1 thread | \
         force pass ns/pt {threads} threads | K·u ns/pt {threads} threads | first increment: \
         force evaluations | ns/pt/evaluation | s |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    let mut n: f64 = arg(&args, "--min").unwrap_or(1e4);
    while n <= max * 1.0001 {
        let mut b = beam(n);
        let sys = &mut b.system;
        let pts = sys.point_count() as f64;
        let rounds = if n < 1e6 { 5 } else { 2 };
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        // A force pass: one undamped Verlet step of the system at rest is one pass of the force
        // loop plus two sweeps of the point arrays.
        let t1 = one.install(|| best(rounds, || sys.step().unwrap()));
        let tn = best(rounds, || sys.step().unwrap());
        let mut k = Stiffness::new(sys);
        let tk = best(rounds, || {
            std::hint::black_box(k.energy_norm(sys));
        });
        let (state, all) = sys.memory_bytes();
        let bonds = sys.directed_bonds() as f64;
        let qs =
            QuasiStatic::new(sys, &b.fixed, b.load_points, Settings::new(sys.lattice.dx)).unwrap();
        let sched = Schedule {
            step: 2e-6,
            max_displacement: 2e-6,
            stop_force_fraction: 0.0,
            direction: (0.0, -1.0),
        };
        let t = Instant::now();
        let run = qs.run(sys, &sched, |_, _| Control::Continue).unwrap();
        let tq = t.elapsed().as_secs_f64();
        let ev = run.force_evaluations as f64;
        println!(
            "| {pts:.0} | {bonds:.3e} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {ev:.0} | {:.2} | {tq:.2} |",
            state as f64 / bonds,
            all as f64 / bonds,
            1e9 * t1 / pts,
            1e9 * tn / pts,
            1e9 * tk / pts,
            1e9 * tq / (pts * ev),
        );
        n *= 10.0;
    }
}
