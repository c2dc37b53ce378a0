//! Junctions: two continued branches that are one, joined at a corner that neither
//! continuation passes (a change of event structure where the residual has a kink, and
//! Newton does not converge across it from either side).
//!
//! Two rules find them. A seeded half that stopped is joined to a point of the figure with
//! the same section point ([`junction`]: the chain from P1 and the oscillatory whirl at
//! ω = 1.99386). Branch ends posed on different sections are joined when they are one orbit
//! by the section-free measures — ω, period and max r — and, brought onto one section,
//! one point ([`join_ends`]: P2 and P6 at the `stable-e3` parameters). Either way the
//! junction is a discontinuous point, located where the two pieces' tangent lines meet,
//! with the jump path between their monodromy matrices.

use super::{Bifurcation, Figure, NamedValues, PointData, SolutionKind};
use crate::continuation::periodic::Periodic;
use crate::continuation::{Point, Problem, Settings, SpectrumKind, solve_at};
use crate::dynamics::{Filippov, Observer, Options, StepView};
use crate::model::{FullPolar, Params};
use nalgebra::{DVector, SVector};

/// How near (in state, period and ω; max norm) the end of a branch must come to a point
/// of another for the two to meet there: the corrector's last converged point lies within
/// a step of ds_min (1e-7) of the corner it cannot pass, and so does the other branch's;
/// 1e-6 is ten times that, far below the distance of distinct orbits.
pub const JUNCTION: f64 = 1e-6;

/// The components of a polar periodic point's state, in the order of the problem's `u`.
const NAMES: [&str; 6] = ["r", "rdot", "Omega", "phi", "phidot", "T"];

/// A point's state as the polar problem's `u` (NaN where a component is missing).
fn state_u(q: &PointData) -> DVector<f64> {
    DVector::from_iterator(
        6,
        NAMES.iter().map(|n| {
            q.state
                .0
                .iter()
                .find(|(k, _)| k == n)
                .map_or(f64::NAN, |(_, v)| *v)
        }),
    )
}

/// Where a seeded half that stopped (its corrector failed at a corner) meets a point of a
/// branch of `fig` with the same section point: the two branches are one, joined there
/// (see [`meet`]). `branch` holds the figure's segment; the caller names the point.
pub fn junction<M: Fn(f64) -> Filippov<FullPolar, 5> + Sync>(
    problem: &Periodic<FullPolar, 5, M>,
    end: &Point,
    fig: &Figure,
) -> Option<Bifurcation> {
    let (label, other) = fig
        .branches
        .iter()
        .filter(|b| b.kind == SolutionKind::Periodic)
        .flat_map(|b| b.points.iter().map(move |q| (b.label.as_str(), q)))
        .find(|(_, q)| {
            let u = state_u(q);
            (q.omega - end.lambda).abs() < JUNCTION
                && (0..6).all(|i| (u[i] - end.u[i]).abs() < JUNCTION)
        })?;
    let mut j = meet(problem, &state_u(other), other, end)?;
    j.branch = label.to_string();
    Some(j)
}

/// The junction of the orbit `u` (at `other.omega`, a point of the figure, on `problem`'s
/// section) with the branch end `end`: its spectra before and after, the jump path between
/// their monodromy matrices and its type, located at the corner of the two pieces.
fn meet<P: Problem>(
    problem: &P,
    u: &DVector<f64>,
    other: &PointData,
    end: &Point,
) -> Option<Bifurcation> {
    let m0 = problem.stability_matrix(u, other.omega)?;
    let m1 = problem.stability_matrix(&end.u, end.lambda)?;
    let path = super::jump::jump_path(&m0, &m1, SpectrumKind::Multipliers, 100).ok()?;
    let kind = path.classify();
    let gap = (u - &end.u).amax().max((other.omega - end.lambda).abs());
    // Where the two tangent lines are parallel (a slight kink) the corner is not fixed by
    // them: the midpoint, with the ends' distance in ω as its error.
    let (omega, miss) = corner(problem, u, other.omega, end).unwrap_or((
        0.5 * (other.omega + end.lambda),
        (other.omega - end.lambda).abs(),
    ));
    Some(Bifurcation {
        label: String::new(),
        kind,
        discontinuous: kind.is_discontinuous(),
        omega,
        y: other.r_max.unwrap_or(f64::NAN),
        branch: String::new(),
        // Located to the tolerance of the other points (1e-8 in ω) when the two pieces'
        // tangent lines meet that closely.
        converged: miss <= 1e-8,
        before: other.multipliers.clone(),
        after: Some(super::pairs(&end.spectrum.values)),
        jump_path: Some(path),
        events_before: Some(other.events.clone()),
        events_after: Some(super::event_names(&end.signature)),
        details: NamedValues(vec![
            ("junction".into(), 1.0),
            ("junction_gap".into(), gap),
            ("corner_miss".into(), miss),
        ]),
    })
}

