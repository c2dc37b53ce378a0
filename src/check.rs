//! Cross-validation of the closed forms (`stickwhirl-analytics`) against the continuation,
//! each under the formula's own assumptions. This is where the two sides meet: neither
//! crate knows the other.
//!
//! * Exact results (ω_c, ω_f, ∂r_s/∂ω at f, ω_c,b with c = 0, r_p with B1 = 0, and ω_b,
//!   which holds for any k_b since it is where r = R_c) must agree
//!   to the continuation's location accuracy: 1e-8 relative.
//! * Asymptotic results are compared along a sequence tending to their limit, and must show
//!   the convergence rate their asymptotics predict: ω_c,a as D → 0 (first order), the
//!   stiff-wall results ω_d, F_bN, F_bT as k_b → ∞ (first order in 1/k_b), and the
//!   small-damping approximation (7.27) against the exact ω_d as the damping → 0
//!   (second order).
//! * Along curves ([`crate::diagram::curve`], the project's own two-parameter
//!   continuation): ω_c against the Hopf curve of c and ω_f against the boundary curve of f,
//!   both in D over [D, 3D], the largest relative difference over every point of the
//!   curve (exact: 1e-8); ω_d against the boundary curve of d in k_b, solved at k_b = 1e2,
//!   1e3, 1e4 (first order in 1/k_b); r_p against every point of e4 (B1 = 0).

use crate::continuation::equilibrium::Equilibrium;
use crate::continuation::{Quiet, Settings, StopReason, continue_branch};
use crate::diagram::curve::{Curve, Request, follow};
use crate::diagram::equilibria::{DiagramError, EquilibriumSettings};
use crate::diagram::fig6::figure6;
use crate::diagram::{Bifurcation, Figure};
use crate::dynamics::mode::SurfaceKind;
use crate::dynamics::{Filippov, Friction, Mode, Wall};
use crate::model::{Params, WhirlPolar};
use nalgebra::{DVector, SVector};
use serde::Serialize;
use stickwhirl_analytics as an;

/// The analytics crate's parameter record for a validated parameter set.
pub fn whirl_parameters(p: &Params) -> an::WhirlParameters {
    an::WhirlParameters {
        m: p.m,
        c: p.c,
        k: p.k,
        m_f: p.m_f,
        d: p.d,
        r: p.r,
        r_c: p.clearance(),
        k_b: p.k_b,
        mu_b: p.mu_b,
        b1: p.b1,
        b2: p.b2,
    }
}

/// One row of the check table.
#[derive(Clone, Debug, Serialize)]
pub struct CheckRow {
    pub key: String,
    pub equation: String,
    pub closed_form: f64,
    pub numerical: f64,
    pub relative_difference: f64,
    pub assumption: String,
    /// How the numerical value was obtained, and for asymptotic results the sequence.
    pub method: String,
    /// Observed convergence order (asymptotic rows).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub observed_order: Option<f64>,
    pub pass: bool,
}

/// Why a check could not be run.
#[derive(Debug, thiserror::Error)]
pub enum CheckError {
    #[error(transparent)]
    Diagram(#[from] DiagramError),
    #[error("{key}: {message}")]
    Missing { key: String, message: String },
}

const EXACT: f64 = 1e-8;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

fn point<'a>(f: &'a Figure, label: &str) -> Result<&'a Bifurcation, CheckError> {
    f.bifurcations
        .iter()
        .find(|b| b.label == label)
        .ok_or_else(|| CheckError::Missing {
            key: label.into(),
            message: "point not found in Fig. 6".into(),
        })
}

fn closed(key: &str, v: Result<f64, an::Undefined>) -> Result<f64, CheckError> {
    v.map_err(|e| CheckError::Missing {
        key: key.into(),
        message: e.to_string(),
    })
}

fn with(p: &Params, field: &str, value: f64) -> Result<Params, CheckError> {
    p.with(field, value).map_err(|e| CheckError::Missing {
        key: field.into(),
        message: e.to_string(),
    })
}

/// (relative difference, parameter, closed form, numerical) of a curve's worst point.
type Worst = (f64, f64, f64, f64);

/// The largest relative difference between the ω of the curve of Fig. 6's `label` in
/// `param` over [value, `to`] and `closed` at each point's parameters: (difference, the
/// parameter, closed form, curve's ω there) and the number of points.
fn along_curve(
    p: &Params,
    label: &str,
    param: &str,
    to: f64,
    closed: impl Fn(&an::WhirlParameters) -> Result<f64, an::Undefined>,
) -> Result<(Worst, usize), CheckError> {
    let curve = follow_curve(p, label, param, to)?;
    let mut worst = (0.0, f64::NAN, f64::NAN, f64::NAN);
    for q in &curve.points {
        let w = whirl_parameters(&with(p, param, q.p)?);
        let c = closed(&w).map_err(|e| CheckError::Missing {
            key: label.into(),
            message: e.to_string(),
        })?;
        let d = rel(q.omega, c);
        // A NaN difference is the worst (it fails the row).
        if d.is_nan() || d > worst.0 {
            worst = (d, q.p, c, q.omega);
        }
    }
    Ok((worst, curve.points.len()))
}

