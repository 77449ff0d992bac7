//! `pdstudy status FOLDER` and `pdstudy provenance ROOT`: what they print.

use crate::cli::Failure;
use pdstudy::pipeline::{self, Counts};
use std::path::Path;

/// Seconds as `1 h 02 min`, `3 min 20 s` or `12 s`.
fn duration(s: f64) -> String {
    let s = s.round() as u64;
    match s {
        0..60 => format!("{s} s"),
        60..3600 => format!("{} min {:02} s", s / 60, s % 60),
        _ => format!("{} h {:02} min", s / 3600, (s % 3600) / 60),
    }
}

fn line(c: &Counts) -> String {
    let eta = match (c.remaining, c.eta_s) {
        (0, _) => "done".to_string(),
        (_, Some(s)) => format!("ETA {}", duration(s)),
        (_, None) => "ETA unknown (no stored run to time)".to_string(),
    };
    format!(
        "{} done ({} ok, {} failed), {} remaining of {} runs; {eta}",
        c.ok + c.failed,
        c.ok,
        c.failed,
        c.remaining,
        c.planned
    )
}

/// `pdstudy status`.
pub fn status(folder: &Path, shards: Option<u64>) -> Result<(), Failure> {
    let s = pipeline::status(folder, shards)?;
    println!("{} ({}): {}", s.study, folder.display(), line(&s.total));
    if let Some(n) = s.shards {
        for c in &s.per_shard {
            println!("  shard {}/{n}: {}", c.shard.unwrap_or(0), line(c));
        }
    }
    if let Some(w) = s.mean_wall_s {
        println!(
            "  timing: {:.2} s per stored run on average, {} run(s) at a time per shard{}",
            w,
            s.threads,
            if s.shards.is_some() {
                "; the shards run side by side, the ETA is the slowest shard's"
            } else {
                ""
            }
        );
    }
    for w in &s.waiting {
        println!("  not planned yet: {w}");
    }
    for (p, n) in &s.code {
        let mark = if p.is_current() {
            " (this binary's physics)"
        } else {
            ""
        };
        println!("  code: {n} runs by {p}{mark}");
    }
    if s.other_physics > 0 {
        println!(
            "  {} stored run(s) were made by other physics than this binary's: `pdstudy run` \
             stops on them until given --rerun-stale or --keep-stale",
            s.other_physics
        );
    }
    if s.stale > 0 {
        println!(
            "  {} stored record(s) belong to an older version of the study file",
            s.stale
        );
    }
    Ok(())
}

/// `pdstudy provenance ROOT [--out FILE]`.
pub fn provenance(root: &Path, out: Option<&Path>) -> Result<(), Failure> {
    let report = pipeline::provenance(root)?;
    let md = pipeline::provenance_markdown(root, &report);
    match out {
        Some(path) => {
            pdstudy::common::write_atomic(path, md.as_bytes())
                .map_err(|e| Failure::from(pipeline::Error::from(e)))?;
            println!("wrote {}", path.display());
        }
        None => print!("{md}"),
    }
    Ok(())
}
