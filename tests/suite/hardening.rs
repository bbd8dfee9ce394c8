//! The whole pipeline on hostile input, through the binary: degenerate models that `check`
//! must judge, huge models, bad options, diverging and stiff solves. Every case is a fault a
//! user met; the exit codes are the contract of docs/cli.md. Files and processes (shards,
//! interrupted runs, full disks, inputs that are not files) are in `hardening_files.rs`.

use crate::common;

use std::path::Path;

use common::{json, scratch, stderr, stdout, sulky};

/// Writes `text` as `name` in `dir` and returns its path as a string.
pub(crate) fn file(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

/// No panic, no crash by signal: an exit code of the contract.
pub(crate) fn assert_contract(o: &std::process::Output, what: &str) {
    let code = o.status.code();
    assert!(
        matches!(code, Some(0..=4)) && !stderr(o).contains("panicked"),
        "{what}: exit {code:?}\n{}",
        stderr(o)
    );
}

/// The CSV written by `simulate`: the header and the rows as numbers.
pub(crate) fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

const SPRING_ONLY: &str = "sulky: 1\nname: a\ncoordinates:\n  q: {unit: m}\ncomponents:\n  - {type: spring, between: [q, 0], stiffness: \"1 [N/m]\"}\n";
const ALGEBRAIC: &str =
    "sulky: 1\nname: b\ncoordinates:\n  q: {unit: m}\nequations:\n  q: \"0 = q - 1\"\n";
const NO_KINETIC: &str = "sulky: 1\nname: f\ncoordinates:\n  q: {unit: m}\nlagrangian:\n  kinetic: \"0\"\n  potential: \"1/2*(1 [N/m])*q^2\"\n";
pub(crate) const SUBNORMAL_MASS: &str = "sulky: 1\nname: c\nparameters:\n  m: 1e-320 [kg]\ncoordinates:\n  q: {unit: m, initial: 1}\ncomponents:\n  - {type: mass, coordinate: q, value: m}\n  - {type: spring, between: [q, 0], stiffness: \"1 [N/m]\"}\n";
pub(crate) const SPRING_AND_DAMPER: &str = "sulky: 1\nname: d\ncoordinates:\n  q: {unit: m, initial: 1}\ncomponents:\n  - {type: spring, between: [q, 0], stiffness: \"1 [N/m]\"}\n  - {type: damper, between: [q, 0], coefficient: \"2 [N*s/m]\"}\n";
const DENORMAL_WITH_DAMPER: &str = "sulky: 1\nname: e\nparameters:\n  m: 5e-324 [kg]\ncoordinates:\n  q: {unit: m, initial: 1}\ncomponents:\n  - {type: mass, coordinate: q, value: m}\n  - {type: damper, between: [q, 0], coefficient: \"1 [N*s/m]\"}\n";
const EMPTY: &str = "sulky: 1\nname: g\ncoordinates:\n  q: {unit: m}\ncomponents: []\n";

#[test]
fn models_without_dynamics_are_errors_at_check_and_refused_later() {
    let dir = scratch("no-dynamics");
    for (name, text) in [
        ("spring-only.yaml", SPRING_ONLY),
        ("algebraic.yaml", ALGEBRAIC),
        ("no-kinetic.yaml", NO_KINETIC),
        ("subnormal-mass.yaml", SUBNORMAL_MASS),
    ] {
        let path = file(&dir, name, text);
        let o = sulky(&["check", &path]);
        assert_eq!(o.status.code(), Some(3), "{name}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(err.contains("the model has no dynamics"), "{name}: {err}");
        assert!(
            err.contains(&format!("{name}:")),
            "points into the file: {err}"
        );
        let csv = dir.join("out.csv");
        let o = sulky(&[
            "simulate",
            &path,
            "--t-end",
            "0.1",
            "-o",
            &csv.display().to_string(),
        ]);
        assert_eq!(o.status.code(), Some(1), "{name}: {}", stderr(&o));
        assert!(stderr(&o).contains("no dynamics"), "{name}: {}", stderr(&o));
        for method in ["newmark", "rodas4", "dopri5", "exact"] {
            let o = sulky(&[
                "simulate", &path, "--t-end", "0.1", "--dt", "0.01", "--method", method,
            ]);
            assert_eq!(o.status.code(), Some(1), "{name} {method}: {}", stderr(&o));
        }
        let run = dir.join("run");
        let o = sulky(&["run", &path, "-o", &run.display().to_string()]);
        assert_eq!(o.status.code(), Some(1), "{name}: {}", stderr(&o));
        for args in [vec!["eom", &path], vec!["modes", &path]] {
            assert_contract(&sulky(&args), &format!("{args:?}"));
        }
        let o = sulky(&["modes", &path, "--format", "json"]);
        assert_eq!(
            json(&o)["verdict"],
            "no dynamics (every eigenvalue is infinite: no coordinate has mass or damping)",
            "{name}"
        );
    }
}

#[test]
fn a_coordinate_in_no_equation_is_an_error_naming_it() {
    let dir = scratch("undetermined");
    let path = file(&dir, "empty.yaml", EMPTY);
    let o = sulky(&["check", &path]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("`q` appears in no equation"), "{err}");
    assert!(err.contains("empty.yaml:4:3"), "at its declaration: {err}");
    assert!(!stdout(&o).contains("stability"), "{}", stdout(&o));
}

#[test]
fn first_order_models_warn_at_check_and_relax_as_their_closed_form() {
    // c q' + k q = 0 with c = 2, k = 1, q(0) = 1: q = e^(−t/2).
    let dir = scratch("first-order");
    let path = file(&dir, "kelvin.yaml", SPRING_AND_DAMPER);
    let o = sulky(&["check", &path]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("the model is first order"),
        "{}",
        stderr(&o)
    );
    for method in ["exact", "dopri5", "rodas4", "newmark", "hht"] {
        let csv = dir.join(format!("{method}.csv"));
        let o = sulky(&[
            "simulate",
            &path,
            "--t-end",
            "2",
            "--method",
            method,
            "--dt",
            "1e-3",
            "--output-step",
            "0.5",
            "-o",
            &csv.display().to_string(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{method}: {}", stderr(&o));
        let (header, rows) = read_csv(&csv);
        assert_eq!(header, ["t", "q", "q'"]);
        for r in &rows {
            let (t, q, v) = (r[0], r[1], r[2]);
            let tol = if method == "newmark" { 1e-6 } else { 1e-7 };
            assert!((q - (-t / 2.0).exp()).abs() < tol, "{method} q({t}) = {q}");
            assert!(
                (v + 0.5 * (-t / 2.0).exp()).abs() < 10.0 * tol,
                "{method} q'({t}) = {v}"
            );
        }
    }
}

#[test]
fn a_subnormal_mass_beside_a_damper_is_massless_everywhere() {
    // 5e-324 kg: its reciprocal overflows; taken as massless, c q' = 0 keeps q = 1.
    let dir = scratch("denormal");
    let path = file(&dir, "denormal.yaml", DENORMAL_WITH_DAMPER);
    let o = sulky(&["check", &path]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("negligible mass"), "{}", stderr(&o));
    let o = sulky(&["modes", &path, "--format", "json"]);
    let j = json(&o);
    assert!(j["notes"].to_string().contains("negligible mass"), "{j}");
    let classes: Vec<String> = j["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["class"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(classes, ["rigid-body", "infinite"], "{j}");
    let csv = dir.join("out.csv");
    let o = sulky(&[
        "simulate",
        &path,
        "--t-end",
        "1",
        "-o",
        &csv.display().to_string(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("negligible mass"), "{}", stderr(&o));
    let (_, rows) = read_csv(&csv);
    assert!(
        rows.iter()
            .all(|r| (r[1] - 1.0).abs() < 1e-15 && r[2].abs() < 1e-15),
        "{rows:?}"
    );
}

#[test]
fn a_tiny_normal_mass_keeps_its_mode_at_its_true_frequency() {
    // m = 1e-300 kg on k = 1e10 N/m: ω = √(k/m) = 1e155 rad/s, where ω² overflows. The mass
    // is normal and alone in M, so it is a mass: an undamped mode, not a rigid-body one.
    let dir = scratch("tiny-mass");
    let text = "sulky: 1\nname: tiny\nparameters:\n  m: 1e-300 [kg]\n  k: 1e10 [N/m]\ncoordinates:\n  q: {unit: m}\ncomponents:\n  - {type: mass, coordinate: q, value: m}\n  - {type: spring, between: [q, 0], stiffness: k}\n";
    let path = file(&dir, "tiny.yaml", text);
    let o = sulky(&["modes", &path, "--format", "json"]);
    let j = json(&o);
    let mode = &j["modes"][0];
    assert_eq!(mode["class"], "undamped", "{j}");
    let w = mode["natural_frequency"].as_f64().unwrap();
    assert!((w / 1e155 - 1.0).abs() < 1e-12, "ω = {w}");
}

#[test]
fn degenerate_models_never_panic_in_any_command() {
    let dir = scratch("degenerate");
    for (name, text) in [
        ("a.yaml", SPRING_ONLY),
        ("b.yaml", ALGEBRAIC),
        ("c.yaml", SUBNORMAL_MASS),
        ("d.yaml", SPRING_AND_DAMPER),
        ("e.yaml", DENORMAL_WITH_DAMPER),
        ("f.yaml", NO_KINETIC),
        ("g.yaml", EMPTY),
    ] {
        let path = file(&dir, name, text);
        let out = dir.join("o").display().to_string();
        let commands: Vec<Vec<&str>> = vec![
            vec!["check", &path],
            vec!["eom", &path],
            vec!["eom", &path, "--format", "json"],
            vec!["modes", &path],
            vec!["simulate", &path, "--t-end", "0.1", "-o", &out],
            vec!["run", &path, "-o", &out],
            vec!["frf", &path, "--input", "q", "--output", "q"],
            vec![
                "sweep",
                &path,
                "--vary",
                "m=[1e-320, 1]",
                "--metric",
                "peak(abs(q))",
                "--t-end",
                "0.1",
            ],
            vec![
                "sweep",
                &path,
                "--vary",
                "m=[1e-320, 1]",
                "--metric",
                "amplitude(q)",
            ],
        ];
        for args in commands {
            assert_contract(&sulky(&args), &format!("{name} {args:?}"));
        }
    }
}

/// Runs the binary with `args` from a shell that first runs `prelude` (limits, traps).
pub(crate) fn sulky_after(prelude: &str, args: &[&str]) -> std::process::Output {
    let mut line = format!("{prelude}; exec \"$0\"");
    for k in 1..=args.len() {
        line.push_str(&format!(" \"${{{k}}}\""));
    }
    std::process::Command::new("sh")
        .arg("-c")
        .arg(line)
        .arg(env!("CARGO_BIN_EXE_sulky"))
        .args(args)
        .output()
        .expect("sh runs")
}

/// Runs the binary with its address space limited to `kib` KiB, so that a model's n×n
/// matrices cannot be allocated next to the rest.
pub(crate) fn sulky_within(kib: u64, args: &[&str]) -> std::process::Output {
    sulky_after(&format!("ulimit -v {kib}"), args)
}

/// Every method on the chain of `count` masses within `kib` KiB of address space, or refused
/// at once with the memory it would need and what fits; so are the model commands.
fn chain_fits(count: usize, kib: u64) {
    let chain = format!(
        "{}/models/examples/chain-10000.yaml",
        env!("CARGO_MANIFEST_DIR")
    );
    let n = format!("N={count}");
    let dir = scratch(&format!("chain-{count}"));
    let csv = dir.join("out.csv").display().to_string();
    let common = ["--set", n.as_str(), "--t-end", "0.05", "--dt", "1e-3"];
    for method in [
        "dopri5",
        "rk4",
        "newmark",
        "hht",
        "generalized-alpha",
        "rodas4",
    ] {
        let mut args = vec!["simulate", &chain, "--method", method, "-o", &csv];
        args.extend(common);
        let o = sulky_within(kib, &args);
        assert_eq!(o.status.code(), Some(0), "{method}: {}", stderr(&o));
    }
    let mut args = vec!["simulate", &chain, "--method", "exact"];
    args.extend(common);
    let o = sulky_within(kib, &args);
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("GiB") && err.contains("newmark"), "{err}");
    for command in ["check", "eom", "modes"] {
        let o = sulky_within(kib, &[command, &chain, "--set", &n]);
        assert_eq!(o.status.code(), Some(0), "{command}: {}", stderr(&o));
    }
    if count * count * 64 <= 1 << 30 {
        // Its dense frequency response fits the budget: nothing to refuse.
        return;
    }
    let o = sulky_within(
        kib,
        &[
            "sweep",
            &chain,
            "--set",
            &n,
            "--vary",
            "k=[1000, 2000]",
            "--metric",
            "amplitude(x[1])",
        ],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("budget"), "{}", stderr(&o));
}

#[test]
fn a_4000_coordinate_chain_runs_without_any_n_by_n_matrix() {
    // One dense 4000×4000 matrix is 128 MB; the solvers used to hold five.
    chain_fits(4000, 512 * 1024);
}

#[test]
#[ignore = "heavy: about 30 s; cargo test --test suite hardening -- --ignored"]
fn a_10000_coordinate_chain_runs_in_1_gib_or_is_refused_at_once() {
    chain_fits(10_000, 1024 * 1024);
}

#[test]
fn a_diverging_simulation_keeps_its_rows_marked_partial_and_exits_4() {
    // The thesis's Appendix B grows like e^(3.47 t): rk4 at 0.01 s overflows near t = 3.
    let dir = scratch("partial");
    let model = format!(
        "{}/models/thesis/appendix-b-as-coded.yaml",
        env!("CARGO_MANIFEST_DIR")
    );
    let csv = dir.join("out.csv");
    std::fs::write(&csv, "earlier result\n").unwrap();
    let args = [
        "simulate", &model, "--t-end", "1000", "--method", "rk4", "--dt", "0.01",
    ];
    let mut with_file = args.to_vec();
    let out = csv.display().to_string();
    with_file.extend(["-o", &out]);
    let o = sulky(&with_file);
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("out.partial.csv (incomplete)"),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), "earlier result\n");
    let (header, rows) = read_csv(&dir.join("out.partial.csv"));
    assert_eq!(header[0], "t");
    let last = rows.last().unwrap()[0];
    assert!(
        rows.len() > 100 && last > 2.0 && last < 10.0,
        "{} rows to t = {last}",
        rows.len()
    );
    assert!(rows.iter().flatten().all(|v| v.is_finite()));
    // JSON says so; stdout CSV gets the rows and a note.
    let mut json_args = args.to_vec();
    json_args.extend(["--format", "json"]);
    let o = sulky(&json_args);
    assert_eq!(o.status.code(), Some(4));
    let j = json(&o);
    assert_eq!(j["complete"], false);
    assert!(j["failure"].as_str().unwrap().contains("diverged"), "{j}");
    assert_eq!(j["t"].as_array().unwrap().len(), rows.len());
    let o = sulky(&args);
    assert_eq!(o.status.code(), Some(4));
    assert_eq!(stdout(&o).lines().count(), rows.len() + 1);
    assert!(stderr(&o).contains("incomplete"));
    // The report folder holds them too.
    let report = dir.join("report").display().to_string();
    let mut run = vec![
        "run", &model, "--t-end", "1000", "--method", "rk4", "--dt", "0.01",
    ];
    run.extend(["-o", &report]);
    let o = sulky(&run);
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    assert!(dir.join("report/trajectory.partial.csv").exists());
    assert!(
        std::fs::read_to_string(dir.join("report/report.md"))
            .unwrap()
            .contains("incomplete")
    );
}

#[test]
fn bad_options_are_usage_errors_named_by_their_flag_before_any_work() {
    let dir = scratch("options");
    let sdof = format!("{}/models/examples/sdof.yaml", env!("CARGO_MANIFEST_DIR"));
    let out = dir.join("out.csv").display().to_string();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--t-end", "0"], "--t-end"),
        (vec!["--t-end", "1e308"], "at most 1e12 s"),
        (vec!["--t-end", "inf"], "--t-end"),
        (vec!["--t-end", "1", "--rtol", "0"], "--rtol"),
        (vec!["--t-end", "1", "--rtol", "1e-20"], "--rtol"),
        (vec!["--t-end", "1", "--atol=-1"], "--atol"),
        (vec!["--t-end", "1", "--dt", "NaN"], "--dt"),
        (vec!["--t-end", "1", "--output-step", "0"], "--output-step"),
        (vec!["--t-end", "1e9", "--output-step", "1"], "rows"),
        (vec!["--t-end", "1", "--method", "rk4"], "--dt"),
        (vec!["--t-end", "1", "--method", "newmark"], "--dt"),
        (
            vec!["--t-end", "10", "--method", "rk4", "--dt", "1e-9"],
            "budget",
        ),
        (
            vec![
                "--t-end", "1", "--method", "hht", "--dt", "0.01", "--alpha", "0.5",
            ],
            "--alpha",
        ),
        (vec!["--t-end", "1", "--rho-inf", "2"], "--rho-inf"),
        (vec!["--t-end", "1", "--method", "bogus"], "possible values"),
        (vec!["--t-end", "1", "--max-steps", "0"], "--max-steps"),
    ];
    for (extra, says) in cases {
        let mut args = vec!["simulate", &sdof, "-o", &out];
        args.extend(&extra);
        let started = std::time::Instant::now();
        let o = sulky(&args);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{extra:?}: {}", stderr(&o));
        assert!(
            started.elapsed().as_secs() < 20,
            "{extra:?} is refused at once"
        );
        assert!(!Path::new(&out).exists(), "{extra:?}: nothing written");
    }
    // The same checks hold for sweeps and for the model's own `simulate:` section.
    let disk = format!(
        "{}/models/thesis/disk-newton.yaml",
        env!("CARGO_MANIFEST_DIR")
    );
    for extra in [
        vec!["--jobs", "100000"],
        vec!["--settle", "NaN"],
        vec!["--t-end", "0"],
    ] {
        let mut args = vec![
            "sweep",
            &disk,
            "--vary",
            "k=[10, 20]",
            "--metric",
            "peak(abs(theta))",
        ];
        args.extend(&extra);
        let o = sulky(&args);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", stderr(&o));
    }
    let text = "sulky: 1\nname: m\ncoordinates:\n  x: {unit: m, initial: 1}\ncomponents:\n  - {type: mass, coordinate: x, value: \"1 [kg]\"}\n  - {type: spring, between: [x, 0], stiffness: \"1 [N/m]\"}\nsimulate: {t-end: 1, method: rk4}\n";
    let m = file(&dir, "m.yaml", text);
    let o = sulky(&["simulate", &m]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("rk4 is a fixed-step method"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_failing_stiff_solver_does_not_suggest_itself() {
    // A finite-time singularity: x'' = 2x³ with x(0) = x'(0) = 1 is x = 1/(1 − t), which
    // blows up at t = 1; no step size gets past it.
    let dir = scratch("rodas-advice");
    let blow = "sulky: 1\nunits: none\ncoordinates:\n  x: {initial: 1, rate: 1}\nequations:\n  x: \"x'' = 2*x^3\"\n";
    let m = file(&dir, "blow.yaml", blow);
    for (method, suggests) in [("rodas4", false), ("dopri5", true)] {
        let o = sulky(&["simulate", &m, "--t-end", "2", "--method", method]);
        assert_eq!(o.status.code(), Some(4), "{method}: {}", stderr(&o));
        let err = stderr(&o);
        assert_eq!(
            err.contains("rodas4, may get through"),
            suggests,
            "{method}: {err}"
        );
    }
}

#[test]
fn exact_on_a_very_stiff_oscillator_keeps_its_energy_or_refuses() {
    // An undamped 1 kg oscillator at k = 1e16 and 1e18 N/m: the automatic method (exact) used
    // to lose 69 % of the energy, and at 1e18 to report a velocity 1e9 times too large, exit 0.
    let dir = scratch("stiff-exact");
    for k in ["1e16", "1e18"] {
        let model = file(
            &dir,
            &format!("osc-{k}.yaml"),
            &format!(
                "sulky: 1\nname: stiff\nparameters:\n  k: {k} [N/m]\ncoordinates:\n  x: {{unit: m, initial: 1e-3}}\ncomponents:\n  - {{type: mass, coordinate: x, value: \"1 [kg]\"}}\n  - {{type: spring, between: [x, 0], stiffness: k}}\n"
            ),
        );
        let out = dir.join(format!("osc-{k}.csv"));
        let o = sulky(&[
            "simulate",
            &model,
            "--t-end",
            "1",
            "--output-step",
            "0.001",
            "-o",
            &out.display().to_string(),
        ]);
        assert_contract(&o, k);
        if o.status.code() == Some(4) {
            assert!(stderr(&o).contains("cannot be trusted"), "{}", stderr(&o));
            continue;
        }
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let (header, rows) = read_csv(&out);
        assert_eq!(header, ["t", "x", "x'"]);
        let stiffness: f64 = k.parse().unwrap();
        let energy = |r: &[f64]| 0.5 * stiffness * r[1] * r[1] + 0.5 * r[2] * r[2];
        let e0 = energy(&rows[0]);
        let worst = rows
            .iter()
            .map(|r| (energy(r) / e0 - 1.0).abs())
            .fold(0.0, f64::max);
        assert_eq!(rows.len(), 1001);
        assert!(worst < 1e-6, "k = {k}: relative energy error {worst:e}");
    }
}

#[test]
fn decayed_values_are_written_with_an_exponent() {
    // A damped oscillator decays to 1e-200 and below over 50 s: every field stays short
    // (it used to be written with hundreds of zeros) and reads back as the same double.
    let dir = scratch("decay");
    let model = file(
        &dir,
        "decay.yaml",
        "sulky: 1\nname: decay\ncoordinates:\n  x: {unit: m, initial: 1}\ncomponents:\n  - {type: mass, coordinate: x, value: \"1 [kg]\"}\n  - {type: spring, between: [x, 0], stiffness: \"400 [N/m]\"}\n  - {type: damper, between: [x, 0], coefficient: \"24 [N*s/m]\"}\n",
    );
    let out = dir.join("decay.csv");
    let o = sulky(&[
        "simulate",
        &model,
        "--t-end",
        "50",
        "--output-step",
        "0.01",
        "-o",
        &out.display().to_string(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let longest = text.split([',', '\n']).map(str::len).max().unwrap();
    assert!(longest <= 24, "a field of {longest} characters");
    let (_, rows) = read_csv(&out);
    let last = rows.last().unwrap();
    // x(t) = e^(−12 t)(cos 16t + ¾ sin 16t): at t = 50 about 1e-261.
    assert!(last[1].abs() < 1e-250 && last[1] != 0.0, "{last:?}");
}

#[test]
fn an_input_that_drives_nothing_is_a_warning_at_check() {
    let dir = scratch("unused-input");
    let model = file(
        &dir,
        "unused.yaml",
        "sulky: 1\nname: unused\ncoordinates:\n  x: {unit: m}\ninputs:\n  road: 0.01 [m]*sin(3 [rad/s]*t)\n  wind: 2 [m]*t\ncomponents:\n  - {type: mass, coordinate: x, value: \"1 [kg]\"}\n  - {type: spring, between: [x, road], stiffness: \"100 [N/m]\"}\n",
    );
    let o = sulky(&["check", &model]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("input `wind` is defined but no equation of motion contains it")
            && err.contains("unused.yaml:7:9"),
        "{err}"
    );
    assert!(!err.contains("input `road`"), "{err}");
    assert!(stdout(&o).contains("1 warning"), "{}", stdout(&o));
}
