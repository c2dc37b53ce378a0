//! Fig. 7 of the paper: the Stick-slip Model (8.1). (b) the periodic branch p1 and the
//! unstable equilibrium branch, with min ϕ̇ on the vertical axis (ω on the equilibrium).
//!
//! Recipe: the equilibrium φ = T_f(ω)/k_φ is continued in the forward-slip mode. The
//! stick-slip cycle is found at ω0 by simulation (it attracts), put on the section φ̇ = 0
//! (w = ω, crossed with w increasing), and continued by shooting both ways in ω. Where its
//! event signature changes (a stick phase appears or disappears) the boundary point is
//! located and its multipliers on both sides and their jump path are recorded.

use super::equilibria::DiagramError;
use super::jump::jump_path;
use super::segments::{Runs, add_periodic, name_segments};
use super::{
    Bifurcation, BifurcationType, Figure, NamedValues, PointData, YAxis, equilibrium_point,
    event_names, pairs, split_by_stability,
};
use crate::continuation::equilibrium::Equilibrium;
use crate::continuation::periodic::Periodic;
use crate::continuation::{
    Branch, Change, Location, Point, Problem, Quiet, Settings, SpectrumKind, continue_branch,
};
use crate::dynamics::{Filippov, Friction, Mode, Options, Record, Recorder, integrate};
use crate::model::{Form, Params, Sign, StickSlip};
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
            let m = problem.measures(&q.u, q.lambda);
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

/// How far past a located boundary point (in arclength) the spectrum of the new side is
/// taken. With a wall of finite stiffness k_b the vector field is continuous at r = R_c,
/// and a grazing orbit's monodromy matrix changes continuously but like the square root of
/// the penetration, with a large factor: past the point where P2 reaches the wall, a real
/// multiplier runs from inside the unit circle (−0.8 at 3e-7 in ω) to −16 at 1.5e-3.
/// That thin layer is the stiff-wall limit's jump, resolved; the located point lies at
/// its start (within 1e-9), so the new side's spectrum is taken 1e-3 further — past the
/// steep part, and short of the next change of event structure in this model.
pub const PAST_BOUNDARY: f64 = 1e-3;

/// The point `PAST_BOUNDARY` (arclength) beyond a located boundary point on its new side:
/// one step along the located point's tangent where that lands in the same event
/// structure; otherwise a march along the branch in steps that start at 1e-6 and grow
/// fourfold (at most 16 tries). Inside the layer the branch may turn sharply — past P6's
/// grazing point it folds back 3e-8 later in ω — and then the long step finds nothing.
/// The march stops short where the event structure changes again; the located point
/// itself is returned if not even its first step succeeds.
fn past<P: Problem>(problem: &P, at: &Point) -> Point {
    let s = crate::continuation::Settings::default();
    let step = |from: &Point, ds: f64| crate::continuation::step_from(problem, from, ds, &s);
    if let Ok(q) = step(at, PAST_BOUNDARY)
        && q.signature == at.signature
    {
        return q;
    }
    let (mut here, mut walked, mut ds): (Point, f64, f64) = (at.clone(), 0.0, 1e-6);
    for _ in 0..16 {
        if walked >= PAST_BOUNDARY {
            break;
        }
        let len = ds.min(PAST_BOUNDARY - walked);
        match step(&here, len) {
            Ok(q) if q.signature == at.signature => {
                (here, walked, ds) = (q, walked + len, 4.0 * ds);
            }
            Ok(_) => break,
            Err(_) => ds *= 0.25,
        }
    }
    here
}

/// How close (in ω) to a boundary point a smooth bifurcation on its new side counts as
/// part of it: inside the layer of a finite-stiffness wall (see [`PAST_BOUNDARY`]) a
/// grazing orbit's multiplier passes −1 or +1 steeply — the stiff-wall limit's
/// discontinuous flip or fold, resolved — and the jump path to the spectrum past the
/// layer shows that crossing.
pub const LAYER: f64 = 1e-3;

