//! Saves that could lose someone's work ask first (issue 12): the file changed on disk
//! since the notebook read it (merge the notes, save as, or overwrite), save-as onto
//! another existing file, a shipped session wherever it was copied. Driven through the
//! real `update` and runtime (`dispatch`) on files in a temporary folder; the two-process
//! cases (locks) are in tests/pty.rs.

use ratatui::crossterm::event::KeyCode;
use std::path::{Path, PathBuf};
use stickwhirl::session::{self, Note, Session};
use stickwhirl::tui::app::{App, Conflict, Mode};
use stickwhirl::tui::effects::{dispatch, startup};
use stickwhirl::tui::theme::{Depth, Theme};
use stickwhirl::tui::worker::Worker;

const PLAIN: Theme = Theme { depth: Depth::None };

#[path = "common/keys.rs"]
mod keys;
use keys::{code, press};

fn add_note(app: &mut App, w: &mut Worker, text: &str) {
    press(app, w, "a");
    press(app, w, text);
    dispatch(app, w, code(KeyCode::Enter));
}

/// Type a path into the open prompt, replacing its suggestion.
fn answer(app: &mut App, w: &mut Worker, text: &str) {
    let Mode::Prompt(p) = &app.mode else {
        panic!("no prompt: {:?}", app.mode)
    };
    for _ in 0..p.input.chars().count() {
        dispatch(app, w, code(KeyCode::Backspace));
    }
    press(app, w, text);
    dispatch(app, w, code(KeyCode::Enter));
}

fn note(time: &str, text: &str) -> Note {
    Note {
        time: time.into(),
        text: text.into(),
        point: None,
    }
}

fn texts(s: &Session) -> Vec<String> {
    s.notes.iter().map(|n| n.text.clone()).collect()
}

/// A session file in a fresh folder, opened in a notebook.
fn opened(name: &str) -> (tempfile::TempDir, PathBuf, App) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    session::save(&Session::leine2002(), &path).unwrap();
    let (app, _) = startup(Some(path.clone()), PLAIN);
    assert_eq!(app.mode, Mode::Normal, "{:?}", app.status);
    (dir, path, app)
}

/// Another program writes the file: the notebook's session plus a note of its own.
fn written_elsewhere(path: &Path, text: &str) {
    let mut s = session::load(path).unwrap();
    s.notes.push(note("2001-01-01T00:00:00Z", text));
    session::save(&s, path).unwrap();
}

#[test]
fn a_file_changed_on_disk_asks_and_merge_keeps_every_note_of_both() {
    let (_dir, path, mut a) = opened("work.yaml");
    let mut w = Worker::new();
    add_note(&mut a, &mut w, "mine");
    written_elsewhere(&path, "theirs");
    press(&mut a, &mut w, "s");
    let Mode::Conflict(Conflict::Changed { when, .. }) = &a.mode else {
        panic!("{:?}", a.mode)
    };
    assert!(when.ends_with('Z'), "the time of the change: {when}");
    assert_eq!(
        texts(&session::load(&path).unwrap()),
        ["theirs"],
        "nothing written before the answer"
    );
    press(&mut a, &mut w, "m");
    let on_disk = session::load(&path).unwrap();
    // In time order: the other program's note is older.
    assert_eq!(texts(&on_disk), ["theirs", "mine"]);
    assert_eq!(
        texts(&a.session),
        ["theirs", "mine"],
        "the notebook shows both"
    );
    assert!(!a.dirty, "{:?}", a.status);
    assert!(
        a.status.1.contains("1 notes and 0 bookmarks"),
        "{}",
        a.status.1
    );
    // The merged file is now the one the notebook knows: the next save does not ask.
    add_note(&mut a, &mut w, "later");
    press(&mut a, &mut w, "s");
    assert_eq!(a.mode, Mode::Normal, "{:?}", a.status);
    assert_eq!(
        texts(&session::load(&path).unwrap()),
        ["theirs", "mine", "later"]
    );
}

