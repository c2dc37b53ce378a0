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
    type Kind: Clone + PartialEq + std::fmt::Debug + Send + Sync;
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
    /// Shared, so that the snapshot of the branches taken, which every run started next
    /// reads, costs a pointer a branch rather than a copy of the diagram.
    pub branches: Vec<std::sync::Arc<DiagramBranch<K>>>,
    pub unfollowed: Vec<(Origin, Unfollowed)>,
}

impl<K> Diagram<K> {
    /// The part of the diagram whose kinds `keep` maps to `Some` (e.g. the equilibria of a
    /// diagram that also holds periodic orbits), as a diagram of those kinds: the origins
    /// and joins are renumbered, and those that point at a dropped branch are dropped
    /// (a branch born on one of them is then a seed of the part, named by its origin).
    pub fn restrict<J>(&self, keep: impl Fn(&K) -> Option<J>) -> Diagram<J> {
        let kinds: Vec<Option<J>> = self.branches.iter().map(|b| keep(&b.kind)).collect();
        let mut index = vec![None; kinds.len()];
        let mut n = 0;
        for (i, k) in kinds.iter().enumerate() {
            if k.is_some() {
                index[i] = Some(n);
                n += 1;
            }
        }
        let renumber = |o: &Origin| match *o {
            Origin::Switch {
                branch,
                half,
                detection,
            } => index[branch].map(|branch| Origin::Switch {
                branch,
                half,
                detection,
            }),
            Origin::Seed(_) => Some(o.clone()),
        };
        let branches = self
            .branches
            .iter()
            .zip(kinds)
            .filter_map(|(b, kind)| {
                Some(std::sync::Arc::new(DiagramBranch {
                    kind: kind?,
                    halves: b.halves.clone(),
                    joins: b.joins.iter().map(|j| j.and_then(|j| index[j])).collect(),
                    depth: b.depth,
                    origins: b.origins.iter().filter_map(renumber).collect(),
                    notes: b.notes.clone(),
                }))
            })
            .collect();
        let unfollowed = self
            .unfollowed
            .iter()
            .filter_map(|(o, why)| Some((renumber(o)?, why.clone())))
            .collect();
        Diagram {
            branches,
            unfollowed,
        }
    }
}

/// A seed's first point is on a known branch when re-solving that branch's problem at the
/// point's parameter, from the branch's nearest point, lands on it to this (relative)
/// tolerance: far above the corrector's 1e-11, far below the distance between distinct
/// solutions a continuation step (≥ 1e-3) could confuse.
const SAME_POINT: f64 = 1e-7;

/// Steps a seed is followed before its point is compared with the known branches: past
/// the start, which may sit at the bifurcation shared with the branch it was born on.
const PROBE_STEPS: usize = 2;

/// What [`explore`] hands each new branch to: it may answer with more seeds, named.
pub type Finished<'a, K> = dyn FnMut(&DiagramBranch<K>) -> Vec<(String, Seed<K>)> + 'a;

/// Explore the diagram of `rules` from `seeds`: the loop described in the module docs.
/// `observer` watches every branch run (progress, cancellation; each run gets a clone);
/// `finished` sees each new branch as soon as it is computed (to stream it), and may
/// answer with more seeds, found from that branch (the attractors its losses of stability
/// jump to): they are queued at once, at depth 0, after the children of that branch.
///
/// The seeds are followed in parallel, each as soon as it is born (its parent taken) and a
/// thread is free, against the branches taken when it began; their results are taken in
/// queue order (breadth first, each seed after those born before it) as they arrive, and
/// streamed then, as a loop over one queue would take them: a seed whose first point lies
/// on a branch taken before it is that branch reached again, and a run that went on along
/// a branch taken after it began is cut where it reached it (see [`cut_at_sibling`]).
pub fn explore<R, O>(
    rules: &R,
    seeds: Vec<(String, Seed<R::Kind>)>,
    settings: &Settings,
    limits: &Limits,
    observer: &O,
    finished: &mut Finished<R::Kind>,
) -> Diagram<R::Kind>
where
    R: Rules + Sync,
    O: Observer + Clone + Send + Sync,
{
    let empty = Diagram {
        branches: Vec::new(),
        unfollowed: Vec::new(),
    };
    explore_more(rules, empty, seeds, settings, limits, observer, finished)
}

