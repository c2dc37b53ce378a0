//! The diagram pane: the figure in its projection, in the window shown, with tick values
//! on both axes, branch labels, bifurcation markers (◆ discontinuous, ● smooth) labelled as
//! in the paper, and the cursor.

use super::num;
use super::shapes::BranchLine;
use crate::tui::app::App;
use crate::tui::navigate::y_of;
use crate::tui::update::window;
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::Canvas;
use ratatui::widgets::{Block, Paragraph, Wrap};

/// Width of the y tick labels.
const GUTTER: u16 = 8;

pub fn render(frame: &mut Frame, area: Rect, app: &App) {
    // A figure being computed is drawn as far as it is: its finished branches.
    match app.drawn() {
        Some(fig) => render_figure(frame, area, app, fig),
        None => not_computed(frame, area, app),
    }
}

/// The pane of a figure that is neither stored nor has branches computed yet.
fn not_computed(frame: &mut Frame, area: Rect, app: &App) {
    let what = match &app.job {
        Some(j) => format!("{}… the gauge below shows progress; Esc cancels.", j.what),
        None => format!("Fig. {} is not computed: r computes it.", app.figure),
    };
    let title = Span::styled(format!(" Fig. {} ", app.figure), app.theme.title());
    frame.render_widget(
        Paragraph::new(what)
            .wrap(Wrap { trim: true })
            .block(Block::bordered().title(title)),
        area,
    );
}

fn render_figure(frame: &mut Frame, area: Rect, app: &App, fig: &crate::diagram::Figure) {
    let th = app.theme;
    let title = format!(" Fig. {} — {} ", fig.figure, fig.title);
    let block = Block::bordered()
        .title(Span::styled(title, th.title()))
        .title_bottom(Line::from(format!(" {} ↑  ω → ", fig.y_label)).right_aligned());
    let inner = block.inner(area);
    frame.render_widget(block, area);
    if fig.branches.is_empty() {
        frame.render_widget(
            Paragraph::new(
                "No solution of this figure has this measure; v changes the projection.",
            )
            .wrap(Wrap { trim: true }),
            inner,
        );
        return;
    }
    let w = window(app);
    let plot = plot_area(frame, inner, w);
    let cursor = crate::tui::update::cursor_xy(app);
    let canvas = Canvas::default()
        .marker(Marker::Braille)
        .x_bounds([w[0], w[1]])
        .y_bounds([w[2], w[3]])
        .paint(|ctx| {
            for (k, b) in fig.branches.iter().enumerate() {
                ctx.draw(&BranchLine {
                    branch: b,
                    axis: fig.y_axis,
                    color: th.branch(k),
                });
            }
            ctx.layer();
            let inside = |x: f64, y: f64| x >= w[0] && x <= w[1] && y >= w[2] && y <= w[3];
            for (k, b) in fig.branches.iter().enumerate() {
                let visible: Vec<_> = b
                    .points
                    .iter()
                    .filter(|p| inside(p.omega, y_of(fig, p)))
                    .collect();
                if let Some(mid) = visible.get(visible.len() / 2) {
                    ctx.print(
                        mid.omega,
                        y_of(fig, mid),
                        Span::styled(b.label.clone(), th.fg(th.branch(k))),
                    );
                }
            }
            for bif in fig.bifurcations.iter().filter(|b| inside(b.omega, b.y)) {
                let mark = if bif.discontinuous { "◆" } else { "●" };
                ctx.print(bif.omega, bif.y, Span::raw(format!("{mark}{}", bif.label)));
            }
            if let Some((x, y)) = cursor.filter(|&(x, y)| inside(x, y)) {
                ctx.print(x, y, Span::styled("✚", th.highlight()));
            }
        });
    frame.render_widget(canvas, plot);
}

/// The plotting area of a pane's inside, with the tick values of the window drawn to its
/// left and below it (shared by the diagrams and the sweep figure).
pub(super) fn plot_area(frame: &mut Frame, inner: Rect, w: [f64; 4]) -> Rect {
    let [plot_row, x_ticks] =
        Layout::vertical([Constraint::Min(1), Constraint::Length(1)]).areas(inner);
    let [y_ticks, plot] =
        Layout::horizontal([Constraint::Length(GUTTER), Constraint::Min(1)]).areas(plot_row);
    ticks(frame, y_ticks, x_ticks, plot, w);
    plot
}

/// Tick values: three on the y axis, three on ω.
fn ticks(frame: &mut Frame, y_area: Rect, x_area: Rect, plot: Rect, w: [f64; 4]) {
    let h = y_area.height;
    if h == 0 || x_area.height == 0 || plot.width < 24 {
        return;
    }
    let buf = frame.buffer_mut();
    if h >= 1 {
        let rows = [(0, w[3]), (h / 2, 0.5 * (w[2] + w[3])), (h - 1, w[2])];
        for (row, v) in rows {
            let s = format!("{:>width$}", short(v), width = (GUTTER - 1) as usize);
            buf.set_string(
                y_area.x,
                y_area.y + row,
                s,
                ratatui::style::Style::default(),
            );
        }
    }
    let (left, mid, right) = (short(w[0]), short(0.5 * (w[0] + w[1])), short(w[1]));
    let y = x_area.y;
    buf.set_string(plot.x, y, &left, ratatui::style::Style::default());
    let mx = plot.x + plot.width / 2;
    buf.set_string(
        mx.saturating_sub(mid.len() as u16 / 2),
        y,
        &mid,
        ratatui::style::Style::default(),
    );
    let rx = (plot.x + plot.width).saturating_sub(right.len() as u16);
    buf.set_string(rx, y, &right, ratatui::style::Style::default());
}

/// A tick value in at most 7 characters.
fn short(v: f64) -> String {
    let s = format!("{v:.3}");
    if s.len() <= 7 {
        s
    } else {
        num(v).chars().take(7).collect()
    }
}
