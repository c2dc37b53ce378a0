//! The notebook's state: one plain struct that the pure `update` changes and the pure
//! `view` draws. Nothing here does input/output; opening a file is done by the runtime,
//! which hands the result to [`App::with_session`] or [`App::with_load_error`].

use super::projection::project;
use super::simulate::SimTrace;
use super::sweep::{SWEEP_FIGURE, SweepCursor};
use super::theme::Theme;
use crate::diagram::Figure;
use crate::model::Params;
use crate::session::{PointRef, Projection, Session};
use std::path::PathBuf;

/// What the keyboard is talking to.
#[derive(Clone, Debug, PartialEq)]
pub enum Mode {
    Normal,
    Help,
    /// A one-line text prompt (note text, a path).
    Prompt(Prompt),
    Params(ParamEditor),
    /// `q` with unsaved changes.
    ConfirmQuit,
    /// An autosave newer than the file was found on open.
    Recover(PathBuf),
    /// The notes and bookmarks list has the keys; the index is the selection.
    Notebook(usize),
    /// A message the user must acknowledge (a load error: file, line, reason).
    Message(String),
    /// A save found the file changed on disk, or held by another notebook: merge the
    /// notes, save as, or (changed only) overwrite.
    Conflict(Conflict),
    /// Save-as onto an existing file other than the session's own: overwrite it?
    ConfirmOverwrite(PathBuf),
}

/// Why a save of the session's own file asks first.
#[derive(Clone, Debug, PartialEq)]
pub enum Conflict {
    /// Another program wrote the file since this notebook read or saved it (`when`: its
    /// modification time, UTC).
    Changed { path: PathBuf, when: String },
    /// Another notebook holds the file's lock (this one has it read-only): its work is
    /// not overwritten, only merged into.
    Held { path: PathBuf, holder: String },
}

impl Conflict {
    pub fn path(&self) -> &std::path::Path {
        match self {
            Conflict::Changed { path, .. } | Conflict::Held { path, .. } => path,
        }
    }
}

/// What this notebook knows of its file on disk, to tell before a save whether another
/// program wrote it meanwhile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Disk {
    /// Not known (a notebook built without reading its file): saves do not check.
    Unknown,
    /// There was no file (a new session): a file found there at save time is another's.
    Absent,
    /// The content last read or written.
    Seen(crate::session::Stamp),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PromptKind {
    Note,
    SaveAs,
    Open,
    Export,
    ExportAll,
}

impl PromptKind {
    pub fn title(self) -> &'static str {
        match self {
            PromptKind::Note => "note (Enter adds, Esc cancels)",
            PromptKind::SaveAs => "save session as",
            PromptKind::Open => "open session file",
            PromptKind::Export => "export the current view as SVG to",
            PromptKind::ExportAll => "export every figure as SVG into folder",
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Prompt {
    pub kind: PromptKind,
    pub input: String,
}

/// The parameter editor: the fields of Appendix C and ω_max, each validated as typed.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamEditor {
    /// The parameters being edited (every accepted field already applied).
    pub params: Params,
    pub omega_max: f64,
    pub selected: usize,
    /// The text of the selected field.
    pub input: String,
    /// Why the input is refused, if it is.
    pub error: Option<String>,
}

/// The field names the editor lists: the parameters, then the continuation's ω_max.
pub fn editor_fields() -> Vec<&'static str> {
    let mut v: Vec<&'static str> = Params::leine2002()
        .values()
        .fields()
        .iter()
        .map(|f| f.0)
        .collect();
    v.push(OMEGA_MAX);
    v
}

pub const OMEGA_MAX: &str = "omega_max";

/// What a field of the editor is (Appendix C), shown beside its value.
pub fn field_doc(name: &str) -> &'static str {
    match name {
        "m" => "rotor mass [kg]",
        "c" => "lateral damping [N s/m]",
        "k" => "bending stiffness [N/m]",
        "m_f" => "added fluid mass [kg]",
        "D" => "fluid damping [N s/m]",
        "R" => "rotor radius [m]",
        "R_b" => "borehole radius [m] (> R)",
        "k_b" => "wall stiffness [N/m]",
        "c_b" => "wall damping [N s/m]",
        "mu_b" => "wall friction coefficient",
        "B1" => "nonlinear fluid stiffness",
        "B2" => "nonlinear fluid damping",
        "J" => "rotor inertia [kg m²]",
        "k_phi" => "torsional stiffness [N m]",
        "T0" => "bit friction torque [N m]",
        "delta" => "friction curve decay [s]",
        OMEGA_MAX => "continue up to ω [rad/s]",
        _ => "",
    }
}

