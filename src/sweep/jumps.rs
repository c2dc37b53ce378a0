//! The jumps of a sweep — the steps where the class changes — and the bifurcation of the
//! branch diagram each one belongs to.
//!
//! A jump ends the motion it jumps from, so it is matched by that motion's branch: the
//! segment that the last step before the jump lies on ([`super::StepResult::branch`]).
//! Of the located points on that segment (its own, and the joints it shares with the
//! next), the nearest to the interval between the last step in the old class and the
//! first in the new is taken, if it lies within one sweep step of that interval; smooth
//! and discontinuous bifurcations are preferred to boundary points (a change of the event
//! structure alone does not end a stable motion), which are used only where no
//! bifurcation qualifies. A jump from a motion on no branch (a torus, a transient) is
//! matched to nothing.

use super::classify::MotionClass;
use super::{Direction, OnBranch, StepResult};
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

/// Whether a located point lies on the segment `label` of `fig`: its `branch` names the
/// segment, or (for the equilibria, whose points name their branch: `E3 → E4`) its family.
fn on_segment(fig: &Figure, b: &Bifurcation, label: &str) -> bool {
    let family = fig
        .branches
        .iter()
        .find(|s| s.label == label)
        .map(|s| s.family.as_str());
    b.branch
        .split(" → ")
        .any(|name| name == label || Some(name) == family.filter(|f| !f.is_empty()))
}

/// Match each jump to the bifurcation it belongs to (see the module docs): `steps` are the
/// sweep's steps with their branches set, `step` the sweep step, the matching tolerance.
pub fn match_jumps(jumps: &mut [Jump], steps: &[StepResult], figures: &[&Figure], step: f64) {
    for j in jumps {
        let left = steps
            .iter()
            .find(|s| s.direction == j.direction && s.omega == j.omega_before)
            .and_then(|s| s.branch.as_ref());
        j.bifurcation = left.and_then(|on| matched(j, on, figures, step));
    }
}

/// The located point that ends the segment `on` nearest the jump `j`, within `step`.
fn matched(j: &Jump, on: &OnBranch, figures: &[&Figure], step: f64) -> Option<MatchedBifurcation> {
    let fig = figures.iter().find(|f| f.figure == on.figure)?;
    let (lo, hi) = (j.omega.min(j.omega_before), j.omega.max(j.omega_before));
    let gap = |b: &Bifurcation| (lo - b.omega).max(b.omega - hi).max(0.0);
    // Rank: a real bifurcation before a boundary point, then the nearest.
    let key = |x: &Bifurcation| (x.kind == BifurcationType::Boundary, gap(x));
    let best = fig
        .bifurcations
        .iter()
        .filter(|b| on_segment(fig, b, &on.label) && gap(b) <= step)
        .min_by(|a, b| {
            let (ka, kb) = (key(a), key(b));
            ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
        })?;
    Some(MatchedBifurcation {
        label: best.label.clone(),
        kind: best.kind,
        omega: best.omega,
        branch: best.branch.clone(),
        figure: fig.figure,
        distance: (j.omega - best.omega).abs(),
    })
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

    /// A step of `class` at `omega` lying on segment `label` of Fig. 9.
    fn on(omega: f64, class: MotionClass, label: &str) -> StepResult {
        StepResult {
            branch: Some(OnBranch {
                label: label.into(),
                figure: 9,
                distance: 0.0,
            }),
            ..step(omega, class)
        }
    }

    fn segment(label: &str, family: &str) -> crate::diagram::BranchData {
        crate::diagram::BranchData {
            label: label.into(),
            family: family.into(),
            kind: crate::diagram::SolutionKind::Periodic,
            mode: String::new(),
            stop: crate::continuation::StopReason::MaxSteps,
            points: Vec::new(),
        }
    }

    /// Jumps of `steps`, matched to `fig` with sweep step `h`.
    fn matched(steps: &[StepResult], fig: &Figure, h: f64) -> Option<MatchedBifurcation> {
        let mut jumps = find_jumps(steps);
        match_jumps(&mut jumps, steps, &[fig], h);
        jumps[0].bifurcation.clone()
    }

    #[test]
    fn matching_takes_the_bifurcation_of_the_lost_motion_within_a_step() {
        use BifurcationType::*;
        use MotionClass::*;
        let mut fig = figure(vec![
            bif("H1", Hopf, 1.16, "E2"),
            bif("P1a.2", Boundary, 1.14, "P1a"),
            bif("P1a.3", NeimarkSacker, 1.17, "P1a → P1b"),
            // A fold of another branch, nearer the jump than P1's point: not the one.
            bif("P4d.1", Fold, 1.15, "P4d → P4e"),
            bif("d", DiscontinuousCombined, 0.43, "E3 → E4"),
        ]);
        fig.branches = vec![
            segment("P1a", "P1"),
            segment("P1b", "P1"),
            segment("P4d", "P4"),
            segment("P4e", "P4"),
            segment("E4", "E4"),
        ];
        let up = [on(1.1, StickSlip, "P1a"), step(1.2, BackwardRollingWhirl)];
        let m = matched(&up, &fig, 0.1).expect("matched");
        assert_eq!(
            m.label, "P1a.3",
            "the Neimark-Sacker point of P1a, not E2's Hopf, P4d's fold nor a boundary"
        );
        assert!((m.distance - 0.03).abs() < 1e-12);

        // The same jump from a motion on P4d: P4d's fold.
        let from_p4 = [
            on(1.1, WhirlWithSlip, "P4d"),
            step(1.2, BackwardRollingWhirl),
        ];
        assert_eq!(
            matched(&from_p4, &fig, 0.1).expect("matched").label,
            "P4d.1"
        );

        // Leaving rolling whirl on E4 on the way down: the point d of E3-E4, which names
        // the equilibria's family.
        let down = [on(0.45, BackwardRollingWhirl, "E4"), step(0.40, StickSlip)];
        assert_eq!(matched(&down, &fig, 0.05).expect("matched").label, "d");

        // Nothing within a step: no match rather than a far one.
        let far = [on(2.0, StickSlip, "P1a"), step(2.1, StickSlipWhirl)];
        assert_eq!(matched(&far, &fig, 0.1), None);

        // Only a boundary point near: it is taken.
        let boundary = [on(1.05, StickSlip, "P1a"), step(1.1, StickSlipWhirl)];
        assert_eq!(matched(&boundary, &fig, 0.05).unwrap().label, "P1a.2");

        // A motion on no branch (a torus): no identity, no match.
        let torus = [
            step(1.1, QuasiPeriodicOrChaotic),
            step(1.2, BackwardRollingWhirl),
        ];
        assert_eq!(matched(&torus, &fig, 0.1), None);
    }
}
