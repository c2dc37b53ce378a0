//! The diagram engine on textbook problems whose diagrams are known in closed form:
//! - a pitchfork with a Hopf point on each of its non-trivial branches;
//! - the Hopf normal form whose cycle has a flip, with the doubled cycle known exactly.
//!
//! Every branch must be found, each exactly once; every bifurcation is located at its
//! analytic parameter; a cycle seeded from a simulated attractor is the cycle born at the
//! Hopf point, recognised as the same branch; the results do not depend on the step length.
//! The periodic problem here is plain single shooting with a fixed-step RK4 of the
//! variational equations (the systems are smooth: no events), written for these tests.

use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use num_dual::{DualSVec64, jacobian};
use std::cell::RefCell;
use std::f64::consts::PI;
use stickwhirl::continuation::engine::{
    Diagram, DiagramBranch, Either, Limits, Origin, Rules, Seed, Unfollowed, explore, explore_more,
};
use stickwhirl::continuation::hopf::{cycle_start, first_lyapunov};
use stickwhirl::continuation::spectrum::{
    SpectrumError, eigenvalues, unstable_count, unstable_multipliers,
};
use stickwhirl::continuation::switch::{Start, flip_start, other_branch};
use stickwhirl::continuation::{
    Branch, Change, Detection, Point, Problem, ProblemError, Quiet, Settings, Spectrum,
    SpectrumKind, StopReason,
};
use stickwhirl::model::Scalar;

/// A smooth system ż = f(z, λ) in N dimensions, written on x = (z, λ) (A = N + 1) so that
/// one forward-mode pass gives [∂f/∂z | ∂f/∂λ].
trait System<const N: usize, const A: usize> {
    fn field<D: Scalar>(&self, x: &SVector<D, A>) -> SVector<D, N>;
}

fn eval<S: System<N, A>, const N: usize, const A: usize>(
    s: &S,
    z: &SVector<f64, N>,
    lambda: f64,
) -> (SVector<f64, N>, SMatrix<f64, N, A>) {
    let x = SVector::<f64, A>::from_iterator(z.iter().copied().chain([lambda]));
    jacobian(|x: SVector<DualSVec64<A>, A>| s.field(&x), &x)
}

fn state<const N: usize>(u: &DVector<f64>) -> SVector<f64, N> {
    SVector::from_iterator(u.iter().take(N).copied())
}

/// The pitchfork with Hopf points: ẋ = λx − x³ and an oscillator (y, v),
/// ẏ = μy − v − yρ², v̇ = y + μv − vρ² with μ = x² − 1 and ρ² = y² + v², written in
/// (y, w) = (y, 2v) (the factor 2 makes the cycle an ellipse, so that its largest
/// component, and with it the section, is w and not a tie).
/// Equilibria: x = 0 for all λ (a branch point at λ = 0), x = ±√λ for λ > 0, each with a
/// supercritical Hopf point at λ = 1 (μ = 0), whose cycles are x = ±√λ, ρ² = λ − 1,
/// period 2π.
struct PitchforkHopf;

impl System<3, 4> for PitchforkHopf {
    fn field<D: Scalar>(&self, s: &SVector<D, 4>) -> SVector<D, 3> {
        let (x, y, w, lambda) = (s[0], s[1], s[2], s[3]);
        let v = w * 0.5;
        let mu = x * x - 1.0;
        let rho2 = y * y + v * v;
        let ydot = mu * y - v - y * rho2;
        let vdot = y + mu * v - v * rho2;
        SVector::from([lambda * x - x * x * x, ydot, vdot * 2.0])
    }
}

/// The Hopf normal form with a flip of its cycle. (X, Y) = (x, y/2) is the normal form
/// Ẋ = λX − Y − Xr², Ẏ = X + λY − Yr² (r² = X² + Y²): the origin has a Hopf point at λ = 0
/// and the cycle r² = λ, period 2π. Along it a transverse pair q = (q1, q2) obeys
/// q̇ = [−I + [[X, Y], [Y, −X]] + J/2] q − |q|² q (J the rotation generator): in the frame
/// turning by half the cycle's phase, q = R(θ/2) s, this is ṡ = diag(√λ − 1, −1 − √λ) s
/// − |s|² s. The cycle's multipliers are 1, e^{−4πλ}, −e^{2π(√λ − 1)} and −e^{−2π(1 + √λ)}:
/// a flip at λ = 1, where the doubled cycle s = (±√(√λ − 1), 0) is born, period 4π.
struct HopfFlip;

impl System<4, 5> for HopfFlip {
    fn field<D: Scalar>(&self, s: &SVector<D, 5>) -> SVector<D, 4> {
        let (x, y, q1, q2, lambda) = (s[0], s[1] * 0.5, s[2], s[3], s[4]);
        let r2 = x * x + y * y;
        let xdot = lambda * x - y - x * r2;
        let ydot = x + lambda * y - y * r2;
        let q2n = q1 * q1 + q2 * q2;
        // [−I + [[X, Y], [Y, −X]] + J/2] q with J = [[0, −1], [1, 0]].
        let q1dot = -q1 + x * q1 + y * q2 - q2 * 0.5 - q1 * q2n;
        let q2dot = -q2 + y * q1 - x * q2 + q1 * 0.5 - q2 * q2n;
        SVector::from([xdot, ydot * 2.0, q1dot, q2dot])
    }
}

/// Equilibria: F = f(z, λ), with the eigenvalues of ∂f/∂z.
struct Equilibria<'a, S, const N: usize, const A: usize>(&'a S);

