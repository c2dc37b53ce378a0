//! A two-parameter vector field ẋ = f(x, ω, p) — state x, the free parameter ω and the curve
//! parameter p — and its derivatives.
//!
//! The state derivatives are exact, by forward-mode AD (num-dual): the Jacobian f_x with
//! [`Dual64`], the bilinear form B(u, v) = D²f[u, v] with [`HyperDual64`] and the trilinear
//! form C(u, v, w) = D³f[u, v, w] with [`HyperHyperDual64`], each one evaluation of the field
//! per direction. The parameter derivatives are central differences ([`difference`]): the
//! model's forms hold ω and the physical parameters as plain numbers (step 1e-6 relative,
//! error O(h²) ≈ 1e-12 plus rounding ε|f|/h ≈ 1e-10; they enter Jacobians only, so they
//! change Newton's rate, never a solution).

use crate::model::Scalar;
use nalgebra::{DMatrix, DVector};
use num_dual::{Dual64, HyperDual64, HyperHyperDual64};

/// A vector field with two parameters.
pub trait Field {
    /// Dimension of the state x.
    fn dim(&self) -> usize;
    /// f(x, ω, p), generic in the number type of the state (for AD).
    fn value<D: Scalar>(&self, x: &[D], omega: f64, p: f64) -> Vec<D>;
    /// Region values: all > 0 while x lies in the field's smooth piece (none by default).
    fn region(&self, _x: &DVector<f64>, _omega: f64, _p: f64) -> Vec<f64> {
        Vec::new()
    }
}

/// Central-difference step for a parameter at `value`.
pub fn step(value: f64) -> f64 {
    1e-6 * value.abs().max(1.0)
}

/// f(x, ω, p).
pub fn value<F: Field>(f: &F, x: &DVector<f64>, omega: f64, p: f64) -> DVector<f64> {
    DVector::from_vec(f.value(x.as_slice(), omega, p))
}

/// f_x(x, ω, p): column k is the derivative along e_k.
pub fn jacobian<F: Field>(f: &F, x: &DVector<f64>, omega: f64, p: f64) -> DMatrix<f64> {
    let n = f.dim();
    let mut j = DMatrix::zeros(n, n);
    for k in 0..n {
        let xd: Vec<Dual64> = (0..n)
            .map(|i| Dual64::new(x[i], if i == k { 1.0 } else { 0.0 }))
            .collect();
        for (i, v) in f.value(&xd, omega, p).iter().enumerate() {
            j[(i, k)] = v.eps;
        }
    }
    j
}

/// B(u, v) = D²f(x)[u, v].
pub fn bilinear<F: Field>(
    f: &F,
    x: &DVector<f64>,
    omega: f64,
    p: f64,
    u: &DVector<f64>,
    v: &DVector<f64>,
) -> DVector<f64> {
    let xd: Vec<HyperDual64> = (0..f.dim())
        .map(|i| HyperDual64::new(x[i], u[i], v[i], 0.0))
        .collect();
    part(f.value(&xd, omega, p), |d| d.eps1eps2)
}

/// One part of each component of a dual-valued field value.
fn part<D>(values: Vec<D>, pick: impl Fn(&D) -> f64) -> DVector<f64> {
    DVector::from_iterator(values.len(), values.iter().map(pick))
}

/// C(u, v, w) = D³f(x)[u, v, w].
#[allow(clippy::too_many_arguments)]
pub fn trilinear<F: Field>(
    f: &F,
    x: &DVector<f64>,
    omega: f64,
    p: f64,
    u: &DVector<f64>,
    v: &DVector<f64>,
    w: &DVector<f64>,
) -> DVector<f64> {
    let xd: Vec<HyperHyperDual64> = (0..f.dim())
        .map(|i| HyperHyperDual64::new(x[i], u[i], v[i], w[i], 0.0, 0.0, 0.0, 0.0))
        .collect();
    part(f.value(&xd, omega, p), |d| d.eps1eps2eps3)
}

/// The matrix whose column k is B(u, e_k) = ∂(f_x u)/∂x_k: the derivative of f_x u in x.
pub fn jacobian_derivative<F: Field>(
    f: &F,
    x: &DVector<f64>,
    omega: f64,
    p: f64,
    u: &DVector<f64>,
) -> DMatrix<f64> {
    let n = f.dim();
    let mut m = DMatrix::zeros(n, n);
    for k in 0..n {
        let e = DVector::from_fn(n, |i, _| if i == k { 1.0 } else { 0.0 });
        m.set_column(k, &bilinear(f, x, omega, p, u, &e));
    }
    m
}

/// dy/dt at `at` of a quantity `y(t)` (any shape, as a matrix): a central difference with
/// [`step`]; where one side cannot be evaluated (t at the end of its physical range, e.g.
/// B2 = 0) the one-sided difference from the other (error O(h) ≈ 1e-6, enough for a
/// Jacobian); `None` if neither side can.
pub fn difference(at: f64, y: impl Fn(f64) -> Option<DMatrix<f64>>) -> Option<DMatrix<f64>> {
    let h = step(at);
    let ok = |t: f64| y(t).filter(|m| m.iter().all(|v| v.is_finite()));
    match (ok(at + h), ok(at - h)) {
        (Some(a), Some(b)) => Some((a - b) / (2.0 * h)),
        (Some(a), None) => ok(at).map(|c| (a - c) / h),
        (None, Some(b)) => ok(at).map(|c| (c - b) / h),
        (None, None) => None,
    }
}

/// [f_ω | f_p] by [`difference`]s (NaN columns where neither side can be evaluated).
pub fn parameter_columns<F: Field>(f: &F, x: &DVector<f64>, omega: f64, p: f64) -> DMatrix<f64> {
    let n = f.dim();
    let as_matrix = |v: DVector<f64>| DMatrix::from_column_slice(n, 1, v.as_slice());
    let nan = || DMatrix::from_element(n, 1, f64::NAN);
    let d_omega = difference(omega, |w| Some(as_matrix(value(f, x, w, p)))).unwrap_or_else(nan);
    let d_p = difference(p, |q| Some(as_matrix(value(f, x, omega, q)))).unwrap_or_else(nan);
    DMatrix::from_columns(&[d_omega.column(0), d_p.column(0)])
}
