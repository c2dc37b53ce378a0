//! Session files: the YAML record of a piece of work — parameters, continuation settings,
//! the computed figures, the last quasi-static sweep, the notebook (notes, bookmarks) and
//! where the user was looking.
//!
//! Versioned by `schema_version`; read in two phases — the raw YAML is parsed with line
//! numbers in its errors, then validated ([`Params`], ω, the settings, the figure keys) —
//! so that a bad file says which field on which line is wrong. Version-1 files (parameters
//! only) and version-2 files (no two-parameter curves) are migrated on reading; other
//! versions are refused, never guessed at.
//!
//! Saving is atomic ([`write_atomically`]); [`autosave`] keeps unsaved work in a sibling
//! file so a crash or a dropped SSH connection loses nothing.

pub mod autosave;
mod checked;
pub mod curves;
pub mod gate;
pub mod lock;
mod merge;
mod notebook;
mod stamp;
mod writer;

pub use checked::OMEGA_LIMIT;
pub use curves::{StoredCodim2, StoredCurve, StoredPoint};
pub use merge::{Merged, merge_notes};
pub(crate) use notebook::utc_string;
pub use notebook::{Bookmark, Note, PointRef, Projection, Settings, ViewState, now_utc};
pub use stamp::{Stamp, load_stamped, save_stamped, stamp};
pub use writer::Writer;

use crate::diagram::Figure;
use crate::model::Params;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The schema version this build writes.
pub const SCHEMA_VERSION: u32 = 3;

/// The versions this build reads: 1 (parameters only) and 2 (no curves) are migrated.
pub const READS_VERSIONS: [u32; 3] = [1, 2, 3];

/// The first version whose files may hold `curves`.
const CURVES_SINCE: u64 = 3;

/// The shipped default session (the paper's set-up), relative to the repository root.
pub const DEFAULT_SESSION: &str = "sessions/leine2002.yaml";

/// Files larger than this are refused, and never more than this plus one byte is read (a
/// session with every figure of the paper and a sweep is a few MB: Fig. 9 alone is about
/// 1.8 MB). Together with [`MAX_TOKENS`] it bounds the memory of a load (docs/sessions.md).
pub const MAX_FILE_BYTES: u64 = 8 * 1024 * 1024;

/// A session file's contents.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Session {
    pub schema_version: u32,
    /// A short name.
    pub name: String,
    /// What the session is about.
    #[serde(default)]
    pub description: String,
    /// A session shipped with the program (`sessions/*.yaml`): a template that the notebook
    /// never writes with `s` (it asks for a new name), wherever the file was copied to.
    /// Written by hand into the shipped files; the notebook never writes it (a saved copy
    /// is the user's own).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub shipped: bool,
    /// The model parameters (Appendix C names).
    pub params: Params,
    /// The rotary-table speed ω [rad/s] a simulation uses unless told otherwise.
    #[serde(deserialize_with = "checked::omega")]
    pub omega: f64,
    /// Continuation settings the notebook exposes.
    #[serde(default)]
    pub continuation: Settings,
    /// Computed figures by number (6–9; Figs. 10–12 are zoom windows of 9, derived).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub figures: BTreeMap<u32, Figure>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<Note>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bookmarks: Vec<Bookmark>,
    /// Where the user was looking when the session was saved.
    #[serde(default)]
    pub view: ViewState,
    /// The last quasi-static sweep (its settings, steps and jumps), the notebook's Fig. 5.
    /// Optional with no default content (it came within version 2, so version-2 files with
    /// and without it load unchanged); a build older than the field refuses a file that has
    /// one with "unknown field `sweep`" rather than dropping it silently.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<crate::sweep::Sweep>,
    /// Two-parameter curves of bifurcations in (ω, p) (`stickwhirl curve --session`),
    /// the notebook's two-parameter view; version 3.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub curves: Vec<StoredCurve>,
}

