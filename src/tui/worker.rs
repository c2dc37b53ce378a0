//! The worker thread: one computation at a time (a figure or a simulation), off the UI
//! thread so the interface never freezes. A figure runs under a
//! [`Control`](crate::continuation::Control): the UI thread reads its point count for the
//! gauge and cancels it with `Esc`. A sweep reports its finished steps and is cancelled
//! through the hooks [`crate::sweep::sweep`] takes (a step callback and a cancel flag
//! checked at every integrator step). Results come back as messages on a channel.

use super::action::Msg;
use super::simulate::{SimRequest, simulate};
use crate::continuation::Control;
use crate::diagram::{DiagramError, Watch, compute_figure};
use crate::model::Params;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::time::Instant;

/// The running sweep's progress and cancel flag, shared with its thread.
#[derive(Default)]
struct SweepControl {
    cancel: AtomicBool,
    steps: AtomicUsize,
}

pub struct Worker {
    control: Option<Control>,
    sweep: Option<Arc<SweepControl>>,
    /// The number of the last job started.
    current: u64,
    /// When the running job started (none: no job).
    started: Option<Instant>,
    tx: Sender<Msg>,
    rx: Receiver<Msg>,
}

/// Run `f`, turning a panic into an error message (so a numerical bug shows as a failed
/// computation instead of a gauge that never finishes).
fn caught<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).map_err(|p| {
        let what = p
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| p.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        format!("the computation failed with an internal error: {what}")
    })
}

impl Default for Worker {
    fn default() -> Self {
        Worker::new()
    }
}

impl Worker {
    pub fn new() -> Worker {
        let (tx, rx) = channel();
        Worker {
            control: None,
            sweep: None,
            current: 0,
            started: None,
            tx,
            rx,
        }
    }

    /// A new job that continuation controls (progress, cancel): its number, its control and
    /// the channel its result goes to; the job before it is cancelled.
    fn start_controlled(&mut self) -> (u64, Control, std::sync::mpsc::Sender<Msg>) {
        self.cancel();
        self.current += 1;
        self.started = Some(Instant::now());
        let control = Control::new();
        self.control = Some(control.clone());
        self.sweep = None;
        (self.current, control, self.tx.clone())
    }

    /// Compute figure `figure` in the background; returns the job's number.
    pub fn compute(&mut self, figure: u32, params: Params, omega_max: f64) -> u64 {
        let (id, control, tx) = self.start_controlled();
        // (an mpsc `Sender` is `Sync`: Fig. 9's parallel chains may stream at once)
        let streamed = tx.clone();
        let watch = Watch::streaming(&control, move |branches| {
            let branches = branches.to_vec();
            let _ = streamed.send(Msg::Branches { id, branches });
        });
        std::thread::spawn(move || {
            let started = Instant::now();
            let result =
                caught(|| compute_figure(figure, &params, omega_max, &watch)).and_then(|r| {
                    r.map_err(|e| match e {
                        DiagramError::Cancelled => {
                            "cancelled; the stored figure is unchanged".into()
                        }
                        e => e.to_string(),
                    })
                });
            let _ = tx.send(Msg::Computed {
                id,
                figure,
                result,
                points: control.points(),
                seconds: started.elapsed().as_secs_f64(),
            });
        });
        id
    }

    /// Run a sweep in the background (its jumps matched to `fig9` if given); returns the
    /// job's number.
    pub fn sweep(
        &mut self,
        params: Params,
        settings: crate::sweep::SweepSettings,
        fig9: Option<crate::diagram::Figure>,
    ) -> u64 {
        self.cancel();
        self.current += 1;
        self.started = Some(Instant::now());
        let id = self.current;
        self.control = None;
        let control = Arc::new(SweepControl::default());
        self.sweep = Some(control.clone());
        let tx = self.tx.clone();
        std::thread::spawn(move || {
            let started = Instant::now();
            let on_step = |_: &crate::sweep::StepResult| {
                control.steps.fetch_add(1, Ordering::Relaxed);
            };
            let result =
                caught(|| crate::sweep::sweep(&params, &settings, &control.cancel, &on_step))
                    .and_then(|r| {
                        r.map_err(|e| match e {
                            crate::sweep::SweepError::Cancelled => {
                                "cancelled; the stored sweep is unchanged".into()
                            }
                            e => e.to_string(),
                        })
                    })
                    .map(|mut sw| {
                        if let Some(f) = &fig9 {
                            sw.match_to(&[f], params.clearance());
                        }
                        sw
                    });
            let _ = tx.send(Msg::Swept {
                id,
                result,
                seconds: started.elapsed().as_secs_f64(),
            });
        });
        id
    }

