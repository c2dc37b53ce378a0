//! The notebook without a terminal: key sequences drive the state through the real
//! `update` and runtime (`dispatch`), and `TestBackend` renders the views for snapshots.

use insta::assert_snapshot;
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use std::path::Path;
use std::sync::OnceLock;
use stickwhirl::diagram::Watch;
use stickwhirl::diagram::{Figure, compute_figure};
use stickwhirl::model::Params;
use stickwhirl::session::{self, Projection, Session};
use stickwhirl::sweep::Direction;
use stickwhirl::tui::action::{Effect, Msg};
use stickwhirl::tui::app::{App, Mode};
use stickwhirl::tui::effects::{autosave_if_due, dispatch, startup};
use stickwhirl::tui::theme::{Depth, Theme};
use stickwhirl::tui::worker::Worker;

#[path = "common/handmade_sweep.rs"]
mod handmade_sweep;

#[path = "common/handmade_curve.rs"]
mod handmade_curve;

const PLAIN: Theme = Theme { depth: Depth::None };

fn figure(n: u32) -> Figure {
    static FIGS: OnceLock<Vec<(u32, Figure)>> = OnceLock::new();
    let figs = FIGS.get_or_init(|| {
        [6, 7, 8]
            .iter()
            .map(|&n| {
                let f = compute_figure(n, &Params::leine2002(), 6.0, &Watch::default()).unwrap();
                (n, f)
            })
            .collect()
    });
    figs.iter().find(|f| f.0 == n).unwrap().1.clone()
}

/// The paper's session with Figs. 6 and 8 stored.
fn session() -> Session {
    let mut s = Session::leine2002();
    s.figures.insert(6, figure(6));
    s.figures.insert(8, figure(8));
    s
}

fn app() -> App {
    App::with_session(session(), None, PLAIN)
}

#[path = "common/keys.rs"]
mod keys;
use keys::{code, key, press};

fn screen(app: &App, w: u16, h: u16) -> String {
    let mut t = Terminal::new(TestBackend::new(w, h)).unwrap();
    t.draw(|f| stickwhirl::tui::view::draw(f, app)).unwrap();
    let buf = t.backend().buffer().clone();
    let mut s = String::new();
    for y in 0..h {
        for x in 0..w {
            s.push_str(buf[(x, y)].symbol());
        }
        s.push('\n');
    }
    s
}

fn tmpdir() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

#[test]
fn n_puts_the_cursor_on_the_next_bifurcation_and_the_inspector_shows_its_spectra() {
    let (mut a, mut w) = (app(), Worker::new());
    press(&mut a, &mut w, "n");
    let fig = a.shown.clone().unwrap();
    let c = a.cursor.unwrap();
    let bi = c.bifurcation.expect("on a bifurcation");
    let first = fig
        .bifurcations
        .iter()
        .map(|b| b.omega)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(fig.bifurcations[bi].omega, first);
    // The next one in ω, and back.
    press(&mut a, &mut w, "n");
    let second = a.cursor.unwrap().bifurcation.unwrap();
    assert!(fig.bifurcations[second].omega >= first);
    press(&mut a, &mut w, "N");
    assert_eq!(a.cursor.unwrap().bifurcation, Some(bi));
    // A discontinuous one: the inspector lists the values before and after and the q of
    // the crossing along the jump path.
    let disc = fig
        .bifurcations
        .iter()
        .position(|b| b.discontinuous && b.before.is_some())
        .unwrap();
    while a.cursor.unwrap().bifurcation != Some(disc) {
        press(&mut a, &mut w, "n");
    }
    let s = screen(&a, 120, 40);
    let bif = &fig.bifurcations[disc];
    assert!(s.contains(&format!(" {} ", bif.label)), "{s}");
    // Fig. 6 has equilibria only: the lists are eigenvalues, and the jump path is that of
    // the Jacobians.
    assert!(
        s.contains("eigenvalues before (×):") && s.contains("eigenvalues after (+):"),
        "{s}"
    );
    let cross = &bif.jump_path.as_ref().unwrap().crossings[0];
    assert!(s.contains("jump (1−q)J₋+qJ₊, crossings:"), "{s}");
    assert!(
        s.contains(&format!(" q = {:.4}: {:+} unstable", cross.q, cross.change)),
        "{s}"
    );
    // Moving along the branch leaves the bifurcation.
    press(&mut a, &mut w, "l");
    assert_eq!(a.cursor.unwrap().bifurcation, None);
}

#[test]
fn a_periodic_solution_shows_its_phases_and_floquet_multipliers_on_the_unit_circle() {
    let mut s = session();
    s.figures.insert(7, figure(7));
    let (mut a, mut w) = (App::with_session(s, None, PLAIN), Worker::new());
    press(&mut a, &mut w, "2");
    let fig = a.shown.clone().unwrap();
    let p1 = fig.branches.iter().position(|b| b.label == "p1").unwrap();
    while a.cursor.unwrap().branch != p1 {
        press(&mut a, &mut w, "]");
    }
    press(&mut a, &mut w, "l");
    let sc = screen(&a, 100, 40);
    assert!(
        sc.contains("periodic, stable") || sc.contains("periodic, unstable"),
        "{sc}"
    );
    assert!(sc.contains("phases: stick"), "{sc}");
    assert!(
        sc.contains("Floquet multipliers") && sc.contains("unit circle"),
        "{sc}"
    );
}

#[test]
fn arrows_and_brackets_move_along_and_across_branches() {
    let (mut a, mut w) = (app(), Worker::new());
    let c0 = a.cursor.unwrap();
    press(&mut a, &mut w, "lll");
    assert_eq!(a.cursor.unwrap().point, c0.point + 3);
    dispatch(&mut a, &mut w, code(KeyCode::Left));
    assert_eq!(a.cursor.unwrap().point, c0.point + 2);
    press(&mut a, &mut w, "h".repeat(10).as_str());
    assert_eq!(a.cursor.unwrap().point, 0, "stops at the branch end");
    press(&mut a, &mut w, "]");
    assert_eq!(
        a.cursor.unwrap().branch,
        (c0.branch + 1) % a.shown.as_ref().unwrap().branches.len()
    );
    press(&mut a, &mut w, "[");
    assert_eq!(a.cursor.unwrap().branch, c0.branch);
}

