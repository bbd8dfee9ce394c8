//! The thesis models: the as-coded Appendix B diverges at the rate its equations imply, the
//! corrected eight-DOF model does not, and massless coordinates give the trajectory of their
//! hand-condensed twin.

use crate::common;

use sulky_ode::{Method, Settings, simulate};

#[test]
fn appendix_b_as_coded_diverges_at_the_rate_its_equations_imply() {
    let (mut mech, eqs) = common::mechanical("thesis/appendix-b-as-coded.yaml");
    let p = |n: &str| eqs.parameter(n).unwrap();
    // The relative motion s = x1 − x2 obeys s'' = kμ s − cμ s' with μ = 1/(m1 + I/R²) + 1/m2
    // (the wrong-signed stiffness), so it grows like e^(λt), λ = (−cμ + √(c²μ² + 4kμ))/2.
    let mu = 1.0 / (p("m1") + p("I") / p("R").powi(2)) + 1.0 / p("m2");
    let (k, c) = (p("k1"), p("c1"));
    let lambda = (-c * mu + (c * c * mu * mu + 4.0 * k * mu).sqrt()) / 2.0;
    assert!((lambda - 3.47).abs() < 0.01, "{lambda}");
    let settings = Settings {
        t_end: 10.0,
        output_step: Some(0.01),
        ..Settings::default()
    };
    let sim = simulate(&mut mech, &settings, &mut |_| {}).unwrap();
    assert_eq!(sim.method, "exact");
    let note = sim
        .notes
        .iter()
        .find(|n| n.contains("diverges exponentially"))
        .unwrap_or_else(|| panic!("{:?}", sim.notes));
    let rate: f64 = note
        .split("e^(")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap();
    assert!((rate - lambda).abs() < 1e-3 * lambda, "{rate} vs {lambda}");
    // The same from a general-purpose method.
    let sim = simulate(
        &mut mech,
        &Settings {
            method: Method::Dopri5,
            ..settings
        },
        &mut |_| {},
    )
    .unwrap();
    assert!(
        sim.notes
            .iter()
            .any(|n| n.contains("diverges exponentially"))
    );
}

#[test]
fn corrected_eight_dof_model_does_not_diverge() {
    for model in ["thesis/eight-dof.yaml", "thesis/eight-dof-wheels.yaml"] {
        let (mut mech, _) = common::mechanical(model);
        let settings = Settings {
            t_end: 60.0,
            output_step: Some(0.01),
            ..Settings::default()
        };
        let sim = simulate(&mut mech, &settings, &mut |_| {}).unwrap();
        assert!(
            !sim.notes.iter().any(|n| n.contains("diverges")),
            "{model}: {:?}",
            sim.notes
        );
        // Nothing grows exponentially, but the model has no vertical support (the horse
        // attachment points are free): the arms fall under gravity, y1 ≈ −½ g cos(α) t², and the
        // run says so.
        assert!(
            sim.notes.iter().any(|n| n.contains("secular drift")),
            "{model}: {:?}",
            sim.notes
        );
        let y1 = sim.series(sim.coordinates.iter().position(|c| c == "y1").unwrap());
        let fall = 0.5 * 32.174 * 0.05f64.cos() * 60.0 * 60.0;
        let last = *y1.last().unwrap();
        assert!(
            (last + fall).abs() < 0.01 * fall,
            "{model}: y1(60) = {last}, free fall {fall}"
        );
    }
}

const CONDENSED: &str = "sulky: 1
units: none
parameters: {m: 2, k1: 300, k2: 600, X: 0.01, w: 7}
coordinates:
  x: {initial: 0.02, rate: 0}
  p: {initial: 0, rate: 0}
inputs:
  y: X*sin(w*t)
components:
  - {type: mass, coordinate: x, value: m}
  - {type: spring, between: [x, p], stiffness: k1}
  - {type: spring, between: [p, y], stiffness: k2}
";

const TWIN: &str = "sulky: 1
units: none
parameters: {m: 2, k1: 300, k2: 600, X: 0.01, w: 7}
coordinates:
  x: {initial: 0.02, rate: 0}
inputs:
  y: X*sin(w*t)
components:
  - {type: mass, coordinate: x, value: m}
  - {type: spring, between: [x, y], stiffness: k1*k2/(k1 + k2)}
";

