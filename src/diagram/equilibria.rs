//! The equilibrium diagrams (Figs. 6 and 8): one set of switching rules
//! ([`EquilibriumRules`]) for the diagram engine, and one view of its diagram.
//!
//! The trivial branch (r = 0) is followed in stationary coordinates, where it is regular;
//! at c a complex pair crosses the imaginary axis (in stationary coordinates the forward
//! whirl is a circular periodic motion, so c is a Hopf point there, and a pitchfork in
//! r ↦ −r in polar coordinates). From c the forward-whirl branch starts in polar
//! coordinates at r = ε with the crossing frequency as whirl speed, and is followed through
//! its boundary points: f, where it reaches the wall (r = R_c, slipping contact begins),
//! and d, where the slip velocity reaches zero and pure rolling begins.

use super::jump::jump_path;
use super::piecewise::{Junction, into_next_piece, junction};
use super::{
    Bifurcation, BifurcationType, BranchData, Figure, NamedValues, critical_frequency,
    equilibrium_point, pairs, split_by_stability, with_detections,
};
use crate::continuation::engine::{Diagram, Either, Limits, Origin, Rules, Seed, explore};
use crate::continuation::equilibrium::Equilibrium;
use crate::continuation::hopf::first_lyapunov;
use crate::continuation::spectrum::eigenvalues;
use crate::continuation::switch::Start;
use crate::continuation::{
    Branch, Change, Detection, Location, Observer, Point, Settings, SpectrumKind,
};
use crate::dynamics::{Filippov, Mode};
use crate::model::Form;
use nalgebra::{DVector, SVector};

/// Settings of an equilibrium diagram.
#[derive(Clone, Copy, Debug)]
pub struct EquilibriumSettings {
    /// ω window [rad/s].
    pub omega_max: f64,
    /// Radius at which the whirl branch is started from c.
    pub start_radius: f64,
    pub continuation: Settings,
}

impl Default for EquilibriumSettings {
    fn default() -> Self {
        EquilibriumSettings {
            omega_max: 6.0,
            start_radius: 1e-3,
            continuation: Settings {
                ds: 0.02,
                ds_max: 0.05,
                lambda_min: 0.0,
                lambda_max: 6.0,
                ..Settings::default()
            },
        }
    }
}

/// Why a figure could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum DiagramError {
    #[error("figure {figure}: {message}")]
    Failed { figure: u32, message: String },
    #[error("cancelled")]
    Cancelled,
}

/// What distinguishes Fig. 6 from Fig. 8.
pub struct Recipe {
    pub figure: u32,
    pub title: &'static str,
    /// Branch label prefix: `e` (Whirl Model) or `E` (full model).
    pub prefix: &'static str,
}

/// Compute an equilibrium diagram: the engine ([`explore`]) follows the trivial branch of
/// `trivial` in `trivial_mode` from ω = 0.05, and the [`EquilibriumRules`] switch onto the
/// whirl branch of `polar` at c (started from `polar_start(u_c, Ω_c, ε)`) and through each
/// of its boundary points; the figure is a view of the engine's diagram, returned with the
/// typed detections behind its labels ([`Labelled`]).
#[allow(clippy::too_many_arguments)]
pub fn equilibria<FS, FP, MS, MP, St, const NS: usize, const NP: usize>(
    recipe: &Recipe,
    trivial: MS,
    trivial_mode: Mode,
    polar: MP,
    polar_mode: Mode,
    polar_start: St,
    s: &EquilibriumSettings,
    watch: &super::Watch,
) -> Result<(Figure, Vec<Labelled>), DiagramError>
where
    FS: Form<NS>,
    FP: Form<NP>,
    MS: Fn(f64) -> Filippov<FS, NS> + Copy + Sync,
    MP: Fn(f64) -> Filippov<FP, NP> + Copy + Sync,
    St: Fn(&DVector<f64>, f64, f64) -> SVector<f64, NP> + Sync,
{
    let fail = |message: String| DiagramError::Failed {
        figure: recipe.figure,
        message,
    };
    let mut cont = s.continuation;
    cont.lambda_max = s.omega_max;
    let rules = EquilibriumRules {
        trivial,
        polar,
        polar_mode,
        polar_start,
        start_radius: s.start_radius,
    };
    let diagram = from_the_trivial_branch(&rules, trivial_mode, NS, &cont, &watch.observer());
    let (fig, labelled) = rules
        .view_labelled(recipe, &diagram, s.omega_max)
        .map_err(fail)?;
    watch.computed(&fig.branches);
    Ok((fig, labelled))
}

