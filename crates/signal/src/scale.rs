//! The unit of a recorded acceleration and its factor to m/s².

use std::fmt;
use std::str::FromStr;

use crate::error::SignalError;

/// Standard gravity, m/s² (the CGPM's 1901 conventional value, exact by definition).
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// The international foot, m (exact by definition, 1959).
pub const FOOT: f64 = 0.3048;

/// What one recorded unit is in m/s².
///
/// Parsed from `g`, `m/s^2` (also `m/s2`, `m/s²`), `ft/s^2` (also `ft/s2`, `ft/s²`), or a
/// positive number, the factor itself.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Scale {
    /// Standard gravity, 9.80665 m/s² (accelerometers usually record in g).
    G,
    /// m/s², the factor 1.
    #[default]
    MetresPerSecondSquared,
    /// ft/s², 0.3048 m/s².
    FeetPerSecondSquared,
    /// A unit of that many m/s².
    Factor(f64),
}

impl Scale {
    /// The factor from the recorded unit to m/s².
    pub fn factor(self) -> f64 {
        match self {
            Scale::G => STANDARD_GRAVITY,
            Scale::MetresPerSecondSquared => 1.0,
            Scale::FeetPerSecondSquared => FOOT,
            Scale::Factor(k) => k,
        }
    }

    /// The recorded unit's name for headers and text: `g`, `m/s^2`, `ft/s^2`, or `input` for
    /// a bare factor.
    pub fn unit(self) -> &'static str {
        match self {
            Scale::G => "g",
            Scale::MetresPerSecondSquared => "m/s^2",
            Scale::FeetPerSecondSquared => "ft/s^2",
            Scale::Factor(_) => "input",
        }
    }
}

impl FromStr for Scale {
    type Err = SignalError;

    fn from_str(s: &str) -> Result<Scale, SignalError> {
        let t = s.trim();
        let compact: String = t.chars().filter(|c| !c.is_whitespace()).collect();
        match compact.as_str() {
            "g" | "G" => return Ok(Scale::G),
            "m/s^2" | "m/s2" | "m/s²" | "m*s^-2" => return Ok(Scale::MetresPerSecondSquared),
            "ft/s^2" | "ft/s2" | "ft/s²" | "ft*s^-2" => return Ok(Scale::FeetPerSecondSquared),
            _ => {}
        }
        match t.parse::<f64>() {
            Ok(k) if k.is_finite() && k > 0.0 => Ok(Scale::Factor(k)),
            Ok(k) => Err(SignalError::Factor(k)),
            Err(_) => Err(SignalError::Unit(t.to_string())),
        }
    }
}

impl fmt::Display for Scale {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Scale::Factor(k) => write!(f, "{k} m/s^2"),
            other => f.write_str(other.unit()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_parse_to_their_defined_factors() {
        let f = |s: &str| s.parse::<Scale>().unwrap().factor();
        assert_eq!(f("g").to_bits(), 9.80665f64.to_bits());
        assert_eq!(f(" m/s^2 ").to_bits(), 1f64.to_bits());
        assert_eq!(f("ft / s²").to_bits(), 0.3048f64.to_bits());
        assert_eq!(f("0.01").to_bits(), 0.01f64.to_bits());
    }

    #[test]
    fn a_bad_unit_says_what_is_accepted() {
        let e = "furlong".parse::<Scale>().unwrap_err().to_string();
        assert!(
            e.contains("`furlong`") && e.contains("g, m/s^2, ft/s^2"),
            "{e}"
        );
        for bad in ["-2", "0", "nan", "inf"] {
            let e = bad.parse::<Scale>().unwrap_err();
            assert!(matches!(e, SignalError::Factor(_)), "{bad}: {e:?}");
            assert!(e.to_string().contains("not positive and finite"), "{e}");
        }
    }
}
