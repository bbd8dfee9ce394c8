//! Reading a recording: a CSV file with a header row, or a spreadsheet sheet.
//!
//! Every row is kept or the read fails: a cell that is empty, not a number, NaN or infinite, a
//! time that repeats or goes back, stops the read with an error that names the file, the row
//! (1-based, the header is row 1 when it is the first line) and the column. Gaps in time (an
//! interval over three times the median) are kept and reported as [`Warning`]s.

use std::fmt;
use std::path::Path;
use std::str::FromStr;

use crate::error::SignalError;
use crate::sampling::median;

/// The fewest samples a recording may have.
pub const MIN_SAMPLES: usize = 16;

/// An interval longer than this many median intervals is reported as a gap.
pub const GAP_FACTOR: f64 = 3.0;

/// Names that are taken for the time column when none is chosen (compared ignoring case).
const TIME_NAMES: [&str; 3] = ["t", "time", "time_s"];

/// A column, chosen by its header name or by its 0-based position.
///
/// In a spreadsheet the position counts from column A (A = 0), whatever cell the table
/// starts in.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ColumnRef {
    /// The header's name, matched exactly (after trimming spaces).
    Name(String),
    /// The 0-based position.
    Index(usize),
}

impl FromStr for ColumnRef {
    type Err = std::convert::Infallible;

    /// Digits alone are a position, anything else a name.
    fn from_str(s: &str) -> Result<ColumnRef, Self::Err> {
        let s = s.trim();
        Ok(match s.parse::<usize>() {
            Ok(i) if s.bytes().all(|b| b.is_ascii_digit()) => ColumnRef::Index(i),
            _ => ColumnRef::Name(s.to_string()),
        })
    }
}

impl From<&str> for ColumnRef {
    fn from(s: &str) -> ColumnRef {
        ColumnRef::Name(s.to_string())
    }
}

impl From<usize> for ColumnRef {
    fn from(i: usize) -> ColumnRef {
        ColumnRef::Index(i)
    }
}

impl fmt::Display for ColumnRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ColumnRef::Name(n) => f.write_str(n),
            ColumnRef::Index(i) => write!(f, "{i}"),
        }
    }
}

/// Which columns and which sheet to read.
///
/// The default takes the column named `t`, `time` or `time_s` (any case) as the time in
/// seconds, else the first column, and every other column with a header name as data, from
/// the first sheet. Only the chosen columns are parsed, so a column of notes does no harm
/// when the data columns are named.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ReadOptions {
    /// The time column (seconds); `None` for the default.
    pub time: Option<ColumnRef>,
    /// The data columns; empty for all named columns but the time.
    pub columns: Vec<ColumnRef>,
    /// The sheet of a workbook; `None` for the first. Ignored for CSV.
    pub sheet: Option<String>,
    /// The fewest samples accepted; `None` for [`MIN_SAMPLES`], what a spectrum needs (a
    /// model's tabulated input needs fewer).
    pub min_samples: Option<usize>,
}

/// One recorded quantity.
#[derive(Clone, Debug, PartialEq)]
pub struct Channel {
    /// The header's name.
    pub name: String,
    /// One value per sample, in the recorded unit.
    pub values: Vec<f64>,
}

/// Something worth knowing about a recording that does not stop its analysis.
#[derive(Clone, Debug, PartialEq)]
pub enum Warning {
    /// An interval over [`GAP_FACTOR`] times the median: samples may have been lost.
    Gap {
        /// The 1-based row of the sample after the gap.
        row: usize,
        /// The time before the gap, s.
        from_s: f64,
        /// The time after the gap, s.
        to_s: f64,
        /// The median interval, s.
        median_interval_s: f64,
    },
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Warning::Gap {
                row,
                from_s,
                to_s,
                median_interval_s,
            } => write!(
                f,
                "gap of {:.6} s before row {row} (from {from_s} s to {to_s} s), {:.1} times the median interval; samples may be missing",
                to_s - from_s,
                (to_s - from_s) / median_interval_s
            ),
        }
    }
}

/// Samples of one or more quantities at increasing times.
#[derive(Clone, Debug, PartialEq)]
pub struct Recording {
    /// The file name (or another label), for messages.
    pub source: String,
    /// The time column's name.
    pub time_name: String,
    /// The times, s, strictly increasing.
    pub time_s: Vec<f64>,
    /// The data columns, in the order chosen.
    pub channels: Vec<Channel>,
    /// The 1-based row of the first sample in the file (2 when the header is row 1).
    pub first_row: usize,
    /// Gaps and the like, in row order.
    pub warnings: Vec<Warning>,
}

