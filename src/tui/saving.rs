//! The runtime side of a save: nothing another program or notebook wrote is overwritten
//! without asking. Before the session's own file is written its content is compared with
//! what this notebook last read or wrote ([`Disk`]); a change, or another notebook holding
//! the file, turns the save into a question (merge the notes, save as, overwrite). Save-as
//! onto an existing file asks too, and takes that file's lock, releasing the old one.

use super::action::{Msg, Saved};
use super::app::{App, Conflict, Disk};
use super::effects::{hold, lock_for, same_file, take_lock};
use crate::session::{self, Stamp, autosave};
use std::path::Path;

/// Save the session to `path`; `ask`: ask before overwriting a change on disk or
/// another existing file (false once the user said overwrite).
pub fn save(app: &App, path: &Path, ask: bool) -> Msg {
    if let Some(refusal) = refused(app, path) {
        return Msg::Saved(Err(refusal));
    }
    match app.path.as_deref().filter(|own| same_file(own, path)) {
        Some(_) => save_own(app, path, ask),
        None => save_as(app, path, ask),
    }
}

/// Why a file is never written by this notebook, if it is not.
fn refused(app: &App, path: &Path) -> Option<String> {
    if app.refused.iter().any(|r| same_file(r, path)) {
        return Some(format!(
            "{} failed to load; it is not overwritten. Choose another name (w)",
            path.display()
        ));
    }
    let own = app.path.as_deref().is_some_and(|p| same_file(p, path));
    (own && app.template).then(|| {
        format!(
            "{} is a shipped session (shipped: true): it is not written; save as (w) under another name",
            path.display()
        )
    })
}

fn save_own(app: &App, path: &Path, ask: bool) -> Msg {
    let reader = app
        .read_only
        .as_ref()
        .is_some_and(|(p, _)| same_file(p, path));
    // Read-only here: the other notebook may have ended since; then its lock is ours.
    if reader && let Err(holder) = take_lock(path, false) {
        return Msg::Conflict(Conflict::Held {
            path: path.to_owned(),
            holder,
        });
    }
    if ask {
        match changed_on_disk(app, path) {
            Ok(None) => {}
            Ok(Some(when)) => {
                return Msg::Conflict(Conflict::Changed {
                    path: path.to_owned(),
                    when,
                });
            }
            Err(e) => return Msg::Saved(Err(e)),
        }
    }
    write(app, &app.session_to_save(), path, None, None)
}

/// When the file changed on disk since this notebook read or wrote it (its time, UTC),
/// or none; an error when it cannot even be read now.
fn changed_on_disk(app: &App, path: &Path) -> Result<Option<String>, String> {
    let now = session::stamp(path)
        .map_err(|e| format!("not saved: the file on disk cannot be checked: {e}"))?;
    let changed = match (app.disk, now) {
        (Disk::Unknown, _) | (_, None) => false,
        (Disk::Absent, Some(_)) => true,
        (Disk::Seen(seen), Some(now)) => !seen.same_content(&now),
    };
    Ok(changed.then(|| when(now.and_then(|s| s.modified))))
}

fn when(t: Option<std::time::SystemTime>) -> String {
    t.and_then(|t| t.duration_since(std::time::UNIX_EPOCH).ok())
        .map(|d| session::utc_string(d.as_secs() as i64))
        .unwrap_or_else(|| "an unknown time".into())
}

/// Save-as: onto a file another notebook has open, never; onto an existing file, only
/// when the user said so. The new file's lock is taken first and kept after the save
/// (the old one released); a failed save keeps the old lock.
fn save_as(app: &App, path: &Path, ask: bool) -> Msg {
    let lock = match lock_for(path) {
        Ok(l) => l,
        Err(holder) => {
            return Msg::Saved(Err(format!(
                "not saved: {} is open in another notebook ({holder}); choose another name",
                path.display()
            )));
        }
    };
    // Anything there counts, a dangling symbolic link too.
    if ask && std::fs::symlink_metadata(path).is_ok() {
        return Msg::ConfirmOverwrite(path.to_owned());
    }
    match write(app, &app.session_to_save(), path, None, None) {
        Msg::Saved(Ok(saved)) => {
            hold(lock);
            Msg::Saved(Ok(saved))
        }
        failed => failed,
    }
}

/// Merge the notes and bookmarks of the file on disk into the session and save it there.
/// A file that does not load is not written (it may be another program's work that this
/// build cannot read); a missing one is simply written.
pub fn merge(app: &App, path: &Path) -> Msg {
    if let Some(refusal) = refused(app, path) {
        return Msg::Saved(Err(refusal));
    }
    let held_by = app
        .read_only
        .as_ref()
        .filter(|(p, _)| same_file(p, path))
        .map(|(_, h)| h.clone());
    let ours = app.session_to_save();
    if !path.exists() {
        return write(app, &ours, path, None, held_by);
    }
    match session::load(path) {
        Ok(theirs) => {
            let (merged, took) = session::merge_notes(&ours, &theirs);
            write(app, &merged.clone(), path, Some((merged, took)), held_by)
        }
        Err(e) => Msg::Saved(Err(format!(
            "not merged: the file on disk does not load ({e}); it is not overwritten. Save as (w)"
        ))),
    }
}

/// Write `session` to `path`, then remove this notebook's autosaves of it (not those of
/// a notebook that holds it).
fn write(
    app: &App,
    session: &session::Session,
    path: &Path,
    merged: Option<(session::Session, session::Merged)>,
    held_by: Option<String>,
) -> Msg {
    let stamp: Stamp = match session::save_stamped(session, path) {
        Ok(s) => s,
        Err(e) => return Msg::Saved(Err(e.to_string())),
    };
    autosave::remove_for_reader(path);
    if held_by.is_none() {
        autosave::remove(path);
    }
    if let Some(old) = app.path.as_deref().filter(|old| !same_file(old, path)) {
        autosave::remove_for_reader(old);
        if app.read_only.is_none() && !app.template {
            autosave::remove(old);
        }
    }
    Msg::Saved(Ok(Saved {
        path: path.to_owned(),
        stamp,
        merged,
        held_by,
    }))
}
