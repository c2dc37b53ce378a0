//! The size of a figure on paper and its font, shared by every SVG the project writes.
//!
//! A figure is laid out in SVG pixels at 96 per inch (the CSS pixel, which is what
//! renderers and word processors assume) and written with its width and height in
//! millimetres, so that it lands in a document at its natural size: at 85 mm it fits one
//! column of a two-column article with its text at the chosen point size.

use super::PlotError;
use std::path::Path;

/// Pixels per millimetre at 96 pixels per inch.
pub const PX_PER_MM: f64 = 96.0 / 25.4;

/// Paper size and font size of a figure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FigureStyle {
    pub width_mm: f64,
    pub height_mm: f64,
    /// Size of all text in points (1/72 inch).
    pub font_pt: f64,
}

impl Default for FigureStyle {
    /// A full text width (170 mm) with 9 pt text, the size of a caption in most journals.
    fn default() -> FigureStyle {
        FigureStyle {
            width_mm: 170.0,
            height_mm: 120.0,
            font_pt: 9.0,
        }
    }
}

impl FigureStyle {
    /// A style whose numbers make sense, or what is wrong with it (the smallest sizes keep
    /// an axis, its ticks and a legend on the page).
    pub fn new(width_mm: f64, height_mm: f64, font_pt: f64) -> Result<FigureStyle, String> {
        let check = |name: &str, v: f64, lo: f64, hi: f64| {
            if v.is_finite() && (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(format!(
                    "{name} = {v} is out of range: it must lie in [{lo}, {hi}]"
                ))
            }
        };
        check("--width-mm", width_mm, 60.0, 1000.0)?;
        check("--height-mm", height_mm, 40.0, 1000.0)?;
        check("--font-pt", font_pt, 4.0, 24.0)?;
        Ok(FigureStyle {
            width_mm,
            height_mm,
            font_pt,
        })
    }

    /// Size of the drawing in SVG pixels.
    pub fn pixels(&self) -> (u32, u32) {
        (
            (self.width_mm * PX_PER_MM).round() as u32,
            (self.height_mm * PX_PER_MM).round() as u32,
        )
    }

    /// The font size in SVG pixels.
    pub fn font_px(&self) -> f64 {
        self.font_pt * 96.0 / 72.0
    }

    /// A font of `scale` times the figure's size, as plotters wants it (it writes
    /// `font-size` as the size it is given divided by 1.24).
    pub fn font(&self, scale: f64) -> (&'static str, f64) {
        ("sans-serif", self.font_px() * scale * 1.24)
    }

    /// An SVG drawn at [`Self::pixels`] with its size stated in millimetres.
    pub fn sized(&self, svg: &str) -> String {
        let (w, h) = self.pixels();
        let from = format!("<svg width=\"{w}\" height=\"{h}\" ");
        let to = format!(
            "<svg width=\"{}mm\" height=\"{}mm\" ",
            self.width_mm, self.height_mm
        );
        svg.replacen(&from, &to, 1)
    }

    /// Write an SVG drawn at [`Self::pixels`] with its size stated in millimetres.
    pub fn write(&self, svg: &str, path: &Path) -> Result<(), PlotError> {
        std::fs::write(path, self.sized(svg)).map_err(|e| PlotError {
            path: path.to_owned(),
            message: e.to_string(),
        })
    }
}
