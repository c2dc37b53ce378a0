//! An attractor map ([`MapFile`]) as SVG: a cell per (ω, second parameter), filled with
//! the colour of the class its sweep ended in. With both directions, a cell where the
//! sweep up and the sweep down disagree (coexisting attractors) is cut along its
//! diagonal: the upper-left half in the class of the sweep up, the lower-right half in that
//! of the sweep down, the diagonal drawn in black, so that coexistence reads without
//! colour. The classes' colours are the Okabe–Ito palette (told apart with the common
//! colour-vision deficiencies) and differ in lightness, so the map also reads in grey.
//! With random starts, a cell whose starts ended in more than one class carries a bar of
//! the classes' shares: one part per class reached, most frequent first, as wide as its
//! share of the starts and in its class's colour, the parts parted by black rules, so that
//! the shares read without colour and the classes in colour (the legend names every class
//! a cell or a share shows). Cells not computed yet (a shard's file) stay white.
//!
//! The session's two-parameter curves in the map's plane (`stickwhirl curve --session`,
//! [`StoredCurve`]: in the map's parameter, followed at its values of the others) are
//! drawn over the cells as black lines, each labelled
//! with the bifurcation it follows: the borders of the regions where each motion exists,
//! against the motion the sweeps found.

use super::annotate::titled;
use super::axes::axes;
use super::legend::{Symbol, legend_height, legend_strip};
use super::style::FigureStyle;
use super::{PlotError, Written};
use crate::map::MapFile;
use crate::session::StoredCurve;
use crate::sweep::{Direction, MotionClass};
use plotters::prelude::*;
use std::path::Path;

/// The colour of a class.
pub fn class_color(c: MotionClass) -> RGBColor {
    match c {
        MotionClass::StickSlip => RGBColor(230, 159, 0),
        MotionClass::ForwardWhirl => RGBColor(86, 180, 233),
        MotionClass::BackwardRollingWhirl => RGBColor(0, 114, 178),
        MotionClass::WhirlWithSlip => RGBColor(0, 158, 115),
        MotionClass::StickSlipWhirl => RGBColor(213, 94, 0),
        MotionClass::QuasiPeriodicOrChaotic => RGBColor(204, 121, 167),
        MotionClass::Equilibrium => RGBColor(240, 228, 66),
        MotionClass::GrowingOscillation => RGBColor(110, 110, 110),
    }
}

/// Write the map as SVG at `style`'s size (atomically), with those of `curves` that lie in
/// its plane drawn over it: curves in the map's parameter, followed at the map's values of
/// the others.
pub fn map_svg(
    map: &MapFile,
    curves: &[StoredCurve],
    path: &Path,
    style: &FigureStyle,
) -> Result<Written, PlotError> {
    let mut svg = String::new();
    let over: Vec<&StoredCurve> = curves
        .iter()
        .filter(|c| c.lies_in(&map.map.param, &map.map.params))
        .collect();
    draw(map, &over, style, &mut svg).map_err(|e| PlotError {
        path: path.to_owned(),
        message: e.to_string(),
    })?;
    crate::session::write_atomically(path, style.in_millimetres(&svg).as_bytes()).map_err(|e| {
        PlotError {
            path: path.to_owned(),
            message: e.to_string(),
        }
    })?;
    Ok(Written {
        files: vec![path.to_owned()],
        numbered: 0,
        key_only: 0,
    })
}

/// The classes of a cell: the sweep up's (or the only direction's) and, when the other
/// direction disagrees, the sweep down's.
fn cell_classes(
    map: &MapFile,
    row: usize,
    col: usize,
) -> Option<(MotionClass, Option<MotionClass>)> {
    let up = map.cell(row, col, Direction::Up).map(|c| c.class);
    let down = map.cell(row, col, Direction::Down).map(|c| c.class);
    match (up, down) {
        (Some(u), Some(d)) if u != d => Some((u, Some(d))),
        (Some(u), _) => Some((u, None)),
        (None, Some(d)) => Some((d, None)),
        (None, None) => None,
    }
}

