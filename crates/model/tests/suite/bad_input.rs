//! Every class of bad input gets a diagnostic at the right line and column, naming the YAML
//! path, with a help line (checked by `common::fails`).
use crate::common;

use common::{BASE, fails, fails_with, has, ok};

const MASS: &str = "components:\n  - {type: mass, coordinate: x, value: m}\n";

#[test]
fn empty_file() {
    has(&fails("\n"), "1:1", "the model file is empty");
}

#[test]
fn yaml_syntax_error_with_brackets_in_a_flow_map() {
    let r = fails(&format!(
        "{BASE}components:\n  - {{type: mass, coordinate: x, value: 2 [kg]}}\n"
    ));
    has(&r, "8:42", "not valid YAML");
    assert!(r.contains("quote the expression"), "{r}");
}

#[test]
fn yaml_syntax_error_bad_indentation() {
    has(
        &fails("sulky: 1\nparameters:\n  m: 1\n k: 2\n"),
        "4:2",
        "not valid YAML",
    );
}

#[test]
fn missing_version() {
    let r = fails(&format!("{}{MASS}", &BASE["sulky: 1\n".len()..]));
    has(&r, "1:1", "the file is missing the key `sulky`");
}

#[test]
fn unsupported_version() {
    has(
        &fails(&format!("sulky: 2{}{MASS}", &BASE["sulky: 1".len()..])),
        "1:8",
        "unsupported format version `2`",
    );
}

#[test]
fn unknown_top_level_key_suggests() {
    let r = fails(&format!(
        "{BASE}componets:\n  - {{type: mass, coordinate: x, value: m}}\n"
    ));
    has(&r, "7:1", "unknown key `componets`");
    assert!(r.contains("did you mean `components`?"), "{r}");
}

#[test]
fn unknown_component_key_suggests() {
    let r = fails(&format!(
        "{BASE}components:\n  - {{type: mass, coordinate: x, valeu: m}}\n"
    ));
    has(&r, "8:33", "unknown key `valeu` in `components[0]`");
    assert!(r.contains("did you mean `value`?"), "{r}");
    has(&r, "8:5", "`components[0]` is missing the key `value`");
}

#[test]
fn unknown_component_type_suggests() {
    let r = fails(&format!(
        "{BASE}components:\n  - {{type: sprign, between: [x, 0], stiffness: k}}\n"
    ));
    has(&r, "8:12", "unknown component type `sprign`");
    assert!(r.contains("did you mean `spring`?"), "{r}");
}

#[test]
fn spring_without_stiffness_or_potential() {
    has(
        &fails(&format!(
            "{BASE}components:\n  - {{type: spring, between: [x, 0]}}\n"
        )),
        "8:5",
        "needs `stiffness` or `potential`",
    );
}

#[test]
fn wrong_yaml_types() {
    has(
        &fails(&format!("{BASE}components: 5\n")),
        "7:13",
        "`components` must be a list, found a number",
    );
    let r = fails(&format!(
        "sulky: 1\nparameters: [1, 2]\ncoordinates:\n  x: {{}}\n{MASS}"
    ));
    has(&r, "2:13", "`parameters` must be a map");
    let r = fails(&format!(
        "{BASE}components:\n  - {{type: mass, coordinate: x, value: [1]}}\n"
    ));
    has(
        &r,
        "8:40",
        "`components[0].value` must be an expression, found a list",
    );
}

#[test]
fn duplicate_keys() {
    let r = fails(&format!(
        "sulky: 1\nparameters:\n  m: 1 [kg]\n  m: 2 [kg]\ncoordinates:\n  x: {{}}\n{MASS}"
    ));
    has(
        &r,
        "4:3",
        "duplicate key `m` in `parameters` (first given on line 3)",
    );
    let r = fails(&format!(
        "{BASE}components:\n  - {{type: mass, value: m, coordinate: x, value: m}}\n"
    ));
    has(&r, "8:43", "duplicate key `value`");
}

#[test]
fn duplicate_names_across_sections() {
    let r = fails(&format!("{BASE}inputs:\n  k: sin(t)\n{MASS}"));
    has(&r, "8:3", "the name `k` is already declared (line 4)");
    let r = fails(&format!(
        "{BASE}components:\n  - {{type: mass, name: x, coordinate: x, value: m}}\n"
    ));
    has(&r, "8:24", "the name `x` is already used (line 6)");
}

