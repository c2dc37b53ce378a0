//! The switching rules of the full model's diagram (Figs. 8–12): its equilibria and the
//! periodic orbits born on them and on the stick-slip cycle, for the diagram engine
//! ([`crate::continuation::engine`]).
//!
//! - The equilibria follow [`EquilibriumRules`] (the trivial branch E1, c → the whirl
//!   branch E2, through f and d into E3 and E4).
//! - **A Hopf point of a whirl equilibrium** → the periodic branch born there (P6 on E2):
//!   the cycle started on the critical eigenvector at amplitude [`HOPF_START`], on the
//!   section through the equilibrium in the component where that eigenvector is largest
//!   ([`cycle_start`]).
//! - **A Neimark–Sacker point of a cycle at r = 0** (P1) → the branch periodic in polar
//!   coordinates (P2; see [`FullRules::circular_whirl`]).
//! - **A flip** of a periodic branch → the doubled branch ([`super::doubled`]), followed at
//!   most [`DOUBLED_STEPS`] steps; a doubled branch's own flips are not switched (the
//!   cascade is not followed).
//! - **A section tangency** at the end of a half of a branch through a simulated attractor
//!   ([`ATTRACTOR`], on φ̇ = 0.03 crossed upwards) → the same orbits on the section
//!   φ̇ = [`SWITCHED_SECTION`] ([`past_tangency`]).
//! - Not switched, and why: a Hopf point of the trivial branch other than c (none at the
//!   shipped parameter sets); a Neimark–Sacker point of a branch in polar coordinates (a
//!   torus there, which a shooting problem for periodic orbits cannot follow); a fold
//!   (no branch is born there).
//!
//! The stick-slip cycle P1 is not born at any bifurcation: it is a seed, found by
//! simulation (it attracts at ω_start). So are the attractors that the motion jumps to
//! where a periodic branch loses stability ([`super::seed::attractor_seeds`]).

use super::critical_frequency;
use super::doubled::{DOUBLED_STEPS, doubled_start, switches_at_flip};
use super::equilibria::{EquilibriumKind, EquilibriumRules};
use super::periodic_branches::SECTION_SPEED;
use crate::continuation::engine::{Either, Rules, Seed};
use crate::continuation::equilibrium::Equilibrium;
use crate::continuation::hopf::{cycle_start, eigenvector};
use crate::continuation::periodic::Periodic;
use crate::continuation::spectrum::eigenvalues;
use crate::continuation::switch::Start;
use crate::continuation::{Branch, Change, Detection, Settings, solve_at};
use crate::dynamics::{Filippov, Options};
use crate::model::{FullPolar, FullStationary};
use nalgebra::{DMatrix, DVector, SVector};

/// The coordinates a periodic orbit is posed in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Coordinates {
    /// Stationary (9.1): the cycles at r = 0.
    Stationary,
    /// Polar (9.2): the whirling cycles.
    Polar,
}

/// What a branch of the full model's diagram is a solution of.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    Equilibrium(EquilibriumKind),
    /// A periodic orbit through the section z\[k\] = c (`section` = (k, c)), of twice the
    /// period of the branch it was born on if `doubled`; crossing the section upwards if
    /// `upward` (the branch then ends where the orbit becomes tangent to the section: see
    /// [`Periodic::upward_section`]).
    Periodic {
        coordinates: Coordinates,
        section: (usize, f64),
        doubled: bool,
        upward: bool,
    },
}

/// The kind of the stick-slip cycle P1: at r = 0, on the section φ̇ = [`SECTION_SPEED`].
pub const STICK_SLIP: Kind = Kind::Periodic {
    coordinates: Coordinates::Stationary,
    section: (5, SECTION_SPEED),
    doubled: false,
    upward: false,
};

/// The kind of a branch through a simulated attractor that whirls: in polar coordinates,
/// on the section φ̇ = [`SECTION_SPEED`] crossed upwards (see [`super::seed`]).
pub const ATTRACTOR: Kind = Kind::Periodic {
    coordinates: Coordinates::Polar,
    section: (4, SECTION_SPEED),
    doubled: false,
    upward: true,
};

