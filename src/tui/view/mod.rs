//! The pure view: `draw(frame, &app)` lays out the panes and each pane is a function of
//! the state. At 80×24 the diagram takes the left and the inspector 34 columns on the
//! right; wider terminals give the inspector 38 % of the width.

mod curves;
mod diagram;
mod inspector;
mod popup;
mod shapes;
mod sim;
mod status;
mod sweep;
mod sweep_inspector;

use super::app::{App, Mode};
use crate::diagram::BifurcationType;
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};

/// Below this size only a note on the size is drawn.
pub const MIN_WIDTH: u16 = 40;
pub const MIN_HEIGHT: u16 = 12;

/// Draw one frame.
pub fn draw(frame: &mut Frame, app: &App) {
    let area = frame.area();
    if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
        let text = format!(
            "The terminal is {}×{}; the notebook needs {MIN_WIDTH}×{MIN_HEIGHT} (80×24 shows everything).",
            area.width, area.height
        );
        frame.render_widget(
            ratatui::widgets::Paragraph::new(text).wrap(ratatui::widgets::Wrap { trim: true }),
            area,
        );
        return;
    }
    let [title, main, status_row, hints] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(3),
        Constraint::Length(1),
        Constraint::Length(1),
    ])
    .areas(area);
    status::title(frame, title, app);
    let side_width = if area.width >= 110 {
        area.width * 38 / 100
    } else {
        34.min(area.width / 2)
    };
    let [left, right] =
        Layout::horizontal([Constraint::Min(20), Constraint::Length(side_width)]).areas(main);
    if app.two_param {
        curves::render(frame, left, app);
        curves::inspector(frame, right, app);
    } else if app.on_sweep() {
        sweep::render(frame, left, app);
        sweep_inspector::render(frame, right, app);
    } else {
        diagram::render(frame, left, app);
        match &app.simulation {
            Some(tr) if app.show_simulation => sim::render(frame, right, app, tr),
            _ => inspector::render(frame, right, app),
        }
    }
    status::status(frame, status_row, app);
    status::hints(frame, hints, app);
    match &app.mode {
        Mode::Normal => {}
        Mode::Help => popup::help(frame, area, app),
        Mode::Prompt(p) => popup::prompt(frame, area, app, p),
        Mode::Params(e) => popup::params(frame, area, app, e),
        Mode::ConfirmQuit => popup::message(
            frame,
            area,
            app,
            "unsaved changes",
            "The session has unsaved changes.\n\ns  save and quit\ny  quit without saving (they stay in the autosave)\nn  stay",
        ),
        Mode::Recover(p) => popup::message(
            frame,
            area,
            app,
            "autosave found",
            &format!(
                "An autosave newer than the session file exists:\n{}\n\ny  recover it (then s saves it)\nn  keep the file as it is",
                p.display()
            ),
        ),
        Mode::Message(m) => {
            popup::message(frame, area, app, "error", &format!("{m}\n\nEnter closes"))
        }
        Mode::Notebook(sel) => popup::notebook(frame, area, app, *sel),
        Mode::Conflict(c) => {
            let (title, text) = conflict_text(c);
            popup::message(frame, area, app, title, &text)
        }
        Mode::ConfirmOverwrite(p) => popup::message(
            frame,
            area,
            app,
            "file exists",
            &format!(
                "{}\nexists and is not this session's file.\n\ny  overwrite it\nn  leave it as it is",
                p.display()
            ),
        ),
    }
}

fn conflict_text(c: &crate::tui::app::Conflict) -> (&'static str, String) {
    use crate::tui::app::Conflict;
    let merge = "m  merge: keep every note and bookmark of both, then save";
    match c {
        Conflict::Changed { path, when } => (
            "changed on disk",
            format!(
                "{}\nwas changed by another program at {when},\nafter this notebook read it.\n\n{merge}\nw  save as another file\no  overwrite the file with this session\nEsc  do not save",
                path.display()
            ),
        ),
        Conflict::Held { path, holder } => (
            "open in another notebook",
            format!(
                "{}\nis open in another notebook ({holder}).\n\n{merge}\n   (the other notebook is asked on its next save)\nw  save as another file\nEsc  do not save",
                path.display()
            ),
        ),
    }
}

/// The paper's name of a bifurcation type.
pub fn kind_name(k: BifurcationType) -> &'static str {
    match k {
        BifurcationType::Pitchfork => "pitchfork",
        BifurcationType::Hopf => "Hopf",
        BifurcationType::Fold => "fold",
        BifurcationType::Flip => "flip",
        BifurcationType::NeimarkSacker => "Neimark-Sacker",
        BifurcationType::DiscontinuousFold => "discontinuous fold",
        BifurcationType::DiscontinuousFlip => "discontinuous flip",
        BifurcationType::DiscontinuousHopf => "discontinuous Hopf",
        BifurcationType::DiscontinuousNeimarkSacker => "discontinuous Neimark-Sacker",
        BifurcationType::DiscontinuousCombined => "combined discontinuous",
        BifurcationType::Boundary => "boundary point",
    }
}

/// A centred rectangle of at most `w`×`h` in `area`.
pub fn centred(area: Rect, w: u16, h: u16) -> Rect {
    let (w, h) = (w.min(area.width), h.min(area.height));
    Rect {
        x: area.x + (area.width - w) / 2,
        y: area.y + (area.height - h) / 2,
        width: w,
        height: h,
    }
}

/// A number for a narrow pane: 5 significant digits, scientific when tiny or huge.
pub fn num(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{v:.3e}")
    } else {
        format!("{v:.5}")
    }
}
