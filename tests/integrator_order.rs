//! Order of accuracy of the Dormand–Prince stepper and of the adaptive driver, on a smooth
//! problem whose solution is known in closed form.
//!
//! With δ = 0 the Stick-slip Model (8.1) slipping forward (w = ω + φ̇ > 0) is
//! J φ̈ = −k_φ φ − T_0, and for J = k_φ = 1 (the paper's values) that is a harmonic
//! oscillator about φ = −T_0: φ(t) = −T_0 + A cos t + B sin t with A = φ(0) + T_0,
//! B = φ̇(0), and fundamental matrix Φ(t) = [[cos t, sin t], [−sin t, cos t]]. With ω = 10
//! and |φ̇| ≤ √(A² + B²) < 1 the rotor speed stays above 9, far from the switching surface
//! w = 0, so the mode never changes.
//!
//! Errors are measured in the Euclidean (Frobenius for Φ) norm, which a rotation leaves
//! unchanged: in the max norm the error's direction, which turns with h, would shift the
//! observed order by up to log2 √2 = 0.5 and hide the method's own behaviour.
//!
//! Fixed steps h = 2π/n, n = 16, 32, 64, 128:
//! * the global error of the state and of Φ at t = 2π. On this linear problem one DP5 step
//!   is multiplication by its stability polynomial R(hA), R(z) = Σ_{k≤5} z^k/k! + z⁶/600,
//!   and A has eigenvalues ±i, so the error is exactly |R(ih)ⁿ − 1| |z(0) − z*| for the
//!   state and √2 |R(ih)ⁿ − 1| for Φ. That closed form is checked to 1e-3 relative: the
//!   rounding accumulated over ≤ 128 steps (≲ 1e-13 absolute) is below 3e-4 of the smallest
//!   error (≈ 3.5e-10). From R(z) − e^z = (1/600 − 1/720) z⁶ + O(z⁷) the error is
//!   2π h⁵/3600 + O(h⁶): the observed orders log2(e(h)/e(h/2)) the closed form predicts are
//!   5.05, 5.01, 5.00, so ±0.3 of 5 is a bound the theory guarantees, not a fitted one.
//! * the dense output at θ = 0.37 of every step. Its local error, against the exact
//!   solution through the step's own start point, isolates the continuous extension, which
//!   is of order 4: local error O(h⁵), so the largest local error over the steps shrinks with
//!   order 5 (± the same 0.3). Against the exact solution from t = 0 it also carries the
//!   O(h⁵) global error, so it must shrink with order at least 4.
//!
//! The adaptive driver `integrate` with rtol = atol = tol ∈ {1e-6, 1e-8, 1e-10}: DP5 with
//! local extrapolation and step control on its 4th-order estimate has a global error
//! proportional to tol (steps h ∝ tol^{1/5}, local error of the 5th-order result
//! ∝ h⁶ ∝ tol^{6/5}, number of steps ∝ tol^{−1/5}). The error at t = 2π of the state and of
//! Φ (Φ is part of the error norm), each in the max norm, must be below 100 tol: a constant
//! of tolerance proportionality of at most 100 over one period.

mod common;
use common::dp5_stability;
use nalgebra::{Complex, SMatrix, SVector};
use std::f64::consts::PI;
use stickwhirl::dynamics::rk::{Dp5, Tangent};
use stickwhirl::dynamics::*;
use stickwhirl::model::*;

const OMEGA: f64 = 10.0;
const Z0: [f64; 2] = [0.3, 0.5];
const STEPS: [usize; 4] = [16, 32, 64, 128];
/// Theory bound on the spread of the observed order (see the module comment).
const ORDER_SLACK: f64 = 0.3;
/// The error against its closed form: rounding over the run (see the module comment).
const CLOSED_FORM: f64 = 1e-3;
const THETA: f64 = 0.37;

fn params() -> Params {
    Params::leine2002().with("delta", 0.0).unwrap()
}

fn system() -> Filippov<StickSlip, 2> {
    let p = params();
    assert_eq!(
        (p.j, p.k_phi),
        (1.0, 1.0),
        "the closed form below assumes J = k_phi = 1"
    );
    Filippov::exact(StickSlip {
        params: p,
        omega: OMEGA,
    })
}

fn slipping_forward() -> Mode {
    Mode {
        bit: Some(Friction::Slipping(Sign::Pos)),
        wall: None,
    }
}

/// The exact solution (φ, φ̇) at time t from (φ0, φ̇0) at time 0.
fn exact_from(z0: &SVector<f64, 2>, t: f64) -> SVector<f64, 2> {
    let t0 = params().t0;
    let (a, b) = (z0[0] + t0, z0[1]);
    let (s, c) = t.sin_cos();
    SVector::from([-t0 + a * c + b * s, -a * s + b * c])
}

fn exact(t: f64) -> SVector<f64, 2> {
    exact_from(&SVector::from(Z0), t)
}

/// The fundamental matrix Φ(t, 0): a rotation.
fn rotation(t: f64) -> SMatrix<f64, 2, 2> {
    let (s, c) = t.sin_cos();
    SMatrix::<f64, 2, 2>::new(c, s, -s, c)
}

/// |R(ih)ⁿ − 1|: the global error over [0, 2π] of n DP5 steps of size h = 2π/n on
/// z' = A z with A² = −I, per unit of |z(0) − z*|, from the stability polynomial
/// R(z) = 1 + z + z²/2 + z³/6 + z⁴/24 + z⁵/120 + z⁶/600.
fn closed_form_error(n: usize) -> f64 {
    let r = dp5_stability(Complex::new(0.0, 2.0 * PI / n as f64));
    (r.powu(n as u32) - 1.0).norm()
}

