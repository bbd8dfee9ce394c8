//! End-to-end tests of the `sulky` binary: simulations (CSV, JSON, statistics, failures,
//! extra columns), plots, `run`'s report, `--format json` everywhere, and the units of values
//! given on the command line.

use crate::cli::model;
use crate::common;
use common::*;

#[test]
fn simulate_writes_a_full_precision_csv_and_statistics() {
    let o = sulky(&[
        "simulate",
        &model("examples/sdof.yaml"),
        "--t-end",
        "1",
        "--output-step",
        "0.25",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows[0], "t,x,x'");
    assert_eq!(rows.len(), 1 + 5);
    // Shortest round-trip decimals, with an exponent where that is shorter (0.001 is `1e-3`):
    // every value parses back to the same double.
    assert_eq!(rows[1], "0,1e-3,0");
    let last: Vec<f64> = rows[5].split(',').map(|v| v.parse().unwrap()).collect();
    assert_eq!(last[0].to_bits(), 1f64.to_bits());
    let err = stderr(&o);
    assert!(err.contains("method exact"), "{err}");
    assert!(err.contains("sinusoids"), "{err}");
}

#[test]
fn simulate_json_has_columns_stats_and_notes() {
    let o = sulky(&[
        "simulate",
        &model("thesis/appendix-b-as-coded.yaml"),
        "--t-end",
        "5",
        "--method",
        "dopri5",
        "--output-step",
        "0.1",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["method"], "dopri5");
    assert_eq!(v["t"].as_array().unwrap().len(), 51);
    assert_eq!(v["states"]["x1'"].as_array().unwrap().len(), 51);
    assert!(v["stats"]["steps"].as_u64().unwrap() > 10);
    let notes = v["notes"].to_string();
    assert!(notes.contains("diverges exponentially"), "{notes}");
}

#[test]
fn simulate_reports_bad_requests_and_solver_failures() {
    let sdof = model("examples/sdof.yaml");
    // Bad requests are usage errors (exit 2), named by their flag, before any work.
    for (args, flag) in [
        (vec!["simulate", &sdof], "--t-end"),
        (
            vec!["simulate", &sdof, "--t-end", "1", "--method", "rk5"],
            "--method",
        ),
        (
            vec!["simulate", &sdof, "--t-end", "1", "--method", "rk4"],
            "--dt",
        ),
        (vec!["simulate", &sdof, "--t-end=-1"], "--t-end"),
    ] {
        let o = sulky(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(flag), "{args:?}: {}", stderr(&o));
    }
    assert!(
        stderr(&sulky(&[
            "simulate", &sdof, "--t-end", "1", "--method", "rk5"
        ]))
        .contains("possible values")
    );
    // An explicit method far past its stability limit overflows: the failure names the
    // coordinate, the time and the step.
    let o = sulky(&[
        "simulate", &sdof, "--t-end", "100", "--method", "rk4", "--dt", "0.2",
    ]);
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("at t =") && err.contains("diverged"), "{err}");
}

#[test]
fn the_model_simulate_section_sets_defaults() {
    let dir = scratch("simulate-section");
    let path = dir.join("m.yaml");
    std::fs::write(
        &path,
        "sulky: 1\nunits: none\ncoordinates:\n  x: {initial: 1}\ncomponents:\n  - {type: mass, coordinate: x, value: 1}\n  - {type: spring, between: [x, 0], stiffness: 4}\nsimulate: {t-end: 2, method: rk4, dt: 0.01, output-step: 0.5}\n",
    )
    .unwrap();
    let o = sulky(&["simulate", path.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let last = text.lines().last().unwrap();
    let x: f64 = last.split(',').nth(1).unwrap().parse().unwrap();
    // x = cos(2t) at t = 2, RK4 with h = 0.01.
    assert!((x - 4f64.cos()).abs() < 1e-8, "{last}");
    std::fs::write(
        &path,
        "sulky: 1\nunits: none\ncoordinates:\n  x: {initial: 1}\ncomponents:\n  - {type: mass, coordinate: x, value: 1}\nsimulate: {t-end: -2, method: rk44}\n",
    )
    .unwrap();
    let o = sulky(&["check", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(3));
    let err = stderr(&o);
    assert!(
        err.contains("simulate.t-end") && err.contains("positive time"),
        "{err}"
    );
    assert!(err.contains("did you mean `rk4`"), "{err}");
}

#[test]
fn frf_draws_a_bode_plot() {
    let dir = scratch("bode");
    let png = dir.join("bode.png");
    let o = sulky(&[
        "frf",
        &model("examples/sdof.yaml"),
        "--input",
        "y",
        "--output",
        "x",
        "--points",
        "50",
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stdout(&o).lines().count(), 51);
    assert_eq!(&std::fs::read(&png).unwrap()[..4], b"\x89PNG");
}

#[test]
fn simulate_plots_each_coordinate_in_its_unit() {
    let dir = scratch("simulate-plot");
    let png = dir.join("response.png");
    let csv = dir.join("response.csv");
    let o = sulky(&[
        "simulate",
        &model("examples/cart-pendulum.yaml"),
        "--t-end",
        "2",
        "-o",
        csv.to_str().unwrap(),
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("wrote"), "{}", stderr(&o));
    // x [m] and theta [rad] in two panels of the default 1000 x 600 image.
    let (w, h, bytes) = png_size(&png);
    assert_eq!((w, h), (1000, 600));
    assert!(bytes > 10_000, "{bytes} bytes: blank?");
    assert!(
        std::fs::read_to_string(&csv)
            .unwrap()
            .starts_with("t,x,theta")
    );
    // No temporary file is left beside it.
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert_eq!(left.len(), 2, "{left:?}");

    // The plot may not overwrite the model.
    let copy = dir.join("model.yaml");
    std::fs::copy(model("examples/cart-pendulum.yaml"), &copy).unwrap();
    let o = sulky(&[
        "simulate",
        copy.to_str().unwrap(),
        "--t-end",
        "1",
        "--plot",
        copy.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--plot"), "{}", stderr(&o));
    assert!(
        std::fs::read_to_string(&copy)
            .unwrap()
            .starts_with("sulky: 1")
    );
}

#[test]
fn a_failed_simulation_plots_what_it_computed_beside_the_plot() {
    let dir = scratch("simulate-plot-partial");
    let png = dir.join("response.png");
    std::fs::write(&png, b"previous").unwrap();
    let o = sulky(&[
        "simulate",
        &model("examples/cart-pendulum.yaml"),
        "--t-end",
        "10",
        "--max-steps",
        "60",
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    let err = stderr(&o);
    let partial = dir.join("response.partial.png");
    assert!(
        err.contains(&format!(
            "the plot of those rows is in {}",
            partial.display()
        )),
        "{err}"
    );
    let (w, h, bytes) = png_size(&partial);
    assert_eq!((w, h), (1000, 600));
    assert!(bytes > 10_000, "{bytes} bytes: blank?");
    // The plot it would have replaced is left as it was.
    assert_eq!(std::fs::read(&png).unwrap(), b"previous");
}

#[test]
fn run_reports_modes_and_the_appendix_b_diagnosis() {
    let dir = scratch("run-appendix-b");
    let o = sulky(&[
        "run",
        &model("thesis/appendix-b-as-coded.yaml"),
        "-o",
        dir.to_str().unwrap(),
        "--t-end",
        "3",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(report.contains("## Modes and stability"), "{report}");
    assert!(report.contains("x1 − x2"), "{report}");
    assert!(report.contains("wrong sign"), "{report}");
    assert!(report.contains("diverges exponentially"), "{report}");
    // Without --t-end or simulate:, five periods of the slowest mode.
    let o = sulky(&[
        "run",
        &model("examples/sdof.yaml"),
        "-o",
        dir.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    let t_end = v["simulation"]["t_end"].as_f64().unwrap();
    // k = 4200 lbf/ft, m = 52.5 lb in SI (NIST SP 811 factors); the slowest mode's natural
    // frequency is |λ| = ωn = √(k/m) for the damped pair, its period 2π/ωn.
    let k: f64 = 4200.0 * 4.448_221_615_260_5 / 0.3048;
    let m: f64 = 52.5 * 0.453_592_37;
    let wn = (k / m).sqrt();
    let want = 5.0 * 2.0 * std::f64::consts::PI / wn;
    assert!((t_end - want).abs() < 1e-9 * t_end, "{t_end} vs {want}");
    assert_eq!(v["stability"]["stable"], true);
}

#[test]
fn schema_and_merge_take_format_json_like_every_command() {
    let o = sulky(&["schema", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let schema = json(&o);
    assert!(schema["properties"]["components"].is_object(), "{schema}");
    let dir = scratch("merge-json");
    let model = format!(
        "{}/models/thesis/disk-newton.yaml",
        env!("CARGO_MANIFEST_DIR")
    );
    let parts: Vec<String> = (0..2)
        .map(|i| {
            let out = dir.join(format!("p{i}.csv")).display().to_string();
            let o = sulky(&[
                "sweep",
                &model,
                "--vary",
                "k=linspace(10, 100, 5)",
                "--metric",
                "amplitude(theta)",
                "--shard",
                &format!("{i}/2"),
                "-o",
                &out,
            ]);
            assert!(o.status.success(), "{}", stderr(&o));
            out
        })
        .collect();
    let all = dir.join("all.csv").display().to_string();
    let o = sulky(&[
        "merge", "-o", &all, &parts[0], &parts[1], "--format", "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = json(&o);
    assert_eq!(summary["cases"], 5);
    assert_eq!(summary["files"].as_array().unwrap().len(), 2);
    assert_eq!(summary["output"], all);
}

#[test]
fn check_says_which_way_gravity_pulls() {
    let dir = scratch("gravity-words");
    let path = dir.join("drop.yaml");
    std::fs::write(
        &path,
        "sulky: 1\nname: drop\ncoordinates:\n  z: {unit: m}\ncomponents:\n  - {type: mass, name: ball, coordinate: z, value: \"1 [kg]\"}\n  - {type: spring, between: [z, 0], stiffness: \"100 [N/m]\"}\n  - {type: gravity, name: earth, g: \"9.81 [m/s^2]\"}\n",
    )
    .unwrap();
    let p = path.display().to_string();
    let o = sulky(&["check", &p]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("gravity: `earth` (g = 9.81 [m/s^2]) adds V = m·g·(1)·p per mass and pulls toward decreasing values"),
        "{out}"
    );
    let j = json(&sulky(&["check", &p, "--format", "json"]));
    assert!(
        j["gravity"][0].as_str().unwrap().contains("direction: -1"),
        "{j}"
    );
}

#[test]
fn a_set_value_must_have_the_parameters_dimension() {
    let sdof = "models/examples/sdof.yaml"; // k: 4200 [lbf/ft], zeta: 0.05
    // A bare number is read in the unit the model writes the parameter in, and it says so.
    let o = sulky(&["simulate", sdof, "--t-end", "0.1", "--set", "k=4000"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("k=4000: a number without a unit is read as 4000 [lbf/ft]"),
        "{}",
        stderr(&o)
    );
    // The same stiffness written out in SI gives the same trajectory.
    let si = 4000.0 * 4.448_221_615_260_5 / 0.3048;
    let same = sulky(&[
        "simulate",
        sdof,
        "--t-end",
        "0.1",
        "--set",
        &format!("k={si} [N/m]"),
    ]);
    assert_eq!(stdout(&o), stdout(&same));
    // Another dimension is a usage error naming the flag, for every command.
    for args in [
        vec!["simulate", sdof, "--t-end", "0.1", "--set", "k=5 [kg]"],
        vec!["check", sdof, "--set", "k=5 [kg]"],
        vec!["modes", sdof, "--set", "zeta=1 [s]"],
    ] {
        let o = sulky(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(
            err.contains("(from --set)") && err.contains("dimension"),
            "{args:?}: {err}"
        );
    }
    // Units: a plain number for a dimensionless parameter stays a plain number.
    let o = sulky(&["check", sdof, "--set", "zeta=0.1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stderr(&o).contains("read as"), "{}", stderr(&o));
}

#[test]
fn simulate_columns_give_accelerations_forces_and_energies() {
    // The seat acceleration against a central difference of the rate it integrates, the spring
    // force against k·(zs − zu), and a conservative model's total energy constant.
    let o = sulky(&[
        "simulate",
        "models/examples/quarter-car.yaml",
        "--t-end",
        "0.5",
        "--output-step",
        "0.001",
        "--rtol",
        "1e-10",
        "--atol",
        "1e-13",
        "--method",
        "dopri5",
        "--column",
        "zs''",
        "--column",
        "force(suspension)",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    let column = |name: &str, key: &str| -> Vec<f64> {
        v[key][name]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let (acc, rate) = (column("zs''", "columns"), column("zs'", "states"));
    let h = 0.001;
    let scale = acc.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    for k in 1..acc.len() - 1 {
        let fd = (rate[k + 1] - rate[k - 1]) / (2.0 * h);
        assert!(
            (acc[k] - fd).abs() < 1e-3 * scale,
            "row {k}: {} vs {fd}",
            acc[k]
        );
    }
    let (zs, zu, f) = (
        column("zs", "states"),
        column("zu", "states"),
        column("force(suspension)", "columns"),
    );
    for k in 0..f.len() {
        assert!((f[k] - 20000.0 * (zs[k] - zu[k])).abs() < 1e-9 * (1.0 + f[k].abs()));
    }
    assert_eq!(v["units"]["force(suspension)"], "N");
    assert_eq!(v["units"]["zs''"], "m/s^2");

    let dir = scratch("energy-column");
    let file = dir.join("ep.yaml");
    std::fs::write(
        &file,
        "sulky: 1\nname: spring-pendulum\nparameters:\n  m: 2 [kg]\n  k: 50 [N/m]\n  l0: 1 [m]\n  g: 9.80665 [m/s^2]\ncoordinates:\n  r: {unit: m, initial: 0.1}\n  theta: {unit: rad, initial: 0.4}\nlagrangian:\n  kinetic: 1/2*m*(r'^2 + (l0 + r)^2*theta'^2)\n  potential: 1/2*k*r^2 - m*g*(l0 + r)*cos(theta)\n",
    )
    .unwrap();
    let o = sulky(&[
        "simulate",
        file.to_str().unwrap(),
        "--t-end",
        "3",
        "--rtol",
        "1e-11",
        "--atol",
        "1e-13",
        "--column",
        "kinetic + potential",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let energy: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.rsplit(',').next().unwrap().parse().unwrap())
        .collect();
    assert!(
        text.lines()
            .next()
            .unwrap()
            .ends_with(",kinetic + potential")
    );
    let e0 = energy[0];
    assert!(
        energy.iter().all(|e| (e - e0).abs() < 1e-7 * e0.abs()),
        "{energy:?}"
    );

    // With massless coordinates (the thesis's eight-DOF model: y3, y4), the coordinates with
    // mass still have accelerations: y1'' at rest is −g·cos(alpha) in ft/s², gravity alone.
    let o = sulky(&[
        "simulate",
        "models/thesis/eight-dof.yaml",
        "--t-end",
        "0.1",
        "--output-step",
        "0.05",
        "--column",
        "y1''",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let y1 = json(&o)["columns"]["y1''"][0].as_f64().unwrap();
    assert!((y1 + 32.174 * 0.05f64.cos()).abs() < 1e-9, "{y1}");
    let o = sulky(&[
        "simulate",
        "models/thesis/eight-dof.yaml",
        "--t-end",
        "0.1",
        "--column",
        "y3''",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("a coordinate with no mass: y3, y4"),
        "{}",
        stderr(&o)
    );

    // A bad column is a usage error naming --column, before any work.
    let o = sulky(&[
        "simulate",
        "models/examples/quarter-car.yaml",
        "--t-end",
        "1",
        "--column",
        "force(body)",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--column force(body): `body` is a mass"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn simulate_writes_an_npy_of_the_csv_s_doubles_and_refuses_json_beside_it() {
    let dir = scratch("npy");
    let model = "models/examples/bouncing-mass.yaml";
    let (csv, npy) = (dir.join("run.csv"), dir.join("run.npy"));
    for out in [&csv, &npy] {
        let o = sulky(&[
            "simulate",
            model,
            "--t-end",
            "1",
            "-o",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    // NumPy's format 1.0: magic, version, header length, a header padded to 64, the records.
    let bytes = std::fs::read(&npy).unwrap();
    assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
    let len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let header = std::str::from_utf8(&bytes[10..10 + len]).unwrap();
    assert!(
        header.contains("[('t', '<f8'), ('x', '<f8'), ('x\\'', '<f8')]")
            && header.contains(&format!("'shape': ({},)", rows.len())),
        "{header}"
    );
    let data: Vec<f64> = bytes[10 + len..]
        .chunks_exact(8)
        .map(|b| f64::from_le_bytes(b.try_into().unwrap()))
        .collect();
    let expected: Vec<f64> = rows.concat();
    assert_eq!(data.len(), expected.len());
    assert!(
        data.iter()
            .zip(&expected)
            .all(|(a, b)| a.to_bits() == b.to_bits())
    );
    let o = sulky(&[
        "simulate",
        model,
        "--format",
        "json",
        "-o",
        dir.join("x.npz").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("binary format"), "{}", stderr(&o));
}
