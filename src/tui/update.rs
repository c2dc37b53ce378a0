//! The pure update: `update(&mut App, Msg) -> Vec<Effect>`. It changes the state and asks
//! the runtime for input/output (save, open, export) and threads (compute, simulate) by
//! returning [`Effect`]s, whose results come back as messages. Tests drive it with key
//! sequences and check the state, with no terminal and no files.

use super::action::{Action, Effect, Msg, action_for};
use super::app::{
    App, Cursor, Level, Mode, OMEGA_MAX, ParamEditor, Prompt, PromptKind, editor_fields,
};
use super::navigate;
use crate::session::{Bookmark, Note, Projection, now_utc};
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind};
use std::path::{Path, PathBuf};

/// Apply one message.
pub fn update(app: &mut App, msg: Msg) -> Vec<Effect> {
    match msg {
        Msg::Key(k) if k.kind == KeyEventKind::Release => vec![],
        Msg::Key(k) => key(app, k),
        Msg::Started(job) => {
            app.info(format!("{}… (Esc cancels)", job.what));
            app.job = Some(job);
            vec![]
        }
        Msg::Progress(n) => {
            if let Some(j) = app.job.as_mut() {
                j.points = n;
            }
            vec![]
        }
        Msg::Computed { id, .. } | Msg::Simulated(id, _) if !current(app, id) => vec![],
        Msg::Computed {
            figure,
            result,
            points,
            seconds,
            ..
        } => {
            app.job = None;
            match result {
                Ok(fig) => {
                    app.last_points.insert(figure, points);
                    app.session.figures.insert(figure, fig);
                    app.refresh_figure();
                    app.info(format!(
                        "Fig. {figure} computed: {points} continuation points in {seconds:.1} s"
                    ));
                }
                Err(e) => app.error(format!("Fig. {figure}: {e}")),
            }
            vec![]
        }
        Msg::Simulated(_, r) => {
            app.job = None;
            match r {
                Ok(trace) => {
                    app.info(format!("simulated: {} (Esc closes)", trace.title));
                    app.simulation = Some(trace);
                    app.show_simulation = true;
                }
                Err(e) => app.error(format!("simulation: {e}")),
            }
            vec![]
        }
        Msg::Saved(Ok(path)) => {
            app.dirty = false;
            app.info(format!("saved {}", path.display()));
            app.path = Some(path);
            vec![]
        }
        Msg::Saved(Err(e)) | Msg::Exported(Err(e)) => {
            app.error(e);
            vec![]
        }
        Msg::Exported(Ok(s)) => {
            app.info(s);
            vec![]
        }
        Msg::Autosaved(r) => {
            if let Err(e) = r {
                app.error(format!("autosave failed: {e}"));
            }
            vec![]
        }
        Msg::Opened {
            path,
            result,
            newer_autosave,
        } => opened(app, path, result, newer_autosave),
        Msg::Recovered(Ok(s)) => {
            let path = app.path.clone();
            let theme = app.theme;
            *app = App::with_session(s, path, theme);
            app.touch();
            app.info("recovered the autosave; s saves it into the session file");
            missing_figure(app)
        }
        Msg::Recovered(Err(e)) => {
            app.mode = Mode::Message(format!("the autosave could not be read: {e}"));
            vec![]
        }
    }
}

/// Whether a worker result belongs to the job shown (not to one replaced since).
fn current(app: &App, id: u64) -> bool {
    app.job.as_ref().is_some_and(|j| j.id == id)
}

