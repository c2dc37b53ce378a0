//! The continuation engine on textbook problems with known answers: a fold (λ = x²), a
//! pitchfork (λx = x³) and the Hopf normal form (eigenvalues λ ± i, Hopf at λ = 0 with
//! frequency 1). Located points must sit within the location tolerance of the exact ones.

use nalgebra::{DMatrix, DVector};
use stickwhirl::continuation::spectrum::{eigenvalues, unstable_count};
use stickwhirl::continuation::*;

struct Textbook {
    f: fn(&DVector<f64>, f64) -> DVector<f64>,
    n: usize,
}

impl Problem for Textbook {
    fn dim(&self) -> usize {
        self.n
    }
    fn residual(&self, u: &DVector<f64>, l: f64) -> Result<DVector<f64>, ProblemError> {
        Ok((self.f)(u, l))
    }
    /// Central differences (step 1e-6): exact for these polynomials up to O(h²)·F''' ≈ 1e-12.
    fn jacobian(&self, u: &DVector<f64>, l: f64) -> Result<DMatrix<f64>, ProblemError> {
        let h = 1e-6;
        let mut j = DMatrix::zeros(self.n, self.n + 1);
        for c in 0..=self.n {
            let (mut up, mut um, mut lp, mut lm) = (u.clone(), u.clone(), l, l);
            if c < self.n {
                up[c] += h;
                um[c] -= h;
            } else {
                lp += h;
                lm -= h;
            }
            j.set_column(c, &(((self.f)(&up, lp) - (self.f)(&um, lm)) / (2.0 * h)));
        }
        Ok(j)
    }
    fn spectrum(&self, u: &DVector<f64>, l: f64) -> Result<Spectrum, spectrum::SpectrumError> {
        let j = self
            .jacobian(u, l)
            .expect("polynomial")
            .columns(0, self.n)
            .into_owned();
        let values = eigenvalues(&j)?;
        let unstable = unstable_count(&values, 1e-10);
        Ok(Spectrum {
            kind: SpectrumKind::Eigenvalues,
            values,
            unstable,
        })
    }
}

fn settings() -> Settings {
    Settings {
        ds: 0.01,
        ds_max: 0.05,
        lambda_min: -1.0,
        lambda_max: 1.0,
        ..Settings::default()
    }
}

fn found(b: &Branch, c: Change) -> &Detection {
    b.detections
        .iter()
        .find(|d| d.change == c)
        .unwrap_or_else(|| panic!("no {c:?} in {:?}", b.detections))
}

#[test]
fn fold_of_lambda_equals_x_squared() {
    let p = Textbook {
        f: |u, l| DVector::from_element(1, l - u[0] * u[0]),
        n: 1,
    };
    let start = DVector::from_element(1, -0.5);
    let b = continue_branch(
        &p,
        &start,
        0.25,
        &DVector::from_vec(vec![1.0, -1.0]),
        &settings(),
        &mut Quiet,
    );
    let d = found(&b, Change::Fold);
    assert_eq!(d.location, Location::Converged);
    assert!(
        d.point.lambda.abs() < 1e-9 && d.point.u[0].abs() < 1e-4,
        "{:?}",
        d.point
    );
    // Stability exchange: x < 0 unstable (eigenvalue −2x > 0), x > 0 stable.
    assert!(!b.points[0].spectrum.stable() && b.points.last().unwrap().spectrum.stable());
    assert!(
        matches!(b.stop, StopReason::LeftWindow { .. }),
        "{:?}",
        b.stop
    );
}

#[test]
fn pitchfork_of_lambda_x_minus_x_cubed() {
    let p = Textbook {
        f: |u, l| DVector::from_element(1, l * u[0] - u[0].powi(3)),
        n: 1,
    };
    let b = continue_branch(
        &p,
        &DVector::from_element(1, 0.0),
        -0.5,
        &DVector::from_vec(vec![0.0, 1.0]),
        &settings(),
        &mut Quiet,
    );
    let d = found(&b, Change::BranchPoint);
    assert!(d.point.lambda.abs() < 1e-9, "{:?}", d.point.lambda);
}

#[test]
fn hopf_of_the_normal_form() {
    let p = Textbook {
        f: |u, l| {
            let r2 = u[0] * u[0] + u[1] * u[1];
            DVector::from_vec(vec![
                l * u[0] - u[1] - u[0] * r2,
                u[0] + l * u[1] - u[1] * r2,
            ])
        },
        n: 2,
    };
    let b = continue_branch(
        &p,
        &DVector::zeros(2),
        -0.5,
        &DVector::from_vec(vec![0.0, 0.0, 1.0]),
        &settings(),
        &mut Quiet,
    );
    let d = found(&b, Change::Hopf);
    assert_eq!(d.location, Location::Converged);
    assert!(d.point.lambda.abs() < 1e-9, "Hopf at {}", d.point.lambda);
    let omega = d
        .point
        .spectrum
        .values
        .iter()
        .map(|l| l.im.abs())
        .fold(0.0, f64::max);
    assert!((omega - 1.0).abs() < 1e-9, "frequency {omega}");
    assert!(b.points[0].spectrum.stable() && !b.points.last().unwrap().spectrum.stable());
}

