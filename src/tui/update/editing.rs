//! Text entry: the one-line prompts (note, paths) and what their submission does, where a
//! save goes, and the parameter editor that validates each field as it is typed.

use super::super::action::Effect;
use super::super::app::{App, Mode, OMEGA_MAX, ParamEditor, Prompt, PromptKind, editor_fields};
use super::{missing_figure, prompt};
use crate::model::Params;
use crate::session::Note;
use ratatui::crossterm::event::{KeyCode, KeyEvent};
use std::path::PathBuf;

/// Where a save goes without asking: the session's file, unless it is a shipped session
/// (those stay small and hand-readable; the user names a copy). A session whose file failed
/// to load has no file here; the runtime also refuses any save over such a file.
pub(super) fn save_target(app: &App) -> Option<PathBuf> {
    app.path.clone().filter(|_| !app.template)
}

pub(super) fn default_save_path(app: &App) -> String {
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

pub(super) fn save(app: &mut App) -> Vec<Effect> {
    match save_target(app) {
        Some(p) => vec![Effect::Save(p)],
        None => {
            prompt(app, PromptKind::SaveAs, default_save_path(app));
            if app.template {
                app.info("shipped session: it is not written; save as a new file");
            }
            vec![]
        }
    }
}

pub(super) fn text_edit(input: &mut String, k: KeyEvent) {
    match k.code {
        KeyCode::Char(c) => input.push(c),
        KeyCode::Backspace => {
            input.pop();
        }
        _ => {}
    }
}

pub(super) fn prompt_key(app: &mut App, mut p: Prompt, k: KeyEvent) -> Vec<Effect> {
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

pub(super) fn submit(app: &mut App, p: Prompt) -> Vec<Effect> {
    let text = p.input.trim().to_string();
    if text.is_empty() {
        app.error("nothing entered");
        return vec![];
    }
    let path = PathBuf::from(&text);
    match p.kind {
        PromptKind::Note => {
            // In the two-parameter view the diagram's cursor is not shown: a plain note.
            let point = app.cursor_ref().filter(|_| !app.two_param);
            let at = point
                .as_ref()
                .map(|r| format!(" at {} ω = {:.5}", r.branch, r.omega))
                .unwrap_or_default();
            app.session.notes.push(Note {
                time: app.now.clone(),
                text,
                point,
            });
            app.touch();
            app.info(format!("note added{at}"));
            vec![]
        }
        PromptKind::SaveAs => {
            vec![Effect::Save(path)]
        }
        PromptKind::Open => vec![Effect::Open(path)],
        PromptKind::Export => vec![Effect::ExportView(path)],
        PromptKind::ExportAll => vec![Effect::ExportAll(path)],
    }
}

pub(super) fn params_key(app: &mut App, mut e: ParamEditor, k: KeyEvent) -> Vec<Effect> {
    let fields = editor_fields();
    let select = |e: &mut ParamEditor, i: usize| {
        e.selected = i;
        e.input = e.value_text(i);
        e.error = None;
    };
    match k.code {
        KeyCode::Esc => {
            // A value typed but not yet accepted with Enter is applied too, as the title
            // says ("Esc apply & close"); an invalid one keeps the editor open with its
            // error rather than being dropped without a word.
            if e.input.trim() != e.value_text(e.selected).trim()
                && let Err(err) = accept(&mut e, &fields)
            {
                e.error = Some(err);
                app.mode = Mode::Params(e);
                return vec![];
            }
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
pub(super) fn accept(e: &mut ParamEditor, fields: &[&str]) -> Result<(), String> {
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
pub(super) fn apply_params(app: &mut App, e: ParamEditor) -> Vec<Effect> {
    change_params(app, e.params, e.omega_max)
}

/// New parameters and ω_max for the session: the stored figures (made for the old values)
/// and the sweep are dropped and the shown figure is recomputed; nothing when they are
/// the session's own.
pub(super) fn change_params(app: &mut App, params: Params, omega_max: f64) -> Vec<Effect> {
    let changed = params != app.session.params || omega_max != app.session.continuation.omega_max;
    if !changed {
        app.info("parameters unchanged");
        return vec![];
    }
    if params != app.session.params {
        // A sweep belongs to the parameters it was run with.
        app.session.sweep = None;
    }
    app.session.params = params;
    app.session.continuation.omega_max = omega_max;
    app.session.figures.clear();
    app.touch();
    app.refresh_figure();
    app.info("parameters changed; the stored figures are recomputed as they are shown");
    if app.job.is_some() {
        let mut v = vec![Effect::CancelJob];
        app.job = None;
        v.extend(missing_figure(app));
        return v;
    }
    missing_figure(app)
}
