//! Periodic solutions by single shooting through the event-driven Filippov integrator.
//!
//! Unknowns u = (z0, T); residual F = (φ_T(z0) − z0, z0\[k\] − c): the orbit closes, and it
//! starts on the fixed section z\[k\] = c (the phase condition). The Jacobian is
//! [[Φ(T) − I, f(φ_T(z0)), ∂φ_T/∂ω], [e_kᵀ, 0, 0]], with the monodromy matrix Φ(T)
//! carried through every event by saltation matrices — which is why the multipliers of an
//! orbit with a stick phase include an exact 0, and why a Newton step across events is
//! exact to first order. The period column f(φ_T(z0)) is exact too.
//!
//! The ω column is, with [`OmegaColumn::Sensitivity`], the sensitivity ∂z/∂ω that
//! the shot carries beside Φ (forward sensitivity equations between events, and the jump
//! at each event from the event time's dependence on ω): the Jacobian is then exact and a
//! Newton step costs one shot; it is the default. [`OmegaColumn::CentralDifferences`] is
//! the former path, kept as an option to test the exact column against:
//! central differences of the flow with a step of 1e-6, two more shots without
//! variational equations, whose error (integration noise ≈ rtol/1e-6 ≈ 1e-5 relative)
//! slows the corrector from quadratic to fast linear convergence; those two shots run in
//! parallel with the first (rayon).
//!
//! Each solve integrates once and caches the result, since residual, Jacobian, spectrum
//! and signature all ask for the same shot; the last [`CACHED`] shots are kept, since the
//! continuation comes back to recent points (the previous point's test functions, the
//! members of a Newton cycle, see `palc::correct`).
//!
//! A shot that cannot be made — the integrator stops early ([`IntegrationError`]: too many
//! steps, a step too small, Zeno, …) or the period unknown is ≤ 0 — makes the residual
//! and the Jacobian a [`ProblemError`] that names the reason; a central-difference ω
//! column whose shots fail makes the Jacobian alone one. No NaN stands in for a failure.

use super::palc::Point;
use super::problem::{Problem, ProblemError, Spectrum, SpectrumKind, finite};
use super::spectrum::{SpectrumError, eigenvalues, unstable_multipliers};
use crate::dynamics::locate::golden_min;
use crate::dynamics::{
    Event, EventKind, Filippov, Friction, IntegrationError, Observer, OmegaColumn, Options,
    ParamSet, StepView, Wall, integrate_with_sensitivity,
};
use crate::model::{Form, Param};
use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use std::cell::{Cell, RefCell};

/// Measures of one orbit, for the diagrams.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measures {
    pub period: f64,
    pub w_min: f64,
    pub r_max: f64,
    /// The orbit's size: max over the period of |z(t) − z(0)|∞. It tends to zero where
    /// the orbit shrinks onto an equilibrium (a Hopf point, or the junction f).
    pub size: f64,
    /// How close the wall contact comes to rolling: min |v_rel| while it slips (∞ if it
    /// never does). It tends to zero where a rolling phase is about to appear.
    pub wall_slip_min: f64,
}

impl Measures {
    /// As [`Point::measured`] holds them: period, w_min, r_max, size, wall_slip_min.
    pub fn to_vec(&self) -> Vec<f64> {
        vec![
            self.period,
            self.w_min,
            self.r_max,
            self.size,
            self.wall_slip_min,
        ]
    }

    /// Back from [`Measures::to_vec`]; `None` for any other length.
    pub fn from_slice(v: &[f64]) -> Option<Measures> {
        let &[period, w_min, r_max, size, wall_slip_min] = v else {
            return None;
        };
        Some(Measures {
            period,
            w_min,
            r_max,
            size,
            wall_slip_min,
        })
    }
}

#[derive(Clone, Debug)]
struct Shot<const N: usize> {
    key: Key,
    end: SVector<f64, N>,
    phi: SMatrix<f64, N, N>,
    f_end: SVector<f64, N>,
    signature: Vec<EventKind>,
    measures: Measures,
    /// ∂φ_T(z0)/∂ω, or why it could not be computed, when asked for.
    omega_column: Option<Result<SVector<f64, N>, ProblemError>>,
}

