//! A mode's shape as sulky reports it: scaled so that its entry of largest size is exactly 1,
//! with entries below 10⁻¹³ of it set to 0.

use faer::c64;

/// Scaled so that the entry of largest modulus is exactly 1.
pub(crate) fn normalised(mut v: Vec<c64>) -> Vec<c64> {
    // |x|, exactly as `norm` gives it (hypot(re, 0) = |re|), without the hypot of a real entry.
    let magnitude = |x: &c64| if x.im == 0.0 { x.re.abs() } else { x.norm() };
    let (mut big, mut at) = (0.0f64, 0);
    for (i, x) in v.iter().enumerate() {
        let size = magnitude(x);
        if size > big {
            big = size;
            at = i;
        }
    }
    if big > 0.0 {
        let s = v[at];
        for x in &mut v {
            *x /= s;
            if magnitude(x) < 1e-13 {
                *x = c64::new(0.0, 0.0);
            }
        }
        v[at] = c64::new(1.0, 0.0);
    }
    v
}

/// [`normalised`] of a real shape (an undamped mode's): the same entry is made 1 (the first
/// of the largest size) and the same tiny entries 0, but each entry is divided by it as a real
/// number, without the complex division's four products and its second rounding.
pub(crate) fn normalised_real(x: faer::ColRef<'_, f64>) -> Vec<c64> {
    let (mut big, mut at) = (0.0f64, 0);
    for (i, v) in x.iter().enumerate() {
        if v.abs() > big {
            big = v.abs();
            at = i;
        }
    }
    if big == 0.0 {
        return x.iter().map(|&v| c64::new(v, 0.0)).collect();
    }
    let s = x[at];
    let mut out: Vec<c64> = x
        .iter()
        .map(|&v| {
            let y = v / s;
            c64::new(if y.abs() < 1e-13 { 0.0 } else { y }, 0.0)
        })
        .collect();
    out[at] = c64::new(1.0, 0.0);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(clippy::float_cmp, reason = "zeros and the pivot's 1 are exact")]
    fn a_real_shape_is_normalised_as_the_complex_one_is() {
        // Ties in size (the first wins), a negative pivot, an entry below 1e-13 of it, and
        // the all-zero vector.
        let cases: [&[f64]; 4] = [
            &[0.5, -2.0, 2.0, 1e-14, 0.3],
            &[-3.0, 1.0, -3.0],
            &[0.0, 0.0],
            &[7.0],
        ];
        for x in cases {
            let column = faer::Col::from_fn(x.len(), |i| x[i]);
            let real = normalised_real(column.as_ref());
            let complex = normalised(x.iter().map(|&v| c64::new(v, 0.0)).collect());
            assert_eq!(real.len(), complex.len());
            for (a, b) in real.iter().zip(&complex) {
                assert_eq!(a.im, 0.0);
                assert!(
                    (a.re - b.re).abs() <= 1e-15 * b.re.abs(),
                    "{x:?}: {a} against {b}"
                );
                assert_eq!(a.re == 0.0, b.re == 0.0, "{x:?}");
            }
        }
        let column = faer::Col::from_fn(3, |i| [0.5, -2.0, 1e-14][i]);
        let real = normalised_real(column.as_ref());
        assert_eq!(real[1], c64::new(1.0, 0.0));
        assert_eq!(real[0], c64::new(-0.25, 0.0));
        assert_eq!(real[2], c64::new(0.0, 0.0));
    }
}
