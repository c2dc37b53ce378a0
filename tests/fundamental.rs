//! Φ(t1, t0) from the variational equations and saltation matrices against central finite
//! differences of the flow map, across each kind of boundary. The flow map of the exact
//! Filippov system is smooth in z0 as long as the event sequence does not change (checked
//! by the helper), so the two must agree to the finite-difference accuracy: with rtol 1e-12
//! and a relative step 1e-5, noise/step ≈ 1e-7 and truncation ≈ 1e-10, hence 1e-6.

mod common;
use common::*;
use nalgebra::SVector;
use stickwhirl::dynamics::*;
use stickwhirl::model::*;

const AGREE: f64 = 1e-6;

fn stick_slip(omega: f64) -> Filippov<StickSlip, 2> {
    Filippov::exact(StickSlip {
        params: Params::leine2002(),
        omega,
    })
}

/// A state on (or near) the attracting stick-slip cycle, and the events that follow it.
fn settled(omega: f64) -> (SVector<f64, 2>, Vec<Event<2>>) {
    let sys = stick_slip(omega);
    let (out, _) = run(&sys, SVector::from([0.0, 0.5]), 300.0, &tight());
    let (_, events) = run(&sys, out.z, 20.0, &tight());
    (out.z, events)
}

#[test]
fn transversal_crossing_of_w_zero() {
    // At ω = 2 the cycle crosses w = 0 twice and never sticks (see stick_slip.rs).
    let (z0, _) = settled(2.0);
    let d = check_fundamental(
        &stick_slip(2.0),
        z0,
        8.0,
        &[EventKind::Crossing, EventKind::Crossing],
    );
    assert!(d < AGREE, "relative difference {d:e}");
}

#[test]
fn entry_into_stick() {
    let (z0, events) = settled(1.0);
    let start = events
        .iter()
        .find(|e| e.kind == EventKind::StickStart)
        .unwrap()
        .t;
    let d = check_fundamental(&stick_slip(1.0), z0, start + 0.1, &[EventKind::StickStart]);
    assert!(d < AGREE, "relative difference {d:e}");
}

#[test]
fn entry_into_and_exit_from_stick() {
    let (z0, events) = settled(1.0);
    let end = events
        .iter()
        .find(|e| e.kind == EventKind::StickEnd)
        .unwrap()
        .t;
    let d = check_fundamental(&stick_slip(1.0), z0, end + 0.5, &[EventKind::StickEnd]);
    assert!(d < AGREE, "relative difference {d:e}");
}

fn whirl(omega: f64) -> Filippov<WhirlPolar, 3> {
    Filippov::exact(WhirlPolar {
        params: Params::leine2002(),
        omega,
    })
}

#[test]
fn contact_start_and_end() {
    let z0 = SVector::from([0.8, 1.0, 0.5]);
    let d = check_fundamental(
        &whirl(1.5),
        z0,
        1.5,
        &[EventKind::ContactStart, EventKind::ContactEnd],
    );
    assert!(d < AGREE, "relative difference {d:e}");
}

#[test]
fn contact_start_and_end_stationary() {
    let sys = Filippov::exact(WhirlStationary {
        params: Params::leine2002(),
        omega: 1.5,
    });
    let z0 = sys.form.from_stationary(
        &whirl(1.5)
            .form
            .to_stationary(&SVector::from([0.8, 1.0, 0.5]), 0.3),
    );
    let d = check_fundamental(
        &sys,
        z0,
        1.5,
        &[EventKind::ContactStart, EventKind::ContactEnd],
    );
    assert!(d < AGREE, "relative difference {d:e}");
}

#[test]
fn entry_into_and_exit_from_rolling() {
    // Start rolling at r = 1.1 below the speed where rolling can hold: the rotor slips at
    // once, then rolls, then slips again.
    let sys = whirl(1.5);
    let (pre, _) = run(
        &sys,
        SVector::from([1.1, 0.0, -1.5 * 2.0 / 1.1]),
        0.1,
        &tight(),
    );
    let d = check_fundamental(
        &sys,
        pre.z,
        1.2,
        &[EventKind::RollStart, EventKind::RollEnd],
    );
    assert!(d < AGREE, "relative difference {d:e}");
}
