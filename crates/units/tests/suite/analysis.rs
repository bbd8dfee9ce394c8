//! Dimensional analysis: what passes, and each kind of error with the exact span it reports.

use sulky_expr::{Diagnostic, Span};
use sulky_units::{Dim, Rational, check_dimension, dimension_of};

/// The symbols of the Smart Sulky model, plus a few for the tests.
fn symbols(name: &str) -> Option<Dim> {
    Some(match name {
        "I" => Dim::MOMENT_OF_INERTIA,
        "m" => Dim::MASS,
        "R" | "X" | "x1" | "x2" | "x" => Dim::LENGTH,
        "k" => Dim::STIFFNESS,
        "c" => Dim::DAMPING,
        "w" => Dim::ANGULAR_VELOCITY,
        "f" => Dim::FREQUENCY,
        "F" => Dim::FORCE,
        "theta" => Dim::ANGLE,
        "tau" => Dim::TIME,
        "n" => Dim::DIMENSIONLESS,
        _ => return None,
    })
}

fn dim(src: &str) -> Dim {
    let ast = sulky_expr::parse(src).unwrap_or_else(|e| panic!("{}", e.render(src, "test")));
    dimension_of(&ast, &symbols).unwrap_or_else(|e| panic!("{}", e.render(src, "test")))
}

fn errors(src: &str) -> Vec<Diagnostic> {
    let ast = sulky_expr::parse(src).unwrap_or_else(|e| panic!("{}", e.render(src, "test")));
    match dimension_of(&ast, &symbols) {
        Ok(d) => panic!("{src} has dimension {d}, expected an error"),
        Err(e) => e.0,
    }
}

/// The one error of `src`: its message and the text its span covers.
fn error(src: &str) -> (String, String) {
    let e = errors(src);
    assert_eq!(e.len(), 1, "{src}: {e:?}");
    (e[0].message.clone(), e[0].span.text(src).to_string())
}

fn check(src: &str, expected: Dim, what: &str) -> Result<Dim, Vec<Diagnostic>> {
    let ast = sulky_expr::parse(src).unwrap();
    check_dimension(&ast, &symbols, expected, what).map_err(|e| e.0)
}

#[test]
fn the_smart_sulky_energies_have_their_dimensions() {
    assert_eq!(dim("1/2*I*theta'^2 + 1/2*m*x2'^2"), Dim::ENERGY);
    assert_eq!(dim("1/2*k*(R*theta - x1)^2"), Dim::ENERGY);
    assert_eq!(dim("1/2*c*(R*theta' - x1')^2"), Dim::POWER);
    assert_eq!(
        dim("-c*(R*theta' - x1')*R - k*(R*theta - x1)*R + R*F"),
        Dim::ENERGY
    );
    assert_eq!(dim("-X*sin(w*t)"), Dim::LENGTH);
    assert_eq!(
        dim("I*theta''"),
        Dim::MOMENT_OF_INERTIA * Dim::ANGULAR_ACCELERATION
    );
}

#[test]
fn leaves_have_their_dimensions() {
    assert_eq!(dim("2.5"), Dim::DIMENSIONLESS);
    assert_eq!(dim("pi"), Dim::DIMENSIONLESS);
    assert_eq!(dim("t"), Dim::TIME);
    assert_eq!(dim("14 [in]"), Dim::LENGTH);
    assert_eq!(dim("4200 [lbf/ft]"), Dim::STIFFNESS);
    assert_eq!(dim("x2"), Dim::LENGTH);
    // A member of an indexed family is looked up by its family name; the index is not checked.
    assert_eq!(dim("x[i+1]"), Dim::LENGTH);
}

#[test]
fn derivatives_divide_by_time() {
    assert_eq!(dim("x'"), Dim::VELOCITY);
    assert_eq!(dim("x''"), Dim::ACCELERATION);
    assert_eq!(dim("der(x')"), Dim::ACCELERATION);
    assert_eq!(dim("(R*theta)'"), Dim::VELOCITY * Dim::ANGLE);
}

