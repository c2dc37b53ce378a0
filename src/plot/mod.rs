//! SVG figures with plotters (its SVG backend only: text is written as SVG text, so no
//! font files are needed on a headless workstation).

mod diagram;
mod sweep;
mod timeseries;

pub use diagram::figure_svg;
pub use sweep::{stable_runs, sweep_svg};
pub use timeseries::{SimulationTrace, simulation_svg};

/// Why a figure could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot draw {path}: {message}")]
pub struct PlotError {
    pub path: std::path::PathBuf,
    pub message: String,
}
