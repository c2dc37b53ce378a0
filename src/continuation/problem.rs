//! A continuation problem is data: a residual F(u, λ) = 0 over unknowns u and one parameter
//! λ, its Jacobian, the stability spectrum of a solution, and the *region* of the smooth
//! piece the problem is posed on (values that stay > 0 while the solution is in it; one
//! reaching 0 marks a boundary point of the non-smooth system).
//!
//! A residual or Jacobian that cannot be evaluated is a [`ProblemError`] with its reason
//! (a shot that failed, a period ≤ 0, a non-finite value), never a NaN passed on.

use super::spectrum::SpectrumError;
use crate::dynamics::{EventKind, IntegrationError};
use nalgebra::{Complex, DMatrix, DVector};

/// Why a problem's residual or Jacobian could not be evaluated at (u, λ).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ProblemError {
    /// The shot (the integration over a period) stopped early.
    #[error("shot failed at lambda = {lambda}: {error}")]
    Shot {
        lambda: f64,
        error: IntegrationError,
    },
    /// A periodic orbit's period unknown is not positive (or is NaN).
    #[error("period T = {period} must be > 0 (at lambda = {lambda})")]
    Period { period: f64, lambda: f64 },
    /// The residual or Jacobian has a non-finite entry.
    #[error("non-finite {what} at lambda = {lambda}")]
    NonFinite { what: &'static str, lambda: f64 },
    /// The ∂F/∂λ column of the Jacobian could not be computed (e.g. a shot of its central
    /// differences failed), though the residual could.
    #[error("the d/dlambda column could not be computed at lambda = {lambda}: {reason}")]
    Column { lambda: f64, reason: String },
    /// (u, λ) lies outside the problem's domain for another reason.
    #[error("outside the problem's domain at lambda = {lambda}: {reason}")]
    Domain { lambda: f64, reason: String },
}

/// `Err(NonFinite)` unless every value is finite: what a residual or Jacobian checks before
/// it is used (`what` names it in the message).
pub fn finite(values: &[f64], what: &'static str, lambda: f64) -> Result<(), ProblemError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(ProblemError::NonFinite { what, lambda })
    }
}

/// What the spectrum of a solution is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpectrumKind {
    /// Eigenvalues of an equilibrium: stable when all have negative real part.
    Eigenvalues,
    /// Floquet multipliers of a periodic solution: stable inside the unit circle.
    Multipliers,
}

/// The stability spectrum of one solution.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    pub kind: SpectrumKind,
    pub values: Vec<Complex<f64>>,
    /// Number of unstable eigenvalues/multipliers.
    pub unstable: usize,
}

impl Spectrum {
    pub fn stable(&self) -> bool {
        self.unstable == 0
    }
}

/// A continuation problem.
pub trait Problem {
    /// Number of unknowns u (the parameter not counted).
    fn dim(&self) -> usize;
    /// F(u, λ), or why it cannot be evaluated there.
    fn residual(&self, u: &DVector<f64>, lambda: f64) -> Result<DVector<f64>, ProblemError>;
    /// [∂F/∂u | ∂F/∂λ], n × (n + 1), or why it cannot be evaluated there.
    fn jacobian(&self, u: &DVector<f64>, lambda: f64) -> Result<DMatrix<f64>, ProblemError>;
    /// The stability spectrum of a solution.
    fn spectrum(&self, u: &DVector<f64>, lambda: f64) -> Result<Spectrum, SpectrumError>;
    /// Region values: all > 0 while the solution lies in this problem's smooth piece.
    fn region(&self, _u: &DVector<f64>, _lambda: f64) -> Vec<f64> {
        Vec::new()
    }
    /// What region value `i` bounds, for the record of where a branch ended.
    fn region_name(&self, i: usize) -> &'static str {
        if i == 0 { "region" } else { "boundary" }
    }
    /// Region value `i` stops a branch short of where it ends (the problem is singular at
    /// the end itself): the branch ends where region[i] + offset reaches zero, extrapolated
    /// from its last points (see [`super::extrapolate::branch_end`]). `None`: the region
    /// value's own zero is the end.
    fn end_offset(&self, _i: usize) -> Option<f64> {
        None
    }
    /// The discrete event signature of a solution (a periodic orbit's sequence of events);
    /// a change marks a boundary point that the branch passes through.
    fn signature(&self, _u: &DVector<f64>, _lambda: f64) -> Vec<EventKind> {
        Vec::new()
    }
    /// Margins: continuous measures, positive, of how far a solution is from a change of
    /// its event signature that it approaches smoothly (e.g. a periodic orbit's min |v_rel|
    /// while its wall contact slips: a rolling phase appears where that reaches 0). Where
    /// bisection cannot locate such a change, the margin's zero extrapolated from the old
    /// side can.
    fn margins(&self, _u: &DVector<f64>, _lambda: f64) -> Vec<f64> {
        Vec::new()
    }
    /// What a figure draws of a solution besides (u, λ) (a periodic orbit's period and
    /// extremes), recorded in each [`Point`](super::Point) the loop makes, when the
    /// solution's evaluation is still at hand.
    fn measured(&self, _u: &DVector<f64>, _lambda: f64) -> Vec<f64> {
        Vec::new()
    }
    /// The problem's own test functions at a solution: a sign change of value `i` between
    /// two points is detected and located by the loop as [`Change::Test`]`(i)` (e.g. the
    /// codimension-2 points along a curve of bifurcations, see [`super::curves`]). A value
    /// that is not finite detects nothing.
    ///
    /// [`Change::Test`]: super::Change::Test
    fn test_functions(&self, _u: &DVector<f64>, _lambda: f64) -> Vec<f64> {
        Vec::new()
    }
    /// What test function `i` detects, for the record.
    fn test_name(&self, _i: usize) -> &'static str {
        "test"
    }
    /// Whether the loop's tests on the spectrum (Hopf, a real eigenvalue through 0, flip)
    /// apply. Not on a curve of bifurcations: its spectrum holds the critical eigenvalues on
    /// the boundary all along, where those tests would flicker with rounding.
    fn spectral_tests(&self) -> bool {
        true
    }
    /// Called with each point the loop records, before the next step: a problem that
    /// adapts to its branch (the border vectors of a minimally augmented system) does so
    /// here. The solution set must not change, only its description.
    fn adapt(&self, _u: &DVector<f64>, _lambda: f64) {}
    /// The matrix whose spectrum is the stability spectrum: the Jacobian of an equilibrium,
    /// the monodromy matrix of a periodic orbit. Used for the jump path between two sides.
    fn stability_matrix(&self, _u: &DVector<f64>, _lambda: f64) -> Option<DMatrix<f64>> {
        None
    }
}
