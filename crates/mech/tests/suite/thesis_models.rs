//! The Appendix A models of the thesis (tilted left arm, right arm, the eight-DOF sulky with and
//! without wheels, and the last 8×8 matrix equation as printed), checked against M, C, K and
//! forcing derived by hand from their energies.
#![allow(clippy::float_cmp, reason = "tests compare exact matrix entries")]

use std::path::Path;

use sulky_mech::{Assembled, Equations, Formulation, derive};

const M1: f64 = 17.25;
const M2: f64 = 3.0;
const M3: f64 = 25.25;
const M4: f64 = 3.0;
const K: f64 = 4200.0;
const C: f64 = 1200.0;
const G: f64 = 32.174;
const ALPHA: f64 = 0.05;

fn load(name: &str) -> Equations {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../models/thesis")
        .join(name);
    let model = sulky_model::load_file(&path, &[]).unwrap_or_else(|e| panic!("{e}"));
    derive(&model).unwrap_or_else(|d| panic!("{}", model.source.render(&d)))
}

fn forcing(eq: &Equations, a: &Assembled) -> Vec<String> {
    a.forcing.iter().map(|&f| eq.pool.to_text(f)).collect()
}

fn diag(d: &[f64]) -> Vec<Vec<f64>> {
    let n = d.len();
    (0..n)
        .map(|i| (0..n).map(|j| if i == j { d[i] } else { 0.0 }).collect())
        .collect()
}

/// The 8×8 matrix of a spring (or damper) k1 between x1 and x2, k2 between y1 and y3 and k3
/// between y2 and y4 (coordinates x1..x4, y1..y4): ∂²V/∂qi∂qj of
/// V = ½k1(x2 − x1)² + ½k2(y1 − y3)² + ½k3(y4 − y2)².
fn eight_dof_coupling(k1: f64, k2: f64, k3: f64) -> Vec<Vec<f64>> {
    let mut m = vec![vec![0.0; 8]; 8];
    for (i, j, k) in [(0, 1, k1), (4, 6, k2), (5, 7, k3)] {
        m[i][i] += k;
        m[j][j] += k;
        m[i][j] -= k;
        m[j][i] -= k;
    }
    m
}

fn wheel() -> f64 {
    2.966 / (14.0f64 / 12.0).powi(2)
}

fn close(v: f64, want: f64) -> bool {
    (v - want).abs() <= 1e-9 * want.abs().max(1.0)
}

#[test]
fn left_arm_tilted_y_equations_carry_minus_m_g_cos_alpha() {
    // V = m·g·y·cos α gives m·y'' + m·g·cos α = 0: the forcing is −m·g·cos α (the thesis
    // printed +m·g·cos θ on the right-hand side).
    let mut eq = load("left-arm-tilted.yaml");
    assert_eq!(eq.formulation, Formulation::Lagrange);
    let a = eq.assemble();
    assert!(a.linear);
    assert_eq!(
        forcing(&eq, &a),
        ["0", "F", "-g*m1*cos(alpha)", "-g*m2*cos(alpha)"]
    );
    for (i, m) in [(2, M1), (3, M2)] {
        let v = eq.constant(a.forcing[i]).unwrap();
        assert!(close(v, -m * G * ALPHA.cos()), "F[{i}] = {v}");
    }
}

#[test]
fn left_arm_tilted_keeps_the_flat_x_direction_and_uncoupled_y() {
    let mut eq = load("left-arm-tilted.yaml");
    let a = eq.assemble();
    let n = eq.numeric(&a).unwrap();
    assert_eq!(crate::rows(&n.m), diag(&[M1, M2, M1, M2]));
    let x_only = |v: f64| {
        let mut m = vec![vec![0.0; 4]; 4];
        m[0][..2].copy_from_slice(&[v, -v]);
        m[1][..2].copy_from_slice(&[-v, v]);
        m
    };
    assert_eq!(crate::rows(&n.k), x_only(K));
    assert_eq!(crate::rows(&n.c), x_only(C));
}

#[test]
fn right_arm_has_no_stiffness_and_no_damping() {
    // T = ½m3·x3'² + ½m4·x4'², V = 0: m3·x3'' = F3, m4·x4'' = F2.
    let mut eq = load("right-arm.yaml");
    let a = eq.assemble();
    assert!(a.linear);
    assert!(a.k.rows.iter().all(Vec::is_empty), "K must be zero");
    assert!(a.c.rows.iter().all(Vec::is_empty), "C must be zero");
    assert_eq!(eq.dense_text(&a.m), [["m3", "0"], ["0", "m4"]]);
    assert_eq!(forcing(&eq, &a), ["F3", "F2"]);
    assert_eq!(crate::rows(&eq.numeric(&a).unwrap().m), diag(&[M3, M4]));
}

#[test]
fn eight_dof_stiffness_has_plus_k1_on_the_diagonal() {
    let mut eq = load("eight-dof.yaml");
    assert_eq!(
        eq.coordinates,
        ["x1", "x2", "x3", "x4", "y1", "y2", "y3", "y4"]
    );
    let a = eq.assemble();
    assert!(a.linear);
    let n = eq.numeric(&a).unwrap();
    assert_eq!(crate::rows(&n.k), eight_dof_coupling(K, K, K));
    assert_eq!(eq.dense_text(&a.k)[0][0], "k1");
}