/// [`explore`] on from `diagram`, computed before from other seeds: the new `seeds` and
/// what they give birth to are followed against its branches (a seed that lies on one of
/// them is that branch reached again) and added after them. For seeds found from the
/// diagram itself, such as the attractors that its losses of stability jump to.
pub fn explore_more<R, O>(
    rules: &R,
    mut diagram: Diagram<R::Kind>,
    seeds: Vec<(String, Seed<R::Kind>)>,
    settings: &Settings,
    limits: &Limits,
    observer: &O,
    finished: &mut Finished<R::Kind>,
) -> Diagram<R::Kind>
where
    R: Rules + Sync,
    O: Observer + Clone + Send + Sync,
{
    // The branches taken so far, as the seeds begun next see them.
    let taken = std::sync::Mutex::new(std::sync::Arc::new(diagram.clone()));
    let first = seeds
        .into_iter()
        .map(|(name, seed)| Queued {
            seed,
            origin: Origin::Seed(name),
            depth: 0,
        })
        .collect();
    let work = |q: &Queued<R::Kind>| {
        let known = taken.lock().unwrap_or_else(|e| e.into_inner()).clone();
        let done = if over_limits(&known, q.depth, limits, observer).is_some() {
            Followed::Skipped
        } else {
            followed(rules, &q.seed, settings, &known, observer.clone())
        };
        (known.branches.len(), done)
    };
    // The children a run will have if it is taken as it is (not cut, not a branch reached
    // again), started early by idle threads; kept only if born the same.
    let foresee = |q: &Queued<R::Kind>, (_, done): &(usize, Followed)| {
        let Followed::Runs { halves, .. } = done else {
            return Vec::new();
        };
        if q.depth + 1 > limits.depth {
            return Vec::new();
        }
        let problem = rules.problem(&q.seed.kind, &q.seed.start);
        let mut children = Vec::new();
        for half in halves {
            for d in &half.detections {
                for seed in rules.switch(&q.seed.kind, &problem, half, d) {
                    children.push(Queued {
                        seed,
                        origin: Origin::Seed(String::new()),
                        depth: q.depth + 1,
                    });
                }
            }
        }
        children
    };
    let same = |a: &Queued<R::Kind>, b: &Queued<R::Kind>| {
        let (a, b) = (&a.seed, &b.seed);
        a.kind == b.kind
            && a.both_ways == b.both_ways
            && a.start.lambda == b.start.lambda
            && a.start.u == b.start.u
            && a.start.tangent == b.start.tangent
    };
    in_order(first, work, foresee, same, |q, (first_new, done)| {
        let born = take(
            rules,
            settings,
            limits,
            observer,
            &mut diagram,
            q,
            first_new,
            done,
        );
        let mut more = Vec::new();
        if let Some(branch) = born.as_ref().and_then(|_| diagram.branches.last()) {
            more = finished(branch);
            *taken.lock().unwrap_or_else(|e| e.into_inner()) = std::sync::Arc::new(diagram.clone());
        }
        let mut born = born.unwrap_or_default();
        born.extend(more.into_iter().map(|(name, seed)| Queued {
            seed,
            origin: Origin::Seed(name),
            depth: 0,
        }));
        born
    });
    diagram
}

/// A seed in the engine's queue: where it was born, how deep.
struct Queued<K> {
    seed: Seed<K>,
    origin: Origin,
    depth: usize,
}

