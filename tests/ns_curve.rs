//! P1's Neimark–Sacker curve in (ω, T0) (src/diagram/periodic_curve.rs,
//! src/continuation/curves/periodic.rs): its end agrees with the one-parameter continuation
//! of P1 at the end value, a curve point's monodromy matrix has a pair on the unit circle
//! (found without the eigenvalue solver), the T0 column of the Jacobian is the derivative,
//! and g's derivative in the lateral components is zero as the symmetry says.

use nalgebra::{Complex, DMatrix, DVector, SVector};
use stickwhirl::continuation::curves::periodic::{G_STEP, NsCurve};
use stickwhirl::continuation::{Detection, Problem, Quiet};
use stickwhirl::diagram::curve::{Curve, CurveKind, Request};
use stickwhirl::diagram::periodic_branches::PeriodicSettings;
use stickwhirl::diagram::periodic_curve::{
    critical_multiplier, follow_from, ns_problem, p1_neimark_sacker,
};
use stickwhirl::dynamics::{Filippov, NoObserver, Options, integrate};
use stickwhirl::model::{FullStationary, Params};

fn at_t0(t0: f64) -> Params {
    Params::leine2002().with("T0", t0).unwrap()
}

/// P1's Neimark–Sacker point at T0 = `t0`, located by the one-parameter continuation.
fn ns_point(t0: f64) -> Detection {
    p1_neimark_sacker(&at_t0(t0), &PeriodicSettings::default(), &mut Quiet).unwrap()
}

/// The curve from P1's located point at T0 = 0.2 to T0 = `to`.
fn curve_to(to: f64, d: &Detection) -> Curve {
    let r = Request {
        figure: 9,
        label: "P1a.3",
        param: "T0",
        from: 0.2,
        to,
    };
    let s = PeriodicSettings::default();
    follow_from(&at_t0(0.2), "T0", &r, d, &s, &mut Quiet).unwrap()
}

/// The curve followed from T0 = 0.2 ends, at T0 = 0.15 and at 0.3 (past the point where
/// P1 gains its stick phase on the curve, T0 ≈ 0.27), at the ω where the one-parameter
/// continuation of P1 at that T0 locates its Neimark–Sacker point, to 1e-8: the curve's
/// corrector converges to 1e-10 and the bisection of the one-parameter test to 1e-9 in ω.
#[test]
fn the_curve_ends_where_p1s_continuation_at_the_end_value_locates_its_ns_point() {
    let start = ns_point(0.2);
    for to in [0.15, 0.3] {
        let c = curve_to(to, &start);
        assert_eq!(c.kind, CurveKind::NeimarkSacker);
        let end = c
            .omega_at_to
            .unwrap_or_else(|| panic!("did not reach {to}: {:?}", c.stop));
        let one = ns_point(to).point.lambda;
        assert!(
            (end - one).abs() < 1e-8,
            "T0 = {to}: curve {end:.12}, P1's continuation {one:.12}"
        );
        // And the curve moved: the point at the start value is not the one at the end.
        assert!(
            (end - start.point.lambda).abs() > 1e-3,
            "{end} {}",
            start.point.lambda
        );
    }
    // Past T0 ≈ 0.27 P1 has a stick phase on the curve: located as such.
    let c = curve_to(0.3, &start);
    let stick = c
        .codim2
        .iter()
        .find(|d| d.name == "stick_loss")
        .expect("stick loss");
    assert!(
        stick.located && stick.p > 0.26 && stick.p < 0.28,
        "{stick:?}"
    );
}