impl<S: System<N, A>, const N: usize, const A: usize> Equilibria<'_, S, N, A> {
    /// [∂f/∂z | ∂f/∂λ].
    fn field_jacobian(&self, u: &DVector<f64>, lambda: f64) -> DMatrix<f64> {
        DMatrix::from_column_slice(N, A, eval(self.0, &state(u), lambda).1.as_slice())
    }
}

impl<S: System<N, A>, const N: usize, const A: usize> Problem for Equilibria<'_, S, N, A> {
    fn dim(&self) -> usize {
        N
    }
    fn residual(&self, u: &DVector<f64>, lambda: f64) -> Result<DVector<f64>, ProblemError> {
        Ok(DVector::from_column_slice(
            eval(self.0, &state(u), lambda).0.as_slice(),
        ))
    }
    fn jacobian(&self, u: &DVector<f64>, lambda: f64) -> Result<DMatrix<f64>, ProblemError> {
        Ok(self.field_jacobian(u, lambda))
    }
    fn spectrum(&self, u: &DVector<f64>, lambda: f64) -> Result<Spectrum, SpectrumError> {
        let values = eigenvalues(&self.field_jacobian(u, lambda).columns(0, N).into_owned())?;
        let unstable = unstable_count(&values, 1e-9);
        Ok(Spectrum {
            kind: SpectrumKind::Eigenvalues,
            values,
            unstable,
        })
    }
    fn stability_matrix(&self, u: &DVector<f64>, lambda: f64) -> Option<DMatrix<f64>> {
        Some(self.field_jacobian(u, lambda).columns(0, N).into_owned())
    }
}

/// One shot: the end state, its monodromy Φ, ∂z/∂λ, the field at the end, and the orbit's
/// size max |z(t) − z0|∞.
#[derive(Clone)]
struct Shot {
    key: (Vec<f64>, f64),
    end: DVector<f64>,
    phi: DMatrix<f64>,
    dlambda: DVector<f64>,
    f_end: DVector<f64>,
    size: f64,
}

/// Periodic orbits u = (z0, T) through the section z\[k\] = 0, by single shooting with
/// `steps` RK4 steps a period (global error O(h⁴): with h = 2π/1500 the period and the
/// multipliers are right to ~1e-9).
struct Cycles<'a, S, const N: usize, const A: usize> {
    sys: &'a S,
    k: usize,
    steps: usize,
    cache: RefCell<Option<Shot>>,
}

impl<'a, S, const N: usize, const A: usize> Cycles<'a, S, N, A> {
    fn new(sys: &'a S, k: usize, steps: usize) -> Self {
        Cycles {
            sys,
            k,
            steps,
            cache: RefCell::new(None),
        }
    }
}

impl<S, const N: usize, const A: usize> Cycles<'_, S, N, A>
where
    S: System<N, A>,
{
    /// d/dt of (z, Φ, ∂z/∂λ): (f, J Φ, J s + f_λ).
    fn rate(
        &self,
        z: &SVector<f64, N>,
        phi: &SMatrix<f64, N, N>,
        s: &SVector<f64, N>,
        lambda: f64,
    ) -> (SVector<f64, N>, SMatrix<f64, N, N>, SVector<f64, N>) {
        let (f, j) = eval(self.sys, z, lambda);
        let jz: SMatrix<f64, N, N> = j.fixed_columns::<N>(0).into_owned();
        let jl: SVector<f64, N> = j.column(N).into_owned();
        (f, jz * phi, jz * s + jl)
    }

    fn shoot(&self, u: &DVector<f64>, lambda: f64) -> Shot {
        let key = (u.as_slice().to_vec(), lambda);
        if let Some(s) = self.cache.borrow().as_ref().filter(|s| s.key == key) {
            return s.clone();
        }
        let z0: SVector<f64, N> = state(u);
        let (mut z, mut phi, mut s) = (z0, SMatrix::<f64, N, N>::identity(), SVector::zeros());
        let h = u[N] / self.steps as f64;
        let mut size: f64 = 0.0;
        for _ in 0..self.steps {
            let (a1, b1, c1) = self.rate(&z, &phi, &s, lambda);
            let (a2, b2, c2) = self.rate(
                &(z + a1 * (h / 2.0)),
                &(phi + b1 * (h / 2.0)),
                &(s + c1 * (h / 2.0)),
                lambda,
            );
            let (a3, b3, c3) = self.rate(
                &(z + a2 * (h / 2.0)),
                &(phi + b2 * (h / 2.0)),
                &(s + c2 * (h / 2.0)),
                lambda,
            );
            let (a4, b4, c4) = self.rate(&(z + a3 * h), &(phi + b3 * h), &(s + c3 * h), lambda);
            z += (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (h / 6.0);
            phi += (b1 + b2 * 2.0 + b3 * 2.0 + b4) * (h / 6.0);
            s += (c1 + c2 * 2.0 + c3 * 2.0 + c4) * (h / 6.0);
            size = size.max((z - z0).amax());
        }
        let f_end = eval(self.sys, &z, lambda).0;
        let shot = Shot {
            key,
            end: DVector::from_column_slice(z.as_slice()),
            phi: DMatrix::from_column_slice(N, N, phi.as_slice()),
            dlambda: DVector::from_column_slice(s.as_slice()),
            f_end: DVector::from_column_slice(f_end.as_slice()),
            size,
        };
        *self.cache.borrow_mut() = Some(shot.clone());
        shot
    }
}

/// Below this size a cycle has shrunk onto its Hopf point: the branch ends there.
const COLLAPSED: f64 = 1e-4;

/// The slowest upward crossing of the section a cycle is followed through (see `region`).
const MIN_RATE: f64 = 2e-2;

impl<S, const N: usize, const A: usize> Problem for Cycles<'_, S, N, A>
where
    S: System<N, A>,
{
    fn dim(&self) -> usize {
        N + 1
    }
    fn residual(&self, u: &DVector<f64>, lambda: f64) -> Result<DVector<f64>, ProblemError> {
        let s = self.shoot(u, lambda);
        Ok(DVector::from_iterator(
            N + 1,
            (0..N).map(|i| s.end[i] - u[i]).chain([u[self.k]]),
        ))
    }
    fn jacobian(&self, u: &DVector<f64>, lambda: f64) -> Result<DMatrix<f64>, ProblemError> {
        let s = self.shoot(u, lambda);
        let mut j = DMatrix::zeros(N + 1, N + 2);
        j.view_mut((0, 0), (N, N))
            .copy_from(&(&s.phi - DMatrix::identity(N, N)));
        j.view_mut((0, N), (N, 1)).copy_from(&s.f_end);
        j.view_mut((0, N + 1), (N, 1)).copy_from(&s.dlambda);
        j[(N, self.k)] = 1.0;
        Ok(j)
    }
    fn spectrum(&self, u: &DVector<f64>, lambda: f64) -> Result<Spectrum, SpectrumError> {
        let values = eigenvalues(&self.shoot(u, lambda).phi)?;
        let unstable = unstable_multipliers(&values, 1e-6);
        Ok(Spectrum {
            kind: SpectrumKind::Multipliers,
            values,
            unstable,
        })
    }
    /// The cycle is above its collapse size, and crosses the section upwards faster than
    /// [`MIN_RATE`]. The section z\[k\] = 0 meets a cycle twice; where the two crossings
    /// merge (at the Hopf point) the residual would carry the branch on through the
    /// downward one, and on the way the corrector falls onto the equilibrium, which solves
    /// the shooting problem with any period. Stopping where the rate is still `MIN_RATE`
    /// ends the branch on its own side, a size of order `MIN_RATE` from the Hopf point.
    fn region(&self, u: &DVector<f64>, lambda: f64) -> Vec<f64> {
        let upward = eval(self.sys, &state(u), lambda).0[self.k];
        vec![self.shoot(u, lambda).size - COLLAPSED, upward - MIN_RATE]
    }
    fn stability_matrix(&self, u: &DVector<f64>, lambda: f64) -> Option<DMatrix<f64>> {
        Some(self.shoot(u, lambda).phi)
    }
}

/// What a branch of the textbook diagrams is.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Equilibria,
    /// Cycles through z\[k\] = 0 (every Hopf point here has its oscillator at 0), with
    /// `multiple` times the period of the cycle they branch from.
    Cycles {
        k: usize,
        multiple: usize,
    },
}