impl PartialEq for Session {
    /// Figures hold floating-point data without `PartialEq`; two sessions are equal when
    /// everything else is and their figures serialise to the same YAML.
    fn eq(&self, o: &Session) -> bool {
        let figs = |s: &Session| yaml_serde::to_string(&s.figures).unwrap_or_default();
        self.schema_version == o.schema_version
            && self.name == o.name
            && self.description == o.description
            && self.shipped == o.shipped
            && self.params == o.params
            && self.omega == o.omega
            && self.continuation == o.continuation
            && self.notes == o.notes
            && self.bookmarks == o.bookmarks
            && self.view == o.view
            && self.sweep == o.sweep
            && self.curves == o.curves
            && self.figures.keys().eq(o.figures.keys())
            && figs(self) == figs(o)
    }
}

impl Session {
    /// The paper's set-up, as built in (what `sessions/leine2002.yaml` holds).
    pub fn leine2002() -> Session {
        Session {
            schema_version: SCHEMA_VERSION,
            name: "leine2002".into(),
            description: "Leine, van Campen & Keultjes (2002), Appendix C".into(),
            shipped: false,
            params: Params::leine2002(),
            omega: 1.0,
            continuation: Settings::default(),
            figures: BTreeMap::new(),
            notes: Vec::new(),
            bookmarks: Vec::new(),
            view: ViewState::default(),
            sweep: None,
            curves: Vec::new(),
        }
    }

    /// The session as YAML text (what [`save`] writes).
    pub fn to_yaml(&self) -> Result<String, SessionError> {
        yaml_serde::to_string(self).map_err(|e| SessionError::Invalid {
            path: PathBuf::new(),
            line: None,
            message: format!("cannot serialise the session: {e}"),
        })
    }

    /// Figure `number` if it is stored: 6–9 directly, 10–12 as zoom windows of 9.
    pub fn figure(&self, number: u32) -> Option<Figure> {
        match number {
            10..=12 => self
                .figures
                .get(&9)
                .map(|f| crate::diagram::fig9::zoom(f.clone(), number)),
            n => self.figures.get(&n).cloned(),
        }
    }
}

/// Why a session file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum SessionError {
    // The OS error is part of the message and deliberately not a `source`: a chain would
    // print it twice ("…: No such file (os error 2): No such file (os error 2)").
    #[error("cannot read session file {path}: {error}")]
    Io {
        path: PathBuf,
        error: std::io::Error,
    },
    #[error("cannot write session file {path}: {error}")]
    Write {
        path: PathBuf,
        error: std::io::Error,
    },
    #[error("{path}{}: {message}", line.map(|l| format!(", line {l}")).unwrap_or_default())]
    Invalid {
        path: PathBuf,
        line: Option<usize>,
        message: String,
    },
    #[error(
        "{path}: schema_version {found} is not supported (this build reads versions {}; it writes {SCHEMA_VERSION})",
        versions_read()
    )]
    Version { path: PathBuf, found: u64 },
}

/// The versions read, in words: `1, 2 and 3`.
fn versions_read() -> String {
    let v: Vec<String> = READS_VERSIONS.iter().map(u32::to_string).collect();
    match v.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
        None => String::new(),
    }
}

/// Just the version field, read before the rest so that a file from another version gets
/// a version error rather than a confusing field error.
#[derive(Deserialize)]
struct VersionOnly {
    schema_version: Option<u64>,
}

/// Read a session from YAML text; `path` names the source in errors. Older versions are
/// migrated to [`SCHEMA_VERSION`]: a version-1 text comes back with default settings and
/// an empty notebook, a version-2 text as it was, with no curves (a version-2 text that
/// has `curves` is refused: that field came with version 3).
pub fn parse(text: &str, path: &Path) -> Result<Session, SessionError> {
    let invalid_at = |line: Option<usize>, message: String| SessionError::Invalid {
        path: path.to_owned(),
        line,
        message,
    };
    let invalid = |e: yaml_serde::Error| invalid_at(e.location().map(|l| l.line()), bare(&e));
    if text.trim().is_empty() {
        return Err(invalid_at(None, "the file is empty".into()));
    }
    check_indent(text).map_err(|(line, m)| invalid_at(Some(line), m))?;
    gate::check_shape(text, MAX_NESTING, MAX_TOKENS).map_err(|r| refusal(path, r))?;
    let version: VersionOnly = yaml_serde::from_str(text).map_err(invalid)?;
    let read = match version.schema_version {
        Some(v) if READS_VERSIONS.iter().any(|&r| u64::from(r) == v) => v,
        Some(found) => {
            return Err(SessionError::Version {
                path: path.to_owned(),
                found,
            });
        }
        None => return Err(invalid_at(None, "missing field `schema_version`".into())),
    };
    let mut session: Session = match yaml_serde::from_str(text) {
        Ok(s) => s,
        Err(e) => {
            return Err(clearance_error(text).map_or_else(|| invalid(e), |(l, m)| invalid_at(l, m)));
        }
    };
    if read < CURVES_SINCE && !session.curves.is_empty() {
        return Err(invalid_at(
            line_of(text, &["curves"]),
            format!(
                "curves: a version-{read} file holds no curves (they came with version {CURVES_SINCE})"
            ),
        ));
    }
    session.schema_version = SCHEMA_VERSION;
    validate(&session).map_err(|(key, m)| invalid_at(line_of(text, &key), m))?;
    Ok(session)
}

