//! End-to-end tests of `sulky modes`, `sulky frf` and the stability verdict of `sulky check`.

use crate::common;
use common::*;

#[test]
fn modes_explains_why_appendix_b_diverges() {
    let o = sulky(&["modes", "models/thesis/appendix-b-as-coded.yaml"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("stability: unstable"), "{text}");
    assert!(text.contains("rigid-body"), "{text}");
    assert!(text.contains("the relative motion x1 − x2 grows"), "{text}");
    assert!(text.contains("enters with the wrong sign"), "{text}");
    assert!(text.contains("`x3` has no restoring force"), "{text}");

    let o = sulky(&[
        "modes",
        "models/thesis/appendix-b-as-coded.yaml",
        "--format",
        "json",
    ]);
    let v = json(&o);
    assert_eq!(v["stable"], false);
    let eigenvalues = v["eigenvalues"].as_array().unwrap();
    assert_eq!(eigenvalues.len(), 8);
    let classes = ["stable", "undamped", "rigid-body", "unstable", "infinite"];
    for e in eigenvalues {
        assert!(classes.contains(&e["class"].as_str().unwrap()), "{e}");
        assert!(e["shape"].as_object().unwrap().contains_key("x1"));
        assert!(e["shape"]["x1"]["re"].is_number() && e["shape"]["x1"]["im"].is_number());
    }
    let unstable: Vec<_> = eigenvalues
        .iter()
        .filter(|e| e["class"] == "unstable")
        .collect();
    assert_eq!(unstable.len(), 1);
    let re = unstable[0]["re"].as_f64().unwrap();
    assert!((re - 3.4738659).abs() < 1e-6, "{re}");
    assert_eq!(unstable[0]["im"].as_f64(), Some(0.0));
    assert!(unstable[0]["doubling_time"].as_f64().unwrap() > 0.19);
    let diagnosis = v["diagnosis"].as_array().unwrap();
    let error = diagnosis.iter().find(|d| d["severity"] == "error").unwrap();
    assert!(error["message"].as_str().unwrap().contains("wrong sign"));
    let coords: Vec<&str> = error["coordinates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap())
        .collect();
    assert!(coords.contains(&"x1") && coords.contains(&"x2"));
    assert!(diagnosis.iter().all(|d| d["components"].is_array()));
}

#[test]
fn modes_handles_the_massless_horse_attachment_and_set_and_count() {
    let o = sulky(&[
        "modes",
        "models/thesis/eight-dof-wheels.yaml",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["stable"], true);
    assert_eq!(v["verdict"], "stable apart from rigid-body modes");
    let infinite = v["eigenvalues"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["class"] == "infinite")
        .count();
    assert_eq!(infinite, 2);
    assert!(
        v["eigenvalues"]
            .as_array()
            .unwrap()
            .iter()
            .any(|e| e["re"].is_null())
    );

    // --set changes the answer: a stiffer tuned-mass damper, and --count limits the table.
    let o = sulky(&[
        "modes",
        "models/examples/sdof.yaml",
        "--set",
        "zeta=0.2",
        "--format",
        "json",
    ]);
    let v = json(&o);
    let zeta = v["eigenvalues"][0]["damping_ratio"].as_f64().unwrap();
    assert!((zeta - 0.2).abs() < 1e-12, "{zeta}");
    let o = sulky(&["modes", "models/thesis/eight-dof.yaml", "--count", "2"]);
    let text = stdout(&o);
    assert!(text.contains("(2 of 11 modes shown"), "{text}");
}

#[test]
fn modes_linearises_a_nonlinear_model_at_the_given_point() {
    let o = sulky(&[
        "modes",
        "models/examples/pendulum.yaml",
        "--at",
        "theta=3.14159",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains("linearised about theta = 3.142, theta' = 0 (the model is nonlinear)"),
        "{text}"
    );
    assert!(text.contains("stability: unstable"), "{text}");
    // The JSON report's sentences name the analysis's settings as flags too, on stdout and
    // in a file alike.
    let dir = scratch("modes-json");
    let file = dir.join("inverted.json");
    let args = [
        "modes",
        "models/examples/pendulum.yaml",
        "--at",
        "theta=3.14159",
        "--format",
        "json",
    ];
    let o = sulky(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let messages: Vec<String> = json(&o)["diagnosis"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["message"].as_str().unwrap().to_string())
        .collect();
    assert!(
        messages.iter().any(|m| m.contains("one chosen with --at")),
        "{messages:?}"
    );
    assert!(messages.iter().all(|m| !m.contains("`at`")), "{messages:?}");
    let written = sulky(&[&args[..], &["-o", file.to_str().unwrap()]].concat());
    assert!(written.status.success(), "{}", stderr(&written));
    assert_eq!(std::fs::read(&file).unwrap(), o.stdout);
    // Rates are part of the operating point, named in text and JSON.
    let o = sulky(&[
        "modes",
        "models/examples/pendulum.yaml",
        "--at",
        "theta=0.3",
        "--at",
        "theta'=2",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let j = json(&o);
    let point = &j["linearised_at"][0];
    assert_eq!(point["rate"], 2.0, "{j}");
    // θ'' = −(g/l)·sin θ at θ = 0.3, whatever the rate.
    let want = -9.80665 / 0.5 * 0.3f64.sin();
    assert!(
        (point["acceleration"].as_f64().unwrap() - want).abs() < 1e-12,
        "{j}"
    );
    let o = sulky(&["modes", "models/examples/pendulum.yaml", "--at", "phi=1"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("`phi` is not a coordinate or a coordinate's rate"),
        "{}",
        stderr(&o)
    );
    let o = sulky(&[
        "modes",
        "models/examples/pendulum.yaml",
        "--format",
        "latex",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!stderr(&o).contains("panicked"));
}

#[test]
fn modes_of_the_10000_mass_chain_are_its_lowest() {
    let o = sulky(&[
        "modes",
        "models/examples/chain-10000.yaml",
        "--count",
        "3",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["partial"], true);
    let f = v["modes"][0]["freq_hz"].as_f64().unwrap();
    let exact = 2.0 * 1000f64.sqrt() * (std::f64::consts::PI / (2.0 * 10001.0)).sin()
        / (2.0 * std::f64::consts::PI);
    assert!((f - exact).abs() < 1e-8 * exact, "{f} vs {exact}");
    assert_eq!(v["modes"].as_array().unwrap().len(), 3);
}

#[test]
fn frf_writes_csv_with_magnitude_and_phase() {
    let dir = scratch("frf");
    let file = dir.join("frf.csv");
    let o = sulky(&[
        "frf",
        "models/examples/sdof.yaml",
        "--input",
        "y",
        "--output",
        "x",
        "--from",
        "1",
        "--to",
        "20",
        "--points",
        "50",
        "-o",
        file.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("wrote"), "{}", stderr(&o));
    let csv = std::fs::read_to_string(&file).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("freq_hz,magnitude,phase_deg,re,im"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 50);
    assert!((rows[0][0] - 1.0).abs() < 1e-12 && (rows[49][0] - 20.0).abs() < 1e-12);
    // The resonance near 8.07 Hz: |H| peaks at about 1/(2ζ) = 10.
    let peak = rows.iter().map(|r| r[1]).fold(0.0, f64::max);
    assert!(peak > 5.0 && peak < 11.0, "{peak}");
    for r in &rows {
        assert!((r[1] - r[3].hypot(r[4])).abs() < 1e-12 * r[1]);
        assert!((r[2] - r[4].atan2(r[3]).to_degrees()).abs() < 1e-9);
    }

    let o = sulky(&[
        "frf",
        "models/examples/sdof.yaml",
        "--input",
        "y",
        "--output",
        "x",
        "--points",
        "20",
        "--format",
        "json",
    ]);
    let v = json(&o);
    assert_eq!(v["freq_hz"].as_array().unwrap().len(), 20);
    for key in ["magnitude", "phase_deg", "re", "im"] {
        assert_eq!(v[key].as_array().unwrap().len(), 20, "{key}");
    }
}

#[test]
fn frf_errors_name_the_inputs_and_coordinates() {
    let o = sulky(&[
        "frf",
        "models/examples/sdof.yaml",
        "--input",
        "F",
        "--output",
        "x",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("`F` is not an input; the inputs are `y`"),
        "{}",
        stderr(&o)
    );
    let o = sulky(&[
        "frf",
        "models/examples/sdof.yaml",
        "--input",
        "y",
        "--output",
        "z",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("`z` is not a coordinate"),
        "{}",
        stderr(&o)
    );
    let o = sulky(&[
        "frf",
        "models/examples/sdof.yaml",
        "--input",
        "y",
        "--output",
        "x",
        "--from",
        "5",
        "--to",
        "1",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let o = sulky(&["frf", "models/examples/sdof.yaml", "--input", "y"]);
    assert_eq!(o.status.code(), Some(2), "clap: --output is required");
}

#[test]
fn check_adds_the_stability_verdict() {
    let o = sulky(&["check", "models/thesis/appendix-b-as-coded.yaml"]);
    assert_eq!(o.status.code(), Some(0), "valid but unstable still exits 0");
    assert!(
        stdout(&o).contains("stability: unstable: 1 growing mode (rate 3.474 s⁻¹)"),
        "{}",
        stdout(&o)
    );
    assert!(
        stderr(&o).contains("warning: the model is unstable"),
        "{}",
        stderr(&o)
    );
    let o = sulky(&[
        "check",
        "models/thesis/appendix-b-as-coded.yaml",
        "--format",
        "json",
    ]);
    let v = json(&o);
    assert_eq!(v["valid"], true);
    assert_eq!(v["stability"]["stable"], false);
    let o = sulky(&[
        "check",
        "models/examples/quarter-car.yaml",
        "--format",
        "json",
    ]);
    let v = json(&o);
    assert_eq!(v["stability"]["stable"], true);
    assert_eq!(v["stability"]["verdict"], "stable (every mode decays)");
    let o = sulky(&["check", "models/thesis/eight-dof.yaml"]);
    assert!(
        stdout(&o).contains("stability: stable apart from rigid-body modes"),
        "{}",
        stdout(&o)
    );
    assert!(!stderr(&o).contains("is unstable"));
}

#[test]
fn frf_of_a_nonlinear_model_is_that_of_its_linearisation_and_says_about_which_point() {
    // A torque-driven damped pendulum: m l² θ'' + c θ' + m g l sin θ = τ. About θ₀ its
    // linearisation has H(iω) = 1 / (m g l cos θ₀ − m l² ω² + i c ω).
    let dir = common::scratch("frf-nonlinear");
    let path = dir.join("pendulum.yaml");
    std::fs::write(
        &path,
        "sulky: 1\nunits: none\nname: driven\nparameters: {m: 2, l: 0.5, g: 9.81, c: 0.3}\ncoordinates: {theta: {initial: 0}}\ninputs:\n  tau: 0.1*sin(2*t)\nlagrangian:\n  kinetic: 1/2*m*l^2*theta'^2\n  potential: -m*g*l*cos(theta)\n  dissipation: 1/2*c*theta'^2\n  forces: {theta: tau}\n",
    )
    .unwrap();
    let p = path.display().to_string();
    let (m, l, g, c) = (2.0, 0.5, 9.81, 0.3);
    for (at, theta0, words) in [
        (None, 0.0f64, "the static equilibrium "),
        (Some("theta=0.5"), 0.5, ""),
    ] {
        let mut args = vec![
            "frf", &p, "--input", "tau", "--output", "theta", "--points", "40", "--format", "json",
        ];
        if let Some(a) = at {
            args.extend(["--at", a]);
        }
        let o = sulky(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(
            stderr(&o).contains(&format!(
                "linearisation about {words}theta = {theta0}, theta' = 0"
            )),
            "{}",
            stderr(&o)
        );
        let j = json(&o);
        let f = j["freq_hz"].as_array().unwrap();
        assert_eq!(f.len(), 40);
        for (k, fk) in f.iter().enumerate() {
            let w = 2.0 * std::f64::consts::PI * fk.as_f64().unwrap();
            // 1/(a + ib) = (a − ib)/(a² + b²)
            let (a, b) = (m * g * l * theta0.cos() - m * l * l * w * w, c * w);
            let (re, im) = (a / (a * a + b * b), -b / (a * a + b * b));
            let (got_re, got_im) = (j["re"][k].as_f64().unwrap(), j["im"][k].as_f64().unwrap());
            let scale = (re * re + im * im).sqrt();
            assert!(
                (got_re - re).abs() <= 1e-9 * scale && (got_im - im).abs() <= 1e-9 * scale,
                "θ₀ = {theta0}, {w} rad/s: {got_re} + {got_im}i against {re} + {im}i"
            );
        }
    }
}

/// An elastic pendulum (spring stretch r, angle theta), started away from rest.
const ELASTIC_PENDULUM: &str = "sulky: 1\nname: elastic-pendulum\nparameters:\n  m: 2 [kg]\n  k: 50 [N/m]\n  l0: 1 [m]\n  g: 9.80665 [m/s^2]\ncoordinates:\n  r: {unit: m, initial: 0}\n  theta: {unit: rad, initial: 0.4}\nlagrangian:\n  kinetic: 1/2*m*(r'^2 + (l0 + r)^2*theta'^2)\n  potential: 1/2*k*r^2 - m*g*(l0 + r)*cos(theta)\n";

#[test]
fn equilibrium_hangs_a_spring_pendulum_at_m_g_over_k_and_modes_use_it() {
    let path = model_file("equilibrium", "ep.yaml", ELASTIC_PENDULUM);
    let f: &str = &path;
    let o = sulky(&["equilibrium", f, "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = json(&o);
    let r = v["coordinates"][0]["value"].as_f64().unwrap();
    assert!((r - 2.0 * 9.80665 / 50.0).abs() < 1e-14, "{v}");
    assert_eq!(v["coordinates"][1]["value"].as_f64(), Some(0.0));
    assert_eq!(v["stiff"], true);
    let text = stdout(&sulky(&["equilibrium", f]));
    assert!(text.contains("r     = 0.392266 m"), "{text}");
    // From near the top, Newton finds the inverted equilibrium, and says it is unstable.
    let text = stdout(&sulky(&["equilibrium", f, "--at", "theta=3"]));
    assert!(text.contains("theta = 3.14159265359 rad"), "{text}");
    assert!(text.contains("unstable equilibrium"), "{text}");

    // modes defaults to the equilibrium: ω = √(k/m) = 5 rad/s for r, √(g/(l0 + m·g/k)) for θ.
    let v = json(&sulky(&["modes", f, "--format", "json"]));
    assert_eq!(v["operating_point"], "equilibrium", "{v}");
    let mut omegas: Vec<f64> = v["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["natural_frequency"].as_f64().unwrap())
        .collect();
    omegas.sort_by(f64::total_cmp);
    let pendulum = (9.80665f64 / (1.0 + 2.0 * 9.80665 / 50.0)).sqrt();
    assert!((omegas[0] - pendulum).abs() < 1e-12, "{omegas:?}");
    assert!((omegas[1] - 5.0).abs() < 1e-12, "{omegas:?}");
    // --at initial keeps the old point, and says it is not an equilibrium.
    let v = json(&sulky(&["modes", f, "--at", "initial", "--format", "json"]));
    assert_eq!(v["operating_point"], "given");
    assert_eq!(v["linearised_at"][1]["value"].as_f64(), Some(0.4));
    // A rate with --at equilibrium is a contradiction.
    let o = sulky(&["modes", f, "--at", "equilibrium", "--at", "r'=1"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("its rates are zero"), "{}", stderr(&o));

    // simulate --from equilibrium stays at rest (no drop).
    let o = sulky(&[
        "simulate",
        f,
        "--from",
        "equilibrium",
        "--t-end",
        "2",
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("at rest at the static equilibrium"));
    let v = json(&o);
    for x in v["states"]["r"].as_array().unwrap() {
        assert!((x.as_f64().unwrap() - r).abs() < 1e-12, "{x}");
    }
}

#[test]
fn a_constant_force_on_a_free_mass_has_no_equilibrium_and_says_why() {
    let path = model_file(
        "no-equilibrium",
        "pushed.yaml",
        "sulky: 1\nname: pushed\nparameters:\n  m: 2 [kg]\n  F: 3 [N]\ncoordinates: {x: {initial: 0}}\ncomponents:\n  - {type: mass, name: body, coordinate: x, value: m}\n  - {type: force, name: push, at: x, value: F}\n",
    );
    let f: &str = &path;
    for args in [
        vec!["equilibrium", f],
        vec!["simulate", f, "--from", "equilibrium", "--t-end", "1"],
    ] {
        let o = sulky(&args);
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        let e = stderr(&o);
        assert!(
            e.contains("no static equilibrium: nothing holds `x` against a static force of 3"),
            "{e}"
        );
    }
}

#[test]
fn a_sign_error_in_one_equation_is_blamed_on_that_equation_alone() {
    // The damper's terms have the wrong sign in the equation of x2 only: the advice must not
    // touch the equation of x1, which is right.
    let f = model_file(
        "one-row",
        "damper-sign.yaml",
        "sulky: 1\nname: damper-sign\nunits: none\nparameters: {m1: 1, m2: 2, k1: 100, k: 50, c: 3}\ncoordinates: {x1: {initial: 0.01}, x2: {initial: 0}}\nequations:\n  x1: m1*x1'' + c*(x1' - x2') + k*(x1 - x2) + k1*x1 = 0\n  x2: m2*x2'' - c*(x2' - x1') + k*(x2 - x1) = 0\n",
    );
    let text = stdout(&sulky(&["modes", &f]));
    assert!(
        text.contains("enters the equation of `x2` with the wrong sign"),
        "{text}"
    );
    assert!(text.contains("The equation of `x1` has it right"), "{text}");
    assert!(
        text.contains("Fix: change the sign of the damping terms in the equation of `x2` only."),
        "{text}"
    );
    assert!(
        !text.contains("in the equations of `x1` and `x2`"),
        "{text}"
    );
    assert!(
        text.contains("The equation of `x2` is the likely culprit"),
        "{text}"
    );
}

#[test]
fn frf_of_a_component_force_is_that_combination_of_the_coordinates() {
    // The suspension spring's force ks·(zs − zu) and the tyre's kt·(zu − r), against the
    // coordinates' own responses to the road r.
    let response = |output: &str| -> Vec<(f64, f64)> {
        let o = sulky(&[
            "frf",
            "models/examples/quarter-car.yaml",
            "--input",
            "r",
            "--output",
            output,
            "--from",
            "0.5",
            "--to",
            "20",
            "--points",
            "25",
            "--format",
            "json",
        ]);
        assert!(o.status.success(), "{output}: {}", stderr(&o));
        let v = json(&o);
        (0..25)
            .map(|k| (v["re"][k].as_f64().unwrap(), v["im"][k].as_f64().unwrap()))
            .collect()
    };
    let (zs, zu) = (response("zs"), response("zu"));
    let (spring, tyre) = (response("force(suspension)"), response("force(tyre)"));
    let close = |a: (f64, f64), b: (f64, f64)| {
        let scale = b.0.hypot(b.1);
        (a.0 - b.0).abs() <= 1e-9 * scale && (a.1 - b.1).abs() <= 1e-9 * scale
    };
    for k in 0..25 {
        let want = (20000.0 * (zs[k].0 - zu[k].0), 20000.0 * (zs[k].1 - zu[k].1));
        assert!(close(spring[k], want), "{k}: {:?} vs {want:?}", spring[k]);
        let want = (180000.0 * (zu[k].0 - 1.0), 180000.0 * zu[k].1);
        assert!(close(tyre[k], want), "{k}: {:?} vs {want:?}", tyre[k]);
    }
    let o = sulky(&[
        "frf",
        "models/examples/quarter-car.yaml",
        "--input",
        "r",
        "--output",
        "force(body)",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("`body` is a mass"), "{}", stderr(&o));
}

#[test]
fn a_critically_damped_oscillator_has_two_real_eigenvalues_each_with_its_shape() {
    // ζ = 1: λ = −ωₙ twice, ωₙ = √(k/m) = 50.7339 rad/s. The state matrix has a Jordan block
    // there and its second eigenvector is useless (it once gave the shape x = 0); the
    // classically damped path gives the double root and the shape of the mode to both.
    let o = sulky(&[
        "modes",
        "models/examples/sdof.yaml",
        "--set",
        "zeta=1",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&o);
    assert!(
        v["method"].as_str().unwrap().contains("classical damping"),
        "{}",
        v["method"]
    );
    let eigenvalues = v["eigenvalues"].as_array().unwrap();
    assert_eq!(eigenvalues.len(), 2);
    for e in eigenvalues {
        let re = e["re"].as_f64().unwrap();
        assert!((re + 50.733_853_436_482).abs() < 1e-9, "{e}");
        assert_eq!(e["im"].as_f64(), Some(0.0));
        assert_eq!(e["shape"]["x"]["re"].as_f64(), Some(1.0), "{e}");
    }
}
