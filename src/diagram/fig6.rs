//! Fig. 6 of the paper: the Whirl Model's equilibrium branches in (ω, r).
//!
//! Recipe: the trivial branch e1 (r = 0) is followed in stationary coordinates, where it is
//! regular; at c a complex pair crosses the imaginary axis (in stationary coordinates the
//! forward whirl is a circular periodic motion, so c is a Hopf point there, and a pitchfork
//! in r ↦ −r in polar coordinates). From c the forward-whirl branch e2 starts in polar
//! coordinates at r = ε with the crossing frequency as whirl speed; it is followed through
//! its boundary points: f, where it reaches the wall (r = R_c, slipping contact e3 begins),
//! and d, where e3's slip velocity reaches zero and pure rolling (e4) begins.

use super::jump::jump_path;
use super::piecewise::{Piece, follow};
use super::{Bifurcation, BifurcationType, BranchData, Figure, equilibrium_point, pairs, split_by_stability, with_detections};
use crate::continuation::equilibrium::Equilibrium;
use crate::continuation::{Change, Quiet, Settings, continue_branch};
use crate::dynamics::{Filippov, Mode, Wall};
use crate::model::{Form, Params, WhirlPolar, WhirlStationary};
use nalgebra::{DVector, SVector};

/// Settings of the Fig. 6 recipe.
#[derive(Clone, Copy, Debug)]
pub struct Fig6Settings {
    /// ω window [rad/s].
    pub omega_max: f64,
    /// Radius at which e2 is started from c.
    pub start_radius: f64,
    pub continuation: Settings,
}

impl Default for Fig6Settings {
    fn default() -> Self {
        Fig6Settings {
            omega_max: 6.0,
            start_radius: 1e-3,
            continuation: Settings { ds: 0.02, ds_max: 0.05, lambda_min: 0.0, lambda_max: 6.0, ..Settings::default() },
        }
    }
}

/// Why a figure could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum DiagramError {
    #[error("figure {figure}: {message}")]
    Failed { figure: u32, message: String },
}

/// Compute Fig. 6.
pub fn figure6(params: &Params, s: &Fig6Settings) -> Result<Figure, DiagramError> {
    let fail = |message: String| DiagramError::Failed { figure: 6, message };
    let p = *params;
    let mut cont = s.continuation;
    cont.lambda_max = s.omega_max;
    let free = Mode { bit: None, wall: Some(Wall::Free) };

    // e1: the trivial branch in stationary coordinates.
    let stationary = move |omega: f64| Filippov::exact(WhirlStationary { params: p, omega });
    let e1 = Equilibrium::new(stationary, free, &SVector::zeros(), 0.1);
    let mut t0 = DVector::zeros(5);
    t0[4] = 1.0;
    let b1 = continue_branch(&e1, &DVector::zeros(4), 0.05, &t0, &cont, &mut Quiet);
    let c = b1.detections.iter().find(|d| d.change == Change::Hopf).ok_or_else(|| fail("no bifurcation c on e1".into()))?;
    let omega_c = c.point.lambda;
    // The pair on the imaginary axis at c: its frequency is the whirl speed of e2 at r → 0.
    let whirl_speed = c
        .point
        .spectrum
        .values
        .iter()
        .min_by(|a, b| a.re.abs().total_cmp(&b.re.abs()))
        .map(|l| l.im.abs())
        .unwrap_or(0.0);
    let e1_points = with_detections(&b1).iter().map(|q| equilibrium_point(q, &WhirlStationary::NAMES, 0.0, q.lambda)).collect();
    let mut branches = split_by_stability("e1", &free.describe(), &b1, e1_points);
    let mut bifurcations = vec![Bifurcation {
        label: "c".into(),
        kind: BifurcationType::Pitchfork,
        discontinuous: false,
        omega: omega_c,
        y: 0.0,
        branch: "e1".into(),
        converged: c.location == crate::continuation::Location::Converged,
        before: None,
        after: None,
        jump_path: None,
        details: vec![("whirl_speed".into(), whirl_speed)],
    }];

    // e2 → e3 → e4 in polar coordinates, from r = ε at c.
    let polar = move |omega: f64| Filippov::exact(WhirlPolar { params: p, omega });
    let z0 = SVector::from([s.start_radius, 0.0, whirl_speed]);
    let mut t0 = DVector::zeros(4);
    t0[0] = 1.0;
    let pieces = follow(polar, free, z0, omega_c, t0, &cont, 4);
    let labels = ["e2", "e3", "e4", "e5"];
    let junction_labels = ["f", "d", "g"];
    for (k, piece) in pieces.iter().enumerate() {
        add_piece(&mut branches, &mut bifurcations, piece, labels[k], junction_labels.get(k).copied(), &labels)
            .map_err(fail)?;
    }
    Ok(Figure {
        figure: 6,
        title: "Whirl Model, equilibrium branches".into(),
        x_label: "rotary speed ω [rad/s]".into(),
        y_label: "radial displacement r [m]".into(),
        branches,
        bifurcations,
    })
}

fn add_piece(
    branches: &mut Vec<BranchData>,
    bifurcations: &mut Vec<Bifurcation>,
    piece: &Piece<3>,
    label: &str,
    junction_label: Option<&str>,
    labels: &[&str],
) -> Result<(), String> {
    let points = with_detections(&piece.branch).iter().map(|q| equilibrium_point(q, &WhirlPolar::NAMES, q.u[0], q.lambda)).collect();
    branches.extend(split_by_stability(label, &piece.mode.describe(), &piece.branch, points));
    for d in &piece.branch.detections {
        let kind = match d.change {
            Change::Fold => BifurcationType::Fold,
            Change::Hopf => BifurcationType::Hopf,
            Change::BranchPoint => BifurcationType::Pitchfork,
            Change::RealCrossing | Change::Boundary(_) => continue,
        };
        bifurcations.push(Bifurcation {
            label: format!("{label}:{kind:?}").to_lowercase(),
            kind,
            discontinuous: false,
            omega: d.point.lambda,
            y: d.point.u[0],
            branch: label.into(),
            converged: d.location == crate::continuation::Location::Converged,
            before: None,
            after: None,
            jump_path: None,
            details: vec![],
        });
    }
    if let (Some(j), Some(jl)) = (&piece.junction, junction_label) {
        let path = jump_path(&j.j_minus, &j.j_plus, crate::continuation::SpectrumKind::Eigenvalues, 100).map_err(|e| e.to_string())?;
        let kind = path.classify();
        let next = labels.iter().position(|l| *l == label).map(|i| labels[i + 1]).unwrap_or("?");
        bifurcations.push(Bifurcation {
            label: jl.into(),
            kind,
            discontinuous: true,
            omega: j.omega,
            y: j.z[0],
            branch: format!("{label} → {next}"),
            converged: true,
            before: Some(pairs(&j.before.values)),
            after: Some(pairs(&j.after.values)),
            jump_path: Some(path),
            details: vec![
                ("domega_ds_before".into(), j.omega_rate_before),
                ("domega_ds_after".into(), j.omega_rate_after),
            ],
        });
    }
    Ok(())
}
