//! One sweep direction: ω changed in steps, the end state of one step the start of the
//! next; each step a transient (not measured) and a window whose measures classify it.
//!
//! The full model is integrated in stationary coordinates throughout: they are valid at
//! r = 0, where the stick-slip cycle P1 lives and where every step's seed starts, and they
//! are equally exact in whirl, so no step has to change coordinates mid-sweep.

use super::classify::{Measures, Recurrence, Thresholds, classify, recurrence};
use super::{Direction, StepResult, SweepError, SweepSettings};
use crate::dynamics::{
    Boundary, Event, EventKind, Filippov, IntegrationError, Observer, Options, StepView, integrate,
};
use crate::model::{Form, FullStationary, Params};
use nalgebra::SVector;
use std::sync::atomic::{AtomicBool, Ordering};

/// The state of the full model in stationary coordinates (x, y, ẋ, ẏ, φ, φ̇).
pub type State = SVector<f64, 6>;

/// Tolerance of the steady test: r and w vary by less than this fraction of their scales
/// (R_c and max(ω, 1 rad/s)) over the window. A stable equilibrium left after the
/// transient decays far below it; any limit cycle of the model varies by orders more.
const STEADY_TOL: f64 = 1e-5;

/// Tolerance of the periodicity test on the section points, scaled as in
/// [`Window::section_point`]: loose enough for a cycle still converging at a slow
/// multiplier after the transient, tight enough that a quasi-periodic torus (whose points
/// are spread over a closed curve of size comparable to the motion) does not pass.
const PERIOD_TOL: f64 = 1e-3;

/// Seed the lateral imperfection: the rotor is displaced by `eps` along x, unless it is
/// already further out than that (then the motion is left alone, so that a whirl is not
/// disturbed at each step). Returns whether it seeded.
pub fn seed(z: &mut State, eps: f64) -> bool {
    let r = z[0].hypot(z[1]);
    if r >= eps {
        return false;
    }
    if r > 0.0 {
        z[0] *= eps / r;
        z[1] *= eps / r;
    } else {
        z[0] = eps;
    }
    true
}

/// The ω values of a direction, from its start to its end in steps of `step` (the last one
/// exactly at the end, even when the span is not a whole number of steps).
pub fn omegas(s: &SweepSettings, d: Direction) -> Vec<f64> {
    let (lo, hi) = (s.from.min(s.to), s.from.max(s.to));
    let n = ((hi - lo) / s.step - 1e-9).ceil().max(0.0) as usize;
    let mut up: Vec<f64> = (0..n).map(|i| lo + i as f64 * s.step).collect();
    up.push(hi);
    if d == Direction::Down {
        up.reverse();
    }
    up
}

/// Integrate one direction of a sweep. `on_step` is called after each step (for progress);
/// `cancel` stops the run at the next integrator step.
pub fn run_direction(
    params: &Params,
    s: &SweepSettings,
    direction: Direction,
    cancel: &AtomicBool,
    on_step: &(dyn Fn(&StepResult) + Sync),
) -> Result<Vec<StepResult>, SweepError> {
    let th = Thresholds::for_clearance(params.clearance());
    let mut z = s.initial.map_or_else(State::zeros, State::from);
    let mut out = Vec::new();
    for omega in omegas(s, direction) {
        let seeded = seed(&mut z, s.imperfection);
        let error = |error| match error {
            IntegrationError::Cancelled { .. } => SweepError::Cancelled,
            error => SweepError::Integration {
                omega,
                direction,
                error,
            },
        };
        // A failed step is run again at tolerances a hundred times tighter (the event
        // location near a w = 0 reversal is sensitive to them); a second failure stops
        // the sweep with its reason.
        let (retried, (m, end)) = match run_step(params, omega, z, s, cancel) {
            Ok(done) => (false, done),
            Err(IntegrationError::Cancelled { .. }) => return Err(SweepError::Cancelled),
            Err(_) => {
                let tighter = SweepSettings {
                    options: Options {
                        rtol: (s.options.rtol * 1e-2).max(1e-14),
                        atol: s.options.atol * 1e-2,
                        ..s.options
                    },
                    ..s.clone()
                };
                (
                    true,
                    run_step(params, omega, z, &tighter, cancel).map_err(error)?,
                )
            }
        };
        z = end;
        let step = StepResult {
            direction,
            omega,
            class: classify(&m, &th),
            seeded,
            retried,
            measures: m,
            end_state: end.into(),
            branch: None,
        };
        on_step(&step);
        out.push(step);
    }
    Ok(out)
}

/// One step at fixed ω: the transient, then the measured window.
pub fn run_step(
    params: &Params,
    omega: f64,
    z0: State,
    s: &SweepSettings,
    cancel: &AtomicBool,
) -> Result<(Measures, State), IntegrationError> {
    let sys = Filippov::exact(FullStationary {
        params: *params,
        omega,
    });
    let opts = Options {
        variational: false,
        ..s.options
    };
    let mut idle = Window::idle(cancel);
    let z1 = integrate(&sys, 0.0, z0, s.transient, &opts, &mut idle)?.z;
    measure(&sys, z1, s.transient, s.dwell, &opts, cancel)
}

