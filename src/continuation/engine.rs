//! The diagram engine: from seeds, follow every branch, and at each located bifurcation
//! switch onto the branches born there, by the bifurcation's type — the project's own, like
//! the loop it drives ([`super::continue_branch`]).
//!
//! A system is described by its [`Rules`]: which problem a branch of each kind is posed in,
//! and which branches each kind of detection gives birth to (a Hopf point → the periodic
//! branch, a flip → the doubled one, a branch point → the other branch, a boundary point →
//! the other side …). [`explore`] is one loop, read top to bottom: take the next seed;
//! drop it if its first point lies on a branch already computed (the branch is *reached
//! again*, and that is recorded); else follow it, both ways if asked; queue what its
//! detections give birth to, one level deeper. It stops at its limits on depth, branches
//! and points, and on cancellation, and says which seeds it did not follow and why.

use super::palc::{
    Branch, Detection, Observer, Point, Settings, StopReason, continue_branch, solve_at,
};
use super::problem::{Problem, ProblemError, Spectrum};
use super::spectrum::SpectrumError;
use super::switch::Start;
use crate::dynamics::EventKind;
use nalgebra::{DMatrix, DVector};
use std::collections::VecDeque;

/// Where a branch of the diagram came from.
#[derive(Clone, Debug, PartialEq)]
pub enum Origin {
    /// A seed given to the engine (an equilibrium at the low end of the window, a simulated
    /// attractor …), with the system's own name for it.
    Seed(String),
    /// Born at detection `detection` of half `half` of branch `branch`.
    Switch {
        branch: usize,
        half: usize,
        detection: usize,
    },
}

/// A branch to follow: the kind of problem it is posed in, where it starts, and whether
/// to follow it both ways from there.
#[derive(Clone, Debug)]
pub struct Seed<K> {
    pub kind: K,
    pub start: Start,
    pub both_ways: bool,
    /// What the rule that made it computed on the way (e.g. the first Lyapunov coefficient
    /// of a Hopf point), as (name, value).
    pub notes: Vec<(&'static str, f64)>,
}

/// A system's switching rules.
pub trait Rules {
    /// What a branch is a solution of (an equilibrium of a mode, a periodic orbit through a
    /// section, its double …): branches are compared for identity within one kind only.
    type Kind: Clone + PartialEq + std::fmt::Debug;
    type Problem: Problem;
    /// The problem a branch of `kind` is posed in, near `start` (a problem may fix a
    /// discrete choice, such as which component carries a sliding constraint, from a
    /// state near its branch).
    fn problem(&self, kind: &Self::Kind, near: &Start) -> Self::Problem;
    /// The branches born at detection `d` of `branch`, a branch of `kind` posed in `problem`.
    fn switch(
        &self,
        kind: &Self::Kind,
        problem: &Self::Problem,
        branch: &Branch,
        d: &Detection,
    ) -> Vec<Seed<Self::Kind>>;
    /// The same solution as `p`, posed differently: e.g. a periodic orbit that crosses its
    /// section more than once (a doubled orbit twice) started at its other crossings. A
    /// seed's first point lies on a known branch if it or any of these does; without them
    /// the same orbit reached at another phase would be computed twice.
    fn representations(
        &self,
        _kind: &Self::Kind,
        _problem: &Self::Problem,
        _p: &Point,
    ) -> Vec<DVector<f64>> {
        Vec::new()
    }
    /// The continuation settings of a branch of `kind` (by default the engine's own).
    fn settings(&self, _kind: &Self::Kind, engine: &Settings) -> Settings {
        *engine
    }
    /// Whether `p`, the first point after a seed's start, is a solution of the kind the seed
    /// meant (e.g. a doubled orbit that is not the base orbit run twice). `Err` says why not.
    fn admits(
        &self,
        _kind: &Self::Kind,
        _problem: &Self::Problem,
        _p: &Point,
    ) -> Result<(), String> {
        Ok(())
    }
}

/// How far the engine goes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Switches from a seed: 0 follows the seeds only.
    pub depth: usize,
    pub branches: usize,
    /// Points over all branches: the engine starts no branch beyond it.
    pub points: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            depth: 4,
            branches: 64,
            points: 100_000,
        }
    }
}

