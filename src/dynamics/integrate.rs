//! The event-driven driver: adaptive Dormand–Prince steps within a mode, location of the
//! switching surfaces on the dense output refined on the Runge–Kutta solution itself,
//! transitions between modes with their saltation matrices, and the fundamental matrix
//! Φ(t, t0) carried across all of it, with the parameter sensitivities ∂z/∂p on request.
//!
//! The loop reads top to bottom: take a step; reject it if its error is too large; look for
//! the first surface of the mode that the step crossed; if one was crossed, shorten the
//! step to the crossing, switch the mode and apply the saltation matrix; otherwise accept.
//! An [`Observer`] sees each accepted piece of trajectory (with its dense output) and each
//! event, and may cancel the run; the driver itself stores nothing, so a long run with a
//! no-op observer does not allocate.

use super::filippov::Filippov;
use super::locate::{bracket_root, refine};
use super::mode::{Boundary, EventKind, Mode, Surface, event_kinds};
use super::rk::{DenseStages, Dp5, Tangent};
use super::saltation::{SaltationError, saltation_matrix, sensitivity_jump};
use super::sensitivity::{
    Columns, MAX_PARAMS, ParamSet, Sensitivity, surface_parameter_derivative,
};
use crate::model::Form;
use nalgebra::{SMatrix, SVector};

/// Integration settings.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Options {
    /// Relative tolerance of the local error.
    pub rtol: f64,
    /// Absolute tolerance of the local error.
    pub atol: f64,
    /// Largest step; bounds how much of a surface a single step can skip over.
    pub h_max: f64,
    /// Carry the fundamental matrix (variational equations and saltation matrices).
    pub variational: bool,
    /// Stop with an error after this many accepted steps.
    pub max_steps: u64,
    /// How shooting (`continuation::periodic`) gets the ω column of its Jacobian; the
    /// integrator itself does not read it. Left out of YAML while it is the default.
    #[serde(default, skip_serializing_if = "OmegaColumn::is_default")]
    pub omega_column: OmegaColumn,
}

/// Where the ω column ∂φ_T(z0)/∂ω of a shooting Jacobian comes from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OmegaColumn {
    /// The sensitivity ∂z/∂ω carried through the shot itself: exact, one shot per
    /// Newton step.
    Sensitivity,
    /// Central differences of two more shots without variational equations (step
    /// 1e-6·max(|ω|, 1)), run in parallel. Still the default: the exact column saves only
    /// 13–16 % of P6's instructions (the two shots it saves carry no variational
    /// equations), and with it P2's rolling onset is located by bisection instead of
    /// extrapolation, which one check of tests/diagrams.rs records (see CHANGELOG.md).
    #[default]
    CentralDifferences,
}

impl OmegaColumn {
    fn is_default(&self) -> bool {
        *self == OmegaColumn::default()
    }
}

impl Default for Options {
    fn default() -> Self {
        Options {
            rtol: 1e-10,
            atol: 1e-12,
            h_max: 0.25,
            variational: true,
            max_steps: 50_000_000,
            omega_column: OmegaColumn::CentralDifferences,
        }
    }
}

impl Options {
    fn validate(&self) -> Result<(), IntegrationError> {
        let bad = |what: &str, v: f64| {
            IntegrationError::BadOptions(format!("{what} = {v} must be a finite number > 0"))
        };
        for (what, v) in [
            ("rtol", self.rtol),
            ("atol", self.atol),
            ("h_max", self.h_max),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(what, v));
            }
        }
        if self.rtol < 1e-15 {
            return Err(IntegrationError::BadOptions(format!(
                "rtol = {} is below what f64 can resolve (1e-15)",
                self.rtol
            )));
        }
        Ok(())
    }
}