/// Integrate `sys` from (t0, z0) over `dwell` and return the window's measures and the end
/// state.
pub fn measure(
    sys: &Filippov<FullStationary, 6>,
    z0: State,
    t0: f64,
    dwell: f64,
    opts: &Options,
    cancel: &AtomicBool,
) -> Result<(Measures, State), IntegrationError> {
    let mut w = Window::new(sys, cancel, (t0, dwell));
    let out = integrate(sys, t0, z0, t0 + dwell, opts, &mut w)?;
    Ok((w.finish(dwell), out.z))
}

/// The observer of a measured window: time integrals by Simpson's rule on each step's
/// dense output, extremes at the step's three nodes, event counts, and the points where
/// φ̇ crosses 0 downward (located by bisection on the dense output).
struct Window<'a> {
    sys: Option<&'a Filippov<FullStationary, 6>>,
    cancel: &'a AtomicBool,
    r_int: f64,
    torque_int: f64,
    whirl_int: f64,
    stick: f64,
    contact: f64,
    rolling: f64,
    r: (f64, f64),
    w: (f64, f64),
    stick_events: u32,
    reversal_events: u32,
    contact_events: u32,
    rolling_events: u32,
    events: u32,
    section: Vec<[f64; 4]>,
    /// The times of the section points.
    section_times: Vec<f64>,
    /// The window's start and length, and the extremes of w and the largest r in its
    /// first and its last quarter (for [`Measures::growth`]).
    span: (f64, f64),
    w_quarters: [(f64, f64); 2],
    r_quarters: [f64; 2],
}

impl<'a> Window<'a> {
    fn new(sys: &'a Filippov<FullStationary, 6>, cancel: &'a AtomicBool, span: (f64, f64)) -> Self {
        Window {
            sys: Some(sys),
            span,
            ..Window::idle(cancel)
        }
    }

    /// Watches only for cancellation (the transient).
    fn idle(cancel: &'a AtomicBool) -> Self {
        Window {
            sys: None,
            cancel,
            r_int: 0.0,
            torque_int: 0.0,
            whirl_int: 0.0,
            stick: 0.0,
            contact: 0.0,
            rolling: 0.0,
            r: (f64::INFINITY, f64::NEG_INFINITY),
            w: (f64::INFINITY, f64::NEG_INFINITY),
            stick_events: 0,
            reversal_events: 0,
            contact_events: 0,
            rolling_events: 0,
            events: 0,
            section: Vec::new(),
            section_times: Vec::new(),
            span: (0.0, 0.0),
            w_quarters: [(f64::INFINITY, f64::NEG_INFINITY); 2],
            r_quarters: [0.0; 2],
        }
    }

    /// How much the motion grew over the window: the larger of the ratios, last quarter
    /// to first, of the spread of w and of the largest r. A spread or an r below the steady
    /// test's tolerance counts as that tolerance, so that rounding-sized motions give no
    /// ratio.
    fn growth(&self, p: &Params, ws: f64) -> f64 {
        let spread = |(lo, hi): (f64, f64)| (hi - lo).max(STEADY_TOL * ws);
        let r = |r: f64| r.max(STEADY_TOL * p.clearance());
        let [w0, w1] = self.w_quarters.map(spread);
        let [r0, r1] = self.r_quarters.map(r);
        (w1 / w0).max(r1 / r0)
    }

    /// The rotation-invariant coordinates of a state on the section φ̇ = 0, scaled: r and
    /// ṙ by R_c (and ω for the speed), the tangential speed r Ω likewise, φ by T_0/k_φ (the
    /// twist the friction level holds).
    fn section_point(p: &Params, omega: f64, z: &State) -> [f64; 4] {
        let r = z[0].hypot(z[1]);
        let (rd, r_om) = if r > 0.0 {
            (
                (z[0] * z[2] + z[1] * z[3]) / r,
                (z[0] * z[3] - z[1] * z[2]) / r,
            )
        } else {
            (0.0, 0.0)
        };
        let v = p.values();
        let (rc, ws) = (p.clearance(), omega.max(1.0));
        [
            r / rc,
            rd / (rc * ws),
            r_om / (rc * ws),
            z[4] * v.k_phi / v.t0,
        ]
    }

    fn finish(self, dwell: f64) -> Measures {
        let steady = self.events == 0
            && self.sys.is_some_and(|sys| {
                let p = sys.form.params;
                let ws = sys.form.omega.max(1.0);
                self.r.1 - self.r.0 <= STEADY_TOL * p.clearance()
                    && self.w.1 - self.w.0 <= STEADY_TOL * ws
            });
        let growth = self.sys.map_or(0.0, |sys| {
            self.growth(&sys.form.params, sys.form.omega.max(1.0))
        });
        let recurrence = if steady {
            Recurrence::Steady
        } else {
            recurrence(&self.section, PERIOD_TOL)
        };
        let period = match recurrence {
            Recurrence::Periodic(k) => {
                let t = &self.section_times;
                let k = k as usize;
                (t.len() > k).then(|| t[t.len() - 1] - t[t.len() - 1 - k])
            }
            _ => None,
        };
        Measures {
            duration: dwell,
            r_mean: self.r_int / dwell,
            r_min: self.r.0,
            r_max: self.r.1,
            w_min: self.w.0,
            w_max: self.w.1,
            torque_mean: self.torque_int / dwell,
            stick_fraction: self.stick / dwell,
            contact_fraction: self.contact / dwell,
            rolling_fraction: self.rolling / dwell,
            whirl_mean: self.whirl_int / dwell,
            stick_events: self.stick_events,
            reversal_events: self.reversal_events,
            contact_events: self.contact_events,
            rolling_events: self.rolling_events,
            events: self.events,
            recurrence,
            period,
            growth,
        }
    }
}

