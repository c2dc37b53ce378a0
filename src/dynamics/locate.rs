//! The event locator: which switching surface of the mode a step reached first, and when.
//!
//! The model is a Filippov system (paper, Appendix A, eq. 10.1): the vector field changes
//! on the switching boundaries of `model/stick-slip-whirl.md`, "The non-smooth structure" —
//! the gap r = R_c, the slip velocity v_rel = Ω r + w R = 0 (6.2), the rotor speed w = 0,
//! and the exits from the sliding modes (stick, pure rolling) where the friction that holds
//! them reaches its bound. Each is a surface h(z) = 0 of [`Filippov::surface_value`], with
//! h > 0 inside the mode. No ODE crate handles sliding modes and saltation matrices, so this
//! locator is the project's own craft, in four pieces:
//!
//! * the watch list ([`Watch`]): the surfaces of the mode, their values at the step start,
//!   and whether each is armed (seen strictly inside the mode);
//! * the first-crossing search ([`Watch::first_crossing`]) on the step's dense output
//!   h(z(θ)), θ ∈ [0, 1]: a sign change at θ = 1/3, 2/3 or 1, bracketed by
//!   [`bracket_root`];
//! * the hidden-dip search ([`hidden_dip`]): two crossings within one third of a step (a
//!   grazing contact), which no sign check at the samples sees;
//! * the refinement ([`refine`]) of the event time on the Runge–Kutta solution itself.
//!
//! The dense output is only of order 4, so a root of h(interpolant) is off the root of
//! h(numerical solution) by about the local error. Re-taking the step from its start with
//! the shortened size and correcting that size by Newton (dh/dt = ∇h·f at the end point)
//! puts the event on the 5th-order solution, with |h| at the level of rounding and the
//! event time accurate to a few ulps; the event time is then off the exact one by the
//! method's local error, O(h⁶) for the 5th-order Dormand–Prince solution.
//!
//! The searches take the surface values as a function of (surface, θ), so they are tested
//! on value functions with known roots (tests/locate.rs); [`Watch::locate`] binds them to a
//! [`Dp5`] step of a [`Filippov`] system, which is what the driver in `integrate` calls.

use super::filippov::Filippov;
use super::mode::{Mode, Surface};
use super::rk::{Dp5, Tangent};
use crate::model::Form;
use nalgebra::SVector;

/// Room for the surfaces of one mode (both contacts sticking, and the gap: five).
const MAX_SURFACES: usize = 6;

/// The watch list: per surface of the mode, the value at the step start, and whether the
/// surface has been seen strictly inside the mode (a surface just crossed starts at ≈0 and
/// is not armed until the trajectory has moved off it, so it is not found again at once).
///
/// An unarmed surface that the trajectory leaves (`rate` = dh/dt > 0 at the start) is
/// still watched in the step that leaves it, through (h(θ) − h(0))/θ, which divides out
/// the root at θ = 0: a short excursion that returns within that one step — a
/// backward slip of 10⁻⁵ rad/s lasting 0.02 s right after a crossing near the edge of the
/// stick region — would otherwise go unseen, and the integration would go on in a mode
/// whose friction has the wrong sign.
#[derive(Clone, Copy, Debug)]
pub struct Watch {
    surfaces: [Option<Surface>; MAX_SURFACES],
    start: [f64; MAX_SURFACES],
    armed: [bool; MAX_SURFACES],
    rate: [f64; MAX_SURFACES],
}

/// A surface reached within a step, at θ of the step on its dense output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossing {
    pub surface: Surface,
    pub theta: f64,
    /// Whether the surface was armed (else it is the one just left, returned to).
    pub armed: bool,
}

/// A surface reached, with the step shortened to the event on the Runge–Kutta solution.
#[derive(Clone, Copy, Debug)]
pub struct Located<const N: usize, const K: usize> {
    pub surface: Surface,
    /// The event at t0 + θh.
    pub theta: f64,
    /// The state and tangent at the event (before any transition).
    pub z: SVector<f64, N>,
    pub tan: Tangent<N, K>,
    /// The root found is the start itself on an unarmed surface: the excursion that the
    /// surface was left for is too shallow to resolve (its depth, ∝ its initial rate², is
    /// below the rounding of the surface value), so it is over at once — the state returns
    /// to the surface now and goes on in another mode (see `Filippov::transition_back`).
    pub back: bool,
}

