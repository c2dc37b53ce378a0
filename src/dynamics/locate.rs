//! Location of a switching surface within one step: a bracketing root finder on the dense
//! output, then Newton's method on the Runge–Kutta solution itself.
//!
//! The dense output is only of order 4, so a root of h(interpolant) is off the root of
//! h(numerical solution) by about the local error. Re-taking the step from its start with
//! the shortened size and correcting that size by Newton (dh/dt = ∇h·f at the end point)
//! puts the event on the 5th-order solution, with |h| at the level of rounding and the
//! event time accurate to a few ulps.

use super::filippov::Filippov;
use super::mode::{Mode, Surface};
use super::rk::{Dp5, Tangent};
use crate::model::Form;
use nalgebra::SVector;

/// A root of `f` in [a, b] given f(a) > 0 ≥ f(b), by the Illinois variant of regula falsi.
/// Returns a point at or just past the root (where f ≤ 0 if the iteration ended there).
pub fn bracket_root(
    f: &impl Fn(f64) -> f64,
    (mut a, mut fa): (f64, f64),
    (mut b, mut fb): (f64, f64),
) -> f64 {
    let mut side = 0i8;
    for _ in 0..80 {
        if fb == 0.0 || b - a <= 1e-14 * b.abs().max(1e-3) {
            break;
        }
        let mut c = (a * fb - b * fa) / (fb - fa);
        if !(c > a && c < b) {
            c = 0.5 * (a + b);
        }
        let fc = f(c);
        if fc > 0.0 {
            (a, fa) = (c, fc);
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        } else {
            (b, fb) = (c, fc);
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        }
    }
    b
}

/// Newton's method on the step size: re-step from (z0, tangent) with θh until
/// h(z(θh)) = 0. Returns (θ, z, tangent) at the event; the stepper's stages then describe
/// the shortened step.
#[allow(clippy::too_many_arguments)]
pub fn refine<F: Form<N>, const N: usize, const K: usize>(
    sys: &Filippov<F, N>,
    mode: Mode,
    surface: Surface,
    rk: &mut Dp5<N, K>,
    (z0, _z1): (&SVector<f64, N>, &SVector<f64, N>),
    tan0: Option<&Tangent<N, K>>,
    h: f64,
    theta: f64,
) -> (f64, SVector<f64, N>, Tangent<N, K>) {
    let mut theta = theta;
    let (mut z, mut tan) = rk.step(sys, mode, z0, tan0, theta * h);
    for _ in 0..6 {
        let value = sys.surface_value(mode, surface, &z);
        let rate = sys
            .surface_gradient(mode, surface, &z)
            .dot(rk.end_derivative());
        if value == 0.0 || !(rate.is_finite() && rate != 0.0) {
            break;
        }
        let next = (theta - value / (rate * h)).clamp(0.0, 1.0);
        if next == theta {
            break;
        }
        let converged = (next - theta).abs() <= 4.0 * f64::EPSILON;
        theta = next;
        (z, tan) = rk.step(sys, mode, z0, tan0, theta * h);
        if converged {
            break;
        }
    }
    (theta, z, tan)
}
