//! `stickwhirl sweep`: the quasi-static sweep of ω up and down (the paper's Section 10),
//! its steps and jumps printed, the jumps matched to Fig. 9's bifurcations, written as
//! YAML and SVG.

use super::simulate::{check_number, parse_initial, progress_bar};
use crate::diagram::Watch;
use crate::diagram::{Figure, compute_figure};
use crate::dynamics::Options;
use crate::model::{Form, FullStationary};
use crate::plot::sweep_svg;
use crate::session::Session;
use crate::sweep::{Direction, Sweep, SweepSettings, sweep};
use anyhow::{Context, bail};
use clap::{Args, ValueEnum};
use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum DirectionArg {
    Up,
    Down,
    Both,
}

/// Sweep the rotary-table speed ω quasi-statically, up and/or down, and find the jumps.
///
/// Each step integrates the full model exactly at fixed ω from the end state of the step
/// before: a transient, then a measured window whose motion is classified (stick_slip,
/// forward_whirl, backward_rolling_whirl, whirl_with_slip, stick_slip_whirl,
/// quasi_periodic_or_chaotic, equilibrium). A rotor nearer the centre than
/// --imperfection is moved out to it at the start of each step (r = 0 is invariant).
/// The sweep up starts from rest at the lower ω, the sweep down from rest at the upper ω;
/// with `both` they run in parallel. The jumps (class changes) are matched to the
/// bifurcations of Fig. 9 (which holds Fig. 8's equilibria), computed alongside.
#[derive(Clone, Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct SweepArgs {
    /// Lower end of the ω range [rad/s].
    #[arg(long, value_name = "W0", default_value_t = SweepSettings::default().from)]
    pub from: f64,
    /// Upper end of the ω range [rad/s].
    #[arg(long, value_name = "W1", default_value_t = SweepSettings::default().to)]
    pub to: f64,
    /// ω step [rad/s].
    #[arg(long, value_name = "DW", default_value_t = SweepSettings::default().step)]
    pub step: f64,
    #[command(flatten)]
    pub steps: StepArgs,
    /// Start state of each direction: `name=value` pairs of x, y, xdot, ydot, phi, phidot
    /// (unnamed ones 0) or all six in order (default: rest, seeded).
    #[arg(long, value_name = "STATE", allow_hyphen_values = true)]
    pub initial: Option<String>,
    /// Which way to sweep.
    #[arg(long, value_enum, default_value = "both")]
    pub direction: DirectionArg,
    /// Do not compute Fig. 9 to match the jumps against.
    #[arg(long)]
    pub no_match: bool,
    /// YAML file of the sweep: settings, `steps:` and `jumps:`.
    #[arg(long, value_name = "FILE")]
    pub yaml: Option<PathBuf>,
    /// SVG file: mean r against ω up and down over the stable branches of Fig. 9.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    #[command(flatten)]
    pub figure: super::FigureArgs,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Run even when the sweep would simulate more than 1 000 000 s in all (about a
    /// minute and a half of work).
    #[arg(long)]
    pub force: bool,
}

/// How each step of a sweep (or of a map's rows) is integrated and measured.
#[derive(Clone, Copy, Debug, Args)]
pub struct StepArgs {
    /// Measured window of each step [s].
    #[arg(long, value_name = "T", default_value_t = SweepSettings::default().dwell)]
    pub dwell: f64,
    /// Unmeasured transient of each step, before the window [s].
    #[arg(long, value_name = "T", default_value_t = SweepSettings::default().transient)]
    pub transient: f64,
    /// Lateral imperfection seeded at each step [m].
    #[arg(long, value_name = "EPS", default_value_t = SweepSettings::default().imperfection)]
    pub imperfection: f64,
    /// Relative tolerance of the integrator.
    #[arg(long, default_value_t = SweepSettings::default().options.rtol)]
    pub rtol: f64,
    /// Absolute tolerance of the integrator.
    #[arg(long, default_value_t = SweepSettings::default().options.atol)]
    pub atol: f64,
}

