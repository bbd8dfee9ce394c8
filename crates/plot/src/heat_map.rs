//! Heat maps of a two-parameter sweep, with a colour bar and the minimum and maximum marked.

use std::path::Path;

use plotters::coord::Shift;
use plotters::element::{Circle, PathElement, TriangleMarker};
use plotters::prelude::{ChartBuilder, ColorMap, DrawingArea, DrawingBackend, ViridisRGB};
use plotters::style::{BLACK, Color, RGBColor, WHITE};

use crate::PlotReport;
use crate::axis::{Axis, Steps, significant};
use crate::canvas;
use crate::error::{DrawFailure, PlotError};
use crate::frame::{self, Frame, Side};
use crate::options::PlotOptions;
use crate::panel;
use crate::style;
use crate::text::{Setting, Typeface};
use crate::trace::{finite_range, widen_if_flat, widen_log_if_flat};

/// Height of the strip under the map that names the minimum and maximum.
const FOOT: u32 = 34;
/// Height of a second footnote row, where one does not hold it all.
const FOOT_ROW: u32 = 22;
/// Width of the colour bar itself.
const BAR: u32 = 22;

/// Draws `z` over the grid `x` × `y` as coloured cells with the default [`PlotOptions`],
/// with a colour bar labelled `z_label`, a circle on the smallest value and a triangle on
/// the largest, both named with their values under the map.
///
/// `z` holds one row per y value: `z[j * x.len() + i]` is the value at `(x[i], y[j])`, so
/// its length is `x.len() * y.len()`. Grid values must be finite and strictly increasing,
/// and need not be evenly spaced: each cell reaches halfway to its neighbours. Non-finite z
/// values are drawn grey and counted in [`PlotReport::skipped`]. A constant `z` is drawn in
/// the middle colour of a bar widened to ±10 %.
///
/// Labels carry their units in brackets (`k [kg/s^2]`, `amplitude(theta) [rad]`); the
/// footnote names the places of the minimum and maximum by the axes' names and gives the
/// values in the colour bar's unit. The colours follow [`PlotOptions::colour_scale`]: by
/// default log10 when every finite value is positive and they span more than three decades,
/// and then the bar reads `amplitude(theta) [rad], log10 scale` with its ticks at whole
/// decades of the values themselves (0.01, 0.1, 1, 10), never their logarithms; values that
/// are not positive are grey on a log scale.
///
/// # Errors
///
/// [`PlotError::Empty`] for an empty grid or a `z` without a finite value (without a
/// positive one on a log scale),
/// [`PlotError::LengthMismatch`] when `z` is not `x.len() * y.len()` long,
/// [`PlotError::NotIncreasing`] for a grid axis out of order, and the errors of writing
/// the file.
#[expect(
    clippy::too_many_arguments,
    reason = "each axis comes as a label and its values, in reading order"
)]
pub fn heat_map(
    path: &Path,
    title: &str,
    x_label: &str,
    x: &[f64],
    y_label: &str,
    y: &[f64],
    z_label: &str,
    z: &[f64],
) -> Result<PlotReport, PlotError> {
    heat_map_with(
        path,
        title,
        x_label,
        x,
        y_label,
        y,
        z_label,
        z,
        &PlotOptions::default(),
    )
}

