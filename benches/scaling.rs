//! Lattice-size scaling (issue 15): the force pass and the quasi-static driver on beams of the
//! paper's proportions (6 : 1, span 5/6 of the length, notch 0.4 H, m = 6) from 10⁴ to 10⁷
//! points. Per size: force pass and stiffness product (ns per point, 1 and all threads), bytes
//! per directed bond (bond state and all solver arrays), and the driver's first increment from
//! rest (force evaluations, ns per point and evaluation). `cargo bench --bench scaling`
//! (`-- --min 1e5 --max 1e6` for part of the range). Timings are wall clock on a shared machine: best of a few
//! repetitions.
//!
//! A run of the paper beam with a driver, at a spacing, to complete fracture is a scene run:
//! `pdstudy scene three-point-bending --set scene.spacing=2e-3 [--set solver.method=adr]`.

use pdstudy::model::HeterogeneitySeed;
use pdstudy::scene::RunRequest;
use pdstudy::scene::Scene;
use pdstudy::scene::beam::{ThreePointBending, build};
use pdstudy::solver::quasi_static::{Control, QuasiStatic, Schedule, Settings, Stiffness};
use std::time::Instant;

fn beam(points: f64) -> pdstudy::scene::beam::Beam {
    // nx·ny = points with nx = 6 ny; H = 0.1 m, so Δx = 0.1/ny.
    let ny = (points / 6.0).sqrt().round();
    beam_at(0.1 / ny)
}

fn beam_at(dx: f64) -> pdstudy::scene::beam::Beam {
    let mut p = ThreePointBending.defaults();
    p.set_text("scene.spacing", &format!("{dx:e}")).unwrap();
    build(&RunRequest {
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

fn main() {
    let args: Vec<String> = std::env::args().collect();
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
