//! The matrix exponential by scaling and squaring with the [13/13] Padé approximant
//! (N. J. Higham, "The scaling and squaring method for the matrix exponential revisited",
//! SIAM J. Matrix Anal. Appl. 26, 2005): A is scaled by 2⁻ˢ so that ‖A‖₁ ≤ θ₁₃, the
//! approximant r₁₃(A) = (V − U)⁻¹(V + U) is formed from A², A⁴, A⁶ with six products, and the
//! result squared s times.
//!
//! The approximant's backward error is at unit roundoff for any A, but the squarings amplify
//! rounding by about ‖e^{A/2ᵏ}‖² at each stage, which for a badly scaled matrix is far above
//! ‖e^A‖: an undamped 1 kg oscillator with k = 10¹⁶ has a step generator [[0, h], [−k·h, 0]]
//! whose exponential is a rotation only in the coordinates (x, v/ω), and squaring it in
//! (x, v) lost 69 % of the energy. So A is first balanced (Parlett and Reinsch's diagonal
//! similarity D⁻¹AD with D a power of two per row, exact in floating point; used when it
//! lowers ‖A‖₁, as Al-Mohy and Higham recommend), the exponential taken of the balanced
//! matrix, and D put back. [`expm_checked`] also measures how far the result is from
//! (e^{A/3})³, a second scaling of the same problem whose rounding is independent: the two
//! agree to a few units of roundoff times the squarings when the result can be trusted.

use sulky_system::linalg::{Dense, Lu, Singular};

/// Higham's θ₁₃: the largest ‖A‖₁ for which r₁₃ has backward error below 2⁻⁵³.
const THETA_13: f64 = 5.371_920_351_148_152;

/// Coefficients b₀ … b₁₃ of the [13/13] Padé approximant to eˣ.
const B: [f64; 14] = [
    64_764_752_532_480_000.0,
    32_382_376_266_240_000.0,
    7_771_770_303_897_600.0,
    1_187_353_796_428_800.0,
    129_060_195_264_000.0,
    10_559_470_521_600.0,
    670_442_572_800.0,
    33_522_128_640.0,
    1_323_241_920.0,
    40_840_800.0,
    960_960.0,
    16_380.0,
    182.0,
    1.0,
];

/// e^A.
pub fn expm(a: &Dense) -> Result<Dense, Singular> {
    let (b, d) = balance(a);
    let mut e = scale_and_square(&b)?;
    unbalance(&mut e, &d);
    Ok(e)
}

/// e^A with a measure of its accuracy.
#[derive(Clone, Debug)]
pub struct Checked {
    /// e^A.
    pub value: Dense,
    /// ‖e^A − (e^{A/3})³‖₁ / ‖e^A‖₁, both computed in the balanced coordinates: a few units of
    /// roundoff times the balanced ‖A‖₁ (the exponential's own condition) for a trustworthy
    /// result, infinite when either is not finite.
    pub discrepancy: f64,
}

/// e^A, and how far it is from the same exponential computed a second way.
pub fn expm_checked(a: &Dense) -> Result<Checked, Singular> {
    let (b, d) = balance(a);
    let value = scale_and_square(&b)?;
    let mut third = b.clone();
    third.axpby(1.0 / 3.0, 0.0, &b);
    let e3 = scale_and_square(&third)?;
    let mut cube = Dense::zeros(b.n());
    let mut e9 = Dense::zeros(b.n());
    e3.mul_into(&e3, &mut e9);
    e9.mul_into(&e3, &mut cube);
    let discrepancy = relative_difference(&value, &cube);
    let mut value = value;
    unbalance(&mut value, &d);
    Ok(Checked { value, discrepancy })
}

/// ‖x − y‖₁ / ‖x‖₁, infinite when either has a non-finite entry.
fn relative_difference(x: &Dense, y: &Dense) -> f64 {
    if !x
        .as_slice()
        .iter()
        .chain(y.as_slice())
        .all(|v| v.is_finite())
    {
        return f64::INFINITY;
    }
    let mut diff = x.clone();
    diff.axpby(1.0, -1.0, y);
    diff.norm_1() / x.norm_1().max(f64::MIN_POSITIVE)
}

