//! The inspector on the sweep figure: the step under the cursor — ω, direction, class,
//! mean and max r, min and max w, mean bit torque, the fractions of time in stick and
//! rolling — and, on a jump, its from/to class and the bifurcation of the diagram it was
//! matched to (or why none was).

use super::num;
use crate::sweep::{Jump, StepResult, Sweep};
use crate::tui::app::App;
use crate::tui::sweep::{self as sw, direction_name};
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph, Wrap};

pub fn render(frame: &mut Frame, area: Rect, app: &App) {
    let th = app.theme;
    let found = app.session.sweep.as_ref().and_then(|sweep| {
        let c = app.sweep_cursor?;
        Some((sweep, c, sw::step_at(sweep, c)?))
    });
    let Some((sweep, c, s)) = found else {
        let block = Block::bordered().title(" inspector ");
        frame.render_widget(Paragraph::new("no sweep step").block(block), area);
        return;
    };
    let n = sweep.direction(c.direction).count();
    let title = format!(
        " sweep {} · step {}/{n} ",
        direction_name(c.direction),
        c.index + 1
    );
    let block = Block::bordered().title(Span::styled(title, th.title()));
    let mut lines = step_lines(s, app);
    if let Some((_, j)) = sw::jump_onto(sweep, s) {
        lines.extend(jump_lines(j, sweep, app));
    }
    frame.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: false })
            .block(block),
        area,
    );
}

fn kv(k: &str, v: String) -> Span<'static> {
    Span::raw(format!("{k} = {v}  "))
}

fn percent(f: f64) -> String {
    format!("{:.1} %", 100.0 * f)
}

/// The step and its measures.
pub fn step_lines(s: &StepResult, app: &App) -> Vec<Line<'static>> {
    let th = app.theme;
    let m = &s.measures;
    let mut v = vec![
        Line::from(Span::styled(s.class.name().to_string(), th.title())),
        Line::from(vec![
            kv("ω", num(s.omega)),
            Span::raw(format!("sweep {}", direction_name(s.direction))),
        ]),
        Line::from(format!("r: mean {}, max {}", num(m.r_mean), num(m.r_max))),
        Line::from(format!("w: {} … {}", num(m.w_min), num(m.w_max))),
        Line::from(kv("mean T_bit", num(m.torque_mean))),
        Line::from(vec![
            kv("stick", percent(m.stick_fraction)),
            kv("rolling", percent(m.rolling_fraction)),
        ]),
    ];
    let mut flags = vec![];
    if s.seeded {
        flags.push("imperfection seeded");
    }
    if s.retried {
        flags.push("run again at tighter tolerances");
    }
    if !flags.is_empty() {
        v.push(Line::from(Span::styled(flags.join("; "), th.dim())));
    }
    v
}

/// A jump: the classes either side and the bifurcation it belongs to.
fn jump_lines(j: &Jump, sweep: &Sweep, app: &App) -> Vec<Line<'static>> {
    let th = app.theme;
    let mut v = vec![
        Line::from(""),
        Line::from(Span::styled(
            format!(
                "jump {} after ω = {}",
                direction_name(j.direction),
                num(j.omega_before)
            ),
            th.cursor(),
        )),
        Line::from(format!("from {}", j.from_class.name())),
        Line::from(format!("to {}", j.to_class.name())),
    ];
    match &j.bifurcation {
        Some(b) => {
            v.push(Line::from(format!(
                "≈ {} ({}) on {}",
                b.label,
                super::kind_name(b.kind),
                b.branch
            )));
            v.push(Line::from(vec![
                kv("at ω", num(b.omega)),
                kv("Δω", num(b.distance)),
            ]));
        }
        None if app.session.figures.contains_key(&9) => v.push(Line::from(format!(
            "no bifurcation of Fig. 9 within a step ({})",
            num(sweep.settings.step)
        ))),
        None => v.push(Line::from(
            "unmatched: Fig. 9 is not stored (4 computes it; the jumps are matched then)",
        )),
    }
    v
}
