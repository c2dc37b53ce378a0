//! The title bar (session, file, unsaved mark, figure, projection), the status line (the
//! last message, or the progress gauge while the worker computes, beside any message said
//! since the job started) and the key hints.

use crate::tui::app::{App, Level};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Gauge, Paragraph};

pub fn title(frame: &mut Frame, area: Rect, app: &App) {
    let th = app.theme;
    let file = app
        .path
        .as_ref()
        .map(|p| p.display().to_string())
        .unwrap_or_else(|| "(not saved to a file)".into());
    let dirty = if app.dirty { " [modified]" } else { "" };
    let shown = if app.two_param {
        "two-parameter curves (ω, p)".to_string()
    } else if app.on_sweep() {
        "sweep · y: mean r".to_string()
    } else {
        format!(
            "Fig. {} · y: {}",
            app.figure,
            crate::tui::projection::short(app.projection)
        )
    };
    let line = Line::from(vec![
        Span::styled(format!("stickwhirl · {}", app.session.name), th.title()),
        Span::raw(format!("{dirty} · {file} · {shown}")),
    ]);
    frame.render_widget(Paragraph::new(line), area);
}

pub fn status(frame: &mut Frame, area: Rect, app: &App) {
    let Some(j) = &app.job else {
        return message(frame, area, app, &app.status);
    };
    let ratio = if j.expected == 0 {
        0.0
    } else {
        (j.points as f64 / j.expected as f64).min(0.99)
    };
    let secs = j.seconds;
    // What the user was told while the job runs (a note added, a save) stays in view, the
    // gauge beside it, shorter.
    let (area, label) = match app.said_during_job() {
        Some(told) => {
            let [left, right] =
                Layout::horizontal([Constraint::Min(0), Constraint::Length(area.width / 2)])
                    .areas(area);
            message(frame, left, app, told);
            let label = match j.expected {
                0 => format!("{secs:.1} s — Esc cancels"),
                _ => format!("{} {}, {secs:.1} s — Esc cancels", j.points, j.unit),
            };
            (right, label)
        }
        None if j.expected == 0 => (area, format!("{} {secs:.1} s — Esc cancels", j.what)),
        None => (
            area,
            format!(
                "{}: {} {}, {secs:.1} s — Esc cancels",
                j.what, j.points, j.unit
            ),
        ),
    };
    let gauge = Gauge::default()
        .gauge_style(app.theme.highlight())
        .ratio(ratio)
        .label(label);
    frame.render_widget(gauge, area);
}

fn message(frame: &mut Frame, area: Rect, app: &App, (level, text): &(Level, String)) {
    let style = match level {
        Level::Info => Default::default(),
        Level::Error => app.theme.error(),
    };
    frame.render_widget(Paragraph::new(Span::styled(text.clone(), style)), area);
}

pub fn hints(frame: &mut Frame, area: Rect, app: &App) {
    let text = if app.two_param {
        "?help q ←→ point ↑↓ curve n/N codim-2 Enter diagram at p 6 back 1-5 fig s save"
    } else if area.width >= 110 {
        "? help · q quit · ←→ point · [] branch · n/N bifurcation · 1-4 figure · 5 sweep · z zoom · v projection · r recompute · a note · b mark · Tab notebook · s save · e/E svg · p params · t sim"
    } else {
        "?help q ←→ [] n/N move 1-4 fig 5 sweep z zoom r run a note b Tab s e svg p t"
    };
    frame.render_widget(Paragraph::new(Span::styled(text, app.theme.dim())), area);
}
