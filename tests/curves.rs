//! Curves of bifurcations of equilibria (src/continuation/curves/) on textbook problems
//! with known codimension-2 points, and their Jacobians against finite differences.
//!
//! The normal forms (Kuznetsov, Elements of Applied Bifurcation Theory, 3rd ed.), with
//! ω = β1 the free parameter and p = β2 the curve parameter:
//! * cusp (8.1): ẋ = β1 + β2 x − x³; fold curve β1 = ∓2(β2/3)^{3/2} at x = ±√(β2/3), the
//!   cusp at β = 0;
//! * Bogdanov–Takens (8.50): ẋ = y, ẏ = β1 + β2 x + x² − x y; fold curve β1 = β2²/4 at
//!   x = −β2/2, Hopf curve β1 = 0, β2 < 0 at x = 0 with κ = −β2, meeting at β = 0;
//! * Bautin (8.19): ż = (β1 + i) z + β2 z|z|² − z|z|⁴; Hopf curve β1 = 0 with κ = 1 and
//!   l1 = 2 β2 (l1 = 2 Re c/ω with hopf.rs's normalisation), generalised Hopf at β2 = 0.
//!
//! Location tolerance 1e-7 (the issue's): the loop locates a sign change to 1e-10 in
//! arclength and the test functions are exact (AD forms), so 1e-7 leaves a margin of 10³.

use nalgebra::{DMatrix, DVector};
use stickwhirl::continuation::curves::{Field, FoldCurve, HopfCurve};
use stickwhirl::continuation::{Branch, Change, Problem, Quiet, Settings, continue_branch};
use stickwhirl::model::Scalar;

struct Cusp;
impl Field for Cusp {
    fn dim(&self) -> usize {
        1
    }
    fn value<D: Scalar>(&self, x: &[D], b1: f64, b2: f64) -> Vec<D> {
        vec![D::from(b1) + x[0] * b2 - x[0].powi(3)]
    }
}

struct Bt;
impl Field for Bt {
    fn dim(&self) -> usize {
        2
    }
    fn value<D: Scalar>(&self, x: &[D], b1: f64, b2: f64) -> Vec<D> {
        let (u, v) = (x[0], x[1]);
        vec![v, D::from(b1) + u * b2 + u * u - u * v]
    }
}

struct Bautin;
impl Field for Bautin {
    fn dim(&self) -> usize {
        2
    }
    fn value<D: Scalar>(&self, x: &[D], b1: f64, b2: f64) -> Vec<D> {
        let (u, v) = (x[0], x[1]);
        let rho = u * u + v * v;
        let radial = rho * b2 - rho * rho + b1;
        vec![u * radial - v, v * radial + u]
    }
}

fn settings(lambda_min: f64, lambda_max: f64) -> Settings {
    Settings {
        ds: 0.01,
        ds_max: 0.05,
        max_steps: 500,
        lambda_min,
        lambda_max,
        ..Settings::default()
    }
}

fn run<P: Problem>(p: &P, u: DVector<f64>, lambda: f64, dp: f64, s: &Settings) -> Branch {
    let mut t = DVector::zeros(u.len() + 1);
    t[u.len()] = dp;
    continue_branch(p, &u, lambda, &t, s, &mut Quiet)
}

/// The located detections of test function `k`.
fn located(b: &Branch, k: usize) -> Vec<&stickwhirl::continuation::Detection> {
    b.detections
        .iter()
        .filter(|d| d.change == Change::Test(k))
        .inspect(|d| assert!(d.location.located(), "{:?}", d.location))
        .collect()
}

/// Central differences of the residual (step 1e-5: truncation ~1e-10 times the third
/// derivative, rounding ~1e-11) against the problem's Jacobian, whose own parameter
/// columns are differences with error ~1e-10: 1e-6 relative to the Jacobian's size.
fn check_jacobian<P: Problem>(p: &P, u: &DVector<f64>, lambda: f64) {
    let j = p.jacobian(u, lambda).unwrap();
    let n = u.len();
    let h = 1e-5;
    let mut fd = DMatrix::zeros(n, n + 1);
    for k in 0..=n {
        let (mut up, mut um) = (u.clone(), u.clone());
        let (mut lp, mut lm) = (lambda, lambda);
        if k < n {
            up[k] += h;
            um[k] -= h;
        } else {
            lp += h;
            lm -= h;
        }
        let d = (p.residual(&up, lp).unwrap() - p.residual(&um, lm).unwrap()) / (2.0 * h);
        fd.set_column(k, &d);
    }
    let err = (&j - &fd).amax();
    eprintln!("Jacobian: max difference {err:e} (|J| = {:e})", j.amax());
    assert!(
        err < 1e-6 * j.amax().max(1.0),
        "Jacobian error {err:e}\n{j}\n{fd}"
    );
}

