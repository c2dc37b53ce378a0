//! Progress and cancellation for long computations (a whole figure is dozens of branches).
//!
//! A [`Control`] is shared between the thread that computes and the one that watches (the
//! TUI's event loop, a CLI progress bar). The computing thread installs it for the
//! duration of a closure with [`Control::run`]; every [`continue_branch`] on that thread
//! then counts its points into it and stops with [`StopReason::Cancelled`] once it is
//! cancelled. Installing it per thread, rather than threading it through every recipe's
//! signature, keeps the figure recipes readable; a recipe that hands work to other
//! threads (Fig. 9 computes its two chains of periodic branches in parallel) takes
//! [`current`] along and installs it there with [`run_under`].
//!
//! [`continue_branch`]: super::continue_branch
//! [`StopReason::Cancelled`]: super::StopReason::Cancelled

use std::cell::RefCell;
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

thread_local! {
    static CURRENT: RefCell<Option<Control>> = const { RefCell::new(None) };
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

    /// Run `f` with this control installed on the current thread (restoring the previous
    /// one afterwards, so runs may nest).
    pub fn run<T>(&self, f: impl FnOnce() -> T) -> T {
        let previous = CURRENT.with(|c| c.replace(Some(self.clone())));
        struct Restore(Option<Control>);
        impl Drop for Restore {
            fn drop(&mut self) {
                CURRENT.with(|c| *c.borrow_mut() = self.0.take());
            }
        }
        let _restore = Restore(previous);
        f()
    }
}

/// The control installed on this thread, to install on threads the work is handed to.
pub fn current() -> Option<Control> {
    CURRENT.with(|c| c.borrow().clone())
}

/// Run `f` under `control` if there is one.
pub fn run_under<T>(control: &Option<Control>, f: impl FnOnce() -> T) -> T {
    match control {
        Some(c) => c.run(f),
        None => f(),
    }
}

/// Whether the control installed on this thread (if any) has been cancelled.
pub(crate) fn cancelled() -> bool {
    CURRENT.with(|c| c.borrow().as_ref().is_some_and(Control::is_cancelled))
}

/// Count one computed point into the installed control.
pub(crate) fn count_point() {
    CURRENT.with(|c| {
        if let Some(c) = c.borrow().as_ref() {
            c.0.points.fetch_add(1, Ordering::Relaxed);
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn installed_only_inside_run_and_restored_after() {
        let outer = Control::new();
        let inner = Control::new();
        inner.cancel();
        assert!(!cancelled());
        outer.run(|| {
            count_point();
            assert!(!cancelled());
            inner.run(|| assert!(cancelled()));
            assert!(!cancelled());
            count_point();
        });
        assert!(!cancelled());
        assert_eq!(outer.points(), 2);
        assert_eq!(inner.points(), 0);
    }
}
