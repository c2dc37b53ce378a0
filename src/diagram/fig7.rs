//! Fig. 7 of the paper: the Stick-slip Model (8.1). (b) the periodic branch p1 and the
//! unstable equilibrium branch, with min ϕ̇ on the vertical axis (ω on the equilibrium).
//!
//! A view of the diagram engine, seeded with the equilibrium φ = T_f(ω)/k_φ in the
//! forward-slip mode and with the stick-slip cycle found at ω0 by simulation (it attracts),
//! put on the section φ̇ = 0 (w = ω, crossed with w increasing) and continued by shooting
//! both ways in ω. Where its
//! event signature changes (a stick phase appears or disappears) the boundary point is
//! located and its multipliers on both sides and their jump path are recorded (see
//! [`super::periodic_branches`]).

use super::equilibria::DiagramError;
use super::periodic_branches::{PeriodicSettings, SECTION_SPEED, settle_on_section};
use super::segments::{Runs, add_periodic, name_segments};
use super::{Figure, equilibrium_point, split_by_stability};
use crate::continuation::engine::{Diagram, DiagramBranch, Either, Limits, Rules, Seed, explore};
use crate::continuation::equilibrium::Equilibrium;
use crate::continuation::periodic::Periodic;
use crate::continuation::switch::Start;
use crate::continuation::{Branch, Detection, Settings};
use crate::dynamics::{Filippov, Friction, Mode};
use crate::model::{Form, Params, Sign, StickSlip};
use nalgebra::{DVector, SVector};

/// What a branch of Fig. 7 is.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    /// The equilibrium φ = T_f(ω)/k_φ, in forward slip.
    Equilibrium,
    /// The stick-slip cycle on the section φ̇ = [`SECTION_SPEED`].
    StickSlip,
}

/// Fig. 7's rules: no branch is born at a bifurcation of another (the stick-slip cycle is
/// not attached to the equilibrium; it is seeded from simulation), so the engine follows
/// the two seeds; the equilibrium with coarser steps (it is a straight line in ω).
struct Rules7<M> {
    make: M,
    slip: Mode,
    integration: crate::dynamics::Options,
}

impl<M: Fn(f64) -> Filippov<StickSlip, 2> + Copy + Sync> Rules for Rules7<M> {
    type Kind = Kind;
    type Problem = Either<Equilibrium<StickSlip, 2, M>, Periodic<StickSlip, 2, M>>;

    fn problem(&self, kind: &Kind, near: &Start) -> Self::Problem {
        match kind {
            Kind::Equilibrium => Either::A(Equilibrium::new(
                self.make,
                self.slip,
                &SVector::zeros(),
                near.lambda,
            )),
            Kind::StickSlip => Either::B(Periodic::new(
                self.make,
                (1, SECTION_SPEED),
                self.integration,
            )),
        }
    }

    fn switch(&self, _: &Kind, _: &Self::Problem, _: &Branch, _: &Detection) -> Vec<Seed<Kind>> {
        Vec::new()
    }

    fn settings(&self, kind: &Kind, engine: &Settings) -> Settings {
        match kind {
            Kind::Equilibrium => Settings {
                ds: 0.05,
                ds_max: 0.1,
                ..*engine
            },
            Kind::StickSlip => *engine,
        }
    }
}

/// Compute Fig. 7: the engine from two seeds — the equilibrium at ω_min, and the
/// stick-slip cycle found by simulation at ω_start (it attracts), put on the section
/// φ̇ = 0 (w = ω, crossed with w increasing) and followed both ways — and the view.
pub fn figure7(
    params: &Params,
    s: &PeriodicSettings,
    watch: &super::Watch,
) -> Result<Figure, DiagramError> {
    let fail = |message: String| DiagramError::Failed { figure: 7, message };
    let p = *params;
    let rules = Rules7 {
        make: move |omega| Filippov::exact(StickSlip { params: p, omega }),
        slip: Mode {
            bit: Some(Friction::Slipping(Sign::Pos)),
            wall: None,
        },
        integration: s.integration,
    };
    let mut cont = s.continuation;
    (cont.lambda_min, cont.lambda_max) = (s.omega_min, s.omega_max);
    let (z0, period) = settle_on_section(
        &(rules.make)(s.omega_start),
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
    let along_omega = |n: usize| DVector::from_fn(n + 1, |i, _| if i == n { 1.0 } else { 0.0 });
    let seed = |kind, u: DVector<f64>, lambda, both_ways| Seed {
        kind,
        start: Start {
            tangent: along_omega(u.len()),
            u,
            lambda,
        },
        both_ways,
        notes: vec![],
    };
    let seeds = vec![
        (
            "equilibrium at omega_min".into(),
            seed(Kind::Equilibrium, DVector::zeros(2), s.omega_min, false),
        ),
        (
            "simulated stick-slip cycle".into(),
            seed(
                Kind::StickSlip,
                DVector::from_iterator(3, z0.iter().copied().chain([period])),
                s.omega_start,
                true,
            ),
        ),
    ];
    // The equilibrium is drawn while the cycle is computed.
    let mut stream = |b: &DiagramBranch<Kind>| {
        if b.kind == Kind::Equilibrium {
            watch.computed(&equilibrium_branches(&rules, &b.halves[0]));
        }
        Vec::new()
    };
    let limits = Limits::default();
    let diagram = explore(
        &rules,
        seeds,
        &cont,
        &limits,
        &watch.observer(),
        &mut stream,
    );
    view(&rules, &diagram, watch).map_err(fail)
}

/// The equilibrium branch, split by stability, with ω on the vertical axis.
fn equilibrium_branches<M: Fn(f64) -> Filippov<StickSlip, 2> + Copy + Sync>(
    rules: &Rules7<M>,
    eq: &Branch,
) -> Vec<super::BranchData> {
    let points = eq
        .points
        .iter()
        .map(|q| equilibrium_point(q, &StickSlip::NAMES, 0.0, q.lambda))
        .collect();
    split_by_stability("equilibrium", &rules.slip.describe(), eq, points)
}

/// Fig. 7 (b) from the engine's diagram: the equilibrium, split by stability, and the
/// stick-slip cycle's segments p1…, with min ϕ̇ on the vertical axis (ω on the
/// equilibrium).
fn view<M: Fn(f64) -> Filippov<StickSlip, 2> + Copy + Sync>(
    rules: &Rules7<M>,
    diagram: &Diagram<Kind>,
    watch: &super::Watch,
) -> Result<Figure, String> {
    let of = |kind| {
        diagram
            .branches
            .iter()
            .find(|b| b.kind == kind)
            .ok_or_else(|| format!("no {kind:?} branch: {:?}", diagram.unfollowed))
    };
    let branches = equilibrium_branches(rules, &of(Kind::Equilibrium)?.halves[0]);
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
    let cycle = of(Kind::StickSlip)?;
    let [up, down] = &cycle.halves[..] else {
        return Err("the stick-slip cycle was not followed both ways".into());
    };
    let problem = Periodic::new(rules.make, (1, SECTION_SPEED), rules.integration);
    let w_min = super::periodic_branches::measured(&problem, |m| m.w_min);
    let runs = Runs::BothWays { down, up };
    add_periodic(
        &problem,
        runs,
        |_| "p1".to_string(),
        "periodic: stick-slip cycle",
        w_min,
        &mut fig,
        watch,
    );
    name_segments(&mut fig);
    Ok(fig)
}
