//! A labelled point of an equilibrium figure (Fig. 6 or 8) followed as a curve in a second
//! parameter p, ω free: the curves of [`crate::continuation::curves`] (the project's own
//! craft, as is the loop that follows them), chosen from the typed detection behind the
//! label ([`Labelled`]): a Hopf point (c, H1, …) gives the Hopf curve of §10.2.2 of
//! Kuznetsov, a fold (F1, …) the minimally augmented fold curve, a boundary point (f, d,
//! …) the curve f = 0, h = 0 of an equilibrium on its switching surface.
//!
//! The result is typed ([`Curve`]): the points with their test functions and spectra, and
//! the codimension-2 points the loop located on the curve — a test function's zero
//! (cusp, Bogdanov–Takens, generalised Hopf), a turn of the curve in p, and the point where
//! the curve leaves its smooth piece (a smooth bifurcation curve meeting a boundary curve,
//! e.g. E2's Hopf curve reaching the wall).

use super::equilibria::{DiagramError, EquilibriumKind, EquilibriumSettings, Labelled};
use super::{Watch, critical_frequency};
use crate::continuation::curves::model::{ModeField, ModeSurface};
use crate::continuation::curves::{BoundaryCurve, FoldCurve, HopfCurve, hopf};
use crate::continuation::{
    Change, Observer, Point, Problem, Settings, StopReason, continue_branch, solve_at,
};
use crate::dynamics::{Filippov, Mode};
use crate::model::{Form, FullPolar, FullStationary, Params, WhirlPolar, WhirlStationary};
use nalgebra::{Complex, DVector};

/// Which kind of curve a labelled point is followed as.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CurveKind {
    Hopf,
    Fold,
    Boundary,
    /// P1's Neimark–Sacker point (Fig. 9), by shooting: see [`super::periodic_curve`].
    NeimarkSacker,
}

impl CurveKind {
    /// Its name in the printed summary and the SVG's title.
    pub fn name(self) -> &'static str {
        match self {
            CurveKind::Hopf => "Hopf",
            CurveKind::Fold => "Fold",
            CurveKind::Boundary => "Boundary",
            CurveKind::NeimarkSacker => "Neimark–Sacker",
        }
    }
}

/// One point of a curve.
#[derive(Clone, Debug, PartialEq)]
pub struct CurvePoint {
    pub omega: f64,
    /// The second parameter's value.
    pub p: f64,
    /// The equilibrium's state (in the coordinates of its piece), or the periodic orbit's
    /// start z0 on its section.
    pub state: Vec<f64>,
    /// The periodic orbit's period (Neimark–Sacker curves only).
    pub period: Option<f64>,
    /// The curve's test functions, by name (see [`Problem::test_name`]).
    pub tests: Vec<(&'static str, f64)>,
    /// The Hopf frequency √κ (Hopf curves only).
    pub frequency: Option<f64>,
    /// The equilibrium's eigenvalues, or the orbit's Floquet multipliers.
    pub eigenvalues: Vec<Complex<f64>>,
}

/// A codimension-2 point located on a curve.
#[derive(Clone, Debug, PartialEq)]
pub struct Codim2 {
    /// The test that changed sign: a test function's name, `turning_point` (the curve
    /// turns back in p) or `boundary` (the equilibrium reaches a switching surface).
    pub name: &'static str,
    pub omega: f64,
    pub p: f64,
    /// Whether the location converged (else the best bracket end).
    pub located: bool,
}

/// A followed curve.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    pub figure: u32,
    pub label: String,
    pub kind: CurveKind,
    /// The mode of the piece the curve lies in, as the diagram describes it.
    pub mode: String,
    pub param: &'static str,
    pub from: f64,
    pub to: f64,
    pub points: Vec<CurvePoint>,
    pub codim2: Vec<Codim2>,
    /// Why the curve ended (`LeftWindow` past `to` is reaching it).
    pub stop: StopReason,
    /// The curve's ω solved at p = `to` exactly, if it got there.
    pub omega_at_to: Option<f64>,
    /// What the curve met and did not meet, in words (Neimark–Sacker curves).
    pub notes: Vec<String>,
}

/// Why a curve could not be followed.
#[derive(Debug, thiserror::Error)]
pub enum CurveError {
    #[error("{0}")]
    Diagram(#[from] DiagramError),
    #[error(
        "figure {0} is not an equilibrium figure: curves follow points of Figs. 6 and 8, and P1's Neimark–Sacker point of Fig. 9"
    )]
    Figure(u32),
    #[error("{param} = {value}: {reason}")]
    Param {
        param: String,
        value: f64,
        reason: String,
    },
    #[error("Fig. {figure} has no point {label}; its labelled points are {known}")]
    Label {
        figure: u32,
        label: String,
        known: String,
    },
    #[error(
        "{label} is a {change:?} detection: only Hopf points, folds and boundary points have curves"
    )]
    Kind { label: String, change: Change },
    #[error(
        "{label} is a {change:?} detection of P1: on Fig. 9 only P1's Neimark–Sacker point has a curve"
    )]
    NotNeimarkSacker { label: String, change: Change },
    #[error("the curve of {label} could not be started at {param} = {value}: {reason}")]
    Start {
        label: String,
        param: &'static str,
        value: f64,
        reason: String,
    },
}

