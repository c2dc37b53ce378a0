//! Fig. 7 of the paper: the Stick-slip Model (8.1). (b) the periodic branch p1 and the
//! unstable equilibrium branch, with min ϕ̇ on the vertical axis (ω on the equilibrium).
//!
//! Recipe: the equilibrium φ = T_f(ω)/k_φ is continued in the forward-slip mode. The
//! stick-slip cycle is found at ω0 by simulation (it attracts), put on the section φ̇ = 0
//! (w = ω, crossed with w increasing), and continued by shooting both ways in ω. Where its
//! event signature changes (a stick phase appears or disappears) the boundary point is
//! located and its multipliers on both sides and their jump path are recorded (see
//! [`super::periodic_branches`]).

use super::equilibria::DiagramError;
use super::periodic_branches::{
    PeriodicSettings, SECTION_SPEED, both_ways_branch, settle_on_section,
};
use super::segments::name_segments;
use super::{Figure, equilibrium_point, split_by_stability};
use crate::continuation::equilibrium::Equilibrium;
use crate::continuation::periodic::Periodic;
use crate::continuation::{Point, Settings, continue_branch};
use crate::dynamics::{Filippov, Friction, Mode};
use crate::model::{Form, Params, Sign, StickSlip};
use nalgebra::{DVector, SVector};
/// Compute Fig. 7.
pub fn figure7(
    params: &Params,
    s: &PeriodicSettings,
    watch: &super::Watch,
) -> Result<Figure, DiagramError> {
    let fail = |message: String| DiagramError::Failed { figure: 7, message };
    let p = *params;
    let make = move |omega| Filippov::exact(StickSlip { params: p, omega });
    let slip = Mode {
        bit: Some(Friction::Slipping(Sign::Pos)),
        wall: None,
    };
    let mut cont = s.continuation;
    (cont.lambda_min, cont.lambda_max) = (s.omega_min, s.omega_max);

    let eq = Equilibrium::new(make, slip, &SVector::zeros(), s.omega_min);
    let mut t = DVector::zeros(3);
    t[2] = 1.0;
    let eq_settings = Settings {
        ds: 0.05,
        ds_max: 0.1,
        ..cont
    };
    let b_eq = continue_branch(
        &eq,
        &DVector::zeros(2),
        s.omega_min,
        &t,
        &eq_settings,
        &mut watch.observer(),
    );
    let eq_points = b_eq
        .points
        .iter()
        .map(|q| equilibrium_point(q, &StickSlip::NAMES, 0.0, q.lambda))
        .collect();
    let branches = split_by_stability("equilibrium", &slip.describe(), &b_eq, eq_points);
    watch.computed(&branches);

    let sys = make(s.omega_start);
    let (z0, period) = settle_on_section(
        &sys,
        SVector::from([0.0, 0.5]),
        300.0,
        (1, SECTION_SPEED),
        &s.integration,
    )
    .ok_or_else(|| {
        fail(format!(
            "no stick-slip cycle found by simulation at omega = {}",
            s.omega_start
        ))
    })?;
    let problem = Periodic::new(make, (1, SECTION_SPEED), s.integration);
    let u0 = DVector::from_iterator(3, z0.iter().copied().chain([period]));
    let mut fig = Figure {
        figure: 7,
        title: "Stick-slip Model, periodic branch p1 and equilibrium branch".into(),
        x_label: "rotary speed ω [rad/s]".into(),
        y_label: "min dϕ/dt [rad/s]".into(),
        y_axis: super::y_axis(7),
        window: None,
        branches,
        bifurcations: Vec::new(),
    };
    let w_min = |q: &Point| {
        problem
            .measures(&q.u, q.lambda)
            .map(|m| m.w_min)
            .unwrap_or(f64::NAN)
    };
    both_ways_branch(
        &problem,
        &u0,
        s.omega_start,
        &cont,
        "p1",
        "periodic: stick-slip cycle",
        w_min,
        &mut fig,
        watch,
    );
    name_segments(&mut fig);
    Ok(fig)
}
