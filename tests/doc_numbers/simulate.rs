//! docs/results.md, "What the exact dynamics says": the Stick-slip Model's cycles, as
//! `stickwhirl simulate --model stick-slip` gives them (a second or so of CPU in all).

use crate::support::{Section, fixed, run_str, sci, yaml};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

#[derive(Deserialize)]
struct Run {
    final_state: BTreeMap<String, f64>,
    events: Vec<Event>,
}

#[derive(Deserialize)]
struct Event {
    t: f64,
    kind: String,
    mode_after: String,
    state: BTreeMap<String, f64>,
}

/// One period of a settled cycle, between the second and third stick ends of a window.
struct Cycle {
    period: f64,
    /// min w over the period.
    w_min: f64,
    /// How long w stays below 0 (the backward slip, from a crossing to the stick start).
    slip: f64,
    /// The events of the window.
    events: Vec<Event>,
}

/// `simulate --model stick-slip --omega W` from φ = 0, φ̇ = 0.5 for 300 s, then 20 s more
/// from its final state on a 1e-4 s grid. min w is the vertex of the parabola through the
/// lowest grid value and its neighbours (error far below the digits the doc shows).
fn cycle(omega: f64, mode: &[&str], dir: &Path) -> Cycle {
    let w = omega.to_string();
    let common = [
        "simulate",
        "--model",
        "stick-slip",
        "--omega",
        &w,
        "--quiet",
    ];
    let settle = [&common[..], mode, &["--initial", "phi=0,phidot=0.5"]].concat();
    let end = simulate_into(dir, &[&settle[..], &["--t-end", "300"]].concat(), "a");
    let start = format!(
        "phi={},phidot={}",
        end.final_state["phi"], end.final_state["phidot"]
    );
    let window = [&common[..], mode, &["--initial", &start, "--t-end", "20"]].concat();
    let run = simulate_into(dir, &[&window[..], &["--dt", "1e-4"]].concat(), "b");
    let ends: Vec<f64> = run
        .events
        .iter()
        .filter(|e| e.kind == "stick_end")
        .map(|e| e.t)
        .collect();
    let (t0, t1) = match ends[..] {
        [_, a, b, ..] => (a, b),
        _ => (0.0, 20.0),
    };
    let rows = csv_w(&dir.join("b.csv"), t0, t1);
    let slip = rows.iter().filter(|r| r.1 < 0.0).count() as f64 * 1e-4;
    Cycle {
        period: t1 - t0,
        w_min: parabola_min(&rows),
        slip,
        events: run.events,
    }
}

/// `stickwhirl ARGS --csv NAME.csv --events NAME.yaml`, and the events it wrote.
fn simulate_into(dir: &Path, args: &[&str], name: &str) -> Run {
    let (csv, events) = (format!("{name}.csv"), format!("{name}.yaml"));
    run_str(&[args, &["--csv", &csv, "--events", &events]].concat(), dir);
    yaml(dir, &events)
}

/// (t, w) of the CSV rows with t0 ≤ t ≤ t1.
fn csv_w(path: &Path, t0: f64, t1: f64) -> Vec<(f64, f64)> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let w = head.iter().position(|c| *c == "w").unwrap();
    lines
        .map(|l| {
            let c: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            (c[0], c[w])
        })
        .filter(|(t, _)| (t0..=t1).contains(t))
        .collect()
}

/// The least w, refined by the parabola through the lowest sample and its neighbours.
fn parabola_min(rows: &[(f64, f64)]) -> f64 {
    let i = (1..rows.len() - 1)
        .min_by(|&a, &b| rows[a].1.total_cmp(&rows[b].1))
        .unwrap();
    let (a, b, c) = (rows[i - 1].1, rows[i].1, rows[i + 1].1);
    let curvature = a - 2.0 * b + c;
    if curvature <= 0.0 {
        return b;
    }
    b - (c - a).powi(2) / (8.0 * curvature)
}

fn section() -> Section {
    let s = Section::of(
        "docs/results.md",
        "## What the exact dynamics says (`stickwhirl simulate`)",
    );
    s.names("stickwhirl simulate --model stick-slip");
    s
}

/// docs/numerics.md's section on the integrator, which quotes these measurements.
fn numerics() -> Section {
    Section::of("docs/numerics.md", "## The integrator")
}

fn sticks(c: &Cycle) -> bool {
    c.events.iter().any(|e| e.kind == "stick_start")
}

#[test]
fn results_stick_slip_cycles_are_what_simulate_gives() {
    let s = section();
    let dir = tempfile::tempdir().unwrap();
    let one = cycle(1.0, &[], dir.path());
    assert!(sticks(&one) && one.w_min < 0.0);
    s.shows(
        "min w at omega = 1",
        &format!("min w = −{}", fixed(-one.w_min, 5)),
    );
    s.shows(
        "the period at omega = 1",
        &format!("period {} s", fixed(one.period, 6)),
    );
    // ω = 2 and 3 cross w = 0 without sticking, 0.5 and 1 stick.
    for omega in [0.5, 2.0, 3.0] {
        let c = cycle(omega, &[], dir.path());
        assert_eq!(sticks(&c), omega < 1.0, "omega = {omega}");
    }
    let two = cycle(2.0, &[], dir.path());
    assert!(two.events.iter().all(|e| e.kind == "crossing"));
    // Where w returns to 0 from below, the spring torque k_φ|φ| exceeds T_0.
    let p = stickwhirl::session::load(Path::new(&crate::support::session_path()))
        .unwrap()
        .params;
    let back = two
        .events
        .iter()
        .rfind(|e| e.mode_after == "bit slip+")
        .unwrap();
    let torque = p.k_phi * back.state["phi"].abs();
    assert!(torque > p.t0);
    s.shows(
        "the spring torque at omega = 2",
        &format!("k_φ|φ| = {} N m", fixed(torque, 4)),
    );
    s.shows("T_0", &format!("T_0 = {} N m", p.t0));
}

