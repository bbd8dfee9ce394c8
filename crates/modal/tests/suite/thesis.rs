//! The thesis's models: Appendix B's code diverges for the reason sulky names, the corrected
//! eight-DOF models are stable apart from their rigid-body modes, the horse attachment's
//! singular mass matrix is handled, and every eigenvalue agrees with SciPy
//! (`scripts/oracle/modal_reference.py` writes `tests/data/modal_reference.json`).

use std::path::Path;

use sulky_modal::{
    Analysis, Class, Method, Settings, Severity, System, Verdict, analyse, diagnose,
};

fn system(file: &str) -> System {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(file);
    let model = sulky_model::load_file(&path, &[]).unwrap_or_else(|e| panic!("{e}"));
    System::from_model(&model, &[]).unwrap_or_else(|e| panic!("{file}: {e}"))
}

fn modes(file: &str) -> (System, Analysis) {
    let s = system(file);
    let a = analyse(&s, &Settings::default()).unwrap_or_else(|e| panic!("{file}: {e}"));
    (s, a)
}

#[test]
fn thesis_appendix_b_diverges_because_the_shock_spring_has_the_wrong_sign() {
    let (s, a) = modes("models/thesis/appendix-b-as-coded.yaml");
    assert_eq!(a.verdict(), Verdict::Unstable);
    assert!(!a.stable());
    let unstable: Vec<_> = a.of_class(Class::Unstable).collect();
    assert_eq!(unstable.len(), 1);
    let rate = unstable[0].growth_rate.unwrap();
    // The relative coordinate z = x1 − x2 obeys z'' + (α + β) z' − (a + b) z = 0 with
    // a = k/(m1 + I/R²), b = k/m2, α = c/(m1 + I/R²), β = c/m2 (the code's signs): its
    // positive root, worked out by hand here as an independent check beside SciPy's.
    let m1e = 17.25 + 2.966 / (14.0f64 / 12.0).powi(2);
    let (ab, alpha_beta) = (4200.0 / m1e + 4200.0 / 3.0, 1200.0 / m1e + 1200.0 / 3.0);
    let root = (-alpha_beta + (alpha_beta * alpha_beta + 4.0 * ab).sqrt()) / 2.0;
    assert!((rate - root).abs() < 1e-9 * root, "{rate} vs {root}");
    assert!((rate - 3.47).abs() < 0.01);
    // Masses 3 and 4 and the centre of mass of 1 and 2 are free: 3 defective zeros, 6 in all.
    let rigid: Vec<_> = a.of_class(Class::RigidBody).collect();
    assert_eq!(rigid.len(), 3);
    assert!(rigid.iter().all(|m| m.jordan && m.multiplicity == 2));
    assert_eq!(a.eigenvalues.len(), 8);

    let d = diagnose(&s, &a);
    let text: Vec<&str> = d.iter().map(|x| x.message.as_str()).collect();
    let all = text.join("\n");
    let error = d
        .iter()
        .find(|x| x.severity == Severity::Error)
        .expect("an error");
    for phrase in [
        "the relative motion x1 − x2 grows",
        "rate 3.474 s⁻¹",
        "the stiffness between `x1` and `x2` enters with the wrong sign",
        "K[x1][x1] = -216.2",
        "K[x2][x2] = -1400",
        "V = ½k(x2 − x1)² gives +k on the diagonal",
        "Fix: change the sign of the stiffness terms between `x1` and `x2`",
    ] {
        assert!(
            error.message.contains(phrase),
            "missing `{phrase}` in:\n{}",
            error.message
        );
    }
    assert!(error.coordinates.contains(&"x1".to_string()));
    assert!(all.contains("`x3` has no restoring force"), "{all}");
    assert!(all.contains("`x4` has no restoring force"), "{all}");
    assert!(all.contains("The input `F3` pushes along it"), "{all}");
    assert!(all.contains("divided by their masses"), "{all}");
}

