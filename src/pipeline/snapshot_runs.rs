//! The field figures of a study (the paper's nephogram sequences): for every grid point, the
//! runs of the seed with the median and of the seed with the largest |deflection| (one run for
//! a deterministic point) are run again with the study's snapshots — runs are deterministic, so
//! a rerun is the same run — and drawn as one multi-panel figure each, in
//! `figures/snapshots/<grid point>/`. A figure already there is not redone (resume), and
//! nothing is run without `[output] snapshots`.

use crate::pipeline::Notice;
use crate::record::RunRecord;
use crate::report::snapshots::{Caption, grid_point_dir, run_figure};
use crate::scene::RunRequest;
use crate::study::{Plan, StudyFile};
use rayon::prelude::*;
use std::path::PathBuf;

/// The metric that picks the seeds shown: the paper's figures are about the crack's path.
const BY: [&str; 2] = ["abs_deflection", "crack_length"];

/// One figure run: the grid point, the seed, why it is shown, where it goes.
struct FigureRun {
    point: usize,
    seed_index: u64,
    role: String,
    path: PathBuf,
}

/// The seeds to show at one grid point: (seed index, role) — the median and the largest of the
/// metric over the distinct `ok` runs (one entry when they coincide or the point is
/// deterministic).
fn chosen(recs: &[&RunRecord], deterministic: bool, metric: Option<&str>) -> Vec<(u64, String)> {
    let ok: Vec<&RunRecord> = recs
        .iter()
        .copied()
        .filter(|r| r.is_ok() && r.copy_of.is_none())
        .collect();
    if deterministic {
        return ok
            .first()
            .map_or(Vec::new(), |r| vec![(r.seed_index, "the run".into())]);
    }
    let Some(metric) = metric else {
        return ok
            .first()
            .map_or(Vec::new(), |r| vec![(r.seed_index, "seed 0".into())]);
    };
    let mut v: Vec<(f64, u64)> = ok
        .iter()
        .filter_map(|r| r.value(metric).map(|x| (x, r.seed_index)))
        .collect();
    if v.is_empty() {
        // No run defines the metric (e.g. no crack longer than δ yet): show the first run.
        return ok.first().map_or(Vec::new(), |r| {
            vec![(r.seed_index, format!("seed {}", r.seed_index))]
        });
    }
    v.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let n = v.len();
    let median = v[(n - 1) / 2];
    let largest = v[n - 1];
    let what = if metric == "abs_deflection" {
        "|deflection|"
    } else {
        "crack length"
    };
    let mut out = vec![(median.1, format!("median {what} of {n} seeds"))];
    if largest.1 != median.1 {
        out.push((largest.1, format!("largest {what} of {n} seeds")));
    }
    out
}

/// Runs and draws the figure runs of every grid point that has none yet; returns how many were
/// drawn.
pub(crate) fn draw_snapshots(
    study: &StudyFile,
    plan: &Plan,
    recs: &[Option<RunRecord>],
    notify: &(dyn Fn(Notice) + Sync),
) -> usize {
    let o = &study.output_options;
    if o.snapshots.is_empty() || !o.figures {
        return 0;
    }
    let metric = BY.iter().copied().find(|m| study.metrics.contains(m));
    let mut todo = Vec::new();
    for p in &plan.points {
        let mine: Vec<&RunRecord> = plan
            .runs
            .iter()
            .zip(recs)
            .filter(|(r, _)| r.point == p.index)
            .filter_map(|(_, rec)| rec.as_ref())
            .collect();
        let dir = grid_point_dir(&study.output, &p.values);
        for (seed_index, role) in chosen(&mine, p.deterministic, metric) {
            let tag = role
                .split_whitespace()
                .next()
                .unwrap_or("run")
                .replace(' ', "-");
            let path = dir.join(format!("{tag}-seed{seed_index}.{}", o.figure_format));
            if !path.exists() {
                todo.push(FigureRun {
                    point: p.index,
                    seed_index,
                    role,
                    path,
                });
            }
        }
    }
    todo.par_iter()
        .filter(|f| {
            let p = &plan.points[f.point];
            let req = RunRequest {
                params: &p.params,
                seed: crate::model::HeterogeneitySeed {
                    base_seed: study.base_seed,
                    seed_index: f.seed_index,
                },
                snapshots: o.snapshots.clone(),
                deadline: None,
                observer: None,
            };
            let caption = Caption {
                scene: study.scene.name(),
                grid: &p.values,
                seed: Some(f.seed_index),
                deterministic: p.deterministic,
                role: &f.role,
            };
            let drawn = study
                .scene
                .run(req)
                .map_err(|e| e.to_string())
                .and_then(|out| {
                    let sub = crate::report::present::scene_line(study);
                    run_figure(&out, &caption, &sub, &f.path).map_err(|e| e.to_string())
                });
            match drawn {
                Ok(d) => d,
                Err(e) => {
                    notify(Notice::Warning(format!(
                        "snapshot figure {}: {e}",
                        f.path.display()
                    )));
                    false
                }
            }
        })
        .count()
}
