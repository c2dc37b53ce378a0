//! Conditioning of the shooting problem on the chain P2 → P3 → P4 of Fig. 9 (issue 13,
//! item 4): counts and norms, not times, so a plain program (`harness = false`, no
//! criterion). Run: `cargo bench --bench conditioning`.
//!
//! For a sample of the chain's orbits — every k-th point of each segment (at most
//! [`PER_SEGMENT`]), and the [`NEAREST`] points of a segment nearest in ω to each of its
//! located discontinuous points (P3a/P3b past the grazing orbit at 2.3631, P4a beside its
//! rolling onset 2.4010, …) — with the ω column by central differences and by the
//! sensitivity, it measures the continuation's own corrector (Newton on the bordered
//! system, on the hyperplane normal to the tangent: at fixed ω a fold in ω would make it
//! singular):
//! * `resolve`: from the point's state in the figure (converged there with the
//!   central-difference column);
//! * `perturbed`: from the re-solved orbit moved by [`PERTURBATION`] relative
//!   (alternating signs);
//! * `step`: from the previous point of the segment, predicted along its tangent by the
//!   chord length: one continuation step;
//! * the largest |multiplier|, and the 2-norm condition numbers (SVD) of ∂F/∂(z0, T), the
//!   Newton matrix at fixed ω, and of the bordered [J; tᵀ], the corrector's;
//! * probes: steps of [`PROBE_STEPS`] from the points nearest a located discontinuous
//!   point towards it (both ways from the point itself), into the layer or past it.
//!
//! Newton's |F|∞ is logged at each iteration (a wrapper round the problem), printed as
//! powers of ten with the end value last: the rate shows whether the iteration is
//! quadratic (exact Jacobian) or linear. The results are in docs/numerics.md
//! ("Conditioning of the shooting problem on P3/P4").

use nalgebra::{DMatrix, DVector};
use std::cell::RefCell;
use stickwhirl::continuation::palc::{corrector, tangent};
use stickwhirl::continuation::periodic::Periodic;
use stickwhirl::continuation::spectrum::SpectrumError;
use stickwhirl::continuation::{Problem, ProblemError, Settings, Spectrum};
use stickwhirl::diagram::fig9::figure9;
use stickwhirl::diagram::periodic_branches::PeriodicSettings;
use stickwhirl::diagram::seed::polar_problem;
use stickwhirl::diagram::{Bifurcation, BranchData, Figure, PointData, Watch};
use stickwhirl::dynamics::{Filippov, OmegaColumn, Options};
use stickwhirl::model::{FullPolar, Params};

/// The families of the chain from P1's Neimark–Sacker point.
const CHAIN: [&str; 3] = ["P2", "P3", "P4"];
/// Points of a segment measured beside each of its located discontinuous points.
const NEAREST: usize = 3;
/// Every k-th point of a segment is measured, k chosen for at most this many.
const PER_SEGMENT: usize = 4;
/// The relative perturbation of the `perturbed` start (alternating signs).
const PERTURBATION: f64 = 1e-6;
/// Newton iterations allowed here (the figure's corrector allows 10): a slow convergence
/// shows as a count, not as a failure.
const MAX_ITER: usize = 40;

/// A problem whose Jacobian evaluations log |F|∞ at the iterate: the corrector evaluates
/// one Jacobian per iteration, so the log is the residual history of the iteration.
struct Logged<'a, P> {
    inner: &'a P,
    log: RefCell<Vec<f64>>,
}

impl<P: Problem> Problem for Logged<'_, P> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn residual(&self, u: &DVector<f64>, l: f64) -> Result<DVector<f64>, ProblemError> {
        self.inner.residual(u, l)
    }
    fn jacobian(&self, u: &DVector<f64>, l: f64) -> Result<DMatrix<f64>, ProblemError> {
        let f = self.inner.residual(u, l)?;
        self.log.borrow_mut().push(f.amax());
        self.inner.jacobian(u, l)
    }
    fn spectrum(&self, u: &DVector<f64>, l: f64) -> Result<Spectrum, SpectrumError> {
        self.inner.spectrum(u, l)
    }
}

/// A problem and its count of shots (integrations over a period).
struct Counted<'a, P> {
    p: &'a P,
    shots: &'a dyn Fn() -> u64,
}

/// One Newton solve: its iterations, |F|∞ at each iterate and at the end, the shots it
/// made, and the solution x = (z0, T, ω).
struct Solve {
    iterations: usize,
    history: Vec<f64>,
    end_residual: f64,
    shots: u64,
    x: DVector<f64>,
}

