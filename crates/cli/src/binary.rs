//! Binary outputs: a table of named columns as NumPy's `.npy` and `.npz`, MATLAB's `.mat` or
//! Apache Parquet's `.parquet`, chosen by the output file's extension (`-o run.npz`).
//!
//! | extension | what a reader gets |
//! |---|---|
//! | `.npy` | one structured array, a record per row, a field per column: `np.load(f)["x'"]`, `pd.DataFrame(np.load(f))` |
//! | `.npz` | one 1-D array per column, named as the column: `np.load(f)["t"]` |
//! | `.mat` | (level 5) one column vector per column, its name made a MATLAB identifier (below), and `columns`, a char matrix of the names as written, row by row |
//! | `.parquet` | one required column per column, named as the column: `pd.read_parquet(f)`, `pyarrow.parquet.read_table(f)`, DuckDB, polars (the writer is [`crate::parquet`]) |
//!
//! Numbers are little-endian float64, exactly the doubles computed (no text round trip). A text
//! column (a sweep's `error`) is a fixed-width unicode string (`<U…`) in NumPy's formats and a
//! char matrix in MATLAB's, and a UTF-8 string column in Parquet. A MATLAB name keeps letters, digits and `_`, writes a run of `'` as
//! `_d`, `_dd`, … (`x''` is `x_dd`), other characters as `_`, starts with a letter (`c_` is put before one that
//! does not) and is cut to 63 characters; a name taken twice gets `_2`, `_3`, … The formats'
//! own limits are errors, never a silently broken file: `.npz` without ZIP64 and `.mat` level 5
//! hold at most 4 GiB and 2 GiB per column.
//!
//! References: NumPy's format specification (`numpy.lib.format`, versions 1.0–3.0); PKWARE's
//! APPNOTE.TXT (zip, "stored"), CRC-32 of ISO 3309 (polynomial 0xEDB88320); MathWorks'
//! "MAT-File Format", level 5.

use std::path::Path;

/// A binary format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Binary {
    Npy,
    Npz,
    Mat,
    Parquet,
}

impl Binary {
    /// The format that `path`'s extension names, if it names one.
    pub(crate) fn of(path: &Path) -> Option<Binary> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "npy" => Some(Binary::Npy),
            "npz" => Some(Binary::Npz),
            "mat" => Some(Binary::Mat),
            "parquet" => Some(Binary::Parquet),
            _ => None,
        }
    }
}

/// Writes the CSV `csv` to `path` atomically: as it is, or in the binary format that the
/// extension names (converted from sulky's own CSV: the same doubles, read back exactly).
pub(crate) fn write_csv_or_binary(path: &Path, csv: &str) -> Result<(), crate::Failure> {
    match Binary::of(path) {
        None => crate::output::write_atomic(path, csv.as_bytes()),
        Some(format) => {
            let bytes = Table::from_csv(csv)
                .and_then(|t| t.encode(format))
                .map_err(|e| {
                    crate::Failure::error(format!("error: cannot write {}: {e}", path.display()))
                })?;
            crate::output::write_atomic(path, &bytes)
        }
    }
}

/// One column's values.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Values {
    Numbers(Vec<f64>),
    Text(Vec<String>),
}

impl Values {
    pub(crate) fn len(&self) -> usize {
        match self {
            Values::Numbers(v) => v.len(),
            Values::Text(v) => v.len(),
        }
    }
}

/// Named columns of equal length.
#[derive(Clone, Debug, PartialEq, Default)]
pub(crate) struct Table {
    pub(crate) names: Vec<String>,
    pub(crate) columns: Vec<Values>,
}

impl Table {
    fn rows(&self) -> usize {
        self.columns.first().map_or(0, Values::len)
    }

    /// Reads the CSV that sulky writes (a header, then rows; a field quoted where it holds a
    /// comma or a quote). A column is numbers when every non-empty cell is one (an empty cell
    /// is NaN: a failed case's metric), else text; a column with no value at all is text.
    pub(crate) fn from_csv(text: &str) -> Result<Table, String> {
        let mut lines = text.lines();
        let header = lines.next().ok_or("the output is empty")?;
        let names = fields(header)?;
        // Numbers until a cell says otherwise; then the column's cells so far as text (their
        // shortest form is the text they were written in) and text from there on.
        let mut columns: Vec<Values> = vec![Values::Numbers(Vec::new()); names.len()];
        let mut any = vec![false; names.len()];
        for (r, line) in lines.enumerate() {
            let row = fields(line).map_err(|e| format!("row {}: {e}", r + 2))?;
            if row.len() != names.len() {
                return Err(format!(
                    "row {} has {} fields for {} columns",
                    r + 2,
                    row.len(),
                    names.len()
                ));
            }
            for ((column, seen), cell) in columns.iter_mut().zip(&mut any).zip(row) {
                *seen |= !cell.is_empty();
                if let Values::Numbers(v) = column {
                    if cell.is_empty() {
                        v.push(f64::NAN);
                        continue;
                    }
                    if let Ok(x) = cell.parse() {
                        v.push(x);
                        continue;
                    }
                    *column = Values::Text(v.iter().map(|&x| cell_text(x)).collect());
                }
                if let Values::Text(v) = column {
                    v.push(cell);
                }
            }
        }
        // A column with no value at all (a sweep's `error` when nothing failed) is text.
        for (column, seen) in columns.iter_mut().zip(any) {
            if let (Values::Numbers(v), false) = (&*column, seen) {
                *column = Values::Text(vec![String::new(); v.len()]);
            }
        }
        Ok(Table { names, columns })
    }

