//! Apache Parquet, the part of it that sulky writes (`-o sweep.parquet`) and reads back (a
//! sweep's Parquet shards in `merge`).
//!
//! A file is `PAR1`, the row groups, the footer (the file's metadata in Thrift's compact
//! protocol), the footer's length and `PAR1` again. What sulky writes, and all that it reads:
//!
//! - one column per table column, `REQUIRED` (no nulls: a failed case's metric is NaN, as in
//!   the other formats), flat (the root's children);
//! - numbers as `DOUBLE`, the computed doubles bit for bit; a sweep's `index` as `INT64` (its
//!   cases are whole numbers); text (a sweep's `error`) as `BYTE_ARRAY` annotated as a string
//!   (UTF-8);
//! - no compression, one version-1 data page per column chunk. Its values are `PLAIN`, or
//!   dictionary-encoded (a dictionary page before it) where that is smaller, as a sweep's swept
//!   parameters and its `error` are (see [`dictionary`]); whole numbers are
//!   `DELTA_BINARY_PACKED` (see [`delta`]);
//! - row groups of [`ROWS_PER_GROUP`] rows, so that a reader holds one group at a time.
//!
//! Reading refuses anything else (a compressed page, another encoding, an optional column)
//! with the reason, never a panic: the lengths, counts and offsets in a file are checked against
//! the file before they size anything, and the metadata decoder stops after
//! [`thrift::MAX_VALUES`] values (a value takes 32 to 40 bytes in memory for one byte of input).
//!
//! References: the Apache Parquet format specification (`parquet.thrift`, format version
//! 2.10: `FileMetaData`, `SchemaElement`, `RowGroup`, `ColumnChunk`, `ColumnMetaData`,
//! `PageHeader`, `DataPageHeader`, `DictionaryPageHeader`; the PLAIN encoding). The metadata's
//! encoding, Thrift's compact protocol, is in [`thrift`]; the other encodings' bits in
//! [`bits`].

use std::io::{Read, Seek, SeekFrom};

use crate::binary::{Table, Values};

mod bits;
mod delta;
mod dictionary;
mod thrift;
use thrift::{T_BINARY, T_I32, T_STRUCT, Thing, Thrift, decode_struct};

/// The rows of a row group: 128 KiB per number column.
pub(crate) const ROWS_PER_GROUP: usize = 16_384;

const MAGIC: &[u8; 4] = b"PAR1";

// parquet.thrift's enums, the values sulky uses.
const TYPE_INT64: i64 = 2;
const TYPE_DOUBLE: i64 = 5;
const TYPE_BYTE_ARRAY: i64 = 6;
const REQUIRED: i64 = 0;
const CONVERTED_UTF8: i64 = 0;
const ENCODING_PLAIN: i64 = 0;
const ENCODING_PLAIN_DICTIONARY: i64 = 2;
const ENCODING_RLE: i64 = 3;
const ENCODING_DELTA_BINARY_PACKED: i64 = 5;
const ENCODING_RLE_DICTIONARY: i64 = 8;
const UNCOMPRESSED: i64 = 0;
const DATA_PAGE: i64 = 0;
const DICTIONARY_PAGE: i64 = 2;

/// What a column holds, and so its physical type and encodings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    /// `DOUBLE`: PLAIN, or dictionary-encoded where that is smaller.
    Double,
    /// `INT64`, `DELTA_BINARY_PACKED`: whole numbers (a sweep's `index`), which a [`Table`]
    /// holds as doubles.
    Integer,
    /// `BYTE_ARRAY` annotated as UTF-8: PLAIN, or dictionary-encoded where that is smaller.
    Text,
}

impl Kind {
    /// A table column's kind as it is written where nothing says otherwise: numbers as doubles.
    fn of(values: &Values) -> Kind {
        match values {
            Values::Numbers(_) => Kind::Double,
            Values::Text(_) => Kind::Text,
        }
    }

    fn physical(self) -> i64 {
        match self {
            Kind::Double => TYPE_DOUBLE,
            Kind::Integer => TYPE_INT64,
            Kind::Text => TYPE_BYTE_ARRAY,
        }
    }
}

/// The kinds of a sweep's columns (`names`, as [`crate::binary::sweep_names`] gives them): the
/// whole numbers `index`, the swept values and metrics as doubles, then the text `error`.
pub(crate) fn sweep_kinds(names: &[String]) -> Vec<Kind> {
    let columns = crate::binary::sweep_table(names.to_vec()).columns;
    let mut kinds: Vec<Kind> = columns.iter().map(Kind::of).collect();
    if let Some(index) = kinds.first_mut() {
        *index = Kind::Integer;
    }
    kinds
}

/// Where one column chunk lies, as the footer records it.
struct Chunk {
    /// Its data page's encoding.
    encoding: i64,
    /// Its data page.
    offset: u64,
    /// Its dictionary page, before the data page, where it has one.
    dictionary: Option<u64>,
    /// Its bytes from its first page to the end of its last.
    size: u64,
}

