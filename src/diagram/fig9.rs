//! Figs. 9–12 of the paper: the full model's periodic branches, over its equilibria.
//!
//! A view of the diagram engine with the full model's switching rules
//! ([`super::full_rules`]), seeded with the trivial branch at ω = 0.05 and with the
//! stick-slip cycle that simulation finds at ω_start (it attracts), followed both ways:
//! * E1–E4 as in Fig. 8;
//! * P1, the stick-slip cycle at r = 0 in stationary coordinates, whose Neimark–Sacker
//!   point gives birth to the chain P2 → P3 → P4 → … in polar coordinates, named by event
//!   structure (see [`stick_slip_whirl_piece`]);
//! * P6 from the Hopf point on E2, through the wall into P5, until P5 shrinks onto the
//!   junction f (named [`hopf_cycle_piece`]);
//! * the period-doubled branches of the flips of both (`{piece}x2`).
//!
//! Then the branches through the attractors the jumps land on ([`super::seed`]) and the
//! junctions of branches met from two sides ([`super::junction`]) complete the figure.

use super::doubled::{add_doubled, piece_at, truly_doubled};
use super::equilibria::{DiagramError, EquilibriumKind, EquilibriumSettings, trivial_seed};
use super::fig8::{MODE, RECIPE, rules};
use super::full_rules::{Coordinates, FullRules, Kind, STICK_SLIP};
use super::periodic_branches::{
    PeriodicSettings, SECTION_SPEED, measured, r_max, settle_on_section,
};
use super::segments::{Runs, add_periodic, name_segments};
use super::{Bifurcation, BranchData, Figure, PointData, Watch, equilibrium_point};
use crate::continuation::engine::{
    Diagram, DiagramBranch, Either, Limits, Origin, Rules, Seed, explore,
};
use crate::continuation::switch::Start;
use crate::continuation::{Branch, Change, Quiet, Settings, continue_branch};
use crate::dynamics::Filippov;
use crate::model::{Form, FullPolar, FullStationary, Params};
use nalgebra::{DVector, SVector};

/// Compute Fig. 9 (with the zooms of Figs. 10–12 being views of the same data).
pub fn figure9(
    params: &Params,
    s: &PeriodicSettings,
    watch: &Watch,
) -> Result<Figure, DiagramError> {
    let mut fig = engine_figure(params, s, watch)?;
    // The motions the losses of stability jump to, where no branch above reaches them.
    super::seed::add_jump_branches(params, s, &window(s), &mut fig, watch);
    // Branches that are one, met from two sides at a corner neither continuation passes.
    super::junction::join_ends(params, s.integration, &window(s), &mut fig);
    name_segments(&mut fig);
    Ok(fig)
}

/// Fig. 9 as the engine computes it from its two seeds, before the branches seeded from
/// the jumps' attractors and the junctions are added.
pub fn engine_figure(
    params: &Params,
    s: &PeriodicSettings,
    watch: &Watch,
) -> Result<Figure, DiagramError> {
    let fail = |message: String| DiagramError::Failed { figure: 9, message };
    let rules = full_rules(params, s);
    let seeds = vec![
        equilibrium_seed(trivial_seed(MODE, 6)),
        (
            "simulated stick-slip cycle".into(),
            stick_slip_seed(&rules, s)?,
        ),
    ];
    let mut taken = Taken::new(&rules, watch);
    let diagram = explore(
        &rules,
        seeds,
        &window(s),
        &Limits::default(),
        &watch.observer(),
        &mut |b| taken.take(b),
    );
    let mut fig = taken.view(&diagram, s.omega_max).map_err(fail)?;
    fig.y_axis = super::y_axis(9);
    name_segments(&mut fig);
    Ok(fig)
}

fn equilibrium_seed((name, s): (String, Seed<EquilibriumKind>)) -> (String, Seed<Kind>) {
    let seed = Seed {
        kind: Kind::Equilibrium(s.kind),
        start: s.start,
        both_ways: s.both_ways,
        notes: s.notes,
    };
    (name, seed)
}

