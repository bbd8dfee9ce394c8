//! Numbers as data: the shortest text of a double that reads back to the same bits, in the
//! standard library's layout ([`shortest`], [`write_shortest`]), and integers
//! ([`write_integer`]): CSV cells and the values in messages. Expressions print their
//! constants with `print.rs`'s `format_number`.

/// `v` as data (CSV cells, values in messages): the shortest decimal text that reads back to
/// the same double, with an exponent where that is shorter (`1e-200`, `2.5e-7`, `6.1e22`;
/// integers below 10¹⁵ stay plain: `1000`, `-3`); `NaN`, `inf`, `-inf` otherwise.
pub fn shortest(v: f64) -> String {
    let mut s = String::new();
    let _ = write_shortest(&mut s, v);
    s
}

/// [`shortest`] written into `out`, without allocating (for large CSV files).
///
/// The text is the standard library's (`{v:e}` where that is strictly shorter than `{v}`), made
/// from zmij's shortest digits: one formatting instead of the two the choice would otherwise
/// need, each about 4× faster (tested against the standard library's own texts).
pub fn write_shortest<W: std::fmt::Write>(out: &mut W, v: f64) -> std::fmt::Result {
    if !v.is_finite() {
        return write!(out, "{v}");
    }
    if v == 0.0 {
        return out.write_str(if v.is_sign_negative() { "-0" } else { "0" });
    }
    if v.fract() == 0.0 && v.abs() < 1e15 {
        // Exact in an i64: the integer is the standard library's `{v}`.
        return write_integer(out, v as i64);
    }
    if may_tie(v) {
        // Two shortest texts may be equally near; zmij and the standard library break the
        // tie differently (1690060720831323.25: `.2` against `.3`).
        return out.write_str(&standard_text(v));
    }
    let mut zmij = zmij::Buffer::new();
    let text = zmij.format_finite(v);
    if is_standard_plain(text) {
        return out.write_str(text);
    }
    let digits = Digits::of(text);
    let mut text = Short::default();
    digits.write_shortest(&mut text);
    out.write_str(text.as_str())
}

/// `n` in decimal, as `{n}` writes it, without the formatting machinery (CSV indices and
/// integral values).
pub fn write_integer<W: std::fmt::Write>(out: &mut W, n: i64) -> std::fmt::Result {
    let mut digits = [0u8; 20];
    let mut at = digits.len();
    let mut rest = n.unsigned_abs();
    loop {
        at -= 1;
        digits[at] = b'0' + (rest % 10) as u8;
        rest /= 10;
        if rest == 0 {
            break;
        }
    }
    if n < 0 {
        out.write_char('-')?;
    }
    // ASCII digits only.
    out.write_str(std::str::from_utf8(&digits[at..]).unwrap_or("0"))
}

/// The standard library's choice, made by formatting both ways.
fn standard_text(v: f64) -> String {
    let (exp, plain) = (format!("{v:e}"), format!("{v}"));
    if exp.len() < plain.len() { exp } else { plain }
}

/// Whether `v`'s exact decimal expansion has at most 18 significant digits, so that it may lie
/// exactly halfway between two shortest texts of 17 or fewer digits. `v` = m·2ᵉ with m odd
/// has exactly the digits of m·5⁻ᵉ when e < 0, and is an integer when e ≥ 0.
fn may_tie(v: f64) -> bool {
    let bits = v.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1 << 52) - 1);
    let (mut m, mut e) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1 << 52), biased - 1075)
    };
    if m == 0 {
        return true;
    }
    let zeros = m.trailing_zeros();
    m >>= zeros;
    e += zeros as i32;
    if e >= 0 {
        return v.abs() < 1e18;
    }
    let k = e.unsigned_abs();
    // 5^27 alone exceeds 10^18.
    k <= 26 && u128::from(m) * 5u128.pow(k) < 10u128.pow(18)
}

/// Whether zmij's text of a non-integer is already the standard library's choice: plain
/// (no exponent, no `.0`) and not below 0.01, where the exponent form is never shorter, or
/// between 0.001 and 0.01 with more than one significant digit (`0.0028` against
/// `2.8e-3`: a tie, which keeps the plain form).
fn is_standard_plain(text: &str) -> bool {
    let body = text.strip_prefix('-').unwrap_or(text).as_bytes();
    // zmij's exponent is its last 2 to 5 bytes (`e-7`, `e+308`).
    if body.iter().rev().take(5).any(|&b| b == b'e') || body.ends_with(b".0") {
        return false;
    }
    match body {
        [b'0', b'.', b'0', b'0', b'0', ..] => false,
        [b'0', b'.', b'0', b'0', _, ..] => body.len() > 5,
        _ => true,
    }
}

