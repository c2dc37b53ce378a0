//! Attractors as seeds (issue 10): a periodic motion found by simulation is converged by
//! shooting and continued; Fig. 9 holds the stable oscillatory whirl the sweep up lands on.

use nalgebra::SVector;
use stickwhirl::diagram::Watch;
use stickwhirl::diagram::periodic_branches::PeriodicSettings;
use stickwhirl::diagram::seed::{self, ON_BRANCH, PERIOD_AGREEMENT, SETTLED};
use stickwhirl::diagram::{Figure, SolutionKind};
use stickwhirl::model::Params;

/// The last stable orbit of P3 at the wall (ω = 2.3630980, on the section φ̇ = 0.03), in
/// stationary coordinates: where the sweep up leaves the chain from P1 (an input, from a
/// Fig. 9 run; the tests below do not depend on its last digits).
const P3_AT_WALL: [f64; 6] = [
    0.5417200466100253,
    0.0,
    -0.4135098621123492,
    0.36601913316615664,
    -2.525612029238124,
    0.03,
];

/// The oscillatory whirl at ω = 2.4 as the full model settles onto it from P3's last
/// stable orbit in `t_settle` seconds.
fn whirl_at_2_4(t_settle: f64) -> Result<seed::Seed, seed::SeedError> {
    let s = PeriodicSettings::default();
    seed::find_attractor(
        &Params::leine2002(),
        2.4,
        SVector::from(P3_AT_WALL),
        t_settle,
        30.0,
        &s.integration,
        SETTLED,
    )
}

#[path = "common/paper_fig9.rs"]
mod paper_fig9;
use paper_fig9::paper_fig9 as fig9;

/// The period the shooting converges to is the simulated one, to 1e-8 s: after 1500 s the
/// oscillatory whirl at ω = 2.4 (leading multiplier ≈ 0.97 per 1.75 s period, so e⁻²⁶
/// of the initial distance is left) repeats to the integration accuracy, and the time
/// between section crossings, found by bisection on the dense output, is as accurate as
/// the integration (rtol 1e-11) — far below 1e-8 s.
#[test]
fn a_seed_converges_to_the_simulated_period() {
    let p = Params::leine2002();
    let s = PeriodicSettings::default();
    let found = whirl_at_2_4(1500.0).expect("an attractor");
    assert_eq!(found.returns, 1, "one crossing of the section per period");
    let seeded = seed::converge(&p, found, s.integration, &s.continuation, PERIOD_AGREEMENT)
        .expect("shooting converges");
    let diff = (seeded.point.u[5] - seeded.seed.simulated_period).abs();
    assert!(
        diff < 1e-8,
        "converged period {} s, simulated {} s: {diff:e} apart",
        seeded.point.u[5],
        seeded.seed.simulated_period
    );
    // The measurement: the motion repeats every 1.7547 s, max r ≈ 1.355.
    assert!((seeded.point.u[5] - 1.7547).abs() < 1e-4);
    assert!(seeded.point.spectrum.stable(), "the attractor is stable");
}

/// A motion that has not settled is refused with the reason, not taken as a seed.
#[test]
fn an_unsettled_motion_is_no_seed() {
    let r = whirl_at_2_4(0.0);
    assert!(matches!(r, Err(seed::SeedError::NotPeriodic(..))), "{r:?}");
}

/// Fig. 9 holds a stable periodic branch through the oscillatory whirl that the sweep up
/// lands on at ω = 2.4, found by its own jump rule from the loss of stability of P3 at
/// the wall; and the attractor simulated there lies on it (the same branch reached from
/// the bifurcation and from the seed).
#[test]
fn fig9_holds_the_oscillatory_whirl_the_sweep_lands_on() {
    let p = Params::leine2002();
    let s = PeriodicSettings::default();
    let found = whirl_at_2_4(800.0).unwrap();
    let seeded =
        seed::converge(&p, found, s.integration, &s.continuation, PERIOD_AGREEMENT).unwrap();
    let m = seeded.problem.measures(&seeded.point.u, 2.4).unwrap();
    assert!((m.r_max - 1.355).abs() < 0.01, "max r {}", m.r_max);
    let (label, d) = seed::nearest_branch(&fig9().branches, 2.4, m.period, m.r_max, p.clearance())
        .expect("a branch spans ω = 2.4");
    assert!(d < ON_BRANCH, "nearest branch {label} is {d:e} away");
    let branch = fig9().branches.iter().find(|b| b.label == label).unwrap();
    assert_eq!(branch.kind, SolutionKind::Periodic);
    assert!(interior_stable(branch), "{label} is stable");
}

