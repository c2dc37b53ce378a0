//! Figs. 9–12 of the paper: the full model's periodic branches, over its equilibria.
//!
//! Recipe:
//! * E1–E4: Fig. 8.
//! * P1, the pure stick-slip cycle at r = 0, in stationary coordinates: the Stick-slip
//!   Model's cycle embedded with x = y = 0, continued by shooting both ways in ω; its
//!   lateral multipliers give the Neimark–Sacker point from which P2 starts.
//! * The chain P2 → P3 → P4 → … from that point, in polar coordinates, named by event
//!   structure (see `by_event_structure`).
//! * P6 from the Hopf point on E2: the equilibrium re-solved at the located ω, the cycle
//!   started on its critical eigenvector at amplitude ε, continued through the wall
//!   (P6 → P5) until P5 shrinks onto the junction f.
//! * The period-doubled branches from the flips of both chains (`add_period_doubled`).
//!
//! The two chains need only Fig. 8 and are computed in parallel.

use super::equilibria::{DiagramError, EquilibriumSettings};
use super::fig8::figure8;
use super::periodic_branches::{
    PeriodicSettings, SECTION_SPEED, both_ways_branch, measured, periodic_points, r_max,
    settle_on_section,
};
use super::segments::{Runs, add_periodic, name_segments};
use super::{Figure, PointData, Watch};
use crate::continuation::Problem;
use crate::continuation::equilibrium::Equilibrium;
use crate::continuation::hopf::{cycle_start, eigenvector};
use crate::continuation::periodic::Periodic;
use crate::continuation::spectrum::eigenvalues;
use crate::continuation::switch::flip_start;
use crate::continuation::{Point, Settings, continue_branch, solve_at};
use crate::dynamics::{Filippov, Friction, Mode, Wall};
use crate::model::{Form, FullPolar, FullStationary, Params, Sign, StickSlip};
use nalgebra::{DVector, SVector};

/// Compute Fig. 9 (with the zooms of Figs. 10–12 being views of the same data).
pub fn figure9(
    params: &Params,
    s: &PeriodicSettings,
    watch: &Watch,
) -> Result<Figure, DiagramError> {
    let eq = EquilibriumSettings {
        omega_max: s.omega_max,
        ..EquilibriumSettings::default()
    };
    let mut fig = figure8(params, &eq, watch)?;
    fig.figure = 9;
    fig.title = "Stick-slip Whirl Model, periodic branches".into();
    fig.y_label = "r (equilibria), max r (periodic) [m]".into();

    // The chain from P1's Neimark–Sacker point and the one from E2's Hopf point need only
    // Fig. 8: they are computed in parallel.
    let base = fig.bifurcations.len();
    let base_branches = fig.branches.len();
    let (from_p1, from_e2) = rayon::join(
        || {
            let mut f = fig.clone();
            add_p1(params, s, &mut f, watch)?;
            add_p2(params, s, &mut f, watch)?;
            Ok::<_, DiagramError>(f)
        },
        || {
            let mut f = fig.clone();
            add_p6(params, s, &mut f, watch)?;
            Ok::<_, DiagramError>(f)
        },
    );
    let (mut fig, from_e2) = (from_p1?, from_e2?);
    super::segments::merge(
        &mut fig,
        from_e2.branches.into_iter().skip(base_branches).collect(),
        from_e2.bifurcations.into_iter().skip(base).collect(),
    );
    fig.y_axis = super::y_axis(9);
    // The motions the losses of stability jump to, where no branch above reaches them.
    super::seed::add_jump_branches(params, s, &window(s), &mut fig, watch);
    // Branches that are one, met from two sides at a corner neither continuation passes.
    super::junction::join_ends(params, s.integration, &window(s), &mut fig);
    name_segments(&mut fig);
    Ok(fig)
}

fn window(s: &PeriodicSettings) -> Settings {
    let mut cont = s.continuation;
    (cont.lambda_min, cont.lambda_max) = (s.omega_min, s.omega_max);
    cont
}

/// P1 (both ways from `omega_start`), added to `fig`.
pub fn add_p1(
    params: &Params,
    s: &PeriodicSettings,
    fig: &mut Figure,
    watch: &Watch,
) -> Result<(), DiagramError> {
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
        (1, SECTION_SPEED),
        &s.integration,
    )
    .ok_or_else(|| fail("no stick-slip cycle found by simulation".into()))?;
    let stationary = move |omega| Filippov::exact(FullStationary { params: p, omega });
    let p1 = Periodic::new(stationary, (5, SECTION_SPEED), s.integration);
    let u0 = DVector::from_vec(vec![0.0, 0.0, 0.0, 0.0, z[0], z[1], period]);
    let y = measured(&p1, r_max);
    both_ways_branch(
        &p1,
        &u0,
        s.omega_start,
        &cont,
        "P1",
        "periodic, r = 0 (stationary coordinates)",
        y,
        fig,
        watch,
    );
    Ok(())
}