/// The curve of Fig. 6's `label` in `param` from `p`'s value to `to`; it must get there.
fn follow_curve(p: &Params, label: &str, param: &str, to: f64) -> Result<Curve, CheckError> {
    let from = p
        .fields()
        .iter()
        .find(|(k, _)| *k == param)
        .map(|(_, v)| *v)
        .unwrap_or(f64::NAN);
    let request = Request {
        figure: 6,
        label,
        param,
        from,
        to,
    };
    let missing = |message: String| CheckError::Missing {
        key: label.into(),
        message,
    };
    let curve = follow(p, &request, &crate::diagram::Watch::default())
        .map_err(|e| missing(e.to_string()))?;
    if curve.omega_at_to.is_none() {
        return Err(missing(format!(
            "the curve in {param} did not reach {to}: {:?}",
            curve.stop
        )));
    }
    Ok(curve)
}

/// The exact row of a closed form along its curve (see [`along_curve`]).
fn curve_row(
    key: &str,
    equation: &str,
    (label, param, to): (&str, &str, f64),
    p: &Params,
    closed: impl Fn(&an::WhirlParameters) -> Result<f64, an::Undefined>,
) -> Result<CheckRow, CheckError> {
    let ((_, at, c, numerical), n) = along_curve(p, label, param, to, closed)?;
    Ok(exact_row(
        key,
        equation,
        c,
        numerical,
        "none",
        &format!(
            "largest difference over the {n} points of the curve of {label} in ({param}, omega) to {param} = {to:.4} (at {param} = {at:.4})"
        ),
    ))
}

fn exact_row(
    key: &str,
    equation: &str,
    closed_form: f64,
    numerical: f64,
    assumption: &str,
    method: &str,
) -> CheckRow {
    let d = rel(numerical, closed_form);
    CheckRow {
        key: key.into(),
        equation: equation.into(),
        closed_form,
        numerical,
        relative_difference: d,
        assumption: assumption.into(),
        method: method.into(),
        observed_order: None,
        pass: d < EXACT,
    }
}

