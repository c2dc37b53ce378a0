//! Following an equilibrium branch of the Filippov system through its boundary points:
//! continue in one mode until the solution reaches a switching surface of that mode, let
//! the Filippov rule of `dynamics` choose the mode on the other side, and go on from the
//! located boundary point in the new mode, recording the Jacobians of both sides there.

use crate::continuation::equilibrium::Equilibrium;
use crate::continuation::palc::tangent;
use crate::continuation::{Branch, Problem, Settings, Spectrum, StopReason, continue_branch};
use crate::dynamics::{Filippov, Mode};
use crate::model::Form;
use nalgebra::{DMatrix, DVector, SVector};

/// A boundary point between two smooth pieces.
#[derive(Clone, Debug)]
pub struct Junction<const N: usize> {
    pub z: SVector<f64, N>,
    pub omega: f64,
    pub next_mode: Mode,
    /// Mode Jacobians on the two sides at the junction.
    pub j_minus: DMatrix<f64>,
    pub j_plus: DMatrix<f64>,
    pub before: Spectrum,
    pub after: Spectrum,
    /// dω/ds on the two sides: opposite signs mean the branch turns back at the junction.
    pub omega_rate_before: f64,
    pub omega_rate_after: f64,
    /// Unit tangents (u, ω) of the two pieces at the junction.
    pub tangent_before: DVector<f64>,
    pub tangent_after: DVector<f64>,
}

/// One smooth piece of a piecewise branch.
#[derive(Clone, Debug)]
pub struct Piece<const N: usize> {
    pub mode: Mode,
    pub branch: Branch,
    /// How the piece ended, if at a boundary point.
    pub junction: Option<Junction<N>>,
}

fn to_s<const N: usize>(u: &DVector<f64>) -> SVector<f64, N> {
    SVector::from_iterator(u.iter().copied())
}

fn join<const N: usize>(z: &SVector<f64, N>, omega: f64) -> DVector<f64> {
    DVector::from_iterator(N + 1, z.iter().copied().chain([omega]))
}

/// Follow from `(z0, ω0)` in `mode`, direction `t0`, through at most `max_pieces` pieces,
/// each run watched by `watch`.
#[allow(clippy::too_many_arguments)]
pub fn follow<F: Form<N>, M: Fn(f64) -> Filippov<F, N> + Copy, const N: usize>(
    make: M,
    mut mode: Mode,
    z0: SVector<f64, N>,
    omega0: f64,
    t0: DVector<f64>,
    settings: &Settings,
    max_pieces: usize,
    watch: &super::Watch,
) -> Vec<Piece<N>> {
    let (mut z, mut omega, mut t) = (z0, omega0, t0);
    let mut pieces = Vec::new();
    for _ in 0..max_pieces {
        let problem = Equilibrium::new(make, mode, &z, omega);
        let u = DVector::from_column_slice(z.as_slice());
        let branch = continue_branch(&problem, &u, omega, &t, settings, &mut watch.observer());
        let StopReason::Boundary { index, .. } = branch.stop else {
            pieces.push(Piece {
                mode,
                branch,
                junction: None,
            });
            break;
        };
        let end = branch.points.last().expect("a boundary point").clone();
        let zb = to_s::<N>(&end.u);
        let sys = make(end.lambda);
        let surface = sys.surfaces(mode).as_slice()[index];
        let next_mode = sys.transition(mode, surface, &zb);
        let next = Equilibrium::new(make, next_mode, &zb, end.lambda);
        let x = join(&zb, end.lambda);
        let Ok(mut tn) = tangent(&next, &x, &end.tangent) else {
            pieces.push(Piece {
                mode,
                branch,
                junction: None,
            });
            break;
        };
        // Go into the new piece: its region values that are ≈ 0 here must grow along tn.
        let grows = |t: &DVector<f64>| {
            let xp = &x + t * 1e-7;
            let (up, lp) = (xp.rows(0, N).into_owned(), xp[N]);
            let now = next.region(&DVector::from_column_slice(zb.as_slice()), end.lambda);
            let later = next.region(&up, lp);
            now.iter()
                .zip(&later)
                .filter(|(a, _)| a.abs() < 1e-6)
                .all(|(a, b)| b > a)
        };
        if !grows(&tn) {
            tn = -tn;
        }
        let (Ok(before), Ok(after)) = (
            problem.spectrum(&end.u, end.lambda),
            next.spectrum(&end.u, end.lambda),
        ) else {
            pieces.push(Piece {
                mode,
                branch,
                junction: None,
            });
            break;
        };
        let junction = Junction {
            z: zb,
            omega: end.lambda,
            next_mode,
            j_minus: DMatrix::from_column_slice(
                N,
                N,
                problem.field_jacobian(&zb, end.lambda).as_slice(),
            ),
            j_plus: DMatrix::from_column_slice(
                N,
                N,
                next.field_jacobian(&zb, end.lambda).as_slice(),
            ),
            before,
            after,
            omega_rate_before: end.tangent[N],
            omega_rate_after: tn[N],
            tangent_before: end.tangent.clone(),
            tangent_after: tn.clone(),
        };
        pieces.push(Piece {
            mode,
            branch,
            junction: Some(junction),
        });
        (z, omega, t, mode) = (zb, end.lambda, tn, next_mode);
    }
    pieces
}
