//! `sulky sweep`: parameter sweeps, sharded across machines if need be (`merge_cmd.rs` joins
//! the shards).

use std::collections::HashMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde_json::{Value, json};
use sulky_mech::derive;
use sulky_study::{Evaluator, Grid, Metric, Range, Results, Shard};

use crate::Failure;
use crate::args::{Format, SweepArgs};
use crate::binary::Binary;
use crate::sweep_plot::{heat_map, quantity_dims};

pub(crate) fn fail(message: impl std::fmt::Display) -> Failure {
    Failure::error(format!("error: {message}"))
}

/// A range or bound that cannot be read, named by the flag that gave it.
pub(crate) fn fail_vary(e: impl std::fmt::Display) -> Failure {
    fail(format!("--vary {e}"))
}

impl From<sulky_study::RangeError> for Failure {
    fn from(e: sulky_study::RangeError) -> Failure {
        fail_vary(e)
    }
}

/// Each range read under the rule for values on the command line (a value of another dimension
/// than its parameter's is a usage error, exit 2); the notes of what was assumed.
pub(crate) fn read_units(
    ranges: &mut [Range],
    model: &sulky_model::Model,
) -> Result<Vec<String>, Failure> {
    let mut notes = Vec::new();
    for r in ranges {
        let read = r.read_units(model).map_err(|e| Failure {
            code: crate::output::EXIT_USAGE,
            message: format!("error: --vary {e}"),
        })?;
        notes.extend(read.into_iter().map(|n| format!("--vary {n}")));
    }
    Ok(notes)
}

/// `--shard`: a value that cannot be read is a usage error (exit 2), before any work.
fn shard(args: &SweepArgs) -> Result<Shard, Failure> {
    let usage = |message: String| Failure {
        code: crate::output::EXIT_USAGE,
        message: format!("error: {message}"),
    };
    match args.shard.as_deref() {
        None => Ok(Shard::ALL),
        Some("auto") => {
            Shard::from_environment(&|k| std::env::var(k).ok(), args.shards).map_err(|e| {
                usage(format!(
                    "--shard auto: {e}; give the number of shards with --shards N"
                ))
            })
        }
        Some(s) => Shard::parse(s).map_err(|e| usage(format!("--shard {e}"))),
    }
}

