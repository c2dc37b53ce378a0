//! Figs. 9–12 of the paper: the full model's periodic branches, over its equilibria.
//!
//! Recipe (so far):
//! * P1, the pure stick-slip cycle at r = 0, in stationary coordinates: the Stick-slip
//!   Model's cycle embedded with x = y = 0, continued by shooting both ways in ω; its
//!   lateral multipliers give the Neimark–Sacker point from which P2 starts.
//! * P6, from the Hopf point on E2: the equilibrium is re-solved at the located ω, the
//!   cycle started on its critical eigenvector at amplitude ε, and continued by shooting in
//!   polar coordinates (where it is periodic) through its boundary points, where contact
//!   events appear (P6 → P5 at r = R_c).
//!
//! P2–P4 (from the Neimark–Sacker point of P1, and from the junction f) are not computed
//! yet.

use super::equilibria::{DiagramError, EquilibriumSettings};
use super::fig7::{
    PeriodicSettings, both_ways_branch, periodic_bifurcations, periodic_branch, periodic_points,
    settle_on_section,
};
use super::fig8::figure8;
use super::{Figure, PointData, YAxis, with_detections};
use crate::continuation::Problem;
use crate::continuation::equilibrium::Equilibrium;
use crate::continuation::hopf::{cycle_start, eigenvector};
use crate::continuation::periodic::Periodic;
use crate::continuation::spectrum::eigenvalues;
use crate::continuation::{Point, Quiet, Settings, continue_branch};
use crate::dynamics::{Filippov, Friction, Mode, Wall};
use crate::model::{FullPolar, FullStationary, Params, Sign, StickSlip};
use nalgebra::{DVector, SVector};

/// Compute Fig. 9 (with the zooms of Figs. 10–12 being views of the same data).
pub fn figure9(params: &Params, s: &PeriodicSettings) -> Result<Figure, DiagramError> {
    let eq = EquilibriumSettings {
        omega_max: s.omega_max,
        ..EquilibriumSettings::default()
    };
    let mut fig = figure8(params, &eq)?;
    fig.figure = 9;
    fig.title = "Stick-slip Whirl Model, periodic branches".into();
    fig.y_label = "r (equilibria), max r (periodic) [m]".into();

    add_p1(params, s, &mut fig)?;
    add_p2(params, s, &mut fig)?;
    add_p6(params, s, &mut fig)?;
    fig.y_axis = YAxis::Radius;
    Ok(fig)
}

fn window(s: &PeriodicSettings) -> Settings {
    let mut cont = s.continuation;
    (cont.lambda_min, cont.lambda_max) = (s.omega_min, s.omega_max);
    cont
}

/// P1 (both ways from `omega_start`), added to `fig`.
pub fn add_p1(params: &Params, s: &PeriodicSettings, fig: &mut Figure) -> Result<(), DiagramError> {
    let fail = |message: String| DiagramError::Failed { figure: 9, message };
    let p = *params;
    let cont = window(s);
    // P1: the stick-slip cycle at r = 0.
    let ss = Filippov::exact(StickSlip {
        params: p,
        omega: s.omega_start,
    });
    let (z, period) = settle_on_section(
        &ss,
        SVector::from([0.0, 0.5]),
        300.0,
        (1, 0.0),
        &s.integration,
    )
    .ok_or_else(|| fail("no stick-slip cycle found by simulation".into()))?;
    let stationary = move |omega| Filippov::exact(FullStationary { params: p, omega });
    let p1 = Periodic::new(stationary, (5, 0.0), s.integration);
    let u0 = DVector::from_vec(vec![0.0, 0.0, 0.0, 0.0, z[0], z[1], period]);
    let y = |q: &Point| {
        p1.measures(&q.u, q.lambda)
            .map(|m| m.r_max)
            .unwrap_or(f64::NAN)
    };
    let branches = both_ways_branch(
        &p1,
        &u0,
        s.omega_start,
        &cont,
        "P1",
        "periodic, r = 0 (stationary coordinates)",
        y,
        &mut fig.bifurcations,
    );
    fig.branches.extend(branches);
    Ok(())
}

