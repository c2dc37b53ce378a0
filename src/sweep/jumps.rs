//! The jumps of a sweep — the steps where the class changes — and the bifurcation of the
//! branch diagram each one belongs to.
//!
//! A jump ends the motion it jumps from, so it is matched against the bifurcations of the
//! branches that motion lives on ([`MotionClass::branches`]): leaving `stick_slip` is
//! matched on P1, leaving `backward_rolling_whirl` on E4 (whose end is the point d of
//! E3–E4). Of those, the nearest to the interval between the last step in the old class
//! and the first in the new is taken, if it lies within one sweep step of that interval;
//! smooth and discontinuous bifurcations are preferred to boundary points (a change of the
//! event structure alone does not end a stable motion), which are used only where no
//! bifurcation qualifies.

use super::classify::MotionClass;
use super::{Direction, StepResult};
use crate::diagram::{Bifurcation, BifurcationType, Figure};
use serde::{Deserialize, Serialize};

/// A change of class between two consecutive steps of one direction.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Jump {
    pub direction: Direction,
    /// The first step in the new class [rad/s].
    pub omega: f64,
    /// The last step in the old class [rad/s].
    pub omega_before: f64,
    pub from_class: MotionClass,
    pub to_class: MotionClass,
    /// The bifurcation of the diagram the jump belongs to, if one lies within a step.
    pub bifurcation: Option<MatchedBifurcation>,
}

/// A bifurcation of the diagram, as a jump refers to it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MatchedBifurcation {
    pub label: String,
    #[serde(rename = "type")]
    pub kind: BifurcationType,
    pub omega: f64,
    pub branch: String,
    /// Figure the bifurcation was taken from.
    pub figure: u32,
    /// |ω_jump − ω_bifurcation| [rad/s].
    pub distance: f64,
}

/// The jumps of one direction's steps (in sweep order).
pub fn find_jumps(steps: &[StepResult]) -> Vec<Jump> {
    steps
        .windows(2)
        .filter(|w| w[0].class != w[1].class)
        .map(|w| Jump {
            direction: w[1].direction,
            omega: w[1].omega,
            omega_before: w[0].omega,
            from_class: w[0].class,
            to_class: w[1].class,
            bifurcation: None,
        })
        .collect()
}

/// Whether a bifurcation's branch field (`P1`, `E3 → E4`) names a branch with one of the
/// prefixes.
fn on_branches(b: &Bifurcation, prefixes: &[&str]) -> bool {
    b.branch
        .split('→')
        .map(str::trim)
        .any(|name| prefixes.iter().any(|p| name.starts_with(p)))
}

/// Match each jump to the bifurcation it belongs to (see the module docs); `step` is the
/// sweep step, the matching tolerance.
pub fn match_jumps(jumps: &mut [Jump], figures: &[&Figure], step: f64) {
    for j in jumps {
        let (lo, hi) = (j.omega.min(j.omega_before), j.omega.max(j.omega_before));
        let gap = |b: &Bifurcation| (lo - b.omega).max(b.omega - hi).max(0.0);
        let candidates = figures.iter().flat_map(|f| {
            f.bifurcations
                .iter()
                .filter(|b| on_branches(b, j.from_class.branches()) && gap(b) <= step)
                .map(move |b| (f.figure, b))
        });
        // Rank: a real bifurcation before a boundary point, then the nearest.
        let best = candidates.min_by(|(_, a), (_, b)| {
            let key = |x: &Bifurcation| (x.kind == BifurcationType::Boundary, gap(x));
            let (ka, kb) = (key(a), key(b));
            ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
        });
        j.bifurcation = best.map(|(figure, b)| MatchedBifurcation {
            label: b.label.clone(),
            kind: b.kind,
            omega: b.omega,
            branch: b.branch.clone(),
            figure,
            distance: (j.omega - b.omega).abs(),
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diagram::{NamedValues, YAxis};
    use crate::sweep::classify::Measures;

    fn step(omega: f64, class: MotionClass) -> StepResult {
        StepResult {
            direction: Direction::Up,
            omega,
            class,
            seeded: true,
            retried: false,
            measures: Measures::default(),
            end_state: [0.0; 6],
            branch: None,
        }
    }

    fn bif(label: &str, kind: BifurcationType, omega: f64, branch: &str) -> Bifurcation {
        Bifurcation {
            label: label.into(),
            kind,
            discontinuous: kind.is_discontinuous(),
            omega,
            y: 0.0,
            branch: branch.into(),
            converged: true,
            before: None,
            after: None,
            jump_path: None,
            events_before: None,
            events_after: None,
            details: NamedValues::default(),
        }
    }

    fn figure(bifurcations: Vec<Bifurcation>) -> Figure {
        Figure {
            figure: 9,
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            y_axis: YAxis::Radius,
            window: None,
            branches: Vec::new(),
            bifurcations,
        }
    }

    #[test]
    fn a_jump_is_each_change_of_class_at_its_first_new_step() {
        use MotionClass::*;
        let steps = [
            step(1.0, StickSlip),
            step(1.1, StickSlip),
            step(1.2, StickSlipWhirl),
            step(1.3, BackwardRollingWhirl),
            step(1.4, BackwardRollingWhirl),
        ];
        let jumps = find_jumps(&steps);
        assert_eq!(jumps.len(), 2);
        assert_eq!((jumps[0].omega_before, jumps[0].omega), (1.1, 1.2));
        assert_eq!(
            (jumps[0].from_class, jumps[0].to_class),
            (StickSlip, StickSlipWhirl)
        );
        assert_eq!(jumps[1].from_class, StickSlipWhirl);
        assert!(find_jumps(&steps[..2]).is_empty());
    }

    #[test]
    fn matching_takes_the_bifurcation_of_the_lost_motion_within_a_step() {
        use BifurcationType::*;
        use MotionClass::*;
        let fig = figure(vec![
            bif("H1", Hopf, 1.16, "E2"),
            bif("P1.2", Boundary, 1.14, "P1"),
            bif("P1.3", NeimarkSacker, 1.17, "P1"),
            bif("d", DiscontinuousCombined, 0.43, "E3 → E4"),
        ]);
        let mut jumps = find_jumps(&[step(1.1, StickSlip), step(1.2, BackwardRollingWhirl)]);
        match_jumps(&mut jumps, &[&fig], 0.1);
        let m = jumps[0].bifurcation.as_ref().expect("matched");
        assert_eq!(
            m.label, "P1.3",
            "the Neimark-Sacker of P1, not E2's Hopf nor a boundary"
        );
        assert!((m.distance - 0.03).abs() < 1e-12);

        // Leaving rolling whirl on the way down: the point d of E3-E4.
        let mut down = find_jumps(&[step(0.45, BackwardRollingWhirl), step(0.40, StickSlip)]);
        match_jumps(&mut down, &[&fig], 0.05);
        assert_eq!(down[0].bifurcation.as_ref().unwrap().label, "d");

        // Nothing within a step: no match rather than a far one.
        let mut far = find_jumps(&[step(2.0, StickSlip), step(2.1, StickSlipWhirl)]);
        match_jumps(&mut far, &[&fig], 0.1);
        assert_eq!(far[0].bifurcation, None);

        // Only a boundary point near: it is taken.
        let mut boundary = find_jumps(&[step(1.05, StickSlip), step(1.1, StickSlipWhirl)]);
        match_jumps(&mut boundary, &[&fig], 0.05);
        assert_eq!(boundary[0].bifurcation.as_ref().unwrap().label, "P1.2");
    }
}