#[test]
fn zoom_pan_reset_and_figure_switching() {
    let (mut a, mut w) = (app(), Worker::new());
    press(&mut a, &mut w, "+");
    let z = a.zoom.unwrap();
    press(&mut a, &mut w, "L");
    let p = a.zoom.unwrap();
    assert!(p[0] > z[0] && (p[1] - p[0] - (z[1] - z[0])).abs() < 1e-12);
    dispatch(
        &mut a,
        &mut w,
        Msg::Key(KeyEvent::new(KeyCode::Up, KeyModifiers::SHIFT)),
    );
    assert!(a.zoom.unwrap()[2] > p[2]);
    press(&mut a, &mut w, "0");
    assert_eq!(a.zoom, None);
    // Zoomed in, the view follows the cursor to a bifurcation outside it.
    press(&mut a, &mut w, "++++");
    let before = a.zoom.unwrap();
    press(&mut a, &mut w, "nnn");
    let z = a.zoom.unwrap();
    let f = a.shown.as_ref().unwrap();
    let c = a.cursor.unwrap();
    let p = &f.branches[c.branch].points[c.point];
    assert!(p.omega >= z[0] && p.omega <= z[1], "{z:?} {}", p.omega);
    assert!(
        ((z[1] - z[0]) - (before[1] - before[0])).abs() < 1e-9,
        "same size"
    );
    press(&mut a, &mut w, "0");
    press(&mut a, &mut w, "3");
    assert_eq!(a.figure, 8);
    assert_eq!(a.shown.as_ref().unwrap().figure, 8);
    // Fig. 7 is not stored: switching asks the worker; the first frame says so at once.
    press(&mut a, &mut w, "2");
    assert_eq!(a.figure, 7);
    assert!(a.job.is_some() && a.shown.is_none());
    assert!(screen(&a, 80, 24).contains("computing Fig. 7"));
    press(&mut a, &mut w, "1");
    assert_eq!(a.figure, 6);
    dispatch(&mut a, &mut w, code(KeyCode::Esc));
    let done = w.wait(std::time::Duration::from_secs(30)).unwrap();
    dispatch(&mut a, &mut w, done);
    assert!(a.job.is_none());
}

#[test]
fn projections_cycle_and_the_period_drops_equilibria() {
    let (mut a, mut w) = (app(), Worker::new());
    let n = a.shown.as_ref().unwrap().branches.len();
    press(&mut a, &mut w, "v");
    assert_eq!(a.projection, Projection::Radius);
    assert_eq!(a.shown.as_ref().unwrap().branches.len(), n);
    press(&mut a, &mut w, "vv");
    assert_eq!(a.projection, Projection::Period);
    assert!(
        a.shown.as_ref().unwrap().branches.is_empty(),
        "Fig. 6 has only equilibria"
    );
    assert!(screen(&a, 80, 24).contains("No solution of this figure"));
    press(&mut a, &mut w, "vv");
    assert_eq!(a.projection, Projection::Figure);
}

#[test]
fn a_note_is_attached_to_the_point_under_the_cursor_and_a_bookmark_jumps_back() {
    let (mut a, mut w) = (app(), Worker::new());
    press(&mut a, &mut w, "nl");
    let here = a.cursor_ref().unwrap();
    press(&mut a, &mut w, "a");
    assert!(matches!(a.mode, Mode::Prompt(_)));
    press(&mut a, &mut w, "e2 turns here");
    dispatch(&mut a, &mut w, code(KeyCode::Enter));
    let note = a.session.notes.last().unwrap();
    assert_eq!(note.text, "e2 turns here");
    assert_eq!(note.point.as_ref(), Some(&here));
    assert!(note.time.ends_with('Z') && a.dirty);
    press(&mut a, &mut w, "b");
    assert_eq!(a.session.bookmarks[0].point, here);
    // Go elsewhere, then back through the notebook list (its second entry, the bookmark).
    press(&mut a, &mut w, "3]");
    assert_ne!(a.cursor_ref(), Some(here.clone()));
    dispatch(&mut a, &mut w, code(KeyCode::Tab));
    assert!(matches!(a.mode, Mode::Notebook(0)));
    assert!(screen(&a, 100, 30).contains("e2 turns here"));
    press(&mut a, &mut w, "j");
    dispatch(&mut a, &mut w, code(KeyCode::Enter));
    assert_eq!(a.figure, 6);
    assert_eq!(a.cursor_ref(), Some(here));
}

/// A note typed while the figure is still computing (as in a notebook just opened): the
/// user is told it was added beside the gauge, and the figure's arrival does not take that
/// word back (it used to replace it with "Fig. 6 computed"; tests/pty.rs's two notebooks
/// saw it when the second one's Fig. 6 was slower than the keys).
#[test]
fn a_note_added_while_a_figure_computes_is_kept_and_still_told_when_it_arrives() {
    let mut a = App::with_session(Session::leine2002(), None, PLAIN);
    let mut w = Worker::new();
    dispatch(
        &mut a,
        &mut w,
        Msg::Started(stickwhirl::tui::app::Job {
            id: 1,
            what: "computing Fig. 6".into(),
            figure: 6,
            points: 0,
            expected: 350,
            unit: "points",
            seconds: 0.0,
            branches: Vec::new(),
        }),
    );
    press(&mut a, &mut w, "a");
    press(&mut a, &mut w, "from B");
    dispatch(&mut a, &mut w, code(KeyCode::Enter));
    assert!(a.dirty && a.session.notes.last().unwrap().text == "from B");
    let sc = screen(&a, 80, 24);
    assert!(
        sc.contains("note added") && sc.contains("Esc cancels"),
        "told beside the gauge:\n{sc}"
    );
    let computed = Msg::Computed {
        id: 1,
        figure: 6,
        result: Ok(figure(6)),
        points: 349,
        seconds: 0.0,
    };
    dispatch(&mut a, &mut w, computed);
    assert!(a.job.is_none() && a.session.figures.contains_key(&6));
    assert_eq!(a.session.notes.last().unwrap().text, "from B");
    assert!(a.dirty, "the note is still unsaved work");
    let status = &a.status.1;
    assert!(
        status.starts_with("note added") && status.contains("Fig. 6 computed"),
        "{status}"
    );
    assert!(screen(&a, 80, 24).contains("note added"));
    // Nothing said while a job runs: its end says only its own word, as before.
    press(&mut a, &mut w, "r");
    let job = a.job.as_ref().unwrap().id;
    let Some(done @ Msg::Computed { .. }) = w.wait(std::time::Duration::from_secs(30)) else {
        panic!("Fig. 6 recomputed")
    };
    assert!(matches!(done, Msg::Computed { id, .. } if id == job));
    dispatch(&mut a, &mut w, done);
    assert!(a.status.1.starts_with("Fig. 6 computed"), "{}", a.status.1);
}
#[test]
fn the_parameter_editor_refuses_bad_values_with_the_reason_and_applies_good_ones() {
    let (mut a, mut w) = (app(), Worker::new());
    press(&mut a, &mut w, "p");
    let Mode::Params(e) = &a.mode else { panic!() };
    assert_eq!(e.input, "1", "m of Appendix C");
    dispatch(&mut a, &mut w, code(KeyCode::Backspace));
    press(&mut a, &mut w, "-2");
    let Mode::Params(e) = &a.mode else { panic!() };
    assert_eq!(e.error.as_deref(), Some("parameter `m` = -2 must be > 0"));
    assert!(screen(&a, 80, 24).contains("refused: parameter `m` = -2 must be > 0"));
    dispatch(&mut a, &mut w, code(KeyCode::Enter));
    let Mode::Params(e) = &a.mode else { panic!() };
    assert_eq!((e.selected, e.params.m), (0, 1.0), "refused: not applied");
    for _ in 0..2 {
        dispatch(&mut a, &mut w, code(KeyCode::Backspace));
    }
    press(&mut a, &mut w, "x");
    let Mode::Params(e) = &a.mode else { panic!() };
    assert_eq!(e.error.as_deref(), Some("`x` is not a number"));
    dispatch(&mut a, &mut w, code(KeyCode::Backspace));
    dispatch(&mut a, &mut w, code(KeyCode::Down));
    // c = 3: the stable-e3 variant.
    for _ in 0..3 {
        dispatch(&mut a, &mut w, code(KeyCode::Backspace));
    }
    press(&mut a, &mut w, "3");
    dispatch(&mut a, &mut w, code(KeyCode::Enter));
    dispatch(&mut a, &mut w, code(KeyCode::Esc));
    assert_eq!(a.mode, Mode::Normal);
    assert_eq!(a.session.params.c, 3.0);
    assert!(
        a.dirty && a.session.figures.is_empty(),
        "old figures dropped"
    );
    assert!(a.job.is_some(), "the shown figure is recomputed");
    let done = w.wait(std::time::Duration::from_secs(30)).unwrap();
    dispatch(&mut a, &mut w, done);
    assert!(a.session.figures.contains_key(&6) && a.shown.is_some());
}

