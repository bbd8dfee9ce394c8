//! The least-squares fit of an offset, a trend, a fundamental and its harmonics to raw
//! (possibly uneven) samples.
//!
//! The model is
//!
//! y(t) = c + d·(t − t_c) + Σₘ₌₁ᴹ aₘ sin(2π m f₀ t + φₘ),
//!
//! with t_c the mean time. The harmonics are locked to the fundamental (frequency m·f₀, one
//! shared f₀): a gait's harmonics come from the same stride, and a shared f₀ adds one
//! parameter instead of M. Each harmonic has its own amplitude aₘ ≥ 0 and phase φₘ in
//! (−π, π], the phase at t = 0 of the recording's own clock. The linear trend d absorbs a slow
//! bias drift of the sensor.
//!
//! Internally each harmonic is pₘ sin + qₘ cos (linear in pₘ, qₘ), so f₀ is the only nonlinear
//! parameter: the pₘ, qₘ, c, d at the start frequency come from one linear least-squares
//! solve, then Levenberg–Marquardt (Marquardt's diagonal scaling, a dense Cholesky solve of
//! the 3 + 2M normal equations) refines all of them; from the sub-bin FFT start it takes a
//! few iterations of O(N·p²) each. Standard errors come from σ²·(JᵀJ)⁻¹ at the solution, σ²
//! the residual sum of squares over N − p; they assume independent residuals of equal
//! variance, so coloured noise makes them optimistic.
//!
//! # References
//!
//! - D. W. Marquardt, "An algorithm for least-squares estimation of nonlinear parameters",
//!   *J. SIAM* 11 (1963) 431–441.
//! - IEEE Std 1057-2017, the four-parameter sine fit (the M = 1, d = 0 case).

use std::f64::consts::{PI, TAU};

use crate::error::SignalError;
use crate::linalg::{cholesky, cholesky_inverse, cholesky_solve};

/// The most harmonics (besides the fundamental) a fit may have.
pub const MAX_HARMONICS: usize = 8;

/// The most Levenberg–Marquardt iterations.
const MAX_ITERATIONS: usize = 50;

/// One fitted line a·sin(2πft + φ).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    /// 1 for the fundamental, m for the m-th harmonic.
    pub harmonic: usize,
    /// m·f₀, Hz.
    pub freq_hz: f64,
    /// a ≥ 0, in the samples' unit.
    pub amplitude: f64,
    /// φ in (−π, π], rad, for a·sin(2πft + φ) with t the recording's time.
    pub phase_rad: f64,
    /// The standard error of a.
    pub amplitude_stderr: f64,
    /// The standard error of φ, rad.
    pub phase_stderr_rad: f64,
}

/// A fitted offset, trend, fundamental and harmonics.
#[derive(Clone, Debug, PartialEq)]
pub struct SineFit {
    /// c, the model's value without the lines at `reference_time_s`.
    pub offset: f64,
    /// The standard error of c.
    pub offset_stderr: f64,
    /// d, the drift of the offset, per s.
    pub trend_per_s: f64,
    /// t_c, the mean of the sample times, s.
    pub reference_time_s: f64,
    /// f₀, Hz.
    pub freq_hz: f64,
    /// The standard error of f₀, Hz.
    pub freq_hz_stderr: f64,
    /// The fundamental, then the harmonics in order.
    pub lines: Vec<Line>,
    /// √(Σr²/N), the root mean square of the residuals.
    pub residual_rms: f64,
    /// Levenberg–Marquardt iterations (passes over the samples after the first two).
    pub iterations: usize,
}

impl SineFit {
    /// The fundamental.
    pub fn fundamental(&self) -> &Line {
        &self.lines[0]
    }

    /// The model's value at `t`.
    pub fn eval(&self, t: f64) -> f64 {
        let base = self.offset + self.trend_per_s * (t - self.reference_time_s);
        self.lines
            .iter()
            .map(|l| l.amplitude * (TAU * l.freq_hz * t + l.phase_rad).sin())
            .sum::<f64>()
            + base
    }
}

