//! The facade against closed forms: a base-excited oscillator m x'' + c (x' − u') + k (x − u) = 0,
//! whose matrices, eigenvalues λ = −ζω ± iω√(1−ζ²), free vibration, frequency response
//! H = (k + iωc)/(k − ω²m + iωc), swept amplitudes and optimum are known by hand. Everything
//! here goes through the crate `sulky` alone.

use std::error::Error as _;

use sulky::{Complex64, Error, Model, SimulateOptions, SweepOptions};

/// m = 2 kg, k = 50 N/m (ω = 5 rad/s), c from ζ = 0.05, driven at 3 rad/s by 2 mm.
const OSCILLATOR: &str = r#"
sulky: 1
name: oscillator
parameters:
  m: 2 [kg]
  k: 50 [N/m]
  zeta: 0.05
  c: 2*zeta*sqrt(k*m)
coordinates:
  x: {unit: m, initial: 0.01}
inputs:
  u: 0.002 [m] * sin(3 [rad/s] * t)
components:
  - {type: mass, coordinate: x, value: m}
  - {type: spring, name: spring, between: [x, u], stiffness: k}
  - {type: damper, name: damper, between: [x, u], coefficient: c}
"#;

/// The same oscillator written as Newton's law.
const NEWTON: &str = r#"
sulky: 1
name: oscillator-newton
parameters:
  m: 2 [kg]
  k: 50 [N/m]
  zeta: 0.05
  c: 2*zeta*sqrt(k*m)
coordinates:
  x: {unit: m, initial: 0.01}
inputs:
  u: 0.002 [m] * sin(3 [rad/s] * t)
equations:
  x: m*x'' = -c*(x' - u') - k*(x - u)
"#;

fn oscillator() -> Model {
    Model::from_yaml_str(OSCILLATOR).unwrap()
}

fn response(m: f64, c: f64, k: f64, w: f64) -> Complex64 {
    let num = Complex64::new(k, w * c);
    let den = Complex64::new(k - w * w * m, w * c);
    num / den
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

#[test]
fn matrices_and_modes_are_the_closed_form() {
    let model = oscillator();
    let mck = model.matrices().unwrap();
    let c = 2.0 * 0.05 * (50.0_f64 * 2.0).sqrt();
    assert_eq!(mck.coordinates, ["x"]);
    assert!(mck.linearised_at.is_none());
    assert!(close(mck.m[(0, 0)], 2.0, 1e-15));
    assert!(close(mck.c[(0, 0)], c, 1e-15));
    assert!(close(mck.k[(0, 0)], 50.0, 1e-15));

    let modes = model.modes().unwrap();
    assert!(modes.stable());
    let (w, zeta) = (5.0_f64, 0.05_f64);
    let mut lambdas = modes.eigenvalues();
    lambdas.sort_by(|a, b| a.im.total_cmp(&b.im));
    assert_eq!(lambdas.len(), 2);
    let damped = w * (1.0 - zeta * zeta).sqrt();
    assert!(close(lambdas[1].re, -zeta * w, 1e-10));
    assert!(close(lambdas[1].im, damped, 1e-10));
    assert!(close(lambdas[0].im, -damped, 1e-10));
    assert!(close(
        modes.freq_hz()[0],
        w / (2.0 * std::f64::consts::PI),
        1e-10
    ));
    assert!(modes.to_text().contains("stable"));
}

#[test]
fn large_models_give_sparse_matrices_and_refuse_dense_ones() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../models/examples/chain-10000.yaml"
    );
    let model = Model::load(path).unwrap();
    let e = model.matrices().unwrap_err();
    assert!(matches!(e, Error::TooLarge(_)), "{e:?}");
    assert!(e.to_string().contains("sparse_matrices"), "{e}");
    // The frequency response is solved sparsely at this size: what stops it is that the chain
    // has no input to drive it.
    let e = model.frf("u", "x[1]", &[1.0]).unwrap_err();
    assert!(e.to_string().contains("no inputs"), "{e}");
    // A chain fixed at both ends: K = k·tridiag(−1, 2, −1), M = m·I, no damping.
    let s = model.sparse_matrices().unwrap();
    let n = 10_000;
    assert_eq!(s.coordinates.len(), n);
    assert_eq!(s.k.compute_nnz(), 3 * n - 2);
    assert_eq!(s.m.compute_nnz(), n);
    assert_eq!(s.c.compute_nnz(), 0);
    for i in [0, 1, n / 2, n - 1] {
        assert!(close(*s.k.get(i, i).unwrap(), 2000.0, 1e-15));
        assert!(close(*s.m.get(i, i).unwrap(), 1.0, 1e-15));
        if i + 1 < n {
            assert!(close(*s.k.get(i, i + 1).unwrap(), -1000.0, 1e-15));
            assert!(s.k.get(i, (i + 2) % n).is_none());
        }
    }
}