/// min over θ of the smallest singular value of M − e^{iθ} I: zero exactly where M has a
/// multiplier on the unit circle at angle θ (no eigenvalue solver involved), scanned on
/// 4000 angles of [0.1, π] (the trivial multiplier 1 left out) and refined by
/// golden-section search.
fn nearest_unit_circle_root(m: &DMatrix<f64>) -> (f64, f64) {
    let n = m.nrows();
    let sigma = |theta: f64| {
        let mut a: DMatrix<Complex<f64>> = m.map(|v| Complex::new(v, 0.0));
        for i in 0..n {
            a[(i, i)] -= Complex::from_polar(1.0, theta);
        }
        a.singular_values().min()
    };
    let grid = 4000;
    let (lo, h) = (0.1, (std::f64::consts::PI - 0.1) / grid as f64);
    let at = |k: usize| lo + k as f64 * h;
    let k = (0..=grid)
        .min_by(|&a, &b| sigma(at(a)).total_cmp(&sigma(at(b))))
        .unwrap();
    let (mut a, mut b) = (at(k) - h, at(k) + h);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..80 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if sigma(c) < sigma(d) { b = d } else { a = c }
    }
    let t = 0.5 * (a + b);
    (t, sigma(t))
}

/// The monodromy matrix of a curve point, by the plain integrator with Φ (not the curve's
/// own shot with sensitivities).
fn monodromy(params: Params, omega: f64, z0: &[f64], period: f64) -> DMatrix<f64> {
    let sys = Filippov::exact(FullStationary { params, omega });
    let opts = PeriodicSettings::default().integration;
    let opts = Options {
        variational: true,
        ..opts
    };
    let z = SVector::<f64, 6>::from_iterator(z0.iter().copied());
    let out = integrate(&sys, 0.0, z, period, &opts, &mut NoObserver).unwrap();
    DMatrix::from_column_slice(6, 6, out.phi.as_slice())
}

/// At a point of the curve M has a multiplier on the unit circle: the smallest singular
/// value of M − e^{iθ}I reaches 1e-8 (|μ|² − 1 is solved to 1e-10, M integrated to
/// rtol 1e-11 times its conditioning), at the angle of the reported critical multiplier to
/// 1e-6. At the same orbit's ω moved by 0.01 (off the curve) it does not come below 1e-4.
#[test]
fn a_curve_point_has_a_pair_on_the_unit_circle_by_an_independent_computation() {
    let c = curve_to(0.3, &ns_point(0.2));
    let q = &c.points[c.points.len() / 2];
    let period = q.period.unwrap();
    let m = monodromy(at_t0(q.p), q.omega, &q.state, period);
    let (theta, sigma) = nearest_unit_circle_root(&m);
    assert!(sigma < 1e-8, "σ_min = {sigma:e} at θ = {theta}");
    let reported = q
        .eigenvalues
        .iter()
        .filter(|l| l.im > 1e-8)
        .min_by(|a, b| (a.norm() - 1.0).abs().total_cmp(&(b.norm() - 1.0).abs()))
        .unwrap();
    assert!((reported.norm() - 1.0).abs() < 1e-8, "{reported}");
    assert!(
        (reported.arg() - theta).abs() < 1e-6,
        "{reported} against θ = {theta}"
    );
    // The control: P1 at ω + 0.01 has no multiplier on the unit circle.
    let s = PeriodicSettings::default();
    let problem = stickwhirl::diagram::periodic_curve::p1_problem(&at_t0(q.p), &s);
    let u: DVector<f64> = DVector::from_iterator(7, q.state.iter().copied().chain([period]));
    let off =
        stickwhirl::continuation::solve_at(&problem, &u, q.omega + 0.01, &s.continuation).unwrap();
    let m = monodromy(at_t0(q.p), q.omega + 0.01, &off.u.as_slice()[..6], off.u[6]);
    let (_, sigma) = nearest_unit_circle_root(&m);
    assert!(sigma > 1e-4, "off the curve σ_min = {sigma:e}");
}

