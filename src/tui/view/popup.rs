//! Overlays: help (written from the key table), text prompts, the parameter editor, the
//! notes-and-bookmarks list, and messages (errors, the quit question, recovery).

use super::centred;
use crate::tui::action::KEYS;
use crate::tui::app::{App, ParamEditor, Prompt, editor_fields, field_doc};
use crate::tui::update::{notebook_len, notebook_point};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Wrap};

fn frame_popup(frame: &mut Frame, r: Rect, title: &str) -> Rect {
    frame.render_widget(Clear, r);
    let block = Block::bordered().title(format!(" {title} "));
    let inner = block.inner(r);
    frame.render_widget(block, r);
    inner
}

pub fn help(frame: &mut Frame, area: Rect, app: &App) {
    let rows = KEYS.len().div_ceil(2) as u16;
    let r = centred(area, 100, rows + 3);
    let inner = frame_popup(frame, r, "keys — any key closes");
    let [a, b] =
        Layout::horizontal([Constraint::Percentage(50), Constraint::Percentage(50)]).areas(inner);
    let line = |(k, act): &(&str, crate::tui::action::Action)| {
        Line::from(vec![
            Span::styled(format!("{k:<6}"), app.theme.cursor()),
            Span::raw(format!(" {}", act.description())),
        ])
    };
    let half = rows as usize;
    frame.render_widget(
        Paragraph::new(KEYS[..half].iter().map(line).collect::<Vec<_>>()),
        a,
    );
    frame.render_widget(
        Paragraph::new(KEYS[half..].iter().map(line).collect::<Vec<_>>()),
        b,
    );
}

pub fn prompt(frame: &mut Frame, area: Rect, _app: &App, p: &Prompt) {
    let r = centred(area, 76, 5);
    let inner = frame_popup(frame, r, p.kind.title());
    // The end of a long input stays visible.
    let room = (inner.width as usize).saturating_sub(2);
    let chars: Vec<char> = p.input.chars().collect();
    let shown: String = chars[chars.len().saturating_sub(room)..].iter().collect();
    let text = vec![
        Line::from(format!("{shown}▏")),
        Line::from("Enter accepts · Esc cancels · Backspace deletes"),
    ];
    frame.render_widget(Paragraph::new(text), inner);
}

pub fn params(frame: &mut Frame, area: Rect, app: &App, e: &ParamEditor) {
    let fields = editor_fields();
    let r = centred(area, 60, fields.len() as u16 + 4);
    let inner = frame_popup(
        frame,
        r,
        "parameters — ↑↓ field · Enter accept · Esc apply & close",
    );
    let th = app.theme;
    let mut lines: Vec<Line> = fields
        .iter()
        .enumerate()
        .map(|(i, f)| {
            if i == e.selected {
                Line::from(vec![
                    Span::styled(format!("{f:>10} "), th.highlight()),
                    Span::raw(format!(" {:<14}", format!("{}▏", e.input))),
                    Span::styled(field_doc(f), th.dim()),
                ])
            } else {
                Line::from(vec![
                    Span::raw(format!("{f:>10}   {:<14}", e.value_text(i))),
                    Span::styled(field_doc(f), th.dim()),
                ])
            }
        })
        .collect();
    lines.push(match &e.error {
        Some(err) => Line::from(Span::styled(format!("refused: {err}"), th.error())),
        None => Line::from(Span::styled("ok", th.dim())),
    });
    frame.render_widget(Paragraph::new(lines).wrap(Wrap { trim: false }), inner);
}

pub fn notebook(frame: &mut Frame, area: Rect, app: &App, sel: usize) {
    let n = notebook_len(app);
    let r = centred(area, 90, (n as u16 + 3).clamp(5, area.height));
    let inner = frame_popup(frame, r, "notebook — ↑↓ select · Enter jumps · Esc closes");
    if n == 0 {
        frame.render_widget(
            Paragraph::new("no notes or bookmarks yet: a adds a note, b a bookmark"),
            inner,
        );
        return;
    }
    let at = |i: usize| {
        notebook_point(app, i)
            .map(|p| format!(" [Fig. {} {} ω={:.4}]", p.figure, p.branch, p.omega))
            .unwrap_or_default()
    };
    let mut lines = Vec::new();
    for (i, note) in app.session.notes.iter().enumerate() {
        lines.push((i, format!("note {} {}{}", &note.time, note.text, at(i))));
    }
    let k = app.session.notes.len();
    for (j, b) in app.session.bookmarks.iter().enumerate() {
        lines.push((k + j, format!("bookmark {}{}", &b.time, at(k + j))));
    }
    let skip = sel.saturating_sub(inner.height.saturating_sub(1) as usize);
    let lines: Vec<Line> = lines
        .into_iter()
        .skip(skip)
        .map(|(i, s)| {
            if i == sel {
                Line::from(Span::styled(s, app.theme.highlight()))
            } else {
                Line::from(s)
            }
        })
        .collect();
    frame.render_widget(Paragraph::new(lines), inner);
}

pub fn message(frame: &mut Frame, area: Rect, app: &App, title: &str, text: &str) {
    let lines = text.lines().count() as u16;
    let r = centred(area, 78, lines + 6);
    let inner = frame_popup(frame, r, title);
    let style = if title == "error" {
        app.theme.error()
    } else {
        Default::default()
    };
    frame.render_widget(
        Paragraph::new(ratatui::text::Text::styled(text.to_string(), style))
            .wrap(Wrap { trim: false }),
        inner,
    );
}