/// The amplitude at which a cycle is started at a Hopf point.
pub const HOPF_START: f64 = 1e-3;

/// The radius at which P2 is started from P1's Neimark–Sacker point.
pub const WHIRL_START: f64 = 1e-3;

/// The full model's switching rules: the equilibria's, and those of the module docs.
pub struct FullRules<MS, MP, St> {
    pub equilibria: EquilibriumRules<MS, MP, St>,
    /// The continuation settings of the equilibria (the engine's are the periodic ones).
    pub equilibrium_settings: Settings,
    /// The periodic branches' settings (the engine's).
    pub periodic_settings: Settings,
    pub integration: Options,
}

type EquilibriumProblem<MS, MP> =
    Either<Equilibrium<FullStationary, 6, MS>, Equilibrium<FullPolar, 5, MP>>;
type PeriodicProblem<MS, MP> = Either<Periodic<FullStationary, 6, MS>, Periodic<FullPolar, 5, MP>>;

impl<MS, MP, St> Rules for FullRules<MS, MP, St>
where
    MS: Fn(f64) -> Filippov<FullStationary, 6> + Copy + Sync,
    MP: Fn(f64) -> Filippov<FullPolar, 5> + Copy + Sync,
    St: Fn(&DVector<f64>, f64, f64) -> SVector<f64, 5> + Sync,
{
    type Kind = Kind;
    type Problem = Either<EquilibriumProblem<MS, MP>, PeriodicProblem<MS, MP>>;

    fn problem(&self, kind: &Kind, near: &Start) -> Self::Problem {
        match *kind {
            Kind::Equilibrium(k) => Either::A(self.equilibria.problem(&k, near)),
            Kind::Periodic {
                coordinates,
                section,
                upward,
                ..
            } => Either::B(self.periodic(coordinates, section, upward)),
        }
    }

    fn switch(
        &self,
        kind: &Kind,
        problem: &Self::Problem,
        branch: &Branch,
        d: &Detection,
    ) -> Vec<Seed<Kind>> {
        match (kind, problem) {
            (Kind::Equilibrium(k), Either::A(eq)) => {
                let mut born: Vec<Seed<Kind>> = self
                    .equilibria
                    .switch(k, eq, branch, d)
                    .into_iter()
                    .map(|s| Seed {
                        kind: Kind::Equilibrium(s.kind),
                        start: s.start,
                        both_ways: s.both_ways,
                        notes: s.notes,
                    })
                    .collect();
                if let (EquilibriumKind::Whirl(_), Either::B(whirl), Change::Hopf) =
                    (k, eq, d.change)
                {
                    born.extend(hopf_cycle(whirl, d));
                }
                born
            }
            (
                Kind::Periodic {
                    coordinates,
                    section,
                    doubled: false,
                    ..
                },
                Either::B(periodic),
            ) => match (d.change, periodic) {
                (Change::PeriodDoubling, _) if switches_at_flip(d) => {
                    // A problem of its own, with no upward-section rule: the doubled orbit
                    // crosses the section twice a period, once each way near a tangency.
                    let kind = Kind::Periodic {
                        coordinates: *coordinates,
                        section: *section,
                        doubled: true,
                        upward: false,
                    };
                    let settings = self.settings(&kind, &self.periodic_settings);
                    let start = match periodic {
                        Either::A(p) => doubled_start(p, &d.point, &settings),
                        Either::B(p) => doubled_start(p, &d.point, &settings),
                    };
                    start
                        .map(|start| Seed {
                            kind,
                            start,
                            both_ways: false,
                            notes: vec![],
                        })
                        .into_iter()
                        .collect()
                }
                (Change::NeimarkSacker, Either::A(p1)) => {
                    circular_whirl(p1, d, &self.periodic_settings)
                        .into_iter()
                        .collect()
                }
                (Change::Boundary(i), Either::B(p))
                    if *kind == ATTRACTOR && Some(i) == p.tangency_region() =>
                {
                    past_tangency(p, branch, i, &self.periodic_settings)
                        .into_iter()
                        .collect()
                }
                _ => Vec::new(),
            },
            _ => Vec::new(),
        }
    }

    fn settings(&self, kind: &Kind, engine: &Settings) -> Settings {
        match kind {
            Kind::Equilibrium(_) => self.equilibrium_settings,
            Kind::Periodic { doubled: true, .. } => Settings {
                max_steps: engine.max_steps.min(DOUBLED_STEPS),
                ..*engine
            },
            Kind::Periodic { .. } => *engine,
        }
    }
}

