//! Parameter sensitivities ∂z(t)/∂p from the integrator against central finite differences
//! of the flow map in p, across each kind of event and through each sliding mode (stick,
//! pure rolling, both at once), for ω and the model parameters μ_b, T0, k_b, D (and a few
//! more where a model has no wall or no bit).
//!
//! The flow map is smooth in p while the event sequence does not change (checked by the
//! helper), so the two agree to the finite-difference accuracy. As for Φ (fundamental.rs):
//! rtol 1e-12 and a relative step 1e-5 give noise/step ≈ 1e-7 and a truncation error
//! ≈ (1e-5)² · |z'''| ≈ 1e-10, hence 1e-6 relative to max(1, max |∂z/∂p|).

mod common;
use common::*;
use nalgebra::SVector;
use stickwhirl::dynamics::*;
use stickwhirl::model::*;

const AGREE: f64 = 1e-6;

/// The parameters that act on the wall and the fluid, and ω.
const WALL: [&str; 5] = ["omega", "mu_b", "k_b", "D", "R_b"];
/// The parameters that act on the bit and the torsion, and ω.
const BIT: [&str; 5] = ["omega", "T0", "delta", "k_phi", "J"];
/// The five of the issue, for the full model.
const FIVE: [&str; 5] = ["omega", "mu_b", "T0", "k_b", "D"];

fn stick_slip(params: Params, omega: f64) -> Filippov<StickSlip, 2> {
    Filippov::exact(StickSlip { params, omega })
}

fn whirl(params: Params, omega: f64) -> Filippov<WhirlPolar, 3> {
    Filippov::exact(WhirlPolar { params, omega })
}

fn full_polar(params: Params, omega: f64) -> Filippov<FullPolar, 5> {
    Filippov::exact(FullPolar { params, omega })
}

fn full_stationary(params: Params, omega: f64) -> Filippov<FullStationary, 6> {
    Filippov::exact(FullStationary { params, omega })
}

/// A state on (or near) the attracting stick-slip cycle at ω, and the events that follow.
fn settled(omega: f64) -> (SVector<f64, 2>, Vec<Event<2>>) {
    let sys = stick_slip(Params::leine2002(), omega);
    let (out, _) = run(&sys, SVector::from([0.0, 0.5]), 300.0, &tight());
    let (_, events) = run(&sys, out.z, 20.0, &tight());
    (out.z, events)
}

fn event_time<const N: usize>(events: &[Event<N>], kind: EventKind) -> f64 {
    events.iter().find(|e| e.kind == kind).unwrap().t
}

#[test]
fn transversal_crossings_of_w_zero() {
    // At ω = 2 the cycle crosses w = 0 twice and never sticks.
    let (z0, _) = settled(2.0);
    let crossings = [EventKind::Crossing, EventKind::Crossing];
    let d = check_sensitivity(stick_slip, |_| z0, 2.0, 8.0, &crossings, &BIT);
    assert!(d < AGREE, "relative difference {d:e}");
}

#[test]
fn entry_into_stick_and_the_stick_phase() {
    let (z0, events) = settled(1.0);
    let t = event_time(&events, EventKind::StickStart) + 0.1;
    let d = check_sensitivity(stick_slip, |_| z0, 1.0, t, &[EventKind::StickStart], &BIT);
    assert!(d < AGREE, "relative difference {d:e}");
}

#[test]
fn exit_from_stick() {
    let (z0, events) = settled(1.0);
    let t = event_time(&events, EventKind::StickEnd) + 0.5;
    let expect = [EventKind::StickStart, EventKind::StickEnd];
    let d = check_sensitivity(stick_slip, |_| z0, 1.0, t, &expect, &BIT);
    assert!(d < AGREE, "relative difference {d:e}");
}

#[test]
fn contact_start_and_end() {
    let expect = [EventKind::ContactStart, EventKind::ContactEnd];
    let z0 = SVector::from([0.8, 1.0, 0.5]);
    let d = check_sensitivity(whirl, |_| z0, 1.5, 1.5, &expect, &WALL);
    assert!(d < AGREE, "relative difference {d:e}");
}

#[test]
fn contact_start_and_end_stationary() {
    let expect = [EventKind::ContactStart, EventKind::ContactEnd];
    let make = |params, omega| Filippov::exact(WhirlStationary { params, omega });
    let polar = whirl(Params::leine2002(), 1.5).form;
    let z0 = make(Params::leine2002(), 1.5)
        .form
        .from_stationary(&polar.to_stationary(&SVector::from([0.8, 1.0, 0.5]), 0.3));
    let d = check_sensitivity(make, |_| z0, 1.5, 1.5, &expect, &WALL);
    assert!(d < AGREE, "relative difference {d:e}");
}

#[test]
fn entry_into_and_exit_from_rolling() {
    // Start at r = 1.1 below the speed where rolling can hold: the rotor slips at once,
    // then rolls, then slips again.
    let (pre, _) = run(
        &whirl(Params::leine2002(), 1.5),
        SVector::from([1.1, 0.0, -1.5 * 2.0 / 1.1]),
        0.1,
        &tight(),
    );
    let expect = [EventKind::RollStart, EventKind::RollEnd];
    let d = check_sensitivity(whirl, |_| pre.z, 1.5, 1.2, &expect, &WALL);
    assert!(d < AGREE, "relative difference {d:e}");
}

/// A start that slips against the wall, rolls, and sticks at the bit on the way.
const START: [f64; 6] = [0.0, 1.05, -3.0, 0.0, 0.3, 0.0];

#[test]
fn full_model_across_contact_and_rolling() {
    let z0 = SVector::from(START);
    let d = check_sensitivity(
        full_stationary,
        |_| z0,
        5.0,
        1.5,
        &[EventKind::RollStart],
        &FIVE,
    );
    assert!(d < AGREE, "relative difference {d:e}");
}

/// In contact with Ω = 0 and w = 0 (the start φ̇ = −ω moves with ω) the rotor sticks at
/// the bit and rolls on the wall at once, until the spring torque reaches T0 at
/// t = T0/(k_φ ω) = 0.1 s; the run goes on past that exit.
#[test]
fn through_the_double_sliding_mode_and_out_of_it() {
    let start = |omega: f64| SVector::from([1.2, 0.0, 0.0, 0.0, -omega]);
    let sys = full_polar(Params::leine2002(), 2.0);
    let mode = sys.initial_mode(&start(2.0));
    assert!(mode.stick() && mode.pure_rolling(), "{mode:?}");
    let d = check_sensitivity(full_polar, start, 2.0, 0.3, &[EventKind::StickEnd], &FIVE);
    assert!(d < AGREE, "relative difference {d:e}");
}
