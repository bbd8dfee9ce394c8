//! `sulky merge`: the shards of a sweep joined into one file, after checking every manifest
//! against its own model text and definition and every row against the sweep it claims.

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};

use serde_json::Value;
use sulky_study::{Grid, Range, Shard};

use crate::Failure;
use crate::args::{Format, MergeArgs};
use crate::binary::{Table, Values};
use crate::parquet::{Kind, ParquetFile};
use crate::sweep_cmd::{MANIFEST_FORMAT, MANIFEST_VERSION, fail, manifest_path};

pub(crate) fn merge(args: &MergeArgs) -> Result<(), Failure> {
    if args.parts.is_empty() {
        return Err(fail("give the shard files to merge"));
    }
    if let Some(part) = args
        .parts
        .iter()
        .find(|p| crate::binary::Binary::of(p).is_some_and(|b| b != crate::binary::Binary::Parquet))
    {
        return Err(fail(format!(
            "{} is a NumPy or MATLAB file: merge reads shards in CSV or Parquet, whose rows it checks case by case\n  = help: run the shards with `-o NAME.csv` or `-o NAME.parquet`; the merged result may be any format (`-o sweep.npz`)",
            part.display()
        )));
    }
    let manifests: Vec<PathBuf> = args.parts.iter().map(|p| manifest_path(p)).collect();
    let inputs: Vec<&Path> = args
        .parts
        .iter()
        .chain(&manifests)
        .map(PathBuf::as_path)
        .collect();
    crate::output::refuse_overwriting_inputs(&[("-o", Some(&args.output))], &inputs)?;
    // Every manifest read and checked against its own fingerprints, and all of them against
    // the first.
    let mut shards: Vec<(PathBuf, Value)> = Vec::new();
    for (part, mp) in args.parts.iter().zip(&manifests) {
        let m = read_manifest(mp)?;
        if let Some((first, r)) = shards.first() {
            for key in ["model_hash", "sweep_hash", "names", "metrics"] {
                if r[key] != m[key] {
                    return Err(fail(format!(
                        "{} belongs to another sweep: its {key} is {} where {} has {}",
                        part.display(),
                        m[key],
                        first.display(),
                        r[key]
                    )));
                }
            }
            if r["shard"]["count"] != m["shard"]["count"] {
                return Err(fail(format!(
                    "{} is shard {} of {} where {} is one of {}",
                    part.display(),
                    m["shard"]["index"],
                    m["shard"]["count"],
                    first.display(),
                    r["shard"]["count"]
                )));
            }
        }
        shards.push((part.clone(), m));
    }
    // The cases are recomputed from the model and the sweep's definition, never taken from
    // the manifest: its cases_total must agree.
    let reference = &shards[0].1;
    let (model, ranges) = definition_of(&shards[0].0, reference)?;
    let parameters = |n: &str| model.parameter(n).map(|p| p.value);
    let units = model.units.resolver();
    let total = Grid::count(&ranges, &parameters, units).map_err(crate::sweep_cmd::fail_vary)?;
    let swept: Vec<String> = ranges.iter().map(|r| r.name.clone()).collect();
    let names = strings(&reference["names"]);
    let metrics = strings(&reference["metrics"]);
    if names != swept {
        return Err(fail(format!(
            "{}: the manifest names the swept parameters {names:?}, its definition {swept:?}",
            manifest_path(&shards[0].0).display(),
        )));
    }
    let count = reference["shard"]["count"].as_u64().unwrap_or(0) as usize;
    let header = sulky_study::table::header(&swept, &metrics);
    // Each shard in its place by index, its manifest checked; a shard missing or given twice
    // is named before any row is read. (Nothing is sized by the manifest's shard count, which
    // is not fingerprinted: the shards given bound it.)
    let mut slots: std::collections::BTreeMap<usize, (&Path, &Value)> = Default::default();
    for (part, m) in &shards {
        let mp = manifest_path(part);
        if m["cases_total"].as_u64() != Some(total as u64) {
            return Err(fail(format!(
                "{}: the manifest says the sweep has {} cases, but its definition gives {total}",
                mp.display(),
                m["cases_total"]
            )));
        }
        let index = m["shard"]["index"].as_u64().unwrap_or(u64::MAX) as usize;
        if index >= count {
            return Err(fail(format!(
                "{}: shard {index} of {count} does not exist",
                mp.display()
            )));
        }
        if let Some((other, _)) = slots.insert(index, (part, m)) {
            return Err(fail(format!(
                "{} and {} are both shard {index} of {count}; was a shard given twice?",
                other.display(),
                part.display()
            )));
        }
    }
    if slots.len() < count {
        let given: usize = slots
            .keys()
            .map(|&index| Shard { index, count }.cases_of(total))
            .sum();
        let missing: Vec<usize> = (0..count)
            .filter(|i| !slots.contains_key(i))
            .take(16)
            .collect();
        let more = count - slots.len() - missing.len();
        return Err(fail(format!(
            "{} of {total} cases are missing: shards {missing:?}{} of {count} were not given; run the shards that hold them",
            total - given,
            if more > 0 {
                format!(" and {more} more")
            } else {
                String::new()
            }
        )));
    }
    // Every shard is there, so the readers are in shard order.
    let mut readers = Vec::with_capacity(count);
    for (&index, &(part, m)) in &slots {
        readers.push(ShardReader::open(
            part,
            Shard { index, count },
            total,
            m,
            &header,
        )?);
    }
    // Case k is the next row of shard k mod count (a sweep writes its cases in order), so
    // the shards are read side by side, one row at a time, each checked against its case as
    // the definition's walk gives it, and the merged CSV is written as it goes: memory is a
    // line per shard, whatever the number of cases.
    let sweep = Sweep {
        names: &swept,
        metrics: &metrics,
        total,
    };
    let mut out = Merged::create(&args.output, &header, &sweep)?;
    let mut k = 0usize;
    Grid::walk(&ranges, &parameters, units, &mut |case: &[f64]| {
        let (row, text) = readers[k % count].next_case(&sweep, case, k)?;
        out.push(&row, text)?;
        k += 1;
        Ok::<(), Failure>(())
    })?;
    for reader in &mut readers {
        reader.finish(&sweep)?;
    }
    out.commit()?;
    match args.format {
        Format::Json => crate::outln!(
            "{}",
            serde_json::json!({
                "cases": total,
                "files": args.parts.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
                "output": args.output.display().to_string(),
            })
        ),
        Format::Text | Format::Latex => crate::outln!(
            "merged {} cases from {} files into {}",
            total,
            args.parts.len(),
            args.output.display()
        ),
    }
    Ok(())
}