#[test]
fn fold_and_hopf_curve_jacobians_match_finite_differences() {
    let off = |v: &[f64]| DVector::from_column_slice(v);
    let fold = FoldCurve::new(Bt, &off(&[-0.4, 0.1]), 0.2, 0.9);
    check_jacobian(&fold, &off(&[-0.4, 0.1, 0.2]), 0.9);
    let cusp = FoldCurve::new(Cusp, &off(&[0.5]), -0.3, 0.8);
    check_jacobian(&cusp, &off(&[0.5, -0.3]), 0.8);
    let hopf = HopfCurve::new(Bt, &off(&[0.1, -0.05]), 0.03, -0.7, 0.8);
    check_jacobian(&hopf, &off(&[0.1, -0.05, 0.03, 0.7]), -0.7);
    let bautin = HopfCurve::new(Bautin, &off(&[0.2, 0.1]), 0.05, 0.3, 1.1);
    check_jacobian(&bautin, &off(&[0.2, 0.1, 0.05, 1.2]), 0.3);
}

#[test]
fn cusp_is_located_on_the_fold_curve_of_the_cusp_normal_form() {
    let x0 = (1.0f64 / 3.0).sqrt();
    let curve = FoldCurve::new(
        Cusp,
        &DVector::from_column_slice(&[x0]),
        -2.0 * x0.powi(3),
        1.0,
    );
    let u0 = DVector::from_column_slice(&[x0, -2.0 * x0.powi(3)]);
    let b = run(&curve, u0, 1.0, -1.0, &settings(-1.0, 1.2));
    // The curve runs down to the cusp, turns there and goes back up on the other side.
    assert!(b.points.len() > 20, "{:?}", b.stop);
    let last = b.points.last().unwrap();
    assert!(last.u[0] < -0.5 && last.lambda > 1.0, "{last:?}");
    for q in &b.points {
        let (x, b1, b2) = (q.u[0], q.u[1], q.lambda);
        assert!((b2 - 3.0 * x * x).abs() < 1e-10, "fold condition at {q:?}");
        let analytic = -x.signum() * 2.0 * (b2 / 3.0).powf(1.5);
        assert!(
            (b1 - analytic).abs() < 1e-10,
            "beta1 = {b1}, analytic {analytic}"
        );
    }
    let cusps = located(&b, 0);
    assert_eq!(cusps.len(), 1, "{:?}", b.detections);
    let c = &cusps[0].point;
    let err = c.u[0].abs().max(c.u[1].abs()).max(c.lambda.abs());
    eprintln!("cusp: error {err:e} ({} points)", b.points.len());
    assert!(
        err < 1e-7,
        "cusp at x = {}, beta = ({}, {})",
        c.u[0],
        c.u[1],
        c.lambda
    );
    assert!(
        located(&b, 1).is_empty(),
        "no Bogdanov-Takens point on a 1-d fold"
    );
}

#[test]
fn bogdanov_takens_is_located_on_the_fold_curve() {
    let curve = FoldCurve::new(Bt, &DVector::from_column_slice(&[-0.5, 0.0]), 0.25, 1.0);
    let u0 = DVector::from_column_slice(&[-0.5, 0.0, 0.25]);
    let b = run(&curve, u0, 1.0, -1.0, &settings(-1.0, 1.5));
    assert!(b.points.last().unwrap().lambda < -1.0, "{:?}", b.stop);
    for q in &b.points {
        let (x, y, b1, b2) = (q.u[0], q.u[1], q.u[2], q.lambda);
        let err = (b1 - b2 * b2 / 4.0)
            .abs()
            .max((x + b2 / 2.0).abs())
            .max(y.abs());
        assert!(
            err < 1e-10,
            "off the analytic fold curve by {err:e} at beta2 = {b2}"
        );
    }
    let bt = located(&b, 1);
    assert_eq!(bt.len(), 1, "{:?}", b.detections);
    let q = &bt[0].point;
    let err = q.u.amax().max(q.lambda.abs());
    eprintln!("BT on the fold curve: error {err:e}");
    assert!(err < 1e-7, "BT at {:?}, beta2 = {}", q.u, q.lambda);
    assert!(located(&b, 0).is_empty(), "the BT normal form has no cusp");
}

#[test]
fn bogdanov_takens_is_located_on_the_hopf_curve() {
    let zero = DVector::from_column_slice(&[0.0, 0.0]);
    let curve = HopfCurve::new(Bt, &zero, 0.0, -1.0, 1.0);
    let u0 = hopf::unknowns(&zero, 0.0, 1.0);
    let b = run(&curve, u0, -1.0, 1.0, &settings(-1.5, 0.5));
    assert!(b.points.last().unwrap().lambda > 0.5, "{:?}", b.stop);
    for q in &b.points {
        // Past BT the same system follows the neutral-saddle curve: κ = −β2 throughout.
        let (b1, kappa, b2) = (q.u[2], q.u[3], q.lambda);
        let err = q.u[0]
            .abs()
            .max(q.u[1].abs())
            .max(b1.abs())
            .max((kappa + b2).abs());
        assert!(
            err < 1e-10,
            "off the analytic Hopf curve by {err:e} at beta2 = {b2}"
        );
    }
    let bt = located(&b, 1);
    assert_eq!(bt.len(), 1, "{:?}", b.detections);
    let q = &bt[0].point;
    let err = q.u.amax().max(q.lambda.abs());
    eprintln!("BT on the Hopf curve: error {err:e}");
    assert!(err < 1e-7, "BT at {:?}, beta2 = {}", q.u, q.lambda);
}

