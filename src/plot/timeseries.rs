//! The figure of one simulation: time histories of the rotor speed ϕ̇ and the radial
//! displacement r (with the wall r = R_c dashed), and the (φ, ϕ̇) phase portrait (the analogue of the paper's Fig. 7a).

use super::annotate::titled;
use super::axes::axes;
use super::legend::{Symbol, legend_height, legend_strip};
use super::style::FigureStyle;
use super::{PlotError, Written};
use plotters::prelude::*;
use std::path::Path;

const SPEED: RGBColor = RGBColor(31, 119, 180);
const RADIUS: RGBColor = RGBColor(214, 39, 40);
const WALL: RGBColor = RGBColor(90, 90, 90);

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

/// Write the figure to `path` as SVG at `style`'s size.
pub fn simulation_svg(
    trace: &SimulationTrace,
    path: &Path,
    style: &FigureStyle,
) -> Result<Written, PlotError> {
    let mut svg = String::new();
    draw(trace, style, &mut svg).map_err(|e| PlotError {
        path: path.to_owned(),
        message: e.to_string(),
    })?;
    style.write(&svg, path)?;
    Ok(Written {
        files: vec![path.to_owned()],
        numbered: 0,
        key_only: 0,
    })
}

fn draw(
    tr: &SimulationTrace,
    style: &FigureStyle,
    svg: &mut String,
) -> Result<(), Box<dyn std::error::Error>> {
    let (w, _) = style.pixels();
    let full = SVGBackend::with_string(svg, style.pixels()).into_drawing_area();
    full.fill(&WHITE)?;
    let root = titled(&full, style, &tr.title)?;
    let items = [
        (Symbol::Colored(SPEED), "rotor speed ϕ̇"),
        (Symbol::Colored(RADIUS), "radial displacement r"),
        (Symbol::Colored(WALL), "wall, r = R_c"),
    ];
    let (strip, body) = root.split_vertically(legend_height(&items, style, w as f64));
    legend_strip(&strip, style, &items)?;
    let (left, right) = body.split_horizontally((w as f64 * 0.56) as u32);
    let (_, h) = left.dim_in_pixel();
    let (top, bottom) = left.split_vertically(h / 2);
    let t = range(&tr.t);

    let mut c = axes(
        &top,
        style,
        t.clone(),
        range(&tr.w),
        "t [s]",
        &["ϕ̇ [rad/s]"],
    )?;
    c.draw_series(LineSeries::new(
        tr.t.iter().copied().zip(tr.w.iter().copied()),
        SPEED.stroke_width(1),
    ))?;

    let mut r_vals = tr.r.clone();
    r_vals.push(0.0);
    r_vals.push(tr.clearance);
    let mut c = axes(
        &bottom,
        style,
        t.clone(),
        range(&r_vals),
        "t [s]",
        &["r [m]"],
    )?;
    c.draw_series(LineSeries::new(
        tr.t.iter().copied().zip(tr.r.iter().copied()),
        RADIUS.stroke_width(1),
    ))?;
    let wall = [(t.start, tr.clearance), (t.end, tr.clearance)];
    c.draw_series(DashedLineSeries::new(wall, 5, 3, WALL.stroke_width(1)))?;

    let mut c = axes(
        &right,
        style,
        range(&tr.phi),
        range(&tr.w),
        "φ [rad]",
        &["ϕ̇ [rad/s]"],
    )?;
    c.draw_series(LineSeries::new(
        tr.phi.iter().copied().zip(tr.w.iter().copied()),
        SPEED.stroke_width(1),
    ))?;
    full.present()?;
    Ok(())
}