    /// The file's bytes in `format`.
    pub(crate) fn encode(&self, format: Binary) -> Result<Vec<u8>, String> {
        match format {
            Binary::Npy => Ok(self.npy()),
            Binary::Npz => self.npz(),
            Binary::Mat => self.mat(),
            Binary::Parquet => self.parquet(),
        }
    }

    /// A structured array: one record per row.
    fn npy(&self) -> Vec<u8> {
        let widths: Vec<usize> = self.columns.iter().map(text_width).collect();
        let mut out = npy_records_header(&self.names, &self.columns, &widths, self.rows());
        self.npy_records(&widths, 0..self.rows(), &mut out);
        out
    }

    /// Appends rows `rows` as `.npy` records, text fields `widths` characters wide.
    fn npy_records(&self, widths: &[usize], rows: std::ops::Range<usize>, out: &mut Vec<u8>) {
        let record: usize = self
            .columns
            .iter()
            .zip(widths)
            .map(|(v, &w)| match v {
                Values::Numbers(_) => 8,
                Values::Text(_) => 4 * w,
            })
            .sum();
        out.reserve(record * rows.len());
        for r in rows {
            for (values, &w) in self.columns.iter().zip(widths) {
                match values {
                    Values::Numbers(v) => out.extend_from_slice(&v[r].to_le_bytes()),
                    Values::Text(v) => push_utf32(out, &v[r], w),
                }
            }
        }
    }

    /// A zip (stored, not compressed) of one `.npy` per column.
    fn npz(&self) -> Result<Vec<u8>, String> {
        let mut zip = Zip::default();
        let mut out = Vec::new();
        for (name, values) in self.names.iter().zip(&self.columns) {
            zip.add(&format!("{name}.npy"), &npy_column(values), &mut out)?;
        }
        zip.finish(&mut out)?;
        Ok(out)
    }

    /// MAT level 5: a column vector per column and `columns`, the names as written.
    fn mat(&self) -> Result<Vec<u8>, String> {
        let mut out = mat_header();
        let mut taken = Vec::new();
        for (name, values) in self.names.iter().zip(&self.columns) {
            mat_column(&mut out, name, values, &mut taken)?;
        }
        mat_chars(&mut out, "columns", &self.names)?;
        Ok(out)
    }
}

/// The header of a structured `.npy` array of `rows` records: a field per column, text
/// fields `widths` characters wide.
fn npy_records_header(
    names: &[String],
    columns: &[Values],
    widths: &[usize],
    rows: usize,
) -> Vec<u8> {
    let descr: Vec<String> = names
        .iter()
        .zip(columns)
        .zip(widths)
        .map(|((name, values), &w)| match values {
            Values::Numbers(_) => format!("({}, '<f8')", py_str(name)),
            Values::Text(_) => format!("({}, '<U{w}')", py_str(name)),
        })
        .collect();
    npy_preamble(&format!(
        "{{'descr': [{}], 'fortran_order': False, 'shape': ({rows},), }}",
        descr.join(", ")
    ))
}

/// One column as a 1-D `.npy` array (an `.npz` entry).
fn npy_column(values: &Values) -> Vec<u8> {
    match values {
        Values::Numbers(v) => {
            let header = format!(
                "{{'descr': '<f8', 'fortran_order': False, 'shape': ({},), }}",
                v.len()
            );
            let mut a = npy_preamble(&header);
            a.reserve(8 * v.len());
            for x in v {
                a.extend_from_slice(&x.to_le_bytes());
            }
            a
        }
        Values::Text(v) => {
            let w = text_width(values);
            let header = format!(
                "{{'descr': '<U{w}', 'fortran_order': False, 'shape': ({},), }}",
                v.len()
            );
            let mut a = npy_preamble(&header);
            for s in v {
                push_utf32(&mut a, s, w);
            }
            a
        }
    }
}

