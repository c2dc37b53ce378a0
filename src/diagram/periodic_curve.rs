//! P1's Neimark–Sacker point of Fig. 9 followed as a curve in (ω, p)
//! ([`crate::continuation::curves::periodic::NsCurve`]).
//!
//! P1, the stick-slip cycle at r = 0, is posed as Fig. 9 poses it: the full model in
//! stationary coordinates (9.1), shot through the section φ̇ = [`SECTION_SPEED`], seeded by
//! the cycle that simulation settles on at ω_start and continued in ω with the periodic
//! settings of Fig. 9 ([`p1_branches`]). Its Neimark–Sacker point is the branch's typed
//! detection ([`Change::NeimarkSacker`]), from which the curve starts at p = `from`.
//!
//! The label a user types (`P1a.3` at the paper's values) is resolved once, at the edge
//! ([`resolve`]): P1's branch is named as Fig. 9 names it ([`name_segments`]) and the
//! label must be one of its located points, of type Neimark–Sacker.
//!
//! Codimension-2 points on the curve: the strong resonances 1:4 and 1:3 (the curve's
//! test functions), the end at a 1:1 or 1:2 resonance (where the critical pair turns real
//! the curve stops with that reason), a turn in p, and a change of P1's event structure
//! (its stick phase lost or gained: where the curve meets the boundary curve of stick
//! loss). Which of them the curve met, or that it met none, is said in [`Curve::notes`].

use super::curve::{Codim2, Curve, CurveError, CurveKind, CurvePoint, Request, omega_at, settings};
use super::equilibria::DiagramError;
use super::periodic_branches::{PeriodicSettings, SECTION_SPEED, r_max};
use super::segments::{Runs, add_periodic, name_segments};
use super::{BifurcationType, Figure, Watch};
use crate::continuation::curves::periodic::{
    NsCurve, TESTS, nearest_complex, resonance_tests, unknowns,
};
use crate::continuation::periodic::Periodic;
use crate::continuation::{
    Branch, Change, Detection, Observer, Point, Problem, StopReason, continue_branch, solve_at,
};
use crate::dynamics::{EventKind, Filippov};
use crate::model::{FullStationary, Param, Params};
use nalgebra::{Complex, DVector, SVector};

/// The lateral components of the stationary state (x, y, ẋ, ẏ): zero on P1, odd under
/// the rotor's symmetry (x, y) → (−x, −y).
pub const LATERAL: [usize; 4] = [0, 1, 2, 3];

/// P1's section: φ̇ (component 5) = [`SECTION_SPEED`].
pub const P1_SECTION: (usize, f64) = (5, SECTION_SPEED);

/// The full model in stationary coordinates at `params` and ω.
fn stationary(params: Params) -> impl Fn(f64) -> Filippov<FullStationary, 6> + Copy + Sync {
    move |omega| Filippov::exact(FullStationary { params, omega })
}

/// P1's shooting problem at `params`, as Fig. 9 poses it.
pub fn p1_problem(
    params: &Params,
    s: &PeriodicSettings,
) -> Periodic<FullStationary, 6, impl Fn(f64) -> Filippov<FullStationary, 6> + Copy + Sync + use<>>
{
    Periodic::new(stationary(*params), P1_SECTION, s.integration)
}

/// P1 continued from its start down and up in ω within Fig. 9's window: (down, up).
pub fn p1_branches(
    params: &Params,
    s: &PeriodicSettings,
    observer: &mut impl Observer,
) -> Result<(Branch, Branch), DiagramError> {
    let problem = p1_problem(params, s);
    let u0 = super::fig9::p1_start(params, s)?;
    let window = super::fig9::window(s);
    let mut t = DVector::zeros(8);
    t[7] = 1.0;
    let up = continue_branch(&problem, &u0, s.omega_start, &t, &window, observer);
    let down = continue_branch(&problem, &u0, s.omega_start, &(-t), &window, observer);
    Ok((down, up))
}

/// P1's first Neimark–Sacker point above ω_start, as the one-parameter continuation
/// locates it (the typed detection), with Fig. 9's periodic settings `s`.
pub fn p1_neimark_sacker(
    params: &Params,
    s: &PeriodicSettings,
    observer: &mut impl Observer,
) -> Result<Detection, DiagramError> {
    let problem = p1_problem(params, s);
    let u0 = super::fig9::p1_start(params, s)?;
    let mut t = DVector::zeros(8);
    t[7] = 1.0;
    let up = continue_branch(
        &problem,
        &u0,
        s.omega_start,
        &t,
        &super::fig9::window(s),
        observer,
    );
    up.detections
        .into_iter()
        .find(|d| d.change == Change::NeimarkSacker)
        .ok_or_else(|| DiagramError::Failed {
            figure: 9,
            message: format!(
                "P1 has no Neimark–Sacker point between ω = {} and where it stopped ({:?})",
                s.omega_start, up.stop
            ),
        })
}

