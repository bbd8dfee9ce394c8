//! `sulky merge`: the shards of a sweep joined into one file, after checking every manifest
//! against its own model text and definition and every row against the sweep it claims.

use std::path::{Path, PathBuf};

use serde_json::Value;
use sulky_study::{Grid, Range, Shard};

use crate::Failure;
use crate::args::{Format, MergeArgs};
use crate::sweep_cmd::{MANIFEST_FORMAT, MANIFEST_VERSION, expand, fail, manifest_path};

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
    let grid = grid_of(&shards[0].0, reference)?;
    let total = grid.len();
    let names = strings(&reference["names"]);
    let metrics = strings(&reference["metrics"]);
    if names != grid.names {
        return Err(fail(format!(
            "{}: the manifest names the swept parameters {names:?}, its definition {:?}",
            manifest_path(&shards[0].0).display(),
            grid.names
        )));
    }
    let count = reference["shard"]["count"].as_u64().unwrap_or(0) as usize;
    let header = sulky_study::table::header(&grid.names, &metrics);
    let mut rows: Vec<Option<String>> = Vec::new();
    rows.resize(total, None);
    let mut seen_shards = vec![None::<&Path>; count];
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
        let shard = Shard { index, count };
        if index >= count {
            return Err(fail(format!(
                "{}: shard {index} of {count} does not exist",
                mp.display()
            )));
        }
        if let Some(other) = seen_shards[index] {
            return Err(fail(format!(
                "{} and {} are both shard {index} of {count}; was a shard given twice?",
                other.display(),
                part.display()
            )));
        }
        seen_shards[index] = Some(part);
        let text = crate::model_cmd::read_limited(part, crate::model_cmd::MAX_INPUT_DEFAULT)?;
        let mut lines = text.split_inclusive('\n').enumerate();
        match lines.next() {
            Some((_, h)) if h.trim_end_matches(['\n', '\r']) == header => {}
            Some((_, h)) => {
                return Err(fail(format!(
                    "{}:1: the header is `{}` where the sweep's is `{header}`",
                    part.display(),
                    h.trim_end()
                )));
            }
            None => return Err(fail(format!("{} is empty", part.display()))),
        }
        let mut done = 0usize;
        for (k, line) in lines {
            let at = |e: String| fail(format!("{}:{}: {e}", part.display(), k + 1));
            let Some(body) = line.strip_suffix('\n') else {
                return Err(at(
                    "the last line is cut short (no end of line): the shard was not written to the end; run it again".into(),
                ));
            };
            let row = sulky_study::parse_row(body, &grid.names, &metrics)
                .map_err(|e| at(e.to_string()))?;
            sulky_study::check_row(&row, &grid).map_err(|e| at(e.to_string()))?;
            if !shard.contains(row.index) {
                return Err(at(format!(
                    "case {} does not belong to shard {index} of {count}",
                    row.index
                )));
            }
            if rows[row.index].is_some() {
                return Err(at(format!("case {} appears twice", row.index)));
            }
            rows[row.index] = Some(body.to_string());
            done += 1;
        }
        let expected = shard.cases_of(total);
        if done != expected || m["cases_done"].as_u64() != Some(done as u64) {
            return Err(fail(format!(
                "{} holds {done} cases where shard {index} of {count} has {expected} (its manifest says {}); run the shard again",
                part.display(),
                m["cases_done"]
            )));
        }
    }
    let missing: Vec<usize> = (0..count).filter(|&i| seen_shards[i].is_none()).collect();
    if !missing.is_empty() {
        let cases = total - rows.iter().filter(|r| r.is_some()).count();
        return Err(fail(format!(
            "{cases} of {total} cases are missing: shards {missing:?} of {count} were not given; run the shards that hold them"
        )));
    }
    let mut out = header;
    out.push('\n');
    for line in rows.iter().flatten() {
        out.push_str(line);
        out.push('\n');
    }
    crate::binary::write_csv_or_binary(&args.output, &out)?;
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

/// The sweep's cases from a manifest's model text and definition.
fn grid_of(part: &Path, m: &Value) -> Result<Grid, Failure> {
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
    expand(&model, &ranges)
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
