//! Published properties of the Newmark family: energy conservation and period elongation of
//! average acceleration, and the high-frequency spectral radius of HHT-α and generalised-α.

use crate::common;

use sulky_ode::alpha::AlphaMethod;
use sulky_ode::{Options, Output, Stepper, solve};
use sulky_system::Mechanical;

fn oscillator(k: f64) -> Mechanical {
    let mut eqs = common::equations_text(&format!(
        "sulky: 1\nunits: none\nparameters: {{k: {k:e}}}\ncoordinates:\n  x: {{initial: 1, rate: 0}}\ncomponents:\n  - {{type: mass, coordinate: x, value: 1}}\n  - {{type: spring, between: [x, 0], stiffness: k}}\n"
    ));
    Mechanical::new(&mut eqs).unwrap()
}

/// x at every step of the method, from x = 1, v = 0.
fn displacements(method: &mut AlphaMethod, k: f64, h: f64, steps: usize) -> Vec<f64> {
    let mut mech = oscillator(k);
    let o = Options {
        t_end: h * steps as f64,
        dt: Some(h),
        output: Output::Steps,
        ..Options::default()
    };
    let y0 = mech.initial_state();
    let sol = solve(method, &mut mech, &y0, &o, &mut |_| {}).unwrap();
    sol.component(0)
}

#[test]
fn average_acceleration_conserves_energy_of_an_undamped_two_dof_system() {
    let mut eqs = common::equations_text(
        "sulky: 1\nunits: none\ncoordinates:\n  x1: {initial: 0.1, rate: 0}\n  x2: {initial: 0, rate: 0.3}\ncomponents:\n  - {type: mass, coordinate: x1, value: 1}\n  - {type: mass, coordinate: x2, value: 2}\n  - {type: spring, between: [x1, 0], stiffness: 100}\n  - {type: spring, between: [x1, x2], stiffness: 50}\n",
    );
    let mut mech = Mechanical::new(&mut eqs).unwrap();
    let o = Options {
        t_end: 1000.0,
        dt: Some(0.01),
        output: Output::Every(10.0),
        ..Options::default()
    };
    let y0 = mech.initial_state();
    let mut m = sulky_ode::newmark::average_acceleration();
    let sol = solve(&mut m, &mut mech, &y0, &o, &mut |_| {}).unwrap();
    assert_eq!(sol.stats.steps, 100_000);
    let energy = |y: &[f64]| {
        let (x1, x2, v1, v2) = (y[0], y[1], y[2], y[3]);
        0.5 * (v1 * v1 + 2.0 * v2 * v2) + 0.5 * (100.0 * x1 * x1 + 50.0 * (x1 - x2).powi(2))
    };
    let e0 = energy(sol.state(0));
    for k in 0..sol.t.len() {
        let e = energy(sol.state(k));
        assert!(
            ((e - e0) / e0).abs() < 1e-12,
            "t {}: energy {e} vs {e0}",
            sol.t[k]
        );
    }
    // Linear: one factorisation for the whole run.
    assert_eq!(sol.stats.factorisations, 2, "{}", sol.stats);
}

/// ω̄h from three consecutive displacements of a method whose roots lie on the unit circle.
fn discrete_frequency(x: &[f64]) -> f64 {
    ((x[0] + x[2]) / (2.0 * x[1])).acos()
}

#[test]
fn average_acceleration_period_elongation() {
    let w: f64 = 3.0;
    for big_omega in [0.05, 0.3, 1.0, 2.5] {
        let h = big_omega / w;
        let x = displacements(&mut sulky_ode::newmark::average_acceleration(), w * w, h, 2);
        let elongation = big_omega / discrete_frequency(&x);
        let published = big_omega / (2.0 * (big_omega / 2.0).atan());
        assert!(
            (elongation - published).abs() < 1e-8,
            "Ω {big_omega}: {elongation} vs {published}"
        );
    }
}

