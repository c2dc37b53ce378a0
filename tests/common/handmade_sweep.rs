//! A small hand-made sweep (not computed: fast and deterministic) for the notebook and
//! session tests: the paper's loop in six steps each way — stick-slip up to 2 rad/s, backward
//! rolling whirl from 2.5 on, and on the way down whirl kept to 1 rad/s.
#![allow(dead_code)]

use stickwhirl::diagram::BifurcationType;
use stickwhirl::sweep::{
    Direction, MatchedBifurcation, Measures, MotionClass, StepResult, Sweep, SweepSettings,
    find_jumps,
};

fn step(direction: Direction, omega: f64, class: MotionClass) -> StepResult {
    let whirl = class == MotionClass::BackwardRollingWhirl;
    let measures = Measures {
        duration: 100.0,
        r_mean: if whirl { 0.95 + 0.01 * omega } else { 0.0 },
        r_max: if whirl { 1.0 } else { 0.002 },
        w_min: if whirl { 40.0 * omega } else { 0.0 },
        w_max: if whirl { 40.0 * omega } else { 2.0 * omega },
        torque_mean: if whirl { 0.5 } else { 1.2 },
        stick_fraction: if whirl { 0.0 } else { 0.4 },
        contact_fraction: if whirl { 1.0 } else { 0.0 },
        rolling_fraction: if whirl { 1.0 } else { 0.0 },
        ..Measures::default()
    };
    StepResult {
        direction,
        omega,
        class,
        seeded: !whirl,
        retried: false,
        measures,
        end_state: [0.0; 6],
        branch: None,
    }
}

/// The sweep, its two jumps matched (up: P1's Neimark-Sacker point; down: the point d).
pub fn sweep() -> Sweep {
    use MotionClass::{BackwardRollingWhirl as Whirl, StickSlip};
    let settings = SweepSettings {
        from: 0.5,
        to: 3.0,
        step: 0.5,
        ..SweepSettings::default()
    };
    let up: Vec<StepResult> = [0.5, 1.0, 1.5, 2.0, 2.5, 3.0]
        .iter()
        .map(|&w| step(Direction::Up, w, if w < 2.25 { StickSlip } else { Whirl }))
        .collect();
    let down: Vec<StepResult> = [3.0, 2.5, 2.0, 1.5, 1.0, 0.5]
        .iter()
        .map(|&w| step(Direction::Down, w, if w > 0.75 { Whirl } else { StickSlip }))
        .collect();
    let mut jumps = find_jumps(&up);
    jumps.extend(find_jumps(&down));
    let matched = |label: &str, kind, omega: f64, branch: &str, from: f64| MatchedBifurcation {
        label: label.into(),
        kind,
        omega,
        branch: branch.into(),
        figure: 9,
        distance: (from - omega).abs(),
    };
    jumps[0].bifurcation = Some(matched(
        "NS",
        BifurcationType::NeimarkSacker,
        2.26,
        "P1",
        2.5,
    ));
    jumps[1].bifurcation = Some(matched(
        "d",
        BifurcationType::DiscontinuousFold,
        0.43,
        "E3 → E4",
        0.5,
    ));
    Sweep {
        settings,
        steps: up.into_iter().chain(down).collect(),
        jumps,
    }
}