type Posed<'a, S, const N: usize, const A: usize> =
    Either<Equilibria<'a, S, N, A>, Cycles<'a, S, N, A>>;

/// RK4 steps a period of the base cycle (its doubles take as many a period).
const STEPS: usize = 1500;

/// The textbook switching rules: a branch point → the other branch, both ways; a Hopf
/// point → the cycle, with its l1; a flip → the doubled cycle.
struct Textbook<'a, S, const N: usize, const A: usize> {
    sys: &'a S,
    ds: f64,
}

impl<'a, S, const N: usize, const A: usize> Rules for Textbook<'a, S, N, A>
where
    S: System<N, A>,
{
    type Kind = Kind;
    type Problem = Posed<'a, S, N, A>;

    fn problem(&self, kind: &Kind, _near: &Start) -> Posed<'a, S, N, A> {
        match *kind {
            Kind::Equilibria => Either::A(Equilibria(self.sys)),
            Kind::Cycles { k, multiple } => Either::B(Cycles::new(self.sys, k, STEPS * multiple)),
        }
    }

    fn switch(
        &self,
        kind: &Kind,
        problem: &Posed<'a, S, N, A>,
        branch: &Branch,
        d: &Detection,
    ) -> Vec<Seed<Kind>> {
        let seed = |kind, start, both_ways, notes| Seed {
            kind,
            start,
            both_ways,
            notes,
        };
        match (kind, d.change) {
            (Kind::Equilibria, Change::BranchPoint) => {
                let along = &branch.points[d.after_index].tangent;
                other_branch(problem, &d.point, along, self.ds)
                    .map(|s| seed(Kind::Equilibria, s, true, vec![]))
                    .into_iter()
                    .collect()
            }
            (Kind::Equilibria, Change::Hopf) => self.hopf(problem, &d.point).into_iter().collect(),
            (Kind::Cycles { k, multiple }, Change::PeriodDoubling) => {
                let phi = problem
                    .stability_matrix(&d.point.u, d.point.lambda)
                    .unwrap();
                let z: SVector<f64, N> = state(&d.point.u);
                let f = DVector::from_column_slice(eval(self.sys, &z, d.point.lambda).0.as_slice());
                let doubled = Kind::Cycles {
                    k: *k,
                    multiple: 2 * multiple,
                };
                flip_start(&phi, &f, *k, &d.point, 1e-3)
                    .map(|s| seed(doubled, s, false, vec![]))
                    .into_iter()
                    .collect()
            }
            _ => Vec::new(),
        }
    }

    /// A doubled cycle must not close after half its period (else it is the base cycle
    /// run twice, which solves the doubled problem too).
    fn admits(&self, kind: &Kind, _problem: &Posed<'a, S, N, A>, p: &Point) -> Result<(), String> {
        let Kind::Cycles { k, multiple } = *kind else {
            return Ok(());
        };
        if multiple == 1 {
            return Ok(());
        }
        let half = Cycles::new(self.sys, k, STEPS * multiple / 2);
        let mut u = p.u.clone();
        u[N] /= 2.0;
        let gap = half
            .residual(&u, p.lambda)
            .map_err(|e| e.to_string())?
            .amax();
        if gap > 1e-6 {
            Ok(())
        } else {
            Err(format!("the base cycle run twice (gap {gap:e})"))
        }
    }

    /// A cycle of `multiple` m started at its other m − 1 crossings of the section: the
    /// shot over j/m of its period, with the same RK4 step.
    fn representations(
        &self,
        kind: &Kind,
        _problem: &Posed<'a, S, N, A>,
        p: &Point,
    ) -> Vec<DVector<f64>> {
        let Kind::Cycles { k, multiple } = *kind else {
            return Vec::new();
        };
        (1..multiple)
            .map(|j| {
                let part = Cycles::new(self.sys, k, STEPS * j);
                let mut u = p.u.clone();
                u[N] *= j as f64 / multiple as f64;
                let end = part.shoot(&u, p.lambda).end;
                DVector::from_iterator(N + 1, end.iter().copied().chain([p.u[N]]))
            })
            .collect()
    }
}

