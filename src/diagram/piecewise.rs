//! An equilibrium branch of the Filippov system through its boundary points: it is
//! continued in one mode until the solution reaches a switching surface of that mode; the
//! Filippov rule of `dynamics` chooses the mode on the other side, and the branch goes on
//! from the located boundary point in the new mode ([`into_next_piece`], a switching rule
//! of the diagram engine), with the Jacobians of both sides recorded there ([`junction`]).

use crate::continuation::equilibrium::Equilibrium;
use crate::continuation::palc::tangent;
use crate::continuation::{Point, Problem, Spectrum};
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

fn to_s<const N: usize>(u: &DVector<f64>) -> SVector<f64, N> {
    SVector::from_iterator(u.iter().copied())
}

fn join<const N: usize>(z: &SVector<f64, N>, omega: f64) -> DVector<f64> {
    DVector::from_iterator(N + 1, z.iter().copied().chain([omega]))
}

/// The switching rule at a boundary point `end` of an equilibrium branch of `make` in
/// `mode`, where its region value `index` reached zero: the mode the Filippov rule of
/// `dynamics` chooses on the other side, and the tangent of the branch there, oriented into
/// the new piece (its region values that are ≈ 0 at `end` grow along it). `None` where the
/// new piece has no tangent at `end`.
pub fn into_next_piece<F: Form<N>, M: Fn(f64) -> Filippov<F, N> + Copy, const N: usize>(
    make: M,
    mode: Mode,
    index: usize,
    end: &Point,
) -> Option<(Mode, DVector<f64>)> {
    let zb = to_s::<N>(&end.u);
    let sys = make(end.lambda);
    let surface = *sys.surfaces(mode).as_slice().get(index)?;
    let next_mode = sys.transition(mode, surface, &zb);
    let next = Equilibrium::new(make, next_mode, &zb, end.lambda);
    let x = join(&zb, end.lambda);
    let tn = tangent(&next, &x, &end.tangent).ok()?;
    let grows = |t: &DVector<f64>| {
        let xp = &x + t * 1e-7;
        let (up, lp) = (xp.rows(0, N).into_owned(), xp[N]);
        let now = next.region(&end.u, end.lambda);
        let later = next.region(&up, lp);
        now.iter()
            .zip(&later)
            .filter(|(a, _)| a.abs() < 1e-6)
            .all(|(a, b)| b > a)
    };
    Some((next_mode, if grows(&tn) { tn } else { -tn }))
}

/// The junction at the boundary point `end` (region value `index`) where the branch of
/// `make` in `mode` passes into the next piece: both sides' Jacobians, spectra and
/// tangents there.
pub fn junction<F: Form<N>, M: Fn(f64) -> Filippov<F, N> + Copy, const N: usize>(
    make: M,
    mode: Mode,
    index: usize,
    end: &Point,
) -> Option<Junction<N>> {
    let (next_mode, tn) = into_next_piece(make, mode, index, end)?;
    let zb = to_s::<N>(&end.u);
    let problem = Equilibrium::new(make, mode, &zb, end.lambda);
    let next = Equilibrium::new(make, next_mode, &zb, end.lambda);
    let before = problem.spectrum(&end.u, end.lambda).ok()?;
    let after = next.spectrum(&end.u, end.lambda).ok()?;
    let jacobian = |p: &Equilibrium<F, N, M>| {
        DMatrix::from_column_slice(N, N, p.field_jacobian(&zb, end.lambda).as_slice())
    };
    Some(Junction {
        z: zb,
        omega: end.lambda,
        next_mode,
        j_minus: jacobian(&problem),
        j_plus: jacobian(&next),
        before,
        after,
        omega_rate_before: end.tangent[N],
        omega_rate_after: tn[N],
        tangent_before: end.tangent.clone(),
        tangent_after: tn,
    })
}