/// [`heat_map`] with chosen [`PlotOptions`].
///
/// # Errors
///
/// As [`heat_map`], and [`PlotError::Options`] for options out of range.
#[expect(
    clippy::too_many_arguments,
    reason = "each axis comes as a label and its values, in reading order"
)]
pub fn heat_map_with(
    path: &Path,
    title: &str,
    x_label: &str,
    x: &[f64],
    y_label: &str,
    y: &[f64],
    z_label: &str,
    z: &[f64],
    options: &PlotOptions,
) -> Result<PlotReport, PlotError> {
    options.validate().map_err(|source| PlotError::Options {
        path: path.to_path_buf(),
        source,
    })?;
    for (label, values) in [(x_label, x), (y_label, y)] {
        if values.is_empty() {
            return Err(PlotError::Empty {
                path: path.to_path_buf(),
                what: format!("no {} values", name_of(label)),
            });
        }
        increasing(path, label, values)?;
    }
    let cells = x.len().saturating_mul(y.len());
    if z.len() != cells {
        return Err(PlotError::LengthMismatch {
            path: path.to_path_buf(),
            what: format!(
                "z (one value per {} for each {}, row by row)",
                name_of(x_label),
                name_of(y_label)
            ),
            expected: cells,
            found: z.len(),
        });
    }
    let log = options.colour_scale.is_log(z);
    let drawable = |v: f64| v.is_finite() && (!log || v > 0.0);
    let Some((z_min, z_max)) = finite_range(z.iter().copied().filter(|&v| drawable(v))) else {
        let what = if log {
            format!("z has no positive finite value for a log10 colour scale ({cells} cells)")
        } else {
            format!("z has no finite value ({cells} NaN or infinite)")
        };
        return Err(PlotError::Empty {
            path: path.to_path_buf(),
            what,
        });
    };
    let skipped = z.iter().filter(|&&v| !drawable(v)).count();
    let (lowest, highest) = extremes(z, drawable);

    let (x_edges, y_edges) = (edges(x), edges(y));
    let (width, height) = (options.width, options.height);
    let x_axis = Axis::linear(
        x_edges[0],
        x_edges[x.len()],
        (width as usize / 110).clamp(3, 10),
        Steps::Decimal,
    );
    let y_target = (height as usize / 60).clamp(3, 10);
    let y_axis = Axis::linear(y_edges[0], y_edges[y.len()], y_target, Steps::Decimal);
    let z_axis = if log {
        let (lo, hi) = widen_log_if_flat(z_min, z_max);
        Axis::log10(lo, hi, y_target)
    } else {
        let (lo, hi) = widen_if_flat(z_min, z_max);
        Axis::linear(lo, hi, y_target, Steps::Decimal)
    };
    let bar_label = colour_bar_label(z_label, log);
    let note = footnote_parts(
        (name_of(x_label), name_of(y_label)),
        unit_of(z_label),
        (z[lowest], at_cell(x, y, lowest)),
        (z[highest], at_cell(x, y, highest)),
        skipped,
        log,
    );
    let colour_of = |v: f64| -> RGBColor {
        let t = z_axis.fraction(v);
        if drawable(v) && t.is_finite() {
            ViridisRGB.get_color(t.clamp(0.0, 1.0))
        } else {
            style::MISSING
        }
    };

    canvas::render(path, width, height, |root, face| {
        let body = panel::draw_title(root, face, title)?;
        let (_, body_height) = body.dim_in_pixel();
        let (body_width, _) = body.dim_in_pixel();
        let foot_height =
            FOOT + FOOT_ROW * (footnote_rows(face, &note, body_width).len() as u32 - 1);
        let (maps, foot) = body.split_vertically(body_height.saturating_sub(foot_height));
        let bar_labels = frame::y_label_width(face, &[&z_axis]);
        let (map_width, _) = maps.dim_in_pixel();
        let (map_area, bar_area) =
            maps.split_horizontally(map_width.saturating_sub(BAR + 12 + bar_labels));

        // The map: one colour per pixel, the cell under the pixel's centre.
        let left = frame::y_label_width(face, &[&y_axis]);
        let mut chart = ChartBuilder::on(&map_area)
            .margin_top(style::PANEL_GAP)
            .margin_right(16)
            .margin_left(4)
            .y_label_area_size(left)
            .x_label_area_size(style::X_LABEL_AREA)
            .build_cartesian_2d(x_axis.clone(), y_axis.clone())?;
        let map = panel::frame_of(&map_area, &chart, &x_axis, &y_axis);
        fill(&map_area, &map, |xv, yv| {
            let i = cell(&x_edges, xv);
            let j = cell(&y_edges, yv);
            colour_of(z[j * x.len() + i])
        })?;
        map.border(&map_area)?;
        map.x_labels(&map_area, face, Some(x_label))?;
        map.y_labels(&map_area, face, Side::Left, Some((y_label, 6)))?;
        let at = |k: usize| at_cell(x, y, k);
        chart.draw_series([
            Circle::new(at(lowest), 7, WHITE.filled()),
            Circle::new(at(lowest), 7, BLACK.stroke_width(2)),
        ])?;
        chart.draw_series([
            TriangleMarker::new(at(highest), 11, WHITE.filled()),
            TriangleMarker::new(at(highest), 7, BLACK.filled()),
        ])?;

        // The colour bar, its plot as high as the map's.
        let bar_x = Axis::linear(0.0, 1.0, 2, Steps::Decimal);
        let bar_chart = ChartBuilder::on(&bar_area)
            .margin_top(style::PANEL_GAP)
            .margin_left(12)
            .x_label_area_size(style::X_LABEL_AREA)
            .right_y_label_area_size(bar_labels)
            .build_cartesian_2d(bar_x.clone(), z_axis.clone())?;
        let bar = panel::frame_of(&bar_area, &bar_chart, &bar_x, &z_axis);
        fill(&bar_area, &bar, |_, v| colour_of(v))?;
        bar.border(&bar_area)?;
        for &v in z_axis.minor() {
            let y = bar.px_y(v);
            bar_area.draw(&PathElement::new(
                vec![(bar.right, y), (bar.right + 3, y)],
                style::FRAME.stroke_width(1),
            ))?;
        }
        bar.y_labels(&bar_area, face, Side::Right, Some((&bar_label, 0)))?;

        footnote(&foot, face, &note)
    })?;
    Ok(PlotReport {
        path: path.to_path_buf(),
        points: cells - skipped,
        skipped,
    })
}

