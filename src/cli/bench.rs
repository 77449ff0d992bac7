//! `pdstudy bench`: what it prints.

use crate::cli::Failure;
use crate::cli::args::BenchArgs;
use pdstudy::bench::{self, BenchConfig};
use pdstudy::common::Choice;
use pdstudy::model::Kernel;
use pdstudy::solver::ForceLoop;

/// `pdstudy bench`.
pub fn bench(a: &BenchArgs) -> Result<(), Failure> {
    let Some(kernel) = Kernel::from_name(&a.kernel) else {
        return Err(Failure::User(format!(
            "--kernel: `{}` is not one of {}",
            a.kernel,
            Kernel::NAMES.join(", ")
        )));
    };
    let Some(force_loop) = ForceLoop::from_name(&a.force_loop) else {
        return Err(Failure::User(format!(
            "--loop: `{}` is not one of {}",
            a.force_loop,
            ForceLoop::NAMES.join(", ")
        )));
    };
    let cfg = BenchConfig {
        nx: a.nx,
        ny: a.ny,
        horizon_factor: a.m,
        steps: a.steps,
        kernel,
        rounds: a.rounds,
        force_loop,
    };
    let r = bench::measure(&cfg).map_err(|e| Failure::User(e.to_string()))?;
    let c_ref = match &a.reference {
        Some(dir) => Some(
            bench::reference(dir, &cfg).map_err(|e| Failure::User(format!("--reference: {e}")))?,
        ),
        None => None,
    };
    if a.json {
        let mut v = serde_json::to_value(&r).expect("plain data");
        if let Some(c) = c_ref {
            v["reference_bups"] = c.into();
            v["ratio_to_reference"] = (r.bups_single / c).into();
        }
        println!("{v}");
        return Ok(());
    }
    // The instruction set, and the CPU's best when PDSTUDY_ISA capped it below that.
    let isa = match r.isa == r.isa_best {
        true => r.isa.clone(),
        false => format!("{} (PDSTUDY_ISA; this CPU's best is {})", r.isa, r.isa_best),
    };
    println!(
        "plate lattice {}x{} m={} ({} points, {} directed bonds/step), {} steps, isa {}, {} loop",
        a.nx, a.ny, a.m, r.points, r.bonds, r.steps, isa, r.force_loop
    );
    // "2 threads", and on one thread "1 thread" (both timings then run on one).
    let all = match r.threads {
        1 => "1 thread".to_string(),
        t => format!("{t} threads"),
    };
    println!(
        "  1 thread : {:.3e} bond updates/s (best of {} rounds; median {:.3e})",
        r.bups_single, r.rounds, r.bups_single_median
    );
    println!(
        "  {}: {:.3e} bond updates/s (median {:.3e}); speed-up {:.2} best/best, {:.2} median/median, {:.2} round by round (median), parallel efficiency {:.0} %",
        all,
        r.bups_all,
        r.bups_all_median,
        r.bups_all / r.bups_single,
        r.bups_all_median / r.bups_single_median,
        r.speedup_round_median,
        100.0 * r.parallel_efficiency
    );
    if let (Some(all), Some(speedup)) = (r.bups_independent, r.speedup_independent) {
        println!(
            "  {} independent copies at once, one thread each (work with no synchronisation, as a study runs runs side by side; the machine's own scaling in these minutes): {all:.3e} bond updates/s in all, {speedup:.2} × one run",
            r.threads
        );
    }
    if let Some(c) = c_ref {
        println!(
            "  C half-stencil reference, same lattice, just after: {c:.3e} bond updates/s; pdstudy 1 thread / C = {:.2}",
            r.bups_single / c
        );
    }
    println!(
        "  force pass alone (no kicks, no drift): 1 thread {:.3e}, {} {:.3e} bond updates/s (best rounds); speed-up {:.2}",
        r.bups_force_single,
        all,
        r.bups_force_all,
        r.bups_force_all / r.bups_force_single
    );
    println!(
        "  memory   : {:.2} bytes of bond state per bond, {:.2} bytes of all solver arrays per bond",
        r.bytes_per_bond, r.total_bytes_per_bond
    );
    Ok(())
}