fn opened(
    app: &mut App,
    path: PathBuf,
    result: Result<crate::session::Session, String>,
    newer: Option<PathBuf>,
) -> Vec<Effect> {
    match result {
        Ok(s) => {
            let (theme, was_dirty, old) = (app.theme, app.dirty, app.path.clone());
            let refused = std::mem::take(&mut app.refused);
            *app = App::with_session(s, Some(path.clone()), theme);
            app.refused = refused;
            app.info(format!("opened {}", path.display()));
            if was_dirty && let Some(old) = old {
                app.info(format!(
                    "opened {}; the unsaved changes of {} are in {}",
                    path.display(),
                    old.display(),
                    crate::session::autosave::path_for(&old).display()
                ));
            }
            if let Some(auto) = newer {
                app.mode = Mode::Recover(auto);
            }
            missing_figure(app)
        }
        Err(e) => {
            app.refused.push(path);
            app.error(e.clone());
            app.mode = Mode::Message(format!(
                "{e}\n\nThe file is left as it is and is not written by a save; the session \
                 you had is still open."
            ));
            vec![]
        }
    }
}

/// Ask for the displayed figure if it is not stored (on open, after a figure switch or a
/// change of parameters); the first frame is drawn before it arrives.
pub fn missing_figure(app: &mut App) -> Vec<Effect> {
    let base = App::base_figure(app.figure);
    if app.session.figures.contains_key(&base) || app.job.is_some() {
        return vec![];
    }
    vec![Effect::Compute(base)]
}

fn key(app: &mut App, k: KeyEvent) -> Vec<Effect> {
    match app.mode.clone() {
        Mode::Normal => match action_for(k) {
            Some(a) => action(app, a),
            None => vec![],
        },
        Mode::Help => {
            app.mode = Mode::Normal;
            vec![]
        }
        Mode::Message(_) => {
            if matches!(
                k.code,
                KeyCode::Enter | KeyCode::Esc | KeyCode::Char(' ' | 'q')
            ) {
                app.mode = Mode::Normal;
            }
            vec![]
        }
        Mode::ConfirmQuit => match k.code {
            KeyCode::Char('y') => {
                app.quit = true;
                vec![]
            }
            KeyCode::Char('s') => {
                app.mode = Mode::Normal;
                let e = save(app);
                if !e.is_empty() {
                    app.quit = true;
                }
                e
            }
            _ => {
                app.mode = Mode::Normal;
                app.info("not quitting");
                vec![]
            }
        },
        Mode::Recover(auto) => match k.code {
            KeyCode::Char('y') => {
                app.mode = Mode::Normal;
                vec![Effect::Recover(auto)]
            }
            KeyCode::Char('n') | KeyCode::Esc => {
                app.mode = Mode::Normal;
                app.info(format!(
                    "kept the file; the autosave {} stays until the next save",
                    auto.display()
                ));
                vec![]
            }
            _ => vec![],
        },
        Mode::Prompt(p) => prompt_key(app, p, k),
        Mode::Params(e) => params_key(app, e, k),
        Mode::Notebook(sel) => notebook_key(app, sel, k),
    }
}

/// One user action in the diagram.
pub fn action(app: &mut App, a: Action) -> Vec<Effect> {
    match a {
        Action::Left => step(app, -1),
        Action::Right => step(app, 1),
        Action::LeftFast => step(app, -10),
        Action::RightFast => step(app, 10),
        Action::PrevBranch => change_branch(app, -1),
        Action::NextBranch => change_branch(app, 1),
        Action::NextBifurcation => jump_bifurcation(app, true),
        Action::PrevBifurcation => jump_bifurcation(app, false),
        _ => return other_action(app, a),
    }
    follow(app);
    vec![]
}

/// Keep the cursor in view: a window (a zoom, or the paper's window of Figs. 10–12) that
/// the cursor has left is moved, at the same size, to centre it.
fn follow(app: &mut App) {
    let (Some(fig), Some(c)) = (app.shown.as_ref(), app.cursor) else {
        return;
    };
    if app.zoom.is_none() && fig.window.is_none() {
        return;
    }
    let p = &fig.branches[c.branch].points[c.point];
    let (x, y) = (p.omega, navigate::y_of(fig, p));
    let w = window(app);
    if !(x.is_finite() && y.is_finite()) || (x >= w[0] && x <= w[1] && y >= w[2] && y <= w[3]) {
        return;
    }
    let (hx, hy) = (0.5 * (w[1] - w[0]), 0.5 * (w[3] - w[2]));
    app.zoom = Some([x - hx, x + hx, y - hy, y + hy]);
}