/// Fits offset, trend, the fundamental near `start_hz` and `harmonics` harmonics to the
/// samples `(time_s, y)` (any spacing, times increasing).
///
/// The start should be within a small fraction of 1/duration of the answer (the sub-bin peak
/// of a full-length spectrum is); from further away the fit may settle on a side lobe.
pub fn fit_sines(
    time_s: &[f64],
    y: &[f64],
    start_hz: f64,
    harmonics: usize,
) -> Result<SineFit, SignalError> {
    let fail = |why: String| SignalError::Fit {
        column: "y".into(),
        why,
    };
    if harmonics > MAX_HARMONICS {
        return Err(SignalError::Settings(format!(
            "{harmonics} harmonics: at most {MAX_HARMONICS} are fitted"
        )));
    }
    let m = harmonics + 1;
    let p = 3 + 2 * m;
    let n = time_s.len();
    if y.len() != n {
        return Err(fail(format!("{} times but {} values", n, y.len())));
    }
    if n <= 2 * p {
        return Err(fail(format!(
            "{n} samples are too few for {p} parameters (need over {})",
            2 * p
        )));
    }
    if !(start_hz > 0.0 && start_hz.is_finite()) {
        return Err(fail(format!("the start frequency is {start_hz} Hz")));
    }
    let tc = time_s.iter().sum::<f64>() / n as f64;
    let model = Model { time_s, y, tc, m };

    // The linear parameters at the start frequency: one solve with the f₀ column left out.
    let mut theta = vec![0.0; p];
    theta[2] = start_hz;
    let (a, g, _) = model.pass(&theta);
    let keep: Vec<usize> = (0..p).filter(|&i| i != 2).collect();
    let mut reduced: Vec<f64> = keep
        .iter()
        .flat_map(|&i| keep.iter().map(move |&j| (i, j)))
        .map(|(i, j)| a[i.max(j) * p + i.min(j)])
        .collect();
    let mut rhs: Vec<f64> = keep.iter().map(|&i| g[i]).collect();
    if !scaled_solve(&mut reduced, keep.len(), &mut rhs, 0.0) {
        return Err(fail(format!(
            "the lines at {start_hz} Hz and its harmonics cannot be told apart from the offset and trend with these samples (a harmonic at the Nyquist frequency?)"
        )));
    }
    for (&i, v) in keep.iter().zip(&rhs) {
        theta[i] = *v;
    }

    // An exact fit stops at rounding level: the phase 2πf₀τ of a long record carries about
    // |2πf₀τ|·ε of error, so residuals below ~1e-10 of the signal mean nothing.
    let energy: f64 = y.iter().map(|v| v * v).sum();
    let floor = 1e-20 * energy;
    let (mut a, mut g, mut ssr) = model.pass(&theta);
    let mut lambda = 1e-9;
    let mut iterations = 0;
    while iterations < MAX_ITERATIONS && ssr > floor {
        let mut step = g.clone();
        let mut mat = a.clone();
        if !scaled_solve(&mut mat, p, &mut step, lambda) {
            lambda = (lambda * 10.0).max(1e-3);
            if lambda > 1e8 {
                break;
            }
            continue;
        }
        // The decrease the linearised model promises, 2δᵀg − δᵀAδ; when it is negligible the
        // fit has converged, without another pass over the samples.
        if predicted(&a, &g, &step) <= 1e-12 * ssr {
            break;
        }
        iterations += 1;
        let trial: Vec<f64> = theta.iter().zip(&step).map(|(t, s)| t + s).collect();
        let (a2, g2, ssr2) = model.pass(&trial);
        if ssr2 <= ssr && trial[2] > 0.0 {
            let converged = ssr - ssr2 <= 1e-10 * ssr;
            (theta, a, g, ssr) = (trial, a2, g2, ssr2);
            lambda = (lambda / 10.0).max(1e-12);
            if converged {
                break;
            }
        } else {
            lambda = (lambda * 10.0).max(1e-3);
            if lambda > 1e8 {
                break;
            }
        }
    }
    if !theta.iter().all(|v| v.is_finite()) || theta[2] <= 0.0 {
        return Err(fail(format!(
            "the frequency went to {} Hz from {start_hz} Hz",
            theta[2]
        )));
    }

    // Covariance σ² (JᵀJ)⁻¹ at the solution.
    let sigma2 = ssr / (n - p) as f64;
    let cov = covariance(&a, p).map(|c| c.into_iter().map(|v| v * sigma2).collect::<Vec<_>>());
    let var = |i: usize, j: usize| cov.as_ref().map_or(f64::NAN, |c| c[i * p + j]);
    let f0 = theta[2];
    let lines = (0..m)
        .map(|k| {
            let (ip, iq) = (3 + 2 * k, 4 + 2 * k);
            let (pk, qk) = (theta[ip], theta[iq]);
            let amp = pk.hypot(qk);
            let h = (k + 1) as f64;
            // φ = atan2(q, p) − 2π m f₀ t_c; gradients for the delta method.
            let phase = wrap(qk.atan2(pk) - TAU * h * f0 * tc);
            let ga = [(ip, pk / amp), (iq, qk / amp)];
            let a2 = amp * amp;
            let gp = [(ip, -qk / a2), (iq, pk / a2), (2, -TAU * h * tc)];
            Line {
                harmonic: k + 1,
                freq_hz: h * f0,
                amplitude: amp,
                phase_rad: phase,
                amplitude_stderr: quad(&ga, &var).sqrt(),
                phase_stderr_rad: quad(&gp, &var).sqrt(),
            }
        })
        .collect();
    Ok(SineFit {
        offset: theta[0],
        offset_stderr: var(0, 0).sqrt(),
        trend_per_s: theta[1],
        reference_time_s: tc,
        freq_hz: f0,
        freq_hz_stderr: var(2, 2).sqrt(),
        lines,
        residual_rms: (ssr / n as f64).sqrt(),
        iterations,
    })
}