/// Why an integration stopped early.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum IntegrationError {
    #[error("invalid integration option: {0}")]
    BadOptions(String),
    #[error("initial state is not finite: {0}")]
    BadInitial(String),
    #[error("step size too small (h = {h:e}) at t = {t}, in mode {mode}")]
    StepTooSmall { t: f64, h: f64, mode: String },
    #[error("the state became non-finite at t = {t}, in mode {mode}")]
    NonFinite { t: f64, mode: String },
    #[error("left the domain of the coordinates at t = {t}: {reason}")]
    Domain { t: f64, reason: &'static str },
    #[error("more than {steps} steps before t = {t}")]
    MaxSteps { t: f64, steps: u64 },
    #[error("{count} events at t = {t} without time advancing (Zeno behaviour)")]
    Zeno { t: f64, count: usize },
    #[error("at t = {t}: {source}")]
    Saltation { t: f64, source: SaltationError },
    #[error("cancelled at t = {t}")]
    Cancelled { t: f64 },
}

/// One logged event: a contact changing its state at a switching boundary.
#[derive(Clone, Debug)]
pub struct Event<const N: usize> {
    pub t: f64,
    pub kind: EventKind,
    /// The boundary whose surface was reached.
    pub boundary: Boundary,
    /// The state at the event (after projection onto a sliding surface).
    pub z: SVector<f64, N>,
    pub before: Mode,
    pub after: Mode,
    /// The saltation matrix applied to Φ at this event.
    pub saltation: SMatrix<f64, N, N>,
}

/// One accepted piece of trajectory, with its dense output.
pub struct StepView<'a, const N: usize> {
    pub t0: f64,
    pub t1: f64,
    pub z0: &'a SVector<f64, N>,
    pub z1: &'a SVector<f64, N>,
    pub mode: Mode,
    /// ∂z/∂p at t0 and at t1 (before the jump of an event that ends the step), one column
    /// per parameter of [`StepView::params`].
    sens: (&'a [SVector<f64, N>], &'a [SVector<f64, N>]),
    stages: DenseStages<'a, N>,
}

impl<const N: usize> StepView<'_, N> {
    /// The state at t ∈ [t0, t1] from the dense output (order 4).
    pub fn at(&self, t: f64) -> SVector<f64, N> {
        let h = self.t1 - self.t0;
        if h == 0.0 {
            return *self.z1;
        }
        self.stages.state((self.z0, self.z1), h, (t - self.t0) / h)
    }

    /// The parameters whose sensitivities the run carries.
    pub fn params(&self) -> &ParamSet {
        self.stages.params()
    }

    /// ∂z/∂p at t ∈ [t0, t1] from the dense output, one column per parameter of
    /// [`StepView::params`].
    pub fn sensitivity_at(&self, t: f64) -> Columns<N> {
        let h = self.t1 - self.t0;
        let (s0, s1) = self.sens;
        if h == 0.0 {
            return padded(s1);
        }
        self.stages.sensitivity(s0, s1, h, (t - self.t0) / h)
    }
}

/// Sees the run as it goes; every method has a no-op default.
pub trait Observer<const N: usize> {
    fn on_step(&mut self, _step: &StepView<'_, N>) {}
    fn on_event(&mut self, _event: &Event<N>) {}
    /// Polled once per step: `true` stops the run with [`IntegrationError::Cancelled`].
    fn cancelled(&self) -> bool {
        false
    }
}

/// An observer that does nothing.
pub struct NoObserver;
impl<const N: usize> Observer<N> for NoObserver {}

/// Counters of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Stats {
    pub steps: u64,
    pub rejected: u64,
    pub events: u64,
    /// Evaluations of the vector field (each with its Jacobian when Φ is carried).
    pub rhs_evals: u64,
}

/// Where a run ended.
#[derive(Clone, Debug)]
pub struct Outcome<const N: usize> {
    pub t: f64,
    pub z: SVector<f64, N>,
    /// Φ(t, t0), saltation matrices included (identity when not carried).
    pub phi: SMatrix<f64, N, N>,
    /// ∂z(t)/∂p for the parameters asked for (none by default).
    pub sensitivity: Sensitivity<N>,
    pub mode: Mode,
    pub stats: Stats,
}