fn other_action(app: &mut App, a: Action) -> Vec<Effect> {
    match a {
        Action::Left
        | Action::Right
        | Action::LeftFast
        | Action::RightFast
        | Action::PrevBranch
        | Action::NextBranch
        | Action::NextBifurcation
        | Action::PrevBifurcation => {}
        Action::Quit => {
            if app.dirty {
                app.mode = Mode::ConfirmQuit;
            } else {
                app.quit = true;
            }
        }
        Action::Help => app.mode = Mode::Help,
        Action::ZoomIn => zoom(app, 0.5),
        Action::ZoomOut => zoom(app, 2.0),
        Action::PanLeft => pan(app, -0.25, 0.0),
        Action::PanRight => pan(app, 0.25, 0.0),
        Action::PanUp => pan(app, 0.0, 0.25),
        Action::PanDown => pan(app, 0.0, -0.25),
        Action::ResetView => {
            app.zoom = None;
            app.info("view reset");
        }
        Action::Figure(n) => {
            if n != app.figure {
                app.figure = n;
                app.zoom = None;
                app.cursor = None;
                app.refresh_figure();
                app.show_simulation = false;
                return missing_figure(app);
            }
        }
        Action::Projection => {
            let all = Projection::ALL;
            let i = all.iter().position(|p| *p == app.projection).unwrap_or(0);
            app.projection = all[(i + 1) % all.len()];
            app.zoom = None;
            app.refresh_figure();
            app.info(format!(
                "projection: ω against {}",
                super::projection::short(app.projection)
            ));
        }
        Action::Recompute => {
            if app.job.is_some() {
                app.error("a computation is running; Esc cancels it");
            } else {
                return vec![Effect::Compute(App::base_figure(app.figure))];
            }
        }
        Action::Cancel => {
            if app.job.is_some() {
                app.info("cancelling…");
                return vec![Effect::CancelJob];
            }
            app.show_simulation = false;
        }
        Action::AddNote => {
            app.mode = Mode::Prompt(Prompt {
                kind: PromptKind::Note,
                input: String::new(),
            })
        }
        Action::Bookmark => match app.cursor_ref() {
            Some(point) => {
                app.info(format!(
                    "bookmarked {} at ω = {:.5}",
                    point.branch, point.omega
                ));
                app.session.bookmarks.push(Bookmark {
                    time: now_utc(),
                    point,
                });
                app.touch();
            }
            None => app.error("no point under the cursor to bookmark"),
        },
        Action::Notebook => app.mode = Mode::Notebook(0),
        Action::Save => return save(app),
        Action::SaveAs => prompt(app, PromptKind::SaveAs, default_save_path(app)),
        Action::Open => {
            let dir = app
                .path
                .as_deref()
                .and_then(Path::parent)
                .map(|d| format!("{}/", d.display()))
                .unwrap_or_default();
            prompt(app, PromptKind::Open, dir)
        }
        Action::Export => {
            let p = format!("{}-fig{}.svg", stem(app), app.figure);
            prompt(app, PromptKind::Export, p)
        }
        Action::ExportAll => {
            let p = format!("{}-figures", stem(app));
            prompt(app, PromptKind::ExportAll, p)
        }
        Action::Params => {
            app.mode = Mode::Params(ParamEditor::new(
                app.session.params,
                app.session.continuation.omega_max,
            ))
        }
        Action::Simulate => {
            if app.job.is_some() {
                app.error("a computation is running; Esc cancels it");
            } else if app.cursor.is_none() {
                app.error("no point under the cursor to simulate from");
            } else {
                return vec![Effect::Simulate];
            }
        }
    }
    vec![]
}

fn prompt(app: &mut App, kind: PromptKind, input: String) {
    app.mode = Mode::Prompt(Prompt { kind, input });
}

