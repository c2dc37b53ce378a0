//! The Neimark–Sacker curve of a periodic orbit in (ω, p), by single shooting through the
//! event-driven Filippov integrator (as [`crate::continuation::periodic`] shoots one orbit):
//! unknowns u = (z0, T, ω), curve parameter λ = p, and the N + 2 equations
//!
//! ```text
//!     φ_T(z0; ω, p) − z0 = 0,    z0[k] − c = 0,    g(M) = |μ_c(M)|² − 1 = 0,
//! ```
//!
//! the orbit closes, it starts on the section z\[k\] = c (the phase condition), and the
//! critical complex pair μ_c, μ̄_c of its monodromy matrix M = Φ(T) lies on the unit circle
//! (Kuznetsov, Elements of Applied Bifurcation Theory, 3rd ed., §9.5 and §10.3.3: the
//! Neimark–Sacker condition of the Poincaré map, whose multipliers are M's but for the
//! trivial one). μ_c is the complex multiplier (Im > 0) nearest the critical one at the
//! point recorded last (refreshed in [`Problem::adapt`]), so the same pair is followed from
//! step to step; where no complex pair is left (the pair met on the real axis: a 1:1 or
//! 1:2 resonance) the residual is a [`ProblemError::Domain`] that says so.
//!
//! Derivatives. The shooting rows are exact: Φ − I, the period column f(φ_T(z0)), and the
//! ω and p columns from the shot's own parameter sensitivities
//! ([`integrate_with_sensitivity`] with ω and p, saltation jumps at the events included).
//! The row of g needs second derivatives of the flow, which the integrator does not carry:
//! it is made by central differences of g, each from a shot with Φ, the 2·(N + 3 − L)
//! shots run in parallel (rayon). The step is 10⁻⁴·max(|x|, 1): g is computed to the
//! integration's accuracy ε ≈ 10⁻¹⁰ (rtol 10⁻¹¹ times the conditioning of the pair), so the
//! difference's error ε/h + h²|g'''|/6 ≈ 10⁻⁶ + 10⁻⁸, which makes Newton converge fast
//! linearly (the root itself is that of the residual, exact to its tolerance); and a step
//! that small keeps the stencil inside one event structure except within 10⁻⁴ of a
//! boundary point. The L columns of the components in `odd` are zero without a shot: the
//! orbit lies in the invariant subspace where those vanish (r = 0 for P1), and the system
//! is symmetric under z_odd → −z_odd (the rotor is axisymmetric: (x, y) → (−x, −y)), so
//! M(−a) = S M(a) S with S = diag(±1): g, a function of M's spectrum, is even in a and its
//! derivative at a = 0 vanishes.
//!
//! Codimension-2 test functions ([`TESTS`]), of the pair's angle θ = arg μ_c ∈ (0, π): the
//! strong resonances 1:4 (θ − π/2) and 1:3 (θ − 2π/3), whose sign changes the loop
//! locates; 1:1 (θ) and 1:2 (π − θ), which stay positive while the pair is complex and
//! reach zero only where the pair meets the real axis, where the curve ends with a
//! reason. A change of the orbit's event signature on the curve (its stick phase lost or
//! gained) is located by the loop as a signature change: where the Neimark–Sacker curve
//! meets a boundary curve.

use crate::continuation::problem::{Problem, ProblemError, Spectrum, finite};
use crate::continuation::spectrum::{SpectrumError, eigenvalues};
use crate::dynamics::{
    Event, EventKind, Filippov, Observer, Options, ParamSet, integrate_with_sensitivity,
};
use crate::model::{Form, Param};
use nalgebra::{Complex, DMatrix, DVector, SMatrix, SVector};
use rayon::prelude::*;
use std::cell::{Cell, RefCell};
use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::atomic::{AtomicU64, Ordering};

/// Names of the curve's test functions, in the order of [`Problem::test_functions`].
pub const TESTS: [&str; 4] = [
    "resonance_1_4",
    "resonance_1_3",
    "resonance_1_1",
    "resonance_1_2",
];

/// The test functions of the strong resonances at the critical pair's angle θ, in the
/// order of [`TESTS`]: θ − π/2 (1:4), θ − 2π/3 (1:3), θ (1:1), π − θ (1:2).
pub fn resonance_tests(theta: f64) -> [f64; 4] {
    [theta - FRAC_PI_2, theta - 2.0 * PI / 3.0, theta, PI - theta]
}