#[test]
fn a_result_of_a_replaced_job_is_dropped() {
    let (mut a, mut w) = (app(), Worker::new());
    press(&mut a, &mut w, "2");
    let first = a.job.as_ref().unwrap().id;
    // New parameters while Fig. 7 is computing: that job is cancelled and replaced.
    press(&mut a, &mut w, "p");
    dispatch(&mut a, &mut w, code(KeyCode::Down));
    press(&mut a, &mut w, "5");
    dispatch(&mut a, &mut w, code(KeyCode::Enter));
    dispatch(&mut a, &mut w, code(KeyCode::Esc));
    let second = a.job.as_ref().unwrap().id;
    assert_ne!(first, second);
    let old = w.wait(std::time::Duration::from_secs(30)).unwrap();
    assert!(matches!(old, Msg::Computed { id, .. } if id == first));
    dispatch(&mut a, &mut w, old);
    assert_eq!(
        a.job.as_ref().map(|j| j.id),
        Some(second),
        "still waiting for the new one"
    );
    assert!(
        !a.session.figures.contains_key(&7),
        "the old parameters' figure is not stored"
    );
    let new = w.wait(std::time::Duration::from_secs(30)).unwrap();
    dispatch(&mut a, &mut w, new);
    assert!(a.job.is_none() && a.session.figures.contains_key(&7));
    assert_eq!(a.session.params.c, 0.35);
}

#[test]
fn a_figure_being_computed_is_drawn_branch_by_branch() {
    let (mut a, mut w) = (app(), Worker::new());
    press(&mut a, &mut w, "2");
    let sc = screen(&a, 80, 24);
    assert!(sc.contains("Esc cancels"), "{sc}");
    // Fig. 7's equilibrium branch is finished long before its periodic branch.
    let first = loop {
        match w.wait_any(std::time::Duration::from_secs(60)) {
            Some(m @ Msg::Branches { .. }) => break m,
            Some(Msg::Computed { .. }) => panic!("the figure finished before any branch came"),
            Some(_) => {}
            None => panic!("no branch streamed within a minute"),
        }
    };
    let Msg::Branches { branches, .. } = &first else {
        unreachable!()
    };
    let labels: Vec<String> = branches.iter().map(|b| b.label.clone()).collect();
    dispatch(&mut a, &mut w, first);
    let sc = screen(&a, 80, 24);
    assert!(sc.contains("provisional"), "{sc}");
    assert!(
        labels.iter().any(|l| sc.contains(l.as_str())),
        "a streamed branch is drawn with its label ({labels:?})\n{sc}"
    );
    let done = w.wait(std::time::Duration::from_secs(60)).unwrap();
    dispatch(&mut a, &mut w, done);
    assert!(a.session.figures.contains_key(&7));
    assert!(!screen(&a, 80, 24).contains("provisional"));
}

#[test]
fn recompute_reports_progress_and_esc_cancels() {
    let (mut a, mut w) = (app(), Worker::new());
    press(&mut a, &mut w, "4");
    assert_eq!(a.job.as_ref().unwrap().figure, 9);
    std::thread::sleep(std::time::Duration::from_millis(200));
    let (points, seconds) = w.progress().expect("a job is running");
    dispatch(&mut a, &mut w, Msg::Progress { points, seconds });
    let j = a.job.as_ref().unwrap();
    assert!(j.points == points && j.seconds > 0.0);
    assert!(screen(&a, 80, 24).contains(&format!("computing Fig. 9: {points} points")));
    press(&mut a, &mut w, "r");
    assert!(a.status.1.contains("a computation is running"));
    assert!(screen(&a, 80, 24).contains("Esc cancels"));
    dispatch(&mut a, &mut w, code(KeyCode::Esc));
    let done = w.wait(std::time::Duration::from_secs(30)).unwrap();
    dispatch(&mut a, &mut w, done);
    assert!(a.job.is_none());
    assert!(a.status.1.contains("cancelled"), "{}", a.status.1);
    assert!(!a.session.figures.contains_key(&9));
    // Recompute a stored figure: it is replaced when done.
    press(&mut a, &mut w, "1r");
    let done = w.wait(std::time::Duration::from_secs(30)).unwrap();
    dispatch(&mut a, &mut w, done);
    assert!(a.status.1.contains("Fig. 6 computed"), "{}", a.status.1);
}

#[test]
fn t_simulates_from_the_cursor_and_esc_closes_the_pane() {
    let (mut a, mut w) = (app(), Worker::new());
    press(&mut a, &mut w, "nt");
    let done = w.wait(std::time::Duration::from_secs(30)).unwrap();
    dispatch(&mut a, &mut w, done);
    let tr = a.simulation.as_ref().expect("simulated");
    assert!(
        tr.trace.t.len() > 100 && a.show_simulation,
        "{:?}",
        a.status
    );
    assert!(screen(&a, 80, 24).contains("t: "));
    dispatch(&mut a, &mut w, code(KeyCode::Esc));
    assert!(!a.show_simulation);
}

/// `c` after `t`: the simulation of a full-model point is continued into Fig. 9 in the
/// background (from the cursor's equilibrium the simulation finds no periodic attractor,
/// or Esc cancels: either way the stored figure is unchanged); a simulation of another
/// model has no motion of the full model to continue.
#[test]
fn c_continues_a_simulated_motion_into_fig_9_in_the_background() {
    let mut s = session();
    let mut nine = figure(8);
    nine.figure = 9;
    let branches = nine.branches.len();
    s.figures.insert(9, nine);
    let (mut a, mut w) = (App::with_session(s, None, PLAIN), Worker::new());
    // Fig. 6 (the Whirl Model): its simulation cannot seed the full model.
    press(&mut a, &mut w, "1nt");
    let done = w.wait(std::time::Duration::from_secs(60)).unwrap();
    dispatch(&mut a, &mut w, done);
    assert!(a.show_simulation, "{:?}", a.status);
    press(&mut a, &mut w, "c");
    assert!(a.job.is_none(), "{:?}", a.status);
    assert!(a.status.1.contains("full model"), "{:?}", a.status);
    // Fig. 9: simulate from a point, then continue from where the simulation ended.
    dispatch(&mut a, &mut w, code(KeyCode::Esc));
    press(&mut a, &mut w, "4nt");
    let done = w.wait(std::time::Duration::from_secs(60)).unwrap();
    dispatch(&mut a, &mut w, done);
    let end = a
        .simulation
        .as_ref()
        .and_then(|s| s.end)
        .expect("a full-model end state");
    assert!(end.1.iter().all(|v| v.is_finite()));
    press(&mut a, &mut w, "c");
    let job = a.job.as_ref().expect("continuing in the background");
    assert!(job.what.contains("continuing the motion"), "{}", job.what);
    dispatch(&mut a, &mut w, code(KeyCode::Esc));
    let done = w.wait(std::time::Duration::from_secs(120)).unwrap();
    dispatch(&mut a, &mut w, done);
    assert!(a.job.is_none());
    assert_eq!(
        a.session.figures[&9].branches.len(),
        branches,
        "{:?}",
        a.status
    );
}