impl ParamEditor {
    pub fn new(params: Params, omega_max: f64) -> ParamEditor {
        let mut e = ParamEditor {
            params,
            omega_max,
            selected: 0,
            input: String::new(),
            error: None,
        };
        e.input = e.value_text(0);
        e
    }

    pub fn value(&self, i: usize) -> f64 {
        let fields = self.params.values().fields();
        fields.get(i).map(|f| f.1).unwrap_or(self.omega_max)
    }

    pub fn value_text(&self, i: usize) -> String {
        format!("{}", self.value(i))
    }
}

/// The point under the cursor: indices into the displayed (projected) figure, and the
/// bifurcation when the cursor was put there by `n`/`N`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Cursor {
    pub branch: usize,
    pub point: usize,
    pub bifurcation: Option<usize>,
}

/// A computation in the worker thread, as the view sees it.
#[derive(Clone, Debug)]
pub struct Job {
    /// The worker's number of the job.
    pub id: u64,
    pub what: String,
    pub figure: u32,
    pub points: usize,
    /// Continuation points (or sweep steps) expected (from the last run, else a typical
    /// count).
    pub expected: usize,
    /// What `points` counts, for the gauge: "points" of a continuation, "steps" of a sweep.
    pub unit: &'static str,
    /// Seconds since the start, as of the last progress message (the view reads no clock).
    pub seconds: f64,
    /// The branches a figure has finished so far, streamed by the worker: drawn while the
    /// figure is not stored yet (provisional; the finished figure replaces them).
    pub branches: Vec<crate::diagram::BranchData>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    Info,
    Error,
}

/// The whole state.
pub struct App {
    pub session: Session,
    /// Where `s` saves; none after a failed open (the file that failed is never written).
    pub path: Option<PathBuf>,
    /// Files that failed to load in this run: the runtime refuses to save over them.
    pub refused: Vec<PathBuf>,
    /// The session is a shipped one (its file says `shipped: true`, wherever it was
    /// copied): a template, which `s` never writes; it asks for a new name.
    pub template: bool,
    /// The file as this notebook last read or wrote it (set by the runtime).
    pub disk: Disk,
    /// The file is open in another notebook (its lock names who): this one does not
    /// write it; `w` saves a copy under another name.
    pub read_only: Option<(PathBuf, String)>,
    /// The time (UTC) as of the last tick, for the timestamps of notes; the runtime keeps
    /// it current so that `update` reads no clock.
    pub now: String,
    /// Unsaved user work (notes, bookmarks, parameters); computed figures do not count.
    pub dirty: bool,
    /// Bumped on every change of the session, so the autosave knows what it has written.
    pub revision: u64,
    /// The figure shown (6–12, or 5: the sweep) and what its vertical axis shows.
    pub figure: u32,
    pub projection: Projection,
    /// The displayed figure (the stored one, projected); none while it is being computed.
    pub shown: Option<Figure>,
    /// The branches of the figure being computed that are finished, projected: drawn
    /// while `shown` is none (see [`App::drawn`]).
    pub provisional: Option<Figure>,
    /// The window [ω0, ω1, y0, y1] zoomed to; none: the whole figure.
    pub zoom: Option<[f64; 4]>,
    pub cursor: Option<Cursor>,
    /// The step under the cursor on the sweep figure (the diagram cursor is none there).
    pub sweep_cursor: Option<SweepCursor>,
    /// The two-parameter view (key `6`) is shown instead of the figure.
    pub two_param: bool,
    /// The point under the cursor in the two-parameter view.
    pub curve_cursor: Option<super::curves::CurveCursor>,
    pub mode: Mode,
    pub status: (Level, String),
    /// Status messages said so far, and their count as of the running job's own last word
    /// (its start, its cancelling): one said since (a note added, a save) is shown beside
    /// the job's gauge and kept when the job ends.
    pub said: u64,
    pub said_by_job: u64,
    pub job: Option<Job>,
    /// The last simulation from the cursor, shown in the side pane until dismissed.
    pub simulation: Option<SimTrace>,
    pub show_simulation: bool,
    pub theme: Theme,
    pub quit: bool,
    /// Continuation points of the last completed run of each figure (for the gauge).
    pub last_points: std::collections::BTreeMap<u32, usize>,
}

