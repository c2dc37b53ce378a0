//! The full Stick-slip Whirl Model (9.1): the same trajectory integrated in polar and in
//! stationary coordinates agrees (a second method for every piece of the full model,
//! events included); Φ against finite differences for a full-model run with contact and
//! rolling; and the double sliding mode, stick and pure rolling at once.

mod common;
use common::*;
use nalgebra::SVector;
use stickwhirl::dynamics::*;
use stickwhirl::model::*;

fn forms(omega: f64) -> (Filippov<FullPolar, 5>, Filippov<FullStationary, 6>) {
    let params = Params::leine2002();
    (
        Filippov::exact(FullPolar { params, omega }),
        Filippov::exact(FullStationary { params, omega }),
    )
}

/// A start that slips against the wall, rolls, and sticks at the bit on the way.
const START: [f64; 6] = [0.0, 1.05, -3.0, 0.0, 0.3, 0.0];

#[test]
fn polar_and_stationary_trajectories_agree() {
    let (polar, stationary) = forms(5.0);
    let zs = SVector::from(START);
    let zp = polar.form.from_stationary(&START);
    let (op, ep) = run(&polar, zp, 10.0, &tight());
    let (os, es) = run(&stationary, zs, 10.0, &tight());
    eprintln!("polar events {:?}", kinds(&ep));
    assert_eq!(kinds(&ep), kinds(&es));
    assert!(
        kinds(&ep).contains(&EventKind::RollStart),
        "{:?}",
        kinds(&ep)
    );
    let dt = ep
        .iter()
        .zip(&es)
        .map(|(a, b)| (a.t - b.t).abs())
        .fold(0.0, f64::max);
    let back = polar
        .form
        .from_stationary(&stationary.form.to_stationary(&os.z, 0.0));
    let dz = (back - op.z).amax() / op.z.amax();
    eprintln!("max event-time difference {dt:e}, relative end-state difference {dz:e}");
    // Both runs carry rtol = 1e-12 local errors over ~1e4 steps: 1e-8 bounds their global
    // difference with room for the error growth of this stable motion.
    assert!(dt < 1e-8, "event times differ by {dt:e}");
    assert!(dz < 1e-8, "end states differ by {dz:e}");
}

#[test]
fn fundamental_matrix_of_the_full_model_across_contact_and_rolling() {
    let (polar, _) = forms(5.0);
    let z0 = polar.form.from_stationary(&START);
    let d = check_fundamental(&polar, z0, 1.5, &[EventKind::RollStart]);
    assert!(d < 1e-6, "relative difference {d:e}");
}

/// In contact with Ω = 0 and w = 0 both relative velocities vanish: the rotor sticks at the
/// bit and rolls on the wall at once. The 2×2 closure must hold ẇ = 0 and v̇_rel = 0 with
/// friction values within their bounds: with Ω = w = 0 the fluid torque vanishes, the
/// Ω-equation of (9.1) gives F_bT = m_a r Ω̇ = 0, and the bit must hold the spring torque
/// alone, T_f = k_φ φ. Since φ̇ = −ω in stick, that torque reaches T_0 at exactly
/// t = T_0 / (k_φ ω): the stick must end there, with w = 0 and Ω = 0 held until then.
#[test]
fn stick_and_pure_rolling_at_once() {
    let omega = 2.0;
    let (polar, _) = forms(omega);
    let p = Params::leine2002();
    let z0 = SVector::from([1.2, 0.0, 0.0, 0.0, -omega]);
    let mode = polar.initial_mode(&z0);
    assert!(mode.stick() && mode.pure_rolling(), "{mode:?}");
    let cl = polar.closure(mode, &z0);
    let rates = polar.form.slip_rates(&z0, &polar.field(mode, &z0));
    assert!(
        rates[0].abs() < 1e-14 && rates[1].abs() < 1e-14,
        "{rates:?}"
    );
    assert!(cl.t_f.abs() < 1e-14 && cl.f_bt.abs() < 1e-14, "{cl:?}");
    let (_, events) = run(&polar, z0, 3.0, &tight());
    let first = &events[0];
    assert_eq!(first.kind, EventKind::StickEnd, "{:?}", kinds(&events));
    let t_exit = p.t0 / (p.k_phi * omega);
    assert!(
        (first.t - t_exit).abs() < 1e-12,
        "stick ended at {} instead of {t_exit}",
        first.t
    );
    assert!(
        (first.z[4] + omega).abs() < 1e-15 && first.z[2].abs() < 1e-12,
        "{:?}",
        first.z
    );
    assert!(first.before.pure_rolling(), "{:?}", first.before);
}

/// A shot of P4 near ω = 0.42654, where the branch past its section tangency ends: with Φ
/// carried, the run reaches the friction limit of a rolling contact and only touches it, so
/// the wall's stick limit and slip surface hand the state back and forth without time
/// advancing. That is Zeno behaviour and fails at once with its reason; before it was
/// recognised, each round counted as a step and the shot failed only after `max_steps`
/// (200 000 here, seconds per shot and 40 s of Fig. 9).
#[test]
fn touching_the_friction_limit_of_rolling_fails_at_once_as_zeno() {
    let omega = 0.4265379428025916;
    let sys = Filippov::exact(FullPolar {
        params: Params::leine2002(),
        omega,
    });
    let z0 = SVector::from([
        1.014514677531107,
        1.8994224197012548e-8,
        -0.8408708455666364,
        -1.0115408715476826,
        0.0,
    ]);
    let period = 1.167580171358018;
    let opts = Options {
        rtol: 1e-11,
        atol: 1e-13,
        max_steps: 200_000,
        variational: true,
        ..Options::default()
    };
    let mut rec = Recorder::new(Record::Nothing);
    let err = integrate(&sys, 0.0, z0, period, &opts, &mut rec).expect_err("a Zeno loop");
    let IntegrationError::Zeno { t, count } = err else {
        panic!("expected Zeno, got {err}");
    };
    let at_once: Vec<_> = rec.events.iter().filter(|e| e.t == t).collect();
    eprintln!(
        "Zeno at t = {t} after {count} returns; {} events in all, {} at t: {:?}",
        rec.events.len(),
        at_once.len(),
        at_once.iter().map(|e| e.kind).collect::<Vec<_>>()
    );
    assert!(count <= 9, "{count}");
    assert!(at_once.len() <= 2 * count, "{}", at_once.len());
    assert!(rec.events.len() < 100, "{}", rec.events.len());
    // Without Φ the same shot steps past the limit (its steps differ: Φ's error is
    // controlled as well) and completes the period.
    let plain = Options {
        variational: false,
        ..opts
    };
    let out = integrate(&sys, 0.0, z0, period, &plain, &mut NoObserver).expect("plain shot");
    assert_eq!(out.t, period);
}
