//! The paper's diagrams: structure, stability, and checks of each located point against
//! what it must satisfy independently of how it was found.

use stickwhirl::diagram::equilibria::EquilibriumSettings;
use stickwhirl::diagram::fig6::figure6;
use stickwhirl::diagram::fig7::figure7;
use stickwhirl::diagram::fig8::figure8;
use stickwhirl::diagram::fig9::figure9;
use stickwhirl::diagram::periodic_branches::PeriodicSettings;
use stickwhirl::diagram::{Bifurcation, BifurcationType, Figure, Watch};
use stickwhirl::model::Params;

#[path = "common/paper_fig9.rs"]
mod paper_fig9;
use paper_fig9::paper_fig9;

fn bif<'a>(f: &'a Figure, label: &str) -> &'a Bifurcation {
    f.bifurcations
        .iter()
        .find(|b| b.label == label)
        .unwrap_or_else(|| {
            panic!(
                "no {label}: {:?}",
                f.bifurcations.iter().map(|b| &b.label).collect::<Vec<_>>()
            )
        })
}

fn stability(f: &Figure, label: &str) -> (usize, usize) {
    let b = f
        .branches
        .iter()
        .find(|b| b.label == label)
        .unwrap_or_else(|| panic!("no branch {label}"));
    let body = &b.points[1..b.points.len() - 1];
    (body.iter().filter(|p| p.stable).count(), body.len())
}

#[test]
fn figure6_structure_and_stability() {
    let f = figure6(
        &Params::leine2002(),
        &EquilibriumSettings::default(),
        &Watch::default(),
    )
    .unwrap();
    let labels: Vec<&str> = f.branches.iter().map(|b| b.label.as_str()).collect();
    assert_eq!(labels, ["e1a", "e1b", "e2", "e3", "e4"]);
    for (label, stable) in [
        ("e1a", true),
        ("e1b", false),
        ("e2", true),
        ("e3", false),
        ("e4", true),
    ] {
        let (s, n) = stability(&f, label);
        assert_eq!(s, if stable { n } else { 0 }, "{label}: {s} of {n} stable");
    }
    // f: e2 reaches the wall (r = R_c to the location tolerance) and the branch turns back
    // (dω/ds changes sign) while a real eigenvalue jumps through 0: a discontinuous fold.
    let fp = bif(&f, "f");
    assert!((fp.y - 1.0).abs() < 1e-9, "f at r = {}", fp.y);
    assert_eq!(fp.kind, BifurcationType::DiscontinuousFold);
    let rates: Vec<f64> = fp.details.0.iter().map(|(_, v)| *v).collect();
    assert!(rates[0] * rates[1] < 0.0, "{rates:?}");
    let path = fp.jump_path.as_ref().unwrap();
    assert_eq!(path.crossings.len(), 1);
    assert!(path.crossings[0].value[1] == 0.0 && path.crossings[0].value[0].abs() < 1e-8);
    // d: the slip velocity of e3 has reached zero, and the rolling branch e4 starts there.
    let dp = bif(&f, "d");
    assert_eq!(dp.kind, BifurcationType::DiscontinuousFold);
    let e3_end = f
        .branches
        .iter()
        .find(|b| b.label == "e3")
        .unwrap()
        .points
        .last()
        .unwrap();
    let e4_start = &f.branches.iter().find(|b| b.label == "e4").unwrap().points[0];
    // e4's first point is the junction corrected once more by its own problem's Newton.
    assert!(
        (e3_end.omega - e4_start.omega).abs() < 1e-9 && (e3_end.omega - dp.omega).abs() < 1e-12
    );
    let v_rel =
        |p: &stickwhirl::diagram::PointData| p.state.0[2].1 * p.state.0[0].1 + p.omega * 2.0;
    assert!(v_rel(e3_end).abs() < 1e-9, "v_rel at d = {}", v_rel(e3_end));
    assert!(v_rel(&f.branches.iter().find(|b| b.label == "e4").unwrap().points[10]).abs() < 1e-9);
}

#[test]
fn figure6_c_is_where_the_trivial_branch_has_a_pair_on_the_imaginary_axis() {
    let f = figure6(
        &Params::leine2002(),
        &EquilibriumSettings::default(),
        &Watch::default(),
    )
    .unwrap();
    let c = bif(&f, "c");
    let e1 = f.branches.iter().find(|b| b.label == "e1b").unwrap();
    let at_c = &e1.points[0];
    assert!((at_c.omega - c.omega).abs() < 1e-12);
    let ev = at_c.eigenvalues.as_ref().unwrap();
    let re = ev.iter().map(|l| l[0].abs()).fold(f64::INFINITY, f64::min);
    assert!(re < 1e-9, "nearest eigenvalue real part {re}");
}

