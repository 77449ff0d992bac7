//! The `pdstudy` command line.

use clap::{Parser, Subcommand};
use pdstudy::bench::{self, BenchConfig};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "pdstudy",
    version,
    about = "Monte-Carlo studies of crack propagation and branching with 2D bond-based peridynamics"
)]
struct Cli {
    /// Worker threads (default: all cores).
    #[arg(long, global = true)]
    threads: Option<usize>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Bond updates per second of the force loop on the plate lattice (SPEC §9).
    Bench {
        /// Time steps per measurement.
        #[arg(long, default_value_t = 100)]
        steps: u64,
        #[arg(long, default_value_t = 400)]
        nx: usize,
        #[arg(long, default_value_t = 200)]
        ny: usize,
        /// Horizon factor m = δ/Δx.
        #[arg(long, default_value_t = 6.0)]
        m: f64,
        /// Print one JSON object instead of text.
        #[arg(long)]
        json: bool,
        /// Micromodulus kernel: quadratic, constant (PMB) or conical.
        #[arg(long, default_value = "quadratic")]
        kernel: String,
        /// Alternating 1-thread / all-thread rounds; the best of each is reported.
        #[arg(long, default_value_t = 5)]
        rounds: u64,
        /// Also build and time the C half-stencil reference in this folder (../shared/bench)
        /// right after, and print the ratio.
        #[arg(long)]
        reference: Option<std::path::PathBuf>,
    },
    /// Run a study: every run of its grid, in parallel, resumable (skips stored runs).
    Run {
        /// The study file (TOML).
        study: std::path::PathBuf,
        /// Print the expanded plan and its estimated cost, run nothing.
        #[arg(long)]
        dry_run: bool,
        /// Run only shard i of N (1-based), e.g. 2/8; default from SLURM_ARRAY_* when set.
        #[arg(long)]
        shard: Option<String>,
    },
    /// Merge the stored runs of a study folder (all shards) into its tables.
    Collect {
        /// The study's output folder, e.g. results/demo.
        folder: std::path::PathBuf,
    },
    /// Run one scene directly and print a one-line summary.
    Scene {
        /// notched-plate, three-point-bending, tension-plate or wave.
        name: String,
        /// Override a parameter, e.g. --set load=2e6 --set heterogeneity=0.05.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Seed index of the heterogeneity draws.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Base seed of the heterogeneity draws.
        #[arg(long, default_value_t = 1)]
        base_seed: u64,
        /// Snapshot at a step (1200), a time (41.3us, 4e-5s) or `final`; repeatable.
        #[arg(long = "snapshot", value_name = "WHEN")]
        snapshots: Vec<String>,
        /// Also write VTK files of the snapshots (for ParaView).
        #[arg(long)]
        vtk: bool,
        /// Output folder for the summary, curves and figures.
        #[arg(long)]
        out: Option<std::path::PathBuf>,
        /// List the scene's parameters and their defaults, then exit.
        #[arg(long)]
        list: bool,
        /// Metrics to compute, comma-separated (default: all).
        #[arg(long, value_delimiter = ',')]
        metrics: Vec<String>,
        /// Replace the outputs of an earlier run in --out.
        #[arg(long)]
        overwrite: bool,
    },
}

/// Panics are internal errors: print one plain line, no backtrace (RUST_BACKTRACE is set on
/// the machines this runs on, and a backtrace is not a message). A closed stdout (`| head`)
/// ends the program quietly, as for any command-line tool.
fn install_panic_hook() {
    std::panic::set_hook(Box::new(|info| {
        let msg = info
            .payload()
            .downcast_ref::<String>()
            .map(|s| s.as_str())
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("panic");
        if msg.contains("Broken pipe") {
            std::process::exit(0);
        }
        let at = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        eprintln!("internal error: {msg}{at}");
    }));
}

