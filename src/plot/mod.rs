//! SVG figures (plotters, SVG backend only).