#[test]
fn sparse_and_dense_matrices_agree() {
    let model = oscillator();
    let (d, s) = (model.matrices().unwrap(), model.sparse_matrices().unwrap());
    assert_eq!(s.m.to_dense(), d.m);
    assert_eq!(s.c.to_dense(), d.c);
    assert_eq!(s.k.to_dense(), d.k);
}

#[test]
fn a_changed_parameter_carries_its_dependents_and_is_kept() {
    let model = oscillator().with_parameter("k", 200.0).unwrap();
    // c = 2ζ√(km) follows k.
    let c = 2.0 * 0.05 * (200.0_f64 * 2.0).sqrt();
    assert!(close(model.parameter("c").unwrap(), c, 1e-15));
    assert!(close(model.matrices().unwrap().c[(0, 0)], c, 1e-15));
    // Set by name, c keeps its value when k changes again; ζ no longer reaches it.
    let model = model.with_parameter("c", 1.5).unwrap();
    let model = model.with_parameter("k", 80.0).unwrap();
    assert!(close(model.parameter("c").unwrap(), 1.5, 1e-15));
    assert!(close(model.matrices().unwrap().k[(0, 0)], 80.0, 1e-15));
    // The same as the file written with those values.
    let written = OSCILLATOR
        .replace("k: 50 [N/m]", "k: 80 [N/m]")
        .replace("c: 2*zeta*sqrt(k*m)", "c: 1.5 [N*s/m]");
    let fresh = Model::from_yaml_str(&written).unwrap();
    let (a, b) = (model.modes().unwrap(), fresh.modes().unwrap());
    assert_eq!(a.eigenvalues(), b.eigenvalues());
}

#[test]
fn simulation_is_the_free_vibration_and_follows_a_changed_parameter() {
    // Undamped and undriven: x = x0 cos(ωt).
    let text = OSCILLATOR
        .replace("zeta: 0.05", "zeta: 0")
        .replace("0.002 [m] * sin(3 [rad/s] * t)", "0 [m]");
    let mut model = Model::from_yaml_str(&text).unwrap();
    let options = SimulateOptions {
        t_end: 3.0,
        output_step: Some(0.01),
        ..Default::default()
    };
    for (run, w) in [5.0_f64, 10.0].into_iter().enumerate() {
        if run == 1 {
            // k = ω² m; the compiled equations of the first run are updated, not rebuilt.
            model.set_parameter("k", w * w * 2.0).unwrap();
        }
        let sim = model.simulate(&options).unwrap();
        let x = sim.column("x").unwrap();
        let v = sim.column("x'").unwrap();
        assert_eq!(sim.columns(), ["x", "x'"]);
        assert_eq!(sim.time().len(), 301);
        for ((&t, &x), &v) in sim.time().iter().zip(x).zip(v) {
            assert!(
                (x - 0.01 * (w * t).cos()).abs() < 1e-9,
                "ω = {w}, t = {t}: x = {x}"
            );
            assert!(
                (v + 0.01 * w * (w * t).sin()).abs() < 1e-8,
                "ω = {w}, t = {t}: v = {v}"
            );
        }
        assert!(sim.column("y").is_none());
    }
}