/// A Parquet file written a row group at a time: [`Writer::start`]'s bytes, each group's
/// from [`Writer::group`], then [`Writer::finish`]'s, in that order, to one file (or buffer).
/// A caller that streams (merge) holds one row group, never the whole table.
pub(crate) struct Writer {
    /// Each column's name and kind.
    columns: Vec<(String, Kind)>,
    /// The bytes handed out so far: the next chunk's offset.
    offset: u64,
    /// Each group written: its rows and its chunks.
    groups: Vec<(usize, Vec<Chunk>)>,
}

impl Writer {
    /// A writer for columns named `names` of the kinds `kinds`; the first bytes of the file.
    pub(crate) fn start(names: &[String], kinds: &[Kind]) -> (Writer, Vec<u8>) {
        let w = Writer {
            columns: names.iter().cloned().zip(kinds.iter().copied()).collect(),
            offset: MAGIC.len() as u64,
            groups: Vec::new(),
        };
        (w, MAGIC.to_vec())
    }

    /// A writer for a sweep's columns (`names`, as [`crate::binary::sweep_names`] gives
    /// them): the whole numbers `index`, the swept values and metrics as doubles, then the
    /// text column `error`.
    pub(crate) fn start_sweep(names: &[String]) -> (Writer, Vec<u8>) {
        Writer::start(names, &sweep_kinds(names))
    }

    /// Appends rows `rows` of `table` (whose columns are the writer's) to `out` as one row
    /// group, each column a page header and its values written straight into `out`.
    pub(crate) fn group(
        &mut self,
        table: &Table,
        rows: std::ops::Range<usize>,
        out: &mut Vec<u8>,
    ) -> Result<(), String> {
        let start = out.len();
        let mut chunks = Vec::with_capacity(self.columns.len());
        for ((name, kind), values) in self.columns.iter().zip(&table.columns) {
            let at = |out: &Vec<u8>| self.offset + (out.len() - start) as u64;
            let first = at(out);
            let size = plain_size(values, rows.clone());
            let chunk = match (kind, values) {
                (Kind::Integer, Values::Numbers(v)) => {
                    let v = &v[rows.clone()];
                    let mut body = Vec::with_capacity(16 + v.len() / 16);
                    match delta::progression(v) {
                        Some((first, step)) => {
                            delta::encode_progression(first, step, v.len(), &mut body);
                        }
                        None => delta::encode(&whole_numbers(name, v)?, &mut body),
                    }
                    let encoding = ENCODING_DELTA_BINARY_PACKED;
                    out.extend(page_header(
                        name,
                        DATA_PAGE,
                        encoding,
                        body.len(),
                        rows.len(),
                    )?);
                    out.extend_from_slice(&body);
                    Chunk {
                        encoding,
                        offset: first,
                        dictionary: None,
                        size: at(out) - first,
                    }
                }
                (Kind::Double, Values::Numbers(_)) | (Kind::Text, Values::Text(_)) => {
                    match dictionary::encode(values, rows.clone(), size) {
                        Some(encoded) => {
                            let (d, entries) = (&encoded.dictionary, encoded.entries);
                            out.extend(page_header(
                                name,
                                DICTIONARY_PAGE,
                                ENCODING_PLAIN,
                                d.len(),
                                entries,
                            )?);
                            out.extend_from_slice(d);
                            let offset = at(out);
                            let encoding = ENCODING_RLE_DICTIONARY;
                            let i = &encoded.indices;
                            out.extend(page_header(
                                name,
                                DATA_PAGE,
                                encoding,
                                i.len(),
                                rows.len(),
                            )?);
                            out.extend_from_slice(i);
                            Chunk {
                                encoding,
                                offset,
                                dictionary: Some(first),
                                size: at(out) - first,
                            }
                        }
                        None => {
                            let encoding = ENCODING_PLAIN;
                            out.extend(page_header(name, DATA_PAGE, encoding, size, rows.len())?);
                            plain(values, rows.clone(), out);
                            Chunk {
                                encoding,
                                offset: first,
                                dictionary: None,
                                size: at(out) - first,
                            }
                        }
                    }
                }
                _ => {
                    return Err(format!(
                        "the column `{name}` changed between numbers and text"
                    ));
                }
            };
            chunks.push(chunk);
        }
        self.offset += (out.len() - start) as u64;
        self.groups.push((rows.len(), chunks));
        Ok(())
    }

    /// Whether no row group has been written yet.
    pub(crate) fn is_empty(&self) -> bool {
        self.groups.is_empty()
    }

    /// The last bytes: the footer, its length and the magic.
    pub(crate) fn finish(self) -> Result<Vec<u8>, String> {
        let mut out = self.footer();
        let len = u32::try_from(out.len())
            .map_err(|_| "the file's metadata is beyond 4 GiB".to_string())?;
        out.extend_from_slice(&len.to_le_bytes());
        out.extend_from_slice(MAGIC);
        Ok(out)
    }