#[test]
fn generalised_hopf_is_located_on_the_hopf_curve_of_the_bautin_normal_form() {
    let zero = DVector::from_column_slice(&[0.0, 0.0]);
    let curve = HopfCurve::new(Bautin, &zero, 0.0, -1.0, 1.0);
    let u0 = hopf::unknowns(&zero, 0.0, 1.0);
    let b = run(&curve, u0, -1.0, 1.0, &settings(-1.5, 1.0));
    assert!(b.points.last().unwrap().lambda > 1.0, "{:?}", b.stop);
    for q in &b.points {
        let (b1, kappa, b2) = (q.u[2], q.u[3], q.lambda);
        let err = q.u[0]
            .abs()
            .max(q.u[1].abs())
            .max(b1.abs())
            .max((kappa - 1.0).abs());
        assert!(
            err < 1e-10,
            "off the analytic Hopf curve by {err:e} at beta2 = {b2}"
        );
        let l1 = curve.first_lyapunov(&q.u, b2);
        assert!((l1 - 2.0 * b2).abs() < 1e-9, "l1 = {l1} at beta2 = {b2}");
    }
    let gh = located(&b, 0);
    assert_eq!(gh.len(), 1, "{:?}", b.detections);
    let q = &gh[0].point;
    let err = q.u[0]
        .abs()
        .max(q.u[1].abs())
        .max(q.u[2].abs())
        .max(q.lambda.abs());
    eprintln!("GH: error {err:e}");
    assert!(err < 1e-7, "GH at {:?}, beta2 = {}", q.u, q.lambda);
    assert!(located(&b, 1).is_empty(), "κ = 1 throughout: no BT");
}

// ---- The model: E2's Hopf curve, and the boundary curves of f and d ----

use stickwhirl::continuation::curves::hopf;
use stickwhirl::continuation::curves::model::ModeField;
use stickwhirl::continuation::{Point, solve_at};
use stickwhirl::diagram::equilibria::EquilibriumSettings;
use stickwhirl::diagram::{BifurcationType, Figure, Watch, fig8};
use stickwhirl::dynamics::Filippov;
use stickwhirl::model::{FullPolar, Params};

/// `base` with `name` set to `value`, if valid.
fn with(base: &Params, name: &str, value: f64) -> Option<Params> {
    base.with(name, value).ok()
}

/// E2's Hopf point as Fig. 8's continuation locates it at `params`: (x, ω, frequency, l1),
/// l1 as Fig. 8 reports it, from the diagram's central-difference forms (a second method
/// beside the curve's AD forms).
fn e2_hopf(params: &Params) -> (DVector<f64>, f64, f64, f64) {
    let mut s = EquilibriumSettings::default();
    s.continuation.locate_tol = 1e-13;
    let (h, freq) = fig8::whirl_hopf_point(params, &s).expect("E2's Hopf point");
    let f = fig8::figure8(params, &s, &Watch::default()).unwrap();
    let reported = f
        .bifurcations
        .iter()
        .find(|b| b.kind == BifurcationType::Hopf && b.omega == h.lambda)
        .expect("Fig. 8 reports the Hopf point");
    let l1 = reported
        .details
        .0
        .iter()
        .find(|(k, _)| k == "first_lyapunov_coefficient")
        .unwrap()
        .1;
    (h.u, h.lambda, freq, l1)
}

fn e2_field(
    base: Params,
    name: &'static str,
) -> ModeField<FullPolar, 5, impl Fn(f64, f64) -> Option<Filippov<FullPolar, 5>>> {
    let make = move |omega, p| {
        with(&base, name, p).map(|params| Filippov::exact(FullPolar { params, omega }))
    };
    ModeField::new(make, fig8::MODE).unwrap()
}

/// E2's Hopf curve in (ω, `name`) through the paper's values, solved there.
#[allow(clippy::type_complexity)]
fn e2_hopf_curve(
    name: &'static str,
) -> (
    HopfCurve<ModeField<FullPolar, 5, impl Fn(f64, f64) -> Option<Filippov<FullPolar, 5>>>>,
    Point,
    f64,
) {
    let base = Params::default();
    let p0 = base.fields().iter().find(|(k, _)| *k == name).unwrap().1;
    // Inside the parameter's range (B2 = 0 is its end): the curve's first point and its
    // difference steps must be valid parameter sets.
    let p0 = p0.max(1e-3);
    let (x, omega, freq, _) = e2_hopf(&base);
    let curve = HopfCurve::new(e2_field(base, name), &x, omega, p0, freq);
    let s = settings(0.0, 10.0);
    let start = solve_at(&curve, &hopf::unknowns(&x, omega, freq), p0, &s).unwrap();
    (curve, start, omega)
}

#[test]
fn e2_hopf_curve_jacobian_matches_finite_differences() {
    let (curve, start, _) = e2_hopf_curve("T0");
    let mut u = start.u.clone();
    u[0] *= 1.001;
    u[6] *= 0.999;
    check_jacobian(&curve, &u, start.lambda * 1.01);
}

