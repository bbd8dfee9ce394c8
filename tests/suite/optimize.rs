//! `sulky optimize` end to end: the passive optimum against a brute-force `sulky sweep`, the
//! harmonic actuator against its closed form, the piecewise-linear one against a simulation,
//! thread-count independence, and every diagnostic.

use std::process::Output;

use crate::common;
use common::*;

use serde_json::Value;

fn json(o: &Output) -> Value {
    assert!(o.status.success(), "{}", stderr(o));
    serde_json::from_slice(&o.stdout).expect("JSON on stdout")
}

fn model(path: &str) -> String {
    format!("{}/models/{path}", env!("CARGO_MANIFEST_DIR"))
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn passive_optimum_is_within_one_step_of_a_brute_force_sweep() {
    let disk = model("thesis/disk-newton.yaml");
    let o = json(&sulky(&[
        "optimize",
        &disk,
        "--vary",
        "k=10..2000",
        "--vary",
        "c=0..2*sqrt(k*m)",
        "--minimize",
        "amplitude(theta)",
        "--grid",
        "11",
        "--format",
        "json",
    ]));
    let sweep = sulky(&[
        "sweep",
        &disk,
        "--vary",
        "k=linspace(10, 2000, 60)",
        "--vary",
        "c=linspace(0, 2*sqrt(k*m), 60)",
        "--metric",
        "amplitude(theta)",
        "--format",
        "json",
    ]);
    assert!(sweep.status.success(), "{}", stderr(&sweep));
    // The CSV is on stdout; the JSON summary on stderr.
    let summary: Value = serde_json::from_str(stderr(&sweep).trim()).unwrap();
    let min = &summary["metrics"][0]["min"];
    let (k, c) = (f(&o["optimum"]["k"]), f(&o["optimum"]["c"]));
    let (kb, cb) = (f(&min["at"]["k"]), f(&min["at"]["c"]));
    assert!((k - kb).abs() <= (2000.0 - 10.0) / 59.0, "k {k} vs {kb}");
    let frac = |k: f64, c: f64| c / (2.0 * (k * 52.5f64).sqrt());
    assert!(
        (frac(k, c) - frac(kb, cb)).abs() <= 1.0 / 59.0 + 1e-12,
        "c {c} vs {cb}"
    );
    assert!(f(&o["value"]) <= f(&min["value"]) * (1.0 + 1e-12));
    assert_eq!(o["on_bound"]["k"], "lower");
    assert_eq!(o["on_bound"]["c"], "lower");
    assert_eq!(o["mode"], "passive");
    assert!(o["converged"].as_bool().unwrap());
    assert_eq!(o["grid_evaluations"].as_u64(), Some(121));
    assert!(f(&o["evaluations"]) > 121.0);
    assert!(o["method"].as_str().unwrap().contains("Nelder–Mead"));
}

#[test]
fn the_result_is_the_same_on_one_thread_and_two() {
    let tmd = model("examples/tuned-mass-damper.yaml");
    let run = |jobs: &str| {
        let mut o = json(&sulky(&[
            "optimize",
            &tmd,
            "--vary",
            "ka=0.5*ma*K/M..2*ma*K/M",
            "--vary",
            "ca=0..0.5*ma*w",
            "--minimize",
            "amplitude(x)",
            "--jobs",
            jobs,
            "--format",
            "json",
        ]));
        o["compute_s"] = Value::Null;
        o
    };
    let one = run("1");
    assert_eq!(one, run("2"));
    // The undamped absorber tuned to the forcing: k_a = m_a ω² = μ K (5000 N/m), c_a = 0.
    assert!(
        (f(&one["optimum"]["ka"]) / 5000.0 - 1.0).abs() < 1e-6,
        "{one}"
    );
    assert_eq!(one["on_bound"]["ca"], "lower");
    assert_eq!(one["on_bound"]["ka"], "interior");
}

#[test]
fn harmonic_actuator_reports_the_closed_form_and_the_thesis_comparison() {
    let disk = model("thesis/disk-newton.yaml");
    let run = |c: &str, limit: &str| {
        json(&sulky(&[
            "optimize",
            &disk,
            "--set",
            &format!("c={c}"),
            "--actuator",
            "F",
            "--limit",
            limit,
            "--minimize",
            "peak(abs(theta))",
            "--format",
            "json",
        ]))
    };
    // Undamped: the thesis's out-of-phase force is the optimum; with F_max = 10 below the
    // k·X = 22.5 needed, the amplitude falls by 10/22.5.
    let a = run("0", "abs(F) <= 10");
    let solver = &a["solver"];
    assert_eq!(solver["status"], "Solved");
    for key in [
        "primal_residual",
        "dual_residual",
        "kkt_primal",
        "kkt_dual",
        "kkt_complementarity",
    ] {
        assert!(f(&solver[key]) < 1e-8, "{key}: {solver}");
    }
    let kx = 55.0 * 0.409;
    assert!((f(&a["reduction"]) - 10.0 / kx).abs() < 1e-9, "{a}");
    assert!((f(&a["force"]["phase_deg"]).abs() - 180.0).abs() < 1e-6);
    assert!(a["bound_active"].as_bool().unwrap());
    assert!(f(&a["out_of_phase"]["difference"]).abs() < 1e-12);
    assert!((f(&a["closed_form"]["value"]) - f(&a["optimal"])).abs() < 1e-12);
    // Enough force to cancel the excitation: the response vanishes, the bound is not reached.
    let b = run("0", "abs(F) <= 30");
    assert!(f(&b["optimal"]) < 1e-9 * f(&b["passive"]), "{b}");
    assert!(!b["bound_active"].as_bool().unwrap());
    assert!((f(&b["force"]["amplitude"]) - kx).abs() < 1e-6 * kx);
    // Damped: the optimal phase leads 180° by atan(cω/k), and pushing out of phase does worse.
    let c = run("5", "abs(F) <= 10");
    let want = -180.0 + (5.0f64 * 23.72 / 55.0).atan().to_degrees();
    assert!((f(&c["force"]["phase_deg"]) - want).abs() < 1e-5, "{c}");
    assert!(f(&c["out_of_phase"]["difference"]) > 0.1 * f(&c["optimal"]));
}

#[test]
fn the_actuator_plot_overlays_the_responses_on_one_axis() {
    // Two panels, the force over the response, in the default 1000 x 600 image (the labels
    // and legend names are unit-tested in optimize_cmd.rs).
    let dir = scratch("optimize-plot");
    let png = dir.join("force.png");
    let a = json(&sulky(&[
        "optimize",
        &model("smart-sulky.yaml"),
        "--set",
        "c=5 [lbf*s/ft]",
        "--actuator",
        "F",
        "--limit",
        "abs(F) <= 10 [lbf]",
        "--minimize",
        "peak(abs(theta))",
        "--plot",
        png.to_str().unwrap(),
        "--format",
        "json",
    ]));
    assert_eq!(a["files"][0], png.to_str().unwrap());
    assert_drawn_chart(&dir, &png);
}

#[test]
fn piecewise_linear_actuator_is_checked_by_simulation() {
    let disk = model("thesis/disk-newton.yaml");
    let o = sulky(&[
        "optimize",
        &disk,
        "--set",
        "c=5",
        "--actuator",
        "F",
        "--limit",
        "abs(F) <= 10",
        "--minimize",
        "peak(abs(theta))",
        "--parametrise",
        "piecewise-linear",
        "--pieces",
        "20",
        "--t-end",
        "2",
        "--format",
        "json",
    ]);
    let a = json(&o);
    assert!(f(&a["check"]["relative_difference"]) < 1e-6, "{a}");
    assert_eq!(a["force"]["values"].as_array().unwrap().len(), 21);
    assert!(f(&a["optimal"]) < f(&a["passive"]));
    assert!(f(&a["optimal"]) <= f(&a["out_of_phase"]["value"]));
    // Text output and -o.
    let dir = scratch("optimize");
    let out = dir.join("report.txt");
    let t = sulky(&[
        "optimize",
        &disk,
        "--actuator",
        "F",
        "--limit",
        "abs(F) <= 10",
        "--minimize",
        "rms(theta)",
        "--parametrise",
        "piecewise-linear",
        "--pieces",
        "10",
        "--t-end",
        "1",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(t.status.success(), "{}", stderr(&t));
    let text = std::fs::read_to_string(&out).unwrap();
    for needle in [
        "optimal:",
        "clarabel: Solved",
        "check: dopri5",
        "thesis (pushing",
    ] {
        assert!(text.contains(needle), "{needle}: {text}");
    }
}

#[test]
fn bad_input_gets_a_diagnostic_naming_the_flag() {
    let disk = model("thesis/disk-newton.yaml");
    let pendulum = model("examples/cart-pendulum.yaml");
    let active = |m: &str, extra: &[&str]| {
        let mut a = vec!["optimize", m, "--minimize", "peak(abs(theta))"];
        a.extend_from_slice(extra);
        sulky(&a)
    };
    let cases: Vec<(Output, &str)> = vec![
        (
            active(&disk, &["--actuator", "FF", "--limit", "abs(FF) <= 1"]),
            "did you mean `F`",
        ),
        (
            active(&disk, &["--actuator", "F"]),
            "--limit 'abs(F) <= FMAX'",
        ),
        (
            active(&disk, &["--actuator", "F", "--limit", "abs(F) <= -1"]),
            "infeasible",
        ),
        (
            active(&disk, &["--actuator", "F", "--limit", "abs(F) <= Fmax"]),
            "cannot be evaluated",
        ),
        (
            active(&pendulum, &["--actuator", "F", "--limit", "abs(F) <= 1"]),
            "needs a linear model",
        ),
        (
            active(
                &disk,
                &["--actuator", "F", "--limit", "abs(F) <= 1", "--pieces", "5"],
            ),
            "--pieces applies to --parametrise piecewise-linear",
        ),
        (
            active(&disk, &["--actuator", "F", "--limit", "F <= 1"]),
            "abs(NAME)",
        ),
        (
            active(
                &disk,
                &[
                    "--actuator",
                    "F",
                    "--limit",
                    "abs(F) <= 1",
                    "--vary",
                    "k=1..2",
                ],
            ),
            "give one of them",
        ),
        (
            active(&disk, &["--limit", "abs(F) <= 1"]),
            "--limit belongs to active mode",
        ),
        (active(&disk, &[]), "nothing to optimise"),
        (active(&disk, &["--vary", "k=1..q"]), "--vary 'k=1..q'"),
        (
            active(&disk, &["--vary", "k=linspace(1,2,3)"]),
            "continuous interval",
        ),
        (active(&disk, &["--vary", "kk=1..2"]), "not a parameter"),
        (
            sulky(&[
                "optimize",
                &disk,
                "--vary",
                "k=1..2",
                "--minimize",
                "amplitude(thet)",
            ]),
            "--minimize",
        ),
    ];
    for (o, needle) in cases {
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{needle}: {e}");
        assert!(e.contains(needle), "{needle}: {e}");
        assert!(!e.contains("panicked"), "{e}");
    }
}
