//! `stickwhirl continue`: a periodic attractor found by simulation, continued both ways in
//! ω as a branch of the diagram (see [`crate::diagram::seed`]).

use crate::diagram::fig7::PeriodicSettings;
use crate::diagram::seed;
use crate::diagram::{Figure, YAxis};
use crate::session::Session;
use crate::sweep::{Direction, Sweep};
use anyhow::{Context, bail};
use clap::Args;
use nalgebra::SVector;
use std::io::Write;
use std::path::PathBuf;

/// Continue a periodic motion of the full model that a simulation settles onto.
///
/// Integrates the Stick-slip Whirl Model at ω from the initial state (or from a stored
/// sweep step's end state) for --t-settle seconds, reads the motion on the section
/// dφ/dt = 0.03 in polar coordinates, converges the shooting problem from it (its period
/// must agree with the simulated one), and continues that orbit both ways in ω: the
/// branch, its pieces by event structure, its bifurcations (located) and the
/// period-doubled branches of its flips, in the diagram's YAML schema.
#[derive(Clone, Debug, Args)]
pub struct ContinueArgs {
    /// Which model (only the full model has attractors that are continued from a seed).
    #[arg(long, value_enum, default_value_t = SeedModel::Full)]
    pub model: SeedModel,
    /// Rotary-table speed ω [rad/s] of the simulation (with --from-sweep: of the step).
    #[arg(long, value_name = "W")]
    pub omega: f64,
    /// Start state in stationary coordinates: `name=value` pairs of x, y, xdot, ydot, phi,
    /// phidot (unnamed ones 0) or all six in order.
    #[arg(long, value_name = "STATE", conflicts_with = "from_sweep")]
    pub initial: Option<String>,
    /// Start from the end state of the step at --omega of this sweep file (as
    /// `stickwhirl sweep --yaml` writes it).
    #[arg(long, value_name = "SWEEP.yaml")]
    pub from_sweep: Option<PathBuf>,
    /// Which direction's step of the sweep (default: up, else down).
    #[arg(long, value_enum, requires = "from_sweep")]
    pub direction: Option<SweepDirection>,
    /// How long to simulate before reading the attractor [s].
    #[arg(long, value_name = "T", default_value_t = 400.0)]
    pub t_settle: f64,
    /// YAML file of the branch: its points, pieces and bifurcations (the diagram's schema).
    #[arg(long, value_name = "FILE")]
    pub yaml: Option<PathBuf>,
    /// SVG file of the branch.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum SeedModel {
    /// The Stick-slip Whirl Model (9.1).
    Full,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum SweepDirection {
    Up,
    Down,
}

/// `stickwhirl continue`.
pub fn continue_command(session: &Session, a: &ContinueArgs) -> anyhow::Result<()> {
    if !(a.omega.is_finite() && a.omega > 0.0) {
        bail!("--omega = {} must be a finite number > 0", a.omega);
    }
    if !(a.t_settle.is_finite() && a.t_settle >= 0.0 && a.t_settle <= 1e5) {
        bail!("--t-settle = {} must lie in [0, 1e5] s", a.t_settle);
    }
    super::check_outputs(&[("--yaml", a.yaml.as_deref()), ("--svg", a.svg.as_deref())])?;
    let z0 = start_state(a)?;
    let fig = compute(session, a.omega, z0, a.t_settle)?;
    let mut out = super::out::stdout();
    super::diagram::print(&fig, super::table::TableFormat::Text, &mut out)
        .context("writing to stdout")?;
    if let Some(path) = &a.yaml {
        let text = yaml_serde::to_string(&fig).context("serialising the branch")?;
        crate::session::write_atomically(path, text.as_bytes())
            .with_context(|| format!("--yaml: writing {}", path.display()))?;
        writeln!(out, "wrote {}", path.display())?;
    }
    if let Some(path) = &a.svg {
        crate::plot::figure_svg(&fig, path, &crate::plot::FigureStyle::default())
            .with_context(|| "--svg")?;
        writeln!(out, "wrote {}", path.display())?;
    }
    Ok(())
}

/// The seeded branch as a figure of its own.
pub fn compute(
    session: &Session,
    omega: f64,
    z0: SVector<f64, 6>,
    t_settle: f64,
) -> anyhow::Result<Figure> {
    let s = PeriodicSettings {
        omega_max: session.continuation.omega_max,
        ..PeriodicSettings::default()
    };
    let mut fig = Figure {
        figure: 0,
        title: format!("Periodic branch through the attractor at omega = {omega} rad/s"),
        x_label: "omega [rad/s]".into(),
        y_label: "max r [m]".into(),
        y_axis: YAxis::Radius,
        window: None,
        branches: Vec::new(),
        bifurcations: Vec::new(),
    };
    let found = seed::continue_into(&session.params, &s, &mut fig, omega, z0, t_settle)?;
    eprintln!(
        "seed at omega = {omega}: {} return(s) per period, simulated period {:.10} s",
        found.returns, found.simulated_period
    );
    Ok(fig)
}

fn start_state(a: &ContinueArgs) -> anyhow::Result<SVector<f64, 6>> {
    if let Some(path) = &a.from_sweep {
        // Through the sessions' input gate: a bounded read of a regular file only, and
        // YAML nesting counted before parsing.
        use crate::session::{MAX_FILE_BYTES, MAX_NESTING, MAX_TOKENS, gate};
        let text = gate::read_text(path, MAX_FILE_BYTES)
            .and_then(|t| gate::check_shape(&t, MAX_NESTING, MAX_TOKENS).map(|()| t))
            .map_err(|e| {
                let why = match e {
                    gate::Refusal::Io(e) => e.to_string(),
                    gate::Refusal::Invalid {
                        line: Some(l),
                        message,
                    } => {
                        format!("line {l}: {message}")
                    }
                    gate::Refusal::Invalid {
                        line: None,
                        message,
                    } => message,
                };
                anyhow::anyhow!("--from-sweep: {}: {why}", path.display())
            })?;
        let sweep: Sweep = yaml_serde::from_str(&text)
            .with_context(|| format!("--from-sweep: {} is not a sweep file", path.display()))?;
        // Checked as a session's stored sweep is: conflicting values are refused, not
        // reinterpreted.
        crate::session::check_sweep(&sweep)
            .map_err(|m| anyhow::anyhow!("--from-sweep: {}: {m}", path.display()))?;
        let wanted: Vec<Direction> = match a.direction {
            Some(SweepDirection::Up) => vec![Direction::Up],
            Some(SweepDirection::Down) => vec![Direction::Down],
            None => vec![Direction::Up, Direction::Down],
        };
        let tol = 1e-6 * a.omega.max(1.0);
        let step = wanted
            .iter()
            .find_map(|&d| {
                sweep
                    .direction(d)
                    .find(|s| (s.omega - a.omega).abs() <= tol)
            })
            .with_context(|| {
                format!(
                    "--from-sweep: {} has no step at omega = {} (--omega)",
                    path.display(),
                    a.omega
                )
            })?;
        return Ok(SVector::from(step.end_state));
    }
    let names = ["x", "y", "xdot", "ydot", "phi", "phidot"];
    match &a.initial {
        Some(text) => super::simulate::parse_initial(text, &names, [0.0; 6]),
        None => bail!("give the start: --initial STATE or --from-sweep FILE"),
    }
}
