//! Time series: one panel per series, or several series overlaid on one axis per panel, all
//! stacked on a shared x axis.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use crate::PlotReport;
use crate::axis::{Axis, Steps};
use crate::canvas;
use crate::error::PlotError;
use crate::options::{MAX_SIDE, PlotOptions};
use crate::panel::{self, Line, Shared, Stacked};
use crate::style;
use crate::trace::{finite_range, padded, union, widen_if_flat};

/// One sampled quantity: its name, unit and samples `(x[i], y[i])`.
///
/// Samples with a NaN or infinite coordinate are not drawn: the line has a gap there, and
/// the panel says how many were left out.
#[derive(Clone, Copy, Debug)]
pub struct Series<'a> {
    /// What is plotted, as the y label shows it (`theta`), or as the legend names it when
    /// the series shares its axis with others in a [`Group`].
    pub name: &'a str,
    /// Its unit, shown in brackets after the name (`rad`); empty for none.
    pub unit: &'a str,
    /// The abscissae, usually time, in increasing order.
    pub x: &'a [f64],
    /// The values, one per abscissa.
    pub y: &'a [f64],
    /// Which of the eight line colours it is drawn in (taken modulo eight); `None` for the
    /// next in turn, counting every series of the chart in order.
    pub colour: Option<usize>,
}

impl<'a> Series<'a> {
    /// A series named `name` in `unit` (empty for none), in the next colour in turn.
    pub fn new(name: &'a str, unit: &'a str, x: &'a [f64], y: &'a [f64]) -> Series<'a> {
        Series {
            name,
            unit,
            x,
            y,
            colour: None,
        }
    }

    /// The same series in colour `index` of the palette, so that one quantity keeps its
    /// colour across panels (the same force in two charts, say).
    #[must_use]
    pub fn with_colour(self, index: usize) -> Series<'a> {
        Series {
            colour: Some(index),
            ..self
        }
    }

    /// The y label: `theta [rad]`, or the name alone when there is no unit.
    pub fn label(&self) -> String {
        with_unit(self.name, self.unit)
    }

    /// The smallest and largest finite x and y over points whose coordinates are both finite.
    fn ranges(&self) -> Option<((f64, f64), (f64, f64))> {
        let finite = || {
            self.x
                .iter()
                .zip(self.y)
                .filter(|(a, b)| a.is_finite() && b.is_finite())
        };
        let x = finite_range(finite().map(|(a, _)| *a))?;
        let y = finite_range(finite().map(|(_, b)| *b))?;
        Some((x, y))
    }
}

/// Series drawn together on one pair of axes, so that they can be compared at one scale;
/// two or more are named in a legend above the plot, never over the data.
#[derive(Clone, Debug)]
pub struct Group<'a> {
    /// The y description, with the unit the series share: `x [m]`, `theta [rad]`.
    pub label: String,
    /// The series, each in its own colour.
    pub series: Vec<Series<'a>>,
}