/// A point an equilibrium figure labels (c, f, d, g, h, H1, F1, …), as the continuation
/// located it: the typed result behind the figure's label, for code that goes on from a
/// labelled point (a curve of it in a second parameter) without reading the label back
/// out of the figure.
#[derive(Clone, Debug)]
pub struct Labelled {
    /// The label the figure gives the point.
    pub label: String,
    /// The piece the detection is on: its coordinates and mode (for a junction f, d, …,
    /// the piece that ends there).
    pub kind: EquilibriumKind,
    /// The located detection (for a junction, `Change::Boundary(i)` with the index of the
    /// region value of `kind`'s mode that reached zero).
    pub detection: Detection,
}

/// The whirl branch and the pieces it passes into at its boundary points (f, d, g): at
/// most this many.
pub(super) const MAX_PIECES: usize = 4;

/// The engine's diagram of an equilibrium figure: the trivial branch (state dimension `n`)
/// in `mode` from ω = 0.05 at rest, and every piece the rules switch to from it, at most
/// [`MAX_PIECES`] deep.
pub(super) fn from_the_trivial_branch<R, O>(
    rules: &R,
    mode: Mode,
    n: usize,
    cont: &Settings,
    observer: &O,
) -> Diagram<EquilibriumKind>
where
    R: Rules<Kind = EquilibriumKind> + Sync,
    O: Observer + Clone + Send + Sync,
{
    let limits = Limits {
        depth: MAX_PIECES,
        ..Limits::default()
    };
    let seeds = vec![trivial_seed(mode, n)];
    explore(rules, seeds, cont, &limits, observer, &mut |_| Vec::new())
}

/// The seed of an equilibrium diagram: the trivial branch (state dimension `n`) in `mode`
/// at rest at ω = 0.05, followed up in ω.
pub(super) fn trivial_seed(mode: Mode, n: usize) -> (String, Seed<EquilibriumKind>) {
    let mut t0 = DVector::zeros(n + 1);
    t0[n] = 1.0;
    let seed = Seed {
        kind: EquilibriumKind::Trivial(mode),
        start: Start {
            u: DVector::zeros(n),
            lambda: 0.05,
            tangent: t0,
        },
        both_ways: false,
        notes: vec![],
    };
    ("the trivial branch at ω = 0.05".into(), seed)
}

/// What an equilibrium branch of Figs. 6 and 8 is posed in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EquilibriumKind {
    /// The trivial branch r = 0, in stationary coordinates, where it is regular.
    Trivial(Mode),
    /// A whirl branch in polar coordinates, in one mode (smooth piece) of the system.
    Whirl(Mode),
}

/// The switching rules of an equilibrium diagram:
/// - **c**: the first detection of the trivial branch where a lateral eigenvalue is on
///   the imaginary axis (see [`lateral_hopf`]) → the whirl branch, started in polar
///   coordinates at r = ε with the crossing frequency as whirl speed, growing in r;
/// - **a boundary point** of a whirl branch (f: the wall is reached; d: the slip velocity
///   vanishes) → the same branch in the mode the Filippov rule of `dynamics` chooses on
///   the other side, going into that piece.
pub struct EquilibriumRules<MS, MP, St> {
    pub trivial: MS,
    pub polar: MP,
    pub polar_mode: Mode,
    pub polar_start: St,
    pub start_radius: f64,
}

