//! The set-valued jump of the spectrum at a discontinuous bifurcation: the eigenvalues (or
//! multipliers) of the convex combination (1 − q) J₋ + q J₊, q ∈ [0, 1], of the Jacobians
//! (or fundamental matrices) on the two sides (the paper's Appendix A), and where along
//! that path one of them crosses the imaginary axis (the unit circle).

use super::BifurcationType;
use crate::continuation::SpectrumKind;
use crate::continuation::spectrum::{SpectrumError, eigenvalues, outside_unit_circle, unstable_count};
use nalgebra::{Complex, DMatrix};
use serde::Serialize;

/// One sample of the path.
#[derive(Clone, Debug, Serialize)]
pub struct JumpSample {
    pub q: f64,
    pub values: Vec<[f64; 2]>,
}

/// A crossing of the stability boundary along the path.
#[derive(Clone, Debug, Serialize)]
pub struct JumpCrossing {
    /// Where along the path (located by bisection to 1e-12).
    pub q: f64,
    /// The eigenvalue/multiplier on the boundary there, `[re, im]`.
    pub value: [f64; 2],
    /// Change of the number of unstable values across it (+1, −1, +2, …).
    pub change: i32,
}

/// The path and its crossings.
#[derive(Clone, Debug, Serialize)]
pub struct JumpPath {
    pub kind: SpectrumKind,
    pub samples: Vec<JumpSample>,
    pub crossings: Vec<JumpCrossing>,
}

fn unstable(kind: SpectrumKind, v: &[Complex<f64>]) -> usize {
    match kind {
        SpectrumKind::Eigenvalues => unstable_count(v, 1e-10),
        SpectrumKind::Multipliers => outside_unit_circle(v, 1e-10),
    }
}

/// Distance of a value from the stability boundary.
fn margin(kind: SpectrumKind, l: &Complex<f64>) -> f64 {
    match kind {
        SpectrumKind::Eigenvalues => l.re.abs(),
        SpectrumKind::Multipliers => (l.norm() - 1.0).abs(),
    }
}

/// Sample the path at `n + 1` points and locate every change of the unstable count.
pub fn jump_path(j_minus: &DMatrix<f64>, j_plus: &DMatrix<f64>, kind: SpectrumKind, n: usize) -> Result<JumpPath, SpectrumError> {
    let at = |q: f64| eigenvalues(&(j_minus * (1.0 - q) + j_plus * q));
    let mut samples = Vec::with_capacity(n + 1);
    let mut crossings = Vec::new();
    let mut prev: Option<(f64, usize)> = None;
    for i in 0..=n {
        let q = i as f64 / n as f64;
        let ev = at(q)?;
        let count = unstable(kind, &ev);
        if let Some((qa, ca)) = prev
            && ca != count
        {
            let (mut lo, mut hi) = (qa, q);
            while hi - lo > 1e-12 {
                let mid = 0.5 * (lo + hi);
                if unstable(kind, &at(mid)?) == ca { lo = mid } else { hi = mid }
            }
            let ev_c = at(hi)?;
            let v = ev_c.iter().min_by(|a, b| margin(kind, a).total_cmp(&margin(kind, b))).copied().unwrap_or_default();
            crossings.push(JumpCrossing { q: hi, value: [v.re, v.im], change: count as i32 - ca as i32 });
        }
        prev = Some((q, count));
        samples.push(JumpSample { q, values: super::pairs(&ev) });
    }
    Ok(JumpPath { kind, samples, crossings })
}

impl JumpPath {
    /// The discontinuous bifurcation this path shows: which value crosses the boundary
    /// (real through 0 / +1, −1, or a complex pair), or none (a boundary point only).
    pub fn classify(&self) -> BifurcationType {
        let Some(c) = self.crossings.first() else { return BifurcationType::Boundary };
        let complex = c.value[1].abs() > 1e-8;
        match (self.kind, complex) {
            (SpectrumKind::Eigenvalues, false) => BifurcationType::DiscontinuousFold,
            (SpectrumKind::Eigenvalues, true) => BifurcationType::DiscontinuousHopf,
            (SpectrumKind::Multipliers, true) => BifurcationType::DiscontinuousNeimarkSacker,
            (SpectrumKind::Multipliers, false) if c.value[0] < 0.0 => BifurcationType::DiscontinuousFlip,
            (SpectrumKind::Multipliers, false) => BifurcationType::DiscontinuousFold,
        }
    }
}
