//! Derivation checked against hand-derived, textbook and thesis results.
#![allow(clippy::float_cmp, reason = "tests compare exact matrix entries")]

use std::path::Path;

use sulky_expr::Leaf;
use sulky_mech::{Equations, Formulation, SymbolicMatrix, derive};

fn load(name: &str) -> Equations {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../models")
        .join(name);
    let model = sulky_model::load_file(&path, &[]).unwrap_or_else(|e| panic!("{e}"));
    derive(&model).unwrap_or_else(|d| panic!("{}", model.source.render(&d)))
}

fn texts(eq: &Equations, m: &SymbolicMatrix) -> Vec<Vec<String>> {
    eq.dense_text(m)
}

#[test]
fn left_arm_energies_give_a_positive_stiffness() {
    // V = ½k(x2 − x1)² gives K = [[k, −k], [−k, k]] (thesis mistake 1 printed the opposite).
    let mut eq = load("thesis/left-arm.yaml");
    assert_eq!(eq.formulation, Formulation::Lagrange);
    let a = eq.assemble();
    assert!(a.linear);
    assert_eq!(texts(&eq, &a.k), [["k", "-k"], ["-k", "k"]]);
    assert_eq!(texts(&eq, &a.c), [["c", "-c"], ["-c", "c"]]);
    assert_eq!(texts(&eq, &a.m), [["m1", "0"], ["0", "m2"]]);
    let forcing: Vec<String> = a.forcing.iter().map(|&f| eq.pool.to_text(f)).collect();
    assert_eq!(forcing, ["0", "F"]);
    let n = eq.numeric(&a).unwrap();
    assert_eq!(crate::rows(&n.k), [[4200.0, -4200.0], [-4200.0, 4200.0]]);
}

#[test]
fn left_arm_as_printed_keeps_the_wrong_sign() {
    let mut eq = load("thesis/left-arm-as-printed.yaml");
    assert_eq!(eq.formulation, Formulation::Matrices);
    let a = eq.assemble();
    let n = eq.numeric(&a).unwrap();
    assert_eq!(crate::rows(&n.k), [[-4200.0, 4200.0], [4200.0, -4200.0]]);
    assert_eq!(crate::rows(&n.m), [[17.25, 0.0], [0.0, 3.0]]);
}

#[test]
fn disk_newton_and_lagrange_differ_in_the_body_equation() {
    let mut newton = load("thesis/disk-newton.yaml");
    let mut lagrange = load("thesis/disk-lagrange.yaml");
    let (an, al) = (newton.assemble(), lagrange.assemble());
    // The disk's equation agrees: I θ'' + c R (Rθ' − x1') + k R (Rθ − x1) − R F = 0 in both.
    assert_eq!(texts(&newton, &an.k)[0], texts(&lagrange, &al.k)[0]);
    // Eq. 16 couples the body to the spring; the energies of the sketch do not.
    assert_eq!(texts(&lagrange, &al.k)[1], ["0", "0"]);
    assert_eq!(texts(&newton, &an.k)[1], ["-R*k", "0"]);
    assert_eq!(lagrange.residual_text(1), "m*x2'' = 0");
}

#[test]
fn pendulum_is_nonlinear_with_the_textbook_equation() {
    let mut eq = load("examples/pendulum.yaml");
    assert_eq!(eq.residual_text(0), "g*l*m*sin(theta) + l^2*m*theta'' = 0");
    let a = eq.assemble();
    assert!(!a.linear);
    assert_eq!(texts(&eq, &a.m), [["l^2*m"]]);
}

