//! `pdstudy bench`: bond updates per second (BUPS) of the dynamic force loop on the plate
//! lattice (SPEC §9): 400 × 200 points, m = 6, with the plate's notch (bond cutting), 5 %
//! pre-broken bonds, the step traction on three rows at each end and free edges — the work
//! of a real run, not of a bare loop.

use crate::common::Choice;
use crate::model::{BondRules, HeterogeneitySeed, Kernel, Lattice, Material, ModelError, Segment};
use crate::solver::{BodyLoad, ForceLoop, Isa, PdSystem, SystemSpec};
use serde::Serialize;
use std::time::Instant;

/// What `pdstudy bench` measured.
#[derive(Debug, Clone, Serialize)]
pub struct BenchReport {
    /// Lattice points.
    pub points: usize,
    /// Directed bonds per step.
    pub bonds: u64,
    /// Time steps per measurement.
    pub steps: u64,
    /// Threads of the all-thread rounds.
    pub threads: usize,
    /// The force loop's instruction set (`Isa::selected`: the best of this CPU, capped by
    /// `PDSTUDY_ISA`).
    pub isa: String,
    /// The best instruction set of this CPU (differs from `isa` when `PDSTUDY_ISA` capped it).
    pub isa_best: String,
    /// The force loop (exact or fast).
    pub force_loop: String,
    /// Rounds of alternating 1-thread and all-thread timings.
    pub rounds: u64,
    /// Best round (least disturbed by other load on a shared machine), and the median.
    pub bups_single: f64,
    /// Best all-thread round, directed bond updates per second.
    pub bups_all: f64,
    /// Median 1-thread round.
    pub bups_single_median: f64,
    /// Median all-thread round.
    pub bups_all_median: f64,
    /// The force pass alone (pair forces, halos, loads; no kicks or drift), 1 thread, best
    /// round: what the force loop does apart from the Verlet passes.
    pub bups_force_single: f64,
    /// The force pass alone on all threads, best round.
    pub bups_force_all: f64,
    /// Best all-thread round over best 1-thread round, divided by the threads.
    pub parallel_efficiency: f64,
    /// The median over rounds of each round's 1-thread time over its all-thread time: the two
    /// halves of a round run seconds apart, so a disturbance of one round moves one ratio, where
    /// a single lucky 1-thread round moves the best/best speed-up.
    pub speedup_round_median: f64,
    /// `threads` independent copies of the run, each on its own one-thread pool, at once (as a
    /// study runs several runs side by side), best round: directed bond updates per second of
    /// all of them together; None on one thread. Timed in the same rounds as the rest, it is
    /// what this machine gives work with no synchronisation at all, in the same minutes: on a
    /// shared host the cores' speeds drift by tens of per cent, and a run's speed-up is judged
    /// against it. A reference, not a ceiling: the copies also hold `threads` times the memory.
    pub bups_independent: Option<f64>,
    /// `bups_independent` over `bups_single`.
    pub speedup_independent: Option<f64>,
    /// Bond state bytes per directed bond.
    pub bytes_per_bond: f64,
    /// All solver arrays (state, displacement, velocity, force, halos) per directed bond.
    pub total_bytes_per_bond: f64,
}

/// What to measure.
#[derive(Debug, Clone, Copy)]
pub struct BenchConfig {
    /// Lattice columns.
    pub nx: usize,
    /// Lattice rows.
    pub ny: usize,
    /// m = δ/Δx.
    pub horizon_factor: f64,
    /// Time steps per measurement.
    pub steps: u64,
    /// Micromodulus kernel.
    pub kernel: Kernel,
    /// Alternating rounds of 1 thread and all threads.
    pub rounds: u64,
    /// The force loop timed.
    pub force_loop: ForceLoop,
}

impl Default for BenchConfig {
    fn default() -> Self {
        BenchConfig {
            nx: 400,
            ny: 200,
            horizon_factor: 6.0,
            steps: 100,
            kernel: Kernel::Quadratic,
            rounds: 5,
            force_loop: ForceLoop::Exact,
        }
    }
}