impl Recording {
    /// A recording from samples in memory, checked as a file would be (finite values, times
    /// strictly increasing, at least [`MIN_SAMPLES`]); rows in messages count from 2.
    pub fn new(
        source: &str,
        time_name: &str,
        time_s: Vec<f64>,
        channels: Vec<Channel>,
    ) -> Result<Recording, SignalError> {
        let path = source.to_string();
        if channels.is_empty() {
            return Err(SignalError::Columns {
                path,
                message: "no data column".into(),
            });
        }
        for (index, ch) in channels.iter().enumerate() {
            if ch.values.len() != time_s.len() {
                return Err(SignalError::Columns {
                    path,
                    message: format!(
                        "column `{}` has {} values but there are {} times",
                        ch.name,
                        ch.values.len(),
                        time_s.len()
                    ),
                });
            }
            if let Some(i) = ch.values.iter().position(|v| !v.is_finite()) {
                return Err(SignalError::NotFinite {
                    path,
                    row: i + 2,
                    column: ch.name.clone(),
                    index: index + 1,
                    text: ch.values[i].to_string(),
                });
            }
        }
        if let Some(i) = time_s.iter().position(|v| !v.is_finite()) {
            return Err(SignalError::NotFinite {
                path,
                row: i + 2,
                column: time_name.to_string(),
                index: 0,
                text: time_s[i].to_string(),
            });
        }
        let warnings = check_times(&path, time_name, &time_s, 2, MIN_SAMPLES)?;
        Ok(Recording {
            source: path,
            time_name: time_name.to_string(),
            time_s,
            channels,
            first_row: 2,
            warnings,
        })
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Whether there are no samples (never true for a checked recording).
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// The column of that name.
    pub fn channel(&self, name: &str) -> Option<&Channel> {
        self.channels.iter().find(|c| c.name == name)
    }

    /// The 1-based file row of sample `i`.
    pub fn row_of(&self, i: usize) -> usize {
        self.first_row + i
    }
}

/// Reads a recording: a workbook (`.xlsx`, `.xlsm`, `.xls`, `.xlsb`, `.ods`) by its
/// extension, anything else as CSV.
pub fn read(path: impl AsRef<Path>, options: &ReadOptions) -> Result<Recording, SignalError> {
    let path = path.as_ref();
    // A device (/dev/zero), a pipe or a folder would be read without end or fail obscurely.
    let meta = std::fs::metadata(path).map_err(|source| SignalError::Io {
        path: path.display().to_string(),
        source,
    })?;
    if !meta.is_file() {
        return Err(SignalError::Io {
            path: path.display().to_string(),
            source: std::io::Error::other(if meta.is_dir() {
                "it is a folder, not a file"
            } else {
                "it is not a regular file (a device, pipe or socket)"
            }),
        });
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    if matches!(ext.as_str(), "xlsx" | "xlsm" | "xls" | "xlsb" | "ods") {
        return crate::xlsx::read_workbook(path, options);
    }
    let bytes = std::fs::read(path).map_err(|source| SignalError::Io {
        path: path.display().to_string(),
        source,
    })?;
    let text = String::from_utf8_lossy(&bytes);
    read_csv_str(&text, &path.display().to_string(), options)
}

/// Reads CSV text: a header row, then one sample per row, cells separated by commas (spaces
/// around cells are ignored, a pair of double quotes around a cell is removed; a comma inside
/// quotes is not supported). Blank lines before the header and after the last sample are
/// skipped; a blank line between samples is an error. `source` names the text in messages.
pub fn read_csv_str(
    text: &str,
    source: &str,
    options: &ReadOptions,
) -> Result<Recording, SignalError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let lines: Vec<&str> = text.lines().collect();
    let Some(header_at) = lines.iter().position(|l| !l.trim().is_empty()) else {
        return Err(SignalError::Empty {
            path: source.to_string(),
        });
    };
    let last = lines
        .iter()
        .rposition(|l| !l.trim().is_empty())
        .unwrap_or(header_at);
    let header: Vec<String> = split(lines[header_at]).map(str::to_string).collect();
    let mut table = Table::new(source, header, header_at + 1, options)?;
    table.reserve(last - header_at);
    let mut cells: Vec<&str> = Vec::with_capacity(table.header.len());
    for (i, line) in lines.iter().enumerate().take(last + 1).skip(header_at + 1) {
        let row = i + 1;
        if line.trim().is_empty() {
            return Err(SignalError::EmptyRow {
                path: source.to_string(),
                row,
            });
        }
        cells.clear();
        cells.extend(split(line));
        table.push(row, cells.len(), |j| Cell::Text(cells[j]))?;
    }
    table.finish()
}

/// The cells of a CSV line, trimmed and unquoted.
fn split(line: &str) -> impl Iterator<Item = &str> {
    line.split(',').map(|c| {
        let c = c.trim();
        c.strip_prefix('"')
            .and_then(|c| c.strip_suffix('"'))
            .map_or(c, str::trim)
    })
}

/// One cell as the readers see it.
pub(crate) enum Cell<'a> {
    /// Text, to be parsed.
    Text(&'a str),
    /// A stored number.
    Number(f64),
    /// A value that is not a number (a date, a boolean, an error), as displayed.
    Other(String),
    /// Nothing.
    Empty,
}

/// The chosen columns of a table being read, row by row.
pub(crate) struct Table {
    path: String,
    header: Vec<String>,
    header_row: usize,
    time: usize,
    data: Vec<usize>,
    t: Vec<f64>,
    values: Vec<Vec<f64>>,
    min_samples: usize,
}

impl Table {
    /// Chooses the columns from the header (1-based `header_row`).
    pub(crate) fn new(
        path: &str,
        header: Vec<String>,
        header_row: usize,
        options: &ReadOptions,
    ) -> Result<Table, SignalError> {
        let (time, data) = select(path, &header, options)?;
        let n = data.len();
        Ok(Table {
            path: path.to_string(),
            header,
            header_row,
            time,
            data,
            t: Vec::new(),
            values: vec![Vec::new(); n],
            min_samples: options.min_samples.unwrap_or(MIN_SAMPLES),
        })
    }

