//! Label placement that avoids collisions: every label is put where its box stays inside the
//! plot area (off the axes), clear of every marker, of every label placed before it and of
//! their leader lines; next to its point if there is room, else further out with a leader
//! line to it. A label that finds no room is replaced by a number (placed the same way)
//! and listed in a key, so that in a dense region every point stays identifiable.
//!
//! Greedy, in two passes: first every label in full, the points with the most neighbours
//! first (they have the fewest free places); then the numbers of those that found no
//! room, in order of ω, so the key reads left to right.

use super::text::{Rect, box_at, extent};

/// Gap in pixels between a marker and a label beside it, and between two labels.
const GAP: f64 = 2.0;

/// A line segment in pixels: from, to.
pub type Segment = ((f64, f64), (f64, f64));

/// What is to be labelled.
#[derive(Clone, Debug)]
pub struct Request {
    pub text: String,
    /// Points in pixels the label may be attached to, in order of preference (one for a
    /// bifurcation, several along a branch).
    pub anchors: Vec<(f64, f64)>,
    /// Radius of the marker at the anchors (0 on a bare curve).
    pub marker: f64,
    /// ω of the point, for ordering the key.
    pub omega: f64,
}

/// How a label was drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct Placed {
    /// The text drawn: the label, or its number in the key.
    pub text: String,
    /// Top-left corner of the text (plotters' `VPos::Top`, `HPos::Left`).
    pub at: (f64, f64),
    /// From the marker's edge to the label, when the label is not beside its point.
    pub leader: Option<Segment>,
    /// The number in the key, if the label did not fit.
    pub number: Option<usize>,
    /// Which edge of the box the text is tied to: the one nearest its point, so that a
    /// text narrower than its (upper-estimate) box still sits next to the point.
    pub align: Align,
    /// Width of the box.
    pub width: f64,
}

/// Horizontal alignment of a placed text in its box.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Align {
    Start,
    Middle,
    End,
}

impl Placed {
    /// The x at which to write the text with [`Self::align`].
    pub fn x(&self) -> f64 {
        match self.align {
            Align::Start => self.at.0,
            Align::Middle => self.at.0 + self.width / 2.0,
            Align::End => self.at.0 + self.width,
        }
    }
}

/// The outcome for one request, in the order of the requests.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    Placed(Placed),
    /// Not even a number found room: the point is in the key only.
    KeyOnly {
        number: usize,
    },
}

/// The free space of a plot: what labels must not cover.
pub struct Layout {
    area: Rect,
    font_px: f64,
    markers: Vec<Rect>,
    taken: Vec<Rect>,
    leaders: Vec<Segment>,
}

impl Layout {
    /// A plot area (labels stay 1 px inside it, off the axes) with the boxes of its markers.
    pub fn new(area: Rect, font_px: f64, markers: Vec<Rect>) -> Layout {
        Layout {
            area: area.grown(-1.0),
            font_px,
            markers,
            taken: Vec::new(),
            leaders: Vec::new(),
        }
    }

    /// Place all requests (see the module's doc).
    pub fn place_all(&mut self, requests: &[Request]) -> Vec<Outcome> {
        let mut order: Vec<usize> = (0..requests.len()).collect();
        let crowd = |r: &Request| {
            let Some(&(x, y)) = r.anchors.first() else {
                return 0;
            };
            let near = |p: &(f64, f64)| (p.0 - x).hypot(p.1 - y) < 6.0 * self.font_px;
            requests
                .iter()
                .filter(|q| q.anchors.len() == 1 && q.anchors.first().is_some_and(near))
                .count()
        };
        // Bifurcations (one anchor) before branch labels (which can move along the branch),
        // crowded points first.
        order.sort_by_key(|&i| {
            (
                requests[i].anchors.len() > 1,
                usize::MAX - crowd(&requests[i]),
            )
        });
        let mut out: Vec<Option<Outcome>> = vec![None; requests.len()];
        let mut missing = Vec::new();
        for i in order {
            match self.place(&requests[i].text, &requests[i], LABEL_RINGS) {
                Some(p) => out[i] = Some(Outcome::Placed(p)),
                None => missing.push(i),
            }
        }
        missing.sort_by(|&a, &b| requests[a].omega.total_cmp(&requests[b].omega));
        for (k, i) in missing.into_iter().enumerate() {
            let number = k + 1;
            out[i] = Some(
                match self.place(&number.to_string(), &requests[i], RINGS.len()) {
                    Some(p) => Outcome::Placed(Placed {
                        number: Some(number),
                        ..p
                    }),
                    None => Outcome::KeyOnly { number },
                },
            );
        }
        out.into_iter()
            .map(|o| o.expect("every request has an outcome"))
            .collect()
    }

