//! Quasi-static sweeps of the rotary-table speed ω, and the hysteresis they show (the
//! paper's Section 10, the rig's Fig. 4).
//!
//! Why a module of its own: a sweep is an experiment on the model, not an analysis of one
//! solution. It integrates the full model exactly (the foundation's event-driven
//! integrator, [`crate::dynamics`]) step after step, the end state of one step being the
//! start of the next, exactly as the rig's sweep-up and sweep-down did; and it sets the
//! jumps it finds against the branch diagram ([`crate::diagram::Figure`]). It sits above
//! both; nothing below depends on it.
//!
//! * [`run`]: one direction, step by step; each step a transient (not measured) and a
//!   measured window. Stationary coordinates throughout (valid at r = 0, where P1 lives).
//! * [`classify`]: the class of a window's motion, from its event structure and state.
//! * [`jumps`]: the class changes and the bifurcation each belongs to.
//!
//! # The imperfection
//! r = 0 is invariant: a perfectly centred rotor never leaves P1, however unstable P1 is.
//! At the start of every step a rotor nearer the centre than the imperfection ε is moved
//! out to radius ε (in its own direction; along x from the centre); a rotor already
//! further out is left alone. Default ε = 0.01 m, 1 % of the clearance R_c = 1 m of the
//! paper's set-up: small enough to decay back to r ≈ 0 within the transient where P1 is
//! stable, large enough that an unstable P1 is left within the transient.
//!
//! # The classification rules
//! From the measured window (see [`classify::classify`], applied in this order), with
//! "whirling" meaning r_max ≥ 0.1 R_c and "steady" meaning no events and r, w constant to
//! 10⁻⁵ of R_c and max(ω, 1):
//! 1. steady: r_mean < 0.1 R_c → `equilibrium`; in contact and rolling →
//!    `backward_rolling_whirl`; in contact and slipping → `whirl_with_slip`; free →
//!    `forward_whirl`;
//! 2. whirling and aperiodic on the section φ̇ = 0 (no period of up to 8 returns repeats
//!    to 10⁻³ in the scaled rotation-invariant coordinates r, ṙ, rΩ, φ) →
//!    `quasi_periodic_or_chaotic`;
//! 3. the bit comes to a standstill — a stick phase, or a reversal through w = 0 in a
//!    window without wall contact (above ω ≈ 1.84 the stick-slip cycle P1 has no stick
//!    phase left, only a backward slip; with contact, reversals are driven by the wall's
//!    friction torque, P4's oscillatory whirl) — `stick_slip` when not whirling, else
//!    `stick_slip_whirl`;
//! 4. no stick, not whirling: growing at least twofold over the window (the spread of w or
//!    the largest r, last quarter against first) → `growing_oscillation`, else
//!    `equilibrium`;
//! 5. no stick, whirling, in contact: rolling all the contact time and whirling backward
//!    (mean x ẏ − y ẋ < 0) → `backward_rolling_whirl`, else `whirl_with_slip`;
//! 6. no stick, whirling, never in contact → `forward_whirl`.
//!
//! # Directions and parallelism
//! The sweep up starts from rest (φ = φ̇ = 0, seeded; or from a given state) at the lower ω
//! and climbs; the sweep down starts likewise at the upper ω and descends. The two are independent and run in
//! parallel (rayon); steps within a direction are sequential. When the upper ω lies above
//! the up-jump, the sweep down starts on the attractor the sweep up ends on (P1 is
//! unstable there, so rest leads to the same whirl), and the pair is the rig's loop.

pub mod classify;
pub mod jumps;
pub mod run;

pub use classify::{Measures, MotionClass, Recurrence, Thresholds, classify};
pub use jumps::{Jump, MatchedBifurcation, find_jumps, match_jumps};

use crate::dynamics::{IntegrationError, Options};
use crate::model::Params;
use serde::{Deserialize, Serialize};
use std::sync::atomic::AtomicBool;

/// A direction of the sweep.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    Up,
    Down,
    /// Up and down (each independent of the other).
    Both,
}

impl Direction {
    /// The single directions this stands for.
    pub fn parts(self) -> &'static [Direction] {
        match self {
            Direction::Up => &[Direction::Up],
            Direction::Down => &[Direction::Down],
            Direction::Both => &[Direction::Up, Direction::Down],
        }
    }
}