/// 2δᵀg − δᵀAδ, A given by its lower triangle.
fn predicted(a: &[f64], g: &[f64], d: &[f64]) -> f64 {
    let n = g.len();
    let mut quad = 0.0;
    for i in 0..n {
        quad += a[i * n + i] * d[i] * d[i];
        for j in 0..i {
            quad += 2.0 * a[i * n + j] * d[i] * d[j];
        }
    }
    2.0 * d.iter().zip(g).map(|(d, g)| d * g).sum::<f64>() - quad
}

/// gᵀ Σ g for a sparse gradient.
fn quad(grad: &[(usize, f64)], var: &impl Fn(usize, usize) -> f64) -> f64 {
    let mut s = 0.0;
    for &(i, gi) in grad {
        for &(j, gj) in grad {
            s += gi * gj * var(i, j);
        }
    }
    s
}

/// An angle in (−π, π].
fn wrap(x: f64) -> f64 {
    let y = x.rem_euclid(TAU);
    if y > PI { y - TAU } else { y }
}

/// Solves (D⁻¹AD⁻¹ + λI) D x = D⁻¹ b in place of `b`, D = √diag(A) (Marquardt's scaling);
/// `a` holds the lower triangle and is overwritten. False when the scaled matrix is not
/// positive definite.
fn scaled_solve(a: &mut [f64], n: usize, b: &mut [f64], lambda: f64) -> bool {
    let d: Vec<f64> = (0..n).map(|i| a[i * n + i].sqrt()).collect();
    if d.iter().any(|d| !(*d > 0.0 && d.is_finite())) {
        return false;
    }
    for i in 0..n {
        for j in 0..=i {
            a[i * n + j] /= d[i] * d[j];
        }
        a[i * n + i] += lambda;
        b[i] /= d[i];
    }
    if !cholesky(a, n) {
        return false;
    }
    cholesky_solve(a, n, b);
    for i in 0..n {
        b[i] /= d[i];
    }
    true
}

/// (JᵀJ)⁻¹ from its lower triangle, by the scaled Cholesky factor; `None` when singular.
fn covariance(a: &[f64], n: usize) -> Option<Vec<f64>> {
    let d: Vec<f64> = (0..n).map(|i| a[i * n + i].sqrt()).collect();
    if d.iter().any(|d| !(*d > 0.0 && d.is_finite())) {
        return None;
    }
    let mut s = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            s[i * n + j] = a[i * n + j] / (d[i] * d[j]);
        }
    }
    if !cholesky(&mut s, n) {
        return None;
    }
    let mut inv = cholesky_inverse(&s, n);
    for i in 0..n {
        for j in 0..n {
            inv[i * n + j] /= d[i] * d[j];
        }
    }
    Some(inv)
}

/// The samples and the model's shape.
struct Model<'a> {
    time_s: &'a [f64],
    y: &'a [f64],
    /// t_c.
    tc: f64,
    /// Lines (fundamental and harmonics).
    m: usize,
}

/// Samples per block of [`Model::pass`]: the block's Jacobian columns stay in cache and their
/// dot products vectorise.
const BLOCK: usize = 256;

