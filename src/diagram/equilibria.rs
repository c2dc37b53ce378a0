//! The equilibrium diagrams (Figs. 6 and 8) share one recipe.
//!
//! The trivial branch (r = 0) is followed in stationary coordinates, where it is regular;
//! at c a complex pair crosses the imaginary axis (in stationary coordinates the forward
//! whirl is a circular periodic motion, so c is a Hopf point there, and a pitchfork in
//! r ↦ −r in polar coordinates). From c the forward-whirl branch starts in polar
//! coordinates at r = ε with the crossing frequency as whirl speed, and is followed through
//! its boundary points: f, where it reaches the wall (r = R_c, slipping contact begins),
//! and d, where the slip velocity reaches zero and pure rolling begins.

use super::jump::jump_path;
use super::piecewise::{Piece, follow};
use super::{
    Bifurcation, BifurcationType, BranchData, Figure, NamedValues, critical_frequency,
    equilibrium_point, pairs, split_by_stability, with_detections,
};
use crate::continuation::equilibrium::Equilibrium;
use crate::continuation::hopf::first_lyapunov;
use crate::continuation::spectrum::eigenvalues;
use crate::continuation::{Change, Detection, Location, Settings, SpectrumKind, continue_branch};
use crate::dynamics::{Filippov, Mode};
use crate::model::Form;
use nalgebra::{DVector, SVector};

/// Settings of an equilibrium diagram.
#[derive(Clone, Copy, Debug)]
pub struct EquilibriumSettings {
    /// ω window [rad/s].
    pub omega_max: f64,
    /// Radius at which the whirl branch is started from c.
    pub start_radius: f64,
    pub continuation: Settings,
}

impl Default for EquilibriumSettings {
    fn default() -> Self {
        EquilibriumSettings {
            omega_max: 6.0,
            start_radius: 1e-3,
            continuation: Settings {
                ds: 0.02,
                ds_max: 0.05,
                lambda_min: 0.0,
                lambda_max: 6.0,
                ..Settings::default()
            },
        }
    }
}

/// Why a figure could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum DiagramError {
    #[error("figure {figure}: {message}")]
    Failed { figure: u32, message: String },
    #[error("cancelled")]
    Cancelled,
}

/// What distinguishes Fig. 6 from Fig. 8.
pub struct Recipe {
    pub figure: u32,
    pub title: &'static str,
    /// Branch label prefix: `e` (Whirl Model) or `E` (full model).
    pub prefix: &'static str,
}

