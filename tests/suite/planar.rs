//! Models with bodies and joints, end to end: conservation laws of the simulated motion and
//! the statics of the equilibrium, both independent of how the equations were derived.

use crate::common::{stderr, stdout, sulky};

/// The last column of a simulation's CSV, as numbers.
fn last_column(csv: &str) -> Vec<f64> {
    csv.lines()
        .skip(1)
        .map(|l| l.rsplit(',').next().unwrap().parse().unwrap())
        .collect()
}

/// The rows of a simulation's CSV, as numbers.
fn rows(csv: &str) -> Vec<Vec<f64>> {
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}

fn energy(extra: &[&str]) -> Vec<f64> {
    let mut args = vec![
        "simulate",
        "models/examples/double-pendulum-tree.yaml",
        "--set",
        "T0=0 [N*m]",
        "--t-end",
        "100",
        "--method",
        "dopri5",
        "--rtol",
        "1e-10",
        "--atol",
        "1e-12",
        "--output-step",
        "0.25",
        "--column",
        "kinetic + potential",
    ];
    args.extend_from_slice(extra);
    let o = sulky(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    last_column(&stdout(&o))
}

#[test]
fn an_undamped_tree_keeps_its_energy_for_100_s_and_a_damped_one_loses_it() {
    // The double pendulum of rods on an elastic cord swings chaotically from th1 = 1, th2 = 0.5;
    // T + V is constant to the integrator's tolerance without the damper and the motor.
    let e = energy(&["--set", "c=0 [N*s/m]"]);
    assert_eq!(e.len(), 401);
    let e0 = e[0];
    let drift = e.iter().fold(0.0f64, |m, v| m.max((v - e0).abs()));
    assert!(drift < 1e-7 * e0.abs(), "drift {drift} of {e0}");
    // With the damper along the cord, the energy never rises (beyond the same tolerance) and
    // ends lower.
    let e = energy(&[]);
    assert!(
        e.windows(2).all(|w| w[1] <= w[0] + 1e-7 * e0.abs()),
        "{e:?}"
    );
    assert!(e[400] < e[0] - 0.1, "{} then {}", e[0], e[400]);
}

#[test]
fn the_linked_quarter_car_rests_on_a_tyre_force_equal_to_its_weight() {
    // The slider carries the chassis vertically, so its constraint pushes only sideways: at
    // rest the tyre alone holds up the chassis, the arm and the wheel, (300 + 8 + 40) kg·g.
    let o = sulky(&[
        "simulate",
        "models/examples/quarter-car-link.yaml",
        "--from",
        "equilibrium",
        "--set",
        "h=0 [m]",
        "--t-end",
        "0.5",
        "--output-step",
        "0.25",
        "--column",
        "force(tyre)",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let weight = 348.0 * 9.80665;
    for f in last_column(&stdout(&o)) {
        assert!(
            (f + weight).abs() < 1e-6 * weight,
            "{f} against {}",
            -weight
        );
    }
    // Its equations name the bodies' coordinates and its modes come from the equilibrium.
    let o = sulky(&["modes", "models/examples/quarter-car-link.yaml"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains("linearised about the static equilibrium"),
        "{text}"
    );
    assert!(text.contains("stable"), "{text}");
}

#[test]
fn check_warns_when_the_ends_of_a_spring_along_its_line_meet_at_the_start() {
    // A damper, or a spring with a free length, acts along the line between its ends: where
    // they meet that line has no direction (the equations divide by the length). A spring
    // without a free length is smooth there and is not mentioned.
    let file = crate::common::model_file(
        "planar-meeting-ends",
        "meet.yaml",
        "sulky: 1\nparameters:\n  k: 100 [N/m]\n  L0: 0.5 [m]\n  c: 1 [N*s/m]\n  m: 1 [kg]\n\
         coordinates: {x: {unit: m, initial: 0}, y: {unit: m, initial: 0}}\ncomponents:\n  \
         - {type: mass, at: {x: x, y: y}, value: m}\n  \
         - {type: spring, name: free, between: [{x: x, y: y}, 0], stiffness: k, length: L0}\n  \
         - {type: spring, name: smooth, between: [{x: x, y: y}, 0], stiffness: k}\n  \
         - {type: damper, name: drag, between: [{x: x, y: y}, 0], coefficient: c}\n",
    );
    let o = sulky(&["check", &file]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("the ends of `free` (`{x: x, y: y}` and `0`) meet at the initial state"),
        "{err}"
    );
    assert!(err.contains("the ends of `drag`"), "{err}");
    assert!(!err.contains("the ends of `smooth`"), "{err}");
    // Simulating from there says which expression has no value, not a silent NaN.
    let o = sulky(&["simulate", &file, "--t-end", "1"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("division by zero"), "{}", stderr(&o));
}

#[test]
fn check_judges_a_nonlinear_tree_at_its_equilibrium_where_k_is_symmetric() {
    // Linearised at the initial state (th1 = 1, th2 = 0.5, not at rest) the accelerations'
    // terms make K asymmetric, which check used to report as a sign of hand-written
    // equations; at the equilibrium, where `modes` looks too, an energy model's K is symmetric.
    for model in [
        "models/examples/double-pendulum-tree.yaml",
        "models/examples/cart-pendulum.yaml",
    ] {
        let o = sulky(&["check", model]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(
            !stderr(&o).contains("not symmetric"),
            "{model}: {}",
            stderr(&o)
        );
        assert!(stdout(&o).contains("0 warnings"), "{model}: {}", stdout(&o));
    }
}

#[test]
fn simulate_ends_steps_on_contact_and_says_so_unless_told_to_step_across() {
    let model = "models/examples/bouncing-mass.yaml";
    let o = sulky(&["simulate", model, "--t-end", "1"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("note: dopri5 ended 2 steps on a switch of the equations (2 at x = 0)"),
        "{}",
        stderr(&o)
    );
    // Touch-down at sqrt(2h/g) is an output row, on the floor.
    let t1 = (2.0f64 / 9.81).sqrt();
    let rows = rows(&stdout(&o));
    assert!(
        rows.iter()
            .any(|r| (r[0] - t1).abs() < 1e-9 && r[1].abs() < 1e-9),
        "no row at {t1}"
    );
    let o = sulky(&["simulate", model, "--t-end", "1", "--step-across-switches"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(!stderr(&o).contains("switch"), "{}", stderr(&o));
}

#[test]
fn a_friction_that_would_stick_stops_the_run_with_the_fix() {
    let model = crate::common::model_file(
        "sticking",
        "friction.yaml",
        "sulky: 1\nname: friction\nunits: none\nparameters:\n  k: 100\n  F: 5\ncoordinates:\n  x:\n    initial: 0.2\ncomponents:\n  - {type: mass, coordinate: x, value: 1}\n  - {type: spring, between: [x, 0], stiffness: k}\n  - {type: force, at: x, value: \"-F*sign(x')\"}\n",
    );
    let o = sulky(&["simulate", &model, "--t-end", "1", "--method", "dopri5"]);
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        // Where it sticks, π/5 = 0.6283185307, to the default tolerances' accuracy.
        e.contains("error: the equations switch back and forth at x' = 0 from t = 0.628318"),
        "{e}"
    );
    assert!(e.contains("tanh(v/v0)") && e.contains("incomplete"), "{e}");
}

#[test]
fn a_car_rolling_over_a_tabulated_road_keeps_its_energy_and_stops_at_the_road_s_end() {
    // Undamped, the road's profile is a fixed landscape for the tyre spring: T + V is constant
    // while the bump lifts the wheel and slows the car.
    let model = "models/examples/road-profile.yaml";
    let o = sulky(&[
        "simulate",
        model,
        "--set",
        "cs=0 [N*s/m]",
        "--column",
        "kinetic + potential",
        "--output-step",
        "0.01",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let energy = last_column(&stdout(&o));
    let (lo, hi) = energy
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &e| {
            (a.min(e), b.max(e))
        });
    // ½·(M + mw)·V² = 14,250 J at the start.
    assert!((energy[0] - 14_250.0).abs() < 1e-6, "{}", energy[0]);
    assert!(hi - lo < 1e-8 * hi, "{lo} .. {hi}");
    // The wheel was lifted: the bump is 5 cm.
    let rows = rows(&stdout(&o));
    let lift = rows.iter().map(|r| r[3]).fold(0.0, f64::max);
    assert!(lift > 0.04, "{lift}");
    // Past the last sample (60 m) the road has no height: stopped, saying where.
    let o = sulky(&["simulate", model, "--t-end", "10"]);
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("`road_table` is tabulated from 0 to 60, not at 60.0"),
        "{}",
        stderr(&o)
    );
}