pub(crate) fn sweep(args: &SweepArgs) -> Result<(), Failure> {
    crate::output::refuse_overwriting_inputs(
        &[
            ("-o", args.output.as_deref()),
            ("--plot", args.plot.as_deref()),
        ],
        &[&args.model],
    )?;
    let model = crate::model_cmd::load(&args.model, &args.set, crate::EXIT_ERROR)?;
    let mut ranges: Vec<Range> = args
        .vary
        .iter()
        .map(|v| Range::parse(v))
        .collect::<Result<_, _>>()
        .map_err(fail_vary)?;
    for note in read_units(&mut ranges, &model)? {
        eprintln!("note: {note}");
    }
    let metrics: Vec<Metric> = args
        .metric
        .iter()
        .map(|m| Metric::parse(m))
        .collect::<Result<_, _>>()
        .map_err(|e| fail(crate::flags::setup(&e, "--metric")))?;
    if metrics.is_empty() {
        return Err(fail(
            "give at least one --metric, such as 'amplitude(theta)' or 'peak(abs(theta))'",
        ));
    }
    let shard = shard(args)?;
    if shard.count > 1 && args.output.is_none() {
        return Err(fail(
            "a shard writes its rows and manifest to a file: give -o FILE",
        ));
    }
    let grid = expand(&model, &ranges)?;
    let time_domain = metrics
        .iter()
        .any(|m| m.parts.iter().any(|p| p.is_time_domain()));
    let default_t_end = if time_domain { None } else { Some(1.0) };
    let settings = crate::simulate_cmd::settings(&model, &args.solver, default_t_end)?;
    let mut eqs = derive(&model).map_err(|d| Failure::error(model.source.render(&d)))?;
    // The dimensions of the plotted metric's quantities (`force(tyre)`), for its colour bar:
    // read now, while the equations are free to lend.
    let quantity_dims = match (&args.plot, metrics.first()) {
        (Some(_), Some(metric)) => quantity_dims(&model, &mut eqs, metric),
        _ => HashMap::new(),
    };
    let mut evaluator = Evaluator::new(
        &model,
        &mut eqs,
        &grid.names,
        &metrics,
        settings,
        args.settle,
    )
    .map_err(|e| fail(crate::flags::setup(&e, "--metric")))?;
    let path = evaluator.path_description();
    let names: Vec<String> = metrics.iter().map(|m| m.text.clone()).collect();
    let definition = definition(args);
    let fingerprints = Fingerprints {
        model: sulky_study::fingerprint(&model.source.text),
        sweep: sulky_study::fingerprint(&definition),
        shard,
    };

    let total = shard.cases_of(grid.len());
    let mut results = Results {
        shard,
        width: evaluator.width(),
        values: Vec::with_capacity(total * evaluator.width()),
        errors: Vec::new(),
    };
    let header = sulky_study::table::header(&grid.names, &names);
    // Rows go out as the blocks finish, in case order: into FILE.partial, checkpointed, when
    // a file is given; to stdout otherwise.
    let mut partial = match &args.output {
        Some(p) => Some(Partial::start(
            p,
            &header,
            &fingerprints,
            args.resume,
            &grid,
            &names,
            &mut results,
        )?),
        None => {
            crate::outln!("{header}");
            None
        }
    };
    let resumed = results.len();
    // A binary output is written from `results` at the end (block by block or column by
    // column: `binary::write_sweep`), so its rows go into the CSV data
    // file only when a checkpoint is due (for `--resume` after a kill) and when the sweep
    // fails, not block by block: a sweep done within a second writes no text at all.
    let deferred = args
        .output
        .as_deref()
        .is_some_and(|p| crate::binary::Binary::of(p).is_some());
    let mut in_data = resumed;
    let bar = indicatif::ProgressBar::new(total as u64);
    if !std::io::stderr().is_terminal() {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    let started = Instant::now();
    let mut write_s = 0.0;
    let run = sulky_study::run_blocks(
        &grid,
        shard,
        &evaluator,
        usize::from(args.jobs),
        resumed,
        &|d| bar.set_position(d as u64),
        &mut |block| {
            let failed_before = results.errors.len();
            results.extend(&block);
            for (_, e) in &mut results.errors[failed_before..] {
                *e = crate::flags::in_flags(e);
            }
            let written = Instant::now();
            if deferred {
                let outcome = match partial.as_mut() {
                    Some(p) if p.checkpoint_due() => {
                        let text = results.csv_rows(&grid, in_data..results.len());
                        in_data = results.len();
                        p.append(&text, results.len()).map_err(|f| f.message)
                    }
                    _ => Ok(()),
                };
                write_s += written.elapsed().as_secs_f64();
                return outcome;
            }
            let rows = block.first..block.first + block.values.len() / block.width.max(1);
            let text = results.csv_rows(&grid, rows);
            let outcome = match partial.as_mut() {
                Some(p) => p.append(&text, results.len()).map_err(|f| f.message),
                None => {
                    crate::out!("{text}");
                    Ok(())
                }
            };
            write_s += written.elapsed().as_secs_f64();
            outcome
        },
    );
    bar.finish_and_clear();
    if let Err(e) = run {
        // The rows a binary output held back are kept for `--resume` as the others are.
        if let Some(p) = partial.as_mut()
            && in_data < results.len()
        {
            let text = results.csv_rows(&grid, in_data..results.len());
            p.append(&text, results.len())?;
            p.save_checkpoint(results.len())?;
        }
        let kept = match &partial {
            Some(p) => format!(
                "\n  = note: the {} cases done are kept in {}; `--resume` continues from there",
                results.len(),
                p.data.display()
            ),
            None => String::new(),
        };
        return Err(fail(format!("{e}{kept}")));
    }
    let compute_s = started.elapsed().as_secs_f64() - write_s;

    let mut files = Vec::new();
    let finishing = Instant::now();
    if let (Some(p), Some(out)) = (partial.take(), &args.output) {
        let write_binary = |file: &mut crate::output::Atomic, format| {
            crate::binary::write_sweep(file, format, &grid, &names, &results)
        };
        p.finish(crate::binary::Binary::of(out).map(|format| (format, &write_binary as _)))?;
        files.push(out.display().to_string());
        if shard.count > 1 || args.shard.is_some() {
            let m = manifest(
                &model,
                args,
                &definition,
                &grid,
                &names,
                shard,
                results.len(),
            );
            let mp = manifest_path(out);
            write(&mp, &format!("{m:#}\n"))?;
            files.push(mp.display().to_string());
        }
    }
    if let Some(plot) = &args.plot {
        let quantity = |t: &str| quantity_dims.get(t).copied();
        heat_map(plot, &model, &grid, &metrics[0], &quantity, &results)?;
        files.push(plot.display().to_string());
    }
    write_s += finishing.elapsed().as_secs_f64();

    let first_failure = results.errors.first().map(|(r, e)| (results.index(*r), e));
    let extremes = sulky_study::extremes(&names, &results);
    let at = |k: usize| -> Value {
        grid.names
            .iter()
            .zip(grid.case(k))
            .map(|(n, v)| (n.clone(), json!(v)))
            .collect::<serde_json::Map<_, _>>()
            .into()
    };
    let summary = json!({
        "model": model.name,
        "cases": results.len(),
        "cases_total": grid.len(),
        "resumed_from": resumed,
        "shard": format!("{}/{}", shard.index, shard.count),
        "path": path,
        "compute_s": compute_s,
        "write_s": write_s,
        "failed": results.errors.len(),
        "first_failure": first_failure.map(|(k, e)| json!({"index": k, "at": at(k), "error": e})),
        "metrics": extremes.iter().map(|e| json!({
            "metric": e.metric,
            "min": e.min.map(|(v, k)| json!({"value": v, "index": k, "at": at(k)})),
            "max": e.max.map(|(v, k)| json!({"value": v, "index": k, "at": at(k)})),
        })).collect::<Vec<_>>(),
        "files": files,
    });
    let text = match args.format {
        Format::Json => format!("{summary}\n"),
        _ => summary_text(&summary),
    };
    // Data owns stdout when no file was given; the summary then goes to stderr.
    if args.output.is_some() {
        crate::out!("{text}");
    } else {
        eprint!("{text}");
    }
    if !results.is_empty() && results.errors.len() == results.len() {
        let why = first_failure.map_or(String::new(), |(_, e)| e.clone());
        return Err(Failure {
            code: crate::simulate_cmd::EXIT_SOLVER,
            message: format!(
                "error: every one of the {} cases failed; the first: {why}",
                results.len()
            ),
        });
    }
    Ok(())
}

/// The cases of `ranges` (counted first: a sweep too large to run is refused at once).
pub(crate) fn expand(model: &sulky_model::Model, ranges: &[Range]) -> Result<Grid, Failure> {
    let params = |n: &str| model.parameter(n).map(|p| p.value);
    Grid::expand(ranges, &params, model.units.resolver()).map_err(fail_vary)
}

/// What identifies a sweep's rows: its model, its definition and its shard.
struct Fingerprints {
    model: String,
    sweep: String,
    shard: Shard,
}

/// A sweep's CSV being written as FILE.partial, with a checkpoint FILE.partial.json (the rows
/// and bytes the data file holds, synced) at most once a second; renamed to FILE when done.
struct Partial {
    out: PathBuf,
    data: PathBuf,
    checkpoint: PathBuf,
    file: std::fs::File,
    bytes: u64,
    identity: Value,
    last_checkpoint: Instant,
}

impl Partial {
    /// Starts FILE.partial with the header, or, resuming, reopens it at its checkpoint (the
    /// rows after it, perhaps torn by a kill, are dropped) and reads its rows back into
    /// `results`, each checked against the sweep.
    fn start(
        out: &Path,
        header: &str,
        fp: &Fingerprints,
        resume: bool,
        grid: &Grid,
        metrics: &[String],
        results: &mut Results,
    ) -> Result<Partial, Failure> {
        let data = suffixed(out, ".partial");
        let checkpoint = suffixed(out, ".partial.json");
        let identity = json!({
            "format": "sulky-sweep-checkpoint",
            "model_hash": fp.model,
            "sweep_hash": fp.sweep,
            "shard": {"index": fp.shard.index, "count": fp.shard.count},
        });
        let io =
            |what: &Path, e: std::io::Error| fail(format!("cannot write {}: {e}", what.display()));
        let saved = if resume {
            Partial::saved(&data, &checkpoint, &identity)?
        } else {
            if data.exists() {
                eprintln!(
                    "note: {} is left from an interrupted run of a sweep and is replaced; give --resume to continue one",
                    data.display()
                );
            }
            None
        };
        let Some((rows, bytes)) = saved else {
            let mut file = std::fs::File::create(&data).map_err(|e| io(&data, e))?;
            let line = format!("{header}\n");
            std::io::Write::write_all(&mut file, line.as_bytes()).map_err(|e| io(&data, e))?;
            let mut p = Partial {
                out: out.to_path_buf(),
                data,
                checkpoint,
                file,
                bytes: line.len() as u64,
                identity,
                last_checkpoint: Instant::now(),
            };
            p.save_checkpoint(0)?;
            return Ok(p);
        };
        // Resume: the data file up to the checkpoint, every row checked.
        let file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .open(&data)
            .map_err(|e| io(&data, e))?;
        file.set_len(bytes).map_err(|e| io(&data, e))?;
        let text = std::fs::read_to_string(&data)
            .map_err(|e| fail(format!("cannot read {}: {e}", data.display())))?;
        let mut lines = text.lines();
        if lines.next() != Some(header) {
            return Err(fail(format!(
                "{} has another header than this sweep's; it cannot be resumed",
                data.display()
            )));
        }
        for (r, line) in lines.enumerate() {
            let at = |e: String| fail(format!("{}:{}: {e}", data.display(), r + 2));
            let row = sulky_study::parse_row(line, &grid.names, metrics)
                .map_err(|e| at(e.to_string()))?;
            sulky_study::check_row(&row, grid).map_err(|e| at(e.to_string()))?;
            if row.index != results.index(r) {
                return Err(at(format!(
                    "case {} where the shard's row {r} is case {}",
                    row.index,
                    results.index(r)
                )));
            }
            match row.metrics {
                Ok(v) => results.values.extend(v),
                Err(e) => {
                    results
                        .values
                        .extend(std::iter::repeat_n(f64::NAN, results.width));
                    results.errors.push((r, e));
                }
            }
        }
        if results.len() != rows {
            return Err(fail(format!(
                "{} holds {} rows where its checkpoint says {rows}",
                data.display(),
                results.len()
            )));
        }
        let mut file = file;
        std::io::Seek::seek(&mut file, std::io::SeekFrom::End(0)).map_err(|e| io(&data, e))?;
        eprintln!("note: resuming after {rows} cases from {}", data.display());
        Ok(Partial {
            out: out.to_path_buf(),
            data,
            checkpoint,
            file,
            bytes,
            identity,
            last_checkpoint: Instant::now(),
        })
    }

    /// The (rows, bytes) of the checkpoint of an interrupted run of this very sweep; None when
    /// there is nothing to resume.
    fn saved(
        data: &Path,
        checkpoint: &Path,
        identity: &Value,
    ) -> Result<Option<(usize, u64)>, Failure> {
        let Ok(text) = std::fs::read_to_string(checkpoint) else {
            eprintln!(
                "note: no checkpoint at {}: nothing to resume, starting from the first case",
                checkpoint.display()
            );
            return Ok(None);
        };
        let c: Value = serde_json::from_str(&text)
            .map_err(|e| fail(format!("{} is not a checkpoint: {e}", checkpoint.display())))?;
        for key in ["format", "model_hash", "sweep_hash", "shard"] {
            if c[key] != identity[key] {
                return Err(fail(format!(
                    "{} belongs to another sweep (its {key} is {} where this one's is {}); run without --resume to start over",
                    checkpoint.display(),
                    c[key],
                    identity[key]
                )));
            }
        }
        let (Some(rows), Some(bytes)) = (c["rows"].as_u64(), c["bytes"].as_u64()) else {
            return Err(fail(format!(
                "{} has no rows and bytes",
                checkpoint.display()
            )));
        };
        let length = std::fs::metadata(data).map(|m| m.len()).unwrap_or(0);
        if length < bytes {
            return Err(fail(format!(
                "{} holds {length} bytes where its checkpoint says {bytes}: it was cut short; run without --resume to start over",
                data.display()
            )));
        }
        Ok(Some((rows as usize, bytes)))
    }

    /// Appends rows (`rows` in all now) and checkpoints when a second has passed.
    fn append(&mut self, text: &str, rows: usize) -> Result<(), Failure> {
        std::io::Write::write_all(&mut self.file, text.as_bytes())
            .map_err(|e| fail(format!("cannot write {}: {e}", self.data.display())))?;
        self.bytes += text.len() as u64;
        if self.checkpoint_due() {
            self.save_checkpoint(rows)?;
        }
        Ok(())
    }

    /// Whether a second has passed since the last checkpoint.
    fn checkpoint_due(&self) -> bool {
        self.last_checkpoint.elapsed().as_secs_f64() >= 1.0
    }

    /// Syncs the data and records how much of it is complete.
    fn save_checkpoint(&mut self, rows: usize) -> Result<(), Failure> {
        self.file
            .sync_data()
            .map_err(|e| fail(format!("cannot write {}: {e}", self.data.display())))?;
        let mut c = self.identity.clone();
        c["rows"] = json!(rows);
        c["bytes"] = json!(self.bytes);
        write(&self.checkpoint, &format!("{c:#}\n"))?;
        self.last_checkpoint = Instant::now();
        Ok(())
    }

    /// Syncs the data, renames it to the final name (or writes the rows there instead in the
    /// binary format that the name's extension asks for, with `binary`'s writer: the data and
    /// checkpoint are CSV either way, so that `--resume` reads them) and removes the
    /// checkpoint.
    fn finish(self, binary: Option<(Binary, &BinaryWriter)>) -> Result<(), Failure> {
        self.file
            .sync_all()
            .map_err(|e| fail(format!("cannot write {}: {e}", self.data.display())))?;
        if let Some((format, write)) = binary {
            let mut file = crate::output::Atomic::create(&self.out)?;
            write(&mut file, format)?;
            file.commit()?;
            let _ = std::fs::remove_file(&self.data);
        } else {
            std::fs::rename(&self.data, &self.out)
                .map_err(|e| fail(format!("cannot write {}: {e}", self.out.display())))?;
        }
        let _ = std::fs::remove_file(&self.checkpoint);
        Ok(())
    }
}

/// Writes a sweep's rows to a file in a binary format.
type BinaryWriter<'a> = dyn Fn(&mut crate::output::Atomic, Binary) -> Result<(), Failure> + 'a;

/// `path` with `suffix` appended to its file name.
fn suffixed(path: &Path, suffix: &str) -> PathBuf {
    let mut s = path.as_os_str().to_owned();
    s.push(suffix);
    PathBuf::from(s)
}

fn summary_text(s: &Value) -> String {
    let mut out = format!(
        "sweep of {}: {} cases ({} of {} in shard {}), {}; compute {:.3} s, write {:.3} s\n",
        s["model"].as_str().unwrap_or(""),
        s["cases"],
        s["cases"],
        s["cases_total"],
        s["shard"].as_str().unwrap_or(""),
        s["path"].as_str().unwrap_or(""),
        s["compute_s"].as_f64().unwrap_or(0.0),
        s["write_s"].as_f64().unwrap_or(0.0),
    );
    if let Some(m) = s["metrics"].as_array() {
        for e in m {
            for which in ["min", "max"] {
                if let Some(v) = e[which].as_object() {
                    out.push_str(&format!(
                        "  {which} {} = {} at {}\n",
                        e["metric"].as_str().unwrap_or(""),
                        v["value"],
                        v["at"]
                    ));
                }
            }
        }
    }
    if s["failed"].as_u64().unwrap_or(0) > 0 {
        out.push_str(&format!(
            "  {} cases failed; the first: {}\n",
            s["failed"], s["first_failure"]
        ));
    }
    out
}

pub(crate) fn write(path: &Path, text: &str) -> Result<(), Failure> {
    crate::output::write_atomic(path, text.as_bytes())
}

pub(crate) fn manifest_path(csv: &Path) -> PathBuf {
    suffixed(csv, ".manifest.json")
}

/// Everything that defines a sweep's rows besides the model, as canonical JSON text (keys
/// sorted): its fingerprint is the `sweep_hash` of manifests and checkpoints, and `merge`
/// reads the ranges back from it.
fn definition(args: &SweepArgs) -> String {
    json!({
        "vary": args.vary,
        "metric": args.metric,
        "set": args.set,
        "t_end": args.solver.t_end,
        "output_step": args.solver.output_step,
        "settle": args.settle,
        "method": args.solver.method,
        "dt": args.solver.dt,
        "rtol": args.solver.rtol,
        "atol": args.solver.atol,
    })
    .to_string()
}

/// What a shard did, with what `merge` needs to check every row against the sweep: the model's
/// text, the sweep's definition and their fingerprints.
fn manifest(
    model: &sulky_model::Model,
    args: &SweepArgs,
    definition: &str,
    grid: &Grid,
    metrics: &[String],
    shard: Shard,
    done: usize,
) -> Value {
    let parsed: Value = serde_json::from_str(definition).unwrap_or(Value::Null);
    json!({
        "format": MANIFEST_FORMAT,
        "version": MANIFEST_VERSION,
        "model": model.name,
        "model_file": args.model.display().to_string(),
        "model_text": model.source.text,
        "definition": parsed,
        "model_hash": sulky_study::fingerprint(&model.source.text),
        "sweep_hash": sulky_study::fingerprint(definition),
        "shard": {"index": shard.index, "count": shard.count},
        "cases_total": grid.len(),
        "cases_done": done,
        "names": grid.names,
        "metrics": metrics,
    })
}

/// What a manifest says it is.
pub(crate) const MANIFEST_FORMAT: &str = "sulky-sweep-manifest";
/// The manifest layout this version writes and reads.
pub(crate) const MANIFEST_VERSION: u64 = 2;