/// The full model's rules with the equilibria's settings of Fig. 8 up to ω_max.
#[allow(clippy::type_complexity)]
fn full_rules(
    params: &Params,
    s: &PeriodicSettings,
) -> FullRules<
    impl Fn(f64) -> Filippov<FullStationary, 6> + Copy + Sync + use<>,
    impl Fn(f64) -> Filippov<FullPolar, 5> + Copy + Sync + use<>,
    impl Fn(&DVector<f64>, f64, f64) -> SVector<f64, 5> + Copy + Sync + use<>,
> {
    let eq = EquilibriumSettings {
        omega_max: s.omega_max,
        ..EquilibriumSettings::default()
    };
    let mut equilibrium_settings = eq.continuation;
    equilibrium_settings.lambda_max = eq.omega_max;
    FullRules {
        equilibria: rules(params, eq.start_radius),
        equilibrium_settings,
        periodic_settings: window(s),
        integration: s.integration,
    }
}

fn window(s: &PeriodicSettings) -> Settings {
    let mut cont = s.continuation;
    (cont.lambda_min, cont.lambda_max) = (s.omega_min, s.omega_max);
    cont
}

/// The seed P1: the stick-slip cycle of the Stick-slip Model that simulation settles on at
/// ω_start, embedded at r = 0 (x = y = ẋ = ẏ = 0) on the section φ̇ = [`SECTION_SPEED`],
/// followed both ways in ω.
fn stick_slip_seed<MS, MP, St>(
    rules: &FullRules<MS, MP, St>,
    s: &PeriodicSettings,
) -> Result<Seed<Kind>, DiagramError>
where
    MS: Fn(f64) -> Filippov<FullStationary, 6> + Copy + Sync,
    MP: Fn(f64) -> Filippov<FullPolar, 5> + Copy + Sync,
{
    let p = (rules.equilibria.trivial)(s.omega_start).form.params;
    let ss = Filippov::exact(crate::model::StickSlip {
        params: p,
        omega: s.omega_start,
    });
    let (z, period) = settle_on_section(
        &ss,
        SVector::from([0.0, 0.5]),
        300.0,
        (1, SECTION_SPEED),
        &s.integration,
    )
    .ok_or_else(|| DiagramError::Failed {
        figure: 9,
        message: "no stick-slip cycle found by simulation".into(),
    })?;
    let mut tangent = DVector::zeros(8);
    tangent[7] = 1.0;
    Ok(Seed {
        kind: STICK_SLIP,
        start: Start {
            u: DVector::from_vec(vec![0.0, 0.0, 0.0, 0.0, z[0], z[1], period]),
            lambda: s.omega_start,
            tangent,
        },
        both_ways: true,
        notes: vec![],
    })
}

/// How a periodic branch's points are named: by the structure of the chain it belongs to.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Naming {
    /// P1, the stick-slip cycle at r = 0.
    StickSlip,
    /// The chain from P1's Neimark–Sacker point: [`stick_slip_whirl_piece`].
    StickSlipWhirl,
    /// The cycles born at the Hopf point of E2: [`hopf_cycle_piece`].
    HopfCycle,
    /// The cycles born at a Hopf point of a later whirl piece: P7.
    LaterHopfCycle,
}

impl Naming {
    fn class(self) -> fn(&PointData) -> &'static str {
        match self {
            Naming::StickSlip => |_| "P1",
            Naming::StickSlipWhirl => stick_slip_whirl_piece,
            Naming::HopfCycle => hopf_cycle_piece,
            Naming::LaterHopfCycle => |_| "P7",
        }
    }
}

/// A periodic branch drawn: its segments and located points, labelled as if it were
/// alone in a figure (the view renames on merging), with how it is named.
struct Drawn {
    naming: Naming,
    branches: Vec<BranchData>,
    bifurcations: Vec<Bifurcation>,
}

/// The branches as the engine takes them: each periodic one drawn at once (and streamed to
/// the notebook), each equilibrium piece streamed as a provisional drawing (the view
/// names the pieces and their junctions once all are known).
struct Taken<'a, R> {
    rules: &'a R,
    watch: &'a Watch,
    branches: Vec<DiagramBranch<Kind>>,
    drawn: Vec<Option<Drawn>>,
}