#[test]
fn eight_dof_mass_matrix_has_zero_rows_for_y3_and_y4() {
    // The horse attachment points carry no mass (thesis mistake 4): M is singular.
    let mut eq = load("eight-dof.yaml");
    let a = eq.assemble();
    assert!(a.m.rows[6].is_empty() && a.m.rows[7].is_empty());
    let n = eq.numeric(&a).unwrap();
    assert_eq!(crate::rows(&n.m), diag(&[M1, M2, M3, M4, M1, M2, 0.0, 0.0]));
}

#[test]
fn eight_dof_damping_is_the_shock_and_the_horse_attachment() {
    let mut eq = load("eight-dof.yaml");
    let a = eq.assemble();
    let n = eq.numeric(&a).unwrap();
    assert_eq!(crate::rows(&n.c), eight_dof_coupling(C, C, C));
    let row = |i: usize| eq.dense_text(&a.c)[i].clone();
    assert_eq!(row(4), ["0", "0", "0", "0", "c2", "0", "-c2", "0"]);
    assert_eq!(row(7), ["0", "0", "0", "0", "0", "-c3", "0", "c3"]);
}

#[test]
fn eight_dof_forcing_is_the_arm_forces_and_gravity_on_y1_y2() {
    let mut eq = load("eight-dof.yaml");
    let a = eq.assemble();
    assert_eq!(
        forcing(&eq, &a),
        [
            "0",
            "F1",
            "F3",
            "F2",
            "-g*m1*cos(alpha)",
            "-g*m2*cos(alpha)",
            "0",
            "0"
        ]
    );
}

#[test]
fn eight_dof_wheels_add_i_over_r_squared_to_masses_1_and_3() {
    // T += ½I(x1'/R)² + ½I(x3'/R)²: M11 = m1 + I/R², M33 = m3 + I/R², nothing else changes.
    let mut eq = load("eight-dof-wheels.yaml");
    let a = eq.assemble();
    assert!(a.linear);
    let m = eq.dense_text(&a.m);
    assert_eq!(m[0][0], "I/R^2 + m1");
    assert_eq!(m[2][2], "I/R^2 + m3");
    let n = eq.numeric(&a).unwrap();
    let md = crate::rows(&n.m);
    assert!(close(md[0][0], M1 + wheel()), "M11 = {}", md[0][0]);
    assert!(close(md[2][2], M3 + wheel()), "M33 = {}", md[2][2]);
    let mut rest = md.clone();
    rest[0][0] = M1;
    rest[2][2] = M3;
    assert_eq!(rest, diag(&[M1, M2, M3, M4, M1, M2, 0.0, 0.0]));
    assert_eq!(crate::rows(&n.k), eight_dof_coupling(K, K, K));
    assert_eq!(crate::rows(&n.c), eight_dof_coupling(C, C, C));
}

#[test]
fn eight_dof_printed_stiffness_has_the_wrong_sign() {
    let mut printed = load("eight-dof-as-printed.yaml");
    assert_eq!(printed.formulation, Formulation::Matrices);
    let a = printed.assemble();
    let kp = crate::rows(&printed.numeric(&a).unwrap().k);
    let mut derived = load("eight-dof-wheels.yaml");
    let b = derived.assemble();
    let kd = crate::rows(&derived.numeric(&b).unwrap().k);
    assert_eq!(kp[0][..2], [-K, K]);
    assert_eq!(kp[1][..2], [K, -K]);
    assert_eq!(kd[0][..2], [K, -K]);
    assert_eq!(kd[1][..2], [-K, K]);
    // The horse attachment's block was printed with the right sign.
    for i in 4..8 {
        assert_eq!(kp[i], kd[i], "row {i}");
    }
}

#[test]
fn eight_dof_printed_mass_matrix_counts_masses_twice_and_is_regular() {
    let mut eq = load("eight-dof-as-printed.yaml");
    let a = eq.assemble();
    let m = eq.dense_text(&a.m);
    assert_eq!(m[0][0], "I/R^2 + m1");
    assert_eq!(m[4][4], "m1 + m2");
    assert_eq!(m[5][5], "m2 + m4");
    let md = crate::rows(&eq.numeric(&a).unwrap().m);
    let want = [M1 + wheel(), M2, M3 + wheel(), M4, M1 + M2, M2 + M4, M3, M4];
    for (i, &w) in want.iter().enumerate() {
        assert!(
            close(md[i][i], w),
            "M[{i}][{i}] = {}, printed {w}",
            md[i][i]
        );
        assert!(md[i].iter().enumerate().all(|(j, &v)| j == i || v == 0.0));
    }
}

#[test]
fn eight_dof_printed_gravity_has_the_opposite_sign() {
    let mut eq = load("eight-dof-as-printed.yaml");
    let a = eq.assemble();
    assert_eq!(forcing(&eq, &a)[..4], ["0", "F1", "F3", "F2"]);
    for (i, m) in [(4, M1), (5, M2), (6, M3), (7, M4)] {
        let v = eq.constant(a.forcing[i]).unwrap();
        assert!(close(v, m * G * ALPHA.cos()), "F[{i}] = {v}");
    }
}