#[test]
fn massless_node_between_springs_matches_its_hand_condensed_twin() {
    let mut a = common::equations_text(CONDENSED);
    let mut b = common::equations_text(TWIN);
    let mut ma = sulky_system::Mechanical::new(&mut a).unwrap();
    let mut mb = sulky_system::Mechanical::new(&mut b).unwrap();
    assert!(
        ma.treatment().concat().contains("static condensation"),
        "{:?}",
        ma.treatment()
    );
    for method in [Method::Exact, Method::Dopri5, Method::Rk4] {
        let s = Settings {
            method,
            t_end: 3.0,
            dt: Some(1e-4),
            output_step: Some(0.05),
            rtol: Some(1e-10),
            atol: Some(1e-12),
            ..Settings::default()
        };
        let sa = simulate(&mut ma, &s, &mut |_| {}).unwrap();
        let sb = simulate(&mut mb, &s, &mut |_| {}).unwrap();
        assert_eq!(sa.t.len(), sb.t.len());
        for k in 0..sa.t.len() {
            let (xa, xb) = (sa.states[4 * k], sb.states[2 * k]);
            assert!(
                (xa - xb).abs() < 1e-9,
                "{method:?} t {}: {xa} vs {xb}",
                sa.t[k]
            );
            // The node sits where the two springs balance: k1 (x − p) = k2 (p − y), and moves
            // with the balance: k1 (x' − p') = k2 (p' − y').
            let (t, p, dp) = (sa.t[k], sa.states[4 * k + 1], sa.states[4 * k + 3]);
            let (y, dy) = (0.01 * (7.0 * t).sin(), 0.07 * (7.0 * t).cos());
            assert!((300.0 * (xa - p) - 600.0 * (p - y)).abs() < 1e-9);
            let dx = sa.states[4 * k + 2];
            assert!(
                (300.0 * (dx - dp) - 600.0 * (dp - dy)).abs() < 1e-9,
                "t {t}"
            );
        }
    }
}

#[test]
fn newmark_integrates_massless_coordinates_directly() {
    let mut a = common::equations_text(CONDENSED);
    let mut b = common::equations_text(TWIN);
    let mut ma = sulky_system::Mechanical::new(&mut a).unwrap();
    let mut mb = sulky_system::Mechanical::new(&mut b).unwrap();
    let s = Settings {
        method: Method::Newmark,
        t_end: 1.0,
        dt: Some(1e-4),
        output_step: Some(0.1),
        ..Settings::default()
    };
    let sa = simulate(&mut ma, &s, &mut |_| {}).unwrap();
    let sb = simulate(&mut mb, &s, &mut |_| {}).unwrap();
    for k in 0..sa.t.len() {
        assert!(
            (sa.states[4 * k] - sb.states[2 * k]).abs() < 1e-6,
            "t {}: {} vs {}",
            sa.t[k],
            sa.states[4 * k],
            sb.states[2 * k]
        );
    }
}

#[test]
fn solver_statistics_snapshot() {
    // Efficiency changes show up here: steps, evaluations and factorisations per method.
    let (mut mech, _) = common::mechanical("examples/sdof.yaml");
    let mut table = String::new();
    for (method, dt) in [
        (Method::Exact, Some(0.01)),
        (Method::Dopri5, None),
        (Method::Ode45, None),
        (Method::Rk4, Some(1e-3)),
        (Method::Newmark, Some(1e-3)),
        (Method::Hht, Some(1e-3)),
        (Method::GeneralizedAlpha, Some(1e-3)),
    ] {
        let s = Settings {
            method,
            t_end: 2.0,
            dt,
            ..Settings::default()
        };
        let sim = simulate(&mut mech, &s, &mut |_| {}).unwrap();
        table.push_str(&format!("{}: {}\n", method.name(), sim.stats));
    }
    insta::assert_snapshot!(table);
}