/// What a sweep does.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepSettings {
    /// One end of the ω range [rad/s] (the sweep up starts at the lower end).
    pub from: f64,
    /// The other end [rad/s].
    pub to: f64,
    /// ω step [rad/s].
    pub step: f64,
    /// Length of the measured window of each step \[s\].
    pub dwell: f64,
    /// Length of the unmeasured transient before the window \[s\].
    pub transient: f64,
    /// Lateral imperfection ε seeded at each step \[m\] (see the module docs).
    pub imperfection: f64,
    pub direction: Direction,
    /// The state (x, y, ẋ, ẏ, φ, φ̇) each direction starts from (default: rest, all zero;
    /// seeded like every step).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<[f64; 6]>,
    /// Integrator settings (the variational equations are never carried).
    pub options: Options,
}

impl Default for SweepSettings {
    /// The paper's loop: ω from 0.3 to 3 rad/s (P1's loss of stability at ≈ 2.26 and the
    /// point d at ≈ 0.43 inside), 0.05 rad/s steps, 150 s transient and 100 s window per
    /// step (over ten stick-slip periods each), ε = 0.01 m, the integrator's default
    /// tolerances (1e-10 relative; a 250 s step takes about 20 ms).
    fn default() -> Self {
        SweepSettings {
            from: 0.3,
            to: 3.0,
            step: 0.05,
            dwell: 100.0,
            transient: 150.0,
            imperfection: 0.01,
            direction: Direction::Both,
            initial: None,
            options: Options {
                variational: false,
                ..Options::default()
            },
        }
    }
}

impl SweepSettings {
    /// Refuse settings no sweep can run with, naming the setting.
    pub fn validate(&self) -> Result<(), SweepError> {
        let bad = |what: &str, v: f64, rule: &str| {
            Err(SweepError::BadSettings(format!(
                "{what} = {v} is out of range: it must be a finite number {rule}"
            )))
        };
        for (what, v) in [("from", self.from), ("to", self.to)] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(what, v, ">= 0");
            }
        }
        for (what, v) in [
            ("step", self.step),
            ("dwell", self.dwell),
            ("imperfection", self.imperfection),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(what, v, "> 0");
            }
        }
        if let Some(z) = self.initial
            && !z.iter().all(|v| v.is_finite())
        {
            return Err(SweepError::BadSettings(format!(
                "initial = {z:?} is not a finite state"
            )));
        }
        if !(self.transient.is_finite() && self.transient >= 0.0) {
            return bad("transient", self.transient, ">= 0");
        }
        let span = (self.to - self.from).abs();
        if span / self.step > 1e6 {
            return Err(SweepError::BadSettings(format!(
                "step = {} makes more than a million steps over [{}, {}]",
                self.step, self.from, self.to
            )));
        }
        Ok(())
    }
}

/// One step of a sweep: its ω, its class and the measures it was decided from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepResult {
    pub direction: Direction,
    pub omega: f64,
    pub class: MotionClass,
    /// Whether the imperfection was seeded at the start of this step.
    pub seeded: bool,
    /// Whether the step failed once and was run again at tighter tolerances.
    pub retried: bool,
    #[serde(flatten)]
    pub measures: Measures,
    /// The state at the end of the step (x, y, ẋ, ẏ, φ, φ̇): the next step's start.
    pub end_state: [f64; 6],
    /// The branch of the diagram the step's motion lies on (set by [`Sweep::match_to`];
    /// absent for an aperiodic motion, or when no branch is near enough).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub branch: Option<OnBranch>,
}

/// A branch of the diagram that a step's motion lies on, and how far from it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OnBranch {
    pub label: String,
    /// Figure the branch was taken from.
    pub figure: u32,
    /// The distance: for a periodic motion the larger of the relative difference of the
    /// period and the difference of max r over R_c; for a steady one the difference of r
    /// over R_c (see [`step_branch`]).
    pub distance: f64,
}

/// How near a step's motion must be to a branch to lie on it (see [`OnBranch::distance`]):
/// a sweep's window starts after a finite transient, and its period test accepts a cycle
/// still converging to 1e-3 in the section's scaled coordinates, so its period and max r
/// differ from the converged orbit's by about as much; 1e-2 is ten times that, and well
/// below the distance between distinct branches at one ω (≥ 0.1 in max r between the
/// chain from P1 and the oscillatory whirl).
pub const STEP_ON_BRANCH: f64 = 1e-2;