    /// Room for `rows` more samples.
    pub(crate) fn reserve(&mut self, rows: usize) {
        self.t.reserve(rows);
        for v in &mut self.values {
            v.reserve(rows);
        }
    }

    /// The number of header cells.
    pub(crate) fn width(&self) -> usize {
        self.header.len()
    }

    /// Adds the sample of 1-based `row`, which has `count` cells, `cell(j)` giving cell `j`.
    pub(crate) fn push<'a>(
        &mut self,
        row: usize,
        count: usize,
        cell: impl Fn(usize) -> Cell<'a>,
    ) -> Result<(), SignalError> {
        if count != self.header.len() {
            return Err(SignalError::CellCount {
                path: self.path.clone(),
                row,
                header_row: self.header_row,
                found: count,
                expected: self.header.len(),
            });
        }
        let t = self.number(row, self.time, cell(self.time))?;
        self.t.push(t);
        for k in 0..self.data.len() {
            let j = self.data[k];
            let v = self.number(row, j, cell(j))?;
            self.values[k].push(v);
        }
        Ok(())
    }

    /// The value of a cell, or the error that names it.
    fn number(&self, row: usize, index: usize, cell: Cell<'_>) -> Result<f64, SignalError> {
        let column = || self.header[index].clone();
        let path = || self.path.clone();
        let text = match cell {
            Cell::Number(v) if v.is_finite() => return Ok(v),
            Cell::Number(v) => {
                return Err(SignalError::NotFinite {
                    path: path(),
                    row,
                    column: column(),
                    index,
                    text: v.to_string(),
                });
            }
            Cell::Empty => {
                return Err(SignalError::EmptyCell {
                    path: path(),
                    row,
                    column: column(),
                    index,
                });
            }
            Cell::Other(text) => {
                return Err(SignalError::NotNumeric {
                    path: path(),
                    row,
                    column: column(),
                    index,
                    text,
                });
            }
            Cell::Text(text) => text.trim(),
        };
        if text.is_empty() {
            return Err(SignalError::EmptyCell {
                path: path(),
                row,
                column: column(),
                index,
            });
        }
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(_) => Err(SignalError::NotFinite {
                path: path(),
                row,
                column: column(),
                index,
                text: text.to_string(),
            }),
            Err(_) => Err(SignalError::NotNumeric {
                path: path(),
                row,
                column: column(),
                index,
                text: text.to_string(),
            }),
        }
    }

    /// Checks the times and makes the recording.
    pub(crate) fn finish(self) -> Result<Recording, SignalError> {
        let first_row = self.header_row + 1;
        let time_name = self.header[self.time].clone();
        let warnings = check_times(&self.path, &time_name, &self.t, first_row, self.min_samples)?;
        let channels = self
            .data
            .iter()
            .zip(self.values)
            .map(|(&j, values)| Channel {
                name: self.header[j].clone(),
                values,
            })
            .collect();
        Ok(Recording {
            source: self.path,
            time_name,
            time_s: self.t,
            channels,
            first_row,
            warnings,
        })
    }
}