#[test]
fn reserved_names() {
    let r = fails(
        "sulky: 1\nparameters:\n  sin: 1\ncoordinates:\n  t: {}\n  x: {}\ncomponents:\n  - {type: mass, name: stretch, coordinate: x, value: \"1 [kg]\"}\n",
    );
    has(&r, "3:3", "`sin` is reserved");
    has(&r, "5:3", "`t` is reserved");
    has(&r, "8:24", "`stretch` cannot be a component name");
}

#[test]
fn expression_syntax_errors_point_into_the_file() {
    let r = fails(&format!(
        "{BASE}inputs:\n  u: 2 * * t\n  v: \"3 + + \"\n{MASS}"
    ));
    has(&r, "8:10", "inputs.u");
    has(&r, "9:13", "inputs.v");
}

#[test]
fn unknown_identifier_suggests() {
    let r = fails(&format!(
        "{BASE}components:\n  - {{type: mass, coordinate: x, value: mm}}\n"
    ));
    has(&r, "8:40", "unknown name `mm`");
    assert!(r.contains("did you mean `m`?"), "{r}");
}

#[test]
fn names_used_where_they_are_not_allowed() {
    let r = fails(
        "sulky: 1\nparameters:\n  a: 2*x\ncoordinates:\n  x: {}\ninputs:\n  u: x + t\ncomponents:\n  - {type: mass, coordinate: x, value: \"1 [kg]\"}\n",
    );
    has(&r, "3:8", "the coordinate `x` cannot be used here");
    has(&r, "7:6", "the coordinate `x` cannot be used here");
}

#[test]
fn family_indices() {
    let yaml = "sulky: 1\ncoordinates:\n  x: {count: 3}\n  y: {}\ncomponents:\n  - type: spring\n    between:\n      - x[0]\n      - x[4]\n    stiffness: 1 [N/m]\n  - {type: mass, at: x, value: \"1 [kg]\"}\n  - type: mass\n    at: y[1]\n    value: 1 [kg]\n";
    let r = fails(yaml);
    has(
        &r,
        "8:11",
        "index 0 is out of range for `x`, which has members 1 to 3",
    );
    has(&r, "9:11", "index 4 is out of range");
    has(
        &r,
        "11:22",
        "`x` is a family of 3 coordinates and needs an index",
    );
    has(&r, "13:11", "`y` is not a family and takes no index");
}

#[test]
fn cyclic_parameters_print_the_cycle() {
    let r = fails(&format!(
        "sulky: 1\nparameters:\n  a: b + 1\n  b: 2*a\n  m: 1 [kg]\ncoordinates:\n  x: {{}}\n{MASS}"
    ));
    has(
        &r,
        "3:6",
        "parameters depend on each other in a cycle: a → b → a",
    );
}

#[test]
fn units_none_rejects_quantities() {
    let r = fails(
        "sulky: 1\nunits: none\nparameters:\n  m: 2 [kg]\ncoordinates:\n  x: {}\ncomponents:\n  - {type: mass, coordinate: x, value: m}\n",
    );
    has(&r, "4:8", "units: none takes plain numbers");
}

#[test]
fn evaluation_errors() {
    let r = fails(
        &format!("{BASE}  r: sqrt(0 - 1)\n  d: 1/(k - k)\n{MASS}")
            .replacen("coordinates:\n  x: {unit: m}\n  r", "  r", 1)
            .replacen(
                "  d: 1/(k - k)\n",
                "  d: 1/(k - k)\ncoordinates:\n  x: {unit: m}\n",
                1,
            ),
    );
    has(&r, "5:6", "sqrt of a negative");
    has(&r, "6:8", "division by zero");
}

#[test]
fn non_positive_mass_and_radius() {
    let r = fails(&format!(
        "{BASE}components:\n  - {{type: mass, coordinate: x, value: -m}}\n  - {{type: wheel, coordinate: x, radius: \"0 [m]\", inertia: \"1 [kg*m^2]\"}}\n"
    ));
    has(&r, "8:40", "the mass of mass `mass[0]` must be positive");
    has(
        &r,
        "9:43",
        "the radius of wheel `wheel[1]` must be positive",
    );
}

