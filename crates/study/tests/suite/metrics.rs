//! Metrics against independent references: the SDOF's closed-form transmissibility, and the
//! long-run peak of a time simulation.

use sulky_mech::Equations;
use sulky_ode::{Method, Settings};
use sulky_study::{Evaluator, Metric, Path, SetupError};

fn model(path: &str) -> sulky_model::Model {
    let file = format!("{}/../../models/{path}", env!("CARGO_MANIFEST_DIR"));
    sulky_model::load_file(std::path::Path::new(&file), &[]).unwrap()
}

fn equations(path: &str) -> Equations {
    sulky_mech::derive(&model(path)).unwrap()
}

fn evaluator(path: &str, swept: &[&str], metrics: &[&str], s: Settings, settle: f64) -> Evaluator {
    let model = model(path);
    let mut eqs = sulky_mech::derive(&model).unwrap();
    let names: Vec<String> = swept.iter().map(|s| s.to_string()).collect();
    let metrics: Vec<Metric> = metrics.iter().map(|m| Metric::parse(m).unwrap()).collect();
    Evaluator::new(&model, &mut eqs, &names, &metrics, s, settle).unwrap()
}

#[test]
fn sdof_amplitude_is_the_closed_form_transmissibility() {
    let eqs = equations("examples/sdof.yaml");
    let p = |n: &str| eqs.parameter(n).unwrap();
    let (m, x_amp, w) = (p("m"), p("X"), p("w"));
    let mut ev = evaluator(
        "examples/sdof.yaml",
        &["k", "c"],
        &["amplitude(x)"],
        Settings::default(),
        0.0,
    );
    assert_eq!(ev.path(), Path::FrequencyResponse);
    for (k, c) in [(1e4, 0.0), (6e4, 150.0), (2e5, 900.0), (3.0e3, 10.0)] {
        let got = ev.evaluate(&[k, c]).unwrap()[0];
        let want = x_amp
            * ((k * k + (c * w).powi(2)) / ((k - m * w * w).powi(2) + (c * w).powi(2))).sqrt();
        assert!(
            ((got - want) / want).abs() < 1e-12,
            "k {k}, c {c}: {got} vs {want}"
        );
    }
}

#[test]
fn amplitude_is_the_long_run_peak_of_a_simulation() {
    // Damped, so the transient has died out after the settling time; the exact discretisation
    // samples the steady state on a fine grid.
    let s = Settings {
        method: Method::Auto,
        t_end: 40.0,
        output_step: Some(1e-4),
        ..Settings::default()
    };
    let mut ev = evaluator(
        "examples/sdof.yaml",
        &["zeta"],
        &["amplitude(x)", "peak(abs(x))"],
        s,
        30.0,
    );
    assert_eq!(ev.path(), Path::Simulation);
    let mut seen = Vec::new();
    for zeta in [0.05, 0.2] {
        let v = ev.evaluate(&[zeta]).unwrap();
        seen.push(v[0]);
        assert!(
            ((v[0] - v[1]) / v[0]).abs() < 1e-6,
            "zeta {zeta}: amplitude {} vs peak {}",
            v[0],
            v[1]
        );
    }
    // c = 2*zeta*sqrt(k*m) follows the swept zeta.
    assert!((seen[0] - seen[1]).abs() > 1e-3 * seen[0], "{seen:?}");
}

#[test]
fn metrics_combine_with_parameters_and_report_errors() {
    let mut ev = evaluator(
        "examples/sdof.yaml",
        &[],
        &["2*amplitude(x)/X"],
        Settings::default(),
        0.0,
    );
    let v = ev.evaluate(&[]).unwrap()[0];
    assert!(v > 0.0 && v.is_finite());
    let pendulum = model("examples/pendulum.yaml");
    let mut eqs = sulky_mech::derive(&pendulum).unwrap();
    let e = Evaluator::new(
        &pendulum,
        &mut eqs,
        &[],
        &[Metric::parse("amplitude(theta)").unwrap()],
        Settings::default(),
        0.0,
    )
    .unwrap_err();
    assert!(
        matches!(&e, SetupError::Unsupported(m) if m.contains("nonlinear")),
        "{e:?}"
    );
    let sdof = model("examples/sdof.yaml");
    let mut eqs = sulky_mech::derive(&sdof).unwrap();
    let e = Evaluator::new(
        &sdof,
        &mut eqs,
        &[],
        &[Metric::parse("peak(abs(q))").unwrap()],
        Settings::default(),
        0.0,
    )
    .unwrap_err();
    assert!(
        matches!(&e, SetupError::Metric { metric, reason } if metric == "peak(abs(q))" && reason.contains("`q`")),
        "{e:?}"
    );
    assert!(e.to_string().starts_with("metric 'peak(abs(q))': "), "{e}");
}

