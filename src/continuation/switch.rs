//! Branch switching: where a branch born at a located bifurcation starts, by the
//! bifurcation's type. These are the problem-independent halves of the switching rules
//! ([`super::engine::Rules`]): the rules of a system choose which problem the new branch
//! is posed in, these find its first point and direction.
//! - a branch point: the other branch, along the null direction of the Jacobian that the
//!   branch it was found on does not take ([`other_branch`]);
//! - a Hopf point: the small cycle of [`super::hopf::cycle_start`];
//! - a flip: the doubled orbit, displaced along the eigenvector of the multiplier −1
//!   ([`flip_start`]).

use super::palc::Point;
use super::problem::Problem;
use super::spectrum::eigenvalues;
use nalgebra::{DMatrix, DVector};

/// A start of a branch: a point (u, λ) near it and the direction of its first step.
#[derive(Clone, Debug, PartialEq)]
pub struct Start {
    pub u: DVector<f64>,
    pub lambda: f64,
    pub tangent: DVector<f64>,
}

/// The other branch through a branch point `at` on a branch whose tangent there is
/// `along`: the kernel of [∂F/∂u | ∂F/∂λ] is two-dimensional at a simple branch point, and
/// the other branch leaves along the kernel vector orthogonal to `along`'s projection on
/// it. That is its tangent for a symmetric (pitchfork) branch point; for an asymmetric one
/// it is a direction between the two branches, off which the corrector still reaches the
/// other branch unless the two are nearly tangent (the engine then recognises the branch
/// it fell back onto as a known one). The start is one step `h` along it, off the branch
/// point itself, where the bordered system is singular. `None` when the kernel is not two
/// -dimensional to within `1e-6` of the largest singular value (not a simple branch point).
pub fn other_branch<P: Problem>(p: &P, at: &Point, along: &DVector<f64>, h: f64) -> Option<Start> {
    let j = p.jacobian(&at.u, at.lambda).ok()?;
    let n = j.ncols();
    // The kernel of J is the eigenspace of JᵀJ for its two smallest eigenvalues.
    let eig = (j.transpose() * &j).symmetric_eigen();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let largest = eig.eigenvalues[order[n - 1]].max(f64::MIN_POSITIVE);
    if n < 3 || eig.eigenvalues[order[1]] > 1e-12 * largest {
        return None;
    }
    let (e1, e2) = (
        eig.eigenvectors.column(order[0]).into_owned(),
        eig.eigenvectors.column(order[1]).into_owned(),
    );
    let own = (&e1 * e1.dot(along) + &e2 * e2.dot(along)).normalize();
    let other = [e1, e2]
        .into_iter()
        .map(|e| &e - &own * own.dot(&e))
        .max_by(|a, b| a.norm().total_cmp(&b.norm()))?
        .normalize();
    let x = DVector::from_iterator(n, at.u.iter().copied().chain([at.lambda])) + &other * h;
    Some(Start {
        u: x.rows(0, n - 1).into_owned(),
        lambda: x[n - 1],
        tangent: other,
    })
}

/// The start of the period-doubled orbit at a located flip `at` of a periodic orbit posed
/// as u = (z0, T) on the section z\[k\] = c: the monodromy matrix `phi` there has a real
/// multiplier −1 whose eigenvector v, moved along the flow `f` (the field at z0) onto the
/// section, is the direction in which the doubled orbit grows (period 2T). The period-1
/// orbit run twice solves the doubled problem too, so the direction is made orthogonal
/// to that branch's tangent (z′, 2T′, λ′), and the corrector's hyperplane does not meet
/// it near the flip. The start is `h` along that direction. `None` without a real
/// multiplier within 1e-3 of −1, or where the flow is tangent to the section.
pub fn flip_start(
    phi: &DMatrix<f64>,
    f: &DVector<f64>,
    k: usize,
    at: &Point,
    h: f64,
) -> Option<Start> {
    let n = phi.nrows();
    let mu = eigenvalues(phi)
        .ok()?
        .into_iter()
        .filter(|m| m.im.abs() < 1e-8 && (m.re + 1.0).abs() < 1e-3)
        .min_by(|a, b| (a.re + 1.0).abs().total_cmp(&(b.re + 1.0).abs()))?;
    let v = super::hopf::eigenvector(phi, mu)?.map(|c| c.re);
    if f[k].abs() < 1e-12 {
        return None;
    }
    let v = &v - f * (v[k] / f[k]);
    let base = DVector::from_iterator(
        n + 2,
        (0..n)
            .map(|i| at.tangent[i])
            .chain([2.0 * at.tangent[n], at.tangent[n + 1]]),
    )
    .normalize();
    let t0 = DVector::from_iterator(n + 2, v.iter().copied().chain([0.0, 0.0]));
    let t0 = (&t0 - &base * base.dot(&t0)).normalize();
    let u = DVector::from_iterator(
        n + 1,
        (0..=n).map(|i| if i < n { at.u[i] } else { 2.0 * at.u[n] } + h * t0[i]),
    );
    Some(Start {
        u,
        lambda: at.lambda + h * t0[n + 1],
        tangent: t0,
    })
}