type Posed<FS, MS, FP, MP, const NS: usize, const NP: usize> =
    Either<Equilibrium<FS, NS, MS>, Equilibrium<FP, NP, MP>>;

impl<FS, FP, MS, MP, St, const NS: usize, const NP: usize> Rules for EquilibriumRules<MS, MP, St>
where
    FS: Form<NS>,
    FP: Form<NP>,
    MS: Fn(f64) -> Filippov<FS, NS> + Copy,
    MP: Fn(f64) -> Filippov<FP, NP> + Copy,
    St: Fn(&DVector<f64>, f64, f64) -> SVector<f64, NP>,
{
    type Kind = EquilibriumKind;
    type Problem = Posed<FS, MS, FP, MP, NS, NP>;

    fn problem(&self, kind: &EquilibriumKind, near: &Start) -> Self::Problem {
        match *kind {
            EquilibriumKind::Trivial(mode) => Either::A(Equilibrium::new(
                self.trivial,
                mode,
                &to_s(&near.u),
                near.lambda,
            )),
            EquilibriumKind::Whirl(mode) => Either::B(Equilibrium::new(
                self.polar,
                mode,
                &to_s(&near.u),
                near.lambda,
            )),
        }
    }

    fn switch(
        &self,
        kind: &EquilibriumKind,
        problem: &Self::Problem,
        branch: &Branch,
        d: &Detection,
    ) -> Vec<Seed<EquilibriumKind>> {
        match (kind, problem) {
            (EquilibriumKind::Trivial(_), Either::A(trivial)) => {
                let is_c =
                    lateral_hopf(trivial, &branch.detections).is_some_and(|c| std::ptr::eq(c, d));
                is_c.then(|| self.whirl_start(d)).into_iter().collect()
            }
            (EquilibriumKind::Whirl(mode), Either::B(_)) => match d.change {
                Change::Boundary(i) => self.next_piece(*mode, i, &d.point).into_iter().collect(),
                _ => Vec::new(),
            },
            _ => Vec::new(),
        }
    }
}