/// The size below which an orbit counts as collapsed onto an equilibrium: well below the
/// smallest start amplitude of a branch (1e-3 at a Hopf or Neimark–Sacker point), well
/// above the integration accuracy.
pub const COLLAPSED: f64 = 1e-6;

/// How many recent shots a problem keeps.
pub const CACHED: usize = 4;

/// (u, ω) of a cached evaluation.
type Key = (Vec<f64>, f64);

/// Periodic orbits of the system `make(ω)` through the section z\[k\] = c.
pub struct Periodic<F, const N: usize, M> {
    pub make: M,
    pub section: (usize, f64),
    pub opts: Options,
    /// Whether reaching the wall ends the branch (see `region`). Off by default: the
    /// integrator sees grazing contacts, so a branch goes on through the wall with a
    /// change of event structure; on, it stops at the located grazing orbit.
    pub stop_at_grazing: bool,
    /// Whether the orbit must cross the section upwards (ż\[k\] > 0 at the start), as on
    /// the section φ̇ = c of the seeded branches. The residual holds for a downward
    /// crossing too, so where the orbit becomes tangent to the section (its two crossings
    /// merge) the continuation turns back onto the same orbits through the other crossing:
    /// a fold of the section point, not of the orbits. With this on, the branch ends there
    /// (region value `section_tangency`).
    pub upward_section: bool,
    /// The last [`CACHED`] shots that succeeded, the most recent last.
    cache: RefCell<Vec<Shot<N>>>,
    shots: Cell<u64>,
    _form: std::marker::PhantomData<F>,
}

/// Tracks the event kinds, min w and max r along a shot (8 dense-output points a step).
struct Track<'a, F, const N: usize> {
    form: &'a F,
    kinds: Vec<EventKind>,
    w_min: f64,
    r_max: f64,
    z0: SVector<f64, N>,
    size: f64,
    wall_slip_min: f64,
}

/// The largest value of `f` on [0, 8] near the sample `k` (of 0..=8) where it was
/// largest, by `iterations` steps of golden-section search on the dense output: extremes
/// that a test compares with zero must be accurate to the integration tolerance, not to
/// the sampling. (At a smooth extreme the value's error is quadratic in the position's:
/// 30 steps leave 0.618³⁰ ≈ 5e-7 of the window, far below what that needs.)
fn refined_max(f: impl Fn(f64) -> f64, k: f64, iterations: usize) -> f64 {
    // Largest at an end of the step and falling away from it: the end is the largest value
    // in this step (still rising there, the extreme lies in the next step, or at the event
    // that ends this one). Most steps end so; searching them all cost a third of Fig. 9.
    let at = f(k);
    if (k == 0.0 && f(1e-3) <= at) || (k == 8.0 && f(8.0 - 1e-3) <= at) {
        return at;
    }
    let window = ((k - 1.0).max(0.0), (k + 1.0).min(8.0));
    let g = golden_min(&|x| -f(x), window, iterations, |_| false);
    at.max(f(0.5 * (g.a + g.b)))
}

impl<F: Form<N>, const N: usize> Observer<N> for Track<'_, F, N> {
    fn on_step(&mut self, s: &StepView<'_, N>) {
        let t = |k: f64| s.t0 + (s.t1 - s.t0) * k / 8.0;
        let slipping = matches!(s.mode.wall, Some(Wall::Contact(Friction::Slipping(_))));
        let slip = |k: f64| -self.form.slip_velocity(&s.at(t(k))).abs();
        let (mut best, mut closest) = ((0.0, f64::NEG_INFINITY), (0.0, f64::NEG_INFINITY));
        for k in 0..=8 {
            let z = s.at(t(k as f64));
            self.size = self.size.max((z - self.z0).amax());
            self.w_min = self.w_min.min(self.form.rotor_speed(&z));
            let r = self.form.radius(&z);
            if r > best.1 {
                best = (k as f64, r);
            }
            if slipping {
                let v = -self.form.slip_velocity(&z).abs();
                if v > closest.1 {
                    closest = (k as f64, v);
                }
            }
        }
        // The grazing test (R_c − max r) and the rolling margin are refined.
        if best.1 > self.r_max {
            self.r_max = refined_max(|k| self.form.radius(&s.at(t(k))), best.0, 60);
        }
        if slipping && -closest.1 < self.wall_slip_min {
            self.wall_slip_min = -refined_max(slip, closest.0, 30);
        }
    }
    fn on_event(&mut self, e: &Event<N>) {
        self.kinds.push(e.kind);
    }
}