#[test]
fn eigenvalue_metrics_are_the_sdof_damping() {
    let eqs = equations("examples/sdof.yaml");
    let p = |n: &str| eqs.parameter(n).unwrap();
    let wn = (p("k") / p("m")).sqrt();
    let mut ev = evaluator(
        "examples/sdof.yaml",
        &["zeta"],
        &["min_damping_ratio", "max_re_eigenvalue"],
        Settings::default(),
        0.0,
    );
    for zeta in [0.01, 0.3, 0.9] {
        let v = ev.evaluate(&[zeta]).unwrap();
        assert!((v[0] - zeta).abs() < 1e-10, "ζ {zeta}: {}", v[0]);
        assert!((v[1] + zeta * wn).abs() < 1e-9 * wn, "ζ {zeta}: {}", v[1]);
    }
    // The as-coded Appendix B grows at λ = (−cμ + √(c²μ² + 4kμ))/2, μ = 1/(m1 + I/R²) + 1/m2.
    let eqs = equations("thesis/appendix-b-as-coded.yaml");
    let p = |n: &str| eqs.parameter(n).unwrap();
    let mu = 1.0 / (p("m1") + p("I") / p("R").powi(2)) + 1.0 / p("m2");
    let (k, c) = (p("k1"), p("c1"));
    let lambda = (-c * mu + (c * c * mu * mu + 4.0 * k * mu).sqrt()) / 2.0;
    let mut ev = evaluator(
        "thesis/appendix-b-as-coded.yaml",
        &[],
        &["max_re_eigenvalue"],
        Settings::default(),
        0.0,
    );
    let v = ev.evaluate(&[]).unwrap()[0];
    assert!((v - lambda).abs() < 1e-9 * lambda, "{v} vs {lambda}");
}

fn evaluator_for(model: &sulky_model::Model, swept: &[&str], metrics: &[&str]) -> Evaluator {
    let mut eqs = sulky_mech::derive(model).unwrap();
    let names: Vec<String> = swept.iter().map(|s| s.to_string()).collect();
    let metrics: Vec<Metric> = metrics.iter().map(|m| Metric::parse(m).unwrap()).collect();
    Evaluator::new(model, &mut eqs, &names, &metrics, Settings::default(), 0.0).unwrap()
}