impl<MS, MP, St> FullRules<MS, MP, St>
where
    MS: Fn(f64) -> Filippov<FullStationary, 6> + Copy + Sync,
    MP: Fn(f64) -> Filippov<FullPolar, 5> + Copy + Sync,
{
    /// The shooting problem of a periodic branch in `coordinates` through `section`,
    /// crossed upwards if `upward`.
    pub fn periodic(
        &self,
        coordinates: Coordinates,
        section: (usize, f64),
        upward: bool,
    ) -> PeriodicProblem<MS, MP> {
        match coordinates {
            Coordinates::Stationary => {
                let mut p = Periodic::new(self.equilibria.trivial, section, self.integration);
                p.upward_section = upward;
                Either::A(p)
            }
            Coordinates::Polar => {
                let mut p = Periodic::new(self.equilibria.polar, section, self.integration);
                p.upward_section = upward;
                Either::B(p)
            }
        }
    }
}

/// The rule at a Hopf point `d` of the whirl equilibrium `eq`: the cycle on the critical
/// eigenvector at amplitude [`HOPF_START`] with period 2π/ω_H, growing in amplitude
/// (`None` without a critical pair).
pub fn hopf_cycle<M: Fn(f64) -> Filippov<FullPolar, 5> + Copy>(
    eq: &Equilibrium<FullPolar, 5, M>,
    d: &Detection,
) -> Option<Seed<Kind>> {
    let x = &d.point.u;
    let z = SVector::<f64, 5>::from_iterator(x.iter().copied());
    let a = DMatrix::from_column_slice(5, 5, eq.field_jacobian(&z, d.point.lambda).as_slice());
    let frequency = critical_frequency(&d.point.spectrum);
    let (x0, k, period, dir) = cycle_start(&a, x, frequency, HOPF_START)?;
    let mut tangent = DVector::zeros(7);
    tangent.rows_mut(0, 5).copy_from(&dir);
    Some(Seed {
        kind: Kind::Periodic {
            coordinates: Coordinates::Polar,
            section: (k, x[k]),
            doubled: false,
            upward: false,
        },
        start: Start {
            u: DVector::from_iterator(6, x0.iter().copied().chain([period])),
            lambda: d.point.lambda,
            tangent,
        },
        both_ways: false,
        notes: vec![("frequency", frequency)],
    })
}

