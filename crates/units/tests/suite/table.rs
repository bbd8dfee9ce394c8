//! Every unit of the table against values written out independently of it, the composite
//! values of the Smart Sulky model, and prefix handling through the public API.

use approx::assert_relative_eq;
use sulky_expr::{AstKind, UnitResolver};
use sulky_units::{Dim, SiUnits, UNITS, lookup, resolve, resolve_str};

/// (name, SI factor, dimension), from NIST SP 811 (2008) B.8 and the SI definitions.
const EXPECTED: [(&str, f64, Dim); 34] = [
    ("m", 1.0, Dim::LENGTH),
    ("cm", 0.01, Dim::LENGTH),
    ("mm", 0.001, Dim::LENGTH),
    ("km", 1000.0, Dim::LENGTH),
    ("in", 0.0254, Dim::LENGTH),
    ("ft", 0.3048, Dim::LENGTH),
    ("yd", 0.9144, Dim::LENGTH),
    ("mi", 1609.344, Dim::LENGTH),
    ("kg", 1.0, Dim::MASS),
    ("g", 0.001, Dim::MASS),
    ("lb", 0.45359237, Dim::MASS),
    ("lbm", 0.45359237, Dim::MASS),
    ("slug", 14.593902937206364, Dim::MASS),
    ("s", 1.0, Dim::TIME),
    ("ms", 0.001, Dim::TIME),
    ("min", 60.0, Dim::TIME),
    ("h", 3600.0, Dim::TIME),
    ("N", 1.0, Dim::FORCE),
    ("kN", 1000.0, Dim::FORCE),
    ("lbf", 4.4482216152605, Dim::FORCE),
    ("J", 1.0, Dim::ENERGY),
    ("W", 1.0, Dim::POWER),
    ("Pa", 1.0, Dim::PRESSURE),
    ("psi", 6894.757293168362, Dim::PRESSURE),
    ("rad", 1.0, Dim::ANGLE),
    ("deg", std::f64::consts::PI / 180.0, Dim::ANGLE),
    ("rev", 2.0 * std::f64::consts::PI, Dim::ANGLE),
    (
        "rpm",
        2.0 * std::f64::consts::PI / 60.0,
        Dim::ANGULAR_VELOCITY,
    ),
    ("Hz", 1.0, Dim::FREQUENCY),
    ("g0", 9.80665, Dim::ACCELERATION),
    ("A", 1.0, Dim::CURRENT),
    ("K", 1.0, Dim::TEMPERATURE),
    ("mol", 1.0, Dim::AMOUNT),
    ("cd", 1.0, Dim::LUMINOUS_INTENSITY),
];

/// The SI value of `src`, a quantity literal, through the `UnitResolver` the evaluator uses.
fn si(src: &str) -> (f64, Dim) {
    let ast = sulky_expr::parse(src).unwrap_or_else(|e| panic!("{src}: {e}"));
    let AstKind::Quantity { value, unit } = ast.kind else {
        panic!("{src} is not a quantity")
    };
    let factor = SiUnits
        .si_factor(&unit)
        .unwrap_or_else(|e| panic!("{src}: {e}"));
    let (again, dim) = resolve(&unit).unwrap();
    assert_eq!(factor.to_bits(), again.to_bits());
    (value * factor, dim)
}

#[test]
fn every_table_entry_has_its_nist_value() {
    assert_eq!(
        UNITS.len(),
        EXPECTED.len(),
        "a unit was added: add it to EXPECTED"
    );
    for (name, factor, dim) in EXPECTED {
        let u = lookup(name).unwrap_or_else(|| panic!("{name} is missing"));
        assert_relative_eq!(u.factor, factor, max_relative = 2e-16);
        assert_eq!(u.dim, dim, "{name}");
        let (value, d) = si(&format!("1 [{name}]"));
        assert_relative_eq!(value, factor, max_relative = 2e-16);
        assert_eq!(d, dim, "{name}");
    }
}

#[test]
fn smart_sulky_stiffness_in_lbf_per_ft() {
    let (k, dim) = si("4200 [lbf/ft]");
    assert_relative_eq!(k, 61294.392336266734, max_relative = 1e-15);
    assert_eq!(dim, Dim::STIFFNESS);
    assert_eq!(format!("{k:.4}"), "61294.3923");
}

#[test]
fn one_slug_is_a_pound_force_second_squared_per_foot() {
    let (m, dim) = si("1 [slug]");
    assert_eq!(format!("{m:.7}"), "14.5939029");
    assert_eq!(dim, Dim::MASS);
    let (again, dim) = si("1 [lbf*s^2/ft]");
    assert_relative_eq!(again, m, max_relative = 1e-15);
    assert_eq!(dim, Dim::MASS);
}

#[test]
fn smart_sulky_disk_inertia_in_lb_ft_squared() {
    let (i, dim) = si("2.966 [lb*ft^2]");
    assert_relative_eq!(i, 0.12498756653822504, max_relative = 1e-15);
    assert_eq!(format!("{i:.6}"), "0.124988");
    assert!(format!("{i}").starts_with("0.124987"));
    assert_eq!(dim, Dim::MOMENT_OF_INERTIA);
}

