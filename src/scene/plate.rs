//! `notched-plate` (paper §4.2, Fig 12, Table 2): a plate L × 2H with a notch by bond cutting
//! from the left edge to the centre along mid-height, pulled by a step traction σ applied as the
//! body force σ/(rows·Δx) on the top and bottom `rows` rows (paper: three), outward. Dynamic,
//! undamped; runs to `end_time` or until the observer (the crack metrics) stops it, e.g. when
//! the crack reaches a boundary.

use crate::model::{BondRules, Segment};
use crate::scene::run::{RunOutcome, RunRequest, SetupError, drive_dynamic, outcome, setup};
use crate::scene::{CrackFrame, Mirror};
use crate::solver::{PdSystem, SystemSpec};

/// The plate's system and crack frame.
pub fn build(req: &RunRequest) -> Result<(PdSystem, CrackFrame), SetupError> {
    let p = req.params;
    let dx = setup::spacing(p);
    let nx = setup::cells(p, "scene.length", dx, 4)?;
    let ny = setup::cells(p, "scene.height", dx, 4)?;
    let (l, h) = (nx as f64 * dx, ny as f64 * dx);
    let rows = p.int("loading.load_rows") as usize;
    if 2 * rows >= ny {
        return Err(crate::scene::ParamError::new(
            "loading.load_rows",
            format!("{rows} rows at top and bottom do not fit in {ny} rows"),
        )
        .into());
    }
    let notch = p.f64("scene.notch_length");
    if notch > l {
        return Err(crate::scene::ParamError::new(
            "scene.notch_length",
            format!("{notch} m is longer than the plate ({l} m)"),
        )
        .into());
    }
    let lattice = setup::lattice(p, nx, ny, dx)?;
    let loads = setup::edge_traction(nx, ny, rows, p.f64("loading.load"), dx);
    let mut no_fail = Vec::new();
    if p.bool("scene.no_fail") {
        no_fail = vec![false; lattice.cells()];
        for ld in &loads {
            no_fail[lattice.index(ld.i, ld.j)] = true;
        }
    }
    let cuts = if notch > 0.0 {
        // Start one cell outside the plate so the edge bonds are decided like all others.
        vec![Segment {
            a: (-dx, 0.5 * h),
            b: (notch, 0.5 * h),
        }]
    } else {
        Vec::new()
    };
    let mut sys = PdSystem::new(SystemSpec {
        lattice,
        horizon_factor: p.f64("scene.horizon_factor"),
        material: setup::material(p)?,
        bonds: BondRules {
            heterogeneity: p.f64("heterogeneity"),
            seed: req.seed,
            no_fail,
            cuts,
            ..BondRules::homogeneous()
        },
        loads,
        damping: 0.0,
    })?;
    setup::time_step(&mut sys, p)?;
    let frame = CrackFrame {
        notch_tip: (notch, 0.5 * h),
        notch_half_width: 0.0,
        nominal: (1.0, 0.0),
        positive_side: (0.0, 1.0),
        mirror: Mirror::Horizontal(0.5 * h),
        horizon: sys.horizon.delta,
        arrival: (
            l - sys.horizon.delta,
            sys.horizon.delta,
            h - sys.horizon.delta,
        ),
    };
    Ok((sys, frame))
}

pub fn run(req: RunRequest) -> Result<RunOutcome, SetupError> {
    let t0 = std::time::Instant::now();
    let (mut sys, frame) = build(&req)?;
    let setup_s = t0.elapsed().as_secs_f64();
    let p = req.params;
    let initial_damage = sys.damage().mean_damage();
    let d = drive_dynamic(
        &mut sys,
        Some(frame),
        p.f64("loading.end_time"),
        &req.snapshots,
        req.deadline,
        req.observer,
    );
    let mut out = outcome(
        &sys,
        Some(frame),
        setup::thickness(p, sys.lattice.dx),
        initial_damage,
        d.wall_s,
    );
    out.status = d.status;
    out.message = d.message;
    out.stop_reason = d.stop_reason;
    out.snapshots = d.snapshots;
    out.profile = crate::scene::run::Profile {
        setup_s,
        ..d.profile
    };
    out.damage_evaluations = d.damage_evaluations;
    out.final_damage = Some(sys.damage());
    Ok(out)
}