#[test]
fn frequency_response_is_the_closed_form_for_coordinates_and_forces() {
    let model = oscillator();
    let c = 2.0 * 0.05 * 10.0;
    let omegas = [0.0, 1.0, 3.0, 5.0, 12.0, 100.0];
    let h = model.frf("u", "x", &omegas).unwrap();
    let force = model.frf("u", "force(spring)", &omegas).unwrap();
    let rate = model.frf("u", "x'", &omegas).unwrap();
    for (k, &w) in omegas.iter().enumerate() {
        let expect = response(2.0, c, 50.0, w);
        assert!((h[k] - expect).norm() <= 1e-12 * expect.norm(), "ω = {w}");
        // The spring's force k (x − u), per unit u, in magnitude (its sign is a convention).
        let f = 50.0 * (expect - Complex64::new(1.0, 0.0)).norm();
        assert!(
            close(force[k].norm(), f, 1e-10),
            "ω = {w}: {} vs {f}",
            force[k].norm()
        );
        let v = Complex64::new(0.0, w) * expect;
        assert!(
            (rate[k] - v).norm() <= 1e-12 * v.norm().max(1e-12),
            "ω = {w}"
        );
    }
}

#[test]
fn sweeps_and_optimisation_read_the_ranges_as_the_command_line_does() {
    let model = oscillator();
    // amplitude(x) is the steady amplitude under u = 2 mm sin(3t): 2 mm · |H(3)|.
    let options = SweepOptions {
        jobs: 2,
        ..Default::default()
    };
    let sweep = model
        .sweep(&["k=[40, 50, 60]"], &["amplitude(x)"], &options)
        .unwrap();
    assert_eq!(sweep.parameters, ["k"]);
    // A bare number is read in the unit the file writes k in, and the note says so.
    assert_eq!(
        sweep.notes,
        ["k: numbers without a unit are read in [N/m], the unit the model writes `k` in"]
    );
    assert_eq!(sweep.column("k").unwrap(), [40.0, 50.0, 60.0]);
    assert_eq!((sweep.len(), sweep.errors()), (3, &[][..]));
    let amplitudes = sweep.column("amplitude(x)").unwrap();
    assert_eq!(sweep.row(1), Ok(&amplitudes[1..2]));
    for (case, a) in (0..3).map(|k| sweep.case(k)).zip(&amplitudes) {
        let k = case[0];
        let c = 2.0 * 0.05 * (k * 2.0).sqrt();
        let expect = 0.002 * response(2.0, c, k, 3.0).norm();
        assert!(close(*a, expect, 1e-9), "k = {k}: {a} vs {expect}");
    }
    // Above ω²m = 18 N/m the amplitude falls towards 2 mm as k grows: the optimum is the
    // upper bound.
    let best = model
        .minimize(&["k=100..1000"], "amplitude(x)", &Default::default())
        .unwrap();
    assert!(close(best.best.values[0], 1000.0, 1e-6), "{:?}", best.best);
    let c = 2.0 * 0.05 * (2000.0_f64).sqrt();
    let expect = 0.002 * response(2.0, c, 1000.0, 3.0).norm();
    assert!(close(best.best.value, expect, 1e-6));
    assert_eq!(best.sides[0], sulky::study::Side::Upper);
    // The same box in SI numbers (k's written unit is N/m, so they are the same numbers).
    let si = model
        .minimize_si(&[("k", 100.0, 1000.0)], "amplitude(x)", &Default::default())
        .unwrap();
    assert_eq!(si.best.values, best.best.values);
    let bad = model.minimize_si(&[("k", f64::NAN, 1.0)], "amplitude(x)", &Default::default());
    assert!(
        bad.unwrap_err()
            .to_string()
            .contains("the bounds of `k` must be finite")
    );
}

#[test]
fn newtons_law_and_lagrange_agree() {
    let lagrange = oscillator();
    let newton = Model::from_yaml_str(NEWTON).unwrap();
    assert!(lagrange.compare(&newton).unwrap().equivalent);
    assert!(lagrange.compare(&lagrange).unwrap().equivalent);
    let flipped = Model::from_yaml_str(&NEWTON.replace("- k*(x - u)", "+ k*(x - u)")).unwrap();
    let c = lagrange.compare(&flipped).unwrap();
    assert!(!c.equivalent);
    assert!(!c.differences.is_empty());
}

