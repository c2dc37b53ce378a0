//! The event-driven driver: adaptive Dormand–Prince steps within a mode, location of the
//! switching surfaces on the dense output refined on the Runge–Kutta solution itself,
//! transitions between modes with their saltation matrices, and the fundamental matrix
//! Φ(t, t0) carried across all of it, with the parameter sensitivities ∂z/∂p on request.
//!
//! The loop reads top to bottom: take a step; reject it if its error is too large; ask the
//! event locator ([`super::locate`]) for the first surface of the mode that the step
//! crossed; if one was crossed, shorten the step to the crossing, switch the mode and apply
//! the saltation matrix; otherwise accept.
//! An [`Observer`] sees each accepted piece of trajectory (with its dense output) and each
//! event, and may cancel the run; the driver itself stores nothing, so a long run with a
//! no-op observer does not allocate.

use super::filippov::Filippov;
use super::locate::{Located, Watch};
use super::mode::{Boundary, EventKind, Mode, Surface, event_kinds};
use super::rk::{DenseStages, Dp5, Interpolant, Tangent};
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
    /// Newton step. The default.
    #[default]
    Sensitivity,
    /// Central differences of two more shots without variational equations (step
    /// 1e-6·max(|ω|, 1)), run in parallel: the former path, kept to test the exact
    /// column against.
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
            omega_column: OmegaColumn::Sensitivity,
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
    /// The state's dense output of the step, computed once for all evaluations.
    dense: Interpolant<N>,
}

impl<const N: usize> StepView<'_, N> {
    /// The state at t ∈ [t0, t1] from the dense output (order 4).
    pub fn at(&self, t: f64) -> SVector<f64, N> {
        let h = self.t1 - self.t0;
        if h == 0.0 {
            return *self.z1;
        }
        self.dense.at((t - self.t0) / h)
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

        if let Some(event) = watch.locate(sys, mode, &mut rk, (&z, &z1), var.then_some(&tan), h) {
            let Located {
                surface,
                theta,
                z: ze,
                tan: tane,
                back,
            } = event;
            // A surface reached without time advancing (θh below the rounding of t) is a
            // return at once: the modes on either side hand the state back and forth (a
            // rolling contact at its friction limit that it only touches), and each round
            // would count as a step until `max_steps`, seconds later. (`back`, a return at
            // once to the surface just left, θ = 0, is one such.)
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
                    dense: rk.interpolant(&z, &ze, te - t),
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
            // With the view's own step, t1 − t0 (the rounding of t + h may differ from h).
            dense: rk.interpolant(&z, &z1, (t + h) - t),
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
