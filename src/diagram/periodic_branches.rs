//! Periodic branches of the figures: the toolkit every periodic figure uses (Figs. 7 and 9,
//! the seeded branches). An attracting cycle is settled onto a Poincaré section by
//! simulation; a branch of shooting solutions is continued both ways and turned into the
//! figure's points; and the points its continuation located are recorded with their spectra
//! on both sides, extrapolated where bisection cannot reach them (the end where an orbit
//! shrinks onto an equilibrium, a rolling onset) and marked located only when as accurate as
//! a bisection.

use super::jump::jump_path;
use super::segments::{Runs, add_periodic};
use super::{Bifurcation, BifurcationType, Figure, NamedValues, PointData, event_names, pairs};
use crate::continuation::periodic::{Measures, Periodic};
use crate::continuation::{
    Branch, Change, Location, Point, Problem, Settings, SpectrumKind, continue_branch,
};
use crate::dynamics::{Filippov, Options, Record, Recorder, integrate};
use crate::model::Form;
use nalgebra::{DVector, SVector};

/// Settings of the periodic-branch figures.
#[derive(Clone, Copy, Debug)]
pub struct PeriodicSettings {
    pub omega_max: f64,
    pub omega_min: f64,
    /// Where the cycle is found by simulation.
    pub omega_start: f64,
    pub integration: Options,
    pub continuation: Settings,
}

impl Default for PeriodicSettings {
    fn default() -> Self {
        PeriodicSettings {
            omega_max: 6.0,
            omega_min: 0.1,
            omega_start: 1.0,
            integration: Options {
                rtol: 1e-11,
                atol: 1e-13,
                // A period takes 10³–10⁴ steps; a shot that needs a hundred times more is
                // stuck (e.g. chattering in and out of a barely touched wall) and had better
                // fail at once, so that the corrector halves its step.
                max_steps: 200_000,
                ..Options::default()
            },
            continuation: Settings {
                ds: 0.05,
                ds_min: 1e-7,
                ds_max: 0.1,
                max_steps: 400,
                lambda_min: 0.1,
                lambda_max: 6.0,
                newton_tol: 1e-9,
                newton_max_iter: 10,
                locate_tol: 1e-9,
            },
        }
    }
}

/// The rotor speed ϕ̇ = c of the Poincaré section of the stick-slip cycles (p1, P1, and
/// the chain from P1's Neimark–Sacker point), in rad/s. Not 0: while a cycle sticks ϕ̇ is
/// 0 for a whole interval, so on the section ϕ̇ = 0 the phase condition would not fix the
/// start (every point of the stick phase would do) and the shooting Jacobian would be
/// singular along the orbit. Every cycle of these branches crosses ϕ̇ = 0.03 upwards once
/// per period while it slips forward (its ϕ̇ spans at least [0, 2ω] for ω ≥ 0.05).
pub const SECTION_SPEED: f64 = 0.03;

/// Settle onto an attracting cycle from `z_init` and return a point on the section
/// z\[k\] = c (crossed upwards) and the period (time between two such crossings).
pub fn settle_on_section<F: Form<N>, const N: usize>(
    sys: &Filippov<F, N>,
    z_init: SVector<f64, N>,
    transient: f64,
    (k, c): (usize, f64),
    opts: &Options,
) -> Option<(SVector<f64, N>, f64)> {
    let settled = integrate(
        sys,
        0.0,
        z_init,
        transient,
        opts,
        &mut crate::dynamics::NoObserver,
    )
    .ok()?;
    let mut rec = Recorder::new(Record::Every(1e-3));
    integrate(sys, 0.0, settled.z, 40.0, opts, &mut rec).ok()?;
    let crossings: Vec<(f64, SVector<f64, N>)> = rec
        .samples
        .windows(2)
        .filter(|w| w[0].1[k] < c && w[1].1[k] >= c)
        .map(|w| {
            let s = (c - w[0].1[k]) / (w[1].1[k] - w[0].1[k]);
            (
                w[0].0 + s * (w[1].0 - w[0].0),
                w[0].1 + (w[1].1 - w[0].1) * s,
            )
        })
        .collect();
    let (a, b) = (crossings.get(1)?, crossings.get(2)?);
    Some((a.1, b.0 - a.0))
}

/// Periodic continuation points as figure points (measures from the cached shots).
pub fn periodic_points<F: Form<N>, M: Fn(f64) -> Filippov<F, N> + Sync, const N: usize>(
    problem: &Periodic<F, N, M>,
    points: &[Point],
) -> Vec<PointData> {
    points
        .iter()
        .map(|q| {
            let m = problem.measures_of(q);
            PointData {
                omega: q.lambda,
                r: None,
                r_max: m.map(|m| m.r_max),
                period: m.map(|m| m.period),
                w_min: m.map(|m| m.w_min).unwrap_or(f64::NAN),
                stable: q.spectrum.stable(),
                eigenvalues: None,
                multipliers: Some(pairs(&q.spectrum.values)),
                state: NamedValues(
                    F::NAMES
                        .iter()
                        .zip(q.u.iter())
                        .map(|(n, v)| (n.to_string(), *v))
                        .chain([("T".to_string(), q.u[N])])
                        .collect(),
                ),
                events: event_names(&q.signature),
            }
        })
        .collect()
}