    /// `FileMetaData`: the schema (a root and a leaf per column), the row groups and who
    /// wrote the file.
    fn footer(&self) -> Vec<u8> {
        let mut t = Thrift::default();
        t.begin();
        t.i32(1, 1);
        t.list(2, T_STRUCT, self.columns.len() + 1);
        t.begin();
        t.binary(4, b"schema");
        t.i32(5, self.columns.len() as i32);
        t.end();
        for (name, kind) in &self.columns {
            t.begin();
            t.i32(1, kind.physical() as i32);
            t.i32(3, REQUIRED as i32);
            t.binary(4, name.as_bytes());
            if *kind == Kind::Text {
                t.i32(6, CONVERTED_UTF8 as i32);
                t.field_struct(10); // LogicalType, the union's STRING (an empty struct)
                t.field_struct(1);
                t.end();
                t.end();
            }
            t.end();
        }
        let rows: usize = self.groups.iter().map(|(n, _)| n).sum();
        t.i64(3, rows as i64);
        t.list(4, T_STRUCT, self.groups.len());
        for (n, chunks) in &self.groups {
            t.begin();
            t.list(1, T_STRUCT, chunks.len());
            for (chunk, (name, kind)) in chunks.iter().zip(&self.columns) {
                t.begin();
                // file_offset: deprecated, "writers should set this field to 0".
                t.i64(2, 0);
                t.field_struct(3);
                t.i32(1, kind.physical() as i32);
                // The encodings in the chunk: its data page's, PLAIN for a dictionary page, and
                // RLE, the levels' (a required flat column has none, as is usual to list).
                let encodings: &[i64] = match chunk.encoding {
                    ENCODING_PLAIN => &[ENCODING_PLAIN, ENCODING_RLE],
                    ENCODING_RLE_DICTIONARY => {
                        &[ENCODING_PLAIN, ENCODING_RLE, ENCODING_RLE_DICTIONARY]
                    }
                    _ => &[ENCODING_RLE, chunk.encoding],
                };
                t.list(2, T_I32, encodings.len());
                for &e in encodings {
                    t.zigzag(e);
                }
                t.list(3, T_BINARY, 1);
                t.varint(name.len() as u64);
                t.out.extend_from_slice(name.as_bytes());
                t.i32(4, UNCOMPRESSED as i32);
                t.i64(5, *n as i64);
                t.i64(6, chunk.size as i64);
                t.i64(7, chunk.size as i64);
                t.i64(9, chunk.offset as i64);
                if let Some(offset) = chunk.dictionary {
                    t.i64(11, offset as i64);
                }
                t.end();
                t.end();
            }
            let bytes: u64 = chunks.iter().map(|c| c.size).sum();
            t.i64(2, bytes as i64);
            t.i64(3, *n as i64);
            t.end();
        }
        t.binary(
            6,
            format!("sulky version {}", env!("CARGO_PKG_VERSION")).as_bytes(),
        );
        t.end();
        t.out
    }
}

/// The header of a page of the column `name` whose body is `size` bytes: a data page of
/// `values` rows in `encoding` (PLAIN, or `RLE_DICTIONARY` after a dictionary page), or a
/// dictionary page of `values` distinct values (PLAIN).
fn page_header(
    name: &str,
    kind: i64,
    encoding: i64,
    size: usize,
    values: usize,
) -> Result<Vec<u8>, String> {
    let size = i32::try_from(size).map_err(|_| {
        format!("a page of the column `{name}` is beyond what a Parquet page holds (2 GiB)")
    })?;
    let mut page = Thrift::default();
    page.begin();
    page.i32(1, kind as i32);
    page.i32(2, size);
    page.i32(3, size);
    if kind == DICTIONARY_PAGE {
        page.field_struct(7);
        page.i32(1, values as i32);
        page.i32(2, encoding as i32);
    } else {
        page.field_struct(5);
        page.i32(1, values as i32);
        page.i32(2, encoding as i32);
        page.i32(3, ENCODING_RLE as i32);
        page.i32(4, ENCODING_RLE as i32);
    }
    page.end();
    page.end();
    Ok(page.out)
}

impl Table {
    /// The table as a Parquet file (see the module documentation): row groups of
    /// [`ROWS_PER_GROUP`] rows, or one empty group when there is no row.
    pub(crate) fn parquet(&self) -> Result<Vec<u8>, String> {
        let kinds: Vec<Kind> = self.columns.iter().map(Kind::of).collect();
        self.parquet_of_kinds(&kinds)
    }

    /// The table as a Parquet file whose columns are of the kinds `kinds`.
    pub(crate) fn parquet_of_kinds(&self, kinds: &[Kind]) -> Result<Vec<u8>, String> {
        let (mut w, mut out) = Writer::start(&self.names, kinds);
        let rows = self.columns.first().map_or(0, Values::len);
        let mut first = 0;
        loop {
            let end = rows.min(first + ROWS_PER_GROUP);
            w.group(self, first..end, &mut out)?;
            first = end;
            if first == rows {
                break;
            }
        }
        out.extend(w.finish()?);
        Ok(out)
    }
}

