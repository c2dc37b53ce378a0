//! Pseudo-arclength continuation: the project's own, one loop for every [`Problem`].
//!
//! The loop, [`Run::steps`], reads top to bottom: predict along the tangent; correct by Newton's method on
//! the bordered system [F; tᵀ(x − x_pred)] = 0; compute the tangent, spectrum and region
//! at the new point; compare with the previous point (detection is a comparison of two
//! values); locate what changed by bisection on the step length, re-running the same
//! corrector from the previous point (or, for a region boundary the bisection cannot
//! reach, walk up to it with halving steps); record; adapt the step. A branch always
//! ends with a [`StopReason`].
//!
//! A residual or Jacobian that cannot be evaluated is the problem's [`ProblemError`] (a
//! residual with a non-finite entry counts as one, checked here for every problem): the
//! corrector halves a Newton step that leaves the problem's domain, and a corrector that
//! fails ends with the error's message (e.g. "shot failed at lambda = …: more than …
//! steps") in [`StopReason::CorrectorFailed`]. A converged point whose tangent cannot be
//! computed keeps the secant as its direction and is the branch's last point.

use super::problem::{Problem, ProblemError, Spectrum, SpectrumKind, finite};
use super::spectrum::SpectrumError;
use crate::dynamics::EventKind;
use nalgebra::{Complex, DMatrix, DVector};

/// Settings of one branch, validated at construction.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Settings {
    /// Initial arclength step.
    pub ds: f64,
    pub ds_min: f64,
    pub ds_max: f64,
    pub max_steps: usize,
    /// Parameter window: the branch stops on leaving it.
    pub lambda_min: f64,
    pub lambda_max: f64,
    /// Newton tolerance on |F| and on the update.
    pub newton_tol: f64,
    pub newton_max_iter: usize,
    /// Bisection tolerance on the parameter when locating a detected change.
    pub locate_tol: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            ds: 0.01,
            ds_min: 1e-8,
            ds_max: 0.05,
            max_steps: 2000,
            lambda_min: 0.0,
            lambda_max: 10.0,
            newton_tol: 1e-11,
            newton_max_iter: 12,
            locate_tol: 1e-10,
        }
    }
}

impl Settings {
    /// Check the invariants ds_min ≤ ds ≤ ds_max, a non-empty window, positive tolerances.
    pub fn validate(&self) -> Result<(), String> {
        let ok = self.ds_min > 0.0
            && self.ds_min <= self.ds.abs()
            && self.ds.abs() <= self.ds_max
            && self.lambda_min < self.lambda_max
            && self.newton_tol > 0.0
            && self.locate_tol > 0.0
            && self.newton_max_iter > 0;
        if ok {
            Ok(())
        } else {
            Err(format!("invalid continuation settings: {self:?}"))
        }
    }
}

/// One solution on a branch.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    pub u: DVector<f64>,
    pub lambda: f64,
    pub spectrum: Spectrum,
    pub region: Vec<f64>,
    /// The discrete event signature: the kinds of a periodic orbit's events in their order
    /// along it (empty for problems without one).
    pub signature: Vec<EventKind>,
    /// Unit tangent (u, λ) at the point, oriented along the branch.
    pub tangent: DVector<f64>,
    /// What the problem measures of the solution ([`Problem::measured`]), taken while its
    /// evaluation is at hand: a figure draws the point from these without solving again.
    pub measured: Vec<f64>,
}

#[cfg(test)]
impl Point {
    /// A point of a one-unknown problem at `lambda` with nothing else computed, for the
    /// tests of what reads only λ and the region values.
    pub(crate) fn bare(lambda: f64, region: Vec<f64>) -> Point {
        Point {
            u: DVector::zeros(1),
            lambda,
            spectrum: super::Spectrum {
                kind: super::SpectrumKind::Multipliers,
                values: Vec::new(),
                unstable: 0,
            },
            region,
            signature: Vec::new(),
            tangent: DVector::zeros(2),
            measured: Vec::new(),
        }
    }
}

/// What a comparison of two consecutive points found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Change {
    /// The parameter component of the tangent changed sign.
    Fold,
    /// det of the bordered Jacobian changed sign without a fold.
    BranchPoint,
    /// A complex pair crossed the imaginary axis.
    Hopf,
    /// A complex pair of multipliers crossed the unit circle.
    NeimarkSacker,
    /// A real multiplier crossed −1.
    PeriodDoubling,
    /// The discrete event signature changed (e.g. a stick phase appears): a boundary point
    /// that the branch passes through.
    Signature,
    /// A real eigenvalue crossed zero (seen in the spectrum without a fold or branch test).
    RealCrossing,
    /// Region value `i` reached zero: the solution leaves this smooth piece.
    Boundary(usize),
    /// The problem's own test function `i` changed sign (see [`Problem::test_functions`]):
    /// e.g. a codimension-2 point on a curve of bifurcations.
    Test(usize),
}

/// How well a detected change is located.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Location {
    /// Bisection closed its bracket to `locate_tol`.
    Converged,
    /// Bisection cannot reach it: found from one side as the zero of a measure that vanishes
    /// there, at `lambda` with the error estimate `error` (see [`super::extrapolate`]).
    Extrapolated { lambda: f64, error: f64 },
    /// A bracket that did not close, or none.
    Guess,
}

impl Location {
    /// Whether the point counts as located: converged, or extrapolated to within
    /// [`EXTRAPOLATED_TOL`](super::extrapolate::EXTRAPOLATED_TOL).
    pub fn located(&self) -> bool {
        match self {
            Location::Converged => true,
            Location::Extrapolated { error, .. } => *error <= super::extrapolate::EXTRAPOLATED_TOL,
            Location::Guess => false,
        }
    }
}

/// A located change: the point on the branch where it happens.
#[derive(Clone, Debug, PartialEq)]
pub struct Detection {
    pub change: Change,
    pub point: Point,
    pub location: Location,
    /// Index of the last recorded point before the change.
    pub after_index: usize,
    /// For a signature change: the located point on the old side (the bracket's other end).
    pub before: Option<Point>,
    /// For a located signature change: the point past its wall layer on the new side, where
    /// the new side's spectrum is read (see [`super::layer`]).
    pub past: Option<Box<Point>>,
    /// A smooth detection inside the wall layer of the signature change next to it: part of
    /// that discontinuous bifurcation, not one of its own (see [`super::layer::layers`]).
    pub in_layer: bool,
}

impl Detection {
    /// Where the change is: the extrapolated parameter if it was extrapolated, else the
    /// point's.
    pub fn lambda(&self) -> f64 {
        match self.location {
            Location::Extrapolated { lambda, .. } => lambda,
            _ => self.point.lambda,
        }
    }
}

