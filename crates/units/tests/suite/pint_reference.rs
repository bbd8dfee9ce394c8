//! sulky's units against pint, an independent implementation.
//!
//! `data/pint_reference.tsv` is written by `scripts/oracle/units_reference.py` with pint and
//! committed, so this test needs no Python. Each row is a unit expression, a value, pint's SI
//! value for it and pint's SI dimension. pint counts the radian as dimensionless, so dimensions
//! are compared with sulky's angle exponent dropped, which is exactly sulky's [`compatible`]
//! rule; the angle exponent itself is checked against the angle units each row uses.

use sulky_units::{Base, Dim, PREFIXES, Rational, UNITS, compatible, lookup, resolve_str};

const REFERENCE: &str = include_str!("../data/pint_reference.tsv");

struct Row<'a> {
    line: usize,
    unit: &'a str,
    value: f64,
    si_value: f64,
    dimension: Dim,
}

fn rows() -> Vec<Row<'static>> {
    let mut lines = REFERENCE
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.starts_with('#'));
    let (_, header) = lines.next().expect("a header line");
    assert_eq!(header, "unit\tvalue\tpint\tsi_value\tdimension");
    lines
        .map(|(i, l)| {
            let cols: Vec<&str> = l.split('\t').collect();
            assert_eq!(cols.len(), 5, "line {}: {l}", i + 1);
            Row {
                line: i + 1,
                unit: cols[0],
                value: cols[1]
                    .parse()
                    .unwrap_or_else(|e| panic!("line {}: {e}", i + 1)),
                si_value: cols[3]
                    .parse()
                    .unwrap_or_else(|e| panic!("line {}: {e}", i + 1)),
                dimension: pint_dimension(cols[4]),
            }
        })
        .collect()
}

/// `[length]^1 [time]^-2` (or `1`) as a [`Dim`] without angle.
fn pint_dimension(text: &str) -> Dim {
    let mut dim = Dim::DIMENSIONLESS;
    if text == "1" {
        return dim;
    }
    for part in text.split(' ') {
        let (name, power) = part.split_once('^').unwrap_or_else(|| panic!("{part}"));
        let base = match name {
            "[length]" => Base::Length,
            "[mass]" => Base::Mass,
            "[time]" => Base::Time,
            "[current]" => Base::Current,
            "[temperature]" => Base::Temperature,
            "[substance]" => Base::Amount,
            "[luminosity]" => Base::LuminousIntensity,
            _ => panic!("pint dimension {name} has no sulky base"),
        };
        let power = match power.split_once('/') {
            Some((n, d)) => Rational::new(n.parse().unwrap(), d.parse().unwrap()).unwrap(),
            None => Rational::integer(power.parse().unwrap()),
        };
        dim = dim.with_exponent(base, power);
    }
    dim
}

/// sulky's factor and dimension for a row's unit. Single names go through [`lookup`], so that
/// `µm` (which the expression parser does not accept) is checked too.
fn sulky(unit: &str) -> (f64, Dim) {
    if unit.chars().all(char::is_alphanumeric) {
        let u = lookup(unit).unwrap_or_else(|| panic!("sulky does not know `{unit}`"));
        (u.factor, u.dim)
    } else {
        resolve_str(unit).unwrap_or_else(|e| panic!("`{unit}`: {e}"))
    }
}

#[test]
fn every_factor_agrees_with_pint() {
    let rows = rows();
    assert!(rows.len() > 100, "only {} rows", rows.len());
    for row in &rows {
        let (factor, _) = sulky(row.unit);
        let ours = row.value * factor;
        let error = (ours - row.si_value).abs() / row.si_value.abs();
        assert!(
            error <= 1e-12,
            "line {}: {} [{}] is {ours} in sulky, {} in pint (relative error {error:e})",
            row.line,
            row.value,
            row.unit,
            row.si_value
        );
    }
}

#[test]
fn every_dimension_agrees_with_pint_once_angle_is_dropped() {
    for row in rows() {
        let (_, dim) = sulky(row.unit);
        assert_eq!(
            dim.without_angle(),
            row.dimension,
            "line {}: `{}` is {dim} in sulky, {} in pint",
            row.line,
            row.unit,
            row.dimension
        );
        assert!(compatible(dim, row.dimension));
    }
}

#[test]
fn angle_is_carried_exactly_by_the_angle_units() {
    // pint cannot check this part: a row's angle exponent is the power of rad, deg, rev
    // (and their prefixed forms) in it, plus one per rpm.
    for row in rows() {
        let (_, dim) = sulky(row.unit);
        let uses_angle = ["rad", "deg", "rev", "rpm"]
            .iter()
            .any(|a| row.unit.contains(a));
        assert_eq!(
            !dim.exponent(Base::Angle).is_zero(),
            uses_angle,
            "line {}: `{}` is {dim}",
            row.line,
            row.unit
        );
    }
}

#[test]
fn the_reference_covers_the_whole_table() {
    let rows = rows();
    let has = |name: &str| {
        rows.iter()
            .any(|r| r.unit == name && r.value.to_bits() == 1f64.to_bits())
    };
    for u in &UNITS {
        assert!(
            has(u.name),
            "`{}` is missing from the pint reference: add it to the script",
            u.name
        );
        if u.prefixable {
            for p in &PREFIXES {
                let name = format!("{}{}", p.symbol, u.name);
                assert!(has(&name), "`{name}` is missing from the pint reference");
            }
        }
    }
    for (unit, value) in [("lbf/ft", 4200.0), ("slug", 1.0), ("lb*ft^2", 2.966)] {
        assert!(
            rows.iter()
                .any(|r| r.unit == unit && (r.value - value).abs() < 1e-12),
            "the Smart Sulky example {value} [{unit}] is missing"
        );
    }
}
