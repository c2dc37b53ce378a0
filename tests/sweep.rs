//! The sweep against what cannot be wrong in the same way: the classes of solutions the
//! continuation found (Fig. 9's P1, Fig. 8's E2 and E4, with their own states, spectra and
//! event signatures), the closed-form bit torque of a slipping equilibrium, and the
//! bifurcation points of the diagram, which the sweep's jumps must meet within a step.

use std::path::Path;
use std::sync::OnceLock;
use std::sync::atomic::AtomicBool;
use stickwhirl::diagram::Watch;
use stickwhirl::diagram::{BifurcationType, Figure, PointData, compute_figure};
use stickwhirl::dynamics::{Filippov, Options};
use stickwhirl::model::{FullStationary, Params};
use stickwhirl::sweep::run::{State, measure};
use stickwhirl::sweep::{
    Direction, MotionClass, Recurrence, Sweep, SweepSettings, Thresholds, classify, sweep,
};

fn fig9() -> &'static Figure {
    static FIG: OnceLock<Figure> = OnceLock::new();
    FIG.get_or_init(|| {
        compute_figure(9, &Params::leine2002(), 3.0, &Watch::default()).expect("Fig. 9")
    })
}

/// The point of branch `label` nearest to ω = `omega`.
fn point(label: &str, omega: f64) -> &'static PointData {
    fig9()
        .branches
        .iter()
        .filter(|b| b.label == label)
        .flat_map(|b| &b.points)
        .min_by(|a, b| (a.omega - omega).abs().total_cmp(&(b.omega - omega).abs()))
        .unwrap_or_else(|| panic!("branch {label} in Fig. 9"))
}

/// The state of a diagram point in stationary coordinates (polar states at α = 0).
fn stationary(p: &PointData) -> State {
    let v = |name: &str| {
        p.state
            .0
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| *v)
            .unwrap_or_else(|| panic!("component {name} of {:?}", p.state))
    };
    if p.state.0.iter().any(|(n, _)| n == "x") {
        State::from([v("x"), v("y"), v("xdot"), v("ydot"), v("phi"), v("phidot")])
    } else {
        let r = v("r");
        State::from([r, 0.0, v("rdot"), r * v("Omega"), v("phi"), v("phidot")])
    }
}

fn window(p: &PointData, dwell: f64) -> stickwhirl::sweep::Measures {
    let params = Params::leine2002();
    let sys = Filippov::exact(FullStationary {
        params,
        omega: p.omega,
    });
    let opts = Options {
        variational: false,
        ..Options::default()
    };
    let never = AtomicBool::new(false);
    measure(&sys, stationary(p), 0.0, dwell, &opts, &never)
        .expect("integrates")
        .0
}

fn th() -> Thresholds {
    Thresholds::for_clearance(Params::leine2002().clearance())
}

#[test]
fn a_stick_slip_cycle_of_p1_is_stick_slip_with_period_one() {
    let p = point("P1a", 1.5);
    assert!(p.stable);
    let period = p.period.expect("a periodic point");
    let m = window(p, 12.0 * period);
    assert_eq!(classify(&m, &th()), MotionClass::StickSlip, "{m:?}");
    // Started on the cycle, it repeats on the section from the first return.
    assert_eq!(m.recurrence, Recurrence::Periodic(1), "{m:?}");
    // It sticks if and only if the continuation's event signature has a stick phase.
    let sticks = p.events.iter().any(|e| e == "stick_start");
    assert_eq!(m.stick_fraction > 0.0, sticks, "{m:?} vs {:?}", p.events);
    // r = 0 is invariant and nothing seeds it here.
    assert_eq!(m.r_max, 0.0);
    // w_min is the diagram's min ϕ̇. The window takes it at three nodes per step, so it
    // can only lie above the true minimum (beyond the shooting's and the integrator's
    // 1e-8), by at most ½ |ẅ| (h/2)² ≈ ½ · 2 · 0.015² ≈ 2e-4 (steps of about 0.03 s near
    // the minimum, |ẅ| ≲ k_φ/J · |w − ω| ≈ 2).
    let above = m.w_min - p.w_min;
    assert!((-1e-8..2e-4).contains(&above), "{} vs {}", m.w_min, p.w_min);
}

