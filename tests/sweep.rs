//! `sulky sweep` and `sulky merge` end to end: thread-count independence, shards that merge
//! into the unsharded result, and merges that refuse incomplete or foreign shards.

use std::path::PathBuf;
use std::process::Output;

mod common;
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
    assert_eq!(&std::fs::read(&png).unwrap()[..4], b"\x89PNG");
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