/// A manifest, checked: its format and version, and its fingerprints against its model text
/// and definition (a manifest edited by hand or cut short is refused).
fn read_manifest(path: &Path) -> Result<Value, Failure> {
    let text =
        crate::model_cmd::read_limited(path, crate::model_cmd::MAX_INPUT_DEFAULT).map_err(|f| {
            fail(format!(
                "cannot read the manifest: {}",
                f.message.trim_start_matches("error: ")
            ))
        })?;
    let m: Value = serde_json::from_str(&text)
        .map_err(|e| fail(format!("{} is not a manifest: {e}", path.display())))?;
    if m["format"] != MANIFEST_FORMAT || m["version"] != MANIFEST_VERSION {
        return Err(fail(format!(
            "{} is not a version {MANIFEST_VERSION} sweep manifest (written by an older sulky?); run the shard again",
            path.display()
        )));
    }
    let corrupt = |what: &str| {
        fail(format!(
            "{} is corrupt: {what}; run the shard again",
            path.display()
        ))
    };
    let model_text = m["model_text"]
        .as_str()
        .ok_or_else(|| corrupt("it has no model text"))?;
    if sulky_study::fingerprint(model_text) != m["model_hash"] {
        return Err(corrupt("its model text does not match its model_hash"));
    }
    if sulky_study::fingerprint(&m["definition"].to_string()) != m["sweep_hash"] {
        return Err(corrupt("its definition does not match its sweep_hash"));
    }
    Ok(m)
}