#[test]
fn a_rolling_equilibrium_of_e4_is_steady_backward_rolling_whirl() {
    let p = point("E4", 1.5);
    assert!(p.stable);
    let m = window(p, 100.0);
    assert_eq!(
        classify(&m, &th()),
        MotionClass::BackwardRollingWhirl,
        "{m:?}"
    );
    assert_eq!(m.recurrence, Recurrence::Steady);
    assert_eq!(m.rolling_fraction, 1.0);
    assert!(m.whirl_mean < 0.0, "backward");
    // On the equilibrium r stays the continuation's r (to its Newton tolerance and the
    // integrator's), and the rotor turns at ω: the bit slips with T_f = −T0 / (1 + δ ω).
    let r = p.r.expect("an equilibrium");
    assert!((m.r_mean - r).abs() < 1e-6 * r, "{} vs {r}", m.r_mean);
    let v = Params::leine2002().values();
    let t_f = -v.t0 / (1.0 + v.delta * p.omega);
    assert!(
        (m.torque_mean - t_f).abs() < 1e-8,
        "{} vs {t_f}",
        m.torque_mean
    );
}

#[test]
fn a_free_whirl_equilibrium_of_e2_is_forward_whirl() {
    let p = point("E2b", 2.6);
    assert!(p.stable);
    let m = window(p, 100.0);
    assert_eq!(classify(&m, &th()), MotionClass::ForwardWhirl, "{m:?}");
    assert_eq!(m.recurrence, Recurrence::Steady);
    assert_eq!(m.contact_fraction, 0.0);
    assert!(m.whirl_mean > 0.0, "forward");
}

fn short(from: f64, to: f64, step: f64, d: Direction, initial: State) -> Sweep {
    let s = SweepSettings {
        from,
        to,
        step,
        direction: d,
        initial: Some(initial.into()),
        ..SweepSettings::default()
    };
    let never = AtomicBool::new(false);
    let mut out = sweep(&Params::leine2002(), &s, &never, &|_| {}).expect("the sweep runs");
    out.match_to(&[fig9()], Params::leine2002().clearance());
    out
}

#[test]
fn the_up_jump_leaves_p1_within_a_step_of_its_neimark_sacker_point() {
    let ns = fig9()
        .bifurcations
        .iter()
        .find(|b| fig9().on_family(b, "P1") && b.kind == BifurcationType::NeimarkSacker)
        .expect("P1 has a Neimark-Sacker point");
    let step = 0.05;
    // The grid (from its lower end up) puts the point half a step from its neighbours.
    let from = ns.omega - 4.5 * step;
    let start = point("P1a", from);
    let s = short(
        from,
        ns.omega + 2.5 * step,
        step,
        Direction::Up,
        stationary(start),
    );
    let jump = s
        .jumps
        .iter()
        .find(|j| j.from_class == MotionClass::StickSlip)
        .unwrap_or_else(|| panic!("no jump out of stick-slip: {:#?}", s.steps));
    assert!(
        (jump.omega - ns.omega).abs() <= step,
        "jump at {} vs Neimark-Sacker at {}",
        jump.omega,
        ns.omega
    );
    let matched = jump.bifurcation.as_ref().expect("matched");
    assert_eq!(
        (matched.label.as_str(), matched.omega),
        (ns.label.as_str(), ns.omega)
    );
    // Before the jump every step is stick-slip, after it the rotor whirls.
    for p in &s.steps {
        let whirling = p.measures.r_max >= th().r_whirl;
        assert_eq!(p.omega >= jump.omega, whirling, "step {p:?}");
    }
}

#[test]
fn the_down_jump_leaves_e4_within_a_step_of_the_point_d() {
    let d = fig9()
        .bifurcations
        .iter()
        .find(|b| b.branch.split('→').any(|n| n.trim() == "E4"))
        .expect("E4 ends at a bifurcation");
    let step = 0.05;
    let start = point("E4", d.omega + 0.2);
    // The grid (from its lower end up) puts d half a step from its neighbours.
    let s = short(
        d.omega - 1.5 * step,
        start.omega,
        step,
        Direction::Down,
        stationary(start),
    );
    let jumps: Vec<_> = s.jumps.iter().collect();
    assert_eq!(jumps.len(), 1, "{jumps:#?}");
    let jump = jumps[0];
    assert_eq!(
        (jump.from_class, jump.to_class),
        (MotionClass::BackwardRollingWhirl, MotionClass::StickSlip)
    );
    assert!(
        jump.omega < d.omega && d.omega < jump.omega_before,
        "E4 is followed down to d and left after it: jump {jump:?}, d at {}",
        d.omega
    );
    assert!((jump.omega - d.omega).abs() <= step);
    assert_eq!(jump.bifurcation.as_ref().expect("matched").label, d.label);
}