#[test]
fn figure8_hopf_on_e2_is_subcritical_and_p6_confirms_it() {
    let p = Params::leine2002();
    let f8 = figure8(&p, &EquilibriumSettings::default(), &Watch::default()).unwrap();
    let h = f8
        .bifurcations
        .iter()
        .find(|b| b.kind == BifurcationType::Hopf && b.branch.starts_with("E2"))
        .unwrap();
    let l1 = h
        .details
        .0
        .iter()
        .find(|(k, _)| k == "first_lyapunov_coefficient")
        .unwrap()
        .1;
    let freq = h
        .details
        .0
        .iter()
        .find(|(k, _)| k == "frequency")
        .unwrap()
        .1;
    assert!(l1 > 0.0, "l1 = {l1}");
    // A second method: the cycles born there (P6, by shooting) lie on the side where E2 is
    // stable and are unstable, as a subcritical Hopf point requires; their period tends to
    // 2π/frequency at the Hopf point.
    let f9 = paper_fig9();
    let p6: Vec<_> = f9
        .branches
        .iter()
        .filter(|b| b.family == "P6")
        .flat_map(|b| b.points.iter())
        .collect();
    let near: Vec<_> = p6
        .iter()
        .filter(|q| q.omega - h.omega < 0.01 && q.r_max.unwrap() < 0.4)
        .collect();
    assert!(near.len() >= 3);
    // Close to the Hopf point the critical multiplier is 1 to within the stability
    // tolerance; from an amplitude of a few hundredths on it is decidedly outside.
    for q in near.iter().filter(|q| q.r_max.unwrap() > h.y + 0.02) {
        assert!(
            q.omega > h.omega && !q.stable,
            "P6 point at omega {} stable = {}",
            q.omega,
            q.stable
        );
    }
    let t0 = near[0].period.unwrap();
    assert!(
        (t0 - std::f64::consts::TAU / freq).abs() < 1e-4 * t0,
        "period {t0} vs {}",
        std::f64::consts::TAU / freq
    );
    // P6 reaches the wall, where it turns into P5 (the paper's P5–P6 junction): contact
    // events appear, located at the grazing orbit (max r = R_c to the integration
    // accuracy). Within the finite-stiffness layer past it a real multiplier runs out
    // through +1 (a fold 3e-8 later in ω) and another through −1 (6e-6 later): the jump
    // from P6's spectrum to the spectrum past the layer crosses the unit circle at both.
    let grazing = f9
        .bifurcations
        .iter()
        .find(|b| {
            on_p6_chain(f9, b)
                && b.events_after
                    .as_ref()
                    .is_some_and(|e| e.iter().any(|x| x == "contact_start"))
                && !b
                    .events_before
                    .as_ref()
                    .is_some_and(|e| e.iter().any(|x| x == "contact_start"))
        })
        .unwrap();
    assert!(
        (grazing.y - 1.0).abs() < 1e-8 && grazing.converged,
        "P6 reaches the wall at max r = {} (converged: {})",
        grazing.y,
        grazing.converged
    );
    let path = grazing.jump_path.as_ref().unwrap();
    let through = |v: f64| {
        // The +1 crossing is a pair that turns complex just before it, at 0.0095 rad.
        path.crossings
            .iter()
            .any(|c| (c.value[0] - v).abs() < 1e-3 && c.value[1].abs() < 0.02)
    };
    assert!(
        through(1.0) && through(-1.0),
        "crossings {:?}",
        path.crossings
    );
    assert_eq!(grazing.kind, BifurcationType::DiscontinuousCombined);
    // No smooth bifurcation is listed inside that layer: they are part of the jump.
    assert!(
        !f9.bifurcations.iter().any(|b| on_p6_chain(f9, b)
            && !b.discontinuous
            && b.kind != BifurcationType::Boundary
            && (b.omega - grazing.omega).abs() < 1e-3),
        "a smooth bifurcation inside the grazing layer is listed"
    );
    // P5 ends where its orbit shrinks onto the equilibrium at the junction f. Shooting
    // fails on orbits smaller than ~7e-4 (the period column of the Jacobian vanishes with
    // the orbit), so the end is the orbit size extrapolated to zero; it must be the point
    // f that the equilibrium continuation located, to the extrapolation's own accuracy
    // (the parabola through the last three orbits against the line through the last two).
    let f = bif(f9, "f");
    let end = f9
        .bifurcations
        .iter()
        .find(|b| {
            on_p6_chain(f9, b)
                && b.details
                    .0
                    .iter()
                    .any(|(k, _)| k == "collapsed_onto_equilibrium")
        })
        .unwrap();
    let detail = |key: &str| {
        end.details
            .0
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| *v)
            .unwrap()
    };
    let error = detail("extrapolation_error");
    assert!(
        end.converged && error < 1e-8,
        "extrapolation error {error:e}"
    );
    assert!(
        (end.omega - f.omega).abs() < 2.0 * error.max(1e-9),
        "P5 ends at omega {} (± {error:e}) but f is at {}",
        end.omega,
        f.omega
    );
    assert!(detail("last_orbit_omega") < end.omega);
    // Every point of Fig. 9 is located to tolerance, P4's end at d too (its orbit size
    // extrapolated to zero: estimate 1.5e-9 with the exact ω column, 1.3e-8 with central
    // differences; `tests/seed.rs`, `the_oscillatory_whirl_is_born_at_d`).
    let unconverged: Vec<_> = f9.bifurcations.iter().filter(|b| !b.converged).collect();
    assert!(
        unconverged.is_empty(),
        "{:?}",
        unconverged.iter().map(|b| &b.label).collect::<Vec<_>>()
    );
    let has_roll = |e: &Option<Vec<String>>| {
        e.as_ref()
            .is_some_and(|e| e.iter().any(|x| x == "roll_start"))
    };
    // Where P4 gains a rolling phase (P4a.2) the residual has a kink. With the exact ω
    // column Newton converges on both sides and bisection locates the onset; with central
    // differences it stalled beside it and the onset was extrapolated from the side without
    // rolling (docs/numerics.md, "Extrapolated locations"). Independent of both: that
    // extrapolation with a difference step of 1e-7, whose last orbits come 16 times
    // closer, gave 2.400962299481 ± 3.0e-11 (measured once); bisection stops at 1e-9.
    let onsets: Vec<_> = f9
        .bifurcations
        .iter()
        .filter(|b| has_roll(&b.events_after) && !has_roll(&b.events_before))
        .collect();
    assert_eq!(onsets.len(), 1);
    let onset = onsets[0];
    assert!(f9.on_family(onset, "P4"), "{}", onset.branch);
    assert!(
        !onset.details.0.iter().any(|(k, _)| k == "omega_bracketed"),
        "located by bisection, not extrapolated: {:?}",
        onset.details
    );
    assert!(
        (onset.omega - 2.400962299481).abs() < 1e-9,
        "onset at {}",
        onset.omega
    );
}

