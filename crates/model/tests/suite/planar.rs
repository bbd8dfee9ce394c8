//! `bodies:` and points in the plane: a valid tree loads as written, and every mistake in one
//! is reported where it was made, with the fix.
use crate::common::{fails, ok};

use sulky_model::{ComponentKind, Frame, Joint};

const TREE: &str = "sulky: 1
parameters:
  m: 2 [kg]
  l: 0.5 [m]
coordinates:
  x: {unit: m}
  theta: {unit: rad}
bodies:
  rod:
    parent: cart
    joint: {type: hinge, coordinate: theta}
    mass: m
    com: [0, -l]
    points: {tip: [0, -l]}
  cart:
    joint: {type: slider, coordinate: x}
    mass: m
components:
  - {type: gravity, g: \"9.81 [m/s^2]\"}
  - {type: spring, name: tether, between: [cart.origin, 0], stiffness: \"40 [N/m]\"}
";

/// Asserts that a diagnostic on `line` says `message` (and, like every one, has a help line).
#[track_caller]
fn says(rendered: &str, line: usize, message: &str) {
    let at = format!("model.yaml:{line}:");
    assert!(
        rendered
            .split("\n\n")
            .any(|b| b.contains(&at) && b.contains(message)),
        "expected `{message}` on line {line} in:\n{rendered}"
    );
}

fn mutated(from: &str, to: &str) -> String {
    assert!(TREE.contains(from), "{from}");
    fails(&TREE.replacen(from, to, 1))
}

#[test]
fn a_tree_is_ordered_parents_first_and_each_body_is_a_component() {
    let m = ok(TREE);
    let names: Vec<&str> = m.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["cart", "rod"], "the cart is the rod's parent");
    assert_eq!(m.bodies[1].parent, Frame::Body(0));
    assert!(matches!(m.bodies[0].joint, Joint::Slider { .. }));
    assert!(matches!(&m.bodies[1].joint, Joint::Hinge { angle, .. } if angle.text == "theta"));
    let bodies: Vec<(&str, &str)> = m
        .components
        .iter()
        .filter(|c| matches!(c.kind, ComponentKind::Body { .. }))
        .map(|c| (c.name.as_str(), c.path.as_str()))
        .collect();
    assert_eq!(bodies, [("cart", "bodies.cart"), ("rod", "bodies.rod")]);
    let Some(ComponentKind::PlanarSpring { between, .. }) = m
        .components
        .iter()
        .find(|c| c.name == "tether")
        .map(|c| &c.kind)
    else {
        panic!("the tether is a spring in the plane");
    };
    assert_eq!(between[0].frame, Frame::Body(0));
    assert_eq!(
        between[1].frame,
        Frame::Ground,
        "`0` is the ground's origin"
    );
    // Bodies alone are a formulation.
    let alone = TREE.split("components:").next().unwrap();
    assert_eq!(ok(alone).bodies.len(), 2);
}

#[test]
fn a_parent_that_is_not_a_body_is_named_with_a_suggestion() {
    let r = mutated("parent: cart", "parent: crat");
    says(&r, 10, "there is no body `crat` to join `rod` to");
    assert!(r.contains("did you mean `cart`?"), "{r}");
}

#[test]
fn a_loop_of_parents_is_refused_with_the_way_to_close_a_loop() {
    let r = mutated(
        "    joint: {type: slider, coordinate: x}",
        "    parent: rod\n    joint: {type: slider, coordinate: x}",
    );
    assert!(
        r.contains("lead back to themselves, never to `ground`"),
        "{r}"
    );
    assert!(r.contains("stiff spring"), "{r}");
}

#[test]
fn unknown_points_joint_types_and_names_are_located() {
    let r = fails(&format!(
        "{TREE}  - {{type: mass, at: rod.tpi, value: m}}\n"
    ));
    says(&r, 21, "body `rod` has no point `tpi`");
    assert!(r.contains("did you mean `rod.tip`?"), "{r}");
    let r = fails(&format!(
        "{TREE}  - {{type: mass, at: arm.tip, value: m}}\n"
    ));
    says(&r, 21, "there is no body `arm`");
    let r = mutated("type: hinge", "type: hing");
    says(&r, 11, "unknown joint type `hing`");
    assert!(r.contains("did you mean `hinge`?"), "{r}");
    let r = mutated("  cart:\n", "  ground:\n");
    says(&r, 15, "`ground` cannot be a body's name");
    let r = mutated("  cart:\n", "  m:\n");
    says(&r, 15, "the name `m` is already used (line 3)");
}

#[test]
fn a_hinge_on_a_length_coordinate_asks_for_radians() {
    let r = mutated("theta: {unit: rad}", "theta: {unit: m}");
    says(
        &r,
        11,
        "the angle of the hinge of body `rod` must be an angle, found length",
    );
    assert!(r.contains("declare `theta` with `unit: rad`"), "{r}");
}

#[test]
fn values_of_the_wrong_size_or_sign_are_refused() {
    says(
        &mutated("com: [0, -l]", "com: [0]"),
        13,
        "takes two coordinates, x and y, found 1",
    );
    says(
        &mutated("    mass: m\n    com", "    mass: -m\n    com"),
        12,
        "the mass of body `rod` cannot be negative",
    );
    says(
        &mutated(
            "type: slider, coordinate: x",
            "type: slider, axis: [0, 0], coordinate: x",
        ),
        16,
        "the axis of the slider of body `cart` is zero: it has no direction",
    );
    says(
        &mutated("com: [0, -l]", "com: [0, \"2 [kg]\"]"),
        13,
        "a coordinate of a point must be length (m), found mass",
    );
}

#[test]
fn components_that_mix_a_line_and_the_plane_say_how_to_write_them() {
    let r = fails(&format!(
        "{TREE}  - {{type: spring, between: [rod.tip, x], stiffness: \"1 [N/m]\"}}\n"
    ));
    says(
        &r,
        21,
        "joins a point in the plane to `x`, a position on a line",
    );
    let r = fails(&format!(
        "{TREE}  - {{type: spring, between: [x, 0], stiffness: \"1 [N/m]\", length: l}}\n"
    ));
    says(
        &r,
        21,
        "a spring between positions on a line has no free length",
    );
    let r = fails(&format!(
        "{TREE}  - {{type: force, at: rod.tip, value: \"3 [N]\"}}\n"
    ));
    says(
        &r,
        21,
        "a force at the point `rod.tip` in the plane has two components",
    );
    let r = fails(&format!(
        "{TREE}  - {{type: force, at: x, value: [1, 0]}}\n"
    ));
    says(&r, 21, "a force there has one value and no frame");
    let r = fails(&format!(
        "{TREE}  - {{type: torque, body: ground, value: \"1 [N*m]\"}}\n"
    ));
    says(&r, 21, "a torque acts on a body, not on the ground");
    let r = fails(&format!(
        "{TREE}  - {{type: spring, between: [rod.tip, rod.tip], stiffness: \"1 [N/m]\"}}\n"
    ));
    says(&r, 21, "connects `rod.tip` to itself");
    let r = fails(&format!(
        "{TREE}  - {{type: gravity, g: \"9.81 [m/s^2]\", masses: [rood]}}\n"
    ));
    says(
        &r,
        21,
        "`rood` is not the name of a mass component or a body",
    );
}
