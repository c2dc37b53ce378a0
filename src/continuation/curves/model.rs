//! The model's modes as two-parameter fields: the field of one smooth piece (a mode without
//! a sliding constraint: slipping or free contacts) of the Filippov system `make(ω, p)`,
//! and its switching surfaces as boundaries. `make` returns `None` where p makes no valid
//! parameter set (outside its physical range): the field is NaN there, which the loop's
//! residual check turns into a [`ProblemError::NonFinite`] with the parameter's value, so
//! the corrector steps back or the curve ends with that reason. A sticking contact (a sliding mode) adds a
//! constraint to the equilibrium problem (see [`crate::continuation::equilibrium`]) and is
//! refused here.
//!
//! [`ProblemError::NonFinite`]: crate::continuation::ProblemError::NonFinite

use super::boundary::Switching;
use super::field::Field;
use crate::dynamics::mode::{ContactId, Surface};
use crate::dynamics::{Filippov, Friction, Mode};
use crate::model::{Form, Scalar};
use nalgebra::{DVector, SVector};
use std::marker::PhantomData;

/// Mode `mode` of the system `make(ω, p)`.
pub struct ModeField<F, const N: usize, M> {
    pub make: M,
    pub mode: Mode,
    _form: PhantomData<F>,
}

/// Why a mode cannot be a field of its own.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("mode {0:?} has a sticking contact (a sliding mode): not a smooth field of its own")]
pub struct SlidingMode(pub Mode);

impl<F: Form<N>, const N: usize, M: Fn(f64, f64) -> Option<Filippov<F, N>>> ModeField<F, N, M> {
    pub fn new(make: M, mode: Mode) -> Result<Self, SlidingMode> {
        let sticking = [ContactId::Bit, ContactId::Wall]
            .into_iter()
            .any(|c| mode.friction(c) == Some(Friction::Sticking));
        if sticking {
            return Err(SlidingMode(mode));
        }
        Ok(ModeField {
            make,
            mode,
            _form: PhantomData,
        })
    }
}

fn state<D: Scalar, const N: usize>(x: &[D]) -> SVector<D, N> {
    SVector::from_iterator(x.iter().copied())
}

impl<F: Form<N>, const N: usize, M: Fn(f64, f64) -> Option<Filippov<F, N>>> Field
    for ModeField<F, N, M>
{
    fn dim(&self) -> usize {
        N
    }

    fn value<D: Scalar>(&self, x: &[D], omega: f64, p: f64) -> Vec<D> {
        match (self.make)(omega, p) {
            Some(sys) => sys
                .field(self.mode, &state::<D, N>(x))
                .iter()
                .copied()
                .collect(),
            None => vec![D::from(f64::NAN); N],
        }
    }

    fn region(&self, x: &DVector<f64>, omega: f64, p: f64) -> Vec<f64> {
        let Some(sys) = (self.make)(omega, p) else {
            return Vec::new();
        };
        let z = state::<f64, N>(x.as_slice());
        sys.surfaces(self.mode)
            .as_slice()
            .iter()
            .map(|&s| sys.surface_value(self.mode, s, &z))
            .collect()
    }
}

/// Switching surface `surface` of mode `mode` of `make(ω, p)`.
pub struct ModeSurface<F, const N: usize, M> {
    pub make: M,
    pub mode: Mode,
    pub surface: Surface,
    pub _form: PhantomData<F>,
}

impl<F: Form<N>, const N: usize, M: Fn(f64, f64) -> Option<Filippov<F, N>>> ModeSurface<F, N, M> {
    pub fn new(make: M, mode: Mode, surface: Surface) -> Self {
        ModeSurface {
            make,
            mode,
            surface,
            _form: PhantomData,
        }
    }
}

impl<F: Form<N>, const N: usize, M: Fn(f64, f64) -> Option<Filippov<F, N>>> Switching
    for ModeSurface<F, N, M>
{
    fn value<D: Scalar>(&self, x: &[D], omega: f64, p: f64) -> D {
        match (self.make)(omega, p) {
            Some(sys) => sys.surface_value(self.mode, self.surface, &state::<D, N>(x)),
            None => D::from(f64::NAN),
        }
    }
}
