//! `t`: a time simulation from the point under the cursor. The point's state is given by
//! component name; it is mapped onto the coordinate form of the figure's model (Fig. 6 the
//! Whirl Model, 7 the Stick-slip Model, 8–12 the full model; polar or stationary by the
//! names the state uses), integrated exactly through its discontinuities, and sampled on
//! a uniform grid for the phase portrait (φ, ϕ̇) and the time history of w and r.

use crate::diagram::{PointData, SolutionKind};
use crate::dynamics::{Filippov, Options, Policy, Record, Recorder, integrate};
use crate::model::{
    Form, FullPolar, FullStationary, Params, StickSlip, WhirlPolar, WhirlStationary,
};
use crate::plot::SimulationTrace;
use nalgebra::SVector;

/// What the pane draws.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SimTrace {
    /// The time histories, as the SVG of `stickwhirl simulate` draws them.
    pub trace: SimulationTrace,
    /// The phase portrait: (φ, ϕ̇) where the model has torsion, else (r, ṙ) of the whirl.
    pub portrait: Vec<(f64, f64)>,
    pub portrait_axes: (&'static str, &'static str),
    /// For a simulation of the full model: its ω and the end state in stationary
    /// coordinates (x, y, ẋ, ẏ, φ, ϕ̇), from which `c` continues the motion.
    pub end: Option<(f64, [f64; 6])>,
}

/// What a simulation needs from the point, copied out for the worker thread.
#[derive(Clone, Debug)]
pub struct SimRequest {
    pub figure: u32,
    pub params: Params,
    pub point: PointData,
    pub kind: SolutionKind,
    pub branch: String,
}

/// Samples drawn in the pane.
const SAMPLES: f64 = 2000.0;

/// Run the simulation.
pub fn simulate(req: &SimRequest) -> Result<SimTrace, String> {
    let (params, omega) = (req.params, req.point.omega);
    let has = |n: &str| req.point.state.0.iter().any(|(k, _)| k == n);
    match req.figure {
        6 if has("r") => run(WhirlPolar { params, omega }, req, false),
        6 => run(WhirlStationary { params, omega }, req, false),
        7 => run(StickSlip { params, omega }, req, false),
        _ if has("r") => run(FullPolar { params, omega }, req, true),
        _ => run(FullStationary { params, omega }, req, true),
    }
}

/// `full`: the form is the full model's, whose end state `c` can continue.
fn run<F: Form<N>, const N: usize>(
    form: F,
    req: &SimRequest,
    full: bool,
) -> Result<SimTrace, String> {
    let mut z = SVector::<f64, N>::zeros();
    let mut found = 0;
    for (i, name) in F::NAMES.iter().enumerate() {
        if let Some((_, v)) = req.point.state.0.iter().find(|(k, _)| k == name) {
            z[i] = *v;
            found += 1;
        }
    }
    if found == 0 {
        return Err(format!(
            "the point's state ({}) has none of the components {}",
            names(req),
            F::NAMES.join(", ")
        ));
    }
    // An equilibrium is left at rest by the integrator; a small lateral push shows whether
    // it is stable.
    let perturbed = req.kind == SolutionKind::Equilibrium;
    if perturbed {
        z[0] += 1e-3;
    }
    let t_end = match req.point.period {
        Some(t) if t.is_finite() && t > 0.0 => (5.0 * t).clamp(20.0, 400.0),
        _ => 100.0,
    };
    let sys = Filippov {
        form,
        policy: Policy::Exact,
    };
    let mut rec = Recorder::new(Record::Every(t_end / SAMPLES));
    let last = integrate(&sys, 0.0, z, t_end, &Options::default(), &mut rec).map_err(|e| {
        format!(
            "the simulation from {} at ω = {} stopped: {e}",
            req.branch, req.point.omega
        )
    })?;
    let title = format!(
        "{} ω = {:.4}{}, t ≤ {t_end:.0} s",
        req.branch,
        req.point.omega,
        if perturbed { ", pushed 1e-3" } else { "" }
    );
    let trace = SimulationTrace::of(title, &sys.form, &rec.samples);
    let (portrait, portrait_axes) = if F::NAMES.contains(&"phi") {
        (
            trace
                .phi
                .iter()
                .copied()
                .zip(trace.w.iter().copied())
                .collect(),
            ("φ", "ϕ̇"),
        )
    } else {
        (rate(&trace.t, &trace.r), ("r", "ṙ"))
    };
    let end = full.then(|| (req.point.omega, sys.form.to_stationary(&last.z, 0.0)));
    Ok(SimTrace {
        trace,
        portrait,
        portrait_axes,
        end,
    })
}

/// (x, ẋ) by central differences of samples (the forms carry ṙ only in polar coordinates).
fn rate(t: &[f64], x: &[f64]) -> Vec<(f64, f64)> {
    (1..x.len().saturating_sub(1))
        .filter(|&i| t[i + 1] > t[i - 1])
        .map(|i| (x[i], (x[i + 1] - x[i - 1]) / (t[i + 1] - t[i - 1])))
        .collect()
}

fn names(req: &SimRequest) -> String {
    req.point
        .state
        .0
        .iter()
        .map(|(k, _)| k.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}