/// The sweep's model and ranges from a manifest's model text and definition.
fn definition_of(part: &Path, m: &Value) -> Result<(sulky_model::Model, Vec<Range>), Failure> {
    let origin = m["model_file"].as_str().unwrap_or("<manifest>");
    let set = strings(&m["definition"]["set"]);
    let overrides = crate::model_cmd::overrides(&set)?;
    let model = sulky_model::load_str(m["model_text"].as_str().unwrap_or(""), origin, &overrides)
        .map_err(|e| {
        fail(format!(
            "the model in {} does not load: {}",
            manifest_path(part).display(),
            e.source.render(&e.diagnostics)
        ))
    })?;
    let mut ranges: Vec<Range> = strings(&m["definition"]["vary"])
        .iter()
        .map(|v| Range::parse(v))
        .collect::<Result<_, _>>()
        .map_err(crate::sweep_cmd::fail_vary)?;
    // The same reading of units as the sweep that wrote the shard (its notes were printed then).
    crate::sweep_cmd::read_units(&mut ranges, &model)?;
    Ok((model, ranges))
}

/// A JSON list of strings (empty when it is not one).
fn strings(v: &Value) -> Vec<String> {
    v.as_array()
        .map(|a| {
            a.iter()
                .filter_map(|s| s.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default()
}

/// What every row is checked against.
struct Sweep<'a> {
    names: &'a [String],
    metrics: &'a [String],
    total: usize,
}

/// The longest line a shard may have: a row is a few dozen numbers and perhaps a failure's
/// reason, so anything longer is not a sweep's shard (`/dev/zero` renamed, say).
const MAX_LINE: u64 = 1 << 20;

/// Where a shard's rows come from.
enum Source {
    /// A CSV file, a line at a time.
    Csv(BufReader<std::fs::File>),
    /// A Parquet file, a row group at a time, each row given as the CSV line that the sweep
    /// writes for it (the same numbers in their shortest form), so that both are checked
    /// alike and a merged CSV is the same bytes whichever the shards were.
    Parquet {
        file: ParquetFile<BufReader<std::fs::File>>,
        next_group: usize,
        rows: Table,
        next_row: usize,
    },
}

/// One shard being read row by row.
struct ShardReader<'a> {
    path: &'a Path,
    source: Source,
    shard: Shard,
    manifest: &'a Value,
    /// The number of the last line read (1 is the header).
    line: usize,
    /// Cases read so far, and how many the shard must hold.
    cases_read: usize,
    cases_expected: usize,
    buffer: Vec<u8>,
}

impl<'a> ShardReader<'a> {
    /// Opens a shard and checks its header against the sweep's.
    fn open(
        path: &'a Path,
        shard: Shard,
        total: usize,
        manifest: &'a Value,
        header: &str,
    ) -> Result<ShardReader<'a>, Failure> {
        let file = sulky_model::open_regular(path).map_err(|e| {
            // EMFILE: every shard is open at once.
            let help = if e.message.ends_with("(os error 24)") {
                format!(
                    "merge reads all {} shards side by side, more than the files this process may open: raise the limit (`ulimit -n {}`) or run fewer shards",
                    shard.count,
                    shard.count + 64
                )
            } else {
                e.help
            };
            Failure::error(format!("error: {}\n  = help: {help}", e.message))
        })?;
        let (file, len) = file;
        let file = BufReader::with_capacity(1 << 16, file);
        let (source, first) = if crate::binary::Binary::of(path).is_some() {
            let file = ParquetFile::open(file, len)
                .map_err(|e| {
                    fail(format!(
                        "{} cannot be read as a Parquet shard: {e}\n  = help: merge reads the Parquet files that `sulky sweep --shard I/N -o NAME.parquet` writes; run the shard again",
                        path.display()
                    ))
                })?;
            let names: Vec<String> = file
                .columns
                .iter()
                .map(|c| sulky_study::table::csv_field(&c.name))
                .collect();
            // Numbers, then the text column `error`, as a sweep writes them.
            let last = file.columns.len().saturating_sub(1);
            if let Some((c, column)) = file
                .columns
                .iter()
                .enumerate()
                .find(|(c, column)| (column.kind == Kind::Text) != (*c == last))
            {
                return Err(fail(format!(
                    "{}: the column `{}` holds {} where a sweep's shard has {}",
                    path.display(),
                    column.name,
                    if column.kind == Kind::Text {
                        "text"
                    } else {
                        "numbers"
                    },
                    if c == last {
                        "the text of its reasons"
                    } else {
                        "numbers"
                    }
                )));
            }
            let source = Source::Parquet {
                file,
                next_group: 0,
                rows: Table::default(),
                next_row: 0,
            };
            (source, Some(names.join(",")))
        } else {
            (Source::Csv(file), None)
        };
        let mut reader = ShardReader {
            path,
            source,
            shard,
            manifest,
            line: 0,
            cases_read: 0,
            cases_expected: shard.cases_of(total),
            buffer: Vec::new(),
        };
        let first = match first {
            Some(names) => {
                reader.line = 1;
                Some(names)
            }
            None => reader.next_line()?.map(str::to_owned),
        };
        match first {
            Some(h) if h.trim_end_matches('\r') == header => Ok(reader),
            Some(h) => Err(reader.at(format!(
                "the header is `{}` where the sweep's is `{header}`",
                h.trim_end()
            ))),
            None => Err(fail(format!("{} is empty", path.display()))),
        }
    }

    /// An error at the line last read (in Parquet, the row: line 2 is row 1).
    fn at(&self, e: impl std::fmt::Display) -> Failure {
        match self.source {
            Source::Csv(_) => fail(format!("{}:{}: {e}", self.path.display(), self.line)),
            Source::Parquet { .. } => fail(format!(
                "{}, row {}: {e}",
                self.path.display(),
                self.line.saturating_sub(1)
            )),
        }
    }

    /// The next line without its end, or `None` at the end of the file; a line without an
    /// end, longer than [`MAX_LINE`] or not UTF-8 is an error at that line.
    fn next_line(&mut self) -> Result<Option<&str>, Failure> {
        self.buffer.clear();
        let reader = match &mut self.source {
            Source::Csv(reader) => reader,
            Source::Parquet {
                file,
                next_group,
                rows,
                next_row,
            } => {
                while *next_row == rows.columns.first().map_or(0, |c| c.len()) {
                    if *next_group == file.groups() {
                        return Ok(None);
                    }
                    *rows = file.read_group(*next_group).map_err(|e| {
                        fail(format!(
                            "{}, row group {next_group}: {e}",
                            self.path.display()
                        ))
                    })?;
                    *next_group += 1;
                    *next_row = 0;
                }
                let mut line =
                    String::from_utf8(std::mem::take(&mut self.buffer)).unwrap_or_default();
                let written = csv_line(&mut line, rows, *next_row);
                *next_row += 1;
                self.line += 1;
                self.buffer = line.into_bytes();
                written.map_err(|e| self.at(e))?;
                return std::str::from_utf8(&self.buffer)
                    .map(Some)
                    .map_err(|e| self.at(e));
            }
        };
        let read = reader
            .take(MAX_LINE + 1)
            .read_until(b'\n', &mut self.buffer)
            .map_err(|e| fail(format!("cannot read {}: {e}", self.path.display())))?;
        if read == 0 {
            return Ok(None);
        }
        self.line += 1;
        if self.buffer.pop() != Some(b'\n') {
            return Err(if self.buffer.len() as u64 >= MAX_LINE {
                self.at(format!(
                    "the line is longer than {} MiB: this is not a sweep's shard",
                    MAX_LINE >> 20
                ))
            } else {
                self.at("the last line is cut short (no end of line): the shard was not written to the end; run it again")
            });
        }
        std::str::from_utf8(&self.buffer).map(Some).map_err(|e| {
            self.at(format!(
                "not UTF-8 text (byte {} of the line)",
                e.valid_up_to() + 1
            ))
        })
    }

    /// The next row, which must be case `k` with the swept values `case`: checked field by
    /// field against the sweep.
    fn next_case(
        &mut self,
        sweep: &Sweep,
        case: &[f64],
        k: usize,
    ) -> Result<(sulky_study::Row, &str), Failure> {
        let Some(row) = self.next_row(sweep)? else {
            return Err(self.short());
        };
        if row.index != k {
            // Every case of this shard before k has been read, in order.
            return Err(self.at(if row.index < k {
                format!("case {} appears twice", row.index)
            } else {
                format!(
                    "case {} where case {k} was due: the sweep writes its cases in order, so case {k} is missing or out of place; run the shard again",
                    row.index
                )
            }));
        }
        sulky_study::check_values(&row, sweep.names, case).map_err(|e| self.at(e))?;
        self.cases_read += 1;
        // The line's text, checked as UTF-8 when it was read.
        let text = std::str::from_utf8(&self.buffer).map_err(|e| self.at(e))?;
        Ok((row, text))
    }

    /// The next row, parsed, with an index that is a case of this shard; `None` at the end of
    /// the file.
    fn next_row(&mut self, sweep: &Sweep) -> Result<Option<sulky_study::Row>, Failure> {
        let Some(body) = self.next_line()? else {
            return Ok(None);
        };
        let row =
            sulky_study::parse_row(body, sweep.names, sweep.metrics).map_err(|e| self.at(e))?;
        if row.index >= sweep.total {
            return Err(self.at(sulky_study::RowError::OutsideSweep {
                index: row.index,
                cases: sweep.total,
            }));
        }
        if !self.shard.contains(row.index) {
            return Err(self.at(format!(
                "case {} does not belong to shard {} of {}",
                row.index, self.shard.index, self.shard.count
            )));
        }
        Ok(Some(row))
    }

    /// After the last case: nothing more in the file, and the manifest's count agrees.
    fn finish(&mut self, sweep: &Sweep) -> Result<(), Failure> {
        if let Some(row) = self.next_row(sweep)? {
            // All of this shard's cases have been read.
            return Err(self.at(format!("case {} appears twice", row.index)));
        }
        if self.manifest["cases_done"].as_u64() != Some(self.cases_read as u64) {
            return Err(self.short());
        }
        Ok(())
    }

    /// The shard holds fewer cases than it should (or its manifest says another count).
    fn short(&self) -> Failure {
        fail(format!(
            "{} holds {} cases where shard {} of {} has {} (its manifest says {}); run the shard again",
            self.path.display(),
            self.cases_read,
            self.shard.index,
            self.shard.count,
            self.cases_expected,
            self.manifest["cases_done"]
        ))
    }
}