impl Watch {
    /// The watch list of `mode` at the start of its first step, from z.
    pub fn new<F: Form<N>, const N: usize>(
        sys: &Filippov<F, N>,
        mode: Mode,
        z: &SVector<f64, N>,
    ) -> Watch {
        Watch::of(
            sys.surfaces(mode).as_slice(),
            |s| sys.surface_value(mode, s, z),
            |s| sys.surface_gradient(mode, s, z).dot(&sys.field(mode, z)),
        )
    }

    /// The watch list of `surfaces` with the values h at the start and, asked only for
    /// the unarmed ones (h ≤ 0), the rates dh/dt there.
    pub fn of(
        surfaces: &[Surface],
        value: impl Fn(Surface) -> f64,
        rate: impl Fn(Surface) -> f64,
    ) -> Watch {
        let mut w = Watch {
            surfaces: [None; MAX_SURFACES],
            start: [0.0; MAX_SURFACES],
            armed: [false; MAX_SURFACES],
            rate: [0.0; MAX_SURFACES],
        };
        for (i, &s) in surfaces.iter().enumerate() {
            w.surfaces[i] = Some(s);
            w.start[i] = value(s);
            w.armed[i] = w.start[i] > 0.0;
            if !w.armed[i] {
                let rate = rate(s);
                if rate > 0.0 {
                    w.rate[i] = rate;
                }
            }
        }
        w
    }

    /// Move the start to the end of an accepted step at z.
    pub fn advance<F: Form<N>, const N: usize>(
        &mut self,
        sys: &Filippov<F, N>,
        mode: Mode,
        z: &SVector<f64, N>,
    ) {
        self.advance_to(|s| sys.surface_value(mode, s, z));
    }

    /// Move the start to the end of an accepted step, where the values are `value`: a
    /// surface with h > 0 there is armed, and none is left any more.
    pub fn advance_to(&mut self, value: impl Fn(Surface) -> f64) {
        for i in 0..MAX_SURFACES {
            if let Some(s) = self.surfaces[i] {
                self.start[i] = value(s);
                self.armed[i] |= self.start[i] > 0.0;
                self.rate[i] = 0.0;
            }
        }
    }

    /// The first surface reached within the step and the dense output's event time, with
    /// the state put on the step's [`Dp5`] solution by [`refine`]. `tan0` is the tangent
    /// at the start when one is carried.
    pub fn locate<F: Form<N>, const N: usize, const K: usize>(
        &self,
        sys: &Filippov<F, N>,
        mode: Mode,
        rk: &mut Dp5<N, K>,
        (z0, z1): (&SVector<f64, N>, &SVector<f64, N>),
        tan0: Option<&Tangent<N, K>>,
        h: f64,
    ) -> Option<Located<N, K>> {
        let dense = rk.interpolant(z0, z1, h);
        let crossing = self.first_crossing(h, |s, theta| {
            let z = if theta == 1.0 { *z1 } else { dense.at(theta) };
            sys.surface_value(mode, s, &z)
        })?;
        let mut step = Shortened {
            sys,
            mode,
            surface: crossing.surface,
            rk,
            z0,
            tan0,
            h,
            end: (*z0, Tangent::start()),
        };
        let theta = refine(crossing.theta, h, &mut step);
        Some(Located {
            surface: crossing.surface,
            theta,
            z: step.end.0,
            tan: step.end.1,
            back: theta == 0.0 && !crossing.armed,
        })
    }