impl StepArgs {
    /// Every number checked, its flag named.
    pub fn check(&self) -> anyhow::Result<()> {
        check_number("--dwell", self.dwell, |v| v > 0.0, "> 0")?;
        check_number("--transient", self.transient, |v| v >= 0.0, ">= 0")?;
        check_number("--imperfection", self.imperfection, |v| v > 0.0, "> 0")?;
        check_number(
            "--rtol",
            self.rtol,
            |v| (1e-15..1.0).contains(&v),
            "in [1e-15, 1)",
        )?;
        check_number("--atol", self.atol, |v| v > 0.0, "> 0")
    }
}

/// The most simulated time a sweep runs without `--force` [s]: steps × (transient +
/// dwell); the default sweep simulates 27 500 s.
pub const MAX_SIMULATED_SECONDS: f64 = 1e6;

impl SweepArgs {
    /// The settings, every number checked with its flag named.
    pub fn settings(&self) -> anyhow::Result<SweepSettings> {
        check_number("--from", self.from, |v| v >= 0.0, ">= 0")?;
        check_number("--to", self.to, |v| v >= 0.0, ">= 0")?;
        check_number("--step", self.step, |v| v > 0.0, "> 0")?;
        self.steps.check()?;
        let limit = crate::session::OMEGA_LIMIT;
        if self.to > limit {
            bail!(
                "--to = {} is out of range: it must be at most {limit}",
                crate::model::shown(self.to)
            );
        }
        if self.from >= self.to {
            bail!(
                "--from {} is not below --to {}: give the range low to high; --direction \
                 chooses which way it is swept",
                self.from,
                self.to
            );
        }
        let initial = match &self.initial {
            Some(text) => Some(parse_initial(text, &FullStationary::NAMES, [0.0; 6])?.into()),
            None => None,
        };
        let s = SweepSettings {
            initial,
            from: self.from,
            to: self.to,
            step: self.step,
            dwell: self.steps.dwell,
            transient: self.steps.transient,
            imperfection: self.steps.imperfection,
            direction: match self.direction {
                DirectionArg::Up => Direction::Up,
                DirectionArg::Down => Direction::Down,
                DirectionArg::Both => Direction::Both,
            },
            options: Options {
                rtol: self.steps.rtol,
                atol: self.steps.atol,
                ..SweepSettings::default().options
            },
        };
        s.validate()?;
        let simulated = crate::sweep::step_count(&s) as f64 * (s.transient + s.dwell);
        if simulated > MAX_SIMULATED_SECONDS && !self.force {
            bail!(
                "the sweep would simulate about {simulated:.3e} s ({} steps of {} s), more than \
                 the cap of {MAX_SIMULATED_SECONDS:e} s; give a larger --step or a shorter \
                 --dwell/--transient, or --force",
                crate::sweep::step_count(&s),
                s.transient + s.dwell
            );
        }
        Ok(s)
    }
}

/// The ω window of the diagram the jumps are matched against: the sweep's range and a
/// step, and at least up to 3 rad/s, so that E3 is traced from f (≈ 2.65) back to d.
pub fn diagram_omega_max(s: &SweepSettings) -> f64 {
    (s.from.max(s.to) + s.step).max(3.0)
}

