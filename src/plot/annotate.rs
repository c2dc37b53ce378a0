//! Drawing the outcome of a label layout — the texts, their leader lines — and writing the
//! key of the labels that had to be numbered: the same for every figure.

use super::key::{KeyRow, key_path, write_key};
use super::labels::{Align, Outcome};
use super::style::FigureStyle;
use super::text::extent;
use super::{PlotError, Written};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// What a label names, for the key: its label, what it is, ω, y and its text colour.
pub type Named = (String, String, f64, f64, RGBColor);

/// Draw the placed labels on `area` (the whole picture, in absolute pixels) and return the
/// key rows of the numbered ones, in the order of their numbers.
pub fn draw_labels<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    style: &FigureStyle,
    outcomes: &[Outcome],
    named: Vec<Named>,
) -> Result<Vec<KeyRow>, DrawingAreaErrorKind<DB::ErrorType>> {
    let mut rows = Vec::new();
    for (o, (label, what, omega, y, color)) in outcomes.iter().zip(named) {
        let number = match o {
            Outcome::Placed(p) => {
                if let Some((a, z)) = p.leader {
                    let l = [(a.0 as i32, a.1 as i32), (z.0 as i32, z.1 as i32)];
                    area.draw(&PathElement::new(l, BLACK.mix(0.6).stroke_width(1)))?;
                }
                let h = match p.align {
                    Align::Start => HPos::Left,
                    Align::Middle => HPos::Center,
                    Align::End => HPos::Right,
                };
                let font = style.font(1.0).into_font().color(&color);
                let font = font.pos(Pos::new(h, VPos::Top));
                let at = (p.x().round() as i32, p.at.1.round() as i32);
                area.draw(&Text::new(p.text.clone(), at, font))?;
                p.number
            }
            Outcome::KeyOnly { number } => Some(*number),
        };
        if let Some(number) = number {
            rows.push(KeyRow {
                number,
                label,
                what,
                omega,
                y,
                marked: matches!(o, Outcome::Placed(_)),
            });
        }
    }
    rows.sort_by_key(|r| r.number);
    Ok(rows)
}

/// The files of a written figure: `path`, and its key beside it when rows were numbered.
pub fn finish(
    path: &Path,
    title: &str,
    y_name: &str,
    rows: Vec<KeyRow>,
    style: &FigureStyle,
) -> Result<Written, PlotError> {
    let mut files = vec![path.to_owned()];
    let key_only = rows.iter().filter(|r| !r.marked).count();
    if !rows.is_empty() {
        let key = key_path(path);
        write_key(title, y_name, &rows, style, &key)?;
        files.push(key);
    }
    Ok(Written {
        files,
        numbered: rows.len(),
        key_only,
    })
}

/// Draw `title` centred at the top of `area`, broken into as many lines as its width
/// needs, and return the area below it.
pub fn titled<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    style: &FigureStyle,
    title: &str,
) -> Result<DrawingArea<DB, Shift>, DrawingAreaErrorKind<DB::ErrorType>> {
    let f = style.font_px() * TITLE_SCALE;
    let (w, _) = area.dim_in_pixel();
    let lines = wrap(title, f, w as f64 - 2.0 * f);
    let font = style.font(TITLE_SCALE).into_font().color(&BLACK);
    let font = font.pos(Pos::new(HPos::Center, VPos::Top));
    for (k, line) in lines.iter().enumerate() {
        let y = (0.4 * f + k as f64 * 1.3 * f) as i32;
        area.draw(&Text::new(line.clone(), (w as i32 / 2, y), font.clone()))?;
    }
    let height = (0.4 * f + lines.len() as f64 * 1.3 * f).ceil() as u32;
    Ok(area.split_vertically(height).1)
}

/// Titles are this much larger than the figure's text.
const TITLE_SCALE: f64 = 1.15;

/// `text` broken at spaces into lines no wider than `width` at `font_px` (a word wider
/// than that stands on a line of its own).
pub fn wrap(text: &str, font_px: f64, width: f64) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for word in text.split(' ') {
        match lines.last_mut() {
            Some(l) if extent(&format!("{l} {word}"), font_px).0 <= width => {
                l.push(' ');
                l.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    lines
}

/// The first of `names` (longest first) that fits along an axis `length` pixels long.
pub fn fitting<'a>(names: &[&'a str], font_px: f64, length: f64) -> &'a str {
    names
        .iter()
        .find(|n| extent(n, font_px).0 <= length)
        .or(names.last())
        .copied()
        .unwrap_or("")
}