/// One branch of the diagram: its halves (one, or two when followed both ways from its
/// start, the second run backwards), and every origin it was reached from (the first is
/// the one it was computed from).
#[derive(Clone, Debug)]
pub struct DiagramBranch<K> {
    pub kind: K,
    pub halves: Vec<Branch>,
    /// For each half, the branch computed before that it ran onto, where it was stopped
    /// (its last two points lie on that branch; its stop is [`StopReason::Joined`]).
    pub joins: Vec<Option<usize>>,
    pub depth: usize,
    pub origins: Vec<Origin>,
    pub notes: Vec<(&'static str, f64)>,
}

impl<K> DiagramBranch<K> {
    pub fn points(&self) -> impl Iterator<Item = &Point> {
        self.halves.iter().flat_map(|h| h.points.iter())
    }
    pub fn detections(&self) -> impl Iterator<Item = &Detection> {
        self.halves.iter().flat_map(|h| h.detections.iter())
    }
}

/// Why a seed was not followed.
#[derive(Clone, Debug, PartialEq)]
pub enum Unfollowed {
    /// It would be deeper than [`Limits::depth`].
    Depth,
    /// [`Limits::branches`] or [`Limits::points`] was reached.
    Work,
    /// Its first point could not be computed, or the rules did not admit it.
    Failed(String),
    Cancelled,
}

/// What the engine computed.
#[derive(Clone, Debug)]
pub struct Diagram<K> {
    pub branches: Vec<DiagramBranch<K>>,
    pub unfollowed: Vec<(Origin, Unfollowed)>,
}

/// A seed's first point is on a known branch when re-solving that branch's problem at the
/// point's parameter, from the branch's nearest point, lands on it to this (relative)
/// tolerance: far above the corrector's 1e-11, far below the distance between distinct
/// solutions a continuation step (≥ 1e-3) could confuse.
const SAME_POINT: f64 = 1e-7;

/// Steps a seed is followed before its point is compared with the known branches: past
/// the start, which may sit at the bifurcation shared with the branch it was born on.
const PROBE_STEPS: usize = 2;

/// Explore the diagram of `rules` from `seeds`: the loop described in the module docs.
/// `observer` watches every branch run (progress, cancellation); `finished` sees each new
/// branch as soon as it is computed (to stream it).
pub fn explore<R: Rules>(
    rules: &R,
    seeds: Vec<(String, Seed<R::Kind>)>,
    settings: &Settings,
    limits: &Limits,
    observer: &mut dyn Observer,
    finished: &mut dyn FnMut(&DiagramBranch<R::Kind>),
) -> Diagram<R::Kind> {
    let mut diagram = Diagram {
        branches: Vec::new(),
        unfollowed: Vec::new(),
    };
    let mut queue: VecDeque<(Seed<R::Kind>, Origin, usize)> = seeds
        .into_iter()
        .map(|(name, s)| (s, Origin::Seed(name), 0))
        .collect();
    while let Some((seed, origin, depth)) = queue.pop_front() {
        if let Some(why) = over_limits(&diagram, depth, limits, &*observer) {
            diagram.unfollowed.push((origin, why));
            continue;
        }
        let problem = rules.problem(&seed.kind, &seed.start);
        let settings = &rules.settings(&seed.kind, settings);
        let probe = match probe(rules, &problem, &seed, settings) {
            Ok(p) => p,
            Err(why) => {
                diagram.unfollowed.push((origin, Unfollowed::Failed(why)));
                continue;
            }
        };
        let mut forms = vec![probe.u.clone()];
        forms.extend(rules.representations(&seed.kind, &problem, &probe));
        let known = forms
            .iter()
            .find_map(|u| known_branch(&diagram, &problem, &seed.kind, u, probe.lambda, settings));
        if let Some(known) = known {
            diagram.branches[known].origins.push(origin);
            continue;
        }
        let (halves, joins) = follow(rules, &problem, &seed, settings, &diagram, &mut *observer);
        let id = diagram.branches.len();
        for (h, half) in halves.iter().enumerate() {
            for (i, d) in half.detections.iter().enumerate() {
                let at = Origin::Switch {
                    branch: id,
                    half: h,
                    detection: i,
                };
                for born in rules.switch(&seed.kind, &problem, half, d) {
                    queue.push_back((born, at.clone(), depth + 1));
                }
            }
        }
        let branch = DiagramBranch {
            kind: seed.kind,
            halves,
            joins,
            depth,
            origins: vec![origin],
            notes: seed.notes,
        };
        finished(&branch);
        diagram.branches.push(branch);
    }
    diagram
}

fn over_limits<K>(
    d: &Diagram<K>,
    depth: usize,
    limits: &Limits,
    observer: &dyn Observer,
) -> Option<Unfollowed> {
    let points: usize = d.branches.iter().map(|b| b.points().count()).sum();
    if observer.cancelled() {
        Some(Unfollowed::Cancelled)
    } else if depth > limits.depth {
        Some(Unfollowed::Depth)
    } else if d.branches.len() >= limits.branches || points >= limits.points {
        Some(Unfollowed::Work)
    } else {
        None
    }
}

/// The seed's point [`PROBE_STEPS`] steps along it, admitted by the rules.
fn probe<R: Rules>(
    rules: &R,
    problem: &R::Problem,
    seed: &Seed<R::Kind>,
    settings: &Settings,
) -> Result<Point, String> {
    let s = Settings {
        max_steps: PROBE_STEPS,
        ..*settings
    };
    let b = continue_branch(
        problem,
        &seed.start.u,
        seed.start.lambda,
        &seed.start.tangent,
        &s,
        &mut super::Quiet,
    );
    let p = b
        .points
        .last()
        .cloned()
        .ok_or_else(|| format!("no first point: {:?}", b.stop))?;
    rules.admits(&seed.kind, problem, &p)?;
    Ok(p)
}

/// The branch of the same kind that the solution (u, λ) lies on, if any: one with a point
/// within two steps (its computed extent, not the solution set it continues into), whose
/// problem re-solved at λ from that point lands on (u, λ) (see [`SAME_POINT`]).
fn known_branch<K: PartialEq, P: Problem>(
    d: &Diagram<K>,
    problem: &P,
    kind: &K,
    u: &DVector<f64>,
    lambda: f64,
    settings: &Settings,
) -> Option<usize> {
    // (without allocating: every point of a run is compared with every known one)
    let dist = |q: &Point| {
        let du: f64 =
            q.u.iter()
                .zip(u.iter())
                .map(|(a, b)| (a - b) * (a - b))
                .sum();
        du.sqrt() + (q.lambda - lambda).abs()
    };
    d.branches.iter().position(|b| {
        b.kind == *kind
            && b.points()
                .min_by(|a, c| dist(a).total_cmp(&dist(c)))
                .filter(|nearest| dist(nearest) < 2.0 * settings.ds_max)
                .and_then(|nearest| solve_at(problem, &nearest.u, lambda, settings).ok())
                .is_some_and(|q| (&q.u - u).amax() <= SAME_POINT * u.amax().max(1.0))
    })
}

/// The seed followed along its direction, and back along the opposite one if asked; each
/// run stopped where it runs onto a branch of `known` (see [`Overlap`]).
fn follow<R: Rules>(
    rules: &R,
    problem: &R::Problem,
    seed: &Seed<R::Kind>,
    settings: &Settings,
    known: &Diagram<R::Kind>,
    observer: &mut dyn Observer,
) -> (Vec<Branch>, Vec<Option<usize>>) {
    let directions = if seed.both_ways {
        vec![1.0, -1.0]
    } else {
        vec![1.0]
    };
    directions
        .into_iter()
        .map(|sign| {
            let t = &seed.start.tangent * sign;
            let mut watch = Overlap {
                inner: &mut *observer,
                rules,
                problem,
                kind: &seed.kind,
                known,
                settings,
                seen: 0,
                on: [None, None],
            };
            let mut b = continue_branch(
                problem,
                &seed.start.u,
                seed.start.lambda,
                &t,
                settings,
                &mut watch,
            );
            let joined = watch.joined();
            if joined.is_some()
                && b.stop == StopReason::Cancelled
                && let Some(last) = b.points.last()
            {
                b.stop = StopReason::Joined {
                    lambda: last.lambda,
                };
            }
            (b, joined)
        })
        .unzip()
}

/// Watches a branch run for where it runs onto a branch computed before: two consecutive
/// points (past the probe's) on the same known branch of its kind, each checked as a seed's
/// first point is ([`known_branch`]). (Two, not one: a branch that crosses a known one at a
/// branch point may have a point on it by chance.)
struct Overlap<'a, R: Rules> {
    inner: &'a mut dyn Observer,
    rules: &'a R,
    problem: &'a R::Problem,
    kind: &'a R::Kind,
    known: &'a Diagram<R::Kind>,
    settings: &'a Settings,
    seen: usize,
    /// The known branch each of the last two points lies on.
    on: [Option<usize>; 2],
}