/// One shot of `make(ω)` from z0 over `period`, tracking events and measures; with
/// `sensitivity`, the ω column is the shot's own ∂z/∂ω, otherwise it is left empty.
fn shoot<F: Form<N>, M: Fn(f64) -> Filippov<F, N>, const N: usize>(
    make: &M,
    z0: &SVector<f64, N>,
    period: f64,
    omega: f64,
    opts: &Options,
    sensitivity: bool,
) -> Result<Shot<N>, ProblemError> {
    let sys = make(omega);
    let mut track = Track {
        form: &sys.form,
        kinds: Vec::new(),
        w_min: f64::INFINITY,
        r_max: 0.0,
        z0: *z0,
        size: 0.0,
        wall_slip_min: f64::INFINITY,
    };
    if period.is_nan() || period <= 0.0 {
        return Err(ProblemError::Period {
            period,
            lambda: omega,
        });
    }
    let params = if sensitivity {
        ParamSet::new(&[Param::OMEGA]).expect("one parameter")
    } else {
        ParamSet::EMPTY
    };
    let out = integrate_with_sensitivity(&sys, 0.0, *z0, period, opts, &params, &mut track)
        .map_err(|error: IntegrationError| ProblemError::Shot {
            lambda: omega,
            error,
        })?;
    let f_end = sys.field(out.mode, &out.z);
    Ok(Shot {
        key: (z0.iter().copied().chain([period]).collect(), omega),
        end: out.z,
        phi: out.phi,
        f_end,
        signature: track.kinds,
        measures: Measures {
            period,
            w_min: track.w_min,
            r_max: track.r_max,
            size: track.size,
            wall_slip_min: track.wall_slip_min,
        },
        omega_column: out.sensitivity.get(Param::OMEGA).map(Ok),
    })
}

/// ∂φ_T(z0)/∂ω by central differences with step 1e-6·max(|ω|, 1): two shots without
/// variational equations, run in parallel. Either failing, the column is an error naming
/// that shot's reason.
fn omega_column<F: Form<N>, M: Fn(f64) -> Filippov<F, N> + Sync, const N: usize>(
    make: &M,
    z0: &SVector<f64, N>,
    period: f64,
    omega: f64,
    opts: &Options,
) -> Result<SVector<f64, N>, ProblemError> {
    let h = 1e-6 * omega.abs().max(1.0);
    let fd = Options {
        variational: false,
        ..*opts
    };
    let (plus, minus) = rayon::join(
        || shoot(make, z0, period, omega + h, &fd, false),
        || shoot(make, z0, period, omega - h, &fd, false),
    );
    match (plus, minus) {
        (Ok(p), Ok(m)) => Ok((p.end - m.end) / (2.0 * h)),
        (Err(e), _) | (_, Err(e)) => Err(ProblemError::Column {
            lambda: omega,
            reason: format!("central difference: {e}"),
        }),
    }
}

impl<F: Form<N>, const N: usize, M: Fn(f64) -> Filippov<F, N> + Sync> Periodic<F, N, M> {
    /// The index of the region value that reaches zero where the orbit becomes tangent
    /// to an upward section (`None` without `upward_section`).
    pub fn tangency_region(&self) -> Option<usize> {
        self.upward_section
            .then_some(1 + usize::from(self.stop_at_grazing))
    }

    pub fn new(make: M, section: (usize, f64), opts: Options) -> Self {
        Periodic {
            make,
            section,
            opts,
            stop_at_grazing: false,
            upward_section: false,
            cache: RefCell::new(Vec::with_capacity(CACHED + 1)),
            shots: Cell::new(0),
            _form: std::marker::PhantomData,
        }
    }