impl Model<'_> {
    /// One pass over the samples at parameters θ = [c, d, f₀, p₁, q₁, …]: JᵀJ (lower
    /// triangle, row-major), Jᵀr and Σr², r = y − model.
    fn pass(&self, theta: &[f64]) -> (Vec<f64>, Vec<f64>, f64) {
        let p = theta.len();
        let mut a = vec![0.0; p * p];
        let mut g = vec![0.0; p];
        let mut ssr = 0.0;
        // The block's Jacobian, column by column, and its residuals.
        let mut cols = vec![0.0; p * BLOCK];
        let mut res = [0.0; BLOCK];
        let w = TAU * theta[2];
        for (times, ys) in self.time_s.chunks(BLOCK).zip(self.y.chunks(BLOCK)) {
            let len = times.len();
            for (b, (&t, &y)) in times.iter().zip(ys).enumerate() {
                let tau = t - self.tc;
                let (s1, c1) = (w * tau).sin_cos();
                let (mut s, mut c) = (s1, c1);
                let mut value = theta[0] + theta[1] * tau;
                let mut dw = 0.0;
                cols[b] = 1.0;
                cols[BLOCK + b] = tau;
                for k in 0..self.m {
                    let (pk, qk) = (theta[3 + 2 * k], theta[4 + 2 * k]);
                    cols[(3 + 2 * k) * BLOCK + b] = s;
                    cols[(4 + 2 * k) * BLOCK + b] = c;
                    value += pk * s + qk * c;
                    dw += (k + 1) as f64 * (pk * c - qk * s);
                    (s, c) = (s * c1 + c * s1, c * c1 - s * s1);
                }
                cols[2 * BLOCK + b] = TAU * tau * dw;
                res[b] = y - value;
            }
            let r = &res[..len];
            ssr += dot(r, r);
            for i in 0..p {
                let ci = &cols[i * BLOCK..i * BLOCK + len];
                g[i] += dot(ci, r);
                for j in 0..=i {
                    a[i * p + j] += dot(ci, &cols[j * BLOCK..j * BLOCK + len]);
                }
            }
        }
        (a, g, ssr)
    }
}

/// Σ xᵢyᵢ with four partial sums (which the compiler may keep in vector registers).
fn dot(x: &[f64], y: &[f64]) -> f64 {
    let mut s = [0.0; 4];
    let (xc, yc) = (x.chunks_exact(4), y.chunks_exact(4));
    let tail: f64 = xc
        .remainder()
        .iter()
        .zip(yc.remainder())
        .map(|(a, b)| a * b)
        .sum();
    for (a, b) in xc.zip(yc) {
        s[0] += a[0] * b[0];
        s[1] += a[1] * b[1];
        s[2] += a[2] * b[2];
        s[3] += a[3] * b[3];
    }
    (s[0] + s[1]) + (s[2] + s[3]) + tail
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phases_wrap_into_the_half_open_interval() {
        assert!((wrap(PI) - PI).abs() < 1e-15);
        assert!((wrap(-PI) - PI).abs() < 1e-15);
        assert!((wrap(3.0 * PI + 0.1) - (-PI + 0.1)).abs() < 1e-12);
    }

    #[test]
    fn an_exact_sine_with_harmonic_is_recovered_from_a_start_a_tenth_bin_away() {
        let t: Vec<f64> = (0..2000)
            .map(|k| 0.3 + k as f64 * 0.01 + 0.002 * ((k * 7) % 5) as f64)
            .collect();
        let y: Vec<f64> = t
            .iter()
            .map(|t| 0.5 + 3.0 * (TAU * 2.345 * t - 2.0).sin() + 0.4 * (TAU * 4.69 * t + 1.0).sin())
            .collect();
        let fit = fit_sines(&t, &y, 2.345 + 0.1 / 20.0, 1).unwrap();
        assert!((fit.freq_hz - 2.345).abs() < 1e-9, "{}", fit.freq_hz);
        let (l1, l2) = (fit.lines[0], fit.lines[1]);
        assert!(
            (l1.amplitude - 3.0).abs() < 1e-8 && (l1.phase_rad + 2.0).abs() < 1e-8,
            "{l1:?}"
        );
        assert!(
            (l2.amplitude - 0.4).abs() < 1e-8 && (l2.phase_rad - 1.0).abs() < 1e-8,
            "{l2:?}"
        );
        assert!((fit.eval(t[470]) - y[470]).abs() < 1e-8);
    }
}