    /// The first free place for `text` about one of the request's anchors, within the
    /// first `rings` rings, taken.
    fn place(&mut self, text: &str, r: &Request, rings: usize) -> Option<Placed> {
        let (w, h) = extent(text, self.font_px);
        for ring in 0..rings {
            for &a in &r.anchors {
                for (at, leader) in candidates(a, r.marker, w, h, ring) {
                    let b = box_at(text, self.font_px, at);
                    if self.free(&b, leader) {
                        self.taken.push(b);
                        if let Some(l) = leader {
                            self.leaders.push(l);
                        }
                        let align = if b.x1 <= a.0 {
                            Align::End
                        } else if b.x0 >= a.0 {
                            Align::Start
                        } else {
                            Align::Middle
                        };
                        return Some(Placed {
                            text: text.to_string(),
                            at,
                            leader,
                            number: None,
                            align,
                            width: w,
                        });
                    }
                }
            }
        }
        None
    }

    fn free(&self, b: &Rect, leader: Option<Segment>) -> bool {
        let spaced = b.grown(GAP / 2.0);
        self.area.contains(b)
            && !self.markers.iter().any(|m| m.overlaps(&spaced))
            && !self
                .taken
                .iter()
                .any(|t| t.grown(GAP / 2.0).overlaps(&spaced))
            && !self.leaders.iter().any(|&(p, q)| b.crossed_by(p, q))
            // A leader may pass other markers (in a cluster it must), not other labels.
            && leader.is_none_or(|(p, q)| !self.taken.iter().any(|t| t.crossed_by(p, q)))
    }
}

/// Distances of the rings of places with a leader line, in line heights (ring 0: beside
/// the point).
const RINGS: [f64; 9] = [0.0, 1.6, 2.6, 3.8, 5.2, 7.0, 9.0, 12.0, 16.0];

/// Full labels use the nearer rings only (a long leader to a long label clutters more
/// than a number does); numbers may go out to the last ring.
const LABEL_RINGS: usize = 6;

/// The places of ring `ring` for a `w`×`h` label about the marker of radius `m` at `a`:
/// the top-left corner of the text and the leader line, if any.
fn candidates(
    a: (f64, f64),
    m: f64,
    w: f64,
    h: f64,
    ring: usize,
) -> Vec<((f64, f64), Option<Segment>)> {
    // The box's top edge is 0.17 em above `at.1` (see `text::box_at`); centre it on y.
    let lift = |cy: f64| cy - h / 2.0 + 0.17 * h / 1.2;
    if ring == 0 {
        let d = m + GAP;
        return [
            (a.0 + d, lift(a.1)),
            (a.0 - d - w, lift(a.1)),
            (a.0 - w / 2.0, lift(a.1 - d - h / 2.0)),
            (a.0 - w / 2.0, lift(a.1 + d + h / 2.0)),
            (a.0 + d, lift(a.1 - d - h / 2.0)),
            (a.0 - d - w, lift(a.1 - d - h / 2.0)),
            (a.0 + d, lift(a.1 + d + h / 2.0)),
            (a.0 - d - w, lift(a.1 + d + h / 2.0)),
        ]
        .into_iter()
        .map(|p| (p, None))
        .collect();
    }
    let dist = m + RINGS[ring] * h;
    (0..16)
        .map(|k| {
            let t = std::f64::consts::PI * k as f64 / 8.0;
            let (c, s) = (t.cos(), -t.sin());
            // The box's centre, pushed out so that the box, not its centre, is at `dist`.
            let (cx, cy) = (
                a.0 + c * (dist + w / 2.0 * c.abs()),
                a.1 + s * (dist + h / 2.0 * s.abs()),
            );
            let at = (cx - w / 2.0, lift(cy));
            let b = Rect::new(cx - w / 2.0, cy - h / 2.0, cx + w / 2.0, cy + h / 2.0);
            let end = b.nearest(a);
            let len = (end.0 - a.0).hypot(end.1 - a.1).max(1e-9);
            let start = (a.0 + (end.0 - a.0) * m / len, a.1 + (end.1 - a.1) * m / len);
            (at, Some((start, end)))
        })
        .collect()
}
