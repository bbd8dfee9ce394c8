//! Bodies, joints and points in the plane against closed forms and the hand-written models
//! they replace (the SymPy comparison of whole trees is `sympy_golden`).

use sulky_mech::{Equations, compare, derive};

fn text(src: &str) -> Equations {
    let model = sulky_model::load_str(src, "inline.yaml", &[]).unwrap_or_else(|e| panic!("{e}"));
    derive(&model).unwrap_or_else(|d| panic!("{}", model.source.render(&d)))
}

fn file(name: &str) -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../models/examples")
        .join(name);
    std::fs::read_to_string(path).unwrap()
}

/// M, the static residual r(q, 0, 0) and K at the coordinates `at` (rates zero).
fn at(eq: &mut Equations, point: &[(&str, f64)]) -> (Vec<Vec<f64>>, Vec<f64>, Vec<Vec<f64>>) {
    let point: Vec<(String, f64)> = point.iter().map(|(n, v)| (n.to_string(), *v)).collect();
    let lin = eq.linearise(&point).unwrap();
    (
        crate::rows(&lin.matrices.m),
        lin.static_residual,
        crate::rows(&lin.matrices.k),
    )
}

fn close(a: f64, b: f64, tol: f64) {
    assert!((a - b).abs() <= tol * b.abs().max(1.0), "{a} against {b}");
}

#[test]
fn trees_of_point_masses_equal_the_hand_written_lagrangians() {
    // The rod made a point bob at its end: the cart-pendulum of `lagrangian:` exactly.
    let tree = file("cart-pendulum-tree.yaml")
        .replace("inertia: m*l^2/12", "inertia: \"0 [kg*m^2]\"")
        .replace("com: [0, -l/2]", "com: [0, -l]");
    let r = compare(&mut text(&tree), &mut text(&file("cart-pendulum.yaml"))).unwrap();
    assert!(r.equivalent && r.max_difference < 1e-13, "{r:?}");

    // Two point masses on massless rods, the lower hinge relative (th2 - th1), no cord or
    // motor: the double pendulum written by hand with absolute angles.
    let double = "sulky: 1\nparameters: {m1: \"1 [kg]\", m2: \"1 [kg]\", l1: \"1 [m]\", l2: \"1 [m]\", g: \"9.80665 [m/s^2]\"}\n\
        coordinates:\n  th1: {unit: rad, initial: 1}\n  th2: {unit: rad, initial: 0.5}\n\
        bodies:\n  upper: {joint: {type: hinge, coordinate: th1}, mass: m1, com: [0, -l1]}\n  \
        lower: {parent: upper, joint: {type: hinge, at: [0, -l1], coordinate: th2 - th1}, mass: m2, com: [0, -l2]}\n\
        components:\n  - {type: gravity, g: g}\n";
    let r = compare(&mut text(double), &mut text(&file("double-pendulum.yaml"))).unwrap();
    assert!(r.equivalent && r.max_difference < 1e-13, "{r:?}");
}

#[test]
fn a_compound_pendulum_swings_at_its_closed_form() {
    // A uniform rod on a hinge: ω² = m·g·(l/2) / (m·l²/12 + m·(l/2)²) = 3g/(2l).
    let mut eq = text(
        "sulky: 1\nparameters: {m: \"3 [kg]\", l: \"0.7 [m]\", g: \"9.81 [m/s^2]\"}\n\
         coordinates: {theta: {unit: rad}}\n\
         bodies:\n  rod: {joint: {type: hinge, at: [\"0.2 [m]\", \"1 [m]\"], coordinate: theta}, mass: m, inertia: m*l^2/12, com: [0, -l/2]}\n\
         components:\n  - {type: gravity, g: g}\n",
    );
    let (m, r, k) = at(&mut eq, &[("theta", 0.0)]);
    let (mass, length, g) = (3.0, 0.7, 9.81);
    close(m[0][0], mass * length * length / 3.0, 1e-14);
    close(k[0][0] / m[0][0], 3.0 * g / (2.0 * length), 1e-13);
    assert!(r[0].abs() < 1e-14);
    // At 0.5 rad gravity's moment is m·g·(l/2)·sin θ.
    let (_, r, _) = at(&mut eq, &[("theta", 0.5)]);
    close(r[0], mass * g * length / 2.0 * 0.5f64.sin(), 1e-14);
}

