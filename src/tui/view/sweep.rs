//! The sweep figure (key `5`): mean r against ω for the sweep up (▲) and the sweep down
//! (▼), the stable branches of Fig. 9 underneath when it is stored, and each jump marked
//! with its direction (↑/↓) and labelled with the bifurcation it belongs to (or, unmatched,
//! the class it jumps to). Markers and arrows, not colours, tell the series apart, so the
//! figure reads the same under `NO_COLOR`.

use super::diagram::plot_area;
use super::shapes::clip;
use crate::sweep::{Direction, Jump, MotionClass, Sweep};
use crate::tui::app::App;
use crate::tui::sweep::{self as sw};
use crate::tui::update::window;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::Color;
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::{Canvas, Context, Line as CLine};
use ratatui::widgets::{Block, Paragraph, Wrap};

/// The marker of a series' steps and the arrow of its jumps.
pub fn marks(d: Direction) -> (&'static str, &'static str) {
    match d {
        Direction::Down => ("▼", "↓"),
        _ => ("▲", "↑"),
    }
}

pub fn render(frame: &mut Frame, area: Rect, app: &App) {
    let th = app.theme;
    let block = Block::bordered().title(Span::styled(
        " Fig. 5 — sweep: mean r, up ▲ down ▼ ",
        th.title(),
    ));
    let Some(sweep) = app.session.sweep.as_ref() else {
        let what = match &app.job {
            Some(j) => format!("{}… the gauge below shows progress; Esc cancels.", j.what),
            None => "No sweep is stored: r runs one in the background (the sweep module's \
                     defaults: ω from 0.3 to 3 rad/s and back in 0.05 steps). Fig. 9 (key 4) \
                     is drawn underneath when it is stored."
                .into(),
        };
        frame.render_widget(
            Paragraph::new(what).wrap(Wrap { trim: true }).block(block),
            area,
        );
        return;
    };
    let block = block.title_bottom(Line::from(" ↑↓ jump · mean r [m] ↑  ω → ").right_aligned());
    let inner = block.inner(area);
    frame.render_widget(block, area);
    let w = window(app);
    let plot = plot_area(frame, inner, w);
    let under = sw::underneath(sweep, app.session.figures.get(&9));
    let cursor = crate::tui::update::cursor_xy(app);
    let inside = |x: f64, y: f64| x >= w[0] && x <= w[1] && y >= w[2] && y <= w[3];
    // Jump labels start one cell right of their step, so the step's marker and the cursor
    // stay visible.
    let cell = (w[1] - w[0]) / f64::from(plot.width.max(1));
    let canvas = Canvas::default()
        .marker(Marker::Braille)
        .x_bounds([w[0], w[1]])
        .y_bounds([w[2], w[3]])
        .paint(|ctx| {
            let dim = th.accent(3);
            for (_, run) in &under {
                polyline(ctx, run, w, dim);
            }
            for (k, d) in [Direction::Up, Direction::Down].into_iter().enumerate() {
                let pts: Vec<(f64, f64)> = sweep
                    .direction(d)
                    .map(|s| (s.omega, s.measures.r_mean))
                    .collect();
                polyline(ctx, &pts, w, th.branch(k));
            }
            ctx.layer();
            for (label, run) in &under {
                let mid = run[run.len() / 2];
                if inside(mid.0, mid.1) {
                    ctx.print(mid.0, mid.1, Span::styled(label.clone(), th.dim()));
                }
            }
            for (k, d) in [Direction::Up, Direction::Down].into_iter().enumerate() {
                let (mark, _) = marks(d);
                for s in sweep.direction(d) {
                    let (x, y) = (s.omega, s.measures.r_mean);
                    if inside(x, y) {
                        ctx.print(x, y, Span::styled(mark, th.fg(th.branch(k))));
                    }
                }
            }
            for j in &sweep.jumps {
                if let Some((x, y)) = jump_xy(sweep, j).filter(|&(x, y)| inside(x, y)) {
                    let text = format!("{}{}", marks(j.direction).1, jump_label(j));
                    ctx.print(x + cell, y, Span::styled(text, th.cursor()));
                }
            }
            if let Some((x, y)) = cursor.filter(|&(x, y)| inside(x, y)) {
                ctx.print(x, y, Span::styled("✚", th.highlight()));
            }
        });
    frame.render_widget(canvas, plot);
}

/// Where a jump is drawn: at the first step in its new class.
fn jump_xy(sweep: &Sweep, j: &Jump) -> Option<(f64, f64)> {
    sweep
        .direction(j.direction)
        .find(|s| s.omega == j.omega)
        .map(|s| (s.omega, s.measures.r_mean))
}

/// A jump's label on the figure: the matched bifurcation, else the class jumped to.
pub fn jump_label(j: &Jump) -> String {
    match &j.bifurcation {
        Some(b) => b.label.clone(),
        None => class_short(j.to_class).into(),
    }
}

/// A class in a few letters, for labels in a small figure.
fn class_short(c: MotionClass) -> &'static str {
    match c {
        MotionClass::StickSlip => "stick-slip",
        MotionClass::ForwardWhirl => "fwd whirl",
        MotionClass::BackwardRollingWhirl => "bwd whirl",
        MotionClass::WhirlWithSlip => "whirl+slip",
        MotionClass::StickSlipWhirl => "ss whirl",
        MotionClass::QuasiPeriodicOrChaotic => "qp/chaos",
        MotionClass::Equilibrium => "equilibrium",
        MotionClass::GrowingOscillation => "growing",
    }
}

/// A polyline clipped to the window.
pub(super) fn polyline(ctx: &mut Context, pts: &[(f64, f64)], w: [f64; 4], color: Color) {
    for s in pts.windows(2) {
        if let Some(((x1, y1), (x2, y2))) = clip(s[0], s[1], w) {
            ctx.draw(&CLine {
                x1,
                y1,
                x2,
                y2,
                color,
            });
        }
    }
}
