//! The event locator (`dynamics::locate`) against things that cannot be wrong the same way.
//!
//! The searches run on value functions h(θ) with known roots, standing for a surface's
//! value on a step's dense output (θ ∈ [0, 1] of the step): a polynomial, a cosine, a
//! parabola dipping below zero between the samples θ = 1/3, 2/3, 1, and one only touching
//! zero (a double root). Their tolerance is the bracketing's own: [`bracket_root`] stops
//! once its bracket is below 1e-14 |θ|, and returns the bracket's end past the root.
//!
//! The refinement is checked twice: on an exact flow (Newton converges quadratically, to
//! the rounding of h over its rate), and on the Dormand–Prince step itself, on the
//! Stick-slip Model's harmonic oscillator of tests/integrator_order.rs, where the step's
//! solution is known in closed form: the refined event time must be the root of that
//! closed form to rounding, and off the exact event time by the method's local error,
//! which shrinks with order 6.

mod common;
use common::dp5_stability;
use nalgebra::{Complex, SVector};
use std::f64::consts::PI;
use stickwhirl::dynamics::locate::{Crossing, Restep, Watch, bracket_root, hidden_dip, refine};
use stickwhirl::dynamics::mode::{Surface, SurfaceKind};
use stickwhirl::dynamics::rk::{Dp5, Tangent};
use stickwhirl::dynamics::*;
use stickwhirl::model::*;

/// bracket_root's stopping rule: a bracket below 1e-14 |θ| (θ ≥ 1e-3 here).
const BRACKET: f64 = 1e-14;

const SLIP: Surface = Surface {
    contact: ContactId::Bit,
    kind: SurfaceKind::SlipZero,
};
const GAP: Surface = Surface {
    contact: ContactId::Wall,
    kind: SurfaceKind::Gap,
};
const ROLL: Surface = Surface {
    contact: ContactId::Wall,
    kind: SurfaceKind::SlipZero,
};

/// A watch list of `surfaces`, all armed (inside the mode, value h(0) at the step start).
fn armed(surfaces: &[Surface], value: impl Fn(Surface, f64) -> f64) -> Watch {
    Watch::of(
        surfaces,
        |s| value(s, 0.0),
        |_| panic!("no rate asked of an armed surface"),
    )
}

/// The first crossing of a single surface with values `h(θ)` over a step of size 1.
fn single(h: impl Fn(f64) -> f64) -> Option<Crossing> {
    armed(&[SLIP], |_, t| h(t)).first_crossing(1.0, |_, t| h(t))
}

fn samples(v: impl Fn(f64) -> f64) -> [(f64, f64); 4] {
    [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0].map(|t| (t, v(t)))
}

/// Illinois regula falsi ends just past the root (where f ≤ 0), within its stopping rule,
/// and fast: its order is 1.44 (Dowell & Jarratt 1971), where plain regula falsi keeps one
/// end of the bracket on a convex or concave f and converges only linearly. From an error
/// of 0.1 to 1e-14 at order 1.44 takes log 14/log 1.44 ≈ 7 evaluations (8 measured for
/// both); the bound 16 leaves room for the first steps before the superlinear regime, and
/// is far below the 80 a stalled bracket runs into.
#[test]
fn bracket_root_ends_just_past_the_root() {
    let check = |f: fn(f64) -> f64, root: f64, (a, b): (f64, f64)| {
        let calls = std::cell::Cell::new(0);
        let counted = |x: f64| {
            calls.set(calls.get() + 1);
            f(x)
        };
        let found = bracket_root(&counted, (a, f(a)), (b, f(b)));
        assert!(
            found >= root && found - root <= BRACKET * found,
            "{found} against {root}"
        );
        assert!(calls.get() <= 16, "{} evaluations for {root}", calls.get());
    };
    // Concave and convex, so that either end of the bracket would stall plain regula falsi.
    check(|x| 2.0 - x * x * x, 2f64.cbrt(), (1.0, 2.0));
    check(|x| (-x).exp() - 0.5, 2f64.ln(), (0.0, 1.0));
}