/// The 128-byte header of a MAT level 5 file.
fn mat_header() -> Vec<u8> {
    let mut out = format!(
        "MATLAB 5.0 MAT-file, written by sulky {}",
        env!("CARGO_PKG_VERSION")
    )
    .into_bytes();
    out.resize(116, b' ');
    out.extend_from_slice(&[0; 8]); // no subsystem data
    out.extend_from_slice(&0x0100u16.to_le_bytes());
    out.extend_from_slice(b"IM"); // little-endian
    out
}

/// Appends the column `name` as a MAT variable, its name made an identifier not in `taken`
/// (and added to it).
fn mat_column(
    out: &mut Vec<u8>,
    name: &str,
    values: &Values,
    taken: &mut Vec<String>,
) -> Result<(), String> {
    let var = matlab_name(name, taken);
    taken.push(var.clone());
    match values {
        Values::Numbers(v) => mat_doubles(out, &var, v),
        Values::Text(v) => mat_chars(out, &var, v),
    }
}

/// A number as its CSV cell: empty for NaN (a failed case), else its shortest form.
fn cell_text(x: f64) -> String {
    if x.is_nan() {
        String::new()
    } else {
        sulky_expr::shortest(x)
    }
}

/// The columns of a sweep's table, as its CSV header names them: `index`, the swept
/// parameters, the metrics and `error`.
pub(crate) fn sweep_names(swept: &[String], metrics: &[String]) -> Vec<String> {
    std::iter::once("index".to_string())
        .chain(swept.iter().cloned())
        .chain(metrics.iter().cloned())
        .chain(std::iter::once("error".to_string()))
        .collect()
}

/// An empty table of a sweep's columns (`names`, as [`sweep_names`] gives them): numbers,
/// then the text column `error`.
pub(crate) fn sweep_table(names: Vec<String>) -> Table {
    let columns = (0..names.len())
        .map(|c| {
            if c + 1 == names.len() {
                Values::Text(Vec::new())
            } else {
                Values::Numbers(Vec::new())
            }
        })
        .collect();
    Table { names, columns }
}

impl Table {
    /// The sweep's rows as named columns for a binary format, as the CSV has them: `index`, the
    /// swept values, the metrics (NaN where a case failed) and `error` (empty, or why it failed,
    /// on one line). The whole table: [`write_sweep`] writes the same bytes without it.
    #[cfg(test)]
    pub(crate) fn of_sweep(
        grid: &sulky_study::Grid,
        metrics: &[String],
        results: &sulky_study::Results,
    ) -> Table {
        let mut table = Table::default();
        table.fill_sweep_rows(grid, metrics, results, 0..results.len());
        table
    }

    /// The shard `rows` of a sweep's results, as [`Table::of_sweep`] gives them all, in place
    /// of the table's rows (its columns' memory is reused: a row group at a time, a fresh
    /// allocation each time would fault its pages in again). Filled a column at a time, each
    /// a tight loop over the rows: row by row, through the results' iterator, this cost more
    /// than the Parquet encoding.
    fn fill_sweep_rows(
        &mut self,
        grid: &sulky_study::Grid,
        metrics: &[String],
        results: &sulky_study::Results,
        rows: std::ops::Range<usize>,
    ) {
        let (swept, width) = (grid.names.len(), results.width);
        if self.columns.len() != 1 + swept + metrics.len() + 1 {
            *self = sweep_table(sweep_names(&grid.names, metrics));
        }
        // The failures among `rows`, in order (`errors` is sorted by row).
        let failures = {
            let from = results.errors.partition_point(|(r, _)| *r < rows.start);
            let to = results.errors.partition_point(|(r, _)| *r < rows.end);
            &results.errors[from..to]
        };
        let cases = rows.clone().map(|r| results.index(r));
        for (c, column) in self.columns.iter_mut().enumerate() {
            match column {
                Values::Numbers(v) => {
                    v.clear();
                    if c == 0 {
                        v.extend(cases.clone().map(|k| k as f64));
                    } else if c <= swept {
                        let j = c - 1;
                        v.extend(cases.clone().map(|k| grid.values[k * swept + j]));
                    } else {
                        let m = c - 1 - swept;
                        v.extend(rows.clone().map(|r| results.values[r * width + m]));
                        for &(r, _) in failures {
                            v[r - rows.start] = f64::NAN;
                        }
                    }
                }
                Values::Text(v) => {
                    // Empty but for the failures: the previous block's are emptied in place.
                    v.truncate(rows.len());
                    v.iter_mut().for_each(String::clear);
                    v.resize_with(rows.len(), String::new);
                    for (r, e) in failures {
                        v[r - rows.start] = one_line(e);
                    }
                }
            }
        }
    }
}