impl<R: Rules> Overlap<'_, R> {
    fn joined(&self) -> Option<usize> {
        match self.on {
            [Some(a), Some(b)] if a == b => Some(a),
            _ => None,
        }
    }

    fn lies_on(&self, p: &Point) -> Option<usize> {
        let mut forms = vec![p.u.clone()];
        forms.extend(self.rules.representations(self.kind, self.problem, p));
        forms.iter().find_map(|u| {
            known_branch(
                self.known,
                self.problem,
                self.kind,
                u,
                p.lambda,
                self.settings,
            )
        })
    }
}

impl<R: Rules> Observer for Overlap<'_, R> {
    fn on_point(&mut self, p: &Point) {
        self.inner.on_point(p);
        self.seen += 1;
        if self.seen > PROBE_STEPS + 1 && self.joined().is_none() {
            self.on = [self.on[1], self.lies_on(p)];
        }
    }
    fn cancelled(&self) -> bool {
        self.inner.cancelled() || self.joined().is_some()
    }
}

/// One problem type for a system whose branches are posed in two kinds of problem (the
/// equilibria of two coordinate forms, equilibria and periodic orbits …).
pub enum Either<A, B> {
    A(A),
    B(B),
}

macro_rules! either {
    ($self:ident, $p:ident => $e:expr) => {
        match $self {
            Either::A($p) => $e,
            Either::B($p) => $e,
        }
    };
}