/// r constant to this fraction of R_c over the window: an equilibrium of the polar form
/// (steady, or with an event in the window that keeps it from counting as steady, as a
/// rolling whirl whose window starts with a change of contact), matched to the
/// equilibrium branches by r. A periodic motion with a period (P1 at r ≡ 0 among them)
/// is matched by its period first.
const CONSTANT_R: f64 = 1e-4;

/// The branch of `figures` that a step's motion lies on, if one lies within
/// [`STEP_ON_BRANCH`]: periodic motions against the periodic branches (period and max r
/// at the step's ω), steady ones (an equilibrium of the polar form) against the
/// equilibrium branches (r). Aperiodic motions lie on no branch.
pub fn step_branch(
    step: &StepResult,
    figures: &[&crate::diagram::Figure],
    clearance: f64,
) -> Option<OnBranch> {
    let m = &step.measures;
    let nearest = figures.iter().filter_map(|f| {
        let found = match (m.recurrence, m.period) {
            (Recurrence::Periodic(_), Some(t)) => {
                crate::diagram::seed::nearest_branch(&f.branches, step.omega, t, m.r_max, clearance)
            }
            _ if m.r_max - m.r_min <= CONSTANT_R * clearance => {
                crate::diagram::seed::nearest_equilibrium(
                    &f.branches,
                    step.omega,
                    m.r_mean,
                    clearance,
                )
            }
            _ => None,
        };
        found.map(|(label, distance)| OnBranch {
            label: label.to_string(),
            figure: f.figure,
            distance,
        })
    });
    nearest
        .min_by(|a, b| a.distance.total_cmp(&b.distance))
        .filter(|b| b.distance <= STEP_ON_BRANCH)
}

/// A whole sweep: what was asked, every step, and the jumps (matched to the diagram when
/// [`Sweep::match_to`] was called).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sweep {
    pub settings: SweepSettings,
    /// Steps of the sweep up (ascending ω), then of the sweep down (descending ω).
    pub steps: Vec<StepResult>,
    pub jumps: Vec<Jump>,
}

impl Sweep {
    /// The steps of one direction, in sweep order.
    pub fn direction(&self, d: Direction) -> impl Iterator<Item = &StepResult> {
        self.steps.iter().filter(move |s| s.direction == d)
    }

    /// Match the jumps to the bifurcations of `figures` (within one sweep step), and each
    /// step to the branch its motion lies on (for a model of clearance R_c = `clearance`).
    pub fn match_to(&mut self, figures: &[&crate::diagram::Figure], clearance: f64) {
        for step in &mut self.steps {
            step.branch = step_branch(step, figures, clearance);
        }
        match_jumps(&mut self.jumps, &self.steps, figures, self.settings.step);
    }
}

/// Why a sweep stopped.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("invalid sweep setting: {0}")]
    BadSettings(String),
    #[error("the sweep {direction:?} stopped at omega = {omega}: {error}")]
    Integration {
        omega: f64,
        direction: Direction,
        error: IntegrationError,
    },
    #[error("the sweep was cancelled")]
    Cancelled,
}

/// Run a sweep: the directions in parallel, each step after step. `on_step` is called as
/// each step finishes (from the direction's thread); `cancel` stops every direction at
/// its next integrator step. The jumps are found but not yet matched (see
/// [`Sweep::match_to`]).
pub fn sweep(
    params: &Params,
    settings: &SweepSettings,
    cancel: &AtomicBool,
    on_step: &(dyn Fn(&StepResult) + Sync),
) -> Result<Sweep, SweepError> {
    settings.validate()?;
    let parts = settings.direction.parts();
    let results: Vec<Result<Vec<StepResult>, SweepError>> = {
        use rayon::prelude::*;
        parts
            .par_iter()
            .map(|&d| run::run_direction(params, settings, d, cancel, on_step))
            .collect()
    };
    let mut steps = Vec::new();
    let mut jumps = Vec::new();
    for r in results {
        let part = r?;
        jumps.extend(find_jumps(&part));
        steps.extend(part);
    }
    Ok(Sweep {
        settings: settings.clone(),
        steps,
        jumps,
    })
}

/// The number of steps a sweep will take (all directions).
pub fn step_count(settings: &SweepSettings) -> usize {
    settings
        .direction
        .parts()
        .iter()
        .map(|&d| run::omegas(settings, d).len())
        .sum()
}
