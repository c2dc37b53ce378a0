//! The Filippov system built on a [`Form`]: the vector field of each mode, the switching
//! surfaces of each mode, and the rules that decide the next mode at a boundary.
//!
//! This is the project's own treatment of the set-valued friction laws; no ODE crate offers
//! it. Two policies share everything but the rules at the boundaries:
//!
//! * [`Policy::Exact`] — Filippov's convex method in its mechanical form. At w = 0 the bit
//!   *sticks* while the torque that friction must balance lies in [−T_0, T_0]; at v_rel = 0
//!   in contact the rotor *rolls* while |F_bT| ≤ μ_b F_bN. Both are sliding modes whose
//!   friction is the value that keeps the relative velocity's rate at zero. Because every
//!   acceleration is affine in the pair (T_f, F_bT), that value solves a 1×1 or 2×2 linear
//!   system (the 2×2 case is stick and rolling at once, w = 0 and Ω = 0), and whether a
//!   trajectory that reaches a boundary crosses it or slides along it is decided by
//!   enumerating the few candidate states (stick or slip either way, per contact at zero)
//!   and keeping the consistent one. A trajectory that reaches a sliding surface from
//!   both sides therefore slides: it never chatters.
//! * [`Policy::Switch`] — the switch model of Leine et al. (Nonlinear Dyn. 16, 1998): a band
//!   |v| < η in which the sticking friction is imposed while it is within its bound, and the
//!   bound is applied otherwise. Its boundaries are the band edges, crossed transversally.
//!
//! A mode's field is defined on the whole state space, not only on its region: the slip law
//! is written with the mode's sign, and a sliding field solves its closure at every state.
//! That is what lets event location overshoot a boundary, and what makes the sliding field
//! keep its relative velocity constant to first order, so that the variational equations
//! stay on the sliding manifold after the saltation matrix has collapsed onto it.

use super::mode::{ContactId, Friction, Mode, Surface, SurfaceKind, Surfaces, Wall};
use crate::model::coefs::{Coef, Mixed};
use crate::model::{Closure, Coefs, Form, Scalar, Sign, forces};
use nalgebra::SVector;
use num_dual::{DualSVec64, jacobian};

/// How the set-valued friction is treated.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case", tag = "mode")]
pub enum Policy {
    /// Event-driven Filippov treatment: sliding modes on w = 0 and v_rel = 0.
    Exact,
    /// The switch model with band half-width η.
    Switch { eta: f64 },
}

/// Speeds at or below this magnitude count as exactly zero when a mode is first chosen.
const ZERO_SPEED: f64 = 1e-13;

/// A Filippov system: a form and a policy for its discontinuities.
#[derive(Clone, Copy, Debug)]
pub struct Filippov<F, const N: usize> {
    pub form: F,
    pub policy: Policy,
}

impl<F: Form<N>, const N: usize> Filippov<F, N> {
    /// The exact treatment.
    pub fn exact(form: F) -> Self {
        Filippov {
            form,
            policy: Policy::Exact,
        }
    }

    /// The switch model with band half-width `eta`.
    pub fn switch(form: F, eta: f64) -> Self {
        Filippov {
            form,
            policy: Policy::Switch { eta },
        }
    }

    fn eta(&self) -> f64 {
        match self.policy {
            Policy::Exact => 0.0,
            Policy::Switch { eta } => eta,
        }
    }

    /// The relative velocity of a contact: w (bit) or v_rel (wall).
    pub fn relative_velocity<D: Scalar>(&self, c: ContactId, z: &SVector<D, N>) -> D {
        self.relative_velocity_in(&self.form.coefs(), c, z)
    }

    /// [`Filippov::relative_velocity`] with the parameters `p`.
    pub fn relative_velocity_in<P: Coef, D: Mixed<P>>(
        &self,
        p: &Coefs<P>,
        c: ContactId,
        z: &SVector<D, N>,
    ) -> D {
        match c {
            ContactId::Bit => self.form.rotor_speed_in(p, z),
            ContactId::Wall => self.form.slip_velocity_in(p, z),
        }
    }