/// Row `r` of a Parquet shard's row group as the sweep's CSV line (without its end): the
/// first column (the case index) as an integer, NaN (a failed case's metric) as an empty
/// field, other numbers in their shortest form, text quoted as the CSV quotes it. Text that
/// a sweep could not have written (a reason on more than one line, or with runs of spaces,
/// tabs or carriage returns) is an error.
fn csv_line(out: &mut String, rows: &Table, r: usize) -> Result<(), String> {
    for (c, column) in rows.columns.iter().enumerate() {
        if c > 0 {
            out.push(',');
        }
        match column {
            Values::Numbers(v) => {
                let x = v[r];
                if c == 0 && x.fract() == 0.0 && x.abs() < 9.0e15 {
                    let _ = sulky_expr::write_integer(out, x as i64);
                } else if !x.is_nan() {
                    let _ = sulky_expr::write_shortest(out, x);
                }
            }
            Values::Text(v) => {
                let text = &v[r];
                if text.split_whitespace().collect::<Vec<_>>().join(" ") != *text {
                    return Err(format!(
                        "the reason {text:?} is not on one line with single spaces, as a sweep writes its reasons"
                    ));
                }
                out.push_str(&sulky_study::table::csv_field(text));
            }
        }
    }
    Ok(())
}

/// The merged file as it is written: CSV streamed to its temporary file in blocks, Parquet a
/// row group at a time. NumPy and MATLAB formats gather the cases first, as the unsharded
/// sweep holds them (the swept values and metrics as doubles, the failures' reasons), and are
/// written by the same [`crate::binary::write_sweep`], so they are its bytes: an `.npy`'s
/// header states the width of the longest reason, known only at the end, and `.npz` and
/// `.mat` store column after column.
enum Merged<'a> {
    Csv {
        file: crate::output::Atomic,
        block: String,
    },
    Parquet {
        file: crate::output::Atomic,
        writer: crate::parquet::Writer,
        sweep: &'a Sweep<'a>,
        /// The row group being filled: index, swept values, metrics, error.
        group: Table,
    },
    Binary {
        file: crate::output::Atomic,
        format: crate::binary::Binary,
        grid: Grid,
        metrics: &'a [String],
        results: sulky_study::Results,
    },
}

