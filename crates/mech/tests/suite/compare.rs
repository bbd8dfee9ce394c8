//! `compare` on models whose equivalence is known by hand.

use std::path::Path;

use sulky_mech::{CompareError, Equations, compare, derive};

fn file(name: &str) -> Equations {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../models")
        .join(name);
    let model = sulky_model::load_file(&path, &[]).unwrap_or_else(|e| panic!("{e}"));
    derive(&model).unwrap()
}

fn text(src: &str) -> Equations {
    let model = sulky_model::load_str(src, "inline.yaml", &[]).unwrap_or_else(|e| panic!("{e}"));
    derive(&model).unwrap()
}

const OSCILLATOR: &str = "sulky: 1\nunits: none\nparameters: {m: 2, k: 8, c: 0.5}\ncoordinates: {x: {}}\ninputs: {F: sin(3*t)}\n";

#[test]
fn rearranged_and_scaled_equations_are_equivalent() {
    // The same damped oscillator as components, as a scaled hand-written equation and as
    // matrices: one motion, three residuals.
    let mut components = text(&format!(
        "{OSCILLATOR}components:\n  - {{type: mass, coordinate: x, value: m}}\n  - {{type: spring, between: [x, 0], stiffness: k}}\n  - {{type: damper, between: [x, 0], coefficient: c}}\n  - {{type: force, at: x, value: F}}\n"
    ));
    let mut scaled = text(&format!(
        "{OSCILLATOR}equations:\n  x: x'' = (F - c*x' - k*x)/m\n"
    ));
    let mut matrices = text(&format!(
        "{OSCILLATOR}matrices: {{M: [[m]], C: [[c]], K: [[k]], F: [F]}}\n"
    ));
    let r = compare(&mut components, &mut scaled).unwrap();
    assert!(r.equivalent, "{r:?}");
    assert!(r.max_difference < 1e-14);
    assert!(compare(&mut components, &mut matrices).unwrap().equivalent);
}

#[test]
fn thesis_disk_equations_differ_in_the_body_equation() {
    // Eq. 16 couples the body x2 to the spring and the force; the sketch's energies do not.
    let mut newton = file("thesis/disk-newton.yaml");
    let mut lagrange = file("thesis/disk-lagrange.yaml");
    let r = compare(&mut newton, &mut lagrange).unwrap();
    assert!(!r.equivalent);
    assert!(r.differences.iter().all(|d| d.coordinate == "x2"), "{r:?}");
    let theta = r
        .differences
        .iter()
        .find(|d| d.variable.text() == "theta")
        .unwrap();
    assert_eq!(theta.terms, ["-R*k".to_string(), "0".to_string()]);
    // The two body equations match up to a factor but for these terms, so they are named by
    // their coefficients: −R·k = −(14/12)·55 in the Newtonian form, nothing from the energies.
    assert_eq!(theta.measure, sulky_mech::Measure::Coefficient);
    assert!((theta.values[0] + 14.0 / 12.0 * 55.0).abs() < 1e-12);
    assert!(theta.values[1].abs() < 1e-15);
    assert!(r.differences.iter().any(|d| d.variable.text() == "x1"));
}

#[test]
fn printed_left_arm_differs_by_the_sign_of_the_stiffness() {
    let mut derived = file("thesis/left-arm.yaml");
    let mut printed = file("thesis/left-arm-as-printed.yaml");
    let r = compare(&mut derived, &mut printed).unwrap();
    assert!(!r.equivalent);
    let names: Vec<(String, String)> = r
        .differences
        .iter()
        .map(|d| (d.coordinate.clone(), d.variable.text()))
        .collect();
    assert_eq!(
        names,
        [("x1", "x1"), ("x1", "x2"), ("x2", "x1"), ("x2", "x2")]
            .map(|(a, b)| (a.to_string(), b.to_string()))
    );
    for d in &r.differences {
        assert!(
            (d.values[0] + d.values[1]).abs() < 1e-9,
            "opposite signs: {d:?}"
        );
    }
}

#[test]
fn different_coordinates_cannot_be_compared() {
    let mut a = file("thesis/left-arm.yaml");
    let mut b = file("thesis/disk-newton.yaml");
    assert!(matches!(
        compare(&mut a, &mut b),
        Err(CompareError::Coordinates { .. })
    ));
}

#[test]
fn printed_eight_dof_differs_in_every_term_the_thesis_got_wrong() {
    // The derived model has massless attachment points (singular M), so the equations are
    // compared row by row: the −k1 diagonal, the doubled masses and the gravity sign all show.
    let mut derived = file("thesis/eight-dof-wheels.yaml");
    let mut printed = file("thesis/eight-dof-as-printed.yaml");
    let r = compare(&mut derived, &mut printed).unwrap();
    assert!(r.row_by_row && !r.equivalent);
    let has = |c: &str, v: &str, a: &str, b: &str| {
        r.differences.iter().any(|d| {
            d.coordinate == c && d.variable.text() == v && d.terms[0] == a && d.terms[1] == b
        })
    };
    assert!(has("x1", "x1", "k1", "-k1"), "{:#?}", r.differences);
    assert!(has("y1", "y1''", "m1", "m1 + m2"));
    assert!(has("y1", "1", "g*m1*cos(alpha)", "-g*m1*cos(alpha)"));
    assert!(has("y3", "y3''", "0", "m3"));
    // The damping and the horse attachment's stiffness agree.
    assert!(
        !r.differences
            .iter()
            .any(|d| d.variable.text().ends_with('\'') && !d.variable.text().ends_with("''"))
    );
    // A model compared with itself is equivalent row by row too.
    let mut again = file("thesis/eight-dof-wheels.yaml");
    let mut same = file("thesis/eight-dof-wheels.yaml");
    let r = compare(&mut again, &mut same).unwrap();
    assert!(r.row_by_row && r.equivalent);
}