/// P6 from the Hopf point on E2 of `fig` (a Fig. 8), until it grazes the wall.
pub fn add_p6(params: &Params, s: &PeriodicSettings, fig: &mut Figure) -> Result<(), DiagramError> {
    let fail = |message: String| DiagramError::Failed { figure: 9, message };
    let p = *params;
    let cont = window(s);
    // P6: from the Hopf point on E2.
    if let Some(h) = fig
        .bifurcations
        .iter()
        .find(|b| b.kind == super::BifurcationType::Hopf && b.branch.starts_with("E2"))
        .cloned()
    {
        let e2 = fig
            .branches
            .iter()
            .filter(|b| b.label.starts_with("E2"))
            .flat_map(|b| b.points.iter())
            .min_by(|a, b| {
                (a.omega - h.omega)
                    .abs()
                    .total_cmp(&(b.omega - h.omega).abs())
            });
        let frequency = h
            .details
            .0
            .iter()
            .find(|(k, _)| k == "frequency")
            .map(|(_, v)| *v)
            .unwrap_or(0.0);
        if let Some(e2) = e2 {
            let polar = move |omega| Filippov::exact(FullPolar { params: p, omega });
            let mode = Mode {
                bit: Some(Friction::Slipping(Sign::Pos)),
                wall: Some(Wall::Free),
            };
            let z_guess = SVector::<f64, 5>::from_iterator(e2.state.0.iter().map(|(_, v)| *v));
            let problem = Equilibrium::new(polar, mode, &z_guess, h.omega);
            let mut t = DVector::zeros(6);
            t[5] = 1.0;
            let at_h = continue_branch(
                &problem,
                &DVector::from_column_slice(z_guess.as_slice()),
                h.omega,
                &t,
                &Settings {
                    max_steps: 0,
                    ..Settings::default()
                },
                &mut Quiet,
            );
            let x_h = at_h
                .points
                .first()
                .ok_or_else(|| fail("E2 could not be re-solved at the Hopf point".into()))?
                .u
                .clone();
            let zh = SVector::<f64, 5>::from_iterator(x_h.iter().copied());
            let a = nalgebra::DMatrix::from_column_slice(
                5,
                5,
                problem.field_jacobian(&zh, h.omega).as_slice(),
            );
            let (x0, k, t_period, dir) = cycle_start(&a, &x_h, frequency, 1e-3)
                .ok_or_else(|| fail("no critical eigenvector at the Hopf point".into()))?;
            let p6 = Periodic::new(polar, (k, x_h[k]), s.integration);
            let u0 = DVector::from_iterator(6, x0.iter().copied().chain([t_period]));
            let mut t0 = DVector::zeros(7);
            t0.rows_mut(0, 5).copy_from(&dir);
            let b6 = continue_branch(&p6, &u0, h.omega, &t0, &cont, &mut Quiet);
            let y6 = |q: &Point| {
                p6.measures(&q.u, q.lambda)
                    .map(|m| m.r_max)
                    .unwrap_or(f64::NAN)
            };
            periodic_bifurcations(&p6, &b6, "P6", y6, &mut fig.bifurcations);
            fig.branches.extend(periodic_branch(
                "P6",
                "periodic, polar coordinates",
                &b6,
                periodic_points(&p6, &b6.points),
            ));
        }
    }
    Ok(())
}

