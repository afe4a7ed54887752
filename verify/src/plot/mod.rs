//! PNG plots of verification results (plotters, bitmap backend, bundled
//! font — no fontconfig/freetype system libraries).
//!
//! The plot code takes plain data (slices and the small `…Spec` structs
//! below) and knows nothing about the model or the FD solver. Every entry
//! point has the form `fn(path: &Path, spec: &XxxSpec) -> Result<()>` and
//! writes the PNG atomically ([`crate::atomic`]). Degenerate data (empty
//! series, one point, NaN, values ≤ 0 on a log axis, huge dynamic ranges)
//! never panics: unshowable points are skipped and counted in a note under
//! the plot, and a plot with nothing to show says "no data" and why. Specs
//! are `Serialize`, so the numbers behind a plot can go straight into the
//! report's `series`.
//!
//! | plot | entry point | spec |
//! |---|---|---|
//! | error map of a 2D slice | [`heatmap()`] | [`HeatmapSpec`] |
//! | the same, electrode layers zoomed (graded grids) | [`heatmap_zoomed()`] | [`HeatmapSpec`], [`ElectrodeZoom`] |
//! | lines: truncation, observed order, trajectories | [`lines()`] | [`LinesSpec`] |
//! | several line panels on one page (curves of different magnitude) | [`panels()`] | [`PanelsSpec`] |
//! | error vs wall time | [`pareto()`] | [`ParetoSpec`] |
//! | amplification factor vs K·dt | [`stability()`] | [`StabilitySpec`] |
//!
//! How to read each plot: `results/README.md`.

// Units in brackets (`[m]`, `[V]`) and reference keys are text, not links.
#![allow(rustdoc::broken_intra_doc_links)]

mod axis;
mod canvas;
pub mod colormap;
mod font;
mod frame;
mod heatmap;
mod lines;
mod panels;
mod pareto;
mod stability;
mod zoomed;

pub use axis::Scale;
pub use canvas::DEFAULT_SIZE;
pub use font::{ensure_font, FAMILY};
pub use heatmap::{heatmap, HeatmapSpec, MAX_DECADES};
pub use lines::{lines, LineSeries, LinesSpec, ReferenceSlope};
pub use panels::{panels, Panel, PanelsSpec};
pub use pareto::{pareto, pareto_front, ParetoPoint, ParetoSpec};
pub use stability::{stability, StabilityCurve, StabilitySpec};
pub use zoomed::{heatmap_zoomed, ElectrodeZoom};