/// The relative step of the central differences of g (see the module docs).
pub const G_STEP: f64 = 1e-4;

/// One shot of the curve's orbit.
#[derive(Clone, Debug)]
struct Shot<const N: usize> {
    key: (Vec<f64>, f64),
    end: SVector<f64, N>,
    phi: SMatrix<f64, N, N>,
    f_end: SVector<f64, N>,
    /// ∂φ_T/∂ω and ∂φ_T/∂p (only when asked for).
    columns: Option<(SVector<f64, N>, SVector<f64, N>)>,
    signature: Vec<EventKind>,
}

/// Records the kinds of a shot's events.
struct Kinds(Vec<EventKind>);

impl<const N: usize> Observer<N> for Kinds {
    fn on_event(&mut self, e: &Event<N>) {
        self.0.push(e.kind);
    }
}

/// The Neimark–Sacker curve of the periodic orbits of `make(ω, p)` through the section
/// z\[section.0\] = section.1; `param` is p, for its sensitivity.
pub struct NsCurve<F, const N: usize, M> {
    pub make: M,
    pub param: Param,
    pub section: (usize, f64),
    /// The components that vanish on the orbit's invariant subspace and change sign under
    /// the system's symmetry (see the module docs): g's derivative in them is zero.
    pub odd: Vec<usize>,
    pub opts: Options,
    /// The critical multiplier at the point recorded last.
    reference: Cell<Complex<f64>>,
    cache: RefCell<Option<Shot<N>>>,
    shots: AtomicU64,
    _form: std::marker::PhantomData<F>,
}

/// The unknowns (z0, T, ω) of the curve.
pub fn unknowns<const N: usize>(z0: &SVector<f64, N>, period: f64, omega: f64) -> DVector<f64> {
    DVector::from_iterator(N + 2, z0.iter().copied().chain([period, omega]))
}

/// The complex multiplier (Im > 0) of `values` with the least `distance` (e.g. to the
/// critical multiplier of the last point, or to the unit circle); `None` if none is
/// complex.
pub fn nearest_complex(
    values: &[Complex<f64>],
    distance: impl Fn(&Complex<f64>) -> f64,
) -> Option<Complex<f64>> {
    let scale = values.iter().map(|l| l.norm()).fold(1.0, f64::max);
    values
        .iter()
        .filter(|l| l.im > 1e-8 * scale)
        .min_by(|a, b| distance(a).total_cmp(&distance(b)))
        .copied()
}

/// What a shot needs besides its start: the system, p's name for its sensitivity and the
/// integration options.
struct Shooter<'a, M> {
    make: &'a M,
    param: Param,
    opts: &'a Options,
    shots: &'a AtomicU64,
}

impl<M> Shooter<'_, M> {
    /// A shot from z0 over `period` at (ω, p), with the ω and p sensitivities if
    /// `columns`.
    fn shoot<F: Form<N>, const N: usize>(
        &self,
        z0: &SVector<f64, N>,
        period: f64,
        omega: f64,
        p: f64,
        columns: bool,
    ) -> Result<Shot<N>, ProblemError>
    where
        M: Fn(f64, f64) -> Option<Filippov<F, N>>,
    {
        if period.is_nan() || period <= 0.0 {
            return Err(ProblemError::Period { period, lambda: p });
        }
        let sys = (self.make)(omega, p).ok_or_else(|| ProblemError::Domain {
            lambda: p,
            reason: format!("{} = {p} makes no valid parameter set", self.param.name()),
        })?;
        let params = if columns {
            ParamSet::new(&[Param::OMEGA, self.param])
                .map_err(|reason| ProblemError::Column { lambda: p, reason })?
        } else {
            ParamSet::EMPTY
        };
        let opts = Options {
            variational: true,
            ..*self.opts
        };
        let mut kinds = Kinds(Vec::new());
        self.shots.fetch_add(1, Ordering::Relaxed);
        let out = integrate_with_sensitivity(&sys, 0.0, *z0, period, &opts, &params, &mut kinds)
            .map_err(|error| ProblemError::Shot { lambda: p, error })?;
        let cols = columns
            .then(|| {
                Some((
                    out.sensitivity.get(Param::OMEGA)?,
                    out.sensitivity.get(self.param)?,
                ))
            })
            .flatten();
        Ok(Shot {
            key: (z0.iter().copied().chain([period, omega]).collect(), p),
            end: out.z,
            phi: out.phi,
            f_end: sys.field(out.mode, &out.z),
            columns: cols,
            signature: kinds.0,
        })
    }
}