/// The Hopf curve of E2 in (ω, T0) from the paper's T0 = 0.2 to 0.3 ends where the
/// one-parameter continuation of Fig. 8 at T0 = 0.3 locates E2's Hopf point (1e-8 in ω,
/// the issue's; both are located to 1e-10 or better).
#[test]
fn e2_hopf_curve_in_t0_ends_at_the_one_parameter_hopf_point() {
    let (curve, start, omega0) = e2_hopf_curve("T0");
    assert!(
        (start.u[5] - omega0).abs() < 1e-8,
        "{} vs {omega0}",
        start.u[5]
    );
    let b = continue_branch(
        &curve,
        &start.u,
        start.lambda,
        &start.tangent,
        &settings(0.0, 0.3),
        &mut Quiet,
    );
    let last = b.points.last().unwrap();
    let at = solve_at(&curve, &last.u, 0.3, &settings(0.0, 1.0)).unwrap();
    let (_, omega1, freq1, _) = e2_hopf(&with(&Params::default(), "T0", 0.3).unwrap());
    let diff = (at.u[5] - omega1).abs();
    eprintln!(
        "E2 Hopf at T0 = 0.3: curve omega = {:.10}, Fig. 8 omega = {omega1:.10}, difference {diff:e}; \
         frequency {:.8} vs {freq1:.8}",
        at.u[5],
        at.u[6].sqrt()
    );
    assert!(diff < 1e-8, "{diff:e}");
    assert!((at.u[6].sqrt() - freq1).abs() < 1e-8);
}

/// Follow E2's Hopf curve in `name` over [lo, hi] both ways from the paper's value; print
/// l1 along it and return the branches.
fn e2_hopf_curve_over(name: &'static str, lo: f64, hi: f64) -> Vec<Branch> {
    let (curve, start, _) = e2_hopf_curve(name);
    [1.0, -1.0]
        .iter()
        .map(|&dir| {
            let b = continue_branch(
                &curve,
                &start.u,
                start.lambda,
                &(&start.tangent * dir),
                &settings(lo, hi),
                &mut Quiet,
            );
            for q in b.points.iter().step_by(10) {
                eprintln!(
                    "{name} = {:.5}: omega = {:.6}, freq = {:.5}, l1 = {:.5}",
                    q.lambda,
                    q.u[5],
                    q.u[6].max(0.0).sqrt(),
                    curve.first_lyapunov(&q.u, q.lambda)
                );
            }
            for d in &b.detections {
                eprintln!(
                    "{name}: {:?} at {name} = {:.10}, omega = {:.10}, kappa = {:.6e} ({:?})",
                    d.change, d.point.lambda, d.point.u[5], d.point.u[6], d.location
                );
            }
            eprintln!("{name}: stop {:?}", b.stop);
            b
        })
        .collect()
}

/// E2's Hopf point stays subcritical over T0 (up to where E2 reaches the wall) and δ: l1 > 0
/// all along (no generalised Hopf point is detected).
#[test]
fn e2_hopf_stays_subcritical_over_t0_and_delta() {
    for (name, lo, hi) in [("T0", 0.01, 2.0), ("delta", 0.01, 3.0)] {
        for b in e2_hopf_curve_over(name, lo, hi) {
            assert!(b.points.len() > 3, "{name}: {:?}", b.stop);
            assert!(!b.detections.iter().any(|d| d.change == Change::Test(0)));
        }
    }
}

/// Nonlinear fluid damping B2 turns E2's Hopf point supercritical: the curve in (ω, B2)
/// locates two generalised Hopf points, and Fig. 8 computed on either side of the first
/// (its own l1, from difference forms) agrees on the sign of l1 and on ω (1e-8).
#[test]
fn e2_hopf_turns_supercritical_with_nonlinear_fluid_damping() {
    let (curve, _, _) = e2_hopf_curve("B2");
    let up = &e2_hopf_curve_over("B2", 0.0, 1.0)[0];
    let gh: Vec<_> = located(up, 0);
    assert_eq!(gh.len(), 2, "{:?}", up.detections);
    let b2 = gh[0].point.lambda;
    for (offset, sign) in [(-0.02, 1.0), (0.02, -1.0)] {
        let target = b2 + offset;
        let params = with(&Params::default(), "B2", target).unwrap();
        let (_, omega, _, l1) = e2_hopf(&params);
        let gap = |q: &Point| (q.lambda - target).abs();
        let near = up.points.iter().min_by(|a, b| gap(a).total_cmp(&gap(b)));
        let at = solve_at(&curve, &near.unwrap().u, target, &settings(0.0, 1.0)).unwrap();
        let l1_curve = curve.first_lyapunov(&at.u, at.lambda);
        eprintln!(
            "B2 = {target:.4}: Fig. 8 omega = {omega:.10}, l1 = {l1:.6}; \
             curve omega = {:.10}, l1 = {l1_curve:.6}",
            at.u[5]
        );
        assert!(l1 * sign > 0.0 && l1_curve * sign > 0.0);
        assert!((at.u[5] - omega).abs() < 1e-8);
        assert!((l1 - l1_curve).abs() < 1e-6, "{l1} vs {l1_curve}");
    }
    let params = with(&Params::default(), "B2", b2).unwrap();
    let (_, _, _, l1) = e2_hopf(&params);
    eprintln!("at the located GH point B2 = {b2:.10}: Fig. 8's l1 = {l1:e}");
    assert!(l1.abs() < 1e-6, "{l1}");
}