#[test]
fn quitting_with_unsaved_changes_asks() {
    let (mut a, mut w) = (app(), Worker::new());
    press(&mut a, &mut w, "q");
    assert!(a.quit, "nothing to save: quits");
    let mut a = app();
    press(&mut a, &mut w, "bq");
    assert_eq!(a.mode, Mode::ConfirmQuit);
    assert!(screen(&a, 80, 24).contains("unsaved changes"));
    press(&mut a, &mut w, "n");
    assert!(!a.quit && a.mode == Mode::Normal);
    press(&mut a, &mut w, "qy");
    assert!(a.quit);
}

#[test]
fn save_writes_figures_notes_and_view_and_the_saved_session_reopens_the_same() {
    let dir = tmpdir();
    let path = dir.path().join("mine.yaml");
    let (mut a, mut w) = (
        App::with_session(session(), Some(path.clone()), PLAIN),
        Worker::new(),
    );
    press(&mut a, &mut w, "nnaboom");
    dispatch(&mut a, &mut w, code(KeyCode::Enter));
    let cursor = a.cursor_ref();
    press(&mut a, &mut w, "s");
    assert!(
        !a.dirty && a.status.1.starts_with("saved"),
        "{:?}",
        a.status
    );
    let back = session::load(&path).unwrap();
    assert_eq!(back.notes[0].text, "boom");
    assert_eq!(back.view.cursor, cursor);
    assert!(back.figures.contains_key(&6) && back.figures.contains_key(&8));
    let (b, first) = startup(Some(path), PLAIN);
    assert!(first.is_empty(), "stored figures open at once");
    assert_eq!(b.cursor_ref(), cursor);
    assert_eq!(b.session.notes, a.session.notes);
}

#[test]
fn a_file_that_fails_to_load_is_shown_with_line_and_reason_and_never_overwritten() {
    let dir = tmpdir();
    let bad = dir.path().join("bad.yaml");
    let text = "schema_version: 2\nname: x\nparams:\n  m: [1\n";
    std::fs::write(&bad, text).unwrap();
    let (mut a, first) = startup(Some(bad.clone()), PLAIN);
    let Mode::Message(m) = &a.mode else {
        panic!("{:?}", a.mode)
    };
    assert!(m.contains("bad.yaml") && m.contains("line"), "{m}");
    assert!(screen(&a, 80, 24).contains("bad.yaml"));
    let mut w = Worker::new();
    for e in first {
        assert_eq!(e, Effect::Compute(6));
    }
    dispatch(&mut a, &mut w, code(KeyCode::Enter));
    // s has no file to write to: it asks, and refuses the file that failed.
    press(&mut a, &mut w, "bs");
    let Mode::Prompt(_) = &a.mode else {
        panic!("{:?}", a.mode)
    };
    for _ in 0..200 {
        dispatch(&mut a, &mut w, code(KeyCode::Backspace));
    }
    press(&mut a, &mut w, bad.to_str().unwrap());
    dispatch(&mut a, &mut w, code(KeyCode::Enter));
    assert!(a.status.1.contains("is not overwritten"), "{:?}", a.status);
    assert_eq!(std::fs::read_to_string(&bad).unwrap(), text);
    // Opening it from a working session keeps the session open.
    let (mut a, mut w) = (app(), Worker::new());
    press(&mut a, &mut w, "o");
    press(&mut a, &mut w, bad.to_str().unwrap());
    dispatch(&mut a, &mut w, code(KeyCode::Enter));
    assert!(matches!(&a.mode, Mode::Message(m) if m.contains("line")));
    assert!(
        a.session.figures.contains_key(&6),
        "the old session is still open"
    );
    assert_eq!(std::fs::read_to_string(&bad).unwrap(), text);
    // The error as the user sees it (a fixed path, so the snapshot is stable).
    let shown = Path::new("sessions/broken.yaml");
    let e = session::parse(text, shown).unwrap_err().to_string();
    snap("load_error", &App::with_load_error(shown.into(), e, PLAIN));
}

#[test]
fn opening_another_session_keeps_unsaved_work_in_the_autosave() {
    let dir = tmpdir();
    let (one, two) = (dir.path().join("one.yaml"), dir.path().join("two.yaml"));
    session::save(&Session::leine2002(), &one).unwrap();
    session::save(&session(), &two).unwrap();
    let (mut a, mut w) = (
        App::with_session(session(), Some(one.clone()), PLAIN),
        Worker::new(),
    );
    press(&mut a, &mut w, "b");
    press(&mut a, &mut w, "o");
    let Mode::Prompt(p) = &a.mode else { panic!() };
    assert!(
        p.input.ends_with('/'),
        "starts in the session's folder: {}",
        p.input
    );
    press(&mut a, &mut w, "two.yaml");
    dispatch(&mut a, &mut w, code(KeyCode::Enter));
    assert_eq!(a.path.as_deref(), Some(two.as_path()));
    assert!(a.status.1.contains("unsaved changes of"), "{}", a.status.1);
    let auto = session::load(&session::autosave::path_for(&one)).unwrap();
    assert_eq!(auto.bookmarks.len(), 1);
    let (b, _) = startup(Some(one), PLAIN);
    assert!(matches!(b.mode, Mode::Recover(_)));
}

#[test]
fn a_session_file_that_does_not_exist_yet_is_created_by_a_save() {
    let dir = tmpdir();
    let path = dir.path().join("new.yaml");
    let (mut a, first) = startup(Some(path.clone()), PLAIN);
    assert_eq!(first, vec![Effect::Compute(6)]);
    assert!(a.status.1.contains("does not exist yet"), "{:?}", a.status);
    let mut w = Worker::new();
    press(&mut a, &mut w, "s");
    assert_eq!(session::load(&path).unwrap().name, "leine2002");
}

#[test]
fn a_shipped_session_is_a_template_and_a_save_asks_for_a_new_name() {
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("sessions/leine2002.yaml");
    let before = std::fs::read_to_string(&shipped).unwrap();
    let (mut a, _) = startup(Some(shipped.clone()), PLAIN);
    assert!(a.template);
    let mut w = Worker::new();
    press(&mut a, &mut w, "bs");
    let Mode::Prompt(p) = &a.mode else {
        panic!("{:?}", a.mode)
    };
    assert!(
        p.input.ends_with("sessions/leine2002-notebook.yaml"),
        "{}",
        p.input
    );
    dispatch(&mut a, &mut w, code(KeyCode::Esc));
    assert_eq!(std::fs::read_to_string(&shipped).unwrap(), before);
}