#[test]
fn a_sweep_round_trips_through_yaml() {
    let start = point("E4", 1.0);
    let s = short(0.9, 1.0, 0.05, Direction::Both, stationary(start));
    assert_eq!(s.steps.len(), 6);
    let text = yaml_serde::to_string(&s).unwrap();
    assert!(text.contains("steps:") && text.contains("jumps:"));
    let back: Sweep = yaml_serde::from_str(&text).unwrap();
    assert_eq!(back, s);
}

#[test]
fn bad_settings_are_refused_with_the_setting_named_and_cancel_stops() {
    let never = AtomicBool::new(false);
    let p = Params::leine2002();
    for (s, name) in [
        (
            SweepSettings {
                step: 0.0,
                ..SweepSettings::default()
            },
            "step = 0",
        ),
        (
            SweepSettings {
                dwell: f64::NAN,
                ..SweepSettings::default()
            },
            "dwell = NaN",
        ),
        (
            SweepSettings {
                from: -1.0,
                ..SweepSettings::default()
            },
            "from = -1",
        ),
        (
            SweepSettings {
                initial: Some([f64::INFINITY, 0.0, 0.0, 0.0, 0.0, 0.0]),
                ..SweepSettings::default()
            },
            "initial",
        ),
    ] {
        let e = sweep(&p, &s, &never, &|_| {})
            .expect_err("refused")
            .to_string();
        assert!(e.contains(name), "{e}");
    }
    let cancelled = AtomicBool::new(true);
    let e = sweep(&p, &SweepSettings::default(), &cancelled, &|_| {});
    assert!(matches!(e, Err(stickwhirl::sweep::SweepError::Cancelled)));
}

#[test]
fn both_directions_are_the_two_single_sweeps_run_side_by_side() {
    let start = point("E4", 1.0);
    let both = short(0.9, 1.0, 0.05, Direction::Both, stationary(start));
    let up = short(0.9, 1.0, 0.05, Direction::Up, stationary(start));
    let down = short(0.9, 1.0, 0.05, Direction::Down, stationary(start));
    let singles: Vec<_> = up.steps.iter().chain(&down.steps).collect();
    assert_eq!(both.steps.iter().collect::<Vec<_>>(), singles);
}

#[test]
fn a_failing_integration_stops_the_sweep_with_its_reason() {
    let mut s = SweepSettings {
        from: 1.0,
        to: 1.1,
        direction: Direction::Up,
        ..SweepSettings::default()
    };
    s.options.max_steps = 10;
    let never = AtomicBool::new(false);
    match sweep(&Params::leine2002(), &s, &never, &|_| {}) {
        Err(stickwhirl::sweep::SweepError::Integration { omega, error, .. }) => {
            assert_eq!(omega, 1.0);
            assert!(error.to_string().contains("more than 10 steps"), "{error}");
        }
        other => panic!("expected an integration error, got {other:?}"),
    }
}

/// The default sweep (up to ω = 3, both ways), matched to Fig. 9.
fn default_sweep() -> &'static Sweep {
    static SWEEP: OnceLock<Sweep> = OnceLock::new();
    SWEEP.get_or_init(|| {
        let s = SweepSettings {
            to: 3.0,
            ..SweepSettings::default()
        };
        let never = AtomicBool::new(false);
        let mut out = sweep(&Params::leine2002(), &s, &never, &|_| {}).expect("the sweep runs");
        out.match_to(&[fig9()], Params::leine2002().clearance());
        out
    })
}