#[test]
fn spring_between_a_point_and_itself() {
    let r = fails(&format!(
        "{BASE}{MASS}  - {{type: spring, between: [x, x], stiffness: k}}\n  - {{type: damper, between: [0, 0], coefficient: \"1 [N*s/m]\"}}\n"
    ));
    has(&r, "9:33", "this spring connects `x` to itself");
    has(&r, "10:33", "this damper connects `0` to itself");
}

#[test]
fn negative_stiffness_is_a_warning() {
    let m = ok(&format!(
        "{BASE}{MASS}  - {{type: spring, name: arm, between: [x, 0], stiffness: -k}}\n"
    ));
    assert_eq!(m.warnings.len(), 1);
    let r = m
        .source
        .render(&sulky_expr::Diagnostics(m.warnings.clone()));
    has(&r, "9:59", "the stiffness of spring `arm` is negative");
    assert!(r.starts_with("warning:"), "{r}");
}

#[test]
fn a_loop_warns_once_for_all_its_members() {
    // Every member of the loop has the same `-k`: one warning, counting the others, not
    // one per member. A warning at another place stays its own.
    let m = ok(
        "sulky: 1\nparameters:\n  m: 1 [kg]\n  k: 10 [N/m]\ncoordinates:\n  x: {count: 5}\ncomponents:\n  - {type: mass, for: i in 1..5, at: \"x[i]\", value: m}\n  - {type: spring, name: link, for: i in 1..4, between: [\"x[i]\", \"x[i+1]\"], stiffness: -k}\n  - {type: spring, name: end, for: i in 1..1, between: [\"x[5]\", 0], stiffness: \"k*(i - 2)\"}\n",
    );
    let messages: Vec<&str> = m.warnings.iter().map(|d| d.message.as_str()).collect();
    assert_eq!(
        messages,
        [
            "the stiffness of spring `link[1]` is negative (-10) (and in 3 more members of `link`)",
            "the stiffness of spring `end[1]` is negative (-10)",
        ],
        "{messages:?}"
    );
}

#[test]
fn warnings_come_with_errors() {
    let r = fails(&format!(
        "{BASE}{MASS}  - {{type: spring, between: [x, 0], stiffness: -k}}\n  - {{type: damper, between: [x, 0], coefficient: cc}}\n"
    ));
    has(&r, "9:48", "is negative");
    has(&r, "10:50", "unknown name `cc`");
}

#[test]
fn dimension_errors() {
    let r = fails(&format!(
        "{BASE}components:\n  - {{type: mass, coordinate: x, value: k}}\n  - {{type: spring, between: [x, 0], stiffness: \"1 [N]\"}}\n  - {{type: force, at: x, value: \"2 [lb]\"}}\n"
    ));
    has(
        &r,
        "8:40",
        "the mass of mass `mass[0]` must be mass (kg), found stiffness",
    );
    has(
        &r,
        "9:49",
        "the stiffness of spring `spring[1]` must be stiffness",
    );
    has(&r, "10:34", "the value of force `force[2]` must be force");
    assert!(r.contains("write `lbf` for pound-force"), "{r}");
}

#[test]
fn energy_dimensions_in_lagrangian_and_equations() {
    let r = fails(&format!(
        "{BASE}lagrangian:\n  kinetic: 1/2*m*x'\n  dissipation: 1/2*k*x^2\n  forces: {{x: m}}\n"
    ));
    has(&r, "8:12", "the kinetic energy T must be energy");
    has(&r, "9:16", "the dissipation function D must be power");
    has(&r, "10:15", "the generalised force on `x` must be force");
    let r = fails(&format!("{BASE}equations:\n  x: m*x'' = -k\n"));
    has(&r, "8:14", "the right side of the equation");
}

#[test]
fn equations_need_one_per_coordinate_and_a_known_one() {
    let r = fails(&format!("{BASE}  y: {{}}\nequations:\n  z: m*x'' = -k*x\n"));
    has(&r, "9:3", "`z` is not a coordinate");
    has(&r, "9:3", "no equation for the coordinate `x`");
}

#[test]
fn matrices_must_be_square() {
    let r = fails(&format!("{BASE}matrices:\n  M: [[m, 0]]\n"));
    has(
        &r,
        "8:7",
        "row 0 of `matrices.M` has 2 entries, but there are 1 coordinates",
    );
}

#[test]
fn formulations_do_not_mix() {
    let r = fails(&format!("{BASE}{MASS}equations:\n  x: m*x'' = -k*x\n"));
    has(
        &r,
        "9:1",
        "`equations` cannot be combined with `components`",
    );
}