fn split(x: &DVector<f64>) -> (DVector<f64>, f64) {
    let n = x.len() - 1;
    (x.rows(0, n).into_owned(), x[n])
}

fn solve<P: Problem>(
    c: &Counted<'_, P>,
    x: &DVector<f64>,
    t: &DVector<f64>,
    s: &Settings,
) -> Result<Solve, String> {
    let logged = Logged {
        inner: c.p,
        log: RefCell::new(Vec::new()),
    };
    let before = (c.shots)();
    let (u, l) = split(x);
    let (u, l, iterations) = corrector(&logged, &u, l, t, s)?;
    let shots = (c.shots)() - before;
    let end_residual = c.p.residual(&u, l).map_err(|e| e.to_string())?.amax();
    Ok(Solve {
        iterations,
        history: logged.log.into_inner(),
        end_residual,
        shots,
        x: DVector::from_iterator(u.len() + 1, u.iter().copied().chain([l])),
    })
}

/// e_ω: the corrector's hyperplane at fixed ω.
fn along_omega(n: usize) -> DVector<f64> {
    DVector::from_fn(n + 1, |i, _| if i == n { 1.0 } else { 0.0 })
}

/// σ_max / σ_min.
fn condition(a: DMatrix<f64>) -> f64 {
    let sv = a.singular_values();
    sv.max() / sv.min()
}

/// [J; tᵀ].
fn bordered(j: &DMatrix<f64>, t: &DVector<f64>) -> DMatrix<f64> {
    let mut b = j.clone().insert_row(j.nrows(), 0.0);
    b.row_mut(j.nrows()).copy_from(&t.transpose());
    b
}

/// The figure's point as x = (z0, T, ω).
fn x_of(q: &PointData) -> DVector<f64> {
    let values = q.state.0.iter().map(|(_, v)| *v);
    DVector::from_iterator(q.state.0.len() + 1, values.chain([q.omega]))
}

/// The measurements of one orbit with one ω column.
struct Row {
    omega: f64,
    resolve: Solve,
    perturbed: Solve,
    step: Option<Result<Solve, String>>,
    max_multiplier: f64,
    cond_newton: f64,
    cond_bordered: f64,
}

/// The unit tangent at x oriented along `t_ref` (e_ω where the bordered matrix with the
/// reference is singular: only the hyperplane of a correction depends on it).
fn tangent_at<P: Problem>(p: &P, x: &DVector<f64>, t_ref: &DVector<f64>) -> DVector<f64> {
    tangent(p, x, &t_ref.normalize()).unwrap_or_else(|_| along_omega(x.len() - 1))
}

/// The figure's point re-solved by the corrector on the hyperplane through it normal to
/// its tangent (as a continuation step ends; at fixed ω a fold in ω would make Newton
/// singular), with the tangent there.
fn resolved<P: Problem>(
    c: &Counted<'_, P>,
    q: &PointData,
    t_ref: &DVector<f64>,
    s: &Settings,
) -> Result<(Solve, DVector<f64>), String> {
    let x = x_of(q);
    let solved = solve(c, &x, &tangent_at(c.p, &x, t_ref), s)?;
    let t = tangent_at(c.p, &solved.x, t_ref);
    Ok((solved, t))
}

fn measure<P: Problem>(
    c: &Counted<'_, P>,
    q: &PointData,
    prev: Option<&PointData>,
    s: &Settings,
) -> Result<Row, String> {
    let chord = prev
        .map(|prev| x_of(q) - x_of(prev))
        .filter(|chord| chord.norm() > 1e-7)
        .unwrap_or_else(|| along_omega(c.p.dim()));
    let (resolve, t) = resolved(c, q, &chord, s)?;
    let x = resolve.x.clone();
    let n = x.len() - 1;
    let start = DVector::from_fn(n + 1, |i, _| {
        let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
        if i == n {
            x[i]
        } else {
            x[i] * (1.0 + sign * PERTURBATION)
        }
    });
    let perturbed = solve(c, &start, &t, s)?;
    let step = prev.and_then(|prev| step_from_previous(c, prev, &x, s));
    let (u, l) = split(&x);
    let j = c.p.jacobian(&u, l).map_err(|e| e.to_string())?;
    let spectrum = c.p.spectrum(&u, l).map_err(|e| e.to_string())?;
    Ok(Row {
        omega: q.omega,
        resolve,
        perturbed,
        step,
        max_multiplier: spectrum.values.iter().map(|m| m.norm()).fold(0.0, f64::max),
        cond_newton: condition(j.columns(0, n).into_owned()),
        cond_bordered: condition(bordered(&j, &t)),
    })
}