impl<FS, FP, MS, MP, St, const NS: usize, const NP: usize> EquilibriumRules<MS, MP, St>
where
    FS: Form<NS>,
    FP: Form<NP>,
    MS: Fn(f64) -> Filippov<FS, NS> + Copy,
    MP: Fn(f64) -> Filippov<FP, NP> + Copy,
    St: Fn(&DVector<f64>, f64, f64) -> SVector<f64, NP>,
{
    /// The rule at c: the pair on the imaginary axis there has the whirl speed at r → 0 as
    /// its frequency.
    fn whirl_start(&self, c: &Detection) -> Seed<EquilibriumKind> {
        let whirl_speed = critical_frequency(&c.point.spectrum);
        let z0 = (self.polar_start)(&c.point.u, whirl_speed, self.start_radius);
        let mut t0 = DVector::zeros(NP + 1);
        t0[0] = 1.0;
        Seed {
            kind: EquilibriumKind::Whirl(self.polar_mode),
            start: Start {
                u: DVector::from_column_slice(z0.as_slice()),
                lambda: c.point.lambda,
                tangent: t0,
            },
            both_ways: false,
            notes: vec![("whirl_speed", whirl_speed)],
        }
    }

    /// The rule at a boundary point `end` where region value `index` of `mode` reached
    /// zero: the piece on the other side (see [`super::piecewise::into_next_piece`]).
    fn next_piece(&self, mode: Mode, index: usize, end: &Point) -> Option<Seed<EquilibriumKind>> {
        let (next_mode, tangent) = into_next_piece(self.polar, mode, index, end)?;
        Some(Seed {
            kind: EquilibriumKind::Whirl(next_mode),
            start: Start {
                u: end.u.clone(),
                lambda: end.lambda,
                tangent,
            },
            both_ways: false,
            notes: vec![],
        })
    }

    /// The view: the trivial branch (label `{prefix}1`, with c and its other bifurcations),
    /// then the chain of whirl pieces (`{prefix}2` …) with their smooth bifurcations and the
    /// junctions f, d, g, h between them.
    pub(super) fn view(
        &self,
        recipe: &Recipe,
        diagram: &Diagram<EquilibriumKind>,
        omega_max: f64,
    ) -> Result<Figure, String> {
        Ok(self.view_labelled(recipe, diagram, omega_max)?.0)
    }

    /// [`Self::view`] with the detection behind each label: recorded where the label is
    /// given, so the two cannot disagree.
    pub(super) fn view_labelled(
        &self,
        recipe: &Recipe,
        diagram: &Diagram<EquilibriumKind>,
        omega_max: f64,
    ) -> Result<(Figure, Vec<Labelled>), String> {
        let p = recipe.prefix;
        let trivial = diagram.branches.first().ok_or_else(|| {
            format!(
                "the trivial branch {p}1 could not be started: {:?}",
                diagram.unfollowed
            )
        })?;
        let b1 = &trivial.halves[0];
        let pieces = chain(diagram);
        let c = pieces
            .first()
            .and_then(|&(_, at)| at)
            .map(|i| &b1.detections[i])
            .ok_or_else(|| {
                format!(
                    "no bifurcation c on {p}1: no lateral eigenvalue of the trivial branch crosses the imaginary axis for omega up to {omega_max} (with D = 0 the crossing is a degenerate double zero, not detected)"
                )
            })?;
        let whirl_speed = critical_frequency(&c.point.spectrum);
        let trivial_points = with_detections(b1)
            .iter()
            .map(|q| equilibrium_point(q, &FS::NAMES, 0.0, q.lambda))
            .collect();
        let trivial_mode = match trivial.kind {
            EquilibriumKind::Trivial(m) | EquilibriumKind::Whirl(m) => m,
        };
        let mut branches = split_by_stability(
            &format!("{p}1"),
            &trivial_mode.describe(),
            b1,
            trivial_points,
        );
        let mut bifurcations = vec![Bifurcation {
            label: "c".into(),
            kind: BifurcationType::Pitchfork,
            discontinuous: false,
            omega: c.point.lambda,
            y: 0.0,
            branch: format!("{p}1"),
            converged: c.location == Location::Converged,
            before: None,
            after: None,
            jump_path: None,
            events_before: None,
            events_after: None,
            details: NamedValues(vec![("whirl_speed".into(), whirl_speed)]),
        }];
        let mut labelled = vec![Labelled {
            label: "c".into(),
            kind: trivial.kind,
            detection: c.clone(),
        }];
        for d in b1.detections.iter().filter(|d| !std::ptr::eq(*d, c)) {
            if let Some(label) = push_smooth(&mut bifurcations, d, &format!("{p}1"), 0.0) {
                labelled.push(Labelled {
                    label,
                    kind: trivial.kind,
                    detection: d.clone(),
                });
            }
        }
        let labels: Vec<String> = (2..=6).map(|k| format!("{p}{k}")).collect();
        let junction_labels = ["f", "d", "g", "h"];
        let lyapunov = |mode: Mode, pt: &Point, frequency: f64| {
            let problem = Equilibrium::new(self.polar, mode, &to_s::<NP>(&pt.u), pt.lambda);
            let jac = |x: &DVector<f64>| {
                nalgebra::DMatrix::from_column_slice(
                    NP,
                    NP,
                    problem.field_jacobian(&to_s(x), pt.lambda).as_slice(),
                )
            };
            first_lyapunov(&jac, &pt.u, frequency)
        };
        for (k, &(id, _)) in pieces.iter().enumerate() {
            let piece = &diagram.branches[id];
            let EquilibriumKind::Whirl(mode) = piece.kind else {
                return Err(format!(
                    "piece {k} of the whirl branch is not in polar coordinates"
                ));
            };
            // The boundary point the next piece was born at.
            let end = pieces
                .get(k + 1)
                .and_then(|&(_, at)| at)
                .map(|i| &piece.halves[0].detections[i]);
            let junction = end.and_then(|d| match d.change {
                Change::Boundary(index) => junction(self.polar, mode, index, &d.point),
                _ => None,
            });
            let given = add_piece(
                &mut branches,
                &mut bifurcations,
                (mode, &piece.halves[0], junction.as_ref()),
                &FP::NAMES,
                &lyapunov,
                &labels[k],
                junction_labels.get(k).copied(),
                &labels[k + 1],
            )?;
            labelled.extend(given.into_iter().map(|(label, d)| Labelled {
                label,
                kind: piece.kind,
                detection: d.clone(),
            }));
            // The junction's label goes with the boundary detection the next piece was
            // born at.
            if let (Some(_), Some(jl), Some(d)) = (junction.as_ref(), junction_labels.get(k), end) {
                labelled.push(Labelled {
                    label: (*jl).into(),
                    kind: piece.kind,
                    detection: d.clone(),
                });
            }
        }
        let figure = Figure {
            figure: recipe.figure,
            title: recipe.title.into(),
            x_label: "rotary speed ω [rad/s]".into(),
            y_label: "radial displacement r [m]".into(),
            y_axis: super::y_axis(recipe.figure),
            window: None,
            branches,
            bifurcations,
        };
        Ok((figure, labelled))
    }
}

