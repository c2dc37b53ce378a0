//! The inspector: the solution under the cursor — ω, the measure, the period, the state,
//! the event structure of a periodic solution (stick, contact, rolling phases) and its
//! eigenvalues or Floquet multipliers, listed with moduli and drawn in the complex plane
//! with the imaginary axis or the unit circle. At a bifurcation reached with `n`/`N` it
//! shows the spectra before and after and, at a discontinuous one, the jump path of
//! (1 − q)Φ₋ + qΦ₊ for q in [0, 1] with the q where a value crosses the boundary.

use super::{kind_name, num};
use crate::continuation::SpectrumKind;
use crate::diagram::{Bifurcation, BranchData, Figure, PointData, SolutionKind};
use crate::tui::app::App;
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Color;
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::{Canvas, Circle, Line as CLine, Points};
use ratatui::widgets::{Block, Paragraph, Wrap};

/// What the complex-plane plot shows.
struct Plane<'a> {
    multipliers: bool,
    /// (values, colour, marker text) sets.
    sets: Vec<(&'a [[f64; 2]], Color)>,
    /// The jump path samples.
    path: Vec<[f64; 2]>,
}

pub fn render(frame: &mut Frame, area: Rect, app: &App) {
    let th = app.theme;
    let (Some(fig), Some(c)) = (app.shown.as_ref(), app.cursor) else {
        let block = Block::bordered().title(" inspector ");
        frame.render_widget(
            Paragraph::new("no point under the cursor").block(block),
            area,
        );
        return;
    };
    let b = &fig.branches[c.branch];
    let p = &b.points[c.point];
    let bif = c.bifurcation.and_then(|i| fig.bifurcations.get(i));
    let (title, lines, plane) = match bif {
        Some(bif) => (
            format!(" {} ", bif.label),
            bifurcation_lines(bif, app),
            bif_plane(bif, app),
        ),
        None => (
            format!(" {} · point {}/{} ", b.label, c.point + 1, b.points.len()),
            point_lines(fig, b, p, app),
            point_plane(p, app),
        ),
    };
    let block = Block::bordered().title(Span::styled(title, th.title()));
    let inner = block.inner(area);
    frame.render_widget(block, area);
    let plot_h = (inner.height * 2 / 5).clamp(5.min(inner.height), 14);
    let [text_area, plot_area] =
        Layout::vertical([Constraint::Min(1), Constraint::Length(plot_h)]).areas(inner);
    frame.render_widget(Paragraph::new(lines).wrap(Wrap { trim: false }), text_area);
    if let Some(plane) = plane {
        draw_plane(frame, plot_area, app, &plane);
    }
}

fn kv(k: &str, v: String) -> Span<'static> {
    Span::raw(format!("{k} = {v}  "))
}

fn point_lines(fig: &Figure, b: &BranchData, p: &PointData, app: &App) -> Vec<Line<'static>> {
    let th = app.theme;
    let kind = match b.kind {
        SolutionKind::Equilibrium => "equilibrium",
        SolutionKind::Periodic => "periodic",
    };
    let stab = if p.stable { "stable" } else { "unstable" };
    let mut v = vec![
        Line::from(vec![
            Span::raw(format!("{kind}, ")),
            Span::styled(stab.to_string(), th.title()),
        ]),
        Line::from(format!("mode {}", b.mode)),
        Line::from(vec![kv("ω", num(p.omega)), kv("y", num(fig.y_axis.of(p)))]),
    ];
    let mut m = vec![];
    if let Some(r) = p.r.filter(|_| {
        fig.y_axis == crate::diagram::YAxis::Radius
            && app.projection == crate::session::Projection::Figure
    }) {
        m.push(kv("r", num(r)));
    }
    if let Some(r) = p.r_max {
        m.push(kv("r_max", num(r)));
    }
    if let Some(t) = p.period {
        m.push(kv("T", num(t)));
    }
    m.push(kv("w_min", num(p.w_min)));
    v.push(Line::from(m));
    let state: Vec<String> = p
        .state
        .0
        .iter()
        .map(|(k, x)| format!("{k}={}", num(*x)))
        .collect();
    v.push(Line::from(format!("state: {}", state.join(" "))));
    if !p.events.is_empty() {
        v.push(Line::from(format!("phases: {}", phases(&p.events))));
        v.push(Line::from(format!("events: {}", p.events.join(" → "))));
    }
    let (name, spec) = spectrum(p);
    if let Some(s) = spec {
        v.push(Line::from(Span::styled(
            format!("{name} (|·|):"),
            th.title(),
        )));
        v.extend(values(s, 6));
    }
    v
}