/// Take the result `done` of seed `q`, followed against the first `first_new` branches of
/// `diagram`: list it as not followed, record its branch as reached again, or add its
/// branch (cut where it runs onto a branch taken since it began). Returns the seeds its
/// branch gives birth to when a branch was added.
#[allow(clippy::too_many_arguments)]
fn take<R: Rules>(
    rules: &R,
    settings: &Settings,
    limits: &Limits,
    observer: &dyn Observer,
    diagram: &mut Diagram<R::Kind>,
    q: &Queued<R::Kind>,
    first_new: usize,
    done: Followed,
) -> Option<Vec<Queued<R::Kind>>> {
    let origin = q.origin.clone();
    // A run begun before a cancellation is kept, cut short where it stopped.
    let over = over_limits(diagram, q.depth, limits, observer)
        .filter(|why| *why != Unfollowed::Cancelled || matches!(done, Followed::Skipped));
    if let Some(why) = over {
        diagram.unfollowed.push((origin, why));
        return None;
    }
    let (probe, mut halves, mut joins) = match done {
        Followed::Skipped => {
            diagram.unfollowed.push((origin, Unfollowed::Cancelled));
            return None;
        }
        Followed::Failed(why) => {
            diagram.unfollowed.push((origin, Unfollowed::Failed(why)));
            return None;
        }
        Followed::Runs {
            probe,
            halves,
            joins,
        } => (probe, halves, joins),
    };
    let seed = &q.seed;
    let problem = rules.problem(&seed.kind, &seed.start);
    let settings = &rules.settings(&seed.kind, settings);
    if let Some(known) = lies_on(rules, &problem, &seed.kind, &probe, diagram, settings) {
        std::sync::Arc::make_mut(&mut diagram.branches[known])
            .origins
            .push(origin);
        return None;
    }
    for (half, join) in halves.iter_mut().zip(joins.iter_mut()) {
        if join.is_none() {
            *join = cut_at_sibling(
                rules, &problem, &seed.kind, settings, diagram, first_new, half,
            );
        }
    }
    let id = diagram.branches.len();
    let mut born = Vec::new();
    for (h, half) in halves.iter().enumerate() {
        for (i, d) in half.detections.iter().enumerate() {
            let at = Origin::Switch {
                branch: id,
                half: h,
                detection: i,
            };
            for seed in rules.switch(&seed.kind, &problem, half, d) {
                born.push(Queued {
                    seed,
                    origin: at.clone(),
                    depth: q.depth + 1,
                });
            }
        }
    }
    diagram.branches.push(std::sync::Arc::new(DiagramBranch {
        kind: seed.kind.clone(),
        halves,
        joins,
        depth: q.depth,
        origins: vec![origin],
        notes: seed.notes.clone(),
    }));
    Some(born)
}