#[test]
fn an_analysis_session_derives_once() {
    let before = sulky::mech::derivations_on_this_thread();
    let model = oscillator().with_parameter("m", 3.0).unwrap();
    model.matrices().unwrap();
    model.modes().unwrap();
    model.simulate(&SimulateOptions::default()).unwrap();
    model.frf("u", "force(damper)", &[1.0]).unwrap();
    model
        .sweep(&["k=[40, 50]"], &["amplitude(x)"], &SweepOptions::default())
        .unwrap();
    model
        .clone()
        .with_parameter("k", 10.0)
        .unwrap()
        .modes()
        .unwrap();
    assert_eq!(sulky::mech::derivations_on_this_thread() - before, 1);
}

#[test]
fn a_parameter_error_keeps_the_typed_cause() {
    use sulky::model::{DefinitionError, ParameterError};
    let e = oscillator().with_parameter("kk", 1.0).unwrap_err();
    let cause = e.source().and_then(|s| s.downcast_ref::<ParameterError>());
    assert!(
        matches!(cause, Some(ParameterError::Unknown { name, .. }) if name == "kk"),
        "{e:?}"
    );
    let e = oscillator().with_parameter("k", -50.0).unwrap_err();
    let cause = e.source().and_then(|s| s.downcast_ref::<ParameterError>());
    assert!(
        matches!(
            cause,
            Some(ParameterError::Definition(DefinitionError::Unevaluable { parameter, .. })) if parameter == "c"
        ),
        "{e:?}"
    );
}

#[test]
fn errors_name_the_fault_and_keep_their_cause() {
    fn is_error<E: std::error::Error + Send + Sync + 'static>(_: &E) {}
    let model = oscillator();

    let e = model.clone().with_parameter("kk", 1.0).unwrap_err();
    is_error(&e);
    assert!(matches!(e, Error::Parameter(_)));
    assert!(
        e.to_string()
            .contains("`kk` is not a parameter; the parameters are m, k, zeta, c")
    );
    let e = model.clone().with_parameter("k", f64::NAN).unwrap_err();
    assert!(e.to_string().contains("finite"), "{e}");
    // A derived value that cannot be computed changes nothing.
    let mut m = model.clone();
    let e = m.set_parameter("k", -50.0).unwrap_err();
    assert!(e.to_string().contains("parameter `c`"), "{e}");
    assert_eq!(m.parameter("k"), Some(50.0));

    let e = Model::from_yaml_str("sulky: 1\ncoordinates: {x: {unit: m}}\ncomponents:\n  - {type: mass, coordinate: x, value: 2 [kgg]}\n").unwrap_err();
    assert!(matches!(e, Error::Load(_)));
    assert!(e.to_string().contains("<string>:4:"), "{e}");

    let e = model.frf("u", "y", &[1.0]).unwrap_err();
    assert!(e.to_string().contains("`y` is not a coordinate"), "{e}");
    let cause = e
        .source()
        .and_then(|s| s.downcast_ref::<sulky::modal::ModalError>());
    assert!(cause.is_some(), "{e:?}");
    let e = model.frf("u", "force(nothing)", &[1.0]).unwrap_err();
    assert!(e.to_string().contains("nothing"), "{e}");
    let e = model.frf("u", "x", &[f64::NAN]).unwrap_err();
    assert!(e.to_string().contains("angular frequencies"), "{e}");

    let bad = SimulateOptions {
        t_end: -1.0,
        ..Default::default()
    };
    let e = model.simulate(&bad).unwrap_err();
    assert!(matches!(e, Error::Settings(_)));
    assert!(e.to_string().contains("end time must be positive"), "{e}");

    let e = model
        .sweep(&["k=[1, 2"], &["amplitude(x)"], &SweepOptions::default())
        .unwrap_err();
    assert!(matches!(e, Error::Range(_)), "{e:?}");
    // The library speaks of the range, not of the command line's flag for it.
    assert!(e.to_string().starts_with("the range 'k=[1, 2': "), "{e}");
    let e = model
        .sweep(&["k=[1 [kg]]"], &["amplitude(x)"], &SweepOptions::default())
        .unwrap_err();
    assert!(!e.to_string().contains("--"), "{e}");
    let e = model
        .minimize(&["q=1..2"], "amplitude(x)", &Default::default())
        .unwrap_err();
    assert!(matches!(e, Error::Bound(_)), "{e:?}");
    assert!(e.to_string().contains("`q` is not a parameter"), "{e}");
    let e = model
        .sweep(&["k=[1, 2]"], &["amplitude(y)"], &SweepOptions::default())
        .unwrap_err();
    assert!(
        matches!(&e, Error::Setup(sulky::study::SetupError::Metric { metric, .. }) if metric == "amplitude(y)"),
        "{e:?}"
    );
    let e = model.clone().with_initial(&[("y", 0.0, 0.0)]).unwrap_err();
    assert!(e.to_string().contains("`y` is not a coordinate"), "{e}");
}

