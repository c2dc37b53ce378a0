//! The sweep figure (key `5`): the stored quasi-static sweep as the notebook navigates it.
//! Pure functions of a [`Sweep`] — which steps a series holds, the step and jump under the
//! cursor, the window — so the keys and the view agree and are testable without a
//! terminal. The cursor is its own type because a sweep has no branches: it has two
//! series (up and down) of steps, and jumps between steps of one series.

use crate::diagram::Figure;
use crate::sweep::{Direction, Jump, StepResult, Sweep};

/// The figure number the notebook gives the sweep (the paper's diagrams are 6–12).
pub const SWEEP_FIGURE: u32 = 5;

/// The step under the cursor: a series (up or down) and an index into its steps, in sweep
/// order; `jump` is set when `n`/`N` put it there.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SweepCursor {
    pub direction: Direction,
    pub index: usize,
    pub jump: Option<usize>,
}

/// The steps of one series, in sweep order.
pub fn series(sweep: &Sweep, d: Direction) -> Vec<&StepResult> {
    sweep.direction(d).collect()
}

/// The series present, up first.
pub fn directions(sweep: &Sweep) -> Vec<Direction> {
    [Direction::Up, Direction::Down]
        .into_iter()
        .filter(|&d| sweep.direction(d).next().is_some())
        .collect()
}

/// The cursor on the first step of the first series (none: the sweep has no steps).
pub fn home(sweep: &Sweep) -> Option<SweepCursor> {
    directions(sweep).first().map(|&direction| SweepCursor {
        direction,
        index: 0,
        jump: None,
    })
}

/// The cursor if it still points at a step of `sweep`, else the home position.
pub fn valid(sweep: &Sweep, c: Option<SweepCursor>) -> Option<SweepCursor> {
    match c {
        Some(c) if c.index < sweep.direction(c.direction).count() => Some(c),
        _ => home(sweep),
    }
}

/// The step under the cursor.
pub fn step_at(sweep: &Sweep, c: SweepCursor) -> Option<&StepResult> {
    sweep.direction(c.direction).nth(c.index)
}

/// The jump that lands on a step (the step is the first in its new class), if any.
pub fn jump_onto<'a>(sweep: &'a Sweep, s: &StepResult) -> Option<(usize, &'a Jump)> {
    sweep
        .jumps
        .iter()
        .enumerate()
        .find(|(_, j)| j.direction == s.direction && j.omega == s.omega)
}

/// The jumps in the order `n` visits them: the sweep up by rising ω, then the sweep down
/// by falling ω — the order the rig meets them in.
pub fn jump_order(sweep: &Sweep) -> Vec<usize> {
    let mut v: Vec<usize> = (0..sweep.jumps.len()).collect();
    let key = |j: &Jump| match j.direction {
        Direction::Down => (1, -j.omega),
        _ => (0, j.omega),
    };
    v.sort_by(|&a, &b| {
        let (ka, kb) = (key(&sweep.jumps[a]), key(&sweep.jumps[b]));
        ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
    });
    v
}

/// The cursor on a jump: its series, at the first step in the new class.
pub fn cursor_on_jump(sweep: &Sweep, i: usize) -> Option<SweepCursor> {
    let j = sweep.jumps.get(i)?;
    let index = sweep
        .direction(j.direction)
        .position(|s| s.omega == j.omega)?;
    Some(SweepCursor {
        direction: j.direction,
        index,
        jump: Some(i),
    })
}

/// The index of the step of a series nearest in ω.
pub fn nearest(sweep: &Sweep, d: Direction, omega: f64) -> Option<usize> {
    super::navigate::nearest(sweep.direction(d).map(|s| s.omega), omega)
}

/// The stable stretches of Fig. 9 drawn under the sweep, clipped to its ω range.
pub fn underneath(sweep: &Sweep, fig9: Option<&Figure>) -> Vec<(String, Vec<(f64, f64)>)> {
    let s = &sweep.settings;
    fig9.map(|f| crate::plot::stable_runs(f, s.from.min(s.to), s.from.max(s.to)))
        .unwrap_or_default()
}

/// The whole sweep's window [ω0, ω1, y0, y1]: its ω range and mean r from 0 to the highest
/// point (a branch underneath included), padded by 5 %.
pub fn full_window(sweep: &Sweep, fig9: Option<&Figure>) -> [f64; 4] {
    let s = &sweep.settings;
    let (x0, x1) = (s.from.min(s.to), s.from.max(s.to));
    let y1 = sweep
        .steps
        .iter()
        .map(|p| p.measures.r_mean)
        .chain(
            underneath(sweep, fig9)
                .iter()
                .flat_map(|(_, r)| r.iter().map(|p| p.1)),
        )
        .filter(|v| v.is_finite())
        .fold(s.imperfection, f64::max);
    let px = ((x1 - x0) * 0.05).max(1e-3);
    [(x0 - px).max(0.0), x1 + px, -0.05 * y1, 1.05 * y1]
}

/// The name of a direction as the notebook shows it.
pub fn direction_name(d: Direction) -> &'static str {
    match d {
        Direction::Up => "up",
        Direction::Down => "down",
        Direction::Both => "both",
    }
}
