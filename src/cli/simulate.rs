//! `stickwhirl simulate`: one time integration, with CSV samples, a YAML event log and an
//! SVG figure.

use crate::dynamics::sensitivity::Columns;
use crate::dynamics::{
    Event, Filippov, IntegrationError, Limit, Options, Outcome, ParamSet, Policy, Record, Recorder,
    integrate_with_sensitivity,
};
use crate::model::{
    Coordinates, Form, FullPolar, FullStationary, ModelKind, Params, StickSlip, WhirlPolar,
    WhirlStationary, shown,
};
use crate::plot::{SimulationTrace, simulation_svg};
use crate::session::Session;
use anyhow::{Context, bail};
use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use nalgebra::SVector;
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Print a line on stdout, ignoring a closed pipe (`stickwhirl … | head`).
macro_rules! say {
    ($($arg:tt)*) => {{
        let _ = writeln!(super::out::stdout(), $($arg)*);
    }};
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ModelArg {
    /// The Stick-slip Whirl Model (9.1): lateral and torsional motion.
    Full,
    /// The Whirl Model (7.4): lateral motion at constant rotor speed w = ω.
    Whirl,
    /// The Stick-slip Model (8.1): torsion only, r = 0.
    StickSlip,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum CoordsArg {
    /// r, rdot, Omega (r > 0 only).
    Polar,
    /// x, y, xdot, ydot (valid at r = 0).
    Stationary,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ModeArg {
    /// Event-driven Filippov treatment: stick and pure rolling as sliding modes.
    Exact,
    /// The switch model (Leine et al. 1998) with band half-width --eta.
    Switch,
}

/// Integrate the model in time, exactly through its discontinuities.
///
/// Writes the samples to a CSV file (header: t, the state components by name, w, v_rel),
/// optionally the event log as YAML and a figure as SVG, and prints a summary.
///
/// Default initial states: stick-slip (phi, phidot) = (0, 0); whirl r = 0.1 (polar) or
/// x = 0.1 (stationary); full x = 0.01 (a small lateral imperfection: r = 0 is invariant)
/// or r = 0.01 in polar coordinates; every other component 0.
#[derive(Clone, Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct SimulateArgs {
    /// Which model.
    #[arg(long, value_enum, default_value = "full")]
    pub model: ModelArg,
    /// Rotary-table speed ω [rad/s] (default: the session's).
    #[arg(long, value_name = "W")]
    pub omega: Option<f64>,
    /// End time [s] (the run starts at t = 0).
    #[arg(long, value_name = "T", default_value_t = 100.0)]
    pub t_end: f64,
    /// Initial state: `name=value` pairs (e.g. `x=0.1,phidot=-0.5`; unnamed components keep
    /// their defaults) or all components in order (e.g. `0.1,0,0,0,0,0`).
    #[arg(long, value_name = "STATE", allow_hyphen_values = true)]
    pub initial: Option<String>,
    /// Coordinates of the lateral motion (default: stationary for full, polar for whirl).
    #[arg(long, value_enum)]
    pub coords: Option<CoordsArg>,
    /// Treatment of the dry friction.
    #[arg(long, value_enum, default_value = "exact")]
    pub mode: ModeArg,
    /// Band half-width η of the switch model [rad/s or m/s].
    #[arg(long, default_value_t = 1e-4)]
    pub eta: f64,
    /// Relative tolerance of the integrator.
    #[arg(long, default_value_t = 1e-10)]
    pub rtol: f64,
    /// Absolute tolerance of the integrator.
    #[arg(long, default_value_t = 1e-12)]
    pub atol: f64,
    /// Sample the CSV on a uniform grid with this step (default: every integrator step).
    #[arg(long, value_name = "DT")]
    pub dt: Option<f64>,
    /// CSV file of the samples.
    #[arg(long, value_name = "FILE")]
    pub csv: PathBuf,
    /// YAML file of the run: settings, final state, counters and every event.
    #[arg(long, value_name = "FILE.yaml")]
    pub events: Option<PathBuf>,
    /// Carry the exact sensitivities ∂z/∂p for these parameters, comma-separated: `omega`
    /// or parameter names as in a session file (m, c, k, m_f, D, R, R_b, k_b, c_b, mu_b, B1,
    /// B2, J, k_phi, T0, delta), at most 8, e.g. `omega,mu_b`. The final ∂z/∂p goes into
    /// the --events file as `sensitivity: {omega: {x: …, …}, mu_b: {…}}` (keyed by the
    /// state names of `final_state`) and into the summary.
    #[arg(long, value_name = "LIST")]
    pub sensitivity: Option<String>,
    /// Also write ∂z/∂p at every sample into the CSV, one column `d<state>/d<param>` per
    /// state component and parameter (e.g. `dx/domega`), after w and v_rel.
    #[arg(long, requires = "sensitivity")]
    pub csv_sensitivity: bool,
    /// SVG figure: ϕ̇(t), r(t) and the (φ, ϕ̇) phase portrait.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    #[command(flatten)]
    pub figure: super::FigureArgs,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Run even when the run would pass the caps (1 000 000 CSV rows, 10 000 000 steps).
    #[arg(long)]
    pub force: bool,
}

/// The caps of a run without `--force`: rows kept (samples and events; a CSV row is about
/// 20 bytes a column) and integrator steps (time: about a million steps a minute).
pub const LIMIT: Limit = Limit {
    rows: 1_000_000,
    steps: 10_000_000,
};

/// What a run needs besides the form: settings resolved from the arguments.
struct RunSpec<'a> {
    model: ModelKind,
    coords: Option<Coordinates>,
    policy: Policy,
    omega: f64,
    t_end: f64,
    initial: Option<&'a str>,
    options: Options,
    record: Record,
    /// The parameters whose sensitivities are carried, and whether the CSV gets them.
    sensitivity: ParamSet,
    csv_sensitivity: bool,
    csv: Option<&'a Path>,
    events: Option<&'a Path>,
    svg: Option<&'a Path>,
    style: crate::plot::FigureStyle,
    progress: bool,
    limit: Option<Limit>,
}

/// `stickwhirl simulate`.
pub fn simulate(session: &Session, a: &SimulateArgs) -> anyhow::Result<()> {
    let omega = a.omega.unwrap_or(session.omega);
    check_number("--omega", omega, |v| v >= 0.0, ">= 0")?;
    check_number("--t-end", a.t_end, |v| v > 0.0, "> 0")?;
    check_number(
        "--rtol",
        a.rtol,
        |v| (1e-15..1.0).contains(&v),
        "in [1e-15, 1)",
    )?;
    check_number("--atol", a.atol, |v| v > 0.0, "> 0")?;
    let policy = match a.mode {
        ModeArg::Exact => Policy::Exact,
        ModeArg::Switch => {
            check_number("--eta", a.eta, |v| v > 0.0, "> 0")?;
            Policy::Switch { eta: a.eta }
        }
    };
    let record = match a.dt {
        Some(dt) => {
            check_number("--dt", dt, |v| v > 0.0, "> 0")?;
            Record::Every(dt)
        }
        None => Record::Steps,
    };
    if let Some(dt) = a.dt {
        let rows = a.t_end / dt + 1.0;
        if rows > LIMIT.rows as f64 && !a.force {
            bail!(
                "--t-end {} with --dt {} would write about {rows:.3e} CSV rows (about {:.1e} bytes), \
                 more than the cap of {} rows; give a larger --dt or a shorter --t-end, or --force",
                shown(a.t_end),
                shown(dt),
                rows * 20.0 * 9.0,
                LIMIT.rows
            );
        }
    }
    let sensitivity = match &a.sensitivity {
        Some(list) => ParamSet::parse(list).map_err(|e| anyhow::anyhow!("--sensitivity: {e}"))?,
        None => ParamSet::EMPTY,
    };
    super::check_outputs(&[
        ("--csv", Some(&a.csv)),
        ("--events", a.events.as_deref()),
        ("--svg", a.svg.as_deref()),
    ])?;
    let spec = RunSpec {
        model: match a.model {
            ModelArg::Full => ModelKind::Full,
            ModelArg::Whirl => ModelKind::Whirl,
            ModelArg::StickSlip => ModelKind::StickSlip,
        },
        coords: a.coords.map(|c| match c {
            CoordsArg::Polar => Coordinates::Polar,
            CoordsArg::Stationary => Coordinates::Stationary,
        }),
        policy,
        omega,
        t_end: a.t_end,
        initial: a.initial.as_deref(),
        options: Options {
            rtol: a.rtol,
            atol: a.atol,
            ..Options::default()
        },
        record,
        sensitivity,
        csv_sensitivity: a.csv_sensitivity,
        csv: Some(&a.csv),
        events: a.events.as_deref(),
        svg: a.svg.as_deref(),
        style: a.figure.style()?,
        progress: !a.quiet,
        limit: (!a.force).then_some(LIMIT),
    };
    dispatch(&session.params, &spec)
}

pub(super) fn check_number(
    flag: &str,
    v: f64,
    ok: impl Fn(f64) -> bool,
    rule: &str,
) -> anyhow::Result<()> {
    if !v.is_finite() || !ok(v) {
        bail!(
            "{flag} = {} is out of range: it must be a finite number {rule}",
            crate::model::shown(v)
        );
    }
    Ok(())
}

fn dispatch(p: &Params, s: &RunSpec) -> anyhow::Result<()> {
    let (params, omega) = (*p, s.omega);
    let coords = s.coords.unwrap_or(match s.model {
        ModelKind::Full => Coordinates::Stationary,
        _ => Coordinates::Polar,
    });
    match (s.model, coords) {
        (ModelKind::StickSlip, _) => run_form(StickSlip { params, omega }, s, [0.0, 0.0]),
        (ModelKind::Whirl, Coordinates::Polar) => {
            run_form(WhirlPolar { params, omega }, s, [0.1, 0.0, 0.0])
        }
        (ModelKind::Whirl, Coordinates::Stationary) => {
            run_form(WhirlStationary { params, omega }, s, [0.1, 0.0, 0.0, 0.0])
        }
        (ModelKind::Full, Coordinates::Polar) => {
            run_form(FullPolar { params, omega }, s, [0.01, 0.0, 0.0, 0.0, 0.0])
        }
        (ModelKind::Full, Coordinates::Stationary) => run_form(
            FullStationary { params, omega },
            s,
            [0.01, 0.0, 0.0, 0.0, 0.0, 0.0],
        ),
    }
}

/// Parse `--initial` against the component names of a form.
pub fn parse_initial<const N: usize>(
    text: &str,
    names: &[&str; N],
    default: [f64; N],
) -> anyhow::Result<SVector<f64, N>> {
    let mut z = default;
    let parts: Vec<&str> = text
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect();
    let number = |s: &str| -> anyhow::Result<f64> {
        let v: f64 = s
            .parse()
            .map_err(|_| anyhow::anyhow!("--initial: `{s}` is not a number"))?;
        if !v.is_finite() {
            bail!("--initial: `{s}` is not a finite number");
        }
        Ok(v)
    };
    if parts.iter().all(|p| p.contains('=')) {
        let mut given = [false; N];
        for part in parts {
            let (name, value) = part.split_once('=').expect("checked");
            let Some(i) = names.iter().position(|n| *n == name.trim()) else {
                bail!(
                    "--initial: unknown component `{}`; this form's components are {}",
                    name.trim(),
                    names.join(", ")
                );
            };
            if std::mem::replace(&mut given[i], true) {
                bail!("--initial: `{}` is given twice", names[i]);
            }
            z[i] = number(value.trim())?;
        }
    } else if parts.len() == N {
        for (slot, part) in z.iter_mut().zip(parts) {
            *slot = number(part)?;
        }
    } else {
        bail!(
            "--initial: expected {N} values ({}) or name=value pairs, got `{text}`",
            names.join(", ")
        );
    }
    Ok(SVector::from(z))
}

fn run_form<F: Form<N>, const N: usize>(
    form: F,
    s: &RunSpec,
    default: [f64; N],
) -> anyhow::Result<()> {
    let z0 = match s.initial {
        Some(text) => parse_initial(text, &F::NAMES, default)?,
        None => SVector::from(default),
    };
    let sys = Filippov {
        form,
        policy: s.policy,
    };
    let bar = progress_bar(
        s.progress,
        1000,
        "{spinner} simulating [{bar:40}] {percent}% ({elapsed} elapsed, {eta} left)",
    );
    let mut rec =
        Recorder::new(s.record).with_progress(|t| bar.set_position((t / s.t_end * 1000.0) as u64));
    if let Some(limit) = s.limit {
        rec = rec.with_limit(limit);
    }
    if s.csv_sensitivity {
        rec = rec.with_sensitivities();
    }
    let result =
        integrate_with_sensitivity(&sys, 0.0, z0, s.t_end, &s.options, &s.sensitivity, &mut rec);
    bar.finish_and_clear();
    if let (Err(IntegrationError::Cancelled { t }), true) = (&result, rec.over_limit()) {
        bail!(
            "the simulation stopped at t = {t:.6} s of --t-end {} s: it passed the cap of {} rows \
             or {} steps; give --dt, a shorter --t-end, or --force",
            shown(s.t_end),
            LIMIT.rows,
            LIMIT.steps
        );
    }
    let out = result.map_err(|e| explain(e, s))?;
    let summary = Summary::new::<F, N>(s, &z0, &out, &rec.events);
    let _ = summary.print(&mut super::out::stdout());
    let mut wrote = Vec::new();
    if let Some(path) = s.csv {
        let sens = s
            .csv_sensitivity
            .then_some((&s.sensitivity, &rec.sensitivities[..]));
        write_csv(&sys, &rec.samples, sens, path).context("--csv")?;
        wrote.push(format!("{} ({} rows)", path.display(), rec.samples.len()));
    }
    if let Some(path) = s.events {
        let text = yaml_serde::to_string(&summary).context("serialising the event log")?;
        std::fs::write(path, text)
            .with_context(|| format!("--events: cannot write {}", path.display()))?;
        wrote.push(path.display().to_string());
    }
    if let Some(path) = s.svg {
        simulation_svg(&trace(&sys, &rec.samples, s), path, &s.style).context("--svg")?;
        wrote.push(path.display().to_string());
    }
    if !wrote.is_empty() {
        say!("wrote {}", wrote.join(", "));
    }
    Ok(())
}

fn explain(e: IntegrationError, s: &RunSpec) -> anyhow::Error {
    let hint = match e {
        IntegrationError::Domain { .. } => "; try --coords stationary",
        IntegrationError::StepTooSmall { .. } => "; try a looser --rtol",
        _ => "",
    };
    anyhow::anyhow!("the simulation at omega = {} stopped: {e}{hint}", s.omega)
}

/// A progress bar on stderr (drawn only when stderr is a terminal), hidden when not `show`.
pub(super) fn progress_bar(show: bool, len: u64, template: &str) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(
        Some(len),
        if show {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        },
    );
    bar.set_style(
        ProgressStyle::with_template(template)
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar
}

/// The CSV of the samples; with `sens`, the columns d<state>/d<param> per parameter.
fn write_csv<F: Form<N>, const N: usize>(
    sys: &Filippov<F, N>,
    samples: &[(f64, SVector<f64, N>)],
    sens: Option<(&ParamSet, &[Columns<N>])>,
    path: &Path,
) -> anyhow::Result<()> {
    let file =
        std::fs::File::create(path).with_context(|| format!("creating {}", path.display()))?;
    let mut w = std::io::BufWriter::new(file);
    write!(w, "t,{},w,v_rel", F::NAMES.join(","))?;
    let params = sens.map_or(&[][..], |(set, _)| set.as_slice());
    for p in params {
        for n in F::NAMES {
            write!(w, ",d{n}/d{}", p.name())?;
        }
    }
    writeln!(w)?;
    for (i, (t, z)) in samples.iter().enumerate() {
        write!(w, "{t}")?;
        for v in z.iter() {
            write!(w, ",{v}")?;
        }
        write!(
            w,
            ",{},{}",
            sys.form.rotor_speed(z),
            sys.form.slip_velocity(z)
        )?;
        if let Some((_, columns)) = sens {
            for c in &columns[i][..params.len()] {
                for v in c.iter() {
                    write!(w, ",{v}")?;
                }
            }
        }
        writeln!(w)?;
    }
    w.flush()
        .with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}

fn trace<F: Form<N>, const N: usize>(
    sys: &Filippov<F, N>,
    samples: &[(f64, SVector<f64, N>)],
    s: &RunSpec,
) -> SimulationTrace {
    SimulationTrace::of(
        format!("{:?} model, omega = {} rad/s", s.model, s.omega),
        &sys.form,
        samples,
    )
}

/// The machine-readable record of a run (the `--events` file), also the source of the
/// human summary.
#[derive(Serialize)]
struct Summary {
    model: ModelKind,
    coordinates: Option<Coordinates>,
    policy: Policy,
    omega: f64,
    t_end: f64,
    rtol: f64,
    atol: f64,
    initial: Named,
    final_state: Named,
    /// ∂(final state)/∂p per parameter asked for with --sensitivity.
    #[serde(skip_serializing_if = "Sensitivities::is_empty")]
    sensitivity: Sensitivities,
    final_mode: String,
    stats: crate::dynamics::Stats,
    event_counts: BTreeMap<String, usize>,
    events: Vec<EventRecord>,
}

#[derive(Serialize)]
struct EventRecord {
    t: f64,
    kind: crate::dynamics::EventKind,
    boundary: crate::dynamics::Boundary,
    mode_after: String,
    state: Named,
}

/// Values by name, serialised as a YAML map in this order.
struct Ordered<V>(Vec<(&'static str, V)>);

impl<V: Serialize> Serialize for Ordered<V> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl<V> Ordered<V> {
    fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

/// State components by name, in the form's order.
type Named = Ordered<f64>;

/// Final sensitivities by parameter name, in the order asked for.
type Sensitivities = Ordered<Named>;

fn named<const N: usize>(names: &[&'static str; N], z: &SVector<f64, N>) -> Named {
    Ordered(names.iter().copied().zip(z.iter().copied()).collect())
}

impl Summary {
    fn new<F: Form<N>, const N: usize>(
        s: &RunSpec,
        z0: &SVector<f64, N>,
        out: &Outcome<N>,
        events: &[Event<N>],
    ) -> Summary {
        let mut counts = BTreeMap::new();
        for e in events {
            *counts.entry(e.kind.name().to_string()).or_insert(0) += 1;
        }
        let coordinates = (s.model != ModelKind::StickSlip).then(|| match F::NAMES[0] {
            "x" => Coordinates::Stationary,
            _ => Coordinates::Polar,
        });
        Summary {
            model: s.model,
            coordinates,
            policy: s.policy,
            omega: s.omega,
            t_end: s.t_end,
            rtol: s.options.rtol,
            atol: s.options.atol,
            initial: named(&F::NAMES, z0),
            final_state: named(&F::NAMES, &out.z),
            sensitivity: Ordered(
                out.sensitivity
                    .iter()
                    .map(|(p, s)| (p.name(), named(&F::NAMES, s)))
                    .collect(),
            ),
            final_mode: out.mode.describe(),
            stats: out.stats,
            event_counts: counts,
            events: events
                .iter()
                .map(|e| EventRecord {
                    t: e.t,
                    kind: e.kind,
                    boundary: e.boundary,
                    mode_after: e.after.describe(),
                    state: named(&F::NAMES, &e.z),
                })
                .collect(),
        }
    }

    fn print(&self, out: &mut impl Write) -> std::io::Result<()> {
        let coords = match self.coordinates {
            Some(Coordinates::Polar) => " in polar coordinates",
            Some(Coordinates::Stationary) => " in stationary coordinates",
            None => "",
        };
        let policy = match self.policy {
            Policy::Exact => "exact Filippov treatment".to_string(),
            Policy::Switch { eta } => format!("switch model, eta = {eta:e}"),
        };
        writeln!(
            out,
            "simulated the {:?} model{coords} ({policy}) at omega = {} rad/s, t in [0, {}] s",
            self.model, self.omega, self.t_end
        )?;
        let st = &self.stats;
        writeln!(
            out,
            "  {} steps ({} rejected), {} right-hand-side evaluations, {} events",
            st.steps, st.rejected, st.rhs_evals, st.events
        )?;
        if !self.event_counts.is_empty() {
            let list: Vec<String> = self
                .event_counts
                .iter()
                .map(|(k, n)| format!("{n} {k}"))
                .collect();
            writeln!(out, "  events: {}", list.join(", "))?;
        }
        let state: Vec<String> = self
            .final_state
            .0
            .iter()
            .map(|(k, v)| format!("{k} = {v:.6}"))
            .collect();
        writeln!(out, "  final state: {}", state.join(", "))?;
        for (p, s) in &self.sensitivity.0 {
            let d: Vec<String> = s.0.iter().map(|(k, v)| format!("{k} {v:.6}")).collect();
            writeln!(out, "  d(final state)/d{p}: {}", d.join(", "))?;
        }
        writeln!(out, "  final mode: {}", self.final_mode)?;
        if let Some(last) = self.events.last() {
            writeln!(out, "  last event: {:?} at t = {:.6} s", last.kind, last.t)?;
        }
        Ok(())
    }
}