/// Per-surface bookkeeping: the value at the step start, and whether the surface has been
/// seen strictly inside the mode (a surface just crossed starts at ≈0 and is not armed
/// until the trajectory has moved off it, so it is not found again at once).
///
/// An unarmed surface that the trajectory leaves (`rate` = dh/dt > 0 at the start) is
/// still watched in the step that leaves it, through (h(θ) − h(0))/θ, which divides out
/// the root at θ = 0: a short excursion that returns within that one step — a
/// backward slip of 10⁻⁵ rad/s lasting 0.02 s right after a crossing near the edge of the
/// stick region — would otherwise go unseen, and the integration would go on in a mode
/// whose friction has the wrong sign.
#[derive(Clone, Copy, Debug)]
struct Watch {
    surfaces: [Option<Surface>; 6],
    start: [f64; 6],
    armed: [bool; 6],
    rate: [f64; 6],
}

impl Watch {
    fn new<F: Form<N>, const N: usize>(
        sys: &Filippov<F, N>,
        mode: Mode,
        z: &SVector<f64, N>,
    ) -> Watch {
        let mut w = Watch {
            surfaces: [None; 6],
            start: [0.0; 6],
            armed: [false; 6],
            rate: [0.0; 6],
        };
        for (i, &s) in sys.surfaces(mode).as_slice().iter().enumerate() {
            w.surfaces[i] = Some(s);
            w.start[i] = sys.surface_value(mode, s, z);
            w.armed[i] = w.start[i] > 0.0;
            if !w.armed[i] {
                let rate = sys.surface_gradient(mode, s, z).dot(&sys.field(mode, z));
                if rate > 0.0 {
                    w.rate[i] = rate;
                }
            }
        }
        w
    }

    fn advance<F: Form<N>, const N: usize>(
        &mut self,
        sys: &Filippov<F, N>,
        mode: Mode,
        z: &SVector<f64, N>,
    ) {
        for i in 0..6 {
            if let Some(s) = self.surfaces[i] {
                self.start[i] = sys.surface_value(mode, s, z);
                self.armed[i] |= self.start[i] > 0.0;
                self.rate[i] = 0.0;
            }
        }
    }
}

/// Columns of ∂z/∂p padded with zeros to [`MAX_PARAMS`].
fn padded<const N: usize>(columns: &[SVector<f64, N>]) -> Columns<N> {
    let mut out = [SVector::zeros(); MAX_PARAMS];
    out[..columns.len()].copy_from_slice(columns);
    out
}

/// Integrate from (t0, z0) to t_end. Returns the end point with Φ(t_end, t0).
pub fn integrate<F: Form<N>, O: Observer<N>, const N: usize>(
    sys: &Filippov<F, N>,
    t0: f64,
    z0: SVector<f64, N>,
    t_end: f64,
    opts: &Options,
    obs: &mut O,
) -> Result<Outcome<N>, IntegrationError> {
    drive::<F, O, N, 0>(sys, (t0, z0, t_end), opts, &ParamSet::EMPTY, obs)
}

/// [`integrate`], also carrying ∂z/∂p for each parameter of `params` (from ∂z(t0)/∂p = 0;
/// the tangent, Φ included, is then carried whatever `opts.variational` says).
///
/// The tangent's storage is sized at compile time: no column for none, one for one (the
/// ω column of shooting), [`MAX_PARAMS`] otherwise, so that a plain Φ run and the one-column
/// shot carry and copy no unused columns.
pub fn integrate_with_sensitivity<F: Form<N>, O: Observer<N>, const N: usize>(
    sys: &Filippov<F, N>,
    t0: f64,
    z0: SVector<f64, N>,
    t_end: f64,
    opts: &Options,
    params: &ParamSet,
    obs: &mut O,
) -> Result<Outcome<N>, IntegrationError> {
    let span = (t0, z0, t_end);
    match params.len() {
        0 => drive::<F, O, N, 0>(sys, span, opts, params, obs),
        1 => drive::<F, O, N, 1>(sys, span, opts, params, obs),
        _ => drive::<F, O, N, MAX_PARAMS>(sys, span, opts, params, obs),
    }
}

