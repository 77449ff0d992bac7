//! A quasi-static run's cost before running it, for `pdstudy run --dry-run`.

use crate::scene::quasi_static::{DriverKind, Loading, QuasiStaticParams};
use crate::scene::{Estimate, setup};
use crate::solver::PdSystem;
use crate::solver::quasi_static::{Control, QuasiStatic, Schedule};

/// A quasi-static run's size before running it: the run's force evaluations (Newton), ADR
/// iterations or time steps over the displacement `travel` the specimen is expected to need,
/// with `per_increment` Newton evaluations per increment, times one of them timed on this
/// lattice on one thread.
pub(crate) fn estimate(
    sys: &mut PdSystem,
    loading: &Loading,
    qs: &QuasiStaticParams,
    travel: f64,
    per_increment: u64,
) -> Estimate {
    let travel = qs.max_displacement.min(travel);
    let step = qs.increment;
    let inc = ((travel / step).ceil() as u64).max(1);
    let (steps, unit, each) = match qs.driver {
        DriverKind::Adr | DriverKind::Explicit => {
            let (steps, unit) = if qs.driver == DriverKind::Adr {
                (
                    inc * 450,
                    "ADR iterations (rough: measured on the paper's beam)",
                )
            } else {
                let t = travel / qs.velocity / sys.time_step();
                (t.ceil() as u64, "time steps")
            };
            // An ADR iteration and an explicit step are a force pass and a sweep of the
            // point arrays, as a Verlet step is.
            let each = setup::time_one_thread(3, || {
                let _ = sys.step();
            });
            (steps, unit, each)
        }
        DriverKind::Newton => {
            // A Newton force evaluation is a residual pass or a stiffness product with its
            // share of the preconditioner: timed as the first increment of the driver from
            // rest, over its evaluations.
            let schedule = Schedule {
                step,
                max_displacement: step,
                stop_force_fraction: 0.0,
                direction: loading.direction,
            };
            let mut evaluations = 0;
            let t = setup::time_one_thread(0, || {
                if let Ok(solver) = QuasiStatic::new(
                    sys,
                    &loading.fixed,
                    loading.load_points,
                    qs.settings.clone(),
                ) && let Ok(run) = solver.run(sys, &schedule, |_, _| Control::Continue)
                {
                    evaluations = run.force_evaluations;
                }
            });
            // A first increment that failed to set up or converge times nothing: no estimate
            // of the time rather than a time per evaluation of nothing.
            let each = if evaluations > 0 {
                t / evaluations as f64
            } else {
                f64::NAN
            };
            (
                inc * per_increment,
                "force evaluations (measured: 24–34 per increment)",
                each,
            )
        }
    };
    Estimate {
        points: sys.point_count(),
        bonds: sys.directed_bonds(),
        dt: sys.time_step(),
        steps,
        unit,
        seconds: each.is_finite().then_some(each * steps as f64),
    }
}