#[test]
fn a_free_body_falls_and_keeps_turning() {
    let mut eq = text(
        "sulky: 1\nparameters: {m: \"2 [kg]\", I: \"0.3 [kg*m^2]\", g: \"9.81 [m/s^2]\"}\n\
         coordinates: {x: {unit: m}, y: {unit: m}, phi: {unit: rad}}\n\
         bodies:\n  puck: {joint: {type: free, at: [\"1 [m]\", \"2 [m]\"], coordinates: [x, y, phi]}, mass: m, inertia: I, com: [\"0.1 [m]\", 0]}\n\
         components:\n  - {type: gravity, g: g, direction: [0, -1]}\n",
    );
    // The centre of mass is off the frame's origin, so M couples the travel and the turn.
    let (m, r, _) = at(&mut eq, &[("phi", 0.0)]);
    let want = [
        [2.0, 0.0, 0.0],
        [0.0, 2.0, 0.2],
        [0.0, 0.2, 0.3 + 2.0 * 0.01],
    ];
    for i in 0..3 {
        for j in 0..3 {
            close(m[i][j], want[i][j], 1e-14);
        }
    }
    // Gravity on the centre: m·g on y and its moment m·g·0.1·cos φ on φ.
    close(r[0], 0.0, 1e-14);
    close(r[1], 2.0 * 9.81, 1e-14);
    close(r[2], 2.0 * 9.81 * 0.1, 1e-14);
}

#[test]
fn forces_in_a_body_frame_turn_with_it() {
    // F = [0, 5] N at [l, 0] of a hinged arm: written in the arm's frame it is a follower
    // force whose moment is F·l at every angle; in the ground's frame its moment is F·l·cos θ.
    let model = |frame: &str| {
        format!(
            "sulky: 1\nparameters: {{l: \"0.4 [m]\"}}\ncoordinates: {{theta: {{unit: rad}}}}\n\
             bodies:\n  arm: {{joint: {{type: hinge, coordinate: theta}}, mass: \"1 [kg]\", points: {{end: [l, 0]}}}}\n\
             components:\n  - {{type: force, at: arm.end, value: [0, \"5 [N]\"]{frame}}}\n"
        )
    };
    let mut follower = text(&model(", frame: arm"));
    let mut fixed = text(&model(""));
    for theta in [0.0, 0.7, 2.5] {
        let (_, r, _) = at(&mut follower, &[("theta", theta)]);
        close(r[0], -5.0 * 0.4, 1e-14);
        let (_, r, _) = at(&mut fixed, &[("theta", theta)]);
        close(r[0], -5.0 * 0.4 * theta.cos(), 1e-14);
    }
    // A torque does work through the body's angle only.
    let mut torque = text(
        "sulky: 1\ncoordinates: {theta: {unit: rad}, s: {unit: m}}\n\
         bodies:\n  sled: {joint: {type: slider, coordinate: s}, mass: \"1 [kg]\"}\n  \
         arm: {parent: sled, joint: {type: hinge, coordinate: theta}, mass: \"1 [kg]\", inertia: \"0.1 [kg*m^2]\"}\n\
         components:\n  - {type: torque, body: arm, value: \"3 [N*m]\"}\n  - {type: torque, body: sled, value: \"7 [N*m]\"}\n",
    );
    let (_, r, _) = at(&mut torque, &[]);
    close(r[0], -3.0, 1e-15);
    close(r[1], 0.0, 1e-15);
}

#[test]
fn sliders_travel_along_their_normalised_axis_and_fixed_joints_carry_their_bodies() {
    // Axis [3, 4] is the unit direction (0.6, 0.8): T = ½·m·s'², V = m·g·0.8·s.
    let mut eq = text(
        "sulky: 1\ncoordinates: {s: {unit: m}}\n\
         bodies:\n  block: {joint: {type: slider, axis: [3, 4], coordinate: s}, mass: \"2 [kg]\"}\n\
         components:\n  - {type: gravity, g: \"10 [m/s^2]\"}\n",
    );
    let (m, r, _) = at(&mut eq, &[]);
    close(m[0][0], 2.0, 1e-15);
    close(r[0], 2.0 * 10.0 * 0.8, 1e-15);

    // A hub fixed at [l, 0] of a hinged arm and turned by α, its centre d along its own x:
    // the hub's centre is at l + d·(cos α, sin α) in the arm's frame.
    let mut eq = text(
        "sulky: 1\nparameters: {l: \"0.5 [m]\", d: \"0.2 [m]\", alpha: 0.3}\ncoordinates: {theta: {unit: rad}}\n\
         bodies:\n  arm: {joint: {type: hinge, coordinate: theta}, mass: \"1 [kg]\", inertia: \"0.02 [kg*m^2]\", com: [\"0.25 [m]\", 0]}\n  \
         hub: {parent: arm, joint: {type: fixed, at: [l, 0], angle: alpha}, mass: \"3 [kg]\", inertia: \"0.01 [kg*m^2]\", com: [d, 0]}\n",
    );
    let (m, _, _) = at(&mut eq, &[]);
    let (l, d, a) = (0.5f64, 0.2f64, 0.3f64);
    let r2 = (l + d * a.cos()).powi(2) + (d * a.sin()).powi(2);
    close(m[0][0], 1.0 * 0.25 * 0.25 + 0.02 + 3.0 * r2 + 0.01, 1e-14);
}