/// Whether a segment's points are stable between its ends (its ends are the located
/// points it shares with its neighbours, where a multiplier is on the unit circle).
fn interior_stable(b: &stickwhirl::diagram::BranchData) -> bool {
    let n = b.points.len();
    n > 2 && b.points[1..n - 1].iter().all(|q| q.stable)
}

/// The stable oscillatory whirl ends, going up in ω, at a fold of periodic orbits near
/// ω = 2.4357 (located): past it the sweep up has no whirl with slip to stay on and jumps
/// to the rolling backward whirl E4.
#[test]
fn the_oscillatory_whirl_ends_at_a_fold() {
    let fig = fig9();
    let top = fig
        .branches
        .iter()
        .filter(|b| b.kind == SolutionKind::Periodic && interior_stable(b))
        .filter(|b| b.points.iter().any(|q| (q.omega - 2.4).abs() < 0.05))
        .flat_map(|b| b.points.iter())
        .map(|q| q.omega)
        .fold(f64::NEG_INFINITY, f64::max);
    let fold = fig
        .bifurcations
        .iter()
        .filter(|x| x.kind == stickwhirl::diagram::BifurcationType::Fold && x.converged)
        .map(|x| x.omega)
        .filter(|w| (w - top).abs() < 2e-3)
        .collect::<Vec<_>>();
    assert!(
        !fold.is_empty(),
        "no located fold at the top of the stable whirl (ω = {top})"
    );
    assert!((fold[0] - 2.4357).abs() < 1e-3, "fold at {}", fold[0]);
}

/// Where the orbit becomes tangent to the section (its crossings of φ̇ = 0.03 merge), the
/// seeded branch does not turn back onto the same orbits through their other crossing: the
/// tangency is located, and the branch goes on past it on the section φ̇ = 0, the located
/// point joining the two segments.
#[test]
fn the_seeded_branch_switches_section_at_the_tangency() {
    let fig = fig9();
    let ends: Vec<_> = fig
        .bifurcations
        .iter()
        .filter(|x| x.details.0.iter().any(|(k, _)| k == "section_tangency"))
        .collect();
    assert_eq!(ends.len(), 1, "one section tangency");
    assert!(ends[0].converged);
    assert!(
        (ends[0].omega - 0.4506).abs() < 1e-3,
        "at {}",
        ends[0].omega
    );
    // The branch does not come back: no other located point of it repeats the fold at
    // the top of the whirl (the second pass would locate it again, to 1e-10).
    let near_top = fig
        .bifurcations
        .iter()
        .filter(|x| (x.omega - 2.43572).abs() < 1e-4)
        .count();
    assert_eq!(near_top, 1, "the fold at the top is found once");
    assert_eq!(fig.segments_of(ends[0]).count(), 2, "{}", ends[0].branch);
}

/// Past the section switch the unstable oscillatory whirl shrinks onto the equilibrium at
/// the point d (E3 → E4), where the jump path shows a complex pair crossing: the P4 branch
/// is born at d. The end is the orbit size extrapolated to zero (as P5's at f); it must be
/// d as the equilibrium continuation located it, to the extrapolation's own estimate.
#[test]
fn the_oscillatory_whirl_is_born_at_d() {
    let fig = fig9();
    let d = fig.bifurcations.iter().find(|b| b.label == "d").expect("d");
    let detail = |b: &stickwhirl::diagram::Bifurcation, key: &str| {
        b.details.0.iter().find(|(k, _)| k == key).map(|(_, v)| *v)
    };
    let end = fig
        .bifurcations
        .iter()
        .filter(|b| fig.on_family(b, "P4"))
        .find(|b| detail(b, "collapsed_onto_equilibrium").is_some())
        .expect("a P4 segment shrinks onto an equilibrium");
    let error = detail(end, "extrapolation_error").unwrap();
    assert!(error < 1e-7, "extrapolation error {error:e}");
    assert!(
        (end.omega - d.omega).abs() < 2.0 * error,
        "P4 ends at {} (± {error:e}), d is at {}",
        end.omega,
        d.omega
    );
}