    /// The shot through u (cached: residual, Jacobian, spectrum and signature all ask for
    /// the same one), with the ω column if `column`: from the shot's own sensitivity, or
    /// (see [`OmegaColumn`]) from two more shots run in parallel with it. Measures of
    /// points already computed need no column.
    fn shot(&self, u: &DVector<f64>, omega: f64, column: bool) -> Result<Shot<N>, ProblemError> {
        let z0 = SVector::<f64, N>::from_iterator(u.iter().take(N).copied());
        let (make, opts) = (&self.make, &self.opts);
        let exact = opts.omega_column == OmegaColumn::Sensitivity;
        let cached = self
            .cache
            .borrow()
            .iter()
            .find(|s| s.key.0.as_slice() == u.as_slice() && s.key.1 == omega)
            .cloned();
        let count = |n: u64| self.shots.set(self.shots.get() + n);
        let shot = match cached {
            Some(s) if !column || s.omega_column.is_some() => return Ok(s),
            _ if exact => {
                count(1);
                shoot(make, &z0, u[N], omega, opts, column)
            }
            Some(s) => {
                count(2);
                Ok(Shot {
                    omega_column: Some(omega_column(make, &z0, u[N], omega, opts)),
                    ..s
                })
            }
            _ if column => {
                count(3);
                let (shot, col) = rayon::join(
                    || shoot(make, &z0, u[N], omega, opts, false),
                    || omega_column(make, &z0, u[N], omega, opts),
                );
                shot.map(|s| Shot {
                    omega_column: Some(col),
                    ..s
                })
            }
            _ => {
                count(1);
                shoot(make, &z0, u[N], omega, opts, false)
            }
        };
        if let Ok(s) = &shot {
            let mut cache = self.cache.borrow_mut();
            cache.retain(|c| c.key != s.key);
            cache.push(s.clone());
            if cache.len() > CACHED {
                cache.remove(0);
            }
        }
        shot
    }

    /// The number of integrations over a period made so far (the central-difference ω
    /// column counts its two).
    pub fn shots(&self) -> u64 {
        self.shots.get()
    }

    /// ż\[k\] at the start of the orbit through u, in units of z\[k\] per period: how fast
    /// it crosses the section (see [`Periodic::upward_section`]).
    pub fn crossing_rate(&self, u: &DVector<f64>, omega: f64) -> f64 {
        let z = SVector::<f64, N>::from_iterator(u.iter().take(N).copied());
        let sys = (self.make)(omega);
        sys.field(sys.initial_mode(&z), &z)[self.section.0] * u[N]
    }

    /// Period, min w and max r of the orbit through u.
    pub fn measures(&self, u: &DVector<f64>, omega: f64) -> Option<Measures> {
        self.shot(u, omega, false).ok().map(|s| s.measures)
    }

    /// The measures of a point of a branch of this problem: those recorded with it, else
    /// (a point made by hand) from a shot.
    pub fn measures_of(&self, q: &Point) -> Option<Measures> {
        Measures::from_slice(&q.measured).or_else(|| self.measures(&q.u, q.lambda))
    }

    /// The monodromy matrix Φ(T) of the orbit through u.
    pub fn monodromy(&self, u: &DVector<f64>, omega: f64) -> Option<SMatrix<f64, N, N>> {
        self.shot(u, omega, false).ok().map(|s| s.phi)
    }
}