    /// The earliest surface crossed within a step of size `h`, where `surface_value(s, θ)` is
    /// h_s on the step's dense output at θ ∈ (0, 1] (θ = 1 the step's end). Interior
    /// points θ = 1/3, 2/3 catch a surface that is crossed and re-crossed within one
    /// step; [`hidden_dip`] one touched between them. Of surfaces crossed at the same θ,
    /// the first in the list.
    pub fn first_crossing(
        &self,
        h: f64,
        surface_value: impl Fn(Surface, f64) -> f64,
    ) -> Option<Crossing> {
        const NODES: [f64; 3] = [1.0 / 3.0, 2.0 / 3.0, 1.0];
        let mut best: Option<(usize, f64)> = None;
        for i in 0..MAX_SURFACES {
            let Some(s) = self.surfaces[i] else {
                continue;
            };
            // Leaving an unarmed surface: watch (h(θ) − h(0))/θ, whose value at θ = 0 is
            // h·dh/dt (h(0) is zero to rounding: the state was put on the surface).
            let leaving = !self.armed[i] && self.rate[i] > 0.0;
            if !self.armed[i] && !leaving {
                continue;
            }
            let value = |theta: f64| {
                let v = surface_value(s, theta);
                if leaving {
                    (v - self.start[i]) / theta
                } else {
                    v
                }
            };
            let start = if leaving {
                h * self.rate[i]
            } else {
                self.start[i]
            };
            let mut samples = [(0.0, start); 4];
            let (mut crossed, mut sampled) = (None, 0);
            let (mut a, mut va) = samples[0];
            for (j, &b) in NODES.iter().enumerate() {
                sampled += 1;
                let vb = value(b);
                samples[j + 1] = (b, vb);
                if va > 0.0 && vb <= 0.0 {
                    // A root past the earliest so far need not be found.
                    if best.is_none_or(|(_, tb)| a < tb) {
                        crossed = Some(bracket_root(&value, (a, va), (b, vb)));
                    }
                    break;
                }
                (a, va) = (b, vb);
            }
            if crossed.is_none() && sampled == NODES.len() && samples[0].1 > 0.0 {
                crossed = hidden_dip(&value, &samples);
            }
            if let Some(root) = crossed
                && best.is_none_or(|(_, tb)| root < tb)
            {
                best = Some((i, root));
            }
        }
        best.map(|(i, theta)| Crossing {
            surface: self.surfaces[i].expect("watched surface"),
            theta,
            armed: self.armed[i],
        })
    }
}

/// A surface touched between the samples: the trajectory dips below it and comes back
/// within a third of a step (a grazing contact, where the penetration lasts a time of order
/// √depth). Where the smallest sample is not the step's end and is small against the
/// variation around it, the minimum of the surface value on the dense output is found by
/// golden-section search; if it is ≤ 0, the root before it is returned.
///
/// `samples` are (θ, value) at θ = 0, 1/3, 2/3, 1, all positive.
///
/// Missing such a dip is not a small error: the orbit then has no contact at all, and a
/// periodic branch that grazes the wall would never see its event structure change.
pub fn hidden_dip(value: &impl Fn(f64) -> f64, samples: &[(f64, f64); 4]) -> Option<f64> {
    let j = (0..3).min_by(|&a, &b| samples[a].1.total_cmp(&samples[b].1))?;
    if samples[3].1 <= samples[j].1 {
        return None; // still falling at the end of the step: the next step sees it
    }
    let (lo, hi) = (samples[j.saturating_sub(1)], samples[j + 1]);
    let spread = lo.1.max(hi.1) - samples[j].1;
    if samples[j].1 > spread {
        return None; // far from the surface for this step's curvature
    }
    if j == 0 && value(samples[1].0 / 64.0) >= samples[0].1 {
        return None; // moving away from the surface from the start (e.g. just after an event on it)
    }
    let g = golden_min(value, (lo.0, hi.0), 60, |g| {
        g.fc.min(g.fd) <= 0.0 || g.b - g.a < 1e-13
    });
    let (tm, vm) = if g.fc <= g.fd {
        (g.c, g.fc)
    } else {
        (g.d, g.fd)
    };
    (vm <= 0.0).then(|| bracket_root(value, lo, (tm, vm)))
}

/// The bracket [a, b] of a golden-section search with its inner points c < d and their
/// values.
#[derive(Clone, Copy, Debug)]
pub struct Golden {
    pub a: f64,
    pub b: f64,
    pub c: f64,
    pub fc: f64,
    pub d: f64,
    pub fd: f64,
}