impl App {
    /// The notebook on a loaded session.
    pub fn with_session(session: Session, path: Option<PathBuf>, theme: Theme) -> App {
        let mut app = App {
            figure: session.view.figure,
            projection: session.view.projection,
            zoom: session.view.zoom,
            provisional: None,
            template: session.shipped,
            session,
            read_only: None,
            path,
            refused: Vec::new(),
            disk: Disk::Unknown,
            now: crate::session::now_utc(),
            dirty: false,
            revision: 0,
            shown: None,
            cursor: None,
            sweep_cursor: None,
            two_param: false,
            curve_cursor: None,
            mode: Mode::Normal,
            status: (Level::Info, "? shows every key".into()),
            said: 0,
            said_by_job: 0,
            job: None,
            simulation: None,
            show_simulation: false,
            theme,
            quit: false,
            last_points: Default::default(),
        };
        app.refresh_figure();
        app.curve_cursor = super::curves::home(&app.session.curves);
        if let Some(c) = app.session.view.cursor.clone() {
            app.place_cursor(&c);
        }
        app
    }

    /// The notebook after the file at `path` failed to load: the paper's set-up, no path
    /// to save to, and the error on screen.
    pub fn with_load_error(path: PathBuf, message: String, theme: Theme) -> App {
        let mut app = App::with_session(Session::leine2002(), None, theme);
        app.refused.push(path);
        app.mode = Mode::Message(format!(
            "{message}\n\nThe file is left as it is. The paper's set-up is open instead; \
             s asks where to save it."
        ));
        app.error(message);
        app
    }

    pub fn info(&mut self, s: impl Into<String>) {
        self.say(Level::Info, s.into());
    }

    pub fn error(&mut self, s: impl Into<String>) {
        self.say(Level::Error, s.into());
    }

    fn say(&mut self, level: Level, s: String) {
        self.status = (level, s);
        self.said += 1;
    }

    /// A word about the running job itself (it started, it is being cancelled): the job's
    /// end replaces it.
    pub fn job_info(&mut self, s: impl Into<String>) {
        self.info(s);
        self.said_by_job = self.said;
    }

    /// What the user was told while the running job ran, if anything.
    pub fn said_during_job(&self) -> Option<&(Level, String)> {
        (self.job.is_some() && self.said != self.said_by_job).then_some(&self.status)
    }

    /// The running job is over: gone from the state; returns what the user was told while
    /// it ran, for [`App::say_after`].
    pub fn end_job(&mut self) -> Option<(Level, String)> {
        let told = self.said_during_job().cloned();
        self.job = None;
        told
    }

    /// A job's last word (done, failed), said after what the user was told while it ran (a
    /// note added, a save): a result arriving in the background never takes that back.
    pub fn say_after(&mut self, told: Option<(Level, String)>, level: Level, s: String) {
        match told {
            None => self.say(level, s),
            Some((told_level, told)) => {
                let level = match told_level {
                    Level::Error => Level::Error,
                    Level::Info => level,
                };
                self.say(level, format!("{told} · {s}"));
            }
        }
    }

    /// Record a change of the session (notes, parameters, …).
    pub fn touch(&mut self) {
        self.dirty = true;
        self.revision += 1;
    }

    /// The stored figure number that figure `n` is drawn from (10–12 are zooms of 9).
    pub fn base_figure(n: u32) -> u32 {
        if n >= 10 { 9 } else { n }
    }

    /// What the diagram pane draws: the stored figure, else, while it is being computed,
    /// its branches finished so far.
    pub fn drawn(&self) -> Option<&Figure> {
        self.shown
            .as_ref()
            .or_else(|| self.job.as_ref().and(self.provisional.as_ref()))
    }