#[test]
fn notes_are_stamped_with_the_runtime_clock() {
    let (mut a, mut w) = (app(), Worker::new());
    dispatch(&mut a, &mut w, Msg::Tick("2030-01-02T03:04:05Z".into()));
    press(&mut a, &mut w, "ax");
    dispatch(&mut a, &mut w, code(KeyCode::Enter));
    press(&mut a, &mut w, "b");
    assert_eq!(a.session.notes[0].time, "2030-01-02T03:04:05Z");
    assert_eq!(a.session.bookmarks[0].time, "2030-01-02T03:04:05Z");
}

#[test]
fn the_autosave_is_offered_for_recovery_on_open() {
    let dir = tmpdir();
    let path = dir.path().join("work.yaml");
    session::save(&Session::leine2002(), &path).unwrap();
    let (mut a, mut w) = (
        App::with_session(session(), Some(path.clone()), PLAIN),
        Worker::new(),
    );
    press(&mut a, &mut w, "aunsaved idea");
    dispatch(&mut a, &mut w, code(KeyCode::Enter));
    let mut written = 0;
    std::thread::sleep(std::time::Duration::from_millis(20));
    let m = autosave_if_due(&a, &mut written).expect("due");
    dispatch(&mut a, &mut w, m);
    let auto = session::autosave::path_for(&path);
    assert_eq!(auto, dir.path().join("work.autosave.yaml"));
    assert!(autosave_if_due(&a, &mut written).is_none(), "nothing new");
    // A crash: the next open finds the autosave newer than the file.
    let (mut b, _) = startup(Some(path.clone()), PLAIN);
    assert_eq!(b.mode, Mode::Recover(auto.clone()));
    assert!(screen(&b, 80, 24).contains("autosave"));
    press(&mut b, &mut w, "y");
    assert_eq!(b.session.notes[0].text, "unsaved idea");
    assert!(b.dirty && b.path.as_deref() == Some(path.as_path()));
    press(&mut b, &mut w, "s");
    assert!(!auto.exists(), "a save removes the autosave");
    assert_eq!(session::load(&path).unwrap().notes[0].text, "unsaved idea");
}

#[test]
fn e_exports_the_view_and_capital_e_every_figure() {
    let dir = tmpdir();
    let (mut a, mut w) = (app(), Worker::new());
    press(&mut a, &mut w, "e");
    let Mode::Prompt(p) = &a.mode else { panic!() };
    assert_eq!(p.input, "leine2002-fig6.svg", "a sensible default");
    for _ in 0..p.input.len() {
        dispatch(&mut a, &mut w, code(KeyCode::Backspace));
    }
    let svg = dir.path().join("view.svg");
    press(&mut a, &mut w, svg.to_str().unwrap());
    dispatch(&mut a, &mut w, code(KeyCode::Enter));
    assert!(a.status.1.contains("wrote") && a.status.1.contains("view.svg"));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<svg") && text.contains("Fig. 6"));
    press(&mut a, &mut w, "E");
    let Mode::Prompt(_) = &a.mode else { panic!() };
    for _ in 0..100 {
        dispatch(&mut a, &mut w, code(KeyCode::Backspace));
    }
    let out = dir.path().join("all");
    press(&mut a, &mut w, out.to_str().unwrap());
    dispatch(&mut a, &mut w, code(KeyCode::Enter));
    assert!(out.join("fig6.svg").exists() && out.join("fig8.svg").exists());
    assert!(
        a.status.1.contains("not computed: 7, 9, 10, 11, 12"),
        "{}",
        a.status.1
    );
}

#[test]
fn colours_degrade_with_the_terminal_and_no_color_turns_them_off() {
    assert_eq!(
        Theme::from_env(true, "truecolor", "xterm-256color").depth,
        Depth::None
    );
    assert_eq!(
        Theme::from_env(false, "truecolor", "xterm").depth,
        Depth::TrueColor
    );
    assert_eq!(
        Theme::from_env(false, "", "xterm-256color").depth,
        Depth::Ansi256
    );
    assert_eq!(Theme::from_env(false, "", "xterm").depth, Depth::Ansi16);
    use ratatui::style::Color;
    assert!(matches!(
        Theme {
            depth: Depth::Ansi256
        }
        .branch(0),
        Color::Indexed(_)
    ));
    assert_eq!(
        Theme {
            depth: Depth::Ansi16
        }
        .branch(0),
        Color::Blue
    );
    assert_eq!(PLAIN.branch(0), Color::Reset);
}

#[test]
fn the_help_lists_every_key() {
    let (mut a, mut w) = (app(), Worker::new());
    press(&mut a, &mut w, "?");
    let s = screen(&a, 80, 24);
    for (k, _) in stickwhirl::tui::action::KEYS {
        assert!(s.contains(k), "{k} missing:\n{s}");
    }
    press(&mut a, &mut w, "x");
    assert_eq!(a.mode, Mode::Normal);
}

#[test]
fn every_view_draws_at_any_size_without_panicking() {
    let (mut a, mut w) = (app(), Worker::new());
    let sizes = [
        (1, 1),
        (10, 5),
        (20, 8),
        (40, 12),
        (42, 13),
        (60, 15),
        (79, 23),
        (300, 100),
    ];
    for keys in ["", "n", "?", "\x1bp", "\x1b\x1bv", "a"] {
        for c in keys.chars() {
            let m = if c == '\x1b' {
                code(KeyCode::Esc)
            } else {
                key(c)
            };
            dispatch(&mut a, &mut w, m);
        }
        for (wd, h) in sizes {
            screen(&a, wd, h);
        }
    }
    dispatch(&mut a, &mut w, code(KeyCode::Esc));
    dispatch(&mut a, &mut w, code(KeyCode::Tab));
    for (wd, h) in sizes {
        screen(&a, wd, h);
    }
}

/// The paper's session with Figs. 6 and 8 and the hand-made sweep stored.
fn sweep_app() -> App {
    let mut s = session();
    s.sweep = Some(handmade_sweep::sweep());
    App::with_session(s, None, PLAIN)
}

