//! Shared helpers of the integration tests.
#![allow(dead_code)]

use nalgebra::{SMatrix, SVector};
use stickwhirl::dynamics::*;
use stickwhirl::model::*;

/// Tight tolerances for finite-difference checks of Φ: the flow map's numerical noise
/// (about the tolerance) divided by the difference step must stay far below 1e-6.
pub fn tight() -> Options {
    Options {
        rtol: 1e-12,
        atol: 1e-14,
        ..Options::default()
    }
}

/// Run and keep the events.
pub fn run<F: Form<N>, const N: usize>(
    sys: &Filippov<F, N>,
    z0: SVector<f64, N>,
    t_end: f64,
    opts: &Options,
) -> (Outcome<N>, Vec<Event<N>>) {
    let mut rec = Recorder::new(Record::Nothing);
    let out = integrate(sys, 0.0, z0, t_end, opts, &mut rec).expect("integration succeeds");
    (out, rec.events)
}

/// The sequence of event kinds of a run.
pub fn kinds<const N: usize>(events: &[Event<N>]) -> Vec<EventKind> {
    events.iter().map(|e| e.kind).collect()
}

/// Central finite differences of the flow map z0 ↦ z(t_end), checking that every
/// perturbed run has the same event sequence as the unperturbed one.
pub fn flow_jacobian_fd<F: Form<N>, const N: usize>(
    sys: &Filippov<F, N>,
    z0: SVector<f64, N>,
    t_end: f64,
    opts: &Options,
    rel_step: f64,
) -> SMatrix<f64, N, N> {
    let (_, events) = run(sys, z0, t_end, opts);
    let reference = kinds(&events);
    let mut j = SMatrix::<f64, N, N>::zeros();
    for c in 0..N {
        let eps = rel_step * z0[c].abs().max(1.0);
        let mut zp = z0;
        zp[c] += eps;
        let mut zm = z0;
        zm[c] -= eps;
        let (op, ep) = run(sys, zp, t_end, opts);
        let (om, em) = run(sys, zm, t_end, opts);
        assert_eq!(
            kinds(&ep),
            reference,
            "event sequence changed under +perturbation of z[{c}]"
        );
        assert_eq!(
            kinds(&em),
            reference,
            "event sequence changed under -perturbation of z[{c}]"
        );
        j.set_column(c, &((op.z - om.z) / (2.0 * eps)));
    }
    j
}

/// max |A − B| / max(1, max |B|).
pub fn rel_diff<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, M>,
    b: &SMatrix<f64, N, M>,
) -> f64 {
    (a - b).amax() / b.amax().max(1.0)
}

/// Φ from the integrator against finite differences of the flow map, for a run whose
/// event log must contain each of `expect` (in order, as a subsequence).
pub fn check_fundamental<F: Form<N>, const N: usize>(
    sys: &Filippov<F, N>,
    z0: SVector<f64, N>,
    t_end: f64,
    expect: &[EventKind],
) -> f64 {
    let opts = tight();
    let (out, events) = run(sys, z0, t_end, &opts);
    let ks = kinds(&events);
    let mut it = ks.iter();
    for e in expect {
        assert!(
            it.any(|k| k == e),
            "expected {e:?} in the event sequence {ks:?}"
        );
    }
    let fd = flow_jacobian_fd(sys, z0, t_end, &opts, 1e-5);
    let d = rel_diff(&out.phi, &fd);
    eprintln!(
        "events {ks:?}\nPhi = {}\nFD = {}\nrelative difference {d:e}",
        out.phi, fd
    );
    d
}

/// A param set with one field changed.
pub fn params_with(field: &str, value: f64) -> Params {
    Params::leine2002().with(field, value).unwrap()
}
