//! `sulky sweep` and `sulky merge`: parameter sweeps, sharded across machines if need be.

use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde_json::{Value, json};
use sulky_mech::derive;
use sulky_study::{Evaluator, Grid, Metric, Range, Results, Shard};

use crate::Failure;
use crate::args::{Format, MergeArgs, SweepArgs};

fn fail(message: impl std::fmt::Display) -> Failure {
    Failure::error(format!("error: {message}"))
}

fn shard(args: &SweepArgs) -> Result<Shard, Failure> {
    match args.shard.as_deref() {
        None => Ok(Shard::ALL),
        Some("auto") => {
            Shard::from_environment(&|k| std::env::var(k).ok(), args.shards).map_err(fail)
        }
        Some(s) => Shard::parse(s).map_err(fail),
    }
}

pub(crate) fn sweep(args: &SweepArgs) -> Result<(), Failure> {
    let model = crate::model_cmd::load(&args.model, &args.set, crate::EXIT_ERROR)?;
    let ranges: Vec<Range> = args
        .vary
        .iter()
        .map(|v| Range::parse(v))
        .collect::<Result<_, _>>()
        .map_err(fail)?;
    let metrics: Vec<Metric> = args
        .metric
        .iter()
        .map(|m| Metric::parse(m))
        .collect::<Result<_, _>>()
        .map_err(fail)?;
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
    let params = |n: &str| model.parameter(n).map(|p| p.value);
    let units: &dyn sulky_expr::UnitResolver = match model.units {
        sulky_model::UnitSystem::Si => &sulky_units::SiUnits,
        sulky_model::UnitSystem::None => &sulky_expr::NoUnits,
    };
    let grid = Grid::expand(&ranges, &params, units).map_err(fail)?;
    let time_domain = metrics
        .iter()
        .any(|m| m.parts.iter().any(|p| p.is_time_domain()));
    let default_t_end = if time_domain { None } else { Some(1.0) };
    let settings = crate::simulate_cmd::settings(&model, &args.solver, default_t_end)?;
    let mut eqs = derive(&model).map_err(|d| Failure::error(model.source.render(&d)))?;
    let mut evaluator = Evaluator::new(
        &model,
        &mut eqs,
        &grid.names,
        &metrics,
        settings,
        args.settle,
    )
    .map_err(fail)?;
    let path = evaluator.path_description();

    let total = (0..grid.len()).filter(|&k| shard.contains(k)).count();
    let bar = indicatif::ProgressBar::new(total as u64);
    if !std::io::stderr().is_terminal() {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    let started = Instant::now();
    let results = sulky_study::run(&grid, shard, &evaluator, args.jobs, &|d| {
        bar.set_position(d as u64);
    })
    .map_err(fail)?;
    bar.finish_and_clear();
    let compute_s = started.elapsed().as_secs_f64();

    let names: Vec<String> = metrics.iter().map(|m| m.text.clone()).collect();
    let written = Instant::now();
    let csv = sulky_study::csv(&grid, &names, &results);
    let mut files = Vec::new();
    match &args.output {
        Some(p) => {
            write(p, &csv)?;
            files.push(p.display().to_string());
            if shard.count > 1 || args.shard.is_some() {
                let m = manifest(
                    &model.source.text,
                    args,
                    &grid,
                    &names,
                    shard,
                    results.len(),
                );
                let mp = manifest_path(p);
                write(&mp, &format!("{m:#}\n"))?;
                files.push(mp.display().to_string());
            }
        }
        None => crate::out!("{csv}"),
    }
    if let Some(plot) = &args.plot {
        heat_map(plot, &model.name, &grid, &names, &results)?;
        files.push(plot.display().to_string());
    }
    let write_s = written.elapsed().as_secs_f64();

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
    Ok(())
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

fn write(path: &Path, text: &str) -> Result<(), Failure> {
    std::fs::write(path, text).map_err(|e| fail(format!("cannot write {}: {e}", path.display())))
}

fn manifest_path(csv: &Path) -> PathBuf {
    let mut s = csv.as_os_str().to_owned();
    s.push(".manifest.json");
    PathBuf::from(s)
}

/// What a shard did, and fingerprints that tell whether shards belong together.
fn manifest(
    model_text: &str,
    args: &SweepArgs,
    grid: &Grid,
    metrics: &[String],
    shard: Shard,
    done: usize,
) -> Value {
    let definition = format!(
        "vary {:?} metric {:?} set {:?} t-end {:?} output-step {:?} settle {} method {:?} dt {:?} rtol {:?} atol {:?}",
        args.vary,
        args.metric,
        args.set,
        args.solver.t_end,
        args.solver.output_step,
        args.settle,
        args.solver.method,
        args.solver.dt,
        args.solver.rtol,
        args.solver.atol
    );
    json!({
        "model_hash": sulky_study::fingerprint(model_text),
        "sweep_hash": sulky_study::fingerprint(&definition),
        "shard": {"index": shard.index, "count": shard.count},
        "cases_total": grid.len(),
        "cases_done": done,
        "names": grid.names,
        "metrics": metrics,
    })
}

fn heat_map(
    path: &Path,
    title: &str,
    grid: &Grid,
    metrics: &[String],
    results: &Results,
) -> Result<(), Failure> {
    if grid.names.len() != 2 {
        return Err(fail("--plot draws a heat map of two swept parameters"));
    }
    if results.len() != grid.len() {
        return Err(fail(
            "--plot needs the whole sweep (merge the shards first)",
        ));
    }
    // Outer values in order, each with its run of inner values.
    let mut outer: Vec<f64> = Vec::new();
    let mut inner: Vec<Vec<f64>> = Vec::new();
    for k in 0..grid.len() {
        let c = grid.case(k);
        if outer.last().is_none_or(|&o| o.to_bits() != c[0].to_bits()) {
            outer.push(c[0]);
            inner.push(Vec::new());
        }
        if let Some(v) = inner.last_mut() {
            v.push(c[1]);
        }
    }
    let rows = inner[0].len();
    if inner.iter().any(|v| v.len() != rows) {
        return Err(fail(
            "--plot needs the same number of inner values for every outer value",
        ));
    }
    let rectangular = inner.iter().all(|v| v == &inner[0]);
    let (y, y_label): (Vec<f64>, String) = if rectangular {
        (inner[0].clone(), grid.names[1].clone())
    } else {
        (
            (0..rows)
                .map(|j| j as f64 / (rows.max(2) - 1) as f64)
                .collect(),
            format!(
                "{} (fraction of its range at each {})",
                grid.names[1], grid.names[0]
            ),
        )
    };
    let cols = outer.len();
    let mut z = vec![f64::NAN; rows * cols];
    for (index, row) in results.iter() {
        let (i, j) = (index / rows, index % rows);
        if let Ok(v) = row {
            z[j * cols + i] = v[0];
        }
    }
    // Colour by log10 when the values span more than three decades (a resonance would
    // otherwise flatten everything else).
    let finite: Vec<f64> = z.iter().copied().filter(|v| v.is_finite()).collect();
    let (lo, hi) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let (z, z_label) = if lo > 0.0 && hi / lo > 1e3 {
        (
            z.iter().map(|v| v.log10()).collect::<Vec<_>>(),
            format!("log10 {}", metrics[0]),
        )
    } else {
        (z, metrics[0].clone())
    };
    sulky_plot::heat_map(
        path,
        title,
        &grid.names[0],
        &outer,
        &y_label,
        &y,
        &z_label,
        &z,
    )
    .map_err(fail)?;
    Ok(())
}

pub(crate) fn merge(args: &MergeArgs) -> Result<(), Failure> {
    if args.parts.is_empty() {
        return Err(fail("give the shard files to merge"));
    }
    let mut reference: Option<Value> = None;
    let mut header: Option<String> = None;
    let mut rows: BTreeMap<usize, String> = BTreeMap::new();
    let mut duplicates = Vec::new();
    for part in &args.parts {
        let mp = manifest_path(part);
        let m: Value = std::fs::read_to_string(&mp)
            .map_err(|e| fail(format!("cannot read the manifest {}: {e}", mp.display())))
            .and_then(|t| {
                serde_json::from_str(&t)
                    .map_err(|e| fail(format!("{} is not a manifest: {e}", mp.display())))
            })?;
        if let Some(r) = &reference {
            for key in [
                "model_hash",
                "sweep_hash",
                "cases_total",
                "names",
                "metrics",
            ] {
                if r[key] != m[key] {
                    return Err(fail(format!(
                        "{} belongs to another sweep: its {key} is {} where {} has {}",
                        part.display(),
                        m[key],
                        args.parts[0].display(),
                        r[key]
                    )));
                }
            }
        } else {
            reference = Some(m.clone());
        }
        let text = std::fs::read_to_string(part)
            .map_err(|e| fail(format!("cannot read {}: {e}", part.display())))?;
        let mut lines = text.lines();
        let h = lines.next().unwrap_or("").to_string();
        if header.as_ref().is_some_and(|x| *x != h) {
            return Err(fail(format!("{} has another header", part.display())));
        }
        header = Some(h);
        for line in lines.filter(|l| !l.is_empty()) {
            let index: usize = line
                .split(',')
                .next()
                .and_then(|i| i.parse().ok())
                .ok_or_else(|| {
                    fail(format!(
                        "{}: a row without an index: {line}",
                        part.display()
                    ))
                })?;
            if rows.insert(index, line.to_string()).is_some() {
                duplicates.push(index);
            }
        }
    }
    let reference = reference.unwrap_or_default();
    let total = reference["cases_total"].as_u64().unwrap_or(0) as usize;
    if !duplicates.is_empty() {
        duplicates.sort_unstable();
        return Err(fail(format!(
            "{} cases appear more than once (the first: {:?}); was a shard given twice?",
            duplicates.len(),
            &duplicates[..duplicates.len().min(5)]
        )));
    }
    let missing: Vec<usize> = (0..total).filter(|k| !rows.contains_key(k)).collect();
    if !missing.is_empty() {
        return Err(fail(format!(
            "{} of {total} cases are missing (the first: {:?}); run the shards that hold them",
            missing.len(),
            &missing[..missing.len().min(5)]
        )));
    }
    if let Some(k) = rows.keys().find(|&&k| k >= total) {
        return Err(fail(format!(
            "case {k} is outside the sweep's {total} cases"
        )));
    }
    let mut out = header.unwrap_or_default();
    out.push('\n');
    for line in rows.values() {
        out.push_str(line);
        out.push('\n');
    }
    write(&args.output, &out)?;
    crate::outln!(
        "merged {} cases from {} files into {}",
        total,
        args.parts.len(),
        args.output.display()
    );
    Ok(())
}
