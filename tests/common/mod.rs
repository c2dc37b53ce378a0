//! Shared helpers of the integration tests.
#![allow(dead_code)]

use nalgebra::{Complex, SMatrix, SVector};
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

/// The system at perturbed parameters: `params` and ω with `param` moved by `delta`.
pub fn perturbed(params: &Params, omega: f64, param: Param, delta: f64) -> (Params, f64) {
    if param == Param::OMEGA {
        return (*params, omega + delta);
    }
    let value = params.fields()[param.index()].1;
    let p = params
        .with(param.name(), value + delta)
        .expect("a small perturbation stays valid");
    (p, omega)
}

/// The total derivative d z(t_end)/dp of a run from `start(ω)` of the system `make(params,
/// ω)`, by central differences with step `rel_step`·max(|p|, 1), checking that both
/// perturbed runs have the event sequence of the unperturbed one.
#[allow(clippy::too_many_arguments)]
pub fn parameter_fd<F: Form<N>, const N: usize>(
    make: &impl Fn(Params, f64) -> Filippov<F, N>,
    start: &impl Fn(f64) -> SVector<f64, N>,
    params: &Params,
    omega: f64,
    param: Param,
    t_end: f64,
    opts: &Options,
    rel_step: f64,
) -> SVector<f64, N> {
    let value = stickwhirl::model::coefs::values(params, omega)[param.index()];
    let eps = rel_step * value.abs().max(1.0);
    let shot = |delta: f64| {
        let (p, w) = perturbed(params, omega, param, delta);
        run(&make(p, w), start(w), t_end, opts)
    };
    let (_, reference) = run(&make(*params, omega), start(omega), t_end, opts);
    let ((op, ep), (om, em)) = (shot(eps), shot(-eps));
    for (e, side) in [(&ep, "+"), (&em, "-")] {
        assert_eq!(
            kinds(e),
            kinds(&reference),
            "event sequence changed under {side}perturbation of {}",
            param.name()
        );
    }
    (op.z - om.z) / (2.0 * eps)
}

/// ∂z(t_end)/∂p from the integrator's sensitivities (plus Φ·dz0/dp where the start moves
/// with ω) against [`parameter_fd`], for each parameter named, for a run whose event log
/// must contain each of `expect` (in order, as a subsequence). Returns the largest
/// relative difference, max |exact − FD| / max(1, max |FD|), as for Φ.
pub fn check_sensitivity<F: Form<N>, const N: usize>(
    make: impl Fn(Params, f64) -> Filippov<F, N>,
    start: impl Fn(f64) -> SVector<f64, N>,
    omega: f64,
    t_end: f64,
    expect: &[EventKind],
    names: &[&str],
) -> f64 {
    let opts = tight();
    let params = Params::leine2002();
    let set = ParamSet::parse(&names.join(",")).unwrap();
    let sys = make(params, omega);
    let z0 = start(omega);
    let mut rec = Recorder::new(Record::Nothing);
    let out = integrate_with_sensitivity(&sys, 0.0, z0, t_end, &opts, &set, &mut rec)
        .expect("integration succeeds");
    let ks = kinds(&rec.events);
    let mut it = ks.iter();
    for e in expect {
        assert!(
            it.any(|k| k == e),
            "expected {e:?} in the event sequence {ks:?}"
        );
    }
    eprintln!("events {ks:?}");
    let mut worst: f64 = 0.0;
    for &param in set.as_slice() {
        let mut exact = out.sensitivity.get(param).unwrap();
        if param == Param::OMEGA {
            // The start may move with ω (a start on w = 0 does): its part goes through Φ.
            let h = 1e-3;
            let dz0 = (start(omega + h) - start(omega - h)) / (2.0 * h);
            exact += out.phi * dz0;
        }
        let fd = parameter_fd(&make, &start, &params, omega, param, t_end, &opts, 1e-5);
        let d = rel_diff(&exact, &fd);
        eprintln!(
            "d/d{}: exact {:?}\n        FD    {:?}\n  relative difference {d:e}",
            param.name(),
            exact.as_slice(),
            fd.as_slice()
        );
        worst = worst.max(d);
    }
    worst
}

/// The stability polynomial of the Dormand–Prince 5(4) pair's 5th-order solution,
/// R(z) = 1 + z + z²/2 + z³/6 + z⁴/24 + z⁵/120 + z⁶/600: one step of size h on z' = A z is
/// multiplication by R(hA).
pub fn dp5_stability(z: Complex<f64>) -> Complex<f64> {
    let coeffs = [
        1.0,
        1.0,
        0.5,
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 120.0,
        1.0 / 600.0,
    ];
    coeffs
        .iter()
        .rev()
        .fold(Complex::new(0.0, 0.0), |acc, &c| acc * z + c)
}