#[test]
fn angles_are_pure_numbers_where_it_matters() {
    assert_eq!(dim("R*theta - x1"), Dim::LENGTH);
    assert_eq!(dim("theta + pi/2"), Dim::ANGLE);
    assert_eq!(dim("sin(w*t)"), Dim::DIMENSIONLESS);
    assert_eq!(dim("sin(f*t)"), Dim::DIMENSIONLESS);
    assert_eq!(dim("cos(2*pi*f*t) + theta"), Dim::DIMENSIONLESS);
    assert_eq!(dim("w - f"), Dim::FREQUENCY);
    assert_eq!(dim("theta^2"), Dim::ANGLE * Dim::ANGLE);
    assert_eq!(dim("theta^n"), Dim::DIMENSIONLESS);
    assert_eq!(dim("exp(theta)"), Dim::DIMENSIONLESS);
}

#[test]
fn zero_goes_with_anything() {
    assert_eq!(dim("x + 0"), Dim::LENGTH);
    assert_eq!(dim("0 - x"), Dim::LENGTH);
    assert_eq!(dim("max(0, x - R)"), Dim::LENGTH);
    assert_eq!(dim("0 + 0.0"), Dim::DIMENSIONLESS);
}

#[test]
fn functions_follow_their_rules() {
    assert_eq!(dim("sqrt(k/m)"), Dim::FREQUENCY);
    assert_eq!(dim("sqrt(x)"), Dim::LENGTH.checked_sqrt().unwrap());
    assert_eq!(dim("atan2(x, R)"), Dim::ANGLE);
    assert_eq!(dim("asin(x/R)"), Dim::ANGLE);
    assert_eq!(dim("acos(n)"), Dim::ANGLE);
    assert_eq!(dim("atan(n)"), Dim::ANGLE);
    assert_eq!(dim("abs(F)"), Dim::FORCE);
    assert_eq!(dim("sign(F)"), Dim::DIMENSIONLESS);
    assert_eq!(dim("min(x, R)"), Dim::LENGTH);
    assert_eq!(dim("exp(-t/tau)"), Dim::DIMENSIONLESS);
    assert_eq!(
        dim("log(x/R) + tanh(n) + sinh(n) + cosh(n) + tan(theta)"),
        Dim::DIMENSIONLESS
    );
}

#[test]
fn constant_exponents_are_exact_fractions() {
    let l = |n: i32, d: i32| {
        Dim::LENGTH
            .checked_pow(Rational::new(n, d).unwrap())
            .unwrap()
    };
    assert_eq!(dim("x^2"), Dim::AREA);
    assert_eq!(dim("x^(1/2)"), l(1, 2));
    assert_eq!(dim("x^1.5"), l(3, 2));
    assert_eq!(dim("x^-1"), l(-1, 1));
    assert_eq!(dim("x^(2/3)"), l(2, 3));
    assert_eq!(dim("x^0"), Dim::DIMENSIONLESS);
    assert_eq!(dim("sqrt(x)^2"), Dim::LENGTH);
    assert_eq!(dim("2^n"), Dim::DIMENSIONLESS);
    assert_eq!(dim("n^(t/tau)"), Dim::DIMENSIONLESS);
}

#[test]
fn a_sum_of_mismatched_terms_points_at_the_term() {
    let (msg, at) = error("x + 3*t");
    assert_eq!(
        msg,
        "the terms of a sum must have the same dimension: expected length (m), found time (s)"
    );
    assert_eq!(at, "3*t");
    assert_eq!(errors("x + 3*t")[0].span, Span::new(4, 7));
    // The first term that is not a pure number sets what is expected.
    let (msg, at) = error("1 + x");
    assert_eq!(
        msg,
        "the terms of a sum must have the same dimension: expected length (m), found dimensionless"
    );
    assert_eq!(at, "1");
}