#[test]
fn unknown_override_suggests() {
    let r = fails_with(&format!("{BASE}{MASS}"), &[("kk", "3 [N/m]")]);
    has(&r, "2:1", "`kk=3 [N/m]`: there is no parameter named `kk`");
    assert!(r.contains("did you mean `k=3 [N/m]`?"), "{r}");
    // The library speaks of the override, not of the flag that gave it.
    assert!(!r.contains("--set"), "{r}");
    let r = fails_with(&format!("{BASE}{MASS}"), &[("k", "3 * *")]);
    has(&r, "4:6", "in the value `3 * *` given for `k`");
}

#[test]
fn unknown_unit_of_a_coordinate() {
    let r = fails(&format!(
        "sulky: 1\nparameters:\n  m: 1 [kg]\ncoordinates:\n  x: {{unit: fot}}\n{MASS}"
    ));
    has(&r, "5:13", "fot");
    assert!(r.contains("`ft`"), "{r}");
}

#[test]
fn bad_for_loops() {
    let r = fails(&format!(
        "{BASE}components:\n  - {{type: mass, for: i in 1..nn, coordinate: x, value: m}}\n  - {{type: mass, for: t in 1..2, coordinate: x, value: m}}\n  - {{type: mass, for: i in 3..1, coordinate: x, value: m}}\n"
    ));
    has(&r, "8:31", "unknown name `nn`");
    has(&r, "9:23", "`t` cannot be a loop variable");
    has(&r, "10:28", "the loop runs over 3..1, which has 0 members");
}

#[test]
fn gravity_names_mass_components() {
    let r = fails(&format!(
        "{BASE}components:\n  - {{type: mass, name: body, coordinate: x, value: m}}\n  - {{type: gravity, g: \"9.81 [m/s^2]\", masses: [bdy]}}\n"
    ));
    has(&r, "9:49", "`bdy` is not the name of a mass component");
    assert!(r.contains("did you mean `body`?"), "{r}");
}

#[test]
fn plain_numbers_have_no_unit_under_si() {
    let r = fails(&format!(
        "{BASE}components:\n  - {{type: mass, coordinate: x, value: 2}}\n"
    ));
    has(
        &r,
        "8:40",
        "the mass of mass `mass[0]` must be mass (kg), found dimensionless",
    );
    assert!(r.contains("such as `2 [kg]`"), "{r}");
}

#[test]
fn unknown_unit_system_suggests() {
    let r = fails(&format!(
        "sulky: 1\nunits: sii{}{MASS}",
        &BASE["sulky: 1".len()..]
    ));
    has(&r, "2:8", "unknown unit system `sii`");
    assert!(r.contains("did you mean `si`?"), "{r}");
}

#[test]
fn matrices_do_not_mix_with_lagrangian() {
    let r = fails(&format!(
        "{BASE}lagrangian:\n  kinetic: 1/2*m*x'^2\nmatrices:\n  M: [[m]]\n"
    ));
    has(&r, "9:1", "`matrices` cannot be combined with `lagrangian`");
}

#[test]
fn overflow_in_a_parameter() {
    let r = fails(&format!(
        "sulky: 1\nparameters:\n  m: 1 [kg]\n  big: 1e300*1e300\ncoordinates:\n  x: {{}}\n{MASS}"
    ));
    has(&r, "4:8", "overflows");
}

#[test]
fn family_count_must_be_a_whole_number() {
    let r = fails(
        "sulky: 1\ncoordinates:\n  x: {count: 2.5}\n  y: {count: 0}\nmatrices:\n  M: [[1]]\n",
    );
    has(
        &r,
        "3:14",
        "a family's count must be a whole number from 1 to 1000000, found 2.5",
    );
    has(&r, "4:14", "found 0");
}

#[test]
fn inputs_cannot_use_inputs() {
    let r = fails(&format!("{BASE}inputs:\n  u: sin(t)\n  v: 2*u\n{MASS}"));
    has(&r, "9:8", "the input `u` cannot be used here");
}

#[test]
fn inertia_needs_a_coordinate() {
    let r = fails(&format!(
        "{BASE}inputs:\n  u: sin(t)\ncomponents:\n  - {{type: inertia, coordinate: u, value: \"1 [kg*m^2]\"}}\n"
    ));
    has(&r, "10:33", "`u` is not a coordinate");
}