/// The phases of one period — stick of the bit, contact with the wall, pure rolling — by
/// how often each starts.
pub fn phases(events: &[String]) -> String {
    let count = |e: &str| events.iter().filter(|x| *x == e).count();
    let list: Vec<String> = [
        ("stick", "stick_start"),
        ("contact", "contact_start"),
        ("rolling", "roll_start"),
    ]
    .iter()
    .filter_map(|(name, start)| match count(start) {
        0 => None,
        1 => Some(name.to_string()),
        n => Some(format!("{n}× {name}")),
    })
    .collect();
    if list.is_empty() {
        "no stick, contact or rolling phase".into()
    } else {
        list.join(", ")
    }
}

fn spectrum(p: &PointData) -> (&'static str, Option<&[[f64; 2]]>) {
    match (&p.multipliers, &p.eigenvalues) {
        (Some(m), _) => ("Floquet multipliers", Some(m.as_slice())),
        (None, Some(e)) => ("eigenvalues", Some(e.as_slice())),
        _ => ("spectrum", None),
    }
}

/// The largest values first (by real part or modulus), at most `n` lines.
fn values(s: &[[f64; 2]], n: usize) -> Vec<Line<'static>> {
    let mut s: Vec<[f64; 2]> = s.to_vec();
    s.sort_by(|a, b| b[0].hypot(b[1]).total_cmp(&a[0].hypot(a[1])));
    let mut out: Vec<Line> = s
        .iter()
        .take(n)
        .map(|z| {
            let sign = if z[1] < 0.0 { '-' } else { '+' };
            Line::from(format!(
                " {} {sign} {}i |{}|",
                num(z[0]),
                num(z[1].abs()),
                num(z[0].hypot(z[1]))
            ))
        })
        .collect();
    if s.len() > n {
        out.push(Line::from(format!(" … {} more", s.len() - n)));
    }
    out
}

fn bifurcation_lines(bif: &Bifurcation, app: &App) -> Vec<Line<'static>> {
    let th = app.theme;
    let mut v = vec![
        Line::from(Span::styled(kind_name(bif.kind).to_string(), th.title())),
        Line::from(format!("on {}", bif.branch)),
        Line::from(vec![kv("ω", num(bif.omega)), kv("y", num(bif.y))]),
    ];
    if !bif.converged {
        v.push(Line::from("(location not converged)"));
    }
    if let (Some(a), Some(b)) = (&bif.events_before, &bif.events_after) {
        v.push(Line::from(format!(
            "events {} ⇒ {}",
            a.join(","),
            b.join(",")
        )));
    }
    let multipliers = bif_has_multipliers(bif, app);
    let (values_name, matrix) = if multipliers {
        ("Floquet multipliers", "Φ")
    } else {
        ("eigenvalues", "J")
    };
    if let Some(path) = &bif.jump_path {
        // The set-valued jump between the two sides, and where along it a value crosses
        // the stability boundary (with the change of the number of unstable values).
        v.push(Line::from(format!(
            "jump (1−q){matrix}₋+q{matrix}₊, crossings:"
        )));
        if path.crossings.is_empty() {
            v.push(Line::from(" none"));
        }
        for c in &path.crossings {
            v.push(Line::from(Span::styled(
                format!(" q = {:.4}: {:+} unstable", c.q, c.change),
                th.cursor(),
            )));
        }
    }
    let side = |name: &str, s: &Option<Vec<[f64; 2]>>, v: &mut Vec<Line<'static>>| {
        if let Some(s) = s {
            v.push(Line::from(Span::styled(format!("{name}:"), th.title())));
            v.extend(values(s, 3));
        }
    };
    side(&format!("{values_name} before (×)"), &bif.before, &mut v);
    side(&format!("{values_name} after (+)"), &bif.after, &mut v);
    for (k, x) in &bif.details.0 {
        v.push(Line::from(format!("{k} = {}", num(*x))));
    }
    if bif.before.is_none() && bif.after.is_none() {
        // A smooth bifurcation: the spectrum of its point.
        if let Some(p) = point_at(app) {
            let (name, spec) = spectrum(p);
            if let Some(s) = spec {
                v.push(Line::from(Span::styled(format!("{name}:"), th.title())));
                v.extend(values(s, 4));
            }
        }
    }
    v
}

/// Whether the bifurcation's spectra are Floquet multipliers (periodic branches) or
/// eigenvalues (equilibria): the jump path's kind, else the spectrum of the point under the
/// cursor.
fn bif_has_multipliers(bif: &Bifurcation, app: &App) -> bool {
    match &bif.jump_path {
        Some(p) => p.kind == SpectrumKind::Multipliers,
        None => point_at(app).is_some_and(|p| p.multipliers.is_some()),
    }
}