impl<F: Form<N>, const N: usize, M: Fn(f64) -> Filippov<F, N> + Sync> Problem
    for Periodic<F, N, M>
{
    fn dim(&self) -> usize {
        N + 1
    }

    /// The shot is made with the ω column (the Jacobian asks for the same shot next).
    fn residual(&self, u: &DVector<f64>, omega: f64) -> Result<DVector<f64>, ProblemError> {
        let (k, c) = self.section;
        let s = self.shot(u, omega, true)?;
        let f = DVector::from_iterator(N + 1, (0..N).map(|i| s.end[i] - u[i]).chain([u[k] - c]));
        finite(f.as_slice(), "residual", omega)?;
        Ok(f)
    }

    fn jacobian(&self, u: &DVector<f64>, omega: f64) -> Result<DMatrix<f64>, ProblemError> {
        let mut j = DMatrix::zeros(N + 1, N + 2);
        let s = self.shot(u, omega, true)?;
        let column = s.omega_column.unwrap_or_else(|| {
            Err(ProblemError::Column {
                lambda: omega,
                reason: "the shot carried no sensitivity".into(),
            })
        })?;
        for r in 0..N {
            for c in 0..N {
                j[(r, c)] = s.phi[(r, c)] - if r == c { 1.0 } else { 0.0 };
            }
            j[(r, N)] = s.f_end[r];
            j[(r, N + 1)] = column[r];
        }
        j[(N, self.section.0)] = 1.0;
        finite(j.as_slice(), "Jacobian", omega)?;
        Ok(j)
    }

    fn spectrum(&self, u: &DVector<f64>, omega: f64) -> Result<Spectrum, SpectrumError> {
        let s = self
            .shot(u, omega, false)
            .map_err(|_| SpectrumError::NonFinite)?;
        multiplier_spectrum(&s.phi)
    }

    /// Two boundaries of a periodic branch:
    /// 0. collapse: the orbit's size (see [`Measures::size`]) must stay above
    ///    [`COLLAPSED`]; where it reaches it, the orbit has shrunk onto an equilibrium — a
    ///    branch that ends on the equilibrium branch at a (smooth or discontinuous) Hopf
    ///    point, as P5 does at the junction f — and shooting there is singular.
    /// 1. grazing, only with `stop_at_grazing`: R_c − max r must stay positive; where it
    ///    reaches zero the orbit touches the wall.
    fn region(&self, u: &DVector<f64>, omega: f64) -> Vec<f64> {
        match self.shot(u, omega, false) {
            Ok(s) => {
                let mut r = vec![s.measures.size - COLLAPSED];
                if self.stop_at_grazing {
                    r.push((self.make)(omega).form.params().clearance() - s.measures.r_max);
                }
                if self.upward_section {
                    r.push(self.crossing_rate(u, omega));
                }
                r
            }
            _ => Vec::new(),
        }
    }

    /// The collapse boundary stops the branch at size [`COLLAPSED`]; the branch ends where
    /// the size reaches zero, on the equilibrium.
    fn end_offset(&self, i: usize) -> Option<f64> {
        (i == 0).then_some(COLLAPSED)
    }

    fn region_name(&self, i: usize) -> &'static str {
        if Some(i) == self.tangency_region() {
            return "section_tangency";
        }
        match (i, self.stop_at_grazing) {
            (0, _) => "collapsed_onto_equilibrium",
            (1, true) => "grazing",
            _ => "section_tangency",
        }
    }

    /// One margin: [`Measures::wall_slip_min`], which reaches zero where a rolling phase
    /// appears.
    fn margins(&self, u: &DVector<f64>, omega: f64) -> Vec<f64> {
        self.measures(u, omega)
            .map(|m| vec![m.wall_slip_min])
            .unwrap_or_default()
    }

    /// The orbit's [`Measures`] (see [`Measures::to_vec`]).
    fn measured(&self, u: &DVector<f64>, omega: f64) -> Vec<f64> {
        self.measures(u, omega)
            .map(|m| m.to_vec())
            .unwrap_or_default()
    }

    fn signature(&self, u: &DVector<f64>, omega: f64) -> Vec<EventKind> {
        self.shot(u, omega, false)
            .map(|s| s.signature)
            .unwrap_or_default()
    }

    fn stability_matrix(&self, u: &DVector<f64>, omega: f64) -> Option<DMatrix<f64>> {
        self.monodromy(u, omega)
            .map(|phi| DMatrix::from_column_slice(N, N, phi.as_slice()))
    }
}