/// The batched path (M, C, K and the forcing specialised to the swept parameters) against Den
/// Hartog's closed form for the primary mass of a damped absorber; sweeping the mass ratio μ
/// changes the absorber's mass, stiffness and damping, all defined from μ in the model.
#[test]
fn tuned_absorber_amplitude_is_den_hartogs_closed_form() {
    let model = model("examples/tuned-mass-damper.yaml");
    let eqs = sulky_mech::derive(&model).unwrap();
    let p = |n: &str| eqs.parameter(n).unwrap();
    let (big_m, big_k, f0, w) = (p("M"), p("K"), p("F0"), p("w"));
    let mut ev = evaluator_for(
        &model,
        &["mu"],
        &["amplitude(x)", "amplitude(xa)", "amplitude(x)/mu"],
    );
    assert!(
        ev.path_description().contains("batches"),
        "{}",
        ev.path_description()
    );
    let mus = [0.01, 0.05, 0.1, 0.25, 0.6];
    let cases: Vec<Vec<f64>> = mus.iter().map(|&m| vec![m]).collect();
    let refs: Vec<&[f64]> = cases.iter().map(Vec::as_slice).collect();
    let got = ev.evaluate_many(&refs);
    for (&mu, got) in mus.iter().zip(got) {
        let got = got.unwrap();
        // Den Hartog, Mechanical Vibrations (1956), §3.3: g = ω/ωn, f = ωa/ωn, ζ = ca/(2 ma ωn).
        let wn = (big_k / big_m).sqrt();
        let ma = mu * big_m;
        let ka = ma * big_k / big_m / (1.0 + mu).powi(2);
        let ca = 2.0 * ma * (ka / ma).sqrt() * (3.0 * mu / (8.0 * (1.0 + mu).powi(3))).sqrt();
        let (g, f, zeta) = (w / wn, (ka / ma).sqrt() / wn, ca / (2.0 * ma * wn));
        let num = (2.0 * zeta * g).powi(2) + (g * g - f * f).powi(2);
        let den = (2.0 * zeta * g).powi(2) * (g * g - 1.0 + mu * g * g).powi(2)
            + (mu * f * f * g * g - (g * g - 1.0) * (g * g - f * f)).powi(2);
        let want = f0 / big_k * (num / den).sqrt();
        assert!(
            ((got[0] - want) / want).abs() < 1e-12,
            "μ {mu}: {} vs {want}",
            got[0]
        );
        // The absorber: xa = x (ka + iω ca)/(ka − ω² ma + iω ca).
        let ratio =
            ((ka * ka + (w * ca).powi(2)) / ((ka - w * w * ma).powi(2) + (w * ca).powi(2))).sqrt();
        assert!(((got[1] - want * ratio) / (want * ratio)).abs() < 1e-12);
        // A metric reading a swept parameter sees this case's value.
        assert!(((got[2] - want / mu) / (want / mu)).abs() < 1e-12);
    }
}

