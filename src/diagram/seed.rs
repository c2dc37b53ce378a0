//! Attractors as seeds: a periodic motion that a simulation settles onto becomes the start
//! of a shooting branch, continued both ways in ω.
//!
//! Why: a diagram built only by switching at the bifurcations it already knows misses
//! every branch that is attached to none of them within the ω window, or whose attachment
//! the continuation cannot pass. The stable oscillatory whirl at ω = 2.4 (one contact, one
//! rolling phase and two reversals of w per period, max r ≈ 1.355) is such a branch: the
//! sweep up lands on it, and no branch of the recipes contained it.
//!
//! A motion of the full model that whirls is periodic in polar coordinates
//! (r, ṙ, Ω, φ, φ̇) — the whirl angle is cyclic and drops out — while in stationary
//! coordinates it is quasi-periodic. So the attractor is read in polar coordinates, on the
//! section φ̇ = [`SECTION_SPEED`] crossed upwards (the one of the stick-slip branches, which
//! every motion with reversals or stick crosses once per period), and the period is the
//! time of the smallest number of returns after which the section point repeats.

use super::full_rules::{ATTRACTOR, Kind};
use super::periodic_branches::SECTION_SPEED;
use crate::continuation::engine::Seed as EngineSeed;
use crate::continuation::periodic::Periodic;
use crate::continuation::switch::Start;
use crate::continuation::{Point, Problem, Settings, solve_at};
use crate::dynamics::{Filippov, IntegrationError, NoObserver, Observer, Options, StepView};
use crate::model::{FullPolar, FullStationary, Params};
use nalgebra::{DVector, SVector};

/// Index of φ̇ in the polar state (r, ṙ, Ω, φ, φ̇), and in the stationary one.
const PHIDOT_POLAR: usize = 4;
const PHIDOT_STATIONARY: usize = 5;

/// Most returns to the section a period may take (as for the sweep's recurrence test).
pub const MAX_RETURNS: usize = 8;

/// Why a simulation gave no seed.
#[derive(Debug, thiserror::Error)]
pub enum SeedError {
    #[error("the simulation failed: {0}")]
    Integration(#[from] IntegrationError),
    #[error(
        "the motion crossed the section phidot = {SECTION_SPEED} only {0} times in the \
         recorded window: it is not a periodic motion with reversals of the rotor speed"
    )]
    NoReturns(usize),
    #[error(
        "the motion stays at the centre (min r = {0:.3e} m): it is the stick-slip cycle at \
         r = 0 (branch P1), which is continued in stationary coordinates, not from a seed"
    )]
    AtCentre(f64),
    #[error(
        "the motion has not settled on a periodic orbit of up to {MAX_RETURNS} returns: the \
         section points repeat to {0:.2e} at best (needs {1:.0e}); settle longer (--t-settle)"
    )]
    NotPeriodic(f64, f64),
    #[error("shooting from the simulated orbit did not converge: {0}")]
    Shooting(String),
}

/// A periodic attractor found by simulation, as a shooting start in polar coordinates.
#[derive(Clone, Debug)]
pub struct Seed {
    pub omega: f64,
    /// (r, ṙ, Ω, φ, φ̇) on the section, and the period T.
    pub u: DVector<f64>,
    /// Returns to the section per period.
    pub returns: usize,
    /// The period as the simulation measured it (time of `returns` returns).
    pub simulated_period: f64,
    /// How closely the section point repeated after `returns` returns (scaled units).
    pub repeat_error: f64,
}

/// The converged orbit of a seed, with its problem.
pub struct Seeded<M> {
    pub problem: Periodic<FullPolar, 5, M>,
    pub point: Point,
    pub seed: Seed,
}

/// The shooting problem of the full model in polar coordinates on the seeds' section.
pub fn polar_problem(
    params: &Params,
    opts: Options,
) -> Periodic<FullPolar, 5, impl Fn(f64) -> Filippov<FullPolar, 5> + Copy + Sync + use<>> {
    let p = *params;
    let make = move |omega| Filippov::exact(FullPolar { params: p, omega });
    upward(make, opts)
}

/// The problem of `make` on the seeds' section, crossed upwards.
fn upward<M: Fn(f64) -> Filippov<FullPolar, 5> + Sync>(
    make: M,
    opts: Options,
) -> Periodic<FullPolar, 5, M> {
    let mut problem = Periodic::new(make, (PHIDOT_POLAR, SECTION_SPEED), opts);
    problem.upward_section = true;
    problem
}