impl<'a, S, const N: usize, const A: usize> Textbook<'a, S, N, A>
where
    S: System<N, A>,
{
    fn hopf(&self, problem: &Posed<'a, S, N, A>, at: &Point) -> Option<Seed<Kind>> {
        let a = problem.stability_matrix(&at.u, at.lambda)?;
        let frequency = at
            .spectrum
            .values
            .iter()
            .filter(|l| l.im > 0.0)
            .min_by(|a, b| a.re.abs().total_cmp(&b.re.abs()))?
            .im;
        let jac = |x: &DVector<f64>| {
            DMatrix::from_column_slice(N, A, eval(self.sys, &state(x), at.lambda).1.as_slice())
                .columns(0, N)
                .into_owned()
        };
        let l1 = first_lyapunov(&jac, &at.u, frequency)?;
        let (x0, k, period, dir) = cycle_start(&a, &at.u, frequency, 1e-2)?;
        let u = DVector::from_iterator(N + 1, x0.iter().copied().chain([period]));
        let tangent = DVector::from_iterator(N + 2, dir.iter().copied().chain([0.0, 0.0]));
        Some(Seed {
            kind: Kind::Cycles { k, multiple: 1 },
            start: Start {
                u,
                lambda: at.lambda,
                tangent,
            },
            both_ways: false,
            notes: vec![("first_lyapunov_coefficient", l1)],
        })
    }
}

fn settings(ds: f64, lambda_min: f64, lambda_max: f64) -> Settings {
    Settings {
        ds,
        ds_max: ds,
        lambda_min,
        lambda_max,
        max_steps: 400,
        ..Settings::default()
    }
}

/// The seed of the equilibrium branch at the low end of the window, followed upwards.
fn equilibrium_seed<const N: usize>(z: [f64; N], lambda: f64) -> (String, Seed<Kind>) {
    let mut tangent = DVector::zeros(N + 1);
    tangent[N] = 1.0;
    let start = Start {
        u: DVector::from_column_slice(&z),
        lambda,
        tangent,
    };
    let seed = Seed {
        kind: Kind::Equilibria,
        start,
        both_ways: false,
        notes: vec![],
    };
    ("equilibrium at the window's low end".into(), seed)
}

/// Every located detection of a kind, as (branch, λ), sorted by λ.
fn located<K>(d: &Diagram<K>, change: Change) -> Vec<(usize, f64)> {
    let mut v: Vec<(usize, f64)> = d
        .branches
        .iter()
        .enumerate()
        .flat_map(|(i, b)| {
            b.detections()
                .filter(|x| x.change == change && x.location.located())
                .map(move |x| (i, x.lambda()))
                .collect::<Vec<_>>()
        })
        .collect();
    v.sort_by(|a, b| a.1.total_cmp(&b.1));
    v
}

/// max over a branch's points of |f(point)|.
fn worst<K>(b: &DiagramBranch<K>, f: impl Fn(&Point) -> f64) -> f64 {
    b.points().map(f).fold(0.0, f64::max)
}

fn pitchfork_diagram(ds: f64) -> Diagram<Kind> {
    let rules = Textbook {
        sys: &PitchforkHopf,
        ds,
    };
    explore(
        &rules,
        vec![equilibrium_seed([0.0; 3], -1.0)],
        &settings(ds, -1.0, 2.0),
        &Limits::default(),
        &Quiet,
        &mut |_| Vec::new(),
    )
}