/// `work` done on each item of a queue that starts as `first` and grows by what `take`
/// returns, on as many threads as there are cores; `take` is given each item's result on
/// the calling thread, in queue order, as soon as it and every one before it are done (so
/// that a branch is streamed while others still run, and an item born of it can start
/// while earlier ones run). Ends when every item is taken.
///
/// Items are born only when their parent is taken, which may wait for a slow item before
/// it. So as soon as an item is done, `foresee` says which children it will have; idle
/// threads work on those, and a child that `take` then returns and `same` finds among them
/// keeps that work (the others are dropped). The results are those of the plain queue.
fn in_order<T: Send + Sync, U: Send>(
    first: Vec<T>,
    work: impl Fn(&T) -> U + Sync,
    foresee: impl Fn(&T, &U) -> Vec<T> + Sync,
    same: impl Fn(&T, &T) -> bool,
    mut take: impl FnMut(&T, U) -> Vec<T>,
) {
    use std::sync::{Arc, Condvar, Mutex};
    let queue = Mutex::new(Queue {
        closed: first.is_empty(),
        started: vec![false; first.len()],
        items: first.into_iter().map(Arc::new).collect(),
        foreseen: Vec::new(),
        ids: 0,
    });
    let more = Condvar::new();
    let lock = || queue.lock().unwrap_or_else(|e| e.into_inner());
    let close = || {
        lock().closed = true;
        more.notify_all();
    };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let (tx, rx) = std::sync::mpsc::channel::<(usize, U)>();
    std::thread::scope(|scope| {
        for _ in 0..threads {
            let (tx, work, foresee, lock, more) = (tx.clone(), &work, &foresee, &lock, &more);
            scope.spawn(move || {
                // A panicking item must not leave the others waiting for more work.
                let _close = OnPanic(&close);
                loop {
                    let next = {
                        let mut q = lock();
                        loop {
                            if let Some(next) = q.next() {
                                break next;
                            }
                            if q.closed {
                                return;
                            }
                            q = more.wait(q).unwrap_or_else(|e| e.into_inner());
                        }
                    };
                    let (slot, item) = next;
                    let done = work(&item);
                    let to = match slot {
                        Slot::Item(i) => {
                            // Foreseen before the result is sent, so before it is taken.
                            let children = foresee(&item, &done);
                            lock().foresee(i, children);
                            more.notify_all();
                            Some(i)
                        }
                        Slot::Foreseen(id) => {
                            let mut q = lock();
                            match q.foreseen.iter().position(|f| f.id == id) {
                                Some(k) => match q.foreseen[k].belongs {
                                    Some(j) => {
                                        q.foreseen.remove(k);
                                        Some(j)
                                    }
                                    None => {
                                        q.foreseen[k].state = Foreseen::Done(done);
                                        continue;
                                    }
                                },
                                // Not among the children its parent had: dropped.
                                None => continue,
                            }
                        }
                    };
                    if let Some(j) = to
                        && tx.send((j, done)).is_err()
                    {
                        return;
                    }
                }
            });
        }
        drop(tx);
        // Nor a panicking `take` (the scope waits for the threads before it goes on).
        let _close = OnPanic(&close);
        let mut pending = std::collections::BTreeMap::new();
        let mut taken = 0;
        for (i, done) in rx {
            pending.insert(i, done);
            while let Some(done) = pending.remove(&taken) {
                let item = lock().items[taken].clone();
                let born = take(&item, done);
                let mut q = lock();
                for (j, u) in q.born(taken, born, &same) {
                    pending.insert(j, u);
                }
                taken += 1;
                q.closed = taken == q.items.len();
                drop(q);
                more.notify_all();
            }
        }
    });
}

/// What a thread works on next: an item of the queue, or a foreseen child (by its id).
enum Slot {
    Item(usize),
    Foreseen(usize),
}

/// A child foreseen from its parent's result, before the parent is taken.
struct Child<T, U> {
    id: usize,
    parent: usize,
    child: std::sync::Arc<T>,
    state: Foreseen<U>,
    /// The queue index it was born as, while it still runs.
    belongs: Option<usize>,
}

enum Foreseen<U> {
    Waiting,
    Running,
    Done(U),
}

/// The state of [`in_order`]'s queue.
struct Queue<T, U> {
    items: Vec<std::sync::Arc<T>>,
    started: Vec<bool>,
    foreseen: Vec<Child<T, U>>,
    ids: usize,
    closed: bool,
}

impl<T, U> Queue<T, U> {
    /// The next work: the first item not started, else the first foreseen child waiting.
    fn next(&mut self) -> Option<(Slot, std::sync::Arc<T>)> {
        if let Some(i) = self.started.iter().position(|s| !s) {
            self.started[i] = true;
            return Some((Slot::Item(i), self.items[i].clone()));
        }
        let f = self
            .foreseen
            .iter_mut()
            .find(|f| matches!(f.state, Foreseen::Waiting))?;
        f.state = Foreseen::Running;
        Some((Slot::Foreseen(f.id), f.child.clone()))
    }

