//! Every model in `models/` gets a modal analysis without error; rigid-body modes, Jordan
//! blocks and bad input are reported as such.

use std::path::{Path, PathBuf};

use sulky_modal::{
    Class, ModalError, Report, Settings, System, Verdict, analyse, diagnose, undamped_modes,
};

fn yaml_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let p = entry.path();
        if p.is_dir() {
            yaml_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "yaml") {
            out.push(p);
        }
    }
}

fn from_text(src: &str) -> System {
    System::from_model(&model_of(src), &[]).unwrap()
}

fn model_of(src: &str) -> sulky_model::Model {
    sulky_model::load_str(src, "test.yaml", &[]).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn every_model_has_a_modal_analysis_and_a_report() {
    let mut files = Vec::new();
    yaml_files(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models"),
        &mut files,
    );
    files.sort();
    assert!(files.len() >= 15);
    for file in files {
        if file.ends_with("chain-10000.yaml") {
            continue; // the sparse path, in tests/chains.rs
        }
        let model = sulky_model::load_file(&file, &[]).unwrap();
        let s =
            System::from_model(&model, &[]).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let report = Report::new(&s, &Settings::default())
            .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let a = &report.analysis;
        assert_eq!(a.eigenvalues.len(), 2 * s.len(), "{}", file.display());
        for m in &a.modes {
            assert!(m.shape.iter().all(|z| z.re.is_finite() && z.im.is_finite()));
            if let Some(l) = m.eigenvalue {
                assert!(l.re.is_finite() && l.im.is_finite(), "{}", file.display());
            }
        }
        let text = report.to_text(None);
        assert!(text.contains("stability: "), "{text}");
        assert!(
            !text.contains("NaN") && !text.contains("inf "),
            "{}: {text}",
            file.display()
        );
        let md = report.to_markdown(None);
        assert!(md.contains("| # | class |"));
        let json = report.to_json(None);
        assert_eq!(json["stable"].as_bool(), Some(a.stable()));
        // Written straight to text: the same bytes as the value's (whose keys are sorted).
        let mut written = Vec::new();
        report.write_json(None, &mut written).unwrap();
        assert_eq!(
            String::from_utf8(written).unwrap(),
            json.to_string(),
            "{}",
            file.display()
        );
        assert!(
            json["eigenvalues"]
                .as_array()
                .is_some_and(|e| !e.is_empty())
        );
    }
}

const FREE_PAIR: &str = "sulky: 1\nunits: none\nparameters: {m: 2, k: 50}\ncoordinates: {a: {}, b: {}}\ninputs: {F: 1}\ncomponents:\n  - {type: mass, name: ma, coordinate: a, value: m}\n  - {type: mass, name: mb, coordinate: b, value: m}\n  - {type: spring, name: link, between: [a, b], stiffness: k}\n  - {type: force, name: push, at: a, value: F}\n";

#[test]
fn a_free_free_pair_reports_its_rigid_body_mode_with_a_jordan_block_and_its_push() {
    let s = from_text(FREE_PAIR);
    let a = analyse(&s, &Settings::default()).unwrap();
    assert_eq!(a.verdict(), Verdict::RigidBody);
    let rigid: Vec<_> = a.of_class(Class::RigidBody).collect();
    assert_eq!(rigid.len(), 1);
    let r = rigid[0];
    assert!(r.jordan, "no damping: the zero eigenvalue is defective");
    assert_eq!(r.multiplicity, 2);
    assert_eq!(r.forced_by, vec!["F".to_string()]);
    assert!((r.shape[0].re - 1.0).abs() < 1e-12 && (r.shape[1].re - 1.0).abs() < 1e-12);
    // The other mode: the two masses against each other at ω² = 2k/m.
    let w = a
        .of_class(Class::Undamped)
        .next()
        .unwrap()
        .natural_frequency
        .unwrap();
    assert!((w - (2.0f64 * 50.0 / 2.0).sqrt()).abs() < 1e-12);
    let d = diagnose(&s, &a);
    let m = &d
        .iter()
        .find(|x| x.message.contains("move together freely"))
        .unwrap()
        .message;
    assert!(
        m.contains("Jordan block") && m.contains("`F` pushes along it") && m.contains("t²"),
        "{m}"
    );
}

#[test]
fn a_free_mass_on_a_damper_has_a_simple_zero_that_creeps() {
    let src = "sulky: 1\nunits: none\nparameters: {m: 2, c: 4}\ncoordinates: {x: {}}\ncomponents:\n  - {type: mass, name: body, coordinate: x, value: m}\n  - {type: damper, name: drag, between: [x, 0], coefficient: c}\n";
    let s = from_text(src);
    let a = analyse(&s, &Settings::default()).unwrap();
    let rigid: Vec<_> = a.of_class(Class::RigidBody).collect();
    assert_eq!(rigid.len(), 1);
    assert!(!rigid[0].jordan);
    assert_eq!(rigid[0].multiplicity, 1);
    // The other eigenvalue is −c/m.
    let other = a
        .of_class(Class::Stable)
        .next()
        .unwrap()
        .eigenvalue
        .unwrap();
    assert!((other.re + 2.0).abs() < 1e-12 && other.im.abs() < 1e-12);
}

#[test]
fn a_negative_spring_is_blamed_by_name() {
    let src = "sulky: 1\nunits: none\nparameters: {m: 2, k: 50, kn: -80}\ncoordinates: {a: {}, b: {}}\ncomponents:\n  - {type: mass, name: ma, coordinate: a, value: m}\n  - {type: mass, name: mb, coordinate: b, value: m}\n  - {type: spring, name: ground, between: [a, 0], stiffness: k}\n  - {type: spring, name: bad, between: [a, b], stiffness: kn}\n  - {type: spring, name: tail, between: [b, 0], stiffness: k}\n";
    let model = model_of(src);
    let s = System::from_model(&model, &[]).unwrap();
    assert!(s.components.is_empty(), "the shares are computed on demand");
    let report = Report::of_model(&model, &s, &Settings::default()).unwrap();
    assert_eq!(report.analysis.verdict(), Verdict::Unstable);
    let e = report
        .diagnosis
        .iter()
        .find(|x| x.message.contains("is unstable"))
        .unwrap();
    assert_eq!(e.components, vec!["bad".to_string()]);
    // The same shares attached beforehand give the same finding.
    let with = s.clone().with_components(&model).unwrap();
    let shares: Vec<&str> = with.components.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(shares, ["ma", "mb", "ground", "bad", "tail"]);
    let again = diagnose(&with, &report.analysis);
    assert_eq!(again[0].message, report.diagnosis[0].message);
    let mut written = Vec::new();
    report.write_json(None, &mut written).unwrap();
    assert_eq!(written, report.to_json(None).to_string().into_bytes());
    // Without them, the diagnosis names the link of the matrices.
    let links = diagnose(&s, &report.analysis);
    let l = links
        .iter()
        .find(|x| x.message.contains("is unstable"))
        .unwrap();
    assert!(
        l.components.is_empty() && l.message.contains("between `a` and `b`"),
        "{}",
        l.message
    );
    assert!(
        e.message.contains("spring `bad`") && e.message.contains("make its stiffness positive"),
        "{}",
        e.message
    );
    assert!(
        e.message.contains("the relative motion a − b"),
        "{}",
        e.message
    );
}

#[test]
fn a_negative_damper_makes_a_mode_flutter_and_is_blamed() {
    let src = "sulky: 1\nunits: none\nparameters: {m: 1, k: 100, c: -0.5}\ncoordinates: {x: {}}\ncomponents:\n  - {type: mass, name: body, coordinate: x, value: m}\n  - {type: spring, name: spring, between: [x, 0], stiffness: k}\n  - {type: damper, name: pump, between: [x, 0], coefficient: c}\n";
    let model = model_of(src);
    let s = System::from_model(&model, &[])
        .unwrap()
        .with_components(&model)
        .unwrap();
    let a = analyse(&s, &Settings::default()).unwrap();
    let u: Vec<_> = a.of_class(Class::Unstable).collect();
    assert_eq!(u.len(), 1);
    // λ = c/(2m) ± i√(k/m − c²/4m²): growth 0.25 s⁻¹, ζ = c/(2√(km)) = −0.025.
    assert!((u[0].growth_rate.unwrap() - 0.25).abs() < 1e-12);
    assert!((u[0].damping_ratio.unwrap() + 0.025).abs() < 1e-12);
    let d = diagnose(&s, &a);
    let e = d
        .iter()
        .find(|x| x.message.contains("is unstable"))
        .unwrap();
    assert_eq!(e.components, vec!["pump".to_string()]);
    assert!(e.message.contains("oscillates at"), "{}", e.message);
}

#[test]
fn a_coordinate_in_no_equation_is_an_error_naming_it() {
    let src = "sulky: 1\nunits: none\nparameters: {m: 1, k: 100}\ncoordinates: {x: {}, ghost: {}}\nequations:\n  x: m*x'' + k*x = 0\n  ghost: 0 = 0\n";
    let s = from_text(src);
    let e = analyse(&s, &Settings::default()).unwrap_err();
    assert!(matches!(e, ModalError::Undetermined(_)));
    let text = e.to_string();
    assert!(text.contains("`ghost`") && text.contains("help:"), "{text}");
}

#[test]
fn a_parameter_that_makes_an_entry_infinite_is_an_error_not_a_nan() {
    let src = "sulky: 1\nunits: none\nparameters: {m: 1, k: 100, d: 0}\ncoordinates: {x: {}}\nequations:\n  x: m*x'' + k/d*x = 0\n";
    let model = sulky_model::load_str(src, "test.yaml", &[]).unwrap();
    match System::from_model(&model, &[]) {
        Err(ModalError::NotFinite { row, .. }) => assert_eq!(row, "x"),
        Err(other) => {
            let text = other.to_string();
            assert!(text.contains("K[x][x]") && text.contains("help:"), "{text}");
        }
        Ok(_) => panic!("a division by zero was accepted"),
    }
}

#[test]
fn the_undamped_problem_refuses_a_singular_mass_matrix_and_names_the_coordinates() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/thesis/eight-dof-wheels.yaml");
    let model = sulky_model::load_file(&path, &[]).unwrap();
    let s = System::from_model(&model, &[]).unwrap();
    let e = undamped_modes(&s).unwrap_err().to_string();
    assert!(
        e.contains("`y3` and `y4`") && e.contains("sulky modes"),
        "{e}"
    );
}

