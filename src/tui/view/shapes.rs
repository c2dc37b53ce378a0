//! Canvas shapes the diagram needs beyond ratatui's: a branch drawn solid where its
//! solutions are stable and dashed where they are unstable (the paper's convention, and
//! readable without colour), clipped to the window so zoomed views stay cheap.

use crate::diagram::{BranchData, YAxis};
use ratatui::style::Color;
use ratatui::widgets::canvas::{Painter, Shape};

/// A branch as a polyline.
pub struct BranchLine<'a> {
    pub branch: &'a BranchData,
    pub axis: YAxis,
    pub color: Color,
}

impl Shape for BranchLine<'_> {
    fn draw(&self, painter: &mut Painter) {
        let (&[x0, x1], &[y0, y1]) = painter.bounds();
        let mut dash = 0usize;
        let pts = &self.branch.points;
        for w in pts.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            let (ya, yb) = (self.axis.of(a), self.axis.of(b));
            let Some(((ax, ay), (bx, by))) = clip((a.omega, ya), (b.omega, yb), [x0, x1, y0, y1])
            else {
                continue;
            };
            let (Some(p), Some(q)) = (painter.get_point(ax, ay), painter.get_point(bx, by)) else {
                continue;
            };
            raster(p, q, |x, y| {
                if b.stable || dash % 6 < 3 {
                    painter.paint(x, y, self.color);
                }
                dash += 1;
            });
        }
        if pts.len() == 1 {
            let p = &pts[0];
            if let Some((x, y)) = painter.get_point(p.omega, self.axis.of(p)) {
                painter.paint(x, y, self.color);
            }
        }
    }
}

/// Liang–Barsky clipping of a segment to [x0, x1, y0, y1]; none if it misses or is not
/// finite.
pub fn clip(a: (f64, f64), b: (f64, f64), w: [f64; 4]) -> Option<((f64, f64), (f64, f64))> {
    if ![a.0, a.1, b.0, b.1].iter().all(|v| v.is_finite()) {
        return None;
    }
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - w[0]),
        (dx, w[1] - a.0),
        (-dy, a.1 - w[2]),
        (dy, w[3] - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
            if t0 > t1 {
                return None;
            }
        }
    }
    Some((
        (a.0 + t0 * dx, a.1 + t0 * dy),
        (a.0 + t1 * dx, a.1 + t1 * dy),
    ))
}

/// Bresenham's line between grid points.
fn raster((x0, y0): (usize, usize), (x1, y1): (usize, usize), mut plot: impl FnMut(usize, usize)) {
    let (mut x, mut y) = (x0 as i64, y0 as i64);
    let (x1, y1) = (x1 as i64, y1 as i64);
    let (dx, dy) = ((x1 - x).abs(), -(y1 - y).abs());
    let (sx, sy) = (if x < x1 { 1 } else { -1 }, if y < y1 { 1 } else { -1 });
    let mut err = dx + dy;
    loop {
        plot(x as usize, y as usize);
        if x == x1 && y == y1 {
            break;
        }
        let e2 = 2 * err;
        if e2 >= dy {
            err += dy;
            x += sx;
        }
        if e2 <= dx {
            err += dx;
            y += sy;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::clip;

    #[test]
    fn clipping_keeps_the_inside_part() {
        let w = [0.0, 1.0, 0.0, 1.0];
        assert_eq!(
            clip((0.5, 0.5), (2.0, 0.5), w),
            Some(((0.5, 0.5), (1.0, 0.5)))
        );
        assert_eq!(clip((2.0, 2.0), (3.0, 3.0), w), None);
        assert_eq!(clip((f64::NAN, 0.0), (0.5, 0.5), w), None);
    }
}