fn stem(app: &App) -> String {
    app.path
        .as_deref()
        .and_then(Path::file_stem)
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| app.session.name.clone())
}

/// Where a save goes without asking: the session's file, unless it failed to load or is a
/// shipped session (those stay small and hand-readable; the user names a copy).
fn save_target(app: &App) -> Option<PathBuf> {
    let p = app.path.clone()?;
    let refused = app.refused.iter().any(|r| same_file(r, &p));
    (!refused && !super::effects::is_shipped(&p)).then_some(p)
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    }
}

fn default_save_path(app: &App) -> String {
    match &app.path {
        Some(p) if save_target(app).is_none() => {
            let stem = p.file_stem().map(|s| s.to_string_lossy().into_owned());
            p.with_file_name(format!("{}-notebook.yaml", stem.unwrap_or_default()))
                .display()
                .to_string()
        }
        Some(p) => p.display().to_string(),
        None => format!("{}-notebook.yaml", app.session.name),
    }
}

fn save(app: &mut App) -> Vec<Effect> {
    match save_target(app) {
        Some(p) => vec![Effect::Save(p)],
        None => {
            prompt(app, PromptKind::SaveAs, default_save_path(app));
            vec![]
        }
    }
}

fn text_edit(input: &mut String, k: KeyEvent) {
    match k.code {
        KeyCode::Char(c) => input.push(c),
        KeyCode::Backspace => {
            input.pop();
        }
        _ => {}
    }
}

fn prompt_key(app: &mut App, mut p: Prompt, k: KeyEvent) -> Vec<Effect> {
    match k.code {
        KeyCode::Esc => {
            app.mode = Mode::Normal;
            app.info("cancelled");
            vec![]
        }
        KeyCode::Enter => {
            app.mode = Mode::Normal;
            submit(app, p)
        }
        _ => {
            text_edit(&mut p.input, k);
            app.mode = Mode::Prompt(p);
            vec![]
        }
    }
}

fn submit(app: &mut App, p: Prompt) -> Vec<Effect> {
    let text = p.input.trim().to_string();
    if text.is_empty() {
        app.error("nothing entered");
        return vec![];
    }
    let path = PathBuf::from(&text);
    match p.kind {
        PromptKind::Note => {
            let point = app.cursor_ref();
            let at = point
                .as_ref()
                .map(|r| format!(" at {} ω = {:.5}", r.branch, r.omega))
                .unwrap_or_default();
            app.session.notes.push(Note {
                time: now_utc(),
                text,
                point,
            });
            app.touch();
            app.info(format!("note added{at}"));
            vec![]
        }
        PromptKind::SaveAs => {
            if app.refused.iter().any(|r| same_file(r, &path)) {
                app.error(format!(
                    "{} failed to load; it is not overwritten. Choose another name",
                    path.display()
                ));
                return vec![];
            }
            vec![Effect::Save(path)]
        }
        PromptKind::Open => vec![Effect::Open(path)],
        PromptKind::Export => vec![Effect::ExportView(path)],
        PromptKind::ExportAll => vec![Effect::ExportAll(path)],
    }
}

fn params_key(app: &mut App, mut e: ParamEditor, k: KeyEvent) -> Vec<Effect> {
    let fields = editor_fields();
    let select = |e: &mut ParamEditor, i: usize| {
        e.selected = i;
        e.input = e.value_text(i);
        e.error = None;
    };
    match k.code {
        KeyCode::Esc => {
            app.mode = Mode::Normal;
            return apply_params(app, e);
        }
        KeyCode::Up => {
            let i = (e.selected + fields.len() - 1) % fields.len();
            select(&mut e, i)
        }
        KeyCode::Down | KeyCode::Tab => {
            let i = (e.selected + 1) % fields.len();
            select(&mut e, i)
        }
        KeyCode::Enter => {
            if e.error.is_none() && accept(&mut e, &fields).is_ok() {
                let i = (e.selected + 1) % fields.len();
                select(&mut e, i);
            }
        }
        _ => {
            text_edit(&mut e.input, k);
            let mut trial = e.clone();
            e.error = accept(&mut trial, &fields).err();
        }
    }
    app.mode = Mode::Params(e);
    vec![]
}