/// The labels of P1's located points as Fig. 9 names them, each with its typed detection.
fn labelled(
    params: &Params,
    s: &PeriodicSettings,
    down: &Branch,
    up: &Branch,
) -> Vec<(String, BifurcationType, Detection)> {
    let problem = p1_problem(params, s);
    let mut fig = Figure::empty(9);
    let runs = Runs::BothWays { down, up };
    let y = super::periodic_branches::measured(&problem, r_max);
    add_periodic(
        &problem,
        runs,
        |_| "P1".into(),
        "",
        y,
        &mut fig,
        &Watch::default(),
    );
    name_segments(&mut fig);
    let detections: Vec<&Detection> = down.detections.iter().chain(&up.detections).collect();
    fig.bifurcations
        .iter()
        .filter_map(|b| {
            let d = detections.iter().min_by(|x, y| {
                (x.lambda() - b.omega)
                    .abs()
                    .total_cmp(&(y.lambda() - b.omega).abs())
            })?;
            Some((b.label.clone(), b.kind, (*d).clone()))
        })
        .collect()
}

/// The detection the user's `label` names among P1's located points (see the module
/// docs), which must be a Neimark–Sacker point.
pub fn resolve(
    params: &Params,
    s: &PeriodicSettings,
    label: &str,
    observer: &mut impl Observer,
) -> Result<Detection, CurveError> {
    let (down, up) = p1_branches(params, s, observer)?;
    let points = labelled(params, s, &down, &up);
    let Some((_, kind, d)) = points.iter().find(|(l, _, _)| l == label) else {
        return Err(CurveError::Label {
            figure: 9,
            label: label.into(),
            known: points
                .iter()
                .map(|(l, _, _)| l.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        });
    };
    if d.change != Change::NeimarkSacker || *kind != BifurcationType::NeimarkSacker {
        return Err(CurveError::NotNeimarkSacker {
            label: label.into(),
            change: d.change,
        });
    }
    Ok(d.clone())
}

/// The curve problem of P1's Neimark–Sacker point in `param` at `params` (`from`: the
/// value an error names).
#[allow(clippy::type_complexity)]
pub fn ns_problem(
    params: &Params,
    param: &'static str,
    from: f64,
    s: &PeriodicSettings,
    critical: Complex<f64>,
) -> Result<
    NsCurve<
        FullStationary,
        6,
        impl Fn(f64, f64) -> Option<Filippov<FullStationary, 6>> + Sync + use<>,
    >,
    CurveError,
> {
    let sensitivity = Param::parse(param).map_err(|reason| CurveError::Param {
        param: param.into(),
        value: from,
        reason,
    })?;
    let base = *params;
    let make = move |omega: f64, p: f64| {
        base.with(param, p)
            .ok()
            .map(|params| Filippov::exact(FullStationary { params, omega }))
    };
    Ok(NsCurve::new(
        make,
        sensitivity,
        P1_SECTION,
        LATERAL.to_vec(),
        s.integration,
        critical,
    ))
}

/// The critical multiplier of a located Neimark–Sacker point: the complex one (Im > 0)
/// nearest the unit circle, away from the trivial multiplier.
pub fn critical_multiplier(point: &Point) -> Option<Complex<f64>> {
    nearest_complex(&point.spectrum.values, |l| (l.norm() - 1.0).abs())
}

/// Follow P1's Neimark–Sacker point `d` (located at `params`, where `param` = `r.from`) in
/// `param` to `r.to`.
pub fn follow_from(
    params: &Params,
    param: &'static str,
    r: &Request,
    d: &Detection,
    s: &PeriodicSettings,
    observer: &mut impl Observer,
) -> Result<Curve, CurveError> {
    let start_error = |reason: String| CurveError::Start {
        label: r.label.into(),
        param,
        value: r.from,
        reason,
    };
    let critical = critical_multiplier(&d.point)
        .ok_or_else(|| start_error("the located point has no complex multiplier".into()))?;
    let curve = ns_problem(params, param, r.from, s, critical)?;
    let z0 = SVector::<f64, 6>::from_iterator(d.point.u.iter().take(6).copied());
    let u0 = unknowns(&z0, d.point.u[6], d.point.lambda);
    let mut cs = settings(r.from, r.to);
    cs.newton_tol = 1e-10;
    cs.locate_tol = 1e-9;
    let start = solve_at(&curve, &u0, r.from, &cs).map_err(|e| start_error(format!("{e:?}")))?;
    let n = start.u.len();
    let sign = if start.tangent[n] * (r.to - r.from) >= 0.0 {
        1.0
    } else {
        -1.0
    };
    curve.adapt(&start.u, start.lambda);
    let b = continue_branch(
        &curve,
        &start.u,
        r.from,
        &(&start.tangent * sign),
        &cs,
        observer,
    );
    let convert = |q: &Point| CurvePoint {
        omega: q.u[7],
        p: q.lambda,
        state: q.u.rows(0, 6).iter().copied().collect(),
        period: Some(q.u[6]),
        // From the point's own multipliers: at a point of the curve the critical pair is
        // the one on the unit circle (to the corrector's tolerance). The problem's own
        // test functions would pick the pair nearest the critical multiplier of the
        // point recorded last, which on a long curve is another pair.
        // (None without a complex pair, which a converged point of the curve has.)
        tests: critical_multiplier(q)
            .map(|m| TESTS.into_iter().zip(resonance_tests(m.arg())).collect())
            .unwrap_or_default(),
        frequency: None,
        eigenvalues: q.spectrum.values.clone(),
    };
    let mut codim2 = Vec::new();
    for det in &b.detections {
        let name = match det.change {
            Change::Test(i) => TESTS.get(i).copied().unwrap_or("test"),
            Change::Fold => "turning_point",
            Change::Signature => {
                let before = det.before.as_ref().unwrap_or(&det.point);
                if sticks(&before.signature) != sticks(&det.point.signature) {
                    "stick_loss"
                } else {
                    "event_structure_change"
                }
            }
            _ => continue,
        };
        codim2.push(Codim2 {
            name,
            omega: det.point.u[7],
            p: det.point.lambda,
            located: det.location.located(),
        });
    }
    let omega_at_to = omega_at(&curve, &b, r.to, &cs, 7);
    let points: Vec<CurvePoint> = b.points.iter().map(convert).collect();
    let notes = notes(&points, &codim2, &b);
    Ok(Curve {
        figure: 9,
        label: r.label.into(),
        kind: CurveKind::NeimarkSacker,
        mode: "P1: stick-slip at r = 0 (stationary coordinates)".into(),
        param,
        from: r.from,
        to: r.to,
        points,
        codim2,
        stop: b.stop,
        omega_at_to,
        notes,
    })
}

/// Whether an orbit's events include a stick phase.
fn sticks(signature: &[EventKind]) -> bool {
    signature.contains(&EventKind::StickStart)
}

/// What the curve met and did not meet, in words.
fn notes(points: &[CurvePoint], codim2: &[Codim2], b: &Branch) -> Vec<String> {
    let theta: Vec<f64> = points
        .iter()
        .filter_map(|q| {
            q.tests
                .iter()
                .find(|(k, _)| *k == "resonance_1_1")
                .map(|t| t.1)
        })
        .collect();
    let (lo, hi) = theta
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &t| {
            (a.min(t), b.max(t))
        });
    let mut notes = Vec::new();
    let resonances = codim2
        .iter()
        .filter(|c| c.name.starts_with("resonance"))
        .count();
    let ended_real = matches!(&b.stop, StopReason::CorrectorFailed { message, .. }
        if message.contains("real axis"));
    if resonances == 0 && !ended_real && lo.is_finite() {
        notes.push(format!(
            "no strong resonance 1:1-1:4 on the curve: the critical pair's angle stays in \
             [{lo:.6}, {hi:.6}] rad (1:4 at {:.6}, 1:3 at {:.6})",
            std::f64::consts::FRAC_PI_2,
            2.0 * std::f64::consts::PI / 3.0
        ));
    }
    if ended_real {
        notes
            .push("the curve ends where the critical pair meets the real axis (1:1 or 1:2)".into());
    }
    if !codim2.iter().any(|c| c.name == "stick_loss") {
        let stick = b.points.first().is_some_and(|q| sticks(&q.signature));
        notes.push(format!(
            "the curve does not meet the boundary curve of stick loss: P1 has {} stick phase \
             all along it",
            if stick { "a" } else { "no" }
        ));
    }
    notes
}

/// Follow P1's Neimark–Sacker point named `r.label` (see [`resolve`]) as a curve.
pub fn follow(
    params: &Params,
    param: &'static str,
    r: &Request,
    watch: &Watch,
) -> Result<Curve, CurveError> {
    let start = params.with(param, r.from).map_err(|e| CurveError::Param {
        param: param.into(),
        value: r.from,
        reason: e.to_string(),
    })?;
    let s = PeriodicSettings::default();
    let mut observer = watch.observer();
    let d = resolve(&start, &s, r.label, &mut observer)?;
    follow_from(params, param, r, &d, &s, &mut observer)
}
