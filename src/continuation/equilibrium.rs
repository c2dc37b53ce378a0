//! Equilibria of one smooth piece (a mode) of the Filippov system as a continuation problem.
//!
//! For a slipping or free mode the residual is the mode's field, F(u) = f_M(u). For a
//! sliding mode (pure rolling) the sliding field keeps its relative velocity g constant,
//! so f_M = 0 alone is one equation short; the residual F(u) = f_M(u) + e_k g(u), with k
//! the component along which ∇g is largest, has the same zeros (∇g·f_M ≡ 0 forces g = 0)
//! and a regular Jacobian where the equilibrium is hyperbolic on the sliding manifold. Its
//! spectrum is that of the sliding field restricted to the manifold's tangent space, which
//! the Jacobian leaves invariant at an equilibrium.
//!
//! The region of the piece is where every switching surface of the mode is positive; the
//! parameter is ω, set into the form by `make` at every evaluation. A residual or Jacobian
//! with a non-finite entry (a state far outside the model's range) is an error, not passed
//! on.

use super::problem::{Problem, ProblemError, Spectrum, SpectrumKind, finite};
use super::spectrum::{SpectrumError, eigenvalues, unstable_count};
use crate::dynamics::mode::{ContactId, Surface};
use crate::dynamics::rk::field_and_jacobian;
use crate::dynamics::{Filippov, Friction, Mode};
use crate::model::{Form, Scalar};
use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use num_dual::{DualSVec64, jacobian};

/// Equilibria of mode `mode` of the system `make(ω)`.
pub struct Equilibrium<F, const N: usize, M> {
    pub make: M,
    pub mode: Mode,
    /// The sticking contacts and the component each one's constraint is added to.
    constraints: Vec<(ContactId, usize)>,
    /// Which of the mode's switching surfaces bound the region (all by default).
    region_filter: fn(Surface) -> bool,
    _form: std::marker::PhantomData<F>,
}

impl<F: Form<N>, const N: usize, M: Fn(f64) -> Filippov<F, N>> Equilibrium<F, N, M> {
    /// The problem for `mode`; `z_ref` (a state near the branch) fixes which component
    /// carries each sliding constraint.
    pub fn new(make: M, mode: Mode, z_ref: &SVector<f64, N>, omega_ref: f64) -> Self {
        let sys = make(omega_ref);
        let constraints = [ContactId::Bit, ContactId::Wall]
            .into_iter()
            .filter(|&c| mode.friction(c) == Some(Friction::Sticking))
            .map(|c| {
                let g = gradient(|z| sys.relative_velocity(c, z), z_ref);
                (c, g.iamax())
            })
            .collect();
        Equilibrium {
            make,
            mode,
            constraints,
            region_filter: |_| true,
            _form: std::marker::PhantomData,
        }
    }

    /// Restrict the region to the surfaces `keep` accepts: e.g. rolling equilibria without
    /// the friction bound, to follow them to where the normal force vanishes.
    pub fn only_surfaces(mut self, keep: fn(Surface) -> bool) -> Self {
        self.region_filter = keep;
        self
    }

    fn residual_generic<D: Scalar>(
        &self,
        sys: &Filippov<F, N>,
        z: &SVector<D, N>,
    ) -> SVector<D, N> {
        let mut f = sys.field(self.mode, z);
        for &(c, k) in &self.constraints {
            f[k] += sys.relative_velocity(c, z);
        }
        f
    }

    /// Jacobian of the mode's field at z (for spectra and jump paths).
    pub fn field_jacobian(&self, z: &SVector<f64, N>, omega: f64) -> SMatrix<f64, N, N> {
        field_and_jacobian(&(self.make)(omega), self.mode, z).1
    }

    /// The sliding constraint gradients at z.
    pub fn constraint_gradients(&self, z: &SVector<f64, N>, omega: f64) -> Vec<SVector<f64, N>> {
        let sys = (self.make)(omega);
        self.constraints
            .iter()
            .map(|&(c, _)| gradient(|z| sys.relative_velocity(c, z), z))
            .collect()
    }
}

fn gradient<const N: usize>(
    h: impl Fn(&SVector<DualSVec64<N>, N>) -> DualSVec64<N>,
    z: &SVector<f64, N>,
) -> SVector<f64, N> {
    jacobian(
        |zd: SVector<DualSVec64<N>, N>| SVector::<_, 1>::from([h(&zd)]),
        z,
    )
    .1
    .transpose()
}