/// The label's name without its unit or remarks, for messages and the footnote: `k [N/m]`
/// is `k`, `c fraction (of its range at each k)` is `c fraction`.
fn name_of(label: &str) -> &str {
    let end = [" [", " ("]
        .iter()
        .filter_map(|s| label.find(s))
        .min()
        .unwrap_or(label.len());
    let name = label[..end].trim();
    if name.is_empty() { "grid" } else { name }
}

/// The unit in a label's brackets: `rad` of `amplitude(theta) [rad]`; empty for none.
fn unit_of(label: &str) -> &str {
    match (label.rfind(" ["), label.ends_with(']')) {
        (Some(start), true) => &label[start + 2..label.len() - 1],
        _ => "",
    }
}

/// The description beside the colour bar: the metric's label, and the scale when it is
/// logarithmic (the ticks then stand at whole decades of the values themselves).
pub(crate) fn colour_bar_label(z_label: &str, log: bool) -> String {
    if log {
        format!("{z_label}, log10 scale")
    } else {
        z_label.to_string()
    }
}

/// The place of cell `k` (row by row): `(x[i], y[j])`.
fn at_cell(x: &[f64], y: &[f64], k: usize) -> (f64, f64) {
    (x[k % x.len()], y[k / x.len()])
}

/// What the footnote says: the minimum and the maximum, each a value in `unit` (the values
/// themselves, never their logarithm) at a place named by the axes, and how many cells are
/// grey.
fn footnote_parts(
    (x_name, y_name): (&str, &str),
    unit: &str,
    (min, min_at): (f64, (f64, f64)),
    (max, max_at): (f64, (f64, f64)),
    skipped: usize,
    log: bool,
) -> Vec<String> {
    let place = |(a, b): (f64, f64)| {
        format!(
            "{x_name} = {}, {y_name} = {}",
            significant(a, 4),
            significant(b, 4)
        )
    };
    let value = |v: f64| {
        if unit.is_empty() {
            significant(v, 4)
        } else {
            format!("{} {unit}", significant(v, 4))
        }
    };
    let mut parts = vec![
        format!("min {} at {}", value(min), place(min_at)),
        format!("max {} at {}", value(max), place(max_at)),
    ];
    if skipped > 0 {
        let what = if log {
            "positive finite value"
        } else {
            "finite value"
        };
        parts.push(format!(
            "{skipped} cell{} without a {what} (grey)",
            if skipped == 1 { "" } else { "s" }
        ));
    }
    parts
}

/// Checks that grid values are finite and strictly increasing.
fn increasing(path: &Path, label: &str, values: &[f64]) -> Result<(), PlotError> {
    let mut previous = f64::NAN;
    for (index, &value) in values.iter().enumerate() {
        let ordered = index == 0 || value > previous;
        if !(value.is_finite() && ordered) {
            return Err(PlotError::NotIncreasing {
                path: path.to_path_buf(),
                axis: name_of(label).to_string(),
                index,
                value,
                previous,
            });
        }
        previous = value;
    }
    Ok(())
}

