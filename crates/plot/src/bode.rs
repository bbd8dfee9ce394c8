//! Bode plots: magnitude in decibels over phase, on a shared logarithmic frequency axis.

use std::path::Path;

use crate::PlotReport;
use crate::axis::{Axis, Steps};
use crate::canvas;
use crate::error::PlotError;
use crate::options::PlotOptions;
use crate::panel::{self, Line, Shared, Stacked};
use crate::style;
use crate::trace::{finite_range, padded, union, widen_log_if_flat};

/// Draws a Bode plot with the default [`PlotOptions`]: `magnitude` (a ratio |H|, not dB) as
/// 20·log10|H| in dB above `phase_deg` in degrees, both over `freq_hz` on a logarithmic axis.
///
/// Frequencies that are not positive and finite, magnitudes that are not positive and finite
/// (a zero has no decibel value) and non-finite phases are left out as gaps and counted in
/// [`PlotReport::skipped`] (one per frequency with anything left out).
///
/// # Errors
///
/// [`PlotError::Empty`] when there are no frequencies or a panel has nothing to draw,
/// [`PlotError::LengthMismatch`] when `magnitude` or `phase_deg` is not as long as
/// `freq_hz`, and the errors of writing the file.
pub fn bode(
    path: &Path,
    title: &str,
    freq_hz: &[f64],
    magnitude: &[f64],
    phase_deg: &[f64],
) -> Result<PlotReport, PlotError> {
    bode_with(
        path,
        title,
        freq_hz,
        magnitude,
        phase_deg,
        &PlotOptions::default(),
    )
}

/// [`bode`] with chosen [`PlotOptions`].
///
/// # Errors
///
/// As [`bode`], and [`PlotError::Options`] for options out of range.
pub fn bode_with(
    path: &Path,
    title: &str,
    freq_hz: &[f64],
    magnitude: &[f64],
    phase_deg: &[f64],
    options: &PlotOptions,
) -> Result<PlotReport, PlotError> {
    options.validate().map_err(|source| PlotError::Options {
        path: path.to_path_buf(),
        source,
    })?;
    for (what, values) in [("magnitude", magnitude), ("phase_deg", phase_deg)] {
        if values.len() != freq_hz.len() {
            return Err(PlotError::LengthMismatch {
                path: path.to_path_buf(),
                what: what.to_string(),
                expected: freq_hz.len(),
                found: values.len(),
            });
        }
    }
    if freq_hz.is_empty() {
        return Err(empty(path, "no frequencies given"));
    }
    // Everything that cannot be drawn becomes NaN, which the panels draw as gaps.
    let f: Vec<f64> = freq_hz
        .iter()
        .map(|&f| {
            if f.is_finite() && f > 0.0 {
                f
            } else {
                f64::NAN
            }
        })
        .collect();
    let db: Vec<f64> = magnitude
        .iter()
        .map(|&m| {
            if m.is_finite() && m > 0.0 {
                20.0 * m.log10()
            } else {
                f64::NAN
            }
        })
        .collect();
    // The frequency and value ranges over points where both are drawable.
    let valid = |y: &[f64]| {
        let points = || {
            f.iter()
                .zip(y)
                .filter(|(a, b)| a.is_finite() && b.is_finite())
        };
        let f_range = finite_range(points().map(|(a, _)| *a));
        let y_range = finite_range(points().map(|(_, b)| *b));
        (f_range, y_range)
    };
    let (f_mag, db_range) = valid(&db);
    let (f_phase, phase_range) = valid(phase_deg);
    let Some(db_range) = db_range else {
        return Err(empty(
            path,
            "magnitude has no positive finite value at a positive frequency",
        ));
    };
    let Some(phase_range) = phase_range else {
        return Err(empty(
            path,
            "phase_deg has no finite value at a positive frequency",
        ));
    };
    let Some((f_lo, f_hi)) = union(f_mag, f_phase) else {
        return Err(empty(path, "no positive frequency"));
    };
    let (f_lo, f_hi) = widen_log_if_flat(f_lo, f_hi);
    let skipped = (0..f.len())
        .filter(|&i| !(f[i].is_finite() && db[i].is_finite() && phase_deg[i].is_finite()))
        .count();

    let (width, height) = (options.width, options.height);
    let x_axis = Axis::log10(f_lo, f_hi, (width as usize / 90).clamp(3, 12));
    let y_target = (height as usize / 90).clamp(3, 8);
    let (lo, hi) = padded(db_range.0, db_range.1, 0.05);
    let db_axis = Axis::linear(lo, hi, y_target, Steps::Decimal);
    let (lo, hi) = padded(phase_range.0, phase_range.1, 0.05);
    let phase_axis = Axis::linear(lo, hi, y_target, Steps::Degrees);

    canvas::render(path, width, height, |root, face| {
        let body = panel::draw_title(root, face, title)?;
        let panels = [
            Stacked {
                y: &db_axis,
                y_desc: "Magnitude [dB]",
                lines: vec![Line {
                    x: &f,
                    y: &db,
                    colour: style::colour(0),
                    name: "",
                }],
            },
            Stacked {
                y: &phase_axis,
                y_desc: "Phase [°]",
                lines: vec![Line {
                    x: &f,
                    y: phase_deg,
                    colour: style::colour(1),
                    name: "",
                }],
            },
        ];
        let shared = Shared {
            x: &x_axis,
            x_desc: "Frequency [Hz]",
            decimate_above: options.decimate_above,
            skipped_what: (
                "point",
                "points",
                " (not finite, or not positive on a log scale)",
            ),
        };
        panel::draw_stack(&body, face, &shared, &panels)?;
        Ok(())
    })?;
    Ok(PlotReport {
        path: path.to_path_buf(),
        points: f.len() - skipped,
        skipped,
    })
}

fn empty(path: &Path, what: &str) -> PlotError {
    PlotError::Empty {
        path: path.to_path_buf(),
        what: what.to_string(),
    }
}
