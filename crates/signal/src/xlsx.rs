//! Reading a recording from a workbook sheet with calamine.
//!
//! The table is the sheet's used range: its first row is the header, the rows under it the
//! samples. Rows and columns in messages are the sheet's own (row 1, column A), wherever the
//! table starts. A number stored as text is read as the number; a date, a boolean or an error
//! value (`#DIV/0!`) is an error.

use std::path::Path;

use calamine::{Data, Reader, open_workbook_auto};

use crate::error::SignalError;
use crate::read::{Cell, ReadOptions, Recording, Table};

/// Reads the chosen sheet (default the first) of a workbook.
pub(crate) fn read_workbook(path: &Path, options: &ReadOptions) -> Result<Recording, SignalError> {
    let name = path.display().to_string();
    if let Err(source) = std::fs::metadata(path) {
        return Err(SignalError::Io { path: name, source });
    }
    let spreadsheet = |e: calamine::Error| SignalError::Spreadsheet {
        path: name.clone(),
        message: e.to_string(),
    };
    let mut book = open_workbook_auto(path).map_err(spreadsheet)?;
    let sheets = book.sheet_names();
    let sheet = match &options.sheet {
        Some(s) if sheets.iter().any(|n| n == s) => s.clone(),
        Some(s) => {
            return Err(SignalError::UnknownSheet {
                path: name,
                sheet: s.clone(),
                available: sheets,
            });
        }
        None => match sheets.first() {
            Some(s) => s.clone(),
            None => return Err(SignalError::Empty { path: name }),
        },
    };
    let range = book.worksheet_range(&sheet).map_err(spreadsheet)?;
    let Some((row0, col0)) = range.start() else {
        return Err(SignalError::Empty {
            path: format!("{name}, sheet `{sheet}`,"),
        });
    };
    let (row0, col0) = (row0 as usize, col0 as usize);
    let label = format!("{name} (sheet `{sheet}`)");
    let mut rows = range.rows();
    let Some(header_cells) = rows.next() else {
        return Err(SignalError::Empty { path: label });
    };
    // Columns left of the table get empty names, so that positions count from column A.
    let mut header = vec![String::new(); col0];
    header.extend(header_cells.iter().map(|c| match c {
        Data::String(s) => s.trim().to_string(),
        Data::Empty => String::new(),
        other => other.to_string().trim().to_string(),
    }));
    let mut table = Table::new(&label, header, row0 + 1, options)?;
    let rows: Vec<&[Data]> = rows.collect();
    let last = rows
        .iter()
        .rposition(|r| !r.iter().all(|c| matches!(c, Data::Empty)));
    let used = last.map_or(0, |l| l + 1);
    table.reserve(used);
    let width = table.width();
    for (i, cells) in rows.iter().take(used).enumerate() {
        let row = row0 + i + 2;
        if cells.iter().all(|c| matches!(c, Data::Empty)) {
            return Err(SignalError::EmptyRow { path: label, row });
        }
        table.push(row, width, |j| {
            match j.checked_sub(col0).and_then(|k| cells.get(k)) {
                None | Some(Data::Empty) => Cell::Empty,
                Some(Data::Float(v)) => Cell::Number(*v),
                Some(Data::Int(v)) => Cell::Number(*v as f64),
                Some(Data::String(s)) => Cell::Text(s),
                Some(Data::DateTime(d)) => Cell::Other(format!("{d} (a date or time)")),
                Some(other) => Cell::Other(other.to_string()),
            }
        })?;
    }
    table.finish()
}