/// The driver loop from (t0, z0) to t_end, with room for `K` ≥ `params.len()`
/// sensitivity columns.
fn drive<F: Form<N>, O: Observer<N>, const N: usize, const K: usize>(
    sys: &Filippov<F, N>,
    (t0, z0, t_end): (f64, SVector<f64, N>, f64),
    opts: &Options,
    params: &ParamSet,
    obs: &mut O,
) -> Result<Outcome<N>, IntegrationError> {
    opts.validate()?;
    if !z0.iter().all(|v| v.is_finite()) || !t0.is_finite() || !t_end.is_finite() {
        return Err(IntegrationError::BadInitial(format!(
            "t0 = {t0}, t_end = {t_end}, z0 = {:?}",
            z0.as_slice()
        )));
    }
    let var = opts.variational || !params.is_empty();
    let m = params.len();
    let mut run = Run {
        sys,
        obs,
        stats: Stats::default(),
        var,
        params: *params,
    };
    let mut z = z0;
    let mut mode = sys.initial_mode(&z);
    sys.project_initial(mode, &mut z);
    sys.form
        .check_domain(&z)
        .map_err(|reason| IntegrationError::Domain { t: t0, reason })?;
    let mut tan = Tangent::<N, K>::start();
    mode = run.switch_modes(mode, None, t0, &mut z, &mut tan)?;
    let mut rk = Dp5::<N, K>::with_params(*params);
    let mut watch = Watch::new(sys, mode, &z);
    let mut t = t0;
    let mut h = initial_step(sys, mode, &z, t_end - t0, opts);
    let mut last_rejected = false;
    // Returns to a surface at once (see below) since time last advanced.
    let mut returns = 0;

    while t < t_end {
        if run.obs.cancelled() {
            return Err(IntegrationError::Cancelled { t });
        }
        if run.stats.steps >= opts.max_steps {
            return Err(IntegrationError::MaxSteps {
                t,
                steps: run.stats.steps,
            });
        }
        let last = t + h >= t_end - 1e-14 * t_end.abs().max(1.0);
        if last {
            h = t_end - t;
        }
        rk.prepare(sys, mode, &z, var.then_some(&tan));
        let (z1, tan1) = rk.step(sys, mode, &z, var.then_some(&tan), h);
        let err = rk.error_norm(
            h,
            (&z, &z1),
            var.then_some((&tan, &tan1)),
            opts.rtol,
            opts.atol,
        );

        if err.is_nan() || err > 1.0 {
            run.stats.rejected += 1;
            let shrink = if err.is_finite() {
                (0.9 * err.powf(-0.2)).max(0.2)
            } else {
                0.25
            };
            h *= shrink;
            last_rejected = true;
            if h < 1e-14 * t.abs().max(1.0) {
                return Err(if err.is_finite() {
                    IntegrationError::StepTooSmall {
                        t,
                        h,
                        mode: mode.describe(),
                    }
                } else {
                    IntegrationError::NonFinite {
                        t,
                        mode: mode.describe(),
                    }
                });
            }
            continue;
        }

        if let Some((i, theta)) = first_crossing(sys, mode, &watch, &rk, (&z, &z1), h) {
            let surface = watch.surfaces[i].expect("watched surface");
            let (theta, ze, tane) = refine(
                sys,
                mode,
                surface,
                &mut rk,
                (&z, &z1),
                var.then_some(&tan),
                h,
                theta,
            );
            // `back`: the root found is the start itself, so the excursion that the surface
            // was left for is too shallow to resolve (its depth, ∝ its initial rate², is below the
            // rounding of the surface value), so it is over at once — the state returns to
            // the surface now and goes on in another mode.
            let back = theta == 0.0 && !watch.armed[i];
            // An armed surface reached without time advancing (θh below the rounding of t)
            // is a return at once as well: the modes on either side hand the state back
            // and forth (a rolling contact at its friction limit that it only touches),
            // and each round would count as a step until `max_steps`, seconds later.
            // (`back` is one such: θ = 0.)
            let stalled = t + theta * h == t;
            returns = if stalled { returns + 1 } else { 0 };
            if returns > 8 {
                return Err(IntegrationError::Zeno { t, count: returns });
            }
            if !back {
                let te = t + theta * h;
                run.stats.steps += 1;
                run.obs.on_step(&StepView {
                    t0: t,
                    t1: te,
                    z0: &z,
                    z1: &ze,
                    mode,
                    sens: (&tan.sens[..m], &tane.sens[..m]),
                    stages: rk.stages(),
                });
                t = te;
                z = ze;
                tan = tane;
            }
            let reached = Reached { surface, back };
            mode = run.switch_modes(mode, Some(reached), t, &mut z, &mut tan)?;
            watch = Watch::new(sys, mode, &z);
            rk.fsal = false;
            sys.form
                .check_domain(&z)
                .map_err(|reason| IntegrationError::Domain { t, reason })?;
            continue;
        }

        run.stats.steps += 1;
        run.obs.on_step(&StepView {
            t0: t,
            t1: t + h,
            z0: &z,
            z1: &z1,
            mode,
            sens: (&tan.sens[..m], &tan1.sens[..m]),
            stages: rk.stages(),
        });
        t = if last { t_end } else { t + h };
        z = z1;
        tan = tan1;
        rk.accept();
        watch.advance(sys, mode, &z);
        sys.form
            .check_domain(&z)
            .map_err(|reason| IntegrationError::Domain { t, reason })?;
        let grow = (0.9 * err.max(1e-10).powf(-0.2)).clamp(0.2, 5.0);
        h = (h * if last_rejected { grow.min(1.0) } else { grow }).min(opts.h_max);
        last_rejected = false;
        returns = 0;
    }
    let mut stats = run.stats;
    stats.rhs_evals += rk.evals;
    Ok(Outcome {
        t,
        z,
        phi: tan.phi,
        sensitivity: Sensitivity {
            params: *params,
            columns: padded(&tan.sens[..m]),
        },
        mode,
        stats,
    })
}

