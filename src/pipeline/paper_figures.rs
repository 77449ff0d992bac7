//! `pdstudy paper-figures [--out DIR]`: the figures of the paper's §4 as the paper lays them out
//! (Fig 6, Figs 9–11, Figs 13–17), one multi-panel PNG each, named after the paper's numbers,
//! with a README listing each figure's parameters, the paper's caption, the measured crack and
//! whether it matches what the paper says.
//!
//! Each run goes twice: once to learn how its crack grows (the crack-length history), then
//! again — runs are deterministic, so it is the same run — with snapshots where the crack has
//! reached a quarter, a half, three quarters and all of its final length, the paper's way of
//! showing a crack "propagation process".

use crate::model::HeterogeneitySeed;
use crate::pipeline::Error;
use crate::record::{CrackHistory, RunMetrics};
use crate::report::paper_figures::{Figure, PanelRun, Settings, write_figures};
use crate::scene::{Observer, Params, RunOutcome, RunRequest, Scene, SnapshotAt};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// What `paper-figures` is asked for.
#[derive(Debug, Clone, clap::Args)]
pub struct PaperFigureArgs {
    /// Output folder.
    #[arg(long, default_value = "results/paper-figures")]
    pub out: PathBuf,
    /// Refinement factor of both scenes (1 = the paper's resolution; 0.25 for a quick look).
    #[arg(long, default_value_t = 1.0)]
    pub resolution: f64,
    /// Seed index of the heterogeneous runs (base seed 2024, as the paper studies).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// A parameter of the beam's runs only, KEY=VALUE (repeatable), after the defaults and
    /// `--resolution`: e.g. `--beam-set scene.spacing=2e-3 --beam-set scene.horizon_factor=3`
    /// for the beam at half the paper's resolution with its horizon (a 1 mm beam run to complete
    /// fracture costs about 20 min on 2 threads here).
    #[arg(long = "beam-set", value_name = "KEY=VALUE")]
    pub beam_set: Vec<String>,
    /// The plate's load convention (SPEC §2): per-row (σ/Δx on each of the three rows, under
    /// which the paper's homogeneous statements hold at its loads) or traction.
    #[arg(long, default_value = "per-row")]
    pub body_force: String,
}

/// The base seed of the paper studies (`studies/paper-*.toml`).
const BASE_SEED: u64 = 2024;

/// One run of a figure: the scene, its parameter overrides and its panel label.
struct Spec {
    scene: &'static dyn Scene,
    sets: Vec<(String, String)>,
    label: String,
}

fn find(name: &str) -> &'static dyn Scene {
    crate::scene::find(name).expect("a built-in scene")
}

fn params(scene: &dyn Scene, sets: &[(String, String)]) -> Result<Params, Error> {
    let mut p = scene.defaults();
    for (k, v) in sets {
        p.set_text(k, v)?;
    }
    Ok(p)
}

fn run(
    scene: &dyn Scene,
    p: &Params,
    seed: u64,
    snapshots: Vec<SnapshotAt>,
    history: Option<&mut CrackHistory>,
) -> Result<RunOutcome, Error> {
    Ok(scene.run(RunRequest {
        params: p,
        seed: HeterogeneitySeed {
            base_seed: BASE_SEED,
            seed_index: seed,
        },
        snapshots,
        deadline: None,
        observer: history.map(|h| h as &mut dyn Observer),
    })?)
}

/// The steps (or increments) where the crack first reaches 1/4, 1/2, 3/4 and all of its final
/// length; the final state when it never grows.
fn progress_steps(out: &RunOutcome, h: &CrackHistory) -> Vec<SnapshotAt> {
    let last = h.length_history.last().map_or(0.0, |s| s.1);
    let mut steps = Vec::new();
    if last > 0.0 {
        for f in [0.25, 0.5, 0.75] {
            if let Some(&(t, _)) = h.length_history.iter().find(|(_, l)| *l >= f * last) {
                let step = if out.increments > 0 {
                    t as u64
                } else {
                    (t / out.dt).round() as u64
                };
                if !steps.contains(&SnapshotAt::Step(step)) {
                    steps.push(SnapshotAt::Step(step));
                }
            }
        }
    }
    steps.push(SnapshotAt::Final);
    steps
}