/// The size of the blocks a CSV merge writes.
const BLOCK: usize = 1 << 20;

impl<'a> Merged<'a> {
    fn create(path: &Path, header: &str, sweep: &'a Sweep<'a>) -> Result<Merged<'a>, Failure> {
        let mut block = String::with_capacity(BLOCK + 4096);
        block.push_str(header);
        block.push('\n');
        Ok(match crate::binary::Binary::of(path) {
            None => Merged::Csv {
                file: crate::output::Atomic::create(path)?,
                block,
            },
            Some(crate::binary::Binary::Parquet) => {
                let names = crate::binary::sweep_names(sweep.names, sweep.metrics);
                let (writer, first) = crate::parquet::Writer::start_sweep(&names);
                let mut file = crate::output::Atomic::create(path)?;
                file.write_all(&first)?;
                Merged::Parquet {
                    file,
                    writer,
                    sweep,
                    group: crate::binary::sweep_table(names),
                }
            }
            Some(format) => Merged::Binary {
                file: crate::output::Atomic::create(path)?,
                format,
                grid: Grid {
                    names: sweep.names.to_vec(),
                    values: Vec::new(),
                },
                metrics: sweep.metrics,
                results: sulky_study::Results {
                    shard: Shard { index: 0, count: 1 },
                    width: sweep.metrics.len(),
                    values: Vec::new(),
                    errors: Vec::new(),
                },
            },
        })
    }

    /// Appends a checked row of a shard: `row` as read from `text`, its line.
    fn push(&mut self, row: &sulky_study::Row, text: &str) -> Result<(), Failure> {
        match self {
            Merged::Csv { file, block } => {
                block.push_str(text);
                block.push('\n');
                if block.len() >= BLOCK {
                    file.write_all(block.as_bytes())?;
                    block.clear();
                }
            }
            Merged::Binary { grid, results, .. } => {
                grid.values.extend_from_slice(&row.swept);
                match &row.metrics {
                    Ok(values) => results.values.extend_from_slice(values),
                    Err(why) => {
                        let r = results.len();
                        results.errors.push((r, why.clone()));
                        let width = results.width;
                        results.values.extend(std::iter::repeat_n(f64::NAN, width));
                    }
                }
            }
            Merged::Parquet {
                file,
                writer,
                sweep,
                group,
            } => {
                let metrics = row.metrics.as_deref().ok();
                let numbers = std::iter::once(row.index as f64)
                    .chain(row.swept.iter().copied())
                    .chain((0..sweep.metrics.len()).map(|m| metrics.map_or(f64::NAN, |v| v[m])));
                for (column, x) in group.columns.iter_mut().zip(numbers) {
                    if let Values::Numbers(v) = column {
                        v.push(x);
                    }
                }
                if let Some(Values::Text(v)) = group.columns.last_mut() {
                    v.push(row.metrics.as_ref().err().cloned().unwrap_or_default());
                }
                if group.columns[0].len() == crate::parquet::ROWS_PER_GROUP {
                    Self::flush(file, writer, group)?;
                }
            }
        }
        Ok(())
    }

    /// Writes the row group being filled and empties it.
    fn flush(
        file: &mut crate::output::Atomic,
        writer: &mut crate::parquet::Writer,
        group: &mut Table,
    ) -> Result<(), Failure> {
        let rows = group.columns[0].len();
        let mut bytes = Vec::new();
        writer
            .group(group, 0..rows, &mut bytes)
            .map_err(|e| fail(format!("cannot write the merged file: {e}")))?;
        file.write_all(&bytes)?;
        for column in &mut group.columns {
            match column {
                Values::Numbers(v) => v.clear(),
                Values::Text(v) => v.clear(),
            }
        }
        Ok(())
    }

    fn commit(self) -> Result<(), Failure> {
        match self {
            Merged::Csv { mut file, block } => {
                file.write_all(block.as_bytes())?;
                file.commit()
            }
            Merged::Parquet {
                mut file,
                mut writer,
                mut group,
                ..
            } => {
                // The last, partial group (or the only one, empty, of a sweep without cases).
                if group.columns[0].len() > 0 || writer.is_empty() {
                    Self::flush(&mut file, &mut writer, &mut group)?;
                }
                let tail = writer
                    .finish()
                    .map_err(|e| fail(format!("cannot write the merged file: {e}")))?;
                file.write_all(&tail)?;
                file.commit()
            }
            Merged::Binary {
                mut file,
                format,
                grid,
                metrics,
                results,
            } => {
                crate::binary::write_sweep(&mut file, format, &grid, metrics, &results)?;
                file.commit()
            }
        }
    }
}
