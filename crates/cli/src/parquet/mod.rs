//! Apache Parquet, the part of it that sulky writes (`-o sweep.parquet`) and reads back (a
//! sweep's Parquet shards in `merge`).
//!
//! A file is `PAR1`, the row groups, the footer (the file's metadata in Thrift's compact
//! protocol), the footer's length and `PAR1` again. What sulky writes, and all that it reads:
//!
//! - one column per table column, `REQUIRED` (no nulls: a failed case's metric is NaN, as in
//!   the other formats), flat (the root's children);
//! - numbers as `DOUBLE`, the computed doubles bit for bit; text (a sweep's `error`) as
//!   `BYTE_ARRAY` annotated as a string (UTF-8);
//! - `PLAIN` encoding, no compression, one version-1 data page per column chunk;
//! - row groups of [`ROWS_PER_GROUP`] rows, so that a reader holds one group at a time.
//!
//! Reading refuses anything else (a compressed page, a dictionary, an optional column) with
//! the reason, never a panic: the lengths, counts and offsets in a file are checked against
//! the file before they size anything, and the metadata decoder stops after
//! [`thrift::MAX_VALUES`] values (a value takes 32 to 40 bytes in memory for one byte of input).
//!
//! References: the Apache Parquet format specification (`parquet.thrift`, format version
//! 2.10: `FileMetaData`, `SchemaElement`, `RowGroup`, `ColumnChunk`, `ColumnMetaData`,
//! `PageHeader`, `DataPageHeader`; the PLAIN encoding). The metadata's encoding, Thrift's
//! compact protocol, is in [`thrift`].

use std::io::{Read, Seek, SeekFrom};

use crate::binary::{Table, Values};

mod thrift;
use thrift::{T_BINARY, T_I32, T_STRUCT, Thing, Thrift, decode_struct};

/// The rows of a row group: 128 KiB per number column.
pub(crate) const ROWS_PER_GROUP: usize = 16_384;

const MAGIC: &[u8; 4] = b"PAR1";

// parquet.thrift's enums, the values sulky uses.
const TYPE_DOUBLE: i64 = 5;
const TYPE_BYTE_ARRAY: i64 = 6;
const REQUIRED: i64 = 0;
const CONVERTED_UTF8: i64 = 0;
const ENCODING_PLAIN: i64 = 0;
const ENCODING_RLE: i64 = 3;
const UNCOMPRESSED: i64 = 0;
const DATA_PAGE: i64 = 0;

/// Where one column chunk lies, as the footer records it.
struct Chunk {
    offset: u64,
    size: u64,
}

/// A Parquet file written a row group at a time: [`Writer::start`]'s bytes, each group's
/// from [`Writer::group`], then [`Writer::finish`]'s, in that order, to one file (or buffer).
/// A caller that streams (merge) holds one row group, never the whole table.
pub(crate) struct Writer {
    /// Each column's name and whether it holds text.
    columns: Vec<(String, bool)>,
    /// The bytes handed out so far: the next chunk's offset.
    offset: u64,
    /// Each group written: its rows and its chunks.
    groups: Vec<(usize, Vec<Chunk>)>,
}

impl Writer {
    /// A writer for columns named `names`, each text or numbers as `text` says; the first
    /// bytes of the file.
    pub(crate) fn start(names: &[String], text: &[bool]) -> (Writer, Vec<u8>) {
        let w = Writer {
            columns: names.iter().cloned().zip(text.iter().copied()).collect(),
            offset: MAGIC.len() as u64,
            groups: Vec::new(),
        };
        (w, MAGIC.to_vec())
    }