/// Writes a sweep's results to `file` in `format`, never the whole table at once: Parquet
/// and `.npy` a block of [`crate::parquet::ROWS_PER_GROUP`] rows at a time, `.npz` and
/// `.mat` (which store column after column) a column at a time.
pub(crate) fn write_sweep(
    file: &mut crate::output::Atomic,
    format: Binary,
    grid: &sulky_study::Grid,
    metrics: &[String],
    results: &sulky_study::Results,
) -> Result<(), crate::Failure> {
    let failed = |e: String| crate::Failure::error(format!("error: cannot write the sweep: {e}"));
    let names = sweep_names(&grid.names, metrics);
    let columns = 0..names.len();
    let mut bytes = Vec::new();
    match format {
        Binary::Npz => {
            let mut zip = Zip::default();
            for (c, name) in columns.zip(&names) {
                let column = npy_column(&sweep_column(grid, metrics, results, c));
                zip.add(&format!("{name}.npy"), &column, &mut bytes)
                    .map_err(failed)?;
                file.write_all(&bytes)?;
                bytes.clear();
            }
            zip.finish(&mut bytes).map_err(failed)?;
        }
        Binary::Mat => {
            bytes = mat_header();
            let mut taken = Vec::new();
            for (c, name) in columns.zip(&names) {
                let values = sweep_column(grid, metrics, results, c);
                mat_column(&mut bytes, name, &values, &mut taken).map_err(failed)?;
                file.write_all(&bytes)?;
                bytes.clear();
            }
            mat_chars(&mut bytes, "columns", &names).map_err(failed)?;
        }
        Binary::Npy | Binary::Parquet => {
            // Rows in blocks; a block's columns reuse one table's memory.
            let mut parquet = None;
            let mut widths = Vec::new();
            if format == Binary::Parquet {
                let (writer, first) = crate::parquet::Writer::start_sweep(&names);
                parquet = Some(writer);
                bytes = first;
            } else {
                let error = results
                    .errors
                    .iter()
                    .map(|(_, e)| one_line(e).chars().count())
                    .max()
                    .unwrap_or(0)
                    .max(1);
                let kinds = sweep_table(names.clone()).columns;
                widths = kinds
                    .iter()
                    .map(|v| {
                        if matches!(v, Values::Text(_)) {
                            error
                        } else {
                            0
                        }
                    })
                    .collect();
                bytes = npy_records_header(&names, &kinds, &widths, results.len());
            }
            let mut first = 0;
            let mut block = Table::default();
            loop {
                let n = (results.len() - first).min(crate::parquet::ROWS_PER_GROUP);
                block.fill_sweep_rows(grid, metrics, results, first..first + n);
                match parquet.as_mut() {
                    Some(writer) => writer.group(&block, 0..n, &mut bytes).map_err(failed)?,
                    None => block.npy_records(&widths, 0..n, &mut bytes),
                }
                file.write_all(&bytes)?;
                bytes.clear();
                first += n;
                if first == results.len() {
                    break;
                }
            }
            if let Some(writer) = parquet {
                bytes = writer.finish().map_err(failed)?;
            }
        }
    }
    file.write_all(&bytes)
}

/// Column `c` of a sweep's table (in [`sweep_names`]'s order), built from the results.
fn sweep_column(
    grid: &sulky_study::Grid,
    metrics: &[String],
    results: &sulky_study::Results,
    c: usize,
) -> Values {
    let swept = grid.names.len();
    if c == 1 + swept + metrics.len() {
        return Values::Text(
            results
                .iter()
                .map(|(_, row)| row.err().map_or_else(String::new, one_line))
                .collect(),
        );
    }
    Values::Numbers(
        results
            .iter()
            .map(|(k, row)| match c {
                0 => k as f64,
                c if c <= swept => grid.case(k)[c - 1],
                c => row.map_or(f64::NAN, |v| v[c - 1 - swept]),
            })
            .collect(),
    )
}

/// A failed case's reason on one line, as the CSV has it.
fn one_line(e: &str) -> String {
    e.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The fields of one CSV line (sulky's quoting: `"…"` with `""` for a quote).
fn fields(line: &str) -> Result<Vec<String>, String> {
    let mut out = Vec::new();
    let mut chars = line.chars().peekable();
    loop {
        let mut field = String::new();
        if chars.peek() == Some(&'"') {
            chars.next();
            loop {
                match chars.next() {
                    Some('"') if chars.peek() == Some(&'"') => {
                        chars.next();
                        field.push('"');
                    }
                    Some('"') => break,
                    Some(c) => field.push(c),
                    None => return Err("a quoted field is not closed".into()),
                }
            }
            match chars.next() {
                None => {
                    out.push(field);
                    return Ok(out);
                }
                Some(',') => {}
                Some(c) => return Err(format!("`{c}` after a closing quote")),
            }
        } else {
            loop {
                match chars.next() {
                    None => {
                        out.push(field);
                        return Ok(out);
                    }
                    Some(',') => break,
                    Some(c) => field.push(c),
                }
            }
        }
        out.push(field);
    }
}

/// The characters of the longest string of a text column (at least 1: NumPy has no `<U0`).
fn text_width(values: &Values) -> usize {
    match values {
        Values::Numbers(_) => 0,
        Values::Text(v) => v
            .iter()
            .map(|s| s.chars().count())
            .max()
            .unwrap_or(0)
            .max(1),
    }
}

/// `s` as UTF-32LE in `w` characters, padded with NULs (NumPy's `<U`).
fn push_utf32(out: &mut Vec<u8>, s: &str, w: usize) {
    let mut n = 0;
    for c in s.chars() {
        out.extend_from_slice(&(c as u32).to_le_bytes());
        n += 1;
    }
    out.resize(out.len() + 4 * (w - n), 0);
}

/// `s` as a Python string literal (the header is read by `ast.literal_eval`).
fn py_str(s: &str) -> String {
    let mut out = String::from("'");
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\\\"),
            '\'' => out.push_str("\\'"),
            '\n' => out.push_str("\\n"),
            c => out.push(c),
        }
    }
    out.push('\'');
    out
}