// ---- Boundary curves of the Whirl Model: f (e2 reaches r = R_c) and d (e3 reaches
// v_rel = 0), against the closed forms ω_f (exact) and ω_d (stiff-wall limit) ----

use stickwhirl::check::whirl_parameters;
use stickwhirl::continuation::curves::BoundaryCurve;
use stickwhirl::continuation::curves::model::ModeSurface;
use stickwhirl::diagram::equilibria::{EquilibriumKind, Labelled};
use stickwhirl::diagram::fig6::figure6_labelled;
use stickwhirl::dynamics::Mode;
use stickwhirl::dynamics::mode::Surface;
use stickwhirl::model::WhirlPolar;
use stickwhirl_analytics as an;

/// Fig. 6 at `params`: its point `label` as the continuation located it, from the typed
/// detections the figure is made of (not read back from the figure).
fn fig6_point(params: &Params, label: &str) -> Labelled {
    labelled_point(figure6_labelled, params, label)
}

/// The point `label` of the figure `compute` makes at `params`, located to 1e-13.
fn labelled_point<E: std::fmt::Debug>(
    compute: impl Fn(&Params, &EquilibriumSettings, &Watch) -> Result<(Figure, Vec<Labelled>), E>,
    params: &Params,
    label: &str,
) -> Labelled {
    let mut s = EquilibriumSettings::default();
    s.continuation.locate_tol = 1e-13;
    let (_, located) = compute(params, &s, &Watch::default()).unwrap();
    located
        .into_iter()
        .find(|l| l.label == label)
        .unwrap_or_else(|| panic!("no point {label}"))
}

/// The mode of the piece a labelled point is on, and the switching surface it lies on if
/// it is a boundary point.
fn piece<F: stickwhirl::model::Form<N>, const N: usize>(
    sys: &Filippov<F, N>,
    at: &Labelled,
) -> (Mode, Option<Surface>) {
    let (EquilibriumKind::Whirl(mode) | EquilibriumKind::Trivial(mode)) = at.kind;
    let surface = match at.detection.change {
        Change::Boundary(i) => Some(sys.surfaces(mode).as_slice()[i]),
        _ => None,
    };
    (mode, surface)
}

/// The Whirl Model with `name` = p, in polar coordinates.
fn whirl_polar(
    name: &'static str,
    base: Params,
) -> impl Fn(f64, f64) -> Option<Filippov<WhirlPolar, 3>> + Copy {
    move |omega, p| with(&base, name, p).map(|params| Filippov::exact(WhirlPolar { params, omega }))
}

/// The boundary curve in (ω, `name`) through Fig. 6's boundary point `label` at the
/// paper's values (its piece's mode and surface from the typed detection), solved there
/// and followed over [lo, hi] both ways; with the curve's ω solved at p = `at`.
fn boundary_curve(
    name: &'static str,
    label: &str,
    (lo, hi): (f64, f64),
    at: f64,
) -> (Vec<Point>, f64) {
    let base = Params::default();
    let make = whirl_polar(name, base);
    let p0 = base.fields().iter().find(|(k, _)| *k == name).unwrap().1;
    let point = fig6_point(&base, label);
    let (mode, surface) = piece(&make(1.0, p0).unwrap(), &point);
    let curve = BoundaryCurve {
        field: ModeField::new(make, mode).unwrap(),
        surface: ModeSurface::new(make, mode, surface.expect("a boundary point")),
    };
    let (x, omega) = (&point.detection.point.u, point.detection.point.lambda);
    let u0 = DVector::from_iterator(4, x.iter().copied().chain([omega]));
    let start = solve_at(&curve, &u0, p0, &settings(lo, hi)).unwrap();
    assert!(
        (start.u[3] - omega).abs() < 1e-8,
        "{} vs {omega}",
        start.u[3]
    );
    let mut points = Vec::new();
    for dir in [1.0, -1.0] {
        let t = &start.tangent * dir;
        let b = continue_branch(&curve, &start.u, p0, &t, &settings(lo, hi), &mut Quiet);
        eprintln!(
            "{label} in {name}: {} points, stop {:?}",
            b.points.len(),
            b.stop
        );
        points.extend(b.points);
    }
    let gap = |q: &&Point| (q.lambda - at).abs();
    let near = points
        .iter()
        .min_by(|a, b| gap(a).total_cmp(&gap(b)))
        .unwrap();
    let solved = solve_at(&curve, &near.u, at, &settings(lo, hi)).unwrap();
    (points, solved.u[3])
}