/// Whether a located point lies on the chain from E2's Hopf point (P6 and P5).
fn on_p6_chain(f9: &stickwhirl::diagram::Figure, b: &stickwhirl::diagram::Bifurcation) -> bool {
    f9.on_family(b, "P6") || f9.on_family(b, "P5")
}

#[test]
fn p6_multipliers_are_converged_to_nine_digits() {
    // The benchmark's claim: P6 (Hopf point to the wall) at the default tolerance has
    // multipliers that agree to 1e-9 with the same orbits re-solved at rtol 1e-13.
    use stickwhirl::continuation::{Problem, Settings, solve_at};
    use stickwhirl::diagram::fig9::branch_p6;
    let p = Params::leine2002();
    let s = PeriodicSettings::default();
    let (p6, b6) = branch_p6(&p, &s, true, &Watch::default()).unwrap();
    let mut fine = stickwhirl::continuation::periodic::Periodic::new(
        p6.make,
        p6.section,
        stickwhirl::dynamics::Options {
            rtol: 1e-13,
            atol: 1e-15,
            ..s.integration
        },
    );
    fine.stop_at_grazing = true;
    let n = b6.points.len();
    assert!(n > 10, "{n} points");
    let mut worst: f64 = 0.0;
    // Not at the Hopf point itself, where ω is fixed along a fold of the amplitude, nor at
    // the grazing orbit, whose monodromy changes like the square root of the penetration.
    assert!(matches!(
        b6.stop,
        stickwhirl::continuation::StopReason::Boundary { index: 1, .. }
    ));
    for q in b6.points[..n - 1].iter().skip(n / 6).step_by(n / 6) {
        let r = solve_at(
            &fine,
            &q.u,
            q.lambda,
            &Settings {
                newton_tol: 1e-12,
                ..Settings::default()
            },
        )
        .unwrap();
        let mut a: Vec<_> = q.spectrum.values.clone();
        let mut b: Vec<_> = fine.spectrum(&r.u, r.lambda).unwrap().values;
        let key = |z: &nalgebra::Complex<f64>| {
            (z.re * 1e6).round() as i64 * 1000 + (z.im * 1e3).round() as i64
        };
        a.sort_by_key(key);
        b.sort_by_key(key);
        let here = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x - y).norm())
            .fold(0.0, f64::max);
        worst = worst.max(here);
    }
    assert!(worst < 1e-9, "multipliers differ by {worst:e}");
    eprintln!("P6 multipliers: default vs rtol 1e-13 differ by at most {worst:e}");
}

#[test]
fn p1_has_the_stick_multiplier_zero_while_it_sticks() {
    let f9 = paper_fig9();
    let lost = f9
        .bifurcations
        .iter()
        .filter(|b| f9.on_family(b, "P1") && b.kind == BifurcationType::Boundary)
        .map(|b| b.omega)
        .fold(0.0, f64::max);
    assert!(lost > 1.8 && lost < 1.9, "stick phase lost at {lost}");
    for q in f9
        .branches
        .iter()
        .filter(|b| b.family == "P1")
        .flat_map(|b| b.points.iter())
    {
        let m = q.multipliers.as_ref().unwrap();
        let smallest = m
            .iter()
            .map(|z| z[0].hypot(z[1]))
            .fold(f64::INFINITY, f64::min);
        let trivial = m
            .iter()
            .map(|z| (z[0] - 1.0).hypot(z[1]))
            .fold(f64::INFINITY, f64::min);
        assert!(trivial < 1e-8, "no trivial multiplier at omega {}", q.omega);
        if q.omega < lost - 1e-6 {
            assert!(
                smallest < 1e-10,
                "omega {}: smallest multiplier {smallest}",
                q.omega
            );
        }
    }
    let ns = f9
        .bifurcations
        .iter()
        .find(|b| f9.on_family(b, "P1") && b.kind == BifurcationType::NeimarkSacker)
        .unwrap();
    assert!(ns.details.0[0].1.abs() > 0.0);
}