#[test]
fn overwrite_replaces_and_esc_leaves_the_file_as_it_is() {
    let (_dir, path, mut a) = opened("work.yaml");
    let mut w = Worker::new();
    add_note(&mut a, &mut w, "mine");
    written_elsewhere(&path, "theirs");
    press(&mut a, &mut w, "s");
    dispatch(&mut a, &mut w, code(KeyCode::Esc));
    assert_eq!(a.mode, Mode::Normal);
    assert!(
        a.dirty && a.status.1.contains("not saved"),
        "{:?}",
        a.status
    );
    assert_eq!(texts(&session::load(&path).unwrap()), ["theirs"]);
    press(&mut a, &mut w, "so");
    assert_eq!(
        texts(&session::load(&path).unwrap()),
        ["mine"],
        "the user said so"
    );
    assert!(!a.dirty);
}

#[test]
fn save_as_from_the_question_writes_a_copy_and_leaves_the_file() {
    let (dir, path, mut a) = opened("work.yaml");
    let mut w = Worker::new();
    add_note(&mut a, &mut w, "mine");
    written_elsewhere(&path, "theirs");
    press(&mut a, &mut w, "sw");
    let Mode::Prompt(p) = &a.mode else {
        panic!("{:?}", a.mode)
    };
    assert!(p.input.ends_with("work-copy.yaml"), "{}", p.input);
    dispatch(&mut a, &mut w, code(KeyCode::Enter));
    let copy = dir.path().join("work-copy.yaml");
    assert_eq!(texts(&session::load(&copy).unwrap()), ["mine"]);
    assert_eq!(texts(&session::load(&path).unwrap()), ["theirs"]);
    assert_eq!(a.path.as_deref(), Some(copy.as_path()));
}

#[test]
fn save_and_quit_does_not_quit_while_the_save_asks() {
    let (_dir, path, mut a) = opened("work.yaml");
    let mut w = Worker::new();
    add_note(&mut a, &mut w, "mine");
    written_elsewhere(&path, "theirs");
    press(&mut a, &mut w, "qs");
    assert!(!a.quit, "quit before the answer would lose the note");
    assert!(matches!(a.mode, Mode::Conflict(_)), "{:?}", a.mode);
    press(&mut a, &mut w, "m");
    assert_eq!(texts(&session::load(&path).unwrap()), ["theirs", "mine"]);
}

#[test]
fn a_file_created_meanwhile_where_there_was_none_asks_too() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("new.yaml");
    let (mut a, _) = startup(Some(path.clone()), PLAIN);
    let mut w = Worker::new();
    add_note(&mut a, &mut w, "mine");
    let mut other = Session::leine2002();
    other.notes.push(note("2001-01-01T00:00:00Z", "theirs"));
    session::save(&other, &path).unwrap();
    press(&mut a, &mut w, "s");
    assert!(
        matches!(a.mode, Mode::Conflict(Conflict::Changed { .. })),
        "{:?}",
        a.mode
    );
    press(&mut a, &mut w, "m");
    assert_eq!(texts(&session::load(&path).unwrap()), ["theirs", "mine"]);
}

#[test]
fn a_merge_never_writes_over_a_file_that_no_longer_loads() {
    let (_dir, path, mut a) = opened("work.yaml");
    let mut w = Worker::new();
    add_note(&mut a, &mut w, "mine");
    std::fs::write(&path, "schema_version: 2\nname: [broken\n").unwrap();
    press(&mut a, &mut w, "sm");
    assert!(a.status.1.contains("not merged"), "{:?}", a.status);
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        "schema_version: 2\nname: [broken\n"
    );
    assert!(a.dirty);
}