/// The whirl pieces in their order along the branch, each with the detection of its
/// parent it was born at: the piece born on the trivial branch (at c), then each piece born
/// on the one before.
fn chain<K>(diagram: &Diagram<K>) -> Vec<(usize, Option<usize>)> {
    let born_on = |parent: usize| {
        diagram.branches.iter().position(|b| {
            matches!(b.origins.first(), Some(Origin::Switch { branch, .. }) if *branch == parent)
        })
    };
    let mut out: Vec<(usize, Option<usize>)> = Vec::new();
    let mut parent = 0;
    while let Some(child) = born_on(parent) {
        let at = match diagram.branches[child].origins[0] {
            Origin::Switch { detection, .. } => Some(detection),
            Origin::Seed(_) => None,
        };
        out.push((child, at));
        parent = child;
    }
    out
}

/// The detection of the trivial branch where the whirl branch bifurcates: the critical
/// value lives in the lateral coordinates (at r = 0 the lateral block x, y, ẋ, ẏ — the
/// first four components of every stationary form — decouples from torsion). Usually a
/// complex pair (a Hopf point in stationary coordinates, whirl speed Ω_e > 0); without
/// fluid damping (D = 0, whirl speed 0) a real eigenvalue through 0 (a pitchfork).
fn lateral_hopf<'a, F: Form<N>, M: Fn(f64) -> Filippov<F, N> + Copy, const N: usize>(
    problem: &Equilibrium<F, N, M>,
    ds: &'a [Detection],
) -> Option<&'a Detection> {
    let candidates = [Change::Hopf, Change::BranchPoint, Change::RealCrossing];
    ds.iter()
        .filter(|d| candidates.contains(&d.change))
        .find(|d| {
            let z = SVector::<f64, N>::from_iterator(d.point.u.iter().copied());
            let j = problem.field_jacobian(&z, d.point.lambda);
            let block = nalgebra::DMatrix::from_fn(4, 4, |r, c| j[(r, c)]);
            eigenvalues(&block).is_ok_and(|ev| ev.iter().any(|l| l.re.abs() < 1e-6))
        })
}

