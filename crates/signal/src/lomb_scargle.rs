//! The Lomb–Scargle periodogram of unevenly spaced samples.
//!
//! This is the classical, un-normalised form (Lomb 1976, Scargle 1982):
//!
//! P(ω) = ½ [ (Σ yᵢ cos ω(tᵢ − τ))² / Σ cos² ω(tᵢ − τ) + (Σ yᵢ sin ω(tᵢ − τ))² / Σ sin² ω(tᵢ − τ) ],
//!
//! with tan 2ωτ = Σ sin 2ωtᵢ / Σ cos 2ωtᵢ. It is what `scipy.signal.lombscargle(x, y, freqs)`
//! returns with its default arguments in SciPy 1.17 (`normalize=False`, i.e. "power",
//! `floating_mean=False`, equal weights): there the power is written 2(a·YC + b·YS)·N/4 with
//! weights 1/N, which is the expression above. A sine of amplitude A gives a peak of about
//! A²N/4. The samples are used as given: no mean is removed, so subtract the mean first.
//! Unlike SciPy, which takes angular frequencies, [`lomb_scargle`] takes frequencies in Hz.
//!
//! The cost is O(N) trigonometric evaluations per frequency; for a long recording choose the
//! frequencies around a line, not a dense grid.
//!
//! # References
//!
//! - N. R. Lomb, "Least-squares frequency analysis of unequally spaced data", *Astrophysics and
//!   Space Science* 39 (1976) 447–462.
//! - J. D. Scargle, "Studies in astronomical time series analysis. II", *The Astrophysical
//!   Journal* 263 (1982) 835–853.

use std::f64::consts::TAU;

/// The un-normalised Lomb–Scargle periodogram of `(time_s, y)` at each frequency (Hz).
///
/// Sums are of the raw samples; at a frequency where the cosine or sine sum of squares
/// vanishes (ω = 0), SciPy's guard (the sum floored at 2⁻⁵³ N) is used, so the values match.
pub fn lomb_scargle(time_s: &[f64], y: &[f64], freqs_hz: &[f64]) -> Vec<f64> {
    let n = time_s.len().min(y.len());
    let (time_s, y) = (&time_s[..n], &y[..n]);
    let nf = n as f64;
    let floor = f64::EPSILON / 2.0; // numpy's finfo(float64).epsneg
    freqs_hz
        .iter()
        .map(|&f| {
            let w = TAU * f;
            let (mut cc, mut cs) = (0.0, 0.0);
            for &t in time_s {
                let (s, c) = (w * t).sin_cos();
                cc += c * c;
                cs += c * s;
            }
            cc /= nf;
            cs /= nf;
            let ss = 1.0 - cc;
            let tau = 0.5 * (2.0 * cs).atan2(cc - ss);
            let (mut yc, mut ys, mut cc) = (0.0, 0.0, 0.0);
            for (&t, &v) in time_s.iter().zip(y) {
                let (s, c) = (w * t - tau).sin_cos();
                yc += v * c;
                ys += v * s;
                cc += c * c;
            }
            yc /= nf;
            ys /= nf;
            cc /= nf;
            let ss = (1.0 - cc).max(floor);
            let cc = cc.max(floor);
            0.5 * nf * (yc * yc / cc + ys * ys / ss)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sine_on_a_full_cycle_count_peaks_at_a_squared_n_over_four() {
        // On whole periods the sums are exact: Σ cos² = Σ sin² = N/2, Σ y sin = A N / 2.
        let n = 400;
        let t: Vec<f64> = (0..n).map(|k| k as f64 * 0.01).collect();
        let y: Vec<f64> = t.iter().map(|t| 2.0 * (TAU * 5.0 * t).sin()).collect();
        let p = lomb_scargle(&t, &y, &[5.0]);
        assert!((p[0] - 4.0 * n as f64 / 4.0).abs() < 1e-9, "{}", p[0]);
    }
}