impl<A: Problem, B: Problem> Problem for Either<A, B> {
    fn dim(&self) -> usize {
        either!(self, p => p.dim())
    }
    fn residual(&self, u: &DVector<f64>, lambda: f64) -> Result<DVector<f64>, ProblemError> {
        either!(self, p => p.residual(u, lambda))
    }
    fn jacobian(&self, u: &DVector<f64>, lambda: f64) -> Result<DMatrix<f64>, ProblemError> {
        either!(self, p => p.jacobian(u, lambda))
    }
    fn spectrum(&self, u: &DVector<f64>, lambda: f64) -> Result<Spectrum, SpectrumError> {
        either!(self, p => p.spectrum(u, lambda))
    }
    fn region(&self, u: &DVector<f64>, lambda: f64) -> Vec<f64> {
        either!(self, p => p.region(u, lambda))
    }
    fn region_name(&self, i: usize) -> &'static str {
        either!(self, p => p.region_name(i))
    }
    fn end_offset(&self, i: usize) -> Option<f64> {
        either!(self, p => p.end_offset(i))
    }
    fn signature(&self, u: &DVector<f64>, lambda: f64) -> Vec<EventKind> {
        either!(self, p => p.signature(u, lambda))
    }
    fn margins(&self, u: &DVector<f64>, lambda: f64) -> Vec<f64> {
        either!(self, p => p.margins(u, lambda))
    }
    fn stability_matrix(&self, u: &DVector<f64>, lambda: f64) -> Option<DMatrix<f64>> {
        either!(self, p => p.stability_matrix(u, lambda))
    }
}