/// Push the smooth bifurcation of `d` (none for the other changes) and return its label.
fn push_smooth(
    bifurcations: &mut Vec<Bifurcation>,
    d: &Detection,
    branch: &str,
    y: f64,
) -> Option<String> {
    let kind = match d.change {
        Change::Fold => BifurcationType::Fold,
        Change::Hopf => BifurcationType::Hopf,
        Change::BranchPoint => BifurcationType::Pitchfork,
        Change::NeimarkSacker => BifurcationType::NeimarkSacker,
        Change::PeriodDoubling => BifurcationType::Flip,
        Change::RealCrossing | Change::Boundary(_) | Change::Signature | Change::Test(_) => {
            return None;
        }
    };
    let n = bifurcations.iter().filter(|b| b.kind == kind).count() + 1;
    let frequency = critical_frequency(&d.point.spectrum);
    let details = match kind {
        BifurcationType::Hopf => NamedValues(vec![("frequency".into(), frequency)]),
        _ => NamedValues::default(),
    };
    let short = match kind {
        BifurcationType::Hopf => "H",
        BifurcationType::Fold => "F",
        BifurcationType::NeimarkSacker => "NS",
        BifurcationType::Flip => "PD",
        _ => "BP",
    };
    let label = format!("{short}{n}");
    bifurcations.push(Bifurcation {
        label: label.clone(),
        kind,
        discontinuous: false,
        omega: d.point.lambda,
        y,
        branch: branch.into(),
        converged: d.location == Location::Converged,
        before: None,
        after: None,
        jump_path: None,
        events_before: None,
        events_after: None,
        details,
    });
    Some(label)
}

/// Add one whirl piece's branches and bifurcations; return the labels of its smooth
/// bifurcations with their detections.
#[allow(clippy::too_many_arguments)]
fn add_piece<'a, const N: usize>(
    branches: &mut Vec<BranchData>,
    bifurcations: &mut Vec<Bifurcation>,
    (mode, branch, junction): (Mode, &'a Branch, Option<&Junction<N>>),
    names: &[&str],
    lyapunov: &dyn Fn(Mode, &crate::continuation::Point, f64) -> Option<f64>,
    label: &str,
    junction_label: Option<&str>,
    next_label: &str,
) -> Result<Vec<(String, &'a Detection)>, String> {
    let points = with_detections(branch)
        .iter()
        .map(|q| equilibrium_point(q, names, q.u[0], q.lambda))
        .collect();
    branches.extend(split_by_stability(label, &mode.describe(), branch, points));
    let mut given = Vec::new();
    for d in &branch.detections {
        if let Some(l) = push_smooth(bifurcations, d, label, d.point.u[0]) {
            given.push((l, d));
        }
        if d.change == Change::Hopf
            && let Some(last) = bifurcations.last_mut()
        {
            let frequency = last.details.0.first().map(|(_, f)| *f).unwrap_or(0.0);
            if let Some(l1) = lyapunov(mode, &d.point, frequency) {
                last.details
                    .0
                    .push(("first_lyapunov_coefficient".into(), l1));
            }
        }
    }
    if let (Some(j), Some(jl)) = (junction, junction_label) {
        let path = jump_path(&j.j_minus, &j.j_plus, SpectrumKind::Eigenvalues, 100)
            .map_err(|e| e.to_string())?;
        bifurcations.push(Bifurcation {
            label: jl.into(),
            kind: path.classify(),
            discontinuous: true,
            omega: j.omega,
            y: j.z[0],
            branch: format!("{label} → {next_label}"),
            converged: true,
            before: Some(pairs(&j.before.values)),
            after: Some(pairs(&j.after.values)),
            jump_path: Some(path),
            events_before: None,
            events_after: None,
            details: NamedValues(vec![
                ("domega_ds_before".into(), j.omega_rate_before),
                ("domega_ds_after".into(), j.omega_rate_after),
                // Slope of the radius (the first polar component) on each side.
                (
                    "dr_domega_before".into(),
                    j.tangent_before[0] / j.tangent_before[N],
                ),
                (
                    "dr_domega_after".into(),
                    j.tangent_after[0] / j.tangent_after[N],
                ),
            ]),
        });
    }
    Ok(given)
}