/// Validate the input of the selected field and apply it to the editor's values.
fn accept(e: &mut ParamEditor, fields: &[&str]) -> Result<(), String> {
    let field = fields[e.selected];
    let v: f64 = e
        .input
        .trim()
        .parse()
        .map_err(|_| format!("`{}` is not a number", e.input.trim()))?;
    if field == OMEGA_MAX {
        let s = crate::session::Settings { omega_max: v };
        s.validate()?;
        e.omega_max = v;
    } else {
        e.params = e.params.with(field, v).map_err(|err| err.to_string())?;
    }
    Ok(())
}

/// Close the editor: changed values replace the session's, and the stored figures (made
/// for the old values) are dropped and the shown one is recomputed.
fn apply_params(app: &mut App, e: ParamEditor) -> Vec<Effect> {
    let changed =
        e.params != app.session.params || e.omega_max != app.session.continuation.omega_max;
    if !changed {
        app.info("parameters unchanged");
        return vec![];
    }
    app.session.params = e.params;
    app.session.continuation.omega_max = e.omega_max;
    app.session.figures.clear();
    app.touch();
    app.refresh_figure();
    app.info("parameters changed; the stored figures are recomputed as they are shown");
    if app.job.is_some() {
        let mut v = vec![Effect::CancelJob];
        app.job = None;
        v.push(Effect::Compute(App::base_figure(app.figure)));
        return v;
    }
    missing_figure(app)
}

/// The list entries of the notebook pane: notes then bookmarks.
pub fn notebook_len(app: &App) -> usize {
    app.session.notes.len() + app.session.bookmarks.len()
}

/// The point of entry `i` of the notebook list.
pub fn notebook_point(app: &App, i: usize) -> Option<crate::session::PointRef> {
    let n = app.session.notes.len();
    if i < n {
        app.session.notes[i].point.clone()
    } else {
        app.session.bookmarks.get(i - n).map(|b| b.point.clone())
    }
}

fn notebook_key(app: &mut App, sel: usize, k: KeyEvent) -> Vec<Effect> {
    let len = notebook_len(app);
    match k.code {
        KeyCode::Esc | KeyCode::Tab | KeyCode::Char('q') => app.mode = Mode::Normal,
        KeyCode::Down | KeyCode::Char('j') if len > 0 => app.mode = Mode::Notebook((sel + 1) % len),
        KeyCode::Up | KeyCode::Char('k') if len > 0 => {
            app.mode = Mode::Notebook((sel + len - 1) % len)
        }
        KeyCode::Enter => {
            app.mode = Mode::Normal;
            return jump_to_entry(app, sel);
        }
        _ => {}
    }
    vec![]
}

/// Go to the point of a note or bookmark (switching figure if needed).
pub fn jump_to_entry(app: &mut App, i: usize) -> Vec<Effect> {
    let Some(r) = notebook_point(app, i) else {
        app.error("this entry is not attached to a point");
        return vec![];
    };
    let mut effects = vec![];
    if r.figure != app.figure {
        app.figure = r.figure;
        app.zoom = None;
        app.refresh_figure();
        effects = missing_figure(app);
    }
    if app.place_cursor(&r) {
        follow(app);
        app.info(format!(
            "at {} ω = {:.5} (Fig. {})",
            r.branch, r.omega, r.figure
        ));
    } else {
        app.error(format!(
            "branch {} of Fig. {} is not in the figure as computed now",
            r.branch, r.figure
        ));
    }
    effects
}

fn step(app: &mut App, by: isize) {
    let (Some(fig), Some(c)) = (app.shown.as_ref(), app.cursor.as_mut()) else {
        return;
    };
    let n = fig.branches[c.branch].points.len();
    if n == 0 {
        return;
    }
    c.point = (c.point as isize + by).clamp(0, n as isize - 1) as usize;
    c.bifurcation = None;
}