/// The detections of a periodic branch as bifurcations of the figure, each with the index
/// of its detection; unlabelled (the segments they lie on name them: see
/// [`super::segments`]).
pub fn located_points<P: Problem>(
    problem: &P,
    b: &Branch,
    y: impl Fn(&Point) -> f64,
) -> Vec<(usize, Bifurcation)> {
    let mut out = Vec::new();
    for (i, d) in b.detections.iter().enumerate() {
        if d.in_layer {
            continue; // part of the discontinuous bifurcation beside it
        }
        let mut details = NamedValues::default();
        let (kind, before, after, path) = match d.change {
            Change::Fold => (BifurcationType::Fold, None, None, None),
            Change::PeriodDoubling => (BifurcationType::Flip, None, None, None),
            Change::NeimarkSacker => {
                // The critical pair: complex, nearest the unit circle. A pair that crosses at
                // argument ≈ 0 is two real multipliers colliding at 1 next to a fold, not a
                // Neimark–Sacker point.
                let pair = d
                    .point
                    .spectrum
                    .values
                    .iter()
                    .filter(|m| m.im > 1e-8)
                    .min_by(|a, b| (a.norm() - 1.0).abs().total_cmp(&(b.norm() - 1.0).abs()));
                let Some(mu) = pair else { continue };
                if mu.arg().abs() < 1e-2 {
                    continue;
                }
                details
                    .0
                    .push(("rotation_number".into(), mu.arg() / std::f64::consts::TAU));
                (BifurcationType::NeimarkSacker, None, None, None)
            }
            Change::Boundary(i) => {
                details.0.push((problem.region_name(i).into(), 1.0));
                if let Location::Extrapolated { error, .. } = d.location {
                    // The branch ends beyond its last orbit (where it meets the
                    // equilibrium): the point reported is that end.
                    details.0.push(("last_orbit_omega".into(), d.point.lambda));
                    details.0.push(("extrapolation_error".into(), error));
                }
                (
                    BifurcationType::Boundary,
                    Some(pairs(&d.point.spectrum.values)),
                    None,
                    None,
                )
            }
            Change::Signature => {
                let Some(pb) = &d.before else { continue };
                if let Location::Extrapolated { error, .. } = d.location {
                    details.0.push(("omega_bracketed".into(), d.point.lambda));
                    details.0.push(("extrapolation_error".into(), error));
                }
                let after = d.past.as_deref().unwrap_or(&d.point);
                let (Some(m0), Some(m1)) = (
                    problem.stability_matrix(&pb.u, pb.lambda),
                    problem.stability_matrix(&after.u, after.lambda),
                ) else {
                    continue;
                };
                let path = jump_path(&m0, &m1, SpectrumKind::Multipliers, 100).ok();
                let kind = path
                    .as_ref()
                    .map(|p| p.classify())
                    .unwrap_or(BifurcationType::Boundary);
                (
                    kind,
                    Some(pairs(&pb.spectrum.values)),
                    Some(pairs(&after.spectrum.values)),
                    path,
                )
            }
            _ => continue,
        };
        out.push((
            i,
            Bifurcation {
                label: String::new(),
                kind,
                discontinuous: kind.is_discontinuous(),
                omega: d.lambda(),
                y: y(&d.point),
                branch: String::new(),
                converged: d.location.located(),
                before,
                after,
                jump_path: path,
                events_before: d
                    .before
                    .as_ref()
                    .filter(|_| d.change == Change::Signature)
                    .map(|b| event_names(&b.signature)),
                events_after: (d.change == Change::Signature)
                    .then(|| event_names(&d.point.signature)),
                details,
            },
        ));
    }
    out
}

/// A measure of an orbit of `problem` as a figure's height: `pick` of its [`Measures`], NaN
/// (a gap in the drawing) where the orbit cannot be shot again.
pub fn measured<F: Form<N>, M: Fn(f64) -> Filippov<F, N> + Sync, const N: usize>(
    problem: &Periodic<F, N, M>,
    pick: fn(&Measures) -> f64,
) -> impl Fn(&Point) -> f64 + '_ {
    move |q| problem.measures_of(q).map(|m| pick(&m)).unwrap_or(f64::NAN)
}

/// The largest r of an orbit (the height of a periodic point in Figs. 9–12).
pub fn r_max(m: &Measures) -> f64 {
    m.r_max
}

/// A periodic branch continued both ways in ω from a start, added to `fig` as the
/// segments of family `family` with its located points placed at height `y` (see
/// [`super::segments`]).
#[allow(clippy::too_many_arguments)]
pub fn both_ways_branch<F: Form<N>, M: Fn(f64) -> Filippov<F, N> + Sync, const N: usize>(
    problem: &Periodic<F, N, M>,
    u0: &DVector<f64>,
    omega0: f64,
    s: &Settings,
    family: &str,
    mode: &str,
    y: impl Fn(&Point) -> f64,
    fig: &mut Figure,
    watch: &super::Watch,
) {
    let n = u0.len();
    let mut t = DVector::zeros(n + 1);
    t[n] = 1.0;
    let up = continue_branch(problem, u0, omega0, &t, s, &mut watch.observer());
    let down = continue_branch(problem, u0, omega0, &(-t), s, &mut watch.observer());
    let runs = Runs::BothWays {
        down: &down,
        up: &up,
    };
    add_periodic(problem, runs, |_| family.to_string(), mode, y, fig, watch);
}