#[test]
fn a_length_plus_an_angle_is_an_error() {
    let src = "x1 - theta";
    let e = errors(src);
    assert_eq!(e.len(), 1);
    assert_eq!(
        e[0].message,
        "the terms of a sum must have the same dimension: expected length (m), found angle (rad)"
    );
    assert_eq!(e[0].span, Span::new(5, 10));
    assert_eq!(
        e[0].help.as_deref(),
        Some("an angle is a pure number: multiply it by a radius to get an arc length")
    );
}

#[test]
fn sin_of_a_length_points_at_the_argument() {
    let src = "2*sin(x2)";
    let e = errors(src);
    assert_eq!(e.len(), 1);
    assert_eq!(
        e[0].message,
        "sin of a length: the argument must be dimensionless or an angle, found length (m)"
    );
    assert_eq!(e[0].span, Span::new(6, 8));
    let (msg, at) = error("exp(t)");
    assert_eq!(
        msg,
        "exp of a time: the argument must be dimensionless, found time (s)"
    );
    assert_eq!(at, "t");
    let (msg, at) = error("log(m*x)");
    assert_eq!(
        msg,
        "log of a quantity in kg*m: the argument must be dimensionless, found kg*m"
    );
    assert_eq!(at, "m*x");
    let (msg, _) = error("asin(x)");
    assert_eq!(
        msg,
        "asin of a length: the argument must be dimensionless, found length (m)"
    );
    // A frequency without its time gets a hint.
    let e = errors("cos(w)");
    assert_eq!(
        e[0].help.as_deref(),
        Some("multiply by the time, as in `cos(w*t)`")
    );
}

#[test]
fn two_argument_functions_need_matching_arguments() {
    let (msg, at) = error("atan2(x, tau)");
    assert_eq!(
        msg,
        "the arguments of `atan2` must have the same dimension: expected length (m), found time (s)"
    );
    assert_eq!(at, "tau");
    let (msg, at) = error("max(F, m)");
    assert_eq!(
        msg,
        "the arguments of `max` must have the same dimension: expected force (kg*m/s^2), found mass (kg)"
    );
    assert_eq!(at, "m");
    let (_, at) = error("min(x, k)");
    assert_eq!(at, "k");
}

#[test]
fn exponents_must_be_dimensionless() {
    let src = "2^(x/n)";
    let e = errors(src);
    assert_eq!(e.len(), 1);
    assert_eq!(
        e[0].message,
        "an exponent must be dimensionless, found length (m)"
    );
    assert_eq!(e[0].span, Span::new(2, 7));
}

#[test]
fn a_dimensional_base_needs_a_constant_exponent() {
    let (msg, at) = error("x^n");
    assert_eq!(msg, "a length to a power needs a constant exponent");
    assert_eq!(at, "n");
    let e = errors("(k/m)^(t/tau)");
    assert_eq!(e[0].span, Span::new(6, 13));
}

#[test]
fn irrational_looking_exponents_are_refused() {
    let (msg, at) = error("x^pi");
    assert_eq!(
        msg,
        "a length to the power 3.141592653589793 has no dimension"
    );
    assert_eq!(at, "pi");
    let e = errors("F^sqrt(2)");
    assert_eq!(e[0].span, Span::new(2, 9));
    assert!(e[0].help.as_deref().unwrap().contains("2, -1, 1/2 or 1.5"));
    let (_, at) = error("x^0.7072");
    assert_eq!(at, "0.7072");
}

#[test]
fn unknown_names_and_units_are_named() {
    let (msg, at) = error("2*foo");
    assert_eq!(msg, "unknown name `foo`");
    assert_eq!(at, "foo");
    let (msg, at) = error("x[3] + y[2]");
    assert_eq!(msg, "unknown name `y`");
    assert_eq!(at, "y[2]");
    let (msg, at) = error("3 [fot] + x");
    assert_eq!(msg, "unknown unit `fot`");
    assert_eq!(at, "fot");
}

#[test]
fn exponents_too_large_to_track_are_diagnosed() {
    let src = "(x^1000000)^1000000";
    let e = errors(src);
    assert_eq!(e.len(), 1);
    assert!(
        e[0].message.contains("too large to track"),
        "{}",
        e[0].message
    );
    assert_eq!(e[0].span.text(src), "1000000");
    assert_eq!(e[0].span.start, 12);
}

