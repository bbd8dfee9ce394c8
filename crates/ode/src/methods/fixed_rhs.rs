//! The right-hand side of a small linear system as fixed-size arithmetic.
//!
//! A linear model with constant coefficients whose forcing splits into a constant, a ramp and
//! sinusoids has, once its parameters are set, the first-order form
//!
//! ```text
//! y' = A·y + c + d·t + Σ_r (s_r·sin(ω_r·t) + k_r·cos(ω_r·t))
//! ```
//!
//! with every coefficient a number ([`LinearRhs`], which [`sulky_system::System::linear_rhs`] gives).
//! [`sulky_system::Mechanical`] evaluates that through its general machinery: the forcing's
//! coefficients in the residual's rows, sparse products by rows, the division by the mass, a
//! finiteness check and a dispatch on the model's form at every call. For a handful of states
//! that machinery costs more than the arithmetic, where a right-hand side written by hand
//! over fixed-size vectors is a few dozen instructions inlined into the method's stage loop.
//!
//! [`Fixed`] is that hand-written form for any such system of up to [`MAX_FIXED`] states and
//! [`MAX_RATES`] rates: the state padded with a zero to an even length N, the leading rows that
//! copy a velocity (q' = v) kept as copies, the others evaluated two at a time, with the
//! forcing's coefficients mapped into the state once. Its loops have lengths the compiler
//! knows, so they unroll and vectorise. The sines and cosines come from the caller
//! ([`Fixed::phases`] at one time, [`Fixed::phases_after`] rotated from there to a nearby one
//! by a short series), so that Dormand–Prince calls `sin_cos` once per step rather than at
//! every stage. The padding stays zero (its rows of A and of the forcing are zero). Nothing is
//! checked: a value that is not finite shows in the step's error estimate, and the method then
//! repeats the step through [`sulky_system::System::rhs`], which names the equation and the cause.

use sulky_system::LinearRhs;

/// The most states Dormand–Prince's fixed-size form of a linear right-hand side takes.
pub const MAX_FIXED: usize = 16;

/// A [`LinearRhs`] of at most N states over arrays of length N (see the module documentation).
///
/// Mechanical systems in first-order form begin with rows that copy a velocity (q' = v):
/// those rows are copies. The rest are evaluated two rows at a time, the pair's entries of A
/// interleaved by column, which is the SIMD width of the baseline x86-64 target: a row pair
/// costs one multiply-add of two lanes per column, and no instruction goes to the copied rows.
#[derive(Clone, Debug)]
pub(crate) struct Fixed<const N: usize> {
    /// dy_i = y[copies[i]] for the leading rows i < copies.len() (an even number).
    copies: Vec<usize>,
    /// The other rows, two at a time from row copies.len() (the last one with the padding row
    /// when the dimension is odd).
    pairs: Vec<Pair<N>>,
    /// ω_r, at most [`MAX_RATES`].
    rates: Vec<f64>,
    /// Whether some row has a ramp.
    ramp: bool,
}

/// Rows r and r + 1 of [`Fixed`]: each value a pair (row r, row r + 1).
#[derive(Clone, Debug)]
struct Pair<const N: usize> {
    /// The entries of A by column.
    a: [[f64; 2]; N],
    constant: [f64; 2],
    slope: [f64; 2],
    /// (r, [s_r, k_r]) for the first `forced` rates r that force the pair.
    waves: [(usize, [[f64; 2]; 2]); MAX_RATES],
    forced: usize,
}

/// The most distinct rates the fixed form takes (more are left to the general form).
pub(crate) const MAX_RATES: usize = 4;

/// sin(ω_r·t) and cos(ω_r·t) per rate, as [`Fixed::phases`] gives them.
pub(crate) type Phases = [[f64; 2]; MAX_RATES];

impl<const N: usize> Fixed<N> {
    /// N.
    pub(crate) fn len(&self) -> usize {
        N
    }