/// A first step of about 1 % of the scale over which the solution changes (Hairer's
/// starting heuristic without its second-derivative refinement).
fn initial_step<F: Form<N>, const N: usize>(
    sys: &Filippov<F, N>,
    mode: Mode,
    z: &SVector<f64, N>,
    span: f64,
    opts: &Options,
) -> f64 {
    let f = sys.field(mode, z);
    let sc = |i: usize| opts.atol + opts.rtol * z[i].abs();
    let d0 = (0..N).map(|i| (z[i] / sc(i)).powi(2)).sum::<f64>().sqrt();
    let d1 = (0..N).map(|i| (f[i] / sc(i)).powi(2)).sum::<f64>().sqrt();
    let h = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    h.min(opts.h_max).min(span.abs()).max(1e-12)
}

/// The earliest surface crossed within the step, as (index, θ of the bracketing interval's
/// root on the dense output). Interior points θ = 1/3, 2/3 catch a surface that is
/// crossed and re-crossed within one step; [`hidden_dip`] one touched between them.
fn first_crossing<F: Form<N>, const N: usize, const K: usize>(
    sys: &Filippov<F, N>,
    mode: Mode,
    watch: &Watch,
    rk: &Dp5<N, K>,
    (z0, z1): (&SVector<f64, N>, &SVector<f64, N>),
    h: f64,
) -> Option<(usize, f64)> {
    const NODES: [f64; 3] = [1.0 / 3.0, 2.0 / 3.0, 1.0];
    let mut best: Option<(usize, f64)> = None;
    for i in 0..6 {
        let Some(s) = watch.surfaces[i] else {
            continue;
        };
        // Leaving an unarmed surface: watch (h(θ) − h(0))/θ, whose value at θ = 0 is
        // h·dh/dt (h(0) is zero to rounding: the state was put on the surface).
        let leaving = !watch.armed[i] && watch.rate[i] > 0.0;
        if !watch.armed[i] && !leaving {
            continue;
        }
        let value = |theta: f64| {
            let z = if theta == 1.0 {
                *z1
            } else {
                rk.dense(z0, z1, h, theta)
            };
            let v = sys.surface_value(mode, s, &z);
            if leaving {
                (v - watch.start[i]) / theta
            } else {
                v
            }
        };
        let start = if leaving {
            h * watch.rate[i]
        } else {
            watch.start[i]
        };
        let mut samples = [(0.0, start); 4];
        let (mut crossed, mut sampled) = (None, 0);
        let (mut a, mut va) = samples[0];
        for (j, &b) in NODES.iter().enumerate() {
            if best.is_some_and(|(_, tb)| tb <= a) {
                break;
            }
            sampled += 1;
            let vb = value(b);
            samples[j + 1] = (b, vb);
            if va > 0.0 && vb <= 0.0 {
                crossed = Some(bracket_root(&value, (a, va), (b, vb)));
                break;
            }
            (a, va) = (b, vb);
        }
        if crossed.is_none() && sampled == NODES.len() && samples[0].1 > 0.0 {
            crossed = hidden_dip(&value, &samples);
        }
        if let Some(root) = crossed
            && best.is_none_or(|(_, tb)| root < tb)
        {
            best = Some((i, root));
        }
    }
    best
}

