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

/// The autosave of this process as a notebook that has `session_file` open read-only
/// (another one holds the file and its autosave): `NAME.autosave-PID.yaml`.
pub fn path_for_reader(session_file: &Path) -> PathBuf {
    reader_path(session_file, std::process::id())
}

fn reader_path(session_file: &Path, pid: u32) -> PathBuf {
    let stem = session_file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "session".into());
    session_file.with_file_name(format!("{stem}.autosave-{pid}.yaml"))
}

/// Write the autosave of a read-only notebook ([`path_for_reader`]).
pub fn write_for_reader(session: &Session, session_file: &Path) -> Result<PathBuf, SessionError> {
    let path = path_for_reader(session_file);
    super::save(session, &path)?;
    Ok(path)
}

/// Remove the autosave (after a save). A missing one is fine.
pub fn remove(session_file: &Path) {
    let _ = std::fs::remove_file(path_for(session_file));
}

/// Remove this process's read-only autosave of `session_file` (after a save).
pub fn remove_for_reader(session_file: &Path) {
    let _ = std::fs::remove_file(path_for_reader(session_file));
}

/// The autosave to offer for recovery on opening `session_file`: the newest of the
/// holder's `NAME.autosave.yaml` and the read-only autosaves `NAME.autosave-PID.yaml` of
/// notebooks that no longer run (a live one is still that notebook's), if it was written
/// after the file was (or the file itself is missing).
pub fn newer(session_file: &Path) -> Option<PathBuf> {
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    let file_time = modified(session_file);
    candidates(session_file)
        .into_iter()
        .filter_map(|p| modified(&p).map(|t| (t, p)))
        .filter(|(t, _)| file_time.is_none_or(|f| *t > f))
        .max_by_key(|(t, _)| *t)
        .map(|(_, p)| p)
}

fn candidates(session_file: &Path) -> Vec<PathBuf> {
    let mut out = vec![path_for(session_file)];
    let dir = super::folder_of(session_file);
    let Some(stem) = session_file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
    else {
        return out;
    };
    let prefix = format!("{stem}.autosave-");
    let Ok(entries) = std::fs::read_dir(dir) else {
        return out;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let pid = name
            .strip_prefix(&prefix)
            .and_then(|r| r.strip_suffix(".yaml"))
            .and_then(|p| p.parse::<u32>().ok());
        if let Some(pid) = pid
            && pid != std::process::id()
            && !super::process_runs(pid as i32)
        {
            out.push(reader_path(session_file, pid));
        }
    }
    out
}
