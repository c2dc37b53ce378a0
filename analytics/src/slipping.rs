//! Section 7.4: equilibria with slipping contact (branch e3) — the slope ∂r_s/∂ω with
//! which e3 leaves the point f, where the no-contact branch e2 touches the wall.
//!
//! A slipping equilibrium (v_rel > 0, so F_bT = −μ_b F_bN, F_bN = k_b (r_s − R_c)) obeys
//! (7.28) and (7.29). At f, r_s = R_c, Ω_s = Ω_e of (7.5) and ω = ω_f. Differentiating
//! both equations with respect to ω there (7.32–7.34) gives two linear equations for
//! ∂r_s/∂ω and ∂Ω_s/∂ω; eliminating ∂Ω_s/∂ω gives the slope. The radial terms multiplying
//! ∂r_s/∂ω cancel by (7.31), which is why the result is short.

use crate::WhirlParameters;
use crate::error::{Undefined, nonzero, positive, sqrt_of};
use crate::no_contact::omega_f;

/// Slope ∂r_s/∂ω of the slipping branch e3 at the point f, eq. (7.35) extended to B2 ≥ 0:
/// with D₂ = D + B2 R_c², s = c + D₂, ω = ω_f ([`omega_f`]) and
/// M = μ_b k_b − B2 R_c² c ω / s,
/// (k_b + 2 B1 R_c² − ω M (m_f c − m D₂)/s²) ∂r_s/∂ω = ω R_c (D₂² m + c² m_f) / (2 s²).
///
/// With B2 = 0 (the paper's assumption for this result) M = μ_b k_b and this is exactly
/// (7.35). Assumptions: finite k_b, slipping with v_rel > 0 at f. Undefined where
/// [`omega_f`] is, or if the bracket vanishes (a vertical tangent).
pub fn drs_domega_f(p: &WhirlParameters) -> Result<f64, Undefined> {
    // sympy: begin drs_domega_f
    let omega = omega_f(p)?;
    let d2 = p.d + p.b2 * p.r_c.powi(2);
    let s = positive(p.c + d2, "c + D + B2 R_c^2")?;
    let mu_k = p.mu_b * p.k_b - p.b2 * p.r_c.powi(2) * p.c * omega / s;
    let stiffness =
        p.k_b + 2.0 * p.b1 * p.r_c.powi(2) - omega * mu_k * (p.m_f * p.c - p.m * d2) / s.powi(2);
    let slope = omega * p.r_c * (d2.powi(2) * p.m + p.c.powi(2) * p.m_f)
        / (2.0 * s.powi(2) * nonzero(stiffness, "coefficient of dr_s/domega in (7.35)")?);
    // sympy: end slope
    Ok(slope)
}

/// Limiting case (a) of [`drs_domega_f`], eq. (7.36):
/// k_b (1 − μ_b ω m_f / c) ∂r_s/∂ω = ω R_c m_f / 2 at the point f of this case,
/// ω = ω_f = 2 √((k + B1 R_c²)/m_f).
///
/// Assumptions: c > 0, D = 0, B2 = 0 (the D and B2 of `p` are not used), k_b ≫ B1 R_c²
/// (the leading term for k_b → ∞ of the general slope at D = 0). The slope is negative
/// when μ_b ω m_f / c > 1. Undefined if m_f ≤ 0, c ≤ 0, k_b ≤ 0, k + B1 R_c² < 0 or
/// μ_b ω m_f / c = 1.
pub fn drs_domega_f_case_a(p: &WhirlParameters) -> Result<f64, Undefined> {
    // sympy: begin drs_domega_f_case_a
    let omega = 2.0
        * sqrt_of(
            (p.k + p.b1 * p.r_c.powi(2)) / positive(p.m_f, "m_f")?,
            "(k + B1 R_c^2) / m_f",
        )?;
    let bracket = 1.0 - p.mu_b * omega * p.m_f / positive(p.c, "c")?;
    let slope = omega * p.r_c * p.m_f
        / (2.0 * positive(p.k_b, "k_b")? * nonzero(bracket, "1 - mu_b omega m_f / c")?);
    // sympy: end slope
    Ok(slope)
}

/// Limiting case (b) of [`drs_domega_f`], eq. (7.37):
/// k_b (1 + μ_b ω m / D) ∂r_s/∂ω = ω R_c m / 2 at the point f of this case,
/// ω = ω_f = 2 √((k + B1 R_c²)/m).
///
/// Assumptions: c = 0, D > 0, B2 = 0 (the c and B2 of `p` are not used), k_b ≫ B1 R_c²
/// (the leading term for k_b → ∞ of the general slope at c = 0). The slope is then
/// positive. Undefined if m ≤ 0, D ≤ 0, k_b ≤ 0 or k + B1 R_c² < 0.
pub fn drs_domega_f_case_b(p: &WhirlParameters) -> Result<f64, Undefined> {
    // sympy: begin drs_domega_f_case_b
    let omega = 2.0
        * sqrt_of(
            (p.k + p.b1 * p.r_c.powi(2)) / positive(p.m, "m")?,
            "(k + B1 R_c^2) / m",
        )?;
    let bracket = 1.0 + p.mu_b * omega * p.m / positive(p.d, "D")?;
    let slope = omega * p.r_c * p.m
        / (2.0 * positive(p.k_b, "k_b")? * nonzero(bracket, "1 + mu_b omega m / D")?);
    // sympy: end slope
    Ok(slope)
}
