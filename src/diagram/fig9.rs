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
//! As each of these periodic branches is taken, the view seeds the engine with more: the
//! attractors that the motion jumps to where the branch loses stability, found by
//! simulation ([`super::seed::attractor_seeds`]), unless a branch taken already holds
//! them. They are followed in the same run, while the rest of the diagram is still being
//! computed (waiting for the whole diagram first put their branches on the critical path
//! of the figure, a third of its time). Their branches switch by the same rules, and past
//! a section tangency onto the section φ̇ = 0 ([`super::full_rules::past_tangency`]); their
//! own losses of stability seed nothing. The junctions of branches met from two sides
//! ([`super::junction`]) complete the figure.

use super::doubled::{add_doubled, piece_at, truly_doubled};
use super::equilibria::{DiagramError, EquilibriumKind, EquilibriumSettings, trivial_seed};
use super::fig8::{MODE, RECIPE, rules};
use super::full_rules::{ATTRACTOR, Coordinates, FullRules, Kind, STICK_SLIP, SWITCHED};
use super::periodic_branches::{
    PeriodicSettings, SECTION_SPEED, measured, r_max, settle_on_section,
};
use super::segments::{Runs, add_periodic, name_segments};
use super::{Bifurcation, BranchData, Figure, PointData, Watch, equilibrium_point};
use crate::continuation::engine::{
    Diagram, DiagramBranch, Either, Finished, Limits, Origin, Rules, Seed, explore,
};
use crate::continuation::switch::Start;
use crate::continuation::{Branch, Change, Quiet, Settings, StopReason, continue_branch};
use crate::dynamics::Filippov;
use crate::model::{Form, FullPolar, FullStationary, Params};
use nalgebra::{DVector, SVector};

/// Compute Fig. 9 (with the zooms of Figs. 10–12 being views of the same data).
pub fn figure9(
    params: &Params,
    s: &PeriodicSettings,
    watch: &Watch,
) -> Result<Figure, DiagramError> {
    let rules = full_rules(params, s);
    let mut taken = Taken::new(&rules, watch);
    // The motions the losses of stability jump to, where no branch taken reaches them.
    let diagram = first_diagram(&rules, s, watch, &mut |b| {
        taken.take(b);
        taken.attractor_seeds(b, params, s)
    })?;
    let mut fig = taken.figure(&diagram, s.omega_max).map_err(fail)?;
    // Branches that are one, met from two sides at a corner neither continuation passes.
    super::junction::join_ends(params, s.integration, &window(s), &mut fig);
    name_segments(&mut fig);
    Ok(fig)
}

/// The branch through the converged attractor `point` (see
/// [`super::seed::attractor_seed`]), followed by the engine with the full model's rules —
/// both ways, with the doubled branches at its flips and past its section tangencies — and
/// drawn into `fig`, joined to a branch of `fig` where a half stops at a corner on it: what
/// `stickwhirl continue` and the notebook's `c` add to a diagram.
pub fn add_attractor_branch(
    params: &Params,
    s: &PeriodicSettings,
    point: &crate::continuation::Point,
    fig: &mut Figure,
    watch: &Watch,
) {
    let rules = full_rules(params, s);
    let mut taken = Taken::new(&rules, watch);
    let seeds = vec![(
        "the simulated attractor".to_string(),
        super::seed::attractor_seed(point),
    )];
    let diagram = explore(
        &rules,
        seeds,
        &window(s),
        &Limits::default(),
        &watch.observer(),
        &mut |b| {
            taken.take(b);
            Vec::new()
        },
    );
    taken.draw_into(&diagram, fig);
}

fn fail(message: String) -> DiagramError {
    DiagramError::Failed { figure: 9, message }
}