#[test]
fn horse_attachment_rodas4_and_newmark_agree_with_exact() {
    let (mut mech, _) = common::mechanical("thesis/eight-dof-wheels.yaml");
    let run = |mech: &mut sulky_system::Mechanical, method, dt| {
        let s = Settings {
            method,
            t_end: 5.0,
            dt,
            output_step: Some(0.5),
            rtol: Some(1e-10),
            atol: Some(1e-10),
            ..Settings::default()
        };
        simulate(mech, &s, &mut |_| {}).unwrap()
    };
    let exact = run(&mut mech, Method::Exact, None);
    for (method, dt, tol) in [
        (Method::Rodas4, None, 1e-6),
        (Method::Newmark, Some(1e-4), 1e-5),
    ] {
        let other = run(&mut mech, method, dt);
        for (a, b) in exact.states.iter().zip(&other.states) {
            assert!(
                (a - b).abs() <= tol * (1.0 + a.abs()),
                "{method:?}: {a} vs {b}"
            );
        }
    }
}

const NONLINEAR_DAMPED_NODE: &str = "sulky: 1
units: none
coordinates:
  x: {initial: 0.5}
  p: {initial: 0}
components:
  - {type: mass, coordinate: x, value: 1}
  - {type: spring, between: [x, p], potential: \"100*stretch^2/2 + 1000*stretch^4/4\"}
  - {type: spring, between: [p, 0], stiffness: 200}
  - {type: damper, between: [p, 0], coefficient: 5}
";

#[test]
fn nonlinear_massless_node_is_a_dae_for_rodas4_and_direct_for_newmark() {
    let mut eqs = common::equations_text(NONLINEAR_DAMPED_NODE);
    let mut dae = sulky_system::Mechanical::new(&mut eqs).unwrap();
    assert!(dae.needs_dae_solver());
    // The reference: the same node with a mass of 1e-7, an ordinary (stiff) ODE.
    let twin = NONLINEAR_DAMPED_NODE.replace(
        "  - {type: mass, coordinate: x, value: 1}\n",
        "  - {type: mass, coordinate: x, value: 1}\n  - {type: mass, coordinate: p, value: 1e-7}\n",
    );
    let mut eqs = common::equations_text(&twin);
    let mut ode = sulky_system::Mechanical::new(&mut eqs).unwrap();
    assert!(!ode.needs_dae_solver());
    let s = Settings {
        method: Method::Rodas4,
        t_end: 2.0,
        output_step: Some(0.25),
        rtol: Some(1e-10),
        atol: Some(1e-12),
        ..Settings::default()
    };
    let reference = simulate(&mut ode, &s, &mut |_| {}).unwrap();
    let auto = simulate(
        &mut dae,
        &Settings {
            method: Method::Auto,
            ..s
        },
        &mut |_| {},
    )
    .unwrap();
    assert_eq!(auto.method, "rodas4");
    let newmark = simulate(
        &mut dae,
        &Settings {
            method: Method::Newmark,
            dt: Some(1e-4),
            ..s
        },
        &mut |_| {},
    )
    .unwrap();
    for k in 0..reference.t.len() {
        for i in 0..2 {
            let want = reference.states[4 * k + i];
            assert!(
                (auto.states[4 * k + i] - want).abs() < 1e-6,
                "rodas4 t {}",
                reference.t[k]
            );
            assert!(
                (newmark.states[4 * k + i] - want).abs() < 1e-5,
                "newmark t {}",
                reference.t[k]
            );
        }
    }
    // Without the damper the node is neither condensable nor a first-order state.
    let undamped =
        NONLINEAR_DAMPED_NODE.replace("  - {type: damper, between: [p, 0], coefficient: 5}\n", "");
    let mut eqs = common::equations_text(&undamped);
    let mut m = sulky_system::Mechanical::new(&mut eqs).unwrap();
    let err = simulate(&mut m, &s, &mut |_| {}).unwrap_err().to_string();
    assert!(
        err.contains("massless coordinates p") && err.contains("`method` newmark"),
        "{err}"
    );
}

#[test]
fn time_varying_coefficients_are_not_treated_as_time_invariant() {
    // Linear in x, but the stiffness varies with t: no exponential of a frozen K.
    let mut eqs = common::equations_text(
        "sulky: 1\nunits: none\ncoordinates:\n  x: {initial: 1}\ncomponents:\n  - {type: mass, coordinate: x, value: 1}\n  - {type: spring, between: [x, 0], stiffness: 4*(1 + 0.5*sin(3*t))}\n",
    );
    let mut mech = sulky_system::Mechanical::new(&mut eqs).unwrap();
    assert!(!mech.is_linear());
    let s = Settings {
        t_end: 5.0,
        output_step: Some(0.5),
        rtol: Some(1e-10),
        atol: Some(1e-12),
        ..Settings::default()
    };
    let auto = simulate(&mut mech, &s, &mut |_| {}).unwrap();
    assert_eq!(auto.method, "dopri5");
    let rk4 = simulate(
        &mut mech,
        &Settings {
            method: Method::Rk4,
            dt: Some(1e-3),
            ..s
        },
        &mut |_| {},
    )
    .unwrap();
    for (a, b) in auto.states.iter().zip(&rk4.states) {
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }
}

/// A mass on a spring to ground, tied by a second spring to a massless node that a damper
/// holds to ground: the node's equation c·y' = k(x − y) has no inertia and fixes its rate.
const MASSLESS_DAMPED_NODE: &str = "sulky: 1
units: none
coordinates:
  x: {initial: 1}
  y: {initial: 0}
components:
  - {type: mass, coordinate: x, value: 1}
  - {type: spring, between: [x, 0], stiffness: 100}
  - {type: spring, between: [x, y], stiffness: 50}
  - {type: damper, between: [y, 0], coefficient: 25}
";

#[test]
fn massless_rates_under_the_newmark_family_follow_their_constraint() {
    // At t = 0 the constraint gives y' = k(x − y)/c = 50·1/25 = 2 whatever the file says, and
    // between steps the rate is recovered from the constraint, so it is as accurate as the
    // positions (second order), not first order as an interpolant of the rate would be.
    let mut eqs = common::equations_text(MASSLESS_DAMPED_NODE);
    let mut mech = sulky_system::Mechanical::new(&mut eqs).unwrap();
    let reference = simulate(
        &mut mech,
        &Settings {
            method: Method::Exact,
            t_end: 1.0,
            output_step: Some(0.0025),
            ..Settings::default()
        },
        &mut |_| {},
    )
    .unwrap();
    for method in [Method::Newmark, Method::Hht, Method::GeneralizedAlpha] {
        let mut worst = [0.0f64; 2];
        for h in [0.01, 0.005] {
            let sim = simulate(
                &mut mech,
                &Settings {
                    method,
                    t_end: 1.0,
                    dt: Some(h),
                    output_step: Some(0.0025),
                    ..Settings::default()
                },
                &mut |_| {},
            )
            .unwrap();
            assert_eq!(sim.t.len(), reference.t.len());
            assert!(
                (sim.states[3] - 2.0).abs() < 1e-12,
                "{method:?}: y'(0) = {}",
                sim.states[3]
            );
            let err = (0..sim.t.len())
                .map(|k| (sim.states[4 * k + 3] - reference.states[4 * k + 3]).abs())
                .fold(0.0f64, f64::max);
            worst[usize::from(h < 0.01)] = err;
        }
        let order = (worst[0] / worst[1]).log2();
        assert!(
            order > 1.8,
            "{method:?}: y' errors {worst:?}, order {order}"
        );
    }
}

/// The eight-DOF model (14 states and the 5 basis functions of its forcing: 19 values) takes
/// the exact method's fixed-size step, and follows Dormand–Prince held to 1e-12 over 5 s.
#[test]
fn exact_fixed_step_on_the_eight_dof_model_agrees_with_a_tight_dopri5() {
    use sulky_ode::{Options, Output, solve};
    use sulky_system::System;
    let (mut mech, _) = common::mechanical("thesis/eight-dof.yaml");
    let y0 = mech.initial_state();
    let options = |rtol: f64| Options {
        t_end: 5.0,
        dt: Some(1e-2),
        rtol,
        atol: 1e-14,
        output: Output::Every(1e-2),
        ..Options::default()
    };
    let mut exact = sulky_ode::exact::Exact::new();
    let a = solve(&mut exact, &mut mech, &y0, &options(1e-6), &mut |_| {}).unwrap();
    let size = exact.fixed_size().expect("the fixed-size step");
    assert!(size > mech.dim() && size <= 32, "{size}");
    let mut dopri5 = sulky_ode::dopri5::Dopri5::new();
    let mut o = options(1e-12);
    o.dt = None;
    let b = solve(&mut dopri5, &mut mech, &y0, &o, &mut |_| {}).unwrap();
    assert_eq!(a.t.len(), b.t.len());
    let scale = b.y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let worst =
        a.y.iter()
            .zip(&b.y)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(worst < 1e-9 * scale, "{worst:e} of {scale:e}");
}