/// Why a branch ended.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case", tag = "reason")]
pub enum StopReason {
    MaxSteps,
    LeftWindow {
        lambda: f64,
    },
    DsMin {
        lambda: f64,
    },
    CorrectorFailed {
        lambda: f64,
        message: String,
    },
    SpectrumFailed {
        lambda: f64,
        message: String,
    },
    /// The solution reached the boundary of the smooth piece (region value `index`).
    Boundary {
        index: usize,
        lambda: f64,
    },
    Cancelled,
    /// The diagram engine stopped the run where it ran onto a branch computed before
    /// (see [`super::engine::DiagramBranch::joins`]).
    Joined {
        lambda: f64,
    },
}

/// A computed branch.
#[derive(Clone, Debug)]
pub struct Branch {
    pub points: Vec<Point>,
    pub detections: Vec<Detection>,
    pub stop: StopReason,
}

/// What watches a branch run: it sees each recorded point (progress, streaming) and may
/// ask the run to stop before its next step (cancellation). A figure's runs are watched by
/// a [`Control`](super::Control) shared with the thread that shows them.
pub trait Observer {
    fn on_point(&mut self, _p: &Point) {}
    fn cancelled(&self) -> bool {
        false
    }
}

impl<O: Observer + ?Sized> Observer for &mut O {
    fn on_point(&mut self, p: &Point) {
        (**self).on_point(p);
    }
    fn cancelled(&self) -> bool {
        (**self).cancelled()
    }
}

/// No-op observer.
#[derive(Clone, Copy, Debug, Default)]
pub struct Quiet;
impl Observer for Quiet {}

/// Solve `p` at the fixed parameter `lambda` from the guess `u` (Newton on the bordered
/// system whose tangent is the λ direction): how a located point is re-solved with other
/// settings, or a point of one figure found again for a branch switch.
pub fn solve_at<P: Problem>(
    p: &P,
    u: &DVector<f64>,
    lambda: f64,
    s: &Settings,
) -> Result<Point, StopReason> {
    let mut along = DVector::zeros(u.len() + 1);
    along[u.len()] = 1.0;
    let settings = Settings { max_steps: 0, ..*s };
    let mut b = continue_branch(p, u, lambda, &along, &settings, &mut Quiet);
    if b.points.is_empty() {
        Err(b.stop)
    } else {
        Ok(b.points.swap_remove(0))
    }
}

/// The corrector of every step on its own: Newton on [F(u, λ); tᵀ((u, λ) − x_pred)] = 0
/// from the predictor x_pred = (`u`, `lambda`), returning the solution and the number of
/// Newton iterations it took — so that its convergence can be measured
/// (benches/conditioning.rs). With t = e_λ it is the Newton of [`solve_at`].
pub fn corrector<P: Problem>(
    p: &P,
    u: &DVector<f64>,
    lambda: f64,
    t: &DVector<f64>,
    s: &Settings,
) -> Result<(DVector<f64>, f64, usize), String> {
    let (x, iterations) = correct(p, &join(u, lambda), t, s, f64::INFINITY)?;
    let (u, lambda) = split(&x);
    Ok((u, lambda, iterations))
}

/// One predictor–corrector step of arclength `ds` from `from` along its tangent: a point a
/// given distance further along the branch (e.g. just past a located boundary point).
pub fn step_from<P: Problem>(p: &P, from: &Point, ds: f64, s: &Settings) -> Result<Point, String> {
    match step_or_secant(p, from, ds, s)? {
        (q, None) => Ok(q),
        (_, Some(no_tangent)) => Err(no_tangent),
    }
}

/// [`step_from`], keeping a converged point that has no tangent (its direction the
/// secant, see [`tangent_or_secant`]) with the reason.
fn step_or_secant<P: Problem>(
    p: &P,
    from: &Point,
    ds: f64,
    s: &Settings,
) -> Result<(Point, Option<String>), String> {
    let x_from = join(&from.u, from.lambda);
    let x_pred = &x_from + &from.tangent * ds;
    // The tangent at a located boundary point may be off the new side's direction (the
    // branch has a corner there), so the corrector may move several times the step.
    let (x, _) = correct(p, &x_pred, &from.tangent, s, 10.0 * ds.abs())?;
    let (t, no_tangent) = tangent_or_secant(p, &x, &x_from, &from.tangent)?;
    Ok((make_point(p, x, t).map_err(|e| e.to_string())?, no_tangent))
}

/// The distance between two points in (u, λ).
fn distance(a: &Point, b: &Point) -> f64 {
    (&join(&a.u, a.lambda) - &join(&b.u, b.lambda)).norm()
}

fn join(u: &DVector<f64>, lambda: f64) -> DVector<f64> {
    let mut x = DVector::zeros(u.len() + 1);
    x.rows_mut(0, u.len()).copy_from(u);
    x[u.len()] = lambda;
    x
}

fn split(x: &DVector<f64>) -> (DVector<f64>, f64) {
    let n = x.len() - 1;
    (x.rows(0, n).into_owned(), x[n])
}

/// The bordered matrix [J; tᵀ].
fn bordered(j: &DMatrix<f64>, t: &DVector<f64>) -> DMatrix<f64> {
    let n = j.nrows();
    let mut b = DMatrix::zeros(n + 1, n + 1);
    b.rows_mut(0, n).copy_from(j);
    b.row_mut(n).copy_from(&t.transpose());
    b
}

/// F(u, λ) with every entry finite, or why not: the one place where a problem's
/// non-finite residual becomes an error.
fn residual<P: Problem>(p: &P, u: &DVector<f64>, l: f64) -> Result<DVector<f64>, ProblemError> {
    let f = p.residual(u, l)?;
    finite(f.as_slice(), "residual", l)?;
    Ok(f)
}

/// [∂F/∂u | ∂F/∂λ] with every entry finite, or why not.
fn jacobian<P: Problem>(p: &P, u: &DVector<f64>, l: f64) -> Result<DMatrix<f64>, ProblemError> {
    let j = p.jacobian(u, l)?;
    finite(j.as_slice(), "Jacobian", l)?;
    Ok(j)
}

/// Unit tangent: solves [J; t_refᵀ] t = e_{n+1}, oriented along `t_ref`; or why there is
/// none (the Jacobian cannot be evaluated, or the bordered matrix is singular).
pub fn tangent<P: Problem>(
    p: &P,
    x: &DVector<f64>,
    t_ref: &DVector<f64>,
) -> Result<DVector<f64>, String> {
    let (u, l) = split(x);
    let b = bordered(
        &jacobian(p, &u, l).map_err(|e| format!("no tangent: {e}"))?,
        t_ref,
    );
    let mut rhs = DVector::zeros(x.len());
    rhs[x.len() - 1] = 1.0;
    let t = b
        .lu()
        .solve(&rhs)
        .ok_or_else(|| format!("no tangent: singular bordered Jacobian at lambda = {l}"))?;
    let t = t.normalize();
    Ok(if t.dot(t_ref) < 0.0 { -t } else { t })
}