impl Observer<6> for Window<'_> {
    fn on_step(&mut self, step: &StepView<'_, 6>) {
        let Some(sys) = self.sys else { return };
        let h = step.t1 - step.t0;
        if h <= 0.0 {
            return;
        }
        let zm = step.at(0.5 * (step.t0 + step.t1));
        let nodes = [step.z0, &zm, step.z1];
        let f = &sys.form;
        let simpson =
            |g: &dyn Fn(&State) -> f64| h / 6.0 * (g(nodes[0]) + 4.0 * g(nodes[1]) + g(nodes[2]));
        self.r_int += simpson(&|z| f.radius(z));
        self.torque_int += simpson(&|z| sys.closure(step.mode, z).t_f);
        self.whirl_int += simpson(&|z| z[0] * z[3] - z[1] * z[2]);
        let (start, dwell) = self.span;
        let times = [step.t0, 0.5 * (step.t0 + step.t1), step.t1];
        for (z, t) in nodes.into_iter().zip(times) {
            let (r, w) = (f.radius(z), f.rotor_speed(z));
            self.r = (self.r.0.min(r), self.r.1.max(r));
            self.w = (self.w.0.min(w), self.w.1.max(w));
            let quarter = if t <= start + 0.25 * dwell {
                Some(0)
            } else if t >= start + 0.75 * dwell {
                Some(1)
            } else {
                None
            };
            if let Some(q) = quarter {
                let (lo, hi) = self.w_quarters[q];
                self.w_quarters[q] = (lo.min(w), hi.max(w));
                self.r_quarters[q] = self.r_quarters[q].max(r);
            }
        }
        if step.mode.stick() {
            self.stick += h;
        }
        if step.mode.in_contact() {
            self.contact += h;
        }
        if step.mode.pure_rolling() {
            self.rolling += h;
        }
        if step.z0[5] > 0.0 && step.z1[5] <= 0.0 {
            let (mut a, mut b) = (step.t0, step.t1);
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                if step.at(m)[5] > 0.0 { a = m } else { b = m }
            }
            let z = step.at(b);
            self.section
                .push(Window::section_point(&f.params, f.omega, &z));
            self.section_times.push(b);
        }
    }

    fn on_event(&mut self, e: &Event<6>) {
        if self.sys.is_none() {
            return;
        }
        self.events += 1;
        match e.kind {
            EventKind::StickStart => self.stick_events += 1,
            EventKind::Crossing if e.boundary == Boundary::RotorSpeedZero => {
                self.reversal_events += 1
            }
            EventKind::ContactStart => self.contact_events += 1,
            EventKind::RollStart => self.rolling_events += 1,
            _ => {}
        }
    }

    fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_displaces_only_a_rotor_nearer_than_the_imperfection() {
        let mut z = State::zeros();
        assert!(seed(&mut z, 0.01));
        assert_eq!(z[0].hypot(z[1]), 0.01);
        let mut z = State::from([0.003, -0.004, 0.0, 0.0, 0.0, 0.0]);
        assert!(seed(&mut z, 0.01));
        assert!((z[0].hypot(z[1]) - 0.01).abs() < 1e-15);
        assert!(
            (z[1] / z[0] - (-0.004 / 0.003)).abs() < 1e-12,
            "direction kept"
        );
        let mut whirl = State::from([1.0, 0.2, 0.0, 0.0, 0.0, 0.0]);
        let before = whirl;
        assert!(!seed(&mut whirl, 0.01));
        assert_eq!(whirl, before);
    }

    #[test]
    fn omegas_cover_the_span_and_end_exactly() {
        let s = SweepSettings {
            from: 1.0,
            to: 2.0,
            step: 0.3,
            ..SweepSettings::default()
        };
        let up = omegas(&s, Direction::Up);
        assert_eq!(up.len(), 5);
        assert_eq!(*up.last().unwrap(), 2.0);
        assert!(
            up.windows(2)
                .all(|w| w[1] > w[0] && w[1] - w[0] <= 0.3 + 1e-12)
        );
        let mut down = omegas(&s, Direction::Down);
        down.reverse();
        assert_eq!(down, up);
        let exact = SweepSettings {
            step: 0.25,
            ..s.clone()
        };
        assert_eq!(
            omegas(&exact, Direction::Up),
            vec![1.0, 1.25, 1.5, 1.75, 2.0]
        );
    }
}