/// P6 from the Hopf point on E2 of `fig` (a Fig. 8), through the wall into P5 and on to
/// where P5 shrinks onto the junction f; with the period-doubled branches of its flips.
pub fn add_p6(
    params: &Params,
    s: &PeriodicSettings,
    fig: &mut Figure,
    watch: &Watch,
) -> Result<(), DiagramError> {
    let Some((p6, b6)) = branch_p6(params, s, fig, false, watch)? else {
        return Ok(());
    };
    let y6 = measured(&p6, r_max);
    let class = |p: &PointData| {
        if p.events.iter().any(|e| e == "contact_start") {
            "P5"
        } else {
            "P6"
        }
    };
    let family = |p: &PointData| class(p).to_string();
    add_periodic(&p6, Runs::One(&b6), family, POLAR, y6, fig, watch);
    add_period_doubled(p6.make, &p6, &b6, class, &window(s), fig, watch);
    Ok(())
}

/// The shooting problem of P6 and its branch from the Hopf point on E2 of `fig` (a Fig. 8;
/// `None` if E2 has no Hopf point), through the wall or, with `stop_at_wall`, until it
/// reaches it.
#[allow(clippy::type_complexity)]
pub fn branch_p6(
    params: &Params,
    s: &PeriodicSettings,
    fig: &Figure,
    stop_at_wall: bool,
    watch: &Watch,
) -> Result<
    Option<(
        Periodic<FullPolar, 5, impl Fn(f64) -> Filippov<FullPolar, 5> + Copy + Sync + use<>>,
        crate::continuation::Branch,
    )>,
    DiagramError,
> {
    let fail = |message: String| DiagramError::Failed { figure: 9, message };
    let p = *params;
    let cont = window(s);
    let Some(h) = fig
        .bifurcations
        .iter()
        .find(|b| b.kind == super::BifurcationType::Hopf && fig.on_family(b, "E2"))
    else {
        return Ok(None);
    };
    let e2 = fig
        .family("E2")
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
    let Some(e2) = e2 else {
        return Ok(None);
    };
    {
        let polar = move |omega| Filippov::exact(FullPolar { params: p, omega });
        let mode = Mode {
            bit: Some(Friction::Slipping(Sign::Pos)),
            wall: Some(Wall::Free),
        };
        let z_guess = SVector::<f64, 5>::from_iterator(e2.state.0.iter().map(|(_, v)| *v));
        let problem = Equilibrium::new(polar, mode, &z_guess, h.omega);
        let x_h = solve_at(
            &problem,
            &DVector::from_column_slice(z_guess.as_slice()),
            h.omega,
            &Settings::default(),
        )
        .map_err(|e| {
            fail(format!(
                "E2 could not be re-solved at the Hopf point: {e:?}"
            ))
        })?
        .u;
        let zh = SVector::<f64, 5>::from_iterator(x_h.iter().copied());
        let a = nalgebra::DMatrix::from_column_slice(
            5,
            5,
            problem.field_jacobian(&zh, h.omega).as_slice(),
        );
        let (x0, k, t_period, dir) = cycle_start(&a, &x_h, frequency, 1e-3)
            .ok_or_else(|| fail("no critical eigenvector at the Hopf point".into()))?;
        let mut p6 = Periodic::new(polar, (k, x_h[k]), s.integration);
        p6.stop_at_grazing = stop_at_wall;
        let u0 = DVector::from_iterator(6, x0.iter().copied().chain([t_period]));
        let mut t0 = DVector::zeros(7);
        t0.rows_mut(0, 5).copy_from(&dir);
        let b6 = continue_branch(&p6, &u0, h.omega, &t0, &cont, &mut watch.observer());
        Ok(Some((p6, b6)))
    }
}

