//! The title bar (session, file, unsaved mark, figure, projection), the status line (the
//! last message, or the progress gauge while the worker computes) and the key hints.

use crate::tui::app::{App, Level};
use ratatui::Frame;
use ratatui::layout::Rect;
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
    let shown = if app.on_sweep() {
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
    let th = app.theme;
    if let Some(j) = &app.job {
        let secs = j.seconds;
        let ratio = if j.expected == 0 {
            0.0
        } else {
            (j.points as f64 / j.expected as f64).min(0.99)
        };
        let label = if j.expected == 0 {
            format!("{} {secs:.1} s — Esc cancels", j.what)
        } else {
            format!(
                "{}: {} {}, {secs:.1} s — Esc cancels",
                j.what, j.points, j.unit
            )
        };
        let gauge = Gauge::default()
            .gauge_style(th.highlight())
            .ratio(ratio)
            .label(label);
        frame.render_widget(gauge, area);
        return;
    }
    let style = match app.status.0 {
        Level::Info => Default::default(),
        Level::Error => th.error(),
    };
    frame.render_widget(
        Paragraph::new(Span::styled(app.status.1.clone(), style)),
        area,
    );
}

pub fn hints(frame: &mut Frame, area: Rect, app: &App) {
    let text = if area.width >= 110 {
        "? help · q quit · ←→ point · [] branch · n/N bifurcation · 1-4 figure · 5 sweep · z zoom · v projection · r recompute · a note · b mark · Tab notebook · s save · e/E svg · p params · t sim"
    } else {
        "?help q ←→ [] n/N move 1-4 fig 5 sweep z zoom r run a note b Tab s e svg p t"
    };
    frame.render_widget(Paragraph::new(Span::styled(text, app.theme.dim())), area);
}