/// Cell boundaries: halfway between neighbours, the outer cells as wide again beyond the
/// first and last value; a single value gets a cell of ±10 % (±1 at zero).
fn edges(values: &[f64]) -> Vec<f64> {
    if let [only] = values {
        let (lo, hi) = widen_if_flat(*only, *only);
        return vec![lo, hi];
    }
    let n = values.len();
    let mut edges = Vec::with_capacity(n + 1);
    // Halves, and the outer edges kept finite, for grids reaching ±1e308.
    edges.push((values[0] - (values[1] / 2.0 - values[0] / 2.0)).max(-f64::MAX));
    edges.extend(values.windows(2).map(|w| w[0] / 2.0 + w[1] / 2.0));
    edges.push((values[n - 1] + (values[n - 1] / 2.0 - values[n - 2] / 2.0)).min(f64::MAX));
    edges
}

/// The index of the cell holding `v`, clamped to the grid.
fn cell(edges: &[f64], v: f64) -> usize {
    edges
        .partition_point(|&e| e <= v)
        .saturating_sub(1)
        .min(edges.len() - 2)
}

/// The indices of the first smallest and the first largest value that can be drawn.
fn extremes(z: &[f64], drawable: impl Fn(f64) -> bool) -> (usize, usize) {
    let mut lowest: Option<usize> = None;
    let mut highest: Option<usize> = None;
    for (k, &v) in z.iter().enumerate() {
        if !drawable(v) {
            continue;
        }
        if lowest.is_none_or(|l| v < z[l]) {
            lowest = Some(k);
        }
        if highest.is_none_or(|h| v > z[h]) {
            highest = Some(k);
        }
    }
    (lowest.unwrap_or(0), highest.unwrap_or(0))
}

/// Colours every pixel inside a frame by the values at its centre.
fn fill<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    frame: &Frame<'_>,
    colour: impl Fn(f64, f64) -> RGBColor,
) -> Result<(), DrawFailure>
where
    DB::ErrorType: 'static,
{
    let (w, h) = (frame.right - frame.left, frame.bottom - frame.top);
    if w <= 0 || h <= 0 {
        return Ok(());
    }
    let xs: Vec<f64> = (0..w)
        .map(|px| frame.x.value_at((f64::from(px) + 0.5) / f64::from(w)))
        .collect();
    for py in 0..h {
        let yv = frame.y.value_at(1.0 - (f64::from(py) + 0.5) / f64::from(h));
        for (px, &xv) in (0..).zip(&xs) {
            area.draw_pixel((frame.left + px, frame.top + py), &colour(xv, yv))?;
        }
    }
    Ok(())
}

/// The rows under the map: the markers with the minimum and the maximum, and how many
/// cells are grey; one row when they fit across `width`, two otherwise.
fn footnote_rows(face: &Typeface, parts: &[String], width: u32) -> Vec<Vec<usize>> {
    let total: u32 = parts
        .iter()
        .enumerate()
        .map(|(k, p)| face.width(p, style::TICK) + if k < 2 { MARKER } else { 0 })
        .sum::<u32>()
        + GAP * (parts.len() as u32).saturating_sub(1);
    if total + 20 <= width || parts.len() < 3 {
        vec![(0..parts.len()).collect()]
    } else {
        vec![vec![0, 1], (2..parts.len()).collect()]
    }
}

/// Width of a marker before its text in the footnote.
const MARKER: u32 = 22;
/// Space between the footnote's parts.
const GAP: u32 = 36;