/// `values` as the whole numbers they are (a sweep's cases), or an error naming the column and
/// the first that is not one.
#[allow(clippy::float_cmp, reason = "a whole number is exactly its integer")]
fn whole_numbers(name: &str, values: &[f64]) -> Result<Vec<i64>, String> {
    // 2^63: the first double beyond i64.
    const END: f64 = 9_223_372_036_854_775_808.0;
    values
        .iter()
        .map(|&x| {
            // Within i64's range, a double is whole when the integer it truncates to is it.
            if (-END..END).contains(&x) && (x as i64) as f64 == x {
                Ok(x as i64)
            } else {
                Err(format!(
                    "the column `{name}` holds {x}, where it holds whole numbers"
                ))
            }
        })
        .collect()
}

/// The bytes of rows `rows` of a column in the PLAIN encoding.
fn plain_size(values: &Values, rows: std::ops::Range<usize>) -> usize {
    match values {
        Values::Numbers(_) => 8 * rows.len(),
        Values::Text(v) => v[rows].iter().map(|s| 4 + s.len()).sum(),
    }
}

/// Appends rows `rows` of a column in the PLAIN encoding: little-endian doubles, or each
/// string's length (4 bytes, little-endian) and its UTF-8.
fn plain(values: &Values, rows: std::ops::Range<usize>, out: &mut Vec<u8>) {
    out.reserve(plain_size(values, rows.clone()));
    match values {
        Values::Numbers(v) => {
            // 512 numbers at a time through a buffer on the stack: a loop the compiler turns
            // into wide copies, then one append, where an `extend_from_slice` per number
            // checks the capacity each time.
            let mut buffer = [0u8; 8 * 512];
            for chunk in v[rows].chunks(512) {
                for (bytes, x) in buffer.chunks_exact_mut(8).zip(chunk) {
                    bytes.copy_from_slice(&x.to_le_bytes());
                }
                out.extend_from_slice(&buffer[..8 * chunk.len()]);
            }
        }
        Values::Text(v) => {
            for s in &v[rows] {
                out.extend_from_slice(&(s.len() as u32).to_le_bytes());
                out.extend_from_slice(s.as_bytes());
            }
        }
    }
}

/// The largest footer read: a sweep's shard has a few columns, so its metadata is a few
/// hundred bytes per row group.
const MAX_FOOTER: u64 = 64 << 20;

/// One column of a file: its name and kind.
pub(crate) struct Column {
    pub(crate) name: String,
    pub(crate) kind: Kind,
}

/// A Parquet file opened for reading a row group at a time.
pub(crate) struct ParquetFile<R> {
    reader: R,
    pub(crate) columns: Vec<Column>,
    /// Each row group's rows and the column chunks' (offset, size) in the file.
    groups: Vec<(usize, Vec<(u64, u64)>)>,
}

