//! Dimensions, an exact unit table and dimensional analysis for sulky expressions.
//!
//! A sulky model may write every value with a unit (`14 [in]`, `4200 [lbf/ft]`); with
//! `units: si` everything is converted to SI when it is read and every expression is checked
//! for dimensional consistency before any equation is derived. This crate supplies the three
//! pieces: [`Dim`], the [unit table](UNITS) with [`resolve`] and [`SiUnits`], and
//! [`dimension_of`] / [`check_dimension`].
//!
//! # Example
//!
//! The exact NIST factors (1 ft = 0.3048 m, 1 lbf = 0.45359237 kg × 9.80665 m/s²), unit
//! literals converted to SI when an expression is lowered, and the dimension of √(k/m):
//!
//! ```
//! use sulky_expr::{Pool, Scope};
//! use sulky_units::{Dim, SiUnits, dimension_of, resolve_str};
//! # fn main() -> Result<(), sulky_expr::Diagnostics> {
//! assert_eq!(resolve_str("ft")?, (0.3048, Dim::LENGTH));
//! assert_eq!(resolve_str("lbf")?, (4.4482216152605, Dim::FORCE));
//! assert_eq!(resolve_str("lb")?.1, Dim::MASS); // `lb` is the pound-mass
//!
//! let scope = Scope { units: &SiUnits, ..Scope::default() };
//! let mut pool = Pool::new();
//! let e = pool.parse("1 [ft] + 12 [in]", &scope)?;
//! assert!((pool.as_num(e).unwrap() - 0.6096).abs() < 1e-15);
//!
//! let symbols = |name: &str| match name {
//!     "k" => Some(Dim::STIFFNESS),
//!     "m" => Some(Dim::MASS),
//!     _ => None,
//! };
//! let omega = sulky_expr::parse("sqrt(k/m)")?;
//! assert_eq!(dimension_of(&omega, &symbols)?, Dim::FREQUENCY);
//! let wrong = sulky_expr::parse("sqrt(k/m) + 1 [m]")?;
//! assert!(dimension_of(&wrong, &symbols).is_err());
//! # Ok(())
//! # }
//! ```
//!
//! # Design decisions
//!
//! **Dimensions are exponent vectors over the seven SI bases plus angle, with exact rational
//! exponents.** `sqrt` halves exponents (`sqrt(k/m)` is a frequency only because the halves
//! cancel), so integers are not enough; floats are not either, since dimensions are compared
//! for equality and hashed. [`Rational`] arithmetic is checked, so a hostile exponent such as
//! `x^1e9` is a diagnostic, not an overflow. An exponent written as a decimal must be a simple
//! fraction (`1.5` is `3/2`); `x^pi` of a dimensional `x` has no dimension and is refused.
//!
//! **Angle is tracked, and ignored when dimensions are compared.** The SI defines the radian
//! as m/m: an angle is a pure number. Treating it as strictly dimensionless would lose the word
//! "angle" in messages and the `rad` in printed units; treating it as a true base would reject
//! `R*theta - x1` (an arc length, m·rad, minus a length) and `sin(w*t)` with `w` in Hz. So
//! [`Dim`] carries an angle exponent, and [`compatible`], which decides what may be added,
//! compared or passed to `sin`, ignores it. A sum of terms that differ only in angle has the
//! angle-free dimension (`R*theta - x1` is a length). The trap this leaves open is Hz versus
//! rad/s: `1 [Hz]` is 1/s, so `sin(f*t)` with `f` in Hz is `sin` of `f` radians per second;
//! write `sin(2*pi*f*t)`. No dimension system can catch that (nor degrees used as radians:
//! `deg` is converted to radians when read).
//!
//! **The table holds the exact NIST factors, correctly rounded.** Factors are those of NIST
//! SP 811 (2008), Appendix B.8. The inch, foot, yard, mile, pound and standard gravity are exact
//! decimals; units defined through them (`lbf` = lb·g0, `slug` = lbf·s²/ft, `psi` = lbf/in²,
//! `deg`, `rev`, `rpm`) carry the double nearest their exact value, which the tests prove with
//! integer arithmetic, rather than a product of rounded factors. A composite unit in brackets
//! (`lbf*s/ft`) is multiplied out at read time and is within a few ulps of exact.
//!
//! **`lb` is a mass.** `lb` and `lbm` are the pound-mass, `lbf` the pound-force, as in
//! NIST SP 811. Old code (the thesis's MATLAB) uses `lb` for both; writing a force in `lb` is a
//! dimension error here, and [`check_dimension`] says "write `lbf`".
//!
//! **Names in the table win over prefixes.** SI prefixes (p n u µ m c d k M G T) apply to
//! `m g s N J W Pa Hz rad` only, and a name in the table is never re-read as prefix + unit, so
//! `min` is the minute, `mm` the millimetre and `ms` the millisecond.
//!
//! **Every problem at once, each at its span.** [`resolve`] reports every unknown unit with a
//! "did you mean"; [`dimension_of`] every mismatch, at the sub-expression that causes it, with
//! the expected and found dimensions. A sub-expression that is already wrong reports nothing
//! more, so one mistake gives one message.
//!
//! # References
//!
//! - A. Thompson and B. N. Taylor, *Guide for the Use of the International System of Units
//!   (SI)*, NIST Special Publication 811, 2008 edition, Appendix B.8 (conversion factors).
//! - BIPM, *The International System of Units (SI)*, 9th edition, 2019: Table 7 (prefixes) and
//!   section 2.3.3 (the radian as the coherent unit m/m).
//! - The table is cross-checked against the pint library (`scripts/oracle/units_reference.py`,
//!   `tests/pint_reference.rs`).

mod analysis;
mod dim;
mod rational;
mod resolve;
mod table;

pub use analysis::{check_dimension, dimension_of, mismatch_help};
pub use dim::{Base, Dim, compatible};
pub use rational::{MAX_EXPONENT_DENOMINATOR, Rational};
pub use resolve::{SiUnits, resolve, resolve_str};
pub use table::{PREFIXES, Prefix, UNITS, Unit, UnitDef, known_names, lookup, unit_def};