/// The magic, version and header length before the data, the header padded with spaces to a
/// multiple of 64 bytes and ended by a newline: version 1.0, 2.0 for a header above 65,535
/// bytes, 3.0 when it is not ASCII (a column named `θ`).
fn npy_preamble(header: &str) -> Vec<u8> {
    let version: u8 = if !header.is_ascii() {
        3
    } else if header.len() + 11 > 65_535 {
        2
    } else {
        1
    };
    let prefix = if version == 1 { 10 } else { 12 };
    let unpadded = prefix + header.len() + 1;
    let total = unpadded.div_ceil(64) * 64;
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"\x93NUMPY");
    out.push(version);
    out.push(0);
    let len = total - prefix;
    if version == 1 {
        out.extend_from_slice(&(len as u16).to_le_bytes());
    } else {
        out.extend_from_slice(&(len as u32).to_le_bytes());
    }
    out.extend_from_slice(header.as_bytes());
    out.resize(total - 1, b' ');
    out.push(b'\n');
    out
}

/// A zip archive of stored (uncompressed) entries, written in order: each entry's bytes are
/// appended to the caller's buffer by [`Zip::add`] (and may be written out at once), the
/// central directory kept until [`Zip::finish`].
#[derive(Default)]
struct Zip {
    /// The bytes handed out so far: the next entry's offset.
    written: u64,
    central: Vec<u8>,
    entries: u16,
}

impl Zip {
    fn add(&mut self, name: &str, data: &[u8], out: &mut Vec<u8>) -> Result<(), String> {
        let too_big = |what: &str| {
            format!(
                "{what} is beyond what an .npz without ZIP64 holds (4 GiB, 65,535 columns): write .npy or .parquet instead"
            )
        };
        // 0xFFFFFFFF and 0xFFFF themselves mean "see the ZIP64 record" to a reader.
        let size = u32::try_from(data.len())
            .ok()
            .filter(|&s| s < u32::MAX)
            .ok_or_else(|| too_big("a column"))?;
        let offset = u32::try_from(self.written)
            .ok()
            .filter(|&o| o < u32::MAX)
            .ok_or_else(|| too_big("the file"))?;
        self.entries = self
            .entries
            .checked_add(1)
            .filter(|&e| e < u16::MAX)
            .ok_or_else(|| too_big("the number of columns"))?;
        let crc = crc32(data);
        let name = name.as_bytes();
        // Version 2.0, bit 11: the name is UTF-8; method 0 (stored); time and date 0
        // (1980-01-01).
        let common = |v: &mut Vec<u8>| {
            v.extend_from_slice(&20u16.to_le_bytes());
            v.extend_from_slice(&0x0800u16.to_le_bytes());
            v.extend_from_slice(&0u16.to_le_bytes());
            v.extend_from_slice(&0u16.to_le_bytes());
            v.extend_from_slice(&0x0021u16.to_le_bytes());
            v.extend_from_slice(&crc.to_le_bytes());
            v.extend_from_slice(&size.to_le_bytes());
            v.extend_from_slice(&size.to_le_bytes());
            v.extend_from_slice(&(name.len() as u16).to_le_bytes());
            v.extend_from_slice(&0u16.to_le_bytes());
        };
        let start = out.len();
        out.extend_from_slice(&0x0403_4b50u32.to_le_bytes());
        common(out);
        out.extend_from_slice(name);
        out.extend_from_slice(data);
        self.written += (out.len() - start) as u64;
        self.central
            .extend_from_slice(&0x0201_4b50u32.to_le_bytes());
        self.central.extend_from_slice(&20u16.to_le_bytes());
        common(&mut self.central);
        self.central.extend_from_slice(&[0; 6]); // comment length, disk, internal attributes
        self.central.extend_from_slice(&0u32.to_le_bytes()); // external attributes
        self.central.extend_from_slice(&offset.to_le_bytes());
        self.central.extend_from_slice(name);
        Ok(())
    }

