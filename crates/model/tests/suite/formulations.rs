//! A valid model of each formulation loads with the expected contents.
use crate::common;

use approx::assert_relative_eq;
use common::{BASE, ok, ok_with};
use sulky_model::{ComponentKind, UnitSystem};
use sulky_units::Dim;

const DISK: &str = "\
sulky: 1
name: smart-sulky-disk
units: si
parameters:
  I: 2.966 [lb*ft^2]
  m: 52.5 [lb]
  R: 14 [in]
  k: 55 [lbf/ft]
  c: 0 [lbf*s/ft]
  X: 0.409 [ft]
  w: 23.72 [rad/s]
coordinates:
  theta: {unit: rad, initial: 0, rate: 0}
  x2:    {unit: ft, initial: 0.5}
inputs:
  x1: -X*sin(w*t)
  F: 0 [lbf]
";

#[test]
fn equations_of_the_thesis_disk_load() {
    let yaml = format!(
        "{DISK}equations:
  theta: I*theta'' = -c*(R*theta' - x1')*R - k*(R*theta - x1)*R + R*F
  x2: m*x2'' = c*(R*theta' - x1') + k*(R*theta - x1) + F
simulate:
  t-end: 10
"
    );
    let m = ok(&yaml);
    assert_eq!(m.simulate.as_ref().and_then(|s| s.t_end), Some(10.0));
    assert_eq!(m.name, "smart-sulky-disk");
    assert_eq!(m.description, "");
    assert_eq!(m.units, UnitSystem::Si);
    assert_relative_eq!(
        m.parameter("m").unwrap().value,
        23.81359943,
        max_relative = 1e-9
    );
    assert_relative_eq!(
        m.parameter("R").unwrap().value,
        0.3556,
        max_relative = 1e-12
    );
    assert_eq!(m.parameter("k").unwrap().dim, Dim::STIFFNESS);
    assert_eq!(m.coordinates[0].dim, Dim::ANGLE);
    // A plain initial value is in the coordinate's unit.
    assert_relative_eq!(m.coordinates[1].initial, 0.5 * 0.3048, max_relative = 1e-12);
    assert_eq!(m.inputs[0].dim, Dim::LENGTH);
    assert_eq!(m.equations.len(), 2);
    assert_eq!(m.equations[1].coordinate, "x2");
    assert_eq!(m.equations[0].lhs.text.trim(), "I*theta''");
    // The offset points into the file.
    let rhs = &m.equations[1].rhs;
    assert_eq!(&yaml[rhs.offset..rhs.offset + rhs.text.len()], rhs.text);
    assert!(m.components.is_empty() && m.matrices.is_none() && m.lagrangian.is_none());
}