/// Settle the full model at `omega` from the stationary state `z0` for `t_settle`, then
/// read the attractor on the section (see the module docs) over a window of `window`.
///
/// The section point is found on the integrator's dense output (bisection to rounding),
/// so the period is as accurate as the integration; a motion that repeats only to worse
/// than `tol` (max over the scaled components r/R_c, ṙ/(R_c ω), r Ω/(R_c ω), φ k_φ/T_0,
/// φ̇/ω) has not settled and gives [`SeedError::NotPeriodic`].
pub fn find_attractor(
    params: &Params,
    omega: f64,
    z0: SVector<f64, 6>,
    t_settle: f64,
    window: f64,
    opts: &Options,
    tol: f64,
) -> Result<Seed, SeedError> {
    let sys = Filippov::exact(FullStationary {
        params: *params,
        omega,
    });
    // A settling run may take far more steps than one shot (whose cap catches a
    // chattering shot early): bounded by the time asked for, not by the shot's cap.
    let opts = Options {
        variational: false,
        max_steps: ((t_settle + window) * 2000.0) as u64 + 100_000,
        ..*opts
    };
    let settled = crate::dynamics::integrate(&sys, 0.0, z0, t_settle, &opts, &mut NoObserver)?;
    let mut obs = Crossings::default();
    crate::dynamics::integrate(&sys, 0.0, settled.z, window, &opts, &mut obs)?;
    let r_min = obs.r_min;
    if r_min < 1e-6 * params.clearance() {
        return Err(SeedError::AtCentre(r_min));
    }
    let pts: Vec<(f64, [f64; 5])> = obs.points.iter().map(|(t, z)| (*t, polar(z))).collect();
    if pts.len() < 3 {
        return Err(SeedError::NoReturns(pts.len()));
    }
    let v = params.values();
    let ws = omega.abs().max(1.0);
    let scale = [
        params.clearance(),
        params.clearance() * ws,
        1.0 / ws,
        v.t0 / v.k_phi,
        ws,
    ];
    let (k, err) = smallest_period(&pts, &scale)?;
    if err > tol {
        return Err(SeedError::NotPeriodic(err, tol));
    }
    let last = pts.len() - 1;
    let (t_last, z) = pts[last];
    let period = t_last - pts[last - k].0;
    let mut u = DVector::from_column_slice(&z);
    u = u.push(period);
    Ok(Seed {
        omega,
        u,
        returns: k,
        simulated_period: period,
        repeat_error: err,
    })
}

/// The smallest k ≤ [`MAX_RETURNS`] for which the last section point repeats k returns
/// earlier, with the scaled difference; the best k and its difference if none is within
/// reach of a period test (at least k + 1 points needed).
fn smallest_period(pts: &[(f64, [f64; 5])], scale: &[f64; 5]) -> Result<(usize, f64), SeedError> {
    let last = pts.len() - 1;
    let diff = |k: usize| {
        (0..5)
            .map(|i| (pts[last].1[i] - pts[last - k].1[i]).abs() / scale[i])
            .fold(0.0, f64::max)
    };
    let diffs: Vec<(usize, f64)> = (1..=MAX_RETURNS.min(last)).map(|k| (k, diff(k))).collect();
    // The first k that repeats to within ten times the best one: a period-k orbit also
    // repeats after 2k returns, and that must not be taken for its period.
    let best = diffs
        .iter()
        .map(|d| d.1)
        .fold(f64::INFINITY, f64::min)
        .max(1e-300);
    diffs
        .into_iter()
        .find(|d| d.1 <= 10.0 * best)
        .ok_or(SeedError::NoReturns(pts.len()))
}

/// (r, ṙ, Ω, φ, φ̇) of a stationary state (x, y, ẋ, ẏ, φ, φ̇) off the centre.
pub fn polar(z: &SVector<f64, 6>) -> [f64; 5] {
    let r = z[0].hypot(z[1]);
    let rd = (z[0] * z[2] + z[1] * z[3]) / r;
    let om = (z[0] * z[3] - z[1] * z[2]) / (r * r);
    [r, rd, om, z[4], z[5]]
}

/// Section points φ̇ = c crossed upwards, and the smallest r, along a run.
#[derive(Default)]
struct Crossings {
    points: Vec<(f64, SVector<f64, 6>)>,
    r_min: f64,
    started: bool,
}

impl Observer<6> for Crossings {
    fn on_step(&mut self, step: &StepView<'_, 6>) {
        let r = step.z1[0].hypot(step.z1[1]);
        self.r_min = if self.started { self.r_min.min(r) } else { r };
        self.started = true;
        let k = PHIDOT_STATIONARY;
        if !(step.z0[k] < SECTION_SPEED && step.z1[k] >= SECTION_SPEED) {
            return;
        }
        let (mut a, mut b) = (step.t0, step.t1);
        for _ in 0..80 {
            let m = 0.5 * (a + b);
            if step.at(m)[k] < SECTION_SPEED {
                a = m
            } else {
                b = m
            }
        }
        self.points.push((b, step.at(b)));
    }
}