const TWO_MASSES: &str = "sulky: 1\nunits: none\nparameters: {m1: 1, m2: 2, k1: 100, k2: 50, g: 9.81}\ncoordinates: {x1: {initial: 0}, x2: {initial: 0}}\ninputs: {u: 0.1*sin(3*t)}\n";

fn two_masses_lagrange() -> Equations {
    text(&format!(
        "{TWO_MASSES}lagrangian:\n  kinetic: 1/2*m1*x1'^2 + 1/2*m2*x2'^2\n  potential: 1/2*k1*(x1 - u)^2 + 1/2*k2*(x2 - x1)^2 + m1*g*x1 + m2*g*x2\n"
    ))
}

#[test]
fn a_flipped_gravity_is_named_as_the_constant_term_with_both_coefficients() {
    let mut a = two_masses_lagrange();
    let mut b = text(&format!(
        "{TWO_MASSES}equations:\n  x1: m1*x1'' = -k1*(x1 - u) + k2*(x2 - x1) - m1*g\n  x2: m2*x2'' = -k2*(x2 - x1) + m2*g\n"
    ));
    let r = compare(&mut a, &mut b).unwrap();
    assert!(!r.equivalent);
    assert_eq!(r.differences.len(), 1, "{r:?}");
    let d = &r.differences[0];
    assert_eq!(
        (d.coordinate.as_str(), d.variable.name.as_str()),
        ("x2", "1")
    );
    // m2·g = 19.62 in A's residual; B's residual has −m2·g.
    assert!((d.values[0] - 19.62).abs() < 1e-12 && (d.values[1] + 19.62).abs() < 1e-12);
    assert_eq!(d.terms, ["g*m2".to_string(), "-g*m2".to_string()]);
}

#[test]
fn a_wrong_mass_is_named_and_identical_terms_are_not_listed() {
    let mut a = two_masses_lagrange();
    let mut b = text(&format!(
        "{TWO_MASSES}equations:\n  x1: m1*x1'' = -k1*(x1 - u) + k2*(x2 - x1) - m1*g\n  x2: m1*x2'' = -k2*(x2 - x1) - m2*g\n"
    ));
    let r = compare(&mut a, &mut b).unwrap();
    assert_eq!(r.differences.len(), 1, "{r:?}");
    let d = &r.differences[0];
    assert_eq!((d.variable.name.as_str(), d.variable.order), ("x2", 2));
    assert_eq!(d.terms, ["m2".to_string(), "m1".to_string()]);
    assert!((d.values[0] - 2.0).abs() < 1e-12 && (d.values[1] - 1.0).abs() < 1e-12);
}

#[test]
fn equations_that_combine_rows_are_equivalent_also_with_a_massless_coordinate() {
    // B's first equation is the sum of both: the same motion.
    let mut a = two_masses_lagrange();
    let mut b = text(&format!(
        "{TWO_MASSES}equations:\n  x1: m1*x1'' + m2*x2'' = -k1*(x1 - u) - m1*g - m2*g\n  x2: m2*x2'' = -k2*(x2 - x1) - m2*g\n"
    ));
    assert!(compare(&mut a, &mut b).unwrap().equivalent);
    // A massless node y between a spring k and a damper c to a mass x: M is singular, and B
    // adds the node's equation to the mass's. Row by row they differ; combined they agree.
    let head = "sulky: 1\nunits: none\nparameters: {m: 1, k: 10, c: 2, k0: 5}\ncoordinates: {x: {initial: 0.1}, y: {initial: 0}}\nequations:\n";
    let mut a = text(&format!(
        "{head}  x: m*x'' + k0*x + k*(x - y) = 0\n  y: c*y' - k*(x - y) = 0\n"
    ));
    let mut b = text(&format!(
        "{head}  x: m*x'' + k0*x + c*y' = 0\n  y: c*y' - k*(x - y) = 0\n"
    ));
    let r = compare(&mut a, &mut b).unwrap();
    assert!(r.row_by_row && r.rows_combined && r.equivalent, "{r:?}");
    // A wrong sign is still a difference, with or without combining.
    let mut wrong = text(&format!(
        "{head}  x: m*x'' + k0*x - c*y' = 0\n  y: c*y' - k*(x - y) = 0\n"
    ));
    let r = compare(&mut a, &mut wrong).unwrap();
    assert!(!r.equivalent && !r.differences.is_empty(), "{r:?}");
}