    /// The friction bound at zero relative velocity: T_0 (6.5) or μ_b F_bN (6.3).
    pub fn bound<D: Scalar>(&self, c: ContactId, z: &SVector<D, N>) -> D {
        self.bound_in(&self.form.coefs(), c, z)
    }

    fn bound_in<P: Coef, D: Mixed<P>>(&self, p: &Coefs<P>, c: ContactId, z: &SVector<D, N>) -> D {
        match c {
            ContactId::Bit => D::lift(p.t0),
            ContactId::Wall => forces::normal_force(p, self.form.radius(z)) * p.mu_b,
        }
    }

    /// The friction values of a mode at a state, solving the sliding closures.
    pub fn closure<D: Scalar>(&self, mode: Mode, z: &SVector<D, N>) -> Closure<D> {
        self.closure_in(&self.form.coefs(), mode, z)
    }

    /// [`Filippov::closure`] with the parameters `p`: the sliding closure's friction values
    /// then carry their derivatives in `p` (the equivalent T_f and F_bT move with T0, k_b,
    /// ω, … as the condition that holds the relative velocity at zero does).
    pub fn closure_in<P: Coef, D: Mixed<P>>(
        &self,
        p: &Coefs<P>,
        mode: Mode,
        z: &SVector<D, N>,
    ) -> Closure<D> {
        let mut cl = Closure {
            contact: mode.in_contact(),
            t_f: D::zero(),
            f_bt: D::zero(),
        };
        let mut sticking = [false; 2];
        if let Some(f) = mode.bit {
            match f {
                Friction::Slipping(s) => {
                    cl.t_f = forces::bit_slip_friction(p, self.form.rotor_speed_in(p, z), s)
                }
                Friction::Saturated(s) => cl.t_f = D::lift(p.t0 * s.value()),
                Friction::Sticking => sticking[0] = true,
            }
        }
        if let Some(Wall::Contact(f)) = mode.wall {
            let f_bn = forces::normal_force(p, self.form.radius(z));
            match f {
                Friction::Slipping(s) => cl.f_bt = forces::wall_slip_friction(p, f_bn, s),
                Friction::Saturated(s) => cl.f_bt = f_bn * (p.mu_b * s.value()),
                Friction::Sticking => sticking[1] = true,
            }
        }
        if sticking != [false; 2] {
            self.solve_sticking(p, z, &mut cl, sticking);
        }
        cl
    }

    /// Solve for the sticking friction values: (ẇ, v̇_rel) = g0 + W λ is affine in the
    /// friction values, so W is read off two unit perturbations and W λ = −g0 solved.
    fn solve_sticking<P: Coef, D: Mixed<P>>(
        &self,
        p: &Coefs<P>,
        z: &SVector<D, N>,
        cl: &mut Closure<D>,
        sticking: [bool; 2],
    ) {
        let rates = |c: &Closure<D>| {
            self.form
                .slip_rates_in(p, z, &self.form.derivative_in(p, z, c))
        };
        let g0 = rates(cl);
        let column = |i: usize| {
            let mut c = *cl;
            if i == 0 {
                c.t_f += D::one();
            } else {
                c.f_bt += D::one();
            }
            let g = rates(&c);
            [g[0] - g0[0], g[1] - g0[1]]
        };
        match sticking {
            [true, false] => cl.t_f -= g0[0] / column(0)[0],
            [false, true] => cl.f_bt -= g0[1] / column(1)[1],
            _ => {
                let (c0, c1) = (column(0), column(1));
                let det = c0[0] * c1[1] - c1[0] * c0[1];
                cl.t_f -= (g0[0] * c1[1] - c1[0] * g0[1]) / det;
                cl.f_bt -= (c0[0] * g0[1] - g0[0] * c0[1]) / det;
            }
        }
    }