fn draw(
    map: &MapFile,
    curves: &[&StoredCurve],
    style: &FigureStyle,
    svg: &mut String,
) -> Result<(), Box<dyn std::error::Error>> {
    let spec = &map.map;
    let (o, v) = (&spec.omega, &spec.values);
    let dx = o.spacing();
    let dy = if v.count > 1 {
        v.spacing()
    } else {
        (0.2 * v.from.abs()).max(0.1)
    };
    let full = SVGBackend::with_string(svg, style.pixels()).into_drawing_area();
    full.fill(&WHITE)?;
    let title = format!(
        "Attractor map over ω and {}: the class each sweep step ends in",
        spec.param
    );
    let root = titled(&full, style, &title)?;
    let present: Vec<MotionClass> = MotionClass::ALL
        .into_iter()
        .filter(|c| {
            map.cells.iter().any(|k| k.class == *c)
                || map
                    .basins
                    .iter()
                    .flat_map(|b| &b.shares)
                    .any(|s| s.class == *c)
        })
        .collect();
    let mut items: Vec<(Symbol, &str)> = present
        .iter()
        .map(|&c| (Symbol::Swatch(class_color(c)), c.name()))
        .collect();
    if !map.basins.is_empty() {
        items.push((
            Symbol::ShareBar,
            "random starts end in several classes: each class's share, most frequent first",
        ));
    }
    if spec.direction == Direction::Both {
        items.push((
            Symbol::Diagonal,
            "up (upper left) ≠ down (lower right): coexistence",
        ));
    }
    let curves_item = format!(
        "curves of bifurcations: {}",
        curves
            .iter()
            .map(|c| format!("{} (Fig. {})", c.bifurcation, c.figure))
            .collect::<Vec<_>>()
            .join(", ")
    );
    if !curves.is_empty() {
        items.push((Symbol::Solid, &curves_item));
    }
    let width = style.pixels().0 as f64;
    let (strip, body) = root.split_vertically(legend_height(&items, style, width));
    legend_strip(&strip, style, &items)?;
    let y_name = format!("{} (second parameter)", spec.param);
    let mut chart = axes(
        &body,
        style,
        (o.from - dx / 2.0)..(o.to + dx / 2.0),
        (v.from.min(v.to) - dy.abs() / 2.0)..(v.from.max(v.to) + dy.abs() / 2.0),
        "ω [rad/s]",
        &[&y_name, &spec.param],
    )?;
    for row in 0..v.count {
        let y = v.value(row);
        for col in 0..o.count {
            let Some((first, second)) = cell_classes(map, row, col) else {
                continue;
            };
            let x = o.value(col);
            let (l, r, b, t) = (x - dx / 2.0, x + dx / 2.0, y - dy / 2.0, y + dy / 2.0);
            match second {
                None => {
                    chart.draw_series(std::iter::once(Rectangle::new(
                        [(l, b), (r, t)],
                        class_color(first).filled(),
                    )))?;
                }
                Some(down) => {
                    chart.draw_series([
                        Polygon::new(vec![(l, t), (r, t), (l, b)], class_color(first).filled()),
                        Polygon::new(vec![(r, t), (r, b), (l, b)], class_color(down).filled()),
                    ])?;
                    chart.draw_series(std::iter::once(PathElement::new(
                        vec![(l, b), (r, t)],
                        BLACK.stroke_width(1),
                    )))?;
                }
            }
        }
    }
    // The session's curves over the cells, each labelled at its middle point.
    for c in curves {
        let pts: Vec<(f64, f64)> = c.points.iter().map(|q| (q.omega, q.p)).collect();
        chart.draw_series(std::iter::once(PathElement::new(
            pts,
            BLACK.stroke_width(2),
        )))?;
        if let Some(mid) = c.points.get(c.points.len() / 2) {
            let font = style.font(1.0).into_font().color(&BLACK);
            chart.draw_series(std::iter::once(Text::new(
                format!(" {}", c.bifurcation),
                (mid.omega, mid.p),
                font,
            )))?;
        }
    }
    // The basins: a bar of shares on each cell whose random starts reached more than one
    // class (see the module docs), 0.8 of the cell wide and 0.24 of it high.
    let cell_px = {
        let (a, b) = (
            chart.backend_coord(&(0.0, 0.0)),
            chart.backend_coord(&(dx, dy)),
        );
        ((b.0 - a.0).abs() as f64, (b.1 - a.1).abs() as f64)
    };
    for b in map.basins.iter().filter(|b| b.shares.len() > 1) {
        let (u, w) = chart.backend_coord(&(b.omega, b.at.value));
        let (half_w, half_h) = (0.4 * cell_px.0, (0.12 * cell_px.1).max(2.0));
        let (top, bottom) = ((w as f64 - half_h) as i32, (w as f64 + half_h) as i32);
        for (k, (from, to, class)) in share_parts(&b.shares, u as f64 - half_w, 2.0 * half_w)
            .into_iter()
            .enumerate()
        {
            full.draw(&Rectangle::new(
                [(from, top), (to, bottom)],
                class_color(class).filled(),
            ))?;
            if k > 0 {
                full.draw(&PathElement::new(
                    [(from, top), (from, bottom)],
                    BLACK.stroke_width(1),
                ))?;
            }
        }
        let left = (u as f64 - half_w) as i32;
        full.draw(&Rectangle::new(
            [(left, top), (left + (2.0 * half_w) as i32, bottom)],
            BLACK.stroke_width(1),
        ))?;
    }
    full.present()?;
    Ok(())
}

/// The parts of a bar of shares `left`..`left + width` pixels wide: (from, to, class) per
/// share in its order, each as wide as its fraction, the last ending at the bar's end.
pub fn share_parts(
    shares: &[crate::map::Share],
    left: f64,
    width: f64,
) -> Vec<(i32, i32, MotionClass)> {
    let mut at = 0.0;
    shares
        .iter()
        .map(|s| {
            let from = (left + at * width).round() as i32;
            at += s.fraction;
            (from, (left + at * width).round() as i32, s.class)
        })
        .collect()
}
