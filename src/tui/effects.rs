//! The runtime side of the Elm loop: performs the [`Effect`]s that `update` asks for —
//! file input/output and the worker — and turns their outcomes into messages. Also the
//! start-up: opening the session named on the command line, or showing why it could not.

use super::action::{Effect, Msg};
use super::app::{App, Disk, Job, Mode};
use super::simulate::SimRequest;
use super::theme::Theme;
use super::update::update;
use super::worker::Worker;
use crate::session::{self, autosave};
use std::collections::VecDeque;
use std::path::{Path, PathBuf};

/// The notebook on `path` (none: the built-in paper set-up), and what it asks for first
/// (the missing figure). An autosave newer than the file is offered for recovery.
pub fn startup(path: Option<PathBuf>, theme: Theme) -> (App, Vec<Effect>) {
    let mut app = match path {
        None => App::with_session(session::Session::leine2002(), None, theme),
        // A new file: nothing to lose, so the paper's set-up is opened to be saved there.
        Some(p) if !p.exists() => {
            let mut app = App::with_session(session::Session::leine2002(), Some(p.clone()), theme);
            app.info(format!(
                "{} does not exist yet: the paper's set-up is open, s creates it",
                p.display()
            ));
            app.disk = Disk::Absent;
            app
        }
        Some(p) => match session::load_stamped(&p) {
            Ok((s, stamp)) => {
                let newer = newer_autosave(&p);
                let mut app = App::with_session(s, Some(p.clone()), theme);
                app.disk = Disk::Seen(stamp);
                match take_lock(&p, app.template) {
                    // The autosave is the other notebook's: not offered here.
                    Err(holder) => super::update::read_only(&mut app, p, holder),
                    Ok(note) => {
                        if let Some(note) = note {
                            app.info(note.clone());
                            app.mode = Mode::Message(note);
                        }
                        // Recovery comes first: after a kill, the autosave is the work.
                        if let Some(a) = newer {
                            app.mode = Mode::Recover(a);
                        }
                    }
                }
                app
            }
            Err(e) => App::with_load_error(p, e.to_string(), theme),
        },
    };
    let effects = super::update::missing_figure(&mut app);
    (app, effects)
}

fn newer_autosave(p: &Path) -> Option<PathBuf> {
    if autosave::is_autosave(p) {
        None
    } else {
        autosave::newer(p)
    }
}

/// Apply a message and everything that follows from it.
pub fn dispatch(app: &mut App, worker: &mut Worker, msg: Msg) {
    let mut queue = VecDeque::from([msg]);
    while let Some(m) = queue.pop_front() {
        for e in update(app, m) {
            queue.extend(perform(app, worker, e));
        }
    }
}

/// Perform one effect.
pub fn perform(app: &App, worker: &mut Worker, e: Effect) -> Option<Msg> {
    match e {
        Effect::Save(path) => Some(super::saving::save(app, &path, true)),
        Effect::Overwrite(path) => Some(super::saving::save(app, &path, false)),
        Effect::Merge(path) => Some(super::saving::merge(app, &path)),
        Effect::Open(path) => {
            // The work of the session being left is kept in its autosave.
            if app.dirty {
                let _ = keep_unsaved(app);
            }
            let result = session::load_stamped(&path).map_err(|e| e.to_string());
            let held_by = match &result {
                Ok((s, _)) => take_lock(&path, s.shipped).err(),
                Err(_) => None,
            };
            let newer_autosave = match (&result, &held_by) {
                (Ok(_), None) => newer_autosave(&path),
                _ => None,
            };
            Some(Msg::Opened {
                path,
                result,
                newer_autosave,
                held_by,
            })
        }
        Effect::Recover(auto) => Some(Msg::Recovered(
            session::load(&auto).map_err(|e| e.to_string()),
        )),
        Effect::ExportView(path) => Some(Msg::Exported(export_view(app, &path))),
        Effect::ExportAll(dir) => Some(Msg::Exported(export_all(app, &dir))),
        Effect::Compute(figure) => {
            let id = worker.compute(
                figure,
                app.session.params,
                app.session.continuation.omega_max,
            );
            Some(Msg::Started(Job {
                id,
                what: format!("computing Fig. {figure}"),
                figure,
                points: 0,
                expected: app
                    .last_points
                    .get(&figure)
                    .copied()
                    .unwrap_or(typical_points(figure)),
                unit: "points",
                seconds: 0.0,
            }))
        }
        Effect::Sweep => {
            let settings = crate::sweep::SweepSettings::default();
            let expected = crate::sweep::step_count(&settings);
            let fig9 = app.session.figures.get(&9).cloned();
            let id = worker.sweep(app.session.params, settings, fig9);
            Some(Msg::Started(Job {
                id,
                what: "sweeping ω up and down".into(),
                figure: super::sweep::SWEEP_FIGURE,
                points: 0,
                expected,
                unit: "steps",
                seconds: 0.0,
            }))
        }
        Effect::CancelJob => {
            worker.cancel();
            None
        }
        Effect::Continue { omega, state } => {
            let fig9 = app.session.figures.get(&9)?.clone();
            let id = worker.continue_seed(app.session.params, fig9, omega, state);
            Some(Msg::Started(Job {
                id,
                what: format!("continuing the motion at ω = {omega:.4} into Fig. 9"),
                figure: 9,
                points: 0,
                expected: 400,
                unit: "points",
                seconds: 0.0,
            }))
        }
        Effect::Simulate => {
            let req = sim_request(app)?;
            let what = format!(
                "simulating from {} at ω = {:.4}",
                req.branch, req.point.omega
            );
            let id = worker.simulate(req);
            Some(Msg::Started(Job {
                id,
                what,
                figure: app.figure,
                points: 0,
                expected: 0,
                unit: "points",
                seconds: 0.0,
            }))
        }
    }
}

