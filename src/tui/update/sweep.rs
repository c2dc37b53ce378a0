//! The keys on the sweep figure: along a series (`←`/`→`), between the series up and down
//! (`[`/`]`, to the step nearest in ω), to the next/previous jump (`n`/`N`), and what a
//! finished sweep does to the session.

use super::super::app::{App, Level};
use super::super::sweep::{self as sw, SweepCursor, direction_name};
use crate::sweep::Sweep;

/// Move along the series by `by` steps (clamped to its ends).
pub(super) fn step(app: &mut App, by: isize) {
    let (Some(sweep), Some(c)) = (app.session.sweep.as_ref(), app.sweep_cursor.as_mut()) else {
        return;
    };
    let n = sweep.direction(c.direction).count();
    if n == 0 {
        return;
    }
    c.index = (c.index as isize + by).clamp(0, n as isize - 1) as usize;
    c.jump = None;
}

/// Switch to the other series, at the step nearest in ω (both keys toggle: there are at
/// most two).
pub(super) fn switch_series(app: &mut App) {
    let (Some(sweep), Some(c)) = (app.session.sweep.as_ref(), app.sweep_cursor) else {
        return;
    };
    let Some(omega) = sw::step_at(sweep, c).map(|s| s.omega) else {
        return;
    };
    let Some(&other) = sw::directions(sweep).iter().find(|&&d| d != c.direction) else {
        app.info(format!(
            "the sweep has only its {} series",
            direction_name(c.direction)
        ));
        return;
    };
    if let Some(index) = sw::nearest(sweep, other, omega) {
        app.sweep_cursor = Some(SweepCursor {
            direction: other,
            index,
            jump: None,
        });
        app.info(format!("sweep {}", direction_name(other)));
    }
}

/// Put the cursor on the next (`forward`) or previous jump, in the order of
/// [`sw::jump_order`]; from a step that is not a jump, the first jump after it.
pub(super) fn jump(app: &mut App, forward: bool) {
    let Some(sweep) = app.session.sweep.as_ref() else {
        return;
    };
    let order = sw::jump_order(sweep);
    if order.is_empty() {
        app.error("the sweep has no jumps: one class throughout each direction");
        return;
    }
    let n = order.len();
    let pos = app
        .sweep_cursor
        .and_then(|c| c.jump)
        .and_then(|j| order.iter().position(|&i| i == j));
    let next = match (pos, forward) {
        (Some(p), true) => (p + 1) % n,
        (Some(p), false) => (p + n - 1) % n,
        (None, _) => after_cursor(app, sweep, &order, forward),
    };
    let Some(c) = sw::cursor_on_jump(sweep, order[next]) else {
        app.error("the jump's step is not in the sweep");
        return;
    };
    let j = &sweep.jumps[order[next]];
    let msg = format!(
        "jump {} at ω = {:.4}: {} → {}",
        direction_name(j.direction),
        j.omega,
        j.from_class.name(),
        j.to_class.name()
    );
    app.sweep_cursor = Some(c);
    app.info(msg);
}

/// The position in `order` of the first jump met going on (or back) from the cursor's
/// step along the rig's path (up by rising ω, then down by falling ω).
fn after_cursor(app: &App, sweep: &Sweep, order: &[usize], forward: bool) -> usize {
    let key = |d: crate::sweep::Direction, omega: f64| match d {
        crate::sweep::Direction::Down => (1, -omega),
        _ => (0, omega),
    };
    let here = app
        .sweep_cursor
        .and_then(|c| sw::step_at(sweep, c))
        .map(|s| key(s.direction, s.omega));
    let at = |i: usize| {
        let j = &sweep.jumps[order[i]];
        key(j.direction, j.omega)
    };
    let cmp = |a: (i32, f64), b: (i32, f64)| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1));
    let n = order.len();
    match here {
        None => 0,
        Some(h) if forward => (0..n).find(|&i| cmp(at(i), h).is_gt()).unwrap_or(0),
        Some(h) => (0..n)
            .rev()
            .find(|&i| cmp(at(i), h).is_lt())
            .unwrap_or(n - 1),
    }
}

/// A finished sweep: stored in the session like a computed figure (saved and autosaved
/// with the session; like a figure it does not by itself count as unsaved work), its jumps
/// matched to Fig. 9 when the worker had it.
pub(super) fn swept(app: &mut App, result: Result<Sweep, String>, seconds: f64) {
    let told = app.end_job();
    match result {
        Ok(sweep) => {
            let (steps, jumps) = (sweep.steps.len(), sweep.jumps.len());
            app.last_points.insert(sw::SWEEP_FIGURE, steps);
            app.session.sweep = Some(sweep);
            app.refresh_figure();
            let done = format!("swept: {steps} steps, {jumps} jumps in {seconds:.1} s");
            app.say_after(told, Level::Info, done);
        }
        Err(e) => app.say_after(told, Level::Error, format!("sweep: {e}")),
    }
}

/// Match the stored sweep's jumps to a newly computed Fig. 9 (cheap: a scan of its
/// bifurcations), so a sweep run before Fig. 9 was stored gets its bifurcations.
pub(super) fn rematch(app: &mut App) {
    if let (Some(sweep), Some(f9)) = (app.session.sweep.as_mut(), app.session.figures.get(&9)) {
        sweep.match_to(&[f9], app.session.params.clearance());
    }
}

/// `c`: continue the periodic motion of the sweep step under the cursor, or of the
/// simulation shown (`t` on a point of the full model), as a branch of the stored Fig. 9 in
/// the background.
pub(super) fn continue_here(app: &mut App) -> Vec<super::super::action::Effect> {
    if app.job.is_some() {
        app.error("a computation is running; Esc cancels it");
        return vec![];
    }
    let simulated = app
        .simulation
        .as_ref()
        .filter(|_| app.show_simulation && !app.on_sweep());
    if !app.on_sweep() && simulated.is_none() {
        app.error("c continues a motion: pick a sweep step (5), or simulate a point with t first");
        return vec![];
    }
    if !app.session.figures.contains_key(&9) {
        app.error("c adds a branch to Fig. 9: compute it first (4, then r)");
        return vec![];
    }
    if let Some(sim) = simulated {
        return match sim.end {
            Some((omega, state)) => vec![super::super::action::Effect::Continue { omega, state }],
            None => {
                app.error("c continues motions of the full model: simulate a point of Figs. 8-9");
                vec![]
            }
        };
    }
    let step = match (&app.session.sweep, app.sweep_cursor) {
        (Some(sweep), Some(c)) => sw::step_at(sweep, c),
        _ => None,
    };
    match step {
        Some(s)
            if matches!(
                s.class,
                crate::sweep::MotionClass::QuasiPeriodicOrChaotic
                    | crate::sweep::MotionClass::GrowingOscillation
            ) =>
        {
            app.error("this step's motion is not periodic: nothing to continue");
            vec![]
        }
        Some(s) => vec![super::super::action::Effect::Continue {
            omega: s.omega,
            state: s.end_state,
        }],
        None => {
            app.error("no sweep step under the cursor");
            vec![]
        }
    }
}
