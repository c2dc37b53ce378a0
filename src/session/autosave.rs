//! Autosave: unsaved work is written to a sibling file, `NAME.autosave.yaml` next to
//! `NAME.yaml`, so that a crash or a dropped SSH connection loses at most a few seconds.
//! The session file itself is only ever written by an explicit save. On open, an autosave
//! newer than its file is offered for recovery; a save removes it.

use super::{Session, SessionError};
use std::path::{Path, PathBuf};

/// The autosave file of a session file.
pub fn path_for(session_file: &Path) -> PathBuf {
    let stem = session_file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "session".into());
    session_file.with_file_name(format!("{stem}.autosave.yaml"))
}

/// Whether `path` is itself an autosave file (its autosave would be `x.autosave.autosave`).
pub fn is_autosave(path: &Path) -> bool {
    path.file_name().is_some_and(|n| {
        let n = n.to_string_lossy();
        n.ends_with(".autosave.yaml") || (n.contains(".autosave-") && n.ends_with(".yaml"))
    })
}

/// Write the autosave of `session_file`.
pub fn write(session: &Session, session_file: &Path) -> Result<PathBuf, SessionError> {
    let path = path_for(session_file);
    super::save(session, &path)?;
    Ok(path)
}

/// Write the autosave of a notebook that has `session_file` open read-only (another one
/// holds the file and its autosave): `NAME.autosave-PID.yaml`.
pub fn write_for_reader(session: &Session, session_file: &Path) -> Result<PathBuf, SessionError> {
    let stem = session_file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "session".into());
    let path = session_file.with_file_name(format!("{stem}.autosave-{}.yaml", std::process::id()));
    super::save(session, &path)?;
    Ok(path)
}

/// Remove the autosave (after a save). A missing one is fine.
pub fn remove(session_file: &Path) {
    let _ = std::fs::remove_file(path_for(session_file));
}

/// The autosave of `session_file` if it exists and was written after the file was (or the
/// file itself is missing).
pub fn newer(session_file: &Path) -> Option<PathBuf> {
    let auto = path_for(session_file);
    let auto_time = std::fs::metadata(&auto).and_then(|m| m.modified()).ok()?;
    match std::fs::metadata(session_file).and_then(|m| m.modified()) {
        Ok(file_time) if file_time >= auto_time => None,
        _ => Some(auto),
    }
}
