//! Small exact fractions, the exponents of a [`Dim`](crate::Dim).
//!
//! Exponents are rational because `sqrt` halves them (`sqrt(k/m)` of a stiffness over a mass
//! is a frequency, but `sqrt(m)` alone is `m^(1/2)`). Arithmetic is checked: a result that does
//! not fit returns `None`, so exponents from hostile input become a diagnostic, never a panic.

use std::fmt;

/// The largest denominator [`Rational::approximate`] accepts for an exponent written as a
/// decimal (`x^1.5` is `x^(3/2)`; `x^0.7072` has no denominator this small and is refused).
pub const MAX_EXPONENT_DENOMINATOR: i32 = 100;

/// An exact fraction `num/den` in lowest terms with `den > 0`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Rational {
    num: i32,
    den: i32,
}

impl Rational {
    /// Zero.
    pub const ZERO: Rational = Rational { num: 0, den: 1 };
    /// One.
    pub const ONE: Rational = Rational { num: 1, den: 1 };

    /// The integer `n`.
    pub const fn integer(n: i32) -> Rational {
        Rational { num: n, den: 1 }
    }

    /// `num/den` in lowest terms, or `None` when `den` is zero or the result does not fit.
    pub fn new(num: i32, den: i32) -> Option<Rational> {
        Rational::reduce(i128::from(num), i128::from(den))
    }

    /// The numerator (carries the sign).
    pub fn num(self) -> i32 {
        self.num
    }

    /// The denominator, always positive.
    pub fn den(self) -> i32 {
        self.den
    }

    /// Whether this is zero.
    pub fn is_zero(self) -> bool {
        self.num == 0
    }

    /// The integer this equals, if it is one.
    pub fn as_integer(self) -> Option<i32> {
        (self.den == 1).then_some(self.num)
    }

    /// The value as a double.
    pub fn to_f64(self) -> f64 {
        f64::from(self.num) / f64::from(self.den)
    }

    /// `self + other`, or `None` on overflow.
    pub fn checked_add(self, other: Rational) -> Option<Rational> {
        if self.den == 1 && other.den == 1 {
            // Most exponents are integers: no common denominator, no 128-bit gcd.
            return self.num.checked_add(other.num).map(Rational::integer);
        }
        // In i128 nothing here can overflow; `reduce` checks that the result fits.
        let num = i128::from(self.num) * i128::from(other.den)
            + i128::from(other.num) * i128::from(self.den);
        Rational::reduce(num, i128::from(self.den) * i128::from(other.den))
    }

    /// `self - other`, or `None` on overflow.
    pub fn checked_sub(self, other: Rational) -> Option<Rational> {
        self.checked_add(other.checked_neg()?)
    }

    /// `self * other`, or `None` on overflow.
    pub fn checked_mul(self, other: Rational) -> Option<Rational> {
        if self.den == 1 && other.den == 1 {
            return self.num.checked_mul(other.num).map(Rational::integer);
        }
        Rational::reduce(
            i128::from(self.num) * i128::from(other.num),
            i128::from(self.den) * i128::from(other.den),
        )
    }

    /// `-self`, or `None` on overflow.
    pub fn checked_neg(self) -> Option<Rational> {
        Some(Rational {
            num: self.num.checked_neg()?,
            den: self.den,
        })
    }

    /// The simplest fraction within `1e-9` (relative, at least absolute `1e-9`) of `x` whose
    /// denominator is at most [`MAX_EXPONENT_DENOMINATOR`]; `None` for values with no such
    /// fraction (`pi`, `sqrt(2)`, `0.7072`), for non-finite values and for values too large.
    ///
    /// ```
    /// use sulky_units::Rational;
    /// assert_eq!(Rational::approximate(1.5), Rational::new(3, 2));
    /// assert_eq!(Rational::approximate(1.0 / 3.0), Rational::new(1, 3));
    /// assert_eq!(Rational::approximate(std::f64::consts::PI), None);
    /// ```
    pub fn approximate(x: f64) -> Option<Rational> {
        if !x.is_finite() || x.abs() > 1e6 {
            return None;
        }
        let tolerance = 1e-9 * x.abs().max(1.0);
        // Continued-fraction convergents give the best approximations with small denominators.
        let (mut p0, mut q0, mut p1, mut q1) = (0i64, 1i64, 1i64, 0i64);
        let mut rest = x;
        for _ in 0..64 {
            let a = rest.floor();
            // |a| ≤ 1e6 on the first step; later steps only grow while the denominator is small.
            if !a.is_finite() || a.abs() > 1e12 {
                return None;
            }
            let a_int = a as i64;
            let p2 = a_int.checked_mul(p1)?.checked_add(p0)?;
            let q2 = a_int.checked_mul(q1)?.checked_add(q0)?;
            if q2 > i64::from(MAX_EXPONENT_DENOMINATOR) {
                return None;
            }
            let close = (p2 as f64 / q2 as f64 - x).abs() <= tolerance;
            if close {
                return Rational::reduce(i128::from(p2), i128::from(q2));
            }
            (p0, q0, p1, q1) = (p1, q1, p2, q2);
            let frac = rest - a;
            if frac <= 0.0 {
                return None;
            }
            rest = 1.0 / frac;
        }
        None
    }