/// ż = (λ + iω0) z + (a + ib) z|z|² in real form: at λ = 0 a Hopf point with frequency ω0
/// and first Lyapunov coefficient l1 = 2a/ω0 in Kuznetsov's normalisation ⟨q, q⟩ = 1
/// (with q = (1, −i)/√2 the coordinate of the normal form is z/√2, which doubles the cubic
/// coefficient: for f = −x|x|², C(q, q, q̄) = −4q and l1 = −4/(2ω0)).
fn normal_form_jacobian(w0: f64, a: f64, b: f64) -> impl Fn(&DVector<f64>) -> DMatrix<f64> {
    move |u: &DVector<f64>| {
        let (x, y) = (u[0], u[1]);
        let r2 = x * x + y * y;
        // f1 = −ω0 y + (a x − b y) r², f2 = ω0 x + (b x + a y) r² (at λ = 0).
        DMatrix::from_row_slice(
            2,
            2,
            &[
                a * r2 + (a * x - b * y) * 2.0 * x,
                -w0 - b * r2 + (a * x - b * y) * 2.0 * y,
                w0 + b * r2 + (b * x + a * y) * 2.0 * x,
                a * r2 + (b * x + a * y) * 2.0 * y,
            ],
        )
    }
}

#[test]
fn first_lyapunov_coefficient_of_normal_forms() {
    use stickwhirl::continuation::hopf::first_lyapunov;
    for (w0, a, b) in [(1.0, -1.0, 0.0), (2.0, -2.0, 0.5), (1.5, 0.6, -0.3)] {
        let jac = normal_form_jacobian(w0, a, b);
        let l1 = first_lyapunov(&jac, &DVector::zeros(2), w0).unwrap();
        // B and C come from central differences of the Jacobian: O(h²) ≈ 1e-6 relative
        // for C with h = 1e-3 on these cubic fields (exact up to rounding, in fact).
        assert!(
            (l1 - 2.0 * a / w0).abs() < 1e-6,
            "l1 = {l1}, expected {}",
            2.0 * a / w0
        );
    }
}

/// u = λ, defined only for λ ≤ 0.5: beyond, the residual is an error (`nan` false) or, for
/// a problem that does not say why, a NaN inside `Ok` (`nan` true).
struct Bounded {
    nan: bool,
}

impl Problem for Bounded {
    fn dim(&self) -> usize {
        1
    }
    fn residual(&self, u: &DVector<f64>, l: f64) -> Result<DVector<f64>, ProblemError> {
        match (l > 0.5, self.nan) {
            (false, _) => Ok(DVector::from_element(1, u[0] - l)),
            (true, true) => Ok(DVector::from_element(1, f64::NAN)),
            (true, false) => Err(ProblemError::Domain {
                lambda: l,
                reason: "the test model ends at 0.5".into(),
            }),
        }
    }
    fn jacobian(&self, u: &DVector<f64>, l: f64) -> Result<DMatrix<f64>, ProblemError> {
        self.residual(u, l)?;
        Ok(DMatrix::from_row_slice(1, 2, &[1.0, -1.0]))
    }
    fn spectrum(&self, _: &DVector<f64>, _: f64) -> Result<Spectrum, spectrum::SpectrumError> {
        Ok(one_stable_eigenvalue())
    }
}

/// Where the residual stops being defined, the branch ends there with the corrector's
/// failure, and its message is the problem's reason (or, for a NaN inside `Ok`, names the
/// non-finite residual), not a generic Newton failure.
#[test]
fn a_residual_error_ends_the_branch_with_its_reason() {
    for (nan, reason) in [
        (false, "outside the problem's domain at lambda = 0.5"),
        (true, "non-finite residual at lambda = 0.5"),
    ] {
        let b = continue_branch(
            &Bounded { nan },
            &DVector::from_element(1, 0.0),
            0.0,
            &DVector::from_vec(vec![1.0, 1.0]),
            &settings(),
            &mut Quiet,
        );
        let StopReason::CorrectorFailed { lambda, message } = &b.stop else {
            panic!("{:?}", b.stop);
        };
        // The steps halve down to ds_min = 1e-8 (arclength) at the edge.
        assert!(
            *lambda <= 0.5 && *lambda > 0.5 - 1e-7,
            "stopped at {lambda}"
        );
        eprintln!("stopped at lambda = {lambda}: {message}");
        assert!(message.starts_with(reason), "{message}");
        if !nan {
            assert!(message.ends_with("the test model ends at 0.5"), "{message}");
        }
        assert!(b.points.iter().all(|p| p.lambda <= 0.5));
    }
}