fn main() -> ExitCode {
    install_panic_hook();
    let cli = Cli::parse();
    if let Some(n) = cli.threads {
        if n == 0 {
            eprintln!("error: --threads: must be at least 1");
            return ExitCode::from(2);
        }
        if let Err(e) = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
        {
            eprintln!("error: --threads: {e}");
            return ExitCode::from(2);
        }
    }
    let command_line: Vec<String> = std::env::args().collect();
    let command_line = command_line.join(" ");
    let finish = |r: Result<(), pdstudy::cli::study::CliError>| match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(pdstudy::cli::study::CliError::User(e)) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
        Err(pdstudy::cli::study::CliError::Failed(e)) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    };
    match cli.command {
        Command::Run {
            study,
            dry_run,
            shard,
        } => finish(pdstudy::cli::study::run(&pdstudy::cli::study::RunArgs {
            study,
            dry_run,
            shard,
            command_line,
        })),
        Command::Collect { folder } => {
            finish(pdstudy::cli::study::collect_cmd(&folder, &command_line))
        }
        Command::Scene {
            name,
            sets,
            seed,
            base_seed,
            snapshots,
            vtk,
            out,
            list,
            metrics,
            overwrite,
        } => {
            let req = pdstudy::cli::scene::SceneArgs {
                name,
                sets,
                seed,
                base_seed,
                snapshots,
                vtk,
                out,
                list,
                metrics,
                overwrite,
            };
            match pdstudy::cli::scene::run(&req) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Command::Bench {
            steps,
            nx,
            ny,
            m,
            json,
            kernel,
            rounds,
            reference,
        } => {
            let Some(kernel) = pdstudy::model::Kernel::parse(&kernel) else {
                eprintln!("error: --kernel: `{kernel}` is not one of quadratic, constant, conical");
                return ExitCode::from(2);
            };
            let cfg = BenchConfig {
                nx,
                ny,
                horizon_factor: m,
                steps,
                kernel,
                rounds,
            };
            let result = bench::run(&cfg);
            let c_ref = match (&result, &reference) {
                (Ok(_), Some(dir)) => match bench::reference(dir, &cfg) {
                    Ok(b) => Some(b),
                    Err(e) => {
                        eprintln!("error: --reference: {e}");
                        return ExitCode::from(2);
                    }
                },
                _ => None,
            };
            match result {
                Ok(r) if json => {
                    let mut v = serde_json::to_value(&r).expect("plain data");
                    if let Some(c) = c_ref {
                        v["reference_bups"] = c.into();
                        v["ratio_to_reference"] = (r.bups_single / c).into();
                    }
                    println!("{v}");
                    ExitCode::SUCCESS
                }
                Ok(r) => {
                    println!(
                        "plate lattice {}x{} m={} ({} points, {} directed bonds/step), {} steps, isa {}",
                        nx, ny, m, r.points, r.bonds, r.steps, r.isa
                    );
                    println!(
                        "  1 thread : {:.3e} bond updates/s (best of {} rounds; median {:.3e})",
                        r.bups_single, r.rounds, r.bups_single_median
                    );
                    println!(
                        "  {} threads: {:.3e} bond updates/s (median {:.3e}); speed-up {:.2} best/best, {:.2} median/median, parallel efficiency {:.0} %",
                        r.threads,
                        r.bups_all,
                        r.bups_all_median,
                        r.bups_all / r.bups_single,
                        r.bups_all_median / r.bups_single_median,
                        100.0 * r.parallel_efficiency
                    );
                    if let Some(c) = c_ref {
                        println!(
                            "  C half-stencil reference, same lattice, just after: {c:.3e} bond updates/s; pdstudy 1 thread / C = {:.2}",
                            r.bups_single / c
                        );
                    }
                    println!(
                        "  memory   : {:.2} bytes of bond state per bond, {:.2} bytes of all solver arrays per bond",
                        r.bytes_per_bond, r.total_bytes_per_bond
                    );
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(2)
                }
            }
        }
    }
}
