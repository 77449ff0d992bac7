//! The command line's arguments (clap derive). Nothing here runs anything.

use clap::{Args, Parser, Subcommand};
use pdstudy::pipeline::SceneRequest;
use pdstudy::study::OtherPhysics;
use std::path::PathBuf;

/// `pdstudy`.
#[derive(Parser)]
#[command(
    name = "pdstudy",
    version,
    about = "Monte-Carlo studies of crack propagation and branching with 2D bond-based peridynamics"
)]
pub struct Cli {
    /// Worker threads (default: all cores).
    #[arg(long, global = true)]
    pub threads: Option<usize>,
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand)]
pub enum Command {
    /// Bond updates per second of the force loop on the plate lattice (SPEC §9).
    Bench(BenchArgs),
    /// Run a study: every run of its grid, in parallel, resumable (skips stored runs).
    Run(RunArgs),
    /// Merge the stored runs of a study folder (all shards) into its tables.
    Collect {
        /// The study's output folder, e.g. results/demo.
        folder: PathBuf,
    },
    /// Run one scene directly and print a one-line summary.
    Scene(SceneArgs),
    /// Runs done, failed and remaining (per shard) and an ETA of a study folder.
    Status {
        /// The study's output folder, e.g. results/demo.
        folder: PathBuf,
        /// Shard count of the array (default: read from the stored runs).
        #[arg(long)]
        shards: Option<u64>,
    },
    /// Write the key reference and the metric list (reference.md, metrics.md) from the code.
    Docs {
        /// The folder they go to.
        #[arg(long, default_value = "docs")]
        out: PathBuf,
    },
    /// Regenerate the figures of the paper's §4 (Figs 6, 9–11, 13–17) with a README.
    PaperFigures(pdstudy::pipeline::PaperFigureArgs),
    /// Which code made the stored runs under a folder, from the records, as Markdown.
    Provenance {
        /// The folder to search for study folders, e.g. results.
        root: PathBuf,
        /// Write the page here (default: print it).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// `pdstudy bench`.
#[derive(Args)]
pub struct BenchArgs {
    /// Time steps per measurement.
    #[arg(long, default_value_t = 100)]
    pub steps: u64,
    /// Lattice columns.
    #[arg(long, default_value_t = 400)]
    pub nx: usize,
    /// Lattice rows.
    #[arg(long, default_value_t = 200)]
    pub ny: usize,
    /// Horizon factor m = δ/Δx.
    #[arg(long, default_value_t = 6.0)]
    pub m: f64,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// Micromodulus kernel: quadratic, constant (PMB) or conical.
    #[arg(long, default_value = "quadratic")]
    pub kernel: String,
    /// Alternating 1-thread / all-thread rounds; the best of each is reported.
    #[arg(long, default_value_t = 5)]
    pub rounds: u64,
    /// Force loop: exact (correctly rounded, the default of runs) or fast (issue 19).
    #[arg(long = "loop", default_value = "exact")]
    pub force_loop: String,
    /// Also build and time the C half-stencil reference in this folder (../shared/bench)
    /// right after, and print the ratio.
    #[arg(long)]
    pub reference: Option<PathBuf>,
}

/// `pdstudy run`.
#[derive(Args)]
pub struct RunArgs {
    /// The study file (TOML).
    pub study: PathBuf,
    /// Print the expanded plan and its estimated cost, run nothing.
    #[arg(long)]
    pub dry_run: bool,
    /// Run only shard i of N (1-based), e.g. 2/8; default from SLURM_ARRAY_* when set.
    #[arg(long)]
    pub shard: Option<String>,
    /// Run again, with this binary, the stored runs made by other physics (another physics
    /// fingerprint, or none recorded); without this or --keep-stale such runs stop the study.
    #[arg(long, conflicts_with = "keep_stale")]
    pub rerun_stale: bool,
    /// Keep the stored runs made by other physics as they are; the tables' metadata and
    /// `runs.parquet` (columns commit, physics) record which runs they are.
    #[arg(long)]
    pub keep_stale: bool,
}

impl RunArgs {
    /// What to do with stored runs of other physics.
    pub fn other_physics(&self) -> OtherPhysics {
        match (self.rerun_stale, self.keep_stale) {
            (true, _) => OtherPhysics::Rerun,
            (_, true) => OtherPhysics::Keep,
            _ => OtherPhysics::Refuse,
        }
    }
}

/// `pdstudy scene`: the pipeline's request (its fields are the flags) and `--list`.
#[derive(Args)]
pub struct SceneArgs {
    /// The run to do.
    #[command(flatten)]
    pub request: SceneRequest,
    /// List the scene's parameters and their defaults, then exit.
    #[arg(long)]
    pub list: bool,
}