/// P2 from the Neimark–Sacker point of P1 (in `fig`), in polar coordinates.
///
/// At the Neimark–Sacker point a lateral Floquet mode of P1 has modulus 1. The model is
/// isotropic, so that mode is a circular whirl: in polar coordinates its ṙ/r and Ω do not
/// depend on its amplitude or phase, and the torus born there is a periodic orbit with
/// P1's period. The start is that mode at radius ε on P1's section φ̇ = [`SECTION_SPEED`].
pub fn add_p2(
    params: &Params,
    s: &PeriodicSettings,
    fig: &mut Figure,
    watch: &Watch,
) -> Result<(), DiagramError> {
    let fail = |message: String| DiagramError::Failed { figure: 9, message };
    let p = *params;
    let cont = window(s);
    let Some(ns) = fig
        .bifurcations
        .iter()
        .find(|b| b.kind == super::BifurcationType::NeimarkSacker && fig.on_family(b, "P1"))
        .cloned()
    else {
        return Ok(());
    };
    let p1_points = fig.family("P1").flat_map(|b| b.points.iter());
    let near = p1_points
        .min_by(|a, b| {
            (a.omega - ns.omega)
                .abs()
                .total_cmp(&(b.omega - ns.omega).abs())
        })
        .ok_or_else(|| fail("no P1 point".into()))?;
    let stationary = move |omega| Filippov::exact(FullStationary { params: p, omega });
    let p1 = Periodic::new(stationary, (5, SECTION_SPEED), s.integration);
    let u = DVector::from_iterator(7, near.state.0.iter().map(|(_, v)| *v));
    let x = solve_at(&p1, &u, ns.omega, &cont)
        .map_err(|e| {
            fail(format!(
                "P1 could not be re-solved at the Neimark-Sacker point: {e:?}"
            ))
        })?
        .u;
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
    let p2 = Periodic::new(polar, (4, SECTION_SPEED), s.integration);
    let u0 = DVector::from_vec(vec![eps, eps * rate, whirl, x[4], x[5], x[6]]);
    let mut t0 = DVector::zeros(7);
    t0[0] = 1.0;
    let b2 = continue_branch(&p2, &u0, ns.omega, &t0, &cont, &mut watch.observer());
    let y2 = measured(&p2, r_max);
    let class = stick_slip_whirl_piece;
    let family = |p: &PointData| class(p).to_string();
    add_periodic(&p2, Runs::One(&b2), family, POLAR, y2, fig, watch);
    add_period_doubled(polar, &p2, &b2, class, &cont, fig, watch);
    Ok(())
}

/// The paper's name for a piece of the chain from P1's Neimark–Sacker point by its event
/// structure (Section 9.3): P2 combines stick-slip and whirl without touching the wall, P3
/// has contact and stick, P4 contact without stick. An orbit that never leaves the wall
/// has no contact events, but rolling ones.
pub fn stick_slip_whirl_piece(p: &PointData) -> &'static str {
    let has = |names: &[&str]| p.events.iter().any(|x| names.contains(&x.as_str()));
    let contact = has(&["contact_start", "contact_end", "roll_start", "roll_end"]);
    match (contact, has(&["stick_start", "stick_end"])) {
        (false, _) => "P2",
        (true, true) => "P3",
        (true, false) => "P4",
    }
}

/// Branch switching at the period doublings of `b`: at a flip point the monodromy matrix
/// has the multiplier −1 with eigenvector v, and the doubled orbit is born there with
/// period 2T, through z* + εv. The start is z* + εv′, with v′ = v moved along the flow
/// direction f(z*) until it lies in the section (v′[k] = 0), period 2T; the initial
/// tangent is v′, so the corrector fixes the new orbit's amplitude and ω follows. Each
/// doubled branch is named after the piece it starts from: P4×2, P5×2, …, primed when a
/// piece has several.
pub(super) fn add_period_doubled<
    F: Form<N>,
    M: Fn(f64) -> Filippov<F, N> + Copy + Sync,
    const N: usize,
>(
    make: M,
    base: &Periodic<F, N, M>,
    b: &crate::continuation::Branch,
    class: impl Fn(&PointData) -> &'static str + Copy,
    cont: &Settings,
    fig: &mut Figure,
    watch: &Watch,
) {
    let flips = b
        .detections
        .iter()
        .enumerate()
        .filter(|(_, d)| d.change == crate::continuation::Change::PeriodDoubling);
    // A flip inside a grazing layer is the stiff-wall limit's discontinuous flip: its
    // doubled branch is not one this smooth branch switch can start.
    let layers = super::periodic_branches::boundary_layers(b);
    for (_, d) in flips.filter(|(i, _)| !layers.iter().any(|&(_, j)| j == *i)) {
        let Some(start) = doubled_start(base, &d.point) else {
            continue;
        };
        let Some(here) = periodic_points(base, std::slice::from_ref(&d.point)).pop() else {
            continue;
        };
        let piece = class(&here);
        let doubled = Periodic::new(make, base.section, base.opts);
        let settings = Settings {
            max_steps: cont.max_steps.min(DOUBLED_STEPS),
            ..*cont
        };
        let (u0, t0) = start;
        let omega0 = d.point.lambda + DOUBLED_START * t0[N + 1];
        let branch = continue_branch(&doubled, &u0, omega0, &t0, &settings, &mut watch.observer());
        if !truly_doubled(base, &branch) {
            continue;
        }
        let family = format!("{piece}x2");
        let y = measured(&doubled, r_max);
        add_periodic(
            &doubled,
            Runs::One(&branch),
            |_| family.clone(),
            "periodic, polar coordinates, period doubled",
            y,
            fig,
            watch,
        );
    }
}

