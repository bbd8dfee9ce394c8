//! Hostile files and processes, through the binary: shards that are corrupt or foreign,
//! interrupted sweeps, sweeps in which every case fails, full disks, inputs that are not
//! regular files, outputs that are inputs. Every output is written whole or not at all; the
//! exit codes are the contract of docs/cli.md.

use std::path::Path;

use crate::common;
use crate::hardening::{SPRING_AND_DAMPER, SUBNORMAL_MASS, file, sulky_after, sulky_within};
use common::{scratch, stderr, sulky};

/// Two shards of a 1000-case sweep of the thesis disk, with their manifests, in `dir`, in
/// the format of the extension `ext`.
fn two_shards(dir: &Path, ext: &str) -> [String; 2] {
    let model = format!(
        "{}/models/thesis/disk-newton.yaml",
        env!("CARGO_MANIFEST_DIR")
    );
    let sweep = [
        "--vary",
        "k=linspace(10, 2000, 40)",
        "--vary",
        "c=linspace(0, 2*sqrt(k*m), 25)",
        "--metric",
        "amplitude(theta)",
    ];
    shards_of(dir, &model, &sweep, &format!("part{{}}.{ext}"))
}

/// Shards 0/2 and 1/2 of the sweep `args` of `model` in `dir`, named by `name` with `{}` for
/// the shard's index, with their manifests.
fn shards_of(dir: &Path, model: &str, args: &[&str], name: &str) -> [String; 2] {
    std::array::from_fn(|i| {
        let out = dir
            .join(name.replace("{}", &i.to_string()))
            .display()
            .to_string();
        let shard = format!("{i}/2");
        let mut all = vec!["sweep", model];
        all.extend_from_slice(args);
        all.extend_from_slice(&["--shard", &shard, "-o", &out]);
        let o = sulky(&all);
        assert!(o.status.success(), "{}", stderr(&o));
        out
    })
}

