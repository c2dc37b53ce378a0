//! Force laws of the model as small pure functions: fluid (5.1, 6.7–6.8), wall contact
//! (6.1–6.4, 6.6) and bit friction (6.5).
//!
//! Every function is generic over [`Scalar`], parameters included (a [`Coefs`]), so that the
//! same code gives values (f64) and forward-mode derivatives (num-dual) in the state and in
//! any parameter. None of them tests which side of a switching
//! boundary the state is on: that is the job of the mode (see `dynamics`). A mode fixes the
//! slip direction and whether the rotor is in contact, and the force law of that mode is then
//! a smooth function that extends a little past its boundary, which is what event location
//! and saltation matrices need.

use super::Coefs;
use super::coefs::{Coef, Mixed};
use num_dual::DualNum;

/// A real number or a dual number carrying derivatives: what every model function takes.
pub trait Scalar: DualNum<Primitive = f64> + Copy {}
impl<T: DualNum<Primitive = f64> + Copy> Scalar for T {}

/// The side of a switching boundary: the sign of a relative velocity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Sign {
    Pos,
    Neg,
}

impl Sign {
    /// +1 or −1.
    pub fn value(self) -> f64 {
        match self {
            Sign::Pos => 1.0,
            Sign::Neg => -1.0,
        }
    }
    /// The sign of `x` (zero counts as positive).
    pub fn of(x: f64) -> Sign {
        if x < 0.0 { Sign::Neg } else { Sign::Pos }
    }
    /// The other side.
    pub fn flip(self) -> Sign {
        match self {
            Sign::Pos => Sign::Neg,
            Sign::Neg => Sign::Pos,
        }
    }
}

/// Nonlinear fluid stiffness ψ1 = B_1 r² (5.3), from r² directly.
pub fn psi1<P: Coef, D: Mixed<P>>(p: &Coefs<P>, r2: D) -> D {
    r2 * p.b1
}

/// Nonlinear fluid damping ψ2 = B_2 r² (5.3), from r² directly.
pub fn psi2<P: Coef, D: Mixed<P>>(p: &Coefs<P>, r2: D) -> D {
    r2 * p.b2
}

/// Normal wall force F_bN = k_b (r − R_c) (6.1), in a contact mode.
pub fn normal_force<P: Coef, D: Mixed<P>>(p: &Coefs<P>, r: D) -> D {
    (r - p.clearance()) * p.k_b
}

/// Slipping wall friction F_bT = −μ_b sign(v_rel) F_bN (6.2), on the slip side `side`.
pub fn wall_slip_friction<P: Coef, D: Mixed<P>>(p: &Coefs<P>, f_bn: D, side: Sign) -> D {
    // P · f64 first: with P = f64 one scalar product, not two products of duals.
    f_bn * (p.mu_b * -side.value())
}

/// Bit friction while slipping on side `side` (6.5): T_f = −s T_0 / (1 + δ s w).
///
/// On its own side (s w > 0) this is −sign(w) T_0 / (1 + δ|w|); written with s instead of
/// sign(w) it is smooth across w = 0, as a mode's vector field must be.
pub fn bit_slip_friction<P: Coef, D: Mixed<P>>(p: &Coefs<P>, w: D, side: Sign) -> D {
    let s = side.value();
    (w * (p.delta * s) + 1.0).recip() * (p.t0 * -s)
}

/// Rotor–wall contact torque T_b = F_bT R (6.6).
pub fn contact_torque<P: Coef, D: Mixed<P>>(p: &Coefs<P>, f_bt: D) -> D {
    f_bt * p.r
}

/// Lateral accelerations (r̈, Ω̇) of the polar form (9.1), with rotor speed w, normal force
/// F_bN and tangential force F_bT given.
pub fn lateral_polar<P: Coef, D: Mixed<P>>(
    p: &Coefs<P>,
    [r, rd, om]: [D; 3],
    w: D,
    f_bn: D,
    f_bt: D,
) -> (D, D) {
    let r2 = r * r;
    let damp = psi2(p, r2) + p.c + p.d;
    let stiff = psi1(p, r2) + p.k - w * w * (p.m_f / 4.0) + w * om * p.m_f;
    let m_a = p.m_a();
    let r_dd = om * om * r + (-(damp * rd) - stiff * r - f_bn) / m_a;
    let rhs = w * rd * p.m_f + (psi2(p, r2) + p.d) * w * r * 0.5 + f_bt - damp * om * r;
    let om_d = rhs / (r * m_a) - rd * om * 2.0 / r;
    (r_dd, om_d)
}