/// D⁻¹AD and D's diagonal (powers of two), from Parlett and Reinsch's iteration on the
/// off-diagonal row and column 1-norms; A itself and a unit D when balancing would not lower
/// ‖A‖₁.
fn balance(a: &Dense) -> (Dense, Vec<f64>) {
    let n = a.n();
    let mut b = a.clone();
    let mut d = vec![1.0; n];
    // Each sweep is O(n²); the iteration converges in a few sweeps, the cap only guards
    // against cycling between nearly equal scalings.
    for _ in 0..64 {
        let mut changed = false;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in (0..n).filter(|&j| j != i) {
                c += b[(j, i)].abs();
                r += b[(i, j)].abs();
            }
            if c == 0.0 || r == 0.0 || !(c + r).is_finite() {
                continue;
            }
            let total = c + r;
            let mut f = 1.0;
            // f is the power of two that brings the column sum c·f and the row sum r/f closest.
            while c * f * f < r / 2.0 && f < 2f64.powi(500) {
                f *= 2.0;
            }
            while c * f * f >= r * 2.0 && f > 2f64.powi(-500) {
                f /= 2.0;
            }
            if c * f + r / f < 0.95 * total {
                changed = true;
                d[i] *= f;
                for j in 0..n {
                    b[(i, j)] /= f;
                    b[(j, i)] *= f;
                }
            }
        }
        if !changed {
            break;
        }
    }
    if b.norm_1() < a.norm_1() {
        (b, d)
    } else {
        (a.clone(), vec![1.0; n])
    }
}

/// e^A from e^{D⁻¹AD}: entry (i, j) times dᵢ/dⱼ.
fn unbalance(e: &mut Dense, d: &[f64]) {
    if d.iter().all(|&v| v.to_bits() == 1f64.to_bits()) {
        return;
    }
    for (i, &di) in d.iter().enumerate() {
        for (j, &dj) in d.iter().enumerate() {
            e[(i, j)] *= di / dj;
        }
    }
}