#[test]
fn merge_checks_every_row_and_names_the_shard_line() {
    let dir = scratch("merge-corrupt");
    let [p0, p1] = two_shards(&dir, "csv");
    let out = dir.join("merged.csv").display().to_string();
    let good = std::fs::read_to_string(&p1).unwrap();
    let lines: Vec<&str> = good.lines().collect();
    let last = lines.len();
    // Each corruption of part1.csv, the line it is on, and what the error says.
    let swap_k = {
        let f: Vec<&str> = lines[7].split(',').collect();
        format!("{},{},{}", f[0], "11", f[2..].join(","))
    };
    let cases: Vec<(String, usize, &str)> = vec![
        (
            format!("{}\n18,20", lines[..last - 1].join("\n")),
            last,
            "fields where the header has",
        ),
        (format!("{}\n{}", lines.join("\n"), ""), last, "cut short"),
        (
            good.replacen(lines[3], &format!("{},1", lines[3]), 1),
            4,
            "fields",
        ),
        (
            good.replacen(lines[3], lines[3].rsplit_once(',').unwrap().0, 1),
            4,
            "fields",
        ),
        (
            good.replacen(lines[5], &lines[5].replace(",0.", ",garbage0."), 1),
            6,
            "not a number",
        ),
        (
            good.replacen(
                lines[5],
                &format!("{},NaN,", lines[5].rsplitn(3, ',').nth(2).unwrap()),
                1,
            ),
            6,
            "NaN",
        ),
        (
            good.replacen(lines[7], &swap_k, 1),
            8,
            "where the sweep gives",
        ),
        (good.replacen(lines[9], lines[2], 1), 10, "appears twice"),
        // Two rows exchanged: the later case where the earlier was due.
        (
            [&lines[..4], &[lines[5], lines[4]], &lines[6..]]
                .concat()
                .join("\n"),
            5,
            "where case 7 was due",
        ),
        // A row repeated after the last.
        (format!("{good}{}", lines[3]), last + 1, "appears twice"),
        // A row of another shard.
        (
            good.replacen(lines[3], &lines[3].replacen("5,", "4,", 1), 1),
            4,
            "does not belong to shard 1 of 2",
        ),
        // Not a shard at all: a line of 2 MiB without an end.
        (
            format!("{}\n{}", lines[0], "0".repeat(2 << 20)),
            2,
            "longer than 1 MiB",
        ),
    ];
    for (text, line, why) in cases {
        let text = if why == "cut short" {
            good.trim_end_matches('\n').to_string()
        } else {
            format!("{}\n", text.trim_end_matches('\n'))
        };
        std::fs::write(&p1, &text).unwrap();
        let o = sulky(&["merge", "-o", &out, &p0, &p1]);
        assert_eq!(o.status.code(), Some(1), "{why}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(err.contains(&format!("part1.csv:{line}:")), "{why}: {err}");
        assert!(err.contains(why), "{why}: {err}");
        assert!(!Path::new(&out).exists(), "{why}: nothing is written");
    }
    std::fs::write(&p1, &good).unwrap();
    assert!(sulky(&["merge", "-o", &out, &p0, &p1]).status.success());
    // A folder where a shard should be (its manifest beside it) is named, not read.
    let folder = dir.join("folder.csv");
    std::fs::create_dir_all(&folder).unwrap();
    std::fs::copy(
        format!("{p1}.manifest.json"),
        dir.join("folder.csv.manifest.json"),
    )
    .unwrap();
    let o = sulky(&["merge", "-o", &out, &p0, folder.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("not a regular file"), "{}", stderr(&o));

    // A manifest that lies about the size of the sweep is caught by recomputing it, quickly
    // and without allocating for the cases it claims.
    let manifest = format!("{p1}.manifest.json");
    let honest = std::fs::read_to_string(&manifest).unwrap();
    let mut m: serde_json::Value = serde_json::from_str(&honest).unwrap();
    m["cases_total"] = serde_json::json!(100_000_000_000u64);
    std::fs::write(&manifest, m.to_string()).unwrap();
    let o = sulky_within(256 * 1024, &["merge", "-o", &out, &p0, &p1]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("its definition gives 1000"),
        "{}",
        stderr(&o)
    );
    // So is a shard count forged in both manifests (it is not fingerprinted): the shards
    // given bound what merge sets aside, and the rest are named missing.
    let other = format!("{p0}.manifest.json");
    let honest0 = std::fs::read_to_string(&other).unwrap();
    for (path, text) in [(&manifest, &honest), (&other, &honest0)] {
        let mut m: serde_json::Value = serde_json::from_str(text).unwrap();
        m["shard"]["count"] = serde_json::json!(1_000_000_000_000_000u64);
        std::fs::write(path, m.to_string()).unwrap();
    }
    let o = sulky_within(256 * 1024, &["merge", "-o", &out, &p0, &p1]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("were not given") && stderr(&o).contains("more of"),
        "{}",
        stderr(&o)
    );
    std::fs::write(&other, &honest0).unwrap();
    // An edited model text or definition does not match its fingerprint.
    for (key, value) in [
        ("model_text", serde_json::json!("sulky: 1\n")),
        ("definition", serde_json::json!({"vary": ["k=[1]"]})),
    ] {
        let mut m: serde_json::Value = serde_json::from_str(&honest).unwrap();
        m[key] = value;
        std::fs::write(&manifest, m.to_string()).unwrap();
        let o = sulky(&["merge", "-o", &out, &p0, &p1]);
        assert_eq!(o.status.code(), Some(1), "{key}: {}", stderr(&o));
        assert!(stderr(&o).contains("is corrupt"), "{key}: {}", stderr(&o));
    }
    std::fs::write(&manifest, &honest).unwrap();
    // The output may not be one of the inputs.
    let o = sulky(&["merge", "-o", &p0, &p0, &p1]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(&p0).unwrap().lines().count(),
        501,
        "the shard is intact"
    );
}

#[test]
fn merge_checks_parquet_shards_row_by_row() {
    let dir = scratch("merge-parquet");
    let [p0, p1] = two_shards(&dir, "parquet");
    let [c0, c1] = two_shards(&dir, "csv");
    let out = dir.join("merged.csv").display().to_string();
    let whole = dir.join("whole.csv").display().to_string();
    // Parquet and CSV shards mix, and give the CSV merge's bytes.
    for (a, b, to) in [(&c0, &c1, &whole), (&p0, &c1, &out)] {
        let o = sulky(&["merge", "-o", to, a, b]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    assert!(std::fs::read(&out).unwrap() == std::fs::read(&whole).unwrap());
    let good = std::fs::read(&p1).unwrap();
    let fails = |bytes: &[u8], why: &str| {
        std::fs::write(&p1, bytes).unwrap();
        let o = sulky(&["merge", "-o", &out, &p0, &p1]);
        assert_eq!(o.status.code(), Some(1), "{why}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(
            err.contains("part1.parquet") && err.contains(why),
            "{why}: {err}"
        );
        err
    };
    std::fs::remove_file(&out).unwrap();
    fails(&good[..good.len() - 100], "not written to the end");
    fails(&std::fs::read(&c1).unwrap(), "not a Parquet file");
    // A swept value changed in a data page: named at its row, as the CSV line would be.
    let csv = std::fs::read_to_string(&c1).unwrap();
    let k: f64 = csv
        .lines()
        .nth(3)
        .unwrap()
        .split(',')
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    let at = good
        .windows(8)
        .position(|w| w == k.to_le_bytes())
        .expect("the value is in the file");
    let mut edited = good.clone();
    edited[at..at + 8].copy_from_slice(&(k + 1.0).to_le_bytes());
    let err = fails(&edited, "where the sweep gives");
    assert!(err.contains("part1.parquet, row "), "{err}");
    assert!(!Path::new(&out).exists(), "nothing is written");
    // Any byte of the file flipped: the rows are merged (a metric's bits are not checked)
    // or the shard is refused (exit 1), never a panic.
    for i in (0..good.len()).step_by(97) {
        let mut b = good.clone();
        b[i] ^= 0x5A;
        std::fs::write(&p1, &b).unwrap();
        let o = sulky(&["merge", "-o", &out, &p0, &p1]);
        assert!(
            matches!(o.status.code(), Some(0 | 1)),
            "byte {i}: {}",
            stderr(&o)
        );
    }
    std::fs::write(&p1, &good).unwrap();
    // The index column declared text (in the schema and its chunk's metadata alike; in the
    // compact protocol, field 1 = 0x15 then zigzag(2) = 0x04 for INT64, 0x0C for
    // BYTE_ARRAY): the column kinds are a sweep's or the shard is refused.
    let replace = |bytes: &mut Vec<u8>, from: &[u8], to: &[u8]| {
        let at = bytes
            .windows(from.len())
            .position(|w| w == from)
            .expect("the pattern is in the file");
        bytes[at..at + to.len()].copy_from_slice(to);
    };
    let mut typed = good.clone();
    replace(
        &mut typed,
        &[0x15, 0x04, 0x25, 0x00, 0x18, 5, b'i'],
        &[0x15, 0x0C],
    );
    replace(
        &mut typed,
        &[0x26, 0x00, 0x1C, 0x15, 0x04],
        &[0x26, 0x00, 0x1C, 0x15, 0x0C],
    );
    fails(&typed, "holds text where a sweep's shard has numbers");
    // A failed case's reason with a line break, which no sweep writes (its CSV could not
    // hold it on one line): refused at its row.
    let sdof = format!("{}/models/examples/sdof.yaml", env!("CARGO_MANIFEST_DIR"));
    let sweep = ["--vary", "k=[-50, 100, 200]", "--metric", "amplitude(x)"];
    let failing = shards_of(&dir, &sdof, &sweep, "failing{}.parquet");
    let o = sulky(&["merge", "-o", &out, &failing[0], &failing[1]]);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::remove_file(&out).unwrap();
    let mut broken = std::fs::read(&failing[0]).unwrap();
    replace(&mut broken, b"parameter `c` ", b"parameter `c`\n");
    std::fs::write(&failing[0], &broken).unwrap();
    let o = sulky(&["merge", "-o", &out, &failing[0], &failing[1]]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("failing0.parquet, row 1: the reason")
            && stderr(&o).contains("not on one line"),
        "{}",
        stderr(&o)
    );
    // NumPy and MATLAB shards are refused with the formats that merge reads.
    let npz = dir.join("part1.npz").display().to_string();
    std::fs::write(&npz, b"PK").unwrap();
    let o = sulky(&["merge", "-o", &out, &p0, &npz]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("`-o NAME.parquet`"), "{}", stderr(&o));
}

#[test]
fn a_parquet_sweep_on_a_full_disk_keeps_the_previous_file_and_resumes() {
    let dir = scratch("full-disk-parquet");
    let disk = format!(
        "{}/models/thesis/disk-newton.yaml",
        env!("CARGO_MANIFEST_DIR")
    );
    let out = dir.join("out.parquet").display().to_string();
    let sweep = |c: &str, extra: &[&'static str]| -> Vec<String> {
        [
            "sweep",
            &disk,
            "--vary",
            "k=linspace(10, 2000, 100)",
            "--vary",
            c,
            "--metric",
            "amplitude(theta)",
            "-o",
            &out,
        ]
        .iter()
        .chain(extra)
        .map(|s| s.to_string())
        .collect()
    };
    let (small, large) = (
        "c=linspace(0, 2*sqrt(k*m), 2)",
        "c=linspace(0, 2*sqrt(k*m), 1000)",
    );
    let run = |args: &[String], limit: Option<u64>| {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        match limit {
            Some(kib) => sulky_with_small_disk(kib, &args),
            None => sulky(&args),
        }
    };
    let o = run(&sweep(small, &[]), None);
    assert!(o.status.success(), "{}", stderr(&o));
    let before = std::fs::read(&out).unwrap();
    // 3.6 MB of Parquet where 1 MiB fits: the write fails, the previous file stays.
    let o = run(&sweep(large, &[]), Some(1024));
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("cannot write"), "{}", stderr(&o));
    assert!(
        std::fs::read(&out).unwrap() == before,
        "the previous file is intact"
    );
    assert!(
        !listing(&dir).iter().any(|n| n.ends_with(".tmp")),
        "no temporary file is left: {:?}",
        listing(&dir)
    );
    // With room again, --resume finishes it: the bytes of a run that never failed.
    let o = run(&sweep(large, &["--resume"]), None);
    assert!(o.status.success(), "{}", stderr(&o));
    let resumed = std::fs::read(&out).unwrap();
    std::fs::remove_file(&out).unwrap();
    let o = run(&sweep(large, &[]), None);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::read(&out).unwrap() == resumed);
}

/// A sweep slow enough (about 4 s) to be interrupted after its first checkpoint.
fn slow_sweep(out: &str, extra: &[&str]) -> std::process::Command {
    let model = format!(
        "{}/models/thesis/disk-newton.yaml",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_sulky"));
    c.args([
        "sweep",
        &model,
        "--vary",
        "k=linspace(10, 2000, 40000)",
        "--metric",
        "peak(abs(theta))",
        "--t-end",
        "2",
        "--method",
        "dopri5",
        "--jobs",
        "1",
        "-o",
        out,
    ])
    .args(extra)
    .stdout(std::process::Stdio::null())
    .stderr(std::process::Stdio::piped());
    c
}

/// Whether this process ignores SIGINT, as a background job of a non-interactive shell does:
/// its children inherit that, so an interrupt cannot reach them.
fn sigint_ignored() -> bool {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let mask = status
        .lines()
        .find_map(|l| l.strip_prefix("SigIgn:"))
        .and_then(|m| u64::from_str_radix(m.trim(), 16).ok());
    mask.is_some_and(|m| m & (1 << (2 - 1)) != 0)
}

/// Starts the slow sweep into `out` and sends it `signal` once a checkpoint with rows in it
/// exists; returns when it has ended.
fn interrupt_after_a_checkpoint(out: &str, signal: &str) {
    let checkpoint = format!("{out}.partial.json");
    let mut child = slow_sweep(out, &[]).spawn().unwrap();
    let started = std::time::Instant::now();
    loop {
        std::thread::sleep(std::time::Duration::from_millis(50));
        let rows = std::fs::read_to_string(&checkpoint)
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .and_then(|c| c["rows"].as_u64())
            .unwrap_or(0);
        if rows > 0 {
            break;
        }
        assert!(started.elapsed().as_secs() < 60, "no checkpoint appeared");
    }
    let pid = child.id().to_string();
    assert!(
        std::process::Command::new("kill")
            .args([signal, &pid])
            .status()
            .unwrap()
            .success()
    );
    let _ = child.wait();
}

#[test]
fn an_interrupted_sweep_resumes_to_the_same_bytes() {
    let dir = scratch("resume");
    let reference = dir.join("reference.csv").display().to_string();
    assert!(slow_sweep(&reference, &[]).status().unwrap().success());
    for signal in ["-KILL", "-INT"] {
        if signal == "-INT" && sigint_ignored() {
            eprintln!(
                "note: SIGINT is ignored in this process (a background job), so the sweep cannot be interrupted with it; -KILL was tested"
            );
            continue;
        }
        let out = dir.join(format!("out{signal}.csv")).display().to_string();
        let checkpoint = format!("{out}.partial.json");
        interrupt_after_a_checkpoint(&out, signal);
        assert!(
            !Path::new(&out).exists(),
            "{signal}: no file under the final name"
        );
        assert!(Path::new(&format!("{out}.partial")).exists());
        let o = slow_sweep(&out, &["--resume"]).output().unwrap();
        assert!(o.status.success(), "{signal}: {}", stderr(&o));
        assert!(stderr(&o).contains("resuming after"), "{}", stderr(&o));
        assert_eq!(
            std::fs::read(&out).unwrap(),
            std::fs::read(&reference).unwrap(),
            "{signal}: the resumed file is the uninterrupted one"
        );
        assert!(!Path::new(&checkpoint).exists() && !Path::new(&format!("{out}.partial")).exists());
    }
}

#[test]
fn a_sweep_in_which_every_case_fails_exits_4() {
    let dir = scratch("all-failed");
    let path = file(&dir, "c.yaml", SUBNORMAL_MASS);
    let o = sulky(&[
        "sweep",
        &path,
        "--vary",
        "m=[1e-320, 2e-320]",
        "--metric",
        "peak(abs(q))",
        "--t-end",
        "0.1",
    ]);
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("every one of the 2 cases failed"),
        "{}",
        stderr(&o)
    );
}

/// Runs the binary with files limited to `kib` KiB (a write past it fails with EFBIG, as on a
/// full disk; SIGXFSZ ignored so the error reaches the program).
fn sulky_with_small_disk(kib: u64, args: &[&str]) -> std::process::Output {
    sulky_after(&format!("trap '' XFSZ; ulimit -f {}", kib * 2), args)
}

/// The names in `dir`, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn a_full_disk_keeps_the_previous_output_and_leaves_no_partial_file() {
    let dir = scratch("full-disk");
    let sdof = format!("{}/models/examples/sdof.yaml", env!("CARGO_MANIFEST_DIR"));
    let disk = format!(
        "{}/models/thesis/disk-newton.yaml",
        env!("CARGO_MANIFEST_DIR")
    );
    let chain = format!(
        "{}/models/examples/chain-10000.yaml",
        env!("CARGO_MANIFEST_DIR")
    );
    let path = |name: &str| dir.join(name).display().to_string();
    let (csv, png, report) = (path("out.csv"), path("bode.png"), path("report"));
    let json = path("modes.json");
    // Good outputs first.
    let small: Vec<Vec<&str>> = vec![
        vec!["simulate", &sdof, "--t-end", "0.1", "-o", &csv],
        vec![
            "frf", &disk, "--input", "x1", "--output", "theta", "--points", "20", "--plot", &png,
        ],
        vec!["run", &sdof, "--t-end", "0.1", "-o", &report],
        vec!["modes", &sdof, "--format", "json", "-o", &json],
    ];
    for args in &small {
        let o = sulky(args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    }
    let before: Vec<Vec<u8>> = [&csv, &png, &json]
        .iter()
        .map(|p| std::fs::read(p).unwrap())
        .collect();
    let report_before = std::fs::read(dir.join("report/report.md")).unwrap();
    let entries = listing(&dir);
    // The same outputs, larger than the "disk" allows (64 KiB; 8 KiB for the 29 KB plot).
    let large: Vec<(u64, Vec<&str>)> = vec![
        (
            64,
            vec![
                "simulate",
                &sdof,
                "--t-end",
                "100",
                "--output-step",
                "1e-3",
                "-o",
                &csv,
            ],
        ),
        (
            8,
            vec![
                "frf", &disk, "--input", "x1", "--output", "theta", "--points", "20", "--plot",
                &png,
            ],
        ),
        (
            64,
            vec![
                "run",
                &sdof,
                "--t-end",
                "100",
                "--output-step",
                "1e-3",
                "-o",
                &report,
            ],
        ),
        (
            // Every mode of 300 masses: 9 MB of JSON, written as it is serialised.
            64,
            vec![
                "modes", &chain, "--set", "N=300", "--count", "300", "--format", "json", "-o",
                &json,
            ],
        ),
    ];
    for (kib, args) in &large {
        let o = sulky_with_small_disk(*kib, args);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("cannot write"),
            "{args:?}: {}",
            stderr(&o)
        );
    }
    let after: Vec<Vec<u8>> = [&csv, &png, &json]
        .iter()
        .map(|p| std::fs::read(p).unwrap())
        .collect();
    assert!(before == after, "the previous files are intact");
    assert_eq!(
        std::fs::read(dir.join("report/report.md")).unwrap(),
        report_before
    );
    assert_eq!(listing(&dir), entries, "no temporary file is left");
}

#[test]
fn inputs_are_regular_files_within_the_size_limit() {
    let dir = scratch("inputs");
    for (path, code) in [("/dev/zero", 3), ("/dev/urandom", 3), ("/tmp", 3)] {
        let started = std::time::Instant::now();
        let o = sulky(&["check", path]);
        assert_eq!(o.status.code(), Some(code), "{path}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("not a regular file"),
            "{path}: {}",
            stderr(&o)
        );
        assert!(
            started.elapsed().as_secs() < 30,
            "{path} is refused, not read"
        );
        let o = sulky(&["simulate", path, "--t-end", "1"]);
        assert_eq!(o.status.code(), Some(1), "{path}: {}", stderr(&o));
    }
    // 65 MiB (sparse, so quick to make): refused by its size; read with --max-input.
    let big = dir.join("big.yaml");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(65 << 20)
        .unwrap();
    let big = big.display().to_string();
    let o = sulky(&["check", &big]);
    assert_eq!(o.status.code(), Some(3));
    assert!(
        stderr(&o).contains("above the limit of 64 MiB") && stderr(&o).contains("--max-input"),
        "{}",
        stderr(&o)
    );
    let o = sulky(&["check", &big, "--max-input", "128"]);
    assert_eq!(o.status.code(), Some(3));
    assert!(!stderr(&o).contains("above the limit"), "{}", stderr(&o));
    let o = sulky(&["check", &big, "--max-input", "0"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn run_replaces_its_report_folder_as_a_whole() {
    let dir = scratch("report-folder");
    let out = dir.join("report");
    let two = format!(
        "{}/models/examples/quarter-car.yaml",
        env!("CARGO_MANIFEST_DIR")
    );
    let one = format!("{}/models/examples/sdof.yaml", env!("CARGO_MANIFEST_DIR"));
    let o = sulky(&["run", &two, "--t-end", "0.5", "-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.join("zs.png").exists());
    let o = sulky(&["run", &one, "--t-end", "0.5", "-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        listing(&out),
        ["report.md", "trajectory.csv", "x.png"],
        "no plot of the other run stays"
    );
    // A folder holding anything else is refused, untouched.
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let o = sulky(&["run", &two, "--t-end", "0.5", "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("notes.txt"), "{}", stderr(&o));
    assert_eq!(
        listing(&out),
        ["notes.txt", "report.md", "trajectory.csv", "x.png"]
    );
    assert_eq!(listing(&dir), ["report"], "no temporary folder is left");
}

#[test]
fn an_output_that_is_an_input_is_refused_before_any_work() {
    let dir = scratch("overwrite");
    let model = file(&dir, "m.yaml", SPRING_AND_DAMPER);
    let text = std::fs::read(&model).unwrap();
    for args in [
        vec!["simulate", &model, "--t-end", "1", "-o", &model],
        vec!["modes", &model, "-o", &model],
        vec![
            "sweep", &model, "--vary", "k=[1]", "--metric", "peak(q)", "--t-end", "1", "-o", &model,
        ],
        vec![
            "frf", &model, "--input", "u", "--output", "q", "--plot", &model,
        ],
    ] {
        let o = sulky(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("is one of the inputs"),
            "{args:?}: {}",
            stderr(&o)
        );
    }
    assert_eq!(std::fs::read(&model).unwrap(), text);
}

#[test]
fn a_killed_sweep_to_a_binary_file_resumes_to_the_same_bytes() {
    // Its rows reach the CSV data file only at checkpoints; what a checkpoint holds survives.
    let dir = scratch("resume-binary");
    let reference = dir.join("reference.npz").display().to_string();
    assert!(slow_sweep(&reference, &[]).status().unwrap().success());
    let out = dir.join("out.npz").display().to_string();
    let checkpoint = format!("{out}.partial.json");
    interrupt_after_a_checkpoint(&out, "-KILL");
    assert!(!Path::new(&out).exists());
    let o = slow_sweep(&out, &["--resume"]).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("resuming after"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(&out).unwrap(),
        std::fs::read(&reference).unwrap()
    );
    assert!(!Path::new(&checkpoint).exists() && !Path::new(&format!("{out}.partial")).exists());
}