#[test]
fn an_armed_surface_is_found_at_its_analytic_root() {
    // A cubic crossing between the samples 2/3 and 1, and a cosine between 1/3 and 2/3.
    let cubic = |t: f64| (0.8 - t) * (1.0 + t * t);
    let c = single(cubic).expect("the cubic's crossing");
    assert!((c.theta - 0.8).abs() <= BRACKET, "{c:?}");
    assert!(c.armed && c.surface == SLIP);
    let cosine = |t: f64| (PI * t).cos();
    let c = single(cosine).expect("the cosine's crossing");
    assert!((c.theta - 0.5).abs() <= BRACKET, "{c:?}");
    // A surface that stays positive over the step is not reached.
    assert_eq!(single(|t: f64| 1.0 + t * t), None);
}

#[test]
fn of_several_crossings_the_first_is_picked() {
    // One surface crossed three times (θ = 1/6, 1/2, 5/6): the first.
    let c = single(|t: f64| (3.0 * PI * t).cos()).expect("a crossing");
    assert!((c.theta - 1.0 / 6.0).abs() <= BRACKET, "{c:?}");

    // Three surfaces: SLIP crossed at 0.45, GAP dipped into at 0.2 (and left at 0.3, all
    // samples positive), ROLL crossed at 0.8. The earliest is neither first nor last.
    let value = |s: Surface, t: f64| {
        if s == SLIP {
            0.45 - t
        } else if s == GAP {
            (t - 0.25) * (t - 0.25) - 0.0025
        } else {
            0.8 - t
        }
    };
    let all = [SLIP, GAP, ROLL];
    let c = armed(&all, value)
        .first_crossing(1.0, value)
        .expect("a crossing");
    assert_eq!(c.surface, GAP);
    assert!((c.theta - 0.2).abs() <= BRACKET, "{c:?}");
    let c = armed(&[ROLL, SLIP], value)
        .first_crossing(1.0, value)
        .expect("a crossing");
    assert_eq!(c.surface, SLIP);
    assert!((c.theta - 0.45).abs() <= BRACKET, "{c:?}");
}

#[test]
fn a_hidden_dip_with_two_crossings_inside_one_step_is_found() {
    // (θ − 1/2)² − 1/100: below zero on (0.4, 0.6) only, positive at every sample, so a
    // sign check at the step's ends (or at 1/3 and 2/3) sees nothing.
    let dip = |t: f64| (t - 0.5) * (t - 0.5) - 0.01;
    assert!(samples(dip).iter().all(|&(_, v)| v > 0.0));
    let c = single(dip).expect("the dip");
    assert!((c.theta - 0.4).abs() <= BRACKET, "{c:?}");
    // The same right after the start: (θ − 0.1)² − 10⁻⁴, below zero on (0.09, 0.11).
    let early = |t: f64| (t - 0.1) * (t - 0.1) - 1e-4;
    let c = single(early).expect("the early dip");
    assert!((c.theta - 0.09).abs() <= BRACKET, "{c:?}");
}

#[test]
fn hidden_dip_is_no_dip_when_the_minimum_stays_positive_or_the_start_is_left() {
    let above = |t: f64| (t - 0.5) * (t - 0.5) + 1e-6;
    assert_eq!(hidden_dip(&above, &samples(above)), None);
    // Just after an event on the surface: the value starts at rounding level and grows.
    let leaving = |t: f64| 1e-16 + t * t;
    assert_eq!(hidden_dip(&leaving, &samples(leaving)), None);
    // Still falling at the end of the step: the next step's business.
    let falling = |t: f64| 1.0 - t;
    assert_eq!(hidden_dip(&falling, &samples(falling)), None);
}

/// A tangential (double) root: (θ − c)² − δ. For δ > 0 the surface is crossed twice, at
/// c ∓ √δ, and the first is found down to δ = 10⁻²⁰ (a penetration lasting 2·10⁻¹⁰ of the
/// step: the golden-section search closes to 10⁻¹³). The root is well conditioned: h has
/// slope 2√δ there and rounding ~10⁻¹⁶ δ, so the error is the bracket's 1e-14. For δ ≤ 0
/// the surface is touched or missed but not crossed, and nothing is reported.
#[test]
fn a_tangential_double_root_is_a_crossing_only_if_it_is_penetrated() {
    let c = 0.55;
    for delta in [1e-4, 1e-8, 1e-12, 1e-16, 1e-20] {
        let touch = |t: f64| (t - c) * (t - c) - delta;
        let found = single(touch).unwrap_or_else(|| panic!("δ = {delta}: no crossing"));
        let root = c - delta.sqrt();
        assert!(
            (found.theta - root).abs() <= BRACKET,
            "δ = {delta}: {found:?}"
        );
    }
    for delta in [0.0, -1e-20] {
        assert_eq!(
            single(|t: f64| (t - c) * (t - c) - delta),
            None,
            "δ = {delta}"
        );
    }
}