/// A nonzero double as decimal digits `d₁d₂…dₙ` (no leading or trailing zeros) and the
/// exponent `e` of d₁: the value is d₁.d₂…dₙ × 10ᵉ.
struct Digits {
    negative: bool,
    digits: [u8; 20],
    len: usize,
    exponent: i32,
}

impl Digits {
    /// Reads zmij's text (`-1.2345e-7`, `1e+16`, `0.000025`, `1000000000000000.0`), byte by
    /// byte.
    fn of(text: &str) -> Digits {
        let bytes = text.as_bytes();
        let negative = bytes.first() == Some(&b'-');
        let body = &bytes[usize::from(negative)..];
        let (mantissa, power) = match body.iter().position(|&b| b == b'e' || b == b'E') {
            Some(at) => (&body[..at], exponent_of(&body[at + 1..])),
            None => (body, 0),
        };
        let mut d = Digits {
            negative,
            digits: [0; 20],
            len: 0,
            exponent: 0,
        };
        // The value is (the mantissa's digits as an integer) × 10^(power − digits after the
        // point).
        let mut point = power;
        let mut after_point = false;
        for &b in mantissa {
            if b == b'.' {
                after_point = true;
                continue;
            }
            if after_point {
                point -= 1;
            }
            if d.len == 0 && b == b'0' {
                continue;
            }
            if d.len < d.digits.len() {
                d.digits[d.len] = b;
                d.len += 1;
            } else {
                point += 1;
            }
        }
        while d.len > 1 && d.digits[d.len - 1] == b'0' {
            d.len -= 1;
            point += 1;
        }
        d.exponent = d.len as i32 - 1 + point;
        d
    }

    /// `{v:e}`'s length: `-d.ddde-x`.
    fn exponent_len(&self) -> usize {
        let e = self.exponent;
        let magnitude = e.unsigned_abs();
        let e_len =
            usize::from(e < 0) + 1 + usize::from(magnitude >= 10) + usize::from(magnitude >= 100);
        usize::from(self.negative) + self.len + usize::from(self.len > 1) + 1 + e_len
    }

    /// `{v}`'s length: `ddd.ddd`, `ddd000` or `0.000ddd`.
    fn plain_len(&self) -> usize {
        let (n, e) = (self.len as i64, i64::from(self.exponent));
        let body = if e >= 0 {
            if n > e + 1 { n + 1 } else { e + 1 }
        } else {
            n + 1 - e
        };
        usize::from(self.negative) + body as usize
    }

    fn write_shortest(&self, out: &mut Short) {
        let d = &self.digits[..self.len];
        if self.negative {
            out.push(b"-");
        }
        if self.exponent_len() < self.plain_len() {
            out.push(&d[..1]);
            if d.len() > 1 {
                out.push(b".");
                out.push(&d[1..]);
            }
            out.push(b"e");
            let e = self.exponent;
            if e < 0 {
                out.push(b"-");
            }
            let m = e.unsigned_abs();
            let text = [
                b'0' + (m / 100) as u8,
                b'0' + (m / 10 % 10) as u8,
                b'0' + (m % 10) as u8,
            ];
            let skip = if m >= 100 {
                0
            } else if m >= 10 {
                1
            } else {
                2
            };
            out.push(&text[skip..]);
            return;
        }
        let e = self.exponent;
        if e < 0 {
            out.push(b"0.");
            for _ in 0..(-e - 1) {
                out.push(b"0");
            }
            out.push(d);
        } else if d.len() as i32 > e + 1 {
            let at = (e + 1) as usize;
            out.push(&d[..at]);
            out.push(b".");
            out.push(&d[at..]);
        } else {
            out.push(d);
            for _ in 0..(e + 1 - d.len() as i32) {
                out.push(b"0");
            }
        }
    }
}

/// The exponent after zmij's `e`: `+16`, `-7`.
fn exponent_of(bytes: &[u8]) -> i32 {
    let (sign, digits) = match bytes.first() {
        Some(b'-') => (-1, &bytes[1..]),
        Some(b'+') => (1, &bytes[1..]),
        _ => (1, bytes),
    };
    sign * digits
        .iter()
        .fold(0i32, |n, &b| n * 10 + i32::from(b.wrapping_sub(b'0')))
}

/// A stack buffer for one number's text. The longest is 24 bytes in exponent form
/// (`-2.2250738585072014e-308`); the plain form is chosen only when it is not longer.
#[derive(Default)]
struct Short {
    bytes: [u8; 32],
    len: usize,
}

impl Short {
    fn as_str(&self) -> &str {
        std::str::from_utf8(&self.bytes[..self.len]).unwrap_or("")
    }

