//! `stickwhirl curve`: a labelled point of an equilibrium figure followed as a curve in a
//! second parameter (see [`crate::diagram::curve`]); its points and codimension-2 points
//! printed, written as YAML and drawn as SVG.
//!
//! The label is resolved once, here at the edge, in the typed map from labels to
//! detections that the figure's own code returns ([`crate::diagram::equilibria::Labelled`]).

use crate::continuation::{Control, StopReason};
use crate::diagram::Watch;
use crate::diagram::curve::{Codim2, Curve, CurvePoint, Request, follow};
use crate::session::{Session, StoredCurve};
use anyhow::{Context, bail};
use clap::Args;
use serde::ser::{Serialize, SerializeMap, Serializer};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Follow a bifurcation of an equilibrium figure, or P1's Neimark–Sacker point, in a second
/// parameter, ω free.
///
/// Computes the figure (6: Whirl Model, 8: full model) at --param = --from, takes its point
/// --bifurcation as the continuation located it, and follows it to --param = --to: a Hopf
/// point (c, H1, …) as a Hopf curve, a fold (F1, …) as a fold curve, a boundary point (f,
/// d, …) as the curve of an equilibrium on its switching surface. Prints the ends and the
/// codimension-2 points located on the curve (cusp, Bogdanov–Takens, generalised Hopf,
/// turning points, where the curve leaves its smooth piece); --yaml writes every point
/// with ω, the parameter under its own name, the test functions and the eigenvalues.
///
/// With --figure 9 the point is P1's Neimark–Sacker point (P1a.3 at the paper's values),
/// followed by shooting: each point has the orbit's start, period and Floquet
/// multipliers; the codimension-2 points are the strong resonances 1:1–1:4 and where P1
/// gains or loses its stick phase (`stick_loss`), and the output says which it did not
/// meet.
///
/// With --session FILE the curve is also stored in that session (the notebook's
/// two-parameter view, key `6`), replacing a curve of the same point, parameter and range;
/// the file is checked before the work (it loads, it is not a shipped template, no
/// notebook has it open) and saved atomically.
#[derive(Clone, Debug, Args)]
pub struct CurveArgs {
    /// Which figure: 6 (Whirl Model) or 8 (full model) for equilibria, 9 for P1's
    /// Neimark–Sacker point.
    #[arg(long, value_name = "N")]
    pub figure: u32,
    /// The figure's label of the point to follow (c, f, d, g, H1, F1, …).
    #[arg(long, value_name = "LABEL")]
    pub bifurcation: String,
    /// The second parameter, by its session name (T0, mu_b, D, k_b, c, …).
    #[arg(long, value_name = "NAME")]
    pub param: String,
    /// Where the curve ends in --param.
    #[arg(long, value_name = "VALUE")]
    pub to: f64,
    /// Where it starts (default: the session's value of --param).
    #[arg(long, value_name = "VALUE")]
    pub from: Option<f64>,
    /// YAML file of the curve: its points and codimension-2 points.
    #[arg(long, value_name = "FILE")]
    pub yaml: Option<PathBuf>,
    /// SVG file of the curve in the (ω, --param) plane.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    #[command(flatten)]
    pub figure_style: super::FigureArgs,
}

/// `stickwhirl curve`; `session_path` is the --session given, where the curve is stored.
pub fn curve_command(
    session: &Session,
    session_path: Option<&Path>,
    a: &CurveArgs,
) -> anyhow::Result<()> {
    super::check_outputs(&[("--yaml", a.yaml.as_deref()), ("--svg", a.svg.as_deref())])?;
    let writer = session_path
        .map(crate::session::Writer::open)
        .transpose()
        .context("--session: the curve could not be stored there")?;
    let style = a.figure_style.style()?;
    let from = match a.from {
        Some(v) => v,
        None => session
            .params
            .fields()
            .iter()
            .find(|(k, _)| *k == a.param)
            .map(|(_, v)| *v)
            .with_context(|| format!("--param {}: no such parameter", a.param))?,
    };
    if !(from.is_finite() && a.to.is_finite()) || from == a.to {
        bail!("--from {from} and --to {} must be finite and differ", a.to);
    }
    let request = Request {
        figure: a.figure,
        label: &a.bifurcation,
        param: &a.param,
        from,
        to: a.to,
    };
    let curve = compute(session, &request)?;
    let mut out = super::out::stdout();
    print(&curve, &mut out).context("writing to stdout")?;
    if let Some(path) = &a.yaml {
        let text = yaml_serde::to_string(&CurveYaml(&curve)).context("serialising the curve")?;
        crate::session::write_atomically(path, text.as_bytes())
            .with_context(|| format!("--yaml: cannot write {}", path.display()))?;
        writeln!(out, "wrote {}", path.display())?;
    }
    if let Some(path) = &a.svg {
        let svg = crate::plot::curve_svg(&curve, &style).map_err(anyhow::Error::msg)?;
        crate::session::write_atomically(path, svg.as_bytes())
            .with_context(|| format!("--svg: cannot write {}", path.display()))?;
        writeln!(out, "wrote {}", path.display())?;
    }
    if let Some(w) = writer {
        let path = w.path().to_owned();
        let stored = w
            .apply(|s| {
                crate::session::curves::store(
                    &mut s.curves,
                    StoredCurve::new(&curve, session.params),
                )
            })
            .context("--session: the curve could not be stored there")?;
        let n = stored.curves.len();
        let plural = if n == 1 { "" } else { "s" };
        writeln!(
            out,
            "stored the curve in {} ({n} curve{plural} there)",
            path.display()
        )?;
    }
    Ok(())
}

