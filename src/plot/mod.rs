//! SVG figures with plotters (its SVG backend only: text is written as SVG text, so no
//! font files are needed on a headless workstation).
//!
//! Every figure is drawn at a size on paper with one font size ([`FigureStyle`]); its
//! labels are placed by [`labels`] so that none covers another, a marker or an axis, and
//! its legend says what the line styles and marker shapes mean.

mod annotate;
mod axes;
mod curve;
mod diagram;
mod key;
pub mod labels;
mod legend;
mod map;
mod style;
mod sweep;
pub mod text;
mod timeseries;

use annotate::{draw_labels, finish};
pub use curve::{codim2_short, curve_svg};
pub use diagram::{figure_svg, marker_of};
pub use key::key_path;
pub use legend::Marker;
pub use map::{class_color, map_svg, share_parts};
pub use style::{FigureStyle, PX_PER_MM};
pub use sweep::{stable_runs, sweep_svg};
pub use timeseries::{SimulationTrace, simulation_svg};

/// Why a figure could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot draw {path}: {message}")]
pub struct PlotError {
    pub path: std::path::PathBuf,
    pub message: String,
}

/// What a figure writer wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct Written {
    /// The figure, and its key when labels had to be numbered.
    pub files: Vec<std::path::PathBuf>,
    /// How many points are numbered (listed in the key).
    pub numbered: usize,
    /// How many of those found no room even for their number: they are in the key only.
    pub key_only: usize,
}