#[test]
fn lagrangian_and_components_add() {
    let yaml = format!(
        "{DISK}components:
  - {{type: inertia, name: disk, coordinate: theta, value: I}}
  - {{type: mass, name: body, coordinate: x2, value: m}}
  - {{type: spring, name: arm, between: [R*theta, x1], stiffness: k}}
  - {{type: damper, name: shock, between: [R*theta, x1], coefficient: c}}
  - {{type: force, name: push, at: x2, value: F}}
  - {{type: gravity, name: track, g: \"1 [g0]\", masses: [body], direction: cos(0.1)}}
  - type: wheel
    coordinate: x2
    radius: 0.3 [m]
    inertia: 0.5 [kg*m^2]
lagrangian:
  kinetic: 1/2*I*theta'^2
  potential: 1/2*k*(R*theta - x1)^2
  dissipation: 1/2*c*(R*theta' - x1')^2
  forces: {{theta: R*F, x2: F}}
"
    );
    let m = ok(&yaml);
    assert_eq!(m.components.len(), 7);
    let names: Vec<&str> = m.components.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        ["disk", "body", "arm", "shock", "push", "track", "wheel[6]"]
    );
    let ComponentKind::Gravity { masses, .. } = &m.components[5].kind else {
        panic!()
    };
    assert_eq!(masses, &["body"]);
    let ComponentKind::Inertia { coordinate, .. } = &m.components[0].kind else {
        panic!()
    };
    assert_eq!(coordinate, "theta");
    let l = m.lagrangian.as_ref().unwrap();
    assert!(l.kinetic.is_some() && l.potential.is_some() && l.dissipation.is_some());
    assert_eq!(l.forces.len(), 2);
    assert_eq!(m.components[2].path, "components[2]");
    // Every expression's offset points at its text in the file.
    let mut all: Vec<&sulky_model::Expression> = Vec::new();
    for c in &m.components {
        match &c.kind {
            ComponentKind::Mass { at, value } => all.extend([at, value]),
            ComponentKind::Inertia { value, .. } => all.push(value),
            ComponentKind::Spring {
                between, stiffness, ..
            } => {
                all.extend(between.iter());
                all.extend(stiffness.iter());
            }
            ComponentKind::Damper {
                between,
                coefficient,
            } => {
                all.extend(between.iter());
                all.push(coefficient);
            }
            ComponentKind::Wheel {
                radius, inertia, ..
            } => all.extend([radius, inertia]),
            ComponentKind::Force { at, value } => all.extend([at, value]),
            ComponentKind::Gravity { g, direction, .. } => all.extend([g, direction]),
            other => panic!("the model has no bodies or points in the plane: {other:?}"),
        }
    }
    all.extend(l.forces.iter().map(|(_, e)| e));
    all.extend(m.parameters.iter().map(|p| &p.expr));
    all.extend(m.inputs.iter().filter_map(|i| i.expression()));
    assert!(all.len() > 20);
    for e in all {
        assert_eq!(
            &yaml[e.offset..e.offset + e.text.len()],
            e.text,
            "{}",
            e.path
        );
    }
}

#[test]
fn matrices_load_with_zeros_for_absent_ones() {
    let yaml = format!(
        "{BASE}  y: {{unit: m}}\nmatrices:\n  M: [[m, 0], [0, m]]\n  K: [[2*k, -k], [-k, k]]\n  F: [0, \"1 [N]\"]\n"
    );
    let m = ok(&yaml);
    let mat = m.matrices.unwrap();
    assert_eq!(mat.m.len(), 2);
    assert_eq!(mat.k[0][1].text.trim(), "-k");
    assert_eq!(mat.c[1][1].text, "0");
    assert_eq!(mat.f[1].text, "1 [N]");
}

#[test]
fn units_none_takes_numbers_as_given() {
    let yaml = "sulky: 1\nunits: none\nparameters:\n  m: 52.5\n  k: 55\ncoordinates:\n  x: {initial: 2}\ncomponents:\n  - {type: mass, coordinate: x, value: m}\n  - {type: spring, between: [x, 0], stiffness: k}\n";
    let m = ok(yaml);
    assert_eq!(m.units, UnitSystem::None);
    assert_relative_eq!(m.parameter("m").unwrap().value, 52.5);
    assert_relative_eq!(m.coordinates[0].initial, 2.0);
    assert_eq!(m.coordinates[0].dim, Dim::DIMENSIONLESS);
    assert_eq!(m.components[1].name, "spring[1]");
}

#[test]
fn parameters_are_sorted_by_dependency_and_overrides_apply() {
    let yaml = format!("{BASE}  a: {{unit: m}}\nparameters2: 0\n");
    let _ = yaml;
    let yaml = "sulky: 1\nparameters:\n  w: sqrt(k/m)\n  k: 100 [N/m]\n  m: 4 [kg]\ncoordinates:\n  x: {}\ncomponents:\n  - {type: mass, coordinate: x, value: m}\n";
    let m = ok(yaml);
    let order: Vec<&str> = m.parameters.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(order, ["k", "m", "w"]);
    assert_relative_eq!(m.parameter("w").unwrap().value, 5.0);
    assert_eq!(m.parameter("w").unwrap().dim, Dim::FREQUENCY);
    let m = ok_with(yaml, &[("k", "400 [N/m]")]);
    assert_relative_eq!(m.parameter("w").unwrap().value, 10.0);
    assert_eq!(m.parameter("k").unwrap().expr.text, "400 [N/m]");
}

#[test]
fn family_with_for_chain_of_a_thousand() {
    let yaml = "sulky: 1\nparameters:\n  n: 1000\n  m: 1 [kg]\n  k: 10 [N/m]\ncoordinates:\n  x: {count: n, initial: \"0.1 [m]\"}\ncomponents:\n  - {type: mass, name: bead, for: i in 1..n, at: \"x[i]\", value: m}\n  - type: spring\n    name: link\n    for: i in 1..n-1\n    between:\n      - x[i]\n      - x[i+1]\n    stiffness: k*i\n";
    let m = ok(yaml);
    assert_eq!(m.coordinates.len(), 1000);
    assert_eq!(m.coordinates[999].name, "x[1000]");
    assert_relative_eq!(m.coordinates[5].initial, 0.1);
    assert_eq!(m.components.len(), 1999);
    let c = &m.components[1000 + 41];
    assert_eq!(c.name, "link[42]");
    let ComponentKind::Spring {
        between, stiffness, ..
    } = &c.kind
    else {
        panic!()
    };
    // The loop variable is a number in each member's tree; the text is kept as written.
    let index = |e: &sulky_model::Expression| match &e.ast.kind {
        sulky_expr::AstKind::Ident { index: Some(i), .. } => {
            i.eval(&|_| None, &sulky_expr::NoUnits).unwrap()
        }
        _ => panic!(),
    };
    assert_relative_eq!(index(&between[0]), 42.0);
    assert_relative_eq!(index(&between[1]), 43.0);
    assert_eq!(between[1].text, "x[i+1]");
    let k = stiffness
        .as_ref()
        .unwrap()
        .ast
        .eval(&|_| Some(10.0), &sulky_expr::NoUnits)
        .unwrap();
    assert_relative_eq!(k, 420.0);
}

#[test]
fn block_scalars_and_primes() {
    let yaml =
        format!("{BASE}lagrangian:\n  kinetic: |\n    1/2*m*x'^2\n  potential: \"1/2*k*x^2\"\n");
    let m = ok(&yaml);
    let l = m.lagrangian.unwrap();
    let t = l.kinetic.unwrap();
    assert_eq!(&yaml[t.offset..t.offset + t.text.len()], t.text);
    let v = l.potential.unwrap();
    assert_eq!(&yaml[v.offset..v.offset + v.text.len()], "1/2*k*x^2");
}

#[test]
fn aliases_read_the_anchored_text() {
    let yaml = "sulky: 1\nparameters:\n  m: &mass 2 [kg]\n  m2: *mass\ncoordinates:\n  x: {}\ncomponents:\n  - {type: mass, coordinate: x, value: m2}\n";
    let m = ok(yaml);
    let p = m.parameter("m2").unwrap();
    assert_relative_eq!(p.value, 2.0);
    assert_eq!(
        &yaml[p.expr.offset..p.expr.offset + p.expr.text.len()],
        "2 [kg]"
    );
}

#[test]
fn name_defaults_to_the_file_stem_and_description_is_decoded() {
    let yaml = format!(
        "{BASE}description: >\n  Two lines\n  folded.\n{}",
        "components:\n  - {type: mass, coordinate: x, value: m}\n"
    );
    let m = sulky_model::load_str(&yaml, "models/my-model.yaml", &[]).unwrap();
    assert_eq!(m.name, "my-model");
    assert_eq!(m.description, "Two lines folded.");
}