/// Three coordinates: the amplitudes come from a pivoted complex solve per case (beyond the
/// closed form's two). Checked against Cramer's rule on the 3×3 system written out here, and
/// batches against single evaluations bit for bit.
#[test]
fn three_coordinate_amplitudes_solve_the_dynamic_stiffness() {
    let text = r#"
sulky: 1
name: three-masses
units: none
parameters:
  m1: 2
  m2: 1.5
  m3: 1
  k1: 400
  k2: 300
  k3: 200
  c: 3
  Y: 0.02
  w: 11
coordinates:
  x1: {}
  x2: {}
  x3: {}
inputs:
  y: Y*sin(w*t) + Y/2*cos(w*t + 0.3)
components:
  - {type: mass, name: a, coordinate: x1, value: m1}
  - {type: mass, name: b, coordinate: x2, value: m2}
  - {type: mass, name: top, coordinate: x3, value: m3}
  - {type: spring, name: s1, between: [x1, y], stiffness: k1}
  - {type: spring, name: s2, between: [x2, x1], stiffness: k2}
  - {type: spring, name: s3, between: [x3, x2], stiffness: k3}
  - {type: damper, name: d1, between: [x1, y], coefficient: c}
  - {type: damper, name: d3, between: [x3, x2], coefficient: c}
"#;
    let model = sulky_model::load_str(text, "three-masses.yaml", &[]).unwrap();
    let mut ev = evaluator_for(&model, &["k2", "c"], &["amplitude(x3)", "amplitude(x1)"]);
    assert!(ev.path_description().contains("batches"));
    type C = (f64, f64);
    let mul = |a: C, b: C| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let sub = |a: C, b: C| (a.0 - b.0, a.1 - b.1);
    let det3 = |a: [[C; 3]; 3]| {
        let minor = |r: usize, s: usize| {
            let (r1, r2) = ((r + 1) % 3, (r + 2) % 3);
            let (s1, s2) = ((s + 1) % 3, (s + 2) % 3);
            sub(mul(a[r1][s1], a[r2][s2]), mul(a[r1][s2], a[r2][s1]))
        };
        (0..3).fold((0.0, 0.0), |d, s| {
            let t = mul(a[0][s], minor(0, s));
            (d.0 + t.0, d.1 + t.1)
        })
    };
    let (m1, m2, m3, k1, k3, y, w) = (2.0, 1.5, 1.0, 400.0, 200.0, 0.02, 11.0);
    let mut cases = Vec::new();
    for k2 in [50.0, 300.0, 900.0] {
        for c in [0.5, 3.0, 40.0] {
            cases.push(vec![k2, c]);
        }
    }
    let refs: Vec<&[f64]> = cases.iter().map(Vec::as_slice).collect();
    let batched = ev.evaluate_many(&refs);
    for (case, got) in cases.iter().zip(&batched) {
        let (k2, c) = (case[0], case[1]);
        let z = |k: f64, m: f64, c: f64| (k - w * w * m, w * c);
        let a = [
            [z(k1 + k2, m1, c), (-k2, 0.0), (0.0, 0.0)],
            [(-k2, 0.0), z(k2 + k3, m2, c), z(-k3, 0.0, -c)],
            [(0.0, 0.0), z(-k3, 0.0, -c), z(k3, m3, c)],
        ];
        // y = Y sin ωt + Y/2 cos(ωt + 0.3) = Re[Ŷ e^{iωt}], Ŷ = −iY + (Y/2) e^{0.3i}; the base
        // pushes x1 with (k1 + iωc)·Ŷ.
        let yhat = (y / 2.0 * 0.3f64.cos(), -y + y / 2.0 * 0.3f64.sin());
        let f = [mul((k1, w * c), yhat), (0.0, 0.0), (0.0, 0.0)];
        let d = det3(a);
        let magnitude = |x: C| x.0.hypot(x.1);
        let mut want = [0.0; 3];
        for (i, wi) in want.iter_mut().enumerate() {
            let mut ai = a;
            for r in 0..3 {
                ai[r][i] = f[r];
            }
            *wi = magnitude(det3(ai)) / magnitude(d);
        }
        let got = got.as_ref().unwrap();
        for (g, wv) in got.iter().zip([want[2], want[0]]) {
            assert!(((g - wv) / wv).abs() < 1e-11, "{case:?}: {g} vs {wv}");
        }
    }
    for (case, b) in cases.iter().zip(&batched) {
        let single = ev.evaluate(case).unwrap();
        let b = b.as_ref().unwrap();
        assert!(
            single
                .iter()
                .zip(b)
                .all(|(s, b)| s.to_bits() == b.to_bits())
        );
    }
}

/// A resonance without damping is reported per case, not as an infinite amplitude.
#[test]
fn undamped_resonance_is_an_error_for_that_case() {
    let model = model("examples/sdof.yaml");
    let eqs = sulky_mech::derive(&model).unwrap();
    let (m, w) = (eqs.parameter("m").unwrap(), eqs.parameter("w").unwrap());
    let mut ev = evaluator_for(&model, &["k", "c"], &["amplitude(x)"]);
    let resonant = [m * w * w, 0.0];
    let fine = [2.0 * m * w * w, 0.0];
    let r = ev.evaluate_many(&[&resonant, &fine]);
    assert!(
        r[0].as_ref().unwrap_err().to_string().contains("singular"),
        "{r:?}"
    );
    assert!(r[1].is_ok());

    // In a run of 100 cases (two batches), only the resonant one fails, and the others of its
    // batch get the values they have in a batch without a failure.
    let cases: Vec<[f64; 2]> = (0..100)
        .map(|i| {
            if i == 70 {
                resonant
            } else {
                [m * w * w * (0.5 + 0.01 * i as f64), 0.1 * (i % 7) as f64]
            }
        })
        .collect();
    let refs: Vec<&[f64]> = cases.iter().map(|c| &c[..]).collect();
    let batched = ev.evaluate_many(&refs);
    for (i, (case, got)) in cases.iter().zip(&batched).enumerate() {
        if i == 70 {
            assert!(
                got.as_ref().unwrap_err().to_string().contains("singular"),
                "{got:?}"
            );
            continue;
        }
        let alone = ev.evaluate(case).unwrap();
        assert_eq!(got.as_ref().unwrap(), &alone, "case {i}");
    }
}