/// The unit circle x² + λ² = 1 (a run never leaves its window by itself), with an event
/// signature that changes where x crosses 0.8 (λ = ±0.6): a curved branch through two
/// boundary points.
struct Circle;

impl Problem for Circle {
    fn dim(&self) -> usize {
        1
    }
    fn residual(&self, u: &DVector<f64>, l: f64) -> Result<DVector<f64>, ProblemError> {
        Ok(DVector::from_element(1, u[0] * u[0] + l * l - 1.0))
    }
    fn jacobian(&self, u: &DVector<f64>, l: f64) -> Result<DMatrix<f64>, ProblemError> {
        Ok(DMatrix::from_row_slice(1, 2, &[2.0 * u[0], 2.0 * l]))
    }
    fn spectrum(&self, u: &DVector<f64>, _: f64) -> Result<Spectrum, spectrum::SpectrumError> {
        Ok(Spectrum {
            kind: SpectrumKind::Eigenvalues,
            values: vec![nalgebra::Complex::new(-2.0 * u[0], 0.0)],
            unstable: 0,
        })
    }
    fn signature(&self, u: &DVector<f64>, _: f64) -> Vec<stickwhirl::dynamics::EventKind> {
        if u[0] > 0.8 {
            vec![stickwhirl::dynamics::EventKind::ContactStart]
        } else {
            Vec::new()
        }
    }
}

/// Each change of event signature is located by bisection to `locate_tol` (1e-10 in
/// arclength) at x = 0.8, and both located points — the change and the bracket's end on the
/// old side — carry the branch's own tangent there, (x, −λ) up to sign: bisection reads only
/// the signature of its trial points, but what it returns is continued from (a tangent left
/// at the step's start would be off by the step's turning, ~1e-2 here).
#[test]
fn located_signature_changes_carry_their_own_tangents() {
    let b = continue_branch(
        &Circle,
        &DVector::from_element(1, 0.6),
        -0.8,
        &DVector::from_vec(vec![1.0, 0.0]),
        &Settings {
            lambda_min: -0.9,
            lambda_max: 0.9,
            ..settings()
        },
        &mut Quiet,
    );
    let changes: Vec<&Detection> = b
        .detections
        .iter()
        .filter(|d| d.change == Change::Signature)
        .collect();
    assert_eq!(changes.len(), 2, "{:?}", b.detections);
    for (d, lambda) in changes.into_iter().zip([-0.6, 0.6]) {
        assert_eq!(d.location, Location::Converged);
        let before = d.before.as_ref().expect("the bracket's old end");
        for q in [&d.point, before] {
            assert!((q.u[0] - 0.8).abs() < 1e-9, "x = {}", q.u[0]);
            assert!((q.lambda - lambda).abs() < 1e-9, "lambda = {}", q.lambda);
            // The tangent of the level set through q, exact at a point that solves the
            // circle only to the corrector's tolerance (a located point is the last
            // iterate evaluated, |F| < 1e-10).
            let exact = DVector::from_vec(vec![-q.lambda, q.u[0]]).normalize();
            let off = (&q.tangent - &exact)
                .norm()
                .min((&q.tangent + &exact).norm());
            assert!(off < 1e-12, "tangent {:?} at {}", q.tangent, q.lambda);
        }
    }
}

fn circle_run(control: &mut Control, max_steps: usize) -> Branch {
    let s = Settings {
        max_steps,
        ..Settings::default()
    };
    let t0 = DVector::from_vec(vec![0.0, 1.0]);
    continue_branch(
        &Circle,
        &DVector::from_element(1, 1.0),
        0.0,
        &t0,
        &s,
        control,
    )
}

/// A `Control` shared by clones counts the points of every run it watches.
#[test]
fn a_control_counts_every_recorded_point_across_clones() {
    let control = Control::new();
    let a = circle_run(&mut control.clone(), 7);
    let b = circle_run(&mut control.clone(), 5);
    assert_eq!(a.stop, StopReason::MaxSteps);
    assert_eq!(control.points(), a.points.len() + b.points.len());
    assert_eq!(a.points.len(), 8, "the start and one point per step");
}

#[test]
fn a_cancelled_control_stops_a_run_before_its_first_step() {
    let control = Control::new();
    control.cancel();
    let b = circle_run(&mut control.clone(), 100);
    assert_eq!(b.stop, StopReason::Cancelled);
    assert_eq!(b.points.len(), 1, "only the corrected start");
}

