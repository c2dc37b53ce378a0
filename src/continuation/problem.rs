//! A continuation problem is data: a residual F(u, λ) = 0 over unknowns u and one parameter
//! λ, its Jacobian, the stability spectrum of a solution, and the *region* of the smooth
//! piece the problem is posed on (values that stay > 0 while the solution is in it; one
//! reaching 0 marks a boundary point of the non-smooth system).

use super::spectrum::SpectrumError;
use crate::dynamics::EventKind;
use nalgebra::{Complex, DMatrix, DVector};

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
    /// F(u, λ).
    fn residual(&self, u: &DVector<f64>, lambda: f64) -> DVector<f64>;
    /// [∂F/∂u | ∂F/∂λ], n × (n + 1).
    fn jacobian(&self, u: &DVector<f64>, lambda: f64) -> DMatrix<f64>;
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
    /// The matrix whose spectrum is the stability spectrum: the Jacobian of an equilibrium,
    /// the monodromy matrix of a periodic orbit. Used for the jump path between two sides.
    fn stability_matrix(&self, _u: &DVector<f64>, _lambda: f64) -> Option<DMatrix<f64>> {
        None
    }
}
