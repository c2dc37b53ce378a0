//! An [`Observer`] that keeps what a run produced: samples of the state (at every step end,
//! or on a uniform grid from the dense output) and the event log; it can also report
//! progress and honour a cancellation flag.

use super::integrate::{Event, Observer, StepView};
use super::sensitivity::Columns;
use nalgebra::SVector;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Which samples to keep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Record {
    /// No samples (events are still kept).
    Nothing,
    /// The end point of every step (event points included).
    Steps,
    /// A uniform grid t0, t0 + dt, … from the dense output.
    Every(f64),
}

/// Keeps samples and events; optional progress callback and cancellation flag.
pub struct Recorder<'a, const N: usize> {
    record: Record,
    pub samples: Vec<(f64, SVector<f64, N>)>,
    /// ∂z/∂p at each sample, when asked for ([`Recorder::with_sensitivities`]).
    pub sensitivities: Vec<Columns<N>>,
    keep_sensitivities: bool,
    pub events: Vec<Event<N>>,
    next_index: u64,
    started: bool,
    t_first: f64,
    progress: Option<Box<dyn FnMut(f64) + 'a>>,
    cancel: Option<Arc<AtomicBool>>,
    limit: Option<Limit>,
    steps: u64,
}

/// The most a run may keep: samples plus events, and integrator steps. A run that would
/// pass either stops as cancelled, and [`Recorder::over_limit`] says why.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limit {
    pub rows: usize,
    pub steps: u64,
}

impl<'a, const N: usize> Recorder<'a, N> {
    pub fn new(record: Record) -> Self {
        Recorder {
            record,
            samples: Vec::new(),
            sensitivities: Vec::new(),
            keep_sensitivities: false,
            events: Vec::new(),
            next_index: 0,
            started: false,
            t_first: 0.0,
            progress: None,
            cancel: None,
            limit: None,
            steps: 0,
        }
    }

    /// Stop the run once it keeps more than `limit.rows` samples and events or takes
    /// more than `limit.steps` steps (memory and time stay bounded whatever t_end is).
    pub fn with_limit(mut self, limit: Limit) -> Self {
        self.limit = Some(limit);
        self
    }

    /// Whether the run passed its [`Limit`].
    pub fn over_limit(&self) -> bool {
        self.limit.is_some_and(|l| {
            self.samples.len() + self.events.len() > l.rows || self.steps > l.steps
        })
    }

    /// Keep ∂z/∂p beside every sample (the run must carry sensitivities).
    pub fn with_sensitivities(mut self) -> Self {
        self.keep_sensitivities = true;
        self
    }

    /// Keep a sample at t (and its sensitivities, if kept).
    fn keep(&mut self, step: &StepView<'_, N>, t: f64, z: SVector<f64, N>) {
        self.samples.push((t, z));
        if self.keep_sensitivities {
            self.sensitivities.push(step.sensitivity_at(t));
        }
    }

    /// Call `f(t)` after every step.
    pub fn with_progress(mut self, f: impl FnMut(f64) + 'a) -> Self {
        self.progress = Some(Box::new(f));
        self
    }

    /// Stop the run when `flag` becomes true.
    pub fn with_cancel(mut self, flag: Arc<AtomicBool>) -> Self {
        self.cancel = Some(flag);
        self
    }
}

impl<const N: usize> Observer<N> for Recorder<'_, N> {
    fn on_step(&mut self, step: &StepView<'_, N>) {
        self.steps += 1;
        if !self.started {
            self.started = true;
            self.t_first = step.t0;
            if self.record == Record::Steps {
                self.keep(step, step.t0, *step.z0);
            }
        }
        match self.record {
            Record::Nothing => {}
            Record::Steps => self.keep(step, step.t1, *step.z1),
            Record::Every(dt) => loop {
                let t = self.t_first + self.next_index as f64 * dt;
                // A tiny dt puts any number of samples into one step: stop at the limit.
                if t > step.t1 || self.over_limit() {
                    break;
                }
                self.keep(step, t, step.at(t));
                self.next_index += 1;
            },
        }
        if let Some(p) = self.progress.as_mut() {
            p(step.t1);
        }
    }

    fn on_event(&mut self, event: &Event<N>) {
        self.events.push(event.clone());
    }

    fn cancelled(&self) -> bool {
        self.over_limit()
            || self
                .cancel
                .as_ref()
                .is_some_and(|c| c.load(Ordering::Relaxed))
    }
}