#[test]
fn figure7_p1_is_stable_and_the_equilibrium_unstable() {
    let f = figure7(
        &Params::leine2002(),
        &PeriodicSettings::default(),
        &Watch::default(),
    )
    .unwrap();
    let p1 = f.branches.iter().find(|b| b.label == "p1").unwrap();
    assert!(p1.points.iter().all(|p| p.stable));
    let eq = f
        .branches
        .iter()
        .find(|b| b.label == "equilibrium")
        .unwrap();
    assert!(eq.points.iter().all(|p| !p.stable));
    // min w decreases (backward slip grows) with ω beyond the stick-only range.
    let w: Vec<f64> = p1
        .points
        .iter()
        .filter(|p| p.omega > 2.0)
        .map(|p| p.w_min)
        .collect();
    assert!(w.windows(2).all(|x| x[1] <= x[0] + 1e-9));
}

/// P2 is born at the Neimark–Sacker point of P1: its first orbit has a vanishing whirl
/// radius, P1's period and ω, and it is periodic in polar coordinates (trivial multiplier 1).
#[test]
fn p2_starts_at_the_neimark_sacker_point_of_p1() {
    let f9 = paper_fig9();
    let ns = f9
        .bifurcations
        .iter()
        .find(|b| f9.on_family(b, "P1") && b.kind == BifurcationType::NeimarkSacker)
        .unwrap();
    let p2 = f9.branches.iter().find(|b| b.family == "P2").unwrap();
    let first = &p2.points[0];
    assert!(
        (first.omega - ns.omega).abs() < 1e-6,
        "P2 starts at {} vs NS at {}",
        first.omega,
        ns.omega
    );
    assert!(first.r_max.unwrap() < 0.01);
    let p1 = f9
        .branches
        .iter()
        .filter(|b| b.family == "P1")
        .flat_map(|b| b.points.iter());
    let near = p1
        .min_by(|a, b| {
            (a.omega - ns.omega)
                .abs()
                .total_cmp(&(b.omega - ns.omega).abs())
        })
        .unwrap();
    // P1's period changes by ~1e-2 per rad/s here; the nearest P1 point is within 0.1 rad/s.
    assert!(
        (first.period.unwrap() - near.period.unwrap()).abs() < 2e-3,
        "{} vs {}",
        first.period.unwrap(),
        near.period.unwrap()
    );
    for q in &p2.points {
        let m = q.multipliers.as_ref().unwrap();
        assert!(
            m.iter().any(|z| (z[0] - 1.0).hypot(z[1]) < 1e-7),
            "no trivial multiplier at {}",
            q.omega
        );
    }
    // The chain is named by event structure as in the paper: P2 (no contact), P3 (contact
    // and stick), P4 (contact, no stick), in that order from the Neimark–Sacker point.
    let order: Vec<&str> = f9
        .branches
        .iter()
        .map(|b| b.family.as_str())
        .filter(|f| ["P2", "P3", "P4"].contains(f))
        .collect();
    let dedup: Vec<&str> = order.iter().copied().fold(Vec::new(), |mut v, c| {
        if v.last() != Some(&c) {
            v.push(c);
        }
        v
    });
    assert_eq!(&dedup[..3], &["P2", "P3", "P4"], "{order:?}");
    // Along P2 the event structure changes: a stick phase appears, then contact with the wall.
    let grazing = f9
        .bifurcations
        .iter()
        .find(|b| {
            f9.on_family(b, "P2")
                && b.events_after
                    .as_ref()
                    .is_some_and(|e| e.contains(&"contact_start".to_string()))
        })
        .unwrap();
    assert!(
        (grazing.y - 1.0).abs() < 1e-6,
        "P2 reaches the wall at max r = {}",
        grazing.y
    );
    // There it becomes P3 at a discontinuous flip, as the paper says: on the jump path a
    // real multiplier leaves the unit circle through −1.
    assert_eq!(grazing.kind, BifurcationType::DiscontinuousFlip);
    let crossing = &grazing.jump_path.as_ref().unwrap().crossings[0];
    assert!((crossing.value[0] + 1.0).abs() < 1e-8 && crossing.change == 1);
}

