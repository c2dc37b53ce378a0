//! `stickwhirl diagram`: compute one of the paper's figures, print its branches and
//! bifurcations, and write it as YAML and SVG.

use crate::continuation::Control;
use crate::diagram::{Figure, compute_figure};
use crate::plot::figure_svg;
use crate::session::Session;
use anyhow::{Context, bail};
use clap::Args;
use std::io::Write;
use std::path::PathBuf;

/// Compute a bifurcation diagram of the paper (Fig. 6: Whirl Model equilibria; Fig. 8:
/// full-model equilibria).
///
/// Prints each branch (label, mode, ω range, stability) and each bifurcation (type, ω, the
/// spectrum's jump for discontinuous ones); `--yaml` writes every point with its
/// eigenvalues, `--svg` the figure (stable solid, unstable dashed).
#[derive(Clone, Debug, Args)]
pub struct DiagramArgs {
    /// Which figure of the paper.
    #[arg(long, value_name = "N")]
    pub figure: u32,
    /// Upper end of the ω window [rad/s], at most 100 (default: the session's
    /// `continuation.omega_max`).
    #[arg(long, value_name = "W")]
    pub omega_max: Option<f64>,
    /// YAML file of the branches and bifurcations.
    #[arg(long, value_name = "FILE")]
    pub yaml: Option<PathBuf>,
    /// SVG file of the figure.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
}

/// Compute the figure a user asked for.
pub fn compute(session: &Session, a: &DiagramArgs) -> anyhow::Result<Figure> {
    let omega_max = a.omega_max.unwrap_or(session.continuation.omega_max);
    let limit = crate::session::OMEGA_LIMIT;
    if !(omega_max.is_finite() && omega_max > 0.0 && omega_max <= limit) {
        bail!(
            "--omega-max = {} is out of range: it must be a finite number in (0, {limit}]",
            crate::model::shown(omega_max)
        );
    }
    if !(6..=12).contains(&a.figure) {
        bail!(
            "the paper has no bifurcation diagram {}; its diagrams are figures 6 to 12",
            a.figure
        );
    }
    Ok(compute_figure(
        a.figure,
        &session.params,
        omega_max,
        &Control::new(),
    )?)
}

/// `stickwhirl diagram`.
pub fn diagram(session: &Session, a: &DiagramArgs) -> anyhow::Result<()> {
    super::check_outputs(&[("--yaml", a.yaml.as_deref()), ("--svg", a.svg.as_deref())])?;
    let fig = compute(session, a)?;
    let mut out = super::out::stdout();
    let _ = print(&fig, &mut out);
    if let Some(path) = &a.yaml {
        let text = yaml_serde::to_string(&fig).context("serialising the figure")?;
        crate::session::write_atomically(path, text.as_bytes())
            .with_context(|| format!("--yaml: cannot write {}", path.display()))?;
        let _ = writeln!(out, "wrote {}", path.display());
    }
    if let Some(path) = &a.svg {
        figure_svg(&fig, path).context("--svg")?;
        let _ = writeln!(out, "wrote {}", path.display());
    }
    Ok(())
}

pub(super) fn print(fig: &Figure, out: &mut impl Write) -> std::io::Result<()> {
    writeln!(out, "Fig. {} — {}", fig.figure, fig.title)?;
    writeln!(
        out,
        "{:<6} {:<16} {:>6} {:>22} {:>22} {:>9}",
        "branch", "mode", "points", "omega [rad/s]", "y", "stability"
    )?;
    for b in &fig.branches {
        let (Some(a), Some(z)) = (b.points.first(), b.points.last()) else {
            continue;
        };
        // The first point of a later piece is the shared switching point: not counted.
        let body = if b.points.len() > 1 {
            &b.points[1..]
        } else {
            &b.points[..]
        };
        let stable = body.iter().filter(|p| p.stable).count();
        let stability = if stable == body.len() {
            "stable"
        } else if stable == 0 {
            "unstable"
        } else {
            "mixed"
        };
        writeln!(
            out,
            "{:<6} {:<16} {:>6} {:>10.6} → {:>9.6} {:>10.6} → {:>9.6} {:>9}",
            b.label,
            b.mode,
            b.points.len(),
            a.omega,
            z.omega,
            fig.y_axis.of(a),
            fig.y_axis.of(z),
            stability
        )?;
    }
    writeln!(out, "bifurcations:")?;
    for x in &fig.bifurcations {
        let kind = yaml_serde::to_string(&x.kind).unwrap_or_default();
        write!(
            out,
            "  {:<4} {:<20} omega = {:.10}  on {}",
            x.label,
            kind.trim(),
            x.omega,
            x.branch
        )?;
        if let Some(c) = x.jump_path.as_ref().and_then(|p| p.crossings.first()) {
            write!(out, "  (jump: eigenvalue crosses at q = {:.6})", c.q)?;
        }
        writeln!(out)?;
    }
    Ok(())
}
