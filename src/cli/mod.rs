//! The `pdstudy` command line: argument structs ([`args`]) and what each subcommand prints.
//! Everything else is the library's; this module parses, calls [`pdstudy::pipeline`] and
//! prints. Exit codes: 0 done, 2 the user's input was refused (bad file, key, value, flag or
//! `PDSTUDY_ISA`), 1 an I/O or internal failure.

mod args;
mod bench;
mod progress;
mod run;
mod scene;
mod status;

use args::{Cli, Command};
use clap::Parser;
use std::process::ExitCode;

/// How a command failed: the user's input (exit 2) or anything else (exit 1).
pub enum Failure {
    /// Bad input: file, key, value or flag.
    User(String),
    /// I/O or internal failure.
    Failed(String),
}

impl From<pdstudy::pipeline::Error> for Failure {
    fn from(e: pdstudy::pipeline::Error) -> Failure {
        if e.is_user_error() {
            Failure::User(e.to_string())
        } else {
            Failure::Failed(e.to_string())
        }
    }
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

/// `pdstudy docs`: writes the generated documentation into `out`.
fn docs(out: &std::path::Path) -> Result<(), Failure> {
    std::fs::create_dir_all(out)
        .map_err(|e| Failure::Failed(format!("cannot create {}: {e}", out.display())))?;
    for (name, text) in pdstudy::pipeline::generated_docs() {
        let path = out.join(name);
        pdstudy::common::write_atomic(&path, text.as_bytes())
            .map_err(|e| Failure::Failed(e.to_string()))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// Parses the command line, runs the subcommand, prints, and returns the exit code.
pub fn main() -> ExitCode {
    install_panic_hook();
    let cli = Cli::parse();
    // PDSTUDY_ISA caps the instruction set of every run; a value this CPU cannot honour is
    // refused here, so the library's fallback (`Isa::selected`) never picks one silently.
    if let Err(e) = pdstudy::solver::Isa::from_env() {
        eprintln!("error: {e}");
        return ExitCode::from(2);
    }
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
    let result = match cli.command {
        Command::Run(a) => run::run_file(&a, &command_line),
        Command::Collect { folder } => run::collect(&folder, &command_line),
        Command::Scene(a) => scene::scene(&a),
        Command::Bench(a) => bench::bench(&a),
        Command::Status { folder, shards } => status::status(&folder, shards),
        Command::Docs { out } => docs(&out),
        Command::Provenance { root, out } => status::provenance(&root, out.as_deref()),
        Command::PaperFigures(a) => pdstudy::pipeline::paper_figures(&a)
            .map(|w| {
                for p in w {
                    println!("wrote {}", p.display());
                }
            })
            .map_err(Failure::from),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::User(e)) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
        Err(Failure::Failed(e)) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}
