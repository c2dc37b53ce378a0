//! The command line: clap definitions and the commands, each a thin layer over the library.
//!
//! Every command that computes writes a machine-readable file (CSV/YAML) when asked and
//! prints a human summary on stdout; progress goes to stderr, only when it is a terminal.

mod analytics;
mod diagram;
mod simulate;
mod sweep;

use crate::session::{self, Session};
use anyhow::Context;
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};

pub use analytics::{AnalyticsArgs, CheckArgs, analytics, check_command};
pub use diagram::{DiagramArgs, diagram};
pub use simulate::{SimulateArgs, simulate};
pub use sweep::{SweepArgs, sweep_command};

/// stickwhirl — bifurcation analysis of the Stick-slip Whirl Model of drillstring dynamics
/// (Leine, van Campen & Keultjes, J. Vib. Acoust. 2002).
///
/// Without a command, runs a default simulation of the paper's set-up and says what it did.
#[derive(Debug, Parser)]
#[command(name = "stickwhirl", version, about, long_about)]
pub struct Cli {
    /// Session file with the parameters (default: sessions/leine2002.yaml if present,
    /// else the paper's Appendix C values built in).
    #[arg(long, global = true, value_name = "FILE")]
    pub session: Option<PathBuf>,
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Integrate the model in time, exactly through its discontinuities.
    Simulate(SimulateArgs),
    /// Compute one of the paper's bifurcation diagrams.
    Diagram(DiagramArgs),
    /// The closed-form results (Sections 7.2–7.4) for the session's parameters.
    Analytics(AnalyticsArgs),
    /// Check every closed form against the continuation; non-zero exit on a failure.
    Check(CheckArgs),
    /// Sweep ω quasi-statically up and down; classify each step, find and match the jumps.
    Sweep(SweepArgs),
}

/// The session a command works on: the given file, else the shipped default, else the
/// built-in paper set-up.
pub fn session(path: Option<&Path>) -> anyhow::Result<Session> {
    match path {
        Some(p) => session::load(p)
            .with_context(|| "the session could not be opened; check the file named above"),
        None if Path::new(session::DEFAULT_SESSION).exists() => {
            Ok(session::load(Path::new(session::DEFAULT_SESSION))?)
        }
        None => Ok(Session::leine2002()),
    }
}

/// Entry point of the binary.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    let session = session(cli.session.as_deref())?;
    match cli.command {
        Some(Command::Simulate(args)) => simulate(&session, &args),
        Some(Command::Diagram(args)) => diagram(&session, &args),
        Some(Command::Analytics(args)) => analytics(&session, &args),
        Some(Command::Check(args)) => check_command(&session, &args),
        Some(Command::Sweep(args)) => sweep_command(&session, &args),
        None => simulate::default_run(&session),
    }
}