/// The largest relative difference between the curve's ω and `closed(params)` over the
/// points of the curve inside [lo, hi].
fn worst(points: &[Point], name: &str, closed: impl Fn(&an::WhirlParameters) -> f64) -> (f64, f64) {
    points
        .iter()
        .map(|q| {
            let params = with(&Params::default(), name, q.lambda).unwrap();
            let c = closed(&whirl_parameters(&params));
            (q.lambda, (q.u[3] - c).abs() / c.abs())
        })
        .fold((f64::NAN, 0.0), |a, b| if b.1 > a.1 { b } else { a })
}

/// ω_f of (7.8) at r = R_c is exact: along the curve of f in (ω, D), D from 0.02 to 0.5, it
/// agrees to 1e-9 relative (the curve solves f = 0, r = R_c to Newton's 1e-11).
#[test]
fn the_curve_of_f_in_d_follows_omega_f() {
    let (points, at_03) = boundary_curve("D", "f", (0.02, 0.5), 0.3);
    let f = fig6_point(&with(&Params::default(), "D", 0.3).unwrap(), "f");
    let omega_fig6 = f.detection.point.lambda;
    eprintln!(
        "f at D = 0.3: curve {at_03:.10}, Fig. 6 {omega_fig6:.10}, difference {:e}",
        at_03 - omega_fig6
    );
    assert!((at_03 - omega_fig6).abs() < 1e-8);
    assert!(points.len() > 20);
    let (at, diff) = worst(&points, "D", |w| an::omega_f(w).unwrap());
    eprintln!("omega_f along f(D): largest relative difference {diff:e} at D = {at}");
    assert!(diff < 1e-9, "{diff:e} at D = {at}");
}

/// ω_d is the stiff-wall limit (k_b → ∞) of where rolling starts: along the curve of d in
/// (ω, μ_b) at the paper's k_b = 50 it differs by O(1/k_b); the curve is checked against
/// Fig. 6's d at μ_b = 0.8 (1e-8, both located to 1e-10 or better) and the difference to
/// ω_d reported.
#[test]
fn the_curve_of_d_in_mu_b_against_omega_d() {
    let (points, at_08) = boundary_curve("mu_b", "d", (0.2, 1.0), 0.8);
    assert!(points.len() > 10);
    let (at, diff) = worst(&points, "mu_b", |w| an::omega_d(w).unwrap());
    eprintln!("omega_d along d(mu_b): largest relative difference {diff:e} at mu_b = {at}");
    let params = with(&Params::default(), "mu_b", 0.8).unwrap();
    let omega_fig6 = fig6_point(&params, "d").detection.point.lambda;
    eprintln!(
        "d at mu_b = 0.8: curve {at_08:.10}, Fig. 6 {omega_fig6:.10}, difference {:e}",
        at_08 - omega_fig6
    );
    assert!((at_08 - omega_fig6).abs() < 1e-8);
    // The stiff-wall closed form is off by a few per cent at k_b = 50, never more than 10%.
    assert!(diff > 1e-3 && diff < 0.1, "{diff:e}");
}

/// Point c, where the trivial equilibrium of the Whirl Model loses stability, is a Hopf
/// point of the stationary form (the whirl is an equilibrium in polar coordinates, a cycle
/// in stationary ones): its Hopf curve in (ω, D), D from 0.02 to 0.5, follows the exact ω_c
/// of (7.9) to 1e-9 relative, and meets Fig. 6's c at D = 0.3 to 1e-8.
#[test]
fn the_hopf_curve_of_c_in_d_follows_omega_c() {
    use stickwhirl::continuation::curves::field;
    use stickwhirl::continuation::spectrum::eigenvalues;
    use stickwhirl::model::WhirlStationary;
    let base = Params::default();
    let make = move |omega, d| {
        with(&base, "D", d).map(|params| Filippov::exact(WhirlStationary { params, omega }))
    };
    let c = fig6_point(&base, "c");
    let (mode, _) = piece(&make(1.0, base.d).unwrap(), &c);
    let trivial = ModeField::new(make, mode).unwrap();
    let (x, omega) = (c.detection.point.u.clone(), c.detection.point.lambda);
    let ev = eigenvalues(&field::jacobian(&trivial, &x, omega, base.d)).unwrap();
    let critical = ev
        .iter()
        .filter(|l| l.im > 0.0)
        .min_by(|a, b| a.re.abs().total_cmp(&b.re.abs()))
        .unwrap();
    let curve = HopfCurve::new(trivial, &x, omega, base.d, critical.im);
    let s = settings(0.02, 0.5);
    let start = solve_at(&curve, &hopf::unknowns(&x, omega, critical.im), base.d, &s).unwrap();
    assert!(
        (start.u[4] - omega).abs() < 1e-8,
        "{} vs {omega}",
        start.u[4]
    );
    let mut worst: (f64, f64) = (f64::NAN, 0.0);
    let mut points = Vec::new();
    for dir in [1.0, -1.0] {
        let t = &start.tangent * dir;
        let b = continue_branch(&curve, &start.u, base.d, &t, &s, &mut Quiet);
        eprintln!("c in D: {} points, stop {:?}", b.points.len(), b.stop);
        points.extend(b.points);
    }
    assert!(points.len() > 20);
    for q in &points {
        let params = with(&Params::default(), "D", q.lambda).unwrap();
        let c = an::omega_c(&whirl_parameters(&params)).unwrap();
        let diff = (q.u[4] - c).abs() / c;
        if diff > worst.1 {
            worst = (q.lambda, diff);
        }
    }
    eprintln!(
        "omega_c along c(D): largest relative difference {:e} at D = {}",
        worst.1, worst.0
    );
    assert!(worst.1 < 1e-9);
    let gap = |q: &&Point| (q.lambda - 0.3).abs();
    let near = points
        .iter()
        .min_by(|a, b| gap(a).total_cmp(&gap(b)))
        .unwrap();
    let at = solve_at(&curve, &near.u, 0.3, &s).unwrap();
    let omega_fig6 = fig6_point(&with(&Params::default(), "D", 0.3).unwrap(), "c")
        .detection
        .point
        .lambda;
    eprintln!(
        "c at D = 0.3: curve {:.10}, Fig. 6 {omega_fig6:.10}",
        at.u[4]
    );
    assert!((at.u[4] - omega_fig6).abs() < 1e-8);
}