    /// A writer for a sweep's columns (`names`, as [`crate::binary::sweep_names`] gives
    /// them): numbers, then the text column `error`.
    pub(crate) fn start_sweep(names: &[String]) -> (Writer, Vec<u8>) {
        let kinds = crate::binary::sweep_table(names.to_vec()).columns;
        let text: Vec<bool> = kinds.iter().map(|v| matches!(v, Values::Text(_))).collect();
        Writer::start(names, &text)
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
        for ((name, text), values) in self.columns.iter().zip(&table.columns) {
            if matches!(values, Values::Text(_)) != *text {
                return Err(format!(
                    "the column `{name}` changed between numbers and text"
                ));
            }
            let offset = self.offset + (out.len() - start) as u64;
            let size = i32::try_from(plain_size(values, rows.clone())).map_err(|_| {
                format!("a page of the column `{name}` is beyond what a Parquet page holds (2 GiB)")
            })?;
            let mut page = Thrift::default();
            page.begin();
            page.i32(1, DATA_PAGE as i32);
            page.i32(2, size);
            page.i32(3, size);
            page.field_struct(5);
            page.i32(1, rows.len() as i32);
            page.i32(2, ENCODING_PLAIN as i32);
            page.i32(3, ENCODING_RLE as i32);
            page.i32(4, ENCODING_RLE as i32);
            page.end();
            page.end();
            out.extend_from_slice(&page.out);
            plain(values, rows.clone(), out);
            chunks.push(Chunk {
                offset,
                size: self.offset + (out.len() - start) as u64 - offset,
            });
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
        let physical = |text: bool| if text { TYPE_BYTE_ARRAY } else { TYPE_DOUBLE } as i32;
        let mut t = Thrift::default();
        t.begin();
        t.i32(1, 1);
        t.list(2, T_STRUCT, self.columns.len() + 1);
        t.begin();
        t.binary(4, b"schema");
        t.i32(5, self.columns.len() as i32);
        t.end();
        for (name, text) in &self.columns {
            t.begin();
            t.i32(1, physical(*text));
            t.i32(3, REQUIRED as i32);
            t.binary(4, name.as_bytes());
            if *text {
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
            for (chunk, (name, text)) in chunks.iter().zip(&self.columns) {
                t.begin();
                // file_offset: deprecated, "writers should set this field to 0".
                t.i64(2, 0);
                t.field_struct(3);
                t.i32(1, physical(*text));
                t.list(2, T_I32, 2);
                t.zigzag(ENCODING_PLAIN);
                t.zigzag(ENCODING_RLE);
                t.list(3, T_BINARY, 1);
                t.varint(name.len() as u64);
                t.out.extend_from_slice(name.as_bytes());
                t.i32(4, UNCOMPRESSED as i32);
                t.i64(5, *n as i64);
                t.i64(6, chunk.size as i64);
                t.i64(7, chunk.size as i64);
                t.i64(9, chunk.offset as i64);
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

impl Table {
    /// The table as a Parquet file (see the module documentation): row groups of
    /// [`ROWS_PER_GROUP`] rows, or one empty group when there is no row.
    pub(crate) fn parquet(&self) -> Result<Vec<u8>, String> {
        let text: Vec<bool> = self
            .columns
            .iter()
            .map(|v| matches!(v, Values::Text(_)))
            .collect();
        let (mut w, mut out) = Writer::start(&self.names, &text);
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

/// One column of a file: its name and whether it holds text.
pub(crate) struct Column {
    pub(crate) name: String,
    pub(crate) text: bool,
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
            let text = match leaf.int(1, "a column's type")? {
                TYPE_DOUBLE => false,
                TYPE_BYTE_ARRAY => true,
                other => {
                    return Err(format!(
                        "the column `{name}` has the physical type {other}; sulky writes DOUBLE (5) and BYTE_ARRAY (6)"
                    ));
                }
            };
            columns.push(Column { name, text });
        }
        let rows = meta.int(3, "the number of rows")?;
        let mut groups = Vec::new();
        let mut counted = 0u64;
        for group in meta.list(4, "the row groups")? {
            let n = group.int(3, "a row group's rows")?;
            // Every value of a required column takes at least 4 bytes of the file.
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
                let physical = if column.text {
                    TYPE_BYTE_ARRAY
                } else {
                    TYPE_DOUBLE
                };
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
                if m.get(11).is_some() {
                    return Err(format!(
                        "the column `{}` is dictionary-encoded; sulky reads PLAIN",
                        column.name
                    ));
                }
                let values = m.int(5, "a column chunk's values")?;
                let offset = m.int(9, "a column chunk's data page")?;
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

/// The values of one column chunk: its data pages, each a header and PLAIN values.
fn chunk_values(mut bytes: &[u8], column: &Column, rows: usize) -> Result<Values, String> {
    let mut numbers = Vec::new();
    let mut text = Vec::new();
    let mut count = 0usize;
    while count < rows {
        if bytes.is_empty() {
            return Err(format!("its pages end after {count} of {rows} values"));
        }
        // A page header is a few dozen bytes: it is read from the chunk's next 64 KiB.
        let (header, used) = decode_struct(&bytes[..bytes.len().min(64 << 10)])?;
        bytes = &bytes[used..];
        if header.int(1, "a page's type")? != DATA_PAGE {
            return Err("a page is not a version-1 data page; sulky reads those".into());
        }
        let size = header.int(3, "a page's size")?;
        if header.int(2, "a page's size")? != size {
            return Err("a page is compressed; sulky reads uncompressed files".into());
        }
        let data = header.get(5).ok_or("a data page has no data page header")?;
        if data.int(2, "a page's encoding")? != ENCODING_PLAIN {
            return Err("a page is not PLAIN-encoded; sulky reads PLAIN".into());
        }
        let n = usize::try_from(data.int(1, "a page's values")?)
            .ok()
            .filter(|&n| n <= rows - count)
            .ok_or_else(|| format!("a page holds more values than the {rows} rows"))?;
        let body = usize::try_from(size)
            .ok()
            .and_then(|s| bytes.get(..s))
            .ok_or("a page runs past its column chunk")?;
        bytes = &bytes[body.len()..];
        if column.text {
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
        } else {
            if n.checked_mul(8) != Some(body.len()) {
                return Err(format!(
                    "a page of {n} doubles is {} bytes long",
                    body.len()
                ));
            }
            numbers.extend(
                body.chunks_exact(8)
                    .map(|b| f64::from_le_bytes(b.try_into().unwrap_or([0; 8]))),
            );
        }
        count += n;
    }
    Ok(if column.text {
        Values::Text(text)
    } else {
        Values::Numbers(numbers)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> Table {
        Table {
            names: vec!["index".into(), "θ".into(), "error".into()],
            columns: vec![
                Values::Numbers((0..40_000).map(f64::from).collect()),
                Values::Numbers((0..40_000).map(|i| (f64::from(i) * 0.1).sin()).collect()),
                Values::Text(
                    (0..40_000)
                        .map(|i| {
                            if i % 7 == 0 {
                                format!("failed, {i}")
                            } else {
                                String::new()
                            }
                        })
                        .collect(),
                ),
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
        let mut f = open(&bytes).unwrap();
        assert_eq!(f.groups(), 40_000usize.div_ceil(ROWS_PER_GROUP));
        let names: Vec<&str> = f.columns.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, ["index", "θ", "error"]);
        let mut back = Table {
            names: t.names.clone(),
            columns: vec![
                Values::Numbers(vec![]),
                Values::Numbers(vec![]),
                Values::Text(vec![]),
            ],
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
        let mut page = Thrift::default();
        page.begin();
        page.i32(1, DATA_PAGE as i32);
        page.i32(2, body as i32);
        page.i32(3, body as i32);
        page.field_struct(5);
        page.i32(1, rows as i32);
        page.i32(2, ENCODING_PLAIN as i32);
        page.i32(3, ENCODING_RLE as i32);
        page.i32(4, ENCODING_RLE as i32);
        page.end();
        page.end();
        let size = (page.out.len() + body) as i64;
        out.extend_from_slice(&page.out);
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
        assert!(f.read_group(0).unwrap_err().contains("doubles"));
    }
}