    fn new(rhs: &LinearRhs) -> Box<Fixed<N>> {
        let n = rhs.dim();
        // Rows that are q_i' = y_j: one entry, a 1, and no forcing.
        let copy_of = |i: usize| {
            let forced = rhs.constant[i] != 0.0
                || rhs.slope[i] != 0.0
                || rhs
                    .waves
                    .iter()
                    .any(|w| w.on_sin[i] != 0.0 || w.on_cos[i] != 0.0);
            let mut entries = (0..n).filter(|&j| rhs.a[(i, j)] != 0.0);
            match (entries.next(), entries.next()) {
                (Some(j), None) if rhs.a[(i, j)].to_bits() == 1f64.to_bits() && !forced => Some(j),
                _ => None,
            }
        };
        let mut copies: Vec<usize> = (0..n).map_while(copy_of).collect();
        copies.truncate(copies.len() & !1);
        let value = |v: &[f64], i: usize| if i < n { v[i] } else { 0.0 };
        // The last pair takes the padding row when n is odd.
        let pairs = (copies.len()..n)
            .step_by(2)
            .map(|r| {
                let pair = |v: &[f64]| [value(v, r), value(v, r + 1)];
                let mut a = [[0.0; 2]; N];
                for (j, a) in a.iter_mut().enumerate().take(n) {
                    for (lane, a) in a.iter_mut().enumerate() {
                        if r + lane < n {
                            *a = rhs.a[(r + lane, j)];
                        }
                    }
                }
                let mut waves = [(0, [[0.0; 2]; 2]); MAX_RATES];
                let mut forced = 0;
                for (rate, w) in rhs.waves.iter().enumerate() {
                    let sk = [pair(&w.on_sin), pair(&w.on_cos)];
                    if sk.iter().flatten().any(|&v| v != 0.0) {
                        waves[forced] = (rate, sk);
                        forced += 1;
                    }
                }
                Pair {
                    a,
                    constant: pair(&rhs.constant),
                    slope: pair(&rhs.slope),
                    waves,
                    forced,
                }
            })
            .collect();
        Box::new(Fixed {
            copies,
            pairs,
            rates: rhs.waves.iter().map(|w| w.rate).collect(),
            ramp: rhs.slope.iter().any(|&d| d != 0.0),
        })
    }

    /// sin(ω_r·t) and cos(ω_r·t) of every rate.
    #[inline(always)]
    pub(crate) fn phases(&self, t: f64) -> Phases {
        let mut out = [[0.0; 2]; MAX_RATES];
        for (o, &rate) in out.iter_mut().zip(&self.rates) {
            let (sin, cos) = (rate * t).sin_cos();
            *o = [sin, cos];
        }
        out
    }

    /// The phases at t + dt from those at t (`base`): each rotated by ω·dt, whose sine and
    /// cosine are a short series while |ω·dt| ≤ 1 (a Dormand–Prince step's stages lie within
    /// one step of its start, which is that close for any forcing the step resolves); further
    /// out, `sin_cos` of ω·(t + dt) itself, given as `at`.
    #[inline(always)]
    pub(crate) fn phases_after(&self, base: &Phases, dt: f64, at: f64) -> Phases {
        let mut out = [[0.0; 2]; MAX_RATES];
        for ((o, &[sin, cos]), &rate) in out.iter_mut().zip(base).zip(&self.rates) {
            let x = rate * dt;
            *o = if x.abs() <= 1.0 {
                let (s, c) = small_sin_cos(x);
                [sin * c + cos * s, cos * c - sin * s]
            } else {
                let (sin, cos) = (rate * at).sin_cos();
                [sin, cos]
            };
        }
        out
    }

    /// dy = f(t, y) over the first N components of y and dy (which must have at least N), with
    /// `phases` = [`Fixed::phases`] at t.
    #[inline(always)]
    pub(crate) fn eval(&self, t: f64, phases: &Phases, y: &[f64], dy: &mut [f64]) {
        let (y, dy) = (&y[..N], &mut dy[..N]);
        for (d, &j) in dy.iter_mut().zip(&self.copies) {
            *d = y[j];
        }
        let mut wide = [[0.0; 2]; N];
        for j in 0..N {
            wide[j] = [y[j], y[j]];
        }
        let first = self.copies.len();
        for (p, pair) in self.pairs.iter().enumerate() {
            let mut acc = pair.constant;
            if self.ramp {
                for lane in 0..2 {
                    acc[lane] += pair.slope[lane] * t;
                }
            }
            for &(rate, [s, k]) in &pair.waves[..pair.forced] {
                let [sin, cos] = phases[rate];
                for lane in 0..2 {
                    acc[lane] += s[lane] * sin + k[lane] * cos;
                }
            }
            for j in 0..N {
                for lane in 0..2 {
                    acc[lane] += pair.a[j][lane] * wide[j][lane];
                }
            }
            let r = first + 2 * p;
            dy[r..r + 2].copy_from_slice(&acc);
        }
    }
}