/// An asymptotic row from (parameter, closed form, numerical) along a sequence whose
/// parameter shrinks by a factor 10 per entry: the observed order is the mean log10 ratio of
/// successive differences, and must be within 0.2 of `order`.
fn asymptotic_row(
    key: &str,
    equation: &str,
    seq: &[(f64, f64, f64)],
    order: f64,
    assumption: &str,
    method: &str,
) -> CheckRow {
    let diffs: Vec<f64> = seq.iter().map(|(_, c, n)| rel(*n, *c)).collect();
    let orders: Vec<f64> = diffs.windows(2).map(|w| (w[0] / w[1]).log10()).collect();
    let observed = orders.iter().sum::<f64>() / orders.len().max(1) as f64;
    let (_, c, n) = *seq.last().expect("non-empty sequence");
    CheckRow {
        key: key.into(),
        equation: equation.into(),
        closed_form: c,
        numerical: n,
        relative_difference: rel(n, c),
        assumption: assumption.into(),
        method: format!(
            "{method}; differences {}",
            diffs
                .iter()
                .map(|d| format!("{d:.2e}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        observed_order: Some(observed),
        pass: orders.iter().all(|o| (o - order).abs() < 0.2),
    }
}

/// Fig. 6 with bifurcation points located to 1e-13 in arclength (cheap here), so that even
/// a crossing with a small slope of its test function is located well within 1e-8 in ω.
fn fig6(p: &Params) -> Result<Figure, CheckError> {
    let mut s = EquilibriumSettings::default();
    s.continuation.locate_tol = 1e-13;
    Ok(figure6(p, &s, &crate::diagram::Watch::default())?)
}

/// Rolling equilibria without the friction bound (condition 3), followed down in ω until
/// the normal force vanishes (r = R_c): the speed ω_b of (7.25) for this k_b.
fn rolling_until_contact_ends(p: &Params) -> Result<f64, CheckError> {
    let f = fig6(p)?;
    let e4 = f
        .branches
        .iter()
        .find(|b| b.label.starts_with("e4"))
        .ok_or_else(|| CheckError::Missing {
            key: "omega_b".into(),
            message: "no e4".into(),
        })?;
    let start = e4
        .points
        .get(e4.points.len() / 3)
        .ok_or_else(|| CheckError::Missing {
            key: "omega_b".into(),
            message: "e4 too short".into(),
        })?;
    let z = SVector::<f64, 3>::from_iterator(start.state.0.iter().map(|(_, v)| *v));
    let pp = *p;
    let make = move |omega| Filippov::exact(WhirlPolar { params: pp, omega });
    let rolling = Mode {
        bit: None,
        wall: Some(Wall::Contact(Friction::Sticking)),
    };
    let problem = Equilibrium::new(make, rolling, &z, start.omega)
        .only_surfaces(|s| s.kind == SurfaceKind::Gap);
    let mut t = DVector::zeros(4);
    t[3] = -1.0;
    let s = Settings {
        ds: 0.02,
        ds_max: 0.05,
        lambda_min: 0.0,
        lambda_max: 10.0,
        ..Settings::default()
    };
    let b = continue_branch(
        &problem,
        &DVector::from_column_slice(z.as_slice()),
        start.omega,
        &t,
        &s,
        &mut Quiet,
    );
    match b.stop {
        StopReason::Boundary { lambda, .. } => Ok(lambda),
        other => Err(CheckError::Missing {
            key: "omega_b".into(),
            message: format!("rolling branch did not reach r = R_c: {other:?}"),
        }),
    }
}

/// The check table for a parameter set.
pub fn check(p: &Params) -> Result<Vec<CheckRow>, CheckError> {
    let w = whirl_parameters(p);
    let f = fig6(p)?;
    let mut rows = Vec::new();

    let c = point(&f, "c")?;
    rows.push(exact_row(
        "omega_c",
        "7.9",
        closed("omega_c", an::omega_c(&w))?,
        c.omega,
        "none",
        "point c on e1 (Fig. 6)",
    ));
    let fp = point(&f, "f")?;
    rows.push(exact_row(
        "omega_f",
        "7.8 at r = R_c",
        closed("omega_f", an::omega_f(&w))?,
        fp.omega,
        "none",
        "point f on e2 (Fig. 6)",
    ));
    let slope = fp
        .details
        .0
        .iter()
        .find(|(k, _)| k == "dr_domega_after")
        .map(|(_, v)| *v)
        .unwrap_or(f64::NAN);
    rows.push(exact_row(
        "drs_domega_f",
        "7.35",
        closed("drs_domega_f", an::drs_domega_f(&w))?,
        slope,
        "B2 = 0 (or the B2 extension)",
        "tangent of e3 at f",
    ));

    let p_cb = with(p, "c", 0.0)?;
    let c_cb = point(&fig6(&p_cb)?, "c")?.omega;
    rows.push(exact_row(
        "omega_cb",
        "7.17",
        closed("omega_cb", an::omega_cb(&whirl_parameters(&p_cb)))?,
        c_cb,
        "case (b): c = 0",
        "point c of Fig. 6 with c = 0",
    ));

    let mut seq = Vec::new();
    for d in [1e-2, 1e-3, 1e-4] {
        let q = with(&with(p, "D", d)?, "B2", 0.0)?;
        seq.push((
            d,
            closed("omega_ca", an::omega_ca(&whirl_parameters(&q)))?,
            point(&fig6(&q)?, "c")?.omega,
        ));
    }
    rows.push(asymptotic_row(
        "omega_ca",
        "7.13",
        &seq,
        1.0,
        "case (a): D = B2 = 0",
        "point c of Fig. 6 with D = 1e-2, 1e-3, 1e-4",
    ));

    let b1_free = with(p, "B1", 0.0)?;
    let f0 = fig6(&b1_free)?;
    let w0 = whirl_parameters(&b1_free);
    let e4: Vec<_> = f0
        .branches
        .iter()
        .filter(|b| b.label.starts_with("e4"))
        .flat_map(|b| b.points.iter())
        .collect();
    let worst = e4
        .iter()
        .filter_map(|q| {
            an::r_p(&w0, q.omega)
                .ok()
                .map(|r| (q.omega, r, q.r.unwrap_or(f64::NAN)))
        })
        .max_by(|a, b| rel(a.2, a.1).total_cmp(&rel(b.2, b.1)));
    if let Some((omega, rp, r)) = worst {
        rows.push(exact_row(
            "r_p",
            "7.22",
            rp,
            r,
            "B1 = 0",
            &format!(
                "e4 with B1 = 0, worst of its {} points (omega = {omega:.4})",
                e4.len()
            ),
        ));
    }

    rows.push(curve_row(
        "omega_c_curve",
        "7.9",
        ("c", "D", 3.0 * p.d),
        p,
        an::omega_c,
    )?);
    rows.push(curve_row(
        "omega_f_curve",
        "7.8 at r = R_c",
        ("f", "D", 3.0 * p.d),
        p,
        an::omega_f,
    )?);
    let mut sc = Vec::new();
    for k_b in [1e2, 1e3, 1e4] {
        let q = with(p, "k_b", k_b)?;
        let end = follow_curve(p, "d", "k_b", k_b)?.omega_at_to;
        sc.push((
            1.0 / k_b,
            closed("omega_d", an::omega_d(&whirl_parameters(&q)))?,
            end.unwrap_or(f64::NAN),
        ));
    }
    rows.push(asymptotic_row(
        "omega_d_curve",
        "root of 7.26",
        &sc,
        1.0,
        "stiff wall: k_b -> inf",
        "the curve of d in (k_b, omega) from the session's k_b, solved at k_b = 1e2, 1e3, 1e4",
    ));

    // ω_b is where the rolling equilibrium's normal force vanishes, i.e. r = R_c: there the
    // finite-k_b equilibrium coincides with the stiff-wall one, so (7.25) is exact for any k_b.
    rows.push(exact_row(
        "omega_b",
        "7.25 (corrected)",
        closed("omega_b", an::omega_b(&w))?,
        rolling_until_contact_ends(p)?,
        "none at r = R_c (derived for a stiff wall, exact where F_bN = 0)",
        "rolling equilibria without the friction bound, followed down to r = R_c",
    ));
    let (mut sd, mut sn, mut st) = (Vec::new(), Vec::new(), Vec::new());
    for k_b in [1e2, 1e3, 1e4] {
        let q = with(p, "k_b", k_b)?;
        let wq = whirl_parameters(&q);
        let fq = fig6(&q)?;
        sd.push((
            1.0 / k_b,
            closed("omega_d", an::omega_d(&wq))?,
            point(&fq, "d")?.omega,
        ));
        // Contact forces of the rolling equilibrium nearest ω = 2.
        let e4 = fq
            .branches
            .iter()
            .filter(|b| b.label.starts_with("e4"))
            .flat_map(|b| b.points.iter());
        let Some(pt) = e4.min_by(|a, b| (a.omega - 2.0).abs().total_cmp(&(b.omega - 2.0).abs()))
        else {
            continue;
        };
        let z = SVector::<f64, 3>::from_iterator(pt.state.0.iter().map(|(_, v)| *v));
        let sys = Filippov::exact(WhirlPolar {
            params: q,
            omega: pt.omega,
        });
        let rolling = Mode {
            bit: None,
            wall: Some(Wall::Contact(Friction::Sticking)),
        };
        let f_bt = sys.closure(rolling, &z).f_bt;
        let f_bn = q.k_b * (z[0] - q.clearance());
        sn.push((
            1.0 / k_b,
            closed("F_bN", an::stiff_wall_normal_force(&wq, pt.omega))?,
            f_bn,
        ));
        st.push((
            1.0 / k_b,
            an::stiff_wall_tangential_force(&wq, pt.omega),
            f_bt,
        ));
    }
    rows.push(asymptotic_row(
        "omega_d",
        "root of 7.26",
        &sd,
        1.0,
        "stiff wall: k_b -> inf",
        "point d of Fig. 6 with k_b = 1e2, 1e3, 1e4",
    ));
    rows.push(asymptotic_row(
        "F_bN",
        "7.23",
        &sn,
        1.0,
        "stiff wall: k_b -> inf",
        "k_b (r - R_c) on e4 near omega = 2, k_b = 1e2, 1e3, 1e4",
    ));
    rows.push(asymptotic_row(
        "F_bT",
        "7.24",
        &st,
        1.0,
        "stiff wall: k_b -> inf",
        "rolling friction on e4 near omega = 2, k_b = 1e2, 1e3, 1e4",
    ));

    let mut sa = Vec::new();
    for s in [1e-1, 1e-2, 1e-3] {
        let q = with(&with(p, "c", p.c * s)?, "D", p.d * s)?;
        let wq = whirl_parameters(&q);
        sa.push((
            s,
            closed("omega_d", an::omega_d(&wq))?,
            closed("omega_d_approx", an::omega_d_approx(&wq))?,
        ));
    }
    // The approximation (7.27) keeps the first order in the damping: its error is second order.
    rows.push(asymptotic_row(
        "omega_d_approx",
        "7.27",
        &sa,
        2.0,
        "small damping: c, D -> 0",
        "against the exact root of 7.26 with c, D scaled by 1e-1, 1e-2, 1e-3",
    ));
    Ok(rows)
}
