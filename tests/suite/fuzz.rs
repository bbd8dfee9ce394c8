//! Mutation fuzzing of everything a user hands sulky, as an ordinary test binary (cargo-fuzz
//! needs a nightly toolchain): model files (random bytes, and line, token and splice
//! mutations of every model in models/), sweep shards and manifests for `merge`, command
//! lines, and random *valid* models pushed through check → eom → modes → simulate → frf. The
//! contract: no panic, no hang, no death by signal, an exit code from docs/cli.md.
//!
//! Each target runs for `SULKY_FUZZ_SECONDS` (default 3) from the seed `SULKY_FUZZ_SEED`
//! (default 1), so the suite's run is repeatable; a longer campaign is the same command with a
//! larger budget and other seeds (docs/reliability.md):
//!
//! ```text
//! SULKY_FUZZ_SECONDS=600 SULKY_FUZZ_SEED=7 cargo test --release --test suite fuzz -- --nocapture
//! ```
//!
//! A failure names the target, the seed and iteration, and writes the offending input to
//! `target/fuzz-failures/`, from where it becomes a regression test. The random valid models
//! are in `fuzz_models.rs`, on the harness defined here.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::scratch;

/// SplitMix64: small, fast and good enough to pick mutations.
pub(crate) struct Rng(u64);

impl Rng {
    pub(crate) fn new(target: u64) -> Self {
        Rng(seed().wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ target.wrapping_mul(0xD1B5_4A32_D192_ED03))
    }

    pub(crate) fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in 0..n (n > 0).
    pub(crate) fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    pub(crate) fn pick<'a, T>(&mut self, xs: &'a [T]) -> &'a T {
        &xs[self.below(xs.len())]
    }

    pub(crate) fn chance(&mut self, p: f64) -> bool {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64 > 1.0 - p
    }

    /// 10^u with u uniform in [lo, hi].
    pub(crate) fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next() >> 11) as f64 / (1u64 << 53) as f64;
        10f64.powf(lo + (hi - lo) * u)
    }
}

pub(crate) fn seed() -> u64 {
    std::env::var("SULKY_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1)
}

pub(crate) fn budget() -> Duration {
    let seconds = std::env::var("SULKY_FUZZ_SECONDS")
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
        .unwrap_or(3.0);
    Duration::from_secs_f64(seconds)
}

/// Keeps the input that broke a target, and fails with where to find it.
pub(crate) fn failed(target: &str, iteration: u64, input: &str, why: &str) -> ! {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz-failures");
    let _ = std::fs::create_dir_all(&dir);
    let path = dir.join(format!("{target}-seed{}-{iteration}.txt", seed()));
    let _ = std::fs::write(&path, input);
    panic!(
        "{target}, seed {}, iteration {iteration}: {why}\ninput kept in {}\n{input}",
        seed(),
        path.display()
    );
}

/// How one target's campaign went, printed with `--nocapture`.
pub(crate) fn report(target: &str, runs: u64, accepted: u64, started: Instant) {
    println!(
        "fuzz {target}: {runs} inputs ({accepted} accepted) in {:.1} s, seed {}, no failure",
        started.elapsed().as_secs_f64(),
        seed()
    );
}

/// The binary with `args`, stdout and stderr to files (a full pipe must not look like a
/// hang), killed after `limit`; None when it had to be killed.
pub(crate) fn sulky_limited(args: &[String], dir: &Path, limit: Duration) -> Option<Output> {
    let (out, err) = (dir.join("stdout"), dir.join("stderr"));
    let mut child = Command::new(env!("CARGO_BIN_EXE_sulky"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&out).unwrap())
        .stderr(std::fs::File::create(&err).unwrap())
        .spawn()
        .expect("the sulky binary runs");
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if started.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(Duration::from_millis(2));
    };
    Some(Output {
        status,
        stdout: std::fs::read(&out).unwrap_or_default(),
        stderr: std::fs::read(&err).unwrap_or_default(),
    })
}

