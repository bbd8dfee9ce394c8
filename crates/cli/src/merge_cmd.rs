//! `sulky merge`: the shards of a sweep joined into one file, after checking every manifest
//! against its own model text and definition and every row against the sweep it claims.

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};

use serde_json::Value;
use sulky_study::{Grid, Range, Shard};

use crate::Failure;
use crate::args::{Format, MergeArgs};
use crate::sweep_cmd::{MANIFEST_FORMAT, MANIFEST_VERSION, fail, manifest_path};

pub(crate) fn merge(args: &MergeArgs) -> Result<(), Failure> {
    if args.parts.is_empty() {
        return Err(fail("give the shard files to merge"));
    }
    if let Some(part) = args
        .parts
        .iter()
        .find(|p| crate::binary::Binary::of(p).is_some())
    {
        return Err(fail(format!(
            "{} is a binary file: merge reads the shards' CSV, whose rows it checks case by case\n  = help: run the shards with `-o NAME.csv`; the merged result may be .npy, .npz or .mat (`-o sweep.npz`)",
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
    let mut out = Merged::create(&args.output, &header)?;
    let mut k = 0usize;
    Grid::walk(&ranges, &parameters, units, &mut |case: &[f64]| {
        let body = readers[k % count].next_case(&sweep, case, k)?;
        out.push(body)?;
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

/// One shard being read row by row.
struct ShardReader<'a> {
    path: &'a Path,
    reader: BufReader<std::fs::File>,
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
        let (file, _) = sulky_model::open_regular(path).map_err(|e| {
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
        let mut reader = ShardReader {
            path,
            reader: BufReader::with_capacity(1 << 16, file),
            shard,
            manifest,
            line: 0,
            cases_read: 0,
            cases_expected: shard.cases_of(total),
            buffer: Vec::new(),
        };
        match reader.next_line()?.map(str::to_owned) {
            Some(h) if h.trim_end_matches('\r') == header => Ok(reader),
            Some(h) => Err(reader.at(format!(
                "the header is `{}` where the sweep's is `{header}`",
                h.trim_end()
            ))),
            None => Err(fail(format!("{} is empty", path.display()))),
        }
    }

    /// An error at the line last read.
    fn at(&self, e: impl std::fmt::Display) -> Failure {
        fail(format!("{}:{}: {e}", self.path.display(), self.line))
    }

    /// The next line without its end, or `None` at the end of the file; a line without an
    /// end, longer than [`MAX_LINE`] or not UTF-8 is an error at that line.
    fn next_line(&mut self) -> Result<Option<&str>, Failure> {
        self.buffer.clear();
        let read = (&mut self.reader)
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
    fn next_case(&mut self, sweep: &Sweep, case: &[f64], k: usize) -> Result<&str, Failure> {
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
        std::str::from_utf8(&self.buffer).map_err(|e| self.at(e))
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

/// The merged file as it is written: CSV streamed to its temporary file in blocks; a binary
/// format gathered whole first (its header states the row count, and MAT files store column
/// after column).
enum Merged {
    Csv {
        file: crate::output::Atomic,
        block: String,
    },
    Binary {
        path: PathBuf,
        text: String,
    },
}

/// The size of the blocks a CSV merge writes.
const BLOCK: usize = 1 << 20;

impl Merged {
    fn create(path: &Path, header: &str) -> Result<Merged, Failure> {
        let mut block = String::with_capacity(BLOCK + 4096);
        block.push_str(header);
        block.push('\n');
        Ok(if crate::binary::Binary::of(path).is_some() {
            Merged::Binary {
                path: path.to_path_buf(),
                text: block,
            }
        } else {
            Merged::Csv {
                file: crate::output::Atomic::create(path)?,
                block,
            }
        })
    }

    fn push(&mut self, row: &str) -> Result<(), Failure> {
        let (Merged::Csv { block: text, .. } | Merged::Binary { text, .. }) = self;
        text.push_str(row);
        text.push('\n');
        if let Merged::Csv { file, block } = self
            && block.len() >= BLOCK
        {
            file.write_all(block.as_bytes())?;
            block.clear();
        }
        Ok(())
    }

    fn commit(self) -> Result<(), Failure> {
        match self {
            Merged::Csv { mut file, block } => {
                file.write_all(block.as_bytes())?;
                file.commit()
            }
            Merged::Binary { path, text } => crate::binary::write_csv_or_binary(&path, &text),
        }
    }
}
