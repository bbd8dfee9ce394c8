//! `sulky sweep` and `sulky merge` end to end: thread-count independence, shards that merge
//! into the unsharded result, and merges that refuse incomplete or foreign shards.

use std::path::PathBuf;
use std::process::Output;

use crate::common;
use common::*;

fn disk() -> String {
    format!(
        "{}/models/thesis/disk-newton.yaml",
        env!("CARGO_MANIFEST_DIR")
    )
}

const VARY_K: &str = "k=linspace(10, 2000, 40)";
const VARY_C: &str = "c=linspace(0, 2*sqrt(k*m), 25)";

fn sweep(out: &std::path::Path, extra: &[&str]) -> Output {
    let model = disk();
    let mut args = vec![
        "sweep",
        model.as_str(),
        "--vary",
        VARY_K,
        "--vary",
        VARY_C,
        "--metric",
        "amplitude(theta)",
        "--metric",
        "amplitude(theta)*R",
        "-o",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    sulky(&args)
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let dir = scratch("threads");
    let (a, b) = (dir.join("one.csv"), dir.join("two.csv"));
    assert!(sweep(&a, &["--jobs", "1"]).status.success());
    let o = sweep(&b, &["--jobs", "2", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["cases"], 1000);
    assert!(v["path"].as_str().unwrap().contains("frequency response"));
    assert!(v["compute_s"].as_f64().unwrap() >= 0.0 && v["write_s"].as_f64().is_some());
    assert_eq!(v["metrics"][0]["min"]["at"]["c"], 0.0);
    assert!(v["metrics"][0]["max"]["value"].as_f64().unwrap() > 1.0);
}

#[test]
fn shards_merge_into_the_unsharded_sweep() {
    let dir = scratch("shards");
    let whole = dir.join("whole.csv");
    assert!(sweep(&whole, &[]).status.success());
    let parts: Vec<PathBuf> = (0..3).map(|i| dir.join(format!("part{i}.csv"))).collect();
    for (i, p) in parts.iter().enumerate() {
        let o = sweep(p, &["--shard", &format!("{i}/3")]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let merged = dir.join("merged.csv");
    let mut args: Vec<String> = vec!["merge".into(), "-o".into(), merged.display().to_string()];
    args.extend(parts.iter().map(|p| p.display().to_string()));
    let o = sulky(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(&merged).unwrap(),
        std::fs::read_to_string(&whole).unwrap()
    );
    // A missing shard, a shard given twice, and a shard of another sweep are refused.
    let p = |i: usize| parts[i].display().to_string();
    let out = merged.display().to_string();
    let o = sulky(&["merge", "-o", &out, &p(0), &p(1)]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("missing"), "{}", stderr(&o));
    let o = sulky(&["merge", "-o", &out, &p(0), &p(1), &p(2), &p(2)]);
    assert!(stderr(&o).contains("given twice"), "{}", stderr(&o));
    let other = dir.join("other.csv");
    let model = disk();
    let o = sulky(&[
        "sweep",
        &model,
        "--vary",
        VARY_K,
        "--vary",
        VARY_C,
        "--metric",
        "amplitude(theta)",
        "--metric",
        "amplitude(theta)*R",
        "--set",
        "X=0.5",
        "--shard",
        "2/3",
        "-o",
        other.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = sulky(&["merge", "-o", &out, &p(0), &p(1), other.to_str().unwrap()]);
    assert!(stderr(&o).contains("another sweep"), "{}", stderr(&o));
}

/// Runs the sweep `definition` of `model` into `out` with `extra` flags; it must succeed.
fn sweep_into(model: &str, definition: &[&str], out: &std::path::Path, extra: &[&str]) {
    let mut args = vec!["sweep", model];
    args.extend_from_slice(definition);
    args.extend_from_slice(&["-o", out.to_str().unwrap()]);
    args.extend_from_slice(extra);
    let o = sulky(&args);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// Shards with failed cases merged into NumPy and MATLAB files give the bytes of the unsharded
/// sweep written to the same format: 40,000 cases (more than one block of rows), a fifth of
/// them failing, one shard CSV and one Parquet.
#[test]
fn shards_with_failures_merge_into_the_unsharded_binary_files() {
    let dir = scratch("shards-binary");
    let model = format!("{}/models/examples/sdof.yaml", env!("CARGO_MANIFEST_DIR"));
    let definition = [
        "--vary",
        "k=linspace(-50, 200, 40000)",
        "--metric",
        "amplitude(x)",
    ];
    let run = |out: &std::path::Path, extra: &[&str]| sweep_into(&model, &definition, out, extra);
    let parts = [dir.join("part0.csv"), dir.join("part1.parquet")];
    for (i, part) in parts.iter().enumerate() {
        run(part, &["--shard", &format!("{i}/2")]);
    }
    let failed = std::fs::read_to_string(&parts[0])
        .unwrap()
        .matches("sqrt of a negative")
        .count();
    assert_eq!(failed, 4000, "the cases with k < 0 fail");
    for ext in ["npy", "npz", "mat"] {
        let whole = dir.join(format!("whole.{ext}"));
        run(&whole, &[]);
        let merged = dir.join(format!("merged.{ext}"));
        let o = sulky(&[
            "merge",
            "-o",
            merged.to_str().unwrap(),
            parts[0].to_str().unwrap(),
            parts[1].to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(
            std::fs::read(&merged).unwrap() == std::fs::read(&whole).unwrap(),
            "the merged .{ext} differs from the unsharded sweep's"
        );
    }
}

/// A job array's worth of shards: 16 shards of a 300,000-case sweep (their cases do not divide
/// evenly, run with different thread counts) merge into exactly the bytes of the unsharded
/// sweep, in memory independent of the number of cases: within 48 MiB of address space, where
/// holding the rows (as merge once did) needs about 96 MiB. A NumPy result holds the cases'
/// numbers only, and fits in the same bound.
#[test]
fn sixteen_shards_merge_byte_for_byte_in_bounded_memory() {
    let dir = scratch("sixteen-shards");
    let model = disk();
    let definition = [
        "--vary",
        "k=linspace(10, 2000, 101)",
        "--vary",
        "c=linspace(0, 2*sqrt(k*m), 2999)",
        "--metric",
        "amplitude(theta)",
    ];
    let run = |out: &std::path::Path, extra: &[&str]| sweep_into(&model, &definition, out, extra);
    let whole = dir.join("whole.csv");
    run(&whole, &[]);
    let mut merge = vec!["merge".to_string(), "-o".into()];
    let merged = dir.join("merged.csv");
    merge.push(merged.display().to_string());
    // Given out of order: merge places them by their manifests. Every third shard is
    // Parquet, read a row group at a time and checked as its CSV line would be.
    for i in (0..16).rev() {
        let ext = if i % 3 == 0 { "parquet" } else { "csv" };
        let part = dir.join(format!("part{i}.{ext}"));
        let jobs = if i % 2 == 0 { "1" } else { "2" };
        run(&part, &["--shard", &format!("{i}/16"), "--jobs", jobs]);
        merge.push(part.display().to_string());
    }
    let args: Vec<&str> = merge.iter().map(String::as_str).collect();
    let o = crate::hardening::sulky_within(48 * 1024, &args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).is_empty() && String::from_utf8_lossy(&o.stdout).contains("302899 cases"),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    assert!(
        std::fs::read(&merged).unwrap() == std::fs::read(&whole).unwrap(),
        "the merged file differs from the unsharded sweep"
    );
    // Merged into Parquet, a row group at a time, and into .npy, the cases held as doubles
    // (7 MB here) rather than as text: each in the same bounded memory, and the same bytes as
    // the unsharded sweep written to that format (pyarrow reads the Parquet files in
    // python/tests/test_outputs.py).
    for ext in ["parquet", "npy"] {
        let whole_binary = dir.join(format!("whole.{ext}"));
        run(&whole_binary, &[]);
        let merged_binary = dir.join(format!("merged.{ext}"));
        let mut to_binary = args.clone();
        let path = merged_binary.display().to_string();
        to_binary[2] = &path;
        let o = crate::hardening::sulky_within(48 * 1024, &to_binary);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(
            std::fs::read(&merged_binary).unwrap() == std::fs::read(&whole_binary).unwrap(),
            "the merged .{ext} file differs from the unsharded sweep's"
        );
    }
    // Every shard is open at once: fewer files allowed than shards is named, with the fix.
    let o = crate::hardening::sulky_after("ulimit -n 12", &args);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("ulimit -n 80"), "{}", stderr(&o));
}

#[test]
fn time_domain_metrics_and_the_heat_map() {
    let dir = scratch("peak");
    let csv = dir.join("peak.csv");
    let png = dir.join("peak.png");
    let model = disk();
    let o = sulky(&[
        "sweep",
        &model,
        "--vary",
        "k=[55, 200]",
        "--vary",
        "c=[5, 20]",
        "--metric",
        "peak(abs(theta))",
        "--metric",
        "amplitude(theta)",
        "--t-end",
        "30",
        "--settle",
        "25",
        "--output-step",
        "0.0005",
        "-o",
        csv.to_str().unwrap(),
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    for row in text.lines().skip(1) {
        let f: Vec<f64> = row.split(',').take(5).map(|v| v.parse().unwrap()).collect();
        // After settling, the peak of the simulation is the steady-state amplitude.
        assert!(((f[3] - f[4]) / f[4]).abs() < 1e-5, "{row}");
    }
    let (w, h, _) = png_size(&png);
    assert_eq!((w, h), (1000, 600));
}

#[test]
fn the_heat_map_of_a_resonance_is_drawn_on_a_log_scale() {
    // amplitude(theta) of the SI model spans four decades over k and c: the map is coloured
    // by log10 (the labels and ticks are unit-tested in sulky-plot and sweep_cmd.rs).
    let dir = scratch("heat-log");
    let png = dir.join("heat.png");
    let model = format!("{}/models/smart-sulky.yaml", env!("CARGO_MANIFEST_DIR"));
    let o = sulky(&[
        "sweep",
        &model,
        "--vary",
        "k=linspace(10, 2000, 30)",
        "--vary",
        "c=linspace(0, 100, 20)",
        "--metric",
        "amplitude(theta)",
        "--plot",
        png.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_drawn_chart(&dir, &png);
}

#[test]
fn bad_sweeps_say_why() {
    let model = disk();
    for (args, needle) in [
        (
            vec!["--vary", "q=[1]", "--metric", "amplitude(theta)"],
            "not a parameter",
        ),
        (vec!["--vary", "k=[1]"], "at least one --metric"),
        (
            vec!["--vary", "k=[1]", "--metric", "amplitude(y)"],
            "amplitude needs a coordinate",
        ),
        (
            vec!["--vary", "k=[1]", "--metric", "peak(theta)"],
            "end time",
        ),
        (
            vec![
                "--vary",
                "k=[1]",
                "--metric",
                "amplitude(theta)",
                "--shard",
                "1/2",
            ],
            "-o FILE",
        ),
    ] {
        let mut a = vec!["sweep", model.as_str()];
        a.extend(args);
        let o = sulky(&a);
        // A missing end time is a usage error; the rest are errors of the request's content.
        let code = if needle == "end time" { 2 } else { 1 };
        assert_eq!(o.status.code(), Some(code), "{a:?}");
        assert!(stderr(&o).contains(needle), "{a:?}: {}", stderr(&o));
    }
}

#[test]
fn vary_values_take_the_parameter_unit_and_dimension() {
    // A stiffness given in kg or in seconds is a usage error naming --vary (exit 2); a bare
    // number is read in the unit the model writes the parameter in (k: 55 [lbf/ft]).
    let tmd = "models/examples/tuned-mass-damper.yaml";
    for (command, flag) in [
        (
            vec![
                "sweep",
                tmd,
                "--vary",
                "ka=[20000 [kg]]",
                "--metric",
                "amplitude(x)",
            ],
            "ka=[20000 [kg]]",
        ),
        (
            vec![
                "optimize",
                tmd,
                "--vary",
                "ka=5 [kg]..60 [s]",
                "--minimize",
                "amplitude(x)",
            ],
            "ka=5 [kg]..60 [s]",
        ),
    ] {
        let o = sulky(&command);
        assert_eq!(o.status.code(), Some(2), "{command:?}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains(&format!("--vary '{flag}'")) && e.contains("has dimension kg"),
            "{e}"
        );
    }
    let o = sulky(&[
        "sweep",
        "models/smart-sulky.yaml",
        "--vary",
        "k=[10, 10 [lbf/ft], 145.939 [N/m]]",
        "--metric",
        "amplitude(theta)",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("numbers without a unit are read in [lbf/ft]"),
        "{}",
        stderr(&o)
    );
    let lbf_per_ft = 4.4482216152605 / 0.3048;
    let k: Vec<f64> = stdout(&o)
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    assert!((k[0] - 10.0 * lbf_per_ft).abs() < 1e-9, "{k:?}");
    assert_eq!(k[0].to_bits(), k[1].to_bits());
    assert!((k[2] - 145.939).abs() < 1e-12);
    // logspace's powers of ten are in the written unit too; its exponents are plain numbers.
    let o = sulky(&[
        "sweep",
        "models/smart-sulky.yaml",
        "--vary",
        "k=logspace(1, 1, 1)",
        "--metric",
        "amplitude(theta)",
    ]);
    let row = stdout(&o).lines().nth(1).unwrap().to_string();
    let k: f64 = row.split(',').nth(1).unwrap().parse().unwrap();
    assert!((k - 10.0 * lbf_per_ft).abs() < 1e-9, "{row}");
    let o = sulky(&[
        "sweep",
        "models/smart-sulky.yaml",
        "--vary",
        "k=logspace(1 [m], 2, 2)",
        "--metric",
        "amplitude(theta)",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("exponent must be a plain number"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn acceleration_metrics_and_the_iso_2631_weighted_rms() {
    // The quarter car on a 2 Hz road (v/L = 10/5): in steady state the seat acceleration's
    // amplitude is ω² times the displacement's, its peak after settling reaches it, and its
    // Wk-weighted r.m.s. is the Wk factor at 2 Hz (0.531, ISO 2631-1 Table 3) times a/√2.
    let o = sulky(&[
        "sweep",
        "models/examples/quarter-car.yaml",
        "--vary",
        "ks=[20000, 40000]",
        "--metric",
        "amplitude(zs)",
        "--metric",
        "amplitude(zs'')",
        "--metric",
        "peak(abs(zs''))",
        "--metric",
        "rms_wk(zs'')",
        "--t-end",
        "12",
        "--output-step",
        "0.002",
        "--settle",
        "6",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let w = 2.0 * std::f64::consts::PI * 2.0;
    for line in stdout(&o).lines().skip(1) {
        let v: Vec<f64> = line
            .split(',')
            .skip(2)
            .take(4)
            .map(|x| x.parse().unwrap())
            .collect();
        let (x, a, peak, weighted) = (v[0], v[1], v[2], v[3]);
        assert!((a - w * w * x).abs() < 1e-9 * a, "{line}");
        assert!((peak - a).abs() < 1e-3 * a, "{line}");
        assert!(
            (weighted - 0.531 * a / 2f64.sqrt()).abs() < 3e-3 * weighted,
            "{line}"
        );
    }
    // The weighting needs an even grid fine enough for its 100 Hz band limit.
    for (step, words) in [(None, "give --output-step"), (Some("0.01"), "500 Hz")] {
        let mut args = vec![
            "sweep",
            "models/examples/quarter-car.yaml",
            "--vary",
            "ks=[20000]",
            "--metric",
            "rms_wk(zs'')",
            "--t-end",
            "1",
        ];
        if let Some(s) = step {
            args.extend(["--output-step", s]);
        }
        let o = sulky(&args);
        assert!(!o.status.success());
        assert!(stderr(&o).contains(words), "{}", stderr(&o));
    }
}

#[test]
fn a_bad_shard_is_a_usage_error_that_names_the_flag() {
    let dir = scratch("bad-shard");
    let out = dir.join("s.csv");
    let o = sweep(&out, &["--shard", "5/5"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("--shard `5/5`: write i/n with 0 <= i < n"),
        "{}",
        stderr(&o)
    );
    // `auto` outside a job array: the variables it reads, and the flag for the count.
    let model = disk();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_sulky"))
        .args([
            "sweep",
            &model,
            "--vary",
            VARY_K,
            "--metric",
            "amplitude(theta)",
        ])
        .args(["-o", out.to_str().unwrap(), "--shard", "auto"])
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("SLURM_ARRAY_TASK_COUNT")
        .env("JOB_COMPLETION_INDEX", "1")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("--shard auto: the number of shards is not given")
            && stderr(&o).contains("--shards N"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists());
}
