//! The Stick-slip Model's limit cycle (8.1): its event structure at several ω, Floquet
//! multipliers {1, 0} where it sticks, and the switch model converging to the exact
//! treatment as η → 0.

mod common;
use common::*;
use nalgebra::SVector;
use stickwhirl::dynamics::*;
use stickwhirl::model::*;

fn model(omega: f64) -> StickSlip {
    StickSlip {
        params: Params::leine2002(),
        omega,
    }
}

/// Tracks min w along a run from the dense output (64 points per step: the sampling error
/// of a smooth minimum is about ẅ (h/64)²/8 < 1e-9 for the steps taken here).
struct MinSpeed {
    omega: f64,
    from: f64,
    min: f64,
}

impl Observer<2> for MinSpeed {
    fn on_step(&mut self, s: &StepView<'_, 2>) {
        for k in 0..=64 {
            let t = s.t0 + (s.t1 - s.t0) * k as f64 / 64.0;
            if t >= self.from {
                self.min = self.min.min(s.at(t)[1] + self.omega);
            }
        }
    }
}

/// Settle onto the attracting cycle and return the state at a stick end, the period
/// (between consecutive stick ends) and min w over one period.
fn cycle(sys: &Filippov<StickSlip, 2>, opts: &Options) -> (SVector<f64, 2>, f64, f64) {
    let (out, _) = run(sys, SVector::from([0.0, 0.5]), 300.0, opts);
    let (_, events) = run(sys, out.z, 30.0, opts);
    let ends: Vec<_> = events
        .iter()
        .filter(|e| e.kind == EventKind::StickEnd)
        .collect();
    assert!(
        ends.len() >= 3,
        "the cycle does not stick: {:?}",
        kinds(&events)
    );
    let (a, b) = (ends[1], ends[2]);
    let mut tracker = MinSpeed {
        omega: sys.form.omega,
        from: 0.0,
        min: f64::INFINITY,
    };
    integrate(sys, 0.0, a.z, b.t - a.t, opts, &mut tracker).unwrap();
    (a.z, b.t - a.t, tracker.min)
}

#[test]
fn cycle_at_omega_1_sticks_and_has_multipliers_one_and_zero() {
    let sys = Filippov::exact(model(1.0));
    let opts = tight();
    let (z0, period, w_min) = cycle(&sys, &opts);
    let (out, events) = run(&sys, z0, period, &opts);
    let ks = kinds(&events);
    assert!(
        ks.contains(&EventKind::StickStart),
        "no stick phase: {ks:?}"
    );
    assert!(
        (out.z - z0).amax() < 1e-9,
        "not closed: {:?} vs {:?}",
        out.z,
        z0
    );
    // Multipliers of a 2×2 monodromy matrix: trace = λ1 + λ2, det = λ1 λ2.
    let (tr, det) = (out.phi.trace(), out.phi.determinant());
    eprintln!("period {period}, min w {w_min}, trace {tr}, det {det:e}");
    assert!((tr - 1.0).abs() < 1e-8, "trace {tr}");
    assert!(det.abs() < 1e-8, "det {det}");
    assert!(w_min < 0.0, "backward slip expected, min w = {w_min}");
}

/// Filippov's rule at w = 0, checked from the state at every event of the settled cycle:
/// the rotor sticks where the spring torque k_φ φ can be held by the static friction
/// (|k_φ φ| ≤ T_0), crosses where it cannot, and leaves stick where |k_φ φ| = T_0.
#[test]
fn filippov_rule_at_w_zero_holds_at_every_event() {
    let p = Params::leine2002();
    for omega in [0.5, 1.0, 2.0, 3.0] {
        let sys = Filippov::exact(model(omega));
        let (out, _) = run(&sys, SVector::from([0.0, 0.5]), 300.0, &tight());
        let (_, events) = run(&sys, out.z, 40.0, &tight());
        assert!(!events.is_empty(), "no events at omega = {omega}");
        for e in &events {
            let torque = (p.k_phi * e.z[0]).abs();
            match e.kind {
                EventKind::StickStart => assert!(torque <= p.t0, "stick with |k phi| = {torque}"),
                EventKind::Crossing => assert!(torque > p.t0, "crossing with |k phi| = {torque}"),
                EventKind::StickEnd => {
                    assert!((torque - p.t0).abs() < 1e-12, "stick end at {torque}")
                }
                k => panic!("unexpected event {k:?}"),
            }
        }
        let sticks = events
            .iter()
            .filter(|e| e.kind == EventKind::StickStart)
            .count();
        eprintln!(
            "omega = {omega}: {} events, {sticks} stick phases in 40 s",
            events.len()
        );
    }
}

/// At ω = 2 (the paper's Fig. 7a) the exact dynamics with Appendix C's values never sticks:
/// the cycle crosses w = 0 twice per period, because where w returns to 0 from below the
/// spring torque exceeds T_0.
#[test]
fn cycle_at_omega_2_crosses_without_sticking() {
    let sys = Filippov::exact(model(2.0));
    let (out, _) = run(&sys, SVector::from([0.0, 0.5]), 300.0, &tight());
    let (_, events) = run(&sys, out.z, 40.0, &tight());
    assert!(events.len() >= 10);
    assert!(
        events.iter().all(|e| e.kind == EventKind::Crossing),
        "{:?}",
        kinds(&events)
    );
}