/// Continuation points a figure takes with the default settings (for the gauge before
/// the first run; measured with the paper's set-up).
fn typical_points(figure: u32) -> usize {
    match figure {
        6 => 350,
        7 => 160,
        8 => 680,
        _ => 880,
    }
}

fn sim_request(app: &App) -> Option<SimRequest> {
    let (fig, c) = (app.shown.as_ref()?, app.cursor?);
    let b = fig.branches.get(c.branch)?;
    // The projected figure keeps the state; the original point is the one simulated.
    let original = app.session.figure(app.figure)?;
    let point = original
        .branches
        .iter()
        .find(|o| o.label == b.label)
        .and_then(|o| o.points.get(c.point))
        .cloned()?;
    Some(SimRequest {
        figure: app.figure,
        params: app.session.params,
        point,
        kind: b.kind,
        branch: b.label.clone(),
    })
}

pub(super) fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    }
}

/// The notebook writes its figures at the command line's default size and font.
fn style() -> crate::plot::FigureStyle {
    crate::plot::FigureStyle::default()
}

/// The view as SVG: the figure in its projection, in the window shown; the sweep figure
/// as `stickwhirl sweep --svg` draws it (over Fig. 9's stable branches when stored).
fn export_view(app: &App, path: &Path) -> Result<String, String> {
    if app.on_sweep() {
        let Some(sweep) = &app.session.sweep else {
            return Err("no sweep is stored yet; r runs one".into());
        };
        create_parent(path)?;
        crate::plot::sweep_svg(sweep, app.session.figures.get(&9), path, &style())
            .map_err(|e| e.to_string())?;
        return Ok(format!("wrote {}", path.display()));
    }
    let Some(shown) = app.shown.as_ref() else {
        return Err(format!(
            "Fig. {} is not computed yet; r computes it",
            app.figure
        ));
    };
    let mut fig = shown.clone();
    if app.zoom.is_some() || app.projection != session::Projection::Figure {
        fig.window = Some(super::update::window(app));
    }
    create_parent(path)?;
    crate::plot::figure_svg(&fig, path, &style()).map_err(|e| e.to_string())?;
    Ok(format!("wrote {}", path.display()))
}

fn create_parent(path: &Path) -> Result<(), String> {
    match path.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(d) => std::fs::create_dir_all(d)
            .map_err(|e| format!("cannot create folder {}: {e}", d.display())),
        None => Ok(()),
    }
}