#[test]
fn period_doubled_branches_start_at_the_flips_with_twice_the_period() {
    // The doubled orbit is born at a flip point of its base: there its period is twice the
    // base's, and its monodromy matrix is the square of the base's, so the base's
    // multiplier −1 shows as a second multiplier +1 beside the trivial one. Away from the
    // flip the orbit does not close after half its period (else it would be the base run
    // twice).
    let f9 = paper_fig9();
    let flip = f9
        .bifurcations
        .iter()
        .find(|b| {
            b.kind == BifurcationType::Flip && ["P2", "P3", "P4"].iter().any(|f| f9.on_family(b, f))
        })
        .expect("a flip on the P2-P4 chain");
    let base = f9
        .branches
        .iter()
        .filter(|b| ["P3", "P4"].contains(&b.family.as_str()))
        .flat_map(|b| b.points.iter())
        .min_by(|a, b| {
            (a.omega - flip.omega)
                .abs()
                .total_cmp(&(b.omega - flip.omega).abs())
        })
        .unwrap();
    let doubled = f9
        .branches
        .iter()
        .find(|b| b.family == "P4x2")
        .expect("the doubled branch P4x2");
    let start = &doubled.points[0];
    assert!(
        (start.omega - flip.omega).abs() < 1e-4,
        "{} vs {}",
        start.omega,
        flip.omega
    );
    let (t2, t1) = (start.period.unwrap(), base.period.unwrap());
    assert!((t2 - 2.0 * t1).abs() < 1e-3 * t1, "T = {t2} vs 2 × {t1}");
    let near_one = start
        .multipliers
        .as_ref()
        .unwrap()
        .iter()
        .filter(|z| (z[0] - 1.0).hypot(z[1]) < 1e-2)
        .count();
    assert_eq!(near_one, 2, "{:?}", start.multipliers);
    let far = &doubled.points[doubled.points.len() - 1];
    let r_far = far.r_max.unwrap();
    assert!((far.omega - flip.omega).abs() > 1e-2 && r_far > 1.0);
}

/// With a flat friction curve (δ = 0) the torsional pair of E1 sits on the imaginary axis
/// for every ω; the lateral crossing c must still be found, where the Whirl Model has it
/// (at r = 0 the lateral block does not see the torsion).
#[test]
fn c_is_found_when_the_torsional_pair_is_neutral() {
    let p = Params::leine2002().with("delta", 0.0).unwrap();
    let f8 = figure8(&p, &EquilibriumSettings::default(), &Watch::default()).unwrap();
    let f6 = figure6(&p, &EquilibriumSettings::default(), &Watch::default()).unwrap();
    let (c8, c6) = (bif(&f8, "c").omega, bif(&f6, "c").omega);
    assert!((c8 - c6).abs() < 1e-9, "{c8} vs {c6}");
}

/// The shipped variant `sessions/stable-e3.yaml` (c = 3, so μ_b ω m_f / c < 1 at f): as the
/// paper says (Section 7.4), e3 starts at f with a positive slope as a stable branch, turns
/// around at a fold and continues unstable towards d; f is then a boundary point where no
/// eigenvalue crosses.
#[test]
fn stable_e3_variant_turns_at_a_smooth_fold() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("sessions/stable-e3.yaml");
    let session = stickwhirl::session::load(&path).unwrap();
    let f = figure6(
        &session.params,
        &EquilibriumSettings::default(),
        &Watch::default(),
    )
    .unwrap();
    assert_eq!(bif(&f, "f").kind, BifurcationType::Boundary);
    let fold = f
        .bifurcations
        .iter()
        .find(|b| b.kind == BifurcationType::Fold && b.branch == "e3")
        .unwrap();
    assert!(fold.omega > bif(&f, "f").omega);
    assert_eq!(stability(&f, "e3a").0, stability(&f, "e3a").1);
    assert_eq!(stability(&f, "e3b").0, 0);
}

#[test]
fn a_figure_survives_a_yaml_round_trip() {
    // Sessions store computed figures; reading one back must give the same figure, so the
    // YAML written from the read-back figure is the YAML written from the original.
    let f = figure8(
        &Params::leine2002(),
        &EquilibriumSettings::default(),
        &Watch::default(),
    )
    .unwrap();
    let text = yaml_serde::to_string(&f).unwrap();
    let back: Figure = yaml_serde::from_str(&text).unwrap();
    assert_eq!(yaml_serde::to_string(&back).unwrap(), text);
    assert_eq!(back.branches.len(), f.branches.len());
    assert!(back.bifurcations.iter().any(|b| b.jump_path.is_some()));
}

#[test]
fn a_cancelled_figure_stops_with_cancelled_and_a_watched_one_counts_its_points() {
    use std::sync::{Arc, Mutex};
    use stickwhirl::continuation::Control;
    use stickwhirl::diagram::{DiagramError, compute_figure};
    let p = Params::leine2002();
    let watched = Control::new();
    let streamed = Arc::new(Mutex::new(Vec::new()));
    let sink = streamed.clone();
    let watch = Watch::streaming(&watched, move |b| sink.lock().unwrap().extend_from_slice(b));
    let f = compute_figure(6, &p, 6.0, &watch).unwrap();
    let shown: usize = f.branches.iter().map(|b| b.points.len()).sum();
    // Every drawn point was a continuation point (plus the located ones), so the count is
    // at least the number of points the figure shows, less one shared point per junction.
    assert!(
        watched.points() + f.branches.len() >= shown,
        "{} vs {shown}",
        watched.points()
    );
    // Fig. 6 names no segments after its branches are finished: what was streamed is
    // what the figure holds.
    let streamed = streamed.lock().unwrap();
    let labels = |bs: &[stickwhirl::diagram::BranchData]| {
        bs.iter()
            .map(|b| (b.label.clone(), b.points.len()))
            .collect::<Vec<_>>()
    };
    assert_eq!(labels(&streamed), labels(&f.branches));
    // Cancelled before it starts, and cancelled while it runs (when its first branches
    // are in: Fig. 8's, then the periodic chains): Fig. 9 stops, with no partial figure.
    let cancelled = Control::new();
    cancelled.cancel();
    assert!(matches!(
        compute_figure(9, &p, 6.0, &Watch::new(&cancelled)),
        Err(DiagramError::Cancelled)
    ));
    let running = Control::new();
    let (stopper, batches) = (running.clone(), Arc::new(Mutex::new(0)));
    let seen = batches.clone();
    let watch = Watch::streaming(&running, move |_| {
        *seen.lock().unwrap() += 1;
        stopper.cancel();
    });
    assert!(matches!(
        compute_figure(9, &p, 6.0, &watch),
        Err(DiagramError::Cancelled)
    ));
    // Once cancelled, each branch run records only its corrected start: Fig. 9 stops with
    // Fig. 8's points and one per periodic run started after it (P1 both ways, P2, P6: the
    // doubled and seeded branches need detections and jumps, which cancelled runs lack).
    let fig8 = Control::new();
    compute_figure(8, &p, 6.0, &Watch::new(&fig8)).unwrap();
    let points = running.points();
    assert!(
        points <= fig8.points() + 4,
        "stopped after Fig. 8's {} points: {points}",
        fig8.points()
    );
    assert!(*batches.lock().unwrap() >= 1);
}

