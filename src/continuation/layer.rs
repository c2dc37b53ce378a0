//! The wall layer behind a located change of event structure, resolved by the locator
//! itself so that a [`Detection`] and the figure drawn from it never disagree: each change
//! gets the point past the layer where its new side's spectrum is read
//! ([`Detection::past`]), and each smooth detection inside the layer is marked as part of
//! the discontinuous bifurcation before it ([`Detection::in_layer`]).
//!
//! With a wall of finite stiffness k_b the vector field is continuous at r = R_c, and a
//! grazing orbit's monodromy matrix changes continuously but like the square root of the
//! penetration, with a large factor: past the point where P2 reaches the wall a real
//! multiplier runs from inside the unit circle (−0.8 at 3e-7 in ω) to −16 at 1.5e-3. That
//! thin layer is the stiff-wall limit's jump, resolved. The located point lies at its start
//! (within 1e-9), so the new side is read [`PAST_BOUNDARY`] further, past the steep part
//! and short of the next change of event structure in this model; a smooth bifurcation
//! met inside the layer is that jump's crossing, not a bifurcation of its own.

use super::palc::{Change, Detection, Location, Point, Settings, step_from};
use super::problem::Problem;

/// How far past a located change of event structure (in arclength) the point of its new
/// side is taken: past the steep part of the wall layer.
pub const PAST_BOUNDARY: f64 = 1e-3;

/// How close (in λ) to a change of event structure a smooth bifurcation on its new side
/// counts as part of it: inside the layer a grazing orbit's multiplier passes −1 or +1
/// steeply — the stiff-wall limit's discontinuous flip or fold, resolved — and the jump
/// path to the spectrum past the layer shows that crossing.
pub const LAYER: f64 = 1e-3;

/// Resolve the layers of one branch's detections (in the order the run found them): the
/// point past each located change of structure, and the smooth detections inside a layer.
pub fn absorb_layers<P: Problem>(p: &P, detections: &mut [Detection], s: &Settings) {
    for (_, inside) in layers(detections) {
        detections[inside].in_layer = true;
    }
    for d in detections
        .iter_mut()
        .filter(|d| d.change == Change::Signature && d.before.is_some())
    {
        d.past = Some(Box::new(past(p, &d.point, s)));
    }
}

/// The point [`PAST_BOUNDARY`] (arclength) beyond a located change of structure on its
/// new side: one step along the located point's tangent where that lands in the same
/// event structure; otherwise a march along the branch in steps that start at 1e-6 and
/// grow fourfold (at most 16 tries). Inside the layer the branch may turn sharply — past
/// P6's grazing point it folds back 3e-8 later in ω — and then the long step finds
/// nothing. The march stops short where the event structure changes again; the located
/// point itself is returned if not even its first step succeeds.
pub fn past<P: Problem>(p: &P, at: &Point, s: &Settings) -> Point {
    let step = |from: &Point, ds: f64| step_from(p, from, ds, s);
    if let Ok(q) = step(at, PAST_BOUNDARY)
        && q.signature == at.signature
    {
        return q;
    }
    let (mut here, mut walked, mut ds): (Point, f64, f64) = (at.clone(), 0.0, 1e-6);
    for _ in 0..16 {
        if walked >= PAST_BOUNDARY {
            break;
        }
        let len = ds.min(PAST_BOUNDARY - walked);
        match step(&here, len) {
            Ok(q) if q.signature == at.signature => {
                (here, walked, ds) = (q, walked + len, 4.0 * ds);
            }
            Ok(_) => break,
            Err(_) => ds *= 0.25,
        }
    }
    here
}

/// Pairs (change of structure, smooth detection inside its layer): every fold, flip or
/// Neimark–Sacker point between a change of structure and the next one that lies within
/// [`LAYER`] of it (past P6's grazing point, a fold 3e-8 and a flip 6e-6 further in ω).
/// Also an unlocated fold just before a change of structure: at a discontinuous fold the
/// branch turns back at the change itself, and the tangent at the bracket's old end,
/// computed beside a kink of the residual, can show that turn a little early (at the
/// rolling onset on P4 with some step lengths).
pub fn layers(d: &[Detection]) -> Vec<(usize, usize)> {
    let near = |x: &Detection, i: usize| (x.point.lambda - d[i].point.lambda).abs() < LAYER;
    let smooth = |x: &Detection| {
        matches!(
            x.change,
            Change::PeriodDoubling | Change::Fold | Change::NeimarkSacker
        )
    };
    (0..d.len())
        .filter(|&i| d[i].change == Change::Signature)
        .flat_map(|i| {
            let after = d
                .iter()
                .enumerate()
                .skip(i + 1)
                .take_while(|(_, x)| x.change != Change::Signature)
                .filter(move |(_, x)| smooth(x) && near(x, i))
                .map(move |(j, _)| (i, j));
            let before = d[..i]
                .iter()
                .enumerate()
                .rev()
                .take_while(|(_, x)| x.change != Change::Signature)
                .filter(move |(_, x)| {
                    x.change == Change::Fold && x.location == Location::Guess && near(x, i)
                })
                .map(move |(j, _)| (i, j));
            after.chain(before).collect::<Vec<_>>()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(change: Change, lambda: f64, location: Location) -> Detection {
        let point = Point::bare(lambda, Vec::new());
        Detection {
            change,
            point,
            location,
            after_index: 0,
            before: None,
            past: None,
            in_layer: false,
        }
    }

    /// The rules of the layer on a made-up run: after a change of structure, the smooth
    /// detections within `LAYER` belong to it and those farther do not, nor those past the
    /// next change; before it, only an unlocated fold that close does.
    #[test]
    fn the_smooth_detections_inside_a_layer_belong_to_its_change_of_structure() {
        use Change::*;
        use Location::{Converged as C, Guess as G};
        let d = [
            at(Fold, 0.9995, C),           // 0: located fold before: its own
            at(Fold, 0.9996, G),           // 1: unlocated fold just before: in the layer
            at(Signature, 1.0, C),         // 2
            at(Fold, 1.0 + 3e-8, C),       // 3: inside
            at(PeriodDoubling, 1.0006, C), // 4: inside
            at(BranchPoint, 1.0001, C),    // 5: not a kind the layer resolves
            at(NeimarkSacker, 1.002, C),   // 6: outside
            at(Signature, 1.0008, C),      // 7: the next change
            at(PeriodDoubling, 1.0009, C), // 8: inside the next one's layer only
        ];
        let mut found = layers(&d);
        found.sort();
        assert_eq!(found, vec![(2, 1), (2, 3), (2, 4), (7, 8)]);
    }
}
