//! The pure update: `update(&mut App, Msg) -> Vec<Effect>`. It changes the state and asks
//! the runtime for input/output (save, open, export) and threads (compute, simulate) by
//! returning [`Effect`]s, whose results come back as messages. Tests drive it with key
//! sequences and check the state. It reads no clock (the runtime sends `Msg::Tick`) and
//! no file (which files are shipped sessions or failed to load, the runtime finds out).
//!
//! The handlers by concern: `cursor` (moving, zooming, keeping the cursor in view),
//! `editing` (prompts, where a save goes, the parameter editor), `notebook` (the
//! notes-and-bookmarks list).

mod cursor;
mod curves;
mod editing;
mod notebook;
mod saving;
mod sweep;

pub use cursor::{cursor_xy, window};
pub use notebook::{jump_to_entry, notebook_len, notebook_point};

use super::action::{Action, Effect, Msg, action_for};
use super::app::{App, Level, Mode, ParamEditor, Prompt, PromptKind};
use crate::session::{Bookmark, Projection};
use cursor::{change_branch, follow, jump_bifurcation, pan, step, zoom};
use editing::{default_save_path, params_key, prompt_key, save};
use notebook::notebook_key;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind};
use std::path::{Path, PathBuf};

/// Apply one message.
pub fn update(app: &mut App, msg: Msg) -> Vec<Effect> {
    match msg {
        Msg::Key(k) if k.kind == KeyEventKind::Release => vec![],
        Msg::Key(k) => key(app, k),
        Msg::Tick(now) => {
            app.now = now;
            vec![]
        }
        Msg::Started(job) => {
            app.job_info(format!("{}… (Esc cancels)", job.what));
            app.job = Some(job);
            vec![]
        }
        Msg::Progress { points, seconds } => {
            if let Some(j) = app.job.as_mut() {
                j.points = points;
                j.seconds = seconds;
            }
            vec![]
        }
        Msg::Computed { id, .. }
        | Msg::Simulated(id, _)
        | Msg::Swept { id, .. }
        | Msg::Branches { id, .. }
            if !current(app, id) =>
        {
            vec![]
        }
        Msg::Branches { branches, .. } => {
            if let Some(j) = app.job.as_mut() {
                j.branches.extend(branches);
            }
            app.provisional = app.build_provisional();
            vec![]
        }
        Msg::Swept {
            result, seconds, ..
        } => {
            sweep::swept(app, result, seconds);
            vec![]
        }
        Msg::Computed {
            figure,
            result,
            points,
            seconds,
            ..
        } => {
            let told = app.end_job();
            match result {
                Ok(fig) => {
                    app.last_points.insert(figure, points);
                    app.session.figures.insert(figure, fig);
                    if figure == 9 {
                        sweep::rematch(app);
                    }
                    app.refresh_figure();
                    app.say_after(
                        told,
                        Level::Info,
                        format!(
                            "Fig. {figure} computed: {points} continuation points in {seconds:.1} s"
                        ),
                    );
                }
                Err(e) => app.say_after(told, Level::Error, format!("Fig. {figure}: {e}")),
            }
            vec![]
        }
        Msg::Simulated(_, r) => {
            let told = app.end_job();
            match r {
                Ok(trace) => {
                    let title = &trace.trace.title;
                    app.say_after(
                        told,
                        Level::Info,
                        format!("simulated: {title} (Esc closes)"),
                    );
                    app.simulation = Some(trace);
                    app.show_simulation = true;
                }
                Err(e) => app.say_after(told, Level::Error, format!("simulation: {e}")),
            }
            vec![]
        }
        Msg::Saved(Ok(saved)) => {
            saving::saved(app, saved);
            vec![]
        }
        Msg::Conflict(c) => {
            saving::conflict(app, c);
            vec![]
        }
        Msg::ConfirmOverwrite(path) => {
            app.quit = false;
            app.info(format!("{} exists", path.display()));
            app.mode = Mode::ConfirmOverwrite(path);
            vec![]
        }
        Msg::Saved(Err(e)) | Msg::Exported(Err(e)) => {
            // "save and quit" whose save failed stays, showing why.
            app.quit = false;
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
            held_by,
        } => {
            let effects = opened(app, path.clone(), result, newer_autosave);
            if let Some(holder) = held_by {
                read_only(app, path, holder);
            }
            effects
        }
        Msg::Recovered(Ok(s)) => {
            let (path, theme, template, disk) =
                (app.path.clone(), app.theme, app.template, app.disk);
            let held = app.read_only.take();
            *app = App::with_session(s, path, theme);
            app.template = template;
            app.disk = disk;
            app.read_only = held;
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

/// The file is open in another notebook: this one shows it and never writes it.
pub fn read_only(app: &mut App, path: PathBuf, holder: String) {
    let message = format!(
        "{} is open in another notebook ({holder}): it is opened read-only here, so that \
         neither loses work. s asks to merge your notes into it; w saves a copy under \
         another name.",
        path.display()
    );
    app.error(format!(
        "read-only: {} is open in another notebook ({holder})",
        path.display()
    ));
    app.mode = Mode::Message(message);
    app.read_only = Some((path, holder));
}

/// Whether a worker result belongs to the job shown (not to one replaced since).
fn current(app: &App, id: u64) -> bool {
    app.job.as_ref().is_some_and(|j| j.id == id)
}

fn opened(
    app: &mut App,
    path: PathBuf,
    result: Result<(crate::session::Session, crate::session::Stamp), String>,
    newer: Option<PathBuf>,
) -> Vec<Effect> {
    match result {
        Ok((s, stamp)) => {
            let (theme, was_dirty, old) = (app.theme, app.dirty, app.path.clone());
            let refused = std::mem::take(&mut app.refused);
            *app = App::with_session(s, Some(path.clone()), theme);
            app.refused = refused;
            app.disk = super::app::Disk::Seen(stamp);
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
    // The sweep is never started unasked: it takes a while, and `r` runs it.
    if app.on_sweep() || app.session.figures.contains_key(&base) || app.job.is_some() {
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
        Mode::Conflict(c) => saving::conflict_key(app, c, k),
        Mode::ConfirmOverwrite(path) => saving::overwrite_key(app, path, k),
        Mode::Prompt(p) => prompt_key(app, p, k),
        Mode::Params(e) => params_key(app, e, k),
        Mode::Notebook(sel) => notebook_key(app, sel, k),
    }
}

/// One user action in the diagram.
pub fn action(app: &mut App, a: Action) -> Vec<Effect> {
    if app.two_param {
        return curves::action(app, a);
    }
    if app.on_sweep() {
        match a {
            Action::Left => sweep::step(app, -1),
            Action::Right => sweep::step(app, 1),
            Action::LeftFast => sweep::step(app, -10),
            Action::RightFast => sweep::step(app, 10),
            Action::PrevBranch | Action::NextBranch => sweep::switch_series(app),
            Action::NextBifurcation => sweep::jump(app, true),
            Action::PrevBifurcation => sweep::jump(app, false),
            _ => return other_action(app, a),
        }
        follow(app);
        return vec![];
    }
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

pub(super) fn other_action(app: &mut App, a: Action) -> Vec<Effect> {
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
        Action::Figure(n) => return show_figure(app, n),
        Action::ZoomWindow => match app.figure {
            9..=11 => return show_figure(app, app.figure + 1),
            12 => return show_figure(app, 9),
            _ => app.error("z cycles Fig. 9's zoom windows (Figs. 10–12); 4 shows Fig. 9"),
        },
        Action::Projection if app.on_sweep() => {
            app.error("the sweep figure shows mean r only; v projects the diagrams")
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
            } else if app.on_sweep() {
                return vec![Effect::Sweep];
            } else {
                return vec![Effect::Compute(App::base_figure(app.figure))];
            }
        }
        Action::Cancel => {
            if app.job.is_some() {
                app.job_info("cancelling…");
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
                    time: app.now.clone(),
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
            let p = match app.on_sweep() {
                true => format!("{}-sweep.svg", stem(app)),
                false => format!("{}-fig{}.svg", stem(app), app.figure),
            };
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
            } else if app.on_sweep() {
                app.error("t simulates from a point of a diagram (1–4), not from a sweep step");
            } else if app.cursor.is_none() {
                app.error("no point under the cursor to simulate from");
            } else {
                return vec![Effect::Simulate];
            }
        }
        Action::ContinueHere => return sweep::continue_here(app),
        Action::Curves => {
            app.two_param = true;
            app.curve_cursor = super::curves::valid(&app.session.curves, app.curve_cursor);
            app.show_simulation = false;
            match app.session.curves.len() {
                0 => app.info("no curves stored in this session: the view says how to compute one"),
                n => app.info(format!(
                    "{n} two-parameter curve{}: ←→ point, ↑↓ curve, Enter the diagram at p",
                    if n == 1 { "" } else { "s" }
                )),
            }
        }
        Action::DiagramAtCursor => {
            app.error("Enter goes from a point of a curve to its diagram: 6 shows the curves")
        }
    }
    vec![]
}

/// Switch to figure `n` (the sweep for 5); a diagram not stored is asked for.
fn show_figure(app: &mut App, n: u32) -> Vec<Effect> {
    if n == app.figure {
        return vec![];
    }
    app.figure = n;
    app.zoom = None;
    app.cursor = None;
    app.refresh_figure();
    app.show_simulation = false;
    if app.on_sweep() && app.session.sweep.is_none() {
        app.info("no sweep stored: r runs one (the default settings, in the background)");
    }
    missing_figure(app)
}

pub(super) fn prompt(app: &mut App, kind: PromptKind, input: String) {
    app.mode = Mode::Prompt(Prompt { kind, input });
}

fn stem(app: &App) -> String {
    app.path
        .as_deref()
        .and_then(Path::file_stem)
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| app.session.name.clone())
}