/// One continuation step to `x` from the segment's previous point `prev` (re-solved):
/// predicted along its tangent by the chord length, corrected on the hyperplane normal to
/// the tangent. `None` where the two points coincide (a located point and its bracket).
fn step_from_previous<P: Problem>(
    c: &Counted<'_, P>,
    prev: &PointData,
    x: &DVector<f64>,
    s: &Settings,
) -> Option<Result<Solve, String>> {
    let chord = x - x_of(prev);
    let step = || {
        let (from, t) = resolved(c, prev, &chord, s)?;
        solve(c, &(&from.x + &t * chord.norm()), &t, s)
    };
    (chord.norm() > 1e-7).then(step)
}

/// Steps of these arclengths from the point of a segment nearest a located discontinuous
/// point, towards it (both ways from the point itself): how Newton fares inside the layer.
const PROBE_STEPS: [f64; 4] = [1e-6, 1e-5, 1e-4, 1e-3];

/// A Newton solve, or why it failed.
type Attempt = Result<Solve, String>;

/// The probe steps from `q` towards ω_b, each `(ds, result)`.
fn probe<P: Problem>(
    c: &Counted<'_, P>,
    q: &PointData,
    omega_b: f64,
    s: &Settings,
) -> Result<Vec<(f64, Attempt)>, String> {
    let (from, t) = resolved(c, q, &along_omega(c.p.dim()), s)?;
    let n = t.len() - 1;
    let towards = omega_b - q.omega;
    let signs: &[f64] = if towards.abs() < 1e-9 {
        &[1.0, -1.0]
    } else if towards * t[n] > 0.0 {
        &[1.0]
    } else {
        &[-1.0]
    };
    Ok(signs
        .iter()
        .flat_map(|sign| PROBE_STEPS.iter().map(move |ds| sign * ds))
        .map(|ds| (ds, solve(c, &(&from.x + &t * ds), &t, s)))
        .collect())
}

/// The chain's segments.
fn chain(fig: &Figure) -> Vec<&BranchData> {
    CHAIN.iter().flat_map(|f| fig.family(f)).collect()
}

/// The located discontinuous points of the chain, each with every chain segment it is on.
fn discontinuous(fig: &Figure) -> Vec<(&Bifurcation, &BranchData)> {
    let segments = chain(fig);
    fig.bifurcations
        .iter()
        .filter(|d| d.kind.is_discontinuous())
        .flat_map(|d| fig.segments_of(d).map(move |b| (d, b)))
        .filter(|(_, b)| segments.iter().any(|s| std::ptr::eq(*s, *b)))
        .collect()
}

/// The sample: indices into each segment of the chain.
fn sample(fig: &Figure) -> Vec<(&BranchData, Vec<usize>)> {
    let located = discontinuous(fig);
    chain(fig)
        .into_iter()
        .map(|b| {
            let k = b.points.len().div_ceil(PER_SEGMENT).max(1);
            let mut picked: Vec<usize> = (0..b.points.len()).step_by(k).collect();
            for (d, _) in located.iter().filter(|(_, s)| std::ptr::eq(*s, b)) {
                picked.extend(nearest(b, d.omega));
            }
            picked.sort_unstable();
            picked.dedup();
            (b, picked)
        })
        .collect()
}

/// The [`NEAREST`] points of `b` nearest to ω.
fn nearest(b: &BranchData, omega: f64) -> Vec<usize> {
    let mut by: Vec<usize> = (0..b.points.len()).collect();
    by.sort_by(|&i, &j| {
        let d = |k: usize| (b.points[k].omega - omega).abs();
        d(i).total_cmp(&d(j))
    });
    by.truncate(NEAREST);
    by
}

/// |F|∞ history as its base-10 exponents, e.g. `-7,-10,-15`.
fn exponents(h: &[f64], end: f64) -> String {
    let e = |v: f64| format!("{:.0}", v.max(1e-300).log10());
    h.iter()
        .chain([&end])
        .map(|v| e(*v))
        .collect::<Vec<_>>()
        .join(",")
}