// ---- Curves followed from p0 to p1 end where the one-parameter continuation at p1 finds
// the same bifurcation (the 1e-8 in ω): d of the full model in k_b, the fold of
// e3 in c. Each starts from the typed detection behind the figure's label at p0 and is
// compared with the typed detection at p1. ----

use stickwhirl::diagram::fig8::figure8_labelled;
use stickwhirl::model::Form;

/// Fig. 8 at `params`: its point `label`, typed (see [`fig6_point`]).
fn fig8_point(params: &Params, label: &str) -> Labelled {
    labelled_point(figure8_labelled, params, label)
}

/// `curve` followed from its solution at p0 (from the unknowns `u0`) to p1, solved at p1:
/// the unknowns there and the points on the way.
fn follow_to<P: Problem>(curve: &P, u0: &DVector<f64>, p0: f64, p1: f64) -> (Point, Vec<Point>) {
    let (lo, hi) = (p0.min(p1), p0.max(p1));
    // Steps scaled to the span (k_b runs over 150, c over 0.5): about 10-50 points.
    let span = hi - lo;
    let s = Settings {
        ds: 0.02 * span,
        ds_max: 0.1 * span,
        ..settings(lo, hi)
    };
    let start = solve_at(curve, u0, p0, &s).unwrap();
    let towards = if start.tangent[start.u.len()] * (p1 - p0) > 0.0 {
        1.0
    } else {
        -1.0
    };
    let b = continue_branch(
        curve,
        &start.u,
        p0,
        &(&start.tangent * towards),
        &s,
        &mut Quiet,
    );
    let last = b.points.last().unwrap();
    eprintln!(
        "{} points from {p0} to {:.6} ({:?})",
        b.points.len(),
        last.lambda,
        b.stop
    );
    // The loop stops at its first step out of [lo, hi]: within one step of p1.
    assert!((last.lambda - p1).abs() <= s.ds_max, "{:?}", b.stop);
    let end = solve_at(curve, &last.u, p1, &s).unwrap();
    (end, b.points)
}

/// (x, ω) of a located point as the unknowns of an equilibrium curve.
fn state_and_omega(l: &Labelled) -> DVector<f64> {
    let q = &l.detection.point;
    DVector::from_iterator(q.u.len() + 1, q.u.iter().copied().chain([q.lambda]))
}

/// d of the full model (Fig. 8: E3, slipping contact, reaches v_rel = 0 and E4, pure
/// rolling, begins) as a boundary curve in (ω, k_b) from the paper's k_b = 50 to 200: it
/// ends where Fig. 8 computed at k_b = 200 locates d (1e-8 in ω; both located to 1e-10 or
/// better, Newton to 1e-11). On the way ω_d, the stiff-wall limit k_b → ∞, is approached at
/// first order in 1/k_b: the observed order between k_b = 50, 100, 200 is 1 ± 0.2.
#[test]
fn the_curve_of_d_of_the_full_model_in_k_b_ends_at_fig8s_d() {
    let base = Params::default();
    let make = move |omega, p| {
        with(&base, "k_b", p).map(|params| Filippov::exact(FullPolar { params, omega }))
    };
    let d0 = fig8_point(&base, "d");
    let (mode, surface) = piece(&make(1.0, base.k_b).unwrap(), &d0);
    let curve = BoundaryCurve {
        field: ModeField::new(make, mode).unwrap(),
        surface: ModeSurface::new(make, mode, surface.expect("d is a boundary point")),
    };
    let n = FullPolar::NAMES.len();
    let omega_at = |k_b: f64| {
        let (end, _) = follow_to(&curve, &state_and_omega(&d0), base.k_b, k_b);
        end.u[n]
    };
    let (w100, w200) = (omega_at(100.0), omega_at(200.0));
    let params = with(&base, "k_b", 200.0).unwrap();
    let d1 = fig8_point(&params, "d");
    let diff = (w200 - d1.detection.point.lambda).abs();
    eprintln!(
        "d at k_b = 200: curve {w200:.10}, Fig. 8 {:.10}, difference {diff:e}",
        d1.detection.point.lambda
    );
    assert!(diff < 1e-8, "{diff:e}");
    // The same kind of point: d is still the end of E3's slipping piece at k_b = 200.
    assert_eq!(d1.kind, d0.kind);
    let limit = an::omega_d(&whirl_parameters(&base)).unwrap();
    let w50 = d0.detection.point.lambda;
    let e = [w50 - limit, w100 - limit, w200 - limit];
    let order = [(e[0] / e[1]).log2(), (e[1] / e[2]).log2()];
    eprintln!("omega_d = {limit:.10}: errors {e:?}, observed orders {order:?}");
    assert!(order.iter().all(|p| (p - 1.0).abs() < 0.2), "{order:?}");
}