impl<R: Read + Seek> ParquetFile<R> {
    /// Reads and checks the footer of a file of `len` bytes.
    pub(crate) fn open(mut reader: R, len: u64) -> Result<ParquetFile<R>, String> {
        let io = |e: std::io::Error| e.to_string();
        if len < 12 {
            return Err(format!(
                "{len} bytes is too short for a Parquet file (a file is at least 12)"
            ));
        }
        let mut head = [0u8; 4];
        reader.read_exact(&mut head).map_err(io)?;
        reader.seek(SeekFrom::Start(len - 8)).map_err(io)?;
        let mut tail = [0u8; 8];
        reader.read_exact(&mut tail).map_err(io)?;
        if &head != MAGIC {
            return Err("it does not begin with `PAR1`: not a Parquet file".into());
        }
        if &tail[4..] != MAGIC {
            return Err("it does not end with `PAR1`: the file was not written to the end".into());
        }
        let footer_len = u64::from(u32::from_le_bytes([tail[0], tail[1], tail[2], tail[3]]));
        if footer_len > len - 12 || footer_len > MAX_FOOTER {
            return Err(format!(
                "its metadata is {footer_len} bytes long, in a file of {len}"
            ));
        }
        reader
            .seek(SeekFrom::Start(len - 8 - footer_len))
            .map_err(io)?;
        let mut footer = vec![0u8; footer_len as usize];
        reader.read_exact(&mut footer).map_err(io)?;
        let (meta, _) = decode_struct(&footer)?;
        let schema = meta.list(2, "the schema")?;
        let Some((root, leaves)) = schema.split_first() else {
            return Err("the schema is empty".into());
        };
        if usize::try_from(root.int(5, "the number of columns")?).ok() != Some(leaves.len()) {
            return Err("the schema is not one flat list of columns".into());
        }
        let mut columns = Vec::with_capacity(leaves.len());
        for leaf in leaves {
            let name = String::from_utf8(leaf.bytes(4, "a column's name")?.to_vec())
                .map_err(|_| "a column's name is not UTF-8")?;
            if leaf.get(5).is_some() {
                return Err(format!("the column `{name}` is nested"));
            }
            if leaf.int(3, "a column's repetition")? != REQUIRED {
                return Err(format!(
                    "the column `{name}` is optional or repeated; sulky writes required columns"
                ));
            }
            let kind = match leaf.int(1, "a column's type")? {
                TYPE_DOUBLE => Kind::Double,
                TYPE_INT64 => Kind::Integer,
                TYPE_BYTE_ARRAY => Kind::Text,
                other => {
                    return Err(format!(
                        "the column `{name}` has the physical type {other}; sulky writes INT64 (2), DOUBLE (5) and BYTE_ARRAY (6)"
                    ));
                }
            };
            columns.push(Column { name, kind });
        }
        let rows = meta.int(3, "the number of rows")?;
        let mut groups = Vec::new();
        let mut counted = 0u64;
        for group in meta.list(4, "the row groups")? {
            let n = group.int(3, "a row group's rows")?;
            // A sweep's `index` is distinct in every row, so PLAIN: each row takes 8 bytes of
            // the file, and a count beyond the file's bytes is forged.
            let n = usize::try_from(n)
                .ok()
                .filter(|&n| n as u64 <= len)
                .ok_or_else(|| format!("a row group has {n} rows, in a file of {len} bytes"))?;
            let chunks = group.list(1, "a row group's columns")?;
            if chunks.len() != columns.len() {
                return Err(format!(
                    "a row group has {} columns where the schema has {}",
                    chunks.len(),
                    columns.len()
                ));
            }
            let mut places = Vec::with_capacity(chunks.len());
            for (chunk, column) in chunks.iter().zip(&columns) {
                let m = chunk
                    .get(3)
                    .ok_or("a column chunk has no metadata (is it in another file?)")?;
                let physical = column.kind.physical();
                let path = m.list(3, "a column chunk's path")?;
                let named = matches!(path, [Thing::Bytes(b)] if b == column.name.as_bytes());
                if m.int(1, "a column chunk's type")? != physical || !named {
                    return Err(format!(
                        "a column chunk of `{}` disagrees with the schema (its type or path)",
                        column.name
                    ));
                }
                let codec = m.int(4, "a column chunk's compression")?;
                if codec != UNCOMPRESSED {
                    return Err(format!(
                        "the column `{}` is compressed (codec {codec}); sulky reads uncompressed files",
                        column.name
                    ));
                }
                let values = m.int(5, "a column chunk's values")?;
                let data = m.int(9, "a column chunk's data page")?;
                // The chunk begins with its dictionary page, where it has one.
                let offset = match m.get(11) {
                    None => data,
                    Some(_) => {
                        let d = m.int(11, "a column chunk's dictionary page")?;
                        if d >= data {
                            return Err(format!(
                                "the column `{}` has its dictionary at byte {d}, not before its data at {data}",
                                column.name
                            ));
                        }
                        d
                    }
                };
                let size = m.int(7, "a column chunk's size")?;
                let within = u64::try_from(offset)
                    .ok()
                    .zip(u64::try_from(size).ok())
                    .filter(|&(o, s)| {
                        o >= 4 && o.checked_add(s).is_some_and(|e| e <= len - 8 - footer_len)
                    });
                let Some(place) = within else {
                    return Err(format!(
                        "the column `{}` lies at bytes {offset}..+{size}, outside the data of a {len}-byte file",
                        column.name
                    ));
                };
                if usize::try_from(values).ok() != Some(n) {
                    return Err(format!(
                        "the column `{}` has {values} values in a row group of {n} rows",
                        column.name
                    ));
                }
                places.push(place);
            }
            counted = counted
                .checked_add(n as u64)
                .ok_or("the row groups' rows overflow")?;
            groups.push((n, places));
        }
        if u64::try_from(rows).ok() != Some(counted) {
            return Err(format!(
                "the file says it has {rows} rows, its row groups hold {counted}"
            ));
        }
        Ok(ParquetFile {
            reader,
            columns,
            groups,
        })
    }

    /// The number of row groups.
    pub(crate) fn groups(&self) -> usize {
        self.groups.len()
    }

    /// Row group `g` as a table.
    pub(crate) fn read_group(&mut self, g: usize) -> Result<Table, String> {
        let (rows, places) = &self.groups[g];
        let mut table = Table::default();
        for (column, &(offset, size)) in self.columns.iter().zip(places) {
            self.reader
                .seek(SeekFrom::Start(offset))
                .map_err(|e| e.to_string())?;
            let mut bytes = vec![0u8; size as usize];
            self.reader
                .read_exact(&mut bytes)
                .map_err(|e| e.to_string())?;
            let values = chunk_values(&bytes, column, *rows)
                .map_err(|e| format!("the column `{}`: {e}", column.name))?;
            table.names.push(column.name.clone());
            table.columns.push(values);
        }
        Ok(table)
    }
}