#[test]
fn five_shows_the_sweep_and_the_cursor_walks_its_steps_and_jumps() {
    let (mut a, mut w) = (sweep_app(), Worker::new());
    press(&mut a, &mut w, "5");
    assert!(
        a.on_sweep() && a.job.is_none(),
        "a stored sweep is shown, not rerun"
    );
    let c = a.sweep_cursor.unwrap();
    assert_eq!((c.direction, c.index), (Direction::Up, 0));
    let s = screen(&a, 80, 24);
    assert!(
        s.contains("sweep: mean r") && s.contains("stick_slip"),
        "{s}"
    );
    assert!(
        s.contains("▲") && s.contains("▼"),
        "both series marked:\n{s}"
    );
    // Along the series, clamped at its end.
    press(&mut a, &mut w, "ll");
    assert_eq!(a.sweep_cursor.unwrap().index, 2);
    press(&mut a, &mut w, &"l".repeat(9));
    assert_eq!(a.sweep_cursor.unwrap().index, 5);
    // n: the jump up (to whirl at 2.5), then the jump down (back to stick-slip at 0.5).
    press(&mut a, &mut w, "0hhhhhn");
    let c = a.sweep_cursor.unwrap();
    assert_eq!((c.direction, c.index, c.jump), (Direction::Up, 4, Some(0)));
    let s = screen(&a, 80, 24);
    assert!(s.contains("backward_rolling_whirl"), "{s}");
    assert!(s.contains("from stick_slip") && s.contains("≈ NS"), "{s}");
    assert!(
        s.contains("↑NS") && s.contains("↓d"),
        "jumps labelled:\n{s}"
    );
    press(&mut a, &mut w, "n");
    let c = a.sweep_cursor.unwrap();
    assert_eq!(
        (c.direction, c.index, c.jump),
        (Direction::Down, 5, Some(1))
    );
    assert!(screen(&a, 80, 24).contains("to stick_slip"));
    press(&mut a, &mut w, "N");
    assert_eq!(a.sweep_cursor.unwrap().jump, Some(0));
    // ] switches series at the nearest ω; the inspector says which.
    press(&mut a, &mut w, "]");
    let c = a.sweep_cursor.unwrap();
    assert_eq!(
        (c.direction, c.index),
        (Direction::Down, 1),
        "ω = 2.5 going down"
    );
    assert!(screen(&a, 80, 24).contains("sweep down · step 2/6"));
    press(&mut a, &mut w, "[");
    assert_eq!(a.sweep_cursor.unwrap().direction, Direction::Up);
    // Zoomed in, the view follows the cursor.
    press(&mut a, &mut w, "++++");
    press(&mut a, &mut w, &"h".repeat(6));
    let z = a.zoom.unwrap();
    assert!(z[0] <= 0.5 && 0.5 <= z[1], "{z:?}");
    // The diagrams are a key away; the sweep cursor is only on the sweep.
    press(&mut a, &mut w, "1");
    assert!(a.figure == 6 && a.sweep_cursor.is_none() && a.cursor.is_some());
}

#[test]
fn fig_9_is_drawn_under_the_sweep_and_its_computation_matches_the_jumps() {
    // Fig. 8's equilibria stand in for Fig. 9 (which holds them): fast, and E4 ends at d.
    let mut nine = figure(8);
    nine.figure = 9;
    let mut s = session();
    let mut sweep = handmade_sweep::sweep();
    for j in &mut sweep.jumps {
        j.bifurcation = None;
    }
    // The hand-made whirl steps are put on the stand-in's E4 (steady, at its radius), so
    // that the jump down is matched by the branch its last whirl step lies on.
    let e4: Vec<(f64, f64)> = nine
        .family("E4")
        .flat_map(|b| &b.points)
        .map(|p| (p.omega, p.r.unwrap()))
        .collect();
    let on_e4 = |w: f64| {
        let pair = e4
            .windows(2)
            .find(|p| (p[0].0 - w) * (p[1].0 - w) <= 0.0)
            .unwrap();
        let (a, b) = (pair[0], pair[1]);
        a.1 + (b.1 - a.1) * (w - a.0) / (b.0 - a.0)
    };
    for st in sweep
        .steps
        .iter_mut()
        .filter(|s| s.class == stickwhirl::sweep::MotionClass::BackwardRollingWhirl)
    {
        let r = on_e4(st.omega);
        (st.measures.r_mean, st.measures.r_min, st.measures.r_max) = (r, r, r);
    }
    s.sweep = Some(sweep);
    let (mut a, mut w) = (App::with_session(s, None, PLAIN), Worker::new());
    press(&mut a, &mut w, "5nn");
    let sc = screen(&a, 80, 24);
    assert!(sc.contains("unmatched: Fig. 9 is not stored"), "{sc}");
    assert!(
        sc.contains("↓stick-slip"),
        "unmatched: labelled by class\n{sc}"
    );
    // Fig. 9 arrives (as from the worker): the jumps are matched to it, and its stable
    // branches are drawn under the sweep with their labels.
    a.job = Some(stickwhirl::tui::app::Job {
        id: 7,
        what: "computing Fig. 9".into(),
        figure: 9,
        points: 0,
        expected: 1,
        unit: "points",
        seconds: 0.0,
        branches: Vec::new(),
    });
    let msg = Msg::Computed {
        id: 7,
        figure: 9,
        result: Ok(nine),
        points: 1,
        seconds: 0.0,
    };
    dispatch(&mut a, &mut w, msg);
    let down = &a.session.sweep.as_ref().unwrap().jumps[1];
    assert_eq!(
        down.bifurcation.as_ref().map(|b| b.label.as_str()),
        Some("d")
    );
    let sc = screen(&a, 120, 40);
    assert!(sc.contains("≈ d (") && sc.contains("↓d"), "{sc}");
    assert!(sc.contains("E4"), "the stable branches underneath:\n{sc}");
}

#[test]
fn without_a_sweep_five_says_how_to_run_one_and_r_runs_it_in_the_background() {
    let (mut a, mut w) = (app(), Worker::new());
    press(&mut a, &mut w, "5");
    assert!(
        a.on_sweep() && a.job.is_none(),
        "a sweep is never started unasked"
    );
    assert!(screen(&a, 80, 24).contains("No sweep is stored"));
    press(&mut a, &mut w, "r");
    let j = a.job.clone().expect("the sweep runs");
    assert_eq!((j.unit, j.expected), ("steps", 110));
    assert!(screen(&a, 80, 24).contains("sweeping"));
    dispatch(&mut a, &mut w, code(KeyCode::Esc));
    let done = w.wait(std::time::Duration::from_secs(60)).unwrap();
    assert!(matches!(done, Msg::Swept { .. }));
    dispatch(&mut a, &mut w, done);
    assert!(a.job.is_none() && a.session.sweep.is_none());
    assert!(a.status.1.contains("cancelled"), "{}", a.status.1);
}

#[test]
fn z_cycles_the_zoom_windows_of_fig_9_only_there() {
    let (mut a, mut w) = (app(), Worker::new());
    press(&mut a, &mut w, "z");
    assert_eq!(a.figure, 6, "not on Fig. 9");
    assert!(a.status.1.contains("zoom windows"), "{}", a.status.1);
    a.figure = 9;
    for n in [10, 11, 12, 9] {
        press(&mut a, &mut w, "z");
        assert_eq!(a.figure, n);
    }
    // Fig. 9 is not stored: asked for once, kept running through the zooms.
    assert!(a.job.is_some());
    dispatch(&mut a, &mut w, code(KeyCode::Esc));
    let done = w.wait(std::time::Duration::from_secs(60)).unwrap();
    dispatch(&mut a, &mut w, done);
}

#[test]
fn e_exports_the_sweep_as_svg_and_the_sweep_is_saved_with_the_session() {
    let dir = tmpdir();
    let (mut a, mut w) = (sweep_app(), Worker::new());
    press(&mut a, &mut w, "5e");
    let Mode::Prompt(p) = &a.mode else { panic!() };
    assert_eq!(p.input, "leine2002-sweep.svg");
    for _ in 0..p.input.len() {
        dispatch(&mut a, &mut w, code(KeyCode::Backspace));
    }
    let svg = dir.path().join("sweep.svg");
    press(&mut a, &mut w, svg.to_str().unwrap());
    dispatch(&mut a, &mut w, code(KeyCode::Enter));
    assert!(a.status.1.contains("wrote"), "{}", a.status.1);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<svg") && text.contains("sweep up") && text.contains("sweep down"));
    let path = dir.path().join("s.yaml");
    a.path = Some(path.clone());
    press(&mut a, &mut w, "s");
    let back = session::load(&path).unwrap();
    assert_eq!(back.sweep, a.session.sweep);
    assert_eq!(back.view.figure, 5);
    let b = App::with_session(back, Some(path), PLAIN);
    assert!(
        b.on_sweep() && b.sweep_cursor.is_some(),
        "reopens on the sweep"
    );
}