#[test]
fn double_pendulum_mass_matrix_matches_the_textbook() {
    // M(q) = [[(m1+m2) l1², m2 l1 l2 cos(θ1−θ2)], [m2 l1 l2 cos(θ1−θ2), m2 l2²]], and the
    // residual of θ1 is M11 θ1'' + M12 θ2'' + m2 l1 l2 θ2'² sin(θ1−θ2) + (m1+m2) g l1 sin θ1.
    let mut eq = load("examples/double-pendulum.yaml");
    let a = eq.assemble();
    let (th1, th2) = (eq.pool.sym_leaf("th1", 0), eq.pool.sym_leaf("th2", 0));
    let (w1, w2) = (eq.pool.sym_leaf("th1", 1), eq.pool.sym_leaf("th2", 1));
    let (a1, a2) = (eq.pool.sym_leaf("th1", 2), eq.pool.sym_leaf("th2", 2));
    let (m1, m2, l1, l2, g) = (1.0, 1.0, 1.0, 1.0, 9.80665);
    for (q1, q2, v1, v2, acc1, acc2) in [
        (0.3, -1.1, 0.7, -2.0, 0.1, 0.5),
        (2.5, 0.4, -1.2, 0.3, -0.8, 1.9),
    ] {
        let lookup = |leaf: Leaf| {
            let known = [
                (th1, q1),
                (th2, q2),
                (w1, v1),
                (w2, v2),
                (a1, acc1),
                (a2, acc2),
            ];
            known
                .iter()
                .find(|(l, _)| *l == leaf)
                .map(|&(_, v)| v)
                .or(match leaf {
                    Leaf::Sym(n, 0) => eq.parameter(eq.pool.name_str(n)),
                    _ => None,
                })
        };
        let c = (q1 - q2).cos();
        let m = [
            [(m1 + m2) * l1 * l1, m2 * l1 * l2 * c],
            [m2 * l1 * l2 * c, m2 * l2 * l2],
        ];
        for (i, row) in m.iter().enumerate() {
            for (j, &want) in row.iter().enumerate() {
                let entry = a.m.rows[i]
                    .iter()
                    .find(|&&(c, _)| c == j)
                    .map(|&(_, e)| e)
                    .unwrap();
                let v = eq.pool.eval(entry, &lookup).unwrap();
                assert!(
                    (v - want).abs() < 1e-12,
                    "M[{i}][{j}] = {v}, textbook {want}"
                );
            }
        }
        let r1 = eq.pool.eval(eq.residuals[0], &lookup).unwrap();
        let expected = m[0][0] * acc1
            + m[0][1] * acc2
            + m2 * l1 * l2 * v2 * v2 * (q1 - q2).sin()
            + (m1 + m2) * g * l1 * q1.sin();
        assert!((r1 - expected).abs() < 1e-10, "{r1} vs {expected}");
    }
}

#[test]
fn quarter_car_matrices_are_the_textbook_ones() {
    let mut eq = load("examples/quarter-car.yaml");
    let a = eq.assemble();
    assert!(a.linear);
    assert_eq!(texts(&eq, &a.k), [["ks", "-ks"], ["-ks", "ks + kt"]]);
    let forcing: Vec<String> = a.forcing.iter().map(|&f| eq.pool.to_text(f)).collect();
    assert_eq!(forcing, ["0", "kt*r"]);
    let n = eq.numeric(&a).unwrap();
    assert_eq!(
        crate::rows(&n.k),
        [[20000.0, -20000.0], [-20000.0, 200000.0]]
    );
    assert_eq!(crate::rows(&n.c), [[1500.0, -1500.0], [-1500.0, 1500.0]]);
}

#[test]
fn appendix_b_as_coded_has_a_negative_stiffness_on_the_diagonal() {
    let mut eq = load("thesis/appendix-b-as-coded.yaml");
    let a = eq.assemble();
    let n = eq.numeric(&a).unwrap();
    let m1 = 17.25 + 2.966 / (14.0f64 / 12.0).powi(2);
    assert!(
        (crate::rows(&n.k)[0][0] + 4200.0 / m1).abs() < 1e-9,
        "K11 = {}",
        crate::rows(&n.k)[0][0]
    );
    assert!(
        (crate::rows(&n.k)[1][1] + 4200.0 / 3.0).abs() < 1e-9,
        "K22 = {}",
        crate::rows(&n.k)[1][1]
    );
    // Masses 3 and 4: no stiffness, no damping.
    assert!(n.k.rows[2].is_empty() && n.k.rows[3].is_empty());
}

/// An elastic pendulum (r, θ), whose mass matrix diag(m, m·r²) depends on r.
const ELASTIC_PENDULUM: &str = "sulky: 1\nunits: none\nparameters: {m: 1.3, k: 40, L: 1.2, g: 9.81}\ncoordinates: {r: {initial: 1.2}, theta: {}}\nlagrangian:\n  kinetic: 1/2*m*(r'^2 + r^2*theta'^2)\n  potential: 1/2*k*(r - L)^2 - m*g*r*cos(theta)\n";