    /// The vector field of a mode.
    pub fn field<D: Scalar>(&self, mode: Mode, z: &SVector<D, N>) -> SVector<D, N> {
        self.field_in(&self.form.coefs(), mode, z)
    }

    /// The vector field of a mode with the parameters `p`.
    pub fn field_in<P: Coef, D: Mixed<P>>(
        &self,
        p: &Coefs<P>,
        mode: Mode,
        z: &SVector<D, N>,
    ) -> SVector<D, N> {
        self.form.derivative_in(p, z, &self.closure_in(p, mode, z))
    }

    /// The switching surfaces of a mode.
    pub fn surfaces(&self, mode: Mode) -> Surfaces {
        let mut out = Surfaces::new();
        let mut friction = |contact, f: Friction| {
            let kinds: &[SurfaceKind] = match f {
                Friction::Slipping(_) => &[SurfaceKind::SlipZero],
                Friction::Sticking => &[
                    SurfaceKind::StickLimit(Sign::Pos),
                    SurfaceKind::StickLimit(Sign::Neg),
                ],
                Friction::Saturated(_) => &[SurfaceKind::BandEdge, SurfaceKind::Unsaturate],
            };
            for &kind in kinds {
                out.push(Surface { contact, kind });
            }
        };
        if let Some(f) = mode.bit {
            friction(ContactId::Bit, f);
        }
        if let Some(w) = mode.wall {
            if let Wall::Contact(f) = w {
                friction(ContactId::Wall, f);
            }
            out.push(Surface {
                contact: ContactId::Wall,
                kind: SurfaceKind::Gap,
            });
        }
        out
    }

    /// The value h(z) of a surface of `mode`: positive inside the mode, zero on the surface.
    pub fn surface_value<D: Scalar>(&self, mode: Mode, s: Surface, z: &SVector<D, N>) -> D {
        self.surface_value_in(&self.form.coefs(), mode, s, z)
    }

    /// [`Filippov::surface_value`] with the parameters `p` (a surface moves with them:
    /// w = 0 with ω, r = R_c with R and R_b, the stick limit with T0 and the closure).
    pub fn surface_value_in<P: Coef, D: Mixed<P>>(
        &self,
        p: &Coefs<P>,
        mode: Mode,
        s: Surface,
        z: &SVector<D, N>,
    ) -> D {
        let c = s.contact;
        let friction_value = |cl: Closure<D>| match c {
            ContactId::Bit => cl.t_f,
            ContactId::Wall => cl.f_bt,
        };
        match (s.kind, mode.friction(c)) {
            (SurfaceKind::Gap, _) => {
                let gap = self.form.radius(z) - p.clearance();
                if mode.in_contact() { gap } else { -gap }
            }
            (SurfaceKind::SlipZero, Some(Friction::Slipping(sg))) => {
                self.relative_velocity_in(p, c, z) * sg.value() - self.eta()
            }
            (SurfaceKind::StickLimit(sg), _) => {
                self.bound_in(p, c, z) - friction_value(self.closure_in(p, mode, z)) * sg.value()
            }
            (SurfaceKind::BandEdge, Some(Friction::Saturated(sg))) => {
                self.relative_velocity_in(p, c, z) * sg.value() + self.eta()
            }
            (SurfaceKind::Unsaturate, Some(Friction::Saturated(sg))) => {
                let held = friction_value(self.closure_in(p, mode.with(c, Friction::Sticking), z));
                held * sg.value() - self.bound_in(p, c, z)
            }
            _ => unreachable!("surface {s:?} is not a surface of mode {mode:?}"),
        }
    }

