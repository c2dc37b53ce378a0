//! Section 7.3: equilibria with pure rolling over the wall (branch e4) — the rolling
//! radius r_p, the contact forces, and the speeds ω_b (the wall would stop pushing) and
//! ω_d (the wall can no longer supply the friction: the point d where e4 ends).
//!
//! Rolling means v_rel = Ω r + ω R = 0, so Ω_p = −R ω / r_p (7.18): the rotor whirls
//! backward. With ṙ = r̈ = Ω̇ = 0 the radial equation of (7.4) gives the normal force and
//! the tangential one the friction force the rolling needs (7.19, 7.20):
//! F_bN = m_a ω² R² / r − (k − m_f ω²/4 + B1 r²) r + m_f ω² R,
//! F_bT = −(c + D + B2 r²) ω R − (D + B2 r²) ω r / 2.
//! With a finite wall, F_bN = k_b (r_p − R_c) fixes r_p; with a stiff wall (k_b → ∞),
//! r_p = R_c and the two forces are (7.23) and (7.24). Rolling holds while F_bN > 0
//! (condition 2) and |F_bT| ≤ μ_b F_bN (condition 3).

use crate::WhirlParameters;
use crate::error::{Undefined, positive, sqrt_of};

/// Normal contact force F_bN that keeps the rotor rolling on a circle of radius r at rotor
/// speed ω: eq. (7.19) solved for F_bN with Ω = −R ω / r (7.18),
/// F_bN = m_a ω² R² / r − (k − m_f ω²/4 + B1 r²) r + m_f ω² R.
///
/// Assumptions: pure rolling equilibrium (v_rel = 0). Undefined if r ≤ 0.
pub fn rolling_normal_force(p: &WhirlParameters, omega: f64, r: f64) -> Result<f64, Undefined> {
    // sympy: begin rolling_normal_force
    let f_bn = p.m_a() * omega.powi(2) * p.r.powi(2) / positive(r, "r")?
        - (p.k - omega.powi(2) * p.m_f / 4.0 + p.b1 * r.powi(2)) * r
        + p.m_f * omega.powi(2) * p.r;
    // sympy: end f_bn
    Ok(f_bn)
}

/// Tangential contact force F_bT that rolling on a circle of radius r needs at rotor speed
/// ω: eq. (7.20) solved for F_bT with Ω r = −R ω (7.18),
/// F_bT = −(c + D + B2 r²) ω R − (D + B2 r²) ω r / 2.
///
/// Assumptions: pure rolling equilibrium (v_rel = 0). Always defined.
pub fn rolling_tangential_force(p: &WhirlParameters, omega: f64, r: f64) -> f64 {
    // sympy: begin rolling_tangential_force
    let psi2 = p.b2 * r.powi(2);
    let f_bt = -(p.c + p.d + psi2) * omega * p.r - (p.d + psi2) * omega * r / 2.0;
    // sympy: end f_bt
    f_bt
}

/// Normal contact force of pure rolling on an infinitely stiff wall, eq. (7.23):
/// F_bN = m_a ω² R²/R_c − (k − m_f ω²/4 + B1 R_c²) R_c + m_f ω² R.
///
/// Assumptions: k_b → ∞, so r_p = R_c (the k_b of `p` is not used); B1 kept.
/// Undefined if R_c ≤ 0.
pub fn stiff_wall_normal_force(p: &WhirlParameters, omega: f64) -> Result<f64, Undefined> {
    // sympy: begin stiff_wall_normal_force
    let f_bn = rolling_normal_force(p, omega, p.r_c)?;
    // sympy: end f_bn
    Ok(f_bn)
}

/// Tangential contact force of pure rolling on an infinitely stiff wall, eq. (7.24):
/// F_bT = −(c + D + B2 R_c²) ω R − (D + B2 R_c²) ω R_c / 2.
///
/// Assumptions: k_b → ∞, so r_p = R_c (the k_b of `p` is not used). Always defined.
pub fn stiff_wall_tangential_force(p: &WhirlParameters, omega: f64) -> f64 {
    // sympy: begin stiff_wall_tangential_force
    let f_bt = rolling_tangential_force(p, omega, p.r_c);
    // sympy: end f_bt
    f_bt
}

/// A = m_a R²/R_c + m_f (R_c/4 + R): the stiff-wall normal force is A ω² − (k + B1 R_c²) R_c.
fn stiff_wall_inertia(p: &WhirlParameters) -> Result<f64, Undefined> {
    // sympy: begin stiff_wall_inertia
    let inertia = positive(
        p.m_a() * p.r.powi(2) / positive(p.r_c, "R_c")? + p.m_f * (p.r_c / 4.0 + p.r),
        "m_a R^2/R_c + m_f (R_c/4 + R)",
    )?;
    // sympy: end inertia
    Ok(inertia)
}

/// C = c R + (D + B2 R_c²)(R + R_c/2): the stiff-wall tangential force is −C ω.
fn stiff_wall_damping(p: &WhirlParameters) -> f64 {
    // sympy: begin stiff_wall_damping
    let damping = p.c * p.r + (p.d + p.b2 * p.r_c.powi(2)) * (p.r + p.r_c / 2.0);
    // sympy: end damping
    damping
}

