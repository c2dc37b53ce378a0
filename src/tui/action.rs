//! Messages and keys. A key press becomes an [`Action`] through one table ([`KEYS`]),
//! which also writes the help screen, so the help can never list a key that does nothing.
//! Everything else that changes the state — a finished computation, a loaded file, a
//! clock tick — is a [`Msg`] too, so `update` is the only place the state changes.

use super::simulate::SimTrace;
use crate::diagram::Figure;
use crate::session::Session;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use std::path::PathBuf;

/// A command the user gives in the diagram.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    Quit,
    Help,
    Left,
    Right,
    /// Ten points along the branch.
    LeftFast,
    RightFast,
    PrevBranch,
    NextBranch,
    NextBifurcation,
    PrevBifurcation,
    ZoomIn,
    ZoomOut,
    PanLeft,
    PanRight,
    PanUp,
    PanDown,
    ResetView,
    /// Show figure n (6–12, or 5: the sweep).
    Figure(u32),
    /// Cycle Fig. 9's zoom windows: 9 → 10 → 11 → 12 → 9.
    ZoomWindow,
    Projection,
    Recompute,
    /// Esc: cancel the computation, close the simulation.
    Cancel,
    AddNote,
    Bookmark,
    Notebook,
    Save,
    SaveAs,
    Open,
    Export,
    ExportAll,
    Params,
    Simulate,
    /// Continue the periodic motion of a sweep step, or of the simulation shown, as a
    /// branch of Fig. 9.
    ContinueHere,
    /// The two-parameter view: the session's curves in (ω, p); again: back.
    Curves,
    /// In the two-parameter view: the one-parameter diagram at the cursor's p.
    DiagramAtCursor,
}

impl Action {
    /// Whether the action moves the cursor (along, between, to the next marked point):
    /// each view moves its own cursor.
    pub fn moves(self) -> bool {
        matches!(
            self,
            Action::Left
                | Action::Right
                | Action::LeftFast
                | Action::RightFast
                | Action::PrevBranch
                | Action::NextBranch
                | Action::NextBifurcation
                | Action::PrevBifurcation
        )
    }

    /// What the action does, for the help screen.
    pub fn description(self) -> String {
        match self {
            Action::Quit => "quit (asks if unsaved)".into(),
            Action::Help => "this help".into(),
            Action::Left => "previous point (or sweep step)".into(),
            Action::Right => "next point (or sweep step)".into(),
            Action::LeftFast => "ten points back".into(),
            Action::RightFast => "ten points on".into(),
            Action::PrevBranch => "previous branch / sweep series".into(),
            Action::NextBranch => "next branch / sweep series".into(),
            Action::NextBifurcation => "next bifurcation (sweep: jump)".into(),
            Action::PrevBifurcation => "previous bifurcation / jump".into(),
            Action::ZoomIn => "zoom in about the cursor".into(),
            Action::ZoomOut => "zoom out".into(),
            Action::PanLeft => "pan left".into(),
            Action::PanRight => "pan right".into(),
            Action::PanUp => "pan up".into(),
            Action::PanDown => "pan down".into(),
            Action::ResetView => "reset zoom and pan".into(),
            Action::Figure(5) => "the sweep: mean r up and down".into(),
            Action::Figure(n) => format!("show Fig. {n}"),
            Action::ZoomWindow => "Fig. 9 → zooms 10, 11, 12 → 9".into(),
            Action::Projection => "projection: r, w_min, T, φ".into(),
            Action::Recompute => "recompute figure / run sweep".into(),
            Action::Cancel => "cancel computation / close sim".into(),
            Action::AddNote => "add a note (at the cursor)".into(),
            Action::Bookmark => "bookmark the cursor point".into(),
            Action::Notebook => "notes & bookmarks, Enter jumps".into(),
            Action::Save => "save the session".into(),
            Action::SaveAs => "save the session as…".into(),
            Action::Open => "open a session file".into(),
            Action::Export => "export the view as SVG".into(),
            Action::ExportAll => "export all figures as SVG".into(),
            Action::Params => "edit parameters, recompute".into(),
            Action::Simulate => "simulate from the cursor point".into(),
            Action::ContinueHere => "step or simulation → Fig. 9".into(),
            Action::Curves => "two-parameter curves / back".into(),
            Action::DiagramAtCursor => "curves: the diagram at that p".into(),
        }
    }
}