    /// ∇h of a surface of `mode` at z (forward-mode AD of [`Filippov::surface_value`]):
    /// the normal of the saltation matrix and of the event time's derivative.
    pub fn surface_gradient(&self, mode: Mode, s: Surface, z: &SVector<f64, N>) -> SVector<f64, N> {
        let (_, g) = jacobian(
            |zd: SVector<DualSVec64<N>, N>| {
                SVector::<_, 1>::from([self.surface_value(mode, s, &zd)])
            },
            z,
        );
        g.transpose()
    }

    /// The mode a trajectory of a form enters when it starts at `z`.
    pub fn initial_mode(&self, z: &SVector<f64, N>) -> Mode {
        let contacts = F::CONTACTS;
        let eta = self.eta().max(ZERO_SPEED);
        let mut free = Free::default();
        let mut slip_or_free = |c: ContactId| {
            let v = self.relative_velocity(c, z);
            if v.abs() > eta {
                Friction::Slipping(Sign::of(v))
            } else {
                free.push(c);
                Friction::Sticking
            }
        };
        let bit = contacts.bit.then(|| slip_or_free(ContactId::Bit));
        let wall = contacts.wall.then(|| {
            if self.form.radius(z) > self.form.params().clearance() {
                Wall::Contact(slip_or_free(ContactId::Wall))
            } else {
                Wall::Free
            }
        });
        self.settle(Mode { bit, wall }, free, z, None)
    }

    /// The mode after reaching surface `s` of `mode` at `z`.
    pub fn transition(&self, mode: Mode, s: Surface, z: &SVector<f64, N>) -> Mode {
        self.transition_excluding(mode, s, z, None)
    }

    /// The mode after returning to surface `s` of `mode` at `z` at once: an excursion into
    /// `mode` too short to resolve (a backward slip whose depth, ∝ its initial rate², is
    /// below rounding) is over, so `mode` itself is not a candidate.
    pub fn transition_back(&self, mode: Mode, s: Surface, z: &SVector<f64, N>) -> Mode {
        self.transition_excluding(mode, s, z, Some(mode))
    }

    fn transition_excluding(
        &self,
        mode: Mode,
        s: Surface,
        z: &SVector<f64, N>,
        exclude: Option<Mode>,
    ) -> Mode {
        let c = s.contact;
        let mut next = mode;
        let mut free = Free::default();
        match (s.kind, mode.friction(c)) {
            (SurfaceKind::Gap, _) if mode.in_contact() => next.wall = Some(Wall::Free),
            (SurfaceKind::Gap, _) => {
                let v = self.relative_velocity(c, z);
                if v.abs() > self.eta().max(ZERO_SPEED) {
                    next = next.with(c, Friction::Slipping(Sign::of(v)));
                } else {
                    next = next.with(c, Friction::Sticking);
                    free.push(c);
                }
            }
            (SurfaceKind::SlipZero, _) => free.push(c),
            (SurfaceKind::StickLimit(sg), _) => {
                let out = match self.policy {
                    Policy::Exact => Friction::Slipping(sg.flip()),
                    Policy::Switch { .. } => Friction::Saturated(sg),
                };
                next = next.with(c, out);
            }
            (SurfaceKind::Unsaturate, _) => next = next.with(c, Friction::Sticking),
            (SurfaceKind::BandEdge, Some(Friction::Saturated(sg))) => {
                next = next.with(c, Friction::Slipping(sg.flip()));
            }
            _ => unreachable!("surface {s:?} is not a surface of mode {mode:?}"),
        }
        for other in [ContactId::Bit, ContactId::Wall] {
            let at_zero = matches!(
                next.friction(other),
                Some(Friction::Sticking | Friction::Saturated(_))
            );
            if other != c && at_zero {
                free.push(other);
            }
        }
        self.settle(next, free, z, exclude)
    }

