//! The `stickwhirl` binary: a thin layer over the library's `cli` module.

use clap::Parser;

fn main() -> std::process::ExitCode {
    let cli = stickwhirl::cli::Cli::parse();
    match stickwhirl::cli::run(cli) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            let message = format!("{e:#}");
            eprintln!("error: {}", stickwhirl::cli::out::printable(&message));
            std::process::ExitCode::FAILURE
        }
    }
}