/// The steps of a sweep matched to `f9` whose motion repeats in their window (periodic
/// on the section, or steady) and lies on no branch of it — what a complete diagram has
/// none of (issue 10). A window that neither repeats nor stays steady is a transient or
/// a torus and claims no branch: the first step down from rest at ω = 3 still spiralling
/// onto E4 after 150 s, a step creeping onto a weakly attracting orbit, or (with the
/// stable-e3 set) the slow growth of the torsional oscillation away from the unstable E1
/// at ω = 1.95–2.0, which rule 4 of `classify` names `growing_oscillation`.
///
/// Beside P1's Neimark–Sacker point its lateral multipliers have modulus → 1, so the
/// imperfection seeded at each step decays arbitrarily slowly: such a step is P1 by its
/// period, with a lateral transient left (max r above the tolerance). It is excused, by
/// name, only within one sweep step of the point and with P1's period to 1e-4.
fn steps_on_no_branch(out: &Sweep, f9: &Figure) -> Vec<String> {
    let ns = f9
        .bifurcations
        .iter()
        .find(|b| f9.on_family(b, "P1") && b.kind == BifurcationType::NeimarkSacker)
        .expect("P1's Neimark-Sacker point")
        .omega;
    let p1_period = f9
        .family("P1")
        .flat_map(|b| &b.points)
        .min_by(|a, b| (a.omega - ns).abs().total_cmp(&(b.omega - ns).abs()))
        .and_then(|p| p.period)
        .expect("P1's period at its Neimark-Sacker point");
    let beside_ns = |p: &stickwhirl::sweep::StepResult| {
        (p.omega - ns).abs() < out.settings.step
            && p.measures
                .period
                .is_some_and(|t| (t - p1_period).abs() < 1e-4 * p1_period)
    };
    let repeats = |p: &stickwhirl::sweep::StepResult| {
        matches!(
            p.measures.recurrence,
            Recurrence::Periodic(_) | Recurrence::Steady
        )
    };
    out.steps
        .iter()
        .filter(|p| repeats(p) && p.branch.is_none() && !beside_ns(p))
        .map(|p| {
            format!(
                "{:?} {:.3} {:?} (period {:?}, max r {:.4}, mean r {:.4}, {:?})",
                p.direction,
                p.omega,
                p.class,
                p.measures.period,
                p.measures.r_max,
                p.measures.r_mean,
                p.measures.recurrence
            )
        })
        .collect()
}

/// Every step of the default sweep whose motion repeats lies on a branch of Fig. 9
/// (issue 10): the diagram misses no motion that the sweep finds.
#[test]
fn every_periodic_step_of_the_default_sweep_lies_on_a_branch() {
    let out = default_sweep();
    // Settled, each step's motion neither grows nor dies out over its window.
    for p in &out.steps {
        if p.class != MotionClass::QuasiPeriodicOrChaotic {
            let g = p.measures.growth;
            assert!(
                (0.95..=1.05).contains(&g),
                "{:?} {}: growth {g}",
                p.direction,
                p.omega
            );
        }
    }
    let misses = steps_on_no_branch(out, fig9());
    let named = out.steps.iter().filter(|p| p.branch.is_some()).count();
    assert!(named > 100, "{named} steps on a branch");
    assert!(
        misses.is_empty(),
        "{named} steps on a branch; on none:\n{}",
        misses.join("\n")
    );
}

/// The same at other parameter sets, with no recipe of their own (issue 10): the shipped
/// `stable-e3` (c = 3, where e3 starts stable and P1's Neimark–Sacker point lies at
/// ω = 1.92) and the paper's values with T0 = 0.3, δ = 0.5. Each gets its Fig. 9 and a
/// default sweep up to ω = 3, matched to it.
#[test]
fn every_periodic_step_lies_on_a_branch_at_other_parameter_sets() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let stable_e3 = stickwhirl::session::load(&root.join("sessions/stable-e3.yaml"))
        .expect("the shipped stable-e3 session")
        .params;
    let t0_delta = Params::leine2002()
        .with("T0", 0.3)
        .and_then(|p| p.with("delta", 0.5))
        .expect("valid parameters");
    // docs/results.md shows each set's count in its table "Other parameter sets".
    let doc = std::fs::read_to_string(root.join("docs/results.md")).unwrap();
    for (name, row, p) in [
        ("stable-e3", "| `stable-e3` (c = 3) |", stable_e3),
        ("T0 = 0.3, delta = 0.5", "| T0 = 0.3, δ = 0.5 |", t0_delta),
    ] {
        let f9 = compute_figure(9, &p, 3.0, &Watch::default()).expect("Fig. 9");
        let s = SweepSettings {
            to: 3.0,
            ..SweepSettings::default()
        };
        let never = AtomicBool::new(false);
        let mut out = sweep(&p, &s, &never, &|_| {}).expect("the sweep runs");
        out.match_to(&[&f9], p.clearance());
        let misses = steps_on_no_branch(&out, &f9);
        let named = out.steps.iter().filter(|p| p.branch.is_some()).count();
        eprintln!("{name}: {named} of {} steps on a branch", out.steps.len());
        let growing: Vec<(Direction, f64, f64)> = out
            .steps
            .iter()
            .filter(|p| p.class == MotionClass::GrowingOscillation)
            .map(|p| (p.direction, p.omega, p.measures.growth))
            .collect();
        eprintln!("{name}: growing {growing:?}");
        if name == "stable-e3" {
            // Leaving the unstable E1 on the way down: neither an equilibrium nor settled.
            let at: Vec<(Direction, String)> = growing
                .iter()
                .map(|g| (g.0, format!("{:.2}", g.1)))
                .collect();
            let want = [(Direction::Down, "2.00"), (Direction::Down, "1.95")];
            assert_eq!(at, want.map(|(d, w)| (d, w.to_string())));
            let told = format!("growth {:.2} and {:.2}", growing[0].2, growing[1].2);
            assert!(
                doc.lines().any(|l| l.starts_with(row) && l.contains(&told)),
                "docs/results.md's row of {name} does not say {told:?}"
            );
        }
        let shown = format!("{row} {named} of {} |", out.steps.len());
        assert!(
            doc.lines().any(|l| l.starts_with(&shown)),
            "docs/results.md's row of {name} does not show {shown:?}"
        );
        assert!(
            misses.is_empty(),
            "{name}: {named} steps on a branch; on none:\n{}",
            misses.join("\n")
        );
    }
}

