//! The answers to a save: a save done (the file is this notebook's, as written), or a
//! question — the file changed on disk or another notebook holds it (merge the notes,
//! save as, overwrite), or save-as found another file there (overwrite it?).

use super::super::action::{Effect, Saved};
use super::super::app::{App, Conflict, Disk, Mode, PromptKind};
use super::prompt;
use ratatui::crossterm::event::{KeyCode, KeyEvent};
use std::path::PathBuf;

/// A save was done: the file is this notebook's (its lock was taken with it), as written.
pub(super) fn saved(app: &mut App, saved: Saved) {
    let moved = app.path.as_deref() != Some(saved.path.as_path());
    let mut message = format!("saved {}", saved.path.display());
    if let Some((session, took)) = saved.merged {
        app.session = session;
        app.refresh_figure();
        // The counts first: a long path is cut at the edge of the status line.
        message = format!(
            "merged and saved: {} notes and {} bookmarks of the file added",
            took.notes, took.bookmarks
        );
        if took.curves > 0 {
            message += &format!(" and {} curves", took.curves);
        }
        if took.params_differ {
            message += "; the file's parameters differed, these were kept";
        }
        message += &format!(" ({})", saved.path.display());
    }
    app.dirty = false;
    if moved {
        // A copy written under a new name is the user's own, not a template.
        app.template = false;
    }
    app.read_only = saved.held_by.map(|h| (saved.path.clone(), h));
    app.disk = Disk::Seen(saved.stamp);
    app.path = Some(saved.path);
    app.info(message);
}

/// A save asks first.
pub(super) fn conflict(app: &mut App, c: Conflict) {
    // "Save and quit" does not quit before the question is answered.
    app.quit = false;
    if let Conflict::Changed { path, .. } = &c
        && app.read_only.as_ref().is_some_and(|(p, _)| p == path)
    {
        // The runtime took the lock: the other notebook has ended.
        app.read_only = None;
    }
    app.error(match &c {
        Conflict::Changed { path, .. } => {
            format!("not saved yet: {} changed on disk", path.display())
        }
        Conflict::Held { holder, .. } => format!("not saved yet: {holder} has this file open"),
    });
    app.mode = Mode::Conflict(c);
}

pub(super) fn conflict_key(app: &mut App, c: Conflict, k: KeyEvent) -> Vec<Effect> {
    let path = c.path().to_owned();
    app.mode = Mode::Normal;
    match (k.code, &c) {
        (KeyCode::Char('m'), _) => vec![Effect::Merge(path)],
        (KeyCode::Char('w'), _) => {
            let suggestion = other_name(&path);
            prompt(app, PromptKind::SaveAs, suggestion);
            vec![]
        }
        (KeyCode::Char('o'), Conflict::Changed { .. }) => vec![Effect::Overwrite(path)],
        (KeyCode::Esc | KeyCode::Char('n' | 'q'), _) => {
            app.info("not saved");
            vec![]
        }
        _ => {
            app.mode = Mode::Conflict(c);
            vec![]
        }
    }
}

pub(super) fn overwrite_key(app: &mut App, path: PathBuf, k: KeyEvent) -> Vec<Effect> {
    app.mode = Mode::Normal;
    match k.code {
        KeyCode::Char('y') => vec![Effect::Overwrite(path)],
        KeyCode::Char('n') | KeyCode::Esc => {
            app.info(format!("not saved; {} is left as it is", path.display()));
            vec![]
        }
        _ => {
            app.mode = Mode::ConfirmOverwrite(path);
            vec![]
        }
    }
}

/// A name beside `path` for a copy: `NAME-copy.yaml`.
fn other_name(path: &std::path::Path) -> String {
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned());
    path.with_file_name(format!("{}-copy.yaml", stem.unwrap_or_default()))
        .display()
        .to_string()
}