/// sin x and cos x for |x| ≤ 1 by their Taylor series in Horner form, as far as the first term
/// left out is below 5e-17 of the value (a quarter of its last bit): through x⁹ and x¹⁰ while
/// |x| ≤ 1/8, x¹¹ and x¹² while |x| ≤ 1/4, x¹³ and x¹⁴ while |x| ≤ 1/2, x¹⁷ and x¹⁸ up to 1.
/// The coefficients are (−1)^k/(2k+1)! and (−1)^k/(2k)!.
#[inline(always)]
fn small_sin_cos(x: f64) -> (f64, f64) {
    const SIN: [f64; 9] = [
        1.0,
        -1.0 / 6.0,
        1.0 / 120.0,
        -1.0 / 5040.0,
        1.0 / 362_880.0,
        -1.0 / 39_916_800.0,
        1.0 / 6_227_020_800.0,
        -1.0 / 1_307_674_368_000.0,
        1.0 / 355_687_428_096_000.0,
    ];
    const COS: [f64; 10] = [
        1.0,
        -1.0 / 2.0,
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40_320.0,
        -1.0 / 3_628_800.0,
        1.0 / 479_001_600.0,
        -1.0 / 87_178_291_200.0,
        1.0 / 20_922_789_888_000.0,
        -1.0 / 6_402_373_705_728_000.0,
    ];
    /// The series through SIN[K − 1] and COS[K], unrolled.
    #[inline(always)]
    fn series<const K: usize>(x: f64) -> (f64, f64) {
        let x2 = x * x;
        let (mut sin, mut cos) = (SIN[K - 1], COS[K]);
        for k in (0..K - 1).rev() {
            sin = SIN[k] + x2 * sin;
            cos = COS[k + 1] + x2 * cos;
        }
        (x * sin, COS[0] + x2 * cos)
    }
    let a = x.abs();
    if a <= 0.125 {
        series::<5>(x)
    } else if a <= 0.25 {
        series::<6>(x)
    } else if a <= 0.5 {
        series::<7>(x)
    } else {
        series::<9>(x)
    }
}

/// A [`Fixed`] of the smallest even length that holds the system (rows go in pairs).
#[derive(Clone, Debug)]
pub(crate) enum FixedRhs {
    N2(Box<Fixed<2>>),
    N4(Box<Fixed<4>>),
    N6(Box<Fixed<6>>),
    N8(Box<Fixed<8>>),
    N10(Box<Fixed<10>>),
    N12(Box<Fixed<12>>),
    N14(Box<Fixed<14>>),
    N16(Box<Fixed<16>>),
}

/// `$body` with `$f` bound to the [`Fixed`] inside the [`FixedRhs`] `$rhs`, whatever its length
/// (one copy of `$body` per length, each compiled for its N).
macro_rules! with_fixed {
    ($rhs:expr, $f:ident => $body:expr) => {
        match $rhs {
            FixedRhs::N2($f) => $body,
            FixedRhs::N4($f) => $body,
            FixedRhs::N6($f) => $body,
            FixedRhs::N8($f) => $body,
            FixedRhs::N10($f) => $body,
            FixedRhs::N12($f) => $body,
            FixedRhs::N14($f) => $body,
            FixedRhs::N16($f) => $body,
        }
    };
}
pub(crate) use with_fixed;

impl FixedRhs {
    /// The fixed form of `rhs`; None when it has more than [`MAX_FIXED`] states, none, more
    /// than [`MAX_RATES`] rates, or a coefficient that is not finite (left to the general
    /// right-hand side to explain).
    pub(crate) fn new(rhs: &LinearRhs) -> Option<FixedRhs> {
        if !rhs.is_consistent() || rhs.waves.len() > MAX_RATES {
            return None;
        }
        Some(match rhs.dim().div_ceil(2) {
            1 => FixedRhs::N2(Fixed::new(rhs)),
            2 => FixedRhs::N4(Fixed::new(rhs)),
            3 => FixedRhs::N6(Fixed::new(rhs)),
            4 => FixedRhs::N8(Fixed::new(rhs)),
            5 => FixedRhs::N10(Fixed::new(rhs)),
            6 => FixedRhs::N12(Fixed::new(rhs)),
            7 => FixedRhs::N14(Fixed::new(rhs)),
            8 => FixedRhs::N16(Fixed::new(rhs)),
            _ => return None,
        })
    }