#[test]
fn a_compiled_model_follows_changes_of_its_forcing() {
    // The thesis disk driven by x1 = −X sin(w t): doubling X doubles the response (the model
    // is linear and starts at rest), and a new w is the same as a file written with it.
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/smart-sulky.yaml");
    let mut model = Model::load(path).unwrap();
    let options = SimulateOptions {
        t_end: 2.0,
        output_step: Some(0.01),
        ..Default::default()
    };
    let once = model.simulate(&options).unwrap();
    let x = model.parameter("X").unwrap();
    model.set_parameter("X", 2.0 * x).unwrap();
    let twice = model.simulate(&options).unwrap();
    let (a, b) = (
        once.column("theta").unwrap(),
        twice.column("theta").unwrap(),
    );
    let peak = a.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!(peak > 1e-3);
    for (p, q) in a.iter().zip(b) {
        assert!((q - 2.0 * p).abs() <= 1e-9 * peak, "{q} vs 2·{p}");
    }
    model.set_parameter("w", 20.0).unwrap();
    let changed = model.simulate(&options).unwrap();
    let text = std::fs::read_to_string(path).unwrap();
    let written = text
        .replace("w: 23.72 [rad/s]", "w: 20 [rad/s]")
        .replace("X: 0.409 [ft]", "X: 0.818 [ft]");
    let fresh = Model::from_yaml_str(&written).unwrap();
    let expect = fresh.simulate(&options).unwrap();
    let (c, d) = (
        changed.column("theta").unwrap(),
        expect.column("theta").unwrap(),
    );
    for (p, q) in c.iter().zip(d) {
        assert!((p - q).abs() <= 1e-12 * peak, "{p} vs {q}");
    }
}

#[test]
fn a_failed_simulation_leaves_the_model_usable() {
    let model = oscillator();
    let starved = SimulateOptions {
        t_end: 10.0,
        method: sulky::Method::Dopri5,
        max_steps: 3,
        ..Default::default()
    };
    let e = model.simulate(&starved).unwrap_err();
    assert!(matches!(e, Error::Simulate(_)), "{e:?}");
    assert!(e.to_string().contains("max_steps"), "{e}");
    let sim = model.simulate(&SimulateOptions::default()).unwrap();
    assert!(sim.column("x").unwrap().iter().all(|v| v.is_finite()));
    // Nothing to vary is said, not a panic.
    let e = model
        .minimize(&[], "amplitude(x)", &Default::default())
        .unwrap_err();
    assert!(e.to_string().contains("nothing to vary"), "{e}");
    assert!(model.frf("u", "x", &[]).unwrap().is_empty());
}

#[test]
fn one_model_serves_several_threads() {
    fn shared<T: Send + Sync>(_: &T) {}
    let model = oscillator();
    shared(&model);
    let alone = model.modes().unwrap().eigenvalues();
    let together: Vec<Vec<Complex64>> = std::thread::scope(|s| {
        let runs: Vec<_> = (0..4)
            .map(|_| s.spawn(|| model.modes().unwrap().eigenvalues()))
            .collect();
        runs.into_iter().map(|r| r.join().unwrap()).collect()
    });
    assert!(together.iter().all(|e| *e == alone));
}

