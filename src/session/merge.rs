//! Merging the notebook of a session with the same file as another program left it on
//! disk: every note, bookmark and two-parameter curve of either side is kept, none twice.

use super::Session;

/// What a merge took from the file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Merged {
    pub notes: usize,
    pub bookmarks: usize,
    /// Curves of the file that this notebook lacked (`curve --session` run meanwhile).
    pub curves: usize,
    /// The file had other parameters or continuation settings; this notebook's are kept
    /// (its figures belong to them).
    pub params_differ: bool,
}

/// `ours` with every note and bookmark of `theirs` that `ours` lacks, all in time order
/// (a stable sort on the ISO 8601 stamps, so entries of one time keep their order), and
/// every curve of `theirs` of a computation `ours` lacks (a curve carries the parameters
/// it was followed at, so it never depends on ours; of one computation, ours is kept).
/// Everything else — parameters, figures, sweep, view — is ours: the figures belong to
/// our parameters, and a note never depends on them.
pub fn merge_notes(ours: &Session, theirs: &Session) -> (Session, Merged) {
    let mut out = ours.clone();
    let mut merged = Merged {
        params_differ: ours.params != theirs.params || ours.continuation != theirs.continuation,
        ..Merged::default()
    };
    for n in &theirs.notes {
        if !out.notes.contains(n) {
            out.notes.push(n.clone());
            merged.notes += 1;
        }
    }
    for b in &theirs.bookmarks {
        if !out.bookmarks.contains(b) {
            out.bookmarks.push(b.clone());
            merged.bookmarks += 1;
        }
    }
    for c in &theirs.curves {
        if !out.curves.iter().any(|o| o.same_request(c)) {
            out.curves.push(c.clone());
            merged.curves += 1;
        }
    }
    out.notes.sort_by(|a, b| a.time.cmp(&b.time));
    out.bookmarks.sort_by(|a, b| a.time.cmp(&b.time));
    (out, merged)
}