/// Fig. 9 as the engine computes it from its two seeds, before the branches seeded from
/// the jumps' attractors and the junctions are added.
pub fn engine_figure(
    params: &Params,
    s: &PeriodicSettings,
    watch: &Watch,
) -> Result<Figure, DiagramError> {
    let rules = full_rules(params, s);
    let mut taken = Taken::new(&rules, watch);
    let diagram = first_diagram(&rules, s, watch, &mut |b| {
        taken.take(b);
        Vec::new()
    })?;
    let mut fig = taken.figure(&diagram, s.omega_max).map_err(fail)?;
    name_segments(&mut fig);
    Ok(fig)
}

/// The engine's diagram from the two seeds (the trivial branch, the simulated stick-slip
/// cycle), each branch handed to `finished` as it is computed (which may answer with more
/// seeds, see [`explore`]).
fn first_diagram<MS, MP, St>(
    rules: &FullRules<MS, MP, St>,
    s: &PeriodicSettings,
    watch: &Watch,
    finished: &mut Finished<Kind>,
) -> Result<Diagram<Kind>, DiagramError>
where
    MS: Fn(f64) -> Filippov<FullStationary, 6> + Copy + Sync,
    MP: Fn(f64) -> Filippov<FullPolar, 5> + Copy + Sync,
    St: Fn(&DVector<f64>, f64, f64) -> SVector<f64, 5> + Sync,
{
    let seeds = vec![
        equilibrium_seed(trivial_seed(MODE, 6)),
        (
            "simulated stick-slip cycle".into(),
            stick_slip_seed(rules, s)?,
        ),
    ];
    Ok(explore(
        rules,
        seeds,
        &window(s),
        &Limits::default(),
        &watch.observer(),
        finished,
    ))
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

/// The periodic branches' continuation settings, within the figure's ω window.
pub fn window(s: &PeriodicSettings) -> Settings {
    let mut cont = s.continuation;
    (cont.lambda_min, cont.lambda_max) = (s.omega_min, s.omega_max);
    cont
}

/// The seed P1: the stick-slip cycle of the Stick-slip Model that simulation settles on at
/// ω_start ([`p1_start`]), followed both ways in ω.
fn stick_slip_seed<MS, MP, St>(
    rules: &FullRules<MS, MP, St>,
    s: &PeriodicSettings,
) -> Result<Seed<Kind>, DiagramError>
where
    MS: Fn(f64) -> Filippov<FullStationary, 6> + Copy + Sync,
    MP: Fn(f64) -> Filippov<FullPolar, 5> + Copy + Sync,
{
    let p = (rules.equilibria.trivial)(s.omega_start).form.params;
    let mut tangent = DVector::zeros(8);
    tangent[7] = 1.0;
    Ok(Seed {
        kind: STICK_SLIP,
        start: Start {
            u: p1_start(&p, s)?,
            lambda: s.omega_start,
            tangent,
        },
        both_ways: true,
        notes: vec![],
    })
}

/// P1's start: the stick-slip cycle of the Stick-slip Model that simulation settles on at
/// ω_start, embedded at r = 0 (x = y = ẋ = ẏ = 0) on the section φ̇ = [`SECTION_SPEED`]:
/// u = (0, 0, 0, 0, φ, φ̇, T).
pub fn p1_start(params: &Params, s: &PeriodicSettings) -> Result<DVector<f64>, DiagramError> {
    let ss = Filippov::exact(crate::model::StickSlip {
        params: *params,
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
    Ok(DVector::from_vec(vec![
        0.0, 0.0, 0.0, 0.0, z[0], z[1], period,
    ]))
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
    /// The branches through simulated attractors, and those they go on as: named as the
    /// chain from P1 is ([`stick_slip_whirl_piece`]).
    Attractor,
}

impl Naming {
    fn class(self) -> fn(&PointData) -> &'static str {
        match self {
            Naming::StickSlip => |_| "P1",
            Naming::StickSlipWhirl | Naming::Attractor => stick_slip_whirl_piece,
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
    /// What the view needs of each branch taken: kind, first origin and located points.
    branches: Vec<TakenBranch>,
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
                upward,
            } => {
                let problem = self.rules.periodic(coordinates, section, upward);
                match &problem {
                    Either::A(p) => self.draw(p, b, doubled),
                    Either::B(p) => self.draw(p, b, doubled),
                }
            }
        };
        self.branches.push(TakenBranch {
            kind: b.kind,
            origin: b.origins.first().cloned(),
            located: b
                .halves
                .iter()
                .map(|h| h.detections.iter().map(|d| d.point.clone()).collect())
                .collect(),
        });
        self.drawn.push(drawn);
    }

    /// Fig. 9 from the engine's diagram: the equilibria as in Fig. 8, then the periodic
    /// branches drawn (see [`Self::drawing_order`]), with the junctions of the branches
    /// through attractors and the section switches past their tangencies.
    fn figure(&self, diagram: &Diagram<Kind>, omega_max: f64) -> Result<Figure, String>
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
        fig.y_axis = super::y_axis(9);
        self.draw_into(diagram, &mut fig);
        Ok(fig)
    }

    /// The periodic branches drawn, merged into `fig` in the drawing order. A branch
    /// through an attractor whose half stopped at a corner is joined to the branch of `fig`
    /// it meets there ([`super::junction::junction`]); a branch that goes on past a section
    /// tangency names the tangency point as the link of the two.
    fn draw_into(&self, diagram: &Diagram<Kind>, fig: &mut Figure) {
        // The labels of each branch's first and last segments, once merged.
        let mut ends: Vec<Option<(String, String)>> = vec![None; self.branches.len()];
        for i in self.drawing_order() {
            let (Some(d), b) = (&self.drawn[i], &diagram.branches[i]) else {
                continue;
            };
            let junctions = if b.kind == ATTRACTOR {
                self.junctions(b, fig)
            } else {
                Vec::new()
            };
            let (from, located) = (fig.branches.len(), fig.bifurcations.len());
            super::segments::merge(fig, d.branches.clone(), d.bifurcations.clone());
            let (Some(first), Some(last)) = (fig.branches.get(from), fig.branches.last()) else {
                continue;
            };
            let (first, last) = (first.label.clone(), last.label.clone());
            for (j, end) in junctions.into_iter().zip([&first, &last]) {
                if let Some(j) = j {
                    name_junction(j, end, fig);
                }
            }
            if b.kind == SWITCHED
                && let Some(&Origin::Switch {
                    branch,
                    half,
                    detection,
                }) = b.origins.first()
                && let Some((down_end, up_end)) = &ends[branch]
            {
                let omega = self.branches[branch].located[half][detection].lambda;
                // Half 0 is the up run, drawn last; half 1 the down run, drawn first.
                let end = if half == 0 { up_end } else { down_end };
                for x in fig.bifurcations[..located]
                    .iter_mut()
                    .filter(|x| x.omega == omega && x.branch == *end)
                {
                    x.branch = format!("{end} → {first}");
                }
            }
            ends[i] = Some((first, last));
        }
    }

    /// Where the halves of `b`, a branch through an attractor, that stopped at a corner
    /// meet a branch of `fig` (see [`super::junction::junction`]): the down half's first,
    /// then the up half's, as the branch is drawn.
    fn junctions(&self, b: &DiagramBranch<Kind>, fig: &Figure) -> Vec<Option<Bifurcation>> {
        let Kind::Periodic {
            coordinates,
            section,
            upward,
            ..
        } = b.kind
        else {
            return Vec::new();
        };
        let Either::B(problem) = self.rules.periodic(coordinates, section, upward) else {
            return Vec::new();
        };
        b.halves
            .iter()
            .rev()
            .map(|h| {
                let stopped = matches!(h.stop, StopReason::CorrectorFailed { .. });
                stopped
                    .then(|| super::junction::junction(&problem, h.points.last()?, fig))
                    .flatten()
            })
            .collect()
    }

    /// The attractors that the motion jumps to from `b`, the branch taken last, where no
    /// branch taken so far holds them (see [`super::seed::attractor_seeds`]): none if `b`
    /// is not drawn in polar coordinates or descends from an attractor.
    fn attractor_seeds(
        &self,
        b: &DiagramBranch<Kind>,
        params: &Params,
        s: &PeriodicSettings,
    ) -> Vec<(String, Seed<Kind>)> {
        let last = self.branches.len() - 1;
        let polar = matches!(
            b.kind,
            Kind::Periodic {
                coordinates: Coordinates::Polar,
                ..
            }
        );
        if !polar || self.drawn[last].is_none() || self.through_attractor(last) {
            return Vec::new();
        }
        let Some(runs) = runs(b) else {
            return Vec::new();
        };
        let starts = jump_starts(&super::segments::points_along(runs));
        if starts.is_empty() {
            return Vec::new();
        }
        let known: Vec<_> = self
            .drawn
            .iter()
            .flatten()
            .flat_map(|d| &d.branches)
            .collect();
        super::seed::attractor_seeds(params, s, &starts, &known, self.watch)
    }

    /// Whether branch `i` is a branch through an attractor or was born on one.
    fn through_attractor(&self, mut i: usize) -> bool {
        loop {
            if self.branches[i].kind == ATTRACTOR {
                return true;
            }
            match self.branches[i].origin {
                Some(Origin::Switch { branch, .. }) => i = branch,
                _ => return false,
            }
        }
    }

    /// The periodic branches drawn, in the figure's order: P1, then the roots of each
    /// chain (born at P1's Neimark–Sacker point, at Hopf points, through attractors) in
    /// the engine's order, each followed by its children (see [`Self::push_family`]).
    fn drawing_order(&self) -> Vec<usize> {
        let mut order = Vec::new();
        for chain in [
            Naming::StickSlip,
            Naming::StickSlipWhirl,
            Naming::HopfCycle,
            Naming::LaterHopfCycle,
            Naming::Attractor,
        ] {
            let roots = (0..self.branches.len()).filter(|&i| {
                self.drawn_naming(i) == Some(chain) && !self.doubled(i) && !self.goes_on(i)
            });
            for root in roots {
                self.push_family(root, &mut order);
            }
        }
        order
    }

    /// `i`, then the doubled branches born on it, then (each with its own) the branches
    /// of its chain that it goes on as, in the order of their birth along it as drawn:
    /// the down run first.
    fn push_family(&self, i: usize, order: &mut Vec<usize>) {
        order.push(i);
        let mut children: Vec<(usize, usize, usize)> = (0..self.branches.len())
            .filter(|&j| self.drawn[j].is_some())
            .filter_map(|j| match self.branches[j].origin {
                Some(Origin::Switch {
                    branch,
                    half,
                    detection,
                }) if branch == i => Some((j, half, detection)),
                _ => None,
            })
            .collect();
        children.sort_by_key(|&(j, half, detection)| (std::cmp::Reverse(half), detection, j));
        let children: Vec<usize> = children.into_iter().map(|(j, ..)| j).collect();
        order.extend(children.iter().copied().filter(|&j| self.doubled(j)));
        for &j in &children {
            if self.goes_on(j) {
                self.push_family(j, order);
            }
        }
    }

    fn doubled(&self, i: usize) -> bool {
        matches!(self.branches[i].kind, Kind::Periodic { doubled: true, .. })
    }

    fn drawn_naming(&self, i: usize) -> Option<Naming> {
        self.drawn[i].as_ref().map(|d| d.naming)
    }

    /// Whether branch `i` goes on from the branch it was born on, in the same chain (not
    /// doubled): a branch through an attractor past a section tangency.
    fn goes_on(&self, i: usize) -> bool {
        match self.branches[i].origin {
            Some(Origin::Switch { branch, .. }) => {
                !self.doubled(i)
                    && self.drawn_naming(i).is_some()
                    && self.drawn_naming(branch) == self.drawn_naming(i)
            }
            _ => false,
        }
    }

    /// How branch `b` is named: a seed by its kind (the stick-slip cycle, or an attractor
    /// in polar coordinates); a branch born at a bifurcation after the branch it was born
    /// on.
    fn naming(&self, b: &DiagramBranch<Kind>) -> Option<Naming> {
        let Some(&Origin::Switch { branch, .. }) = b.origins.first() else {
            return match b.kind {
                Kind::Periodic {
                    coordinates: Coordinates::Stationary,
                    ..
                } => Some(Naming::StickSlip),
                Kind::Periodic {
                    coordinates: Coordinates::Polar,
                    ..
                } => Some(Naming::Attractor),
                Kind::Equilibrium(_) => None,
            };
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
            self.branches[piece].origin,
            Some(Origin::Switch { branch, .. })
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
        let naming = self.naming(b)?;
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
            let flip = &self.branches[branch].located[half][detection];
            let half = &b.halves[0];
            if !truly_doubled(problem, half) {
                return None;
            }
            let piece = piece_at(problem, flip, naming.class());
            add_doubled(problem, half, &piece, &mut part, self.watch);
        } else {
            let class = naming.class();
            let mode = match naming {
                Naming::StickSlip => "periodic, r = 0 (stationary coordinates)",
                _ => POLAR,
            };
            let y = measured(problem, r_max);
            let family = |p: &PointData| class(p).to_string();
            add_periodic(problem, runs(b)?, family, mode, y, &mut part, self.watch);
        }
        Some(Drawn {
            naming,
            branches: part.branches,
            bifurcations: part.bifurcations,
        })
    }
}