/// The curve problem at P1's Neimark–Sacker point at T0 = 0.2.
#[allow(clippy::type_complexity)]
fn problem_at_start() -> (
    NsCurve<FullStationary, 6, impl Fn(f64, f64) -> Option<Filippov<FullStationary, 6>> + Sync>,
    DVector<f64>,
) {
    let d = ns_point(0.2);
    let s = PeriodicSettings::default();
    let p = ns_problem(
        &at_t0(0.2),
        "T0",
        0.2,
        &s,
        critical_multiplier(&d.point).unwrap(),
    )
    .unwrap();
    let u = DVector::from_iterator(8, d.point.u.iter().copied().chain([d.point.lambda]));
    (p, u)
}

/// The Jacobian's T0 column — the shooting rows from the integrator's T0 sensitivity, the
/// test row from central differences with step 1e-4 — against central differences of the
/// whole residual with step 1e-6 (shooting rows: error ≈ rtol/1e-6 ≈ 1e-5 relative) and
/// 1e-3 (the test row, whose value has ~1e-10 noise: error ≈ 1e-7 + h²). A column made
/// with another parameter's sensitivity, or with the sign of p flipped, fails this.
#[test]
fn the_t0_column_is_the_derivative_of_the_residual() {
    let (p, u) = problem_at_start();
    let t0 = 0.2;
    let j = p.jacobian(&u, t0).unwrap();
    let column = j.column(8).into_owned();
    let difference =
        |h: f64| (p.residual(&u, t0 + h).unwrap() - p.residual(&u, t0 - h).unwrap()) / (2.0 * h);
    let fine = difference(1e-6);
    let coarse = difference(1e-3);
    let scale = column.rows(0, 7).amax();
    assert!(scale > 1e-2, "{column}");
    for i in 0..7 {
        assert!(
            (column[i] - fine[i]).abs() < 1e-5 * scale,
            "row {i}: {} against {}",
            column[i],
            fine[i]
        );
    }
    let g = column[7];
    assert!(g.abs() > 1e-2, "{g}");
    assert!(
        (g - coarse[7]).abs() < 1e-4 * g.abs(),
        "{g} against {}",
        coarse[7]
    );
    // The step of the coarse difference is not the curve's own.
    const { assert!(G_STEP < 1e-3) };
}

/// g's derivative in the lateral components (x, y, ẋ, ẏ) is zero at P1, as the symmetry
/// (x, y) → (−x, −y) says (which is why the curve leaves those columns out): by central
/// differences it is below 1e-6 of the largest entry, the others are not.
#[test]
fn the_test_functions_lateral_derivative_vanishes_on_p1() {
    let (mut p, u) = problem_at_start();
    p.odd.clear();
    let grad = p.g_gradient(&u.rows(0, 8).into_owned(), 0.2).unwrap();
    let largest = grad.amax();
    assert!(largest > 1e-2, "{grad}");
    for i in 0..4 {
        assert!(grad[i].abs() < 1e-6 * largest, "entry {i}: {grad}");
    }
    assert!(
        grad[4].abs() > 1e-3 * largest || grad[7].abs() > 1e-3 * largest,
        "{grad}"
    );
}

#[path = "common/binary.rs"]
mod binary;
#[path = "common/own_session.rs"]
mod own_session;