/// The tangent at a converged `x`, or, where there is none (beside the end of a branch a
/// shot of the central-difference ω column can fail while the residual is defined), the
/// unit secant from `from` with the reason: the point is a solution, only its direction
/// is approximate. `Err` if the secant is empty too.
fn tangent_or_secant<P: Problem>(
    p: &P,
    x: &DVector<f64>,
    from: &DVector<f64>,
    t_ref: &DVector<f64>,
) -> Result<(DVector<f64>, Option<String>), String> {
    match tangent(p, x, t_ref) {
        Ok(t) => Ok((t, None)),
        Err(message) => {
            let chord = x - from;
            let len = chord.norm();
            if len > 0.0 && len.is_finite() {
                Ok((chord / len, Some(message)))
            } else {
                Err(message)
            }
        }
    }
}

/// Newton on [F(x); tᵀ(x − x_pred)] = 0. Returns the point and the iteration count.
/// Newton on the bordered system from `x_pred`. A solution more than `max_move` from the
/// predictor is refused: the corrector has jumped to another part of the solution set
/// (another branch through the hyperplane, or the far side of a sharp turn).
fn correct<P: Problem>(
    p: &P,
    x_pred: &DVector<f64>,
    t: &DVector<f64>,
    s: &Settings,
    max_move: f64,
) -> Result<(DVector<f64>, usize), String> {
    correct_from(p, x_pred, x_pred, t, s, max_move, Converged::Stepped)
}

/// [`correct`] for a step of the predictor–corrector ([`Converged::Step`]), which is taken
/// again shorter when it fails.
fn correct_step<P: Problem>(
    p: &P,
    x_pred: &DVector<f64>,
    t: &DVector<f64>,
    s: &Settings,
) -> Result<(DVector<f64>, usize), String> {
    correct_from(p, x_pred, x_pred, t, s, f64::INFINITY, Converged::Step)
}

/// Which iterate Newton returns.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Converged {
    /// The one after a step below `newton_tol` (relative) computed from a residual below
    /// 10 `newton_tol`; its own residual, and with it the point's shot, is evaluated by the
    /// check that the step stays in the problem's domain.
    Stepped,
    /// As `Stepped`, but an iterate whose step is below [`EXACT`] is returned itself: its
    /// shot is the one made already, so a start that is a solution to rounding costs one
    /// shot. The locator's trials start at the interpolation between two solutions (see
    /// [`between`]), which late in a bisection is one. (Returning the evaluated iterate at
    /// `newton_tol` instead was tried: its error, ~1e-10, moved changes of event structure
    /// by up to 4e-8 in ω, through the margins of the events near them.)
    Evaluated,
    /// As `Stepped`, for a step of the predictor–corrector, which is taken again shorter
    /// when its correction fails: a correction whose residual grows above [`DIVERGED`] times
    /// its first is given up at once, rather than after `newton_max_iter` shots.
    Step,
}

/// [`correct`] on the hyperplane tᵀ(x − x_pred) = 0 from another `start` (e.g. one
/// interpolated between two solutions nearby), returning the iterate `returned` says.
fn correct_from<P: Problem>(
    p: &P,
    start: &DVector<f64>,
    x_pred: &DVector<f64>,
    t: &DVector<f64>,
    s: &Settings,
    max_move: f64,
    returned: Converged,
) -> Result<(DVector<f64>, usize), String> {
    let within = |x: DVector<f64>, it: usize| {
        let moved = (&x - x_pred).norm();
        if moved > max_move {
            return Err(format!(
                "the corrector converged {moved:e} away from the predictor at lambda = {} \
                 (more than the step, {max_move:e})",
                x[x.len() - 1]
            ));
        }
        Ok((x, it))
    };
    let mut x = start.clone();
    // The iterates so far, x_0 = x_pred first (see the cycle below).
    let mut iterates = vec![x.clone()];
    let mut first = f64::INFINITY;
    for it in 1..=s.newton_max_iter {
        let (u, l) = split(&x);
        let f = residual(p, &u, l).map_err(|e| e.to_string())?;
        if returned == Converged::Step && f.amax() > DIVERGED * first {
            return Err(format!(
                "Newton diverged at lambda = {l}: |F| = {:e} after {first:e} at the predictor",
                f.amax()
            ));
        }
        if it == 1 {
            first = f.amax();
        }
        let mut rhs = join(&f, t.dot(&(&x - x_pred)));
        rhs.neg_mut();
        let b = bordered(&jacobian(p, &u, l).map_err(|e| e.to_string())?, t);
        let mut dx = b
            .lu()
            .solve(&rhs)
            .ok_or_else(|| format!("singular bordered Jacobian at lambda = {l}"))?;
        let small = |dx: &DVector<f64>, x: &DVector<f64>| {
            dx.amax() <= s.newton_tol * x.amax().max(1.0) && f.amax() <= 10.0 * s.newton_tol
        };
        if returned == Converged::Evaluated && dx.amax() <= EXACT * x.amax().max(1.0) {
            return within(x, it);
        }
        // Far from a solution a full step can leave the problem's domain (a negative period,
        // a shot that fails): halve it until the residual is defined, at most 8 times. Still
        // undefined, the step is taken, and the next iteration ends with the reason.
        let defined = |x: &DVector<f64>| {
            let (u, l) = split(x);
            residual(p, &u, l).is_ok()
        };
        for _ in 0..8 {
            if defined(&(&x + &dx)) {
                break;
            }
            dx *= 0.5;
        }
        x += &dx;
        if small(&dx, &x) {
            return within(x, it);
        }
        // Newton cycling: an iterate back within 10⁻¹² (relative) of an earlier one,
        // x_it ≈ x_j, repeats the iterates j + 1 … it, none of which converged, up to
        // rounding. Beside a kink of the residual (P6 next to the wall) Newton cycles like
        // that with periods 2–6 at |F| ≈ 10⁻²–10⁻⁶, so the iterations left are not made and
        // the run ends at the cycle's member x_N would have been (its |F| in the message is
        // then the same to ~10⁻⁷ relative, not to the bit). The last iterate is left out: one
        // that barely moved has not converged only because its residual was still above
        // the tolerance, and the next may be.
        let back = |y: &DVector<f64>| (y - &x).amax() <= CYCLE * x.amax().max(1.0);
        if let Some(j) = iterates[..it - 1].iter().position(back) {
            x = iterates[j + (s.newton_max_iter - j) % (it - j)].clone();
            break;
        }
        iterates.push(x.clone());
    }
    let (u, l) = split(&x);
    let size = match residual(p, &u, l) {
        Ok(f) => format!("|F| = {:e}", f.amax()),
        Err(e) => e.to_string(),
    };
    Err(format!(
        "Newton did not converge in {} iterations at lambda = {l} ({size})",
        s.newton_max_iter,
    ))
}

fn make_point<P: Problem>(p: &P, x: DVector<f64>, t: DVector<f64>) -> Result<Point, SpectrumError> {
    let (u, lambda) = split(&x);
    let spectrum = p.spectrum(&u, lambda)?;
    let region = p.region(&u, lambda);
    let signature = p.signature(&u, lambda);
    let measured = p.measured(&u, lambda);
    Ok(Point {
        u,
        lambda,
        spectrum,
        region,
        signature,
        tangent: t,
        measured,
    })
}

