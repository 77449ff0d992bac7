//! The `pdstudy` binary: the command line of [`pdstudy`] (see `cli/`).

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