#[test]
fn save_as_onto_another_existing_file_asks() {
    let (dir, _path, mut a) = opened("work.yaml");
    let mut w = Worker::new();
    let other = dir.path().join("other.yaml");
    std::fs::write(&other, "precious\n").unwrap();
    add_note(&mut a, &mut w, "mine");
    press(&mut a, &mut w, "w");
    answer(&mut a, &mut w, other.to_str().unwrap());
    assert_eq!(a.mode, Mode::ConfirmOverwrite(other.clone()));
    press(&mut a, &mut w, "n");
    assert_eq!(std::fs::read_to_string(&other).unwrap(), "precious\n");
    assert!(a.dirty);
    press(&mut a, &mut w, "w");
    answer(&mut a, &mut w, other.to_str().unwrap());
    press(&mut a, &mut w, "y");
    assert_eq!(texts(&session::load(&other).unwrap()), ["mine"]);
    assert_eq!(a.path.as_deref(), Some(other.as_path()));
    // A new name does not ask.
    let fresh = dir.path().join("fresh.yaml");
    press(&mut a, &mut w, "w");
    answer(&mut a, &mut w, fresh.to_str().unwrap());
    assert_eq!(a.mode, Mode::Normal, "{:?}", a.status);
    assert!(fresh.exists());
}

/// The shipped-session guard is the file's `shipped: true`, not where it lies: a copy
/// elsewhere is protected from `s` as the original is, and what the notebook writes is
/// the user's own (no marker).
#[test]
fn a_copy_of_a_shipped_session_anywhere_is_never_written_by_s() {
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("sessions/leine2002.yaml");
    let dir = tempfile::tempdir().unwrap();
    let copy = dir.path().join("leine2002.yaml");
    std::fs::copy(&shipped, &copy).unwrap();
    let before = std::fs::read_to_string(&copy).unwrap();
    let (mut a, _) = startup(Some(copy.clone()), PLAIN);
    assert!(a.template);
    assert!(
        !session::lock::path_for(&copy).exists(),
        "a template is not locked"
    );
    let mut w = Worker::new();
    add_note(&mut a, &mut w, "mine");
    press(&mut a, &mut w, "s");
    let Mode::Prompt(p) = &a.mode else {
        panic!("{:?}", a.mode)
    };
    assert!(p.input.ends_with("leine2002-notebook.yaml"), "{}", p.input);
    assert!(a.status.1.contains("shipped session"), "{}", a.status.1);
    // Typing its own name into the prompt is refused, with the reason.
    answer(&mut a, &mut w, copy.to_str().unwrap());
    assert!(a.status.1.contains("shipped: true"), "{}", a.status.1);
    assert_eq!(std::fs::read_to_string(&copy).unwrap(), before);
    // Saved under a new name: the user's own file, which s then writes.
    let own = dir.path().join("mine.yaml");
    press(&mut a, &mut w, "w");
    answer(&mut a, &mut w, own.to_str().unwrap());
    let text = std::fs::read_to_string(&own).unwrap();
    assert!(!text.contains("shipped"), "{text}");
    assert!(!a.template);
    add_note(&mut a, &mut w, "more");
    press(&mut a, &mut w, "s");
    assert_eq!(a.mode, Mode::Normal, "{:?}", a.status);
    assert_eq!(texts(&session::load(&own).unwrap()), ["mine", "more"]);
    assert_eq!(std::fs::read_to_string(&copy).unwrap(), before);
}

#[test]
fn merge_keeps_every_note_and_bookmark_of_both_sides_once() {
    let mut ours = Session::leine2002();
    let mut theirs = Session::leine2002();
    let shared = note("2026-01-01T00:00:00Z", "both have it");
    ours.notes = vec![shared.clone(), note("2026-01-03T00:00:00Z", "ours")];
    theirs.notes = vec![shared, note("2026-01-02T00:00:00Z", "theirs")];
    theirs.bookmarks.push(session::Bookmark {
        time: "2026-01-02T00:00:00Z".into(),
        point: session::PointRef {
            figure: 6,
            branch: "e1".into(),
            index: 3,
            omega: 0.5,
        },
    });
    theirs.params = theirs.params.with("T0", 0.3).unwrap();
    let (m, took) = session::merge_notes(&ours, &theirs);
    assert_eq!(texts(&m), ["both have it", "theirs", "ours"]);
    assert_eq!(m.bookmarks, theirs.bookmarks);
    assert_eq!((took.notes, took.bookmarks), (1, 1));
    assert!(took.params_differ);
    assert_eq!(m.params, ours.params, "the notebook's parameters are kept");
    // Merging again adds nothing.
    let (again, took) = session::merge_notes(&m, &theirs);
    assert_eq!(again, m);
    assert_eq!((took.notes, took.bookmarks), (0, 0));
}

