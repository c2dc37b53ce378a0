//! The two-parameter view (key `6`): the session's curves in the (ω, p) plane of the
//! curve under the cursor — each curve a polyline labelled with the bifurcation it follows,
//! the current one in the cursor's colour, codimension-2 points marked ◆ with their short
//! names (GH, BT, CP, LP, wall), the cursor ✚ — and the inspector with the point's ω, p,
//! test functions and eigenvalues. Labels and markers, not colours, tell the curves apart,
//! so the view reads the same under `NO_COLOR`.

use super::diagram::plot_area;
use super::num;
use super::sweep::polyline;
use crate::plot::codim2_short;
use crate::tui::app::App;
use crate::tui::curves::{self as cv};
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::Canvas;
use ratatui::widgets::{Block, Paragraph, Wrap};

pub fn render(frame: &mut Frame, area: Rect, app: &App) {
    let th = app.theme;
    let curves = &app.session.curves;
    let found = app.curve_cursor.and_then(|c| Some((c, cv::at(curves, c)?)));
    let Some((c, (current, q))) = found else {
        let block = Block::bordered().title(Span::styled(" two-parameter curves ", th.title()));
        frame.render_widget(
            Paragraph::new(cv::NO_CURVES)
                .wrap(Wrap { trim: true })
                .block(block),
            area,
        );
        return;
    };
    let param = current.param.as_str();
    let title = format!(" curves in (ω, {param}) ");
    let block = Block::bordered()
        .title(Span::styled(title, th.title()))
        .title_bottom(Line::from(format!(" {param} ↑  ω → ")).right_aligned());
    let inner = block.inner(area);
    frame.render_widget(block, area);
    let w = cv::window(curves, param);
    let plot = plot_area(frame, inner, w);
    let plane = cv::in_plane(curves, param);
    let canvas = Canvas::default()
        .marker(Marker::Braille)
        .x_bounds([w[0], w[1]])
        .y_bounds([w[2], w[3]])
        .paint(|ctx| {
            for (k, (i, curve)) in plane.iter().enumerate() {
                let color = match *i == c.curve {
                    true => th.accent(0),
                    false => th.branch(k + 1),
                };
                let pts: Vec<(f64, f64)> = curve.points.iter().map(|q| (q.omega, q.p)).collect();
                polyline(ctx, &pts, w, color);
            }
            ctx.layer();
            for (i, curve) in &plane {
                if let Some(mid) = curve.points.get(curve.points.len() / 2) {
                    let style = match *i == c.curve {
                        true => th.title(),
                        false => th.dim(),
                    };
                    ctx.print(
                        mid.omega,
                        mid.p,
                        Span::styled(curve.bifurcation.clone(), style),
                    );
                }
                for d in &curve.codim2_points {
                    let text = format!("◆{}", codim2_short(&d.kind));
                    ctx.print(d.omega, d.p, Span::styled(text, th.cursor()));
                }
            }
            ctx.print(q.omega, q.p, Span::styled("✚", th.highlight()));
        });
    frame.render_widget(canvas, plot);
}

/// The inspector: the curve, the point under the cursor and its spectrum.
pub fn inspector(frame: &mut Frame, area: Rect, app: &App) {
    let th = app.theme;
    let curves = &app.session.curves;
    let found = app.curve_cursor.and_then(|c| Some((c, cv::at(curves, c)?)));
    let Some((c, (curve, q))) = found else {
        let block = Block::bordered().title(" inspector ");
        frame.render_widget(Paragraph::new("no curve point").block(block), area);
        return;
    };
    let title = format!(
        " {} · {}/{} · point {}/{} ",
        curve.title(),
        c.curve + 1,
        curves.len(),
        c.point + 1,
        curve.points.len()
    );
    let block = Block::bordered().title(Span::styled(title, th.title()));
    let kind = match curve.curve {
        crate::diagram::curve::CurveKind::Hopf => "Hopf curve",
        crate::diagram::curve::CurveKind::Fold => "fold curve",
        crate::diagram::curve::CurveKind::Boundary => "boundary curve",
        crate::diagram::curve::CurveKind::NeimarkSacker => "Neimark–Sacker curve",
    };
    let mut lines = vec![
        Line::from(Span::styled(
            format!("{kind}, Fig. {}", curve.figure),
            th.title(),
        )),
        Line::from(format!("mode {}", curve.mode)),
        Line::from(format!(
            "ω = {}  {} = {}",
            num(q.omega),
            curve.param,
            num(q.p)
        )),
    ];
    if let Some(f) = q.frequency {
        lines.push(Line::from(format!("Hopf frequency {}", num(f))));
    }
    for d in cv::codim2_at(curves, c) {
        let located = if d.located { "" } else { " (not converged)" };
        lines.push(Line::from(Span::styled(
            format!(
                "◆ {} at {} = {}{located}",
                codim2_short(&d.kind),
                curve.param,
                num(d.p)
            ),
            th.cursor(),
        )));
    }
    lines.push(Line::from("test functions:"));
    for (name, v) in &q.tests.0 {
        lines.push(Line::from(format!(" {name} = {}", num(*v))));
    }
    if let Some(t) = q.period {
        lines.push(Line::from(format!("period T = {}", num(t))));
    }
    lines.push(Line::from(match q.period {
        Some(_) => "multipliers (|·|):",
        None => "eigenvalues (|·|):",
    }));
    for [re, im] in &q.eigenvalues {
        let sign = if *im < 0.0 { '-' } else { '+' };
        lines.push(Line::from(format!(
            " {} {sign} {}i |{}|",
            num(*re),
            num(im.abs()),
            num(re.hypot(*im))
        )));
    }
    lines.push(Line::from(Span::styled(
        format!("Enter: Fig. {} at this {}", curve.figure, curve.param),
        th.dim(),
    )));
    frame.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: false })
            .block(block),
        area,
    );
}