/// The free ends of the figure's periodic segments (not doubled ones): a first or last
/// point that no other segment shares.
fn free_ends(fig: &Figure) -> Vec<(usize, &PointData)> {
    let shared = |i: usize, q: &PointData| {
        fig.branches.iter().enumerate().any(|(k, b)| {
            k != i
                && b.points
                    .iter()
                    .any(|p| p.omega == q.omega && p.state == q.state)
        })
    };
    fig.branches
        .iter()
        .enumerate()
        .filter(|(_, b)| b.kind == SolutionKind::Periodic && !b.family.ends_with("x2"))
        .flat_map(|(i, b)| {
            [b.points.first(), b.points.last()]
                .into_iter()
                .flatten()
                .map(move |q| (i, q))
        })
        .filter(|&(i, q)| !shared(i, q))
        .collect()
}

/// Whether two points are one orbit by the measures that do not depend on the section.
fn same_orbit(a: &PointData, b: &PointData) -> bool {
    let close = |x: Option<f64>, y: Option<f64>| matches!((x, y), (Some(x), Some(y)) if (x - y).abs() < JUNCTION);
    (a.omega - b.omega).abs() < JUNCTION && close(a.period, b.period) && close(a.r_max, b.r_max)
}

/// Join the free ends of `fig`'s periodic segments that are one orbit but lie on different
/// sections (no junction recorded there yet): each end is brought onto the section of the
/// seeds (φ̇ = 0.03 crossed upwards) by integrating its orbit to the next crossing and
/// re-solving it there, and the two are joined as [`junction`] does. The point takes the
/// label of the earlier segment in the figure.
pub fn join_ends(params: &Params, opts: Options, cont: &Settings, fig: &mut Figure) {
    let problem = super::seed::polar_problem(params, opts);
    let ends = free_ends(fig);
    let mut found: Vec<Bifurcation> = Vec::new();
    for (n, &(i, a)) in ends.iter().enumerate() {
        for &(k, b) in &ends[n + 1..] {
            let known = fig.bifurcations.iter().chain(&found).any(|x| {
                (x.omega - a.omega).abs() < 10.0 * JUNCTION
                    && x.details.0.iter().any(|(d, _)| d == "junction")
            });
            if k == i || !same_orbit(a, b) || known {
                continue;
            }
            let (Some(pa), Some(pb)) =
                (on_section(&problem, a, cont), on_section(&problem, b, cont))
            else {
                continue;
            };
            if (&pa.u - &pb.u).amax() > JUNCTION {
                continue;
            }
            let other = PointData {
                omega: pa.lambda,
                ..a.clone()
            };
            let Some(mut j) = meet(&problem, &pa.u, &other, &pb) else {
                continue;
            };
            let (sa, sb) = (&fig.branches[i].label, &fig.branches[k].label);
            let number = fig
                .bifurcations
                .iter()
                .chain(&found)
                .filter(|x| x.label.rsplit_once('.').is_some_and(|(base, _)| base == sa))
                .count()
                + 1;
            j.label = format!("{sa}.{number}");
            j.branch = format!("{sa} → {sb}");
            found.push(j);
        }
    }
    fig.bifurcations.extend(found);
}

