//! Why a recording could not be read or analysed, in words that name the file, the row, the
//! column and the fix.
//!
//! Rows are counted as a spreadsheet user counts them: the header is row 1, the first sample
//! row 2 (blank lines at the top of a CSV file count too, as they do when the file is opened in
//! a spreadsheet). Columns are given by their header name and their spreadsheet letter.

use std::fmt;

/// Errors of reading a recording and of its analysis.
#[derive(Debug, thiserror::Error)]
pub enum SignalError {
    /// The file could not be opened or read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// The spreadsheet reader failed (not a spreadsheet, a damaged file).
    #[error(
        "cannot read {path} as a spreadsheet: {message}\n  = help: save it as .xlsx or .csv (comma separated, header row first)"
    )]
    Spreadsheet {
        /// The file.
        path: String,
        /// What the reader said.
        message: String,
    },
    /// A sheet name that the workbook does not have.
    #[error(
        "{path} has no sheet named `{sheet}`\n  = help: the sheets are: {}",
        list(available)
    )]
    UnknownSheet {
        /// The file.
        path: String,
        /// The requested sheet.
        sheet: String,
        /// The sheets the workbook has.
        available: Vec<String>,
    },
    /// No header row: the file or sheet is empty.
    #[error(
        "{path} is empty\n  = help: the first row must name the columns (such as `time,x,y,z`), the samples follow one per row"
    )]
    Empty {
        /// The file.
        path: String,
    },
    /// A column name that the header does not have.
    #[error(
        "{path} has no column named `{column}`\n  = help: the columns are: {}",
        list(available)
    )]
    UnknownColumn {
        /// The file.
        path: String,
        /// The requested column.
        column: String,
        /// The header's names.
        available: Vec<String>,
    },
    /// A 0-based column index past the last column.
    #[error(
        "{path} has no column {index} (columns are counted from 0 and the file has {count})\n  = help: the columns are: {}",
        list(available)
    )]
    ColumnIndex {
        /// The file.
        path: String,
        /// The requested index.
        index: usize,
        /// How many columns the header has.
        count: usize,
        /// The header's names.
        available: Vec<String>,
    },
    /// A requested column name that the header holds more than once.
    #[error(
        "{path}: the header names `{column}` in columns {} and {}\n  = help: choose the column by its 0-based index ({} or {}), or rename one",
        letter(*first), letter(*second), first, second
    )]
    AmbiguousColumn {
        /// The file.
        path: String,
        /// The name.
        column: String,
        /// 0-based index of the first column with that name.
        first: usize,
        /// 0-based index of the second.
        second: usize,
    },
    /// The time column was also chosen as a data column, or no data column is left.
    #[error("{path}: {message}")]
    Columns {
        /// The file.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// A row with fewer or more cells than the header.
    #[error(
        "{path}: row {row} has {found} cells but the header (row {header_row}) has {expected}\n  = help: every row needs one value per column, separated by commas; a comma inside a number (`1,5`) must be a point (`1.5`)"
    )]
    CellCount {
        /// The file.
        path: String,
        /// The 1-based row.
        row: usize,
        /// The 1-based row of the header.
        header_row: usize,
        /// Cells found.
        found: usize,
        /// Cells in the header.
        expected: usize,
    },
    /// A blank line between samples.
    #[error(
        "{path}: row {row} is empty\n  = help: delete the row, or fill it in; an empty row is not skipped because it usually means lost samples"
    )]
    EmptyRow {
        /// The file.
        path: String,
        /// The 1-based row.
        row: usize,
    },
    /// A cell that holds text, a date, a boolean or an error value instead of a number.
    #[error(
        "{path}: row {row}, column `{column}` ({}): `{text}` is not a number\n  = help: {}",
        letter(*index), not_number_help(text)
    )]
    NotNumeric {
        /// The file.
        path: String,
        /// The 1-based row.
        row: usize,
        /// The column's header name.
        column: String,
        /// The column's 0-based index.
        index: usize,
        /// The cell's text.
        text: String,
    },
    /// An empty cell.
    #[error(
        "{path}: row {row}, column `{column}` ({}) is empty\n  = help: every sample needs a value in every chosen column; delete the row or fill in the value",
        letter(*index)
    )]
    EmptyCell {
        /// The file.
        path: String,
        /// The 1-based row.
        row: usize,
        /// The column's header name.
        column: String,
        /// The column's 0-based index.
        index: usize,
    },
    /// NaN or an infinity.
    #[error(
        "{path}: row {row}, column `{column}` ({}) is `{text}`, not a finite number\n  = help: a logger writes NaN for a lost sample; delete the row or fill in the value",
        letter(*index)
    )]
    NotFinite {
        /// The file.
        path: String,
        /// The 1-based row.
        row: usize,
        /// The column's header name.
        column: String,
        /// The column's 0-based index.
        index: usize,
        /// The cell's text.
        text: String,
    },
    /// A time earlier than the one before it.
    #[error(
        "{path}: row {row}, column `{column}`: time {time} s is before {previous} s of row {}\n  = help: the samples must be in time order; sort the rows by time, or check that the right column is the time column",
        row - 1
    )]
    TimeDecreases {
        /// The file.
        path: String,
        /// The 1-based row.
        row: usize,
        /// The time column's name.
        column: String,
        /// This row's time.
        time: f64,
        /// The previous row's time.
        previous: f64,
    },
    /// A time equal to the one before it.
    #[error(
        "{path}: row {row}, column `{column}`: time {time} s repeats row {}\n  = help: delete the duplicated sample; if the times are rounded, write them with more digits",
        row - 1
    )]
    DuplicateTime {
        /// The file.
        path: String,
        /// The 1-based row.
        row: usize,
        /// The time column's name.
        column: String,
        /// The repeated time.
        time: f64,
    },
    /// Fewer samples than an analysis needs.
    #[error(
        "{path} has {found} samples, too few: at least {needed} are needed{}",
        if *found == 0 { "\n  = help: the samples follow the header, one per row" } else { "" }
    )]
    TooFewSamples {
        /// The file.
        path: String,
        /// Samples found.
        found: usize,
        /// Samples needed.
        needed: usize,
    },
    /// An unknown unit or an unusable factor.
    #[error(
        "unknown unit `{0}`\n  = help: use g, m/s^2, ft/s^2, or a number (the factor that turns the recorded values into m/s²)"
    )]
    Unit(String),
    /// A scale factor that is not a positive finite number.
    #[error(
        "the scale factor {0} is not positive and finite\n  = help: a factor turns the recorded values into m/s² (9.80665 for values in g)"
    )]
    Factor(f64),
    /// Settings out of range.
    #[error("invalid settings: {0}")]
    Settings(String),
    /// No spectral peak in the searched band.
    #[error(
        "column `{column}`: no spectral peak between {low_hz} Hz and {high_hz} Hz\n  = help: widen the band; the spectrum runs from 0 to {nyquist_hz} Hz"
    )]
    NoPeak {
        /// The column.
        column: String,
        /// The band's low edge, Hz.
        low_hz: f64,
        /// The band's high edge, Hz.
        high_hz: f64,
        /// The Nyquist frequency of the spectrum, Hz.
        nyquist_hz: f64,
    },
    /// A column whose samples do not vary (or whose variation overflows): nothing oscillates.
    #[error(
        "column `{column}`: {why}\n  = help: is it the right column? a sensor that is unplugged or saturated records a constant"
    )]
    Flat {
        /// The column.
        column: String,
        /// What was found (`every sample is 1`).
        why: String,
    },
    /// The least-squares fit produced something unusable.
    #[error("column `{column}`: the sine fit failed: {why}")]
    Fit {
        /// The column.
        column: String,
        /// Why.
        why: String,
    },
}