impl<'a> Group<'a> {
    /// A group labelled after its series: [`group_label`] of their names and their unit
    /// (the unit left out when they do not all share it).
    pub fn new(series: Vec<Series<'a>>) -> Group<'a> {
        let names: Vec<&str> = series.iter().map(|s| s.name).collect();
        let unit = match series.split_first() {
            Some((first, rest)) if rest.iter().all(|s| s.unit == first.unit) => first.unit,
            _ => "",
        };
        Group {
            label: group_label(&names, unit),
            series,
        }
    }

    /// A group with its own y description (`theta [rad]` over series named `passive` and
    /// `optimal`).
    pub fn labelled(label: impl Into<String>, series: Vec<Series<'a>>) -> Group<'a> {
        Group {
            label: label.into(),
            series,
        }
    }
}

/// The y description of series sharing an axis: up to three names listed (`x1, x2 [m]`),
/// more as the first and the last (`x[1] … x[8] [m]`), and the unit in brackets unless it is
/// empty.
pub fn group_label(names: &[&str], unit: &str) -> String {
    let names = match names {
        [] => String::new(),
        [first, .., last] if names.len() > 3 => format!("{first} … {last}"),
        _ => names.join(", "),
    };
    with_unit(&names, unit)
}

/// `name [unit]`, or the name alone for an empty unit.
fn with_unit(name: &str, unit: &str) -> String {
    if unit.is_empty() {
        name.to_string()
    } else if name.is_empty() {
        format!("[{unit}]")
    } else {
        format!("{name} [{unit}]")
    }
}

/// Draws `series` as one PNG with one panel per series, stacked on a shared x axis labelled
/// `x_label`, with the default [`PlotOptions`].
///
/// ```no_run
/// use std::path::Path;
/// use sulky_plot::{time_series, Series};
///
/// let t: Vec<f64> = (0..1000).map(|i| i as f64 * 1e-3).collect();
/// let theta: Vec<f64> = t.iter().map(|t| (20.0 * t).sin()).collect();
/// let x1: Vec<f64> = t.iter().map(|t| 0.01 * (20.0 * t).cos()).collect();
/// time_series(
///     Path::new("overview.png"),
///     "Smart Sulky, step response",
///     "t [s]",
///     &[Series::new("theta", "rad", &t, &theta), Series::new("x1", "m", &t, &x1)],
/// )?;
/// # Ok::<(), sulky_plot::PlotError>(())
/// ```
///
/// # Errors
///
/// [`PlotError::Empty`] when `series` is empty or a series has no finite point,
/// [`PlotError::LengthMismatch`] when a series' `x` and `y` differ in length,
/// [`PlotError::TooManyPanels`] when the panels would make the image taller than
/// [`MAX_SIDE`](crate::MAX_SIDE), and the errors of writing the file.
pub fn time_series(
    path: &Path,
    title: &str,
    x_label: &str,
    series: &[Series<'_>],
) -> Result<PlotReport, PlotError> {
    time_series_with(path, title, x_label, series, &PlotOptions::default())
}

/// [`time_series`] with chosen [`PlotOptions`]. The image is made taller than
/// `options.height` where that is needed to give each panel `options.min_panel_height`.
///
/// # Errors
///
/// As [`time_series`], and [`PlotError::Options`] for options out of range.
pub fn time_series_with(
    path: &Path,
    title: &str,
    x_label: &str,
    series: &[Series<'_>],
    options: &PlotOptions,
) -> Result<PlotReport, PlotError> {
    let groups: Vec<Group<'_>> = series
        .iter()
        .map(|s| Group::labelled(s.label(), vec![*s]))
        .collect();
    time_series_groups_with(path, title, x_label, &groups, options)
}

/// Draws `groups` as one PNG with one panel per group, stacked on a shared x axis labelled
/// `x_label`, with the default [`PlotOptions`]: the series of a group overlaid on one y axis
/// (one scale, one unit) and named in a legend above the plot.
///
/// ```no_run
/// use std::path::Path;
/// use sulky_plot::{time_series_groups, Group, Series};
///
/// let t: Vec<f64> = (0..1000).map(|i| i as f64 * 1e-3).collect();
/// let x1: Vec<f64> = t.iter().map(|t| 0.01 * (20.0 * t).sin()).collect();
/// let x2: Vec<f64> = t.iter().map(|t| 0.02 * (20.0 * t).cos()).collect();
/// let theta: Vec<f64> = t.iter().map(|t| (20.0 * t).sin()).collect();
/// time_series_groups(
///     Path::new("response.png"),
///     "Two masses and a disk",
///     "t [s]",
///     &[
///         Group::new(vec![Series::new("x1", "m", &t, &x1), Series::new("x2", "m", &t, &x2)]),
///         Group::new(vec![Series::new("theta", "rad", &t, &theta)]),
///     ],
/// )?;
/// # Ok::<(), sulky_plot::PlotError>(())
/// ```
///
/// # Errors
///
/// [`PlotError::Empty`] when `groups` is empty, a group has no series, a series has no
/// points or a group has no finite point, and otherwise as [`time_series`].
pub fn time_series_groups(
    path: &Path,
    title: &str,
    x_label: &str,
    groups: &[Group<'_>],
) -> Result<PlotReport, PlotError> {
    time_series_groups_with(path, title, x_label, groups, &PlotOptions::default())
}

/// [`time_series_groups`] with chosen [`PlotOptions`]. The image is made taller than
/// `options.height` where that is needed to give each panel `options.min_panel_height`.
///
/// # Errors
///
/// As [`time_series_groups`], and [`PlotError::Options`] for options out of range.
pub fn time_series_groups_with(
    path: &Path,
    title: &str,
    x_label: &str,
    groups: &[Group<'_>],
    options: &PlotOptions,
) -> Result<PlotReport, PlotError> {
    options.validate().map_err(|source| PlotError::Options {
        path: path.to_path_buf(),
        source,
    })?;
    if groups.is_empty() {
        return Err(empty(path, "no series given".to_string()));
    }
    let mut x_range = None;
    let mut y_ranges = Vec::with_capacity(groups.len());
    for g in groups {
        if g.series.is_empty() {
            return Err(empty(path, format!("no series in panel `{}`", g.label)));
        }
        let mut y_range = None;
        for s in &g.series {
            if s.x.len() != s.y.len() {
                return Err(PlotError::LengthMismatch {
                    path: path.to_path_buf(),
                    what: format!("y of series `{}`", s.name),
                    expected: s.x.len(),
                    found: s.y.len(),
                });
            }
            if s.x.is_empty() {
                return Err(empty(path, format!("series `{}` has no points", s.name)));
            }
            if let Some((x, y)) = s.ranges() {
                x_range = union(x_range, Some(x));
                y_range = union(y_range, Some(y));
            }
        }
        let Some(y) = y_range else {
            let what = match g.series.as_slice() {
                [s] => format!("series `{}`", s.name),
                _ => format!("panel `{}`", g.label),
            };
            let points: usize = g.series.iter().map(|s| s.x.len()).sum();
            return Err(empty(
                path,
                format!("{what} has no finite points ({points} NaN or infinite)"),
            ));
        };
        y_ranges.push(padded(y.0, y.1, 0.05));
    }
    let Some((x_lo, x_hi)) = x_range else {
        return Err(empty(path, "no finite points".to_string()));
    };
    let (x_lo, x_hi) = widen_if_flat(x_lo, x_hi);

    let title_strip = if title.is_empty() {
        0
    } else {
        style::TITLE_STRIP
    };
    let n = groups.len();
    let fixed = title_strip + style::X_LABEL_AREA;
    let max_panels = ((MAX_SIDE - fixed) / options.min_panel_height) as usize;
    if n > max_panels {
        return Err(PlotError::TooManyPanels {
            path: path.to_path_buf(),
            count: n,
            max: max_panels,
            min_panel_height: options.min_panel_height,
        });
    }
    let height = options
        .height
        .max(fixed + n as u32 * options.min_panel_height);
    let width = options.width;
    let panel_height = (height - fixed) / n as u32;
    let y_target = (panel_height as usize / 36).clamp(3, 8);
    let x_target = (width as usize / 110).clamp(3, 10);
    let x_axis = Axis::linear(x_lo, x_hi, x_target, Steps::Decimal);
    let y_axes: Vec<Axis> = y_ranges
        .iter()
        .map(|&(lo, hi)| Axis::linear(lo, hi, y_target, Steps::Decimal))
        .collect();
    let mut next = 0;
    let stacked: Vec<Stacked<'_>> = groups
        .iter()
        .zip(&y_axes)
        .map(|(g, y)| Stacked {
            y,
            y_desc: &g.label,
            lines: g
                .series
                .iter()
                .map(|s| {
                    let colour = s.colour.unwrap_or(next);
                    next += 1;
                    Line {
                        x: s.x,
                        y: s.y,
                        colour: style::colour(colour),
                        name: if g.series.len() > 1 { s.name } else { "" },
                    }
                })
                .collect(),
        })
        .collect();

    let drawn = canvas::render(path, width, height, |root, face| {
        let body = panel::draw_title(root, face, title)?;
        let shared = Shared {
            x: &x_axis,
            x_desc: x_label,
            decimate_above: options.decimate_above,
            skipped_what: ("non-finite point", "non-finite points", ""),
        };
        panel::draw_stack(&body, face, &shared, &stacked)
    })?;
    Ok(PlotReport {
        path: path.to_path_buf(),
        points: drawn.finite,
        skipped: drawn.skipped,
    })
}

/// Writes one PNG per series into `dir`, named after the series (`theta.png`), each with
/// the title `"{title}: {name}"` (the name alone when `title` is empty), with the default
/// [`PlotOptions`]. The file name is [`file_stem`] of the series name. Returns one report
/// per file, in the order of `series`.
///
/// # Errors
///
/// [`PlotError::FileNameClash`] when two names give the same file name (checked before
/// anything is written), and the errors of [`time_series`] for each file.
pub fn time_series_each(
    dir: &Path,
    title: &str,
    x_label: &str,
    series: &[Series<'_>],
) -> Result<Vec<PlotReport>, PlotError> {
    time_series_each_with(dir, title, x_label, series, &PlotOptions::default())
}

/// [`time_series_each`] with chosen [`PlotOptions`].
///
/// # Errors
///
/// As [`time_series_each`], and [`PlotError::Options`] for options out of range.
pub fn time_series_each_with(
    dir: &Path,
    title: &str,
    x_label: &str,
    series: &[Series<'_>],
    options: &PlotOptions,
) -> Result<Vec<PlotReport>, PlotError> {
    let mut seen: HashMap<PathBuf, &str> = HashMap::new();
    let mut paths = Vec::with_capacity(series.len());
    for s in series {
        let path = dir.join(format!("{}.png", file_stem(s.name)));
        if let Some(first) = seen.insert(path.clone(), s.name) {
            return Err(PlotError::FileNameClash {
                path,
                first: first.to_string(),
                second: s.name.to_string(),
            });
        }
        paths.push(path);
    }
    series
        .iter()
        .zip(paths)
        .map(|(s, path)| {
            let title = if title.is_empty() {
                s.name.to_string()
            } else {
                format!("{title}: {}", s.name)
            };
            time_series_with(&path, &title, x_label, std::slice::from_ref(s), options)
        })
        .collect()
}

/// A file name for a series: letters (any script), digits, `-`, `_` and `.` kept, anything
/// else `_`, a leading `.` made `_`, and `series` for an empty name.
pub fn file_stem(name: &str) -> String {
    let stem: String = name
        .chars()
        .map(|c| {
            if c.is_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect();
    if stem.is_empty() {
        "series".to_string()
    } else if let Some(rest) = stem.strip_prefix('.') {
        format!("_{rest}")
    } else {
        stem
    }
}

fn empty(path: &Path, what: String) -> PlotError {
    PlotError::Empty {
        path: path.to_path_buf(),
        what,
    }
}

#[cfg(test)]
mod tests {
    use super::{Group, Series, file_stem, group_label};

    #[test]
    fn groups_are_labelled_by_their_names_and_shared_unit() {
        assert_eq!(group_label(&["theta"], "rad"), "theta [rad]");
        assert_eq!(group_label(&["x1", "x2"], "m"), "x1, x2 [m]");
        assert_eq!(group_label(&["a", "b", "c"], ""), "a, b, c");
        assert_eq!(
            group_label(&["x[1]", "x[2]", "x[3]", "x[8]"], "m"),
            "x[1] … x[8] [m]"
        );
        assert_eq!(group_label(&[], "m"), "[m]");
        let t = [0.0, 1.0];
        let g = Group::new(vec![
            Series::new("x1", "m", &t, &t),
            Series::new("x2", "m", &t, &t),
        ]);
        assert_eq!(g.label, "x1, x2 [m]");
        // Mixed units: no unit is claimed.
        let g = Group::new(vec![
            Series::new("x1", "m", &t, &t),
            Series::new("theta", "rad", &t, &t),
        ]);
        assert_eq!(g.label, "x1, theta");
        assert_eq!(Series::new("q", "", &t, &t).with_colour(3).colour, Some(3));
    }

    #[test]
    fn file_stems_are_safe() {
        assert_eq!(file_stem("theta"), "theta");
        assert_eq!(file_stem("x[3]"), "x_3_");
        assert_eq!(file_stem("../etc"), "_._etc");
        assert_eq!(file_stem(""), "series");
        assert_eq!(file_stem("θ"), "θ");
        assert_eq!(file_stem("a b"), "a_b");
    }
}