#[test]
fn initial_value_of_the_wrong_dimension() {
    let r = fails(&format!(
        "sulky: 1\nparameters:\n  m: 1 [kg]\ncoordinates:\n  x: {{unit: m, initial: \"2 [s]\", rate: \"1 [m/s]\"}}\n{MASS}"
    ));
    has(
        &r,
        "5:26",
        "`coordinates.x.initial` must be length (m), found time (s)",
    );
}

#[test]
fn missing_value_and_non_scalar_keys() {
    let r = fails(&format!(
        "{BASE}components:\n  - type: mass\n    coordinate: x\n    value:\n"
    ));
    has(
        &r,
        "10:10",
        "`components[0].value` must be an expression, found nothing",
    );
    let r = fails(&format!("{BASE}inputs:\n  [a]: 1\n{MASS}"));
    has(&r, "8:3", "a key in `inputs` must be a name, found a list");
}

#[test]
fn nesting_too_deep_is_a_diagnostic() {
    let deep = format!("sulky: 1\nx: {}1{}\n", "[".repeat(200), "]".repeat(200));
    let r = fails(&deep);
    assert!(r.contains("nests more than 32 levels deep"), "{r}");
}

#[test]
fn unreadable_file() {
    let e =
        sulky_model::load_file(std::path::Path::new("/nonexistent/model.yaml"), &[]).unwrap_err();
    assert!(e.diagnostics.0[0].message.contains("cannot read"), "{e}");
    assert!(e.diagnostics.0[0].help.is_some());
}

#[test]
fn one_mistake_gives_one_diagnostic() {
    let yaml = format!(
        "sulky: 1\nparameters:\n  m: mm + 1\ncoordinates:\n  x: {{}}\n{MASS}  - {{type: spring, between: [x, 0], stiffness: m/2}}\n"
    );
    let e = sulky_model::load_str(&yaml, "model.yaml", &[]).unwrap_err();
    assert_eq!(e.diagnostics.0.len(), 1, "{e}");
    has(&e.to_string(), "3:6", "unknown name `mm`");
}

#[test]
fn every_problem_is_reported_at_once() {
    let yaml = "sulky: 3\nunits: si\nparameters:\n  k: 10 [N/m]\n  k: 20 [N/m]\n  pi: 3\ncoordinates:\n  x: {unit: m, colour: red}\ncomponents:\n  - {type: mass, coordinate: x, value: mas}\n  - {type: spring, between: [x, x], stiffness: k}\n";
    let e = sulky_model::load_str(yaml, "model.yaml", &[]).unwrap_err();
    let r = e.to_string();
    has(&r, "1:8", "unsupported format version `3`");
    has(&r, "5:3", "duplicate key `k`");
    has(&r, "6:3", "`pi` is reserved");
    has(&r, "8:16", "unknown key `colour`");
    has(&r, "10:40", "unknown name `mas`");
    has(&r, "11:33", "connects `x` to itself");
    // Reported in file order.
    let lines: Vec<usize> = e.diagnostics.0.iter().map(|d| d.span.start).collect();
    assert!(lines.windows(2).all(|w| w[0] <= w[1]));
}

#[test]
fn non_positive_inertia() {
    let r = fails(
        "sulky: 1\nparameters:\n  J: -1 [kg*m^2]\ncoordinates:\n  th: {unit: rad}\ncomponents:\n  - {type: inertia, coordinate: th, value: J}\n",
    );
    has(
        &r,
        "7:44",
        "the moment of inertia of inertia `inertia[0]` must be positive, found -1",
    );
}

#[test]
fn lb_used_as_a_force_through_a_parameter_gets_the_lbf_hint() {
    let r = fails(
        &format!(
            "{BASE}  F: 3 [lb]\ninputs:\n  u: F\n{MASS}  - {{type: force, at: x, value: u}}\n"
        )
        .replacen(
            "coordinates:\n  x: {unit: m}\n  F: 3 [lb]\n",
            "  F: 3 [lb]\ncoordinates:\n  x: {unit: m}\n",
            1,
        ),
    );
    has(
        &r,
        "12:33",
        "the value of force `force[1]` must be force (kg*m/s^2), found mass (kg)",
    );
    assert!(r.contains("write `lbf` for pound-force"), "{r}");
}