/// A yaml_serde message without its own "at line L column C" (the line is given once, by
/// [`SessionError::Invalid`]).
fn bare(e: &yaml_serde::Error) -> String {
    let s = e.to_string();
    let suffix = e
        .location()
        .map(|l| format!(" at line {} column {}", l.line(), l.column()));
    match suffix.and_then(|x| s.strip_suffix(&x).map(str::to_string)) {
        Some(stripped) => stripped,
        None => s,
    }
}

/// The rule no single value breaks: R_b > R. Every value has been checked where it stands
/// (with its line); when the whole session does not deserialise, the parameters alone
/// are read again to tell whether the clearance is what failed, and where R_b is.
fn clearance_error(text: &str) -> Option<(Option<usize>, String)> {
    #[derive(Deserialize)]
    struct ParamsOnly {
        params: crate::model::ParamValues,
    }
    let probe: ParamsOnly = yaml_serde::from_str(text).ok()?;
    let e = Params::new(probe.params).err()?;
    Some((line_of(text, &["params", "R_b"]), e.to_string()))
}

/// The most YAML tokens a session may have: what bounds the memory and time of a load
/// (the parser holds every event at once, about 77 bytes and 1 µs of CPU a token here;
/// docs/sessions.md gives the measured peaks), so that any file is refused or loaded
/// within 1 s and 100 MB. Fig. 9 alone has about 300 000 tokens; a session with every
/// figure at the default ω_max about twice that (an estimate from the points per figure).
pub const MAX_TOKENS: usize = 750_000;

/// Deepest nesting of collections (flow `[`, `{` and block sequences and mappings) a
/// session may have; a session with every figure needs about ten levels.
pub const MAX_NESTING: usize = 64;
const MAX_INDENT: usize = 256;

fn check_indent(text: &str) -> Result<(), (usize, String)> {
    for (i, line) in text.lines().enumerate() {
        let indent = line.len() - line.trim_start_matches(' ').len();
        if indent > MAX_INDENT {
            return Err((
                i + 1,
                format!("indented {indent} columns; more than {MAX_INDENT} is refused"),
            ));
        }
    }
    Ok(())
}

pub(crate) fn refusal(path: &Path, r: gate::Refusal) -> SessionError {
    match r {
        gate::Refusal::Io(error) => SessionError::Io {
            path: path.to_owned(),
            error,
        },
        gate::Refusal::Invalid { line, message } => SessionError::Invalid {
            path: path.to_owned(),
            line,
            message,
        },
    }
}

/// The line of a block-style key, `["params", "R_b"]` for `R_b:` inside `params:` (the
/// style this program writes), else the line of the top-level key; none if neither is
/// found (a flow-style or unusual file: the message still names the field).
fn line_of(text: &str, key: &[&str]) -> Option<usize> {
    let (mut want, mut parent): (usize, Option<usize>) = (0, None);
    let mut found_top = None;
    for (i, line) in text.lines().enumerate() {
        let t = line.trim_start_matches(' ');
        if key.is_empty() || t.is_empty() || t.starts_with('#') {
            continue;
        }
        let indent = line.len() - t.len();
        if parent.is_some_and(|p| indent <= p) {
            break;
        }
        let is_key = t
            .strip_prefix(key[want])
            .is_some_and(|rest| rest.starts_with(':'));
        if is_key && (parent.is_some() || indent == 0) {
            if want + 1 == key.len() {
                return Some(i + 1);
            }
            found_top.get_or_insert(i + 1);
            (want, parent) = (want + 1, Some(indent));
        }
    }
    found_top
}

