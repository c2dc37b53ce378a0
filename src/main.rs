//! The `stickwhirl` binary: a thin layer over the library's `cli` module.

use clap::Parser;

fn main() -> std::process::ExitCode {
    let cli = stickwhirl::cli::Cli::parse();
    match stickwhirl::cli::run(cli) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