    fn foresee(&mut self, parent: usize, children: Vec<T>) {
        for child in children {
            self.foreseen.push(Child {
                id: self.ids,
                parent,
                child: std::sync::Arc::new(child),
                state: Foreseen::Waiting,
                belongs: None,
            });
            self.ids += 1;
        }
    }

    /// The children `born` of item `parent`, queued: each one `same` as a foreseen child
    /// keeps its work (started, with the result if done, which is returned with its
    /// index); the foreseen children not born are dropped.
    fn born(
        &mut self,
        parent: usize,
        born: Vec<T>,
        same: &impl Fn(&T, &T) -> bool,
    ) -> Vec<(usize, U)> {
        let mut done = Vec::new();
        for child in born {
            let j = self.items.len();
            let found = self
                .foreseen
                .iter()
                .position(|f| f.parent == parent && f.belongs.is_none() && same(&f.child, &child));
            let mut started = false;
            if let Some(k) = found {
                match self.foreseen[k].state {
                    Foreseen::Waiting => {
                        self.foreseen.remove(k);
                    }
                    Foreseen::Running => {
                        self.foreseen[k].belongs = Some(j);
                        started = true;
                    }
                    Foreseen::Done(_) => {
                        if let Foreseen::Done(u) = self.foreseen.remove(k).state {
                            done.push((j, u));
                        }
                        started = true;
                    }
                }
            }
            self.items.push(std::sync::Arc::new(child));
            self.started.push(started);
        }
        self.foreseen
            .retain(|f| f.parent != parent || f.belongs.is_some());
        done
    }
}

/// Runs the closure when dropped during a panic.
struct OnPanic<'a>(&'a dyn Fn());

impl Drop for OnPanic<'_> {
    fn drop(&mut self) {
        if std::thread::panicking() {
            (self.0)();
        }
    }
}

/// What following a seed gave: its probe point and its runs, or why it has none.
enum Followed {
    Runs {
        probe: Box<Point>,
        halves: Vec<Branch>,
        joins: Vec<Option<usize>>,
    },
    Failed(String),
    /// Not followed: past the limits, or cancelled before it began.
    Skipped,
}

/// A seed probed and followed against the branches `known` (no runs past the depth limit
/// or after cancellation: those seeds are not followed, and say why when they are taken).
fn followed<R, O>(
    rules: &R,
    seed: &Seed<R::Kind>,
    settings: &Settings,
    known: &Diagram<R::Kind>,
    observer: O,
) -> Followed
where
    R: Rules + Sync,
    O: Observer + Clone + Send,
{
    if observer.cancelled() {
        return Followed::Skipped;
    }
    let problem = rules.problem(&seed.kind, &seed.start);
    let settings = &rules.settings(&seed.kind, settings);
    match probe(rules, &problem, seed, settings) {
        Ok(probe) => {
            let (halves, joins) = follow(rules, seed, settings, known, observer);
            Followed::Runs {
                probe: Box::new(probe),
                halves,
                joins,
            }
        }
        Err(why) => Followed::Failed(why),
    }
}