impl<'a, MS, MP, St> Taken<'a, FullRules<MS, MP, St>>
where
    MS: Fn(f64) -> Filippov<FullStationary, 6> + Copy + Sync,
    MP: Fn(f64) -> Filippov<FullPolar, 5> + Copy + Sync,
{
    fn new(rules: &'a FullRules<MS, MP, St>, watch: &'a Watch) -> Self {
        Taken {
            rules,
            watch,
            branches: Vec::new(),
            drawn: Vec::new(),
        }
    }

    fn take(&mut self, b: &DiagramBranch<Kind>) {
        let drawn = match b.kind {
            Kind::Equilibrium(kind) => {
                self.watch.computed(&provisional(kind, b));
                None
            }
            Kind::Periodic {
                coordinates,
                section,
                doubled,
            } => {
                let problem = self.rules.periodic(coordinates, section);
                match &problem {
                    Either::A(p) => self.draw(p, b, doubled),
                    Either::B(p) => self.draw(p, b, doubled),
                }
            }
        };
        self.branches.push(b.clone());
        self.drawn.push(drawn);
    }

    /// Fig. 9 from the engine's diagram: the equilibria as in Fig. 8, then P1, then each
    /// chain born on a bifurcation (from P1's Neimark–Sacker point, then from Hopf points),
    /// each followed by its doubled branches.
    fn view(self, diagram: &Diagram<Kind>, omega_max: f64) -> Result<Figure, String>
    where
        St: Fn(&DVector<f64>, f64, f64) -> SVector<f64, 5>,
    {
        let equilibria = diagram.restrict(|k| match k {
            Kind::Equilibrium(e) => Some(*e),
            Kind::Periodic { .. } => None,
        });
        let mut fig = self
            .rules
            .equilibria
            .view(&RECIPE, &equilibria, omega_max)?;
        fig.figure = 9;
        fig.title = "Stick-slip Whirl Model, periodic branches".into();
        fig.y_label = "r (equilibria), max r (periodic) [m]".into();
        let order = self.drawing_order();
        let mut drawn = self.drawn;
        for i in order {
            if let Some(d) = drawn[i].take() {
                super::segments::merge(&mut fig, d.branches, d.bifurcations);
            }
        }
        Ok(fig)
    }

    /// The periodic branches drawn, in the figure's order: P1, then the roots of each
    /// chain (born at P1's Neimark–Sacker point, then at Hopf points) in the engine's
    /// order, each followed by the doubled branches born on it.
    fn drawing_order(&self) -> Vec<usize> {
        let n = self.branches.len();
        let doubled =
            |i: usize| matches!(self.branches[i].kind, Kind::Periodic { doubled: true, .. });
        let parent = |i: usize| match self.branches[i].origins.first() {
            Some(Origin::Switch { branch, .. }) => Some(*branch),
            _ => None,
        };
        let naming = |i: usize| self.drawn[i].as_ref().map(|d| d.naming);
        let mut order = Vec::new();
        for chain in [
            Naming::StickSlip,
            Naming::StickSlipWhirl,
            Naming::HopfCycle,
            Naming::LaterHopfCycle,
        ] {
            for root in (0..n).filter(|&i| naming(i) == Some(chain) && !doubled(i)) {
                order.push(root);
                order.extend(
                    (0..n)
                        .filter(|&j| doubled(j) && parent(j) == Some(root) && naming(j).is_some()),
                );
            }
        }
        order
    }

    /// How the branch born at `origin` is named: after the branch it was born on.
    fn naming(&self, origin: Option<&Origin>) -> Option<Naming> {
        let Some(&Origin::Switch { branch, .. }) = origin else {
            return Some(Naming::StickSlip);
        };
        match self.branches.get(branch)?.kind {
            Kind::Equilibrium(EquilibriumKind::Whirl(_)) => Some(self.hopf_naming(branch)),
            Kind::Periodic {
                doubled: false,
                coordinates: Coordinates::Stationary,
                ..
            } => Some(Naming::StickSlipWhirl),
            _ => self.drawn.get(branch)?.as_ref().map(|d| d.naming),
        }
    }

    /// The naming of a cycle born at a Hopf point of whirl piece `piece`: the paper's P6
    /// (P5 in contact) on the piece born at c (E2); P7 on a later piece, which the paper
    /// has none of (at `stable-e3` one is born on E3).
    fn hopf_naming(&self, piece: usize) -> Naming {
        let on_e2 = matches!(
            self.branches[piece].origins.first(),
            Some(&Origin::Switch { branch, .. })
                if matches!(self.branches[branch].kind, Kind::Equilibrium(EquilibriumKind::Trivial(_)))
        );
        if on_e2 {
            Naming::HopfCycle
        } else {
            Naming::LaterHopfCycle
        }
    }

    fn draw<F: Form<N>, M: Fn(f64) -> Filippov<F, N> + Sync, const N: usize>(
        &self,
        problem: &crate::continuation::periodic::Periodic<F, N, M>,
        b: &DiagramBranch<Kind>,
        doubled: bool,
    ) -> Option<Drawn> {
        let origin = b.origins.first();
        let naming = self.naming(origin)?;
        let mut part = Figure::empty(9);
        if doubled {
            let Some(&Origin::Switch {
                branch,
                half,
                detection,
            }) = origin
            else {
                return None;
            };
            let flip = &self.branches[branch].halves[half].detections[detection];
            let half = &b.halves[0];
            if !truly_doubled(problem, half) {
                return None;
            }
            let piece = piece_at(problem, &flip.point, naming.class());
            add_doubled(problem, half, &piece, &mut part, self.watch);
        } else {
            let runs = match &b.halves[..] {
                [up, down] => Runs::BothWays { down, up },
                [one] => Runs::One(one),
                _ => return None,
            };
            let class = naming.class();
            let mode = match naming {
                Naming::StickSlip => "periodic, r = 0 (stationary coordinates)",
                _ => POLAR,
            };
            let y = measured(problem, r_max);
            let family = |p: &PointData| class(p).to_string();
            add_periodic(problem, runs, family, mode, y, &mut part, self.watch);
        }
        Some(Drawn {
            naming,
            branches: part.branches,
            bifurcations: part.bifurcations,
        })
    }
}