    /// The padded length N.
    pub(crate) fn len(&self) -> usize {
        with_fixed!(self, f => f.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sulky_system::Wave;
    use sulky_system::linalg::Dense;

    /// A 3-state system with a ramp and two rates (no copied rows), padded to 4.
    fn example() -> LinearRhs {
        LinearRhs {
            a: Dense::from_rows(&[
                vec![0.0, 1.0, 0.0],
                vec![-4.0, -0.1, 2.0],
                vec![0.5, 0.0, -3.0],
            ]),
            constant: vec![0.0, -9.81, 1.0],
            slope: vec![0.0, 0.0, 0.25],
            waves: vec![
                Wave {
                    rate: 3.0,
                    on_sin: vec![0.0, 2.0, 0.0],
                    on_cos: vec![0.0, 0.0, -1.0],
                },
                Wave {
                    rate: 7.5,
                    on_sin: vec![1.0, 0.0, 0.0],
                    on_cos: vec![0.0, 0.5, 0.0],
                },
            ],
        }
    }

    /// The same function written out by hand.
    fn by_hand(t: f64, y: &[f64]) -> [f64; 3] {
        let (s3, c3) = (3.0 * t).sin_cos();
        let (s7, c7) = (7.5 * t).sin_cos();
        [
            y[1] + s7,
            -4.0 * y[0] - 0.1 * y[1] + 2.0 * y[2] - 9.81 + 2.0 * s3 + 0.5 * c7,
            0.5 * y[0] - 3.0 * y[2] + 1.0 + 0.25 * t - c3,
        ]
    }

    /// A mass–spring chain of 3 in first-order form, [q, q'] (its first 3 rows copy the
    /// velocities), forced on its last mass; 6 states, no padding.
    fn chain() -> LinearRhs {
        let mut a = Dense::zeros(6);
        for i in 0..3 {
            a[(i, 3 + i)] = 1.0;
            a[(3 + i, i)] = -2.0;
            a[(3 + i, 3 + i)] = -0.05;
            if i > 0 {
                a[(3 + i, i - 1)] = 1.0;
                a[(3 + i - 1, i)] = 1.0;
            }
        }
        let mut on_cos = vec![0.0; 6];
        on_cos[5] = 0.3;
        LinearRhs {
            a,
            constant: vec![0.0; 6],
            slope: vec![0.0; 6],
            waves: vec![Wave {
                rate: 1.7,
                on_sin: vec![0.0; 6],
                on_cos,
            }],
        }
    }

    /// The fixed form's values at (t, y), over a dy that holds NaN up to the system's
    /// dimension and zeros in the padding (as the stepper's vectors do).
    fn fixed_eval(f: &FixedRhs, t: f64, y: &[f64]) -> Vec<f64> {
        let mut dy = vec![f64::NAN; y.len()];
        dy.resize(f.len(), 0.0);
        let mut y = y.to_vec();
        y.resize(f.len(), 0.0);
        with_fixed!(f, f => f.eval(t, &f.phases(t), &y, &mut dy));
        dy
    }

    #[test]
    fn the_fixed_form_evaluates_the_system_and_keeps_the_padding_zero() {
        let points = [
            (0.0, vec![0.0; 6]),
            (1.3, vec![0.2, -1.0, 3.0, 0.7, -0.4, 2.5]),
            (-7.0, vec![1e3, 2e-3, -5.0, 1e-9, 4.0, -2e2]),
        ];
        for (rhs, padded) in [(example(), 4), (chain(), 6)] {
            let fixed = FixedRhs::new(&rhs).expect("fits");
            assert_eq!(fixed.len(), padded);
            let n = rhs.dim();
            for (t, y) in &points {
                let dy = fixed_eval(&fixed, *t, &y[..n]);
                let mut general = vec![0.0; n];
                rhs.eval(*t, &y[..n], &mut general);
                assert_eq!(dy[..n], general[..], "the two sum in one order");
                assert!(dy[n..].iter().all(|&d| d == 0.0), "the padding: {dy:?}");
            }
        }
        // And the example against its equations written out.
        let fixed = FixedRhs::new(&example()).unwrap();
        for (t, y) in &points {
            let dy = fixed_eval(&fixed, *t, &y[..3]);
            let want = by_hand(*t, y);
            for i in 0..3 {
                let scale = 1.0 + want[i].abs() + y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                assert!(
                    (dy[i] - want[i]).abs() <= 1e-14 * scale,
                    "{i}: {dy:?} {want:?}"
                );
            }
        }
    }

    #[test]
    fn the_short_series_is_sine_and_cosine_to_the_last_bits() {
        // Against the library's sin and cos (correctly rounded to within an ulp) over [−1, 1].
        let mut worst: f64 = 0.0;
        for k in -10_000..=10_000 {
            let x = k as f64 / 10_000.0 + 1.234_567e-6;
            let x = x.clamp(-1.0, 1.0);
            let (s, c) = small_sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs() / f64::EPSILON.max(s0.abs() * f64::EPSILON));
            worst = worst.max((c - c0).abs() / (c0.abs() * f64::EPSILON));
        }
        assert!(worst <= 1.0, "{worst} ulp");
    }

    #[test]
    fn rotated_phases_equal_the_phases_at_the_later_time() {
        let FixedRhs::N4(f) = FixedRhs::new(&example()).unwrap() else {
            panic!("3 states pad to 4")
        };
        for t in [0.0, 0.37, 12.5, -3.0, 1e3] {
            let base = f.phases(t);
            // Within the series' range (7.5·0.1) and beyond it (7.5·0.2), where it is sin_cos.
            for dt in [1e-9, 0.02, 0.1, -0.1, 0.2] {
                let got = f.phases_after(&base, dt, t + dt);
                let want = f.phases(t + dt);
                for r in 0..2 {
                    for k in 0..2 {
                        // The argument of the direct form carries ε·|ω(t + dt)| of rounding.
                        let allowed = 4.0 * f64::EPSILON * (1.0 + 7.5 * (t + dt).abs());
                        let diff = (got[r][k] - want[r][k]).abs();
                        assert!(diff <= allowed, "t {t}, dt {dt}: {got:?} against {want:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn leading_velocity_rows_become_copies_in_an_even_number() {
        let FixedRhs::N6(f) = FixedRhs::new(&chain()).unwrap() else {
            panic!("6 states, no padding")
        };
        // Rows 0..3 copy q', but the pairs start at an even row: rows 0 and 1 are copies.
        assert_eq!(f.copies, [3, 4]);
        assert_eq!(f.pairs.len(), 2);

        // A forced row is no copy, even with a single unit entry.
        let mut forced = chain();
        forced.constant[0] = 1.0;
        let FixedRhs::N6(f) = FixedRhs::new(&forced).unwrap() else {
            panic!("6 states, no padding")
        };
        assert!(f.copies.is_empty());
        let mut rates = chain();
        rates.waves = (0..=MAX_RATES)
            .map(|r| Wave {
                rate: r as f64,
                on_sin: vec![0.0; 6],
                on_cos: vec![1.0; 6],
            })
            .collect();
        assert!(
            FixedRhs::new(&rates).is_none(),
            "more rates than the fixed form holds"
        );
    }

    #[test]
    fn sizes_pick_the_smallest_padding_and_stop_at_the_limit() {
        let sized = |n: usize| LinearRhs {
            a: Dense::identity(n),
            constant: vec![0.0; n],
            slope: vec![0.0; n],
            waves: Vec::new(),
        };
        let lens: Vec<Option<usize>> = [0, 1, 2, 3, 5, 8, 9, 14, 16, 17]
            .iter()
            .map(|&n| FixedRhs::new(&sized(n)).map(|f| f.len()))
            .collect();
        let want = [0, 2, 2, 4, 6, 8, 10, 14, 16, 0].map(|n| (n > 0).then_some(n));
        assert_eq!(lens, want);
        let mut bad = sized(2);
        bad.a[(0, 1)] = f64::NAN;
        assert!(FixedRhs::new(&bad).is_none(), "a coefficient that is NaN");
        let mut short = sized(2);
        short.constant.pop();
        assert!(
            FixedRhs::new(&short).is_none(),
            "a vector of the wrong length"
        );
    }
}
