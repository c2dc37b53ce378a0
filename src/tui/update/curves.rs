//! The keys of the two-parameter view (key `6`, [`crate::tui::curves`]): ←/→ along the
//! curve, ↑/↓ between curves, n/N to its codimension-2 points, Enter to the one-parameter
//! diagram at the cursor's value of the curve's parameter (the session's parameters changed
//! and the figure recomputed, as the parameter editor does).

use super::super::action::{Action, Effect};
use super::super::app::App;
use super::super::curves::{self as cv, CurveCursor};
use super::editing::change_params;
use super::{missing_figure, other_action};

/// One action in the two-parameter view.
pub(super) fn action(app: &mut App, a: Action) -> Vec<Effect> {
    let cursor = cv::valid(&app.session.curves, app.curve_cursor);
    app.curve_cursor = cursor;
    let curves = &app.session.curves;
    let to = match (a, cursor) {
        (Action::Curves, _) => {
            app.two_param = false;
            app.info("the diagram; 6 shows the two-parameter curves again");
            return vec![];
        }
        (Action::Figure(_), _) => {
            app.two_param = false;
            return other_action(app, a);
        }
        (a, None) if a.moves() || a == Action::DiagramAtCursor => {
            app.error("no curves stored: stickwhirl --session FILE curve … stores one");
            return vec![];
        }
        (Action::Left, Some(c)) => cv::step(curves, c, -1),
        (Action::Right, Some(c)) => cv::step(curves, c, 1),
        (Action::LeftFast, Some(c)) => cv::step(curves, c, -10),
        (Action::RightFast, Some(c)) => cv::step(curves, c, 10),
        (Action::PrevBranch, Some(c)) => cv::switch(curves, c, -1),
        (Action::NextBranch, Some(c)) => cv::switch(curves, c, 1),
        (Action::NextBifurcation | Action::PrevBifurcation, Some(c)) => {
            let forward = a == Action::NextBifurcation;
            match cv::jump_codim2(curves, c, forward) {
                Some(to) => to,
                None => {
                    let way = if forward { "after" } else { "before" };
                    app.error(format!(
                        "no codimension-2 point {way} the cursor on this curve"
                    ));
                    return vec![];
                }
            }
        }
        (Action::DiagramAtCursor, Some(c)) => return diagram_at(app, c),
        (
            Action::ZoomIn
            | Action::ZoomOut
            | Action::PanLeft
            | Action::PanRight
            | Action::PanUp
            | Action::PanDown
            | Action::ResetView
            | Action::ZoomWindow
            | Action::Projection
            | Action::Recompute
            | Action::Export
            | Action::ExportAll
            | Action::Simulate
            | Action::ContinueHere
            | Action::Bookmark,
            _,
        ) => {
            app.error(
                "that key works in the diagrams; here: ←→ point, ↑↓ curve, n/N codim-2, \
                 Enter the diagram at p, 6 back",
            );
            return vec![];
        }
        _ => return other_action(app, a),
    };
    app.curve_cursor = Some(to);
    vec![]
}

/// The one-parameter diagram at the cursor: the figure the curve was followed from, at the
/// parameters the curve was followed at with its parameter set to the cursor's value (the
/// session's own, unless they were edited since).
fn diagram_at(app: &mut App, c: CurveCursor) -> Vec<Effect> {
    let Some((curve, q)) = cv::at(&app.session.curves, c) else {
        return vec![];
    };
    let (figure, param, p, omega) = (curve.figure, curve.param.clone(), q.p, q.omega);
    let label = curve.bifurcation.clone();
    let params = match curve.params_at(p) {
        Ok(params) => params,
        Err(e) => {
            app.error(format!("{param} = {p}: {e}"));
            return vec![];
        }
    };
    // The session's other parameters are those the curve was followed at; a note when
    // they were not (the parameters were edited since the curve was computed).
    let others = match curve.lies_in(&param, &app.session.params) {
        true => "",
        false => "; the other parameters set to those the curve was computed at",
    };
    app.two_param = false;
    app.figure = figure;
    app.zoom = None;
    app.cursor = None;
    app.show_simulation = false;
    app.refresh_figure();
    let omega_max = app.session.continuation.omega_max;
    let mut effects = change_params(app, params, omega_max);
    if effects.is_empty() {
        effects = missing_figure(app);
    }
    app.info(format!(
        "Fig. {figure} at {param} = {} (the curve of {label} has ω = {} there){others}",
        crate::model::shown(p),
        crate::tui::view::num(omega)
    ));
    effects
}
