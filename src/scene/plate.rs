//! `notched-plate` (paper §4.2, Fig 12, Table 2): a plate L × 2H with a notch by bond cutting
//! from the left edge to the centre along mid-height, pulled by a step traction σ applied as a
//! body force on the top and bottom `rows` rows (paper: three), outward: σ/(rows·Δx) per row
//! (`loading.body_force = "traction"`, the default) or σ/Δx per row (`"per-row"`). Dynamic,
//! undamped; runs to `end_time` or until the crack reaches a boundary (sampled every
//! `metrics.sample_interval`, whatever metrics the caller wants).

use crate::model::{BondRules, Segment};
use crate::scene::crack::{CrackFrame, CrackWatch, Mirror, NotchShape};
use crate::scene::dynamic::{self, Sampling};
use crate::scene::outcome::outcome;
use crate::scene::params::{Kind, NON_NEGATIVE, POSITIVE, ParamSpec, Params, Value};
use crate::scene::spec::{CRACK_THRESHOLD, common_defaults, f, spec, with_common};
use crate::scene::{
    Estimate, ParamError, Profile, RunOutcome, RunRequest, Scene, SetupError, crack_threshold,
    setup,
};
use crate::solver::{PdSystem, SystemSpec};
use std::sync::OnceLock;

const OWN: &[ParamSpec] = &[
    CRACK_THRESHOLD,
    spec(
        "metrics.sample_interval",
        "s",
        "time between crack samples (the resolution of branching time and speeds)",
        POSITIVE,
    ),
    spec(
        "scene.notch_length",
        "m",
        "notch from the left edge along mid-height",
        NON_NEGATIVE,
    ),
    spec(
        "loading.load",
        "Pa",
        "step traction σ on top and bottom",
        NON_NEGATIVE,
    ),
    spec(
        "loading.load_rows",
        "",
        "rows carrying the body force at each end",
        Kind::Int { min: 1, max: 1000 },
    ),
    spec(
        "loading.body_force",
        "",
        "traction: σ/(rows·Δx) on each loaded row, σ per unit length of edge in all (SPEC §2); per-row: σ/Δx on each row, rows·σ in all (the other reading of the paper, under which its homogeneous statements hold at its loads)",
        Kind::Choice(&["traction", "per-row"]),
    ),
    spec("loading.end_time", "s", "simulated time", POSITIVE),
    spec(
        "scene.no_fail",
        "",
        "protect bonds of the loaded rows from pre-breaking and failure",
        Kind::Bool,
    ),
];

/// The paper's notched plate (§4.2).
pub struct NotchedPlate;