#[test]
fn the_pitchfork_with_hopf_points_is_found_whole_and_each_branch_once() {
    let d = pitchfork_diagram(0.05);
    let kinds: Vec<Kind> = d.branches.iter().map(|b| b.kind).collect();
    // The trivial branch, the non-trivial one (both halves), and one cycle from each half.
    assert_eq!(
        kinds.len(),
        4,
        "branches: {kinds:?}, unfollowed {:?}",
        d.unfollowed
    );
    assert_eq!(kinds[..2], [Kind::Equilibria, Kind::Equilibria]);
    assert!(matches!(kinds[2], Kind::Cycles { multiple: 1, .. }));
    assert!(matches!(kinds[3], Kind::Cycles { multiple: 1, .. }));
    // The trivial branch x = 0 …
    assert!(worst(&d.branches[0], |p| p.u.amax()) < 1e-10);
    // … and the other one, x² = λ with the oscillator at rest, reached both ways.
    let other = &d.branches[1];
    assert_eq!(other.halves.len(), 2);
    assert!(
        worst(other, |p| (p.u[0] * p.u[0] - p.lambda).abs()
            + p.u[1].abs()
            + p.u[2].abs())
            < 1e-10
    );
    let signs: Vec<f64> = other
        .halves
        .iter()
        .map(|h| h.points.last().unwrap().u[0].signum())
        .collect();
    assert_eq!(signs[0], -signs[1], "the two halves go to x > 0 and x < 0");
    // The branch point at λ = 0 and the Hopf points at λ = 1, located.
    let bp = located(&d, Change::BranchPoint);
    assert!(bp.iter().any(|&(b, l)| b == 0 && l.abs() < 1e-8), "{bp:?}");
    let hopf = located(&d, Change::Hopf);
    assert_eq!(hopf.len(), 2, "{hopf:?}");
    assert!(
        hopf.iter().all(|&(b, l)| b == 1 && (l - 1.0).abs() < 1e-8),
        "{hopf:?}"
    );
    // The cycles: x = ±√λ, ρ² = λ − 1 (in (y, v) = (y, w/2)), period 2π; one about each
    // non-trivial equilibrium.
    for b in &d.branches[2..] {
        let err = worst(b, |p| {
            let rho2 = p.u[1] * p.u[1] + 0.25 * p.u[2] * p.u[2];
            (p.u[0] * p.u[0] - p.lambda).abs()
                + (rho2 - (p.lambda - 1.0)).abs()
                + (p.u[3] - 2.0 * PI).abs()
        });
        assert!(err < 1e-8, "cycle off its closed form by {err:e}");
        // The Hopf points are supercritical (the normal form ż = (μ + i)z − z|z|²), and
        // the rule carries l1 to the cycle it starts.
        let l1 = b
            .notes
            .iter()
            .find(|(n, _)| *n == "first_lyapunov_coefficient")
            .unwrap()
            .1;
        assert!(l1 < 0.0, "supercritical: l1 = {l1}");
    }
    let x_signs: Vec<f64> = d.branches[2..]
        .iter()
        .map(|b| b.points().last().unwrap().u[0].signum())
        .collect();
    assert_eq!(
        x_signs[0], -x_signs[1],
        "one cycle about each non-trivial equilibrium"
    );
}

/// A trajectory of `sys` at λ by RK4 with step `h` until it has crossed z[k] = 0 upwards
/// `count` times after `t_settle`: the times and states of those crossings (located on the
/// step's cubic Hermite interpolant, error O(h⁴)).
fn simulate<S: System<N, A>, const N: usize, const A: usize>(
    sys: &S,
    z0: [f64; N],
    lambda: f64,
    k: usize,
    t_settle: f64,
    count: usize,
) -> Vec<(f64, SVector<f64, N>)> {
    let h = 1e-3;
    let f = |z: &SVector<f64, N>| eval(sys, z, lambda).0;
    let (mut z, mut t) = (SVector::<f64, N>::from(z0), 0.0);
    let mut crossings: Vec<(f64, SVector<f64, N>)> = Vec::new();
    while crossings.len() < count {
        let (a1, a2) = (f(&z), f(&(z + f(&z) * (h / 2.0))));
        let a3 = f(&(z + a2 * (h / 2.0)));
        let a4 = f(&(z + a3 * h));
        let next = z + (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (h / 6.0);
        if t > t_settle && z[k] < 0.0 && next[k] >= 0.0 {
            // Cubic Hermite on [t, t + h] from the values and slopes at both ends.
            let (f0, f1) = (f(&z), f(&next));
            let at = |s: f64| {
                let (h00, h10) = (
                    2.0 * s.powi(3) - 3.0 * s * s + 1.0,
                    s.powi(3) - 2.0 * s * s + s,
                );
                let (h01, h11) = (-2.0 * s.powi(3) + 3.0 * s * s, s.powi(3) - s * s);
                z * h00 + f0 * (h10 * h) + next * h01 + f1 * (h11 * h)
            };
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if at(mid)[k] < 0.0 { lo = mid } else { hi = mid }
            }
            crossings.push((t + lo * h, at(lo)));
        }
        z = next;
        t += h;
    }
    crossings
}

/// A simulated cycle's seed on the section y = 0, at crossing `at` of those `simulate`
/// found, with the period from crossing 0 to crossing `multiple`.
fn attractor_seed(
    c: &[(f64, SVector<f64, 4>)],
    at: usize,
    multiple: usize,
    lambda: f64,
) -> Seed<Kind> {
    let mut tangent = DVector::zeros(6);
    tangent[5] = 1.0;
    let period = c[multiple].0 - c[0].0;
    Seed {
        kind: Kind::Cycles { k: 1, multiple },
        start: Start {
            u: DVector::from_iterator(5, c[at].1.iter().copied().chain([period])),
            lambda,
            tangent,
        },
        both_ways: true,
        notes: vec![],
    }
}

/// The engine on the Hopf normal form with a flip, over λ ∈ [−0.5, 2].
fn explore_hopf_flip(seeds: Vec<(String, Seed<Kind>)>, ds: f64, limits: &Limits) -> Diagram<Kind> {
    let rules = Textbook { sys: &HopfFlip, ds };
    explore(
        &rules,
        seeds,
        &settings(ds, -0.5, 2.0),
        limits,
        &Quiet,
        &mut |_| Vec::new(),
    )
}