/// Fluid torque on the rotor in polar form, T_d = −F_fα r (6.8) with F_fα of (6.7):
/// T_d = r [ m_f (Ω̇ r + 2 ṙ Ω − w ṙ) + (Ω − w/2)(D + ψ2) r ].
pub fn fluid_torque_polar<P: Coef, D: Mixed<P>>(
    p: &Coefs<P>,
    [r, rd, om]: [D; 3],
    om_d: D,
    w: D,
) -> D {
    let r2 = r * r;
    r * ((om_d * r + rd * om * 2.0 - w * rd) * p.m_f + (om - w * 0.5) * (psi2(p, r2) + p.d) * r)
}

/// Contact forces in stationary coordinates (6.4): F_bx = (−F_bT y − F_bN x)/r,
/// F_by = (F_bT x − F_bN y)/r.
pub fn contact_forces_xy<D: Scalar>(x: D, y: D, r: D, f_bn: D, f_bt: D) -> (D, D) {
    ((-(f_bt * y) - f_bn * x) / r, (f_bt * x - f_bn * y) / r)
}

/// Lateral accelerations (ẍ, ÿ) of the stationary form (9.1 restated in x, y), with the
/// contact forces (F_bx, F_by) given.
pub fn lateral_stationary<P: Coef, D: Mixed<P>>(
    p: &Coefs<P>,
    [x, y, xd, yd]: [D; 4],
    w: D,
    (f_bx, f_by): (D, D),
) -> (D, D) {
    let r2 = x * x + y * y;
    let damp = psi2(p, r2) + p.c + p.d;
    let stiff = psi1(p, r2) + p.k - w * w * (p.m_f / 4.0);
    let cross = w * 0.5 * (psi2(p, r2) + p.d);
    let m_a = p.m_a();
    let xdd = (-(damp * xd) - w * yd * p.m_f - stiff * x - cross * y + f_bx) / m_a;
    let ydd = (-(damp * yd) + w * xd * p.m_f - stiff * y + cross * x + f_by) / m_a;
    (xdd, ydd)
}

/// Fluid force (F_fx, F_fy) of (5.1) with ω replaced by the rotor speed w (6.7).
pub fn fluid_force_xy<P: Coef, D: Mixed<P>>(
    p: &Coefs<P>,
    [x, y, xd, yd]: [D; 4],
    [xdd, ydd]: [D; 2],
    w: D,
) -> (D, D) {
    let r2 = x * x + y * y;
    let damp = psi2(p, r2) + p.d;
    let stiff = w * w * (p.m_f / 4.0) - psi1(p, r2);
    let cross = w * 0.5 * damp;
    let f_fx = -(xdd * p.m_f) - damp * xd - w * yd * p.m_f + stiff * x - cross * y;
    let f_fy = -(ydd * p.m_f) - damp * yd + w * xd * p.m_f + stiff * y + cross * x;
    (f_fx, f_fy)
}

/// Fluid torque on the rotor in stationary form, T_d = y F_fx − x F_fy (= −F_fα r, 6.8).
pub fn fluid_torque_xy<D: Scalar>(x: D, y: D, (f_fx, f_fy): (D, D)) -> D {
    y * f_fx - x * f_fy
}

/// Torsional acceleration φ̈ = (−k_φ φ + T_f + T_b + T_d) / J (9.1, third line).
pub fn torsion<P: Coef, D: Mixed<P>>(p: &Coefs<P>, phi: D, t_f: D, t_b: D, t_d: D) -> D {
    (-(phi * p.k_phi) + t_f + t_b + t_d) / p.j
}