fn to_s<const N: usize>(u: &DVector<f64>) -> SVector<f64, N> {
    SVector::from_iterator(u.iter().copied())
}

/// Orthonormal basis of the complement of `gs` (modified Gram–Schmidt on the unit vectors).
pub fn tangent_basis<const N: usize>(gs: &[SVector<f64, N>]) -> DMatrix<f64> {
    let mut basis: Vec<SVector<f64, N>> = Vec::new();
    let mut normals: Vec<SVector<f64, N>> = Vec::new();
    for g in gs {
        let mut v = *g;
        for q in &normals {
            v -= q * q.dot(&v);
        }
        normals.push(v.normalize());
    }
    for i in 0..N {
        let mut v = SVector::<f64, N>::zeros();
        v[i] = 1.0;
        for q in normals.iter().chain(&basis) {
            v -= q * q.dot(&v);
        }
        if v.norm() > 1e-8 && basis.len() < N - gs.len() {
            basis.push(v.normalize());
        }
    }
    DMatrix::from_columns(
        &basis
            .iter()
            .map(|b| DVector::from_column_slice(b.as_slice()))
            .collect::<Vec<_>>(),
    )
}

impl<F: Form<N>, const N: usize, M: Fn(f64) -> Filippov<F, N>> Problem for Equilibrium<F, N, M> {
    fn dim(&self) -> usize {
        N
    }

    fn residual(&self, u: &DVector<f64>, lambda: f64) -> Result<DVector<f64>, ProblemError> {
        let z = to_s::<N>(u);
        let f = self.residual_generic(&(self.make)(lambda), &z);
        finite(f.as_slice(), "residual", lambda)?;
        Ok(DVector::from_column_slice(f.as_slice()))
    }

    fn jacobian(&self, u: &DVector<f64>, lambda: f64) -> Result<DMatrix<f64>, ProblemError> {
        let z = to_s::<N>(u);
        let sys = (self.make)(lambda);
        let (_, ju) = jacobian(
            |zd: SVector<DualSVec64<N>, N>| self.residual_generic(&sys, &zd),
            &z,
        );
        // ∂F/∂ω by central differences: the forms hold ω as a plain number. Step 1e-6
        // (relative): error O(h²) ≈ 1e-12, well below what the corrector needs.
        let h = 1e-6 * lambda.abs().max(1.0);
        let fp = self.residual_generic(&(self.make)(lambda + h), &z);
        let fm = self.residual_generic(&(self.make)(lambda - h), &z);
        let mut j = DMatrix::zeros(N, N + 1);
        j.view_mut((0, 0), (N, N)).copy_from(&ju);
        j.set_column(
            N,
            &DVector::from_column_slice(((fp - fm) / (2.0 * h)).as_slice()),
        );
        finite(j.as_slice(), "Jacobian", lambda)?;
        Ok(j)
    }

    fn spectrum(&self, u: &DVector<f64>, lambda: f64) -> Result<Spectrum, SpectrumError> {
        let z = to_s::<N>(u);
        let j = DMatrix::from_column_slice(N, N, self.field_jacobian(&z, lambda).as_slice());
        let values = if self.constraints.is_empty() {
            eigenvalues(&j)?
        } else {
            let b = tangent_basis(&self.constraint_gradients(&z, lambda));
            eigenvalues(&(b.transpose() * j * &b))?
        };
        let unstable = unstable_count(&values, 1e-10);
        Ok(Spectrum {
            kind: SpectrumKind::Eigenvalues,
            values,
            unstable,
        })
    }

    fn stability_matrix(&self, u: &DVector<f64>, lambda: f64) -> Option<DMatrix<f64>> {
        Some(DMatrix::from_column_slice(
            N,
            N,
            self.field_jacobian(&to_s::<N>(u), lambda).as_slice(),
        ))
    }

    fn region(&self, u: &DVector<f64>, lambda: f64) -> Vec<f64> {
        let z = to_s::<N>(u);
        let sys = (self.make)(lambda);
        sys.surfaces(self.mode)
            .as_slice()
            .iter()
            .filter(|&&s| (self.region_filter)(s))
            .map(|&s| sys.surface_value(self.mode, s, &z))
            .collect()
    }
}