/// The benchmark system: the paper's plate material and loading at its resolution.
pub fn plate_system(cfg: &BenchConfig) -> Result<PdSystem, ModelError> {
    let dx = 0.25e-3;
    let pad = cfg.horizon_factor.floor() as usize;
    let lattice = Lattice::new(cfg.nx, cfg.ny, dx, pad)?;
    let (w, h) = (cfg.nx as f64 * dx, cfg.ny as f64 * dx);
    let sigma = 1.0e6;
    let b = sigma / (3.0 * dx);
    let mut loads = Vec::new();
    for j in (0..3).chain(cfg.ny.saturating_sub(3)..cfg.ny) {
        let sign = if j < 3 { -1.0 } else { 1.0 };
        for i in 0..cfg.nx {
            loads.push(BodyLoad {
                i,
                j,
                bx: 0.0,
                by: sign * b,
            });
        }
    }
    let bonds = BondRules {
        heterogeneity: 0.05,
        seed: HeterogeneitySeed {
            base_seed: 1,
            seed_index: 0,
        },
        no_fail: Vec::new(),
        cuts: vec![Segment {
            a: (0.0, 0.5 * h),
            b: (0.5 * w, 0.5 * h),
        }],
        ..BondRules::homogeneous()
    };
    let mut sys = PdSystem::new(SystemSpec {
        lattice,
        horizon_factor: cfg.horizon_factor,
        material: Material {
            kernel: cfg.kernel,
            ..Material::paper_plate()
        },
        bonds,
        loads,
        damping: 0.0,
    })?;
    sys.set_force_loop(cfg.force_loop);
    Ok(sys)
}

fn time_steps(sys: &mut PdSystem, steps: u64) -> f64 {
    let t = Instant::now();
    // An instability cannot occur at the default Δt; a failure here would be a solver bug.
    if let Err(e) = sys.run(steps) {
        eprintln!("warning: benchmark run stopped: {e}");
    }
    t.elapsed().as_secs_f64()
}

/// Wall time of `steps` steps of `sys` and of each copy, all at once, each on its own
/// one-thread pool (`pools[0]` for `sys`).
fn independent(
    sys: &mut PdSystem,
    copies: &mut [PdSystem],
    pools: &[rayon::ThreadPool],
    steps: u64,
) -> f64 {
    debug_assert_eq!(pools.len(), copies.len() + 1, "one pool per copy");
    let t = Instant::now();
    std::thread::scope(|s| {
        for (c, p) in copies.iter_mut().zip(&pools[1..]) {
            s.spawn(move || p.install(|| time_steps(c, steps)));
        }
        pools[0].install(|| time_steps(sys, steps));
    });
    t.elapsed().as_secs_f64()
}

