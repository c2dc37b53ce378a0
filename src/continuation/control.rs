//! Progress and cancellation for long computations (a whole figure is dozens of branches).
//!
//! A [`Control`] is shared between the thread that computes and the one that watches (the
//! TUI's event loop, a CLI progress bar). It is an [`Observer`]: every branch run it is
//! handed to counts its points into it and stops with [`StopReason::Cancelled`] before the
//! next step once it is cancelled. Clones share one count and one flag, so a figure that
//! hands its branches to other threads (Fig. 9 computes its two chains of periodic
//! branches in parallel) hands each a clone.
//!
//! [`StopReason::Cancelled`]: super::StopReason::Cancelled

use super::palc::{Observer, Point};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// A cancellation flag and a count of computed points, cheap to clone and share.
#[derive(Clone, Debug, Default)]
pub struct Control(Arc<Inner>);

#[derive(Debug, Default)]
struct Inner {
    cancelled: AtomicBool,
    points: AtomicUsize,
}

impl Control {
    pub fn new() -> Control {
        Control::default()
    }

    /// Ask the computation to stop at its next continuation step.
    pub fn cancel(&self) {
        self.0.cancelled.store(true, Ordering::Relaxed);
    }

    pub fn is_cancelled(&self) -> bool {
        self.0.cancelled.load(Ordering::Relaxed)
    }

    /// Continuation points computed so far (the corrector converged on each).
    pub fn points(&self) -> usize {
        self.0.points.load(Ordering::Relaxed)
    }
}

impl Observer for Control {
    fn on_point(&mut self, _p: &Point) {
        self.0.points.fetch_add(1, Ordering::Relaxed);
    }
    fn cancelled(&self) -> bool {
        self.is_cancelled()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::continuation::{
        Problem, ProblemError, Settings, Spectrum, SpectrumKind, StopReason, continue_branch,
    };
    use nalgebra::{DMatrix, DVector};

    /// u² + λ² = 1: a circle, so a run never leaves its window by itself.
    struct Circle;
    impl Problem for Circle {
        fn dim(&self) -> usize {
            1
        }
        fn residual(&self, u: &DVector<f64>, l: f64) -> Result<DVector<f64>, ProblemError> {
            Ok(DVector::from_element(1, u[0] * u[0] + l * l - 1.0))
        }
        fn jacobian(&self, u: &DVector<f64>, l: f64) -> Result<DMatrix<f64>, ProblemError> {
            Ok(DMatrix::from_row_slice(1, 2, &[2.0 * u[0], 2.0 * l]))
        }
        fn spectrum(
            &self,
            u: &DVector<f64>,
            _l: f64,
        ) -> Result<Spectrum, crate::continuation::spectrum::SpectrumError> {
            Ok(Spectrum {
                kind: SpectrumKind::Eigenvalues,
                values: vec![nalgebra::Complex::new(2.0 * u[0], 0.0)],
                unstable: usize::from(u[0] > 0.0),
            })
        }
    }

    fn run(control: &mut Control, max_steps: usize) -> crate::continuation::Branch {
        let s = Settings {
            max_steps,
            ..Settings::default()
        };
        let t0 = DVector::from_vec(vec![0.0, 1.0]);
        continue_branch(
            &Circle,
            &DVector::from_element(1, 1.0),
            0.0,
            &t0,
            &s,
            control,
        )
    }

    #[test]
    fn counts_every_recorded_point_across_clones() {
        let control = Control::new();
        let a = run(&mut control.clone(), 7);
        let b = run(&mut control.clone(), 5);
        assert_eq!(a.stop, StopReason::MaxSteps);
        assert_eq!(control.points(), a.points.len() + b.points.len());
        assert_eq!(a.points.len(), 8, "the start and one point per step");
    }

    #[test]
    fn a_cancelled_control_stops_a_run_before_its_first_step() {
        let control = Control::new();
        control.cancel();
        let b = run(&mut control.clone(), 100);
        assert_eq!(b.stop, StopReason::Cancelled);
        assert_eq!(b.points.len(), 1, "only the corrected start");
    }
}