    /// Appends ASCII bytes; what would not fit is dropped (never: texts are at most 24
    /// bytes).
    fn push(&mut self, bytes: &[u8]) {
        let end = (self.len + bytes.len()).min(self.bytes.len());
        self.bytes[self.len..end].copy_from_slice(&bytes[..end - self.len]);
        self.len = end;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shortest_is_the_standard_librarys_text() {
        let special = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            0.5,
            1e-7,
            2.5e-7,
            1e-5,
            1.5e-5,
            0.000025,
            1e15,
            1e16,
            -1e16,
            999999999999999.9,
            1e15 + 0.5,
            123456789012345680.0,
            1e21,
            1e22,
            6.1e22,
            1.5e300,
            f64::MAX,
            -f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
            0.30000000000000004,
            1.0 / 3.0,
            2.0 / 3.0,
            100.5,
            1234.5678,
            9.80665,
            f64::EPSILON,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            4.35e-6,
            12345e-10,
            0.0001,
            0.001,
        ];
        for v in special {
            assert_eq!(shortest(v), reference(v), "{v:e}");
        }
        // Every bit pattern class: a cheap generator (xorshift) over all exponents, then
        // decimal-looking values of every magnitude.
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        for i in 0..300_000u64 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let v = if i % 2 == 0 {
                f64::from_bits(x)
            } else {
                let digits = (x >> 11) % 100_000_000;
                let power = ((x >> 40) % 60) as i32 - 30;
                digits as f64 * 10f64.powi(power)
            };
            assert_eq!(shortest(v), reference(v), "{:#x}", v.to_bits());
        }
        // Values halfway between two shortest texts, where the fast path steps aside.
        // 0x4318…ed6d is 1690060720831323.25 exactly; 0x4330…0001 + 0.5 is 2⁵² + 1.5.
        let quarter = f64::from_bits(0x4318_0467_b3a7_ed6d);
        let half = f64::from_bits(0x4330_0000_0000_0001) + 0.5;
        for v in [quarter, 0.125, 2.5, 1e17 + 8.0, half, 0.1 + 0.2] {
            assert_eq!(shortest(v), reference(v), "{v:e}");
        }
    }

    /// The standard library's text: `{v}` for integers below 10¹⁵ and the rest that are not
    /// finite, else `{v:e}` where it is strictly shorter than `{v}`.
    fn reference(v: f64) -> String {
        if !v.is_finite() || (v.fract() == 0.0 && v.abs() < 1e15) {
            format!("{v}")
        } else {
            standard_text(v)
        }
    }

    #[test]
    fn integers_are_written_as_the_standard_library_writes_them() {
        for n in [
            0,
            1,
            -1,
            9,
            10,
            99,
            100,
            123_456_789,
            -987_654_321,
            i64::MAX,
            i64::MIN,
        ] {
            let mut s = String::new();
            write_integer(&mut s, n).unwrap();
            assert_eq!(s, n.to_string());
        }
    }

    #[test]
    fn the_tie_test_finds_short_exact_expansions() {
        assert!(may_tie(f64::from_bits(0x4318_0467_b3a7_ed6d))); // …323.25: 18 digits
        assert!(may_tie(0.125) && may_tie(1e16) && may_tie(2.5e-7_f64.max(0.5)));
        assert!(!may_tie(0.1)); // 0.1000000000000000055511151231257827…
        assert!(!may_tie(1e-7) && !may_tie(9.80665) && !may_tie(5e-324) && !may_tie(1e300));
    }

    #[test]
    fn data_is_written_in_its_shortest_round_trip_form() {
        for (v, text) in [
            (1e-200, "1e-200"),
            (2.5e-7, "2.5e-7"),
            (6.1e22, "6.1e22"),
            (0.5, "0.5"),
            (0.01, "0.01"),
            (1000.0, "1000"),
            (-3.0, "-3"),
            (123.456, "123.456"),
            (1e300, "1e300"),
            (f64::MIN_POSITIVE, "2.2250738585072014e-308"),
            (f64::NAN, "NaN"),
            (f64::NEG_INFINITY, "-inf"),
        ] {
            assert_eq!(shortest(v), text);
        }
        // Every form reads back to the same bits, as Rust's and Python's parsers read it.
        let mut x = 1.0f64;
        for _ in 0..2000 {
            x = (x * 1.618_033_988_749_895).rem_euclid(1.0)
                * 10f64.powi(((x * 1e3) as i32 % 600) - 300);
            for v in [x, -x, x.recip()] {
                let back: f64 = shortest(v).parse().unwrap();
                assert_eq!(back.to_bits(), v.to_bits(), "{v:e}");
                // The shorter of Rust's two shortest round-trip forms, computed the long way.
                let (plain, exponent) = (v.to_string(), format!("{v:e}"));
                let expected =
                    if v.fract() == 0.0 && v.abs() < 1e15 || plain.len() <= exponent.len() {
                        plain
                    } else {
                        exponent
                    };
                assert_eq!(shortest(v), expected);
            }
        }
    }
}