/// What to follow: the labelled point `label` of figure `figure` at `params` with `param`
/// set to `from`, as a curve in `param` up to `to`.
#[derive(Clone, Debug)]
pub struct Request<'a> {
    pub figure: u32,
    pub label: &'a str,
    pub param: &'a str,
    pub from: f64,
    pub to: f64,
}

/// Follow the curve of `r` (see [`Request`]) at `params`; `watch` sees the figure's
/// branches and the curve's points and may cancel either.
pub fn follow(params: &Params, r: &Request, watch: &Watch) -> Result<Curve, CurveError> {
    let param = params
        .fields()
        .iter()
        .map(|(k, _)| *k)
        .find(|k| *k == r.param)
        .ok_or_else(|| CurveError::Param {
            param: r.param.into(),
            value: r.from,
            reason: "no such parameter".into(),
        })?;
    let at = |value: f64| {
        params.with(param, value).map_err(|e| CurveError::Param {
            param: param.into(),
            value,
            reason: e.to_string(),
        })
    };
    let (start, _) = (at(r.from)?, at(r.to)?);
    if r.figure == 9 {
        return super::periodic_curve::follow(params, param, r, watch);
    }
    let mut s = EquilibriumSettings::default();
    s.continuation.locate_tol = 1e-13;
    let (labelled, kind_of) = match r.figure {
        6 => (super::fig6::figure6_labelled(&start, &s, watch)?.1, 6),
        8 => (super::fig8::figure8_labelled(&start, &s, watch)?.1, 8),
        n => return Err(CurveError::Figure(n)),
    };
    let point = labelled
        .iter()
        .find(|l| l.label == r.label)
        .ok_or_else(|| CurveError::Label {
            figure: r.figure,
            label: r.label.into(),
            known: labelled
                .iter()
                .map(|l| l.label.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        })?;
    let base = *params;
    let job = Job {
        point,
        param,
        from: r.from,
        to: r.to,
        figure: r.figure,
    };
    let mut observer = watch.observer();
    match (kind_of, point.kind) {
        (6, EquilibriumKind::Trivial(_)) => job.run(
            move |omega, p| {
                base.with(param, p)
                    .ok()
                    .map(|params| Filippov::exact(WhirlStationary { params, omega }))
            },
            &mut observer,
        ),
        (6, EquilibriumKind::Whirl(_)) => job.run(
            move |omega, p| {
                base.with(param, p)
                    .ok()
                    .map(|params| Filippov::exact(WhirlPolar { params, omega }))
            },
            &mut observer,
        ),
        (_, EquilibriumKind::Trivial(_)) => job.run(
            move |omega, p| {
                base.with(param, p)
                    .ok()
                    .map(|params| Filippov::exact(FullStationary { params, omega }))
            },
            &mut observer,
        ),
        (_, EquilibriumKind::Whirl(_)) => job.run(
            move |omega, p| {
                base.with(param, p)
                    .ok()
                    .map(|params| Filippov::exact(FullPolar { params, omega }))
            },
            &mut observer,
        ),
    }
}

/// A resolved request: the typed point to start from and the parameter's range.
struct Job<'a> {
    point: &'a Labelled,
    param: &'static str,
    from: f64,
    to: f64,
    figure: u32,
}

