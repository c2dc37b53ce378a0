//! The set-valued jump of the spectrum at a discontinuous bifurcation: the eigenvalues (or
//! multipliers) of the convex combination (1 − q) J₋ + q J₊, q ∈ [0, 1], of the Jacobians
//! (or fundamental matrices) on the two sides (the paper's Appendix A), and where along
//! that path one of them crosses the imaginary axis (the unit circle).

use super::BifurcationType;
use crate::continuation::SpectrumKind;
use crate::continuation::spectrum::{
    SpectrumError, eigenvalues, outside_unit_circle, unstable_count,
};
use nalgebra::{Complex, DMatrix};
use serde::Serialize;

/// One sample of the path.
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
pub struct JumpSample {
    pub q: f64,
    pub values: Vec<[f64; 2]>,
}

/// A crossing of the stability boundary along the path.
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
pub struct JumpCrossing {
    /// Where along the path (located by bisection to 1e-12).
    pub q: f64,
    /// The eigenvalue/multiplier on the boundary there, `[re, im]`.
    pub value: [f64; 2],
    /// Change of the number of unstable values across it (+1, −1, +2, …).
    pub change: i32,
}

/// The path and its crossings.
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
pub struct JumpPath {
    pub kind: SpectrumKind,
    pub samples: Vec<JumpSample>,
    pub crossings: Vec<JumpCrossing>,
}

/// The number of unstable values. Multipliers are those of autonomous periodic orbits, one
/// of which is trivially 1 (the flow direction): it is left out — the one nearest 1 — since
/// on the path it sits on the unit circle, and rounding (or a located point's slightly
/// inaccurate monodromy) would make it "cross" at an end of the path.
fn unstable(kind: SpectrumKind, v: &[Complex<f64>]) -> usize {
    match kind {
        SpectrumKind::Eigenvalues => unstable_count(v, 1e-10),
        SpectrumKind::Multipliers => {
            let trivial =
                (0..v.len()).min_by(|&a, &b| (v[a] - 1.0).norm().total_cmp(&(v[b] - 1.0).norm()));
            let rest: Vec<_> = (0..v.len())
                .filter(|&i| Some(i) != trivial)
                .map(|i| v[i])
                .collect();
            outside_unit_circle(&rest, 1e-10)
        }
    }
}

/// Distance of a value from the stability boundary.
fn margin(kind: SpectrumKind, l: &Complex<f64>) -> f64 {
    match kind {
        SpectrumKind::Eigenvalues => l.re.abs(),
        SpectrumKind::Multipliers => (l.norm() - 1.0).abs(),
    }
}

/// Sample the path at `n + 1` points and locate every change of the unstable count: within a
/// sample interval the first change is found by bisection (to 1e-12 in q), then the search
/// goes on from there, so crossings close together are all reported.
///
/// At a junction into a sliding mode, J₊ is the sliding field's Jacobian, whose direction
/// across the sliding surface is neutral (the field keeps the relative velocity constant):
/// an eigenvalue that ends there reaches the origin at q = 1. (In the boundary-layer view of
/// Leine's linear approximation method it goes on to −∞.)
pub fn jump_path(
    j_minus: &DMatrix<f64>,
    j_plus: &DMatrix<f64>,
    kind: SpectrumKind,
    n: usize,
) -> Result<JumpPath, SpectrumError> {
    let at = |q: f64| eigenvalues(&(j_minus * (1.0 - q) + j_plus * q));
    let count = |q: f64| at(q).map(|ev| unstable(kind, &ev));
    let mut samples = Vec::with_capacity(n + 1);
    let mut crossings = Vec::new();
    let mut prev: Option<(f64, usize)> = None;
    for i in 0..=n {
        let q = i as f64 / n as f64;
        let ev = at(q)?;
        let c_end = unstable(kind, &ev);
        if let Some((mut qa, mut ca)) = prev {
            while ca != c_end {
                let (mut lo, mut hi) = (qa, q);
                while hi - lo > 1e-12 {
                    let mid = 0.5 * (lo + hi);
                    if count(mid)? == ca {
                        lo = mid
                    } else {
                        hi = mid
                    }
                }
                let ev_c = at(hi)?;
                let c_hi = unstable(kind, &ev_c);
                let v = ev_c
                    .iter()
                    .min_by(|a, b| margin(kind, a).total_cmp(&margin(kind, b)))
                    .copied()
                    .unwrap_or_default();
                crossings.push(JumpCrossing {
                    q: hi,
                    value: [v.re, v.im],
                    change: c_hi as i32 - ca as i32,
                });
                (qa, ca) = (hi, c_hi);
                if hi >= q {
                    break;
                }
            }
        }
        prev = Some((q, c_end));
        samples.push(JumpSample {
            q,
            values: super::pairs(&ev),
        });
    }
    Ok(JumpPath {
        kind,
        samples,
        crossings,
    })
}

impl JumpPath {
    /// The discontinuous bifurcation this path shows: which value crosses the boundary
    /// (real through 0 / +1, −1, or a complex pair), or none (a boundary point only).
    pub fn classify(&self) -> BifurcationType {
        let kinds: Vec<BifurcationType> = self
            .crossings
            .iter()
            .map(|c| self.crossing_type(c))
            .collect();
        match kinds.first() {
            None => BifurcationType::Boundary,
            Some(&k) if kinds.iter().all(|&x| x == k) => k,
            Some(_) => BifurcationType::DiscontinuousCombined,
        }
    }

    fn crossing_type(&self, c: &JumpCrossing) -> BifurcationType {
        let complex = c.value[1].abs() > 1e-8;
        match (self.kind, complex) {
            (SpectrumKind::Eigenvalues, false) => BifurcationType::DiscontinuousFold,
            (SpectrumKind::Eigenvalues, true) => BifurcationType::DiscontinuousHopf,
            (SpectrumKind::Multipliers, true) => BifurcationType::DiscontinuousNeimarkSacker,
            (SpectrumKind::Multipliers, false) if c.value[0] < 0.0 => {
                BifurcationType::DiscontinuousFlip
            }
            (SpectrumKind::Multipliers, false) => BifurcationType::DiscontinuousFold,
        }
    }
}