/// The Floquet multipliers of a monodromy matrix Φ(T) and how many are unstable. The
/// trivial multiplier is left out, and beside a fold the pair near 1 is counted by its sum
/// (see `unstable_multipliers`). The others are accurate to the integration's ~1e-9 times
/// their condition: 1e-6 is a margin above that.
pub fn multiplier_spectrum<const N: usize>(
    phi: &SMatrix<f64, N, N>,
) -> Result<Spectrum, SpectrumError> {
    let values = eigenvalues(&DMatrix::from_column_slice(N, N, phi.as_slice()))?;
    let unstable = unstable_multipliers(&values, 1e-6);
    Ok(Spectrum {
        kind: SpectrumKind::Multipliers,
        values,
        unstable,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Params, StickSlip};

    /// The stick-slip model at ω = 1, where the model is undefined (its ω NaN) at any other
    /// ω when `only_at_one`: so that the central-difference shots of the ω column fail
    /// while the shot itself does not.
    fn problem(
        opts: Options,
        only_at_one: bool,
    ) -> Periodic<StickSlip, 2, impl Fn(f64) -> Filippov<StickSlip, 2> + Sync> {
        let params = Params::leine2002();
        let make = move |omega: f64| {
            let omega = if only_at_one && omega != 1.0 {
                f64::NAN
            } else {
                omega
            };
            Filippov::exact(StickSlip { params, omega })
        };
        Periodic::new(make, (1, 0.0), opts)
    }

    /// Near the stick-slip cycle at ω = 1 (period ≈ 6.3 s, see tests/shooting.rs).
    fn u(period: f64) -> DVector<f64> {
        DVector::from_vec(vec![0.0, 0.5, period])
    }

    #[test]
    fn a_period_not_above_zero_is_an_error_naming_it() {
        let p = problem(Options::default(), false);
        assert!(p.residual(&u(6.3), 1.0).is_ok());
        for period in [0.0, -1.0, f64::NAN] {
            let e = p.residual(&u(period), 1.0).unwrap_err();
            assert!(matches!(e, ProblemError::Period { .. }), "{e:?}");
            assert!(e.to_string().contains("must be > 0"), "{e}");
            // (NaN ≠ NaN: compared by message.)
            let j = p.jacobian(&u(period), 1.0).unwrap_err();
            assert_eq!(j.to_string(), e.to_string());
        }
    }

    /// A shot that cannot finish within `max_steps` is the integrator's error, with its
    /// message; the same shot with the default limit succeeds.
    #[test]
    fn a_shot_that_runs_out_of_steps_is_an_error_with_the_integrators_reason() {
        assert!(
            problem(Options::default(), false)
                .residual(&u(6.3), 1.0)
                .is_ok()
        );
        let opts = Options {
            max_steps: 5,
            ..Options::default()
        };
        let p = problem(opts, false);
        let e = p.residual(&u(6.3), 1.0).unwrap_err();
        let ProblemError::Shot { lambda, error } = &e else {
            panic!("{e:?}");
        };
        assert_eq!(*lambda, 1.0);
        assert!(
            matches!(error, IntegrationError::MaxSteps { steps: 5, .. }),
            "{error:?}"
        );
        let message = e.to_string();
        assert!(
            message.starts_with("shot failed at lambda = 1: more than 5 steps before t ="),
            "{message}"
        );
        assert_eq!(p.jacobian(&u(6.3), 1.0).unwrap_err(), e);
    }

    /// With central differences, a failed shot at ω ± h leaves the residual defined and
    /// makes the Jacobian an error naming that shot (not a NaN column).
    #[test]
    fn a_failed_central_difference_shot_makes_the_jacobian_an_error() {
        let opts = Options {
            omega_column: OmegaColumn::CentralDifferences,
            ..Options::default()
        };
        let p = problem(opts, true);
        assert!(p.residual(&u(6.3), 1.0).is_ok());
        let e = p.jacobian(&u(6.3), 1.0).unwrap_err();
        assert!(matches!(e, ProblemError::Column { .. }), "{e:?}");
        let message = e.to_string();
        assert!(
            message.contains("central difference: shot failed at lambda = 1.000001"),
            "{message}"
        );
        // Without the failing neighbours the same Jacobian is finite.
        let j = problem(opts, false).jacobian(&u(6.3), 1.0).unwrap();
        assert!(j.iter().all(|v| v.is_finite()), "{j}");
    }
}