/// An equilibrium piece drawn before the figure is named: split by stability, labelled
/// E1 (the trivial branch) or E (a whirl piece).
fn provisional(kind: EquilibriumKind, b: &DiagramBranch<Kind>) -> Vec<BranchData> {
    let half = &b.halves[0];
    // The trivial branch in stationary coordinates at r = 0; a whirl piece in polar ones,
    // whose first component is r.
    let (label, mode, points) = match kind {
        EquilibriumKind::Trivial(m) => {
            let at = |q: &crate::continuation::Point| {
                equilibrium_point(q, &FullStationary::NAMES, 0.0, q.lambda)
            };
            ("E1", m, half.points.iter().map(at).collect())
        }
        EquilibriumKind::Whirl(m) => {
            let at = |q: &crate::continuation::Point| {
                equilibrium_point(q, &FullPolar::NAMES, q.u[0], q.lambda)
            };
            ("E", m, half.points.iter().map(at).collect())
        }
    };
    super::split_by_stability(label, &mode.describe(), half, points)
}

/// The mode of the periodic branches in polar coordinates.
const POLAR: &str = "periodic, polar coordinates";

/// The shooting problem of P6 and its start: the full model's Hopf rule
/// ([`super::full_rules::hopf_cycle`]) at the first Hopf point of a whirl equilibrium in
/// the equilibria's diagram (E2's); `None` if no whirl equilibrium has one.
#[allow(clippy::type_complexity)]
pub fn p6_start(
    params: &Params,
    s: &PeriodicSettings,
) -> Option<(
    crate::continuation::periodic::Periodic<
        FullPolar,
        5,
        impl Fn(f64) -> Filippov<FullPolar, 5> + Copy + Sync + use<>,
    >,
    Start,
)> {
    let rules = full_rules(params, s);
    let eq = &rules.equilibria;
    let cont = rules.equilibrium_settings;
    let diagram = super::equilibria::from_the_trivial_branch(eq, MODE, 6, &cont, &Quiet);
    diagram.branches.iter().find_map(|b| {
        let EquilibriumKind::Whirl(_) = b.kind else {
            return None;
        };
        let first = b.halves[0].points.first()?;
        let near = Start {
            u: first.u.clone(),
            lambda: first.lambda,
            tangent: first.tangent.clone(),
        };
        let Either::B(whirl) = eq.problem(&b.kind, &near) else {
            return None;
        };
        let seed = b
            .detections()
            .filter(|d| d.change == Change::Hopf)
            .find_map(|d| super::full_rules::hopf_cycle(&whirl, d))?;
        let Kind::Periodic { section, .. } = seed.kind else {
            return None;
        };
        let problem =
            crate::continuation::periodic::Periodic::new(eq.polar, section, s.integration);
        Some((problem, seed.start))
    })
}