/// At most this many continuation steps of a doubled branch: enough to show where it goes
/// (and its own bifurcations near the flip), not the whole cascade.
const DOUBLED_STEPS: usize = 40;

/// Whether a branch of the doubled problem is not just the period-1 orbit run twice: half
/// way along it, the orbit must not close after half its period.
fn truly_doubled<F: Form<N>, M: Fn(f64) -> Filippov<F, N> + Sync, const N: usize>(
    base: &Periodic<F, N, M>,
    b: &crate::continuation::Branch,
) -> bool {
    let Some(q) = b.points.get(b.points.len() / 2) else {
        return false;
    };
    let mut half = q.u.clone();
    half[N] *= 0.5;
    // A half-period shot that fails tells nothing about closing: not counted as doubled.
    base.residual(&half, q.lambda)
        .is_ok_and(|gap| gap.amax().is_finite() && gap.amax() > 1e-6)
}

/// How far from the flip point the doubled orbit is started (in the state's units): small,
/// because flips here sit close to folds and grazing points, where the period-1 branch
/// curves within 1e-3 of the flip point and the corrector would fall back onto it.
const DOUBLED_START: f64 = 1e-5;

/// The start (u0, tangent) of the doubled orbit at a located flip point (see
/// [`add_period_doubled`] and [`flip_start`]); `None` without a real multiplier near −1.
fn doubled_start<F: Form<N>, M: Fn(f64) -> Filippov<F, N> + Sync, const N: usize>(
    base: &Periodic<F, N, M>,
    at: &Point,
) -> Option<(DVector<f64>, DVector<f64>)> {
    let phi = base.stability_matrix(&at.u, at.lambda)?;
    let z = SVector::<f64, N>::from_iterator(at.u.iter().take(N).copied());
    let sys = (base.make)(at.lambda);
    let f = sys.field(sys.initial_mode(&z), &z);
    let f = DVector::from_column_slice(f.as_slice());
    flip_start(&phi, &f, base.section.0, at, DOUBLED_START).map(|s| (s.u, s.tangent))
}

/// The mode of the periodic branches in polar coordinates.
const POLAR: &str = "periodic, polar coordinates";

/// Figs. 10–12: zooms of Fig. 9 (the paper's figures are lost, so the windows are chosen
/// from the data and the paper's text): Fig. 10 frames the periodic branches P2–P6; Fig. 11
/// the junctions of P2–P6 near the wall r = R_c (f lies on the wall), from P2–P3 (ω ≈ 2.36)
/// to beyond f; Fig. 12 the corner of P5, P6 and f, from where P6 reaches the wall to f,
/// each with its own r range about R_c.
pub fn zoom(mut fig: Figure, figure: u32) -> Figure {
    let f = fig
        .bifurcations
        .iter()
        .find(|b| b.discontinuous && fig.on_family(b, "E2") && fig.on_family(b, "E3"))
        .map(|b| (b.omega, b.y));
    let periodic: Vec<f64> = fig
        .branches
        .iter()
        .filter(|b| b.kind == super::SolutionKind::Periodic && b.family != "P1")
        .flat_map(|b| b.points.iter().map(|p| p.omega))
        .collect();
    let (lo, hi) = periodic
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &w| {
            (a.min(w), b.max(w))
        });
    fig.window = match (figure, f) {
        (10, _) if lo.is_finite() => Some([lo - 0.05, hi + 0.05, 0.0, 1.1]),
        (11, Some((w, r))) => Some([w - 0.32, w + 0.07, 0.97 * r, 1.045 * r]),
        (12, Some((w, r))) => Some([w - 0.11, w + 0.012, 0.99 * r, 1.015 * r]),
        _ => None,
    };
    fig.title = format!("{} (zoom)", fig.title);
    fig.figure = figure;
    fig
}
