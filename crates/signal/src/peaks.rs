//! Spectral peaks with sub-bin frequency and amplitude.
//!
//! A peak is a bin above its left neighbour and not below its right one. Its offset δ from
//! the bin comes from the ratio of its larger neighbour to it, which for a lone line is a known
//! function of δ (the window's kernel: sin πx / (πx (1 − x²)) for Hann, sin πx / πx for
//! rectangular); with zero padding, from the parabola through the logarithms of the three
//! amplitudes (Gaussian interpolation). The amplitude is the bin's divided by the kernel at δ,
//! which undoes the scalloping loss. For a lone line with a Hann window, frequency and
//! amplitude are then close to exact; a neighbouring line or noise biases them. The sine fit ([`fit_sines`](crate::fit_sines)) refines both
//! further.
//!
//! # References
//!
//! - T. Grandke, "Interpolation algorithms for discrete Fourier transforms of weighted
//!   signals", *IEEE Trans. Instrum. Meas.* 32 (1983) 350–355.
//! - M. Gasior, J. L. Gonzalez, "Improving FFT frequency measurement resolution by parabolic
//!   and Gaussian spectrum interpolation", *AIP Conf. Proc.* 732 (2004) 276–285.

use std::f64::consts::PI;

use crate::spectrum::Spectrum;
use crate::window::Window;

/// A line of a spectrum.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Peak {
    /// The frequency, Hz.
    pub freq_hz: f64,
    /// The amplitude, in the spectrum's unit.
    pub amplitude: f64,
}

/// The `count` largest peaks of a spectrum, largest first, with their bins' frequencies in
/// `band_hz` (inclusive; `None` for all). DC and the last bin are never peaks.
pub fn find_peaks(spectrum: &Spectrum, band_hz: Option<(f64, f64)>, count: usize) -> Vec<Peak> {
    let a = &spectrum.amplitude;
    let f = &spectrum.freq_hz;
    let (low, high) = band_hz.unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
    let mut found: Vec<Peak> = (1..a.len().saturating_sub(1))
        .filter(|&k| a[k] > a[k - 1] && a[k] >= a[k + 1] && f[k] >= low && f[k] <= high)
        .map(|k| refine(spectrum, k))
        .collect();
    found.sort_by(|x, y| y.amplitude.total_cmp(&x.amplitude));
    found.truncate(count);
    found
}

/// The line near bin k, from bins k − 1, k, k + 1.
fn refine(spectrum: &Spectrum, k: usize) -> Peak {
    let a = &spectrum.amplitude;
    let df = spectrum.bin_width_hz();
    if a[k - 1] <= 0.0 || a[k + 1] <= 0.0 {
        return Peak {
            freq_hz: spectrum.freq_hz[k],
            amplitude: a[k],
        };
    }
    // Bins of the padded transform per bin of the segment.
    let fine = spectrum.fft_len as f64 / spectrum.segment_len as f64;
    let p = if spectrum.fft_len == spectrum.segment_len {
        // The kernel's ratio of neighbours, inverted exactly (large-N limit): Hann gives
        // α = (1 + δ)/(2 − δ), rectangular α = δ/(1 − δ), α the larger neighbour over bin k.
        let (side, alpha) = if a[k + 1] >= a[k - 1] {
            (1.0, a[k + 1] / a[k])
        } else {
            (-1.0, a[k - 1] / a[k])
        };
        let delta = match spectrum.window {
            Window::Hann => (2.0 * alpha - 1.0) / (alpha + 1.0),
            Window::Rectangular => alpha / (1.0 + alpha),
        };
        side * delta.clamp(0.0, 0.5)
    } else {
        let (l, c, r) = (a[k - 1].ln(), a[k].ln(), a[k + 1].ln());
        let den = l - 2.0 * c + r;
        if den < 0.0 {
            (0.5 * (l - r) / den).clamp(-0.5, 0.5)
        } else {
            0.0
        }
    };
    let amplitude = a[k] / kernel(spectrum.window, p / fine);
    Peak {
        freq_hz: (k as f64 + p) * df,
        amplitude,
    }
}

/// The window's amplitude response at `x` bins from a line, 1 at 0 (the large-N limit).
fn kernel(window: Window, x: f64) -> f64 {
    if x.abs() < 1e-9 {
        return 1.0;
    }
    let sinc = (PI * x).sin() / (PI * x);
    match window {
        Window::Rectangular => sinc,
        Window::Hann => sinc / (1.0 - x * x),
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::TAU;

    use super::*;
    use crate::spectrum::{SpectrumOptions, amplitude_spectrum};

    #[test]
    fn interpolation_finds_a_hann_line_between_bins() {
        let fs = 100.0;
        let n = 1000; // bins of 0.1 Hz; the line sits at bin 37.37
        let y: Vec<f64> = (0..n)
            .map(|k| 2.0 * (TAU * 3.737 * k as f64 / fs).sin())
            .collect();
        let s = amplitude_spectrum(&y, fs, &SpectrumOptions::default()).unwrap();
        let p = find_peaks(&s, Some((1.0, 10.0)), 1)[0];
        assert!((p.freq_hz - 3.737).abs() < 0.001 * 0.1, "{}", p.freq_hz);
        assert!((p.amplitude - 2.0).abs() < 1e-3 * 2.0, "{}", p.amplitude);
        // Padded 4×: the Gaussian parabola, within a few hundredths of a (padded) bin.
        let opts = SpectrumOptions {
            padded_len: Some(4 * n),
            ..SpectrumOptions::default()
        };
        let s = amplitude_spectrum(&y, fs, &opts).unwrap();
        let p = find_peaks(&s, Some((1.0, 10.0)), 1)[0];
        assert!((p.freq_hz - 3.737).abs() < 0.05 * 0.025, "{}", p.freq_hz);
        assert!((p.amplitude - 2.0).abs() < 1e-2 * 2.0, "{}", p.amplitude);
    }
}