/// The rule at a Neimark–Sacker point `d` of P1 (a cycle at r = 0, posed in `p1`): the
/// branch periodic in polar coordinates born there (P2).
///
/// At the Neimark–Sacker point a lateral Floquet mode of P1 has modulus 1. The model is
/// isotropic, so that mode is a circular whirl: in polar coordinates its ṙ/r and Ω do not
/// depend on its amplitude or phase, and the torus born there is a periodic orbit with
/// P1's period. The start is that mode at radius [`WHIRL_START`] on P1's section
/// φ̇ = [`SECTION_SPEED`], growing in r. `None` if the critical mode has no lateral
/// displacement (it is then not a whirl).
pub fn circular_whirl<M: Fn(f64) -> Filippov<FullStationary, 6> + Sync>(
    p1: &Periodic<FullStationary, 6, M>,
    d: &Detection,
    settings: &Settings,
) -> Option<Seed<Kind>> {
    use crate::continuation::Problem;
    // P1 polished at the located point first (as the recipe before the engine did): the
    // start moves by ~1e-15 with it, and the end of P4f is that sensitive at the 1e-8
    // level (see docs/numerics.md, "Sensitive to 1e-15").
    let x = &solve_at(p1, &d.point.u, d.point.lambda, settings).ok()?.u;
    let phi = p1.stability_matrix(x, d.point.lambda)?;
    let mu = eigenvalues(&phi)
        .ok()?
        .into_iter()
        .filter(|m| m.im > 1e-8)
        .min_by(|a, b| (a.norm() - 1.0).abs().total_cmp(&(b.norm() - 1.0).abs()))?;
    let v = eigenvector(&phi, mu)?;
    let (xl, yl, xd, yd) = (v[0].re, v[1].re, v[2].re, v[3].re);
    let r2 = xl * xl + yl * yl;
    if r2 < 1e-20 {
        return None;
    }
    let (rate, whirl) = ((xl * xd + yl * yd) / r2, (xl * yd - yl * xd) / r2);
    let eps = WHIRL_START;
    let mut tangent = DVector::zeros(7);
    tangent[0] = 1.0;
    Some(Seed {
        kind: Kind::Periodic {
            coordinates: Coordinates::Polar,
            section: (4, SECTION_SPEED),
            doubled: false,
            upward: false,
        },
        start: Start {
            u: DVector::from_vec(vec![eps, eps * rate, whirl, x[4], x[5], x[6]]),
            lambda: d.point.lambda,
            tangent,
        },
        both_ways: false,
        notes: vec![],
    })
}

/// The section a branch through an attractor switches to where its orbit becomes tangent
/// to φ̇ = [`SECTION_SPEED`]: φ̇ = 0, crossed upwards. There the orbit's φ̇ peaks at 0.03
/// (on the oscillatory whirl near ω = 0.45 it spans −0.019 to 0.031), so 0 lies mid-range
/// and the orbit crosses it transversally.
pub const SWITCHED_SECTION: f64 = 0.0;

/// The kind of the branch an [`ATTRACTOR`] branch goes on as past a section tangency.
pub const SWITCHED: Kind = Kind::Periodic {
    coordinates: Coordinates::Polar,
    section: (4, SWITCHED_SECTION),
    doubled: false,
    upward: true,
};

/// The rule at the end of a half of an [`ATTRACTOR`] branch where its orbit becomes
/// tangent to the section (region value `tangency` of `problem` reached zero): the same
/// orbits go on, posed on the section φ̇ = [`SWITCHED_SECTION`], from the half's last orbit
/// brought onto it, on in the direction in ω the half was going — the tangent at its last
/// point may already turn with the section point, while the orbits go on in ω. (The
/// tangency is the section's, not the orbits': their period, size and multipliers go on
/// smoothly through it.) `None` if the half did not end there or the orbit cannot be
/// brought onto the new section.
pub fn past_tangency<M: Fn(f64) -> Filippov<FullPolar, 5> + Copy + Sync>(
    problem: &Periodic<FullPolar, 5, M>,
    half: &Branch,
    tangency: usize,
    settings: &Settings,
) -> Option<Seed<Kind>> {
    if !matches!(half.stop, crate::continuation::StopReason::Boundary { index, .. } if index == tangency)
    {
        return None;
    }
    let (last, before) = match &half.points[..] {
        [.., before, last] => (last, before),
        _ => return None,
    };
    let mut switched = Periodic::new(problem.make, (4, SWITCHED_SECTION), problem.opts);
    switched.upward_section = true;
    let z0 = SVector::<f64, 5>::from_iterator(last.u.iter().take(5).copied());
    let start = super::junction::onto_section(&switched, z0, last.u[5], last.lambda, settings)?;
    let n = start.u.len();
    let mut tangent = DVector::zeros(n + 1);
    tangent[n] = (last.lambda - before.lambda).signum();
    Some(Seed {
        kind: SWITCHED,
        start: Start {
            u: start.u,
            lambda: start.lambda,
            tangent,
        },
        both_ways: false,
        notes: vec![],
    })
}