/// Every jump of the default sweep is matched, by the branch that its motion leaves, to a
/// located bifurcation of Fig. 9 within one sweep step (issue 10); the jumps that cannot
/// be are named with their reason, which is checked:
/// - **beside P1's Neimark–Sacker point**: the last stick-slip step is P1 by its period
///   with a lateral transient left (see the test above), so it lies on no branch;
/// - **after a slow passage**: the motion left is aperiodic in the window, a run of steps
///   on no branch (after P2's discontinuous flip the sweep up creeps onto the stable
///   oscillatory whirl and, past its fold, drifts through the fold's ghost); the run
///   must span a located fold that ends a stable segment.
#[test]
fn every_jump_of_the_default_sweep_is_matched_to_a_located_bifurcation() {
    let out = default_sweep();
    let f9 = fig9();
    let h = out.settings.step;
    let located = |label: &str| {
        f9.bifurcations
            .iter()
            .any(|b| b.label == label && b.converged)
    };
    let ns = f9
        .bifurcations
        .iter()
        .find(|b| f9.on_family(b, "P1") && b.kind == BifurcationType::NeimarkSacker)
        .expect("P1's Neimark-Sacker point");
    let p1_period = point("P1a", ns.omega).period.unwrap();
    let steps_of = |d: Direction| out.steps.iter().filter(move |s| s.direction == d);
    let stable_inside = |label: &str| {
        f9.branches.iter().any(|b| {
            let n = b.points.len();
            b.label == label && n > 2 && b.points[1..n - 1].iter().all(|q| q.stable)
        })
    };
    let mut unmatched = Vec::new();
    for j in &out.jumps {
        let left = steps_of(j.direction)
            .find(|s| s.omega == j.omega_before)
            .expect("the step before the jump");
        let text = format!(
            "{:?} {:.3} → {:.3} {:?} → {:?} from {:?}: {:?}",
            j.direction,
            j.omega_before,
            j.omega,
            j.from_class,
            j.to_class,
            left.branch.as_ref().map(|b| &b.label),
            j.bifurcation.as_ref().map(|b| (&b.label, b.omega))
        );
        eprintln!("{text}");
        if j.bifurcation
            .as_ref()
            .is_some_and(|b| located(&b.label) && b.distance <= h + 1e-12)
        {
            continue;
        }
        let beside_ns = left.class == MotionClass::StickSlip
            && (left.omega - ns.omega).abs() < h
            && left
                .measures
                .period
                .is_some_and(|t| (t - p1_period).abs() < 1e-4 * p1_period);
        // The run of steps on no branch that ends at the jump, and a located fold that
        // ends a stable segment within it.
        let run: Vec<f64> = steps_of(j.direction)
            .take_while(|s| s.omega != j.omega)
            .collect::<Vec<_>>()
            .into_iter()
            .rev()
            .take_while(|s| s.branch.is_none())
            .map(|s| s.omega)
            .collect();
        let (lo, hi) = run
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &w| {
                (a.min(w), b.max(w))
            });
        let slow_passage = left.measures.recurrence == Recurrence::Aperiodic
            && f9.bifurcations.iter().any(|b| {
                b.kind == BifurcationType::Fold
                    && b.converged
                    && lo <= b.omega
                    && b.omega <= hi
                    && f9.segments_of(b).any(|s| stable_inside(&s.label))
            });
        if !(beside_ns || slow_passage) {
            unmatched.push(text);
        }
    }
    assert!(
        unmatched.is_empty(),
        "unmatched jumps:\n{}",
        unmatched.join("\n")
    );
}