/// peak(abs(x)), peak(x) and rms(x) over an output grid after a settling time, through the
/// written-out exact discretisation, against the closed-form response of the base-excited
/// SDOF (steady state plus the free vibration fixed by the initial state). The mass changes
/// between some cases and not others, so that the factors of M kept from one case to the next
/// are checked in both.
#[test]
fn time_domain_metrics_are_the_closed_form_response() {
    let model = model("examples/sdof.yaml");
    let eqs = sulky_mech::derive(&model).unwrap();
    let p = |n: &str| eqs.parameter(n).unwrap();
    let (m0, big_x, w) = (p("m"), p("X"), p("w"));
    let (x0, v0) = (eqs.initial[0].0, eqs.initial[0].1);
    let (t_end, h, settle) = (3.0, 1e-3, 0.5);
    let s = Settings {
        method: Method::Auto,
        t_end,
        output_step: Some(h),
        ..Settings::default()
    };
    let mut eqs_mut = sulky_mech::derive(&model).unwrap();
    let metrics: Vec<Metric> = ["peak(abs(x))", "peak(x)", "rms(x)", "2*peak(x) + k"]
        .iter()
        .map(|m| Metric::parse(m).unwrap())
        .collect();
    let names = vec!["k".to_string(), "zeta".to_string(), "m".to_string()];
    let mut ev = Evaluator::new(&model, &mut eqs_mut, &names, &metrics, s, settle).unwrap();
    assert!(
        ev.path_description().contains("written out"),
        "{}",
        ev.path_description()
    );
    let cases: Vec<Vec<f64>> = [
        (2e4, 0.02, m0),
        (6e4, 0.3, m0),
        (3e3, 0.9, 3.0 * m0),
        (1e5, 0.05, 3.0 * m0),
        (1e5, 0.05, m0),
    ]
    .iter()
    .map(|&(k, z, m)| vec![k, z, m])
    .collect();
    let refs: Vec<&[f64]> = cases.iter().map(Vec::as_slice).collect();
    for (case, got) in cases.iter().zip(ev.evaluate_many(&refs)) {
        let (k, zeta, m) = (case[0], case[1], case[2]);
        let c = 2.0 * zeta * (k * m).sqrt();
        let wn = (k / m).sqrt();
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        // x_p = Re[H Ŷ e^{iωt}], H = (k + icω)/(k − mω² + icω), Ŷ = −iX.
        let (hr, hi) = {
            let (nr, ni) = (k, c * w);
            let (dr, di) = (k - m * w * w, c * w);
            let d = dr * dr + di * di;
            ((nr * dr + ni * di) / d, (ni * dr - nr * di) / d)
        };
        let (ar, ai) = (hi * big_x, -hr * big_x);
        let xp = |t: f64| ar * (w * t).cos() - ai * (w * t).sin();
        let vp = |t: f64| -w * ar * (w * t).sin() - w * ai * (w * t).cos();
        let a = x0 - xp(0.0);
        let b = (v0 - vp(0.0) + zeta * wn * a) / wd;
        let x = |t: f64| xp(t) + (-zeta * wn * t).exp() * (a * (wd * t).cos() + b * (wd * t).sin());
        let steps = (t_end / h).round() as usize;
        let times: Vec<f64> = (0..=steps)
            .map(|k| if k == steps { t_end } else { k as f64 * h })
            .filter(|&t| t >= settle)
            .collect();
        let peak_abs = times
            .iter()
            .map(|&t| x(t).abs())
            .fold(f64::NEG_INFINITY, f64::max);
        let peak = times
            .iter()
            .map(|&t| x(t))
            .fold(f64::NEG_INFINITY, f64::max);
        let rms = (times.iter().map(|&t| x(t).powi(2)).sum::<f64>() / times.len() as f64).sqrt();
        let got = got.unwrap();
        for (g, want) in got.iter().zip([peak_abs, peak, rms, 2.0 * peak + k]) {
            assert!(
                ((g - want) / want).abs() < 1e-10,
                "k {k}, ζ {zeta}: {g} vs {want}"
            );
        }
    }
}
