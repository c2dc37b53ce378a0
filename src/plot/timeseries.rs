//! The figure of one simulation: time histories of the rotor speed w and the radial
//! displacement r, and the (φ, ϕ̇) phase portrait (the analogue of the paper's Fig. 7a).

use super::PlotError;
use plotters::prelude::*;
use std::path::Path;

/// What the simulation figure draws: samples of t, w, r and φ.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SimulationTrace {
    pub title: String,
    pub t: Vec<f64>,
    pub w: Vec<f64>,
    pub r: Vec<f64>,
    pub phi: Vec<f64>,
    /// Clearance R_c, drawn as a reference line on the r panel.
    pub clearance: f64,
}

impl SimulationTrace {
    /// The measures of recorded samples `(t, z)` of a form's state.
    pub fn of<F: crate::model::Form<N>, const N: usize>(
        title: String,
        form: &F,
        samples: &[(f64, nalgebra::SVector<f64, N>)],
    ) -> SimulationTrace {
        SimulationTrace {
            title,
            t: samples.iter().map(|(t, _)| *t).collect(),
            w: samples.iter().map(|(_, z)| form.rotor_speed(z)).collect(),
            r: samples.iter().map(|(_, z)| form.radius(z)).collect(),
            phi: samples.iter().map(|(_, z)| form.twist(z)).collect(),
            clearance: form.params().clearance(),
        }
    }
}

fn range(v: &[f64]) -> std::ops::Range<f64> {
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if !lo.is_finite() {
        return 0.0..1.0;
    }
    let pad = ((hi - lo) * 0.05).max(1e-9);
    (lo - pad)..(hi + pad)
}

/// Write the figure to `path` as SVG.
pub fn simulation_svg(trace: &SimulationTrace, path: &Path) -> Result<(), PlotError> {
    draw(trace, path).map_err(|e| PlotError {
        path: path.to_owned(),
        message: e.to_string(),
    })
}

fn draw(tr: &SimulationTrace, path: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(path, (1000, 700)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(&tr.title, ("sans-serif", 20))?;
    let (left, right) = root.split_horizontally(560);
    let (top, bottom) = left.split_vertically(330);
    let tr_range = range(&tr.t);

    let mut c = ChartBuilder::on(&top)
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(55)
        .build_cartesian_2d(tr_range.clone(), range(&tr.w))?;
    c.configure_mesh()
        .x_desc("t [s]")
        .y_desc("w = dϕ/dt [rad/s]")
        .draw()?;
    c.draw_series(LineSeries::new(
        tr.t.iter().copied().zip(tr.w.iter().copied()),
        &BLUE,
    ))?;

    let mut r_vals = tr.r.clone();
    r_vals.push(0.0);
    r_vals.push(tr.clearance);
    let mut c = ChartBuilder::on(&bottom)
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(55)
        .build_cartesian_2d(tr_range.clone(), range(&r_vals))?;
    c.configure_mesh().x_desc("t [s]").y_desc("r [m]").draw()?;
    c.draw_series(LineSeries::new(
        tr.t.iter().copied().zip(tr.r.iter().copied()),
        &RED,
    ))?
    .label("r")
    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
    let wall = [(tr_range.start, tr.clearance), (tr_range.end, tr.clearance)];
    c.draw_series(LineSeries::new(wall, BLACK.mix(0.5)))?
        .label("R_c (wall)")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.mix(0.5)));
    c.configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE.mix(0.8))
        .draw()?;

    let mut c = ChartBuilder::on(&right)
        .margin(10)
        .caption("phase portrait", ("sans-serif", 16))
        .x_label_area_size(35)
        .y_label_area_size(55)
        .build_cartesian_2d(range(&tr.phi), range(&tr.w))?;
    c.configure_mesh()
        .x_desc("twist φ [rad]")
        .y_desc("dϕ/dt [rad/s]")
        .draw()?;
    c.draw_series(LineSeries::new(
        tr.phi.iter().copied().zip(tr.w.iter().copied()),
        &BLUE,
    ))?;
    root.present()?;
    Ok(())
}