impl Scene for NotchedPlate {
    fn name(&self) -> &'static str {
        "notched-plate"
    }

    fn specs(&self) -> &'static [ParamSpec] {
        static SPECS: OnceLock<Vec<ParamSpec>> = OnceLock::new();
        SPECS.get_or_init(|| with_common(OWN))
    }

    /// Paper §4.2, Table 2.
    fn defaults(&self) -> Params {
        let mut d = common_defaults(2460.0, 13.3e9, 85.0);
        d.extend([
            f("scene.length", 0.1),
            f("scene.height", 0.05),
            f("scene.spacing", 0.25e-3),
            f("scene.notch_length", 0.05),
            f("loading.load", 1.0e6),
            ("loading.load_rows", Value::Int(3)),
            ("loading.body_force", Value::Text("traction".into())),
            f("loading.end_time", 300e-6),
            ("scene.no_fail", Value::Bool(false)),
            f("metrics.crack_threshold", 0.4),
            f("metrics.sample_interval", 0.5e-6),
        ]);
        Params::new(self.specs(), &d)
    }

    fn has_crack(&self) -> bool {
        true
    }

    fn run(&self, req: RunRequest) -> Result<RunOutcome, SetupError> {
        let t0 = std::time::Instant::now();
        let (mut sys, frame) = build(&req)?;
        let setup_s = t0.elapsed().as_secs_f64();
        let p = req.params;
        let initial_damage = sys.damage().mean_damage();
        let mut watch = CrackWatch::new(frame, crack_threshold(p), req.observer);
        let d = dynamic::drive(
            &mut sys,
            p.f64("loading.end_time"),
            &req.snapshots,
            req.deadline,
            Some(Sampling {
                watch: &mut watch,
                interval: p.f64("metrics.sample_interval"),
            }),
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
        out.profile = Profile {
            setup_s,
            ..d.profile
        };
        out.damage_evaluations = d.damage_evaluations;
        out.crack = Some(watch.measure(&sys));
        out.final_damage = Some(sys.damage());
        Ok(out)
    }

    fn estimate(&self, params: &Params) -> Result<Estimate, SetupError> {
        let req = RunRequest {
            params,
            seed: crate::model::HeterogeneitySeed {
                base_seed: 0,
                seed_index: 0,
            },
            snapshots: Vec::new(),
            deadline: None,
            observer: None,
        };
        let (mut sys, _) = build(&req)?;
        let steps = (params.f64("loading.end_time") / sys.time_step()).ceil() as u64;
        // A Verlet step timed on this lattice (the study's stop rule usually ends a run
        // before end_time, so this is an upper bound).
        let step = setup::time_one_thread(3, || {
            let _ = sys.step();
        });
        Ok(Estimate {
            points: sys.point_count(),
            bonds: sys.directed_bonds(),
            dt: sys.time_step(),
            steps,
            unit: "steps (to loading.end_time)",
            seconds: step.is_finite().then_some(step * steps as f64),
        })
    }

    fn warnings(&self, p: &Params) -> Vec<String> {
        let mut w = Vec::new();
        let dx = setup::spacing(p);
        if p.f64("scene.notch_length") > 0.0 {
            let rows = (p.f64("scene.height") / dx).round();
            if rows % 2.0 == 1.0 {
                w.push(format!(
                    "scene.height / Δx gives {rows} rows, an odd number: the notch at mid-height runs \
                     through the middle row of points, whose bonds to both sides are not cut (a bond \
                     is cut only when it crosses the notch), so the notch is much weaker; choose Δx \
                     so that the plate has an even number of rows"
                ));
            }
        }
        if let Ok(mat) = setup::material(p) {
            let transit = p.f64("scene.length") / mat.longitudinal_wave_speed();
            let end = p.f64("loading.end_time");
            if end < transit {
                w.push(format!(
                    "loading.end_time = {end:.3e} s is shorter than one longitudinal wave transit \
                     of the specimen ({transit:.3e} s): the load has not reached the whole plate"
                ));
            }
        }
        w
    }
}

/// The plate's system and crack frame.
pub fn build(req: &RunRequest) -> Result<(PdSystem, CrackFrame), SetupError> {
    let p = req.params;
    let dx = setup::spacing(p);
    let nx = setup::cells(p, "scene.length", dx, 4)?;
    let ny = setup::cells(p, "scene.height", dx, 4)?;
    let (l, h) = (nx as f64 * dx, ny as f64 * dx);
    let rows = p.int("loading.load_rows") as usize;
    if 2 * rows >= ny {
        return Err(ParamError::new(
            "loading.load_rows",
            format!("{rows} rows at top and bottom do not fit in {ny} rows"),
        )
        .into());
    }
    let notch = p.f64("scene.notch_length");
    if notch > l {
        return Err(ParamError::new(
            "scene.notch_length",
            format!("{notch} m is longer than the plate ({l} m)"),
        )
        .into());
    }
    let lattice = setup::lattice(p, nx, ny, dx)?;
    // The paper does not state its body force (SPEC §2): σ/(rows·Δx) per row puts σ on each
    // unit length of edge; σ/Δx per row, the other reading, puts rows·σ there.
    let sigma = match p.text("loading.body_force") {
        "per-row" => rows as f64 * p.f64("loading.load"),
        _ => p.f64("loading.load"),
    };
    let loads = setup::edge_traction(nx, ny, rows, sigma, dx);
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
            model: setup::heterogeneity_model(p),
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
        // Where the crack runs: from a little before the notch tip to the far edge, within
        // ±0.3 of the height of the axis (branches of the paper's plate stay inside).
        view: ((notch - 0.05 * l).max(0.0), l, 0.2 * h, 0.8 * h),
        notch: NotchShape::Cut((0.0, 0.5 * h), (notch, 0.5 * h)),
    };
    Ok((sys, frame))
}
