//! Dormand–Prince on the fixed-size linear form of small linear models
//! (`System::linear_rhs`, `crates/ode/src/linear_rhs.rs`): which models take it, that the form
//! is the model's right-hand side, that stepping over it follows the general right-hand side,
//! and that a value that overflows in it is explained as the general path explains it. Its
//! accuracy against a closed form is checked in `sdof.rs`, on both paths.

use crate::common;

use common::General;
use sulky_ode::dopri5::Dopri5;
use sulky_ode::{MAX_FIXED, Options, Solution, solve};
use sulky_system::{Mechanical, System};

fn compiled(path: &str, overrides: &[(&str, &str)]) -> Mechanical {
    let file = format!("{}/../../models/{path}", env!("CARGO_MANIFEST_DIR"));
    let overrides: Vec<(String, String)> = overrides
        .iter()
        .map(|&(k, v)| (k.to_string(), v.to_string()))
        .collect();
    let model = sulky_model::load_file(std::path::Path::new(&file), &overrides)
        .unwrap_or_else(|e| panic!("{file}: {e:?}"));
    let mut eqs = sulky_mech::derive(&model).unwrap_or_else(|e| panic!("{e:?}"));
    Mechanical::new(&mut eqs).unwrap_or_else(|e| panic!("{e}"))
}