/// The critical multiplier of M (the complex one nearest `reference`), or why there is
/// none.
fn critical_of<const N: usize>(
    phi: &SMatrix<f64, N, N>,
    reference: Complex<f64>,
    p: f64,
) -> Result<Complex<f64>, ProblemError> {
    let values = eigenvalues(&DMatrix::from_column_slice(N, N, phi.as_slice())).map_err(|e| {
        ProblemError::Domain {
            lambda: p,
            reason: format!("the multipliers cannot be computed: {e:?}"),
        }
    })?;
    nearest_complex(&values, |l| (l - reference).norm()).ok_or_else(|| ProblemError::Domain {
        lambda: p,
        reason: "no complex pair of multipliers is left: the critical pair met on the \
                 real axis (a 1:1 or 1:2 resonance)"
            .into(),
    })
}

impl<F, const N: usize, M> NsCurve<F, N, M>
where
    F: Form<N>,
    M: Fn(f64, f64) -> Option<Filippov<F, N>> + Sync,
{
    /// The curve through (or near) a Neimark–Sacker point whose critical multiplier is
    /// `critical`.
    pub fn new(
        make: M,
        param: Param,
        section: (usize, f64),
        odd: Vec<usize>,
        opts: Options,
        critical: Complex<f64>,
    ) -> Self {
        NsCurve {
            make,
            param,
            section,
            odd,
            opts,
            reference: Cell::new(critical),
            cache: RefCell::new(None),
            shots: AtomicU64::new(0),
            _form: std::marker::PhantomData,
        }
    }

    /// The number of integrations over a period made so far.
    pub fn shots(&self) -> u64 {
        self.shots.load(Ordering::Relaxed)
    }

    /// The critical multiplier followed (at the point recorded last).
    pub fn reference(&self) -> Complex<f64> {
        self.reference.get()
    }

    fn shooter(&self) -> Shooter<'_, M> {
        Shooter {
            make: &self.make,
            param: self.param,
            opts: &self.opts,
            shots: &self.shots,
        }
    }

    /// The shot through u at p (the last one is cached: residual, Jacobian, spectrum and
    /// signature ask for the same), with the sensitivity columns.
    fn shot(&self, u: &DVector<f64>, p: f64) -> Result<Shot<N>, ProblemError> {
        if let Some(s) = self.cache.borrow().as_ref()
            && s.key.0.as_slice() == u.as_slice()
            && s.key.1 == p
        {
            return Ok(s.clone());
        }
        let z0 = SVector::<f64, N>::from_iterator(u.iter().take(N).copied());
        let s = self.shooter().shoot(&z0, u[N], u[N + 1], p, true)?;
        *self.cache.borrow_mut() = Some(s.clone());
        Ok(s)
    }

    fn critical(&self, phi: &SMatrix<f64, N, N>, p: f64) -> Result<Complex<f64>, ProblemError> {
        critical_of(phi, self.reference.get(), p)
    }

    /// g = |μ_c|² − 1 of M.
    fn g_of(&self, phi: &SMatrix<f64, N, N>, p: f64) -> Result<f64, ProblemError> {
        Ok(self.critical(phi, p)?.norm_sqr() - 1.0)
    }

    /// The critical multiplier of the orbit through u at p.
    pub fn critical_multiplier(
        &self,
        u: &DVector<f64>,
        p: f64,
    ) -> Result<Complex<f64>, ProblemError> {
        let s = self.shot(u, p)?;
        self.critical(&s.phi, p)
    }

    /// The monodromy matrix M = Φ(T) of the orbit through u at p.
    pub fn monodromy(&self, u: &DVector<f64>, p: f64) -> Result<SMatrix<f64, N, N>, ProblemError> {
        Ok(self.shot(u, p)?.phi)
    }

    /// The gradient of g in (z0, T, ω, p) by central differences (see the module docs).
    pub fn g_gradient(&self, u: &DVector<f64>, p: f64) -> Result<DVector<f64>, ProblemError> {
        let x: Vec<f64> = u.iter().copied().chain([p]).collect();
        let columns: Vec<usize> = (0..N + 3).filter(|j| !self.odd.contains(j)).collect();
        let (shooter, reference) = (self.shooter(), self.reference.get());
        let g_at = |j: usize, h: f64| {
            let mut y = x.clone();
            y[j] += h;
            let z0 = SVector::<f64, N>::from_iterator(y.iter().take(N).copied());
            let s = shooter.shoot(&z0, y[N], y[N + 1], y[N + 2], false)?;
            Ok::<f64, ProblemError>(critical_of(&s.phi, reference, y[N + 2])?.norm_sqr() - 1.0)
        };
        let values: Vec<Result<(usize, f64), ProblemError>> = columns
            .par_iter()
            .map(|&j| {
                let h = G_STEP * x[j].abs().max(1.0);
                let (plus, minus) = rayon::join(|| g_at(j, h), || g_at(j, -h));
                Ok((j, (plus? - minus?) / (2.0 * h)))
            })
            .collect();
        let mut grad = DVector::zeros(N + 3);
        for v in values {
            let (j, d) = v.map_err(|e| ProblemError::Column {
                lambda: p,
                reason: format!("a central difference of the Neimark–Sacker test: {e}"),
            })?;
            grad[j] = d;
        }
        Ok(grad)
    }
}

