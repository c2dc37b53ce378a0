//! Legends drawn as a strip above the plot, so that they never cover a curve or a label;
//! items wrap onto more rows when the figure is narrow. Line styles and marker shapes,
//! not colours, carry the meaning, so the legend reads in grey scale.

use super::style::FigureStyle;
use super::text::extent;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The shape of a bifurcation marker.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Marker {
    /// Smooth bifurcation: open circle.
    Smooth,
    /// Discontinuous bifurcation: filled circle.
    Discontinuous,
    /// Boundary point (the event structure changes, nothing crosses): open square.
    Boundary,
}

impl Marker {
    /// Draw the marker of radius `r` centred at pixel `(x, y)` of `area`.
    pub fn draw<DB: DrawingBackend>(
        self,
        area: &DrawingArea<DB, Shift>,
        (x, y): (f64, f64),
        r: f64,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let c = (x.round() as i32, y.round() as i32);
        let ri = r.round() as i32;
        match self {
            Marker::Smooth => area.draw(&Circle::new(c, ri, BLACK.stroke_width(1))),
            Marker::Discontinuous => area.draw(&Circle::new(c, ri, BLACK.filled())),
            Marker::Boundary => area.draw(&Rectangle::new(
                [(c.0 - ri, c.1 - ri), (c.0 + ri, c.1 + ri)],
                BLACK.stroke_width(1),
            )),
        }
    }
}

/// What a legend item shows before its text.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Symbol {
    Solid,
    Dashed,
    /// A line in a colour of its own (sweep up/down, a time history).
    Colored(RGBColor),
    Marker(Marker),
    /// A filled square (the classes of a map).
    Swatch(RGBColor),
    /// An open square cut by its diagonal (a map's cells where up and down disagree).
    Diagonal,
    /// A bar split by black rules in two parts (a map's basin shares, in their classes'
    /// colours; the legend's is white and grey).
    ShareBar,
}

/// Width in pixels of a symbol.
fn symbol_width(f: f64) -> f64 {
    2.0 * f
}

/// The items of each row and their x, for a strip `width` pixels wide.
fn rows<'a>(
    items: &'a [(Symbol, &'a str)],
    f: f64,
    width: f64,
) -> Vec<Vec<(f64, &'a (Symbol, &'a str))>> {
    let mut out: Vec<Vec<(f64, &(Symbol, &str))>> = vec![Vec::new()];
    let mut x = f;
    for it in items {
        let w = symbol_width(f) + 0.4 * f + extent(it.1, f).0;
        if x + w > width - f && !out.last().expect("non-empty").is_empty() {
            out.push(Vec::new());
            x = f;
        }
        out.last_mut().expect("non-empty").push((x, it));
        x += w + 1.2 * f;
    }
    out
}

/// Height in pixels that [`legend_strip`] takes for these items at this width.
pub fn legend_height(items: &[(Symbol, &str)], style: &FigureStyle, width: f64) -> u32 {
    let f = style.font_px();
    (rows(items, f, width).len() as f64 * 1.5 * f + 0.4 * f).ceil() as u32
}

/// Draw the legend into `area` (as tall as [`legend_height`] says).
pub fn legend_strip<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    style: &FigureStyle,
    items: &[(Symbol, &str)],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let f = style.font_px();
    let (w, _) = area.dim_in_pixel();
    for (k, row) in rows(items, f, w as f64).into_iter().enumerate() {
        let cy = 0.2 * f + (k as f64 + 0.5) * 1.5 * f;
        for (x, (sym, text)) in row {
            let (x0, x1) = (x, x + symbol_width(f));
            let line = |dash: bool, color: RGBColor, width: u32| {
                let (a, b) = ((x0 as i32, cy as i32), (x1 as i32, cy as i32));
                if dash {
                    area.draw(&DashedPathElement::new(
                        [a, b],
                        5,
                        3,
                        color.stroke_width(width),
                    ))
                } else {
                    area.draw(&PathElement::new([a, b], color.stroke_width(width)))
                }
            };
            match sym {
                Symbol::Solid => line(false, BLACK, 2)?,
                Symbol::Dashed => line(true, BLACK, 1)?,
                Symbol::Colored(c) => line(false, *c, 2)?,
                Symbol::Marker(m) => m.draw(area, ((x0 + x1) / 2.0, cy), (0.3 * f).max(3.0))?,
                Symbol::Swatch(c) => area.draw(&Rectangle::new(
                    [
                        (x0 as i32, (cy - 0.4 * f) as i32),
                        (x1 as i32, (cy + 0.4 * f) as i32),
                    ],
                    c.filled(),
                ))?,
                Symbol::Diagonal => {
                    let (a, b) = (
                        (x0 as i32, (cy - 0.4 * f) as i32),
                        (x1 as i32, (cy + 0.4 * f) as i32),
                    );
                    area.draw(&Rectangle::new([a, b], BLACK.stroke_width(1)))?;
                    area.draw(&PathElement::new(
                        [(a.0, b.1), (b.0, a.1)],
                        BLACK.stroke_width(2),
                    ))?;
                }
                Symbol::ShareBar => {
                    let (top, bottom) = ((cy - 0.25 * f) as i32, (cy + 0.25 * f) as i32);
                    let split = (x0 + 0.65 * (x1 - x0)) as i32;
                    area.draw(&Rectangle::new(
                        [(split, top), (x1 as i32, bottom)],
                        RGBColor(150, 150, 150).filled(),
                    ))?;
                    area.draw(&PathElement::new(
                        [(split, top), (split, bottom)],
                        BLACK.stroke_width(1),
                    ))?;
                    area.draw(&Rectangle::new(
                        [(x0 as i32, top), (x1 as i32, bottom)],
                        BLACK.stroke_width(1),
                    ))?;
                }
            }
            let font = style.font(1.0).into_font().color(&BLACK);
            let font = font.pos(Pos::new(HPos::Left, VPos::Top));
            let at = ((x1 + 0.4 * f) as i32, (cy - 0.6 * f + 0.17 * f) as i32);
            area.draw(&Text::new(text.to_string(), at, font))?;
        }
    }
    Ok(())
}