    /// Choose the friction states of the contacts in `free` (all at zero relative velocity,
    /// or inside the band) so that the mode is consistent: a sticking contact needs no more
    /// than its bound, a slipping one accelerates into its own side. The candidates are few
    /// (three per contact), so they are enumerated; stick is tried first. Where rounding
    /// leaves no candidate exactly consistent, the least violating one is taken. The mode
    /// `exclude` is not a candidate.
    fn settle(&self, mode: Mode, free: Free, z: &SVector<f64, N>, exclude: Option<Mode>) -> Mode {
        let free = free.as_slice();
        if free.is_empty() {
            return mode;
        }
        let options = |s: Sign| match self.policy {
            Policy::Exact => Friction::Slipping(s),
            Policy::Switch { .. } => Friction::Saturated(s.flip()),
        };
        let choices = [Friction::Sticking, options(Sign::Pos), options(Sign::Neg)];
        let combos = 3usize.pow(free.len() as u32);
        let mut best = (f64::INFINITY, mode);
        for k in 0..combos {
            let mut m = mode;
            let mut code = k;
            for &c in free {
                m = m.with(c, choices[code % 3]);
                code /= 3;
            }
            if Some(m) == exclude {
                continue;
            }
            let v = self.violation(m, free, z);
            if v == 0.0 {
                return m;
            }
            if v < best.0 {
                best = (v, m);
            }
        }
        best.1
    }

    /// How far `mode` is from consistent for the contacts in `free` (0 when consistent).
    fn violation(&self, mode: Mode, free: &[ContactId], z: &SVector<f64, N>) -> f64 {
        let cl = self.closure(mode, z);
        let rates = self.form.slip_rates(z, &self.form.derivative(z, &cl));
        free.iter()
            .map(|&c| {
                let (lambda, rate) = match c {
                    ContactId::Bit => (cl.t_f, rates[0]),
                    ContactId::Wall => (cl.f_bt, rates[1]),
                };
                match mode.friction(c) {
                    Some(Friction::Sticking) => {
                        let b = self.bound(c, z);
                        (lambda.abs() - b * (1.0 + 1e-12)).max(0.0)
                    }
                    Some(Friction::Slipping(s)) | Some(Friction::Saturated(s)) => {
                        let side = match self.policy {
                            Policy::Exact => s,
                            Policy::Switch { .. } => s.flip(),
                        };
                        (-side.value() * rate).max(0.0)
                    }
                    None => 0.0,
                }
            })
            .sum()
    }

    /// Put a starting state on the sliding surface of its mode (see [`Self::project`]).
    pub fn project_initial(&self, mode: Mode, z: &mut SVector<f64, N>) {
        if self.policy == Policy::Exact && mode.stick() {
            self.form.project_stick(z);
        }
    }

    /// Put the state on the sliding surface the new mode slides on, where that is a linear
    /// condition (stick: w = 0 exactly). Only for the exact policy.
    pub fn project(&self, old: Mode, new: Mode, z: &mut SVector<f64, N>) {
        if self.policy == Policy::Exact && new.stick() && !old.stick() {
            self.form.project_stick(z);
        }
    }
}

/// The contacts whose friction state is to be chosen (at most two).
#[derive(Clone, Copy, Debug, Default)]
struct Free {
    items: [Option<ContactId>; 2],
}

impl Free {
    fn push(&mut self, c: ContactId) {
        if self.items.contains(&Some(c)) {
            return;
        }
        let slot = self
            .items
            .iter_mut()
            .find(|s| s.is_none())
            .expect("two contacts at most");
        *slot = Some(c);
    }
    fn as_slice(&self) -> &[ContactId] {
        // Safe representation as a slice: collect into a fixed array of the set ones.
        let n = self.items.iter().filter(|s| s.is_some()).count();
        match (n, self.items) {
            (0, _) => &[],
            (1, [Some(ContactId::Bit), _]) | (1, [_, Some(ContactId::Bit)]) => &[ContactId::Bit],
            (1, _) => &[ContactId::Wall],
            (_, [Some(ContactId::Bit), _]) => &[ContactId::Bit, ContactId::Wall],
            _ => &[ContactId::Wall, ContactId::Bit],
        }
    }
}