/// A surface touched between the samples: the trajectory dips below it and comes back
/// within a third of a step (a grazing contact, where the penetration lasts a time of order
/// √depth). Where the smallest sample is not the step's end and is small against the
/// variation around it, the minimum of the surface value on the dense output is found by
/// golden-section search; if it is ≤ 0, the root before it is returned.
///
/// Missing such a dip is not a small error: the orbit then has no contact at all, and a
/// periodic branch that grazes the wall would never see its event structure change.
fn hidden_dip(value: &impl Fn(f64) -> f64, samples: &[(f64, f64); 4]) -> Option<f64> {
    let j = (0..3).min_by(|&a, &b| samples[a].1.total_cmp(&samples[b].1))?;
    if samples[3].1 <= samples[j].1 {
        return None; // still falling at the end of the step: the next step sees it
    }
    let (lo, hi) = (samples[j.saturating_sub(1)], samples[j + 1]);
    let spread = lo.1.max(hi.1) - samples[j].1;
    if samples[j].1 > spread {
        return None; // far from the surface for this step's curvature
    }
    if j == 0 && value(samples[1].0 / 64.0) >= samples[0].1 {
        return None; // moving away from the surface from the start (e.g. just after an event on it)
    }
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (lo.0, hi.0);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut vc, mut vd) = (value(c), value(d));
    for _ in 0..60 {
        if vc.min(vd) <= 0.0 || b - a < 1e-13 {
            break;
        }
        if vc < vd {
            (b, d, vd) = (d, c, vc);
            c = b - g * (b - a);
            vc = value(c);
        } else {
            (a, c, vc) = (c, d, vd);
            d = a + g * (b - a);
            vd = value(d);
        }
    }
    let (tm, vm) = if vc <= vd { (c, vc) } else { (d, vd) };
    (vm <= 0.0).then(|| bracket_root(value, lo, (tm, vm)))
}

/// A surface reached by the trajectory; `back` if it is returned to at once (see
/// `Filippov::transition_back`).
#[derive(Clone, Copy, Debug)]
struct Reached {
    surface: Surface,
    back: bool,
}

/// What a run holds besides its state: the system, the observer, the counters, and what
/// the tangent carries.
struct Run<'a, F, O, const N: usize> {
    sys: &'a Filippov<F, N>,
    obs: &'a mut O,
    stats: Stats,
    /// Whether the tangent (Φ and the sensitivities) is carried.
    var: bool,
    params: ParamSet,
}

