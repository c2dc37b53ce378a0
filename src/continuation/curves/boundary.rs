//! The boundary curve of equilibria: an equilibrium of one smooth piece that lies on a
//! switching surface h = 0 (a boundary point of the Filippov system, e.g. r = R_c at the
//! points f and d of Fig. 6), followed in p with ω free. Unknowns u = (x, ω), λ = p, and
//! the n + 1 equations f(x, ω, p) = 0, h(x, ω, p) = 0; h_x by AD, h_ω and h_p by central
//! differences (see [`super::field`]).

use super::field::{self, Field};
use super::{derivative, equilibrium_spectrum, split_state, stacked};
use crate::continuation::problem::{Problem, ProblemError, Spectrum};
use crate::continuation::spectrum::SpectrumError;
use crate::model::Scalar;
use nalgebra::{DMatrix, DVector};
use num_dual::Dual64;

/// A switching surface h(x, ω, p) = 0.
pub trait Switching {
    fn value<D: Scalar>(&self, x: &[D], omega: f64, p: f64) -> D;
}

/// The curve of equilibria of `field` on the surface `surface`.
pub struct BoundaryCurve<F, S> {
    pub field: F,
    pub surface: S,
}

impl<F: Field, S: Switching> BoundaryCurve<F, S> {
    fn h(&self, x: &DVector<f64>, omega: f64, p: f64) -> f64 {
        self.surface.value(x.as_slice(), omega, p)
    }

    /// ∇_x h by AD.
    fn gradient(&self, x: &DVector<f64>, omega: f64, p: f64) -> DVector<f64> {
        let n = x.len();
        DVector::from_fn(n, |k, _| {
            let xd: Vec<Dual64> = (0..n)
                .map(|i| Dual64::new(x[i], if i == k { 1.0 } else { 0.0 }))
                .collect();
            self.surface.value(&xd, omega, p).eps
        })
    }
}

impl<F: Field, S: Switching> Problem for BoundaryCurve<F, S> {
    fn dim(&self) -> usize {
        self.field.dim() + 1
    }

    fn residual(&self, u: &DVector<f64>, p: f64) -> Result<DVector<f64>, ProblemError> {
        let n = self.field.dim();
        let (x, omega) = split_state(u, n);
        Ok(stacked(&self.field, &x, omega, p, &[self.h(&x, omega, p)]))
    }

    fn jacobian(&self, u: &DVector<f64>, p: f64) -> Result<DMatrix<f64>, ProblemError> {
        let n = self.field.dim();
        let (x, omega) = split_state(u, n);
        let mut j = DMatrix::zeros(n + 1, n + 2);
        j.view_mut((0, 0), (n, n))
            .copy_from(&field::jacobian(&self.field, &x, omega, p));
        j.view_mut((0, n), (n, 2))
            .copy_from(&field::parameter_columns(&self.field, &x, omega, p));
        j.view_mut((n, 0), (1, n))
            .copy_from(&self.gradient(&x, omega, p).transpose());
        let h = |w: f64, q: f64| Some(DMatrix::from_element(1, 1, self.h(&x, w, q)));
        j[(n, n)] = derivative(field::difference(omega, |w| h(w, p)), p)?[(0, 0)];
        j[(n, n + 1)] = derivative(field::difference(p, |q| h(omega, q)), p)?[(0, 0)];
        Ok(j)
    }

    fn spectrum(&self, u: &DVector<f64>, p: f64) -> Result<Spectrum, SpectrumError> {
        let (x, omega) = split_state(u, self.field.dim());
        equilibrium_spectrum(&self.field, &x, omega, p)
    }

    fn spectral_tests(&self) -> bool {
        false
    }
}