/// The keys of the diagram, as shown in the help, and their actions.
pub const KEYS: &[(&str, Action)] = &[
    ("?", Action::Help),
    ("q", Action::Quit),
    ("← h", Action::Left),
    ("→ l", Action::Right),
    ("PgUp", Action::LeftFast),
    ("PgDn", Action::RightFast),
    ("[ ↑ k", Action::PrevBranch),
    ("] ↓ j", Action::NextBranch),
    ("n", Action::NextBifurcation),
    ("N", Action::PrevBifurcation),
    ("+ =", Action::ZoomIn),
    ("-", Action::ZoomOut),
    ("S-← H", Action::PanLeft),
    ("S-→ L", Action::PanRight),
    ("S-↑ K", Action::PanUp),
    ("S-↓ J", Action::PanDown),
    ("0", Action::ResetView),
    ("1", Action::Figure(6)),
    ("2", Action::Figure(7)),
    ("3", Action::Figure(8)),
    ("4", Action::Figure(9)),
    ("5", Action::Figure(5)),
    ("6", Action::Curves),
    ("Enter", Action::DiagramAtCursor),
    ("z", Action::ZoomWindow),
    ("v", Action::Projection),
    ("r", Action::Recompute),
    ("Esc", Action::Cancel),
    ("a", Action::AddNote),
    ("b", Action::Bookmark),
    ("Tab", Action::Notebook),
    ("s", Action::Save),
    ("w", Action::SaveAs),
    ("o", Action::Open),
    ("e", Action::Export),
    ("E", Action::ExportAll),
    ("p", Action::Params),
    ("t", Action::Simulate),
    ("c", Action::ContinueHere),
];

/// The action of a key in the diagram.
pub fn action_for(key: KeyEvent) -> Option<Action> {
    let shift = key.modifiers.contains(KeyModifiers::SHIFT);
    if key.modifiers.contains(KeyModifiers::CONTROL) {
        return matches!(key.code, KeyCode::Char('c')).then_some(Action::Quit);
    }
    Some(match key.code {
        KeyCode::Left if shift => Action::PanLeft,
        KeyCode::Right if shift => Action::PanRight,
        KeyCode::Up if shift => Action::PanUp,
        KeyCode::Down if shift => Action::PanDown,
        KeyCode::Left => Action::Left,
        KeyCode::Right => Action::Right,
        KeyCode::Up => Action::PrevBranch,
        KeyCode::Down => Action::NextBranch,
        KeyCode::PageUp => Action::LeftFast,
        KeyCode::PageDown => Action::RightFast,
        KeyCode::Esc => Action::Cancel,
        KeyCode::Tab => Action::Notebook,
        KeyCode::Enter => Action::DiagramAtCursor,
        KeyCode::Char(c) => match c {
            '?' => Action::Help,
            'q' => Action::Quit,
            'h' => Action::Left,
            'l' => Action::Right,
            'k' | '[' => Action::PrevBranch,
            'j' | ']' => Action::NextBranch,
            'H' => Action::PanLeft,
            'L' => Action::PanRight,
            'K' => Action::PanUp,
            'J' => Action::PanDown,
            'n' => Action::NextBifurcation,
            'N' => Action::PrevBifurcation,
            '+' | '=' => Action::ZoomIn,
            '-' | '_' => Action::ZoomOut,
            '0' => Action::ResetView,
            '1'..='4' => Action::Figure(5 + c as u32 - '0' as u32),
            '5' => Action::Figure(super::sweep::SWEEP_FIGURE),
            '6' => Action::Curves,
            'z' => Action::ZoomWindow,
            'v' => Action::Projection,
            'r' => Action::Recompute,
            'a' => Action::AddNote,
            'b' => Action::Bookmark,
            's' => Action::Save,
            'w' => Action::SaveAs,
            'o' => Action::Open,
            'e' => Action::Export,
            'E' => Action::ExportAll,
            'p' => Action::Params,
            't' => Action::Simulate,
            'c' => Action::ContinueHere,
            _ => return None,
        },
        _ => return None,
    })
}