impl Job<'_> {
    /// Pose the curve the detection calls for in the coordinates of `make` and follow it.
    fn run<F, const N: usize, M>(
        &self,
        make: M,
        observer: &mut impl Observer,
    ) -> Result<Curve, CurveError>
    where
        F: Form<N>,
        M: Fn(f64, f64) -> Option<Filippov<F, N>> + Copy,
    {
        let d = &self.point.detection;
        let (EquilibriumKind::Trivial(mode) | EquilibriumKind::Whirl(mode)) = self.point.kind;
        let field = ModeField::new(make, mode).map_err(|e| self.start_error(e.to_string()))?;
        let (x, omega) = (&d.point.u, d.point.lambda);
        let xo = DVector::from_iterator(N + 1, x.iter().copied().chain([omega]));
        match d.change {
            Change::Hopf => {
                let frequency = critical_frequency(&d.point.spectrum);
                let curve = HopfCurve::new(field, x, omega, self.from, frequency);
                let u0 = hopf::unknowns(x, omega, frequency);
                self.follow(CurveKind::Hopf, mode, &curve, u0, observer, |u| {
                    Some(u[N + 1].max(0.0).sqrt())
                })
            }
            Change::Fold => {
                let curve = FoldCurve::new(field, x, omega, self.from);
                self.follow(CurveKind::Fold, mode, &curve, xo, observer, |_| None)
            }
            Change::Boundary(i) => {
                let sys =
                    make(omega, self.from).ok_or_else(|| self.start_error("no system".into()))?;
                let surface = *sys
                    .surfaces(mode)
                    .as_slice()
                    .get(i)
                    .ok_or_else(|| self.start_error(format!("mode has no surface {i}")))?;
                let curve = BoundaryCurve {
                    field,
                    surface: ModeSurface::new(make, mode, surface),
                };
                self.follow(CurveKind::Boundary, mode, &curve, xo, observer, |_| None)
            }
            change => Err(CurveError::Kind {
                label: self.point.label.clone(),
                change,
            }),
        }
    }

    fn start_error(&self, reason: String) -> CurveError {
        CurveError::Start {
            label: self.point.label.clone(),
            param: self.param,
            value: self.from,
            reason,
        }
    }

    /// Solve the curve at `from` from `u0`, follow it towards `to` and convert it.
    fn follow<P: Problem>(
        &self,
        kind: CurveKind,
        mode: Mode,
        curve: &P,
        u0: DVector<f64>,
        observer: &mut impl Observer,
        frequency: impl Fn(&DVector<f64>) -> Option<f64>,
    ) -> Result<Curve, CurveError> {
        let s = settings(self.from, self.to);
        let start =
            solve_at(curve, &u0, self.from, &s).map_err(|e| self.start_error(format!("{e:?}")))?;
        let n = start.u.len();
        let sign = if start.tangent[n] * (self.to - self.from) >= 0.0 {
            1.0
        } else {
            -1.0
        };
        let b = continue_branch(
            curve,
            &start.u,
            self.from,
            &(&start.tangent * sign),
            &s,
            observer,
        );
        let omega_index = n - 1 - usize::from(kind == CurveKind::Hopf);
        let convert = |q: &Point| CurvePoint {
            omega: q.u[omega_index],
            p: q.lambda,
            state: q.u.rows(0, omega_index).iter().copied().collect(),
            tests: named_tests(curve, q),
            period: None,
            frequency: frequency(&q.u),
            eigenvalues: q.spectrum.values.clone(),
        };
        let codim2 = b
            .detections
            .iter()
            .filter_map(|d| {
                let name = match d.change {
                    Change::Test(i) => curve.test_name(i),
                    Change::Fold => "turning_point",
                    Change::Boundary(_) => "boundary",
                    _ => return None,
                };
                Some(Codim2 {
                    name,
                    omega: d.point.u[omega_index],
                    p: d.point.lambda,
                    located: d.location.located(),
                })
            })
            .collect();
        let omega_at_to = omega_at(curve, &b, self.to, &s, omega_index);
        Ok(Curve {
            figure: self.figure,
            label: self.point.label.clone(),
            kind,
            mode: mode.describe(),
            param: self.param,
            from: self.from,
            to: self.to,
            points: b.points.iter().map(convert).collect(),
            codim2,
            stop: b.stop,
            omega_at_to,
            notes: Vec::new(),
        })
    }
}

/// A curve point's test functions, by name.
pub fn named_tests<P: Problem>(curve: &P, q: &Point) -> Vec<(&'static str, f64)> {
    curve
        .test_functions(&q.u, q.lambda)
        .into_iter()
        .enumerate()
        .map(|(i, v)| (curve.test_name(i), v))
        .collect()
}

/// The curve's ω (unknown `omega_index`) solved at p = `to` exactly, if the curve `b` got
/// there: its last point then lies within one step of `to`.
pub fn omega_at<P: Problem>(
    curve: &P,
    b: &crate::continuation::Branch,
    to: f64,
    s: &Settings,
    omega_index: usize,
) -> Option<f64> {
    let reached = matches!(b.stop, StopReason::LeftWindow { .. })
        && b.points
            .last()
            .is_some_and(|q| (q.lambda - to).abs() <= s.ds_max);
    reached
        .then(|| b.points.last())
        .flatten()
        .and_then(|q| solve_at(curve, &q.u, to, s).ok())
        .map(|q| q.u[omega_index])
}

/// Continuation settings for a curve from `from` to `to`: steps scaled to the span (taken
/// as at least 1), at most 2% of it, starting at 0.1%: the step grows where the corrector
/// converges fast, while a first step as large as the last can land on another solution
/// (d's curve in k_b from 50 to 1e4 with c = 3 did, at ω < 0, with a first step of 100).
pub fn settings(from: f64, to: f64) -> Settings {
    let span = (to - from).abs().max(1.0);
    Settings {
        ds: 1e-3 * span,
        ds_max: 0.02 * span,
        max_steps: 2000,
        lambda_min: from.min(to),
        lambda_max: from.max(to),
        ..Settings::default()
    }
}
