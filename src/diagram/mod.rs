//! The paper's bifurcation diagrams as recipes: where each branch starts, which point it
//! switches from, its label in the paper (e2, P4b, …). A [`Figure`] is data — branches with
//! stability per point, bifurcations with their spectra on both sides and the set-valued
//! jump between them — that the YAML writer, the SVG writer and the TUI all draw.

pub mod curve;
pub mod doubled;
pub mod equilibria;
pub mod fig6;
pub mod fig7;
pub mod fig8;
pub mod fig9;
pub mod full_rules;
pub mod jump;
pub mod junction;
pub mod periodic_branches;
pub mod periodic_curve;
pub mod piecewise;
pub mod seed;
pub mod segments;
pub mod watch;

use crate::continuation::{Branch, Point, SpectrumKind, StopReason};
pub use equilibria::DiagramError;
use nalgebra::Complex;
use serde::{Deserialize, Serialize};
pub use watch::Watch;

/// Compute the paper's figure `number` (6–12; 10–12 are zooms of 9) for `params` up to
/// ω = `omega_max`, with the default settings, watched by `watch`: its continuation points
/// are counted into its control, its branches streamed as they are finished, and once it is
/// cancelled the figure stops at the next continuation step with
/// [`DiagramError::Cancelled`] rather than returning a partial figure.
pub fn compute_figure(
    number: u32,
    params: &crate::model::Params,
    omega_max: f64,
    watch: &Watch,
) -> Result<Figure, DiagramError> {
    use equilibria::EquilibriumSettings;
    use periodic_branches::PeriodicSettings;
    let eq = EquilibriumSettings {
        omega_max,
        ..EquilibriumSettings::default()
    };
    let per = PeriodicSettings {
        omega_max,
        ..PeriodicSettings::default()
    };
    let fig = match number {
        6 => fig6::figure6(params, &eq, watch),
        7 => fig7::figure7(params, &per, watch),
        8 => fig8::figure8(params, &eq, watch),
        9 => fig9::figure9(params, &per, watch),
        10..=12 => fig9::figure9(params, &per, watch).map(|f| fig9::zoom(f, number)),
        n => Err(DiagramError::Failed {
            figure: n,
            message: "the paper has no such bifurcation diagram; its diagrams are figures 6 to 12"
                .into(),
        }),
    };
    if watch.is_cancelled() {
        return Err(DiagramError::Cancelled);
    }
    fig
}

/// What the vertical axis of figure `number` shows: min ϕ̇ for Fig. 7 (the paper's
/// Fig. 7b; the Stick-slip Model has no lateral motion), r or max r for the others.
pub fn y_axis(number: u32) -> YAxis {
    if number == 7 {
        YAxis::WMin
    } else {
        YAxis::Radius
    }
}

/// A figure: branches and bifurcation points.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Figure {
    pub figure: u32,
    pub title: String,
    /// Axis names with units.
    pub x_label: String,
    pub y_label: String,
    /// Which measure of a point the vertical axis shows.
    pub y_axis: YAxis,
    /// A zoom window [ω0, ω1, y0, y1] for drawing (Figs. 10–12 are zooms of Fig. 9).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub window: Option<[f64; 4]>,
    pub branches: Vec<BranchData>,
    pub bifurcations: Vec<Bifurcation>,
}

impl Figure {
    /// The segments a located point lies on, by the labels its `branch` names.
    pub fn segments_of<'a>(&'a self, b: &'a Bifurcation) -> impl Iterator<Item = &'a BranchData> {
        b.branch
            .split(" → ")
            .filter_map(|l| self.branches.iter().find(|s| s.label == l))
    }

    /// Whether a located point lies on a segment of `family` (the equilibria's points
    /// name the family itself: `E2`, `E2 → E3`).
    /// A figure with no branches yet (a part drawn to be merged into figure `figure`).
    pub fn empty(figure: u32) -> Figure {
        Figure {
            figure,
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            y_axis: y_axis(figure),
            window: None,
            branches: Vec::new(),
            bifurcations: Vec::new(),
        }
    }

    pub fn on_family(&self, b: &Bifurcation, family: &str) -> bool {
        b.branch.split(" → ").any(|l| l == family)
            || self.segments_of(b).any(|s| s.family == family)
    }

