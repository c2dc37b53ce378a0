//! Cursor and window arithmetic: moving along and across branches, finding the point of a
//! bifurcation, zooming and panning. Pure functions of a figure, so the keys are testable
//! without a terminal.

use crate::diagram::{Bifurcation, Figure, PointData};

/// The index of the point nearest in ω.
pub fn nearest_in_omega(points: &[PointData], omega: f64) -> Option<usize> {
    nearest(points.iter().map(|p| p.omega), omega)
}

/// The index of the value nearest to `omega` (points of a branch, steps of a sweep).
pub fn nearest(omegas: impl Iterator<Item = f64>, omega: f64) -> Option<usize> {
    omegas
        .enumerate()
        .min_by(|a, b| (a.1 - omega).abs().total_cmp(&(b.1 - omega).abs()))
        .map(|(i, _)| i)
}

/// The drawn value of a point (projected figures carry it in `r`).
pub fn y_of(fig: &Figure, p: &PointData) -> f64 {
    fig.y_axis.of(p)
}

/// The bounds [ω0, ω1, y0, y1] of the whole figure: its own window if it has one, else
/// the data padded by 5 %.
pub fn full_window(fig: &Figure) -> [f64; 4] {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in fig.branches.iter().flat_map(|b| b.points.iter()) {
        let y = y_of(fig, p);
        if p.omega.is_finite() && y.is_finite() {
            x0 = x0.min(p.omega);
            x1 = x1.max(p.omega);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    if !x0.is_finite() {
        return [0.0, 1.0, 0.0, 1.0];
    }
    let pad = |a: f64, b: f64| ((b - a) * 0.05).max(1e-6);
    let (px, py) = (pad(x0, x1), pad(y0, y1));
    // ω ≥ 0 in every figure: no negative rotary speeds in the padding.
    let left = if x0 >= 0.0 {
        (x0 - px).max(0.0)
    } else {
        x0 - px
    };
    let data = [left, x1 + px, y0 - py, y1 + py];
    match fig.window {
        Some(w) => {
            let mut out = data;
            for i in 0..4 {
                if w[i].is_finite() {
                    out[i] = w[i];
                }
            }
            out
        }
        None => data,
    }
}

/// Zoom a window by `factor` (< 1 in, > 1 out) about a centre.
pub fn zoom(w: [f64; 4], factor: f64, centre: (f64, f64)) -> [f64; 4] {
    let (cx, cy) = centre;
    [
        cx - (cx - w[0]) * factor,
        cx + (w[1] - cx) * factor,
        cy - (cy - w[2]) * factor,
        cy + (w[3] - cy) * factor,
    ]
}

/// Pan a window by fractions of its width and height.
pub fn pan(w: [f64; 4], dx: f64, dy: f64) -> [f64; 4] {
    let (sx, sy) = ((w[1] - w[0]) * dx, (w[3] - w[2]) * dy);
    [w[0] + sx, w[1] + sx, w[2] + sy, w[3] + sy]
}

/// The bifurcations in order of ω (indices into `fig.bifurcations`), those without a
/// drawable position last.
pub fn bifurcation_order(fig: &Figure) -> Vec<usize> {
    let mut v: Vec<usize> = (0..fig.bifurcations.len()).collect();
    v.sort_by(|&a, &b| {
        fig.bifurcations[a]
            .omega
            .total_cmp(&fig.bifurcations[b].omega)
    });
    v
}

/// The (branch, point) a bifurcation is drawn at: the point nearest to it (in the
/// figure's scale) on one of the branches it names, else on any branch.
pub fn point_of(fig: &Figure, bif: &Bifurcation) -> Option<(usize, usize)> {
    let w = full_window(fig);
    let (sx, sy) = ((w[1] - w[0]).max(1e-12), (w[3] - w[2]).max(1e-12));
    let named: Vec<usize> = (0..fig.branches.len())
        .filter(|&i| bif.branch.split(" → ").any(|l| l == fig.branches[i].label))
        .collect();
    let candidates: Vec<usize> = if named.is_empty() {
        (0..fig.branches.len()).collect()
    } else {
        named
    };
    let y = if bif.y.is_finite() { bif.y } else { f64::NAN };
    candidates
        .into_iter()
        .flat_map(|b| (0..fig.branches[b].points.len()).map(move |i| (b, i)))
        .map(|(b, i)| {
            let p = &fig.branches[b].points[i];
            let dx = (p.omega - bif.omega) / sx;
            let dy = if y.is_nan() {
                0.0
            } else {
                (y_of(fig, p) - y) / sy
            };
            let d = dx * dx + dy * dy;
            ((b, i), if d.is_nan() { f64::INFINITY } else { d })
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(bp, _)| bp)
}