/// Where `half`, followed against the branches known before its depth began, runs onto a
/// branch taken since (index `first_new` on): it is cut where the [`Overlap`] observer
/// would have stopped it had that branch been known during the run — at the second of two
/// consecutive points on it, past the probe's — and stopped as [`StopReason::Joined`]
/// unless that point is its last. Returns the branch it joins.
fn cut_at_sibling<R: Rules>(
    rules: &R,
    problem: &R::Problem,
    kind: &R::Kind,
    settings: &Settings,
    diagram: &Diagram<R::Kind>,
    first_new: usize,
    half: &mut Branch,
) -> Option<usize> {
    if diagram.branches.len() == first_new {
        return None;
    }
    let mut on: [Option<usize>; 2] = [None, None];
    let mut cut = None;
    for (k, p) in half.points.iter().enumerate().skip(PROBE_STEPS + 1) {
        on = [on[1], lies_on(rules, problem, kind, p, diagram, settings)];
        if let [Some(a), Some(b)] = on
            && a == b
        {
            cut = Some((k, a));
            break;
        }
    }
    let (k, joined) = cut?;
    if k + 1 < half.points.len() {
        half.points.truncate(k + 1);
        half.detections.retain(|d| d.after_index < k);
        half.stop = StopReason::Joined {
            lambda: half.points[k].lambda,
        };
    }
    Some(joined)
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

/// The branch of `d` that `p` lies on, in any of its representations (see
/// [`Rules::representations`] and [`known_branch`]).
fn lies_on<R: Rules>(
    rules: &R,
    problem: &R::Problem,
    kind: &R::Kind,
    p: &Point,
    d: &Diagram<R::Kind>,
    settings: &Settings,
) -> Option<usize> {
    let mut forms = vec![p.u.clone()];
    forms.extend(rules.representations(kind, problem, p));
    forms
        .iter()
        .find_map(|u| known_branch(d, problem, kind, u, p.lambda, settings))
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

/// The seed followed along its direction, and back along the opposite one if asked (the
/// two at once, each in a problem of its own); each run stopped where it runs onto a
/// branch of `known` (see [`Overlap`]).
fn follow<R, O>(
    rules: &R,
    seed: &Seed<R::Kind>,
    settings: &Settings,
    known: &Diagram<R::Kind>,
    observer: O,
) -> (Vec<Branch>, Vec<Option<usize>>)
where
    R: Rules + Sync,
    O: Observer + Clone + Send,
{
    let run = |sign: f64, mut observer: O| {
        let problem = rules.problem(&seed.kind, &seed.start);
        let t = &seed.start.tangent * sign;
        let mut watch = Overlap {
            inner: &mut observer,
            rules,
            problem: &problem,
            kind: &seed.kind,
            known,
            settings,
            seen: 0,
            on: [None, None],
        };
        let mut b = continue_branch(
            &problem,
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
    };
    if !seed.both_ways {
        let (b, joined) = run(1.0, observer);
        return (vec![b], vec![joined]);
    }
    let back = observer.clone();
    let (up, down) = std::thread::scope(|scope| {
        let down = scope.spawn(|| run(-1.0, back));
        let up = run(1.0, observer);
        (up, down.join())
    });
    let down = down.unwrap_or_else(|panic| std::panic::resume_unwind(panic));
    [up, down].into_iter().unzip()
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
        lies_on(
            self.rules,
            self.problem,
            self.kind,
            p,
            self.known,
            self.settings,
        )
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
    fn measured(&self, u: &DVector<f64>, lambda: f64) -> Vec<f64> {
        either!(self, p => p.measured(u, lambda))
    }
    fn stability_matrix(&self, u: &DVector<f64>, lambda: f64) -> Option<DMatrix<f64>> {
        either!(self, p => p.stability_matrix(u, lambda))
    }
}

#[cfg(test)]
mod tests {
    use super::in_order;
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::time::{Duration, Instant};

    /// Waits up to 10 s for `flag`, and says whether it was set.
    fn waited_for(flag: &AtomicBool) -> bool {
        let until = Instant::now() + Duration::from_secs(10);
        while !flag.load(Ordering::SeqCst) && Instant::now() < until {
            std::thread::sleep(Duration::from_millis(1));
        }
        flag.load(Ordering::SeqCst)
    }

    /// Results are taken in the items' order, and each as soon as it and those before it
    /// are done: the last item waits (up to 10 s) until the first has been taken, which it
    /// could not if results were taken only once all were done.
    #[test]
    fn results_are_taken_in_order_and_while_later_items_run() {
        let first_taken = AtomicBool::new(false);
        let items = vec![(0, 0u64), (1, 30), (2, 1), (3, 2)];
        let mut taken = Vec::new();
        in_order(
            items,
            |&(_, ms)| {
                if ms == 2 {
                    return (ms, waited_for(&first_taken));
                }
                std::thread::sleep(Duration::from_millis(ms));
                (ms, true)
            },
            |_, _| Vec::new(),
            |a, b| a == b,
            |&(i, _), (ms, saw_first)| {
                if i == 0 {
                    first_taken.store(true, Ordering::SeqCst);
                }
                taken.push((i, ms, saw_first));
                Vec::new()
            },
        );
        assert_eq!(
            taken,
            [(0, 0, true), (1, 30, true), (2, 1, true), (3, 2, true)]
        );
    }

    /// A panic in `work` or in `take` is a panic of `in_order`, not a hang of the threads
    /// that wait for more items.
    #[test]
    fn a_panic_in_an_item_or_its_taking_does_not_hang() {
        for panic_in_take in [false, true] {
            let outcome = std::panic::catch_unwind(|| {
                in_order(
                    vec![0, 1, 2],
                    |&i| {
                        if i == 1 && !panic_in_take {
                            panic!("work");
                        }
                        std::thread::sleep(Duration::from_millis(20));
                        i
                    },
                    |_, _| Vec::new(),
                    |a, b| a == b,
                    |_, i| {
                        if i == 1 && panic_in_take {
                            panic!("take");
                        }
                        Vec::new()
                    },
                )
            });
            assert!(outcome.is_err(), "panic in take: {panic_in_take}");
        }
    }

    /// A child foreseen from an item's result runs before the item is taken, and keeps
    /// its result when the item is taken and gives birth to it: item 0 waits (up to 10 s)
    /// for child 2 of item 1, which the queue alone would begin only after taking item 0.
    /// A foreseen child that is not born (3) is never taken, and a born child that was not
    /// foreseen (4) runs as in the queue alone.
    #[test]
    fn a_foreseen_child_runs_before_its_parent_is_taken_and_keeps_its_result() {
        if std::thread::available_parallelism().map_or(1, |n| n.get()) < 2 {
            eprintln!("skipped: needs two threads, this machine has one core");
            return;
        }
        let child_done = AtomicBool::new(false);
        let runs = std::sync::atomic::AtomicUsize::new(0);
        let mut taken = Vec::new();
        in_order(
            vec![0, 1],
            |&i| match i {
                0 => waited_for(&child_done),
                2 => {
                    runs.fetch_add(1, Ordering::SeqCst);
                    child_done.store(true, Ordering::SeqCst);
                    true
                }
                _ => true,
            },
            |&i, _| if i == 1 { vec![2, 3] } else { Vec::new() },
            |a, b| a == b,
            |&i, saw| {
                taken.push((i, saw));
                if i == 1 { vec![2, 4] } else { Vec::new() }
            },
        );
        assert_eq!(taken, [(0, true), (1, true), (2, true), (4, true)]);
        assert_eq!(runs.load(Ordering::SeqCst), 1, "the child ran once");
    }

    /// An item born when an earlier one is taken is worked on while the items before it
    /// still run, and taken after them: item 1 waits (up to 10 s) for item 2, born of item
    /// 0, to be done, which it could not if the queue waited for all of 0 and 1 (a level)
    /// before it began 2.
    #[test]
    fn an_item_born_of_a_taken_one_runs_while_earlier_ones_do() {
        if std::thread::available_parallelism().map_or(1, |n| n.get()) < 2 {
            eprintln!("skipped: needs two threads, this machine has one core");
            return;
        }
        let born_done = AtomicBool::new(false);
        let mut taken = Vec::new();
        in_order(
            vec![0, 1],
            |&i| match i {
                1 => waited_for(&born_done),
                2 => {
                    born_done.store(true, Ordering::SeqCst);
                    true
                }
                _ => true,
            },
            |_, _| Vec::new(),
            |a, b| a == b,
            |&i, saw| {
                taken.push((i, saw));
                if i == 0 { vec![2] } else { Vec::new() }
            },
        );
        assert_eq!(taken, [(0, true), (1, true), (2, true)]);
    }
}