/// The switch model's stick band |w| < η holds w at ±η instead of 0, which shifts the
/// stick phase and the cycle by O(η): the error of the period and of min w must shrink
/// linearly with η (observed order 1, the O(η²) term moving it by about η/|min w| < 0.2
/// at the largest η). The band must be narrower than the backward-slip dip
/// (|min w| ≈ 5.8e-3 at ω = 1): a wider band swallows the backward slip and the cycle
/// has another event structure (at η = 1e-2 it sticks inside the band at w ≈ +0.0026).
#[test]
fn switch_model_converges_at_first_order_in_eta() {
    let opts = tight();
    let (_, t_exact, w_exact) = cycle(&Filippov::exact(model(1.0)), &opts);
    let etas = [1e-3, 1e-4, 1e-5, 1e-6];
    let errors: Vec<(f64, f64)> = etas
        .iter()
        .map(|&eta| {
            let (_, t, w) = cycle(&Filippov::switch(model(1.0), eta), &opts);
            ((t - t_exact).abs(), (w - w_exact).abs())
        })
        .collect();
    eprintln!("exact: period {t_exact}, min w {w_exact}");
    for (eta, (et, ew)) in etas.iter().zip(&errors) {
        eprintln!("eta {eta:e}: period error {et:e}, min w error {ew:e}");
    }
    for k in 1..etas.len() {
        let order_t = (errors[k - 1].0 / errors[k].0).log10();
        let order_w = (errors[k - 1].1 / errors[k].1).log10();
        eprintln!("observed order: period {order_t:.3}, min w {order_w:.3}");
        assert!((order_t - 1.0).abs() < 0.1, "period order {order_t}");
        assert!((order_w - 1.0).abs() < 0.1, "min w order {order_w}");
    }
}

/// No chattering: where the cycle reaches w = 0 from below with the spring torque inside
/// [−T_0, T_0], it sticks for one unbroken phase (stick start, then stick end a finite
/// time later), never a zig-zag of crossings; one period has exactly three events.
#[test]
fn stick_phases_are_unbroken() {
    let sys = Filippov::exact(model(1.0));
    let (z0, period, _) = cycle(&sys, &tight());
    let (_, events) = run(&sys, z0, 5.5 * period, &tight());
    let ks = kinds(&events);
    for pair in events.windows(2) {
        if pair[0].kind == EventKind::StickStart {
            assert_eq!(pair[1].kind, EventKind::StickEnd, "{ks:?}");
            assert!(
                pair[1].t - pair[0].t > 0.1,
                "stick phase of {}",
                pair[1].t - pair[0].t
            );
        }
    }
    // Starting at a stick end: the start itself, then 3 per period.
    assert_eq!(events.len(), 1 + 3 * 5, "{ks:?}");
}

/// Checks at 32 dense-output points per step that a slipping rotor's speed w has the sign
/// of its mode: the Filippov solution slips backward only while w < 0.
struct SlipSign {
    omega: f64,
    worst: f64,
}

impl Observer<2> for SlipSign {
    fn on_step(&mut self, s: &StepView<'_, 2>) {
        for k in 0..=32 {
            let w = s.at(s.t0 + (s.t1 - s.t0) * k as f64 / 32.0)[1] + self.omega;
            let wrong = match s.mode.bit {
                Some(Friction::Slipping(Sign::Neg)) => w,
                Some(Friction::Slipping(Sign::Pos)) => -w,
                _ => 0.0,
            };
            self.worst = self.worst.max(wrong);
        }
    }
}

/// Just past the edge of the stick region (ω ≈ 0.742–0.76) the rotor reaches w = 0 with a
/// spring torque barely above T_0: it slips backward by 10⁻⁶–10⁻⁵ rad/s for 3–15 ms and
/// then sticks. That excursion can begin and end within one integration step right after
/// the crossing event; the integrator once missed its end, went on slipping "backward"
/// with w > 0, and produced a spurious motion that stuck only every third oscillation.
/// The Filippov solution is the period-1 cycle crossing → stick → stick end, whatever
/// the step and however shallow the backward slip: checked on the settled motion, sample
/// by sample and event by event.
#[test]
fn a_backward_slip_shorter_than_a_step_is_not_missed() {
    let p = Params::leine2002();
    // 0.7422889526 lies 5e-9 past the edge (P1a.1 = 0.7422889476), where the backward slip
    // is far too shallow to resolve.
    for omega in [0.7422889526, 0.745, 0.75, 0.755] {
        let sys = Filippov::exact(model(omega));
        let opts = tight();
        let (out, _) = run(&sys, SVector::from([0.0, 0.5]), 300.0, &opts);
        let mut check = SlipSign { omega, worst: 0.0 };
        integrate(&sys, 0.0, out.z, 40.0, &opts, &mut check).unwrap();
        // The dense output's own error (order 4) is far below 1e-9 rad/s here.
        assert!(
            check.worst < 1e-9,
            "omega = {omega}: slipping against the sign of w by {:e} rad/s",
            check.worst
        );
        let (_, events) = run(&sys, out.z, 40.0, &opts);
        let ks = kinds(&events);
        let first = ks.iter().position(|k| *k == EventKind::Crossing).unwrap();
        for (i, k) in ks[first..].iter().enumerate() {
            let expected = [
                EventKind::Crossing,
                EventKind::StickStart,
                EventKind::StickEnd,
            ][i % 3];
            assert_eq!(*k, expected, "omega = {omega}: events {ks:?}");
        }
        for e in &events {
            let torque = (p.k_phi * e.z[0]).abs();
            match e.kind {
                EventKind::StickStart => assert!(torque <= p.t0),
                EventKind::Crossing => assert!(torque > p.t0),
                _ => {}
            }
        }
        let sticks = ks.iter().filter(|k| **k == EventKind::StickStart).count();
        assert!(
            sticks >= 6,
            "omega = {omega}: {sticks} stick phases in 40 s"
        );
    }
}
