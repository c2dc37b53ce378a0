//! stickwhirl: bifurcation analysis of the Stick-slip Whirl Model of drillstring dynamics
//! (R. I. Leine, D. H. van Campen, W. J. G. Keultjes, J. Vib. Acoust. 124 (2002) 209–220).
//!
//! The crate is layered, and the dependencies point one way (each uses only those to its
//! right): `tui`, `cli` → `plot` → `map` → `session`, `sweep` → `diagram` → `continuation` →
//! `dynamics` → `model`.
//! * [`model`]: parameters, force laws, vector fields of the smooth pieces.
//! * [`dynamics`]: the Filippov system — modes, switching boundaries, sliding modes,
//!   saltation matrices — and the project's own event-driven Runge–Kutta integrator.
//! * [`continuation`]: the project's own pseudo-arclength continuation, equilibria and
//!   shooting problems, smooth and discontinuous bifurcation detection.
//! * [`diagram`]: the paper's Figs. 6–12 as recipes over the continuation.
//! * [`sweep`]: quasi-static sweeps of ω and their hysteresis (jumps matched to the
//!   diagram's bifurcations).
//! * [`map`]: attractor maps over (ω, a second parameter): rows of sweeps, basins of
//!   random starts, shards and their merge, Slurm job arrays.
//! * [`check`]: the closed forms of `stickwhirl-analytics` against the continuation.
//! * [`plot`]: SVG figures; [`session`]: the YAML session files.
//! * [`cli`]: the command line; [`tui`]: the lab notebook, a terminal UI over the library
//!   (nothing below it knows it).

pub mod check;
pub mod cli;
pub mod continuation;
pub mod diagram;
pub mod dynamics;
pub mod map;
pub mod model;
pub mod plot;
pub mod session;
pub mod sweep;
pub mod tui;
