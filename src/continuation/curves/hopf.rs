//! The Hopf curve of equilibria, minimally augmented with M = f_x² + κI (Kuznetsov,
//! Elements of Applied Bifurcation Theory, 3rd ed., §10.2.2; Govaerts 2000, §4.4):
//! unknowns u = (x, ω, κ), curve parameter λ = p, and the n + 2 equations
//!
//! ```text
//!     f(x, ω, p) = 0,    g_{i₁j₁} = 0,    g_{i₂j₂} = 0,
//! ```
//!
//! G the 2 × 2 block of the bordered system [[M, B], [Cᵀ, 0]] (see [`super::bordered`]).
//! Where f_x has eigenvalues ±i√κ, M has a double null space and G = 0; two of its four
//! entries are independent equations, and the pair is chosen at each border refresh as the
//! one that makes the curve's Jacobian best conditioned (largest smallest singular value).
//!
//! Why f_x² + κI and not the bialternate product f_x ⊙ I: the system keeps dimension n
//! (+2) instead of n(n − 1)/2; κ is the square of the Hopf frequency, so the
//! Bogdanov–Takens test is the unknown κ itself; and the same system continues smoothly
//! through a Bogdanov–Takens point into the neutral-saddle curve (κ < 0, eigenvalues
//! ±√−κ), where the bialternate product would need a second test to tell the two apart.
//!
//! Derivatives: G_z = −Wᵀ M_z V with M_x[·] V = f_xx[·](f_x V) + f_x f_xx[·] V (B by AD),
//! M_κ = I; G_ω and G_p by central differences with the borders held fixed.
//!
//! Codimension-2 test functions: generalised Hopf, l1 = 0 (first Lyapunov coefficient,
//! [`crate::continuation::hopf::first_lyapunov_with`], with the exact AD forms B and C;
//! undefined for κ ≤ 0); Bogdanov–Takens, κ = 0.

use super::bordered::{self, Borders, Solved};
use super::field::{self, Field};
use super::{derivative, equilibrium_spectrum, split_state, stacked};
use crate::continuation::hopf::first_lyapunov_with;
use crate::continuation::problem::{Problem, ProblemError, Spectrum};
use crate::continuation::spectrum::SpectrumError;
use nalgebra::{DMatrix, DVector};
use std::cell::RefCell;

/// Names of the Hopf curve's test functions, in the order of [`Problem::test_functions`].
pub const TESTS: [&str; 2] = ["generalised_hopf", "bogdanov_takens"];

/// The two entries of G used as equations.
type Pair = [(usize, usize); 2];

const PAIRS: [Pair; 6] = [
    [(0, 0), (1, 1)],
    [(0, 1), (1, 0)],
    [(0, 0), (0, 1)],
    [(0, 0), (1, 0)],
    [(1, 1), (0, 1)],
    [(1, 1), (1, 0)],
];

/// The Hopf curve of equilibria of `field`.
pub struct HopfCurve<F> {
    pub field: F,
    borders: RefCell<(Borders, Pair)>,
}

/// The unknowns u = (x, ω, κ) of a Hopf point with frequency `frequency`.
pub fn unknowns(x: &DVector<f64>, omega: f64, frequency: f64) -> DVector<f64> {
    let n = x.len();
    let mut u = DVector::zeros(n + 2);
    u.rows_mut(0, n).copy_from(x);
    u[n] = omega;
    u[n + 1] = frequency * frequency;
    u
}

/// x, ω, κ from the unknowns.
fn parts(u: &DVector<f64>, n: usize) -> (DVector<f64>, f64, f64) {
    let (x, omega) = split_state(&u.rows(0, n + 1).into_owned(), n);
    (x, omega, u[n + 1])
}

impl<F: Field> HopfCurve<F> {
    /// The curve through (or near) the Hopf point (x, ω) at p with frequency `frequency`
    /// (κ = frequency²).
    pub fn new(field: F, x: &DVector<f64>, omega: f64, p: f64, frequency: f64) -> Self {
        let kappa = frequency * frequency;
        let m = Self::m_of(&field::jacobian(&field, x, omega, p), kappa);
        let curve = HopfCurve {
            field,
            borders: RefCell::new((bordered::initial(&m, 2), PAIRS[0])),
        };
        curve.adapt(&unknowns(x, omega, frequency), p);
        curve
    }

    fn m_of(a: &DMatrix<f64>, kappa: f64) -> DMatrix<f64> {
        let n = a.nrows();
        a * a + DMatrix::identity(n, n) * kappa
    }

    fn solved(
        &self,
        x: &DVector<f64>,
        omega: f64,
        kappa: f64,
        p: f64,
    ) -> Result<Solved, ProblemError> {
        let m = Self::m_of(&field::jacobian(&self.field, x, omega, p), kappa);
        bordered::solve(&m, &self.borders.borrow().0).ok_or(ProblemError::Domain {
            lambda: p,
            reason: "singular bordered Hopf matrix".into(),
        })
    }

    fn g(
        &self,
        x: &DVector<f64>,
        omega: f64,
        kappa: f64,
        p: f64,
    ) -> Result<DMatrix<f64>, ProblemError> {
        Ok(self.solved(x, omega, kappa, p)?.g)
    }