#[test]
fn a_surface_just_left_is_watched_through_its_divided_difference() {
    // Just left (h(0) = 0, unarmed) at the rate dh/dt = 0.5, over a step of size 2:
    // h(θ) = 0.5·2·θ(1 − θ/0.3) comes back to zero at θ = 0.3, a root a sign check cannot
    // see (h(0) = 0 is not above zero).
    let (rate, step) = (0.5, 2.0);
    let excursion = |_: Surface, t: f64| rate * step * t * (1.0 - t / 0.3);
    let watch = Watch::of(&[SLIP], |_| 0.0, |_| rate);
    let c = watch.first_crossing(step, excursion).expect("the return");
    assert!((c.theta - 0.3).abs() <= BRACKET, "{c:?}");
    assert!(!c.armed, "the surface was not armed");
    // Left for good: not found again.
    let away = |_: Surface, t: f64| t * (1.0 + t);
    assert_eq!(watch.first_crossing(step, away), None);
    // Not left (dh/dt ≤ 0 at the start): not watched in this step at all.
    let on = Watch::of(&[SLIP], |_| 0.0, |_| -rate);
    assert_eq!(on.first_crossing(step, excursion), None);
}

#[test]
fn a_surface_is_armed_once_a_step_ends_inside_the_mode() {
    let mut watch = Watch::of(&[SLIP], |_| 0.0, |_| 0.0);
    let falling = |_: Surface, t: f64| 0.2 - 0.5 * t;
    assert_eq!(
        watch.first_crossing(1.0, falling),
        None,
        "unarmed, not left"
    );
    watch.advance_to(|_| 0.2);
    let c = watch.first_crossing(1.0, falling).expect("armed now");
    assert!((c.theta - 0.4).abs() <= BRACKET && c.armed, "{c:?}");
}

/// The exact flow of x'' = −x from x = 1, as a step of size `size` from t = 0, with the
/// surface h = x − 1/2 (reached at t = π/3), counting the steps re-taken.
struct CosineFlow {
    size: f64,
    t: f64,
    steps: usize,
}

impl Restep for CosineFlow {
    fn restep(&mut self, theta: f64) {
        self.t = theta * self.size;
        self.steps += 1;
    }
    fn value_and_rate(&self) -> (f64, f64) {
        (self.t.cos() - 0.5, -self.t.sin())
    }
}

/// Newton on θ from a guess 10⁻³ off (far worse than the dense output's): quadratic
/// convergence reaches the event in at most four corrections (10⁻³ → 10⁻⁶ → 10⁻¹² →
/// rounding), where a first-order iteration would not be within 10⁻⁵ after the six
/// allowed. The event time is then off π/3 by the rounding of cos t − 1/2 (≈ 1 ulp of 1/2)
/// over the rate sin(π/3) ≈ 0.87 and the rounding of θ·size: within 4 ulps of π/3.
#[test]
fn refine_on_an_exact_flow_converges_quadratically_to_the_event_time() {
    let size = 1.5;
    let exact = PI / 3.0;
    let mut flow = CosineFlow {
        size,
        t: 0.0,
        steps: 0,
    };
    let theta = refine(exact / size + 1e-3, size, &mut flow);
    let t = theta * size;
    assert!(
        (t - exact).abs() <= 4.0 * f64::EPSILON * exact,
        "{t} against {exact}"
    );
    assert_eq!(flow.t, t, "the last step re-taken is the one at the event");
    assert!(flow.steps <= 5, "{} steps: not quadratic", flow.steps);
}

