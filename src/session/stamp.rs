//! What a notebook knows of its file on disk: the modification time, the length and a
//! hash of the bytes it last read or wrote. Before a save the file is stamped again; a
//! different content means another program (another notebook, an editor) wrote it since,
//! and the save must ask rather than overwrite that work.
//!
//! The hash decides: a file touched but unchanged has nothing to lose, and a change within
//! one tick of a coarse file-system clock (same time, same length) is still caught. The
//! time is kept to tell the user when the file changed.

use super::{MAX_FILE_BYTES, Session, SessionError, gate, parse, refusal};
use std::path::Path;
use std::time::SystemTime;

/// A file's content as seen at one moment.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Stamp {
    pub modified: Option<SystemTime>,
    pub len: u64,
    /// FNV-1a (64 bit) of the bytes: not cryptographic, it only has to tell two versions
    /// of one file apart.
    pub hash: u64,
}

impl Stamp {
    fn of(bytes: &[u8], modified: Option<SystemTime>) -> Stamp {
        let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
        for &b in bytes {
            hash = (hash ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
        Stamp {
            modified,
            len: bytes.len() as u64,
            hash,
        }
    }

    /// Whether two stamps are of the same content (the time aside).
    pub fn same_content(&self, other: &Stamp) -> bool {
        self.len == other.len && self.hash == other.hash
    }
}

/// Read a session file through the input gate and stamp the bytes read.
pub fn load_stamped(path: &Path) -> Result<(Session, Stamp), SessionError> {
    let (text, modified) =
        gate::read_text_timed(path, MAX_FILE_BYTES).map_err(|r| refusal(path, r))?;
    super::remove_stale_temporaries(super::folder_of(path));
    let session = parse(&text, path)?;
    Ok((session, Stamp::of(text.as_bytes(), modified)))
}

/// The stamp of the file at `path` now; none if there is no file. Read through the gate
/// (bounded, regular files only).
pub fn stamp(path: &Path) -> Result<Option<Stamp>, SessionError> {
    match gate::read_text_timed(path, MAX_FILE_BYTES) {
        Ok((text, modified)) => Ok(Some(Stamp::of(text.as_bytes(), modified))),
        Err(gate::Refusal::Io(e)) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(r) => Err(refusal(path, r)),
    }
}

/// Save atomically ([`super::save`]) and stamp what was written.
pub fn save_stamped(session: &Session, path: &Path) -> Result<Stamp, SessionError> {
    let text = super::yaml_to_write(session, path)?;
    super::write_atomically(path, text.as_bytes()).map_err(|error| SessionError::Write {
        path: path.to_owned(),
        error,
    })?;
    let modified = std::fs::metadata(path).and_then(|m| m.modified()).ok();
    Ok(Stamp::of(text.as_bytes(), modified))
}