/// Everything that changes the state.
#[derive(Debug)]
pub enum Msg {
    Key(KeyEvent),
    /// The clock (UTC, ISO 8601), sent by the runtime.
    Tick(String),
    /// The worker started a computation.
    Started(super::app::Job),
    /// The worker's progress: continuation points so far and seconds since the start.
    Progress {
        points: usize,
        seconds: f64,
    },
    /// A computation finished (or failed, or was cancelled).
    Computed {
        /// The job (a result of a job that was replaced is dropped).
        id: u64,
        figure: u32,
        result: Result<Figure, String>,
        points: usize,
        seconds: f64,
    },
    /// Branches the running figure `id` has finished (provisional: see [`super::app::Job`]).
    Branches {
        id: u64,
        branches: Vec<crate::diagram::BranchData>,
    },
    Simulated(u64, Result<SimTrace, String>),
    /// A sweep finished (or failed, or was cancelled); its jumps are matched to Fig. 9
    /// when that was stored.
    Swept {
        id: u64,
        result: Result<crate::sweep::Sweep, String>,
        seconds: f64,
    },
    Saved(Result<Saved, String>),
    /// A save asks first: the file changed on disk or another notebook holds it. A
    /// `Changed` conflict on a file this notebook had read-only means the runtime took the
    /// lock (the other notebook has ended).
    Conflict(super::app::Conflict),
    /// Save-as onto an existing file that is not the session's own.
    ConfirmOverwrite(PathBuf),
    Opened {
        path: PathBuf,
        result: Result<(Session, crate::session::Stamp), String>,
        newer_autosave: Option<PathBuf>,
        /// Who else has the file open (then this notebook opens it read-only).
        held_by: Option<String>,
    },
    Recovered(Result<Session, String>),
    Exported(Result<String, String>),
    Autosaved(Result<PathBuf, String>),
}

/// A save that was done.
#[derive(Debug)]
pub struct Saved {
    pub path: PathBuf,
    /// The file as written.
    pub stamp: crate::session::Stamp,
    /// The session written when it was merged with the file on disk, and what the merge
    /// took from the file.
    pub merged: Option<(Session, crate::session::Merged)>,
    /// Another notebook still holds the file (a merge into a file open elsewhere).
    pub held_by: Option<String>,
}

/// What `update` asks the runtime to do (input/output and threads).
#[derive(Clone, Debug, PartialEq)]
pub enum Effect {
    /// Save, asking first when the file changed on disk, another notebook holds it, or
    /// (save-as) another file is there.
    Save(PathBuf),
    /// Save over whatever is there (the user said so); never over a file that failed to
    /// load or one another notebook holds.
    Overwrite(PathBuf),
    /// Merge the notes and bookmarks of the file on disk into the session, then save.
    Merge(PathBuf),
    Open(PathBuf),
    Recover(PathBuf),
    ExportView(PathBuf),
    ExportAll(PathBuf),
    Compute(u32),
    /// Run the sweep (the sweep module's default settings, the session's parameters).
    Sweep,
    CancelJob,
    Simulate,
    /// Continue the attractor the model settles onto from this state at this ω, into
    /// Fig. 9.
    Continue {
        omega: f64,
        state: [f64; 6],
    },
}
