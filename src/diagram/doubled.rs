//! The period-doubled branches: where a periodic branch has a flip, the orbit of twice its
//! period born there (a switching rule of the full model's diagram, and of the seeded
//! branches).
//!
//! At a flip point the monodromy matrix has the multiplier −1 with eigenvector v, and the
//! doubled orbit is born there with period 2T, through z* + εv. The start is z* + εv′,
//! with v′ = v moved along the flow direction f(z*) until it lies in the section
//! (v′\[k\] = 0), period 2T; the initial tangent is v′, so the corrector fixes the new
//! orbit's amplitude and ω follows (see [`flip_start`]).

use super::periodic_branches::{measured, periodic_points, r_max};
use super::segments::{Runs, add_periodic};
use super::{Figure, PointData, Watch};
use crate::continuation::periodic::Periodic;
use crate::continuation::switch::{Start, flip_start};
use crate::continuation::{Branch, Change, Detection, Point, Problem, Settings, start};
use crate::dynamics::Filippov;
use crate::model::Form;
use nalgebra::{DVector, SVector};

/// At most this many continuation steps of a doubled branch: enough to show where it goes
/// (and its own bifurcations near the flip), not the whole cascade.
pub const DOUBLED_STEPS: usize = 40;

/// How far from the flip point the doubled orbit is started (in the state's units), first:
/// small, because flips here sit close to folds and grazing points, where the period-1
/// branch curves within 1e-3 of the flip point and the corrector would fall back onto it.
const DOUBLED_START: f64 = 1e-5;

/// Times the start is moved twice as far when its first correction fails. The flip is a
/// branch point of the doubled problem (the period-1 orbit run twice solves it too), so
/// next to it the bordered Jacobian is nearly singular: Newton's updates wander along the
/// near-kernel while the residual stays at 1e-12, and the corrector, which asks for small
/// updates, gives up. At P4b.3 that happened at 1e-5 for a flip point moved by 1e-15
/// (docs/numerics.md, "Sensitive to 1e-15"); a start further out converges (tested).
const DOUBLED_RETRIES: usize = 4;

/// The mode of a doubled branch in polar coordinates.
pub const DOUBLED_MODE: &str = "periodic, polar coordinates, period doubled";

/// Whether detection `d` of `b` is a flip from which a doubled branch is started: not one
/// inside a grazing layer, which is the stiff-wall limit's discontinuous flip, whose
/// doubled branch this smooth branch switch cannot start.
pub fn switches_at_flip(d: &Detection) -> bool {
    d.change == Change::PeriodDoubling && !d.in_layer
}

/// The piece (`class`) of the period-1 orbit at the flip point `at`.
pub fn piece_at<F: Form<N>, M: Fn(f64) -> Filippov<F, N> + Sync, const N: usize>(
    base: &Periodic<F, N, M>,
    at: &Point,
    class: impl Fn(&PointData) -> &'static str,
) -> String {
    periodic_points(base, std::slice::from_ref(at))
        .pop()
        .map_or_else(String::new, |p| class(&p).to_string())
}

/// A doubled branch of `problem` (the period-1 problem: the doubled orbit solves it with
/// period 2T), added to `fig` as family `{piece}x2`.
pub fn add_doubled<F: Form<N>, M: Fn(f64) -> Filippov<F, N> + Sync, const N: usize>(
    problem: &Periodic<F, N, M>,
    branch: &Branch,
    piece: &str,
    fig: &mut Figure,
    watch: &Watch,
) {
    let family = format!("{piece}x2");
    let y = measured(problem, r_max);
    let runs = Runs::One(branch);
    add_periodic(
        problem,
        runs,
        |_| family.clone(),
        DOUBLED_MODE,
        y,
        fig,
        watch,
    );
}

/// Whether a branch of the doubled problem is not just the period-1 orbit run twice: half
/// way along it, the orbit must not close after half its period.
pub fn truly_doubled<F: Form<N>, M: Fn(f64) -> Filippov<F, N> + Sync, const N: usize>(
    base: &Periodic<F, N, M>,
    b: &Branch,
) -> bool {
    let Some(q) = b.points.get(b.points.len() / 2) else {
        return false;
    };
    let mut half = q.u.clone();
    half[N] *= 0.5;
    // A half-period shot that fails tells nothing about closing: not counted as doubled.
    base.residual(&half, q.lambda)
        .is_ok_and(|gap| gap.amax().is_finite() && gap.amax() > 1e-6)
}

/// The start of the doubled orbit at a located flip point (see the module docs and
/// [`flip_start`]), at the first distance from [`DOUBLED_START`] on, doubling it up to
/// [`DOUBLED_RETRIES`] times, whose first correction converges with `settings`; `None`
/// without a real multiplier near −1, or if none converges.
pub fn doubled_start<F: Form<N>, M: Fn(f64) -> Filippov<F, N> + Copy + Sync, const N: usize>(
    base: &Periodic<F, N, M>,
    at: &Point,
    settings: &Settings,
) -> Option<Start> {
    let phi = base.stability_matrix(&at.u, at.lambda)?;
    let z = SVector::<f64, N>::from_iterator(at.u.iter().take(N).copied());
    let sys = (base.make)(at.lambda);
    let f = sys.field(sys.initial_mode(&z), &z);
    let f = DVector::from_column_slice(f.as_slice());
    let doubled = Periodic::new(base.make, base.section, base.opts);
    (0..=DOUBLED_RETRIES)
        .map(|k| DOUBLED_START * f64::from(1u32 << k))
        .filter_map(|h| flip_start(&phi, &f, base.section.0, at, h))
        .find(|s| start(&doubled, &s.u, s.lambda, &s.tangent, settings).is_ok())
}