    /// Appends the central directory and its end record.
    fn finish(self, out: &mut Vec<u8>) -> Result<(), String> {
        let too_big = || {
            "the file is beyond what an .npz without ZIP64 holds (4 GiB): write .npy or .parquet instead"
                .to_string()
        };
        let start = u32::try_from(self.written)
            .ok()
            .filter(|&o| o < u32::MAX)
            .ok_or_else(too_big)?;
        let size = u32::try_from(self.central.len())
            .ok()
            .filter(|&s| s < u32::MAX)
            .ok_or_else(too_big)?;
        out.extend_from_slice(&self.central);
        out.extend_from_slice(&0x0605_4b50u32.to_le_bytes());
        out.extend_from_slice(&[0; 4]); // this disk, the directory's disk
        out.extend_from_slice(&self.entries.to_le_bytes());
        out.extend_from_slice(&self.entries.to_le_bytes());
        out.extend_from_slice(&size.to_le_bytes());
        out.extend_from_slice(&start.to_le_bytes());
        out.extend_from_slice(&0u16.to_le_bytes());
        Ok(())
    }
}

/// CRC-32 (ISO 3309, reflected polynomial 0xEDB88320), as zip uses it: eight bytes a step
/// by eight tables ("slicing by 8"), table k giving the CRC of a byte followed by k zero
/// bytes, then the rest a byte at a time.
fn crc32(data: &[u8]) -> u32 {
    static TABLES: std::sync::OnceLock<[[u32; 256]; 8]> = std::sync::OnceLock::new();
    let t = TABLES.get_or_init(|| {
        let mut t = [[0u32; 256]; 8];
        t[0] = std::array::from_fn(|n| {
            (0..8).fold(n as u32, |c, _| {
                if c & 1 == 1 {
                    0xEDB8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                }
            })
        });
        for k in 1..8 {
            for n in 0..256 {
                let prev = t[k - 1][n];
                t[k][n] = (prev >> 8) ^ t[0][(prev & 0xFF) as usize];
            }
        }
        t
    });
    let mut c = !0u32;
    let mut blocks = data.chunks_exact(8);
    for b in &mut blocks {
        let lo = c ^ u32::from_le_bytes([b[0], b[1], b[2], b[3]]);
        c = t[7][(lo & 0xFF) as usize]
            ^ t[6][((lo >> 8) & 0xFF) as usize]
            ^ t[5][((lo >> 16) & 0xFF) as usize]
            ^ t[4][(lo >> 24) as usize]
            ^ t[3][b[4] as usize]
            ^ t[2][b[5] as usize]
            ^ t[1][b[6] as usize]
            ^ t[0][b[7] as usize];
    }
    for &b in blocks.remainder() {
        c = t[0][((c ^ u32::from(b)) & 0xFF) as usize] ^ (c >> 8);
    }
    !c
}

/// `name` as a MATLAB identifier not in `taken` (see the module documentation).
fn matlab_name(name: &str, taken: &[String]) -> String {
    let mut s = String::new();
    let mut after_prime = false;
    for c in name.chars() {
        let prime = c == '\'';
        match c {
            '\'' if after_prime => s.push('d'),
            '\'' => s.push_str("_d"),
            c if c.is_ascii_alphanumeric() || c == '_' => s.push(c),
            _ => s.push('_'),
        }
        after_prime = prime;
    }
    if !s.starts_with(|c: char| c.is_ascii_alphabetic()) {
        s.insert_str(0, "c_");
    }
    s.truncate(63);
    let base = s.clone();
    let mut k = 2;
    while taken.contains(&s) || s == "columns" {
        let suffix = format!("_{k}");
        s = format!("{}{suffix}", &base[..base.len().min(63 - suffix.len())]);
        k += 1;
    }
    s
}

// MAT level 5 data types and array classes.
const MI_INT8: u32 = 1;
const MI_UINT16: u32 = 4;
const MI_INT32: u32 = 5;
const MI_UINT32: u32 = 6;
const MI_DOUBLE: u32 = 9;
const MI_MATRIX: u32 = 14;
const MX_CHAR_CLASS: u32 = 4;
const MX_DOUBLE_CLASS: u32 = 6;

/// A data element: its tag (type, size) and bytes, padded to 8.
fn mat_element(out: &mut Vec<u8>, ty: u32, bytes: &[u8]) {
    out.extend_from_slice(&ty.to_le_bytes());
    out.extend_from_slice(&(bytes.len() as u32).to_le_bytes());
    out.extend_from_slice(bytes);
    out.resize(out.len().div_ceil(8) * 8, 0);
}

