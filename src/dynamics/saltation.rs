//! Saltation matrices: the jump of the fundamental solution matrix at a switching surface.
//!
//! For a surface h(z) = 0 reached at z with the field f₋ before and f₊ after,
//! Φ(t⁺) = S Φ(t⁻) with S = I + (f₊ − f₋) nᵀ / (nᵀ f₋), n = ∇h(z)
//! (Leine 2000, the paper's Appendix A). One formula covers every event of the model:
//! * a transversal crossing (w = 0 or v_rel = 0): f₊ is the field on the far side;
//! * entry into a sliding mode (stick, pure rolling): f₊ is the sliding field, which is
//!   tangent to the surface, so nᵀ S = 0 — a direction collapses and a periodic solution
//!   with a stick phase gets a Floquet multiplier 0;
//! * exit from a sliding mode and contact start/end: f₊ = f₋ at the switching point, S = I.
//!
//! A parameter sensitivity ∂z/∂p jumps by S and by a term from the surface's own
//! dependence on p ([`sensitivity_jump`]).

use nalgebra::{SMatrix, SVector};

/// A saltation matrix, or why it does not exist.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum SaltationError {
    /// The trajectory meets the surface tangentially (nᵀ f₋ = 0) while the field jumps.
    #[error("grazing contact with a discontinuity: n·f- = {normal_speed:e}, |f+ - f-| = {jump:e}")]
    Grazing { normal_speed: f64, jump: f64 },
}

/// The jump of the field at an event and the normal speed it is divided by, or `None`
/// where the field is continuous there (to rounding): then nothing jumps.
fn field_jump<const N: usize>(
    f_minus: &SVector<f64, N>,
    f_plus: &SVector<f64, N>,
    normal: &SVector<f64, N>,
) -> Result<Option<(SVector<f64, N>, f64)>, SaltationError> {
    let jump = f_plus - f_minus;
    let normal_speed = normal.dot(f_minus);
    let jump_norm = jump.norm();
    let scale = f_minus.norm().max(f_plus.norm()).max(f64::MIN_POSITIVE);
    if jump_norm <= 1e-14 * scale {
        return Ok(None);
    }
    if normal_speed == 0.0 || !normal_speed.is_finite() {
        return Err(SaltationError::Grazing {
            normal_speed,
            jump: jump_norm,
        });
    }
    Ok(Some((jump, normal_speed)))
}

/// S = I + (f₊ − f₋) nᵀ / (nᵀ f₋).
pub fn saltation_matrix<const N: usize>(
    f_minus: &SVector<f64, N>,
    f_plus: &SVector<f64, N>,
    normal: &SVector<f64, N>,
) -> Result<SMatrix<f64, N, N>, SaltationError> {
    Ok(match field_jump(f_minus, f_plus, normal)? {
        None => SMatrix::identity(),
        Some((jump, normal_speed)) => {
            SMatrix::identity() + jump * normal.transpose() / normal_speed
        }
    })
}

/// The part of the jump of a parameter sensitivity s = ∂z/∂p at an event that the
/// saltation matrix does not give: s⁺ = S s⁻ + (f₊ − f₋) (∂h/∂p) / (nᵀ f₋).
///
/// Why: the event time t_e(p) solves h(z(t_e; p), p) = 0, so
/// ∂t_e/∂p = −(nᵀ s⁻ + ∂h/∂p) / (nᵀ f₋), and a state at a fixed time past the event moves
/// by s⁺ = s⁻ − (f₊ − f₋) ∂t_e/∂p. The nᵀ s⁻ part of that is S s⁻; the ∂h/∂p part (a
/// surface that moves with p: w = 0 with ω, r = R_c with R_b, a stick limit with T0) is
/// this term. With the field continuous at the event (exit from a sliding mode, contact
/// start and end) both parts vanish.
pub fn sensitivity_jump<const N: usize>(
    f_minus: &SVector<f64, N>,
    f_plus: &SVector<f64, N>,
    normal: &SVector<f64, N>,
    dh_dp: f64,
) -> Result<SVector<f64, N>, SaltationError> {
    Ok(match field_jump(f_minus, f_plus, normal)? {
        None => SVector::zeros(),
        Some((jump, normal_speed)) => jump * (dh_dp / normal_speed),
    })
}
