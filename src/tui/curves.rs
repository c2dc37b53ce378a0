//! The two-parameter view (key `6`): the session's curves of bifurcations in (ω, p), as
//! `stickwhirl curve --session` stored them. Pure functions of the curves — which curves
//! share the plane, the point under the cursor, the window — so the keys and the view agree
//! and are testable without a terminal. The cursor is its own type: a curve has points in
//! (ω, p), not a branch of a figure.

use crate::session::{StoredCodim2, StoredCurve, StoredPoint};

/// The point under the cursor: an index into the session's curves and into its points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CurveCursor {
    pub curve: usize,
    pub point: usize,
}

/// What the view says when the session holds no curve: how to compute one.
pub const NO_CURVES: &str = "No curves are stored in this session. Compute one with \
    `stickwhirl --session FILE curve --figure 8 --bifurcation H1 --param B2 --from 0.001 \
    --to 1` (any labelled point of Fig. 6 or 8, any parameter): it is stored in FILE and \
    shown here when the file is opened (o).";

/// The cursor on the first point of the first curve that has points.
pub fn home(curves: &[StoredCurve]) -> Option<CurveCursor> {
    curves
        .iter()
        .position(|c| !c.points.is_empty())
        .map(|curve| CurveCursor { curve, point: 0 })
}

/// The cursor if it still points at a point, else the home position.
pub fn valid(curves: &[StoredCurve], c: Option<CurveCursor>) -> Option<CurveCursor> {
    match c {
        Some(c)
            if curves
                .get(c.curve)
                .is_some_and(|k| c.point < k.points.len()) =>
        {
            Some(c)
        }
        _ => home(curves),
    }
}

/// The curve and point under the cursor.
pub fn at(curves: &[StoredCurve], c: CurveCursor) -> Option<(&StoredCurve, &StoredPoint)> {
    let curve = curves.get(c.curve)?;
    Some((curve, curve.points.get(c.point)?))
}

/// `delta` points along the curve, stopping at its ends.
pub fn step(curves: &[StoredCurve], c: CurveCursor, delta: isize) -> CurveCursor {
    let n = curves.get(c.curve).map_or(0, |k| k.points.len());
    let point = c
        .point
        .saturating_add_signed(delta)
        .min(n.saturating_sub(1));
    CurveCursor { point, ..c }
}

/// The next (`delta` = 1) or previous (−1) curve with points, round the list; the cursor
/// goes to the point nearest in p to where it was when the curves share the parameter,
/// else to the first point.
pub fn switch(curves: &[StoredCurve], c: CurveCursor, delta: isize) -> CurveCursor {
    let n = curves.len();
    let Some((from, q)) = at(curves, c) else {
        return home(curves).unwrap_or(c);
    };
    for k in 1..=n {
        let i = (c.curve as isize + delta * k as isize).rem_euclid(n as isize) as usize;
        let to = &curves[i];
        if to.points.is_empty() {
            continue;
        }
        let point = match to.param == from.param {
            true => nearest_in_p(&to.points, q.p),
            false => 0,
        };
        return CurveCursor { curve: i, point };
    }
    c
}

fn nearest_in_p(points: &[StoredPoint], p: f64) -> usize {
    (0..points.len())
        .min_by(|&a, &b| (points[a].p - p).abs().total_cmp(&(points[b].p - p).abs()))
        .unwrap_or(0)
}

/// The next (`forward`) or previous codimension-2 point along the current curve from the
/// cursor, in the order of the points: the cursor goes to the point nearest it.
pub fn jump_codim2(curves: &[StoredCurve], c: CurveCursor, forward: bool) -> Option<CurveCursor> {
    let curve = curves.get(c.curve)?;
    let mut at: Vec<usize> = curve
        .codim2_points
        .iter()
        .map(|d| nearest_point(&curve.points, d))
        .collect();
    at.sort_unstable();
    let point = match forward {
        true => at.into_iter().find(|&i| i > c.point)?,
        false => at.into_iter().rev().find(|&i| i < c.point)?,
    };
    Some(CurveCursor { point, ..c })
}

/// The point of a curve nearest a codimension-2 point, in p and then ω.
pub fn nearest_point(points: &[StoredPoint], d: &StoredCodim2) -> usize {
    let dist = |q: &StoredPoint| (q.p - d.p).abs() + (q.omega - d.omega).abs();
    (0..points.len())
        .min_by(|&a, &b| dist(&points[a]).total_cmp(&dist(&points[b])))
        .unwrap_or(0)
}

/// The codimension-2 points at the point under the cursor (those whose nearest point it is).
pub fn codim2_at(curves: &[StoredCurve], c: CurveCursor) -> Vec<&StoredCodim2> {
    curves.get(c.curve).map_or(Vec::new(), |curve| {
        curve
            .codim2_points
            .iter()
            .filter(|d| nearest_point(&curve.points, d) == c.point)
            .collect()
    })
}

/// The curves drawn with the current one: those in the same parameter.
pub fn in_plane<'a>(curves: &'a [StoredCurve], param: &str) -> Vec<(usize, &'a StoredCurve)> {
    curves
        .iter()
        .enumerate()
        .filter(|(_, c)| c.param == param)
        .collect()
}

/// The window [ω0, ω1, p0, p1] that holds every point of the curves in `param`, with a
/// margin of 5 % (a flat curve gets a span of its own size, or 1).
pub fn window(curves: &[StoredCurve], param: &str) -> [f64; 4] {
    let pts = || {
        in_plane(curves, param)
            .into_iter()
            .flat_map(|(_, c)| &c.points)
    };
    let span = |v: Vec<f64>| {
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if !(lo.is_finite() && hi.is_finite()) {
            return (0.0, 1.0);
        }
        let pad = match hi - lo {
            d if d > 0.0 => 0.05 * d,
            _ => 0.05 * hi.abs().max(1.0),
        };
        (lo - pad, hi + pad)
    };
    let (w0, w1) = span(pts().map(|q| q.omega).collect());
    let (p0, p1) = span(pts().map(|q| q.p).collect());
    [w0, w1, p0, p1]
}