/// The Stick-slip Model with δ = 0, slipping forward, is a harmonic oscillator about
/// φ = −T0 (tests/integrator_order.rs): from φ + T0 = cos t0, φ̇ = −sin t0 the rotor speed
/// is w = ω − sin t, which reaches the surface w = 0 at t* = asin ω.
fn oscillator(omega: f64) -> Filippov<StickSlip, 2> {
    let params = Params::leine2002().with("delta", 0.0).unwrap();
    assert_eq!(
        (params.j, params.k_phi),
        (1.0, 1.0),
        "J = k_phi = 1 assumed"
    );
    Filippov::exact(StickSlip { params, omega })
}

/// The root σ of w on one DP5 step of size σ from (φ + T0, φ̇) = (a, b). On z' = A z with
/// A² = −I one step is R(σA) = Re R(iσ) I + Im R(iσ) A, R the stability polynomial, so
/// φ̇ after it is Re R(iσ) b − Im R(iσ) a. Bisection to the last bit.
fn dp5_event_size(omega: f64, (a, b): (f64, f64), (mut lo, mut hi): (f64, f64)) -> f64 {
    let w = |s: f64| {
        let r = dp5_stability(Complex::new(0.0, s));
        omega + r.re * b - r.im * a
    };
    assert!(w(lo) > 0.0 && w(hi) < 0.0);
    loop {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            return hi;
        }
        if w(mid) > 0.0 { lo = mid } else { hi = mid }
    }
}

/// The locator on the Dormand–Prince step: from t0 = π/4 one step of size σ/0.6 that
/// reaches w = 0 after σ (ω = sin(t0 + σ)). The refined event must be the root of the
/// step's own solution (its closed form above) to rounding — the rounding of w ≈ 1e-16
/// over its rate cos(t0 + σ) ≥ 0.55, bound 1e-15 — with |h| at rounding there.
///
/// Against the exact event it is off by the 5th-order solution's local error over the
/// rate: from Re, Im (R(iσ) − e^{iσ}) = −σ⁶/3600, σ⁷/5040 (+ O(σ⁸)) the error in φ̇ is
/// −b σ⁶/3600 − a σ⁷/5040 with a = −b = cos t0, order 6 in σ. Over σ = 0.2, 0.1, 0.05 the
/// observed orders must be 6 ± 0.3: the σ⁷ term shifts them by log2((1 − 0.71σ)/(1 −
/// 0.36σ)) ≥ −0.12 and the rate by log2(cos(t0 + σ/2)/cos(t0 + σ)) ≤ 0.2, partly cancelling
/// (+0.08 at most); rounding (1e-16) is 4e-5 of the smallest error (4e-12).
#[test]
fn refine_puts_the_event_on_the_dormand_prince_solution() {
    let mode = Mode {
        bit: Some(Friction::Slipping(Sign::Pos)),
        wall: None,
    };
    let t0 = PI / 4.0;
    let (a, b) = (t0.cos(), -t0.sin());
    let z0 = SVector::from([-Params::leine2002().t0 + a, b]);
    let mut errors = vec![];
    for sigma in [0.2, 0.1, 0.05] {
        let omega = (t0 + sigma).sin();
        let sys = oscillator(omega);
        let step = sigma / 0.6;
        let mut rk = Dp5::<2>::default();
        let tan0 = Tangent::<2>::start();
        rk.prepare(&sys, mode, &z0, Some(&tan0));
        let (z1, _) = rk.step(&sys, mode, &z0, Some(&tan0), step);
        let watch = Watch::new(&sys, mode, &z0);
        let event = watch
            .locate(&sys, mode, &mut rk, (&z0, &z1), Some(&tan0), step)
            .expect("the event");
        assert_eq!(event.surface, SLIP);
        assert!(!event.back);
        let at = event.theta * step;
        let closed = dp5_event_size(omega, (a, b), (0.5 * sigma, step));
        assert!(
            (at - closed).abs() <= 1e-15,
            "σ = {sigma}: {at} against {closed}"
        );
        let residual = sys.surface_value(mode, SLIP, &event.z);
        assert!(
            residual.abs() <= 4.0 * f64::EPSILON,
            "σ = {sigma}: h = {residual:e}"
        );
        errors.push((at - (omega.asin() - t0)).abs());
    }
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!((order - 6.0).abs() <= 0.3, "order {order:.3}: {errors:?}");
    }
}