/// Rows as dense vectors.
fn dense(m: &sulky_mech::NumericMatrix) -> Vec<Vec<f64>> {
    let mut out = vec![vec![0.0; m.n]; m.n];
    for (i, row) in m.rows.iter().enumerate() {
        for &(j, v) in row {
            out[i][j] += v;
        }
    }
    out
}

#[test]
fn linearisation_away_from_equilibrium_is_the_jacobian_of_the_first_order_system() {
    // At a state that is not an equilibrium the matrices must be taken at the accelerations
    // the equations give there: −M⁻¹K and −M⁻¹C are then ∂a/∂q and ∂a/∂q' of y' = f(y), which
    // central differences of the solved accelerations measure independently.
    let model = sulky_model::load_str(ELASTIC_PENDULUM, "elastic.yaml", &[]).unwrap();
    let mut eq = derive(&model).unwrap();
    let names = ["r", "theta", "r'", "theta'"];
    let accelerations = |eq: &mut Equations, y: [f64; 4]| -> [f64; 2] {
        let at: Vec<(String, f64)> = names.iter().map(|n| n.to_string()).zip(y).collect();
        let a = eq.linearise(&at).unwrap().accelerations.unwrap();
        [a[0], a[1]]
    };
    for y in [
        [1.5, 0.7, 0.3, -1.1],
        [0.9, -1.2, -0.5, 2.0],
        [1.1, 2.5, 0.1, 0.4],
    ] {
        let at: Vec<(String, f64)> = names.iter().map(|n| n.to_string()).zip(y).collect();
        let lin = eq.linearise(&at).unwrap();
        let (m, c, k) = (
            dense(&lin.matrices.m),
            dense(&lin.matrices.c),
            dense(&lin.matrices.k),
        );
        // M is diagonal here: −M⁻¹K and −M⁻¹C row by row.
        for j in 0..4 {
            let h = 1e-6 * y[j].abs().max(1.0);
            let (mut up, mut down) = (y, y);
            up[j] += h;
            down[j] -= h;
            let (fu, fd) = (accelerations(&mut eq, up), accelerations(&mut eq, down));
            for i in 0..2 {
                let fd_value = (fu[i] - fd[i]) / (2.0 * h);
                let symbolic = if j < 2 {
                    -k[i][j] / m[i][i]
                } else {
                    -c[i][j - 2] / m[i][i]
                };
                assert!(
                    (fd_value - symbolic).abs() <= 1e-6 * (1.0 + symbolic.abs()),
                    "at {y:?}: ∂a_{i}/∂{} = {fd_value} by differences, {symbolic} from the matrices",
                    names[j]
                );
            }
        }
    }
}

#[test]
fn linearisation_takes_rates_and_reports_the_point_it_used() {
    let model = sulky_model::load_str(ELASTIC_PENDULUM, "elastic.yaml", &[]).unwrap();
    let mut eq = derive(&model).unwrap();
    let lin = eq
        .linearise(&[("theta".into(), 0.3), ("theta'".into(), -2.0)])
        .unwrap();
    assert_eq!(
        lin.at,
        vec![
            ("r".to_string(), 1.2, 0.0),
            ("theta".to_string(), 0.3, -2.0)
        ]
    );
    // At r = L the spring is slack: r'' = r·θ'² + g·cos θ, θ'' = −(g/r)·sin θ − 2r'θ'/r.
    let a = lin.accelerations.unwrap();
    let (r, th, w, g) = (1.2f64, 0.3f64, -2.0f64, 9.81f64);
    assert!((a[0] - (r * w * w + g * th.cos())).abs() < 1e-12, "{a:?}");
    assert!((a[1] + g / r * th.sin()).abs() < 1e-12, "{a:?}");
    let e = eq
        .linearise(&[("phi'".into(), 1.0)])
        .unwrap_err()
        .to_string();
    assert!(e.contains("`phi'`") && e.contains("rate"), "{e}");
    // At rest in the hanging position the point is an equilibrium: no accelerations.
    let rest = eq
        .linearise(&[("r".into(), 1.2 + 1.3 * 9.81 / 40.0)])
        .unwrap();
    assert!(rest.accelerations.unwrap().iter().all(|v| v.abs() < 1e-12));
}