#[test]
fn a_nonlinear_model_is_analysed_about_its_operating_point_and_says_so() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/examples/pendulum.yaml");
    let model = sulky_model::load_file(&path, &[]).unwrap();
    let down = System::from_model(&model, &[("theta".into(), 0.0)]).unwrap();
    let a = analyse(&down, &Settings::default()).unwrap();
    assert_eq!(a.verdict(), Verdict::MarginallyStable);
    let up = System::from_model(&model, &[("theta".into(), std::f64::consts::PI)]).unwrap();
    let report = Report::new(&up, &Settings::default()).unwrap();
    assert_eq!(report.analysis.verdict(), Verdict::Unstable);
    let text = report.to_text(None);
    assert!(text.contains("linearised about theta = 3.142"), "{text}");
    assert!(text.contains("The model is nonlinear"), "{text}");
    // Upside down, the pendulum's growth rate is its hanging frequency.
    let w = a.modes[0].natural_frequency.unwrap();
    let g = report
        .analysis
        .of_class(Class::Unstable)
        .next()
        .unwrap()
        .growth_rate
        .unwrap();
    assert!((g - w).abs() < 1e-9 * w, "{g} vs {w}");
}

#[test]
fn settings_out_of_range_are_rejected() {
    let s = from_text(FREE_PAIR);
    for bad in [
        Settings {
            rank_tolerance: 0.0,
            ..Settings::default()
        },
        Settings {
            real_tolerance: f64::NAN,
            ..Settings::default()
        },
        Settings {
            count: 0,
            ..Settings::default()
        },
    ] {
        assert!(matches!(analyse(&s, &bad), Err(ModalError::Settings(_))));
    }
}

