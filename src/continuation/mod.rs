//! Continuation of solution branches and detection of their bifurcations — the project's
//! own, since no crate handles the boundary points of a Filippov system.
//!
//! A [`Problem`] is data (residual, Jacobian, spectrum, region of its smooth piece); one
//! loop, [`continue_branch`], runs them all. Equilibria of a mode are one problem
//! ([`equilibrium`]).

pub mod control;
pub mod curves;
pub mod engine;
pub mod equilibrium;
pub mod extrapolate;
pub mod hopf;
pub mod layer;
pub mod palc;
pub mod periodic;
pub mod problem;
pub mod spectrum;
pub mod switch;

pub use control::Control;
pub use palc::{
    Branch, Change, Detection, Location, Observer, Point, Quiet, Settings, StopReason,
    continue_branch, solve_at, start, step_from,
};
pub use problem::{Problem, ProblemError, Spectrum, SpectrumKind};
