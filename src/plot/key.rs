//! The key of a dense figure: the points whose labels found no room in the plot, by their
//! number there, with label, kind, ω and position, as an SVG table of its own (a second
//! figure beside the first, `NAME-key.svg`), so that every bifurcation stays identifiable.

use super::PlotError;
use super::style::{FigureStyle, PX_PER_MM};
use super::text::extent;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::{Path, PathBuf};

/// One numbered point.
#[derive(Clone, Debug, PartialEq)]
pub struct KeyRow {
    pub number: usize,
    pub label: String,
    /// The bifurcation's kind, or `branch (mode)` for a branch label.
    pub what: String,
    pub omega: f64,
    /// Position on the vertical axis.
    pub y: f64,
    /// Whether the number is drawn in the figure (else the point is only in the key).
    pub marked: bool,
}

/// `fig9.svg` → `fig9-key.svg`.
pub fn key_path(figure: &Path) -> PathBuf {
    let stem = figure
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "figure".into());
    figure.with_file_name(format!("{stem}-key.svg"))
}

/// The cells of a row.
fn cells(r: &KeyRow) -> [String; 5] {
    [
        r.number.to_string(),
        r.label.clone(),
        if r.marked {
            r.what.clone()
        } else {
            format!("{} (no room: not drawn)", r.what)
        },
        format!("{:.7}", r.omega),
        format!("{:.6}", r.y),
    ]
}

/// Write the key as an SVG table as wide as the figure (or wider if its columns need it).
pub fn write_key(
    title: &str,
    y_name: &str,
    rows: &[KeyRow],
    style: &FigureStyle,
    path: &Path,
) -> Result<(), PlotError> {
    let f = style.font_px();
    let head = [
        "no.".to_string(),
        "label".into(),
        "kind".into(),
        "ω [rad/s]".into(),
        y_name.to_string(),
    ];
    let table: Vec<[String; 5]> = std::iter::once(head)
        .chain(rows.iter().map(cells))
        .collect();
    let widths: Vec<f64> = (0..5)
        .map(|c| table.iter().map(|r| extent(&r[c], f).0).fold(0.0, f64::max))
        .collect();
    let line = 1.5 * f;
    let w_px = (widths.iter().sum::<f64>() + 6.0 * f).max(style.pixels().0 as f64);
    let h_px = ((table.len() + 2) as f64 * line + f).ceil();
    let size = FigureStyle {
        width_mm: w_px.ceil() / PX_PER_MM,
        height_mm: h_px / PX_PER_MM,
        ..*style
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size.pixels()).into_drawing_area();
        let draw = || -> Result<(), Box<dyn std::error::Error>> {
            root.fill(&WHITE)?;
            let top = Pos::new(HPos::Left, VPos::Top);
            let font = |scale| style.font(scale).into_font().color(&BLACK).pos(top);
            root.draw(&Text::new(
                title.to_string(),
                (f as i32, (0.5 * f) as i32),
                font(1.15),
            ))?;
            for (k, row) in table.iter().enumerate() {
                let y = (0.5 * f + (k + 1) as f64 * line + 0.5 * f) as i32;
                let mut x = f;
                for (c, cell) in row.iter().enumerate() {
                    root.draw(&Text::new(cell.clone(), (x as i32, y), font(1.0)))?;
                    x += widths[c] + f;
                }
                if k == 0 {
                    let yl = y + (1.2 * f) as i32;
                    let rule = [(f as i32, yl), ((w_px - f) as i32, yl)];
                    root.draw(&PathElement::new(rule, BLACK.stroke_width(1)))?;
                }
            }
            root.present()?;
            Ok(())
        };
        draw().map_err(|e| PlotError {
            path: path.to_owned(),
            message: e.to_string(),
        })?;
    }
    size.write(&svg, path)
}