#[test]
fn the_corrected_eight_dof_models_are_stable_apart_from_rigid_body_modes() {
    for file in [
        "models/thesis/eight-dof.yaml",
        "models/thesis/eight-dof-wheels.yaml",
    ] {
        let (s, a) = modes(file);
        assert_eq!(a.verdict(), Verdict::RigidBody, "{file}");
        assert!(a.stable());
        assert_eq!(a.of_class(Class::Unstable).count(), 0, "{file}");
        assert_eq!(a.eigenvalues.len(), 16);
        // The horse attachment points y3, y4 are massless: M is singular, the pencil is solved
        // by QZ and they give one infinite eigenvalue each (each is damped, so first order).
        assert_eq!(a.method, Method::Pencil, "{file}");
        let infinite: Vec<_> = a.of_class(Class::Infinite).collect();
        assert_eq!(infinite.len(), 2);
        for (m, at) in infinite.iter().zip([6, 7]) {
            assert_eq!(m.multiplicity, 1);
            assert!(
                (m.shape[at].re - 1.0).abs() < 1e-12,
                "{file}: {:?}",
                m.shape
            );
        }
        // Nothing holds the model in place along x or y: five rigid-body motions, each a
        // Jordan block; gravity pulls the y ones.
        let rigid: Vec<_> = a.of_class(Class::RigidBody).collect();
        assert_eq!(rigid.len(), 5);
        assert!(rigid.iter().all(|m| m.jordan));
        assert_eq!(rigid.iter().filter(|m| m.loaded).count(), 2);
        // The massless ends relax at −k/c = −3.5 1/s.
        let relax = a
            .modes
            .iter()
            .filter(|m| m.eigenvalue.is_some_and(|l| (l.re + 3.5).abs() < 1e-9))
            .count();
        assert_eq!(relax, 2, "{file}");
        let d = diagnose(&s, &a);
        assert!(
            d.iter().all(|x| x.severity != Severity::Error),
            "{file}: {d:?}"
        );
        assert!(
            d.iter()
                .any(|x| x.message.contains("`y3` and `y4` have no mass")),
            "{file}"
        );
    }
}

#[test]
fn the_printed_eight_dof_and_left_arm_models_diverge_like_appendix_b() {
    for file in [
        "models/thesis/eight-dof-as-printed.yaml",
        "models/thesis/left-arm-as-printed.yaml",
    ] {
        let (s, a) = modes(file);
        assert_eq!(a.verdict(), Verdict::Unstable, "{file}");
        let d = diagnose(&s, &a);
        assert!(
            d.iter().any(|x| x
                .message
                .contains("between `x1` and `x2` enters with the wrong sign")),
            "{file}: {d:?}"
        );
    }
}

#[derive(serde::Deserialize)]
struct Reference {
    models: Vec<ReferenceModel>,
}

#[derive(serde::Deserialize)]
struct ReferenceModel {
    model: String,
    file: String,
    eigenvalues: Vec<Complex>,
    zero: usize,
    infinite: usize,
}

#[derive(serde::Deserialize)]
struct Complex {
    re: f64,
    im: f64,
}

#[test]
fn every_eigenvalue_agrees_with_scipy() {
    let text = include_str!("../data/modal_reference.json");
    let reference: Reference = serde_json::from_str(text).unwrap();
    assert!(reference.models.len() >= 4);
    for r in &reference.models {
        let (_, a) = modes(&r.file);
        let count = |c: Class| a.eigenvalues.iter().filter(|e| e.class == c).count();
        assert_eq!(
            count(Class::RigidBody),
            r.zero,
            "{}: zero eigenvalues",
            r.model
        );
        assert_eq!(
            count(Class::Infinite),
            r.infinite,
            "{}: infinite eigenvalues",
            r.model
        );
        let mut ours: Vec<(f64, f64)> = a
            .eigenvalues
            .iter()
            .filter(|e| !matches!(e.class, Class::RigidBody | Class::Infinite))
            .map(|e| e.value.map(|l| (l.re, l.im)).unwrap())
            .collect();
        ours.sort_by(|x, y| x.partial_cmp(y).unwrap());
        assert_eq!(ours.len(), r.eigenvalues.len(), "{}", r.model);
        for (mine, theirs) in ours.iter().zip(&r.eigenvalues) {
            let size = theirs.re.hypot(theirs.im);
            let diff = (mine.0 - theirs.re).hypot(mine.1 - theirs.im);
            // SciPy's values are rounded to 10 significant digits.
            assert!(
                diff <= 1e-9 * size,
                "{}: sulky {mine:?}, SciPy ({}, {})",
                r.model,
                theirs.re,
                theirs.im
            );
        }
    }
}