/// Scaling, the [13/13] approximant, and squaring, without balancing.
fn scale_and_square(a: &Dense) -> Result<Dense, Singular> {
    let n = a.n();
    let norm = a.norm_1();
    let s = if norm > THETA_13 {
        (norm / THETA_13).log2().ceil() as i32
    } else {
        0
    };
    let mut x = a.clone();
    if s > 0 {
        x.axpby(0.5f64.powi(s), 0.0, a);
    }
    let mut a2 = Dense::zeros(n);
    x.mul_into(&x, &mut a2);
    let mut a4 = Dense::zeros(n);
    a2.mul_into(&a2, &mut a4);
    let mut a6 = Dense::zeros(n);
    a4.mul_into(&a2, &mut a6);
    let eye = Dense::identity(n);
    let combo = |c6: f64, c4: f64, c2: f64, c0: f64| {
        let mut m = a6.clone();
        m.axpby(c6, c4, &a4);
        m.axpby(1.0, c2, &a2);
        m.axpby(1.0, c0, &eye);
        m
    };
    // U = A·[A⁶(b₁₃A⁶ + b₁₁A⁴ + b₉A²) + b₇A⁶ + b₅A⁴ + b₃A² + b₁I]
    let inner_u = {
        let mut m = a6.clone();
        m.axpby(B[13], B[11], &a4);
        m.axpby(1.0, B[9], &a2);
        m
    };
    let mut t = Dense::zeros(n);
    a6.mul_into(&inner_u, &mut t);
    t.axpby(1.0, 1.0, &combo(B[7], B[5], B[3], B[1]));
    let mut u = Dense::zeros(n);
    x.mul_into(&t, &mut u);
    // V = A⁶(b₁₂A⁶ + b₁₀A⁴ + b₈A²) + b₆A⁶ + b₄A⁴ + b₂A² + b₀I
    let inner_v = {
        let mut m = a6.clone();
        m.axpby(B[12], B[10], &a4);
        m.axpby(1.0, B[8], &a2);
        m
    };
    let mut v = Dense::zeros(n);
    a6.mul_into(&inner_v, &mut v);
    v.axpby(1.0, 1.0, &combo(B[6], B[4], B[2], B[0]));
    let mut p = v.clone();
    p.axpby(1.0, 1.0, &u); // V + U
    let mut q = v;
    q.axpby(1.0, -1.0, &u); // V − U
    let mut lu = Lu::new(n);
    lu.factor(&q)?;
    lu.solve_matrix(&mut p);
    let mut r = p;
    let mut tmp = Dense::zeros(n);
    for _ in 0..s {
        r.mul_into(&r, &mut tmp);
        std::mem::swap(&mut r, &mut tmp);
    }
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_generator_gives_cosines_and_sines() {
        for w in [0.3, 2.0, 40.0, 1e3] {
            let a = Dense::from_rows(&[vec![0.0, w], vec![-w, 0.0]]);
            let e = expm(&a).unwrap();
            let (c, s) = (w.cos(), w.sin());
            let want = [[c, s], [-s, c]];
            for i in 0..2 {
                for j in 0..2 {
                    let err = (e[(i, j)] - want[i][j]).abs();
                    assert!(err < 1e-13 * w.max(1.0), "w {w}: {err}");
                }
            }
        }
    }

    #[test]
    fn jordan_block_gives_the_polynomial_factor() {
        // exp([[λ, 1], [0, λ]]) = e^λ [[1, 1], [0, 1]].
        let l = -1.7;
        let a = Dense::from_rows(&[vec![l, 1.0], vec![0.0, l]]);
        let e = expm(&a).unwrap();
        let el = l.exp();
        for (got, want) in [
            (e[(0, 0)], el),
            (e[(0, 1)], el),
            (e[(1, 0)], 0.0),
            (e[(1, 1)], el),
        ] {
            assert!((got - want).abs() < 1e-15, "{got} vs {want}");
        }
    }

    /// The step generator of an undamped 1 kg oscillator with stiffness k, and its exact
    /// exponential [[c, s/ω], [−ω·s, c]].
    fn stiff_oscillator(k: f64, h: f64) -> (Dense, [[f64; 2]; 2]) {
        let w = k.sqrt();
        let (s, c) = (w * h).sin_cos();
        (
            Dense::from_rows(&[vec![0.0, h], vec![-k * h, 0.0]]),
            [[c, s / w], [-w * s, c]],
        )
    }

    #[test]
    fn a_badly_scaled_oscillator_is_exact_after_balancing() {
        for k in [1e16, 1e18] {
            let (a, want) = stiff_oscillator(k, 1e-3);
            let e = expm_checked(&a).unwrap();
            // Relative to each entry's scale (1, 1/ω, ω): the phase ω·h = 10⁵ or 10⁶ rad is
            // itself known to about ω·h·ε.
            let w = k.sqrt();
            let scale = [[1.0, 1.0 / w], [w, 1.0]];
            for i in 0..2 {
                for j in 0..2 {
                    let err = (e.value[(i, j)] - want[i][j]).abs() / scale[i][j];
                    assert!(err < 1e-9, "k {k:e} entry ({i}, {j}): {err:e}");
                }
            }
            // The exponential's own condition is about ω·h: the two computations agree to
            // ω·h·ε (measured 1.7e-10 at 10⁶ rad), far inside the exact method's 1e-8.
            assert!(e.discrepancy < 1e-9, "k {k:e}: {:e}", e.discrepancy);
        }
    }

    #[test]
    fn the_check_exposes_squaring_without_balancing() {
        // What expm did before balancing: the squarings of the unbalanced rotation lose the
        // energy, and the second scaling disagrees by far more than roundoff.
        let (a, want) = stiff_oscillator(1e16, 1e-3);
        let plain = scale_and_square(&a).unwrap();
        let mut third = a.clone();
        third.axpby(1.0 / 3.0, 0.0, &a);
        let e3 = scale_and_square(&third).unwrap();
        let (mut e9, mut cube) = (Dense::zeros(2), Dense::zeros(2));
        e3.mul_into(&e3, &mut e9);
        e9.mul_into(&e3, &mut cube);
        let err = (plain[(0, 0)] - want[0][0]).abs();
        assert!(
            err > 1e-3,
            "unbalanced squaring was accurate after all: {err:e}"
        );
        assert!(relative_difference(&plain, &cube) > 1e-6);
    }

    #[test]
    fn balancing_is_exact_and_only_used_when_it_helps() {
        let a = Dense::from_rows(&[
            vec![1.0, 1e6, 0.0],
            vec![1e-6, 2.0, 3e4],
            vec![0.0, 1e-4, -1.0],
        ]);
        let (b, d) = balance(&a);
        assert!(b.norm_1() < 1e-3 * a.norm_1());
        for i in 0..3 {
            // A power of two: a zero mantissa.
            assert_eq!(
                d[i].to_bits() & ((1u64 << 52) - 1),
                0,
                "d is a power of two"
            );
            for j in 0..3 {
                let back = b[(i, j)] * d[i] / d[j];
                assert_eq!(back.to_bits(), a[(i, j)].to_bits(), "D⁻¹AD exactly");
            }
        }
        // Already balanced (symmetric): left alone.
        let sym = Dense::from_rows(&[vec![2.0, -1.0], vec![-1.0, 2.0]]);
        let (b, d) = balance(&sym);
        assert_eq!(b, sym);
        assert_eq!(d, vec![1.0, 1.0]);
        // Scaled down until no squaring is needed, the unbalanced exponential is accurate:
        // the balanced one, put back, agrees with it.
        let small = {
            let mut m = a.clone();
            m.axpby(1e-7, 0.0, &a);
            m
        };
        let e = expm(&small).unwrap();
        let plain = scale_and_square(&small).unwrap();
        assert!(relative_difference(&plain, &e) < 1e-12);
    }
}