#[test]
fn a_mass_matrix_singular_along_a_combination_is_named() {
    // M = m·[[1, 1], [1, 1]]: the combination a − b has no inertia.
    let src = "sulky: 1\nunits: none\nparameters: {m: 2, k: 50, c: 1}\ncoordinates: {a: {}, b: {}}\nmatrices:\n  M: [[m, m], [m, m]]\n  C: [[c, 0], [0, c]]\n  K: [[k, 0], [0, k]]\n  F: [0, 0]\n";
    let s = from_text(src);
    let a = analyse(&s, &Settings::default()).unwrap();
    assert_eq!(a.eigenvalues.len(), 4);
    assert_eq!(
        a.eigenvalues
            .iter()
            .filter(|e| e.class == Class::Infinite)
            .count(),
        1
    );
    let d = diagnose(&s, &a);
    let note = d
        .iter()
        .find(|x| x.message.starts_with("M is singular along"))
        .unwrap();
    assert!(
        note.message.contains("a = 1, b = -1") || note.message.contains("b = 1, a = -1"),
        "{}",
        note.message
    );
}

#[test]
fn an_unstable_oscillation_is_reported_at_the_frequency_it_oscillates_at() {
    // λ = c/(2m) ± i√(k/m − c²/4m²) with c = −4: the motion oscillates at √96/2π = 1.559 Hz,
    // while |λ|/2π = √(k/m)/2π = 1.592 Hz is the natural frequency.
    let src = "sulky: 1\nunits: none\nparameters: {m: 1, k: 100, c: -4}\ncoordinates: {x: {}}\ncomponents:\n  - {type: mass, name: body, coordinate: x, value: m}\n  - {type: spring, name: spring, between: [x, 0], stiffness: k}\n  - {type: damper, name: pump, between: [x, 0], coefficient: c}\n";
    let s = from_text(src);
    let a = analyse(&s, &Settings::default()).unwrap();
    let d = diagnose(&s, &a);
    let e = d.iter().find(|x| x.message.contains("unstable")).unwrap();
    assert!(
        e.message.contains("oscillates at 1.559 Hz") && e.message.contains("is 1.592 Hz"),
        "{}",
        e.message
    );
}