/// The starts of the jumps away from a periodic branch in polar coordinates, whose points
/// as it is drawn (with its located points) are `points`: wherever it loses stability, the
/// last stable orbit in stationary coordinates and the ω [`super::seed::JUMP`] past the
/// change, on the side where it is unstable.
fn jump_starts(points: &[crate::continuation::Point]) -> Vec<(f64, SVector<f64, 6>)> {
    let mut starts = Vec::new();
    for w in points.windows(2) {
        let loses_stability = w[0].spectrum.stable() && !w[1].spectrum.stable();
        if !loses_stability {
            continue;
        }
        let u = &w[0].u;
        let (r, rd, om) = (u[0], u[1], u[2]);
        let z = SVector::from([r, 0.0, rd, r * om, u[3], u[4]]);
        let dir = (w[1].lambda - w[0].lambda).signum();
        starts.push((w[0].lambda + dir * super::seed::JUMP, z));
    }
    starts
}

/// What the view keeps of a branch the engine took (the engine's [`Diagram`] holds the
/// rest): its kind, the origin it was computed from, and the located point of each
/// detection of each half (a doubled branch starts at its parent's flip).
struct TakenBranch {
    kind: Kind,
    origin: Option<Origin>,
    located: Vec<Vec<crate::continuation::Point>>,
}

/// The runs of a branch as it is drawn: a branch followed both ways has its up run first
/// and its down run second (see [`crate::continuation::engine::explore`]).
fn runs<K>(b: &DiagramBranch<K>) -> Option<Runs<'_>> {
    match &b.halves[..] {
        [up, down] => Some(Runs::BothWays { down, up }),
        [one] => Some(Runs::One(one)),
        _ => None,
    }
}

/// A junction `j` of the branch whose end segment is `end` with the segment `j.branch`
/// of `fig`, labelled after that segment (numbered after its other points) and added.
fn name_junction(mut j: Bifurcation, end: &str, fig: &mut Figure) {
    let n = fig
        .bifurcations
        .iter()
        .filter(|x| {
            x.label
                .rsplit_once('.')
                .is_some_and(|(base, _)| base == j.branch)
        })
        .count();
    j.label = format!("{}.{}", j.branch, n + 1);
    j.branch = format!("{} → {end}", j.branch);
    fig.bifurcations.push(j);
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
