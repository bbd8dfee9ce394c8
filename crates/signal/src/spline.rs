//! The natural cubic spline through samples at increasing abscissae.
//!
//! The spline is twice continuously differentiable with zero second derivative at both ends
//! (the "natural" end condition, `scipy.interpolate.CubicSpline(x, y, bc_type="natural")`).
//! Its second derivatives come from the tridiagonal system of the continuity conditions,
//! solved by the Thomas algorithm in O(n).
//!
//! # References
//!
//! - C. de Boor, *A Practical Guide to Splines*, rev. ed., Springer, 2001, ch. IV.

/// A natural cubic spline.
#[derive(Clone, Debug)]
pub(crate) struct NaturalSpline<'a> {
    x: &'a [f64],
    y: &'a [f64],
    /// Second derivatives at the knots.
    m: Vec<f64>,
}

impl<'a> NaturalSpline<'a> {
    /// The spline through `(x[i], y[i])`; `x` strictly increasing, at least two points.
    pub(crate) fn new(x: &'a [f64], y: &'a [f64]) -> NaturalSpline<'a> {
        let n = x.len();
        let mut m = vec![0.0; n];
        if n < 3 {
            return NaturalSpline { x, y, m };
        }
        // Unknowns m[1..n-1]; row i: h[i-1] m[i-1] + 2 (h[i-1] + h[i]) m[i] + h[i] m[i+1] = r[i].
        let mut c = vec![0.0; n]; // modified super-diagonal
        let mut d = vec![0.0; n]; // modified right-hand side
        for i in 1..n - 1 {
            let h0 = x[i] - x[i - 1];
            let h1 = x[i + 1] - x[i];
            let r = 6.0 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
            let (c_prev, d_prev) = if i == 1 {
                (0.0, 0.0)
            } else {
                (c[i - 1], d[i - 1])
            };
            let den = 2.0 * (h0 + h1) - h0 * c_prev;
            c[i] = h1 / den;
            d[i] = (r - h0 * d_prev) / den;
        }
        m[n - 2] = d[n - 2];
        for i in (1..n - 2).rev() {
            m[i] = d[i] - c[i] * m[i + 1];
        }
        NaturalSpline { x, y, m }
    }

    /// The value at `t` in interval `i` (`x[i] <= t <= x[i+1]`).
    fn eval_in(&self, i: usize, t: f64) -> f64 {
        let (x, y, m) = (self.x, self.y, &self.m);
        let h = x[i + 1] - x[i];
        let a = (x[i + 1] - t) / h;
        let b = (t - x[i]) / h;
        a * y[i]
            + b * y[i + 1]
            + ((a * a * a - a) * m[i] + (b * b * b - b) * m[i + 1]) * h * h / 6.0
    }

    /// The values at increasing points, each in `[x[0], x[n-1]]` (clamped otherwise).
    pub(crate) fn eval_sorted(&self, points: impl Iterator<Item = f64>) -> Vec<f64> {
        let n = self.x.len();
        let mut i = 0;
        points
            .map(|t| {
                if n == 1 {
                    return self.y[0];
                }
                while i + 2 < n && t > self.x[i + 1] {
                    i += 1;
                }
                self.eval_in(i, t.clamp(self.x[0], self.x[n - 1]))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_natural_spline_reproduces_a_straight_line() {
        let x = [0.0, 0.3, 0.35, 1.0, 2.2, 2.5];
        let y: Vec<f64> = x.iter().map(|x| 3.0 - 2.0 * x).collect();
        let s = NaturalSpline::new(&x, &y);
        let t: Vec<f64> = (0..=50).map(|k| 2.5 * k as f64 / 50.0).collect();
        for (t, v) in t.iter().zip(s.eval_sorted(t.iter().copied())) {
            assert!((v - (3.0 - 2.0 * t)).abs() < 1e-13, "{t} {v}");
        }
    }

    #[test]
    fn a_natural_spline_of_a_sine_is_fourth_order_accurate_inside() {
        // Away from the ends the error of cubic interpolation is h⁴ max|f⁗| / 384.
        let x: Vec<f64> = (0..=200).map(|k| k as f64 * 0.05).collect();
        let y: Vec<f64> = x.iter().map(|x| x.sin()).collect();
        let s = NaturalSpline::new(&x, &y);
        let t: Vec<f64> = (0..=500).map(|k| 2.0 + k as f64 * 0.012).collect();
        let worst = t
            .iter()
            .zip(s.eval_sorted(t.iter().copied()))
            .map(|(t, v)| (v - t.sin()).abs())
            .fold(0.0, f64::max);
        assert!(worst < 0.05f64.powi(4) / 384.0 * 1.5, "{worst}");
    }
}
