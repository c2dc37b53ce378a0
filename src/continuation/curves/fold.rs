//! The fold curve of equilibria, minimally augmented (Govaerts 2000, §4.1; MatCont's fold
//! curve): unknowns u = (x, ω), curve parameter λ = p, and the n + 1 equations
//!
//! ```text
//!     f(x, ω, p) = 0,    g(x, ω, p) = 0,
//! ```
//!
//! g the scalar block of the bordered system [[f_x, b], [cᵀ, 0]] (see [`super::bordered`]):
//! it vanishes exactly where f_x is singular. g_x = −wᵀ B(v, ·) by AD, g_ω and g_p by
//! central differences with the borders held fixed.
//!
//! Codimension-2 test functions along the curve, with q = v/|v| and p = w/|w| the unit null
//! vectors of f_x and f_xᵀ (oriented continuously by the borders):
//! * cusp: a = ½ pᵀB(q, q). The normal-form coefficient is a/⟨p, q⟩ (Kuznetsov (8.4) with
//!   ⟨p, q⟩ = 1); normalising |p| = 1 instead keeps its zeros and stays regular at a
//!   Bogdanov–Takens point, where ⟨p, q⟩ vanishes.
//! * Bogdanov–Takens: ⟨p, q⟩ (zero where the null eigenvalue is double: q ∈ range f_x).

use super::bordered::{self, Borders, Solved};
use super::field::{self, Field};
use super::{derivative, equilibrium_spectrum, split_state, stacked};
use crate::continuation::problem::{Problem, ProblemError, Spectrum};
use crate::continuation::spectrum::SpectrumError;
use nalgebra::{DMatrix, DVector};
use std::cell::RefCell;

/// The fold curve of equilibria of `field`.
pub struct FoldCurve<F> {
    pub field: F,
    borders: RefCell<Borders>,
}

/// Names of the fold curve's test functions, in the order of [`Problem::test_functions`].
pub const TESTS: [&str; 2] = ["cusp", "bogdanov_takens"];

impl<F: Field> FoldCurve<F> {
    /// The curve through (or near) the fold point (x, ω) at p; the borders start as the
    /// singular vectors of f_x there.
    pub fn new(field: F, x: &DVector<f64>, omega: f64, p: f64) -> Self {
        let a = field::jacobian(&field, x, omega, p);
        FoldCurve {
            field,
            borders: RefCell::new(bordered::initial(&a, 1)),
        }
    }

    fn solved(&self, x: &DVector<f64>, omega: f64, p: f64) -> Result<Solved, ProblemError> {
        let a = field::jacobian(&self.field, x, omega, p);
        bordered::solve(&a, &self.borders.borrow()).ok_or(ProblemError::Domain {
            lambda: p,
            reason: "singular bordered fold matrix".into(),
        })
    }

    fn g(&self, x: &DVector<f64>, omega: f64, p: f64) -> Result<f64, ProblemError> {
        Ok(self.solved(x, omega, p)?.g[(0, 0)])
    }

    /// The unit null vectors (q, p) of f_x and f_xᵀ at u = (x, ω).
    pub fn null_vectors(
        &self,
        u: &DVector<f64>,
        p: f64,
    ) -> Result<(DVector<f64>, DVector<f64>), ProblemError> {
        let (x, omega) = split_state(u, self.field.dim());
        let s = self.solved(&x, omega, p)?;
        Ok((s.v.column(0).normalize(), s.w.column(0).normalize()))
    }

    /// The cusp test a = ½ pᵀB(q, q).
    pub fn cusp(&self, u: &DVector<f64>, p: f64) -> Result<f64, ProblemError> {
        let (x, omega) = split_state(u, self.field.dim());
        let (q, pv) = self.null_vectors(u, p)?;
        Ok(0.5 * pv.dot(&field::bilinear(&self.field, &x, omega, p, &q, &q)))
    }

    /// The Bogdanov–Takens test ⟨p, q⟩.
    pub fn bogdanov_takens(&self, u: &DVector<f64>, p: f64) -> Result<f64, ProblemError> {
        let (q, pv) = self.null_vectors(u, p)?;
        Ok(pv.dot(&q))
    }
}

impl<F: Field> Problem for FoldCurve<F> {
    fn dim(&self) -> usize {
        self.field.dim() + 1
    }

    fn residual(&self, u: &DVector<f64>, p: f64) -> Result<DVector<f64>, ProblemError> {
        let n = self.field.dim();
        let (x, omega) = split_state(u, n);
        let g = self.g(&x, omega, p)?;
        Ok(stacked(&self.field, &x, omega, p, &[g]))
    }

    fn jacobian(&self, u: &DVector<f64>, p: f64) -> Result<DMatrix<f64>, ProblemError> {
        let n = self.field.dim();
        let (x, omega) = split_state(u, n);
        let a = field::jacobian(&self.field, &x, omega, p);
        let mut j = DMatrix::zeros(n + 1, n + 2);
        j.view_mut((0, 0), (n, n)).copy_from(&a);
        j.view_mut((0, n), (n, 2))
            .copy_from(&field::parameter_columns(&self.field, &x, omega, p));
        let s = self.solved(&x, omega, p)?;
        let (v, w) = (s.v.column(0).into_owned(), s.w.column(0).into_owned());
        let g_x = -(w.transpose() * field::jacobian_derivative(&self.field, &x, omega, p, &v));
        j.view_mut((n, 0), (1, n)).copy_from(&g_x);
        let g = |w: f64, q: f64| {
            self.g(&x, w, q)
                .ok()
                .map(|g| DMatrix::from_element(1, 1, g))
        };
        j[(n, n)] = derivative(field::difference(omega, |w| g(w, p)), p)?[(0, 0)];
        j[(n, n + 1)] = derivative(field::difference(p, |q| g(omega, q)), p)?[(0, 0)];
        Ok(j)
    }

    fn spectrum(&self, u: &DVector<f64>, p: f64) -> Result<Spectrum, SpectrumError> {
        let (x, omega) = split_state(u, self.field.dim());
        equilibrium_spectrum(&self.field, &x, omega, p)
    }

    fn region(&self, u: &DVector<f64>, p: f64) -> Vec<f64> {
        let (x, omega) = split_state(u, self.field.dim());
        self.field.region(&x, omega, p)
    }

    fn test_functions(&self, u: &DVector<f64>, p: f64) -> Vec<f64> {
        vec![
            self.cusp(u, p).unwrap_or(f64::NAN),
            self.bogdanov_takens(u, p).unwrap_or(f64::NAN),
        ]
    }

    fn test_name(&self, i: usize) -> &'static str {
        TESTS.get(i).copied().unwrap_or("test")
    }

    fn spectral_tests(&self) -> bool {
        false
    }

    fn adapt(&self, u: &DVector<f64>, p: f64) {
        let (x, omega) = split_state(u, self.field.dim());
        if let Ok(s) = self.solved(&x, omega, p) {
            *self.borders.borrow_mut() = bordered::refreshed(&s);
        }
    }
}
