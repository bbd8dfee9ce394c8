//! Forcing as a combination of 1, t and sinusoids: g(t) = P φ(t) with
//! φ = [1, t, sin ω₁t, cos ω₁t, …], fitted by least squares at sample points and accepted only
//! when it reproduces g at independent points to 1e-10 relative. The exact discretisation makes
//! φ part of the state; steady-state (frequency-response) metrics read the sine and cosine
//! coefficients.

use crate::error::ProblemError;
use crate::linalg::Rect;
use crate::system::System;

/// A forcing written exactly on the basis [1, t, sin ω_j t, cos ω_j t].
#[derive(Clone, Debug, PartialEq)]
pub struct Harmonic {
    /// The angular frequencies ω_j.
    pub frequencies: Vec<f64>,
    /// One row per forcing component, one column per basis function.
    pub coefficients: Rect,
}

impl Harmonic {
    /// Component i's constant term.
    pub fn constant(&self, i: usize) -> f64 {
        self.coefficients.get(i, 0)
    }

    /// Component i's coefficient of t.
    pub fn ramp(&self, i: usize) -> f64 {
        self.coefficients.get(i, 1)
    }

    /// Component i's coefficients (of sin ω_j t, of cos ω_j t).
    pub fn sin_cos(&self, i: usize, j: usize) -> (f64, f64) {
        (
            self.coefficients.get(i, 2 + 2 * j),
            self.coefficients.get(i, 3 + 2 * j),
        )
    }
}

/// φ(t) into `out` (length 2 + 2·ω.len()).
pub fn basis(w: &[f64], t: f64, out: &mut [f64]) {
    out[0] = 1.0;
    out[1] = t;
    for (j, &wj) in w.iter().enumerate() {
        (out[2 + 2 * j], out[3 + 2 * j]) = (wj * t).sin_cos();
    }
}

/// Fits the `m` components of `sys.lti_input` over [t0, t1]; None when they are not such a
/// combination. `evaluations` counts the input evaluations.
pub fn fit(
    sys: &mut dyn System,
    w: &[f64],
    m: usize,
    t0: f64,
    t1: f64,
    evaluations: &mut u64,
) -> Result<Option<Harmonic>, ProblemError> {
    let nb = 2 + 2 * w.len();
    let samples = 3 * nb + 8;
    let span = t1 - t0;
    let golden = 0.618_033_988_749_894_9;
    let point = |k: usize, shift: f64| t0 + span * ((k as f64 + shift) * golden).fract();
    let mut phi = Rect::zeros(samples, nb);
    let mut g = Rect::zeros(samples, m);
    let mut gk = vec![0.0; m];
    let mut row = vec![0.0; nb];
    for k in 0..samples {
        let t = point(k, 0.5);
        sys.lti_input(t, &mut gk)
            .map_err(|e| ProblemError::evaluation(t, e))?;
        *evaluations += 1;
        basis(w, t, &mut row);
        for (j, &r) in row.iter().enumerate() {
            phi.set(k, j, r);
        }
        for (j, &v) in gk.iter().enumerate() {
            g.set(k, j, v);
        }
    }
    let Some(p) = least_squares(&phi, &g) else {
        return Ok(None);
    };
    let scale = g.data.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let mut fitted = vec![0.0; m];
    for k in 0..samples {
        let t = point(k, 0.25);
        sys.lti_input(t, &mut gk)
            .map_err(|e| ProblemError::evaluation(t, e))?;
        *evaluations += 1;
        basis(w, t, &mut row);
        for (i, f) in fitted.iter_mut().enumerate() {
            *f = (0..nb).map(|j| p.get(i, j) * row[j]).sum();
        }
        let err = fitted
            .iter()
            .zip(&gk)
            .fold(0.0f64, |a, (f, g)| a.max((f - g).abs()));
        if err.is_nan() || err > 1e-10 * scale.max(f64::MIN_POSITIVE) {
            return Ok(None);
        }
    }
    Ok(Some(Harmonic {
        frequencies: w.to_vec(),
        coefficients: p,
    }))
}

