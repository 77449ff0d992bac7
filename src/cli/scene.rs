//! `pdstudy scene NAME --set key=value ...`: one run of one scene, a one-line summary, and
//! (with `--out`) a summary JSON, the force–displacement curve and snapshot figures.

use crate::measure::{CrackObserver, MetricSet, RunMetrics};
use crate::model::HeterogeneitySeed;
use crate::scene::run::{self as scene_run, RunOutcome};
use crate::scene::{RunRequest, SceneKind, SnapshotAt};
use std::fs;
use std::path::{Path, PathBuf};

pub struct SceneArgs {
    pub name: String,
    pub sets: Vec<String>,
    pub seed: u64,
    pub base_seed: u64,
    pub snapshots: Vec<String>,
    pub vtk: bool,
    pub out: Option<PathBuf>,
    pub list: bool,
    /// Metric names (empty: all).
    pub metrics: Vec<String>,
    /// Replace the outputs of an earlier run in `out`.
    pub overwrite: bool,
}

/// A run with its metrics.
pub struct SceneResult {
    pub outcome: RunOutcome,
    pub metrics: Option<RunMetrics>,
}

pub fn run_scene(args: &SceneArgs) -> anyhow::Result<SceneResult> {
    let kind = SceneKind::parse(&args.name)?;
    let mut params = kind.defaults();
    for s in &args.sets {
        let (k, v) = s
            .split_once('=')
            .ok_or_else(|| anyhow::anyhow!("--set {s}: expected KEY=VALUE"))?;
        params.set_text(k.trim(), v)?;
    }
    let snapshots = args
        .snapshots
        .iter()
        .map(|s| SnapshotAt::parse(s).map_err(|e| anyhow::anyhow!("--snapshot: {e}")))
        .collect::<anyhow::Result<Vec<_>>>()?;
    for w in crate::scene::warnings::warnings(kind, &params) {
        eprintln!("warning: {w}");
    }
    let wanted = if args.metrics.is_empty() {
        MetricSet::all()
    } else {
        MetricSet::parse(args.metrics.iter().map(|s| s.as_str()))
            .map_err(|e| anyhow::anyhow!("--metrics: {e}"))?
    };
    let has_crack = matches!(kind, SceneKind::NotchedPlate | SceneKind::ThreePointBending);
    let mut observer = CrackObserver::for_run(kind, &params, &wanted);
    let outcome = scene_run::run(RunRequest {
        scene: kind,
        params: &params,
        seed: HeterogeneitySeed {
            base_seed: args.base_seed,
            seed_index: args.seed,
        },
        snapshots,
        deadline: None,
        observer: observer
            .as_mut()
            .map(|o| o as &mut dyn crate::scene::Observer),
    })?;
    let metrics = has_crack.then(|| {
        RunMetrics::of(
            &outcome,
            observer.as_ref(),
            crate::measure::crack_threshold(&params),
        )
    });
    Ok(SceneResult { outcome, metrics })
}

pub fn run(args: &SceneArgs) -> anyhow::Result<()> {
    if args.list {
        let kind = SceneKind::parse(&args.name)?;
        let p = kind.defaults();
        for spec in p.specs() {
            let v = p
                .iter()
                .find(|(k, _)| *k == spec.key)
                .map_or("(derived)".to_string(), |(_, v)| v.to_string());
            println!("{:34} {:>14} {:6} {}", spec.key, v, spec.unit, spec.doc);
        }
        return Ok(());
    }
    if let Some(dir) = &args.out {
        if dir.join("summary.json").exists() && !args.overwrite {
            anyhow::bail!(
                "--out {}: holds the outputs of an earlier run; choose another folder or pass --overwrite",
                dir.display()
            );
        }
        fs::create_dir_all(dir).map_err(|e| {
            anyhow::anyhow!("--out {}: cannot create the folder: {e}", dir.display())
        })?;
    }
    let r = run_scene(args)?;
    println!("{}", summary_line(&args.name, &r.outcome));
    if let Some(m) = &r.metrics {
        println!("  {}", metrics_line(m));
    }
    if let Some(dir) = &args.out {
        write_outputs(dir, &args.name, &r, args.vtk)?;
        println!("wrote {}", dir.display());
    }
    Ok(())
}