/// The seeded oscillatory whirl does not depend on the step length: continued with
/// ds = 0.04 and 0.07 instead of 0.05 it has the same located points in the same order,
/// all located, at the same ω to 1e-8 (bisection stops at 1e-9 in arclength; the section
/// tangency and the extrapolated ends carry estimates below 1e-8). The doubled branch at
/// its flip is left out: it is followed for a fixed number of steps, so its extent is the
/// step length's.
#[test]
fn the_seeded_branch_does_not_depend_on_the_step_length() {
    let p = Params::leine2002();
    let s = PeriodicSettings::default();
    let found = whirl_at_2_4(800.0).unwrap();
    let seeded = seed::converge(&p, found, s.integration, &s.continuation, PERIOD_AGREEMENT)
        .expect("shooting converges");
    let points = |ds: f64| {
        let mut s = s;
        s.continuation.ds = ds;
        let mut fig = Figure {
            figure: 9,
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            y_axis: stickwhirl::diagram::YAxis::Radius,
            window: None,
            branches: Vec::new(),
            bifurcations: Vec::new(),
        };
        stickwhirl::diagram::fig9::add_attractor_branch(
            &p,
            &s,
            &seeded.point,
            &mut fig,
            &Watch::default(),
        );
        let doubled = |b: &stickwhirl::diagram::Bifurcation| {
            fig.segments_of(b).any(|x| x.family.ends_with("x2"))
        };
        fig.bifurcations
            .iter()
            .filter(|b| !doubled(b))
            .map(|b| (b.kind, b.omega, b.converged))
            .collect::<Vec<_>>()
    };
    let reference = points(s.continuation.ds);
    assert!(reference.len() >= 10, "{reference:?}");
    for ds in [0.04, 0.07] {
        let other = points(ds);
        let kinds = |v: &[(stickwhirl::diagram::BifurcationType, f64, bool)]| {
            v.iter().map(|x| x.0).collect::<Vec<_>>()
        };
        assert_eq!(kinds(&other), kinds(&reference), "ds = {ds}: {other:?}");
        for (a, b) in reference.iter().zip(&other) {
            assert!(b.2, "ds = {ds}: {b:?} not located");
            assert!(
                (a.1 - b.1).abs() < 1e-8,
                "ds = {ds}: {:?} at {} vs {}",
                a.0,
                b.1,
                a.1
            );
        }
    }
}

/// The doubled branch at the seeded branch's flip beside its fold (P4b.3, ω ≈ 2.0663)
/// starts whatever the rounding of the flip point. The flip is a branch point of the
/// doubled problem, so 1e-5 from it (the first start distance) the bordered Jacobian is
/// nearly singular and Newton may give up with a residual of 1e-12 (it did, for a flip
/// point moved by ~1e-15: Fig. 9 then lost that doubled branch); the start is moved twice
/// as far until its first correction converges. Here the flip point is moved by a few
/// ulps in eight ways, and each must give a start whose branch is truly doubled.
#[test]
fn the_doubled_start_beside_a_fold_survives_rounding_of_the_flip_point() {
    use stickwhirl::continuation::{Change, Quiet, Settings, continue_branch};
    use stickwhirl::diagram::doubled::{
        DOUBLED_STEPS, doubled_start, switches_at_flip, truly_doubled,
    };
    let p = Params::leine2002();
    let s = PeriodicSettings::default();
    let seeded = seed::converge(
        &p,
        whirl_at_2_4(800.0).unwrap(),
        s.integration,
        &s.continuation,
        PERIOD_AGREEMENT,
    )
    .expect("shooting converges");
    let mut cont = s.continuation;
    (cont.lambda_min, cont.lambda_max) = (s.omega_min, s.omega_max);
    let n = seeded.point.u.len();
    let down = nalgebra::DVector::from_fn(n + 1, |i, _| if i == n { -1.0 } else { 0.0 });
    let b = continue_branch(
        &seeded.problem,
        &seeded.point.u,
        seeded.point.lambda,
        &down,
        &cont,
        &mut Quiet,
    );
    let flip = b
        .detections
        .iter()
        .find(|d| d.change == Change::PeriodDoubling && (d.point.lambda - 2.0663).abs() < 1e-3)
        .expect("the flip P4b.3 on the seeded branch's lower half");
    assert!(switches_at_flip(flip), "a flip the rules switch at");
    let settings = Settings {
        max_steps: DOUBLED_STEPS,
        ..cont
    };
    for k in 0..8 {
        let mut at = flip.point.clone();
        let i = k % at.u.len();
        at.u[i] *=
            1.0 + f64::EPSILON * (1 + k / at.u.len()) as f64 * if k % 2 == 0 { 1.0 } else { -1.0 };
        let start = doubled_start(&seeded.problem, &at, &settings)
            .unwrap_or_else(|| panic!("perturbation {k}: no doubled start"));
        let doubled = stickwhirl::continuation::periodic::Periodic::new(
            seeded.problem.make,
            seeded.problem.section,
            seeded.problem.opts,
        );
        let branch = continue_branch(
            &doubled,
            &start.u,
            start.lambda,
            &start.tangent,
            &settings,
            &mut Quiet,
        );
        assert!(
            truly_doubled(&seeded.problem, &branch),
            "perturbation {k}: {:?}",
            branch.stop
        );
    }
}
