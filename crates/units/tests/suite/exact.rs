//! Each factor of the table is the double nearest its exact definition, proved with integer
//! arithmetic: no floating-point operation is trusted here.
//!
//! A definition is an exact fraction `p/q` (the inch is 254/10000 m, the pound-force
//! 45359237·980665/10¹³ N). For units involving π, π is bracketed between two 18-digit
//! fractions and both ends must round to the same double.

use sulky_units::{UNITS, lookup};

/// `f = m·2^e` with `m` an integer of 53 bits; `f` positive and normal.
fn decompose(f: f64) -> (i128, i32) {
    assert!(f.is_normal() && f > 0.0, "{f}");
    let bits = f.to_bits();
    let biased = i32::try_from((bits >> 52) & 0x7ff).unwrap();
    let m = i128::from((bits & ((1u64 << 52) - 1)) | (1u64 << 52));
    (m, biased - 1075)
}

fn pow2(k: i32) -> i128 {
    assert!((0..127).contains(&k), "2^{k} does not fit");
    1i128 << k
}

fn mul(a: i128, b: i128) -> i128 {
    a.checked_mul(b)
        .unwrap_or_else(|| panic!("{a} * {b} overflows i128: use fewer digits"))
}

/// Whether `f` is the double nearest `p/q`: `p/q` lies between the midpoints to `f`'s
/// neighbours. With `f = m·2^e`, those midpoints are `(4m ± 2)·2^(e-2)`, the lower one
/// `(4m - 1)·2^(e-2)` when `m` is the smallest mantissa (the neighbour below is in the binade
/// below, half as far).
fn is_nearest(f: f64, p: i128, q: i128) -> bool {
    let (m, e) = decompose(f);
    let lo = if m == 1 << 52 { 4 * m - 1 } else { 4 * m - 2 };
    let hi = 4 * m + 2;
    let k = e - 2;
    let (scale, p) = if k >= 0 {
        (pow2(k), p)
    } else {
        (1, mul(p, pow2(-k)))
    };
    let q = mul(scale, q);
    mul(lo, q) <= p && p <= mul(hi, q)
}

/// π between two fractions with denominator 10^18.
const PI_LO: i128 = 3_141_592_653_589_793_238;
const PI_HI: i128 = 3_141_592_653_589_793_239;
const E18: i128 = 1_000_000_000_000_000_000;

/// `lb·g0` in units of 10⁻¹³ N: 0.45359237 kg × 9.80665 m/s².
const LBF_E13: i128 = 45_359_237 * 980_665;

fn factor(name: &str) -> f64 {
    lookup(name)
        .unwrap_or_else(|| panic!("{name} is not a unit"))
        .factor
}

#[test]
fn the_checker_itself_distinguishes_neighbours() {
    // 0.1 is the double nearest 1/10; the next double up is not.
    assert!(is_nearest(0.1, 1, 10));
    assert!(!is_nearest(f64::from_bits(0.1f64.to_bits() + 1), 1, 10));
    assert!(!is_nearest(f64::from_bits(0.1f64.to_bits() - 1), 1, 10));
    // Powers of two sit at the bottom of a binade.
    assert!(is_nearest(1.0, 1, 1));
    assert!(is_nearest(0.5, 1, 2));
    // The float product lb*g0/ft is one ulp off the slug: the reason for the literals.
    let product = 0.45359237 * 9.80665 / 0.3048;
    assert!(!is_nearest(product, LBF_E13, 3048 * 1_000_000_000));
}

#[test]
fn exact_decimal_units() {
    for (name, p, q) in [
        ("m", 1, 1),
        ("cm", 1, 100),
        ("mm", 1, 1000),
        ("km", 1000, 1),
        ("in", 254, 10_000),
        ("ft", 3048, 10_000),
        ("yd", 9144, 10_000),
        ("mi", 1_609_344, 1000),
        ("kg", 1, 1),
        ("g", 1, 1000),
        ("lb", 45_359_237, 100_000_000),
        ("lbm", 45_359_237, 100_000_000),
        ("s", 1, 1),
        ("ms", 1, 1000),
        ("min", 60, 1),
        ("h", 3600, 1),
        ("N", 1, 1),
        ("kN", 1000, 1),
        ("J", 1, 1),
        ("W", 1, 1),
        ("Pa", 1, 1),
        ("rad", 1, 1),
        ("Hz", 1, 1),
        ("g0", 980_665, 100_000),
        ("A", 1, 1),
        ("K", 1, 1),
        ("mol", 1, 1),
        ("cd", 1, 1),
    ] {
        assert!(is_nearest(factor(name), p, q), "{name}");
    }
}

#[test]
fn units_defined_through_others() {
    // lbf = lb·g0 = 4.4482216152605 N exactly.
    assert!(is_nearest(factor("lbf"), LBF_E13, 10_000_000_000_000));
    // slug = lbf·s²/ft = (LBF_E13·10⁻¹³) / (3048·10⁻⁴).
    assert!(is_nearest(factor("slug"), LBF_E13, 3048 * 1_000_000_000));
    // psi = lbf/in² = (LBF_E13·10⁻¹³) / (254²·10⁻⁸).
    assert!(is_nearest(factor("psi"), LBF_E13, 254 * 254 * 100_000));
}

#[test]
fn units_defined_through_pi() {
    for (name, times, over) in [("deg", 1, 180), ("rev", 2, 1), ("rpm", 2, 60)] {
        let f = factor(name);
        assert!(is_nearest(f, times * PI_LO, over * E18), "{name}");
        assert!(is_nearest(f, times * PI_HI, over * E18), "{name}");
    }
}

#[test]
fn every_table_entry_is_proved() {
    let proved = [
        "m", "cm", "mm", "km", "in", "ft", "yd", "mi", "kg", "g", "lb", "lbm", "s", "ms", "min",
        "h", "N", "kN", "J", "W", "Pa", "rad", "Hz", "g0", "A", "K", "mol", "cd", "lbf", "slug",
        "psi", "deg", "rev", "rpm",
    ];
    for u in &UNITS {
        assert!(
            proved.contains(&u.name),
            "add an exactness proof for `{}`",
            u.name
        );
    }
}

#[test]
fn the_expected_values_of_the_smart_sulky_tests_are_exact() {
    // 4200 lbf/ft.
    assert!(is_nearest(
        61294.392336266734,
        4200 * LBF_E13,
        3048 * 1_000_000_000
    ));
    // 2.966 lb·ft² = 2966·10⁻³ · 45359237·10⁻⁸ · 3048²·10⁻⁸.
    assert!(is_nearest(
        0.12498756653822504,
        2966 * 45_359_237 * 3048 * 3048,
        10_000_000_000_000_000_000
    ));
    // 1 slug, as printed in NIST SP 811 to seven digits: 1.459390 E+01.
    assert!(is_nearest(
        14.593902937206364,
        LBF_E13,
        3048 * 1_000_000_000
    ));
}