#[test]
fn the_thesis_parameters_convert() {
    assert_relative_eq!(si("52.5 [lb]").0, 23.813599425, max_relative = 1e-15);
    assert_relative_eq!(si("14 [in]").0, 0.3556, max_relative = 1e-15);
    assert_relative_eq!(si("0.409 [ft]").0, 0.1246632, max_relative = 1e-15);
    assert_relative_eq!(
        si("55 [lbf/ft]").0,
        55.0 * 4.4482216152605 / 0.3048,
        max_relative = 1e-15
    );
    assert_eq!(si("0 [lbf*s/ft]").1, Dim::DAMPING);
    assert_eq!(si("23.72 [rad/s]").1, Dim::ANGULAR_VELOCITY);
    assert_relative_eq!(si("32.174 [ft/s^2]").0, 9.8066352, max_relative = 1e-15);
    assert_relative_eq!(si("1 [g0]").0, 9.80665);
    // lbf is lb times standard gravity, and psi is lbf per square inch.
    assert_relative_eq!(si("1 [lb*g0]").0, si("1 [lbf]").0, max_relative = 1e-15);
    assert_relative_eq!(si("1 [lbf/in^2]").0, si("1 [psi]").0, max_relative = 1e-15);
    assert_relative_eq!(si("1 [rev/min]").0, si("1 [rpm]").0, max_relative = 1e-15);
}

#[test]
fn prefixes_scale_by_powers_of_ten() {
    for (src, value, dim) in [
        ("1 [um]", 1e-6, Dim::LENGTH),
        ("1 [nm]", 1e-9, Dim::LENGTH),
        ("1 [mg]", 1e-6, Dim::MASS),
        ("1 [ug]", 1e-9, Dim::MASS),
        ("1 [us]", 1e-6, Dim::TIME),
        ("1 [MN]", 1e6, Dim::FORCE),
        ("1 [mN]", 1e-3, Dim::FORCE),
        ("1 [kJ]", 1e3, Dim::ENERGY),
        ("1 [MW]", 1e6, Dim::POWER),
        ("1 [kPa]", 1e3, Dim::PRESSURE),
        ("1 [GPa]", 1e9, Dim::PRESSURE),
        ("1 [kHz]", 1e3, Dim::FREQUENCY),
        ("1 [mrad]", 1e-3, Dim::ANGLE),
        ("1 [pm]", 1e-12, Dim::LENGTH),
        ("1 [dm]", 0.1, Dim::LENGTH),
        ("1 [Tm]", 1e12, Dim::LENGTH),
        ("1 [N/mm]", 1e3, Dim::STIFFNESS),
        ("1 [kN*s/m]", 1e3, Dim::DAMPING),
    ] {
        let (v, d) = si(src);
        assert_relative_eq!(v, value, max_relative = 1e-15);
        assert_eq!(d, dim, "{src}");
    }
    // The micro sign and the Greek mu, where a unit reaches the table without the parser.
    assert_eq!(lookup("\u{b5}m").map(|u| u.factor), Some(1e-6));
    assert_eq!(lookup("\u{3bc}m").map(|u| u.factor), Some(1e-6));
}

#[test]
fn table_names_win_over_prefix_parsing() {
    assert_eq!(si("1 [min]"), (60.0, Dim::TIME));
    assert_eq!(si("1 [mm]"), (0.001, Dim::LENGTH));
    assert_eq!(si("1 [ms]"), (0.001, Dim::TIME));
    assert_eq!(si("1 [cd]").1, Dim::LUMINOUS_INTENSITY);
    assert_eq!(si("1 [mi]").1, Dim::LENGTH);
}

#[test]
fn lb_is_a_mass_and_lbf_a_force() {
    assert_eq!(resolve_str("lb").map(|(_, d)| d), Ok(Dim::MASS));
    assert_eq!(resolve_str("lbm").map(|(_, d)| d), Ok(Dim::MASS));
    assert_eq!(resolve_str("lbf").map(|(_, d)| d), Ok(Dim::FORCE));
}

#[test]
fn unknown_units_are_reported_with_suggestions() {
    let src = "1 [lbf*sec/fts]";
    let ast = sulky_expr::parse(src).unwrap();
    let AstKind::Quantity { unit, .. } = ast.kind else {
        panic!()
    };
    let e = resolve(&unit).unwrap_err();
    let found: Vec<(&str, Option<&str>)> =
        e.0.iter()
            .map(|d| (d.span.text(src), d.help.as_deref()))
            .collect();
    assert_eq!(
        found,
        [
            ("sec", Some("did you mean `s`?")),
            ("fts", Some("did you mean `ft`?"))
        ]
    );
}

#[test]
fn the_docs_table_matches_the_code() {
    let docs = include_str!("../../../../docs/units.md");
    for u in &UNITS {
        let start = format!("| `{}` |", u.name);
        let row = docs
            .lines()
            .find(|l| l.starts_with(&start))
            .unwrap_or_else(|| panic!("docs/units.md has no row for `{}`", u.name));
        assert!(
            row.contains(&format!("| `{:?}` |", u.factor)),
            "factor of `{}`: {row}",
            u.name
        );
        let dim = u.dim.describe().replace('*', "\\*");
        assert!(
            row.contains(&format!("| {dim} |")),
            "dimension of `{}`: {row}",
            u.name
        );
    }
}