/// xorshift in [−1, 1).
fn random(seed: &mut u64) -> f64 {
    *seed ^= *seed << 13;
    *seed ^= *seed >> 7;
    *seed ^= *seed << 17;
    (*seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
}

/// The same steps (±1) and final states within a tenth of a tolerance unit.
fn same_trajectory(model: &str, mech: &Mechanical, o: &Options, a: &Solution, b: &Solution) {
    assert!(
        a.stats.steps.abs_diff(b.stats.steps) <= 1,
        "{model}: {} against {} steps",
        a.stats.steps,
        b.stats.steps
    );
    for (i, (x, y)) in a.last().iter().zip(b.last()).enumerate() {
        let unit = o.atol + o.rtol * y.abs();
        assert!(
            (x - y).abs() <= 0.1 * unit,
            "{model}: {} ends at {x} against {y}",
            mech.label(i)
        );
    }
}

fn options(t_end: f64) -> Options {
    Options {
        t_end,
        ..Options::default()
    }
}

#[test]
fn small_linear_models_take_the_fixed_form_and_others_do_not() {
    for (model, overrides, size) in [
        ("examples/sdof.yaml", &[][..], Some(2)),
        ("examples/quarter-car.yaml", &[], Some(4)),
        ("examples/tuned-mass-damper.yaml", &[], Some(4)),
        ("thesis/disk-newton.yaml", &[], Some(4)),
        // Reduced: 14 states (y3, y4 massless with dampers).
        ("thesis/eight-dof.yaml", &[], Some(14)),
        // Nonlinear.
        ("examples/pendulum.yaml", &[], None),
        // Linear, but 60 states.
        ("examples/chain-10000.yaml", &[("N", "30")], None),
    ] {
        let mut mech = compiled(model, overrides);
        let mut dopri5 = Dopri5::new();
        let y0 = mech.initial_state();
        solve(&mut dopri5, &mut mech, &y0, &options(0.1), &mut |_| {})
            .unwrap_or_else(|e| panic!("{model}: {e}"));
        assert_eq!(dopri5.fixed_size(), size, "{model}");
        if size.is_some() {
            assert!(mech.dim() <= MAX_FIXED);
        }
    }
}

#[test]
fn the_linear_form_is_the_models_right_hand_side() {
    for model in [
        "examples/sdof.yaml",
        "examples/quarter-car.yaml",
        "examples/tuned-mass-damper.yaml",
        "thesis/disk-newton.yaml",
        "thesis/eight-dof.yaml",
        "thesis/appendix-b-as-coded.yaml",
    ] {
        let mut mech = compiled(model, &[]);
        let linear = mech
            .linear_rhs(MAX_FIXED)
            .unwrap_or_else(|| panic!("{model}: no linear form"));
        let d = mech.dim();
        assert_eq!(linear.dim(), d, "{model}");
        assert!(mech.linear_rhs(d - 1).is_none(), "{model}: over the limit");
        let mut seed = 0x5851_f42d_4c95_7f2du64;
        let (mut a, mut b) = (vec![0.0; d], vec![0.0; d]);
        for _ in 0..20 {
            let t = 5.0 * (random(&mut seed) + 1.0);
            let y: Vec<f64> = (0..d).map(|_| 2.0 * random(&mut seed)).collect();
            linear.eval(t, &y, &mut a);
            mech.rhs(t, &y, &mut b).unwrap();
            // The two sum in different orders (A·y + B·F against M⁻¹(f + K q + C q')).
            let scale: f64 = b.iter().fold(1.0, |m, v| m.max(v.abs()));
            for i in 0..d {
                assert!(
                    (a[i] - b[i]).abs() <= 1e-13 * scale,
                    "{model}: {} at t = {t}: {} against {}",
                    mech.label(i),
                    a[i],
                    b[i]
                );
            }
        }
    }
}

#[test]
fn stepping_the_fixed_form_follows_the_general_right_hand_side() {
    // The same method on the same equations, summed in another order: the same steps and the
    // same trajectory to well within the tolerance.
    for (model, t_end) in [
        ("thesis/disk-newton.yaml", 10.0),
        ("thesis/eight-dof.yaml", 5.0),
        ("examples/quarter-car.yaml", 5.0),
    ] {
        let mut mech = compiled(model, &[]);
        let y0 = mech.initial_state();
        let o = options(t_end);
        let mut fast = Dopri5::new();
        let a = solve(&mut fast, &mut mech, &y0, &o, &mut |_| {}).unwrap();
        assert!(fast.fixed_size().is_some(), "{model}");
        let mut slow = Dopri5::new();
        let b = solve(&mut slow, &mut General(&mut mech), &y0, &o, &mut |_| {}).unwrap();
        assert_eq!(slow.fixed_size(), None);
        same_trajectory(model, &mech, &o, &a, &b);
    }
}

#[test]
fn an_unforced_model_takes_the_fixed_form_and_meets_its_closed_form() {
    // No forcing at all (a constant zero): x'' = −4x from x = 1 is cos 2t.
    let yaml = "sulky: 1\nname: free\nunits: none\nparameters:\n  k: 4\n\
        coordinates:\n  x: {initial: 1, rate: 0}\nequations:\n  x: x'' = -k*x\n";
    let mut eqs = common::equations_text(yaml);
    let mut mech = Mechanical::new(&mut eqs).unwrap();
    let y0 = mech.initial_state();
    let o = Options {
        t_end: 3.0,
        rtol: 1e-10,
        atol: 1e-12,
        ..Options::default()
    };
    let mut dopri5 = Dopri5::new();
    let sol = solve(&mut dopri5, &mut mech, &y0, &o, &mut |_| {}).unwrap();
    assert_eq!(dopri5.fixed_size(), Some(2));
    let (x, v) = (sol.last()[0], sol.last()[1]);
    assert!((x - 6f64.cos()).abs() < 1e-9, "{x}");
    assert!((v + 2.0 * 6f64.sin()).abs() < 1e-9, "{v}");
}

#[test]
fn the_ode45_preset_takes_the_fixed_form_too() {
    // MATLAB's error test (max norm against max(|y|, |y_new|, atol/rtol)) over the fixed
    // form's vectors, against the same preset through System::rhs.
    for model in [
        "examples/quarter-car.yaml",
        "examples/tuned-mass-damper.yaml",
        "thesis/disk-newton.yaml",
    ] {
        let mut mech = compiled(model, &[]);
        let y0 = mech.initial_state();
        let o = Options {
            t_end: 5.0,
            rtol: 1e-3,
            atol: 1e-6,
            ..Options::default()
        };
        let mut fast = Dopri5::ode45();
        let a = solve(&mut fast, &mut mech, &y0, &o, &mut |_| {}).unwrap();
        assert!(fast.fixed_size().is_some(), "{model}");
        let mut slow = Dopri5::ode45();
        let b = solve(&mut slow, &mut General(&mut mech), &y0, &o, &mut |_| {}).unwrap();
        same_trajectory(model, &mech, &o, &a, &b);
    }
}

#[test]
fn an_overflow_in_the_fixed_form_is_explained_as_the_general_path_explains_it() {
    // x'' = 1e4·x grows like e^(100 t), past the largest double before t = 7.2.
    let yaml = "sulky: 1\nname: runaway\nunits: none\nparameters:\n  k: 1e4\n\
        coordinates:\n  x: {initial: 1, rate: 0}\nequations:\n  x: x'' = k*x\n";
    let mut eqs = common::equations_text(yaml);
    let mut mech = Mechanical::new(&mut eqs).unwrap();
    let y0 = mech.initial_state();
    let o = options(10.0);
    let mut fast = Dopri5::new();
    let a = solve(&mut fast, &mut mech, &y0, &o, &mut |_| {}).unwrap_err();
    assert_eq!(fast.fixed_size(), Some(2));
    let mut slow = Dopri5::new();
    let b = solve(&mut slow, &mut General(&mut mech), &y0, &o, &mut |_| {}).unwrap_err();
    let (a, b) = (a.to_string(), b.to_string());
    assert!(a.contains('x'), "names the coordinate: {a}");
    // The time at which it fails may differ in its last digits; the explanation may not.
    let words = |s: &str| {
        s.split_whitespace()
            .filter(|w| !w.chars().any(|c| c.is_ascii_digit()))
            .collect::<Vec<_>>()
            .join(" ")
    };
    assert_eq!(words(&a), words(&b), "\n{a}\n{b}");
}