/// The P1 and P2–P4 chains do not depend on the step length: started with ds = 0.04 and
/// 0.07 instead of 0.05, they find the same bifurcations in the same order, all located,
/// at the same ω to 1e-8 (bisection stops at 1e-9 in arclength; the two points located
/// by extrapolation carry estimates below 1e-8). A long step that jumps over several
/// changes of event structure at once (the wall, a new structure and the loss of the
/// stick phase within 0.03 in ω) is what this guards: it is taken again, shorter.
/// At ds = 0.07 P1's continuation lands within 5e-9 of P1a.1, where the backward slip is
/// too shallow for any step to resolve its end; the integrator once went on slipping
/// backward there and P1 got two extra boundary points.
#[test]
fn p1_and_p2_chains_do_not_depend_on_the_step_length() {
    use stickwhirl::diagram::fig9::engine_figure;
    let p = Params::leine2002();
    // The located points of P1 and of the chain from its Neimark–Sacker point (P2–P4 and
    // their doubled branches), as the engine finds them.
    let on_chain = |f: &stickwhirl::diagram::Figure, b: &Bifurcation| {
        ["P1", "P2", "P3", "P4", "P4x2"]
            .iter()
            .any(|family| f.on_family(b, family))
    };
    let chains = |ds: f64| {
        let mut s = PeriodicSettings::default();
        s.continuation.ds = ds;
        let f = engine_figure(&p, &s, &Watch::default()).unwrap();
        let located: Vec<Bifurcation> = f
            .bifurcations
            .iter()
            .filter(|b| on_chain(&f, b))
            .cloned()
            .collect();
        assert!(
            located.len() > 10,
            "ds = {ds}: {} located points",
            located.len()
        );
        located
    };
    let reference = chains(PeriodicSettings::default().continuation.ds);
    for ds in [0.04, 0.07] {
        let other = chains(ds);
        let kinds = |b: &[Bifurcation]| b.iter().map(|x| x.kind).collect::<Vec<_>>();
        assert_eq!(kinds(&other), kinds(&reference), "ds = {ds}");
        for (a, b) in reference.iter().zip(&other) {
            assert!(b.converged, "ds = {ds}: {} not located", b.label);
            assert!(
                (a.omega - b.omega).abs() < 1e-8,
                "ds = {ds}: {} at {} vs {}",
                a.label,
                b.omega,
                a.omega
            );
        }
    }
}

/// At the `stable-e3` parameters the chain from P1's Neimark–Sacker point and P6 from E2's
/// Hopf point stop at the same corner, where P2's stick phase appears, from opposite sides
/// in ω and on different sections: brought onto one section they are one orbit (to
/// `JUNCTION`), so Fig. 9 records one junction joining P2 to P6. No multiplier crosses on
/// its jump path (both sides are stable): a boundary point. Its location is as good as the
/// two tangent lines meet, which it reports (`corner_miss`, 5e-8 when measured, so it is
/// not marked located to 1e-8).
#[test]
fn at_stable_e3_p2_and_p6_are_one_branch_joined_where_the_stick_phase_appears() {
    use stickwhirl::diagram::junction::JUNCTION;
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let p = stickwhirl::session::load(&root.join("sessions/stable-e3.yaml"))
        .unwrap()
        .params;
    let f9 = figure9(&p, &PeriodicSettings::default(), &Watch::default()).unwrap();
    let detail =
        |b: &Bifurcation, key: &str| b.details.0.iter().find(|(k, _)| k == key).map(|(_, v)| *v);
    let joins: Vec<&Bifurcation> = f9
        .bifurcations
        .iter()
        .filter(|b| detail(b, "junction").is_some())
        .collect();
    assert_eq!(
        joins.len(),
        1,
        "{:?}",
        joins.iter().map(|b| &b.label).collect::<Vec<_>>()
    );
    let j = joins[0];
    let families: Vec<&str> = f9.segments_of(j).map(|s| s.family.as_str()).collect();
    assert_eq!(families, ["P2", "P6"], "{}", j.branch);
    assert!((j.omega - 1.9508693).abs() < 1e-6, "at {}", j.omega);
    assert!(detail(j, "junction_gap").unwrap() < JUNCTION);
    let miss = detail(j, "corner_miss").unwrap();
    assert_eq!(j.converged, miss <= 1e-8, "miss {miss:e}");
    assert_eq!(j.kind, BifurcationType::Boundary);
    let inside = |m: &Option<Vec<[f64; 2]>>| {
        let m = m.as_ref().unwrap();
        // All but the trivial multiplier inside the unit circle.
        m.iter().filter(|z| z[0].hypot(z[1]) > 1.0 - 1e-6).count() == 1
    };
    assert!(
        inside(&j.before) && inside(&j.after),
        "{:?} / {:?}",
        j.before,
        j.after
    );
    stable_e3_numbers_are_those_docs_show(&f9, j);
    the_hopf_point_of_e3_gives_birth_to_p7_which_ends_at_d(&f9);
}