impl<F: Form<N>, O: Observer<N>, const N: usize> Run<'_, F, O, N> {
    /// Apply the transition at a reached surface (or, with `first` = None, only the ones
    /// the mode already calls for), and any further transitions that follow at the same
    /// instant: a surface of the new mode that the trajectory is on and leaving (see
    /// [`leaving`]). The tangent jumps at each: Φ by the saltation matrix, ∂z/∂p by it and
    /// by the surface's own dependence on p ([`sensitivity_jump`]).
    fn switch_modes<const K: usize>(
        &mut self,
        mut mode: Mode,
        first: Option<Reached>,
        t: f64,
        z: &mut SVector<f64, N>,
        tan: &mut Tangent<N, K>,
    ) -> Result<Mode, IntegrationError> {
        const MAX_AT_ONCE: usize = 8;
        let sys = self.sys;
        let mut back = first.is_some_and(|r| r.back);
        let mut pending = first.map(|r| r.surface).or_else(|| leaving(sys, mode, z));
        for _ in 0..MAX_AT_ONCE {
            let Some(surface) = pending else {
                return Ok(mode);
            };
            let next = if std::mem::take(&mut back) {
                sys.transition_back(mode, surface, z)
            } else {
                sys.transition(mode, surface, z)
            };
            let f_minus = sys.field(mode, z);
            let normal = sys.surface_gradient(mode, surface, z);
            let mut dh_dp = [0.0; K];
            for (d, &p) in dh_dp.iter_mut().zip(self.params.as_slice()) {
                *d = surface_parameter_derivative(sys, mode, surface, z, p);
            }
            sys.project(mode, next, z);
            let f_plus = sys.field(next, z);
            self.stats.rhs_evals += 2;
            let salt = |source| IntegrationError::Saltation { t, source };
            let s = saltation_matrix(&f_minus, &f_plus, &normal).map_err(salt)?;
            if self.var {
                tan.phi = s * tan.phi;
                for (c, &d) in tan.sens.iter_mut().zip(&dh_dp).take(self.params.len()) {
                    *c = s * *c + sensitivity_jump(&f_minus, &f_plus, &normal, d).map_err(salt)?;
                }
            }
            for kind in event_kinds(&mode, &next) {
                self.stats.events += 1;
                self.obs.on_event(&Event {
                    t,
                    kind,
                    boundary: surface.boundary(),
                    z: *z,
                    before: mode,
                    after: next,
                    saltation: s,
                });
            }
            mode = next;
            pending = leaving(sys, mode, z);
        }
        Err(IntegrationError::Zeno {
            t,
            count: MAX_AT_ONCE,
        })
    }
}

/// A surface of `mode` that the state is on or past (h ≤ 0) and moving out through
/// (dh/dt < 0): the mode is not consistent there and must switch at once.
///
/// A surface just crossed also sits at h ≈ 0, but the trajectory moves into the mode. At a
/// sliding exit the new slip surface is left tangentially (dh/dt = 0 exactly, its sign then
/// rounding noise), so dh/dt must be clearly negative: below −1e-9 |∇h| |f|, far above
/// rounding (1e-16 relative) and far below any genuine exit rate.
fn leaving<F: Form<N>, const N: usize>(
    sys: &Filippov<F, N>,
    mode: Mode,
    z: &SVector<f64, N>,
) -> Option<Surface> {
    sys.surfaces(mode).as_slice().iter().copied().find(|&s| {
        if sys.surface_value(mode, s, z) > 0.0 {
            return false;
        }
        let (n, f) = (sys.surface_gradient(mode, s, z), sys.field(mode, z));
        n.dot(&f) < -1e-9 * n.norm() * f.norm()
    })
}

#[cfg(test)]
mod hidden_dip_tests {
    use super::hidden_dip;

    fn samples(v: impl Fn(f64) -> f64) -> [(f64, f64); 4] {
        [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0].map(|t| (t, v(t)))
    }

    #[test]
    fn a_shallow_dip_between_the_samples_is_found_at_its_first_root() {
        // (θ − 1/2)² − 1e-6: positive at every sample, below zero on 1/2 ± 1e-3.
        let v = |t: f64| (t - 0.5) * (t - 0.5) - 1e-6;
        let root = hidden_dip(&v, &samples(v)).expect("the dip");
        assert!((root - (0.5 - 1e-3)).abs() < 1e-12, "{root}");
    }

    #[test]
    fn a_dip_right_after_the_start_is_found() {
        let v = |t: f64| (t - 0.1) * (t - 0.1) - 1e-4;
        let root = hidden_dip(&v, &samples(v)).expect("the dip");
        assert!((root - 0.09).abs() < 1e-12, "{root}");
    }

    #[test]
    fn no_dip_when_the_minimum_stays_positive_or_the_start_is_left() {
        let above = |t: f64| (t - 0.5) * (t - 0.5) + 1e-6;
        assert_eq!(hidden_dip(&above, &samples(above)), None);
        // Just after an event on the surface: the value starts at rounding level and grows.
        let leaving = |t: f64| 1e-16 + t * t;
        assert_eq!(hidden_dip(&leaving, &samples(leaving)), None);
        // Still falling at the end of the step: the next step's business.
        let falling = |t: f64| 1.0 - t;
        assert_eq!(hidden_dip(&falling, &samples(falling)), None);
    }
}
