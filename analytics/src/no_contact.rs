//! Section 7.2: equilibria without contact — the whirl speed Ω_e, the forward-whirl branch
//! e2 and the points where it starts (the pitchfork c at ω_c and its two limiting cases)
//! and where it touches the wall (the point f at ω_f).
//!
//! All follow from the Whirl Model (7.4) with ṙ = r̈ = Ω̇ = 0 and F_bN = F_bT = 0:
//! the tangential equation gives Ω_e (7.5), the radial one
//! k + ψ1 − m_f ω²/4 + m_f ω Ω_e − m_a Ω_e² = 0 (7.8), which with Ω_e inserted is
//! k + B1 r_e² = (ω²/4) (c² m_f + (D + B2 r_e²)² m) / (c + D + B2 r_e²)²,
//! linear in ω²: solving it for ω gives the speed at which e2 has a given radius. ω_c is
//! that speed at r_e = 0, ω_f at r_e = R_c. Speeds are returned as the positive root.

use crate::WhirlParameters;
use crate::error::{Undefined, positive, sqrt_of};

/// Whirl speed Ω_e of an equilibrium without contact of radius r_e at rotor speed ω,
/// eq. (7.5): Ω_e = (D + B2 r_e²) / (c + D + B2 r_e²) · ω/2.
///
/// Assumptions: none beyond no contact (r_e < R_c); holds for the trivial branch (as the
/// limit r_e → 0) and for e2. Undefined if c + D + B2 r_e² ≤ 0.
pub fn omega_e(p: &WhirlParameters, r_e: f64, omega: f64) -> Result<f64, Undefined> {
    // sympy: begin omega_e
    let psi2 = p.b2 * r_e.powi(2);
    let damping = positive(p.c + p.d + psi2, "c + D + B2 r_e^2")?;
    let whirl = (p.d + psi2) / damping * omega / 2.0;
    // sympy: end whirl
    Ok(whirl)
}

/// Rotor speed ω > 0 at which the no-contact branch e2 has radius r_e: eq. (7.8) with
/// (7.5) inserted, solved for ω,
/// ω² = 4 (k + B1 r_e²) (c + D + B2 r_e²)² / (c² m_f + (D + B2 r_e²)² m).
///
/// Assumptions: no contact (r_e ≤ R_c). With B2 = 0 and B1 > 0 the branch is monotone
/// (supercritical pitchfork), so this is the inverse of r_e(ω). Undefined if
/// c² m_f + (D + B2 r_e²)² m ≤ 0 or k + B1 r_e² < 0.
pub fn omega_e2(p: &WhirlParameters, r_e: f64) -> Result<f64, Undefined> {
    // sympy: begin omega_e2
    let psi1 = p.b1 * r_e.powi(2);
    let d2 = p.d + p.b2 * r_e.powi(2);
    let inertia = positive(
        p.c.powi(2) * p.m_f + d2.powi(2) * p.m,
        "c^2 m_f + (D + B2 r_e^2)^2 m",
    )?;
    let omega2 = 4.0 * (p.k + psi1) * (p.c + d2).powi(2) / inertia;
    let omega = sqrt_of(omega2, "omega^2 of (7.8)")?;
    // sympy: end omega
    Ok(omega)
}

/// Critical speed ω_c of the pitchfork c where the trivial branch e1 loses stability and
/// e2 starts, eq. (7.9): ω_c² = 4 k (c + D)² / (c² m_f + D² m).
///
/// Assumptions: none (B1 and B2 drop out at r_e = 0). It is [`omega_e2`] at r_e = 0.
/// Undefined if c² m_f + D² m ≤ 0 or k < 0.
pub fn omega_c(p: &WhirlParameters) -> Result<f64, Undefined> {
    // sympy: begin omega_c
    let omega = omega_e2(p, 0.0)?;
    // sympy: end omega
    Ok(omega)
}

/// Limiting case (a) of ω_c, eq. (7.13): ω_c,a = 2 √(k / m_f).
///
/// Assumptions: c > 0 and D = B2 = 0 (a frictionless fluid); the D, B2 and c of `p` are
/// not used. It is [`omega_c`] at D = 0. Undefined if m_f ≤ 0 or k < 0.
pub fn omega_ca(p: &WhirlParameters) -> Result<f64, Undefined> {
    // sympy: begin omega_ca
    let omega = 2.0 * sqrt_of(p.k / positive(p.m_f, "m_f")?, "k / m_f")?;
    // sympy: end omega
    Ok(omega)
}

/// Limiting case (b) of ω_c, eq. (7.17): ω_c,b = 2 √(k / m).
///
/// Assumptions: c = 0 and D > 0 (fluid damping only); the c, D and B2 of `p` are not
/// used. It is [`omega_c`] at c = 0. Undefined if m ≤ 0 or k < 0.
pub fn omega_cb(p: &WhirlParameters) -> Result<f64, Undefined> {
    // sympy: begin omega_cb
    let omega = 2.0 * sqrt_of(p.k / positive(p.m, "m")?, "k / m")?;
    // sympy: end omega
    Ok(omega)
}

/// Speed ω_f of the point f where the no-contact branch e2 reaches the wall, r_e = R_c.
/// The paper names the point (Section 7.4, Fig. 6) but gives no formula; this is (7.8)
/// with (7.5) at r_e = R_c, solved for ω:
/// ω_f² = 4 (k + B1 R_c²) (c + D + B2 R_c²)² / (c² m_f + (D + B2 R_c²)² m).
///
/// Assumptions: none beyond the model; with B2 = 0 it is (7.31) solved for ω. Undefined
/// if c² m_f + (D + B2 R_c²)² m ≤ 0 or k + B1 R_c² < 0.
pub fn omega_f(p: &WhirlParameters) -> Result<f64, Undefined> {
    // sympy: begin omega_f
    let omega = omega_e2(p, p.r_c)?;
    // sympy: end omega
    Ok(omega)
}
