//! A command's change to a session file (`stickwhirl curve --session S` stores its
//! curve): the file is checked before the work — it loads, it is not a shipped template,
//! no notebook holds it — and its lock is held until the change is stored. The change is
//! applied to the file as it is on disk at the end (read again through the gate, so an
//! edit made meanwhile is kept) and saved atomically. A file that does not load, then or
//! at the start, is never written.

use super::lock::{self, Acquired, Lock};
use super::{Session, SessionError, load, save};
use std::path::{Path, PathBuf};

/// A session file opened for one change.
#[derive(Debug)]
pub struct Writer {
    path: PathBuf,
    _lock: Lock,
}

fn refused(path: &Path, message: String) -> SessionError {
    SessionError::Invalid {
        path: path.to_owned(),
        line: None,
        message,
    }
}

impl Writer {
    /// Check that `path` may take a change, and take its lock.
    pub fn open(path: &Path) -> Result<Writer, SessionError> {
        let session = load(path)?;
        if session.shipped {
            return Err(refused(
                path,
                "a shipped session (shipped: true) is a template and is never written; \
                 save it under a new name in the notebook (w) and give that file"
                    .into(),
            ));
        }
        let taken = lock::acquire(path).map_err(|error| SessionError::Write {
            path: lock::path_for(path),
            error,
        })?;
        let lock = match taken {
            Acquired::Held(l) | Acquired::TakenOver(l, _) => l,
            Acquired::Busy(holder) => {
                return Err(refused(
                    path,
                    format!(
                        "open in a notebook ({holder}); not written: store it from the notebook \
                         or give another file"
                    ),
                ));
            }
        };
        Ok(Writer {
            path: path.to_owned(),
            _lock: lock,
        })
    }

    /// Apply `edit` to the file as it is now and save it atomically; returns what was
    /// written. The lock is released when this returns.
    pub fn apply(self, edit: impl FnOnce(&mut Session)) -> Result<Session, SessionError> {
        let mut session = load(&self.path)?;
        edit(&mut session);
        save(&session, &self.path)?;
        Ok(session)
    }

    pub fn path(&self) -> &Path {
        &self.path
    }
}
