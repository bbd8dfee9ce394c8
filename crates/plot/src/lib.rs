//! Headless PNG charts for sulky: stacked time series, Bode plots and heat maps.
//!
//! Every chart is one call that takes a path, a title, labels and plain `f64` slices, and
//! writes a PNG file: [`time_series`] (one panel per series on a shared x axis, or one file
//! per series with [`time_series_each`]), [`time_series_groups`] (several series overlaid
//! on one axis per panel, as a [`Group`], named in a legend), [`bode`] and [`heat_map`].
//! Each has a `_with` variant that takes [`PlotOptions`] (size, decimation, a heat map's
//! [`ColourScale`]). Each returns a [`PlotReport`] that says how many points were drawn and
//! how many were left out.
//!
//! # Example
//!
//! The Bode plot of a mass on a spring with ζ = 0.1, H(r) = 1 / (1 − r² + 2iζr) over the
//! frequency ratio r, written as an 800 × 500 PNG:
//!
//! ```
//! use sulky_plot::{PlotOptions, bode_with};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let r: Vec<f64> = (0..200).map(|i| 10f64.powf(-1.0 + 2.0 * i as f64 / 199.0)).collect();
//! let (mut magnitude, mut phase) = (Vec::new(), Vec::new());
//! for &r in &r {
//!     let (re, im) = (1.0 - r * r, 0.2 * r); // H = 1 / (re + i·im)
//!     magnitude.push(1.0 / re.hypot(im));
//!     phase.push(-im.atan2(re).to_degrees());
//! }
//! let path = std::env::temp_dir().join(format!("sulky-plot-doc-{}.png", std::process::id()));
//! let options = PlotOptions { width: 800, height: 500, ..PlotOptions::default() };
//! let report = bode_with(&path, "SDOF, ζ = 0.1", &r, &magnitude, &phase, &options)?;
//! assert_eq!((report.points, report.skipped), (200, 0));
//!
//! let png = std::fs::read(&path)?;
//! std::fs::remove_file(&path)?;
//! assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n"); // the PNG signature
//! assert_eq!(&png[16..24], [0, 0, 3, 32, 0, 0, 1, 244]); // IHDR: 800 × 500
//! # Ok(())
//! # }
//! ```
//!
//! # Design decisions
//!
//! **No system fonts.** Charts are drawn by plotters into memory with its `ab_glyph` text
//! backend and one embedded TrueType face, DejaVu Sans (`assets/`, about 742 KiB of the
//! binary). A chart looks the same on a bare CI container, a laptop and a cluster node, and
//! nothing depends on fontconfig. plotters' `ttf` feature (font-kit) is not used.
//!
//! **Bad data is drawn, not refused.** NaN and infinite samples (a diverged simulation, a
//! zero magnitude in a Bode plot) are left out as gaps in the line; the panel says how many
//! and [`PlotReport::skipped`] counts them. Constant data gets a padded range instead of a
//! zero-height axis. Only data with nothing drawable at all, mismatched lengths and
//! unordered heat-map grids are errors, and no input panics.
//!
//! **Long series are reduced per pixel column.** Past [`PlotOptions::decimate_above`]
//! points (20 000 by default), a line keeps the first, lowest, highest and last sample of
//! each pixel column in their original order: the picture is unchanged, peaks included, and
//! a million samples draw in milliseconds.
//!
//! **Nothing is drawn over the data.** A legend, a y description too long for a short
//! panel and the note of points left out go into a strip above the plot, outside it, so no
//! label can hide a curve wherever the curve goes; stacked panels share the strip's height
//! so their plots stay equally high.
//!
//! **A heat map says when its colours are logarithmic.** Values over more than three
//! decades are coloured by log10 unless [`PlotOptions::colour_scale`] says otherwise; the
//! colour bar then reads `…, log10 scale` with ticks at decades of the values themselves,
//! and the footnote gives the minimum and maximum as values, never as logarithms.
//!
//! **Ticks and labels are chosen here.** An axis picks round steps (multiples of 45° on
//! phase axes, decades on log axes) and prints every tick with the same number of decimals,
//! switching to scientific notation outside 1e-3..1e5; label areas are sized from the real
//! label widths so stacked panels line up.
//!
//! **Encoded with `png`, written once.** The image is drawn in memory and written only when
//! it is complete, so a failed chart leaves no half-written file; every error names the file.
#![cfg_attr(test, allow(clippy::float_cmp, reason = "tests compare exact values"))]

use std::path::PathBuf;

mod axis;
mod bode;
mod canvas;
mod error;
mod font;
mod frame;
mod heat_map;
mod legend;
mod options;
mod panel;
mod style;
mod text;
mod time_series;
mod trace;

pub use bode::{bode, bode_with};
pub use error::PlotError;
pub use font::FONT_TTF;
pub use heat_map::{heat_map, heat_map_with};
pub use options::{ColourScale, MAX_SIDE, MIN_SIZE, OptionsError, PlotOptions};
pub use time_series::{
    Group, Series, file_stem, group_label, time_series, time_series_each, time_series_each_with,
    time_series_groups, time_series_groups_with, time_series_with,
};

/// What a chart drew.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlotReport {
    /// The PNG file written.
    pub path: PathBuf,
    /// Points (or heat-map cells) drawn, before decimation.
    pub points: usize,
    /// Points (or cells) with a non-finite value, left out as gaps (grey cells in a heat map).
    pub skipped: usize,
}
