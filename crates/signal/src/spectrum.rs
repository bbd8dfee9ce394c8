//! The one-sided amplitude spectrum of uniform samples.
//!
//! Bin k of an N-point transform (N after zero padding) is at f_k = k·Fs/N, k = 0..=N/2
//! ([`rfft_freqs`], numpy's `rfftfreq`). The thesis' code (Appendix E) plotted bins against
//! `Fs/2*linspace(0,1,L)`, which puts bin L−1 at Fs/2 instead of (L−1)·Fs/NFFT: its axis is
//! wrong by the factor NFFT/(2L) (up to 2× with padding), which is why its "mirror point" moved
//! when zeros were added.
//!
//! Amplitudes are scaled by the window's coherent gain, so that a sine of amplitude A at a
//! bin's frequency reads A: A_k = 2|X_k| / Σw (|X_k| / Σw at DC and at the Nyquist bin), Σw
//! over the samples before padding. Welch averaging ([`SpectrumOptions::welch_segment`])
//! splits the samples into segments overlapping by half, windows each, and takes the root of
//! the mean of the squared amplitudes; the last partial segment is dropped (as SciPy's
//! `welch` does).

use std::io::{self, Write};

use realfft::RealFftPlanner;

use crate::error::SignalError;
use crate::fft::forward;
use crate::window::Window;

/// How to compute a spectrum.
///
/// The default: Hann window, no padding, one segment.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SpectrumOptions {
    /// The data window.
    pub window: Window,
    /// The transform length after zero padding (at least the samples, or the segment with
    /// Welch averaging); `None` for no padding. Padding interpolates the spectrum between
    /// bins; it does not separate lines closer than Fs/N.
    pub padded_len: Option<usize>,
    /// Welch averaging over segments of this many samples with 50 % overlap; `None` for one
    /// transform of all samples.
    pub welch_segment: Option<usize>,
}

/// A one-sided amplitude spectrum.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    /// The bin frequencies k·Fs/N, Hz.
    pub freq_hz: Vec<f64>,
    /// The amplitudes, in the samples' unit.
    pub amplitude: Vec<f64>,
    /// The amplitudes' unit, for the CSV header (`input` unless set).
    pub unit: String,
    /// The sample rate Fs, Hz.
    pub sample_rate_hz: f64,
    /// The transform length N (after padding).
    pub fft_len: usize,
    /// The samples in each transform before padding (all of them without Welch averaging).
    pub segment_len: usize,
    /// The window used.
    pub window: Window,
    /// How many segments were averaged (1 without Welch averaging).
    pub segments: usize,
}

/// The bin frequencies k·Fs/n for k = 0..=n/2, as numpy's `rfftfreq(n, 1/Fs)`.
pub fn rfft_freqs(n: usize, sample_rate_hz: f64) -> Vec<f64> {
    (0..=n / 2)
        .map(|k| k as f64 * sample_rate_hz / n as f64)
        .collect()
}

/// The one-sided amplitude spectrum of uniform samples at `sample_rate_hz`.
///
/// The samples are transformed as given; remove the offset first, or bin 0 and its leakage
/// hold it.
pub fn amplitude_spectrum(
    samples: &[f64],
    sample_rate_hz: f64,
    options: &SpectrumOptions,
) -> Result<Spectrum, SignalError> {
    let mut planner = RealFftPlanner::new();
    amplitude_spectrum_with(&mut planner, samples, sample_rate_hz, options)
}

/// [`amplitude_spectrum`] with a planner that may be reused.
pub(crate) fn amplitude_spectrum_with(
    planner: &mut RealFftPlanner<f64>,
    samples: &[f64],
    sample_rate_hz: f64,
    options: &SpectrumOptions,
) -> Result<Spectrum, SignalError> {
    if !(sample_rate_hz > 0.0 && sample_rate_hz.is_finite()) {
        return Err(SignalError::Settings(format!(
            "the sample rate is {sample_rate_hz} Hz"
        )));
    }
    let n = samples.len();
    let segment = options.welch_segment.unwrap_or(n);
    if segment < 2 || segment > n {
        return Err(SignalError::Settings(format!(
            "a spectrum needs segments of 2 to {n} samples (all there are), not {segment}"
        )));
    }
    let fft_len = options.padded_len.unwrap_or(segment);
    if fft_len < segment {
        return Err(SignalError::Settings(format!(
            "zero padding to {fft_len} samples is shorter than the {segment} samples transformed"
        )));
    }
    let w = options.window.coefficients(segment);
    let gain: f64 = w.iter().sum();
    let hop = (segment / 2).max(1);
    let bins = fft_len / 2 + 1;
    let mut power = vec![0.0; bins];
    let mut buffer = vec![0.0; fft_len];
    let mut segments = 0;
    let mut start = 0;
    while start + segment <= n {
        buffer.fill(0.0);
        for (b, (x, w)) in buffer
            .iter_mut()
            .zip(samples[start..start + segment].iter().zip(&w))
        {
            *b = x * w;
        }
        let x = forward(planner, &mut buffer);
        for (p, x) in power.iter_mut().zip(&x) {
            *p += x.norm_sqr();
        }
        segments += 1;
        if options.welch_segment.is_none() {
            break;
        }
        start += hop;
    }
    let amplitude = power
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let edge = k == 0 || (fft_len.is_multiple_of(2) && k == fft_len / 2);
            let factor = if edge { 1.0 } else { 2.0 };
            factor * (p / segments as f64).sqrt() / gain
        })
        .collect();
    Ok(Spectrum {
        freq_hz: rfft_freqs(fft_len, sample_rate_hz),
        amplitude,
        unit: "input".to_string(),
        sample_rate_hz,
        fft_len,
        segment_len: segment,
        window: options.window,
        segments,
    })
}