#[test]
fn springs_in_the_plane_pull_along_the_line_between_their_ends() {
    // A mass on two springs from points (±a, 0), free length L0: at the centre the lateral
    // stiffness is 2k(1 − L0/a) (the geometric stiffness of a pre-tensioned string) and the
    // axial one 2k; with L0 = 0 the energy is ½k|p − q|², stiffness 2k both ways.
    let model = |length: &str| {
        text(&format!(
            "sulky: 1\nparameters: {{k: \"100 [N/m]\", a: \"0.5 [m]\"}}\n\
             coordinates: {{x: {{unit: m}}, y: {{unit: m}}}}\n\
             components:\n  - {{type: mass, at: {{x: x, y: y}}, value: \"2 [kg]\"}}\n  \
             - {{type: spring, between: [{{x: x, y: y}}, {{x: -a, y: 0}}], stiffness: k{length}}}\n  \
             - {{type: spring, between: [{{x: x, y: y}}, {{x: a, y: 0}}], stiffness: k{length}}}\n"
        ))
    };
    let (m, r, k) = at(&mut model(", length: \"0.3 [m]\""), &[]);
    close(m[0][0], 2.0, 1e-15);
    close(k[0][0], 200.0, 1e-14);
    close(k[1][1], 200.0 * (1.0 - 0.3 / 0.5), 1e-14);
    assert!(r.iter().all(|v| v.abs() < 1e-14), "{r:?}");
    let (_, _, k) = at(&mut model(""), &[]);
    close(k[0][0], 200.0, 1e-14);
    close(k[1][1], 200.0, 1e-14);
}

#[test]
fn the_planar_bounce_pitch_model_linearises_to_the_lumped_one() {
    // A body heaving (z) and pitching (theta) on a front and a rear spring-damper, k1·a = k2·b
    // so that it rests level under gravity. In the plane the springs act vertically between
    // body points and the ground, stretch z + a·sin θ; the lumped model writes z + a·θ. At the
    // equilibrium (θ = 0, z = −m·g/(k1 + k2)) their linearisations agree: M, C and K.
    let head = "sulky: 1\nparameters:\n  m: 300 [kg]\n  I: 420 [kg*m^2]\n  a: 1.2 [m]\n  b: 1.5 [m]\n  \
        k1: 25000 [N/m]\n  k2: 20000 [N/m]\n  c1: 1500 [N*s/m]\n  c2: 1800 [N*s/m]\n  g: 9.80665 [m/s^2]\n\
        coordinates: {z: {unit: m}, theta: {unit: rad}}\n";
    let planar = format!(
        "{head}bodies:\n  body: {{joint: {{type: hinge, coordinate: theta}}, parent: heave, mass: m, inertia: I, \
         points: {{front: [a, 0], rear: [-b, 0]}}}}\n  \
         heave: {{joint: {{type: slider, axis: [0, 1], coordinate: z}}, mass: 0}}\n\
         components:\n  \
         - {{type: spring, between: [body.front, {{x: a, y: 0}}], along: [0, 1], stiffness: k1}}\n  \
         - {{type: spring, between: [body.rear, {{x: -b, y: 0}}], along: [0, 1], stiffness: k2}}\n  \
         - {{type: damper, between: [body.front, {{x: a, y: 0}}], along: [0, 1], coefficient: c1}}\n  \
         - {{type: damper, between: [body.rear, {{x: -b, y: 0}}], along: [0, 1], coefficient: c2}}\n  \
         - {{type: gravity, g: g}}\n"
    );
    let lumped = format!(
        "{head}components:\n  - {{type: mass, name: body, coordinate: z, value: m}}\n  \
         - {{type: inertia, coordinate: theta, value: I}}\n  \
         - {{type: spring, between: [z + a*theta, 0], stiffness: k1}}\n  \
         - {{type: spring, between: [z - b*theta, 0], stiffness: k2}}\n  \
         - {{type: damper, between: [z + a*theta, 0], coefficient: c1}}\n  \
         - {{type: damper, between: [z - b*theta, 0], coefficient: c2}}\n  \
         - {{type: gravity, g: g, masses: [body]}}\n"
    );
    let rest = -300.0 * 9.80665 / 45000.0;
    let point = [("z", rest), ("theta", 0.0)];
    let linear = |src: &str| {
        let mut eq = text(src);
        let point: Vec<(String, f64)> = point.iter().map(|(n, v)| (n.to_string(), *v)).collect();
        let lin = eq.linearise(&point).unwrap();
        assert!(
            lin.static_residual.iter().all(|r| r.abs() < 1e-9),
            "{:?}",
            lin.static_residual
        );
        [&lin.matrices.m, &lin.matrices.c, &lin.matrices.k].map(crate::rows)
    };
    let (p, l) = (linear(&planar), linear(&lumped));
    for (which, (p, l)) in ["M", "C", "K"].iter().zip(p.iter().zip(&l)) {
        for i in 0..2 {
            for j in 0..2 {
                assert!(
                    (p[i][j] - l[i][j]).abs() <= 1e-12 * l[i][j].abs().max(1.0),
                    "{which}[{i}][{j}]: planar {} lumped {}",
                    p[i][j],
                    l[i][j]
                );
            }
        }
    }
}