/// The time column and the data columns chosen from a header.
fn select(
    path: &str,
    header: &[String],
    options: &ReadOptions,
) -> Result<(usize, Vec<usize>), SignalError> {
    let available = || {
        header
            .iter()
            .filter(|h| !h.is_empty())
            .cloned()
            .collect::<Vec<_>>()
    };
    let find = |c: &ColumnRef| -> Result<usize, SignalError> {
        match c {
            ColumnRef::Index(i) if *i < header.len() => Ok(*i),
            ColumnRef::Index(i) => Err(SignalError::ColumnIndex {
                path: path.to_string(),
                index: *i,
                count: header.len(),
                available: available(),
            }),
            ColumnRef::Name(name) => {
                let name = name.trim();
                let mut hits = header
                    .iter()
                    .enumerate()
                    .filter(|(_, h)| *h == name)
                    .map(|(i, _)| i);
                match (hits.next(), hits.next()) {
                    (Some(i), None) => Ok(i),
                    (Some(first), Some(second)) => Err(SignalError::AmbiguousColumn {
                        path: path.to_string(),
                        column: name.to_string(),
                        first,
                        second,
                    }),
                    _ => Err(SignalError::UnknownColumn {
                        path: path.to_string(),
                        column: name.to_string(),
                        available: available(),
                    }),
                }
            }
        }
    };
    let time = match &options.time {
        Some(c) => find(c)?,
        None => header
            .iter()
            .position(|h| TIME_NAMES.iter().any(|n| h.eq_ignore_ascii_case(n)))
            .or_else(|| header.iter().position(|h| !h.is_empty()))
            .unwrap_or(0),
    };
    let data: Vec<usize> = if options.columns.is_empty() {
        (0..header.len())
            .filter(|&j| j != time && !header[j].is_empty())
            .collect()
    } else {
        options.columns.iter().map(find).collect::<Result<_, _>>()?
    };
    if let Some(&j) = data.iter().find(|&&j| j == time) {
        return Err(SignalError::Columns {
            path: path.to_string(),
            message: format!(
                "`{}` is chosen both as the time and as a data column\n  = help: choose another time column, or leave it out of the data columns",
                header[j]
            ),
        });
    }
    if data.is_empty() {
        let separator = header.iter().any(|h| h.contains(';') || h.contains('\t'));
        return Err(SignalError::Columns {
            path: path.to_string(),
            message: format!(
                "the header has no data column besides the time `{}`\n  = help: {}",
                header[time],
                if separator {
                    "the cells seem to be separated by semicolons or tabs; save the file with commas"
                } else {
                    "the file needs a time column and at least one data column"
                }
            ),
        });
    }
    Ok((time, data))
}

/// Checks that the times increase and that there are enough; returns the gaps.
fn check_times(
    path: &str,
    column: &str,
    t: &[f64],
    first_row: usize,
    min_samples: usize,
) -> Result<Vec<Warning>, SignalError> {
    if t.len() < min_samples {
        return Err(SignalError::TooFewSamples {
            path: path.to_string(),
            found: t.len(),
            needed: min_samples,
        });
    }
    for i in 1..t.len() {
        let row = first_row + i;
        if t[i] < t[i - 1] {
            return Err(SignalError::TimeDecreases {
                path: path.to_string(),
                row,
                column: column.to_string(),
                time: t[i],
                previous: t[i - 1],
            });
        }
        if t[i].to_bits() == t[i - 1].to_bits() || t[i] - t[i - 1] <= 0.0 {
            return Err(SignalError::DuplicateTime {
                path: path.to_string(),
                row,
                column: column.to_string(),
                time: t[i],
            });
        }
    }
    let intervals: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let med = median(&intervals);
    Ok(intervals
        .iter()
        .enumerate()
        .filter(|(_, dt)| **dt > GAP_FACTOR * med)
        .map(|(i, _)| Warning::Gap {
            row: first_row + i + 1,
            from_s: t[i],
            to_s: t[i + 1],
            median_interval_s: med,
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_column_ref_of_digits_is_a_position() {
        assert_eq!("3".parse::<ColumnRef>().unwrap(), ColumnRef::Index(3));
        assert_eq!(
            " z ".parse::<ColumnRef>().unwrap(),
            ColumnRef::Name("z".into())
        );
        assert_eq!(
            "+3".parse::<ColumnRef>().unwrap(),
            ColumnRef::Name("+3".into())
        );
    }

    #[test]
    fn quoted_and_spaced_cells_are_trimmed() {
        let cells: Vec<&str> = split(r#" "time (s)" , x ,"y""#).collect();
        assert_eq!(cells, ["time (s)", "x", "y"]);
    }
}