    /// The figure being computed, as far as it is (its finished branches, provisional,
    /// in the projection shown), when the figure shown is that one and is not stored yet.
    pub fn build_provisional(&self) -> Option<Figure> {
        let job = self.job.as_ref()?;
        let same =
            job.figure == self.figure || (job.figure == 9 && (10..=12).contains(&self.figure));
        if !same || job.branches.is_empty() || self.shown.is_some() {
            return None;
        }
        let y_axis = crate::diagram::y_axis(job.figure);
        let fig = Figure {
            figure: self.figure,
            title: match job.branches.len() {
                1 => "provisional: 1 branch so far".into(),
                n => format!("provisional: {n} branches so far"),
            },
            x_label: "rotary speed ω [rad/s]".into(),
            y_label: match y_axis {
                crate::diagram::YAxis::Radius => "r, max r [m]".into(),
                crate::diagram::YAxis::WMin => "min dϕ/dt [rad/s]".into(),
            },
            y_axis,
            window: None,
            branches: job.branches.clone(),
            bifurcations: Vec::new(),
        };
        Some(project(&fig, self.projection))
    }

    /// Whether the sweep figure is shown.
    pub fn on_sweep(&self) -> bool {
        self.figure == SWEEP_FIGURE
    }

    /// Re-derive the displayed figure from the session after the figure, the projection or
    /// the stored figures changed; the cursor is kept on its point where it can be.
    pub fn refresh_figure(&mut self) {
        let keep = self.cursor_ref();
        self.shown = self
            .session
            .figure(self.figure)
            .map(|f| project(&f, self.projection));
        self.provisional = self.build_provisional();
        self.cursor = None;
        match keep {
            Some(r) if self.place_cursor(&r) => {}
            _ => self.cursor_home(),
        }
        self.sweep_cursor = match (&self.session.sweep, self.on_sweep()) {
            (Some(sw), true) => super::sweep::valid(sw, self.sweep_cursor),
            _ => None,
        };
    }

    /// Put the cursor on the first point of the first branch.
    pub fn cursor_home(&mut self) {
        self.cursor = self
            .shown
            .as_ref()
            .and_then(|f| f.branches.iter().position(|b| !b.points.is_empty()))
            .map(|branch| Cursor {
                branch,
                point: 0,
                bifurcation: None,
            });
    }

    /// The cursor as a reference that survives recomputation and saving.
    pub fn cursor_ref(&self) -> Option<PointRef> {
        let (fig, c) = (self.shown.as_ref()?, self.cursor?);
        let b = fig.branches.get(c.branch)?;
        let p = b.points.get(c.point)?;
        Some(PointRef {
            figure: self.figure,
            branch: b.label.clone(),
            index: c.point,
            omega: p.omega,
        })
    }

    /// Move the cursor to a referenced point of the displayed figure: the branch by label,
    /// the point by index if it still has that ω, else the point nearest in ω.
    pub fn place_cursor(&mut self, r: &PointRef) -> bool {
        let Some(fig) = self.shown.as_ref() else {
            return false;
        };
        let Some(branch) = fig.branches.iter().position(|b| b.label == r.branch) else {
            return false;
        };
        let pts = &fig.branches[branch].points;
        let point = match pts.get(r.index) {
            Some(p) if (p.omega - r.omega).abs() <= 1e-12 * r.omega.abs().max(1.0) => r.index,
            _ => match super::navigate::nearest_in_omega(pts, r.omega) {
                Some(i) => i,
                None => return false,
            },
        };
        self.cursor = Some(Cursor {
            branch,
            point,
            bifurcation: None,
        });
        true
    }

    /// The session as it is to be saved: the view state written into it.
    pub fn session_to_save(&self) -> Session {
        let mut s = self.session.clone();
        // What the notebook writes is the user's own, never a shipped template.
        s.shipped = false;
        s.view.figure = self.figure;
        s.view.projection = self.projection;
        s.view.zoom = self.zoom;
        s.view.cursor = self.cursor_ref();
        s
    }
}