    /// The segments of `family`.
    pub fn family<'a>(&'a self, family: &'a str) -> impl Iterator<Item = &'a BranchData> {
        self.branches.iter().filter(move |b| b.family == family)
    }
}

/// The measure on a figure's vertical axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum YAxis {
    /// r for equilibria, r_max for periodic solutions.
    Radius,
    /// min ϕ̇ over the solution (Fig. 7b).
    WMin,
}

impl YAxis {
    /// The value of a point on this axis.
    pub fn of(self, p: &PointData) -> f64 {
        match self {
            YAxis::Radius => p.r.or(p.r_max).unwrap_or(0.0),
            YAxis::WMin => p.w_min,
        }
    }
}

/// Equilibrium or periodic solution.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SolutionKind {
    Equilibrium,
    Periodic,
}

/// One labelled branch.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BranchData {
    pub label: String,
    /// The branch's name without its segment letter (`P4` for `P4b`): the paper's name of
    /// the kind of motion, by event structure (see [`segments`]).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub family: String,
    pub kind: SolutionKind,
    /// The smooth piece (mode) the branch lives in, e.g. `wall slip+`.
    pub mode: String,
    pub stop: StopReason,
    pub points: Vec<PointData>,
}

/// One solution of a branch, in the figure's terms.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PointData {
    pub omega: f64,
    /// Radial displacement (equilibria) — for periodic solutions see `r_max`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub r: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub r_max: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub period: Option<f64>,
    /// Minimum rotor speed ϕ̇ over the solution.
    pub w_min: f64,
    pub stable: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub eigenvalues: Option<Vec<[f64; 2]>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub multipliers: Option<Vec<[f64; 2]>>,
    /// The state, by component name.
    pub state: NamedValues,
    /// Periodic solutions: the events of one period in order (stick_start, contact_start, …).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub events: Vec<String>,
}

/// Values by name, serialised as a YAML map in their order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NamedValues(pub Vec<(String, f64)>);

impl NamedValues {
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl Serialize for NamedValues {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl<'de> Deserialize<'de> for NamedValues {
    /// A YAML map, its order kept.
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Ordered;
        impl<'de> serde::de::Visitor<'de> for Ordered {
            type Value = NamedValues;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a map of names to numbers")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut m: A,
            ) -> Result<NamedValues, A::Error> {
                let mut v = Vec::new();
                while let Some(entry) = m.next_entry::<String, f64>()? {
                    v.push(entry);
                }
                Ok(NamedValues(v))
            }
        }
        d.deserialize_map(Ordered)
    }
}

/// The kind of a bifurcation, by the paper's names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BifurcationType {
    Pitchfork,
    Hopf,
    Fold,
    Flip,
    NeimarkSacker,
    DiscontinuousFold,
    DiscontinuousFlip,
    DiscontinuousHopf,
    DiscontinuousNeimarkSacker,
    /// Several values cross along the jump path, of different kinds (e.g. the paper's
    /// "combined saddle-node and two Hopf bifurcations" at the E2b–E3 junction).
    DiscontinuousCombined,
    /// A boundary point where no eigenvalue crosses: the event structure changes only.
    Boundary,
}

impl BifurcationType {
    pub fn is_discontinuous(self) -> bool {
        matches!(
            self,
            BifurcationType::DiscontinuousFold
                | BifurcationType::DiscontinuousFlip
                | BifurcationType::DiscontinuousHopf
                | BifurcationType::DiscontinuousNeimarkSacker
                | BifurcationType::DiscontinuousCombined
                | BifurcationType::Boundary
        )
    }
}

/// One bifurcation (or boundary) point.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Bifurcation {
    pub label: String,
    #[serde(rename = "type")]
    pub kind: BifurcationType,
    pub discontinuous: bool,
    pub omega: f64,
    /// Value on the figure's vertical axis (for drawing the marker).
    pub y: f64,
    /// The branch (or `from → to` branches) it lies on.
    pub branch: String,
    /// Whether the location met its tolerance.
    pub converged: bool,
    /// Spectrum before / after (discontinuous ones), `[re, im]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub before: Option<Vec<[f64; 2]>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub after: Option<Vec<[f64; 2]>>,
    /// The set-valued jump: eigenvalues of (1 − q) J₋ + q J₊ along q ∈ [0, 1].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jump_path: Option<jump::JumpPath>,
    /// Signature changes: the events of one period on each side.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub events_before: Option<Vec<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub events_after: Option<Vec<String>>,
    /// Extra numbers: Hopf frequency, first Lyapunov coefficient, rotation number, …
    #[serde(default, skip_serializing_if = "NamedValues::is_empty")]
    pub details: NamedValues,
}