/// Every stored figure (and the zooms 10–12 when 9 is stored) as `figN.svg` in `dir`, each
/// the same drawing as `stickwhirl diagram --figure N --svg`, and a stored sweep as
/// `sweep.svg`.
fn export_all(app: &App, dir: &Path) -> Result<String, String> {
    std::fs::create_dir_all(dir)
        .map_err(|e| format!("cannot create folder {}: {e}", dir.display()))?;
    let (mut wrote, mut missing) = (Vec::new(), Vec::new());
    for n in 6..=12 {
        match app.session.figure(n) {
            Some(f) => {
                crate::plot::figure_svg(&f, &dir.join(format!("fig{n}.svg")), &style())
                    .map_err(|e| e.to_string())?;
                wrote.push(n.to_string());
            }
            None => missing.push(n.to_string()),
        }
    }
    if let Some(sweep) = &app.session.sweep {
        crate::plot::sweep_svg(
            sweep,
            app.session.figures.get(&9),
            &dir.join("sweep.svg"),
            &style(),
        )
        .map_err(|e| e.to_string())?;
        wrote.push("sweep".into());
    }
    if wrote.is_empty() {
        return Err("no figure is computed yet; r computes the one shown".into());
    }
    let mut s = format!("wrote Figs. {} into {}", wrote.join(", "), dir.display());
    if !missing.is_empty() {
        s += &format!(" (not computed: {})", missing.join(", "));
    }
    Ok(s)
}

/// Write the autosave if the session changed since the last one.
pub fn autosave_if_due(app: &App, written: &mut u64) -> Option<Msg> {
    if !app.dirty || app.revision == *written {
        return None;
    }
    app.path.as_ref()?;
    *written = app.revision;
    Some(Msg::Autosaved(
        keep_unsaved(app)?.map_err(|e| e.to_string()),
    ))
}

/// Write the unsaved work to the autosave: `NAME.autosave.yaml` when this notebook holds
/// the file's lock, else `NAME.autosave-PID.yaml` (the file is open read-only, another
/// notebook holds it and its autosave; or it is a shipped template, which is not locked),
/// so that two notebooks never write one autosave. None without a file.
pub fn keep_unsaved(app: &App) -> Option<Result<PathBuf, session::SessionError>> {
    let path = app.path.as_ref()?;
    let session = app.session_to_save();
    let reader = app
        .read_only
        .as_ref()
        .is_some_and(|(p, _)| same_file(p, path));
    Some(match reader || app.template {
        true => autosave::write_for_reader(&session, path),
        false => autosave::write(&session, path),
    })
}

/// The lock of the file open in this notebook: released when another file is opened and
/// when the notebook ends ([`release_lock`]); a notebook killed with -9 leaves a stale
/// lock that the next one takes over.
static HELD: std::sync::Mutex<Option<session::lock::Lock>> = std::sync::Mutex::new(None);

/// Take the lock of `path` for this notebook: Ok(a note when a stale lock was taken
/// over), or Err(who holds it) when another notebook has the file. A shipped session (a
/// template, never written by `s`) is not locked: no lock file is left in the shipped
/// folder, and every notebook on it autosaves under its own pid.
pub(super) fn take_lock(path: &Path, template: bool) -> Result<Option<String>, String> {
    use session::lock::{Acquired, acquire};
    let mut held = HELD.lock().unwrap_or_else(|p| p.into_inner());
    if template {
        *held = None;
        return Ok(None);
    }
    match acquire(path) {
        Ok(Acquired::Held(lock)) => {
            *held = Some(lock);
            Ok(None)
        }
        Ok(Acquired::TakenOver(lock, old)) => {
            *held = Some(lock);
            Ok(Some(format!(
                "took over the lock of {} left by {old}, which no longer runs",
                path.display()
            )))
        }
        Ok(Acquired::Busy(holder)) => Err(holder.to_string()),
        // No lock can be written there (a read-only folder): nothing can be saved there
        // either, and a save will say why.
        Err(_) => Ok(None),
    }
}

/// Take the lock of `path` (a save-as target) without giving up the one held: Ok(the
/// lock, none when none can be written there) or Err(who holds it).
pub(super) fn lock_for(path: &Path) -> Result<Option<session::lock::Lock>, String> {
    use session::lock::{Acquired, acquire};
    match acquire(path) {
        Ok(Acquired::Held(lock)) | Ok(Acquired::TakenOver(lock, _)) => Ok(Some(lock)),
        Ok(Acquired::Busy(holder)) => Err(holder.to_string()),
        Err(_) => Ok(None),
    }
}

/// The lock follows a save-as: the new file's lock is kept, the old one's released.
pub(super) fn hold(lock: Option<session::lock::Lock>) {
    let mut held = HELD.lock().unwrap_or_else(|p| p.into_inner());
    *held = lock;
}

/// Remove this notebook's lock (at exit).
pub fn release_lock() {
    HELD.lock().unwrap_or_else(|p| p.into_inner()).take();
}
