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

/// How near 1 the multiplier next to the trivial one must be for the two to count as the
/// coupled pair of a fold (see [`unstable_multipliers`]).
const FOLD_PAIR: f64 = 1e-3;

/// Number of Floquet multipliers of a periodic orbit outside the unit circle (beyond
/// `tol`), the trivial multiplier (the one nearest 1, the flow direction) left out.
///
/// Near a fold the trivial multiplier and the critical one both lie near 1: the monodromy
/// matrix has a nearly defective 2 × 2 block there, and an error ε of the matrix (the
/// integration's, ~1e-9) moves each of the two by √ε (~3e-5), so that on the stable side
/// the pair can straddle 1 and a stable orbit count as unstable. Their sum is a trace and
/// moves by ε only; the trivial one is exactly 1, so the critical multiplier is taken as
/// μ₁ + μ₂ − 1 when the two are within [`FOLD_PAIR`] of 1 and real, or a conjugate pair.
pub fn unstable_multipliers(mu: &[Complex<f64>], tol: f64) -> usize {
    let to_one = |i: &usize| (mu[*i] - 1.0).norm();
    let mut order: Vec<usize> = (0..mu.len()).collect();
    order.sort_by(|a, b| to_one(a).total_cmp(&to_one(b)));
    let outside = |m: Complex<f64>| usize::from(m.norm() > 1.0 + tol);
    match order.as_slice() {
        [] | [_] => 0,
        [trivial, critical, rest @ ..] => {
            let (t, c) = (mu[*trivial], mu[*critical]);
            let paired = to_one(critical) < FOLD_PAIR
                && (c.im.abs() < 1e-12 * c.norm().max(1.0) || (c - t.conj()).norm() < 1e-12);
            let critical_count = if paired {
                usize::from((t + c).re - 1.0 > 1.0 + tol)
            } else {
                outside(c)
            };
            critical_count + rest.iter().map(|&i| outside(mu[i])).sum::<usize>()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The monodromy block of an orbit next to a fold: the trivial multiplier 1, the
    /// critical one 1 − δ, coupled (the 1 above the diagonal), with an error `e` below it
    /// as an integration leaves one.
    fn fold_block(delta: f64, e: f64) -> Vec<Complex<f64>> {
        let a = DMatrix::from_row_slice(3, 3, &[1.0, 1.0, 0.0, e, 1.0 - delta, 0.0, 0.0, 0.0, 0.5]);
        eigenvalues(&a).unwrap()
    }

    #[test]
    fn beside_a_fold_the_pair_near_one_counts_by_its_sum() {
        // Stable side, δ = 1e-6 and e = 1e-9: the computed pair is 1 − 5e-7 ± 3.2e-5, so
        // one of them lies outside the unit circle by far more than the tolerance.
        let mu = fold_block(1e-6, 1e-9);
        assert_eq!(outside_unit_circle(&mu, 1e-7), 1, "{mu:?}");
        assert_eq!(unstable_multipliers(&mu, 1e-7), 0, "{mu:?}");
        // Unstable side, critical multiplier 1 + 1e-5: one unstable.
        assert_eq!(unstable_multipliers(&fold_block(-1e-5, 1e-9), 1e-7), 1);
        // An error that makes the pair complex (e < −δ²/4): still counted by the sum.
        let mu = fold_block(1e-6, -1e-9);
        assert!(mu.iter().any(|m| m.im.abs() > 1e-6), "{mu:?}");
        assert_eq!(unstable_multipliers(&mu, 1e-7), 0, "{mu:?}");
    }

    #[test]
    fn away_from_a_fold_the_trivial_multiplier_is_left_out_and_the_rest_counted() {
        let c = |re, im| Complex::new(re, im);
        // The trivial multiplier a little above 1 is not an instability.
        assert_eq!(
            unstable_multipliers(&[c(1.0 + 1e-7, 0.0), c(0.3, 0.0)], 1e-6),
            0
        );
        // A flip-unstable orbit and a complex pair outside: three.
        let mu = [
            c(1.0, 0.0),
            c(-1.5, 0.0),
            c(0.2, 1.1),
            c(0.2, -1.1),
            c(0.1, 0.0),
        ];
        assert_eq!(unstable_multipliers(&mu, 1e-6), 3);
        // A real multiplier 2 away from 1 is not paired with the trivial one.
        assert_eq!(unstable_multipliers(&[c(1.0, 0.0), c(2.0, 0.0)], 1e-6), 1);
        assert_eq!(unstable_multipliers(&[], 1e-6), 0);
    }
}