/// From the command line: P1's other located points are refused with what they are, and
/// P1a.3's curve is written with each point's period and multipliers, the parameter under
/// its own name, its stick-loss point and what it did not meet, and stored in the session.
#[test]
fn the_command_line_follows_p1s_neimark_sacker_point_and_refuses_its_other_points() {
    let (ok, _, err) = binary::stickwhirl(&[
        "curve",
        "--figure",
        "9",
        "--bifurcation",
        "P1a.2",
        "--param",
        "T0",
        "--to",
        "0.3",
    ]);
    assert!(
        !ok && err.contains("P1a.2 is a Signature detection of P1"),
        "{err}"
    );
    let (ok, _, err) = binary::stickwhirl(&[
        "curve",
        "--figure",
        "9",
        "--bifurcation",
        "Q7",
        "--param",
        "T0",
        "--to",
        "0.3",
    ]);
    assert!(
        !ok && err.contains("no point Q7") && err.contains("P1a.3"),
        "{err}"
    );
    let yaml = binary::tmp("ns.yaml");
    let session = binary::tmp("own.yaml");
    std::fs::write(&session, own_session::own_copy_text()).unwrap();
    let (ok, out, err) = binary::stickwhirl(&[
        "--session",
        session.to_str().unwrap(),
        "curve",
        "--figure",
        "9",
        "--bifurcation",
        "P1a.3",
        "--param",
        "T0",
        "--to",
        "0.3",
        "--yaml",
        yaml.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("stick_loss: T0 = 0.27008"), "{out}");
    assert!(out.contains("no strong resonance 1:1-1:4"), "{out}");
    let text = std::fs::read_to_string(&yaml).unwrap();
    let doc: yaml_serde::Value = yaml_serde::from_str(&text).unwrap();
    let points = doc["points"].as_sequence().unwrap();
    assert!(points.len() > 5);
    for q in points {
        assert!(q["T0"].as_f64().is_some() && q["omega"].as_f64().is_some());
        assert!(q["period"].as_f64().unwrap() > 0.0);
        assert_eq!(q["multipliers"].as_sequence().unwrap().len(), 6);
    }
    assert_eq!(doc["curve"].as_str(), Some("neimark_sacker"));
    assert_eq!(doc["codim2_points"][0]["kind"].as_str(), Some("stick_loss"));
    // Stored in the session, with the periods and multipliers.
    let stored = stickwhirl::session::load(&session).unwrap();
    let c = &stored.curves[0];
    assert_eq!((c.figure, c.curve), (9, CurveKind::NeimarkSacker));
    assert_eq!(c.points.len(), points.len());
    assert!(
        c.points
            .iter()
            .all(|q| q.period.is_some() && q.eigenvalues.len() == 6)
    );
    assert_eq!(c.codim2_points[0].kind, "stick_loss");
}

/// In k_phi (from 1 down to 0.59) the curve turns twice and its critical pair sweeps from
/// near the 1:2 end through 2π/3 and π/2: the 1:3 and 1:4 resonances are located (in this
/// order, between the turns) and the stick phase appears. Every reported angle is that of
/// M's pair on the unit circle by the independent root search (to 1e-6), also where the
/// critical multiplier has moved far from the start's (another pair of M then lies nearer
/// the start's).
#[test]
fn the_k_phi_curve_locates_the_1_3_and_1_4_resonances_and_reports_each_points_own_angle() {
    let d = ns_point(0.2);
    let r = Request {
        figure: 9,
        label: "P1a.3",
        param: "k_phi",
        from: 1.0,
        to: 0.59,
    };
    let s = PeriodicSettings::default();
    let c = follow_from(&at_t0(0.2), "k_phi", &r, &d, &s, &mut Quiet).unwrap();
    let names: Vec<&str> = c.codim2.iter().map(|d| d.name).collect();
    let at = |name: &str| {
        names
            .iter()
            .position(|n| *n == name)
            .unwrap_or_else(|| panic!("{names:?}"))
    };
    assert!(at("turning_point") < at("resonance_1_3"), "{names:?}");
    assert!(at("resonance_1_3") < at("resonance_1_4"), "{names:?}");
    assert!(names.contains(&"stick_loss"), "{names:?}");
    assert!(c.codim2.iter().all(|d| d.located), "{:?}", c.codim2);
    let base = Params::leine2002();
    for q in c.points.iter().step_by(15) {
        let params = base.with("k_phi", q.p).unwrap();
        let m = monodromy(params, q.omega, &q.state, q.period.unwrap());
        let (theta, sigma) = nearest_unit_circle_root(&m);
        let reported = q.tests.iter().find(|t| t.0 == "resonance_1_1").unwrap().1;
        assert!(sigma < 1e-8, "k_phi = {}: σ_min = {sigma:e}", q.p);
        assert!(
            (reported - theta).abs() < 1e-6,
            "k_phi = {}: {reported} against {theta}",
            q.p
        );
    }
}