/// The sign of det [J; tᵀ] (branch-point test); NaN where the Jacobian cannot be
/// evaluated: a test value that is not finite detects no crossing (see `smooth_changes`).
fn bordered_det_sign<P: Problem>(p: &P, pt: &Point) -> f64 {
    jacobian(p, &pt.u, pt.lambda).map_or(f64::NAN, |j| {
        bordered(&j, &pt.tangent).determinant().signum()
    })
}

/// A test function over the values of one kind (complex with Im > 0, or real): the product
/// of the signs of `dist` times the smallest |dist|. It changes sign exactly when one of the
/// values crosses (dist = 0), and not when the value nearest the boundary changes identity
/// (which a plain "nearest value" test would mistake for a crossing).
fn signed_nearest(
    values: &[nalgebra::Complex<f64>],
    complex: bool,
    dist: impl Fn(&nalgebra::Complex<f64>) -> f64,
) -> f64 {
    let ds: Vec<f64> = values
        .iter()
        .filter(|l| (l.im.abs() > 1e-8 * l.norm().max(1.0)) == complex)
        .filter(|l| !complex || l.im > 0.0)
        .map(dist)
        .collect();
    if ds.is_empty() {
        return f64::INFINITY;
    }
    let sign: f64 = ds.iter().map(|d| d.signum()).product();
    sign * ds.iter().fold(f64::INFINITY, |m, d| m.min(d.abs()))
}

/// Π_{i<j} g(λ_i, λ_j) (real: the factors come in conjugate pairs). With g = λ_i + λ_j it
/// vanishes where a complex pair is on the imaginary axis (a Hopf point) or two real
/// eigenvalues are opposite (a neutral saddle); with g = μ_i μ_j − 1, where a complex pair
/// is on the unit circle (Neimark–Sacker) or two real multipliers are reciprocal. Unlike a
/// test on "the pair nearest the boundary" it is continuous where a pair turns real.
fn pair_product(
    v: &[nalgebra::Complex<f64>],
    g: impl Fn(nalgebra::Complex<f64>, nalgebra::Complex<f64>) -> nalgebra::Complex<f64>,
) -> f64 {
    // Factors that vanish to rounding are left out: a pair that sits on the boundary for
    // every parameter value (a neutral torsional pair when the friction curve is flat, δ = 0
    // or T_0 = 0) would otherwise hold the product at zero and hide every real crossing.
    let scale = v.iter().map(|l| l.norm()).fold(1.0, f64::max);
    let mut prod = nalgebra::Complex::new(1.0, 0.0);
    for i in 0..v.len() {
        for j in i + 1..v.len() {
            let factor = g(v[i], v[j]);
            if factor.norm() > 1e-12 * scale * scale {
                prod *= factor;
            }
        }
    }
    if v.len() < 2 { f64::INFINITY } else { prod.re }
}

/// Whether a located point is the oscillatory bifurcation its test function stands for: a
/// complex pair on the imaginary axis (unit circle, away from 1), not a neutral saddle.
fn is_oscillatory(pt: &Point) -> bool {
    let scale = pt
        .spectrum
        .values
        .iter()
        .map(|l| l.norm())
        .fold(1.0, f64::max);
    pt.spectrum.values.iter().any(|l| {
        l.im > 1e-8 * scale
            && match pt.spectrum.kind {
                SpectrumKind::Eigenvalues => l.re.abs() < 1e-6 * scale,
                SpectrumKind::Multipliers => (l.norm() - 1.0).abs() < 1e-6 && l.arg().abs() > 1e-2,
            }
    })
}

/// The continuous test functions of a point:
/// 0 fold (dλ/ds), 1 branch point (sign of the bordered determinant),
/// 2 Hopf or Neimark–Sacker ([`pair_product`]), 3 a real eigenvalue through 0
/// (equilibria only: a periodic orbit always has its trivial multiplier at 1),
/// 4 period doubling (μ + 1 of the real multiplier nearest −1; periodic orbits only).
fn tests<P: Problem>(p: &P, pt: &Point) -> [f64; 5] {
    let v = &pt.spectrum.values;
    if !p.spectral_tests() {
        let fold = pt.tangent[pt.tangent.len() - 1];
        let inf = f64::INFINITY;
        return [fold, bordered_det_sign(p, pt), inf, inf, inf];
    }
    let (oscillatory, real, flip) = match pt.spectrum.kind {
        SpectrumKind::Eigenvalues => (
            pair_product(v, |a, b| a + b),
            signed_nearest(v, false, |l| l.re),
            f64::INFINITY,
        ),
        SpectrumKind::Multipliers => {
            // det(Φ + I) = Π(μ + 1): complex pairs contribute |μ + 1|² > 0, so its sign
            // changes exactly when a real multiplier crosses −1 — however far past −1 it
            // goes within one step (near grazing it runs to −20 in 1e-3 of ω).
            let flip = v
                .iter()
                .fold(Complex::new(1.0, 0.0), |acc, l| acc * (l + 1.0))
                .re;
            // The trivial multiplier (nearest 1) is left out of the Neimark–Sacker product.
            let trivial = v
                .iter()
                .enumerate()
                .min_by(|a, b| (a.1 - 1.0).norm().total_cmp(&(b.1 - 1.0).norm()))
                .map(|(i, _)| i);
            let others: Vec<_> = v
                .iter()
                .enumerate()
                .filter(|(i, _)| Some(*i) != trivial)
                .map(|(_, l)| *l)
                .collect();
            (
                pair_product(&others, |a, b| a * b - 1.0),
                f64::INFINITY,
                flip,
            )
        }
    };
    [
        pt.tangent[pt.tangent.len() - 1],
        bordered_det_sign(p, pt),
        oscillatory,
        real,
        flip,
    ]
}

/// Continue a branch from a converged (or nearly converged) start `(u0, λ0)` in the
/// direction `t0` (a vector in (u, λ) space; only its orientation matters). `obs` sees
/// every recorded point and may cancel the run between steps.
pub fn continue_branch<P: Problem, O: Observer>(
    p: &P,
    u0: &DVector<f64>,
    lambda0: f64,
    t0: &DVector<f64>,
    s: &Settings,
    obs: &mut O,
) -> Branch {
    let mut run = Run {
        p,
        s,
        obs,
        points: Vec::new(),
        detections: Vec::new(),
        ds: s.ds.abs(),
        retries: 0,
        first_try: None,
    };
    let stop = match s.validate().and_then(|()| start(p, u0, lambda0, t0, s)) {
        Ok(first) => run.steps(first),
        Err(message) => StopReason::CorrectorFailed {
            lambda: lambda0,
            message,
        },
    };
    let mut detections = run.detections;
    super::layer::absorb_layers(p, &mut detections, s);
    Branch {
        points: run.points,
        detections,
        stop,
    }
}