/// Compute an equilibrium diagram: the trivial branch of `trivial` in `trivial_mode`, and the
/// whirl branch of `polar` in `polar_mode` started at c from `polar_start(u_c, Ω_c)`.
#[allow(clippy::too_many_arguments)]
pub fn equilibria<FS, FP, MS, MP, const NS: usize, const NP: usize>(
    recipe: &Recipe,
    trivial: MS,
    trivial_mode: Mode,
    polar: MP,
    polar_mode: Mode,
    polar_start: impl Fn(&DVector<f64>, f64, f64) -> SVector<f64, NP>,
    s: &EquilibriumSettings,
    watch: &super::Watch,
) -> Result<Figure, DiagramError>
where
    FS: Form<NS>,
    FP: Form<NP>,
    MS: Fn(f64) -> Filippov<FS, NS> + Copy,
    MP: Fn(f64) -> Filippov<FP, NP> + Copy,
{
    let fail = |message: String| DiagramError::Failed {
        figure: recipe.figure,
        message,
    };
    let mut cont = s.continuation;
    cont.lambda_max = s.omega_max;
    let p = recipe.prefix;

    let e1 = Equilibrium::new(trivial, trivial_mode, &SVector::zeros(), 0.1);
    let mut t0 = DVector::zeros(NS + 1);
    t0[NS] = 1.0;
    let b1 = continue_branch(
        &e1,
        &DVector::zeros(NS),
        0.05,
        &t0,
        &cont,
        &mut watch.observer(),
    );
    let c = lateral_hopf(&e1, &b1.detections)
        .ok_or_else(|| {
        fail(format!(
            "no bifurcation c on {p}1: no lateral eigenvalue of the trivial branch crosses the imaginary axis for omega up to {} (with D = 0 the crossing is a degenerate double zero, not detected)",
            s.omega_max
        ))
    })?;
    let omega_c = c.point.lambda;
    // The pair on the imaginary axis at c: its frequency is the whirl speed at r → 0.
    let whirl_speed = critical_frequency(&c.point.spectrum);
    let trivial_points = with_detections(&b1)
        .iter()
        .map(|q| equilibrium_point(q, &FS::NAMES, 0.0, q.lambda))
        .collect();
    let mut branches = split_by_stability(
        &format!("{p}1"),
        &trivial_mode.describe(),
        &b1,
        trivial_points,
    );
    let mut bifurcations = vec![Bifurcation {
        label: "c".into(),
        kind: BifurcationType::Pitchfork,
        discontinuous: false,
        omega: omega_c,
        y: 0.0,
        branch: format!("{p}1"),
        converged: c.location == Location::Converged,
        before: None,
        after: None,
        jump_path: None,
        events_before: None,
        events_after: None,
        details: NamedValues(vec![("whirl_speed".into(), whirl_speed)]),
    }];
    for d in b1.detections.iter().filter(|d| !std::ptr::eq(*d, c)) {
        push_smooth(&mut bifurcations, d, &format!("{p}1"), 0.0);
    }

    let z0 = polar_start(&c.point.u, whirl_speed, s.start_radius);
    let mut t0 = DVector::zeros(NP + 1);
    t0[0] = 1.0;
    let pieces = follow(polar, polar_mode, z0, omega_c, t0, &cont, 4, watch);
    let labels: Vec<String> = (2..=6).map(|k| format!("{p}{k}")).collect();
    let junction_labels = ["f", "d", "g", "h"];
    let lyapunov = |mode: Mode, pt: &crate::continuation::Point, frequency: f64| {
        let problem = Equilibrium::new(
            polar,
            mode,
            &SVector::<f64, NP>::from_iterator(pt.u.iter().copied()),
            pt.lambda,
        );
        let jac = |x: &DVector<f64>| {
            let z = SVector::<f64, NP>::from_iterator(x.iter().copied());
            nalgebra::DMatrix::from_column_slice(
                NP,
                NP,
                problem.field_jacobian(&z, pt.lambda).as_slice(),
            )
        };
        first_lyapunov(&jac, &pt.u, frequency)
    };
    for (k, piece) in pieces.iter().enumerate() {
        add_piece(
            &mut branches,
            &mut bifurcations,
            piece,
            &FP::NAMES,
            &lyapunov,
            &labels[k],
            junction_labels.get(k).copied(),
            &labels[k + 1],
        )
        .map_err(fail)?;
    }
    watch.computed(&branches);
    Ok(Figure {
        figure: recipe.figure,
        title: recipe.title.into(),
        x_label: "rotary speed ω [rad/s]".into(),
        y_label: "radial displacement r [m]".into(),
        y_axis: super::y_axis(recipe.figure),
        window: None,
        branches,
        bifurcations,
    })
}

/// The detection of the trivial branch where the whirl branch bifurcates: the critical
/// value lives in the lateral coordinates (at r = 0 the lateral block x, y, ẋ, ẏ — the
/// first four components of every stationary form — decouples from torsion). Usually a
/// complex pair (a Hopf point in stationary coordinates, whirl speed Ω_e > 0); without
/// fluid damping (D = 0, whirl speed 0) a real eigenvalue through 0 (a pitchfork).
fn lateral_hopf<'a, F: Form<N>, M: Fn(f64) -> Filippov<F, N> + Copy, const N: usize>(
    problem: &Equilibrium<F, N, M>,
    ds: &'a [Detection],
) -> Option<&'a Detection> {
    let candidates = [Change::Hopf, Change::BranchPoint, Change::RealCrossing];
    ds.iter()
        .filter(|d| candidates.contains(&d.change))
        .find(|d| {
            let z = SVector::<f64, N>::from_iterator(d.point.u.iter().copied());
            let j = problem.field_jacobian(&z, d.point.lambda);
            let block = nalgebra::DMatrix::from_fn(4, 4, |r, c| j[(r, c)]);
            eigenvalues(&block).is_ok_and(|ev| ev.iter().any(|l| l.re.abs() < 1e-6))
        })
}