    /// The gradients of the four entries of G in (x, ω, κ, p), row 2i + j for g_ij.
    fn g_gradients(&self, u: &DVector<f64>, p: f64) -> Result<DMatrix<f64>, ProblemError> {
        let n = self.field.dim();
        let (x, omega, kappa) = parts(u, n);
        let a = field::jacobian(&self.field, &x, omega, p);
        let s = self.solved(&x, omega, kappa, p)?;
        let mut rows = DMatrix::zeros(4, n + 3);
        let g = |w: f64, q: f64| self.g(&x, w, kappa, q).ok();
        let d_omega = derivative(field::difference(omega, |w| g(w, p)), p)?;
        let d_p = derivative(field::difference(p, |q| g(omega, q)), p)?;
        for j in 0..2 {
            let v = s.v.column(j).into_owned();
            let d_av = field::jacobian_derivative(&self.field, &x, omega, p, &(&a * &v));
            let d_v = field::jacobian_derivative(&self.field, &x, omega, p, &v);
            for i in 0..2 {
                let w = s.w.column(i).into_owned();
                let g_x = -(w.transpose() * &d_av + (a.transpose() * &w).transpose() * &d_v);
                let row = 2 * i + j;
                rows.view_mut((row, 0), (1, n)).copy_from(&g_x);
                rows[(row, n)] = d_omega[(i, j)];
                rows[(row, n + 1)] = -w.dot(&v);
                rows[(row, n + 2)] = d_p[(i, j)];
            }
        }
        Ok(rows)
    }

    /// The full Jacobian [∂/∂u | ∂/∂p] with the pair `pair` of G's entries.
    fn jacobian_with(
        &self,
        u: &DVector<f64>,
        p: f64,
        pair: Pair,
    ) -> Result<DMatrix<f64>, ProblemError> {
        let n = self.field.dim();
        let (x, omega, _) = parts(u, n);
        let mut j = DMatrix::zeros(n + 2, n + 3);
        j.view_mut((0, 0), (n, n))
            .copy_from(&field::jacobian(&self.field, &x, omega, p));
        let cols = field::parameter_columns(&self.field, &x, omega, p);
        j.view_mut((0, n), (n, 1)).copy_from(&cols.column(0));
        j.view_mut((0, n + 2), (n, 1)).copy_from(&cols.column(1));
        let grads = self.g_gradients(u, p)?;
        for (k, (i, jj)) in pair.iter().enumerate() {
            j.row_mut(n + k).copy_from(&grads.row(2 * i + jj));
        }
        Ok(j)
    }

    /// The first Lyapunov coefficient at u (NaN where κ ≤ 0 or it cannot be computed).
    pub fn first_lyapunov(&self, u: &DVector<f64>, p: f64) -> f64 {
        let n = self.field.dim();
        let (x, omega, kappa) = parts(u, n);
        if kappa <= 0.0 {
            return f64::NAN;
        }
        let f = &self.field;
        let a = field::jacobian(f, &x, omega, p);
        let b = |s: &DVector<f64>, t: &DVector<f64>| field::bilinear(f, &x, omega, p, s, t);
        let c = |s: &DVector<f64>, t: &DVector<f64>, r: &DVector<f64>| {
            field::trilinear(f, &x, omega, p, s, t, r)
        };
        first_lyapunov_with(&a, kappa.sqrt(), &b, &c).unwrap_or(f64::NAN)
    }
}

impl<F: Field> Problem for HopfCurve<F> {
    fn dim(&self) -> usize {
        self.field.dim() + 2
    }

    fn residual(&self, u: &DVector<f64>, p: f64) -> Result<DVector<f64>, ProblemError> {
        let n = self.field.dim();
        let (x, omega, kappa) = parts(u, n);
        let g = self.g(&x, omega, kappa, p)?;
        let pair = self.borders.borrow().1;
        Ok(stacked(
            &self.field,
            &x,
            omega,
            p,
            &[g[pair[0]], g[pair[1]]],
        ))
    }

    fn jacobian(&self, u: &DVector<f64>, p: f64) -> Result<DMatrix<f64>, ProblemError> {
        let pair = self.borders.borrow().1;
        self.jacobian_with(u, p, pair)
    }

    fn spectrum(&self, u: &DVector<f64>, p: f64) -> Result<Spectrum, SpectrumError> {
        let (x, omega, _) = parts(u, self.field.dim());
        equilibrium_spectrum(&self.field, &x, omega, p)
    }

    fn region(&self, u: &DVector<f64>, p: f64) -> Vec<f64> {
        let (x, omega, _) = parts(u, self.field.dim());
        self.field.region(&x, omega, p)
    }

    fn test_functions(&self, u: &DVector<f64>, p: f64) -> Vec<f64> {
        vec![self.first_lyapunov(u, p), u[self.field.dim() + 1]]
    }

    fn test_name(&self, i: usize) -> &'static str {
        TESTS.get(i).copied().unwrap_or("test")
    }

    fn spectral_tests(&self) -> bool {
        false
    }

    /// Refresh the borders from V, W at u, then choose the pair of G's entries.
    fn adapt(&self, u: &DVector<f64>, p: f64) {
        let (x, omega, kappa) = parts(u, self.field.dim());
        let Ok(s) = self.solved(&x, omega, kappa, p) else {
            return;
        };
        self.borders.borrow_mut().0 = bordered::refreshed(&s);
        let conditioning = |pair: Pair| {
            self.jacobian_with(u, p, pair)
                .ok()
                .and_then(|j| bordered::singular_values(&j))
                .map_or(0.0, |s| s.min())
        };
        let best = PAIRS
            .iter()
            .copied()
            .max_by(|a, b| conditioning(*a).total_cmp(&conditioning(*b)));
        if let Some(best) = best {
            self.borders.borrow_mut().1 = best;
        }
    }
}