#[path = "common/handmade_curve.rs"]
mod handmade_curve;

/// A curve stored in the file meanwhile (`curve --session`) is kept by a merge; of one
/// computation on both sides the notebook's is kept, once.
#[test]
fn merge_keeps_the_curves_of_both_sides_once() {
    let mut ours = Session::leine2002();
    let mut theirs = Session::leine2002();
    ours.curves = vec![handmade_curve::hopf_c()];
    let mut recomputed = handmade_curve::hopf_c();
    recomputed.omega_at_to = Some(2.5);
    theirs.curves = vec![recomputed, handmade_curve::boundary_f()];
    let (m, took) = session::merge_notes(&ours, &theirs);
    assert_eq!(took.curves, 1);
    assert_eq!(
        m.curves,
        vec![handmade_curve::hopf_c(), handmade_curve::boundary_f()]
    );
    let (again, took) = session::merge_notes(&m, &theirs);
    assert_eq!((again, took.curves), (m, 0));
}

#[test]
fn a_stamp_tells_a_changed_content_from_a_touched_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.yaml");
    assert_eq!(session::stamp(&path).unwrap(), None, "no file");
    let written = session::save_stamped(&Session::leine2002(), &path).unwrap();
    let (_, read) = session::load_stamped(&path).unwrap();
    assert!(written.same_content(&read));
    // Same length, one byte different: still a change.
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replacen("leine2002", "leine2003", 1);
    std::fs::write(&path, &text).unwrap();
    let now = session::stamp(&path).unwrap().unwrap();
    assert_eq!(now.len, written.len);
    assert!(!written.same_content(&now));
    // Rewritten with the same bytes (a newer time): nothing to lose, no change.
    std::fs::write(&path, session::Session::leine2002().to_yaml().unwrap()).unwrap();
    assert!(written.same_content(&session::stamp(&path).unwrap().unwrap()));
}

/// Two notebooks never share an autosave, and recovery offers the right one: the
/// autosave of a read-only notebook that no longer runs (`NAME.autosave-PID.yaml`) is
/// offered on the next open when it is newer than the file; one of a live notebook is
/// not (it is still that notebook's).
#[test]
fn the_autosave_of_a_dead_read_only_notebook_is_offered_and_a_live_ones_is_not() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("work.yaml");
    session::save(&Session::leine2002(), &path).unwrap();
    let mut gone = std::process::Command::new("true").spawn().unwrap();
    let dead = gone.id();
    gone.wait().unwrap();
    let mut unsaved = Session::leine2002();
    unsaved
        .notes
        .push(note("2030-01-01T00:00:00Z", "kept by the reader"));
    std::thread::sleep(std::time::Duration::from_millis(20));
    let live = dir.path().join("work.autosave-1.yaml");
    session::save(&unsaved, &live).unwrap();
    let (app, _) = startup(Some(path.clone()), PLAIN);
    assert_eq!(
        app.mode,
        Mode::Normal,
        "pid 1 runs: its autosave is its own"
    );
    let dead_auto = dir.path().join(format!("work.autosave-{dead}.yaml"));
    session::save(&unsaved, &dead_auto).unwrap();
    let (app, _) = startup(Some(path), PLAIN);
    assert_eq!(app.mode, Mode::Recover(dead_auto));
}