/// The contract, or why it was broken.
pub(crate) fn contract(o: Option<&Output>, limit: Duration) -> Result<i32, String> {
    let Some(o) = o else {
        return Err(format!("still running after {} s", limit.as_secs()));
    };
    let stderr = String::from_utf8_lossy(&o.stderr);
    match o.status.code() {
        _ if stderr.contains("panicked") => Err(format!("panicked:\n{stderr}")),
        Some(code @ 0..=4) => Ok(code),
        code => Err(format!("exit {code:?} (killed by a signal?):\n{stderr}")),
    }
}

pub(crate) const PROCESS_LIMIT: Duration = Duration::from_secs(60);

pub(crate) fn command_line(args: &[String]) -> String {
    args.iter()
        .map(|a| format!("'{a}'"))
        .collect::<Vec<_>>()
        .join(" ")
}

// ---------------------------------------------------------------------------------------
// Model files
// ---------------------------------------------------------------------------------------

/// Every model shipped in models/, as (path, text).
pub(crate) fn shipped_models() -> Vec<(PathBuf, String)> {
    let mut out = Vec::new();
    let mut dirs = vec![Path::new(env!("CARGO_MANIFEST_DIR")).join("models")];
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "yaml") {
                // The 10,000-bead chain is the large-model test's; its mutants are too slow
                // to derive by the thousand.
                if !path.ends_with("chain-10000.yaml") {
                    out.push((path.clone(), std::fs::read_to_string(&path).unwrap()));
                }
            }
        }
    }
    out.sort();
    out
}

/// Tokens a mutation inserts: YAML syntax, model keys, hostile numbers and units.
const TOKENS: &[&str] = &[
    "sulky: 1",
    "sulky: 2",
    "sulky: \"1\"",
    "type: spring",
    "type: mass",
    "type: damper",
    "type: force",
    "type: inertia",
    "type: wheel",
    "type: gravity",
    "between: [x, 0]",
    "count: 3",
    "count: 0",
    "count: 1e9",
    "for: i in 1..n",
    "for: i in 5..1",
    "[kg]",
    "[N/m]",
    "[m]",
    "[rad]",
    "[s]",
    "[lb]",
    "[Hz]",
    "1e308",
    "-1e308",
    "NaN",
    ".nan",
    ".inf",
    "-.inf",
    "0",
    "-0",
    "1e-320",
    "5e-324",
    "x[0]",
    "x[n+1]",
    "'",
    "\"",
    "{",
    "}",
    "[",
    "]",
    ":",
    ": ",
    "- ",
    ",",
    "&a",
    "*a",
    "!!str",
    "!custom",
    "!!binary",
    "~",
    "null",
    "true",
    "<<: *a",
    "sin(t)",
    "1/0",
    "sqrt(-1)",
    "log(0)",
    "x'",
    "x''",
    "theta''",
    "#",
    "\t",
    "\u{feff}",
    "é",
    "\u{0}",
    "parameters:",
    "coordinates:",
    "components:",
    "inputs:",
    "lagrangian:",
    "kinetic: \"0\"",
    "potential: q^2",
    "equations:",
    "matrices:",
    "simulate:",
    "t-end: 1",
    "t-end: 0",
    "method: exact",
    "method: bogus",
    "dt: 0",
    "initial: 1",
    "rate: 1e300",
    "units: none",
    "units: imperial",
    "stiffness: -1",
    "value: 0",
    "---",
    "...",
    "? ",
    "|",
    ">",
    "%YAML 1.2",
];