#[test]
fn parameters_cannot_depend_on_time() {
    let r = fails(&format!("{BASE}  w: 2*t\n{MASS}").replacen(
        "coordinates:\n  x: {unit: m}\n  w: 2*t\n",
        "  w: 2*t\ncoordinates:\n  x: {unit: m}\n",
        1,
    ));
    has(&r, "5:8", "the time `t` has no value here");
}

#[test]
fn a_quoted_version_is_a_text_not_the_number() {
    let r = fails(&format!("sulky: \"1\"{}{MASS}", &BASE["sulky: 1".len()..]));
    has(
        &r,
        "1:8",
        "the format version is the number 1, not the text \"1\"",
    );
}

#[test]
fn yaml_tags_are_errors_where_they_stand() {
    let r = fails(&format!(
        "{BASE}components:\n  - {{type: mass, coordinate: x, value: !kg m}}\n  - !spring {{type: spring, between: [x, 0], stiffness: k}}\n"
    ));
    has(&r, "8:40", "the YAML tag `!kg` has no meaning");
    has(&r, "9:5", "the YAML tag `!spring` has no meaning");
    // Over a block, after an anchor, and with the standard `!!` prefix too.
    let r = fails(&format!(
        "{BASE}components: !!seq\n  - {{type: mass, coordinate: x, value: &v !!str m}}\n"
    ));
    has(&r, "7:13", "`!!seq`");
    has(&r, "8:43", "`!!str`");
    // An exclamation mark in a text, a block scalar or a comment is no tag.
    ok(&format!(
        "{BASE}description: |\n  Careful!\n  ! noted\n{MASS}  # bang!\n  - {{type: spring, between: [x, 0], stiffness: k}} # !x\n"
    ));
}

#[test]
fn reader_limits_are_explained_in_the_users_terms() {
    let deep = format!("{BASE}x: {}{}\n", "[".repeat(40), "]".repeat(40));
    let r = fails(&deep);
    assert!(
        r.contains("nests more than 32 levels deep") && !r.contains("budget"),
        "{r}"
    );
    // An alias bomb: ten aliases to ten aliases to ... a list of ten.
    let mut bomb = format!("{BASE}{MASS}a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n");
    for i in 1..8 {
        let refs = vec![format!("*a{}", i - 1); 10].join(", ");
        bomb += &format!("a{i}: &a{i} [{refs}]\n");
    }
    let r = fails(&bomb);
    assert!(
        r.contains("aliases (`*a`) expand to more than 5 million") && !r.contains("Nodes"),
        "{r}"
    );
}

#[test]
fn a_wheel_on_an_angle_is_an_error() {
    let r = fails(
        "sulky: 1\ncoordinates:\n  theta: {unit: rad}\ncomponents:\n  - {type: inertia, coordinate: theta, value: \"2 [kg*m^2]\"}\n  - {type: wheel, coordinate: theta, radius: \"0.3 [m]\", inertia: \"0.1 [kg*m^2]\"}\n",
    );
    has(
        &r,
        "6:31",
        "a wheel's coordinate is the distance its centre rolls",
    );
    assert!(
        r.contains("an angle") && r.contains("centre's travel"),
        "{r}"
    );
    // Along a length it is accepted.
    ok(
        "sulky: 1\ncoordinates:\n  x: {unit: m}\ncomponents:\n  - {type: mass, coordinate: x, value: \"2 [kg]\"}\n  - {type: wheel, coordinate: x, radius: \"0.3 [m]\", inertia: \"0.1 [kg*m^2]\"}\n",
    );
}

#[test]
fn an_unused_parameter_is_a_warning_and_one_read_only_at_load_is_not() {
    // x0 is read only by `initial:` (evaluated at load), zeta only through c's definition:
    // both are used; kk is read by nothing.
    let m = ok(
        "sulky: 1\nname: unused\nunits: none\nparameters: {m: 2, k: 8, x0: 0.1, zeta: 0.05, c: 2*zeta*sqrt(k*m), kk: 3}\ncoordinates: {x: {initial: x0}}\nlagrangian: {kinetic: 1/2*m*x'^2, potential: 1/2*k*x^2, dissipation: 1/2*c*x'^2}\n",
    );
    assert_eq!(m.warnings.len(), 1, "{:?}", m.warnings);
    let r = m
        .source
        .render(&sulky_expr::Diagnostics(m.warnings.clone()));
    has(
        &r,
        "4:72",
        "parameter `kk` is defined but nothing in the model uses it",
    );
}
