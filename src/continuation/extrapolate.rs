//! Locating from one side what bisection cannot reach: the zero of a measure that
//! vanishes there, extrapolated from solutions before it, with an error estimate. Two
//! places need it — where a branch ends short of the point it heads for (an orbit
//! shrinking onto an equilibrium cannot be shot below a size of about 1e-5) and a change
//! of event structure beside which Newton stalls (the residual has a kink there). Both give
//! a [`Location::Extrapolated`], so the detection itself says how well it is located.

use super::palc::{Detection, Location, Point, Settings, step_from};
use super::problem::Problem;

/// The accuracy in λ to which an extrapolated point counts as located: that of the smooth
/// bifurcations (bisection to 1e-9 in arclength, ~1e-8 in ω with its conditioning).
pub const EXTRAPOLATED_TOL: f64 = 1e-8;

/// The zero of a measure m(λ) known at three points, the first nearest the zero: that of
/// the line through the first two, with the distance to the zero of the parabola through
/// all three as its error estimate. `None` if either is not finite.
pub fn extrapolate_zero([(w0, s0), (w1, s1), (w2, s2)]: [(f64, f64); 3]) -> Option<(f64, f64)> {
    let linear = w0 - s0 * (w0 - w1) / (s0 - s1);
    // The parabola through the three points (Newton form), its root nearest `linear` by
    // Newton's method from there.
    let d01 = (s0 - s1) / (w0 - w1);
    let d12 = (s1 - s2) / (w1 - w2);
    let c = (d01 - d12) / (w0 - w2);
    let poly = |w: f64| s0 + d01 * (w - w0) + c * (w - w0) * (w - w1);
    let slope = |w: f64| d01 + c * (2.0 * w - w0 - w1);
    let mut quadratic = linear;
    for _ in 0..20 {
        quadratic -= poly(quadratic) / slope(quadratic);
    }
    (linear.is_finite() && quadratic.is_finite()).then(|| (linear, (quadratic - linear).abs()))
}

/// Where a branch that stopped at region value `i`'s boundary truly ends, when the
/// problem says it lies `offset` beyond (see [`Problem::end_offset`]): the zero of
/// region[i] + offset extrapolated from the branch's last three points of distinct λ.
///
/// P5 ends at the junction f in a discontinuous Hopf bifurcation of a piecewise-smooth
/// continuous system, whose cycle grows linearly with the distance from the junction (the
/// piecewise-linear normal form): size ≈ a (ω_end − ω), so the line through the last two
/// points is the estimate and the parabola through three its error.
pub fn branch_end(points: &[Point], i: usize, offset: f64) -> Option<Location> {
    let mut last: Vec<(f64, f64)> = Vec::new();
    for q in points.iter().rev() {
        if last.last().is_none_or(|&(w, _)| w != q.lambda) {
            last.push((q.lambda, *q.region.get(i)? + offset));
        }
        if last.len() == 3 {
            break;
        }
    }
    let [a, b, c] = last[..] else {
        return None;
    };
    let (lambda, error) = extrapolate_zero([a, b, c])?;
    Some(Location::Extrapolated { lambda, error })
}

/// Where a change of event structure that bisection could not locate happens, found from
/// its old side: the margin ([`Problem::margins`]) smallest at the bracket's old end,
/// extrapolated to zero from there and from two points 1e-6 and 2e-6 (arclength) back
/// along the branch. Beside the rolling onset on P4 Newton stalls (the residual has a kink
/// there), but the wall's min slip speed is smooth on the side without rolling and reaches
/// zero linearly where the rolling phase appears.
pub fn structure_change<P: Problem>(problem: &P, d: &Detection) -> Option<Location> {
    let pa = d.before.as_ref()?;
    let s = Settings::default();
    let back = Point {
        tangent: -&pa.tangent,
        ..pa.clone()
    };
    let q1 = step_from(problem, &back, 1e-6, &s).ok()?;
    let q2 = step_from(problem, &q1, 1e-6, &s).ok()?;
    let [m0, m1, m2] = [pa, &q1, &q2].map(|q| problem.margins(&q.u, q.lambda));
    let k = (0..m0.len())
        .filter(|&k| m0[k].is_finite())
        .min_by(|&a, &b| m0[a].total_cmp(&m0[b]))?;
    let (a, b, c) = (m0[k], *m1.get(k)?, *m2.get(k)?);
    // Positive and shrinking towards the change, on one side of it.
    let on_old_side = [pa, &q1, &q2].iter().all(|q| q.signature == pa.signature);
    let (lambda, error) = (on_old_side && 0.0 < a && a < b && b < c)
        .then(|| extrapolate_zero([(pa.lambda, a), (q1.lambda, b), (q2.lambda, c)]))
        .flatten()?;
    Some(Location::Extrapolated { lambda, error })
}