/// The curve, with a spinner on stderr (on a terminal) counting the figure's and the
/// curve's points. Ctrl-C ends the process as in the other commands: no file is written
/// before the end, and each is written atomically.
pub fn compute(session: &Session, r: &Request) -> anyhow::Result<Curve> {
    let bar = super::simulate::progress_bar(
        true,
        0,
        &format!(
            "{{spinner}} the curve of {} of Fig. {} in {}: {{msg}} ({{elapsed}})",
            r.label, r.figure, r.param
        ),
    );
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    let control = Control::new();
    let (shown, counted) = (bar.clone(), control.clone());
    let watch = Watch::streaming(&control, move |_| {
        shown.set_message(format!("{} points", counted.points()));
    });
    let curve = follow(&session.params, r, &watch);
    bar.finish_and_clear();
    Ok(curve?)
}

/// The human summary: the curve's ends, why it stopped, its codimension-2 points.
pub fn print(c: &Curve, out: &mut impl Write) -> std::io::Result<()> {
    let (first, last) = (c.points.first(), c.points.last());
    writeln!(
        out,
        "Fig. {}: the {} curve of {} ({}) in (omega, {}), {} points",
        c.figure,
        c.kind.name(),
        c.label,
        c.mode,
        c.param,
        c.points.len()
    )?;
    for (what, q) in [("start", first), ("end", last)] {
        if let Some(q) = q {
            writeln!(
                out,
                "  {what}: {} = {:.8}, omega = {:.10}",
                c.param, q.p, q.omega
            )?;
        }
    }
    match (c.omega_at_to, &c.stop) {
        (Some(w), _) => writeln!(out, "  at {} = {}: omega = {w:.10}", c.param, c.to)?,
        (None, stop) => writeln!(
            out,
            "  did not reach {} = {}: {}",
            c.param,
            c.to,
            stopped(stop)
        )?,
    }
    if c.codim2.is_empty() {
        writeln!(out, "  no codimension-2 point on the way")?;
    }
    for note in &c.notes {
        writeln!(out, "  {note}")?;
    }
    for d in &c.codim2 {
        writeln!(
            out,
            "  {}: {} = {:.10}, omega = {:.10}{}",
            d.name,
            c.param,
            d.p,
            d.omega,
            if d.located { "" } else { " (not converged)" }
        )?;
    }
    Ok(())
}

/// Why the curve ended, in words.
fn stopped(s: &StopReason) -> String {
    match s {
        StopReason::Cancelled => "cancelled".into(),
        StopReason::MaxSteps => "the step budget ran out".into(),
        StopReason::LeftWindow { lambda } => format!("stepped past the end, to {lambda}"),
        StopReason::Boundary { lambda, .. } => {
            format!("the equilibrium left its smooth piece at {lambda}")
        }
        other => format!("{other:?}"),
    }
}

/// The curve's YAML: the parameter's values under its own name.
struct CurveYaml<'a>(&'a Curve);

impl Serialize for CurveYaml<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let c = self.0;
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("figure", &c.figure)?;
        m.serialize_entry("bifurcation", &c.label)?;
        m.serialize_entry("curve", &c.kind)?;
        m.serialize_entry("mode", &c.mode)?;
        m.serialize_entry("param", c.param)?;
        m.serialize_entry("from", &c.from)?;
        m.serialize_entry("to", &c.to)?;
        m.serialize_entry("omega_at_to", &c.omega_at_to)?;
        m.serialize_entry("stop", &stopped(&c.stop))?;
        let codim2: Vec<_> = c.codim2.iter().map(|d| Codim2Yaml(c.param, d)).collect();
        m.serialize_entry("codim2_points", &codim2)?;
        if !c.notes.is_empty() {
            m.serialize_entry("notes", &c.notes)?;
        }
        let points: Vec<_> = c.points.iter().map(|q| PointYaml(c.param, q)).collect();
        m.serialize_entry("points", &points)?;
        m.end()
    }
}

struct PointYaml<'a>(&'static str, &'a CurvePoint);

impl Serialize for PointYaml<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let (name, q) = (self.0, self.1);
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("omega", &q.omega)?;
        m.serialize_entry(name, &q.p)?;
        m.serialize_entry("state", &q.state)?;
        if let Some(t) = q.period {
            m.serialize_entry("period", &t)?;
        }
        if let Some(f) = q.frequency {
            m.serialize_entry("frequency", &f)?;
        }
        let tests: Vec<(&str, f64)> = q.tests.clone();
        m.serialize_entry("tests", &Named(&tests))?;
        let spectrum = if q.period.is_some() {
            "multipliers"
        } else {
            "eigenvalues"
        };
        m.serialize_entry(spectrum, &crate::diagram::pairs(&q.eigenvalues))?;
        m.end()
    }
}

struct Codim2Yaml<'a>(&'static str, &'a Codim2);

impl Serialize for Codim2Yaml<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let (name, d) = (self.0, self.1);
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("kind", d.name)?;
        m.serialize_entry("omega", &d.omega)?;
        m.serialize_entry(name, &d.p)?;
        m.serialize_entry("located", &d.located)?;
        m.end()
    }
}

/// Name–value pairs as a map, in their order.
struct Named<'a>(&'a [(&'a str, f64)]);

impl Serialize for Named<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}
