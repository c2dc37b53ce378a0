//! stickwhirl: bifurcation analysis of the Stick-slip Whirl Model of drillstring dynamics
//! (R. I. Leine, D. H. van Campen, W. J. G. Keultjes, J. Vib. Acoust. 124 (2002) 209–220).
//!
//! The crate is layered, and the dependencies point one way:
//! `cli` → `plot` → `dynamics` → `model`.
//! * [`model`]: parameters, force laws, vector fields of the smooth pieces.
//! * [`dynamics`]: the Filippov system — modes, switching boundaries, sliding modes,
//!   saltation matrices — and the project's own event-driven Runge–Kutta integrator.
//! * [`sweep`]: quasi-static sweeps of ω and their hysteresis (above `dynamics` and
//!   `diagram`, whose bifurcations the jumps are matched to).
//! * [`plot`]: SVG figures.
//! * [`cli`]: the command line.
//! * [`tui`]: the lab notebook, a terminal UI over the library (nothing below it knows it).

pub mod check;
pub mod cli;
pub mod continuation;
pub mod diagram;
pub mod dynamics;
pub mod model;
pub mod plot;
pub mod session;
pub mod sweep;
pub mod tui;