#[test]
fn a_parameter_set_by_name_stays_set_in_sweeps_and_simulations() {
    // c is defined from k; once set by name it no longer follows k, in a sweep of k ...
    let mut model = oscillator().with_parameter("c", 1.5).unwrap();
    let sweep = model
        .sweep(&["k=[40, 60]"], &["amplitude(x)"], &SweepOptions::default())
        .unwrap();
    for (case, a) in sweep
        .column("k")
        .unwrap()
        .iter()
        .zip(sweep.column("amplitude(x)").unwrap())
    {
        let expect = 0.002 * response(2.0, 1.5, *case, 3.0).norm();
        assert!(close(a, expect, 1e-9), "k = {case}: {a} vs {expect}");
    }
    // ... nor in the compiled form, made before k changes.
    let options = SimulateOptions {
        t_end: 1.0,
        output_step: Some(0.01),
        ..Default::default()
    };
    model.simulate(&options).unwrap();
    model.set_parameter("k", 80.0).unwrap();
    let changed = model.simulate(&options).unwrap();
    let written = OSCILLATOR
        .replace("k: 50 [N/m]", "k: 80 [N/m]")
        .replace("c: 2*zeta*sqrt(k*m)", "c: 1.5 [N*s/m]");
    let fresh = Model::from_yaml_str(&written)
        .unwrap()
        .simulate(&options)
        .unwrap();
    let (a, b) = (changed.column("x").unwrap(), fresh.column("x").unwrap());
    for (p, q) in a.iter().zip(b) {
        assert!((p - q).abs() <= 1e-12 * 0.01, "{p} vs {q}");
    }
}

/// The oscillator's base motion u = 0.002 sin(3t) m read from a table sampled every `h` s (the
/// times jittered by up to a fifth of a step, as a logger's are), written as CSV in `dir`, in
/// millimetres.
fn tabulated_oscillator(dir: &std::path::Path, h: f64, t_last: f64) -> Model {
    use std::fmt::Write as _;
    let n = (t_last / h).round() as usize;
    let mut csv = String::from("time_s,u_mm\n");
    for i in 0..=n {
        let jitter = if i == 0 || i == n {
            0.0
        } else {
            0.2 * h * (1.7 * i as f64).sin()
        };
        let t = i as f64 * h + jitter;
        let _ = writeln!(csv, "{t:?},{:?}", 2.0 * (3.0 * t).sin());
    }
    let path = dir.join(format!("u-{n}.csv"));
    std::fs::write(&path, csv).unwrap();
    let text = OSCILLATOR.replace(
        "u: 0.002 [m] * sin(3 [rad/s] * t)",
        &format!("u: {{table: '{}', column: u_mm, unit: mm}}", path.display()),
    );
    Model::from_yaml_str(&text).unwrap()
}

#[test]
fn a_tabulated_input_gives_the_analytic_response_at_the_splines_order() {
    let dir = tempfile::tempdir().unwrap();
    let options = SimulateOptions {
        t_end: 8.0,
        method: sulky::Method::Dopri5,
        rtol: Some(1e-12),
        atol: Some(1e-14),
        output_step: Some(0.01),
        ..Default::default()
    };
    let exact = oscillator().simulate(&options).unwrap();
    let reference = exact.column("x").unwrap();
    let deviation = |h: f64| {
        let sim = tabulated_oscillator(dir.path(), h, 8.0)
            .simulate(&options)
            .unwrap();
        assert_eq!(sim.time(), exact.time());
        sim.column("x")
            .unwrap()
            .iter()
            .zip(reference)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    // The forcing reads u and u' (the damper): the spline's u' errs by O(h³), its u by O(h⁴);
    // the response follows the larger.
    let (coarse, fine) = (deviation(0.04), deviation(0.02));
    let order = (coarse / fine).log2();
    assert!(
        coarse < 1e-3 * 0.002 && (2.7..4.5).contains(&order),
        "deviation {coarse:e} at h = 0.04 s, {fine:e} at 0.02 s: order {order}"
    );

    // Past the table's end the solve stops before it starts, naming the input.
    let late = SimulateOptions {
        t_end: 9.0,
        ..options
    };
    let err = tabulated_oscillator(dir.path(), 0.04, 8.0)
        .simulate(&late)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("the table of input `u` has values only from 0 to 8 s"),
        "{err}"
    );
}