/// `stickwhirl sweep`.
pub fn sweep_command(session: &Session, a: &SweepArgs) -> anyhow::Result<()> {
    let settings = a.settings()?;
    super::check_outputs(&[("--yaml", a.yaml.as_deref()), ("--svg", a.svg.as_deref())])?;
    let style = a.figure.style()?;
    let total = crate::sweep::step_count(&settings) as u64;
    let bar = progress_bar(
        !a.quiet,
        total,
        "{spinner} sweeping [{bar:40}] {pos}/{len} steps ({elapsed} elapsed, {eta} left) {msg}",
    );
    let cancel = AtomicBool::new(false);
    let on_step = |s: &crate::sweep::StepResult| {
        bar.inc(1);
        bar.set_message(format!(
            "{:?} {:.3}: {}",
            s.direction,
            s.omega,
            s.class.name()
        ));
    };
    let params = session.params;
    let (result, figure) = rayon::join(
        || sweep(&params, &settings, &cancel, &on_step),
        || {
            (!a.no_match).then(|| {
                compute_figure(9, &params, diagram_omega_max(&settings), &Watch::default())
            })
        },
    );
    bar.finish_and_clear();
    let mut result = result.context("the sweep could not be completed")?;
    let figure: Option<Figure> = figure
        .transpose()
        .context("Fig. 9, to match the jumps against, could not be computed")?;
    if let Some(f) = &figure {
        result.match_to(&[f], params.clearance());
    }
    let mut out = super::out::stdout();
    let _ = print(&result, &mut out);
    if let Some(path) = &a.yaml {
        let text = yaml_serde::to_string(&result).context("serialising the sweep")?;
        crate::session::write_atomically(path, text.as_bytes())
            .with_context(|| format!("--yaml: cannot write {}", path.display()))?;
        let _ = writeln!(out, "wrote {}", path.display());
    }
    if let Some(path) = &a.svg {
        let w = sweep_svg(&result, figure.as_ref(), path, &style).context("--svg")?;
        let files: Vec<String> = w.files.iter().map(|p| p.display().to_string()).collect();
        let _ = writeln!(out, "wrote {}", files.join(", "));
    }
    Ok(())
}

/// The human summary: one line per step, then the jumps with their bifurcations.
pub fn print(s: &Sweep, out: &mut impl Write) -> std::io::Result<()> {
    let st = &s.settings;
    writeln!(
        out,
        "swept omega over [{}, {}] rad/s in steps of {} ({} s transient + {} s measured per \
         step, imperfection {} m)",
        st.from.min(st.to),
        st.from.max(st.to),
        st.step,
        st.transient,
        st.dwell,
        st.imperfection
    )?;
    writeln!(
        out,
        "{:<5} {:>7} {:<26} {:>7} {:>7} {:>7} {:>7} {:>8} {:>6} {:>6}",
        "dir", "omega", "class", "r_mean", "r_max", "w_min", "w_max", "T_mean", "stick", "roll"
    )?;
    for p in &s.steps {
        let m = &p.measures;
        writeln!(
            out,
            "{:<5} {:>7.3} {:<26} {:>7.4} {:>7.4} {:>7.3} {:>7.3} {:>8.4} {:>5.1}% {:>5.1}%",
            format!("{:?}", p.direction).to_lowercase(),
            p.omega,
            p.class.name(),
            m.r_mean,
            m.r_max,
            m.w_min,
            m.w_max,
            m.torque_mean,
            100.0 * m.stick_fraction,
            100.0 * m.rolling_fraction
        )?;
    }
    let retried: Vec<String> = s
        .steps
        .iter()
        .filter(|p| p.retried)
        .map(|p| format!("{:?} {:.3}", p.direction, p.omega).to_lowercase())
        .collect();
    if !retried.is_empty() {
        writeln!(
            out,
            "failed once and run again at 100× tighter tolerances: {}",
            retried.join(", ")
        )?;
    }
    if s.jumps.is_empty() {
        writeln!(out, "jumps: none (one class throughout each direction)")?;
    } else {
        writeln!(out, "jumps:")?;
    }
    for j in &s.jumps {
        write!(
            out,
            "  {:<4} at omega = {:.4} (after {:.4}): {} → {}",
            format!("{:?}", j.direction).to_lowercase(),
            j.omega,
            j.omega_before,
            j.from_class.name(),
            j.to_class.name()
        )?;
        match &j.bifurcation {
            Some(b) => writeln!(
                out,
                "  ~ {} ({}) at {:.4} on {}, {:.4} away",
                b.label,
                yaml_serde::to_string(&b.kind).unwrap_or_default().trim(),
                b.omega,
                b.branch,
                b.distance
            )?,
            None => writeln!(out, "  (no bifurcation of the diagram within a step)")?,
        }
    }
    Ok(())
}
