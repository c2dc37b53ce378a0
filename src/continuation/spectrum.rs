//! Eigenvalues of a real square matrix, with an iteration cap and a consistency check.
//!
//! nalgebra's `eigenvalues`/`schur` iterate without limit; `try_schur` with a cap returns
//! `None` instead of hanging, and the result is then checked against two invariants that a
//! wrong spectrum would break: Σλ = tr A and Πλ = det A.

use nalgebra::{Complex, DMatrix};

/// Why a spectrum could not be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SpectrumError {
    #[error("the Schur iteration did not converge in {0} iterations")]
    NotConverged(usize),
    #[error("eigenvalues inconsistent with the matrix: {what} differs by {diff:e}")]
    Inconsistent { what: &'static str, diff: f64 },
    #[error("matrix has non-finite entries")]
    NonFinite,
}

/// The eigenvalues of `a`, sorted by decreasing real part.
pub fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, SpectrumError> {
    let n = a.nrows();
    if n == 0 {
        return Ok(Vec::new());
    }
    if !a.iter().all(|v| v.is_finite()) {
        return Err(SpectrumError::NonFinite);
    }
    let cap = 100 * n.max(10);
    let schur = a
        .clone()
        .try_schur(f64::EPSILON, cap)
        .ok_or(SpectrumError::NotConverged(cap))?;
    let mut ev: Vec<Complex<f64>> = schur.complex_eigenvalues().iter().copied().collect();
    let scale = a.amax().max(1.0);
    let trace: Complex<f64> = ev.iter().sum();
    let diff = (trace - Complex::new(a.trace(), 0.0)).norm();
    if diff > 1e-9 * scale * n as f64 {
        return Err(SpectrumError::Inconsistent {
            what: "trace",
            diff,
        });
    }
    let det: Complex<f64> = ev.iter().product();
    let diff = (det - Complex::new(a.determinant(), 0.0)).norm();
    if diff > 1e-8 * scale.powi(n as i32) * n as f64 {
        return Err(SpectrumError::Inconsistent {
            what: "determinant",
            diff,
        });
    }
    ev.sort_by(|x, y| y.re.total_cmp(&x.re).then(y.im.total_cmp(&x.im)));
    Ok(ev)
}

/// Number of eigenvalues with positive real part (beyond `tol`).
pub fn unstable_count(ev: &[Complex<f64>], tol: f64) -> usize {
    ev.iter().filter(|l| l.re > tol).count()
}

/// Number of multipliers outside the unit circle (beyond `tol`).
pub fn outside_unit_circle(mu: &[Complex<f64>], tol: f64) -> usize {
    mu.iter().filter(|m| m.norm() > 1.0 + tol).count()
}
