//! Curves of bifurcations of equilibria in two parameters — the project's own craft, as is
//! the loop that follows them: each curve is a [`Problem`] whose parameter λ is the second
//! parameter p, with ω among the unknowns, so that [`continue_branch`] follows it and its
//! detection and location machinery finds the codimension-2 points on it (the curve's own
//! test functions, [`Problem::test_functions`], reported as [`Change::Test`]).
//!
//! * [`field`]: the two-parameter vector field f(x, ω, p) and its AD derivatives;
//! * [`bordered`]: the bordered systems of minimal augmentation and their refresh;
//! * [`fold`]: the fold curve (cusp, Bogdanov–Takens on it);
//! * [`hopf`]: the Hopf curve (generalised Hopf, Bogdanov–Takens on it);
//! * [`boundary`]: the boundary curve of a non-smooth system (an equilibrium on a switching
//!   surface);
//! * [`model`]: the model's modes as two-parameter fields;
//! * [`periodic`]: the Neimark–Sacker curve of a periodic orbit, by shooting.
//!
//! On every curve the loop's own fold test (dp/ds changing sign) still applies: it marks
//! where the curve turns back in p (at a cusp, the fold curve does).
//!
//! [`Problem`]: super::Problem
//! [`Problem::test_functions`]: super::Problem::test_functions
//! [`continue_branch`]: super::continue_branch
//! [`Change::Test`]: super::Change::Test

pub mod bordered;
pub mod boundary;
pub mod field;
pub mod fold;
pub mod hopf;
pub mod model;
pub mod periodic;

pub use boundary::{BoundaryCurve, Switching};
pub use field::Field;
pub use fold::FoldCurve;
pub use hopf::HopfCurve;

use super::problem::{Spectrum, SpectrumKind};
use super::spectrum::{SpectrumError, eigenvalues, unstable_count};
use nalgebra::DVector;

/// (x, ω) from the first n + 1 unknowns.
fn split_state(u: &DVector<f64>, n: usize) -> (DVector<f64>, f64) {
    (u.rows(0, n).into_owned(), u[n])
}

/// The residual of an augmented system: f(x, ω, p) stacked on the extra equations.
fn stacked<F: Field>(f: &F, x: &DVector<f64>, omega: f64, p: f64, extra: &[f64]) -> DVector<f64> {
    let n = f.dim();
    let mut r = DVector::zeros(n + extra.len());
    r.rows_mut(0, n).copy_from(&field::value(f, x, omega, p));
    r.rows_mut(n, extra.len()).copy_from_slice(extra);
    r
}

/// A parameter derivative from [`field::difference`], or why there is none.
fn derivative(
    d: Option<nalgebra::DMatrix<f64>>,
    p: f64,
) -> Result<nalgebra::DMatrix<f64>, super::ProblemError> {
    d.ok_or_else(|| super::ProblemError::Column {
        lambda: p,
        reason: "the bordered system cannot be solved on either side".into(),
    })
}

/// The eigenvalues of f_x at an equilibrium.
fn equilibrium_spectrum<F: Field>(
    f: &F,
    x: &DVector<f64>,
    omega: f64,
    p: f64,
) -> Result<Spectrum, SpectrumError> {
    let values = eigenvalues(&field::jacobian(f, x, omega, p))?;
    let unstable = unstable_count(&values, 1e-10);
    Ok(Spectrum {
        kind: SpectrumKind::Eigenvalues,
        values,
        unstable,
    })
}