/// Solve the shooting problem from a seed (Newton at its ω), checking that the converged
/// orbit is the simulated one: its period within `period_tol` of the simulated period.
pub fn converge(
    params: &Params,
    seed: Seed,
    opts: Options,
    cont: &Settings,
    period_tol: f64,
) -> Result<Seeded<impl Fn(f64) -> Filippov<FullPolar, 5> + Copy + Sync + use<>>, SeedError> {
    let problem = polar_problem(params, opts);
    let point = solve_at(&problem, &seed.u, seed.omega, cont)
        .map_err(|e| SeedError::Shooting(format!("{e:?}")))?;
    let period = point.u[5];
    if (period - seed.simulated_period).abs() > period_tol {
        return Err(SeedError::Shooting(format!(
            "Newton converged to an orbit of period {period:.10} s, not the simulated \
             {:.10} s",
            seed.simulated_period
        )));
    }
    let residual = problem
        .residual(&point.u, point.lambda)
        .map_err(|e| SeedError::Shooting(format!("the converged orbit: {e}")))?;
    if residual.amax() > 1e-6 {
        return Err(SeedError::Shooting(
            "the converged residual is large".into(),
        ));
    }
    Ok(Seeded {
        problem,
        point,
        seed,
    })
}

/// The periodic branch of `fig` that an orbit at `omega` with this period and max r lies
/// on, and how far from it: the largest of the relative differences in period and in
/// max r (over R_c) from the branch's points linearly interpolated in ω; `None` if no
/// branch spans `omega`. The interpolation between continuation points (steps ≤ 0.1 in
/// arclength) is what limits the accuracy: see [`ON_BRANCH`].
pub fn nearest_branch<'a>(
    branches: impl IntoIterator<Item = &'a super::BranchData>,
    omega: f64,
    period: f64,
    r_max: f64,
    clearance: f64,
) -> Option<(&'a str, f64)> {
    nearest(branches, super::SolutionKind::Periodic, omega, |at| {
        let t = at(|p| p.period)?;
        let r = at(|p| p.r_max)?;
        Some(((t - period).abs() / period).max((r - r_max).abs() / clearance))
    })
}

/// The equilibrium branch of `fig` nearest to an equilibrium of radius `r` at `omega`,
/// and the difference of r over R_c (interpolated linearly in ω between the branch's
/// points); `None` if no equilibrium branch spans `omega`.
pub fn nearest_equilibrium<'a>(
    branches: impl IntoIterator<Item = &'a super::BranchData>,
    omega: f64,
    r: f64,
    clearance: f64,
) -> Option<(&'a str, f64)> {
    nearest(branches, super::SolutionKind::Equilibrium, omega, |at| {
        Some((at(|p| p.r)? - r).abs() / clearance)
    })
}

