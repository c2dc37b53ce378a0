//! A [`Sweep`] as SVG: mean r (the model's counterpart of the rig's mean bending moment,
//! Fig. 4) against ω, the sweep up and the sweep down, over the stable branches of the
//! diagram (r for equilibria, max r for periodic solutions) drawn light underneath.

use super::PlotError;
use crate::diagram::Figure;
use crate::sweep::{Direction, Sweep};
use plotters::prelude::*;
use std::path::Path;

const UP: RGBColor = RGBColor(214, 39, 40);
const DOWN: RGBColor = RGBColor(31, 119, 180);
const BRANCH: RGBColor = RGBColor(170, 170, 170);

/// Write the sweep as SVG; `figure`, if given, is drawn underneath (its stable parts).
pub fn sweep_svg(sweep: &Sweep, figure: Option<&Figure>, path: &Path) -> Result<(), PlotError> {
    draw(sweep, figure, path).map_err(|e| PlotError {
        path: path.to_owned(),
        message: e.to_string(),
    })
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
    path: &Path,
) -> Result<(), Box<dyn std::error::Error>> {
    let s = &sweep.settings;
    let (x0, x1) = (s.from.min(s.to), s.from.max(s.to));
    let underneath = figure.map(|f| stable_runs(f, x0, x1)).unwrap_or_default();
    let y1 = sweep
        .steps
        .iter()
        .map(|p| p.measures.r_mean)
        .chain(underneath.iter().flat_map(|(_, r)| r.iter().map(|p| p.1)))
        .fold(s.imperfection, f64::max);
    let px = ((x1 - x0) * 0.03).max(1e-3);
    let root = SVGBackend::new(path, (900, 620)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Quasi-static sweep: mean r up and down (stable branches of Fig. 9 in grey)",
            ("sans-serif", 20),
        )
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d((x0 - px)..(x1 + px), 0.0..(y1 * 1.08))?;
    chart
        .configure_mesh()
        .x_desc("rotary-table speed ω [rad/s]")
        .y_desc("mean r [m] (diagram: r, max r)")
        .draw()?;
    for (label, run) in &underneath {
        chart.draw_series(LineSeries::new(run.clone(), BRANCH.stroke_width(3)))?;
        let mid = run[run.len() / 2];
        chart.draw_series(std::iter::once(Text::new(
            label.clone(),
            mid,
            ("sans-serif", 13).into_font().color(&BRANCH),
        )))?;
    }
    for (d, color, name) in [
        (Direction::Up, UP, "sweep up"),
        (Direction::Down, DOWN, "sweep down"),
    ] {
        let pts: Vec<(f64, f64)> = sweep
            .direction(d)
            .map(|p| (p.omega, p.measures.r_mean))
            .collect();
        if pts.is_empty() {
            continue;
        }
        chart
            .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))?
            .label(name)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
        chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 3, color.filled())))?;
    }
    for j in &sweep.jumps {
        let color = if j.direction == Direction::Up {
            UP
        } else {
            DOWN
        };
        let text = match &j.bifurcation {
            Some(b) => format!(" {} ({})", j.to_class.name(), b.label),
            None => format!(" {}", j.to_class.name()),
        };
        let y = sweep
            .direction(j.direction)
            .find(|p| p.omega == j.omega)
            .map_or(0.0, |p| p.measures.r_mean);
        chart.draw_series(std::iter::once(Text::new(
            text,
            (j.omega, y),
            ("sans-serif", 12).into_font().color(&color),
        )))?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}
