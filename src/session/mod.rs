//! Session files: the YAML record of a piece of work (parameters now; branches, notes and
//! view state as the notebook grows). Versioned by `schema_version`; read in two phases —
//! the raw YAML is parsed with line numbers in its errors, then validated into [`Params`] —
//! so that a bad file says which field on which line is wrong.

use crate::model::Params;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The schema version this build reads and writes.
pub const SCHEMA_VERSION: u32 = 1;

/// The shipped default session (the paper's set-up), relative to the repository root.
pub const DEFAULT_SESSION: &str = "sessions/leine2002.yaml";

/// A session file's contents.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Session {
    pub schema_version: u32,
    /// A short name.
    pub name: String,
    /// What the session is about.
    #[serde(default)]
    pub description: String,
    /// The model parameters (Appendix C names).
    pub params: Params,
    /// The rotary-table speed ω [rad/s] a simulation uses unless told otherwise.
    pub omega: f64,
}

impl Session {
    /// The paper's set-up, as built in (what `sessions/leine2002.yaml` holds).
    pub fn leine2002() -> Session {
        Session {
            schema_version: SCHEMA_VERSION,
            name: "leine2002".into(),
            description: "Leine, van Campen & Keultjes (2002), Appendix C".into(),
            params: Params::leine2002(),
            omega: 1.0,
        }
    }
}

/// Why a session file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    #[error("cannot read session file {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}{}: {message}", line.map(|l| format!(", line {l}")).unwrap_or_default())]
    Invalid {
        path: PathBuf,
        line: Option<usize>,
        message: String,
    },
    #[error(
        "{path}: schema_version {found} is not supported (this build reads version {SCHEMA_VERSION})"
    )]
    Version { path: PathBuf, found: u32 },
}

/// Just the version field, read before the rest so that a file from another version gets
/// a version error rather than a confusing field error.
#[derive(Deserialize)]
struct VersionOnly {
    schema_version: Option<u32>,
}

/// Read a session from YAML text; `path` names the source in errors.
pub fn parse(text: &str, path: &Path) -> Result<Session, SessionError> {
    let invalid = |e: yaml_serde::Error| SessionError::Invalid {
        path: path.to_owned(),
        line: e.location().map(|l| l.line()),
        message: e.to_string(),
    };
    let version: VersionOnly = yaml_serde::from_str(text).map_err(invalid)?;
    match version.schema_version {
        Some(SCHEMA_VERSION) => {}
        Some(found) => {
            return Err(SessionError::Version {
                path: path.to_owned(),
                found,
            });
        }
        None => {
            return Err(SessionError::Invalid {
                path: path.to_owned(),
                line: None,
                message: "missing field `schema_version`".into(),
            });
        }
    }
    let session: Session = yaml_serde::from_str(text).map_err(invalid)?;
    if !(session.omega.is_finite() && session.omega >= 0.0) {
        return Err(SessionError::Invalid {
            path: path.to_owned(),
            line: None,
            message: format!("omega = {} must be a finite number >= 0", session.omega),
        });
    }
    Ok(session)
}

/// Read a session file.
pub fn load(path: &Path) -> Result<Session, SessionError> {
    let text = std::fs::read_to_string(path).map_err(|source| SessionError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse(&text, path)
}

/// Write a file atomically: a temporary sibling is written and synced, then renamed over
/// the target, so a reader (or a crash) never sees half a file.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "file".into());
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let mut f = std::fs::File::create(&tmp)?;
    f.write_all(bytes)?;
    f.sync_all()?;
    drop(f);
    std::fs::rename(&tmp, path).inspect_err(|_| {
        let _ = std::fs::remove_file(&tmp);
    })
}