/// The values of one column chunk: its pages, each a header and its body: a dictionary page
/// (PLAIN) first where it has one, then data pages: PLAIN, dictionary indices, or (whole
/// numbers) `DELTA_BINARY_PACKED`. Whole numbers come back as doubles.
fn chunk_values(mut bytes: &[u8], column: &Column, rows: usize) -> Result<Values, String> {
    let empty = || match column.kind {
        Kind::Text => Values::Text(Vec::new()),
        Kind::Double | Kind::Integer => Values::Numbers(Vec::new()),
    };
    let mut values = empty();
    let mut dictionary: Option<Values> = None;
    while values.len() < rows {
        let count = values.len();
        if bytes.is_empty() {
            return Err(format!("its pages end after {count} of {rows} values"));
        }
        // A page header is a few dozen bytes: it is read from the chunk's next 64 KiB.
        let (header, used) = decode_struct(&bytes[..bytes.len().min(64 << 10)])?;
        bytes = &bytes[used..];
        let size = header.int(3, "a page's size")?;
        if header.int(2, "a page's size")? != size {
            return Err("a page is compressed; sulky reads uncompressed files".into());
        }
        let body = usize::try_from(size)
            .ok()
            .and_then(|s| bytes.get(..s))
            .ok_or("a page runs past its column chunk")?;
        bytes = &bytes[body.len()..];
        match header.int(1, "a page's type")? {
            DICTIONARY_PAGE if dictionary.is_none() && count == 0 => {
                let d = header
                    .get(7)
                    .ok_or("a dictionary page has no dictionary page header")?;
                if d.int(2, "a dictionary's encoding")? != ENCODING_PLAIN {
                    return Err("a dictionary is not PLAIN-encoded; sulky reads PLAIN".into());
                }
                // Each entry takes at least 4 bytes of the page, as each value of a PLAIN page.
                let n = usize::try_from(d.int(1, "a dictionary's values")?)
                    .ok()
                    .filter(|&n| n <= body.len() / 4)
                    .ok_or("a dictionary holds more values than its page has bytes for")?;
                let mut entries = empty();
                plain_values(body, n, column.kind, &mut entries)?;
                dictionary = Some(entries);
            }
            DICTIONARY_PAGE => {
                return Err("a dictionary page is not the chunk's first page".into());
            }
            DATA_PAGE => {
                let data = header.get(5).ok_or("a data page has no data page header")?;
                let n = usize::try_from(data.int(1, "a page's values")?)
                    .ok()
                    .filter(|&n| n <= rows - count)
                    .ok_or_else(|| format!("a page holds more values than the {rows} rows"))?;
                match (data.int(2, "a page's encoding")?, &mut values) {
                    (ENCODING_PLAIN, _) => plain_values(body, n, column.kind, &mut values)?,
                    (ENCODING_RLE_DICTIONARY | ENCODING_PLAIN_DICTIONARY, values) => {
                        let entries = dictionary
                            .as_ref()
                            .ok_or("a page refers to a dictionary the chunk does not have")?;
                        let at = dictionary::indices(body, n, entries.len())?;
                        match (values, entries) {
                            (Values::Numbers(v), Values::Numbers(d)) => {
                                v.extend(at.iter().map(|&i| d[i as usize]));
                            }
                            (Values::Text(v), Values::Text(d)) => {
                                v.extend(at.iter().map(|&i| d[i as usize].clone()));
                            }
                            // The dictionary is read as the column's kind.
                            _ => return Err("a dictionary's kind is not its column's".into()),
                        }
                    }
                    (ENCODING_DELTA_BINARY_PACKED, Values::Numbers(v))
                        if column.kind == Kind::Integer =>
                    {
                        v.extend(delta::decode(body, n)?.into_iter().map(|x| x as f64));
                    }
                    (other, _) => {
                        return Err(format!(
                            "a page's encoding is {other}; sulky reads PLAIN (0), RLE_DICTIONARY (8) and, for whole numbers, DELTA_BINARY_PACKED (5)"
                        ));
                    }
                }
            }
            _ => return Err("a page is not a version-1 data page; sulky reads those".into()),
        }
    }
    Ok(values)
}

