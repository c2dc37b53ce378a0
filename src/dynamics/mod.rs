//! The Stick-slip Whirl Model as a Filippov system, and the project's own event-driven
//! integrator for it.
//!
//! No ODE crate handles sliding modes and saltation matrices, so this module is written
//! here: [`mode`] names the discrete states and boundaries, [`filippov`] gives each mode its
//! vector field and switching surfaces and decides the transitions (exactly, or by the
//! switch model), [`rk`] is the Dormand–Prince stepper with dense output, [`locate`] is the
//! event locator (the watch list of surfaces, the first crossing within a step, the hidden
//! dip, the refinement of the event time), [`saltation`] gives the jump of the fundamental
//! matrix (and of the parameter sensitivities of [`sensitivity`]), and [`integrate`] is the
//! loop that ties them together.

pub mod filippov;
pub mod integrate;
pub mod locate;
pub mod mode;
pub mod record;
pub mod rk;
pub mod saltation;
pub mod sensitivity;

pub use filippov::{Filippov, Policy};
pub use integrate::{
    Event, IntegrationError, NoObserver, Observer, OmegaColumn, Options, Outcome, Stats, StepView,
    integrate, integrate_with_sensitivity,
};
pub use mode::{Boundary, ContactId, EventKind, Friction, Mode, Wall};
pub use record::{Limit, Record, Recorder};
pub use sensitivity::{MAX_PARAMS, ParamSet, Sensitivity};