/// P6 from its start ([`p6_start`]) through the wall or, with `stop_at_wall`, until it
/// reaches it; `None` if there is no Hopf point to start from.
#[allow(clippy::type_complexity)]
pub fn branch_p6(
    params: &Params,
    s: &PeriodicSettings,
    stop_at_wall: bool,
    watch: &Watch,
) -> Option<(
    crate::continuation::periodic::Periodic<
        FullPolar,
        5,
        impl Fn(f64) -> Filippov<FullPolar, 5> + Copy + Sync + use<>,
    >,
    Branch,
)> {
    let (mut p6, start) = p6_start(params, s)?;
    p6.stop_at_grazing = stop_at_wall;
    let b6 = continue_branch(
        &p6,
        &start.u,
        start.lambda,
        &start.tangent,
        &window(s),
        &mut watch.observer(),
    );
    Some((p6, b6))
}

/// The paper's name for a piece of the chain from P1's Neimark–Sacker point by its event
/// structure (Section 9.3): P2 combines stick-slip and whirl without touching the wall, P3
/// has contact and stick, P4 contact without stick. An orbit that never leaves the wall
/// has no contact events, but rolling ones.
pub fn stick_slip_whirl_piece(p: &PointData) -> &'static str {
    let has = |names: &[&str]| p.events.iter().any(|x| names.contains(&x.as_str()));
    let contact = has(&["contact_start", "contact_end", "roll_start", "roll_end"]);
    match (contact, has(&["stick_start", "stick_end"])) {
        (false, _) => "P2",
        (true, true) => "P3",
        (true, false) => "P4",
    }
}

/// The paper's name for a piece of the chain born at E2's Hopf point: P6 free of the wall,
/// P5 once it has contact (Section 9.3).
pub fn hopf_cycle_piece(p: &PointData) -> &'static str {
    if p.events.iter().any(|e| e == "contact_start") {
        "P5"
    } else {
        "P6"
    }
}

/// Figs. 10–12: zooms of Fig. 9 (the paper's figures are lost, so the windows are chosen
/// from the data and the paper's text): Fig. 10 frames the periodic branches P2–P6; Fig. 11
/// the junctions of P2–P6 near the wall r = R_c (f lies on the wall), from P2–P3 (ω ≈ 2.36)
/// to beyond f; Fig. 12 the corner of P5, P6 and f, from where P6 reaches the wall to f,
/// each with its own r range about R_c.
pub fn zoom(mut fig: Figure, figure: u32) -> Figure {
    let f = fig
        .bifurcations
        .iter()
        .find(|b| b.discontinuous && fig.on_family(b, "E2") && fig.on_family(b, "E3"))
        .map(|b| (b.omega, b.y));
    let periodic: Vec<f64> = fig
        .branches
        .iter()
        .filter(|b| b.kind == super::SolutionKind::Periodic && b.family != "P1")
        .flat_map(|b| b.points.iter().map(|p| p.omega))
        .collect();
    let (lo, hi) = periodic
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &w| {
            (a.min(w), b.max(w))
        });
    fig.window = match (figure, f) {
        (10, _) if lo.is_finite() => Some([lo - 0.05, hi + 0.05, 0.0, 1.1]),
        (11, Some((w, r))) => Some([w - 0.32, w + 0.07, 0.97 * r, 1.045 * r]),
        (12, Some((w, r))) => Some([w - 0.11, w + 0.012, 0.99 * r, 1.015 * r]),
        _ => None,
    };
    fig.title = format!("{} (zoom)", fig.title);
    fig.figure = figure;
    fig
}