fn change_branch(app: &mut App, by: isize) {
    let (Some(fig), Some(c)) = (app.shown.as_ref(), app.cursor) else {
        return;
    };
    let nb = fig.branches.len() as isize;
    let omega = fig.branches[c.branch].points[c.point].omega;
    let mut b = c.branch as isize;
    for _ in 0..nb {
        b = (b + by).rem_euclid(nb);
        if !fig.branches[b as usize].points.is_empty() {
            break;
        }
    }
    let b = b as usize;
    let Some(point) = navigate::nearest_in_omega(&fig.branches[b].points, omega) else {
        return;
    };
    app.cursor = Some(Cursor {
        branch: b,
        point,
        bifurcation: None,
    });
    let label = fig.branches[b].label.clone();
    app.info(format!("branch {label}"));
}

fn jump_bifurcation(app: &mut App, forward: bool) {
    let Some(fig) = app.shown.as_ref() else {
        return;
    };
    let order = navigate::bifurcation_order(fig);
    if order.is_empty() {
        app.error("this figure has no bifurcation points");
        return;
    }
    let pos = app
        .cursor
        .and_then(|c| c.bifurcation)
        .and_then(|b| order.iter().position(|&i| i == b));
    let next = match (pos, forward) {
        (Some(p), true) => (p + 1) % order.len(),
        (Some(p), false) => (p + order.len() - 1) % order.len(),
        (None, _) => {
            let omega = app
                .cursor
                .map(|c| fig.branches[c.branch].points[c.point].omega)
                .unwrap_or(f64::NEG_INFINITY);
            let bif = |i: usize| fig.bifurcations[order[i]].omega;
            if forward {
                (0..order.len()).find(|&i| bif(i) > omega).unwrap_or(0)
            } else {
                (0..order.len())
                    .rev()
                    .find(|&i| bif(i) < omega)
                    .unwrap_or(order.len() - 1)
            }
        }
    };
    let bi = order[next];
    let bif = &fig.bifurcations[bi];
    let Some((branch, point)) = navigate::point_of(fig, bif) else {
        return;
    };
    let msg = format!(
        "bifurcation {} ({}) at ω = {:.5}",
        bif.label,
        super::view::kind_name(bif.kind),
        bif.omega
    );
    app.cursor = Some(Cursor {
        branch,
        point,
        bifurcation: Some(bi),
    });
    app.status = (Level::Info, msg);
}

/// The window shown now.
pub fn window(app: &App) -> [f64; 4] {
    match (app.zoom, app.shown.as_ref()) {
        (Some(z), _) => z,
        (None, Some(f)) => navigate::full_window(f),
        (None, None) => [0.0, 1.0, 0.0, 1.0],
    }
}

fn zoom(app: &mut App, factor: f64) {
    let w = window(app);
    let centre = match (app.shown.as_ref(), app.cursor) {
        (Some(f), Some(c)) => {
            let p = &f.branches[c.branch].points[c.point];
            let y = navigate::y_of(f, p);
            let inside = p.omega >= w[0] && p.omega <= w[1] && y >= w[2] && y <= w[3];
            if inside && y.is_finite() {
                (p.omega, y)
            } else {
                (0.5 * (w[0] + w[1]), 0.5 * (w[2] + w[3]))
            }
        }
        _ => (0.5 * (w[0] + w[1]), 0.5 * (w[2] + w[3])),
    };
    let z = navigate::zoom(w, factor, centre);
    if z[1] - z[0] < 1e-9 || z[3] - z[2] < 1e-12 {
        app.error("cannot zoom in further");
        return;
    }
    app.zoom = Some(z);
}

fn pan(app: &mut App, dx: f64, dy: f64) {
    app.zoom = Some(navigate::pan(window(app), dx, dy));
}