/// A miMATRIX of `class`, `rows`×`cols`, named `name`, with its data element `data`.
fn mat_matrix(
    out: &mut Vec<u8>,
    name: &str,
    class: u32,
    (rows, cols): (usize, usize),
    data: (u32, &[u8]),
) -> Result<(), String> {
    let too_big = || {
        format!(
            "the column `{name}` is beyond what a level-5 .mat holds (2 GiB): write .npy or .npz instead"
        )
    };
    let rows = i32::try_from(rows).map_err(|_| too_big())?;
    let cols = i32::try_from(cols).map_err(|_| too_big())?;
    let mut body = Vec::new();
    let mut flags = [0u8; 8];
    flags[..4].copy_from_slice(&class.to_le_bytes());
    mat_element(&mut body, MI_UINT32, &flags);
    let mut dims = Vec::with_capacity(8);
    dims.extend_from_slice(&rows.to_le_bytes());
    dims.extend_from_slice(&cols.to_le_bytes());
    mat_element(&mut body, MI_INT32, &dims);
    mat_element(&mut body, MI_INT8, name.as_bytes());
    mat_element(&mut body, data.0, data.1);
    let size = u32::try_from(body.len())
        .ok()
        .filter(|&s| s < i32::MAX as u32)
        .ok_or_else(too_big)?;
    out.extend_from_slice(&MI_MATRIX.to_le_bytes());
    out.extend_from_slice(&size.to_le_bytes());
    out.extend_from_slice(&body);
    Ok(())
}

fn mat_doubles(out: &mut Vec<u8>, name: &str, v: &[f64]) -> Result<(), String> {
    let mut bytes = Vec::with_capacity(8 * v.len());
    for x in v {
        bytes.extend_from_slice(&x.to_le_bytes());
    }
    mat_matrix(
        out,
        name,
        MX_DOUBLE_CLASS,
        (v.len(), 1),
        (MI_DOUBLE, &bytes),
    )
}