/// At Ω = ωh = 1e4 a step computes q from terms Ω² larger than q, so displacements carry a
/// relative rounding error near 1e-8, and the three roots nearly coincide at high frequency
/// (all equal to −ρ∞ for generalised-α), which magnifies it to about (1e-8)^(1/3): the
/// estimate below is good to a few parts in a thousand, and the tests allow 5e-3.
///
/// The largest root modulus of the three-term recurrence x_{n+3} = c2 x_{n+2} + c1 x_{n+1} +
/// c0 x_n that the displacements of a one-step method on (q, v, a) satisfy, fitted exactly on
/// a window, the cubic solved by Durand–Kerner iteration.
fn spectral_radius(x: &[f64]) -> f64 {
    let n = 3;
    // Rows: x_{n+3+r} = c2 x_{n+2+r} + c1 x_{n+1+r} + c0 x_{n+r}, r = 0, 1, 2; Cramer's rule.
    let m = |r: usize| [x[n + 2 + r], x[n + 1 + r], x[n + r]];
    let rhs = [x[n + 3], x[n + 4], x[n + 5]];
    let rows = [m(0), m(1), m(2)];
    let det3 = |a: [[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d = det3(rows);
    let mut c = [0.0; 3];
    for (k, ck) in c.iter_mut().enumerate() {
        let mut a = rows;
        for r in 0..3 {
            a[r][k] = rhs[r];
        }
        *ck = det3(a) / d;
    }
    // λ³ − c2 λ² − c1 λ − c0 = 0.
    let p = |z: (f64, f64)| {
        let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
        let z2 = mul(z, z);
        let z3 = mul(z2, z);
        (
            z3.0 - c[0] * z2.0 - c[1] * z.0 - c[2],
            z3.1 - c[0] * z2.1 - c[1] * z.1,
        )
    };
    let mut roots = [(0.4, 0.9), (-0.65, 0.72), (0.1, -0.8)];
    for _ in 0..500 {
        for i in 0..3 {
            let mut den = (1.0, 0.0);
            for j in 0..3 {
                if i != j {
                    let d = (roots[i].0 - roots[j].0, roots[i].1 - roots[j].1);
                    den = (den.0 * d.0 - den.1 * d.1, den.0 * d.1 + den.1 * d.0);
                }
            }
            let num = p(roots[i]);
            let q = den.0 * den.0 + den.1 * den.1;
            let step = (
                (num.0 * den.0 + num.1 * den.1) / q,
                (num.1 * den.0 - num.0 * den.1) / q,
            );
            roots[i] = (roots[i].0 - step.0, roots[i].1 - step.1);
        }
    }
    roots.iter().map(|r| r.0.hypot(r.1)).fold(0.0, f64::max)
}

#[test]
fn hht_high_frequency_spectral_radius() {
    for alpha in [-0.05, -0.1, -0.2, -1.0 / 3.0] {
        let x = displacements(&mut sulky_ode::hht::hht(alpha).unwrap(), 1e8, 1.0, 12);
        let rho = spectral_radius(&x);

        let published = (1.0 + alpha) / (1.0 - alpha);
        assert!(
            (rho - published).abs() < 5e-3,
            "α {alpha}: ρ {rho} vs {published}"
        );
    }
}

#[test]
fn generalized_alpha_high_frequency_spectral_radius() {
    for rho_inf in [0.2, 0.5, 0.8] {
        let mut m = sulky_ode::generalized_alpha::generalized_alpha(rho_inf).unwrap();
        let x = displacements(&mut m, 1e8, 1.0, 12);
        let rho = spectral_radius(&x);
        assert!((rho - rho_inf).abs() < 5e-3, "ρ∞ {rho_inf}: measured {rho}");
    }
}

#[test]
fn fixed_step_methods_ask_for_a_step() {
    let mut mech = oscillator(1.0);
    let y0 = mech.initial_state();
    let err = solve(
        &mut sulky_ode::newmark::average_acceleration(),
        &mut mech,
        &y0,
        &Options::default(),
        &mut |_| {},
    )
    .unwrap_err();
    assert!(err.to_string().contains("give `dt`"), "{err}");
    let _ = Stepper::name(&sulky_ode::rk4::Rk4::new());
}