fn hopf_flip_diagram(ds: f64, limits: &Limits) -> (Diagram<Kind>, f64) {
    // The stable cycle at λ = 0.5, found by simulation and seeded on the section y = 0.
    let c = simulate(&HopfFlip, [0.3, 0.1, 0.01, 0.0], 0.5, 1, 60.0, 2);
    let period = c[1].0 - c[0].0;
    let seeds = vec![
        equilibrium_seed([0.0; 4], -0.5),
        (
            "simulated attractor at 0.5".into(),
            attractor_seed(&c, 1, 1, 0.5),
        ),
    ];
    let d = explore_hopf_flip(seeds, ds, limits);
    (d, period)
}

#[test]
fn the_hopf_normal_form_with_a_flip_is_found_whole_and_the_attractor_is_its_cycle() {
    let (d, simulated) = hopf_flip_diagram(0.05, &Limits::default());
    let kinds: Vec<Kind> = d.branches.iter().map(|b| b.kind).collect();
    assert_eq!(
        kinds,
        [
            Kind::Equilibria,
            Kind::Cycles { k: 1, multiple: 1 },
            Kind::Cycles { k: 1, multiple: 2 }
        ],
        "unfollowed {:?}",
        d.unfollowed
    );
    // The simulated cycle's period is the shooting's, and both are 2π.
    let cycle = &d.branches[1];
    let at_seed = &cycle.halves[0].points[0];
    assert_eq!(at_seed.lambda, 0.5);
    assert!(
        (at_seed.u[4] - simulated).abs() < 1e-8,
        "{} vs {simulated}",
        at_seed.u[4]
    );
    assert!((simulated - 2.0 * PI).abs() < 1e-8, "{simulated}");
    // The Hopf point's cycle is the attractor's branch, reached a second time.
    assert_eq!(cycle.origins.len(), 2, "{:?}", cycle.origins);
    assert!(matches!(cycle.origins[1], Origin::Switch { branch: 0, .. }));
    // Located: Hopf at 0, flip at 1.
    let hopf = located(&d, Change::Hopf);
    assert!(
        hopf.len() == 1 && hopf[0].0 == 0 && hopf[0].1.abs() < 1e-8,
        "{hopf:?}"
    );
    let flip = located(&d, Change::PeriodDoubling);
    assert!(
        flip.len() == 1 && flip[0].0 == 1 && (flip[0].1 - 1.0).abs() < 1e-8,
        "{flip:?}"
    );
    // The cycle r² = λ (X = x, Y = y/2), q = 0; the doubled one |q|² = √λ − 1, period 4π.
    let r2 = |p: &Point| p.u[0] * p.u[0] + 0.25 * p.u[1] * p.u[1];
    let q2 = |p: &Point| p.u[2] * p.u[2] + p.u[3] * p.u[3];
    let err = worst(cycle, |p| {
        (r2(p) - p.lambda).abs() + q2(p).sqrt() + (p.u[4] - 2.0 * PI).abs()
    });
    assert!(err < 1e-8, "cycle off its closed form by {err:e}");
    let doubled = &d.branches[2];
    let err = worst(doubled, |p| {
        (r2(p) - p.lambda).abs()
            + (q2(p) - (p.lambda.sqrt() - 1.0)).abs()
            + (p.u[4] - 4.0 * PI).abs()
    });
    assert!(err < 1e-8, "doubled cycle off its closed form by {err:e}");
    assert!(
        doubled
            .points()
            .all(|p| p.lambda > 1.0 && p.spectrum.stable())
    );
    // The doubled branch runs to the window's end.
    assert!(doubled.points().last().unwrap().lambda >= 2.0);
}

#[test]
fn the_diagram_does_not_depend_on_the_step_length() {
    let located_all = |d: &Diagram<Kind>| {
        [Change::BranchPoint, Change::Hopf, Change::PeriodDoubling]
            .map(|c| located(d, c).iter().map(|x| x.1).collect::<Vec<_>>())
    };
    let kinds = |d: &Diagram<Kind>| d.branches.iter().map(|b| b.kind).collect::<Vec<_>>();
    let pairs = [
        (pitchfork_diagram(0.04), pitchfork_diagram(0.07)),
        (
            hopf_flip_diagram(0.04, &Limits::default()).0,
            hopf_flip_diagram(0.07, &Limits::default()).0,
        ),
    ];
    for (a, b) in &pairs {
        assert_eq!(kinds(a), kinds(b));
        let (la, lb) = (located_all(a), located_all(b));
        assert!(la.iter().any(|x| !x.is_empty()), "nothing located: {la:?}");
        for (x, y) in la.iter().zip(&lb) {
            assert_eq!(x.len(), y.len(), "{la:?} vs {lb:?}");
            for (p, q) in x.iter().zip(y) {
                assert!((p - q).abs() < 1e-8, "{la:?} vs {lb:?}");
            }
        }
    }
}

#[test]
fn the_engine_stops_at_its_depth_and_says_what_it_did_not_follow() {
    let limits = Limits {
        depth: 0,
        ..Limits::default()
    };
    let (d, _) = hopf_flip_diagram(0.05, &limits);
    // The seeds only: the equilibrium and the attractor's cycle; the Hopf point's cycle and
    // the flip's doubled cycle are not followed, and said so.
    assert_eq!(d.branches.len(), 2);
    let depth: Vec<&Origin> = d
        .unfollowed
        .iter()
        .filter(|(_, why)| *why == Unfollowed::Depth)
        .map(|(o, _)| o)
        .collect();
    assert_eq!(depth.len(), 2, "{:?}", d.unfollowed);
    assert!(depth.contains(&&Origin::Switch {
        branch: 0,
        half: 0,
        detection: 0
    }));
    assert!(
        depth
            .iter()
            .any(|o| matches!(o, Origin::Switch { branch: 1, .. }))
    );
}

