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
