//! The lab notebook: a terminal UI (ratatui over crossterm) for exploring the paper's
//! bifurcation diagrams over SSH.
//!
//! Built the Elm way, so every part can be tested without a terminal:
//! * [`app`]: the state, one plain struct;
//! * [`action`]: the messages, the user's actions and the one key table (which also
//!   writes the help screen);
//! * [`update`]: the pure update, `update(&mut App, Msg) -> Vec<Effect>`;
//! * [`view`]: pure rendering of `&App`, one file per pane;
//! * [`effects`] and [`worker`]: the runtime — files, and a worker thread for figures and
//!   simulations, with progress and cancellation through
//!   [`Control`](crate::continuation::Control);
//! * [`terminal`]: terminal set-up and restore (panics included) and the event loop.
//!
//! The notebook only calls the library (diagram, plot, session, dynamics); nothing in the
//! library knows it exists.

pub mod action;
pub mod app;
pub mod curves;
pub mod effects;
pub mod navigate;
pub mod projection;
mod saving;
pub mod simulate;
pub mod sweep;
pub mod terminal;
pub mod theme;
pub mod update;
pub mod view;
pub mod worker;

pub use app::App;
pub use theme::Theme;

/// Open the notebook on a session file (none: the built-in paper set-up).
pub fn run(path: Option<std::path::PathBuf>) -> anyhow::Result<()> {
    let (app, first) = effects::startup(path, Theme::detect());
    terminal::run(app, first)
}