/// The Hopf–flip system's rules at ds = 0.05 on λ ∈ [−0.5, 2], and limits that follow the
/// seeds only.
fn seeds_only() -> (Textbook<'static, HopfFlip, 4, 5>, Settings, Limits) {
    let rules = Textbook {
        sys: &HopfFlip,
        ds: 0.05,
    };
    let limits = Limits {
        depth: 0,
        ..Limits::default()
    };
    (rules, settings(0.05, -0.5, 2.0), limits)
}

/// The engine goes on from a diagram with more seeds (`explore_more`): a new seed's branch
/// and what it gives birth to are added after the diagram's branches, which stay as they
/// were; a new seed that lies on a branch of the diagram is that branch reached again.
#[test]
fn the_engine_goes_on_from_a_diagram_with_more_seeds() {
    let (rules, s, seeds_only) = seeds_only();
    // The equilibria alone: the Hopf point's cycle is past the depth.
    let first = vec![equilibrium_seed([0.0; 4], -0.5)];
    let eq = explore(&rules, first, &s, &seeds_only, &Quiet, &mut |_| Vec::new());
    assert_eq!(eq.branches.len(), 1, "{:?}", eq.unfollowed);
    let c = simulate(&HopfFlip, [0.3, 0.1, 0.01, 0.0], 0.5, 1, 60.0, 2);
    let attractor = || vec![("attractor".to_string(), attractor_seed(&c, 1, 1, 0.5))];
    let mut streamed = Vec::new();
    let more = explore_more(
        &rules,
        eq.clone(),
        attractor(),
        &s,
        &Limits::default(),
        &Quiet,
        &mut |b| {
            streamed.push(b.kind);
            Vec::new()
        },
    );
    let kinds: Vec<Kind> = more.branches.iter().map(|b| b.kind).collect();
    let cycles = [
        Kind::Cycles { k: 1, multiple: 1 },
        Kind::Cycles { k: 1, multiple: 2 },
    ];
    assert_eq!(kinds, [&[Kind::Equilibria][..], &cycles].concat());
    assert_eq!(streamed, cycles, "only the new branches are streamed");
    let points = |d: &Diagram<Kind>| d.branches[0].points().count();
    assert_eq!(points(&more), points(&eq));
    assert_eq!(more.branches[1].origins, [Origin::Seed("attractor".into())]);
    // The same attractor again: the cycle reached a second time, nothing added.
    let again = explore_more(
        &rules,
        more,
        attractor(),
        &s,
        &Limits::default(),
        &Quiet,
        &mut |_| panic!("no new branch"),
    );
    assert_eq!(again.branches.len(), 3);
    assert_eq!(again.branches[1].origins.len(), 2);
}

/// A seed that the view answers a finished branch with is followed in the same run: the
/// attractor's cycle, seeded when the equilibria are taken, is found as if it had been
/// given with them (the same branches and points as `explore_more` from the equilibria),
/// with its origin the view's name, at depth 0; answered again for a later branch, it is
/// that cycle reached again.
#[test]
fn seeds_found_from_a_taken_branch_are_followed_in_the_same_run() {
    let (rules, s, seeds_only) = seeds_only();
    let c = simulate(&HopfFlip, [0.3, 0.1, 0.01, 0.0], 0.5, 1, 60.0, 2);
    let attractor = || vec![("attractor".to_string(), attractor_seed(&c, 1, 1, 0.5))];
    let first = || vec![equilibrium_seed([0.0; 4], -0.5)];
    let mut answered = 0;
    let at_once = explore(&rules, first(), &s, &seeds_only, &Quiet, &mut |_| {
        answered += 1;
        attractor()
    });
    let eq = explore(&rules, first(), &s, &seeds_only, &Quiet, &mut |_| {
        Vec::new()
    });
    let after = explore_more(
        &rules,
        eq,
        attractor(),
        &s,
        &seeds_only,
        &Quiet,
        &mut |_| Vec::new(),
    );
    let kinds = |d: &Diagram<Kind>| d.branches.iter().map(|b| b.kind).collect::<Vec<_>>();
    assert_eq!(
        kinds(&at_once),
        [Kind::Equilibria, Kind::Cycles { k: 1, multiple: 1 }]
    );
    assert_eq!(kinds(&at_once), kinds(&after));
    let points = |d: &Diagram<Kind>| {
        d.branches
            .iter()
            .map(|b| b.points().map(|p| p.lambda).collect::<Vec<_>>())
            .collect::<Vec<_>>()
    };
    assert_eq!(points(&at_once), points(&after));
    let cycle = &at_once.branches[1];
    assert_eq!(cycle.depth, 0);
    // Seeded after the equilibria and again after the cycle itself: reached again.
    assert_eq!(answered, 2);
    assert_eq!(
        cycle.origins,
        [
            Origin::Seed("attractor".into()),
            Origin::Seed("attractor".into())
        ]
    );
}

