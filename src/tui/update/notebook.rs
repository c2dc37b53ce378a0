//! The notes-and-bookmarks list: selection and jumping back to an entry's point.

use super::super::action::Effect;
use super::super::app::{App, Mode};
use super::cursor::follow;
use super::missing_figure;
use ratatui::crossterm::event::{KeyCode, KeyEvent};

/// The list entries of the notebook pane: notes then bookmarks.
pub fn notebook_len(app: &App) -> usize {
    app.session.notes.len() + app.session.bookmarks.len()
}

/// The point of entry `i` of the notebook list.
pub fn notebook_point(app: &App, i: usize) -> Option<crate::session::PointRef> {
    let n = app.session.notes.len();
    if i < n {
        app.session.notes[i].point.clone()
    } else {
        app.session.bookmarks.get(i - n).map(|b| b.point.clone())
    }
}

pub(super) fn notebook_key(app: &mut App, sel: usize, k: KeyEvent) -> Vec<Effect> {
    let len = notebook_len(app);
    match k.code {
        KeyCode::Esc | KeyCode::Tab | KeyCode::Char('q') => app.mode = Mode::Normal,
        KeyCode::Down | KeyCode::Char('j') if len > 0 => app.mode = Mode::Notebook((sel + 1) % len),
        KeyCode::Up | KeyCode::Char('k') if len > 0 => {
            app.mode = Mode::Notebook((sel + len - 1) % len)
        }
        KeyCode::Enter => {
            app.mode = Mode::Normal;
            return jump_to_entry(app, sel);
        }
        _ => {}
    }
    vec![]
}

/// Go to the point of a note or bookmark (switching figure if needed).
pub fn jump_to_entry(app: &mut App, i: usize) -> Vec<Effect> {
    let Some(r) = notebook_point(app, i) else {
        app.error("this entry is not attached to a point");
        return vec![];
    };
    let mut effects = vec![];
    if r.figure != app.figure {
        app.figure = r.figure;
        app.zoom = None;
        app.refresh_figure();
        effects = missing_figure(app);
    }
    if app.place_cursor(&r) {
        follow(app);
        app.info(format!(
            "at {} ω = {:.5} (Fig. {})",
            r.branch, r.omega, r.figure
        ));
    } else {
        app.error(format!(
            "branch {} of Fig. {} is not in the figure as computed now",
            r.branch, r.figure
        ));
    }
    effects
}