/// The most grid times [`matches_on_grid`] evaluates the input at (a longer grid is checked at
/// every k-th time).
pub const MAX_GRID_CHECKS: usize = 200_000;

/// Whether the fitted `h` reproduces g(t) at the grid times t0 + k·step in [t0, t1] (to the
/// fit's own tolerance): the fit samples a few dozen times, so a short pulse between them
/// would pass it, while a stepper on this grid samples the input at every step.
pub fn matches_on_grid(
    h: &Harmonic,
    sys: &mut dyn System,
    t0: f64,
    t1: f64,
    step: f64,
    evaluations: &mut u64,
) -> Result<bool, ProblemError> {
    let m = h.coefficients.rows;
    let nb = h.coefficients.cols;
    let steps = ((t1 - t0) / step).ceil().max(0.0) as usize;
    let stride = steps.div_ceil(MAX_GRID_CHECKS).max(1);
    let scale = h
        .coefficients
        .data
        .iter()
        .fold(0.0f64, |a, v| a.max(v.abs()));
    let mut g = vec![0.0; m];
    let mut row = vec![0.0; nb];
    for k in (0..=steps).step_by(stride) {
        let t = (t0 + k as f64 * step).min(t1);
        sys.lti_input(t, &mut g)
            .map_err(|e| ProblemError::evaluation(t, e))?;
        *evaluations += 1;
        basis(&h.frequencies, t, &mut row);
        for (i, &gi) in g.iter().enumerate() {
            let fitted: f64 = (0..nb).map(|j| h.coefficients.get(i, j) * row[j]).sum();
            let err = (fitted - gi).abs();
            if err.is_nan() || err > 1e-10 * scale.max(gi.abs()).max(f64::MIN_POSITIVE) {
                return Ok(false);
            }
        }
    }
    Ok(true)
}

/// Minimises ‖Φ P − G‖ column by column (P returned transposed: one row per column of G),
/// by Householder QR. None when Φ is rank-deficient.
fn least_squares(phi: &Rect, g: &Rect) -> Option<Rect> {
    let (rows, nb, m) = (phi.rows, phi.cols, g.cols);
    let mut a = phi.clone();
    let mut b = g.clone();
    let mut diag = vec![0.0; nb];
    for k in 0..nb {
        let norm = (k..rows).map(|i| a.get(i, k).powi(2)).sum::<f64>().sqrt();
        if norm == 0.0 {
            return None;
        }
        let alpha = if a.get(k, k) > 0.0 { -norm } else { norm };
        let mut v: Vec<f64> = (k..rows).map(|i| a.get(i, k)).collect();
        v[0] -= alpha;
        let vv: f64 = v.iter().map(|x| x * x).sum();
        diag[k] = alpha;
        if vv == 0.0 {
            continue;
        }
        for j in k..nb {
            let s: f64 = v
                .iter()
                .enumerate()
                .map(|(r, vi)| vi * a.get(k + r, j))
                .sum();
            for (r, vi) in v.iter().enumerate() {
                a.set(k + r, j, a.get(k + r, j) - 2.0 * vi * s / vv);
            }
        }
        for j in 0..m {
            let s: f64 = v
                .iter()
                .enumerate()
                .map(|(r, vi)| vi * b.get(k + r, j))
                .sum();
            for (r, vi) in v.iter().enumerate() {
                b.set(k + r, j, b.get(k + r, j) - 2.0 * vi * s / vv);
            }
        }
    }
    let biggest = diag.iter().fold(0.0f64, |x, d| x.max(d.abs()));
    if diag.iter().any(|d| d.abs() <= 1e-12 * biggest) {
        return None;
    }
    let mut p = Rect::zeros(m, nb);
    for j in 0..m {
        for k in (0..nb).rev() {
            let s: f64 = (k + 1..nb).map(|c| a.get(k, c) * p.get(j, c)).sum();
            p.set(j, k, (b.get(k, j) - s) / a.get(k, k));
        }
    }
    Some(p)
}