/// The branch of `kind` with the smallest `distance` at `omega`, over every pair of
/// consecutive points that spans `omega`; `distance` is given the linear interpolation
/// in ω of a measure of the two points.
fn nearest<'a>(
    branches: impl IntoIterator<Item = &'a super::BranchData>,
    kind: super::SolutionKind,
    omega: f64,
    distance: impl Fn(&dyn Fn(fn(&super::PointData) -> Option<f64>) -> Option<f64>) -> Option<f64>,
) -> Option<(&'a str, f64)> {
    let distance = &distance;
    branches
        .into_iter()
        .filter(|b| b.kind == kind)
        .flat_map(|b| {
            b.points.windows(2).filter_map(move |w| {
                let (a, c) = (&w[0], &w[1]);
                let (lo, hi) = (a.omega.min(c.omega), a.omega.max(c.omega));
                if omega < lo || omega > hi || hi == lo {
                    return None;
                }
                let s = (omega - a.omega) / (c.omega - a.omega);
                let at =
                    |m: fn(&super::PointData) -> Option<f64>| Some(m(a)? + s * (m(c)? - m(a)?));
                Some((b.label.as_str(), distance(&at)?))
            })
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// How close (see [`nearest_branch`]) an orbit must be to a branch to lie on it: 1e-3,
/// well above the error of linear interpolation between continuation points (measured:
/// ≤ 2e-4 on the stable oscillatory whirl at ds ≤ 0.1) and well below the distance
/// between distinct branches at one ω (≥ 0.1 in max r between the chain from P1 and
/// the oscillatory whirl).
pub const ON_BRANCH: f64 = 1e-3;

/// How far the converged period may lie from the simulated one [s]: the simulated period
/// is off by the distance still to go to the attractor (≤ 1e-4 in the section).
pub const PERIOD_AGREEMENT: f64 = 1e-3;

/// How closely a simulated motion must repeat on the section (scaled units) to count as
/// settled: far looser than the integration (1e-10), far tighter than the distance between
/// distinct orbits; Newton then converges the rest.
pub const SETTLED: f64 = 1e-4;

/// How far past a loss of stability (in ω) the motion is simulated for a seed: beyond
/// the finite-stiffness layer of a wall contact (1e-3) and the slow passage next to the
/// point, within the ω range of the branch the motion jumps to.
pub const JUMP: f64 = 0.02;

/// How long a motion is simulated past a loss of stability before its attractor is read
/// [s]: the oscillatory whirl at ω = 2.38–2.4 contracts by e per ~58 s (its leading
/// multiplier ≈ 0.97), so 800 s bring a jump from P3 to within 1e-5 of it.
pub const JUMP_SETTLE: f64 = 800.0;

/// The branch seeds through the attractors that the jumps from `starts` land on (each a
/// stationary state and the ω past a loss of stability, see `fig9`'s jump starts): each
/// start simulated for [`JUMP_SETTLE`], and the periodic attractor it settles on, unless
/// it lies on one of the `known` branches already, a seed of kind [`ATTRACTOR`] followed
/// both ways.
/// Starts that settle on no periodic motion (an equilibrium, a motion at the centre, or
/// one still drifting) seed nothing. The simulations run in parallel.
pub fn attractor_seeds(
    params: &Params,
    s: &super::periodic_branches::PeriodicSettings,
    starts: &[(f64, SVector<f64, 6>)],
    known: &[&super::BranchData],
    watch: &super::Watch,
) -> Vec<(String, EngineSeed<Kind>)> {
    use rayon::prelude::*;
    let cont = super::fig9::window(s);
    starts
        .par_iter()
        .filter(|&&(omega, _)| (s.omega_min..=s.omega_max).contains(&omega))
        .filter_map(|&(omega, z0)| {
            if watch.is_cancelled() {
                return None;
            }
            let found = find_attractor(
                params,
                omega,
                z0,
                JUMP_SETTLE,
                60.0,
                &s.integration,
                SETTLED,
            )
            .ok()?;
            let seeded = converge(params, found, s.integration, &cont, PERIOD_AGREEMENT).ok()?;
            let m = seeded.problem.measures(&seeded.point.u, omega)?;
            let on_one = nearest_branch(
                known.iter().copied(),
                omega,
                m.period,
                m.r_max,
                params.clearance(),
            )
            .is_some_and(|(_, d)| d < ON_BRANCH);
            (!on_one).then(|| {
                let name = format!("the attractor a jump to omega = {omega} lands on");
                (name, attractor_seed(&seeded.point))
            })
        })
        .collect()
}

/// The engine's seed of a converged attractor: kind [`ATTRACTOR`], followed both ways in ω.
pub fn attractor_seed(point: &Point) -> EngineSeed<Kind> {
    let n = point.u.len();
    let mut tangent = DVector::zeros(n + 1);
    tangent[n] = 1.0;
    EngineSeed {
        kind: ATTRACTOR,
        start: Start {
            u: point.u.clone(),
            lambda: point.lambda,
            tangent,
        },
        both_ways: true,
        notes: vec![],
    }
}

/// Why a seed was not added to a figure.
#[derive(Debug, thiserror::Error)]
pub enum ContinueError {
    #[error(transparent)]
    Seed(#[from] SeedError),
    #[error("the attractor lies on branch {0} of the diagram already ({1:.1e} from it)")]
    Known(String, f64),
}

/// The branch through the periodic attractor that the full model settles onto at `omega`
/// from `z0` (stationary coordinates) after `t_settle`, added to `fig` (see
/// [`super::fig9::add_attractor_branch`]) unless the attractor lies on one of its branches
/// already: what `stickwhirl continue` and the notebook's `c` do.
pub fn continue_into(
    params: &Params,
    s: &super::periodic_branches::PeriodicSettings,
    fig: &mut super::Figure,
    omega: f64,
    z0: SVector<f64, 6>,
    t_settle: f64,
    watch: &super::Watch,
) -> Result<Seed, ContinueError> {
    let found = find_attractor(params, omega, z0, t_settle, 60.0, &s.integration, SETTLED)?;
    let seeded = converge(
        params,
        found,
        s.integration,
        &s.continuation,
        PERIOD_AGREEMENT,
    )?;
    if let Some(m) = seeded.problem.measures(&seeded.point.u, omega)
        && let Some((label, d)) =
            nearest_branch(&fig.branches, omega, m.period, m.r_max, params.clearance())
        && d < ON_BRANCH
    {
        return Err(ContinueError::Known(label.to_string(), d));
    }
    super::fig9::add_attractor_branch(params, s, &seeded.point, fig, watch);
    super::segments::name_segments(fig);
    Ok(seeded.seed)
}