    /// Continue the attractor the full model settles onto at `omega` from `state` (a sweep
    /// step's end) as a branch of `fig9`, in the background; the result is the new Fig. 9
    /// (or why not). Returns the job's number.
    pub fn continue_seed(
        &mut self,
        params: Params,
        mut fig9: crate::diagram::Figure,
        omega: f64,
        state: [f64; 6],
    ) -> u64 {
        let (id, control, tx) = self.start_controlled();
        std::thread::spawn(move || {
            let started = Instant::now();
            let s = crate::diagram::periodic_branches::PeriodicSettings::default();
            let z0 = nalgebra::SVector::from(state);
            let watch = Watch::new(&control);
            let result = caught(|| {
                crate::diagram::seed::continue_into(
                    &params, &s, &mut fig9, omega, z0, 400.0, &watch,
                )
            })
            .and_then(|r| r.map_err(|e| e.to_string()))
            .and_then(|_| {
                if control.is_cancelled() {
                    Err("cancelled; the stored figure is unchanged".to_string())
                } else {
                    Ok(fig9)
                }
            });
            let _ = tx.send(Msg::Computed {
                id,
                figure: 9,
                result,
                points: control.points(),
                seconds: started.elapsed().as_secs_f64(),
            });
        });
        id
    }

    /// Simulate in the background; returns the job's number.
    pub fn simulate(&mut self, req: SimRequest) -> u64 {
        self.cancel();
        self.current += 1;
        self.started = Some(Instant::now());
        let id = self.current;
        self.control = None;
        self.sweep = None;
        let tx = self.tx.clone();
        std::thread::spawn(move || {
            let _ = tx.send(Msg::Simulated(
                id,
                caught(|| simulate(&req)).and_then(|r| r),
            ));
        });
        id
    }

    /// Whether a message ends the current job (then there is no progress to read).
    fn ends_current(&self, m: &Msg) -> bool {
        matches!(m, Msg::Computed { id, .. } | Msg::Simulated(id, _) | Msg::Swept { id, .. }
            if *id == self.current)
    }

    pub fn cancel(&self) {
        if let Some(c) = &self.control {
            c.cancel();
        }
        if let Some(s) = &self.sweep {
            s.cancel.store(true, Ordering::Relaxed);
        }
    }

    /// The running job's count of continuation points (sweep steps for a sweep, 0 for a
    /// simulation) and seconds since it started.
    pub fn progress(&self) -> Option<(usize, f64)> {
        let started = self.started?;
        let points = match (&self.control, &self.sweep) {
            (Some(c), _) => c.points(),
            (None, Some(s)) => s.steps.load(Ordering::Relaxed),
            (None, None) => 0,
        };
        Some((points, started.elapsed().as_secs_f64()))
    }

    /// Messages that have arrived.
    pub fn drain(&mut self) -> Vec<Msg> {
        let msgs: Vec<Msg> = self.rx.try_iter().collect();
        if msgs.iter().any(|m| self.ends_current(m)) {
            self.control = None;
            self.sweep = None;
            self.started = None;
        }
        msgs
    }

    /// Wait for the next message other than streamed branches (tests and benchmarks: the
    /// result of a job, or its failure).
    pub fn wait(&mut self, timeout: std::time::Duration) -> Option<Msg> {
        let deadline = Instant::now() + timeout;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.wait_any(left)? {
                Msg::Branches { .. } => continue,
                m => return Some(m),
            }
        }
    }

    /// Wait for the next message, streamed branches included.
    pub fn wait_any(&mut self, timeout: std::time::Duration) -> Option<Msg> {
        let m = self.rx.recv_timeout(timeout).ok();
        if m.as_ref().is_some_and(|m| self.ends_current(m)) {
            self.control = None;
            self.sweep = None;
            self.started = None;
        }
        m
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_panic_in_the_worker_becomes_an_error_message() {
        let hook = std::panic::take_hook();
        std::panic::set_hook(Box::new(|_| {}));
        let r: Result<(), String> = super::caught(|| panic!("singular matrix"));
        std::panic::set_hook(hook);
        assert_eq!(
            r.unwrap_err(),
            "the computation failed with an internal error: singular matrix"
        );
        assert_eq!(super::caught(|| 2), Ok(2));
    }
}
