//! Periodic orbits by shooting, on a problem with a closed-form answer and on the
//! stick-slip cycle.
//!
//! The Hopf normal form ẋ = λx − y − x r², ẏ = x + λy − y r² has, for λ > 0, the cycle
//! r = √λ with period 2π and multipliers {1, e^{−4πλ}} (the radial rate −2λ over one
//! period). It is written as a `Form` without contacts, so it runs through the same
//! Filippov integrator and shooting problem as the model.

use nalgebra::{DVector, SVector};
use stickwhirl::continuation::periodic::Periodic;
use stickwhirl::continuation::{Problem, Quiet, Settings, StopReason, continue_branch};
use stickwhirl::diagram::Watch;
use stickwhirl::diagram::fig7::figure7;
use stickwhirl::diagram::periodic_branches::{PeriodicSettings, settle_on_section};
use stickwhirl::dynamics::*;
use stickwhirl::model::coefs::{Coef, Mixed};
use stickwhirl::model::*;

#[derive(Clone, Copy)]
struct HopfNormalForm {
    params: Params,
    lambda: f64,
}

impl Form<2> for HopfNormalForm {
    const NAMES: [&'static str; 2] = ["x", "y"];
    const CONTACTS: Contacts = Contacts {
        bit: false,
        wall: false,
    };
    fn params(&self) -> &Params {
        &self.params
    }
    fn omega(&self) -> f64 {
        self.lambda
    }
    /// λ is the form's ω, so that it is the continuation parameter and its sensitivity
    /// is the ω sensitivity.
    fn derivative_in<P: Coef, D: Mixed<P>>(
        &self,
        p: &Coefs<P>,
        z: &SVector<D, 2>,
        _: &Closure<D>,
    ) -> SVector<D, 2> {
        let r2 = z[0] * z[0] + z[1] * z[1];
        SVector::from([
            z[0] * p.omega - z[1] - z[0] * r2,
            z[0] + z[1] * p.omega - z[1] * r2,
        ])
    }
    fn rotor_speed_in<P: Coef, D: Mixed<P>>(&self, _: &Coefs<P>, _: &SVector<D, 2>) -> D {
        D::one()
    }
    fn radius<D: Scalar>(&self, z: &SVector<D, 2>) -> D {
        (z[0] * z[0] + z[1] * z[1]).sqrt()
    }
    fn slip_velocity_in<P: Coef, D: Mixed<P>>(&self, _: &Coefs<P>, _: &SVector<D, 2>) -> D {
        D::zero()
    }
    fn slip_rates_in<P: Coef, D: Mixed<P>>(
        &self,
        _: &Coefs<P>,
        _: &SVector<D, 2>,
        _: &SVector<D, 2>,
    ) -> [D; 2] {
        [D::zero(), D::zero()]
    }
    fn from_stationary(&self, s: &[f64; 6]) -> SVector<f64, 2> {
        SVector::from([s[0], s[1]])
    }
    fn to_stationary(&self, z: &SVector<f64, 2>, _: f64) -> [f64; 6] {
        [z[0], z[1], 0.0, 0.0, 0.0, 0.0]
    }
}

fn opts() -> Options {
    Options {
        rtol: 1e-12,
        atol: 1e-14,
        ..Options::default()
    }
}

/// The direction up in λ and the settings of a run along the normal form's cycles
/// (λ ∈ [0.05, 0.6]).
fn up_in_lambda() -> (DVector<f64>, Settings) {
    let mut t = DVector::zeros(4);
    t[3] = 1.0;
    let s = Settings {
        ds: 0.02,
        ds_max: 0.05,
        lambda_min: 0.05,
        lambda_max: 0.6,
        newton_tol: 1e-10,
        ..Settings::default()
    };
    (t, s)
}

#[test]
fn hopf_normal_form_cycles_by_shooting() {
    let params = Params::leine2002();
    let make = move |lambda| Filippov::exact(HopfNormalForm { params, lambda });
    // Section y = 0 (crossed upwards at x > 0); start off the exact cycle.
    let problem = Periodic::new(make, (1, 0.0), opts());
    let u0 = DVector::from_vec(vec![0.5, 0.0, 6.0]);
    let (t, s) = up_in_lambda();
    let b = continue_branch(&problem, &u0, 0.25, &t, &s, &mut Quiet);
    assert!(b.points.len() > 10, "{:?}", b.stop);
    for p in &b.points {
        let l = p.lambda;
        // Radius and period to the integration accuracy (rtol 1e-12 over one period).
        assert!(
            (p.u[0] - l.sqrt()).abs() < 1e-9,
            "r = {} at lambda {l}",
            p.u[0]
        );
        assert!(
            (p.u[2] - 2.0 * std::f64::consts::PI).abs() < 1e-9,
            "T = {}",
            p.u[2]
        );
        let mut mu: Vec<f64> = p.spectrum.values.iter().map(|m| m.norm()).collect();
        mu.sort_by(f64::total_cmp);
        let expect = (-4.0 * std::f64::consts::PI * l).exp();
        assert!(
            (mu[0] - expect).abs() < 1e-8 * expect.max(1e-3),
            "multiplier {} vs {expect}",
            mu[0]
        );
        assert!((mu[1] - 1.0).abs() < 1e-9, "trivial multiplier {}", mu[1]);
        assert!(p.spectrum.stable());
    }
}

/// A shot that fails ends the branch with its reason: the Hopf normal form's cycles,
/// continued up in λ with the model undefined (λ NaN in the form) above λ = 0.4, stop at
/// 0.4 with the corrector's failure, whose message is the integrator's, from the shot
/// (or from a shot of the ω column's central differences, 1e-6 further).
#[test]
fn a_failed_shot_ends_the_branch_with_the_integrators_reason() {
    let params = Params::leine2002();
    let make = move |lambda: f64| {
        let lambda = if lambda > 0.4 { f64::NAN } else { lambda };
        Filippov::exact(HopfNormalForm { params, lambda })
    };
    let u0 = DVector::from_vec(vec![0.5, 0.0, 2.0 * std::f64::consts::PI]);
    let (t, s) = up_in_lambda();
    for column in [OmegaColumn::CentralDifferences, OmegaColumn::Sensitivity] {
        let problem = Periodic::new(make, (1, 0.0), with_column(column));
        let b = continue_branch(&problem, &u0, 0.25, &t, &s, &mut Quiet);
        let StopReason::CorrectorFailed { lambda, message } = &b.stop else {
            panic!("{:?}", b.stop);
        };
        eprintln!("{column:?}: stopped at lambda = {lambda}: {message}");
        assert!(
            *lambda <= 0.4 && *lambda > 0.4 - 2e-6,
            "stopped at {lambda}"
        );
        assert!(message.contains("shot failed at lambda = 0.4"), "{message}");
        assert!(message.contains("the state became non-finite"), "{message}");
        assert!(b.points.len() > 5, "{}", b.points.len());
    }
}

/// The stick-slip cycle at ω = 1 by shooting agrees with the cycle found by simulation
/// (a second method: the time between consecutive stick ends), and has multipliers {1, 0}.
#[test]
fn stick_slip_cycle_by_shooting_matches_simulation() {
    let p = Params::leine2002();
    let make = move |omega| Filippov::exact(StickSlip { params: p, omega });
    let (z0, period) = settle_on_section(
        &make(1.0),
        SVector::from([0.0, 0.5]),
        300.0,
        (1, 0.0),
        &opts(),
    )
    .unwrap();
    let problem = Periodic::new(make, (1, 0.0), opts());
    let mut t = DVector::zeros(4);
    t[3] = 1.0;
    let s = Settings {
        max_steps: 1,
        newton_tol: 1e-10,
        ..PeriodicSettings::default().continuation
    };
    let b = continue_branch(
        &problem,
        &DVector::from_vec(vec![z0[0], z0[1], period]),
        1.0,
        &t,
        &s,
        &mut Quiet,
    );
    let p0 = &b.points[0];
    assert!((p0.lambda - 1.0).abs() < 1e-12);
    // 6.31632025816673 s between stick ends, from the event-located simulation (stick_slip.rs).
    assert!(
        (p0.u[2] - 6.31632025816673).abs() < 1e-8,
        "period {}",
        p0.u[2]
    );
    let phi = problem.stability_matrix(&p0.u, p0.lambda).unwrap();
    assert!(
        (phi.trace() - 1.0).abs() < 1e-8 && phi.determinant().abs() < 1e-12,
        "{phi}"
    );
}

/// Along p1 the stick phase exists below ω ≈ 1.84 and disappears above (Fig. 7): the
/// located boundary point must sit where, at the return to w = 0 from below, the spring
/// torque equals the static friction: |k_φ φ| = T_0 there.
#[test]
fn p1_loses_its_stick_phase_where_the_return_to_w_zero_is_at_the_stick_limit() {
    let params = Params::leine2002();
    let fig = figure7(&params, &PeriodicSettings::default(), &Watch::default()).unwrap();
    let b = fig
        .bifurcations
        .iter()
        .filter(|b| b.branch == "p1")
        .map(|b| b.omega)
        .collect::<Vec<_>>();
    assert_eq!(b.len(), 2, "{b:?}");
    let omega = b[1];
    let sys = Filippov::exact(StickSlip { params, omega });
    let (z, _) =
        settle_on_section(&sys, SVector::from([0.0, 0.5]), 300.0, (1, 0.0), &opts()).unwrap();
    // `settle_on_section` interpolates its section point linearly between samples, ~1e-7
    // off the cycle, which moves the first return by about as much; the cycle's
    // contraction removes that within a period, so the last of three returns is measured.
    let mut rec = Recorder::new(Record::Nothing);
    integrate(&sys, 0.0, z, 19.0, &opts(), &mut rec).unwrap();
    // The event where w returns to 0 from below: a stick start or a crossing into slip+.
    let back = rec
        .events
        .iter()
        .rev()
        .find(|e| e.before.bit == Some(Friction::Slipping(Sign::Neg)))
        .unwrap();
    let torque = (params.k_phi * back.z[0]).abs();
    eprintln!(
        "boundary at omega = {omega}: |k phi| - T0 = {:e}",
        torque - params.t0
    );
    // The boundary is located to 1e-9 in arclength; |k φ| varies with ω at O(0.1) per
    // rad/s there, so 1e-8 bounds the located point's torque error with room.
    assert!(
        (torque - params.t0).abs() < 1e-8,
        "|k phi| = {torque} at omega = {omega}"
    );
}

fn with_column(method: OmegaColumn) -> Options {
    Options {
        omega_column: method,
        ..opts()
    }
}

/// On the cycle r = √λ of the Hopf normal form the radial sensitivity obeys
/// ṡ = (λ − 3r²) s + r = −2λ s + √λ from s(0) = 0 (the angle does not depend on λ), so
/// after one period from (√λ, 0): ∂z(T)/∂λ = (√λ (1 − e^{−2λT}) / (2λ), 0). The ω column
/// of the shooting Jacobian must be that, to the integration accuracy (rtol 1e-12 on an
/// O(1) column).
#[test]
fn the_omega_column_on_the_hopf_cycle_is_the_closed_form_sensitivity() {
    let params = Params::leine2002();
    let make = move |lambda| Filippov::exact(HopfNormalForm { params, lambda });
    let lambda: f64 = 0.3;
    let period = 2.0 * std::f64::consts::PI;
    let problem = Periodic::new(make, (1, 0.0), with_column(OmegaColumn::Sensitivity));
    let u = DVector::from_vec(vec![lambda.sqrt(), 0.0, period]);
    let j = problem.jacobian(&u, lambda).expect("the shot");
    let s = lambda.sqrt() * (1.0 - (-2.0 * lambda * period).exp()) / (2.0 * lambda);
    eprintln!(
        "omega column {:?}, closed form ({s}, 0)",
        [j[(0, 3)], j[(1, 3)]]
    );
    assert!((j[(0, 3)] - s).abs() < 1e-10, "{} vs {s}", j[(0, 3)]);
    assert!(j[(1, 3)].abs() < 1e-10, "{}", j[(1, 3)]);
    // The period column is f at the end: (−y + ..., x + ...) = (0, √λ) on the cycle.
    assert!((j[(1, 2)] - lambda.sqrt()).abs() < 1e-10 && j[(0, 2)].abs() < 1e-10);
}

/// A point of the stick-slip cycle at ω = 1 (with its stick phase) and its period.
fn stick_slip_point() -> (DVector<f64>, f64) {
    let p = Params::leine2002();
    let sys = Filippov::exact(StickSlip {
        params: p,
        omega: 1.0,
    });
    let (z0, period) =
        settle_on_section(&sys, SVector::from([0.0, 0.5]), 300.0, (1, 0.0), &opts()).unwrap();
    (DVector::from_vec(vec![z0[0], z0[1], period]), 1.0)
}

/// With the sensitivity asked for, a Newton step (residual and Jacobian) costs one shot and
/// the ω column is the shot's own ∂z/∂ω, bit for bit; with central differences it costs
/// three and the column differs (by the differences' noise). Either a column from finite
/// differences or an extra shot under `Sensitivity` fails this test.
#[test]
fn the_omega_column_comes_from_the_sensitivity_when_asked_for() {
    let p = Params::leine2002();
    let make = move |omega| Filippov::exact(StickSlip { params: p, omega });
    let (u, omega) = stick_slip_point();
    let exact = Periodic::new(make, (1, 0.0), with_column(OmegaColumn::Sensitivity));
    exact.residual(&u, omega).expect("the shot");
    let j = exact.jacobian(&u, omega).expect("the shot");
    assert_eq!(exact.shots(), 1, "one shot per Newton step");
    let z0 = SVector::from([u[0], u[1]]);
    let set = ParamSet::new(&[Param::OMEGA]).unwrap();
    let out = integrate_with_sensitivity(
        &make(omega),
        0.0,
        z0,
        u[2],
        &with_column(OmegaColumn::Sensitivity),
        &set,
        &mut NoObserver,
    )
    .unwrap();
    let s = out.sensitivity.get(Param::OMEGA).unwrap();
    assert_eq!(
        [j[(0, 3)], j[(1, 3)]],
        [s[0], s[1]],
        "the column is ∂z/∂ω itself"
    );

    let fd = Periodic::new(make, (1, 0.0), with_column(OmegaColumn::CentralDifferences));
    fd.residual(&u, omega).expect("the shot");
    let jf = fd.jacobian(&u, omega).expect("the shot");
    assert_eq!(fd.shots(), 3);
    assert_ne!([jf[(0, 3)], jf[(1, 3)]], [s[0], s[1]]);
    // The two agree to the differences' accuracy: noise rtol·|z|/h = 1e-12/1e-6 = 1e-6 of
    // an O(1) column, truncation h² ≈ 1e-12; 1e-5 leaves a factor 10 for the noise's
    // amplification over a period.
    let d = ((jf[(0, 3)] - s[0]).abs()).max((jf[(1, 3)] - s[1]).abs()) / s.amax().max(1.0);
    eprintln!(
        "exact column {s:?}, central differences {:?}: {d:e}",
        [jf[(0, 3)], jf[(1, 3)]]
    );
    assert!(d < 1e-5, "relative difference {d:e}");
}

/// The default is the exact column: shooting with the default options (the integrator's
/// and the diagrams') makes one shot per Newton step, and its ω column is the shot's own
/// ∂z/∂ω bit for bit. Fails if the default goes back to central differences.
#[test]
fn the_default_omega_column_is_the_sensitivity() {
    assert_eq!(
        PeriodicSettings::default().integration.omega_column,
        OmegaColumn::Sensitivity
    );
    let p = Params::leine2002();
    let make = move |omega| Filippov::exact(StickSlip { params: p, omega });
    let (u, omega) = stick_slip_point();
    let problem = Periodic::new(make, (1, 0.0), Options::default());
    problem.residual(&u, omega).expect("the shot");
    let j = problem.jacobian(&u, omega).expect("the shot");
    assert_eq!(problem.shots(), 1, "one shot per Newton step");
    let set = ParamSet::new(&[Param::OMEGA]).unwrap();
    let z0 = SVector::from([u[0], u[1]]);
    let out = integrate_with_sensitivity(
        &make(omega),
        0.0,
        z0,
        u[2],
        &Options::default(),
        &set,
        &mut NoObserver,
    )
    .unwrap();
    let s = out.sensitivity.get(Param::OMEGA).unwrap();
    assert_eq!([j[(0, 3)], j[(1, 3)]], [s[0], s[1]]);
}

/// Fig. 7 with the exact ω column locates the same bifurcation and boundary points as with
/// the central-difference column (the former path): both correct to the continuation's
/// Newton tolerance and locate to 1e-9 in arclength, so 1e-8 in ω (the bound).
#[test]
fn figure7_points_are_the_same_with_exact_and_difference_columns() {
    let params = Params::leine2002();
    let run = |method| {
        let mut s = PeriodicSettings::default();
        s.integration.omega_column = method;
        figure7(&params, &s, &Watch::default()).unwrap()
    };
    let (exact, fd) = (
        run(OmegaColumn::Sensitivity),
        run(OmegaColumn::CentralDifferences),
    );
    let points = |f: &stickwhirl::diagram::Figure| {
        f.bifurcations
            .iter()
            .map(|b| (b.branch.clone(), b.kind, b.omega))
            .collect::<Vec<_>>()
    };
    let (a, b) = (points(&exact), points(&fd));
    eprintln!("exact {a:?}\nfd    {b:?}");
    assert_eq!(a.len(), b.len());
    assert!(!a.is_empty());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!((&x.0, x.1), (&y.0, y.1));
        assert!((x.2 - y.2).abs() < 1e-8, "{x:?} vs {y:?}");
    }
}