    fn reduce(num: i128, den: i128) -> Option<Rational> {
        if den == 0 {
            return None;
        }
        let g = gcd(num.unsigned_abs(), den.unsigned_abs()).max(1);
        let g = i128::try_from(g).ok()?;
        let (mut num, mut den) = (num / g, den / g);
        if den < 0 {
            num = num.checked_neg()?;
            den = den.checked_neg()?;
        }
        Some(Rational {
            num: i32::try_from(num).ok()?,
            den: i32::try_from(den).ok()?,
        })
    }
}

fn gcd(mut a: u128, mut b: u128) -> u128 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

impl fmt::Display for Rational {
    /// `2`, `-1`, `1/2`, `-3/2`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "{}/{}", self.num, self.den)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn r(n: i32, d: i32) -> Rational {
        Rational::new(n, d).unwrap()
    }

    #[test]
    fn fractions_are_kept_in_lowest_terms() {
        assert_eq!(r(2, 4), r(1, 2));
        assert_eq!(r(3, -6), r(-1, 2));
        assert_eq!(r(-3, -6).den(), 2);
        assert_eq!(Rational::new(1, 0), None);
        assert_eq!(r(6, 3).as_integer(), Some(2));
        assert_eq!(r(1, 2).as_integer(), None);
    }

    #[test]
    fn arithmetic_is_exact_and_checked() {
        assert_eq!(r(1, 2).checked_add(r(1, 3)), Some(r(5, 6)));
        assert_eq!(r(1, 2).checked_sub(r(1, 2)), Some(Rational::ZERO));
        assert_eq!(r(2, 3).checked_mul(r(3, 4)), Some(r(1, 2)));
        assert_eq!(Rational::integer(i32::MAX).checked_add(Rational::ONE), None);
        assert_eq!(Rational::integer(i32::MIN).checked_neg(), None);
        assert_eq!(
            Rational::integer(i32::MAX).checked_mul(Rational::integer(2)),
            None
        );
    }

    #[test]
    fn decimals_become_simple_fractions() {
        assert_eq!(Rational::approximate(2.0), Some(Rational::integer(2)));
        assert_eq!(Rational::approximate(-1.0), Some(Rational::integer(-1)));
        assert_eq!(Rational::approximate(0.0), Some(Rational::ZERO));
        assert_eq!(Rational::approximate(0.5), Some(r(1, 2)));
        assert_eq!(Rational::approximate(-1.5), Some(r(-3, 2)));
        assert_eq!(Rational::approximate(0.25), Some(r(1, 4)));
        assert_eq!(Rational::approximate(2.0 / 3.0), Some(r(2, 3)));
        assert_eq!(Rational::approximate(1.0 / 97.0), Some(r(1, 97)));
    }

    #[test]
    fn irrational_looking_values_are_refused() {
        assert_eq!(Rational::approximate(std::f64::consts::PI), None);
        assert_eq!(Rational::approximate(std::f64::consts::SQRT_2), None);
        assert_eq!(Rational::approximate(0.7072), None);
        assert_eq!(Rational::approximate(0.001), None);
        assert_eq!(Rational::approximate(f64::NAN), None);
        assert_eq!(Rational::approximate(f64::INFINITY), None);
        assert_eq!(Rational::approximate(1e300), None);
    }

    #[test]
    fn display_is_compact() {
        assert_eq!(r(3, 1).to_string(), "3");
        assert_eq!(r(-1, 2).to_string(), "-1/2");
    }
}