/// The first point: the start corrected on the hyperplane through it normal to `t0` (what
/// [`continue_branch`] begins with; a switching rule may try a start with it first).
pub fn start<P: Problem>(
    p: &P,
    u0: &DVector<f64>,
    lambda0: f64,
    t0: &DVector<f64>,
    s: &Settings,
) -> Result<Point, String> {
    let t0 = t0.normalize();
    let (x, _) = correct(p, &join(u0, lambda0), &t0, s, f64::INFINITY)?;
    let t = tangent(p, &x, &t0).map_err(|e| format!("at the start: {e}"))?;
    make_point(p, x, t).map_err(|e| e.to_string())
}

/// One branch run: what the loop in [`Run::steps`] carries from step to step. The last
/// recorded point is always the one the next step starts from.
struct Run<'a, P, O> {
    p: &'a P,
    s: &'a Settings,
    obs: &'a mut O,
    points: Vec<Point>,
    detections: Vec<Detection>,
    /// Arclength of the next step.
    ds: f64,
    /// Shorter retries of a step whose change of event structure stayed a guess.
    retries: usize,
    /// The first of those tries, kept when its bracket was the narrowest (see `retry`).
    first_try: Option<Step>,
}

/// A step taken: its end point, what was located on the way, the corrector's iterations,
/// and its arclength.
struct Step {
    next: Point,
    found: Vec<Detection>,
    iters: usize,
    ds: f64,
}

impl<P: Problem, O: Observer> Run<'_, P, O> {
    /// The loop: predict and correct → end at a region boundary → detect and locate → record
    /// → adapt the step.
    fn steps(&mut self, first: Point) -> StopReason {
        self.record(first);
        for _ in 0..self.s.max_steps {
            if self.obs.cancelled() {
                return StopReason::Cancelled;
            }
            let (next, iters, no_tangent) = match self.predict_correct() {
                Ok(step) => step,
                Err(stop) => return self.stopped(stop),
            };
            if let Some(i) = next.region.iter().position(|&h| h <= 0.0) {
                return self.end_at_boundary(i);
            }
            let Some(step) = self.detect(next, iters) else {
                continue; // taken again, shorter
            };
            let same_structure = self.last().signature == step.next.signature;
            let lambda = step.next.lambda;
            for d in step.found {
                let d = self.extrapolated(d);
                self.detections.push(d);
            }
            self.record(step.next);
            if lambda < self.s.lambda_min || lambda > self.s.lambda_max {
                return StopReason::LeftWindow { lambda };
            }
            self.adapt(step.ds, same_structure, step.iters);
            if let Some(message) = no_tangent {
                // No direction to step along from the point just recorded: the branch ends
                // as when no step converges (at the region boundary it was about to cross,
                // or with the reason).
                let stop = give_up(&self.points, &mut self.detections, self.ds, message);
                return self.stopped(stop);
            }
        }
        StopReason::MaxSteps
    }

    /// The branch stops with `stop`; at a region boundary, its end is extrapolated.
    fn stopped(&mut self, stop: StopReason) -> StopReason {
        if let StopReason::Boundary { index, .. } = stop {
            self.extrapolate_end(index);
        }
        stop
    }

    fn last(&self) -> &Point {
        self.points
            .last()
            .expect("a run records its first point before any step")
    }

    fn record(&mut self, pt: Point) {
        self.p.adapt(&pt.u, pt.lambda);
        self.obs.on_point(&pt);
        self.points.push(pt);
    }

    /// Predict along the tangent and correct, halving the step on failure; below ds_min the
    /// branch ends (at a region boundary if it was about to leave its region).
    ///
    /// A converged point without a tangent (see [`tangent_or_secant`]) is returned with
    /// the reason: it is the branch's last point.
    fn predict_correct(&mut self) -> Result<(Point, usize, Option<String>), StopReason> {
        let (p, s) = (self.p, self.s);
        let prev = self.points.last().expect("a first point");
        let x_prev = join(&prev.u, prev.lambda);
        let tried = self.ds;
        let (x, iters) = loop {
            let x_pred = &x_prev + &prev.tangent * self.ds;
            match correct_step(p, &x_pred, &prev.tangent, s) {
                Ok(ok) => break ok,
                Err(message) => {
                    self.ds *= 0.5;
                    if self.ds < s.ds_min {
                        return Err(give_up(&self.points, &mut self.detections, tried, message));
                    }
                }
            }
        };
        let (t, no_tangent) =
            tangent_or_secant(p, &x, &x_prev, &prev.tangent).map_err(|message| {
                StopReason::CorrectorFailed {
                    lambda: x[x.len() - 1],
                    message,
                }
            })?;
        let next = make_point(p, x, t).map_err(|e| StopReason::SpectrumFailed {
            lambda: prev.lambda,
            message: e.to_string(),
        })?;
        Ok((next, iters, no_tangent))
    }

    /// A region value reached zero within the step: the branch ends at the located boundary
    /// (walked up to where bisection along the tangent cannot reach it).
    fn end_at_boundary(&mut self, i: usize) -> StopReason {
        let prev = self.last().clone();
        let (p, s) = (self.p, self.s);
        let (mut pt, mut location) = locate(p, &prev, self.ds, s, |q: &Point| q.region[i]);
        if location == Location::Guess {
            // The last point walked is the boundary point.
            let mut walked;
            (walked, location) = approach(p, &prev, self.ds, s, i);
            pt = walked.pop().unwrap_or(prev);
            for q in walked {
                self.record(q);
            }
        }
        let lambda = pt.lambda;
        self.detections.push(Detection {
            change: Change::Boundary(i),
            point: pt.clone(),
            location,
            after_index: self.points.len() - 1,
            before: None,
            past: None,
            in_layer: false,
        });
        self.record(pt);
        self.extrapolate_end(i);
        StopReason::Boundary { index: i, lambda }
    }

    /// A change of event structure that bisection could not locate, extrapolated from its
    /// old side where the problem's margins allow (kept a guess otherwise).
    fn extrapolated(&self, d: Detection) -> Detection {
        if d.change != Change::Signature || d.location != Location::Guess {
            return d;
        }
        match super::extrapolate::structure_change(self.p, &d) {
            Some(location) => Detection { location, ..d },
            None => d,
        }
    }

    /// The branch stopped at region value `i`'s boundary: where the problem says the
    /// branch truly ends beyond it, that end, extrapolated from the last points, becomes
    /// the location of the boundary detection.
    fn extrapolate_end(&mut self, i: usize) {
        let Some(offset) = self.p.end_offset(i) else {
            return;
        };
        if let Some(location) = super::extrapolate::branch_end(&self.points, i, offset)
            && let Some(d) = self.detections.last_mut()
        {
            d.location = location;
        }
    }

    /// Locate what changed between the last point and `next`. The event structure may
    /// change within the step (several times): each change is located. Across one the
    /// spectrum jumps, so smooth test functions are compared only within each piece of one
    /// structure — between the step's ends and the located points — and the jump path of
    /// each located boundary point classifies it instead. The detections are in their
    /// order along the step. `None`: the step is to be taken again, shorter.
    fn detect(&mut self, next: Point, iters: usize) -> Option<Step> {
        let (p, s, ds) = (self.p, self.s, self.ds);
        let (changes, pieces) = structure_changes(p, self.last(), &next, ds, s);
        let after_index = self.points.len() - 1;
        let mut found = Vec::new();
        let mut pieces = pieces.into_iter();
        for (point, location, before) in changes {
            if let Some((from, to, len)) = pieces.next() {
                found.extend(smooth_changes(p, &from, &to, len, s, after_index));
            }
            found.push(Detection {
                change: Change::Signature,
                point,
                location,
                after_index,
                before,
                past: None,
                in_layer: false,
            });
        }
        for (from, to, len) in pieces {
            found.extend(smooth_changes(p, &from, &to, len, s, after_index));
        }
        self.retry(Step {
            next,
            found,
            iters,
            ds,
        })
    }

    /// A change of event structure that bisection could not locate is usually one of
    /// several in a long step, on the far side of a steep layer, or beside a corner where a
    /// bisection point's corrector fails: take the step again, shorter (at most three
    /// times), before settling for the bracket. A narrow bracket that the shorter steps do
    /// not mend (beside the rolling onset on P4) is taken from the first step, whose
    /// bracket is the tightest; one they do mend (where the oscillatory whirl loses its
    /// stick phase at ω = 2.03951) is located.
    fn retry(&mut self, step: Step) -> Option<Step> {
        let guess = |f: &[Detection], wide_only: bool| {
            f.iter().any(|d| {
                d.change == Change::Signature
                    && d.location == Location::Guess
                    && (!wide_only
                        || d.before
                            .as_ref()
                            .is_none_or(|b| distance(b, &d.point) > WIDE))
            })
        };
        let mut step = step;
        if guess(&step.found, false) {
            if self.retries < 3 && 0.5 * self.ds >= self.s.ds_min {
                if self.retries == 0 && !guess(&step.found, true) {
                    self.first_try = Some(step);
                }
                self.retries += 1;
                self.ds *= 0.5;
                return None;
            }
            if let Some(first) = self.first_try.take() {
                step = first;
            }
        }
        self.first_try = None;
        self.retries = 0;
        Some(step)
    }

    /// The next step's length from the one just taken (`ds`), by the corrector's work.
    fn adapt(&mut self, ds: f64, same_structure: bool, iters: usize) {
        let s = self.s;
        self.ds = if !same_structure {
            // After a change of event structure, step short: the structure often changes
            // again close by, and each piece should get points of its own.
            (ds * 0.25).max(s.ds_min)
        } else if iters <= 3 {
            (ds * 1.5).min(s.ds_max)
        } else if iters > 6 {
            (ds * 0.7).max(s.ds_min)
        } else {
            ds
        };
    }
}