/// Speed ω_b below which pure rolling on a stiff wall would need a pulling wall: the
/// positive root of F_bN(ω) = 0 with F_bN of (7.23), eq. (7.25) corrected:
/// ω_b² = (k + B1 R_c²) R_c / (m_a R²/R_c + m_f R_c/4 + m_f R).
///
/// The paper prints R²/m_a for the first term of the denominator (see ERRATA.md).
/// Assumptions: k_b → ∞ (r_p = R_c; the k_b of `p` is not used); B1 kept. Undefined if
/// R_c ≤ 0, the denominator ≤ 0 or k + B1 R_c² < 0.
pub fn omega_b(p: &WhirlParameters) -> Result<f64, Undefined> {
    // sympy: begin omega_b
    let omega = sqrt_of(
        (p.k + p.b1 * p.r_c.powi(2)) * p.r_c / stiff_wall_inertia(p)?,
        "(k + B1 R_c^2) R_c / (m_a R^2/R_c + m_f (R_c/4 + R))",
    )?;
    // sympy: end omega
    Ok(omega)
}

/// Speed ω_d of the point d where pure rolling on a stiff wall ends, exactly: the larger
/// (for k + B1 R_c² > 0 the only positive) root of F_bT = −μ_b F_bN with (7.23), (7.24),
/// i.e. of eq. (7.26) μ_b A ω² − C ω − μ_b R_c (k + B1 R_c²) = 0, with
/// A = m_a R²/R_c + m_f (R_c/4 + R) and C = c R + (D + B2 R_c²)(R + R_c/2):
/// ω_d = (C + √(C² + 4 μ_b² A R_c (k + B1 R_c²))) / (2 μ_b A).
///
/// Rolling holds for ω > ω_d (condition 3), and ω_d > ω_b whenever C > 0.
/// Assumptions: k_b → ∞ (the k_b of `p` is not used); B1, B2 kept. Undefined if
/// μ_b A ≤ 0, the discriminant is negative, or the root is not positive.
pub fn omega_d(p: &WhirlParameters) -> Result<f64, Undefined> {
    // sympy: begin omega_d
    let a = positive(p.mu_b * stiff_wall_inertia(p)?, "mu_b A")?;
    let damping = stiff_wall_damping(p);
    let stiffness = p.mu_b * p.r_c * (p.k + p.b1 * p.r_c.powi(2));
    let root = sqrt_of(
        damping.powi(2) + 4.0 * a * stiffness,
        "discriminant of (7.26)",
    )?;
    let omega = positive((damping + root) / (2.0 * a), "omega_d")?;
    // sympy: end omega
    Ok(omega)
}

/// Approximation of ω_d for small damping, eq. (7.27):
/// ω_d² ≈ ω_b² + C ω_b / (μ_b A), with A and C as in [`omega_d`].
///
/// It is (7.26) rewritten as ω_d² = ω_b² + C ω_d / (μ_b A) with ω_d ≈ ω_b on the right,
/// so it agrees with the exact ω_d² to first order in C. Assumptions: k_b → ∞; c, D and
/// B2 R_c² small against μ_b. Undefined where [`omega_b`] is, or if μ_b A ≤ 0.
pub fn omega_d_approx(p: &WhirlParameters) -> Result<f64, Undefined> {
    // sympy: begin omega_d_approx
    let omega_b = omega_b(p)?;
    let a = positive(p.mu_b * stiff_wall_inertia(p)?, "mu_b A")?;
    let omega = sqrt_of(
        omega_b.powi(2) + stiff_wall_damping(p) * omega_b / a,
        "omega_d^2 of (7.27)",
    )?;
    // sympy: end omega
    Ok(omega)
}

/// Radius r_p of pure rolling on a wall of finite stiffness k_b at rotor speed ω, eq. (7.22):
/// the positive root of (7.21), (k + k_b − m_f ω²/4) r_p² − (k_b R_c + m_f ω² R) r_p
/// − m_a ω² R² = 0,
/// r_p = (b + √(b² + 4 a m_a ω² R²)) / (2 a), a = k + k_b − m_f ω²/4, b = k_b R_c + m_f ω² R.
///
/// Assumptions: B1 = 0 (the B1 of `p` is not used: with B1 the equation is a quartic).
/// For a > 0 the two roots have opposite signs and this is the positive one; for a ≤ 0
/// there is no positive root. The root is returned only if it is a rolling equilibrium:
/// F_bN = k_b (r_p − R_c) > 0 (condition 2, else [`Undefined::NoContact`]) and
/// |F_bT| ≤ μ_b F_bN with F_bT of (7.20) at r_p, B2 kept (condition 3, else
/// [`Undefined::Slips`]).
pub fn r_p(p: &WhirlParameters, omega: f64) -> Result<f64, Undefined> {
    // sympy: begin r_p
    let a = positive(
        p.k + p.k_b - omega.powi(2) * p.m_f / 4.0,
        "k + k_b - omega^2 m_f/4",
    )?;
    let b = p.k_b * p.r_c + p.m_f * omega.powi(2) * p.r;
    let radius =
        (b + (b.powi(2) + 4.0 * a * p.m_a() * omega.powi(2) * p.r.powi(2)).sqrt()) / (2.0 * a);
    // sympy: end radius
    let f_bn = p.k_b * (radius - p.r_c);
    if f_bn.is_nan() || f_bn <= 0.0 {
        return Err(Undefined::NoContact { f_bn });
    }
    let f_bt = rolling_tangential_force(p, omega, radius).abs();
    let limit = p.mu_b * f_bn;
    if f_bt > limit {
        return Err(Undefined::Slips { f_bt, limit });
    }
    Ok(radius)
}

/// [`r_p`] at each ω of `omegas`, as (ω, r_p or why not) pairs, in the order given.
pub fn r_p_table(p: &WhirlParameters, omegas: &[f64]) -> Vec<(f64, Result<f64, Undefined>)> {
    omegas.iter().map(|&omega| (omega, r_p(p, omega))).collect()
}