type Located = (Vec<&'static str>, String);

/// The rules serde cannot state: figure keys that match, finite branch points, ordered
/// zoom windows, sweep settings. Each refusal names the key whose line is reported.
fn validate(s: &Session) -> Result<(), Located> {
    let at = |key: &[&'static str]| {
        let key = key.to_vec();
        move |m: String| (key, m)
    };
    s.continuation
        .validate()
        .map_err(at(&["continuation", "omega_max"]))?;
    for (&n, fig) in &s.figures {
        validate_figure(n, fig).map_err(at(&["figures"]))?;
    }
    if let Some(sw) = &s.sweep {
        sweep_problem(sw)?;
    }
    s.view.validate().map_err(at(&["view", "zoom"]))?;
    for n in &s.notes {
        n.validate().map_err(at(&["notes"]))?;
    }
    for c in &s.curves {
        c.validate().map_err(at(&["curves"]))?;
    }
    Ok(())
}

fn validate_figure(n: u32, fig: &Figure) -> Result<(), String> {
    if !(6..=9).contains(&n) {
        return Err(format!(
            "figures: key {n} is not a stored figure; figures 6 to 9 are stored (10-12 are zooms of 9)"
        ));
    }
    if fig.figure != n {
        return Err(format!(
            "figures: the figure under key {n} says it is figure {}",
            fig.figure
        ));
    }
    match fig
        .branches
        .iter()
        .flat_map(|b| b.points.iter().map(move |p| (b, p)))
        .find(|(_, p)| !p.omega.is_finite())
    {
        Some(bad) => Err(format!(
            "figures: figure {n}, branch {}: omega = {} is not a finite number",
            bad.0.label, bad.1.omega
        )),
        None => Ok(()),
    }
}

/// A stored sweep must have settings a sweep could run with and finite ω at every step and
/// jump (the notebook draws and navigates by them).
///
/// The range is stored low to high, as `stickwhirl sweep` refuses any other: `from > to`
/// in a file is refused, not swapped (the direction is `direction`'s business), and so is
/// a range past [`OMEGA_LIMIT`] or a step or jump outside [0, OMEGA_LIMIT].
pub fn check_sweep(sw: &crate::sweep::Sweep) -> Result<(), String> {
    sweep_problem(sw).map_err(|(_, m)| m)
}

/// [`check_sweep`], naming the key whose line is reported.
fn sweep_problem(sw: &crate::sweep::Sweep) -> Result<(), Located> {
    let settings = |m: String| (vec!["sweep", "settings"], m);
    let st = &sw.settings;
    st.validate()
        .map_err(|e| settings(format!("sweep.settings: {e}")))?;
    if st.from >= st.to {
        return Err((
            vec!["sweep", "settings", "from"],
            format!(
                "sweep.settings: from = {} is not below to = {}: a stored sweep gives its range \
             low to high (direction says which way it was swept)",
                crate::model::shown(st.from),
                crate::model::shown(st.to)
            ),
        ));
    }
    if st.to > OMEGA_LIMIT {
        return Err((
            vec!["sweep", "settings", "to"],
            format!(
                "sweep.settings: to = {} must be at most {OMEGA_LIMIT}",
                crate::model::shown(st.to)
            ),
        ));
    }
    if let Some(bad) = sw
        .steps
        .iter()
        .find(|p| !p.end_state.iter().all(|v| v.is_finite()))
    {
        return Err((
            vec!["sweep", "steps"],
            format!(
                "sweep: the step at omega = {} ends in a state that is not finite",
                crate::model::shown(bad.omega)
            ),
        ));
    }
    let steps = sw.steps.iter().map(|p| p.omega);
    let jumps = sw.jumps.iter().flat_map(|j| [j.omega, j.omega_before]);
    match steps
        .chain(jumps)
        .find(|w| !(w.is_finite() && (0.0..=OMEGA_LIMIT).contains(w)))
    {
        Some(bad) => Err((
            vec!["sweep"],
            format!(
                "sweep: omega = {} is not a finite number in [0, {OMEGA_LIMIT}]",
                crate::model::shown(bad)
            ),
        )),
        None => Ok(()),
    }
}

/// Read a session file through the input gate ([`gate::read_text`]): a regular file of
/// at most [`MAX_FILE_BYTES`], then [`parse`].
pub fn load(path: &Path) -> Result<Session, SessionError> {
    load_stamped(path).map(|(s, _)| s)
}

/// The folder of a file, `.` for a bare name.
pub(crate) fn folder_of(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// Remove the temporary files (`.NAME.tmp-PID`) that saves killed between write and
/// rename left in `dir`: only regular files of processes that no longer run (a live pid
/// may be saving right now). Returns what was removed.
pub fn remove_stale_temporaries(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut removed = Vec::new();
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(pid) = temporary_pid(&name) else {
            continue;
        };
        let regular = entry.file_type().is_ok_and(|t| t.is_file());
        if regular && !process_runs(pid) && std::fs::remove_file(entry.path()).is_ok() {
            removed.push(entry.path());
        }
    }
    removed
}

/// The pid in a temporary file's name `.NAME.tmp-PID`.
fn temporary_pid(name: &str) -> Option<i32> {
    let (head, pid) = name.rsplit_once(TMP_MARK)?;
    let digits = !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit());
    (name.starts_with('.') && head.len() > 1 && digits)
        .then(|| pid.parse().ok())
        .flatten()
}