/// Why a branch ends when no step down to ds_min converged: at the region boundary it was
/// about to cross (recorded, unlocated), or with the corrector's failure.
fn give_up(
    points: &[Point],
    detections: &mut Vec<Detection>,
    tried: f64,
    message: String,
) -> StopReason {
    let prev = points.last().expect("a first point");
    if let Some(i) = about_to_leave(points, tried) {
        detections.push(Detection {
            change: Change::Boundary(i),
            point: prev.clone(),
            location: Location::Guess,
            after_index: points.len() - 1,
            before: None,
            past: None,
            in_layer: false,
        });
        return StopReason::Boundary {
            index: i,
            lambda: prev.lambda,
        };
    }
    StopReason::CorrectorFailed {
        lambda: prev.lambda,
        message,
    }
}

/// The region value that the branch was about to take through zero when no step down to
/// ds_min converged: its line through the last two points reaches zero within the step
/// `tried` (arclength). The problem is undefined beyond its region (an orbit shrinking onto
/// an equilibrium cannot be shot below a size of about 1e-5), so there the corrector fails
/// just before the boundary instead of stepping past it; the branch ends at that boundary,
/// unlocated (a figure extrapolates it, see `diagram::periodic_branches`).
fn about_to_leave(points: &[Point], tried: f64) -> Option<usize> {
    let [.., b, a] = points else {
        return None;
    };
    let d = distance(a, b);
    (0..a.region.len().min(b.region.len())).find(|&i| {
        let (ha, hb) = (a.region[i], b.region[i]);
        hb > ha && ha > 0.0 && ha * d / (hb - ha) <= tried
    })
}

/// The growth of the residual over its value at the predictor past which a step's
/// correction counts as diverging. Newton near a solution shrinks the residual; a
/// correction that has grown it tenfold is far from the solution it started beside, and
/// its shots get dearer as the iterates wander (orbits with more events and longer
/// periods: in Fig. 9, 24 of the 133 corrections from a predictor that failed went beyond
/// |F| = 1, and took two thirds of the time spent on failing ones). There the largest
/// growth in a correction that converged is 5.3 times; 47 of those that failed grew past
/// 10 times (docs/numerics.md).
const DIVERGED: f64 = 10.0;

/// How close (relative to |x|∞) an iterate must come back to an earlier one for Newton
/// to count as cycling.
const CYCLE: f64 = 1e-12;

/// How many Newton iterations a locator's trial gets from the interpolated start before
/// it starts again from the tangent's predictor: from a start that close, Newton that has
/// not converged in that many will not (it is beside a corner of the branch).
const INTERPOLATED_ITERATIONS: usize = 4;

/// How small (relative to |x|∞) a Newton step must be for the iterate it was computed at
/// to count as the solution itself ([`Converged::Evaluated`]): a thousandth of
/// `newton_tol`'s default, near the rounding of the residual.
const EXACT: f64 = 1e-14;

/// A bracket (arclength) wide enough that the shortest retried step's location is kept
/// even when it is still a guess (see the retries in `run`).
const WIDE: f64 = 1e-3;

/// How far apart (in units of `locate_tol`) the two ends of a converged bracket may lie.
const JOINED: f64 = 1e4;

/// Walk up to the boundary of region value `i` along the branch where bisection along
/// one tangent cannot: from the last point inside, steps that land outside or fail are
/// halved, the others taken (each from the point before, with its own tangent), until
/// the step is below `locate_tol` (converged: the boundary lies within it) or four
/// steps in a row fail (a guess). A point inside without a tangent is walked to, and the
/// walk goes no further (every later step fails). Returns the points walked, all inside.
fn approach<P: Problem>(
    p: &P,
    prev: &Point,
    ds: f64,
    s: &Settings,
    i: usize,
) -> (Vec<Point>, Location) {
    let (mut h, mut walked, mut failed, mut stuck) = (0.5 * ds, Vec::new(), 0, false);
    while failed < 4 {
        if h <= s.locate_tol {
            return (walked, Location::Converged);
        }
        let step = if stuck {
            Err(String::new())
        } else {
            step_or_secant(p, walked.last().unwrap_or(prev), h, s)
        };
        match step {
            Ok((q, no_tangent)) if q.region.get(i).is_some_and(|&v| v > 0.0) => {
                stuck = no_tangent.is_some();
                walked.push(q);
                failed = 0;
            }
            Ok(_) => h *= 0.5,
            Err(_) => {
                h *= 0.5;
                failed += 1;
            }
        }
    }
    (walked, Location::Guess)
}

