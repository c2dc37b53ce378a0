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

use nalgebra::{SMatrix, SVector};

/// A saltation matrix, or why it does not exist.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum SaltationError {
    /// The trajectory meets the surface tangentially (nᵀ f₋ = 0) while the field jumps.
    #[error("grazing contact with a discontinuity: n·f- = {normal_speed:e}, |f+ - f-| = {jump:e}")]
    Grazing { normal_speed: f64, jump: f64 },
}

/// S = I + (f₊ − f₋) nᵀ / (nᵀ f₋).
pub fn saltation_matrix<const N: usize>(
    f_minus: &SVector<f64, N>,
    f_plus: &SVector<f64, N>,
    normal: &SVector<f64, N>,
) -> Result<SMatrix<f64, N, N>, SaltationError> {
    let jump = f_plus - f_minus;
    let normal_speed = normal.dot(f_minus);
    let jump_norm = jump.norm();
    let scale = f_minus.norm().max(f_plus.norm()).max(f64::MIN_POSITIVE);
    if jump_norm <= 1e-14 * scale {
        return Ok(SMatrix::identity());
    }
    if normal_speed == 0.0 || !normal_speed.is_finite() {
        return Err(SaltationError::Grazing {
            normal_speed,
            jump: jump_norm,
        });
    }
    Ok(SMatrix::identity() + jump * normal.transpose() / normal_speed)
}