/// steps, Δt, Δt_c, wall time, final damage, energy error.
pub fn summary_line(name: &str, o: &RunOutcome) -> String {
    let (mean_damage, cracked) = o.final_damage.as_ref().map_or((0.0, 0.0), |d| {
        let n = d.present.iter().filter(|p| **p).count().max(1) as f64;
        let c = d
            .load_damage
            .iter()
            .zip(&d.present)
            .filter(|(x, p)| **p && **x >= 0.4)
            .count() as f64;
        (d.mean_damage(), c / n)
    });
    let mut s = format!(
        "{name}: {} ({}), {} steps{}, dt {:.3e} s, dt_c {:.3e} s, dx/c_L {:.3e} s, wall {:.2} s, \
         damage {:.4} (initial {:.4}), cracked points {:.4}, energy error {:.2e}",
        o.status.name(),
        o.stop_reason,
        o.steps,
        if o.increments > 0 {
            format!(" in {} increments", o.increments)
        } else {
            String::new()
        },
        o.dt,
        o.dt_critical,
        o.dt_wave,
        o.wall_s,
        mean_damage,
        o.initial_damage,
        cracked,
        o.energy_error,
    );
    s += &format!(
        ", time: setup {:.2} s, solver {:.2} s, sampling {:.2} s, snapshots {:.2} s",
        o.profile.setup_s, o.profile.solver_s, o.profile.sampling_s, o.profile.snapshot_s
    );
    if let Some(p) = o.peak_load {
        s += &format!(
            ", peak load {p:.4} N at {:.4e} m",
            o.displacement_at_peak.unwrap_or(0.0)
        );
    }
    if let Some(v) = &o.validation {
        s += &format!(
            ", {} {:.6e} vs {:.6e} ({:+.3} %)",
            v.quantity,
            v.measured,
            v.expected,
            100.0 * v.error
        );
    }
    if let Some(m) = &o.message {
        s += &format!(" [{m}]");
    }
    s
}

fn opt(v: Option<f64>, scale: f64, unit: &str) -> String {
    v.map_or("–".to_string(), |x| format!("{:.4}{unit}", x * scale))
}

/// The crack metrics of a run on one line.
pub fn metrics_line(m: &RunMetrics) -> String {
    format!(
        "crack length {}, deflection {}, branches {}, branched {}, branching time {}, \
         asymmetry {}, max/mean crack speed {} / {} (c_R {})",
        opt(m.crack_length, 1e3, " mm"),
        opt(m.deflection_angle, 1.0, "°"),
        m.branch_count.map_or("–".into(), |b| b.to_string()),
        m.branched.map_or("–".into(), |b| b.to_string()),
        opt(m.branching_time, 1e6, " µs"),
        opt(m.asymmetry_index, 1.0, ""),
        opt(m.max_crack_speed, 1.0, " m/s"),
        opt(m.mean_crack_speed, 1.0, " m/s"),
        opt(m.rayleigh_speed, 1.0, " m/s"),
    )
}

fn write_outputs(dir: &Path, name: &str, r: &SceneResult, vtk: bool) -> anyhow::Result<()> {
    let o = &r.outcome;
    crate::report::snapshots::write(dir, name, o, vtk).map_err(|e| anyhow::anyhow!(e))?;
    let m = r.metrics.as_ref();
    let profile = serde_json::json!({
        "setup": o.profile.setup_s,
        "solver": o.profile.solver_s,
        "sampling": o.profile.sampling_s,
        "snapshots": o.profile.snapshot_s,
    });
    let summary = serde_json::json!({
        "scene": name,
        "crack_length_m": m.and_then(|m| m.crack_length),
        "deflection_angle_deg": m.and_then(|m| m.deflection_angle),
        "branch_count": m.and_then(|m| m.branch_count),
        "branched": m.and_then(|m| m.branched),
        "branching_time_s": m.and_then(|m| m.branching_time),
        "asymmetry_index": m.and_then(|m| m.asymmetry_index),
        "max_crack_speed_m_s": m.and_then(|m| m.max_crack_speed),
        "mean_crack_speed_m_s": m.and_then(|m| m.mean_crack_speed),
        "status": o.status.name(),
        "message": o.message,
        "stop_reason": o.stop_reason,
        "steps": o.steps,
        "increments": o.increments,
        "time_s": o.time,
        "dt": o.dt,
        "dt_critical": o.dt_critical,
        "dt_wave": o.dt_wave,
        "wall_s": o.wall_s,
        "profile_s": profile,
        "points": o.points,
        "bonds": o.bonds,
        "bond_updates_per_s": o.bond_updates_per_s,
        "threads": o.threads,
        "kinetic_J": o.energies.kinetic,
        "elastic_J": o.energies.elastic,
        "external_work_J": o.energies.external_work,
        "dissipated_J": o.energies.dissipated,
        "energy_error": o.energy_error,
        "initial_damage": o.initial_damage,
        "peak_load_N": o.peak_load,
        "displacement_at_peak_m": o.displacement_at_peak,
        "thickness_m": o.thickness,
        "validation": o.validation.as_ref().map(|v| serde_json::json!({
            "quantity": v.quantity, "measured": v.measured, "expected": v.expected, "error": v.error
        })),
    });
    write_atomic(
        &dir.join("summary.json"),
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    if !o.curve.is_empty() {
        let mut csv = String::from("displacement_m,force_N\n");
        for (d, f) in &o.curve {
            csv += &format!("{d:e},{f:e}\n");
        }
        write_atomic(&dir.join("force_displacement.csv"), csv.as_bytes())?;
    }
    Ok(())
}

/// Writes a file through a temporary name and a rename, so a reader never sees half a file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let tmp = path.with_extension("tmp");
    fs::write(&tmp, bytes).map_err(|e| anyhow::anyhow!("{}: {e}", tmp.display()))?;
    fs::rename(&tmp, path).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    Ok(())
}