/// The fold of e3 at the shipped `stable-e3` parameters (c = 3: e3 starts stable at f and
/// turns back at a smooth fold, Section 7.4) as a fold curve in (ω, c) from c = 3 to 3.5:
/// it ends where Fig. 6 computed at c = 3.5 locates e3's fold (1e-8 in ω). The fold's ω is
/// quadratic in an arclength error there, so the one-parameter point is located to far
/// better than 1e-8 by the loop's 1e-13 location tolerance.
#[test]
fn the_fold_curve_of_e3_in_c_ends_at_fig6s_fold() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let base = stickwhirl::session::load(&root.join("sessions/stable-e3.yaml"))
        .unwrap()
        .params;
    let fold_of_e3 = |params: &Params| {
        let mut s = EquilibriumSettings::default();
        s.continuation.locate_tol = 1e-13;
        let (_, located) = figure6_labelled(params, &s, &Watch::default()).unwrap();
        // e3 is the piece Fig. 6 enters at f: the fold on it is the one on the piece of f.
        let f = located.iter().find(|l| l.label == "f").unwrap().clone();
        let on_e3 = |l: &&Labelled| l.detection.change == Change::Fold && l.kind != f.kind;
        let folds: Vec<_> = located.iter().filter(on_e3).cloned().collect();
        assert_eq!(
            folds.len(),
            1,
            "{:?}",
            located.iter().map(|l| &l.label).collect::<Vec<_>>()
        );
        folds.into_iter().next().unwrap()
    };
    let make = whirl_polar("c", base);
    let f0 = fold_of_e3(&base);
    let (mode, _) = piece(&make(1.0, base.c).unwrap(), &f0);
    let curve = FoldCurve::new(
        ModeField::new(make, mode).unwrap(),
        &f0.detection.point.u,
        f0.detection.point.lambda,
        base.c,
    );
    check_jacobian(&curve, &state_and_omega(&f0), base.c);
    let (end, points) = follow_to(&curve, &state_and_omega(&f0), base.c, 3.5);
    let f1 = fold_of_e3(&with(&base, "c", 3.5).unwrap());
    let diff = (end.u[3] - f1.detection.point.lambda).abs();
    eprintln!(
        "e3's fold at c = 3.5: curve {:.10}, Fig. 6 {:.10}, difference {diff:e}; \
         from omega = {:.10} at c = 3",
        end.u[3], f1.detection.point.lambda, f0.detection.point.lambda
    );
    assert!(diff < 1e-8, "{diff:e}");
    assert!((end.u.rows(0, 3) - &f1.detection.point.u).amax() < 1e-6);
    assert!(points.len() > 3);
}

/// Where a smooth bifurcation curve meets a boundary curve: E2's Hopf curve (H1 of Fig. 8)
/// in (ω, T0) ends where the Hopf equilibrium reaches the wall, r = R_c — there it is f,
/// whose ω is the exact ω_f of (7.8) at r = R_c (T0 enters only the torsion, so ω_f does not
/// depend on it). The loop locates the boundary as a codimension-2 point of the curve; its ω
/// agrees with ω_f to 1e-9 relative (f = 0 and r = R_c solved to Newton's 1e-11, the
/// boundary located to 1e-13 in arclength).
#[test]
fn e2s_hopf_curve_in_t0_meets_the_wall_at_omega_f() {
    use stickwhirl::diagram::curve::{Request, follow};
    let base = Params::default();
    let request = Request {
        figure: 8,
        label: "H1",
        param: "T0",
        from: base.t0,
        to: 2.0,
    };
    let curve = follow(&base, &request, &Watch::default()).unwrap();
    let walls: Vec<_> = curve
        .codim2
        .iter()
        .filter(|d| d.name == "boundary")
        .collect();
    assert_eq!(walls.len(), 1, "{:?}", curve.codim2);
    let meet = walls[0];
    assert!(meet.located);
    let omega_f = an::omega_f(&whirl_parameters(&base)).unwrap();
    let diff = (meet.omega - omega_f).abs() / omega_f;
    eprintln!(
        "H1 meets the wall at T0 = {:.10}, omega = {:.12}; omega_f = {omega_f:.12}, relative difference {diff:e}",
        meet.p, meet.omega
    );
    assert!(diff < 1e-9, "{diff:e}");
    assert!(curve.omega_at_to.is_none(), "the curve ends at the wall");
}