/// Golden-section search for a minimum of `f` on [a, b]: at most `iterations` steps, each
/// keeping one inner point and its value (so one evaluation a step), stopped before a step
/// where `done` holds.
pub fn golden_min(
    f: &impl Fn(f64) -> f64,
    (a, b): (f64, f64),
    iterations: usize,
    done: impl Fn(&Golden) -> bool,
) -> Golden {
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let (c, d) = (b - ratio * (b - a), a + ratio * (b - a));
    let mut g = Golden {
        a,
        b,
        c,
        fc: f(c),
        d,
        fd: f(d),
    };
    for _ in 0..iterations {
        if done(&g) {
            break;
        }
        if g.fc < g.fd {
            (g.b, g.d, g.fd) = (g.d, g.c, g.fc);
            g.c = g.b - ratio * (g.b - g.a);
            g.fc = f(g.c);
        } else {
            (g.a, g.c, g.fc) = (g.c, g.d, g.fd);
            g.d = g.a + ratio * (g.b - g.a);
            g.fd = f(g.d);
        }
    }
    g
}

/// A root of `f` in [a, b] given f(a) > 0 ≥ f(b), by the Illinois variant of regula falsi.
/// Returns a point at or just past the root (where f ≤ 0 if the iteration ended there).
pub fn bracket_root(
    f: &impl Fn(f64) -> f64,
    (mut a, mut fa): (f64, f64),
    (mut b, mut fb): (f64, f64),
) -> f64 {
    let mut side = 0i8;
    for _ in 0..80 {
        if fb == 0.0 || b - a <= 1e-14 * b.abs().max(1e-3) {
            break;
        }
        let mut c = (a * fb - b * fa) / (fb - fa);
        if !(c > a && c < b) {
            c = 0.5 * (a + b);
        }
        let fc = f(c);
        if fc > 0.0 {
            (a, fa) = (c, fc);
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        } else {
            (b, fb) = (c, fc);
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        }
    }
    b
}

/// A step re-taken from its start with a fraction θ of its size, as [`refine`] sees it.
pub trait Restep {
    /// Re-take the step with size θh.
    fn restep(&mut self, theta: f64);
    /// The surface value h at the end of the re-taken step, and its rate dh/dt there.
    fn value_and_rate(&self) -> (f64, f64);
}

/// Newton's method on the step size: from the dense output's θ, re-step with θh until
/// h(z(θh)) = 0 on the stepper's own solution, correcting θ by −h/(h·dh/dt) (quadratic
/// convergence; at most 6 corrections, ending once one is below 4 ulps). Returns θ; the
/// stepper has last stepped with θh.
pub fn refine(theta: f64, h: f64, step: &mut impl Restep) -> f64 {
    let mut theta = theta;
    step.restep(theta);
    for _ in 0..6 {
        let (value, rate) = step.value_and_rate();
        if value == 0.0 || !(rate.is_finite() && rate != 0.0) {
            break;
        }
        let next = (theta - value / (rate * h)).clamp(0.0, 1.0);
        if next == theta {
            break;
        }
        let converged = (next - theta).abs() <= 4.0 * f64::EPSILON;
        theta = next;
        step.restep(theta);
        if converged {
            break;
        }
    }
    theta
}

/// A [`Dp5`] step from (z0, tan0) re-taken with a shortened size: its end state and
/// tangent, and the surface's value and rate (∇h·f at the end, the stepper's stage 7).
struct Shortened<'a, F, const N: usize, const K: usize> {
    sys: &'a Filippov<F, N>,
    mode: Mode,
    surface: Surface,
    rk: &'a mut Dp5<N, K>,
    z0: &'a SVector<f64, N>,
    tan0: Option<&'a Tangent<N, K>>,
    h: f64,
    end: (SVector<f64, N>, Tangent<N, K>),
}

impl<F: Form<N>, const N: usize, const K: usize> Restep for Shortened<'_, F, N, K> {
    fn restep(&mut self, theta: f64) {
        self.end = self
            .rk
            .step(self.sys, self.mode, self.z0, self.tan0, theta * self.h);
    }

    fn value_and_rate(&self) -> (f64, f64) {
        let (sys, z) = (self.sys, &self.end.0);
        let value = sys.surface_value(self.mode, self.surface, z);
        let rate = sys
            .surface_gradient(self.mode, self.surface, z)
            .dot(self.rk.end_derivative());
        (value, rate)
    }
}
