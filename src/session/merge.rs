//! Merging the notebook of a session with the same file as another program left it on
//! disk: every note and bookmark of either side is kept, none twice.

use super::Session;

/// What a merge took from the file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Merged {
    pub notes: usize,
    pub bookmarks: usize,
    /// The file had other parameters or continuation settings; this notebook's are kept
    /// (its figures belong to them).
    pub params_differ: bool,
}

/// `ours` with every note and bookmark of `theirs` that `ours` lacks, all in time order
/// (a stable sort on the ISO 8601 stamps, so entries of one time keep their order).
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
    out.notes.sort_by(|a, b| a.time.cmp(&b.time));
    out.bookmarks.sort_by(|a, b| a.time.cmp(&b.time));
    (out, merged)
}