/// Runs one panel run: a first pass for its crack history, a second with the snapshots.
fn panel(spec: &Spec, seed: u64, initial: bool) -> Result<PanelRun, Error> {
    let p = params(spec.scene, &spec.sets)?;
    let (out, metrics) = if initial {
        // Fig 6: the state at t = 0, one step of the plate.
        let mut p = p;
        p.set_text("loading.end_time", "1e-9")?;
        let out = run(spec.scene, &p, seed, vec![SnapshotAt::Step(0)], None)?;
        let m = RunMetrics::of(&out, None);
        (out, m)
    } else {
        let mut h = CrackHistory::new();
        let first = run(spec.scene, &p, seed, Vec::new(), Some(&mut h))?;
        let at = progress_steps(&first, &h);
        let mut h2 = CrackHistory::new();
        let out = run(spec.scene, &p, seed, at, Some(&mut h2))?;
        let m = RunMetrics::of(&out, Some(&h2));
        (out, m)
    };
    Ok(PanelRun {
        label: spec.label.clone(),
        sets: spec
            .sets
            .iter()
            .map(|(k, v)| (k.to_string(), v.clone()))
            .collect(),
        seed,
        outcome: out,
        metrics,
    })
}

/// The paper's figures: numbers, what they show and their runs.
fn figures(a: &PaperFigureArgs) -> Vec<(Figure, Vec<Spec>, bool)> {
    let plate = find("notched-plate");
    let beam = find("three-point-bending");
    let r = a.resolution.to_string();
    let bf = a.body_force.clone();
    let beam_set: Vec<(String, String)> = a
        .beam_set
        .iter()
        .filter_map(|kv| kv.split_once('='))
        .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
        .collect();
    let plate_run = |m: f64, load_mpa: f64| Spec {
        scene: plate,
        sets: vec![
            ("scene.resolution".into(), r.clone()),
            ("heterogeneity".into(), m.to_string()),
            ("loading.load".into(), (load_mpa * 1e6).to_string()),
            ("loading.body_force".into(), bf.clone()),
        ],
        label: format!("M = {} %, σ = {load_mpa} MPa", m * 100.0),
    };
    let beam_run = |m: f64| Spec {
        scene: beam,
        sets: vec![
            ("scene.resolution".into(), r.clone()),
            ("heterogeneity".into(), m.to_string()),
            ("loading.stop_force_fraction".into(), "0.05".to_string()),
        ]
        .into_iter()
        .chain(beam_set.iter().cloned())
        .collect(),
        label: format!("M = {} %", m * 100.0),
    };
    let initial = |m: f64, model: &str, extra: Vec<(String, String)>, label: String| {
        let mut sets = vec![
            ("scene.resolution".into(), r.clone()),
            ("heterogeneity".into(), m.to_string()),
            ("heterogeneity.model".into(), model.to_string()),
        ];
        sets.extend(extra);
        Spec {
            scene: plate,
            sets,
            label,
        }
    };
    let delta = 6.0 * 0.25e-3 / a.resolution;
    vec![
        (
            Figure::new(
                6,
                "Initial damage: the pre-broken bonds of each heterogeneity level and model",
            ),
            vec![
                initial(0.01, "bonds", vec![], "bonds, M = 1 %".into()),
                initial(0.025, "bonds", vec![], "bonds, M = 2.5 %".into()),
                initial(0.05, "bonds", vec![], "bonds, M = 5 %".into()),
                initial(0.10, "bonds", vec![], "bonds, M = 10 %".into()),
                initial(
                    0.05,
                    "correlated",
                    vec![("heterogeneity.correlation_length".into(), delta.to_string())],
                    "correlated, M = 5 %, λ = δ".into(),
                ),
                initial(
                    0.05,
                    "correlated",
                    vec![(
                        "heterogeneity.correlation_length".into(),
                        (4.0 * delta).to_string(),
                    )],
                    "correlated, M = 5 %, λ = 4δ".into(),
                ),
                initial(
                    0.05,
                    "weibull",
                    vec![("heterogeneity.weibull_shape".into(), "3".into())],
                    "weibull, M = 5 %, k = 3".into(),
                ),
            ],
            true,
        ),
        (
            Figure::new(9, "Beam, homogeneous: crack propagation"),
            vec![beam_run(0.0)],
            false,
        ),
        (
            Figure::new(10, "Beam, M = 2.5 %: crack propagation"),
            vec![beam_run(0.025)],
            false,
        ),
        (
            Figure::new(11, "Beam, M = 5 %: crack propagation"),
            vec![beam_run(0.05)],
            false,
        ),
        (
            Figure::new(13, "Plate, homogeneous, 0.5 MPa"),
            vec![plate_run(0.0, 0.5)],
            false,
        ),
        (
            Figure::new(14, "Plate, homogeneous, 1.0 MPa"),
            vec![plate_run(0.0, 1.0)],
            false,
        ),
        (
            Figure::new(15, "Plate, homogeneous, 2.0 MPa"),
            vec![plate_run(0.0, 2.0)],
            false,
        ),
        (
            Figure::new(16, "Plate, 1.0 MPa: (a) M = 2.5 %, (b) M = 5 %"),
            vec![plate_run(0.025, 1.0), plate_run(0.05, 1.0)],
            false,
        ),
        (
            Figure::new(17, "Plate, 2.0 MPa: (a) M = 2.5 %, (b) M = 5 %"),
            vec![plate_run(0.025, 2.0), plate_run(0.05, 2.0)],
            false,
        ),
    ]
}