fn push_smooth(bifurcations: &mut Vec<Bifurcation>, d: &Detection, branch: &str, y: f64) {
    let kind = match d.change {
        Change::Fold => BifurcationType::Fold,
        Change::Hopf => BifurcationType::Hopf,
        Change::BranchPoint => BifurcationType::Pitchfork,
        Change::NeimarkSacker => BifurcationType::NeimarkSacker,
        Change::PeriodDoubling => BifurcationType::Flip,
        Change::RealCrossing | Change::Boundary(_) | Change::Signature => return,
    };
    let n = bifurcations.iter().filter(|b| b.kind == kind).count() + 1;
    let frequency = critical_frequency(&d.point.spectrum);
    let details = match kind {
        BifurcationType::Hopf => NamedValues(vec![("frequency".into(), frequency)]),
        _ => NamedValues::default(),
    };
    let short = match kind {
        BifurcationType::Hopf => "H",
        BifurcationType::Fold => "F",
        BifurcationType::NeimarkSacker => "NS",
        BifurcationType::Flip => "PD",
        _ => "BP",
    };
    bifurcations.push(Bifurcation {
        label: format!("{short}{n}"),
        kind,
        discontinuous: false,
        omega: d.point.lambda,
        y,
        branch: branch.into(),
        converged: d.location == Location::Converged,
        before: None,
        after: None,
        jump_path: None,
        events_before: None,
        events_after: None,
        details,
    });
}

#[allow(clippy::too_many_arguments)]
fn add_piece<const N: usize>(
    branches: &mut Vec<BranchData>,
    bifurcations: &mut Vec<Bifurcation>,
    piece: &Piece<N>,
    names: &[&str],
    lyapunov: &dyn Fn(Mode, &crate::continuation::Point, f64) -> Option<f64>,
    label: &str,
    junction_label: Option<&str>,
    next_label: &str,
) -> Result<(), String> {
    let points = with_detections(&piece.branch)
        .iter()
        .map(|q| equilibrium_point(q, names, q.u[0], q.lambda))
        .collect();
    branches.extend(split_by_stability(
        label,
        &piece.mode.describe(),
        &piece.branch,
        points,
    ));
    for d in &piece.branch.detections {
        push_smooth(bifurcations, d, label, d.point.u[0]);
        if d.change == Change::Hopf
            && let Some(last) = bifurcations.last_mut()
        {
            let frequency = last.details.0.first().map(|(_, f)| *f).unwrap_or(0.0);
            if let Some(l1) = lyapunov(piece.mode, &d.point, frequency) {
                last.details
                    .0
                    .push(("first_lyapunov_coefficient".into(), l1));
            }
        }
    }
    if let (Some(j), Some(jl)) = (&piece.junction, junction_label) {
        let path = jump_path(&j.j_minus, &j.j_plus, SpectrumKind::Eigenvalues, 100)
            .map_err(|e| e.to_string())?;
        bifurcations.push(Bifurcation {
            label: jl.into(),
            kind: path.classify(),
            discontinuous: true,
            omega: j.omega,
            y: j.z[0],
            branch: format!("{label} → {next_label}"),
            converged: true,
            before: Some(pairs(&j.before.values)),
            after: Some(pairs(&j.after.values)),
            jump_path: Some(path),
            events_before: None,
            events_after: None,
            details: NamedValues(vec![
                ("domega_ds_before".into(), j.omega_rate_before),
                ("domega_ds_after".into(), j.omega_rate_after),
                // Slope of the radius (the first polar component) on each side.
                (
                    "dr_domega_before".into(),
                    j.tangent_before[0] / j.tangent_before[N],
                ),
                (
                    "dr_domega_after".into(),
                    j.tangent_after[0] / j.tangent_after[N],
                ),
            ]),
        });
    }
    Ok(())
}