/// P2 from the Neimark–Sacker point of P1 (in `fig`), in polar coordinates.
///
/// At the Neimark–Sacker point a lateral Floquet mode of P1 has modulus 1. The model is
/// isotropic, so that mode is a circular whirl: in polar coordinates its ṙ/r and Ω do not
/// depend on its amplitude or phase, and the torus born there is a periodic orbit with
/// P1's period. The start is that mode at radius ε on P1's section φ̇ = 0.
pub fn add_p2(params: &Params, s: &PeriodicSettings, fig: &mut Figure) -> Result<(), DiagramError> {
    let fail = |message: String| DiagramError::Failed { figure: 9, message };
    let p = *params;
    let cont = window(s);
    let Some(ns) = fig
        .bifurcations
        .iter()
        .find(|b| b.branch == "P1" && b.kind == super::BifurcationType::NeimarkSacker)
        .cloned()
    else {
        return Ok(());
    };
    let p1_points = fig
        .branches
        .iter()
        .filter(|b| b.label.starts_with("P1"))
        .flat_map(|b| b.points.iter());
    let near = p1_points
        .min_by(|a, b| {
            (a.omega - ns.omega)
                .abs()
                .total_cmp(&(b.omega - ns.omega).abs())
        })
        .ok_or_else(|| fail("no P1 point".into()))?;
    let stationary = move |omega| Filippov::exact(FullStationary { params: p, omega });
    let p1 = Periodic::new(stationary, (5, 0.0), s.integration);
    let u = DVector::from_iterator(7, near.state.0.iter().map(|(_, v)| *v));
    let mut t = DVector::zeros(8);
    t[7] = 1.0;
    let at = continue_branch(
        &p1,
        &u,
        ns.omega,
        &t,
        &Settings {
            max_steps: 0,
            ..cont
        },
        &mut Quiet,
    );
    let x = at
        .points
        .first()
        .ok_or_else(|| fail("P1 could not be re-solved at the Neimark-Sacker point".into()))?
        .u
        .clone();
    let phi = p1
        .stability_matrix(&x, ns.omega)
        .ok_or_else(|| fail("no monodromy matrix at the Neimark-Sacker point".into()))?;
    let mu = eigenvalues(&phi)
        .map_err(|e| fail(e.to_string()))?
        .into_iter()
        .filter(|m| m.im > 1e-8)
        .min_by(|a, b| (a.norm() - 1.0).abs().total_cmp(&(b.norm() - 1.0).abs()))
        .ok_or_else(|| fail("no critical pair at the Neimark-Sacker point".into()))?;
    let v = eigenvector(&phi, mu).ok_or_else(|| fail("no critical eigenvector".into()))?;
    let (xl, yl, xd, yd) = (v[0].re, v[1].re, v[2].re, v[3].re);
    let r2 = xl * xl + yl * yl;
    if r2 < 1e-20 {
        return Err(fail("the critical mode has no lateral displacement".into()));
    }
    let (rate, whirl) = ((xl * xd + yl * yd) / r2, (xl * yd - yl * xd) / r2);
    let eps = 1e-3;
    let polar = move |omega| Filippov::exact(FullPolar { params: p, omega });
    let p2 = Periodic::new(polar, (4, 0.0), s.integration);
    let u0 = DVector::from_vec(vec![eps, eps * rate, whirl, x[4], x[5], x[6]]);
    let mut t0 = DVector::zeros(7);
    t0[0] = 1.0;
    let b2 = continue_branch(&p2, &u0, ns.omega, &t0, &cont, &mut Quiet);
    let y2 = |q: &Point| {
        p2.measures(&q.u, q.lambda)
            .map(|m| m.r_max)
            .unwrap_or(f64::NAN)
    };
    periodic_bifurcations(&p2, &b2, "P2", y2, &mut fig.bifurcations);
    let mut joint: Option<PointData> = None;
    // The located points of the structure changes are part of the branch: a piece between
    // two changes close together may have no other point.
    for (label, points) in by_event_structure(periodic_points(&p2, &with_detections(&b2))) {
        let last = points.last().cloned();
        let mut pieces = periodic_branch(&label, "periodic, polar coordinates", &b2, points);
        // Consecutive pieces share their joining point so that they connect in the drawing
        // (added after the split by stability, which it must not influence).
        if let (Some(j), Some(first)) = (joint.take(), pieces.first_mut()) {
            first.points.insert(0, j);
        }
        joint = last;
        fig.branches.extend(pieces);
    }
    Ok(())
}

/// The paper's names for the pieces of the chain that starts at P1's Neimark–Sacker point,
/// by event structure (Section 9.3): P2 combines stick-slip and whirl without touching the
/// wall, P3 has contact and stick events, P4 contact without stick.
///
/// Where the chain comes back to a structure it had before, the piece is primed (P4, P4').
fn by_event_structure(points: Vec<PointData>) -> Vec<(String, Vec<PointData>)> {
    let class = |p: &PointData| {
        let has = |e: &str| p.events.iter().any(|x| x == e);
        match (has("contact_start"), has("stick_start")) {
            (false, _) => "P2",
            (true, true) => "P3",
            (true, false) => "P4",
        }
    };
    let mut out: Vec<(&'static str, Vec<PointData>)> = Vec::new();
    for p in points {
        let c = class(&p);
        match out.last_mut() {
            Some((last, pts)) if *last == c => pts.push(p),
            _ => out.push((c, vec![p])),
        }
    }
    let mut seen: Vec<&str> = Vec::new();
    out.into_iter()
        .map(|(c, pts)| {
            let primes = seen.iter().filter(|s| **s == c).count();
            seen.push(c);
            (format!("{c}{}", "'".repeat(primes)), pts)
        })
        .collect()
}

/// Figs. 10–12: zooms of Fig. 9 (the paper's figures are lost, so the windows are chosen
/// from the data: Fig. 10 frames the periodic branches P2–P6, Figs. 11 and 12 close in on
/// the junction f, where P4 and P5 attach).
pub fn zoom(mut fig: Figure, figure: u32) -> Figure {
    let f = fig
        .bifurcations
        .iter()
        .find(|b| b.label == "f")
        .map(|b| (b.omega, b.y));
    let periodic: Vec<f64> = fig
        .branches
        .iter()
        .filter(|b| b.label.starts_with('P') && !b.label.starts_with("P1"))
        .flat_map(|b| b.points.iter().map(|p| p.omega))
        .collect();
    let (lo, hi) = periodic
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &w| {
            (a.min(w), b.max(w))
        });
    fig.window = match (figure, f) {
        (10, _) if lo.is_finite() => Some([lo - 0.05, hi + 0.05, 0.0, 1.1]),
        (11, Some((w, r))) => Some([w - 0.15, w + 0.1, r - 0.15, r + 0.06]),
        (12, Some((w, r))) => Some([w - 0.05, w + 0.03, r - 0.05, r + 0.02]),
        _ => None,
    };
    fig.title = format!("{} (zoom)", fig.title);
    fig.figure = figure;
    fig
}