/// Just past the edge of the stick region: the depth and length of the backward slip,
/// and the period at 0.755 by simulation.
#[test]
fn results_backward_slip_past_the_stick_edge_is_what_simulate_gives() {
    let s = section();
    let bifs = Section::of("docs/results.md", "## Bifurcation diagrams");
    let dir = tempfile::tempdir().unwrap();
    let mut slips = Vec::new();
    for (omega, unit) in [(0.746, " rad/s"), (0.754, "")] {
        let c = cycle(omega, &[], dir.path());
        assert!(sticks(&c) && c.w_min < 0.0, "omega = {omega}");
        let shown = format!("−{}{unit} at {omega}", sci(c.w_min, 2));
        bifs.shows(&format!("min w at {omega}"), &shown);
        slips.push((c.w_min, c.slip));
    }
    s.shows(
        "the backward slip at 0.746 and 0.754",
        &format!(
            "by {}–{} rad/s for {}–{} ms (at 0.746 and 0.754)",
            sci(slips[0].0, 2),
            sci(slips[1].0, 2),
            (slips[0].1 * 1e3).round(),
            (slips[1].1 * 1e3).round()
        ),
    );
    numerics().shows(
        "the length of the backward slip",
        &format!(
            "({}–{} ms at ω = 0.746–0.754",
            (slips[0].1 * 1e3).round(),
            (slips[1].1 * 1e3).round()
        ),
    );
    let c = cycle(0.755, &[], dir.path());
    s.shows(
        "the period at 0.755",
        &format!("period {} s by simulation", fixed(c.period, 5)),
    );
    // Shooting: p1 of Fig. 7, its period interpolated linearly to 0.755 between the two
    // points around it (0.7423 and 0.7691: the error of the line, ~1e-6 s, is below the
    // digits shown).
    run_str(
        &["diagram", "--figure", "7", "--yaml", "f7.yaml"],
        dir.path(),
    );
    let f7: stickwhirl::diagram::Figure = yaml(dir.path(), "f7.yaml");
    let p1 = &f7.branches.iter().find(|b| b.label == "p1").unwrap().points;
    let k = p1.iter().position(|p| p.omega > 0.755).unwrap();
    let (a, b) = (&p1[k - 1], &p1[k]);
    let (ta, tb) = (a.period.unwrap(), b.period.unwrap());
    let t = ta + (tb - ta) * (0.755 - a.omega) / (b.omega - a.omega);
    s.shows("p1's period at 0.755", &format!("{} s on p1", fixed(t, 5)));
    for p in [a, b] {
        let mut m: Vec<f64> = p
            .multipliers
            .as_ref()
            .unwrap()
            .iter()
            .map(|m| m[0].hypot(m[1]))
            .collect();
        m.sort_by(f64::total_cmp);
        assert!(
            m[0] < 1e-6 && (m[1] - 1.0).abs() < 1e-6,
            "p1's multipliers at {}: {m:?}",
            p.omega
        );
    }
    s.names("stickwhirl diagram --figure 7");
}

/// The switch model's period error against the exact one shrinks at first order in η.
#[test]
fn results_switch_model_errors_are_what_simulate_gives() {
    let s = section();
    let dir = tempfile::tempdir().unwrap();
    let exact = cycle(1.0, &[], dir.path());
    let switch = |eta: &str| cycle(1.0, &["--mode", "switch", "--eta", eta], dir.path());
    let errors: Vec<(f64, f64)> = ["1e-3", "1e-4", "1e-5", "1e-6"]
        .iter()
        .map(|eta| {
            let c = switch(eta);
            (
                (c.period - exact.period).abs(),
                (c.w_min - exact.w_min).abs(),
            )
        })
        .collect();
    let shown: Vec<String> = errors.iter().map(|e| sci(e.0, 2)).collect();
    s.shows("the period errors", &shown.join(", "));
    let orders: Vec<f64> = errors
        .windows(2)
        .flat_map(|w| [(w[0].0 / w[1].0).log10(), (w[0].1 / w[1].1).log10()])
        .collect();
    let (lo, hi) = orders
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &o| (a.min(o), b.max(o)));
    let orders_shown = format!("orders {}–{}", fixed(lo, 3), fixed(hi, 3));
    s.shows("the observed orders", &orders_shown);
    numerics().shows("the observed orders", &orders_shown);
    // A band wider than the dip: the cycle sticks inside it, w above 0.
    let wide = switch("1e-2");
    assert!(wide.w_min > 0.0);
    s.shows(
        "min w at eta = 1e-2",
        &format!("w ≈ +{}", fixed(wide.w_min, 4)),
    );
}