impl Spectrum {
    /// The bin width Fs/N, Hz.
    pub fn bin_width_hz(&self) -> f64 {
        self.sample_rate_hz / self.fft_len as f64
    }

    /// The one-sided power: A₀² + Σ A_k²/2 over the bins between, + A²_{N/2} at an even N's
    /// Nyquist bin (a sine of amplitude A has power A²/2).
    ///
    /// Parseval's identity: with the rectangular window, no padding and one segment, this
    /// equals the mean square of the samples ([`mean_square`]). A Hann window scales the
    /// power of broadband content by 3/8 / (1/2)² = 1.5 relative to lines.
    pub fn power(&self) -> f64 {
        let last = self.amplitude.len().saturating_sub(1);
        let even = self.fft_len.is_multiple_of(2);
        self.amplitude
            .iter()
            .enumerate()
            .map(|(k, a)| {
                if k == 0 || (even && k == last) {
                    a * a
                } else {
                    a * a / 2.0
                }
            })
            .sum()
    }

    /// Writes `freq_hz,amplitude_<unit>` and one row per bin.
    pub fn write_csv(&self, mut out: impl Write) -> io::Result<()> {
        writeln!(out, "freq_hz,amplitude_{}", self.unit)?;
        for (f, a) in self.freq_hz.iter().zip(&self.amplitude) {
            writeln!(out, "{f},{a}")?;
        }
        Ok(())
    }

    /// The CSV text of [`Spectrum::write_csv`].
    pub fn to_csv(&self) -> String {
        let mut out = Vec::new();
        let _ = self.write_csv(&mut out);
        String::from_utf8_lossy(&out).into_owned()
    }
}

/// The mean of the squared samples, the time-domain side of Parseval's identity.
pub fn mean_square(samples: &[f64]) -> f64 {
    samples.iter().map(|x| x * x).sum::<f64>() / samples.len() as f64
}

#[cfg(test)]
mod tests {
    use std::f64::consts::TAU;

    use super::*;

    #[test]
    fn a_sine_on_a_bin_reads_its_amplitude_with_either_window() {
        let fs = 64.0;
        let y: Vec<f64> = (0..256)
            .map(|k| 0.7 * (TAU * 5.0 * k as f64 / fs + 0.3).sin())
            .collect();
        for window in [Window::Hann, Window::Rectangular] {
            let opts = SpectrumOptions {
                window,
                ..SpectrumOptions::default()
            };
            let s = amplitude_spectrum(&y, fs, &opts).unwrap();
            let k = 20; // 5 Hz · 256 / 64
            assert!((s.freq_hz[k] - 5.0).abs() < 1e-12);
            assert!(
                (s.amplitude[k] - 0.7).abs() < 1e-12,
                "{window}: {}",
                s.amplitude[k]
            );
        }
    }

    #[test]
    fn welch_segments_overlap_by_half() {
        let y = vec![1.0; 100];
        let opts = SpectrumOptions {
            welch_segment: Some(20),
            ..SpectrumOptions::default()
        };
        let s = amplitude_spectrum(&y, 10.0, &opts).unwrap();
        assert_eq!(s.segments, 9); // starts 0, 10, …, 80
        assert!((s.amplitude[0] - 1.0).abs() < 1e-12); // a constant reads itself at DC
    }

    #[test]
    fn padding_shorter_than_the_data_is_refused() {
        let opts = SpectrumOptions {
            padded_len: Some(10),
            ..SpectrumOptions::default()
        };
        let e = amplitude_spectrum(&[0.0; 20], 1.0, &opts)
            .unwrap_err()
            .to_string();
        assert!(e.contains("zero padding to 10"), "{e}");
    }
}