/// A list of names for a help line, in backquotes.
fn list(names: &[String]) -> String {
    if names.is_empty() {
        return "(none)".to_string();
    }
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The help of a cell that is not a number, for the two common causes.
fn not_number_help(text: &str) -> String {
    if text.contains(',') && text.replace(',', ".").parse::<f64>().is_ok() {
        "write the decimal separator as a point (`1.5`, not `1,5`)".to_string()
    } else if text.contains(':') || (text.contains('-') && text.len() > 6) {
        "this looks like a date or a clock time; write the time as seconds (a number)".to_string()
    } else {
        "correct the cell, or choose other columns".to_string()
    }
}

/// The spreadsheet letter of a 0-based column index: 0 → A, 25 → Z, 26 → AA.
pub(crate) fn letter(index: usize) -> ColumnLetter {
    ColumnLetter(index)
}

/// Displays as a spreadsheet column letter.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ColumnLetter(usize);

impl fmt::Display for ColumnLetter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut n = self.0 + 1;
        let mut out = Vec::new();
        while n > 0 {
            let r = (n - 1) % 26;
            out.push(b'A' + r as u8);
            n = (n - 1) / 26;
        }
        out.reverse();
        f.write_str(std::str::from_utf8(&out).unwrap_or("?"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn column_letters_count_as_a_spreadsheet_does() {
        let l = |i| letter(i).to_string();
        assert_eq!(l(0), "A");
        assert_eq!(l(25), "Z");
        assert_eq!(l(26), "AA");
        assert_eq!(l(27), "AB");
        assert_eq!(l(701), "ZZ");
        assert_eq!(l(702), "AAA");
    }
}