fn to_s<const N: usize>(u: &DVector<f64>) -> SVector<f64, N> {
    SVector::from_iterator(u.iter().copied())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::continuation::Quiet;
    use crate::dynamics::{Friction, Wall};
    use crate::model::{Params, WhirlPolar, WhirlStationary};

    /// The switching rules of Fig. 6, run by the engine on the Whirl Model at the paper's
    /// parameters: c → the whirl branch; f (the wall reached) → slipping contact; d (the
    /// slip velocity zero) → pure rolling.
    #[test]
    fn the_rules_switch_at_c_then_through_f_and_d_into_the_modes_the_filippov_rule_chooses() {
        let p = Params::default();
        let free = Mode {
            bit: None,
            wall: Some(Wall::Free),
        };
        let rules = EquilibriumRules {
            trivial: move |omega| Filippov::exact(WhirlStationary { params: p, omega }),
            polar: move |omega| Filippov::exact(WhirlPolar { params: p, omega }),
            polar_mode: free,
            polar_start: |_: &DVector<f64>, whirl_speed: f64, eps: f64| {
                SVector::from([eps, 0.0, whirl_speed])
            },
            start_radius: 1e-3,
        };
        let s = EquilibriumSettings::default();
        let d = from_the_trivial_branch(&rules, free, 4, &s.continuation, &Quiet);
        let kinds: Vec<EquilibriumKind> = d.branches.iter().map(|b| b.kind).collect();
        let contact = |f| Mode {
            bit: None,
            wall: Some(Wall::Contact(f)),
        };
        assert_eq!(
            kinds[..2],
            [EquilibriumKind::Trivial(free), EquilibriumKind::Whirl(free)]
        );
        assert!(
            matches!(kinds[2], EquilibriumKind::Whirl(m) if m == contact(Friction::Slipping(crate::model::Sign::Neg)) || m == contact(Friction::Slipping(crate::model::Sign::Pos))),
            "{kinds:?}"
        );
        assert_eq!(
            kinds[3],
            EquilibriumKind::Whirl(contact(Friction::Sticking)),
            "{kinds:?}"
        );
        // c: the whirl branch starts at r = ε with the crossing pair's frequency as its
        // whirl speed, on the trivial branch's lateral crossing.
        let whirl = &d.branches[1];
        let Origin::Switch {
            branch: 0,
            detection,
            ..
        } = whirl.origins[0]
        else {
            panic!("{:?}", whirl.origins);
        };
        let c = &d.branches[0].halves[0].detections[detection];
        let first = &whirl.halves[0].points[0];
        assert!((first.u[0] - 1e-3).abs() < 1e-12 && (first.lambda - c.point.lambda).abs() < 1e-6);
        let speed = whirl
            .notes
            .iter()
            .find(|(n, _)| *n == "whirl_speed")
            .unwrap()
            .1;
        assert_eq!(speed, critical_frequency(&c.point.spectrum));
        // f and d: each piece is born at the boundary point where its parent ended, and
        // its first step goes into its own region.
        for k in 2..4 {
            let (parent, child) = (&d.branches[k - 1].halves[0], &d.branches[k].halves[0]);
            let Origin::Switch {
                branch, detection, ..
            } = d.branches[k].origins[0]
            else {
                panic!();
            };
            assert_eq!(branch, k - 1);
            assert!(matches!(
                parent.detections[detection].change,
                Change::Boundary(_)
            ));
            // (re-solved in the new mode: the corrector accepts |F| ≤ 10 newton_tol, with
            // updates below newton_tol · max(|x|, 1))
            let end = &parent.points.last().unwrap().u;
            let moved = (&child.points[0].u - end).amax();
            let bound =
                10.0 * s.continuation.newton_tol * end.amax().max(child.points[0].lambda).max(1.0);
            assert!(moved < bound, "{moved:e} vs {bound:e}");
            assert!(child.points[1].region.iter().all(|&h| h > 0.0));
        }
    }
}
