//! Cursor and view actions: along and across branches, to bifurcations, zoom and pan,
//! and keeping the cursor in view.

use super::super::app::{App, Cursor};
use super::super::navigate;

/// Keep the cursor in view: a window (a zoom, or the paper's window of Figs. 10–12) that
/// the cursor has left is moved, at the same size, to centre it.
pub(super) fn follow(app: &mut App) {
    let Some((x, y)) = cursor_xy(app) else {
        return;
    };
    // The whole figure holds every point; only a zoom or a paper's window (Figs. 10–12)
    // can lose the cursor.
    let paper_window = !app.on_sweep() && app.shown.as_ref().is_some_and(|f| f.window.is_some());
    if app.zoom.is_none() && !paper_window {
        return;
    }
    let w = window(app);
    if !(x.is_finite() && y.is_finite()) || (x >= w[0] && x <= w[1] && y >= w[2] && y <= w[3]) {
        return;
    }
    let (hx, hy) = (0.5 * (w[1] - w[0]), 0.5 * (w[3] - w[2]));
    app.zoom = Some([x - hx, x + hx, y - hy, y + hy]);
}

/// Where the cursor is drawn: the point of the diagram, or the sweep step (ω, mean r).
pub fn cursor_xy(app: &App) -> Option<(f64, f64)> {
    if app.on_sweep() {
        let s = crate::tui::sweep::step_at(app.session.sweep.as_ref()?, app.sweep_cursor?)?;
        return Some((s.omega, s.measures.r_mean));
    }
    let (fig, c) = (app.shown.as_ref()?, app.cursor?);
    let p = fig.branches.get(c.branch)?.points.get(c.point)?;
    Some((p.omega, navigate::y_of(fig, p)))
}

pub(super) fn step(app: &mut App, by: isize) {
    let (Some(fig), Some(c)) = (app.shown.as_ref(), app.cursor.as_mut()) else {
        return;
    };
    let n = fig.branches[c.branch].points.len();
    if n == 0 {
        return;
    }
    c.point = (c.point as isize + by).clamp(0, n as isize - 1) as usize;
    c.bifurcation = None;
}

pub(super) fn change_branch(app: &mut App, by: isize) {
    let (Some(fig), Some(c)) = (app.shown.as_ref(), app.cursor) else {
        return;
    };
    let nb = fig.branches.len() as isize;
    let omega = fig.branches[c.branch].points[c.point].omega;
    let mut b = c.branch as isize;
    for _ in 0..nb {
        b = (b + by).rem_euclid(nb);
        if !fig.branches[b as usize].points.is_empty() {
            break;
        }
    }
    let b = b as usize;
    let Some(point) = navigate::nearest_in_omega(&fig.branches[b].points, omega) else {
        return;
    };
    app.cursor = Some(Cursor {
        branch: b,
        point,
        bifurcation: None,
    });
    let label = fig.branches[b].label.clone();
    app.info(format!("branch {label}"));
}

pub(super) fn jump_bifurcation(app: &mut App, forward: bool) {
    let Some(fig) = app.shown.as_ref() else {
        return;
    };
    let order = navigate::bifurcation_order(fig);
    if order.is_empty() {
        app.error("this figure has no bifurcation points");
        return;
    }
    let pos = app
        .cursor
        .and_then(|c| c.bifurcation)
        .and_then(|b| order.iter().position(|&i| i == b));
    let next = match (pos, forward) {
        (Some(p), true) => (p + 1) % order.len(),
        (Some(p), false) => (p + order.len() - 1) % order.len(),
        (None, _) => {
            let omega = app
                .cursor
                .map(|c| fig.branches[c.branch].points[c.point].omega)
                .unwrap_or(f64::NEG_INFINITY);
            let bif = |i: usize| fig.bifurcations[order[i]].omega;
            if forward {
                (0..order.len()).find(|&i| bif(i) > omega).unwrap_or(0)
            } else {
                (0..order.len())
                    .rev()
                    .find(|&i| bif(i) < omega)
                    .unwrap_or(order.len() - 1)
            }
        }
    };
    let bi = order[next];
    let bif = &fig.bifurcations[bi];
    let Some((branch, point)) = navigate::point_of(fig, bif) else {
        return;
    };
    let msg = format!(
        "bifurcation {} ({}) at ω = {:.5}",
        bif.label,
        crate::tui::view::kind_name(bif.kind),
        bif.omega
    );
    app.cursor = Some(Cursor {
        branch,
        point,
        bifurcation: Some(bi),
    });
    app.info(msg);
}

/// The window shown now.
pub fn window(app: &App) -> [f64; 4] {
    match (app.zoom, app.drawn()) {
        (Some(z), _) => z,
        (None, _) if app.on_sweep() => match &app.session.sweep {
            Some(sw) => crate::tui::sweep::full_window(sw, app.session.figures.get(&9)),
            None => [0.0, 1.0, 0.0, 1.0],
        },
        (None, Some(f)) => navigate::full_window(f),
        (None, None) => [0.0, 1.0, 0.0, 1.0],
    }
}

pub(super) fn zoom(app: &mut App, factor: f64) {
    let w = window(app);
    let middle = (0.5 * (w[0] + w[1]), 0.5 * (w[2] + w[3]));
    let centre = match cursor_xy(app) {
        Some((x, y)) if x >= w[0] && x <= w[1] && y >= w[2] && y <= w[3] && y.is_finite() => (x, y),
        _ => middle,
    };
    let z = navigate::zoom(w, factor, centre);
    if z[1] - z[0] < 1e-9 || z[3] - z[2] < 1e-12 {
        app.error("cannot zoom in further");
        return;
    }
    app.zoom = Some(z);
}

pub(super) fn pan(app: &mut App, dx: f64, dy: f64) {
    app.zoom = Some(navigate::pan(window(app), dx, dy));
}