/// At `stable-e3` E3 has a Hopf point (H2), and the engine's Hopf rule starts a periodic
/// branch there, P7 (the recipe before the engine started one at E2's only). It is
/// unstable, turns at a discontinuous fold and ends where its orbit shrinks onto d, the
/// junction of E3 and E4, whose jump path has a complex pair crossing: its end, the orbit
/// size extrapolated to zero, lies 1.5e-11 from d (measured; with central differences the
/// corrector failed 9.0e-6 before it).
fn the_hopf_point_of_e3_gives_birth_to_p7_which_ends_at_d(f9: &Figure) {
    let (h2, d) = (bif(f9, "H2"), bif(f9, "d"));
    let p7: Vec<&stickwhirl::diagram::BranchData> = f9.family("P7").collect();
    assert_eq!(p7.len(), 1, "one P7 segment");
    let (first, last) = (&p7[0].points[0], p7[0].points.last().unwrap());
    // Started at amplitude 1e-3 on the critical eigenvector: the cycle's ω lies O(ε²) from
    // the Hopf point's (1.5e-6 measured).
    assert!(
        (first.omega - h2.omega).abs() < 1e-5,
        "P7 starts at {} , H2 at {}",
        first.omega,
        h2.omega
    );
    assert!(p7[0].points.iter().all(|q| !q.stable), "P7 is unstable");
    assert!(
        (last.omega - d.omega).abs() < 1e-4 && (last.r_max.unwrap() - d.y).abs() < 1e-3,
        "P7 ends at omega {} r {:?}, d at {} r {}",
        last.omega,
        last.r_max,
        d.omega,
        d.y
    );
    // With the exact ω column P7 reaches its end: the orbit size extrapolated to zero
    // lies at d within the extrapolation's own estimate.
    let end = f9
        .bifurcations
        .iter()
        .find(|b| {
            f9.on_family(b, "P7")
                && b.details
                    .0
                    .iter()
                    .any(|(k, _)| k == "collapsed_onto_equilibrium")
        })
        .expect("P7's end");
    let error = end
        .details
        .0
        .iter()
        .find(|(k, _)| k == "extrapolation_error")
        .unwrap()
        .1;
    assert!(
        end.converged && (end.omega - d.omega).abs() < 2.0 * error,
        "P7 ends at {} ± {error:e}, d at {}",
        end.omega,
        d.omega
    );
}

/// docs/results.md's paragraph on `stable-e3` shows the junction, the points the two
/// pieces come from and the orbit where they meet as this Fig. 9 gives them (issue 11).
fn stable_e3_numbers_are_those_docs_show(f9: &Figure, j: &Bifurcation) {
    let doc =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/results.md")).unwrap();
    let text = doc[doc.find("At `stable-e3` (").unwrap()..]
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    let shows = |what: &str, s: String| {
        assert!(
            text.contains(&s),
            "docs/results.md, stable-e3: {what} is {s}, not shown"
        );
    };
    let detail = |b: &Bifurcation, key: &str| {
        b.details
            .0
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| *v)
            .unwrap()
    };
    shows("the junction", format!("at ω = {:.10}**", j.omega));
    shows(
        "its corner miss",
        format!("miss each other by {:.1e}", detail(j, "corner_miss")),
    );
    shows(
        "its gap",
        format!("(gap {:.1e})", detail(j, "junction_gap")),
    );
    let ns = f9
        .bifurcations
        .iter()
        .find(|b| f9.on_family(b, "P1") && b.kind == BifurcationType::NeimarkSacker)
        .unwrap();
    shows(
        "P1's Neimark-Sacker point",
        format!("(P1a.3, ω = {:.10})", ns.omega),
    );
    shows(
        "E2's Hopf point",
        format!("(H1, {:.10})", bif(f9, "H1").omega),
    );
    // The two pieces stop with a corrector failure where they meet, on one orbit.
    let mut stops = 0;
    for seg in f9
        .branches
        .iter()
        .filter(|b| b.family == "P2" || b.family == "P6")
    {
        if let stickwhirl::continuation::StopReason::CorrectorFailed { lambda, .. } = seg.stop {
            let last = seg.points.last().unwrap();
            shows("where a piece stops", format!("{lambda:.8}"));
            shows(
                "its period",
                format!("period {:.7} s", last.period.unwrap()),
            );
            shows("its max r", format!("{:.7}", last.r_max.unwrap()));
            stops += 1;
        }
    }
    assert_eq!(stops, 2, "P2 and P6 each stop with a corrector failure");
}

