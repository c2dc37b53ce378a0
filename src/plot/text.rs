//! Boxes in pixels, and how much room a line of text takes.
//!
//! The SVG backend writes text as SVG text, so the width of a label is only known to the
//! renderer. Label placement therefore works with an upper estimate of the box that a
//! sans-serif face (DejaVu Sans, the face `sans-serif` resolves to on Debian, is among the
//! wider ones) gives a string; `tests/figures.rs` checks the estimate against the ink that
//! `rsvg-convert` actually draws.

/// An axis-aligned box in SVG pixels (x to the right, y downwards).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl Rect {
    pub fn new(x0: f64, y0: f64, x1: f64, y1: f64) -> Rect {
        Rect {
            x0: x0.min(x1),
            y0: y0.min(y1),
            x1: x0.max(x1),
            y1: y0.max(y1),
        }
    }

    /// The square around a marker of radius `r` at `(x, y)`.
    pub fn around(x: f64, y: f64, r: f64) -> Rect {
        Rect::new(x - r, y - r, x + r, y + r)
    }

    /// Whether the two boxes share more than a boundary.
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }

    /// Whether `o` lies wholly inside this box.
    pub fn contains(&self, o: &Rect) -> bool {
        o.x0 >= self.x0 && o.x1 <= self.x1 && o.y0 >= self.y0 && o.y1 <= self.y1
    }

    /// The box grown by `d` on every side.
    pub fn grown(&self, d: f64) -> Rect {
        Rect::new(self.x0 - d, self.y0 - d, self.x1 + d, self.y1 + d)
    }

    pub fn width(&self) -> f64 {
        self.x1 - self.x0
    }

    pub fn height(&self) -> f64 {
        self.y1 - self.y0
    }

    /// The point of the box nearest to `(x, y)`.
    pub fn nearest(&self, (x, y): (f64, f64)) -> (f64, f64) {
        (x.clamp(self.x0, self.x1), y.clamp(self.y0, self.y1))
    }

    /// Whether the segment from `a` to `b` passes through the box (sampled finely enough
    /// for boxes a few pixels wide).
    pub fn crossed_by(&self, a: (f64, f64), b: (f64, f64)) -> bool {
        let n = ((b.0 - a.0).hypot(b.1 - a.1) / 1.0).ceil().max(1.0) as usize;
        (0..=n).any(|k| {
            let t = k as f64 / n as f64;
            let (x, y) = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            x > self.x0 && x < self.x1 && y > self.y0 && y < self.y1
        })
    }
}

/// Upper estimate of the advance width of one character, in em.
///
/// DejaVu Sans advances: digits 0.636, lower case 0.28–0.67 (m 0.974, w 0.818), upper case
/// 0.57–0.79 (M 0.863, W 0.989). Each class is given its widest member's advance or more,
/// anything outside ASCII 1 em.
pub fn char_em(c: char) -> f64 {
    match c {
        ' ' => 0.35,
        'm' | 'w' | 'M' | 'W' => 1.0,
        '0'..='9' => 0.65,
        'a'..='z' => 0.68,
        'A'..='Z' => 0.8,
        '.' | ',' | ':' | ';' | '\'' | '|' | '!' => 0.4,
        '(' | ')' | '[' | ']' | '-' | '+' | '=' | '/' | '×' | '_' => 0.84,
        _ => 1.0,
    }
}

/// The height of a line of text in em, from the top of the highest glyph to the bottom of
/// the lowest (DejaVu Sans: ascender 0.93, descender 0.24).
pub const LINE_EM: f64 = 1.2;

/// Width and height in pixels of `text` at a font size of `font_px` pixels.
pub fn extent(text: &str, font_px: f64) -> (f64, f64) {
    let w: f64 = text.chars().map(char_em).sum();
    (w * font_px, LINE_EM * font_px)
}

/// The box of `text` written with its top-left corner at `(x, y)` (plotters' `VPos::Top`
/// puts the baseline 0.76 em below `y`; the ascender reaches 0.93 em above the baseline).
pub fn box_at(text: &str, font_px: f64, (x, y): (f64, f64)) -> Rect {
    let (w, h) = extent(text, font_px);
    let top = y + (0.76 - 0.93) * font_px;
    Rect::new(x, top, x + w, top + h)
}