#[test]
fn a_doubled_cycle_seeded_at_either_of_its_crossings_is_one_branch() {
    // The doubled cycle attracts at λ = 1.5 (the base cycle is unstable there): simulated,
    // it crosses y = 0 upwards twice a period, with q and −q. Each crossing is a seed,
    // followed upwards only (downwards the branch runs through the flip, where the doubled
    // problem has a pitchfork, onto the other phase, and would hold both).
    let c = simulate(&HopfFlip, [1.2, 0.0, 0.3, 0.1], 1.5, 1, 200.0, 3);
    assert!(
        (c[0].1[2] + c[1].1[2]).abs() < 1e-6,
        "the crossings are q and −q: {c:?}"
    );
    let upwards = |at| Seed {
        both_ways: false,
        ..attractor_seed(&c, at, 2, 1.5)
    };
    let seeds = vec![
        ("doubled cycle, first crossing".into(), upwards(0)),
        ("doubled cycle, second crossing".into(), upwards(1)),
    ];
    let d = explore_hopf_flip(seeds, 0.05, &Limits::default());
    assert_eq!(
        d.branches.len(),
        1,
        "{:?}",
        d.branches.iter().map(|b| &b.origins).collect::<Vec<_>>()
    );
    let doubled = &d.branches[0];
    assert_eq!(doubled.origins.len(), 2, "{:?}", doubled.origins);
    // Its period is the simulated one, 4π; |q|² = √λ − 1 along it.
    let period = c[2].0 - c[0].0;
    let start = &doubled.halves[0].points[0];
    assert!(
        (start.u[4] - period).abs() < 1e-8 && (period - 4.0 * PI).abs() < 1e-8,
        "{} {period}",
        start.u[4]
    );
    let q2 = |p: &Point| p.u[2] * p.u[2] + p.u[3] * p.u[3];
    assert!(worst(doubled, |p| (q2(p) - (p.lambda.sqrt() - 1.0)).abs()) < 1e-8);
}

#[test]
fn a_branch_that_runs_onto_a_known_one_stops_there() {
    // The doubled cycle seeded at λ = 1.5 and followed upwards; then the flip's doubled
    // branch, born at λ = 1, runs up onto it and is stopped there, joined to it.
    let base = simulate(&HopfFlip, [0.3, 0.1, 0.01, 0.0], 0.5, 1, 60.0, 2);
    let doubled = simulate(&HopfFlip, [1.2, 0.0, 0.3, 0.1], 1.5, 1, 200.0, 3);
    let seeds = vec![
        ("cycle".into(), attractor_seed(&base, 1, 1, 0.5)),
        (
            "doubled cycle, upwards".into(),
            Seed {
                both_ways: false,
                ..attractor_seed(&doubled, 0, 2, 1.5)
            },
        ),
    ];
    let d = explore_hopf_flip(seeds, 0.05, &Limits::default());
    let kinds: Vec<Kind> = d.branches.iter().map(|b| b.kind).collect();
    let doubled_kind = Kind::Cycles { k: 1, multiple: 2 };
    assert_eq!(
        kinds,
        [
            Kind::Cycles { k: 1, multiple: 1 },
            doubled_kind,
            doubled_kind
        ]
    );
    let from_flip = &d.branches[2];
    assert!(matches!(
        from_flip.origins[0],
        Origin::Switch { branch: 0, .. }
    ));
    assert_eq!(from_flip.joins, [Some(1)]);
    let half = &from_flip.halves[0];
    let end = half.points.last().unwrap().lambda;
    assert!(
        matches!(half.stop, StopReason::Joined { .. }),
        "{:?}",
        half.stop
    );
    // It stops within a few steps of where the known branch starts (λ = 1.5): its points
    // count as on it as soon as that branch's problem, re-solved from its first point,
    // lands on them.
    assert!((1.25..1.65).contains(&end), "stopped at {end}");
}

#[test]
fn a_seed_that_runs_onto_a_sibling_seed_taken_before_it_stops_there() {
    // Two seeds of one depth on the doubled cycle, both followed upwards: from λ = 1.5 and
    // from λ = 1.2. They are followed in parallel, each against the branches known before
    // them (none); taken in order, the second runs up onto the first and is cut where a
    // loop over one queue would have stopped it — the same points, then `Joined`.
    let at = |lambda: f64| {
        let c = simulate(&HopfFlip, [1.2, 0.0, 0.3, 0.1], lambda, 1, 300.0, 3);
        Seed {
            both_ways: false,
            ..attractor_seed(&c, 0, 2, lambda)
        }
    };
    let (high, low) = (at(1.5), at(1.2));
    let only_seeds = Limits {
        depth: 0,
        ..Limits::default()
    };
    let d = explore_hopf_flip(
        vec![("from 1.5".into(), high), ("from 1.2".into(), low.clone())],
        0.05,
        &only_seeds,
    );
    assert_eq!(d.branches.len(), 2, "{:?}", d.unfollowed);
    let second = &d.branches[1];
    assert_eq!(second.joins, [Some(0)]);
    let half = &second.halves[0];
    assert!(
        matches!(half.stop, StopReason::Joined { .. }),
        "{:?}",
        half.stop
    );
    let end = half.points.last().unwrap().lambda;
    assert!((1.45..1.65).contains(&end), "stopped at {end}");
    // Alone, the same seed runs on to the window's end; the cut run is its beginning.
    let alone = explore_hopf_flip(vec![("from 1.2".into(), low)], 0.05, &only_seeds);
    let whole = &alone.branches[0].halves[0];
    assert!(whole.points.len() > half.points.len() + 2);
    assert_eq!(whole.points[..half.points.len()], half.points[..]);
    assert!(
        half.detections
            .iter()
            .all(|d| whole.detections.contains(d) && d.after_index < half.points.len() - 1)
    );
}
