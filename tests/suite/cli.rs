//! End-to-end tests of the `sulky` binary: outputs, JSON fields and exit codes of the
//! expression and model commands (`expr`, `run`, `eom`, `check`, `compare`, `schema`).
//! Simulations, plots and the values given on the command line are in `cli_outputs.rs`.

use std::process::Command;

use crate::common;
use common::*;

#[test]
fn eval_converts_quantities_to_si() {
    let o = sulky(&["expr", "eval", "4200 [lbf/ft]", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    // 4200 lbf/ft = 4200 × 4.4482216152605 N / 0.3048 m (NIST SP 811).
    let expected = 4200.0 * 4.448_221_615_260_5 / 0.3048;
    assert!((v["value"].as_f64().unwrap() - expected).abs() < 1e-9 * expected);
    assert_eq!(v["dimension"], "kg/s^2");
    let text = sulky(&[
        "expr",
        "eval",
        "sqrt(k/m)",
        "--set",
        "k=4200[lbf/ft]",
        "--set",
        "m=52.5 [lb]",
    ]);
    let out = stdout(&text);
    let (number, unit) = out.trim().split_once(' ').unwrap();
    let omega = (expected / (52.5 * 0.453_592_37)).sqrt();
    assert!((number.parse::<f64>().unwrap() - omega).abs() < 1e-12 * omega);
    assert_eq!(unit, "[1/s]");
}

#[test]
fn diff_and_simplify_print_reparsable_text() {
    let o = sulky(&["expr", "diff", "1/2*k*(R*theta - x1)^2", "theta"]);
    assert!(o.status.success());
    assert_eq!(stdout(&o).trim(), "R*k*(R*theta - x1)");
    let o = sulky(&["expr", "diff", "x'^2*m/2", "x'", "--format", "json"]);
    let v = json(&o);
    assert_eq!(v["derivative"], "m*x'");
    assert_eq!(v["variable"], "x'");
    assert_eq!(v["latex"], "m \\dot{x}");
    let o = sulky(&[
        "expr",
        "simplify",
        "x*2 + x - 3*x + y/y",
        "--format",
        "json",
    ]);
    assert_eq!(json(&o)["simplified"], "1");
    let o = sulky(&["expr", "diff", "k*x", "y"]);
    assert_eq!(stdout(&o).trim(), "0");
    assert!(stderr(&o).contains("does not depend on `y`"));
}

#[test]
fn malformed_expressions_exit_1_with_a_caret() {
    let o = sulky(&["expr", "eval", "2 * * x"]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(err.contains("expr:1:5"), "{err}");
    assert!(err.contains("    ^"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    let o = sulky(&["expr", "simplify", "sinn(x"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("unclosed `(`"));
}

#[test]
fn evaluation_errors_name_the_problem() {
    let o = sulky(&["expr", "eval", "log(x)", "--set", "x=-1"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("log of a value that is not positive"));
    let o = sulky(&["expr", "eval", "sin(2 [m])"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("length"), "{}", stderr(&o));
    let o = sulky(&["expr", "eval", "k + 1"]);
    assert!(stderr(&o).contains("--set k=VALUE"));
    let o = sulky(&["expr", "eval", "1", "--set", "nonsense"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("NAME=VALUE"));
}

#[test]
fn results_too_large_to_print_are_refused() {
    // Six time derivatives of a power tower: a small DAG whose text is megabytes.
    let o = sulky(&["expr", "simplify", "(x^x^x^x^x^x)''''''"]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{} {}",
        stdout(&o).len(),
        stderr(&o)
    );
    assert!(
        stderr(&o).contains("bytes long when printed"),
        "{}",
        stderr(&o)
    );
    assert!(o.stdout.is_empty());
}

#[test]
fn usage_errors_exit_2() {
    let o = sulky(&["expr", "frobnicate"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn run_derives_the_embedded_model() {
    let o = sulky(&["run", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["model"], "smart-sulky");
    assert_eq!(v["coordinates"], serde_json::json!(["theta", "x2"]));
    // Lagrange on the disk sketch: M = diag(I, m), K = [[R²k, 0], [0, 0]], and the body x2 is
    // left without a spring (thesis mistake 6).
    assert_eq!(v["M_symbolic"], serde_json::json!([["I", "0"], ["0", "m"]]));
    assert_eq!(
        v["K_symbolic"],
        serde_json::json!([["R^2*k", "0"], ["0", "0"]])
    );
    assert_eq!(v["no_restoring_force"], serde_json::json!(["x2"]));
    assert_eq!(v["equations"][1], "m*x2'' = 0");
    // 52.5 lb = 52.5 × 0.45359237 kg.
    let m = v["M"][1][1].as_f64().unwrap();
    assert!((m - 52.5 * 0.453_592_37).abs() < 1e-12);
    // With no arguments, the main job writes its report into ./sulky-out.
    let dir = scratch("plain-run");
    let plain = Command::new(env!("CARGO_BIN_EXE_sulky"))
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(plain.status.success(), "{}", stderr(&plain));
    assert!(stdout(&plain).contains("Equations of motion"));
    let report = std::fs::read_to_string(dir.join("sulky-out/report.md")).unwrap();
    assert!(report.contains("## Simulation"), "{report}");
    assert!(report.contains("`x2` has no restoring force"), "{report}");
    let csv = std::fs::read_to_string(dir.join("sulky-out/trajectory.csv")).unwrap();
    assert_eq!(csv.lines().next(), Some("t,theta,x2,theta',x2'"));
    assert_eq!(csv.lines().count(), 1 + 1001);
    for png in ["theta.png", "x2.png", "overview.png"] {
        let bytes = std::fs::read(dir.join("sulky-out").join(png)).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{png}");
        assert!(report.contains(&format!("![{png}]({png})")), "{report}");
    }
}

pub(crate) fn model(path: &str) -> String {
    format!("{}/models/{path}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn eom_gives_the_documented_json() {
    let o = sulky(&["eom", &model("thesis/left-arm.yaml"), "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["linear"], true);
    assert_eq!(v["coordinates"], serde_json::json!(["x1", "x2"]));
    assert_eq!(v["inputs"], serde_json::json!(["F"]));
    assert_eq!(
        v["K"],
        serde_json::json!([[4200.0, -4200.0], [-4200.0, 4200.0]])
    );
    assert_eq!(v["forcing"], serde_json::json!(["0", "F"]));
    // --set overrides a parameter before derivation.
    let o = sulky(&[
        "eom",
        &model("thesis/left-arm.yaml"),
        "--format",
        "json",
        "--set",
        "k=60",
    ]);
    assert_eq!(json(&o)["K"][0][0], 60.0);
    let o = sulky(&["eom", &model("thesis/left-arm.yaml"), "--format", "latex"]);
    assert!(stdout(&o).contains("\\begin{aligned}"));
}

#[test]
fn large_models_come_as_sparse_triplets() {
    let o = sulky(&[
        "eom",
        &model("examples/chain-10000.yaml"),
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["K"]["format"], "triplets");
    assert_eq!(v["K"]["shape"], serde_json::json!([10000, 10000]));
    // Fixed–fixed chain: 2k on the diagonal, −k beside it: 3N − 2 entries.
    assert_eq!(v["K"]["values"].as_array().unwrap().len(), 3 * 10000 - 2);
    assert_eq!(v["K"]["values"][0], 2000.0);
}

#[test]
fn check_reports_every_problem_and_exits_3() {
    let dir = scratch("cli-check");
    let bad = dir.join("bad.yaml");
    std::fs::write(
        &bad,
        "sulky: 1\nparameters:\n  m: 2 [kg]\ncoordinates:\n  x: {unit: m}\ncomponents:\n  - {type: mass, coordinate: x, value: mm}\n  - {type: spring, between: [x, 0], stiffnes: 3}\n",
    )
    .unwrap();
    let o = sulky(&["check", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(3));
    let err = stderr(&o);
    assert!(err.contains("bad.yaml:7:40"), "{err}");
    assert!(err.contains("did you mean `m`?"), "{err}");
    assert!(err.contains("did you mean `stiffness`?"), "{err}");
    let o = sulky(&["check", bad.to_str().unwrap(), "--format", "json"]);
    assert_eq!(o.status.code(), Some(3));
    let v = json(&o);
    assert_eq!(v["valid"], false);
    assert_eq!(v["diagnostics"][0]["line"], 7);
    let o = sulky(&["check", &model("smart-sulky.yaml")]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn compare_names_the_differing_terms() {
    let o = sulky(&[
        "compare",
        &model("thesis/disk-newton.yaml"),
        &model("thesis/disk-lagrange.yaml"),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let out = stdout(&o);
    assert!(out.contains("in the equation of `x2`"), "{out}");
    assert!(
        out.contains("the term in `theta`: A has `-R*k`, B has `0`"),
        "{out}"
    );
    let o = sulky(&[
        "compare",
        &model("thesis/left-arm.yaml"),
        &model("thesis/left-arm-as-printed.yaml"),
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let v = json(&o);
    assert_eq!(v["equivalent"], false);
    assert_eq!(v["differences"][0]["term_a"], "k");
    assert_eq!(v["differences"][0]["term_b"], "-k");
    let o = sulky(&[
        "compare",
        &model("thesis/left-arm.yaml"),
        &model("thesis/left-arm.yaml"),
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert!(stdout(&o).contains("equivalent"));
}

#[test]
fn nonlinear_models_are_linearised_about_an_operating_point() {
    // Pendulum (m = 1 kg, l = 0.5 m): K = m g l cos(theta) about theta, M = m l².
    let o = sulky(&[
        "eom",
        &model("examples/pendulum.yaml"),
        "--at",
        "theta=0",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["linear"], false);
    assert!((v["K"][0][0].as_f64().unwrap() - 9.80665 * 0.5).abs() < 1e-12);
    assert!((v["M"][0][0].as_f64().unwrap() - 0.25).abs() < 1e-15);
    assert_eq!(v["K_symbolic"], serde_json::Value::Null);
    assert_eq!(v["linearised_at"][0]["value"], 0.0);
    let o = sulky(&["eom", &model("examples/pendulum.yaml"), "--at", "phi=1"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("not a coordinate"));
    let o = sulky(&["eom", &model("thesis/left-arm.yaml"), "--at", "x1=1"]);
    assert!(stderr(&o).contains("needs no operating point"));
}

#[test]
fn schema_prints_the_committed_json_schema() {
    let o = sulky(&["schema"]);
    assert!(o.status.success());
    let v = json(&o);
    assert_eq!(v["$schema"], "http://json-schema.org/draft-07/schema#");
    let committed = std::fs::read_to_string(format!(
        "{}/docs/model.schema.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    assert_eq!(stdout(&o), committed);
}

#[test]
fn eom_says_how_each_input_enters() {
    // Quarter-car: the road r enters through the tyre, F = [0, kt·r].
    let o = sulky(&[
        "eom",
        &model("examples/quarter-car.yaml"),
        "--format",
        "json",
    ]);
    let v = json(&o);
    assert_eq!(
        v["input_matrices"]["r"]["u"],
        serde_json::json!([0.0, 180000.0])
    );
    assert_eq!(
        v["input_matrices"]["r"]["u'"],
        serde_json::json!([0.0, 0.0])
    );
}

#[test]
fn check_warns_about_the_structure_of_the_matrices() {
    let o = sulky(&["check", &model("thesis/left-arm-as-printed.yaml")]);
    assert!(o.status.success());
    assert!(
        stderr(&o).contains("the stiffness on `x1` is negative"),
        "{}",
        stderr(&o)
    );
    let o = sulky(&["check", &model("thesis/eight-dof.yaml"), "--format", "json"]);
    let v = json(&o);
    let notes: Vec<String> = serde_json::from_value(v["structure"].clone()).unwrap();
    assert!(
        notes.iter().any(|n| n.contains("`y3` has no mass")),
        "{notes:?}"
    );
    let o = sulky(&["check", &model("thesis/left-arm.yaml")]);
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
}

#[test]
fn a_chain_with_one_sign_wrong_is_told_in_a_few_lines() {
    // Twelve beads joined by springs of stiffness -k: every bead's K entry is negative and
    // every mode grows. Five coordinates are named and the rest counted, the loop's warning
    // is given once, and the verdict lists five growth rates and the fastest.
    let path = model_file(
        "one-sign-wrong",
        "chain.yaml",
        "sulky: 1\nparameters:\n  m: 1 [kg]\n  k: 1000 [N/m]\ncoordinates:\n  x: {count: 12}\ncomponents:\n  - {type: mass, for: i in 1..12, at: \"x[i]\", value: m}\n  - {type: spring, name: link, for: i in 1..11, between: [\"x[i]\", \"x[i+1]\"], stiffness: -k}\n  - {type: spring, name: ends, for: i in 1..1, between: [\"x[1]\", 0], stiffness: -k}\n  - {type: spring, name: right, between: [\"x[12]\", 0], stiffness: -k}\n",
    );
    let o = sulky(&["check", &path]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert_eq!(err.matches("the stiffness on `").count(), 5, "{err}");
    assert!(err.contains("the stiffness on `x[5]` is negative"), "{err}");
    assert!(
        err.contains("7 more coordinates have a negative stiffness on the diagonal of K too, the last `x[12]`"),
        "{err}"
    );
    assert_eq!(err.matches("is negative (-1000)").count(), 3, "{err}");
    assert!(
        err.contains("the stiffness of spring `link[1]` is negative (-1000) (and in 10 more members of `link`)"),
        "{err}"
    );
    let out = stdout(&o);
    let verdict = out.lines().find(|l| l.starts_with("stability:")).unwrap();
    assert!(
        verdict.contains("unstable: 12 growing modes ("),
        "{verdict}"
    );
    assert_eq!(verdict.matches("rate ").count(), 6, "{verdict}");
    assert!(verdict.contains(", … 6 more, up to rate "), "{verdict}");
    // `modes` explains five growing modes and counts the other seven.
    let o = sulky(&["modes", &path]);
    let out = stdout(&o);
    assert_eq!(out.matches("error: Mode ").count(), 5, "{out}");
    assert!(
        out.contains("error: 7 more modes grow too, the fastest mode "),
        "{out}"
    );
}
