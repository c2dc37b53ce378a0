//! The axes of every figure: one font, room for the tick labels and the axis names, no
//! minor grid; an axis name too long for its axis gives way to a shorter one.

use super::annotate::fitting;
use super::style::FigureStyle;
use super::text::Rect;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// A chart in SVG pixels with ranges of f64 on both axes.
pub type Chart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The axes on `area`: `x` and `y` ranges, the x axis' name, and names for the y axis,
/// longest first (the first that fits is written).
pub fn axes<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, Shift>,
    style: &FigureStyle,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    x_name: &str,
    y_names: &[&str],
) -> Result<Chart<'a, 'b>, Box<dyn std::error::Error>> {
    let f = style.font_px();
    let (margin, x_area) = (0.8 * f, 3.6 * f);
    let mut c = ChartBuilder::on(area)
        .margin(margin as u32)
        .x_label_area_size(x_area as u32)
        .y_label_area_size((5.5 * f) as u32)
        .build_cartesian_2d(x, y)?;
    let (_, h) = area.dim_in_pixel();
    let y_name = fitting(y_names, f, h as f64 - 2.0 * margin - x_area);
    let (w, _) = area.dim_in_pixel();
    let ticks = ((w as f64 / (7.0 * f)) as usize).clamp(3, 10);
    c.configure_mesh()
        .light_line_style(WHITE)
        .bold_line_style(RGBColor(225, 225, 225))
        .label_style(style.font(1.0))
        .axis_desc_style(style.font(1.0))
        .x_labels(ticks)
        .y_labels(((h as f64 / (3.0 * f)) as usize).clamp(3, 10))
        .x_desc(x_name)
        .y_desc(y_name)
        .draw()?;
    Ok(c)
}

/// The plot area of a chart in absolute pixels (inside the axes).
pub fn plot_area(chart: &Chart) -> Rect {
    let (x, y) = chart.plotting_area().get_pixel_range();
    Rect::new(x.start as f64, y.start as f64, x.end as f64, y.end as f64)
}