/// Draws the footnote's rows, each centred.
fn footnote<DB: DrawingBackend>(
    foot: &DrawingArea<DB, Shift>,
    face: &Typeface,
    parts: &[String],
) -> Result<(), DrawFailure>
where
    DB::ErrorType: 'static,
{
    let (w, _) = foot.dim_in_pixel();
    let setting = Setting::new(style::TICK, style::MUTED);
    for (r, row) in footnote_rows(face, parts, w).iter().enumerate() {
        let width = |k: usize| face.width(&parts[k], style::TICK) + if k < 2 { MARKER } else { 0 };
        let total: u32 = row.iter().map(|&k| width(k)).sum::<u32>() + GAP * (row.len() as u32 - 1);
        let mut cursor = (w.saturating_sub(total) / 2) as i32;
        let mid = (FOOT / 2) as i32 - 2 + r as i32 * FOOT_ROW as i32;
        for &k in row {
            match k {
                0 => {
                    foot.draw(&Circle::new((cursor + 7, mid), 6, WHITE.filled()))?;
                    foot.draw(&Circle::new((cursor + 7, mid), 6, BLACK.stroke_width(2)))?;
                    cursor += MARKER as i32;
                }
                1 => {
                    foot.draw(&TriangleMarker::new((cursor + 8, mid), 7, BLACK.filled()))?;
                    cursor += MARKER as i32;
                }
                _ => {}
            }
            face.draw(foot, &parts[k], (cursor, mid), setting)?;
            cursor += face.width(&parts[k], style::TICK) as i32 + GAP as i32;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_reach_halfway_to_their_neighbours() {
        assert_eq!(edges(&[1.0, 2.0, 4.0]), [0.5, 1.5, 3.0, 5.0]);
        assert_eq!(edges(&[0.0]), [-1.0, 1.0]);
        let e = edges(&[1.0, 2.0, 4.0]);
        assert_eq!(cell(&e, 0.5), 0);
        assert_eq!(cell(&e, 1.49), 0);
        assert_eq!(cell(&e, 1.5), 1);
        assert_eq!(cell(&e, 4.9), 2);
        assert_eq!(cell(&e, 9.0), 2);
        assert_eq!(cell(&e, -9.0), 0);
    }

    #[test]
    fn extremes_skip_non_finite_values() {
        let z = [f64::NAN, 3.0, -1.0, f64::NEG_INFINITY, 7.0, -1.0];
        assert_eq!(extremes(&z, f64::is_finite), (2, 4));
        // On a log scale only positive values count.
        assert_eq!(extremes(&z, |v| v.is_finite() && v > 0.0), (1, 4));
    }

    #[test]
    fn labels_lose_their_units_in_messages() {
        assert_eq!(name_of("k [N/m]"), "k");
        assert_eq!(name_of("c fraction (of its range at each k)"), "c fraction");
        assert_eq!(name_of("amplitude(theta) [rad]"), "amplitude(theta)");
        assert_eq!(name_of(""), "grid");
        assert_eq!(unit_of("amplitude(theta) [rad]"), "rad");
        assert_eq!(unit_of("k [kg/s^2]"), "kg/s^2");
        assert_eq!(unit_of("amplitude(theta)"), "");
    }

    #[test]
    fn a_log_colour_bar_says_so_and_the_footnote_gives_values() {
        assert_eq!(
            colour_bar_label("amplitude(theta) [rad]", true),
            "amplitude(theta) [rad], log10 scale"
        );
        assert_eq!(colour_bar_label("rms(x) [m]", false), "rms(x) [m]");
        let parts = footnote_parts(
            ("k", "c"),
            "rad",
            (0.002_882_878_5, (10.0, 0.0)),
            (50.51, (1234.615, 0.0)),
            0,
            true,
        );
        assert_eq!(
            parts,
            [
                "min 0.002883 rad at k = 10, c = 0",
                "max 50.51 rad at k = 1235, c = 0"
            ]
        );
        let parts = footnote_parts(
            ("k", "c"),
            "",
            (1.0, (1.0, 2.0)),
            (2.0, (3.0, 4.0)),
            2,
            true,
        );
        assert_eq!(parts[0], "min 1 at k = 1, c = 2");
        assert_eq!(parts[2], "2 cells without a positive finite value (grey)");
    }

    #[test]
    fn log_colour_bar_ticks_are_decades_of_the_values() {
        // The range of the disk model's sweep: 0.0029 to 50.5 rad.
        let axis = Axis::log10(0.002_882_9, 50.51, 10);
        let labels: Vec<String> = axis.ticks().iter().map(|&v| axis.label(v)).collect();
        assert_eq!(labels, ["0.01", "0.1", "1", "10"]);
    }
}