/// The located changes of event structure between `prev` and `next` (at most four; each
/// with the bracket's end on the old side), and the pieces of one structure between them
/// as (start, end, arclength).
#[allow(clippy::type_complexity)]
fn structure_changes<P: Problem>(
    p: &P,
    prev: &Point,
    next: &Point,
    ds: f64,
    s: &Settings,
) -> (
    Vec<(Point, Location, Option<Point>)>,
    Vec<(Point, Point, f64)>,
) {
    let (mut changes, mut pieces) = (Vec::new(), Vec::new());
    let mut from = prev.clone();
    let mut left = ds;
    for _ in 0..4 {
        if from.signature == next.signature {
            break;
        }
        let (mut pt, mut location, mut before) = locate_structure_change(p, &from, left, s);
        if before.is_none() {
            // No bracket along the tangent (at a located boundary point near a steep corner
            // it may point anywhere): search along the chord to the step's end, which is
            // known to be on the new side.
            let chord = &join(&next.u, next.lambda) - &join(&from.u, from.lambda);
            let len = chord.norm();
            if len == 0.0 {
                break;
            }
            let along = Point {
                tangent: chord / len,
                ..from.clone()
            };
            (pt, location, before) = locate_structure_change(p, &along, len, s);
        }
        let done = distance(&pt, &from);
        left = distance(&pt, next);
        // An unconverged location still brackets the change: go on from it unless it made
        // no progress.
        let stuck = done == 0.0 || pt.signature == from.signature;
        if stuck {
            break;
        }
        // The piece of the old structure before this change (empty without a bracket).
        let end = before.clone().unwrap_or_else(|| from.clone());
        let len = distance(&end, &from);
        pieces.push((from.clone(), end, len));
        changes.push((pt.clone(), location, before));
        if left <= s.locate_tol {
            return (changes, pieces);
        }
        from = pt;
    }
    if from.signature == next.signature {
        let len = if changes.is_empty() { ds } else { left };
        pieces.push((from, next.clone(), len));
    }
    (changes, pieces)
}

/// Smooth bifurcations between two points of one event structure, `len` apart along the
/// tangent of `from`: a sign change of a test function, located.
fn smooth_changes<P: Problem>(
    p: &P,
    from: &Point,
    to: &Point,
    len: f64,
    s: &Settings,
    after_index: usize,
) -> Vec<Detection> {
    if from.signature != to.signature || len <= 0.0 {
        return Vec::new();
    }
    let (a, b) = (tests(p, from), tests(p, to));
    let crossed = |k: usize| a[k].is_finite() && b[k].is_finite() && a[k] * b[k] < 0.0;
    let fold = crossed(0);
    let oscillatory = match to.spectrum.kind {
        SpectrumKind::Eigenvalues => Change::Hopf,
        SpectrumKind::Multipliers => Change::NeimarkSacker,
    };
    let candidates = [
        (fold, Change::Fold, 0),
        (!fold && crossed(1), Change::BranchPoint, 1),
        (crossed(2), oscillatory, 2),
        (!fold && !crossed(1) && crossed(3), Change::RealCrossing, 3),
        (crossed(4), Change::PeriodDoubling, 4),
    ];
    let mut found = own_changes(p, from, to, len, s, after_index);
    for (hit, change, k) in candidates {
        if !hit {
            continue;
        }
        let (point, location) = locate(p, from, len, s, |q: &Point| tests(p, q)[k]);
        if k == 2 && !is_oscillatory(&point) {
            continue;
        }
        found.push(Detection {
            change,
            point,
            location,
            after_index,
            before: None,
            past: None,
            in_layer: false,
        });
    }
    found
}

/// Sign changes of the problem's own test functions between two points of one event
/// structure (see [`Problem::test_functions`]), located like the loop's own.
fn own_changes<P: Problem>(
    p: &P,
    from: &Point,
    to: &Point,
    len: f64,
    s: &Settings,
    after_index: usize,
) -> Vec<Detection> {
    let (a, b) = (
        p.test_functions(&from.u, from.lambda),
        p.test_functions(&to.u, to.lambda),
    );
    let crossed = |k: usize| a[k].is_finite() && b[k].is_finite() && a[k] * b[k] < 0.0;
    (0..a.len().min(b.len()))
        .filter(|&k| crossed(k))
        .map(|k| {
            let test = |q: &Point| {
                p.test_functions(&q.u, q.lambda)
                    .get(k)
                    .copied()
                    .unwrap_or(f64::NAN)
            };
            let (point, location) = locate(p, from, len, s, test);
            Detection {
                change: Change::Test(k),
                point,
                location,
                after_index,
                before: None,
                past: None,
                in_layer: false,
            }
        })
        .collect()
}

/// Locate the zero of a test function between `prev` (σ = 0) and the step of length `ds`
/// taken from it, by bisection (Illinois) on σ: each trial solves on the hyperplane
/// tᵀ(x − x_prev) = σ (see [`Line`]). Converged when the bracket is below `locate_tol` in
/// arclength (so below it in λ too).
fn locate<P: Problem>(
    p: &P,
    prev: &Point,
    ds: f64,
    s: &Settings,
    test: impl Fn(&Point) -> f64,
) -> (Point, Location) {
    let s = &locator_settings(s);
    let line = Line::new(p, prev, ds, s);
    let Some(mut pb) = line.end().and_then(|x| line.point(x)) else {
        return (prev.clone(), Location::Guess);
    };
    let (mut a, mut fa, mut pa) = (0.0, test(prev), prev.clone());
    let (mut b, mut fb) = (ds, test(&pb));
    let mut side = 0i8;
    for _ in 0..100 {
        if (b - a).abs() <= s.locate_tol {
            // The two ends must be one piece of branch, not two solution sets that the
            // corrector reached from neighbouring predictors.
            let location = if distance(&pa, &pb) <= JOINED * s.locate_tol {
                Location::Converged
            } else {
                Location::Guess
            };
            return (pb, location);
        }
        let mut c = if fa.is_finite() && fb.is_finite() && fa != fb {
            (a * fb - b * fa) / (fb - fa)
        } else {
            0.5 * (a + b)
        };
        if !(c > a.min(b) && c < a.max(b)) {
            c = 0.5 * (a + b);
        }
        let start = between((a, &x_of(&pa)), (b, &x_of(&pb)), c);
        let Some(pc) = line.solve(c, start).and_then(|x| line.point(x)) else {
            return (pb, Location::Guess);
        };
        let fc = test(&pc);
        if fc == 0.0 {
            return (pc, Location::Converged);
        }
        if (fc > 0.0) == (fa > 0.0) {
            (a, fa, pa) = (c, fc, pc);
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        } else {
            (b, fb, pb) = (c, fc, pc);
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        }
    }
    (pb, Location::Guess)
}