/// `n it (history) [shots]`, or the failure.
fn solve_text(r: Result<&Solve, &String>) -> String {
    match r {
        Ok(s) => format!(
            "{} it ({}) [{} shots]",
            s.iterations,
            exponents(&s.history, s.end_residual),
            s.shots
        ),
        Err(e) => format!("FAILED: {e}"),
    }
}

fn print_row(label: &str, column: &str, r: &Row) {
    let step = r
        .step
        .as_ref()
        .map_or("-".into(), |x| solve_text(x.as_ref()));
    println!(
        "{label:5} {:.7} {column:5} |mu|max {:7.3} cond(A) {:9.3e} cond(B) {:9.3e} \
         resolve {} it |F| {:.0e} | perturbed {} | step {step}",
        r.omega,
        r.max_multiplier,
        r.cond_newton,
        r.cond_bordered,
        r.resolve.iterations,
        r.resolve.end_residual,
        solve_text(Ok(&r.perturbed)),
    );
}

/// The problem of a point with `column`: the seeds' polar problem on the point's own
/// section (φ̇ = 0.03, or 0 after a switch of section).
fn problem(
    params: &Params,
    settings: &PeriodicSettings,
    q: &PointData,
    column: OmegaColumn,
) -> Periodic<FullPolar, 5, impl Fn(f64) -> Filippov<FullPolar, 5> + Copy + Sync + use<>> {
    let opts = Options {
        omega_column: column,
        ..settings.integration
    };
    let mut p = polar_problem(params, opts);
    p.section.1 = q.state.0[p.section.0].1;
    p
}

/// Runs `f` on the problem of `q` with `column`, counting its shots.
macro_rules! with_problem {
    ($params:expr, $settings:expr, $q:expr, $column:expr, |$c:ident| $body:expr) => {{
        let p = problem($params, $settings, $q, $column);
        let shots = || p.shots();
        let $c = &Counted {
            p: &p,
            shots: &shots,
        };
        $body
    }};
}

const COLUMNS: [(&str, OmegaColumn); 2] = [
    ("cd", OmegaColumn::CentralDifferences),
    ("exact", OmegaColumn::Sensitivity),
];

fn main() {
    let params = Params::leine2002();
    let settings = PeriodicSettings::default();
    let fig = figure9(&params, &settings, &Watch::default()).expect("Fig. 9");
    let s = Settings {
        newton_max_iter: MAX_ITER,
        ..settings.continuation
    };
    println!(
        "newton_tol {:e}, rtol {:e}, atol {:e}; |F| histories as exponents of 10",
        s.newton_tol, settings.integration.rtol, settings.integration.atol
    );
    for (b, picked) in sample(&fig) {
        for i in picked {
            let (q, prev) = (&b.points[i], i.checked_sub(1).map(|j| &b.points[j]));
            for (name, column) in COLUMNS {
                with_problem!(
                    &params,
                    &settings,
                    q,
                    column,
                    |c| match measure(c, q, prev, &s) {
                        Ok(r) => print_row(&b.label, name, &r),
                        Err(e) => println!("{:5} {:.7} {name:5} FAILED: {e}", b.label, q.omega),
                    }
                );
            }
        }
    }
    println!("probes: steps from the nearest point towards a located discontinuous point");
    for (d, b) in discontinuous(&fig) {
        for q in origins(b, d.omega) {
            probes(&params, &settings, &s, d, b, q);
        }
    }
}

/// The distinct points among the [`NEAREST`] of `b` to ω: the probes start from each.
fn origins(b: &BranchData, omega: f64) -> Vec<&PointData> {
    let mut out: Vec<&PointData> = Vec::new();
    for i in nearest(b, omega) {
        let q = &b.points[i];
        if out.iter().all(|o| (o.omega - q.omega).abs() > 1e-9) {
            out.push(q);
        }
    }
    out
}

/// The probe steps from `q` on `b` towards the located point `d`, with both columns.
fn probes(
    params: &Params,
    settings: &PeriodicSettings,
    s: &Settings,
    d: &Bifurcation,
    b: &BranchData,
    q: &PointData,
) {
    for (name, column) in COLUMNS {
        with_problem!(params, settings, q, column, |c| {
            let head = format!(
                "{} at {:.7} from {} {:.7} {name:5}",
                d.label, d.omega, b.label, q.omega
            );
            match probe(c, q, d.omega, s) {
                Ok(steps) => {
                    for (ds, r) in steps {
                        println!("{head} ds {ds:+.0e}: {}", solve_text(r.as_ref()));
                    }
                }
                Err(e) => println!("{head} FAILED: {e}"),
            }
        });
    }
}