/// Errors of one fixed-step run over [0, 2π] with n steps.
struct Errors {
    state: f64,
    phi: f64,
    /// Largest dense-output error against the exact solution from t = 0.
    dense: f64,
    /// Largest dense-output error against the exact solution from the step's start.
    dense_local: f64,
}

fn fixed_step_run(n: usize) -> Errors {
    let sys = system();
    let mode = slipping_forward();
    let h = 2.0 * PI / n as f64;
    let mut rk = Dp5::<2>::default();
    let mut z = SVector::from(Z0);
    let mut tan = Tangent::<2>::start();
    let (mut dense, mut dense_local): (f64, f64) = (0.0, 0.0);
    for i in 0..n {
        let t = i as f64 * h;
        rk.prepare(&sys, mode, &z, Some(&tan));
        let (z1, tan1) = rk.step(&sys, mode, &z, Some(&tan), h);
        let zd = rk.dense(&z, &z1, h, THETA);
        dense = dense.max((zd - exact(t + THETA * h)).norm());
        dense_local = dense_local.max((zd - exact_from(&z, THETA * h)).norm());
        rk.accept();
        z = z1;
        tan = tan1;
        assert!(z[1] + OMEGA > 0.0, "left the forward-slip region");
    }
    let t = 2.0 * PI;
    Errors {
        state: (z - exact(t)).norm(),
        phi: (tan.phi - rotation(t)).norm(),
        dense,
        dense_local,
    }
}

/// Observed orders log2(e(h)/e(h/2)) of successive halvings.
fn orders(e: &[f64]) -> Vec<f64> {
    e.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b
}

#[test]
fn fixed_steps_converge_with_order_five_and_dense_output_with_order_four() {
    let runs: Vec<Errors> = STEPS.iter().map(|&n| fixed_step_run(n)).collect();
    let pick = |f: fn(&Errors) -> f64| runs.iter().map(f).collect::<Vec<f64>>();
    let (state, phi) = (pick(|e| e.state), pick(|e| e.phi));
    let (dense, dense_local) = (pick(|e| e.dense), pick(|e| e.dense_local));
    let closed: Vec<f64> = STEPS.iter().map(|&n| closed_form_error(n)).collect();
    let [a, b] = [Z0[0] + params().t0, Z0[1]];
    let amplitude = a.hypot(b);

    let list = |v: &[f64], digits: usize| {
        v.iter()
            .map(|x| format!("{x:.digits$e}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    eprintln!(
        "n {STEPS:?}, closed form |R(ih)^n - 1| {}",
        list(&closed, 4)
    );
    for (what, e) in [
        ("state", &state),
        ("Phi", &phi),
        ("dense", &dense),
        ("dense, local", &dense_local),
    ] {
        eprintln!("{what:12} errors {}  orders {:.3?}", list(e, 3), orders(e));
    }

    for (i, &n) in STEPS.iter().enumerate() {
        let d = relative(state[i], closed[i] * amplitude);
        let dp = relative(phi[i], closed[i] * 2f64.sqrt());
        eprintln!("n = {n}: relative difference from the closed form: state {d:.1e}, Phi {dp:.1e}");
        assert!(
            d < CLOSED_FORM,
            "n = {n}: state error {} vs closed form, {d:e}",
            state[i]
        );
        assert!(
            dp < CLOSED_FORM,
            "n = {n}: Phi error {} vs closed form, {dp:e}",
            phi[i]
        );
    }
    for (what, e) in [
        ("state", &state),
        ("Phi", &phi),
        ("dense, local", &dense_local),
    ] {
        let o = orders(e);
        for &p in &o {
            assert!(
                (p - 5.0).abs() <= ORDER_SLACK,
                "{what}: observed order {p} (all {o:?})"
            );
        }
    }
    let o = orders(&dense);
    for &p in &o {
        assert!(p >= 4.0, "dense output: observed order {p} (all {o:?})");
    }
}

#[test]
fn adaptive_error_is_proportional_to_the_tolerance() {
    let sys = system();
    let t_end = 2.0 * PI;
    for tol in [1e-6, 1e-8, 1e-10] {
        // h_max above the period, so that the step size is set by the error control alone.
        let opts = Options {
            rtol: tol,
            atol: tol,
            h_max: 10.0,
            ..Options::default()
        };
        let out = integrate(&sys, 0.0, SVector::from(Z0), t_end, &opts, &mut NoObserver)
            .expect("integration succeeds");
        assert_eq!(out.t, t_end);
        assert_eq!(out.mode, slipping_forward());
        assert_eq!(out.stats.events, 0, "no boundary is reached");
        let e_state = (out.z - exact(t_end)).amax();
        let e_phi = (out.phi - rotation(t_end)).amax();
        eprintln!(
            "tol {tol:e}: {} steps ({} rejected), error state {e_state:.3e} ({:.2} tol), Phi {e_phi:.3e} ({:.2} tol)",
            out.stats.steps,
            out.stats.rejected,
            e_state / tol,
            e_phi / tol
        );
        assert!(
            e_state < 100.0 * tol,
            "state error {e_state:e} at tol {tol:e}"
        );
        assert!(e_phi < 100.0 * tol, "Phi error {e_phi:e} at tol {tol:e}");
    }
}