/// The frequency |Im λ| of the eigenvalue nearest the imaginary axis: at a located Hopf
/// point (or at c) that of the critical pair.
pub fn critical_frequency(spectrum: &crate::continuation::Spectrum) -> f64 {
    spectrum
        .values
        .iter()
        .min_by(|a, b| a.re.abs().total_cmp(&b.re.abs()))
        .map(|l| l.im.abs())
        .unwrap_or(0.0)
}

/// `[re, im]` pairs.
pub fn pairs(v: &[Complex<f64>]) -> Vec<[f64; 2]> {
    v.iter().map(|c| [c.re, c.im]).collect()
}

/// Convert a continuation point of an equilibrium branch.
pub fn equilibrium_point(p: &Point, names: &[&str], r: f64, w_min: f64) -> PointData {
    let spec = pairs(&p.spectrum.values);
    let (eigenvalues, multipliers) = match p.spectrum.kind {
        SpectrumKind::Eigenvalues => (Some(spec), None),
        SpectrumKind::Multipliers => (None, Some(spec)),
    };
    PointData {
        omega: p.lambda,
        r: Some(r),
        r_max: None,
        period: None,
        w_min,
        stable: p.spectrum.stable(),
        eigenvalues,
        multipliers,
        state: NamedValues(
            names
                .iter()
                .zip(p.u.iter())
                .map(|(n, v)| (n.to_string(), *v))
                .collect(),
        ),
        events: Vec::new(),
    }
}

/// Split a branch into labelled pieces of equal stability (e.g. e1 → e1a, e1b): a new
/// letter starts wherever the stability changes.
pub fn split_by_stability(
    label: &str,
    mode: &str,
    b: &Branch,
    points: Vec<PointData>,
) -> Vec<BranchData> {
    let mut out: Vec<BranchData> = Vec::new();
    let letters = "abcdefghijklmnopqrstuvwxyz";
    for p in points {
        match out.last_mut() {
            Some(last) if last.points.last().is_some_and(|q| q.stable == p.stable) => {
                last.points.push(p)
            }
            _ => {
                if let Some(last) = out.last_mut() {
                    // Share the switching point so the pieces join in the drawing.
                    let joint = last.points.last().cloned();
                    let k = out.len();
                    let mut next = BranchData {
                        label: format!("{label}{}", &letters[k.min(25)..k.min(25) + 1]),
                        family: label.into(),
                        kind: SolutionKind::Equilibrium,
                        mode: mode.into(),
                        stop: b.stop.clone(),
                        points: joint.into_iter().collect(),
                    };
                    next.points.push(p);
                    out.push(next);
                } else {
                    out.push(BranchData {
                        label: format!("{label}a"),
                        family: label.into(),
                        kind: SolutionKind::Equilibrium,
                        mode: mode.into(),
                        stop: b.stop.clone(),
                        points: vec![p],
                    });
                }
            }
        }
    }
    if out.len() == 1 {
        out[0].label = label.into();
    }
    out
}

/// The points of a branch with its located smooth bifurcation points inserted in order, so
/// that a change of stability is drawn at the located point, not at the next step.
pub fn with_detections(b: &Branch) -> Vec<Point> {
    let mut out = Vec::with_capacity(b.points.len() + b.detections.len());
    for (i, p) in b.points.iter().enumerate() {
        out.push(p.clone());
        for d in b.detections.iter().filter(|d| {
            d.after_index == i && !matches!(d.change, crate::continuation::Change::Boundary(_))
        }) {
            out.push(d.point.clone());
        }
    }
    out
}

/// Event names of a periodic solution's signature, as the YAML files write them.
pub fn event_names(signature: &[crate::dynamics::EventKind]) -> Vec<String> {
    signature.iter().map(|k| k.name().to_string()).collect()
}
