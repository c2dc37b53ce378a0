//! The command line: clap definitions and the commands, each a thin layer over the library.
//!
//! Every command that computes writes a machine-readable file (CSV/YAML) when asked and
//! prints a human summary on stdout; progress goes to stderr, only when it is a terminal.

mod analytics;
mod continue_cmd;
mod curve;
mod diagram;
mod map;
pub mod out;
mod simulate;
mod sweep;
mod table;

use crate::session::{self, Session};
use anyhow::Context;
use clap::{Parser, Subcommand};
use std::io::Write;
use std::path::{Path, PathBuf};

pub use analytics::{AnalyticsArgs, CheckArgs, analytics, check_command};
pub use continue_cmd::{ContinueArgs, continue_command};
pub use curve::{CurveArgs, curve_command};
pub use diagram::{DiagramArgs, diagram};
pub use map::{MapArgs, map_command};
pub use simulate::{SimulateArgs, simulate};
pub use sweep::{SweepArgs, sweep_command};
pub use table::{Align, Table, TableFormat};

/// stickwhirl — bifurcation analysis of the Stick-slip Whirl Model of drillstring dynamics
/// (Leine, van Campen & Keultjes, J. Vib. Acoust. 2002).
///
/// Without a command, opens the lab notebook (a terminal UI) on the session; when not run
/// in a terminal it prints a summary of the session instead.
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
    /// Continue a periodic motion that a simulation settles onto, both ways in ω.
    Continue(ContinueArgs),
    /// Follow a bifurcation of an equilibrium figure in a second parameter, ω free.
    Curve(CurveArgs),
    /// Map the attractors over ω and a second parameter (rows of sweeps); shards, Slurm.
    Map(MapArgs),
}

/// Size and font of a written SVG figure (every command that writes one takes these).
#[derive(Clone, Copy, Debug, clap::Args)]
pub struct FigureArgs {
    /// Width of the SVG figure on paper [mm] (85 fits one column of a two-column article).
    #[arg(long, value_name = "MM", default_value_t = 170.0)]
    pub width_mm: f64,
    /// Height of the SVG figure on paper [mm].
    #[arg(long, value_name = "MM", default_value_t = 120.0)]
    pub height_mm: f64,
    /// Size of the SVG figure's text [pt].
    #[arg(long, value_name = "PT", default_value_t = 9.0)]
    pub font_pt: f64,
}

impl FigureArgs {
    /// The style, or which flag is out of range.
    pub fn style(&self) -> anyhow::Result<crate::plot::FigureStyle> {
        crate::plot::FigureStyle::new(self.width_mm, self.height_mm, self.font_pt)
            .map_err(anyhow::Error::msg)
    }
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

/// Check the output files of a command before any work, so that a bad path (a folder,
/// a missing folder, `/proc/x.csv`, a read-only place) is reported at once and by its
/// flag, not after the whole computation.
pub(crate) fn check_outputs(outputs: &[(&str, Option<&Path>)]) -> anyhow::Result<()> {
    for (flag, path) in outputs {
        if let Some(path) = path {
            check_output(flag, path)?;
        }
    }
    Ok(())
}

fn check_output(flag: &str, path: &Path) -> anyhow::Result<()> {
    let shown = path.display();
    if path.is_dir() {
        anyhow::bail!("{flag} {shown}: is a folder; give a file name");
    }
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !dir.is_dir() {
        anyhow::bail!(
            "{flag} {shown}: the folder {} does not exist",
            dir.display()
        );
    }
    if path.exists() {
        // Opened for appending: nothing of the file changes until the real write.
        std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .with_context(|| format!("{flag} {shown}: cannot be written"))?;
        return Ok(());
    }
    // A probe file beside the target, removed at once.
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
    let probe = dir.join(format!(
        ".{}.probe-{}",
        name.unwrap_or_default(),
        std::process::id()
    ));
    std::fs::File::create(&probe).with_context(|| format!("{flag} {shown}: cannot be created"))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// Entry point of the binary.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    let Some(command) = cli.command else {
        notebook(cli.session)?;
        return out::finish();
    };
    let session = session(cli.session.as_deref())?;
    match command {
        Command::Simulate(args) => simulate(&session, &args),
        Command::Diagram(args) => diagram(&session, &args),
        Command::Analytics(args) => analytics(&session, &args),
        Command::Check(args) => check_command(&session, &args),
        Command::Sweep(args) => sweep_command(&session, &args),
        Command::Continue(args) => continue_command(&session, &args),
        Command::Curve(args) => curve_command(&session, cli.session.as_deref(), &args),
        Command::Map(args) => map_command(&session, cli.session.as_deref(), &args),
    }?;
    out::finish()
}

/// No command: the notebook in a terminal; in a pipe or CI (no terminal on stdin and
/// stdout), a summary and how to get the notebook, so nothing waits for keys forever. In
/// the notebook a file that fails to load is reported on screen, not here.
fn notebook(path: Option<PathBuf>) -> anyhow::Result<()> {
    use std::io::IsTerminal;
    let path = path.or_else(|| {
        let d = PathBuf::from(session::DEFAULT_SESSION);
        d.exists().then_some(d)
    });
    if std::io::stdin().is_terminal() && std::io::stdout().is_terminal() {
        return crate::tui::run(path);
    }
    let session = &session(path.as_deref())?;
    let mut out = out::stdout();
    let figures: Vec<String> = session.figures.keys().map(|k| k.to_string()).collect();
    let _ = writeln!(
        out,
        "stickwhirl: session `{}` ({}){}",
        session.name,
        path.as_deref()
            .map(|p| p.display().to_string())
            .unwrap_or_else(|| "built in".into()),
        if session.description.is_empty() {
            String::new()
        } else {
            format!(": {}", session.description)
        }
    );
    let _ = writeln!(
        out,
        "  omega = {} rad/s, continuation up to omega_max = {} rad/s; stored figures: {}; {} notes, {} bookmarks",
        session.omega,
        session.continuation.omega_max,
        if figures.is_empty() {
            "none".to_string()
        } else {
            figures.join(", ")
        },
        session.notes.len(),
        session.bookmarks.len()
    );
    let _ = writeln!(
        out,
        "Not a terminal, so the notebook is not opened. Run `stickwhirl [--session FILE]` in a terminal for the notebook (? shows its keys); `stickwhirl --help` lists the commands (simulate, diagram, continue, sweep, map, curve, analytics, check)."
    );
    Ok(())
}