/// Whether process `pid` runs on this machine (signal 0 checks without sending).
pub fn process_runs(pid: i32) -> bool {
    if pid <= 0 {
        return false;
    }
    // SAFETY: kill with signal 0 only checks that the process exists.
    let r = unsafe { libc::kill(pid, 0) };
    r == 0 || std::io::Error::last_os_error().raw_os_error() == Some(libc::EPERM)
}

/// The session's YAML if a load would accept it: a file the program writes but then
/// refuses to reopen would lose the work in it, so one past the caps is not written.
pub(crate) fn yaml_to_write(session: &Session, path: &Path) -> Result<String, SessionError> {
    let text = session.to_yaml()?;
    let too_big = |message: String| SessionError::Invalid {
        path: path.to_owned(),
        line: None,
        message,
    };
    if text.len() as u64 > MAX_FILE_BYTES {
        return Err(too_big(format!(
            "not written: the session is {} bytes, more than the {MAX_FILE_BYTES} a load accepts",
            text.len()
        )));
    }
    gate::check_shape(&text, MAX_NESTING, MAX_TOKENS).map_err(|r| match r {
        gate::Refusal::Invalid { message, .. } => too_big(format!("not written: {message}")),
        gate::Refusal::Io(error) => SessionError::Write {
            path: path.to_owned(),
            error,
        },
    })?;
    Ok(text)
}

/// Write the session to `path` atomically.
pub fn save(session: &Session, path: &Path) -> Result<(), SessionError> {
    let text = yaml_to_write(session, path)?;
    write_atomically(path, text.as_bytes()).map_err(|error| SessionError::Write {
        path: path.to_owned(),
        error,
    })
}

/// Write a file atomically: a temporary sibling is written and synced, then renamed over
/// the target, so a reader (or a crash) never sees half a file. A target that exists and
/// is not a regular file (`/dev/stdout`, `/dev/full`, a FIFO) is written in place: a
/// rename would replace the device node itself with a file.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    if let Ok(meta) = std::fs::metadata(path)
        && !meta.is_file()
    {
        if meta.is_dir() {
            return Err(std::io::Error::new(
                std::io::ErrorKind::IsADirectory,
                "is a folder",
            ));
        }
        let mut f = std::fs::OpenOptions::new().write(true).open(path)?;
        return f.write_all(bytes).and_then(|()| f.flush());
    }
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "file".into());
    let tmp = dir.join(format!(".{name}{TMP_MARK}{}", std::process::id()));
    let written = std::fs::File::create(&tmp).and_then(|mut f| {
        f.write_all(bytes)?;
        f.sync_all()
    });
    // A failed write (a full disk) or rename leaves no temporary file behind.
    written
        .and_then(|()| std::fs::rename(&tmp, path))
        .inspect_err(|_| {
            let _ = std::fs::remove_file(&tmp);
        })
}

/// The temporary sibling of a save: `.NAME.tmp-PID`.
const TMP_MARK: &str = ".tmp-";