/// Runs every figure's runs (in parallel) and writes the figures and the README into `--out`.
pub fn paper_figures(a: &PaperFigureArgs) -> Result<Vec<PathBuf>, Error> {
    if !["per-row", "traction"].contains(&a.body_force.as_str()) {
        return Err(Error::Usage(format!(
            "--body-force: `{}` is not per-row or traction",
            a.body_force
        )));
    }
    if let Some(bad) = a.beam_set.iter().find(|kv| !kv.contains('=')) {
        return Err(Error::Usage(format!(
            "--beam-set: `{bad}` is not KEY=VALUE"
        )));
    }
    // A bad key or value is refused by the first beam run's parameters (naming the key).
    let beam = find("three-point-bending");
    let mut p = beam.defaults();
    for (k, v) in a.beam_set.iter().filter_map(|kv| kv.split_once('=')) {
        p.set_text(k.trim(), v.trim())?;
    }
    let figs = figures(a);
    let mut done = Vec::new();
    for (figure, specs, initial) in figs {
        let seeds = |s: &Spec| {
            // A homogeneous run does not depend on the seed: seed 0 stands for all.
            if s.sets
                .iter()
                .any(|(k, v)| *k == "heterogeneity" && v != "0")
            {
                a.seed
            } else {
                0
            }
        };
        let runs: Vec<PanelRun> = specs
            .par_iter()
            .map(|s| panel(s, seeds(s), initial))
            .collect::<Result<_, _>>()?;
        done.push((figure, runs));
    }
    let settings = Settings {
        resolution: a.resolution,
        seed: a.seed,
        body_force: a.body_force.clone(),
        beam_set: a.beam_set.clone(),
    };
    Ok(write_figures(&a.out, &done, &settings)?)
}

/// The folder's README path (for the CLI's message).
pub fn readme(out: &Path) -> PathBuf {
    out.join("README.md")
}