#[cfg(test)]
mod tests {
    use super::{EXTRAPOLATED_TOL, branch_end, extrapolate_zero};
    use crate::continuation::{Location, Point};

    fn at(lambda: f64, region: f64) -> Point {
        Point::bare(lambda, vec![region])
    }

    #[test]
    fn a_branch_that_stops_short_of_its_end_is_extrapolated_to_it() {
        // size = 2 (1 − ω), region = size − 1e-6, stopped at three points before ω = 1 (the
        // last one repeated, as a located boundary point repeats the last orbit's ω).
        let offset = 1e-6;
        let points: Vec<Point> = [0.97, 0.98, 0.99, 0.99]
            .iter()
            .map(|&w| at(w, 2.0 * (1.0 - w) - offset))
            .collect();
        let Some(Location::Extrapolated { lambda, error }) = branch_end(&points, 0, offset) else {
            panic!("extrapolated")
        };
        assert!(
            (lambda - 1.0).abs() < 1e-14 && error < 1e-14,
            "{lambda} ± {error:e}"
        );
        assert!(Location::Extrapolated { lambda, error }.located());
        // A curved approach: located only while the estimate is within the tolerance.
        let curved: Vec<Point> = [0.7, 0.8, 0.9]
            .iter()
            .map(|&w| at(w, (1.0 - w) + 5.0 * (1.0 - w).powi(2) - offset))
            .collect();
        let far = branch_end(&curved, 0, offset).unwrap();
        assert!(matches!(far, Location::Extrapolated { error, .. } if error > EXTRAPOLATED_TOL));
        assert!(!far.located());
        // Fewer than three distinct ω: nothing to extrapolate.
        assert!(branch_end(&points[2..], 0, offset).is_none());
    }

    #[test]
    fn the_zero_of_a_parabola_is_found_with_an_honest_error_estimate() {
        // m(ω) = 2 (ω − 1) + 3 (ω − 1)², sampled at 1.001, 1.002, 1.003: the line through
        // the first two misses the zero at 1 by 3 h² / 2 ·(1 + …) ≈ 3e-6 ·(h = 1e-3), and
        // the parabola through all three is exact, so the estimate is the error itself.
        let m = |w: f64| 2.0 * (w - 1.0) + 3.0 * (w - 1.0).powi(2);
        let pts = [1.001, 1.002, 1.003].map(|w| (w, m(w)));
        let (zero, error) = extrapolate_zero(pts).unwrap();
        let actual = (zero - 1.0).abs();
        assert!(
            actual > 1e-7,
            "the linear estimate is not exact: {actual:e}"
        );
        assert!(
            (error - actual).abs() < 1e-12,
            "estimate {error:e} vs {actual:e}"
        );
        // A linear measure: exact, with a zero estimate.
        let (zero, error) =
            extrapolate_zero([1.1, 1.2, 1.3].map(|w| (w, 4.0 * (w - 1.0)))).unwrap();
        assert!(
            (zero - 1.0).abs() < 1e-14 && error < 1e-14,
            "{zero} ± {error:e}"
        );
        // Two equal values: no line, no zero.
        assert!(extrapolate_zero([(1.0, 1.0), (2.0, 1.0), (3.0, 2.0)]).is_none());
    }
}