impl<F, const N: usize, M> Problem for NsCurve<F, N, M>
where
    F: Form<N>,
    M: Fn(f64, f64) -> Option<Filippov<F, N>> + Sync,
{
    fn dim(&self) -> usize {
        N + 2
    }

    fn residual(&self, u: &DVector<f64>, p: f64) -> Result<DVector<f64>, ProblemError> {
        let (k, c) = self.section;
        let s = self.shot(u, p)?;
        let g = self.g_of(&s.phi, p)?;
        let f = DVector::from_iterator(N + 2, (0..N).map(|i| s.end[i] - u[i]).chain([u[k] - c, g]));
        finite(f.as_slice(), "residual", p)?;
        Ok(f)
    }

    fn jacobian(&self, u: &DVector<f64>, p: f64) -> Result<DMatrix<f64>, ProblemError> {
        let s = self.shot(u, p)?;
        let (d_omega, d_p) = s.columns.ok_or_else(|| ProblemError::Column {
            lambda: p,
            reason: "the shot carried no sensitivities".into(),
        })?;
        // [[Φ − I, f(φ_T(z0)), ∂φ_T/∂ω, ∂φ_T/∂p], [e_kᵀ, 0, 0, 0], [∇g]].
        let mut j = DMatrix::zeros(N + 2, N + 3);
        j.view_mut((0, 0), (N, N))
            .copy_from(&(s.phi - SMatrix::<f64, N, N>::identity()));
        for (c, column) in [s.f_end, d_omega, d_p].iter().enumerate() {
            j.view_mut((0, N + c), (N, 1)).copy_from(column);
        }
        j[(N, self.section.0)] = 1.0;
        j.row_mut(N + 1)
            .copy_from(&self.g_gradient(u, p)?.transpose());
        finite(j.as_slice(), "Jacobian", p)?;
        Ok(j)
    }

    fn spectrum(&self, u: &DVector<f64>, p: f64) -> Result<Spectrum, SpectrumError> {
        let s = self.shot(u, p).map_err(|_| SpectrumError::NonFinite)?;
        crate::continuation::periodic::multiplier_spectrum(&s.phi)
    }

    fn signature(&self, u: &DVector<f64>, p: f64) -> Vec<EventKind> {
        self.shot(u, p).map(|s| s.signature).unwrap_or_default()
    }

    /// [`resonance_tests`] of the critical pair's angle (NaN where there is none: a value
    /// that is not finite detects nothing).
    fn test_functions(&self, u: &DVector<f64>, p: f64) -> Vec<f64> {
        let theta = self.critical_multiplier(u, p).map_or(f64::NAN, |m| m.arg());
        resonance_tests(theta).to_vec()
    }

    fn test_name(&self, i: usize) -> &'static str {
        TESTS.get(i).copied().unwrap_or("test")
    }

    fn spectral_tests(&self) -> bool {
        false
    }

    /// The critical multiplier followed is the one at the point just recorded.
    fn adapt(&self, u: &DVector<f64>, p: f64) {
        if let Ok(m) = self.critical_multiplier(u, p) {
            self.reference.set(m);
        }
    }

    fn stability_matrix(&self, u: &DVector<f64>, p: f64) -> Option<DMatrix<f64>> {
        self.monodromy(u, p)
            .ok()
            .map(|phi| DMatrix::from_column_slice(N, N, phi.as_slice()))
    }
}