/// The switching rule at a discontinuous point of an equilibrium branch: each complex pair
/// that crosses the imaginary axis on the point's jump path (1 − q)J₋ + qJ₊ gives birth to
/// one periodic branch there. At the paper's values one pair crosses at f and one at d (each
/// beside a real eigenvalue: the combined saddle-node), and exactly one periodic branch of
/// Fig. 9 shrinks onto the equilibrium at each: P5 at f, P4 (its unstable part, followed
/// down from the oscillatory whirl) at d — to within the extrapolation's own error estimate.
#[test]
fn one_periodic_branch_is_born_at_f_and_at_d_for_each_pair_crossing_there() {
    let f9 = paper_fig9();
    let detail =
        |b: &Bifurcation, key: &str| b.details.0.iter().find(|(k, _)| k == key).map(|(_, v)| *v);
    for label in ["f", "d"] {
        let point = bif(f9, label);
        let path = point.jump_path.as_ref().expect("a jump path");
        let pairs = path
            .crossings
            .iter()
            .filter(|c| c.change.abs() == 2)
            .count();
        let born: Vec<&Bifurcation> = f9
            .bifurcations
            .iter()
            .filter(|b| detail(b, "collapsed_onto_equilibrium").is_some())
            .filter(|b| {
                let error = detail(b, "extrapolation_error").unwrap_or(0.0);
                (b.omega - point.omega).abs() <= error + 1e-9
            })
            .collect();
        assert_eq!(
            born.len(),
            pairs,
            "{label}: {pairs} pair(s) cross, branches ending there: {:?}",
            born.iter().map(|b| &b.label).collect::<Vec<_>>()
        );
        let families: Vec<_> = born
            .iter()
            .flat_map(|b| f9.segments_of(b))
            .map(|s| s.family.clone())
            .collect();
        let expected = if label == "f" { "P5" } else { "P4" };
        assert!(
            families.iter().all(|f| f == expected),
            "{label}: {families:?}"
        );
    }
}

/// Fig. 9 with the ω column by central differences (the former default) has the same
/// points as with the exact column (the default since issue 13), each of the same type on
/// the same branch and at the same ω to 1e-8: both correct to the continuation's Newton
/// tolerance and locate to 1e-9 in arclength (the issue's bound).
///
/// Named, and kept out of the comparison: the doubled branches P5x2 within 2e-5 in ω of
/// the corner where P6 becomes P5 at the wall (P6c.1). There P5x2a's return to two
/// contacts per doubled period (P5x2a.4) lies 1.3e-6 apart between the two columns and
/// moves with the difference step (docs/numerics.md, "Shooting: the ω column"), and P5x2b's
/// short run inside the wall layer finds four changes of contact structure with central
/// differences and three with the exact column. And P4f within 2e-5 of d: with central
/// differences its run meets, 2.6e-6–2.7e-6 above d, orbits whose rolling phase splits in
/// two and more (five changes of rolling structure, then a corrector failure short of d),
/// which the exact column's run steps over to end at d; which run is right there is not
/// known (docs/numerics.md, "The locator's trials").
#[test]
fn figure9_points_are_the_same_with_exact_and_difference_columns() {
    use stickwhirl::dynamics::OmegaColumn;
    assert_eq!(
        PeriodicSettings::default().integration.omega_column,
        OmegaColumn::Sensitivity,
        "paper_fig9 is the exact column's"
    );
    let exact = paper_fig9();
    let mut s = PeriodicSettings::default();
    s.integration.omega_column = OmegaColumn::CentralDifferences;
    let fd = figure9(&Params::leine2002(), &s, &Watch::default()).unwrap();
    let corner = bif(exact, "P6c.1").omega;
    assert!((bif(&fd, "P6c.1").omega - corner).abs() < 1e-8);
    let d = bif(exact, "d").omega;
    let named = |f: &Figure, b: &Bifurcation| {
        (f.on_family(b, "P5x2") && (b.omega - corner).abs() < 2e-5)
            || (f.on_family(b, "P4f") && (b.omega - d).abs() < 2e-5)
    };
    let points = |f: &Figure| {
        f.bifurcations
            .iter()
            .filter(|b| !named(f, b))
            .map(|b| (b.label.clone(), b.kind, b.branch.clone(), b.omega))
            .collect::<Vec<_>>()
    };
    let (a, b) = (points(exact), points(&fd));
    assert!(a.len() > 40, "{} points", a.len());
    assert_eq!(a.len(), b.len(), "exact {a:?}\nfd {b:?}");
    let mut worst = 0.0f64;
    for (x, y) in a.iter().zip(&b) {
        assert_eq!((&x.0, x.1, &x.2), (&y.0, y.1, &y.2));
        assert!((x.3 - y.3).abs() < 1e-8, "{x:?} vs {y:?}");
        worst = worst.max((x.3 - y.3).abs());
    }
    eprintln!("{} points agree to {worst:e} in omega", a.len());
}