/// Locate where the event signature changes from `prev`'s within the step of length `ds`
/// taken from it, by bisection on σ (a predicate has nothing to interpolate), also
/// returning the bracket's end on the side of `prev`. A trial reads the signature only, so
/// only the two points returned get a spectrum and a direction.
fn locate_structure_change<P: Problem>(
    p: &P,
    prev: &Point,
    ds: f64,
    s: &Settings,
) -> (Point, Location, Option<Point>) {
    let s = &locator_settings(s);
    let line = Line::new(p, prev, ds, s);
    let old = |x: &DVector<f64>| {
        let (u, l) = split(x);
        p.signature(&u, l) == prev.signature
    };
    let give_up = || (prev.clone(), Location::Guess, None);
    let Some(mut xb) = line.end() else {
        return give_up();
    };
    let (mut a, mut xa, mut b) = (0.0, line.x_prev.clone(), ds);
    // `prev`, at 0, has its tangent already; a bisection point gets its own.
    let ends = |line: &Line<P>, a: f64, xa: DVector<f64>, xb: DVector<f64>| {
        let before = if a != 0.0 {
            line.end_point(xa)?
        } else {
            prev.clone()
        };
        Some((line.end_point(xb)?, before))
    };
    if old(&xb) {
        // The corrector from the step's end found a point on the old side (the branch is
        // steep there): no bracket.
        return line
            .end_point(xb)
            .map_or_else(give_up, |q| (q, Location::Guess, None));
    }
    let mut location = Location::Guess;
    for _ in 0..100 {
        if (b - a).abs() <= s.locate_tol {
            // The two ends must be one piece of branch (see `locate`).
            if (&xa - &xb).norm() <= JOINED * s.locate_tol {
                location = Location::Converged;
            }
            break;
        }
        let c = 0.5 * (a + b);
        let Some(xc) = line.solve(c, between((a, &xa), (b, &xb), c)) else {
            break;
        };
        if old(&xc) {
            (a, xa) = (c, xc);
        } else {
            (b, xb) = (c, xc);
        }
    }
    match ends(&line, a, xa, xb) {
        Some((pb, before)) => (pb, location, Some(before)),
        None => give_up(),
    }
}

/// The point on the segment from `xa` (at σ = a) to `xb` (at σ = b) at σ = c: the start of
/// the corrector at c. Its error shrinks with the square of the bracket, so that late in a
/// bisection the start is already a solution to within the tolerance.
fn between((a, xa): (f64, &DVector<f64>), (b, xb): (f64, &DVector<f64>), c: f64) -> DVector<f64> {
    xa + (xb - xa) * ((c - a) / (b - a))
}

fn x_of(q: &Point) -> DVector<f64> {
    join(&q.u, q.lambda)
}

/// The solutions on the hyperplanes tᵀ(x − x_prev) = σ of a locator's line x_prev + σ t
/// (t the tangent at `prev`), for σ within a step of length `ds`.
///
/// A trial starts from the interpolation between the bracket's ends ([`between`]), not
/// from the tangent's predictor, so that late in a bisection it costs one or two shots
/// instead of three or four ([`Converged::Evaluated`]). (A chord method with the residual
/// alone — a shot without the variational equations costs a fifth — was tried and
/// dropped: that shot's steps differ, so its flow map differs from the one with Φ by the
/// integration error, ~2e-11, which the conditioning of the orbits magnifies to ~1e-9 in
/// the located points.)
struct Line<'a, P: Problem> {
    p: &'a P,
    prev: &'a Point,
    x_prev: DVector<f64>,
    ds: f64,
    s: &'a Settings,
}

/// Near a boundary the residual is only piecewise smooth (a grazing orbit's flow map has a
/// 3/2-power term), so Newton converges more slowly there than along the branch.
fn locator_settings(s: &Settings) -> Settings {
    Settings {
        newton_max_iter: 2 * s.newton_max_iter,
        ..*s
    }
}

impl<'a, P: Problem> Line<'a, P> {
    fn new(p: &'a P, prev: &'a Point, ds: f64, s: &'a Settings) -> Self {
        Line {
            p,
            prev,
            x_prev: x_of(prev),
            ds,
            s,
        }
    }

    /// A solution further than this from its hyperplane's foot is another part of the
    /// solution set.
    fn max_move(&self) -> f64 {
        2.0 * self.ds.abs().max(self.s.ds_min)
    }

    /// The solution at σ = ds, by the full corrector from the tangent's predictor.
    fn end(&self) -> Option<DVector<f64>> {
        let x_pred = &self.x_prev + &self.prev.tangent * self.ds;
        let (x, _) = correct(self.p, &x_pred, &self.prev.tangent, self.s, self.max_move()).ok()?;
        Some(x)
    }

    /// The solution at σ, by the corrector from `start`, or, where that fails, from the
    /// tangent's predictor. (Across the corner of a branch at a change of event
    /// structure, the interpolation between two ends on either side is off the branch by
    /// the corner's angle times the bracket; with the central-difference ω column Newton
    /// from there failed beside P4c.2, where the predictor's start converges.)
    fn solve(&self, sigma: f64, start: DVector<f64>) -> Option<DVector<f64>> {
        let anchor = &self.x_prev + &self.prev.tangent * sigma;
        let from = |start: &DVector<f64>, s: &Settings| {
            correct_from(
                self.p,
                start,
                &anchor,
                &self.prev.tangent,
                s,
                self.max_move(),
                Converged::Evaluated,
            )
            .ok()
            .map(|(x, _)| x)
        };
        let first = Settings {
            newton_max_iter: INTERPOLATED_ITERATIONS,
            ..*self.s
        };
        from(&start, &first).or_else(|| from(&anchor, self.s))
    }

    /// The point at a solution x: its direction (the secant from `prev` where there is no
    /// tangent), spectrum, region and signature.
    fn point(&self, x: DVector<f64>) -> Option<Point> {
        let (t, _) = tangent_or_secant(self.p, &x, &self.x_prev, &self.prev.tangent).ok()?;
        make_point(self.p, x, t).ok()
    }

    /// [`Line::point`], with `prev`'s tangent where x has no direction (an end of a
    /// bisection, which reads only the signature).
    fn end_point(&self, x: DVector<f64>) -> Option<Point> {
        let t = match tangent_or_secant(self.p, &x, &self.x_prev, &self.prev.tangent) {
            Ok((t, _)) => t,
            Err(_) => self.prev.tangent.clone(),
        };
        make_point(self.p, x, t).ok()
    }
}