/// The corrector on its own counts its Newton iterations: at fixed λ (t = e_λ) on
/// u² − λ = 0 from u = 3, λ = 4, as many as a scalar Newton with the same stopping rule
/// (|Δx| ≤ tol·max(|x|∞, 1) and |F| ≤ 10 tol before the step): its last step is 100
/// times below both bounds and the one before far above, so the central-difference
/// Jacobian's 1e-9 relative error cannot change the count; on a linear problem, two (the
/// exact step, then the check of it).
#[test]
fn the_corrector_reports_its_newton_iterations() {
    use stickwhirl::continuation::palc::corrector;
    let s = Settings {
        newton_tol: 1e-9,
        ..settings()
    };
    let along = DVector::from_vec(vec![0.0, 1.0]);
    let square = Textbook {
        f: |u, l| DVector::from_element(1, u[0] * u[0] - l),
        n: 1,
    };
    let (u, l, iterations) =
        corrector(&square, &DVector::from_element(1, 3.0), 4.0, &along, &s).unwrap();
    let (mut x, mut expected) = (3.0_f64, 0);
    loop {
        expected += 1;
        let f = x * x - 4.0;
        let dx = -f / (2.0 * x);
        x += dx;
        if dx.abs() <= s.newton_tol * x.abs().max(4.0) && f.abs() <= 10.0 * s.newton_tol {
            break;
        }
    }
    assert_eq!(expected, 5);
    assert_eq!(iterations, expected);
    assert!((u[0] - 2.0).abs() < 1e-12 && l == 4.0, "u = {u}, λ = {l}");
    let linear = Textbook {
        f: |u, l| DVector::from_element(1, 3.0 * u[0] - l),
        n: 1,
    };
    let (u, _, iterations) =
        corrector(&linear, &DVector::from_element(1, 5.0), 3.0, &along, &s).unwrap();
    assert_eq!(iterations, 2);
    assert!((u[0] - 1.0).abs() < 1e-12, "u = {u}");
}

/// The spectrum of the one-dimensional test problems: a single eigenvalue −1.
fn one_stable_eigenvalue() -> Spectrum {
    Spectrum {
        kind: SpectrumKind::Eigenvalues,
        values: vec![nalgebra::Complex::new(-1.0, 0.0)],
        unstable: 0,
    }
}

/// F(u, λ) = sign(u)·√|u| (any λ): Newton at fixed λ maps u to u − F/F′ = −u, a cycle of
/// period 2 that never converges. Counts its residual evaluations.
struct Cycling {
    residuals: std::cell::Cell<usize>,
}

impl Problem for Cycling {
    fn dim(&self) -> usize {
        1
    }
    fn residual(&self, u: &DVector<f64>, _: f64) -> Result<DVector<f64>, ProblemError> {
        self.residuals.set(self.residuals.get() + 1);
        Ok(DVector::from_element(1, u[0].signum() * u[0].abs().sqrt()))
    }
    fn jacobian(&self, u: &DVector<f64>, _: f64) -> Result<DMatrix<f64>, ProblemError> {
        Ok(DMatrix::from_row_slice(
            1,
            2,
            &[0.5 / u[0].abs().sqrt(), 0.0],
        ))
    }
    fn spectrum(&self, _: &DVector<f64>, _: f64) -> Result<Spectrum, spectrum::SpectrumError> {
        Ok(one_stable_eigenvalue())
    }
}

/// Newton that comes back to an earlier iterate stops (`palc::correct`): on the period-2
/// cycle u → −u it fails after 2 iterations instead of the budget's 10 (each iteration
/// evaluates the residual twice: at the iterate and, to check the step, at the next), with
/// the failure the full budget gives: the 10th iterate (= u0, the period being 2) and its
/// residual. Without the stop it evaluates 2 × 10 + 1 residuals.
#[test]
fn newton_that_cycles_stops_with_the_failure_the_full_budget_would_give() {
    let p = Cycling {
        residuals: std::cell::Cell::new(0),
    };
    let s = Settings {
        newton_max_iter: 10,
        ..settings()
    };
    let u0 = DVector::from_element(1, 0.25);
    let along = DVector::from_vec(vec![0.0, 1.0]);
    let e = palc::corrector(&p, &u0, 0.0, &along, &s).unwrap_err();
    eprintln!("{e} after {} residuals", p.residuals.get());
    assert!(
        e.starts_with("Newton did not converge in 10 iterations at lambda = 0 (|F| = 5e-1)"),
        "{e}"
    );
    assert!(p.residuals.get() <= 6, "{} residuals", p.residuals.get());
}
