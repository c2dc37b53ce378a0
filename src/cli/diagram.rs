//! `stickwhirl diagram`: compute one of the paper's figures, print its branches and
//! bifurcations, and write it as YAML and SVG.

use super::table::{Align, Table, TableFormat};
use crate::continuation::Control;
use crate::diagram::{Figure, Watch, compute_figure};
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
    /// SVG file of the figure (when labels must be numbered, their key goes beside it as
    /// NAME-key.svg).
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    #[command(flatten)]
    pub figure_style: super::FigureArgs,
    /// How to print the branch and bifurcation tables (md and csv print only the tables;
    /// the files written are then reported on stderr).
    #[arg(long, value_enum, default_value = "text")]
    pub table: TableFormat,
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
    let (watch, bar) = progress(a.figure);
    let fig = compute_figure(a.figure, &session.params, omega_max, &watch);
    bar.finish_and_clear();
    Ok(fig?)
}

/// A spinner on stderr (drawn only on a terminal) that counts the branches finished and
/// the continuation points computed, and the watch that feeds it.
fn progress(figure: u32) -> (Watch, indicatif::ProgressBar) {
    let bar = super::simulate::progress_bar(
        true,
        0,
        &format!("{{spinner}} computing Fig. {figure}: {{msg}} ({{elapsed}})"),
    );
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    let control = Control::new();
    let (shown, counted) = (bar.clone(), control.clone());
    let finished = std::sync::atomic::AtomicUsize::new(0);
    let watch = Watch::streaming(&control, move |branches| {
        let n = finished.fetch_add(branches.len(), std::sync::atomic::Ordering::Relaxed);
        shown.set_message(format!(
            "{} branches, {} points",
            n + branches.len(),
            counted.points()
        ));
    });
    (watch, bar)
}

/// `stickwhirl diagram`.
pub fn diagram(session: &Session, a: &DiagramArgs) -> anyhow::Result<()> {
    super::check_outputs(&[("--yaml", a.yaml.as_deref()), ("--svg", a.svg.as_deref())])?;
    let style = a.figure_style.style()?;
    let fig = compute(session, a)?;
    let _ = print(&fig, a.table, &mut super::out::stdout());
    let say = |line: String| {
        if a.table == TableFormat::Text {
            let _ = writeln!(super::out::stdout(), "{line}");
        } else {
            eprintln!("{line}");
        }
    };
    if let Some(path) = &a.yaml {
        let text = yaml_serde::to_string(&fig).context("serialising the figure")?;
        crate::session::write_atomically(path, text.as_bytes())
            .with_context(|| format!("--yaml: cannot write {}", path.display()))?;
        say(format!("wrote {}", path.display()));
    }
    if let Some(path) = &a.svg {
        let w = figure_svg(&fig, path, &style).context("--svg")?;
        let files: Vec<String> = w.files.iter().map(|p| p.display().to_string()).collect();
        say(format!("wrote {}", files.join(", ")));
        if w.numbered > 0 {
            say(format!(
                "  {} labels had no room in the figure and are listed in the key by number \
                 ({} of them with no room for the number either: in the key only, with ω and y)",
                w.numbered, w.key_only
            ));
        }
    }
    Ok(())
}

/// The branch table: label, mode, points, ω and y at both ends, stability.
pub fn branch_table(fig: &Figure) -> Table {
    let (y_from, y_to) = match fig.y_axis {
        crate::diagram::YAxis::Radius => ("r from [m]", "r to"),
        crate::diagram::YAxis::WMin => ("min ϕ̇ from", "min ϕ̇ to"),
    };
    let mut t = Table::new(&[
        ("branch", Align::Left),
        ("mode", Align::Left),
        ("points", Align::Right),
        ("omega from [rad/s]", Align::Right),
        ("omega to", Align::Right),
        (y_from, Align::Right),
        (y_to, Align::Right),
        ("stability", Align::Right),
    ]);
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
        t.push(vec![
            b.label.clone(),
            b.mode.clone(),
            b.points.len().to_string(),
            format!("{:.6}", a.omega),
            format!("{:.6}", z.omega),
            format!("{:.6}", fig.y_axis.of(a)),
            format!("{:.6}", fig.y_axis.of(z)),
            stability.into(),
        ]);
    }
    t
}

/// The bifurcation table: label, type, ω, branch, and where a value crosses along the jump
/// path of a discontinuous one.
pub fn bifurcation_table(fig: &Figure) -> Table {
    let mut t = Table::new(&[
        ("label", Align::Left),
        ("type", Align::Left),
        ("omega [rad/s]", Align::Right),
        ("on", Align::Left),
        ("jump crossing q", Align::Right),
    ]);
    for x in &fig.bifurcations {
        let kind = yaml_serde::to_string(&x.kind).unwrap_or_default();
        let q = x
            .jump_path
            .as_ref()
            .and_then(|p| p.crossings.first())
            .map_or(String::new(), |c| format!("{:.6}", c.q));
        t.push(vec![
            x.label.clone(),
            kind.trim().to_string(),
            format!("{:.10}", x.omega),
            x.branch.clone(),
            q,
        ]);
    }
    t
}

pub(super) fn print(
    fig: &Figure,
    format: TableFormat,
    out: &mut impl Write,
) -> std::io::Result<()> {
    let (branches, bifurcations) = (branch_table(fig), bifurcation_table(fig));
    match format {
        TableFormat::Text => {
            writeln!(out, "Fig. {} — {}", fig.figure, fig.title)?;
            branches.write(format, out)?;
            writeln!(out, "bifurcations:")?;
            bifurcations.write(format, out)
        }
        TableFormat::Md => {
            writeln!(out, "### Fig. {} — {}: branches\n", fig.figure, fig.title)?;
            branches.write(format, out)?;
            writeln!(out, "\n### Fig. {}: bifurcations\n", fig.figure)?;
            bifurcations.write(format, out)
        }
        TableFormat::Csv => {
            branches.write(format, out)?;
            writeln!(out)?;
            bifurcations.write(format, out)
        }
    }
}