#[test]
fn the_motion_is_named_by_each_coordinate_share_of_the_mode() {
    // x1 on the ground by k, x2 on x1 by k, unit masses: the lower mode has x2 = φ·x1 with
    // φ = (1 + √5)/2, so x1 moves at 1/φ = 0.618 of x2's amplitude. A slightly negative
    // damper on x1 alone destabilises it; the sentence must not call it "the motion of x1".
    let src = "sulky: 1\nunits: none\nparameters: {m: 1, k: 100, c: -0.002}\ncoordinates: {x1: {}, x2: {}}\ncomponents:\n  - {type: mass, coordinate: x1, value: m}\n  - {type: mass, coordinate: x2, value: m}\n  - {type: spring, between: [x1, 0], stiffness: k}\n  - {type: spring, between: [x2, x1], stiffness: k}\n  - {type: damper, name: pump, between: [x1, 0], coefficient: c}\n";
    let s = from_text(src);
    let a = analyse(&s, &Settings::default()).unwrap();
    let d = diagnose(&s, &a);
    let lower = (100.0 * (3.0 - 5f64.sqrt()) / 2.0).sqrt() / std::f64::consts::TAU;
    let e = d
        .iter()
        .find(|x| {
            x.message.contains("unstable")
                && x.message.contains(&format!("oscillates at {lower:.4} Hz"))
        })
        .unwrap_or_else(|| panic!("no finding for the lower mode at {lower} Hz: {d:#?}"));
    assert!(
        e.message
            .contains("the motion of x2 and x1 (x1 at 0.618 of x2's amplitude)"),
        "{}",
        e.message
    );
}

#[test]
fn a_repeated_unstable_eigenvalue_is_one_finding() {
    // Two identical, uncoupled masses on negative springs: λ = +10 twice.
    let src = "sulky: 1\nunits: none\nparameters: {m: 1, k: -100}\ncoordinates: {x: {}, y: {}}\ncomponents:\n  - {type: mass, coordinate: x, value: m}\n  - {type: mass, coordinate: y, value: m}\n  - {type: spring, between: [x, 0], stiffness: k}\n  - {type: spring, between: [y, 0], stiffness: k}\n";
    let s = from_text(src);
    let a = analyse(&s, &Settings::default()).unwrap();
    let d = diagnose(&s, &a);
    let found: Vec<_> = d
        .iter()
        .filter(|x| x.message.contains("unstable"))
        .collect();
    assert_eq!(found.len(), 1, "{found:#?}");
    assert!(
        found[0].message.contains("rate 10 s⁻¹"),
        "{}",
        found[0].message
    );
}