/// Times `rounds` rounds of measurements, alternating one thread and all threads so that both
/// see the same machine load; reports the best round of each (the least disturbed on a shared
/// machine, the usual estimator of a loop's speed) and the median. Each round also times as
/// many independent copies of the run as there are threads, at once, one thread each
/// ([`BenchReport::bups_independent`]).
pub fn measure(cfg: &BenchConfig) -> Result<BenchReport, ModelError> {
    let threads = rayon::current_num_threads();
    let mut sys = plate_system(cfg)?;
    sys.run(3).ok(); // warm up caches and page in the arrays
    // The other independent copies, and one one-thread pool per copy.
    let mut copies = (1..threads)
        .map(|_| {
            let mut s = plate_system(cfg)?;
            s.run(3).ok();
            Ok(s)
        })
        .collect::<Result<Vec<_>, ModelError>>()?;
    let pools: Vec<rayon::ThreadPool> = (0..threads)
        .map(|_| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(1)
                .build()
                .expect("a one-thread pool")
        })
        .collect();
    let rounds = cfg.rounds.max(1);
    let (mut t1, mut tn, mut tf, mut tfn) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut ti = Vec::new();
    let force_pass = |sys: &mut PdSystem| {
        let t = Instant::now();
        for _ in 0..cfg.steps {
            sys.compute_forces();
        }
        t.elapsed().as_secs_f64()
    };
    // Both timings run on a worker of their pool (`install`, `rayon::scope`), as a study's runs
    // and `pdstudy scene` do: from the main thread every parallel pass would first be handed
    // into the pool and wait for a worker to wake, a cost no run pays.
    for _ in 0..rounds {
        let single = &pools[0];
        t1.push(single.install(|| time_steps(&mut sys, cfg.steps)));
        tn.push(rayon::scope(|_| time_steps(&mut sys, cfg.steps)));
        tf.push(single.install(|| force_pass(&mut sys)));
        tfn.push(rayon::scope(|_| force_pass(&mut sys)));
        if threads > 1 {
            ti.push(independent(&mut sys, &mut copies, &pools, cfg.steps));
        }
    }
    let best = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        let n = v.len();
        if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        }
    };
    let bonds = sys.directed_bonds();
    let work = bonds as f64 * cfg.steps as f64;
    let (state, total) = sys.memory_bytes();
    let (b1, bn) = (best(&t1), best(&tn));
    let mut per_round: Vec<f64> = t1.iter().zip(&tn).map(|(a, b)| a / b).collect();
    let speedup_round_median = median(&mut per_round);
    Ok(BenchReport {
        points: sys.point_count(),
        bonds,
        steps: cfg.steps,
        threads,
        isa: sys.isa().name().to_string(),
        isa_best: Isa::best().name().to_string(),
        force_loop: sys.force_loop().name().to_string(),
        rounds,
        bups_single: work / b1,
        bups_all: work / bn,
        bups_single_median: work / median(&mut t1),
        bups_all_median: work / median(&mut tn),
        bups_force_single: work / best(&tf),
        bups_force_all: work / best(&tfn),
        parallel_efficiency: b1 / bn / threads as f64,
        bups_independent: (threads > 1).then(|| threads as f64 * work / best(&ti)),
        speedup_independent: (threads > 1).then(|| threads as f64 * b1 / best(&ti)),
        speedup_round_median,
        bytes_per_bond: state as f64 / bonds as f64,
        total_bytes_per_bond: total as f64 / bonds as f64,
    })
}

/// Builds and runs the C half-stencil reference of `dir` (`shared/bench/halfstencil.c`) on the
/// same lattice, right after pdstudy's own rounds: its bond updates per second on one thread.
pub fn reference(dir: &std::path::Path, cfg: &BenchConfig) -> Result<f64, String> {
    let src = dir.join("halfstencil.c");
    if !src.exists() {
        return Err(format!("{}: no such file", src.display()));
    }
    let exe = std::env::temp_dir().join(format!("pdstudy-halfstencil-{}", std::process::id()));
    let out = std::process::Command::new("gcc")
        .args(["-O3", "-march=native", "-fopenmp-simd", "-o"])
        .arg(&exe)
        .arg(&src)
        .arg("-lm")
        .output()
        .map_err(|e| format!("gcc: {e}"))?;
    if !out.status.success() {
        return Err(format!("gcc: {}", String::from_utf8_lossy(&out.stderr)));
    }
    let steps = (cfg.steps / 2).max(10);
    let run = std::process::Command::new(&exe)
        .args([
            cfg.nx.to_string(),
            cfg.ny.to_string(),
            cfg.horizon_factor.to_string(),
            steps.to_string(),
        ])
        .output()
        .map_err(|e| format!("{}: {e}", exe.display()))?;
    let _ = std::fs::remove_file(&exe);
    let text = String::from_utf8_lossy(&run.stdout);
    text.split_whitespace()
        .skip_while(|w| *w != "bond_evals_per_s")
        .nth(1)
        .and_then(|v| v.parse::<f64>().ok())
        .ok_or_else(|| format!("no bond_evals_per_s in the reference's output: {text}"))
}
