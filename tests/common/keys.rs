//! Key presses for the notebook tests that drive `update` and the runtime (`dispatch`).

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use stickwhirl::tui::action::Msg;
use stickwhirl::tui::app::App;
use stickwhirl::tui::effects::dispatch;
use stickwhirl::tui::worker::Worker;

pub fn key(c: char) -> Msg {
    Msg::Key(KeyEvent::new(KeyCode::Char(c), KeyModifiers::NONE))
}

pub fn code(c: KeyCode) -> Msg {
    Msg::Key(KeyEvent::new(c, KeyModifiers::NONE))
}

pub fn press(app: &mut App, w: &mut Worker, keys: &str) {
    for c in keys.chars() {
        dispatch(app, w, key(c));
    }
}
