//! What watches a figure being computed: the continuation's [`Control`] (points counted,
//! cancellation), handed to every branch run of the figure, and — for the notebook, which
//! draws each branch as soon as it is computed — a sink for the branches a figure has
//! finished.
//!
//! The branches streamed are provisional: a figure names its segments (`P4b`, …) and joins
//! its chains only at the end, so the names, and which branches there are, may still
//! change; the finished [`Figure`](super::Figure) replaces them.

use super::BranchData;
use crate::continuation::Control;
use std::sync::Arc;

type Sink = Arc<dyn Fn(&[BranchData]) + Send + Sync>;

/// A figure's observer; clones share the control and the sink.
#[derive(Clone, Default)]
pub struct Watch {
    control: Control,
    sink: Option<Sink>,
}

impl std::fmt::Debug for Watch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Watch")
            .field("control", &self.control)
            .field("streaming", &self.sink.is_some())
            .finish()
    }
}

impl Watch {
    /// Watched by `control` only (the CLI's progress, a test's cancellation).
    pub fn new(control: &Control) -> Watch {
        Watch {
            control: control.clone(),
            sink: None,
        }
    }

    /// Watched by `control`, and each batch of finished branches goes to `sink`.
    pub fn streaming(
        control: &Control,
        sink: impl Fn(&[BranchData]) + Send + Sync + 'static,
    ) -> Watch {
        Watch {
            control: control.clone(),
            sink: Some(Arc::new(sink)),
        }
    }

    /// The observer to hand a branch run (a clone of the control).
    pub fn observer(&self) -> Control {
        self.control.clone()
    }

    pub fn is_cancelled(&self) -> bool {
        self.control.is_cancelled()
    }

    /// Branches just finished, for whoever draws them before the figure is done.
    pub fn computed(&self, branches: &[BranchData]) {
        if let Some(sink) = &self.sink
            && !branches.is_empty()
        {
            sink(branches);
        }
    }
}
