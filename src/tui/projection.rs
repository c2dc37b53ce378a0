//! Projections of a figure: the same branches with another measure on the vertical axis
//! (r / r_max, min ϕ̇, the period T, the twist φ). A projected figure is an ordinary
//! [`Figure`] whose points carry the chosen measure in `r`, so the diagram pane, the cursor
//! and the SVG export all draw it the same way as a figure straight from the library.

use crate::diagram::{Figure, PointData, YAxis};
use crate::session::Projection;

/// The measure of a point in a projection (none: the point has no such measure).
pub fn measure(p: &PointData, fig_axis: YAxis, proj: Projection) -> Option<f64> {
    match proj {
        Projection::Figure => Some(fig_axis.of(p)),
        Projection::Radius => p.r.or(p.r_max),
        Projection::WMin => Some(p.w_min),
        Projection::Period => p.period,
        Projection::Phi => p.state.0.iter().find(|(n, _)| n == "phi").map(|(_, v)| *v),
    }
}

/// Axis label of a projection.
pub fn label(fig: &Figure, proj: Projection) -> String {
    match proj {
        Projection::Figure => fig.y_label.clone(),
        Projection::Radius => "r, r_max [m]".into(),
        Projection::WMin => "min dϕ/dt [rad/s]".into(),
        Projection::Period => "period T [s]".into(),
        Projection::Phi => "twist φ [rad]".into(),
    }
}

/// Short name for the title bar.
pub fn short(proj: Projection) -> &'static str {
    match proj {
        Projection::Figure => "figure's own",
        Projection::Radius => "r / r_max",
        Projection::WMin => "w_min",
        Projection::Period => "period",
        Projection::Phi => "φ",
    }
}

/// The figure in a projection. Branches with no point that has the measure are dropped;
/// points of a kept branch without it get NaN (not drawn). The figure's own projection
/// is the figure unchanged. Bifurcation markers move to the measure of the nearest point
/// of their branch.
pub fn project(fig: &Figure, proj: Projection) -> Figure {
    if proj == Projection::Figure {
        return fig.clone();
    }
    let axis = fig.y_axis;
    let mut out = fig.clone();
    out.y_axis = YAxis::Radius;
    out.y_label = label(fig, proj);
    out.window = match (proj, fig.y_axis) {
        (Projection::Radius, YAxis::Radius) | (Projection::WMin, YAxis::WMin) => fig.window,
        _ => fig.window.map(|[a, b, _, _]| [a, b, f64::NAN, f64::NAN]),
    };
    out.branches
        .retain(|b| b.points.iter().any(|p| measure(p, axis, proj).is_some()));
    for b in &mut out.branches {
        for p in &mut b.points {
            p.r = Some(measure(p, axis, proj).unwrap_or(f64::NAN));
            p.r_max = None;
        }
    }
    for bif in &mut out.bifurcations {
        let nearest = out
            .branches
            .iter()
            .filter(|b| bif.branch.split(" → ").any(|l| l == b.label))
            .flat_map(|b| b.points.iter())
            .filter(|p| p.r.is_some_and(f64::is_finite))
            .min_by(|a, b| {
                (a.omega - bif.omega)
                    .abs()
                    .total_cmp(&(b.omega - bif.omega).abs())
            });
        bif.y = nearest.and_then(|p| p.r).unwrap_or(f64::NAN);
    }
    out
}