#[test]
fn a_grid_of_si_values_is_the_product_with_the_last_parameter_fastest() {
    let model = oscillator();
    let ks = [40.0, 60.0];
    let ms = [1.0, 2.0, 3.0];
    let grid = model.grid_of_values(&[("k", &ks), ("m", &ms)]).unwrap();
    assert_eq!(grid.len(), 6);
    assert_eq!(grid.parameters(), ["k", "m"]);
    assert_eq!(grid.case(1), [40.0, 2.0]);
    assert_eq!(grid.case(3), [60.0, 1.0]);
    // The same cases as the command line's ranges, and the same amplitudes from them.
    let options = SweepOptions::default();
    let metrics = ["amplitude(x)"];
    let by_text = model.grid(&["k=[40, 60]", "m=[1, 2, 3]"]).unwrap();
    assert_eq!(
        (0..6).map(|k| by_text.case(k)).collect::<Vec<_>>(),
        (0..6).map(|k| grid.case(k)).collect::<Vec<_>>()
    );
    let continue_ = &mut |_: usize, _: usize| std::ops::ControlFlow::Continue(());
    let a = model
        .sweep_grid(&grid, &metrics, &options, continue_)
        .unwrap();
    let b = model
        .sweep_grid(&by_text, &metrics, &options, continue_)
        .unwrap();
    assert_eq!(a.column("amplitude(x)"), b.column("amplitude(x)"));
    for (case, value) in (0..a.len())
        .map(|k| a.case(k))
        .zip(a.column("amplitude(x)").unwrap())
    {
        let (k, m) = (case[0], case[1]);
        let expect = 0.002 * response(m, 2.0 * 0.05 * (k * m).sqrt(), k, 3.0).norm();
        assert!(
            close(value, expect, 1e-9),
            "k = {k}, m = {m}: {value} vs {expect}"
        );
    }
    // Faults name the parameter.
    let fault = |vary: &[(&str, &[f64])]| model.grid_of_values(vary).unwrap_err().to_string();
    assert!(
        fault(&[("kk", &ks)])
            .contains("`kk` is not a parameter of the model; the parameters are m, k, zeta, c")
    );
    assert!(fault(&[("k", &ks), ("k", &ms)]).contains("`k` is swept twice"));
    assert!(fault(&[("k", &[])]).contains("`k` is given no values"));
    assert!(fault(&[("k", &[1.0, f64::NAN])]).contains("must be finite, not NaN"));
    let many = vec![1.0; 10_000];
    assert!(fault(&[("k", &many), ("m", &many)]).contains("more than 50000000 cases"));
}

#[test]
fn a_sweep_reports_progress_and_stops_when_told() {
    let model = oscillator();
    let ks: Vec<f64> = (0..3000).map(|i| 20.0 + i as f64 * 0.01).collect();
    let grid = model.grid_of_values(&[("k", &ks)]).unwrap();
    let options = SweepOptions {
        jobs: 1,
        ..Default::default()
    };
    let mut heard = Vec::new();
    let all = model
        .sweep_grid(&grid, &["amplitude(x)"], &options, &mut |done, total| {
            heard.push((done, total));
            std::ops::ControlFlow::Continue(())
        })
        .unwrap();
    assert_eq!(all.len(), 3000);
    assert_eq!(heard.last(), Some(&(3000, 3000)));
    assert!(heard.windows(2).all(|w| w[0].0 < w[1].0), "{heard:?}");
    // Stopped after the first block: the error says how far it got.
    let stopped = model.sweep_grid(&grid, &["amplitude(x)"], &options, &mut |_, _| {
        std::ops::ControlFlow::Break(())
    });
    match stopped {
        Err(Error::Interrupted { done, total }) => {
            assert_eq!(total, 3000);
            assert!(done > 0 && done < 3000, "{done}");
        }
        other => panic!("{other:?}"),
    }
}