/// One to four random mutations of `text`: bytes, tokens, lines, a splice from `other`.
pub(crate) fn mutate(rng: &mut Rng, text: &str, other: &str) -> String {
    let mut bytes = text.as_bytes().to_vec();
    for _ in 0..1 + rng.below(4) {
        let n = bytes.len().max(1);
        match rng.below(9) {
            0 => {
                // Flip a bit.
                if !bytes.is_empty() {
                    let i = rng.below(bytes.len());
                    bytes[i] ^= 1 << rng.below(8);
                }
            }
            1 => {
                let i = rng.below(n).min(bytes.len());
                bytes.insert(i, rng.next() as u8);
            }
            2 => {
                // Delete a range.
                let i = rng.below(n).min(bytes.len());
                let j = (i + 1 + rng.below(16)).min(bytes.len());
                bytes.drain(i..j);
            }
            3 => {
                let i = rng.below(n).min(bytes.len());
                bytes.truncate(i);
            }
            4 => {
                let i = rng.below(n).min(bytes.len());
                let token = rng.pick(TOKENS).as_bytes();
                bytes.splice(i..i, token.iter().copied());
            }
            _ => {
                // Line-level: delete, duplicate, swap, re-indent, replace a word, splice.
                let s = String::from_utf8_lossy(&bytes).into_owned();
                let mut lines: Vec<String> = s.lines().map(String::from).collect();
                if lines.is_empty() {
                    lines.push(String::new());
                }
                let i = rng.below(lines.len());
                match rng.below(6) {
                    0 => {
                        lines.remove(i);
                    }
                    1 => {
                        let l = lines[i].clone();
                        lines.insert(i, l);
                    }
                    2 => {
                        let j = rng.below(lines.len());
                        lines.swap(i, j);
                    }
                    3 => {
                        if rng.chance(0.5) {
                            lines[i].insert_str(0, "  ");
                        } else {
                            lines[i] = lines[i].trim_start().to_string();
                        }
                    }
                    4 => {
                        let words: Vec<&str> = lines[i]
                            .split(|c: char| !c.is_alphanumeric() && c != '_')
                            .filter(|w| !w.is_empty())
                            .collect();
                        if !words.is_empty() {
                            let w = rng.pick(&words).to_string();
                            let token = TOKENS[rng.below(TOKENS.len())];
                            lines[i] = lines[i].replacen(&w, token, 1);
                        }
                    }
                    _ => {
                        let donor: Vec<&str> = other.lines().collect();
                        if !donor.is_empty() {
                            lines.insert(i, rng.pick(&donor).to_string());
                        }
                    }
                }
                bytes = (lines.join("\n") + "\n").into_bytes();
            }
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

/// Loads `text` in this process; a panic or a diagnostic outside the file is a failure.
pub(crate) fn load_cleanly(text: &str) -> Result<bool, String> {
    let outcome =
        std::panic::catch_unwind(|| match sulky::model::load_str(text, "fuzz.yaml", &[]) {
            Ok(_) => Ok(true),
            Err(e) => {
                if e.diagnostics.0.is_empty() {
                    return Err("an error without a diagnostic".to_string());
                }
                for d in &e.diagnostics.0 {
                    if d.span.start > d.span.end || d.span.end > text.len() {
                        return Err(format!("a span outside the file: {d:?}"));
                    }
                }
                let _ = e.to_string();
                Ok(false)
            }
        });
    outcome.unwrap_or_else(|_| Err("panicked".to_string()))
}

#[test]
fn model_files_load_or_fail_with_located_diagnostics() {
    let models = shipped_models();
    let mut rng = Rng::new(1);
    let started = Instant::now();
    let (mut runs, mut accepted) = (0u64, 0u64);
    while started.elapsed() < budget() {
        let text = if rng.chance(0.05) {
            // Random bytes, sometimes valid UTF-8 only.
            let n = rng.below(400);
            let bytes: Vec<u8> = (0..n).map(|_| rng.next() as u8).collect();
            String::from_utf8_lossy(&bytes).into_owned()
        } else {
            let (_, base) = rng.pick(&models);
            let (_, other) = rng.pick(&models);
            mutate(&mut rng, base, other)
        };
        let clock = Instant::now();
        match load_cleanly(&text) {
            Ok(ok) => accepted += u64::from(ok),
            Err(why) => failed("model", runs, &text, &why),
        }
        if clock.elapsed() > Duration::from_secs(20) {
            failed("model", runs, &text, "took more than 20 s to load");
        }
        runs += 1;
    }
    report("model files", runs, accepted, started);
}

#[test]
fn mutated_models_hold_the_contract_in_every_command() {
    // Through the binary: mutants that load go on to be derived, linearised and simulated.
    let models = shipped_models();
    let dir = scratch("fuzz-commands");
    let mut rng = Rng::new(2);
    let started = Instant::now();
    let (mut runs, mut accepted) = (0u64, 0u64);
    while started.elapsed() < budget() {
        let (_, base) = rng.pick(&models);
        let (_, other) = rng.pick(&models);
        let text = mutate(&mut rng, base, other);
        if load_cleanly(&text) != Ok(true) {
            continue;
        }
        std::fs::write(dir.join("m.yaml"), &text).unwrap();
        let command = rng.pick(&["check", "eom", "modes", "simulate"]).to_string();
        let mut args = vec![command.clone(), "m.yaml".into()];
        if command == "simulate" {
            args.extend(
                ["--t-end", "0.05", "--max-steps", "20000", "-o", "out.csv"].map(String::from),
            );
        }
        let o = sulky_limited(&args, &dir, PROCESS_LIMIT);
        match contract(o.as_ref(), PROCESS_LIMIT) {
            Ok(code) => accepted += u64::from(code == 0),
            Err(why) => failed(
                "commands",
                runs,
                &text,
                &format!("{}: {why}", command_line(&args)),
            ),
        }
        runs += 1;
    }
    report("mutated models through the binary", runs, accepted, started);
}

// ---------------------------------------------------------------------------------------
// Shards for merge
// ---------------------------------------------------------------------------------------

#[test]
fn merge_rejects_or_accepts_mutated_shards_without_panicking() {
    let dir = scratch("fuzz-merge");
    let model = format!(
        "{}/models/thesis/disk-newton.yaml",
        env!("CARGO_MANIFEST_DIR")
    );
    let parts: Vec<String> = (0..2).map(|i| format!("part{i}.csv")).collect();
    for (i, part) in parts.iter().enumerate() {
        let args: Vec<String> = [
            "sweep",
            &model,
            "--vary",
            "k=linspace(10, 2000, 12)",
            "--vary",
            "c=linspace(0, 2*sqrt(k*m), 5)",
            "--metric",
            "amplitude(theta)",
            "--shard",
            &format!("{i}/2"),
            "-o",
            part,
        ]
        .map(String::from)
        .to_vec();
        let o = sulky_limited(&args, &dir, PROCESS_LIMIT).unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let originals: Vec<(PathBuf, String)> = parts
        .iter()
        .flat_map(|p| [dir.join(p), dir.join(format!("{p}.manifest.json"))])
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p, text)
        })
        .collect();
    let merge: Vec<String> = ["merge", "-o", "all.csv", "part0.csv", "part1.csv"]
        .map(String::from)
        .to_vec();
    let mut rng = Rng::new(4);
    let started = Instant::now();
    let (mut runs, mut accepted) = (0u64, 0u64);
    while started.elapsed() < budget() {
        for (path, text) in &originals {
            std::fs::write(path, text).unwrap();
        }
        let (path, text) = rng.pick(&originals);
        let other = &rng.pick(&originals).1;
        let mutant = mutate(&mut rng, text, other);
        std::fs::write(path, &mutant).unwrap();
        let o = sulky_limited(&merge, &dir, PROCESS_LIMIT);
        match contract(o.as_ref(), PROCESS_LIMIT) {
            Ok(0) => accepted += 1,
            Ok(1) => {}
            Ok(code) => failed(
                "merge",
                runs,
                &mutant,
                &format!("exit {code} (a bad shard is exit 1)"),
            ),
            Err(why) => failed("merge", runs, &mutant, &why),
        }
        runs += 1;
    }
    report("merge shards", runs, accepted, started);
}

// ---------------------------------------------------------------------------------------
// Command lines
// ---------------------------------------------------------------------------------------

const COMMANDS: &[&str] = &[
    "run", "simulate", "sweep", "optimize", "merge", "check", "eom", "modes", "frf", "compare",
    "schema", "expr", "bogus", "",
];

/// Flags with the values they are tried with: good ones, and hostile ones. Values are kept
/// small enough that a correct run finishes quickly (no t-end of 10¹² with a tiny step).
const FLAGS: &[(&str, &[&str])] = &[
    (
        "--t-end",
        &[
            "1", "0.2", "0", "-1", "NaN", "inf", "1e308", "1e13", "abc", "", "1 [s]",
        ],
    ),
    (
        "--method",
        &[
            "auto", "exact", "dopri5", "ode45", "rk4", "newmark", "hht", "rodas4", "bogus", "",
        ],
    ),
    ("--dt", &["1e-3", "0.01", "0", "-1", "NaN", "1e300", "x"]),
    ("--rtol", &["1e-6", "0", "1e-20", "2", "NaN"]),
    ("--atol", &["1e-9", "0", "-1", "inf"]),
    ("--output-step", &["0.01", "1e-300", "0", "-0.1", "NaN"]),
    ("--alpha", &["-0.1", "0.5", "-1", "NaN"]),
    ("--rho-inf", &["0.8", "2", "-0.5"]),
    (
        "--max-steps",
        &["10", "0", "-5", "1e3", "18446744073709551616"],
    ),
    (
        "--set",
        &[
            "k=60", "k=", "=1", "k=1 [kg]", "nope=1", "k=1/0", "k=NaN", "m=0",
        ],
    ),
    ("--at", &["theta=0.1", "theta'=1", "x=1", "theta=abc"]),
    (
        "--vary",
        &[
            "k=linspace(10, 100, 3)",
            "k=[1, 2]",
            "k=1..2",
            "k=linspace(0, 1, 0)",
            "k=logspace(0, 400, 3)",
            "q=1",
        ],
    ),
    (
        "--metric",
        &[
            "amplitude(theta)",
            "peak(abs(theta))",
            "rms(theta)",
            "bogus(theta)",
            "",
        ],
    ),
    ("--jobs", &["1", "2", "0", "100000", "-1"]),
    ("--shard", &["0/2", "1/2", "2/2", "0/0", "auto", "x"]),
    ("--format", &["json", "text", "csv", "latex", "xml"]),
    ("--input", &["x1", "nope", ""]),
    ("--output", &["theta", "nope"]),
    ("--points", &["10", "0", "1000000000"]),
    ("--from", &["0.1", "-1", "NaN"]),
    ("--to", &["10", "0", "1e300"]),
    ("--count", &["3", "0", "-1"]),
    ("--minimize", &["peak(abs(theta))", "bogus"]),
    ("--settle", &["0", "1", "-1", "NaN"]),
    ("-o", &["out.csv", "m.yaml", "sub/out.csv", "."]),
    ("--max-input", &["1", "0", "-1", "100000"]),
    ("--resume", &[]),
    ("--linear", &[]),
    ("--help", &[]),
];

#[test]
fn random_command_lines_are_used_or_refused_cleanly() {
    let dir = scratch("fuzz-cli");
    let model = std::fs::read_to_string(format!(
        "{}/models/thesis/disk-newton.yaml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    std::fs::write(dir.join("m.yaml"), &model).unwrap();
    let mut rng = Rng::new(5);
    let started = Instant::now();
    let (mut runs, mut accepted) = (0u64, 0u64);
    while started.elapsed() < budget() {
        let mut args: Vec<String> = Vec::new();
        let command = rng.pick(COMMANDS).to_string();
        if !command.is_empty() {
            args.push(command.clone());
        }
        if command != "schema" && rng.chance(0.9) {
            args.push(
                if rng.chance(0.9) {
                    "m.yaml"
                } else {
                    "missing.yaml"
                }
                .into(),
            );
        }
        for _ in 0..rng.below(6) {
            let (flag, values) = rng.pick(FLAGS);
            args.push(flag.to_string());
            if !values.is_empty() {
                args.push(rng.pick(values).to_string());
            }
        }
        // A heavy but correct combination would only measure patience: keep the work small.
        if args.iter().any(|a| a == "--dt") && !args.iter().any(|a| a == "--t-end") {
            args.extend(["--t-end".into(), "0.5".into()]);
        }
        std::fs::write(dir.join("m.yaml"), &model).unwrap();
        let o = sulky_limited(&args, &dir, PROCESS_LIMIT);
        match contract(o.as_ref(), PROCESS_LIMIT) {
            Ok(code) => accepted += u64::from(code == 0),
            Err(why) => failed("cli", runs, &command_line(&args), &why),
        }
        runs += 1;
    }
    report("command lines", runs, accepted, started);
}
