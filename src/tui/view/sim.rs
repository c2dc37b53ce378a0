//! The simulation pane (`t`): the time history of w and r, and the phase portrait — (φ, ϕ̇)
//! as in the paper's Fig. 7a where the model has torsion, (r, ṙ) for the Whirl Model.
//! Esc returns to the inspector.

use crate::tui::app::App;
use crate::tui::simulate::SimTrace;
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::symbols::Marker;
use ratatui::text::Span;
use ratatui::widgets::{Axis, Block, Chart, Dataset, GraphType};

fn bounds(v: &[f64]) -> [f64; 2] {
    let (lo, hi) = v
        .iter()
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if !lo.is_finite() {
        return [0.0, 1.0];
    }
    let pad = ((hi - lo) * 0.05).max(1e-9);
    [lo - pad, hi + pad]
}

fn axis(title: &'static str, b: [f64; 2]) -> Axis<'static> {
    Axis::default()
        .title(title)
        .bounds(b)
        .labels([format!("{:.2}", b[0]), format!("{:.2}", b[1])])
}

pub fn render(frame: &mut Frame, area: Rect, app: &App, tr: &SimTrace) {
    let th = app.theme;
    let block =
        Block::bordered().title(Span::styled(format!(" t: {} ", tr.trace.title), th.title()));
    let inner = block.inner(area);
    frame.render_widget(block, area);
    let [top, bottom] =
        Layout::vertical([Constraint::Percentage(50), Constraint::Percentage(50)]).areas(inner);
    let against_t = |x: &[f64]| -> Vec<(f64, f64)> {
        tr.trace.t.iter().copied().zip(x.iter().copied()).collect()
    };
    let (tw, tr_r) = (against_t(&tr.trace.w), against_t(&tr.trace.r));
    let mut both = tr.trace.w.clone();
    both.extend(&tr.trace.r);
    let history = Chart::new(vec![
        Dataset::default()
            .name("w")
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(th.fg(th.branch(0)))
            .data(&tw),
        Dataset::default()
            .name("r")
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(th.fg(th.branch(1)))
            .data(&tr_r),
    ])
    .x_axis(axis("t", bounds(&tr.trace.t)))
    .y_axis(axis("w, r", bounds(&both)));
    frame.render_widget(history, top);
    let (xs, ys): (Vec<f64>, Vec<f64>) = tr.portrait.iter().copied().unzip();
    let (xl, yl) = tr.portrait_axes;
    let portrait = Chart::new(vec![
        Dataset::default()
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(th.fg(th.branch(2)))
            .data(&tr.portrait),
    ])
    .x_axis(axis(xl, bounds(&xs)))
    .y_axis(axis(yl, bounds(&ys)));
    frame.render_widget(portrait, bottom);
}
