//! A [`Figure`] as SVG: ω on the horizontal axis, the branch measure (r for equilibria,
//! r_max for periodic solutions) on the vertical one; stable parts solid, unstable dashed;
//! bifurcation points marked and labelled as in the paper.

use super::PlotError;
use crate::diagram::{BranchData, Figure, YAxis};
use plotters::prelude::*;
use std::path::Path;

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
    RGBColor(23, 190, 207),
    RGBColor(127, 127, 127),
];

/// Pieces of equal stability of a branch, as polylines.
fn runs(b: &BranchData, y: YAxis) -> Vec<(bool, Vec<(f64, f64)>)> {
    let mut out: Vec<(bool, Vec<(f64, f64)>)> = Vec::new();
    for p in &b.points {
        let xy = (p.omega, y.of(p));
        match out.last_mut() {
            Some((s, pts)) if *s == p.stable => pts.push(xy),
            Some((_, pts)) => {
                let joint = *pts.last().expect("non-empty");
                out.push((p.stable, vec![joint, xy]));
            }
            None => out.push((p.stable, vec![xy])),
        }
    }
    out
}

/// The parts of a polyline inside the window.
fn clip(pts: Vec<(f64, f64)>, inside: &impl Fn((f64, f64)) -> bool) -> Vec<Vec<(f64, f64)>> {
    let mut out = vec![Vec::new()];
    for p in pts {
        if inside(p) {
            out.last_mut().expect("non-empty").push(p);
        } else if !out.last().expect("non-empty").is_empty() {
            out.push(Vec::new());
        }
    }
    out.retain(|r| r.len() > 1);
    out
}

/// Write the figure as SVG.
pub fn figure_svg(fig: &Figure, path: &Path) -> Result<(), PlotError> {
    draw(fig, path).map_err(|e| PlotError {
        path: path.to_owned(),
        message: e.to_string(),
    })
}

fn draw(fig: &Figure, path: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let y_of = |p| fig.y_axis.of(p);
    let all: Vec<(f64, f64)> = fig
        .branches
        .iter()
        .flat_map(|b| b.points.iter().map(|p| (p.omega, y_of(p))))
        .collect();
    let (x0, x1) = all
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.0), b.max(p.0))
        });
    let (y0, y1) = all
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.1), b.max(p.1))
        });
    let pad = |a: f64, b: f64| ((b - a) * 0.05).max(1e-6);
    let (px, py) = (pad(x0, x1), pad(y0, y1));
    let [x0, x1, y0, y1, px, py] = match fig.window {
        Some([a, b, c, d]) => [a, b, c, d, 0.0, 0.0],
        None => [x0, x1, y0, y1, px, py],
    };
    let inside = |(x, y): (f64, f64)| x >= x0 - px && x <= x1 + px && y >= y0 - py && y <= y1 + py;
    let root = SVGBackend::new(path, (900, 620)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!("Fig. {} — {}", fig.figure, fig.title),
            ("sans-serif", 20),
        )
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d((x0 - px)..(x1 + px), (y0 - py)..(y1 + py))?;
    chart
        .configure_mesh()
        .x_desc(fig.x_label.as_str())
        .y_desc(fig.y_label.as_str())
        .draw()?;
    for (k, b) in fig.branches.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        for (stable, pts) in runs(b, fig.y_axis)
            .into_iter()
            .flat_map(|(s, pts)| clip(pts, &inside).into_iter().map(move |p| (s, p)))
        {
            if stable {
                chart.draw_series(LineSeries::new(pts, color.stroke_width(2)))?;
            } else {
                chart.draw_series(DashedLineSeries::new(pts, 6, 4, color.stroke_width(1)))?;
            }
        }
        let visible: Vec<_> = b
            .points
            .iter()
            .filter(|p| inside((p.omega, y_of(p))))
            .collect();
        if let Some(mid) = visible.get(visible.len() / 2) {
            chart.draw_series(std::iter::once(Text::new(
                b.label.clone(),
                (mid.omega, y_of(mid)),
                ("sans-serif", 14).into_font().color(&color),
            )))?;
        }
    }
    for bif in fig.bifurcations.iter().filter(|b| inside((b.omega, b.y))) {
        let style = if bif.discontinuous {
            BLACK.filled()
        } else {
            BLACK.stroke_width(2)
        };
        chart.draw_series(std::iter::once(Circle::new((bif.omega, bif.y), 4, style)))?;
        chart.draw_series(std::iter::once(Text::new(
            format!(" {}", bif.label),
            (bif.omega, bif.y),
            ("sans-serif", 14),
        )))?;
    }
    root.present()?;
    Ok(())
}
