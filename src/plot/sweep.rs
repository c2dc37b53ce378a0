//! A [`Sweep`] as SVG: mean r (the model's counterpart of the rig's mean bending moment,
//! Fig. 4) against ω, the sweep up and the sweep down, over the stable branches of the
//! diagram (r for equilibria, max r for periodic solutions) drawn light underneath.

use super::annotate::titled;
use super::axes::{axes, plot_area};
use super::key::KeyRow;
use super::labels::{Layout, Request};
use super::legend::{Symbol, legend_height, legend_strip};
use super::style::FigureStyle;
use super::text::Rect;
use super::{PlotError, Written, draw_labels, finish};
use crate::diagram::Figure;
use crate::sweep::{Direction, Sweep};
use plotters::prelude::*;
use std::path::Path;

const UP: RGBColor = RGBColor(214, 39, 40);
const DOWN: RGBColor = RGBColor(31, 119, 180);
const BRANCH: RGBColor = RGBColor(170, 170, 170);
/// Branch labels a shade darker than their lines, to be read on white.
const BRANCH_TEXT: RGBColor = RGBColor(110, 110, 110);

/// Write the sweep as SVG at `style`'s size; `figure`, if given, is drawn underneath (its
/// stable parts). Labels that find no room are numbered and listed in `NAME-key.svg`.
pub fn sweep_svg(
    sweep: &Sweep,
    figure: Option<&Figure>,
    path: &Path,
    style: &FigureStyle,
) -> Result<Written, PlotError> {
    let mut svg = String::new();
    let rows = draw(sweep, figure, style, &mut svg).map_err(|e| PlotError {
        path: path.to_owned(),
        message: e.to_string(),
    })?;
    style.write(&svg, path)?;
    finish(
        path,
        "The sweep: the numbered points",
        "mean r [m]",
        rows,
        style,
    )
}

/// The stable stretches of the figure's branches inside [x0, x1], as polylines with the
/// branch label (also drawn under the notebook's sweep figure).
pub fn stable_runs(fig: &Figure, x0: f64, x1: f64) -> Vec<(String, Vec<(f64, f64)>)> {
    let mut out = Vec::new();
    for b in &fig.branches {
        let mut run: Vec<(f64, f64)> = Vec::new();
        for p in &b.points {
            if p.stable && p.omega >= x0 && p.omega <= x1 {
                run.push((p.omega, fig.y_axis.of(p)));
            } else if !run.is_empty() {
                out.push((b.label.clone(), std::mem::take(&mut run)));
            }
        }
        out.push((b.label.clone(), run));
    }
    // A single point is the joint a piece of other stability shares: nothing to draw.
    out.retain(|(_, run)| run.len() > 1);
    out
}

fn draw(
    sweep: &Sweep,
    figure: Option<&Figure>,
    style: &FigureStyle,
    svg: &mut String,
) -> Result<Vec<KeyRow>, Box<dyn std::error::Error>> {
    let s = &sweep.settings;
    let f = style.font_px();
    let (x0, x1) = (s.from.min(s.to), s.from.max(s.to));
    let underneath = figure.map(|f| stable_runs(f, x0, x1)).unwrap_or_default();
    let y1 = sweep
        .steps
        .iter()
        .map(|p| p.measures.r_mean)
        .chain(underneath.iter().flat_map(|(_, r)| r.iter().map(|p| p.1)))
        .fold(s.imperfection, f64::max);
    let px = ((x1 - x0) * 0.03).max(1e-3);
    let full = SVGBackend::with_string(svg, style.pixels()).into_drawing_area();
    full.fill(&WHITE)?;
    let root = titled(&full, style, "Quasi-static sweep of ω: mean r up and down")?;
    let mut items = vec![
        (Symbol::Colored(UP), "sweep up (▲ jump)"),
        (Symbol::Colored(DOWN), "sweep down (▼ jump)"),
    ];
    if !underneath.is_empty() {
        items.push((Symbol::Colored(BRANCH), "stable branches of Fig. 9"));
    }
    let width = style.pixels().0 as f64;
    let (strip, body) = root.split_vertically(legend_height(&items, style, width));
    legend_strip(&strip, style, &items)?;
    let mut chart = axes(
        &body,
        style,
        (x0 - px)..(x1 + px),
        0.0..(y1 * 1.08),
        "ω [rad/s]",
        &["mean r [m] (branches: r, max r)", "mean r [m]"],
    )?;
    for (_, run) in &underneath {
        chart.draw_series(LineSeries::new(run.clone(), BRANCH.stroke_width(3)))?;
    }
    let series: Vec<(RGBColor, Vec<(f64, f64)>)> = [Direction::Up, Direction::Down]
        .into_iter()
        .map(|d| {
            let pts = sweep.direction(d).map(|p| (p.omega, p.measures.r_mean));
            (color_of(d), pts.collect())
        })
        .collect();
    for (color, pts) in &series {
        chart.draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))?;
    }
    let to_px = |x: f64, y: f64| {
        let (u, v) = chart.backend_coord(&(x, y));
        (u as f64, v as f64)
    };
    let dot = 2.0;
    let mut markers = Vec::new();
    for (color, pts) in series {
        for (x, y) in pts {
            let (u, v) = to_px(x, y);
            full.draw(&Circle::new(
                (u as i32, v as i32),
                dot as i32,
                color.filled(),
            ))?;
            markers.push(Rect::around(u, v, dot + 1.0));
        }
    }
    let area = plot_area(&chart);
    let mut requests = Vec::new();
    let mut rows_of = Vec::new();
    for j in &sweep.jumps {
        let arrow = if j.direction == Direction::Up {
            "▲"
        } else {
            "▼"
        };
        let text = match &j.bifurcation {
            Some(b) => format!("{arrow} {} ({})", j.to_class.name(), b.label),
            None => format!("{arrow} {}", j.to_class.name()),
        };
        let y = sweep
            .direction(j.direction)
            .find(|p| p.omega == j.omega)
            .map_or(0.0, |p| p.measures.r_mean);
        requests.push(Request {
            text: text.clone(),
            anchors: vec![to_px(j.omega, y)],
            marker: dot + 1.0,
            omega: j.omega,
        });
        rows_of.push((text, "jump".to_string(), j.omega, y, color_of(j.direction)));
    }
    for (label, run) in &underneath {
        let pts: Vec<(f64, f64)> = run.iter().map(|&(x, y)| to_px(x, y)).collect();
        let mid = run[run.len() / 2];
        requests.push(Request {
            text: label.clone(),
            anchors: super::diagram::along(&pts),
            marker: 0.0,
            omega: mid.0,
        });
        rows_of.push((label.clone(), "branch".into(), mid.0, mid.1, BRANCH_TEXT));
    }
    let outcomes = Layout::new(area, f, markers).place_all(&requests);
    let rows = draw_labels(&full, style, &outcomes, rows_of)?;
    full.present()?;
    Ok(rows)
}

fn color_of(d: Direction) -> RGBColor {
    if d == Direction::Up { UP } else { DOWN }
}