/// Pairs (boundary detection, smooth detection after it within [`LAYER`]): every smooth
/// bifurcation between a boundary point and the next change of event structure that lies
/// that close (past P6's grazing point, a fold 3e-8 and a flip 6e-6 further in ω). Also an
/// unlocated fold just before a boundary point: at a discontinuous fold
/// the branch turns back at the boundary itself, and the tangent at the bracket's old end,
/// computed beside a kink of the residual, can show that turn a little early (at the
/// rolling onset on P4 with some step lengths).
pub fn boundary_layers(b: &Branch) -> Vec<(usize, usize)> {
    let d = &b.detections;
    let near = |x: &crate::continuation::Detection, i: usize| {
        (x.point.lambda - d[i].point.lambda).abs() < LAYER
    };
    (0..d.len())
        .filter(|&i| d[i].change == Change::Signature)
        .flat_map(|i| {
            let after = d
                .iter()
                .enumerate()
                .skip(i + 1)
                .take_while(|(_, x)| x.change != Change::Signature)
                .filter(move |(_, x)| {
                    matches!(
                        x.change,
                        Change::PeriodDoubling | Change::Fold | Change::NeimarkSacker
                    ) && near(x, i)
                })
                .map(move |(j, _)| (i, j));
            let before = d[..i]
                .iter()
                .enumerate()
                .rev()
                .take_while(|(_, x)| x.change != Change::Signature)
                .filter(move |(_, x)| {
                    x.change == Change::Fold && x.location == Location::Guess && near(x, i)
                })
                .map(move |(j, _)| (i, j));
            after.chain(before).collect::<Vec<_>>()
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
    let layers = boundary_layers(b);
    for (i, d) in b.detections.iter().enumerate() {
        let mut end: Option<(f64, bool)> = None;
        if layers.iter().any(|&(_, smooth)| smooth == i) {
            continue; // part of the discontinuous bifurcation before it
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
                if i == 0
                    && let Some((omega, error)) = collapse_end(b)
                {
                    // The branch ends where it meets the equilibrium: report that point,
                    // located when the extrapolation is as accurate as a bisection.
                    details.0.push(("last_orbit_omega".into(), d.point.lambda));
                    details.0.push(("extrapolation_error".into(), error));
                    end = Some((omega, error <= END_TOL));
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
                if d.location == Location::Guess
                    && let Some((omega, error)) = margin_zero(problem, d)
                {
                    details.0.push(("omega_bracketed".into(), d.point.lambda));
                    details.0.push(("extrapolation_error".into(), error));
                    end = Some((omega, error <= END_TOL));
                }
                let after = past(problem, &d.point);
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
                omega: end.map_or(d.point.lambda, |e| e.0),
                y: y(&d.point),
                branch: String::new(),
                converged: end.map_or(d.location == Location::Converged, |e| e.1),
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

/// The accuracy in ω to which an extrapolated branch end counts as located: that of the
/// smooth bifurcations (~1e-8).
const END_TOL: f64 = 1e-8;

/// Where a branch that ends by shrinking onto an equilibrium meets it: the orbit's size
/// extrapolated to zero from the branch's last points, with an error estimate.
///
/// Shooting cannot follow the orbit all the way (as it shrinks, the field along it and
/// with it the period column of the Jacobian vanish: P5's corrector fails below a size of
/// about 7e-4), so the end is found from the approach. P5 ends at the junction f in a
/// discontinuous Hopf bifurcation of a piecewise-smooth continuous system, whose cycle
/// grows linearly with the distance from the junction (the piecewise-linear normal form):
/// size ≈ a (ω_end − ω). The end is the zero of the line through the last two points; the
/// error estimate is how far the zero of the parabola through the last three lies from
/// it. Returns (ω_end, |error|), or `None` with fewer than three distinct points.
fn collapse_end(b: &Branch) -> Option<(f64, f64)> {
    let size = |q: &Point| q.region[0] + crate::continuation::periodic::COLLAPSED;
    let mut last: Vec<(f64, f64)> = Vec::new();
    for q in b.points.iter().rev() {
        if last.last().is_none_or(|&(w, _)| w != q.lambda) {
            last.push((q.lambda, size(q)));
        }
        if last.len() == 3 {
            break;
        }
    }
    let [a, b, c] = last[..] else {
        return None;
    };
    extrapolate_zero([a, b, c])
}

/// The zero of a measure m(ω) known at three points, the first nearest the zero: that of
/// the line through the first two, with the distance to the zero of the parabola through
/// all three as its error estimate. `None` if either is not finite.
pub(super) fn extrapolate_zero(
    [(w0, s0), (w1, s1), (w2, s2)]: [(f64, f64); 3],
) -> Option<(f64, f64)> {
    let linear = w0 - s0 * (w0 - w1) / (s0 - s1);
    // The parabola through the three points (Newton form), its root nearest `linear` by
    // Newton's method from there.
    let d01 = (s0 - s1) / (w0 - w1);
    let d12 = (s1 - s2) / (w1 - w2);
    let c = (d01 - d12) / (w0 - w2);
    let poly = |w: f64| s0 + d01 * (w - w0) + c * (w - w0) * (w - w1);
    let slope = |w: f64| d01 + c * (2.0 * w - w0 - w1);
    let mut quadratic = linear;
    for _ in 0..20 {
        quadratic -= poly(quadratic) / slope(quadratic);
    }
    (linear.is_finite() && quadratic.is_finite()).then(|| (linear, (quadratic - linear).abs()))
}

/// Where a change of event structure that bisection could not locate happens, found from
/// its old side: the margin ([`Problem::margins`]) smallest at the bracket's old end,
/// extrapolated to zero (see [`extrapolate_zero`]) from there and from two points 1e-6 and
/// 2e-6 (arclength) back along the branch. Beside the rolling onset on P4 Newton stalls
/// (the residual has a kink there), but the wall's min slip speed is smooth on the side
/// without rolling and reaches zero linearly where the rolling phase appears.
fn margin_zero<P: Problem>(problem: &P, d: &crate::continuation::Detection) -> Option<(f64, f64)> {
    let pa = d.before.as_ref()?;
    let s = crate::continuation::Settings::default();
    let back = Point {
        tangent: -&pa.tangent,
        ..pa.clone()
    };
    let q1 = crate::continuation::step_from(problem, &back, 1e-6, &s).ok()?;
    let q2 = crate::continuation::step_from(problem, &q1, 1e-6, &s).ok()?;
    let [m0, m1, m2] = [pa, &q1, &q2].map(|q| problem.margins(&q.u, q.lambda));
    let k = (0..m0.len())
        .filter(|&k| m0[k].is_finite())
        .min_by(|&a, &b| m0[a].total_cmp(&m0[b]))?;
    let (a, b, c) = (m0[k], *m1.get(k)?, *m2.get(k)?);
    // Positive and shrinking towards the change, on one side of it.
    let on_old_side = [pa, &q1, &q2].iter().all(|q| q.signature == pa.signature);
    (on_old_side && 0.0 < a && a < b && b < c)
        .then(|| extrapolate_zero([(pa.lambda, a), (q1.lambda, b), (q2.lambda, c)]))
        .flatten()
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
) {
    let n = u0.len();
    let mut t = DVector::zeros(n + 1);
    t[n] = 1.0;
    let up = continue_branch(problem, u0, omega0, &t, s, &mut Quiet);
    let down = continue_branch(problem, u0, omega0, &(-t), s, &mut Quiet);
    let runs = Runs::BothWays {
        down: &down,
        up: &up,
    };
    add_periodic(problem, runs, |_| family.to_string(), mode, y, fig);
}

/// Compute Fig. 7.
pub fn figure7(params: &Params, s: &PeriodicSettings) -> Result<Figure, DiagramError> {
    let fail = |message: String| DiagramError::Failed { figure: 7, message };
    let p = *params;
    let make = move |omega| Filippov::exact(StickSlip { params: p, omega });
    let slip = Mode {
        bit: Some(Friction::Slipping(Sign::Pos)),
        wall: None,
    };
    let mut cont = s.continuation;
    (cont.lambda_min, cont.lambda_max) = (s.omega_min, s.omega_max);

    let eq = Equilibrium::new(make, slip, &SVector::zeros(), s.omega_min);
    let mut t = DVector::zeros(3);
    t[2] = 1.0;
    let eq_settings = Settings {
        ds: 0.05,
        ds_max: 0.1,
        ..cont
    };
    let b_eq = continue_branch(
        &eq,
        &DVector::zeros(2),
        s.omega_min,
        &t,
        &eq_settings,
        &mut Quiet,
    );
    let eq_points = b_eq
        .points
        .iter()
        .map(|q| equilibrium_point(q, &StickSlip::NAMES, 0.0, q.lambda))
        .collect();
    let branches = split_by_stability("equilibrium", &slip.describe(), &b_eq, eq_points);

    let sys = make(s.omega_start);
    let (z0, period) = settle_on_section(
        &sys,
        SVector::from([0.0, 0.5]),
        300.0,
        (1, SECTION_SPEED),
        &s.integration,
    )
    .ok_or_else(|| {
        fail(format!(
            "no stick-slip cycle found by simulation at omega = {}",
            s.omega_start
        ))
    })?;
    let problem = Periodic::new(make, (1, SECTION_SPEED), s.integration);
    let u0 = DVector::from_iterator(3, z0.iter().copied().chain([period]));
    let mut fig = Figure {
        figure: 7,
        title: "Stick-slip Model, periodic branch p1 and equilibrium branch".into(),
        x_label: "rotary speed ω [rad/s]".into(),
        y_label: "min dϕ/dt [rad/s]".into(),
        y_axis: YAxis::WMin,
        window: None,
        branches,
        bifurcations: Vec::new(),
    };
    let w_min = |q: &Point| {
        problem
            .measures(&q.u, q.lambda)
            .map(|m| m.w_min)
            .unwrap_or(f64::NAN)
    };
    both_ways_branch(
        &problem,
        &u0,
        s.omega_start,
        &cont,
        "p1",
        "periodic: stick-slip cycle",
        w_min,
        &mut fig,
    );
    name_segments(&mut fig);
    Ok(fig)
}

#[cfg(test)]
mod extrapolation_tests {
    use super::extrapolate_zero;

    #[test]
    fn the_zero_of_a_parabola_is_found_with_an_honest_error_estimate() {
        // m(ω) = 2 (ω − 1) + 3 (ω − 1)², sampled at 1.001, 1.002, 1.003: the line through
        // the first two misses the zero at 1 by 3 h² / 2 ·(1 + …) ≈ 3e-6 ·(h = 1e-3), and
        // the parabola through all three is exact, so the estimate is the error itself.
        let m = |w: f64| 2.0 * (w - 1.0) + 3.0 * (w - 1.0).powi(2);
        let pts = [1.001, 1.002, 1.003].map(|w| (w, m(w)));
        let (zero, error) = extrapolate_zero(pts).unwrap();
        let actual = (zero - 1.0).abs();
        assert!(
            actual > 1e-7,
            "the linear estimate is not exact: {actual:e}"
        );
        assert!(
            (error - actual).abs() < 1e-12,
            "estimate {error:e} vs {actual:e}"
        );
        // A linear measure: exact, with a zero estimate.
        let (zero, error) =
            extrapolate_zero([1.1, 1.2, 1.3].map(|w| (w, 4.0 * (w - 1.0)))).unwrap();
        assert!(
            (zero - 1.0).abs() < 1e-14 && error < 1e-14,
            "{zero} ± {error:e}"
        );
        // Two equal values: no line, no zero.
        assert!(extrapolate_zero([(1.0, 1.0), (2.0, 1.0), (3.0, 2.0)]).is_none());
    }
}