#[test]
fn every_problem_is_reported_once() {
    let src = "sin(x) + foo + 3 [fot] + t^x";
    let e = errors(src);
    let at: Vec<&str> = e.iter().map(|d| d.span.text(src)).collect();
    assert_eq!(at, ["x", "foo", "fot", "x"]);
    // An error inside does not cascade into the sum or the call around it.
    let src = "sin(x + t) + 1";
    let e = errors(src);
    assert_eq!(e.len(), 1, "{e:?}");
    assert_eq!(e[0].span.text(src), "t");
}

#[test]
fn check_dimension_reports_at_the_whole_expression() {
    assert_eq!(
        check("1/2*m*x2'^2", Dim::ENERGY, "the kinetic energy"),
        Ok(Dim::ENERGY)
    );
    // Compatible is enough: an angle-weighted energy is an energy.
    assert_eq!(
        check("1/2*k*(R*theta)^2", Dim::ENERGY, "the potential energy"),
        Ok(Dim::ENERGY * Dim::ANGLE * Dim::ANGLE)
    );
    let src = "1/2*m*x2'^2/tau";
    let e = check(src, Dim::ENERGY, "the kinetic energy").unwrap_err();
    assert_eq!(e.len(), 1);
    assert_eq!(
        e[0].message,
        "the kinetic energy must be energy (kg*m^2/s^2), found power (kg*m^2/s^3)"
    );
    assert_eq!(e[0].span, Span::new(0, src.len()));
    assert_eq!(e[0].label.as_deref(), Some("this is power (kg*m^2/s^3)"));
    assert_eq!(
        e[0].help.as_deref(),
        Some("this is energy (kg*m^2/s^2) per time: is there a `'` too many?")
    );
    // Errors inside come first and alone.
    let e = check("foo + 1", Dim::ENERGY, "V").unwrap_err();
    assert_eq!(e[0].message, "unknown name `foo`");
}

#[test]
fn lb_where_a_force_is_wanted_suggests_lbf() {
    let src = "52.5 [lb]";
    let e = check(src, Dim::FORCE, "the force `F`").unwrap_err();
    assert_eq!(
        e[0].message,
        "the force `F` must be force (kg*m/s^2), found mass (kg)"
    );
    assert_eq!(e[0].span, Span::new(0, 9));
    assert_eq!(
        e[0].help.as_deref(),
        Some(
            "`lb` is a pound-mass (0.45359237 kg); write `lbf` for pound-force (4.4482216152605 N)"
        )
    );
    // A stiffness written in lb/ft is a mass per length.
    let e = check(
        "4200 [lb/ft]",
        Dim::STIFFNESS,
        "the stiffness of spring `arm`",
    )
    .unwrap_err();
    assert_eq!(
        e[0].message,
        "the stiffness of spring `arm` must be stiffness (kg/s^2), found kg/m"
    );
    assert!(
        e[0].help
            .as_deref()
            .unwrap()
            .starts_with("`lb` is a pound-mass")
    );
    let e = check("3 [lbm]*x", Dim::ENERGY, "the work").unwrap_err();
    assert!(
        e[0].help
            .as_deref()
            .unwrap()
            .starts_with("`lbm` is a pound-mass")
    );
    // Written correctly, all is well.
    assert_eq!(check("52.5 [lbf]", Dim::FORCE, "F"), Ok(Dim::FORCE));
    assert_eq!(check("52.5 [lb]*1 [g0]", Dim::FORCE, "F"), Ok(Dim::FORCE));
}

#[test]
fn lbf_where_a_mass_is_wanted_suggests_lb() {
    let e = check("52.5 [lbf]", Dim::MASS, "the mass `m`").unwrap_err();
    assert_eq!(
        e[0].message,
        "the mass `m` must be mass (kg), found force (kg*m/s^2)"
    );
    assert_eq!(
        e[0].help.as_deref(),
        Some("`lbf` is a pound-force; write `lb` (or `lbm`) for pound-mass")
    );
}