fn point_at(app: &App) -> Option<&PointData> {
    let (f, c) = (app.shown.as_ref()?, app.cursor?);
    f.branches.get(c.branch)?.points.get(c.point)
}

fn point_plane<'a>(p: &'a PointData, app: &App) -> Option<Plane<'a>> {
    let th = app.theme;
    match (&p.multipliers, &p.eigenvalues) {
        (Some(m), _) => Some(Plane {
            multipliers: true,
            sets: vec![(m, th.accent(0))],
            path: vec![],
        }),
        (None, Some(e)) => Some(Plane {
            multipliers: false,
            sets: vec![(e, th.accent(0))],
            path: vec![],
        }),
        _ => None,
    }
}

fn bif_plane<'a>(bif: &'a Bifurcation, app: &'a App) -> Option<Plane<'a>> {
    let th = app.theme;
    let Some(path) = &bif.jump_path else {
        return point_at(app).and_then(|p| point_plane(p, app));
    };
    let mut sets = vec![];
    if let Some(b) = &bif.before {
        sets.push((b.as_slice(), th.accent(0)));
    }
    if let Some(a) = &bif.after {
        sets.push((a.as_slice(), th.accent(1)));
    }
    Some(Plane {
        multipliers: path.kind == crate::continuation::SpectrumKind::Multipliers,
        sets,
        path: path
            .samples
            .iter()
            .flat_map(|s| s.values.iter().copied())
            .collect(),
    })
}

fn draw_plane(frame: &mut Frame, area: Rect, app: &App, plane: &Plane) {
    let th = app.theme;
    let all = plane
        .sets
        .iter()
        .flat_map(|s| s.0.iter())
        .chain(plane.path.iter());
    let mut ext = if plane.multipliers { 1.2f64 } else { 0.1f64 };
    for z in all {
        if z[0].is_finite() && z[1].is_finite() {
            ext = ext.max(z[0].abs() * 1.1).max(z[1].abs() * 1.1);
        }
    }
    // Cells are about twice as tall as wide: keep circles round.
    let aspect = (area.width as f64 / 2.0) / (area.height as f64).max(1.0);
    let (xe, ye) = if aspect >= 1.0 {
        (ext * aspect, ext)
    } else {
        (ext, ext / aspect)
    };
    let label = if plane.multipliers {
        " unit circle "
    } else {
        " Im axis "
    };
    let canvas = Canvas::default()
        .block(Block::bordered().title(label).border_style(th.dim()))
        .marker(Marker::Braille)
        .x_bounds([-xe, xe])
        .y_bounds([-ye, ye])
        .paint(|ctx| {
            let dim = th.accent(3);
            if plane.multipliers {
                ctx.draw(&Circle {
                    x: 0.0,
                    y: 0.0,
                    radius: 1.0,
                    color: dim,
                });
            } else {
                ctx.draw(&CLine {
                    x1: 0.0,
                    y1: -ye,
                    x2: 0.0,
                    y2: ye,
                    color: dim,
                });
            }
            ctx.draw(&CLine {
                x1: -xe,
                y1: 0.0,
                x2: xe,
                y2: 0.0,
                color: dim,
            });
            if !plane.path.is_empty() {
                let pts: Vec<(f64, f64)> = plane.path.iter().map(|z| (z[0], z[1])).collect();
                ctx.draw(&Points {
                    coords: &pts,
                    color: th.accent(2),
                });
            }
            ctx.layer();
            for (i, (set, color)) in plane.sets.iter().enumerate() {
                let mark = if i == 0 { "×" } else { "+" };
                for z in set.iter() {
                    if z[0].abs() <= xe && z[1].abs() <= ye {
                        ctx.print(z[0], z[1], Span::styled(mark, th.fg(*color)));
                    }
                }
            }
        });
    frame.render_widget(canvas, area);
}

#[cfg(test)]
mod tests {
    #[test]
    fn phases_are_counted_from_the_events() {
        let ev = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(super::phases(&ev(&["stick_start", "stick_end"])), "stick");
        assert_eq!(
            super::phases(&ev(&[
                "contact_start",
                "roll_start",
                "roll_end",
                "contact_end",
                "contact_start",
                "contact_end"
            ])),
            "2× contact, rolling"
        );
        assert_eq!(
            super::phases(&ev(&["crossing"])),
            "no stick, contact or rolling phase"
        );
    }
}