// Snapshots of each main view at 80×24 and a large size.

fn snap(name: &str, a: &App) {
    assert_snapshot!(format!("{name}_80x24"), screen(a, 80, 24));
    assert_snapshot!(format!("{name}_160x48"), screen(a, 160, 48));
}

#[test]
fn snapshots() {
    let (mut a, mut w) = (app(), Worker::new());
    snap("diagram_fig6", &a);
    press(&mut a, &mut w, "nnn");
    snap("bifurcation_fig6", &a);
    press(&mut a, &mut w, "3n");
    snap("diagram_fig8", &a);
    press(&mut a, &mut w, "?");
    snap("help", &a);
    press(&mut a, &mut w, "xp");
    snap("params", &a);
    dispatch(&mut a, &mut w, code(KeyCode::Esc));
    a.session.notes.push(stickwhirl::session::Note {
        time: "2026-01-01T00:00:00Z".into(),
        text: "a note".into(),
        point: a.cursor_ref(),
    });
    dispatch(&mut a, &mut w, code(KeyCode::Tab));
    snap("notebook", &a);
    dispatch(&mut a, &mut w, code(KeyCode::Esc));
    press(&mut a, &mut w, "1nt");
    let done = w.wait(std::time::Duration::from_secs(30)).unwrap();
    dispatch(&mut a, &mut w, done);
    snap("simulation", &a);
}

#[test]
fn sweep_snapshot() {
    let (mut a, mut w) = (sweep_app(), Worker::new());
    press(&mut a, &mut w, "5n");
    assert_snapshot!("sweep_80x24", screen(&a, 80, 24));
}

// Any key sequence leaves a drawable state (keys that write files or start long jobs are
// left out: files belong to the tests above, Fig. 9 takes seconds).
proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]
    #[test]
    fn random_keys_never_break_the_notebook(keys in proptest::collection::vec(0usize..40, 0..60)) {
        const CHARS: &[char] = &[
            'h', 'l', 'j', 'k', '[', ']', 'n', 'N', '+', '-', 'H', 'J', 'K', 'L', '0', '1', '3',
            'v', 'a', 'b', 'p', '?', 'x', '9', '5', 'z', 'q', 'y', '6',
        ];
        let (mut a, mut w) = (sweep_app(), Worker::new());
        for k in keys {
            let m = match k {
                k if k < CHARS.len() => key(CHARS[k]),
                27 => code(KeyCode::Esc),
                28 => code(KeyCode::Enter),
                29 => code(KeyCode::Tab),
                30 => code(KeyCode::Backspace),
                31 => code(KeyCode::Up),
                32 => code(KeyCode::Down),
                33 => code(KeyCode::PageUp),
                34 => code(KeyCode::PageDown),
                35 => Msg::Key(KeyEvent::new(KeyCode::Left, KeyModifiers::SHIFT)),
                _ => code(KeyCode::Right),
            };
            if a.quit {
                break;
            }
            dispatch(&mut a, &mut w, m);
            screen(&a, 80, 24);
        }
    }
}

#[test]
fn esc_applies_a_typed_value_and_keeps_a_bad_one_with_its_error() {
    let (mut a, mut w) = (app(), Worker::new());
    press(&mut a, &mut w, "p");
    dispatch(&mut a, &mut w, code(KeyCode::Down));
    for _ in 0..3 {
        dispatch(&mut a, &mut w, code(KeyCode::Backspace));
    }
    // A bad value: Esc does not drop it silently, the editor stays with the reason.
    press(&mut a, &mut w, "-1");
    dispatch(&mut a, &mut w, code(KeyCode::Esc));
    let Mode::Params(e) = &a.mode else {
        panic!("the editor stays open")
    };
    assert_eq!(e.error.as_deref(), Some("parameter `c` = -1 must be >= 0"));
    dispatch(&mut a, &mut w, code(KeyCode::Backspace));
    dispatch(&mut a, &mut w, code(KeyCode::Backspace));
    // A good value typed and not accepted with Enter: Esc applies it.
    press(&mut a, &mut w, "0.4");
    dispatch(&mut a, &mut w, code(KeyCode::Esc));
    assert_eq!(a.mode, Mode::Normal);
    assert_eq!(a.session.params.c, 0.4);
}

#[test]
fn a_failed_save_says_it_could_not_write() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("no-such-folder").join("s.yaml");
    let (mut a, mut w) = (
        App::with_session(session(), Some(path), PLAIN),
        Worker::new(),
    );
    press(&mut a, &mut w, "s");
    let shown = &a.status.1;
    assert!(shown.contains("cannot write session file"), "{shown}");
    assert!(!shown.contains("cannot read"), "{shown}");
    assert_eq!(shown.matches("os error").count(), 1, "{shown}");
    // "save and quit" whose save fails does not quit.
    press(&mut a, &mut w, "a");
    press(&mut a, &mut w, "x");
    dispatch(&mut a, &mut w, code(KeyCode::Enter));
    press(&mut a, &mut w, "qs");
    assert!(!a.quit, "stays after a failed save");
    assert!(a.status.1.contains("cannot write session file"));
}

/// The paper's session with Figs. 6 and 8 and the two hand-made curves in D stored.
fn curves_app() -> App {
    let mut s = session();
    s.curves = vec![handmade_curve::hopf_c(), handmade_curve::boundary_f()];
    App::with_session(s, None, PLAIN)
}

/// The screen at 80×24 shows each of `texts`.
fn shows(a: &App, texts: &[&str]) {
    let s = screen(a, 80, 24);
    for text in texts {
        assert!(s.contains(text), "{text} missing:\n{s}");
    }
}

