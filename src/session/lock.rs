//! The lock of a session file: `NAME.yaml.lock` beside it (as editors keep swap files)
//! names the pid and the host of the notebook that has the file open for writing. A
//! second notebook finds it and opens the file read-only; a lock whose pid no longer runs
//! on this host is stale (a notebook killed with -9) and is taken over with a note. A lock
//! from another host cannot be checked and is always respected.

use std::io::Write;
use std::path::{Path, PathBuf};

/// A held lock; dropping it removes the lock file.
#[derive(Debug)]
pub struct Lock {
    path: PathBuf,
}

impl Drop for Lock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

/// Who holds a lock, as its file says.
#[derive(Clone, Debug, PartialEq)]
pub struct Holder {
    pub pid: i32,
    pub host: String,
}

impl std::fmt::Display for Holder {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "pid {} on {}", self.pid, self.host)
    }
}

/// What asking for the lock gave.
#[derive(Debug)]
pub enum Acquired {
    Held(Lock),
    /// The lock of a notebook that no longer runs was taken over.
    TakenOver(Lock, Holder),
    /// Another notebook has the file: open it read-only.
    Busy(Holder),
}

/// The lock file of a session file.
pub fn path_for(session_file: &Path) -> PathBuf {
    let name = session_file
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "session".into());
    session_file.with_file_name(format!("{name}.lock"))
}

/// This machine's host name.
pub fn host() -> String {
    let mut buf = [0u8; 256];
    // SAFETY: gethostname writes at most buf.len() bytes into buf.
    let r = unsafe { libc::gethostname(buf.as_mut_ptr().cast(), buf.len()) };
    let end = buf.iter().position(|&b| b == 0).unwrap_or(buf.len());
    match r {
        0 => String::from_utf8_lossy(&buf[..end]).into_owned(),
        _ => "unknown-host".into(),
    }
}

/// Take the lock of `session_file`, or say who has it.
pub fn acquire(session_file: &Path) -> std::io::Result<Acquired> {
    let path = path_for(session_file);
    match create(&path) {
        Ok(lock) => return Ok(Acquired::Held(lock)),
        Err(e) if e.kind() != std::io::ErrorKind::AlreadyExists => return Err(e),
        Err(_) => {}
    }
    let holder = read_holder(&path);
    let here = holder.host == host();
    if here && holder.pid == std::process::id() as i32 {
        // This process's own lock (the file opened again): still ours.
        return Ok(Acquired::Held(Lock { path }));
    }
    let stale = here && !super::process_runs(holder.pid);
    if !stale {
        return Ok(Acquired::Busy(holder));
    }
    std::fs::remove_file(&path)?;
    // Another notebook may take it over at the same moment: only one create succeeds.
    match create(&path) {
        Ok(lock) => Ok(Acquired::TakenOver(lock, holder)),
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
            Ok(Acquired::Busy(read_holder(&path)))
        }
        Err(e) => Err(e),
    }
}

fn create(path: &Path) -> std::io::Result<Lock> {
    let mut f = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(path)?;
    let lock = Lock {
        path: path.to_owned(),
    };
    writeln!(f, "{} {}", std::process::id(), host())?;
    f.sync_all()?;
    Ok(lock)
}

/// The holder a lock file names; an unreadable one is treated as held by an unknown
/// process elsewhere (never taken over).
fn read_holder(path: &Path) -> Holder {
    let unknown = Holder {
        pid: 0,
        host: "an unknown host".into(),
    };
    let Ok(text) = super::gate::read_text(path, 4096) else {
        return unknown;
    };
    let mut words = text.split_whitespace();
    match (words.next().and_then(|p| p.parse().ok()), words.next()) {
        (Some(pid), Some(host)) => Holder {
            pid,
            // Shown on screen: printable characters only.
            host: host.chars().filter(|c| c.is_ascii_graphic()).collect(),
        },
        _ => unknown,
    }
}
