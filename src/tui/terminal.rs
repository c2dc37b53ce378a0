//! The terminal: set up (alternate screen, raw mode, a panic hook that restores the
//! terminal — all by `ratatui::try_init`), the event loop, and restoring on every exit.
//!
//! The loop draws one frame, then waits up to 100 ms for a key; whatever queued up
//! meanwhile (keys, worker messages, progress) is applied before the next frame, so a
//! burst of messages costs one redraw.

use super::action::Msg;
use super::app::App;
use super::effects::{autosave_if_due, dispatch, perform};
use super::worker::Worker;
use anyhow::Context;
use ratatui::crossterm::event::{self, Event};
use std::time::{Duration, Instant};

/// How long unsaved changes wait before they are autosaved.
const AUTOSAVE_AFTER: Duration = Duration::from_secs(2);

/// Run the notebook until the user quits.
pub fn run(mut app: App, first: Vec<super::action::Effect>) -> anyhow::Result<()> {
    let signals = Signals::register()?;
    let mut terminal = ratatui::try_init()?;
    main_thread_panics_restore();
    let result = event_loop(&mut terminal, &mut app, first, &signals);
    ratatui::restore();
    // The terminal went away (a dropped SSH connection ends reads with an error) or a
    // signal asked the notebook to stop: the unsaved work goes to the autosave before the
    // error is reported.
    let kept = match result.is_err() && app.dirty {
        true => super::effects::keep_unsaved(&app),
        false => None,
    };
    super::effects::release_lock();
    if let Some(kept) = kept {
        return match kept {
            Ok(auto) => {
                result.with_context(|| format!("the unsaved work is kept in {}", auto.display()))
            }
            Err(e) => result.with_context(|| format!("the unsaved work could not be kept: {e}")),
        };
    }
    result
}

/// SIGTERM, SIGHUP (the terminal or SSH connection closed) and SIGINT (`kill -INT`; Ctrl-C
/// is a key in raw mode): each sets a flag the event loop reads every 100 ms, and the
/// notebook then leaves as on an error — terminal restored, unsaved work autosaved. A
/// second signal while the first is pending ends the process at once (exit status 1), so
/// a stuck notebook can still be stopped.
struct Signals {
    received: std::sync::Arc<std::sync::atomic::AtomicUsize>,
}

impl Signals {
    const HANDLED: [(i32, &'static str); 3] = [
        (signal_hook::consts::SIGTERM, "SIGTERM"),
        (signal_hook::consts::SIGHUP, "SIGHUP"),
        (signal_hook::consts::SIGINT, "SIGINT"),
    ];

    fn register() -> anyhow::Result<Signals> {
        use std::sync::atomic::{AtomicBool, AtomicUsize};
        let received = std::sync::Arc::new(AtomicUsize::new(0));
        let pending = std::sync::Arc::new(AtomicBool::new(false));
        for (sig, _) in Self::HANDLED {
            signal_hook::flag::register_conditional_shutdown(sig, 1, pending.clone())?;
            signal_hook::flag::register(sig, pending.clone())?;
            signal_hook::flag::register_usize(sig, received.clone(), sig as usize)?;
        }
        // A watchdog: after a hang-up crossterm's poll can spin without returning (the
        // terminal reports input it cannot read), so the loop never sees the flag. The
        // notebook then ends two seconds after the signal; the work is what the last
        // autosave (two seconds after each change) holds.
        let watched = received.clone();
        std::thread::spawn(move || {
            while watched.load(std::sync::atomic::Ordering::Relaxed) == 0 {
                std::thread::sleep(Duration::from_millis(100));
            }
            std::thread::sleep(Duration::from_secs(2));
            std::process::exit(1);
        });
        Ok(Signals { received })
    }

    /// The signal received, if any.
    fn pending(&self) -> Option<&'static str> {
        let sig = self.received.load(std::sync::atomic::Ordering::Relaxed);
        Self::HANDLED
            .iter()
            .find(|(s, _)| *s as usize == sig)
            .map(|(_, name)| *name)
    }
}

/// `ratatui::try_init` installs a panic hook that restores the terminal — on a panic of
/// any thread. A panic in the worker must not tear the terminal from under the running UI:
/// the worker catches it and reports it as a failed computation, so only a panic of the UI
/// thread goes to the restoring hook.
fn main_thread_panics_restore() {
    let ui = std::thread::current().id();
    let restoring = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if std::thread::current().id() == ui {
            restoring(info);
        }
    }));
}

fn event_loop(
    terminal: &mut ratatui::DefaultTerminal,
    app: &mut App,
    first: Vec<super::action::Effect>,
    signals: &Signals,
) -> anyhow::Result<()> {
    let mut worker = Worker::new();
    let mut autosaved = 0u64;
    let mut changed_at: Option<Instant> = None;
    let mut last_revision = app.revision;
    terminal.draw(|f| super::view::draw(f, app))?;
    for e in first {
        if let Some(m) = perform(app, &mut worker, e) {
            dispatch(app, &mut worker, m);
        }
    }
    loop {
        if let Some(name) = signals.pending() {
            worker.cancel();
            anyhow::bail!("the notebook was stopped by {name}");
        }
        terminal.draw(|f| super::view::draw(f, app))?;
        if app.quit {
            worker.cancel();
            // Quitting without saving keeps the unsaved work in the autosave.
            if let Some(m) = autosave_if_due(app, &mut autosaved) {
                dispatch(app, &mut worker, m);
            }
            return Ok(());
        }
        if event::poll(Duration::from_millis(100))? {
            loop {
                if let Event::Key(k) = event::read()? {
                    dispatch(app, &mut worker, Msg::Key(k));
                }
                // A signal is checked here too: after a hangup the terminal may report
                // input without end, and this loop must not spin on it.
                if app.quit || signals.pending().is_some() || !event::poll(Duration::ZERO)? {
                    break;
                }
            }
        }
        dispatch(app, &mut worker, Msg::Tick(crate::session::now_utc()));
        for m in worker.drain() {
            dispatch(app, &mut worker, m);
        }
        if let Some((points, seconds)) = worker.progress() {
            dispatch(app, &mut worker, Msg::Progress { points, seconds });
        }
        if app.revision != last_revision {
            last_revision = app.revision;
            changed_at = Some(Instant::now());
        }
        if changed_at.is_some_and(|t| t.elapsed() >= AUTOSAVE_AFTER) {
            changed_at = None;
            if let Some(m) = autosave_if_due(app, &mut autosaved) {
                dispatch(app, &mut worker, m);
            }
        }
    }
}