/// A char matrix, one string per row padded with spaces, stored column by column in UTF-16.
fn mat_chars(out: &mut Vec<u8>, name: &str, rows: &[String]) -> Result<(), String> {
    let units: Vec<Vec<u16>> = rows.iter().map(|s| s.encode_utf16().collect()).collect();
    let width = units.iter().map(Vec::len).max().unwrap_or(0);
    let mut bytes = Vec::with_capacity(2 * width * rows.len());
    for j in 0..width {
        for u in &units {
            let c = u.get(j).copied().unwrap_or(u16::from(b' '));
            bytes.extend_from_slice(&c.to_le_bytes());
        }
    }
    mat_matrix(
        out,
        name,
        MX_CHAR_CLASS,
        (rows.len(), width),
        (MI_UINT16, &bytes),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32_of_the_standard_check_string() {
        // The check value of CRC-32/ISO-HDLC.
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
        // Published values: the empty string, and "The quick brown fox jumps over the lazy
        // dog" (43 bytes: five 8-byte steps and a remainder of 3).
        assert_eq!(crc32(b""), 0);
        assert_eq!(
            crc32(b"The quick brown fox jumps over the lazy dog"),
            0x414F_A339
        );
        // Every length from 0 to 40 against the bit-at-a-time definition.
        let data: Vec<u8> = (0..40u32).map(|i| (i * 37 + 11) as u8).collect();
        for n in 0..=data.len() {
            let bitwise = !data[..n].iter().fold(!0u32, |mut c, &b| {
                c ^= u32::from(b);
                for _ in 0..8 {
                    c = if c & 1 == 1 {
                        0xEDB8_8320 ^ (c >> 1)
                    } else {
                        c >> 1
                    };
                }
                c
            });
            assert_eq!(crc32(&data[..n]), bitwise, "{n} bytes");
        }
    }

    #[test]
    fn sulky_s_csv_reads_back_as_numbers_and_text() {
        let t = Table::from_csv(
            "index,k,amplitude(x),error\n0,1.5,2e-3,\n1,2,,\"diverged, at t = 1\"\n",
        )
        .unwrap();
        assert_eq!(t.names, ["index", "k", "amplitude(x)", "error"]);
        assert_eq!(t.columns[1], Values::Numbers(vec![1.5, 2.0]));
        let Values::Numbers(a) = &t.columns[2] else {
            panic!()
        };
        assert!(a[0].to_bits() == 2e-3f64.to_bits() && a[1].is_nan());
        assert_eq!(
            t.columns[3],
            Values::Text(vec![String::new(), "diverged, at t = 1".into()])
        );
        assert!(Table::from_csv("a,b\n1\n").unwrap_err().contains("row 2"));
    }

    #[test]
    fn npy_headers_are_aligned_to_64_bytes() {
        let t = Table {
            names: vec!["t".into(), "x'".into()],
            columns: vec![
                Values::Numbers(vec![0.0, 1.0]),
                Values::Numbers(vec![2.0, 3.0]),
            ],
        };
        let bytes = t.npy();
        assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
        let len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        assert_eq!((10 + len) % 64, 0);
        let header = std::str::from_utf8(&bytes[10..10 + len]).unwrap();
        assert!(
            header.starts_with("{'descr': [('t', '<f8'), ('x\\'', '<f8')]"),
            "{header}"
        );
        assert!(header.ends_with('\n'));
        assert_eq!(bytes.len(), 10 + len + 32);
        assert_eq!(&bytes[10 + len + 8..10 + len + 16], &2.0f64.to_le_bytes());
    }

    #[test]
    fn a_sweep_written_block_by_block_is_the_whole_table_s_encoding() {
        // 40,000 cases: three blocks, the last partial; failures with a multi-line reason
        // and a non-ASCII one, in more than one block.
        let n = 40_000;
        let grid = sulky_study::Grid {
            names: vec!["k".into(), "c".into()],
            values: (0..2 * n).map(|i| i as f64 * 0.25).collect(),
        };
        let mut results = sulky_study::Results {
            shard: sulky_study::Shard { index: 0, count: 1 },
            width: 2,
            values: (0..2 * n).map(|i| (i as f64).sqrt()).collect(),
            errors: Vec::new(),
        };
        for r in [3, 17_000, 39_999] {
            results
                .errors
                .push((r, format!("case {r} failed:\n  θ grew\tbeyond 1e9")));
        }
        results.errors.push((20_000, "ω".into()));
        results.errors.sort();
        let metrics = vec!["amplitude(theta)".to_string(), "peak(x)".to_string()];
        let dir = std::env::temp_dir().join(format!("sulky-binary-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for format in [Binary::Npy, Binary::Npz, Binary::Mat, Binary::Parquet] {
            let path = dir.join(format!("sweep.{format:?}"));
            let mut file = crate::output::Atomic::create(&path).unwrap();
            write_sweep(&mut file, format, &grid, &metrics, &results).unwrap();
            file.commit().unwrap();
            let table = Table::of_sweep(&grid, &metrics, &results);
            let whole = match format {
                Binary::Parquet => {
                    table.parquet_of_kinds(&crate::parquet::sweep_kinds(&table.names))
                }
                _ => table.encode(format),
            }
            .unwrap();
            assert!(std::fs::read(&path).unwrap() == whole, "{format:?}");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_shard_s_table_holds_what_its_csv_rows_say() {
        // Shard 1 of 3 of a 3 × 7 grid (cases 1, 4, 7, ...), failures in the first and last
        // rows and one between; filled as the writer does, in blocks that split the rows.
        let grid = sulky_study::Grid {
            names: vec!["k".into(), "c".into()],
            values: (0..42).map(|i| 10.0 + i as f64 / 8.0).collect(),
        };
        let rows = 7;
        let results = sulky_study::Results {
            shard: sulky_study::Shard { index: 1, count: 3 },
            width: 2,
            values: (0..2 * rows).map(|i| -(i as f64) / 3.0).collect(),
            errors: vec![
                (0, "did not\n converge".into()),
                (3, "θ grew".into()),
                (6, "stopped".into()),
            ],
        };
        let metrics = vec!["a".to_string(), "b".to_string()];
        let csv = results.csv_rows(&grid, 0..rows);
        let mut block = Table::default();
        let mut checked = 0;
        for part in [0..2, 2..5, 5..7] {
            block.fill_sweep_rows(&grid, &metrics, &results, part.clone());
            for (line, r) in csv.lines().skip(part.start).zip(0..part.len()) {
                let expected = fields(line).unwrap();
                for (c, column) in block.columns.iter().enumerate() {
                    match column {
                        Values::Numbers(v) if expected[c].is_empty() => {
                            assert!(v[r].is_nan(), "{line}: column {c}")
                        }
                        Values::Numbers(v) => {
                            let read: f64 = expected[c].parse().unwrap();
                            assert_eq!(v[r].to_bits(), read.to_bits(), "{line}: {c}")
                        }
                        Values::Text(v) => assert_eq!(v[r], expected[c], "{line}"),
                    }
                }
                checked += 1;
            }
        }
        assert_eq!(checked, rows);
    }

    #[test]
    fn matlab_names_are_identifiers_and_unique() {
        assert_eq!(matlab_name("x''", &[]), "x_dd");
        assert_eq!(matlab_name("force(tyre)", &[]), "force_tyre_");
        assert_eq!(matlab_name("2x", &[]), "c_2x");
        assert_eq!(matlab_name("columns", &[]), "columns_2");
        assert_eq!(matlab_name("a b", &["a_b".into()]), "a_b_2");
        assert_eq!(matlab_name(&"y".repeat(80), &[]).len(), 63);
    }
}