/// The orbit of a figure point (polar state on its own section) as a solution of the seeds'
/// problem (see [`onto_section`]).
fn on_section<M: Fn(f64) -> Filippov<FullPolar, 5> + Sync>(
    problem: &Periodic<FullPolar, 5, M>,
    q: &PointData,
    cont: &Settings,
) -> Option<Point> {
    let u = state_u(q);
    let z0 = SVector::<f64, 5>::from_iterator(u.iter().take(5).copied());
    onto_section(problem, z0, u[5], q.omega, cont)
}

/// The orbit through the polar state `z0` at `omega` (period about `period`) as a solution
/// of `problem`: integrated to its next upward crossing of the problem's section
/// (bisection on the dense output) unless it starts there, and re-solved there at `omega`.
pub fn onto_section<M: Fn(f64) -> Filippov<FullPolar, 5> + Sync>(
    problem: &Periodic<FullPolar, 5, M>,
    z0: SVector<f64, 5>,
    period: f64,
    omega: f64,
    cont: &Settings,
) -> Option<Point> {
    if !z0.iter().all(|v| v.is_finite()) || !period.is_finite() || period <= 0.0 {
        return None;
    }
    let (k, c) = problem.section;
    let start = if (z0[k] - c).abs() < 1e-12 {
        z0
    } else {
        let sys = (problem.make)(omega);
        let mut first = FirstCrossing { k, c, at: None };
        let opts = Options {
            variational: false,
            ..problem.opts
        };
        crate::dynamics::integrate(&sys, 0.0, z0, 1.5 * period, &opts, &mut first).ok()?;
        first.at?
    };
    let guess = DVector::from_iterator(6, start.iter().copied().chain([period]));
    solve_at(problem, &guess, omega, cont).ok()
}

/// The first upward crossing of z\[k\] = c along a run, by bisection on the dense output.
struct FirstCrossing {
    k: usize,
    c: f64,
    at: Option<SVector<f64, 5>>,
}

impl Observer<5> for FirstCrossing {
    fn on_step(&mut self, step: &StepView<'_, 5>) {
        let (k, c) = (self.k, self.c);
        if self.at.is_some() || !(step.z0[k] < c && step.z1[k] >= c) {
            return;
        }
        let (mut a, mut b) = (step.t0, step.t1);
        for _ in 0..80 {
            let m = 0.5 * (a + b);
            if step.at(m)[k] < c {
                a = m;
            } else {
                b = m;
            }
        }
        self.at = Some(step.at(b));
    }
}

/// The corner where two pieces of branch meet, from their last points (u_a, ω_a) and `b`:
/// the point where their tangent lines come closest (each piece is straight to second
/// order within the few 1e-7 from its last point to the corner), and how far apart the
/// two lines stay there (the location's error). `None` where the lines are parallel or
/// meet farther than [`JUNCTION`] from the points.
fn corner<P: Problem>(
    problem: &P,
    u_a: &DVector<f64>,
    omega_a: f64,
    b: &Point,
) -> Option<(f64, f64)> {
    let join = |u: &DVector<f64>, l: f64| {
        DVector::from_iterator(u.len() + 1, u.iter().copied().chain([l]))
    };
    let (xa, xb) = (join(u_a, omega_a), join(&b.u, b.lambda));
    let ta = crate::continuation::palc::tangent(problem, &xa, &b.tangent).ok()?;
    let tb = &b.tangent;
    // Closest points xa + α ta and xb + β tb (ta, tb unit vectors).
    let (c, d) = (ta.dot(tb), &xa - &xb);
    let det = 1.0 - c * c;
    if det < 1e-12 {
        return None;
    }
    let alpha = (c * d.dot(tb) - d.dot(&ta)) / det;
    let beta = (d.dot(tb) - c * d.dot(&ta)) / det;
    if alpha.abs() > JUNCTION || beta.abs() > JUNCTION {
        return None;
    }
    let (pa, pb) = (&xa + &ta * alpha, &xb + tb * beta);
    let n = pa.len() - 1;
    Some((0.5 * (pa[n] + pb[n]), (&pa - &pb).amax()))
}