#[test]
fn six_shows_the_curves_and_the_cursor_walks_along_and_between_them() {
    let (mut a, mut w) = (curves_app(), Worker::new());
    press(&mut a, &mut w, "6");
    assert!(a.two_param);
    shows(
        &a,
        &["curves in (ω, D)", "◆GH", "Fig. 6 c in D", "point 1/9", "✚"],
    );
    let at = |a: &App| {
        let c = a.curve_cursor.unwrap();
        (c.curve, c.point)
    };
    assert_eq!(at(&a), (0, 0));
    shows(&a, &["ω = 1.20000  D = 0.10000"]);
    // Along the curve: l and →, h and ←, stopping at the ends.
    press(&mut a, &mut w, "lll");
    dispatch(&mut a, &mut w, code(KeyCode::Right));
    assert_eq!(at(&a), (0, 4));
    shows(&a, &["◆ GH at D = 0.30000"]);
    shows(&a, &["generalised_hopf = -5.551e-17"]);
    press(&mut a, &mut w, "h");
    dispatch(&mut a, &mut w, code(KeyCode::Left));
    assert_eq!(at(&a), (0, 2));
    press(&mut a, &mut w, "hhh");
    assert_eq!(at(&a), (0, 0), "stops at the first point");
    dispatch(&mut a, &mut w, code(KeyCode::PageDown));
    assert_eq!(at(&a), (0, 8), "stops at the last point");
    // Between curves (j and ↓, k and ↑): to the point nearest in D.
    dispatch(&mut a, &mut w, code(KeyCode::PageUp));
    press(&mut a, &mut w, "llll");
    press(&mut a, &mut w, "j");
    assert_eq!(at(&a), (1, 2), "f's point at D = 0.3");
    shows(&a, &["Fig. 6 f in D · 2/2"]);
    shows(&a, &["boundary curve"]);
    dispatch(&mut a, &mut w, code(KeyCode::Down));
    assert_eq!(at(&a), (0, 4), "round the list, back to c at D = 0.3");
    dispatch(&mut a, &mut w, code(KeyCode::Up));
    assert_eq!(at(&a), (1, 2));
    press(&mut a, &mut w, "k");
    assert_eq!(at(&a), (0, 4));
    // n/N: the codimension-2 points of the curve.
    press(&mut a, &mut w, "hhhhn");
    assert_eq!(at(&a), (0, 4));
    press(&mut a, &mut w, "n");
    assert!(
        a.status.1.contains("no codimension-2 point after"),
        "{}",
        a.status.1
    );
    // A note in the view is a plain one (the diagram's cursor is not shown there).
    press(&mut a, &mut w, "aon the curve");
    dispatch(&mut a, &mut w, code(KeyCode::Enter));
    let note = a.session.notes.last().unwrap();
    assert_eq!(
        (note.text.as_str(), note.point.is_none()),
        ("on the curve", true)
    );
    assert!(a.two_param);
    // Diagram keys say where they work; 6 goes back to the diagram as it was.
    press(&mut a, &mut w, "z");
    assert!(
        a.status.1.contains("works in the diagrams"),
        "{}",
        a.status.1
    );
    press(&mut a, &mut w, "6");
    assert!(!a.two_param && a.figure == 6);
    // Enter in the diagram says what it is for.
    dispatch(&mut a, &mut w, code(KeyCode::Enter));
    assert!(a.status.1.contains("6 shows the curves"), "{}", a.status.1);
}

/// Enter goes from the cursor's point to the figure the curve was followed from, with D
/// set to the point's value: the session's parameters change, the stored figures are
/// dropped and the figure is recomputed in the background (the parameter editor's path).
#[test]
fn enter_opens_the_diagram_at_the_cursors_parameter_value() {
    let (mut a, mut w) = (curves_app(), Worker::new());
    press(&mut a, &mut w, "3");
    assert_eq!(a.figure, 8);
    press(&mut a, &mut w, "6llll");
    let want = a.session.curves[0].points[4].p;
    assert!((want - 0.3).abs() < 1e-12);
    let effects = stickwhirl::tui::update::update(&mut a, code(KeyCode::Enter));
    assert_eq!(
        effects,
        vec![Effect::Compute(6)],
        "the recompute of the parameter editor"
    );
    assert!(a.status.1.contains("Fig. 6 at D = 0.3"), "{}", a.status.1);
    for e in effects {
        if let Some(m) = stickwhirl::tui::effects::perform(&a, &mut w, e) {
            dispatch(&mut a, &mut w, m);
        }
    }
    assert!(!a.two_param);
    assert_eq!(a.figure, 6, "the curve's own figure");
    assert_eq!(a.session.params.values().fields()[4], ("D", want));
    let others = Params::leine2002().with("D", want).unwrap();
    assert_eq!(a.session.params, others, "only D changed");
    assert!(a.dirty && a.session.figures.is_empty());
    assert_eq!(a.job.as_ref().map(|j| j.figure), Some(6));
    let done = w.wait(std::time::Duration::from_secs(60)).unwrap();
    dispatch(&mut a, &mut w, done);
    let fig = a.session.figures.get(&6).expect("Fig. 6 recomputed");
    let direct = compute_figure(6, &others, 6.0, &Watch::default()).unwrap();
    assert_eq!(
        yaml_serde::to_string(fig).unwrap(),
        yaml_serde::to_string(&direct).unwrap(),
        "the figure at D = 0.3"
    );
    // The curves stay in the session and are saved with it.
    assert_eq!(a.session_to_save().curves.len(), 2);
}

#[test]
fn without_curves_six_says_how_to_compute_one() {
    let (mut a, mut w) = (app(), Worker::new());
    press(&mut a, &mut w, "6");
    assert!(a.two_param);
    shows(
        &a,
        &[
            "No curves are stored",
            "`stickwhirl --session FILE",
            "curve --figure 8 --bifurcation H1",
        ],
    );
    press(&mut a, &mut w, "l");
    assert!(a.status.1.contains("no curves stored"), "{}", a.status.1);
    dispatch(&mut a, &mut w, code(KeyCode::Enter));
    assert!(a.job.is_none() && a.session.figures.contains_key(&6));
    press(&mut a, &mut w, "3");
    assert!(!a.two_param && a.figure == 8);
}

#[test]
fn curves_snapshot() {
    let (mut a, mut w) = (curves_app(), Worker::new());
    press(&mut a, &mut w, "6llll");
    assert_snapshot!("curves_80x24", screen(&a, 80, 24));
    for (wd, h) in [(1, 1), (40, 12), (60, 15), (300, 100)] {
        screen(&a, wd, h);
    }
}

/// When the parameters were edited since the curve was computed, Enter opens the diagram
/// at the parameters the curve was followed at (with D at the cursor's value), and says so.
#[test]
fn enter_uses_the_parameters_the_curve_was_followed_at() {
    let (mut a, mut w) = (curves_app(), Worker::new());
    a.session.params = a.session.params.with("mu_b", 0.4).unwrap();
    press(&mut a, &mut w, "6ll");
    let p = a.session.curves[0].points[2].p;
    let effects = stickwhirl::tui::update::update(&mut a, code(KeyCode::Enter));
    assert_eq!(effects, vec![Effect::Compute(6)]);
    assert_eq!(a.session.params, Params::leine2002().with("D", p).unwrap());
    assert!(
        a.status
            .1
            .contains("the other parameters set to those the curve was computed at"),
        "{}",
        a.status.1
    );
}

/// P1's Neimark–Sacker curve (Fig. 9, in T0) in the two-parameter view: its inspector
/// names the curve, shows the orbit's period and its Floquet multipliers (not
/// eigenvalues), and marks the stick-loss point.
#[test]
fn six_shows_a_neimark_sacker_curve_with_its_period_and_multipliers() {
    let mut s = session();
    s.curves = vec![handmade_curve::ns_p1()];
    let (mut a, mut w) = (App::with_session(s, None, PLAIN), Worker::new());
    press(&mut a, &mut w, "6");
    shows(
        &a,
        &[
            "curves in (ω, T0)",
            "Fig. 9 P1a.3 in T0",
            "Neimark–Sacker curve, Fig. 9",
            "period T = 3.70000",
            "multipliers (|·|):",
            "◆stick",
        ],
    );
    let screen_text = screen(&a, 80, 24);
    assert!(!screen_text.contains("eigenvalues"), "{screen_text}");
    press(&mut a, &mut w, "n");
    shows(&a, &["◆ stick at T0 = 0.27000"]);
}