/// Appends the `n` values of a PLAIN page's `body`, of a column of kind `kind`, to `out`: each
/// string's length (4 bytes, little-endian) and its UTF-8, or little-endian doubles or 64-bit
/// integers (as doubles).
fn plain_values(body: &[u8], n: usize, kind: Kind, out: &mut Values) -> Result<(), String> {
    match out {
        Values::Text(text) => {
            let mut at = body;
            for _ in 0..n {
                let (len, rest) = at
                    .split_first_chunk::<4>()
                    .ok_or("a page ends in the middle of a string")?;
                let len = u32::from_le_bytes(*len) as usize;
                let s = rest.get(..len).ok_or("a string runs past its page")?;
                text.push(String::from_utf8(s.to_vec()).map_err(|_| "a string is not UTF-8")?);
                at = &rest[len..];
            }
        }
        Values::Numbers(numbers) => {
            if n.checked_mul(8) != Some(body.len()) {
                return Err(format!(
                    "a page of {n} 8-byte numbers is {} bytes long",
                    body.len()
                ));
            }
            let eight = body
                .chunks_exact(8)
                .map(|b| <[u8; 8]>::try_from(b).unwrap_or([0; 8]));
            match kind {
                Kind::Integer => numbers.extend(eight.map(|b| i64::from_le_bytes(b) as f64)),
                _ => numbers.extend(eight.map(f64::from_le_bytes)),
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sweep's shapes of column: distinct numbers (PLAIN), an outer parameter's runs and an
    /// inner one's cycle (dictionaries), errors all distinct (PLAIN) and a few repeating.
    fn table() -> Table {
        let text = |f: fn(i32) -> String| Values::Text((0..40_000).map(f).collect());
        Table {
            names: ["index", "θ", "k", "c", "error", "reason"]
                .map(String::from)
                .to_vec(),
            columns: vec![
                Values::Numbers((0..40_000).map(f64::from).collect()),
                Values::Numbers((0..40_000).map(|i| (f64::from(i) * 0.1).sin()).collect()),
                Values::Numbers((0..40_000).map(|i| f64::from(i / 3000)).collect()),
                Values::Numbers((0..40_000).map(|i| f64::from(i % 300) - 0.5).collect()),
                text(|i| {
                    if i % 7 == 0 {
                        format!("failed, {i}")
                    } else {
                        String::new()
                    }
                }),
                text(|i| match i % 7 {
                    0 => format!("failed, {}", i % 3),
                    _ => String::new(),
                }),
            ],
        }
    }

    fn open(bytes: &[u8]) -> Result<ParquetFile<std::io::Cursor<&[u8]>>, String> {
        ParquetFile::open(std::io::Cursor::new(bytes), bytes.len() as u64)
    }

    #[test]
    fn a_table_reads_back_group_by_group_bit_for_bit() {
        let t = table();
        let bytes = t.parquet().unwrap();
        // `k`, `c` and `reason` as dictionaries take under 2 bytes a row together, where PLAIN
        // they would take over 20: the file is little more than the other three columns.
        let plain: usize = [0, 1, 4]
            .map(|c| plain_size(&t.columns[c], 0..40_000))
            .iter()
            .sum();
        assert!(bytes.len() < plain + 2 * 40_000, "{} bytes", bytes.len());
        let mut f = open(&bytes).unwrap();
        assert_eq!(f.groups(), 40_000usize.div_ceil(ROWS_PER_GROUP));
        let names: Vec<&str> = f.columns.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, ["index", "θ", "k", "c", "error", "reason"]);
        let mut back = Table {
            names: t.names.clone(),
            columns: t
                .columns
                .iter()
                .map(|c| match c {
                    Values::Numbers(_) => Values::Numbers(vec![]),
                    Values::Text(_) => Values::Text(vec![]),
                })
                .collect(),
        };
        for g in 0..f.groups() {
            let group = f.read_group(g).unwrap();
            for (all, part) in back.columns.iter_mut().zip(group.columns) {
                match (all, part) {
                    (Values::Numbers(a), Values::Numbers(p)) => a.extend(p),
                    (Values::Text(a), Values::Text(p)) => a.extend(p),
                    _ => panic!("a column changed its kind"),
                }
            }
        }
        assert_eq!(back, t);
        // No rows: one empty row group, still a valid file.
        let empty = Table {
            names: vec!["t".into()],
            columns: vec![Values::Numbers(vec![])],
        };
        let bytes = empty.parquet().unwrap();
        let mut f = open(&bytes).unwrap();
        assert_eq!(f.read_group(0).unwrap(), empty);
    }

    #[test]
    fn a_damaged_file_is_refused_with_the_reason() {
        let bytes = table().parquet().unwrap();
        let err = |b: &[u8]| open(b).err().expect("refused");
        assert!(err(&bytes[..bytes.len() - 1]).contains("not written to the end"));
        assert!(err(b"PAR").contains("too short"));
        assert!(err(&[b"PAR0", &bytes[4..]].concat()).contains("not a Parquet file"));
        // The footer's length beyond the file.
        let mut long = bytes.clone();
        let n = long.len();
        long[n - 8..n - 4].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(err(&long).contains("metadata is"));
        // Every cut of the footer, and every byte of it flipped, gives an error or a file
        // that reads, never a panic or a huge allocation.
        let footer_len = u32::from_le_bytes(bytes[n - 8..n - 4].try_into().unwrap()) as usize;
        let start = n - 8 - footer_len;
        for i in start..n - 8 {
            for flip in [0xFFu8, 0x80, 0x0F] {
                let mut b = bytes.clone();
                b[i] ^= flip;
                if let Ok(mut f) = open(&b) {
                    for g in 0..f.groups() {
                        let _ = f.read_group(g);
                    }
                }
            }
        }
        // A page's data flipped: the read of that group fails or returns values, no panic.
        for i in (4..start).step_by(997) {
            let mut b = bytes.clone();
            b[i] ^= 0xFF;
            let mut f = open(&b).unwrap();
            for g in 0..f.groups() {
                let _ = f.read_group(g);
            }
        }
    }

    /// A file of one DOUBLE column `x` whose footer claims `rows` rows in one group and one
    /// page of `rows` values, with a page body of `body` bytes.
    fn forged(rows: i64, body: usize) -> Vec<u8> {
        let mut out = MAGIC.to_vec();
        // The page's count is written as an i32, as the writer's: 2^61 rows wrap to 0.
        let page = page_header("x", DATA_PAGE, ENCODING_PLAIN, body, rows as usize).unwrap();
        let size = (page.len() + body) as i64;
        out.extend_from_slice(&page);
        out.resize(out.len() + body, 0);
        let mut t = Thrift::default();
        t.begin();
        t.i32(1, 1);
        t.list(2, T_STRUCT, 2);
        t.begin();
        t.binary(4, b"schema");
        t.i32(5, 1);
        t.end();
        t.begin();
        t.i32(1, TYPE_DOUBLE as i32);
        t.i32(3, REQUIRED as i32);
        t.binary(4, b"x");
        t.end();
        t.i64(3, rows);
        t.list(4, T_STRUCT, 1);
        t.begin();
        t.list(1, T_STRUCT, 1);
        t.begin();
        t.i64(2, 0);
        t.field_struct(3);
        t.i32(1, TYPE_DOUBLE as i32);
        t.list(2, T_I32, 1);
        t.zigzag(ENCODING_PLAIN);
        t.list(3, T_BINARY, 1);
        t.varint(1);
        t.out.push(b'x');
        t.i32(4, UNCOMPRESSED as i32);
        t.i64(5, rows);
        t.i64(6, size);
        t.i64(7, size);
        t.i64(9, 4);
        t.end();
        t.end();
        t.i64(2, size);
        t.i64(3, rows);
        t.end();
        t.end();
        out.extend_from_slice(&t.out);
        out.extend_from_slice(&(t.out.len() as u32).to_le_bytes());
        out.extend_from_slice(MAGIC);
        out
    }

    #[test]
    fn whole_numbers_are_delta_encoded_and_read_back_as_doubles() {
        // A shard's cases (a progression, the fast path) and cases with gaps and a negative
        // (the general encoder), over two row groups.
        let cases = |f: fn(i64) -> f64| Values::Numbers((0..20_000).map(f).collect());
        let t = Table {
            names: vec!["index".into(), "gaps".into()],
            columns: vec![
                cases(|i| (3 + 5 * i) as f64),
                cases(|i| (i * i % 1_000 - 7) as f64),
            ],
        };
        let bytes = t.parquet_of_kinds(&[Kind::Integer, Kind::Integer]).unwrap();
        // The progression takes 5 bytes a block of 128; the gaps under 8 a value.
        assert!(bytes.len() < 20_000 * 2 + 2_000, "{} bytes", bytes.len());
        let mut f = open(&bytes).unwrap();
        assert!(f.columns.iter().all(|c| c.kind == Kind::Integer));
        let mut back = [vec![], vec![]];
        for g in 0..f.groups() {
            for (all, part) in back.iter_mut().zip(f.read_group(g).unwrap().columns) {
                let Values::Numbers(part) = part else {
                    panic!("whole numbers come back as numbers")
                };
                all.extend(part);
            }
        }
        assert_eq!(back.map(Values::Numbers).to_vec(), t.columns);
        // A number that is not whole is an error naming the column, not a rounded value.
        let half = Table {
            names: vec!["index".into()],
            columns: vec![Values::Numbers(vec![0.0, 0.5])],
        };
        let err = half.parquet_of_kinds(&[Kind::Integer]).unwrap_err();
        assert!(
            err.contains("`index` holds 0.5, where it holds whole numbers"),
            "{err}"
        );
    }

    #[test]
    fn a_page_of_indices_without_its_dictionary_is_refused() {
        // The page's encoding (field 2 of its data page header, after num_values 3) from
        // PLAIN to RLE_DICTIONARY.
        let mut b = forged(3, 24);
        let at = b.windows(3).position(|w| w == [0x15, 6, 0x15]).unwrap();
        b[at + 3] = 2 * ENCODING_RLE_DICTIONARY as u8;
        let mut f = open(&b).unwrap();
        let err = f.read_group(0).unwrap_err();
        assert!(
            err.contains("a dictionary the chunk does not have"),
            "{err}"
        );
        b[at + 3] = 2 * 5;
        let err = open(&b).unwrap().read_group(0).unwrap_err();
        assert!(err.contains("encoding is 5"), "{err}");
    }

    #[test]
    fn counts_that_would_overflow_are_refused() {
        // The forger's honest version reads.
        let honest = forged(3, 24);
        let mut f = open(&honest).unwrap();
        assert_eq!(f.read_group(0).unwrap().columns[0].len(), 3);
        // 2^61 rows: 8 * n would wrap to 0 and match an empty page.
        let err = open(&forged(1 << 61, 0)).err().expect("refused");
        assert!(err.contains("rows"), "{err}");
        // A page of 4 values in a group of 3 rows, and a page of 3 values in 16 bytes.
        let mut b = forged(3, 24);
        let at = b.windows(2).position(|w| w == [0x15, 6]).unwrap(); // the page's num_values
        b[at + 1] = 8;
        let mut f = open(&b).unwrap();
        assert!(f.read_group(0).unwrap_err().contains("more values"));
        let short = forged(3, 16);
        let mut f = open(&short).unwrap();
        assert!(f.read_group(0).unwrap_err().contains("8-byte numbers"));
    }
}
