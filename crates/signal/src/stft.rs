//! The spectrogram: short-time amplitude spectra of uniform samples (Appendix F of the thesis
//! drew one to confirm the 3 Hz stride line).
//!
//! Segments of `segment` samples start every `hop` samples (the last partial one is dropped);
//! each is Hann-windowed and scaled as [`amplitude_spectrum`](crate::amplitude_spectrum)
//! scales, so that a steady sine on a bin reads its amplitude. A frame's time is its
//! segment's centre. The data only: plotting is done elsewhere.

use std::io::{self, Write};

use realfft::RealFftPlanner;

use crate::error::SignalError;
use crate::fft::forward;
use crate::spectrum::rfft_freqs;
use crate::window::Window;

/// Amplitudes over time and frequency.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrogram {
    /// Each frame's centre time, s.
    pub times_s: Vec<f64>,
    /// The bin frequencies k·Fs/segment, Hz.
    pub freq_hz: Vec<f64>,
    /// The amplitudes, frame by frame: `magnitude[i * freq_hz.len() + k]` is frame i, bin k.
    pub magnitude: Vec<f64>,
    /// The amplitudes' unit, for the CSV header (`input` unless set).
    pub unit: String,
}

impl Spectrogram {
    /// The amplitudes of frame `i`.
    pub fn frame(&self, i: usize) -> &[f64] {
        let nf = self.freq_hz.len();
        &self.magnitude[i * nf..(i + 1) * nf]
    }

    /// Writes `time_s,freq_hz,amplitude_<unit>`, one row per frame and bin (frames in order).
    pub fn write_csv(&self, mut out: impl Write) -> io::Result<()> {
        writeln!(out, "time_s,freq_hz,amplitude_{}", self.unit)?;
        for (i, t) in self.times_s.iter().enumerate() {
            for (f, a) in self.freq_hz.iter().zip(self.frame(i)) {
                writeln!(out, "{t},{f},{a}")?;
            }
        }
        Ok(())
    }

    /// The CSV text of [`Spectrogram::write_csv`].
    pub fn to_csv(&self) -> String {
        let mut out = Vec::new();
        let _ = self.write_csv(&mut out);
        String::from_utf8_lossy(&out).into_owned()
    }
}

/// The spectrogram of uniform samples at `sample_rate_hz`, the first taken at `t0_s`.
pub fn spectrogram(
    samples: &[f64],
    sample_rate_hz: f64,
    t0_s: f64,
    segment: usize,
    hop: usize,
) -> Result<Spectrogram, SignalError> {
    let n = samples.len();
    if segment < 4 || segment > n || hop == 0 {
        return Err(SignalError::Settings(format!(
            "a spectrogram needs segments of 4 to {n} samples and a hop of at least 1, not {segment} and {hop}"
        )));
    }
    if !(sample_rate_hz > 0.0 && sample_rate_hz.is_finite()) {
        return Err(SignalError::Settings(format!(
            "the sample rate is {sample_rate_hz} Hz"
        )));
    }
    let w = Window::Hann.coefficients(segment);
    let gain: f64 = w.iter().sum();
    let freq_hz = rfft_freqs(segment, sample_rate_hz);
    let nf = freq_hz.len();
    let frames = (n - segment) / hop + 1;
    let mut planner = RealFftPlanner::new();
    let mut buffer = vec![0.0; segment];
    let mut magnitude = Vec::with_capacity(frames * nf);
    let mut times_s = Vec::with_capacity(frames);
    for i in 0..frames {
        let start = i * hop;
        for (b, (x, w)) in buffer
            .iter_mut()
            .zip(samples[start..start + segment].iter().zip(&w))
        {
            *b = x * w;
        }
        let x = forward(&mut planner, &mut buffer);
        magnitude.extend(x.iter().enumerate().map(|(k, x)| {
            let edge = k == 0 || (segment.is_multiple_of(2) && k == segment / 2);
            (if edge { 1.0 } else { 2.0 }) * x.norm() / gain
        }));
        times_s.push(t0_s + (start as f64 + segment as f64 / 2.0) / sample_rate_hz);
    }
    Ok(Spectrogram {
        times_s,
        freq_hz,
        magnitude,
        unit: "input".to_string(),
    })
}

#[cfg(test)]
mod tests {
    use std::f64::consts::TAU;

    use super::*;

    #[test]
    fn a_frequency_step_shows_in_the_frames_before_and_after() {
        // 2 Hz for 4 s, then 5 Hz for 4 s, at 64 Hz; segments of 128 samples (0.5 Hz bins).
        let fs = 64.0;
        let y: Vec<f64> = (0..512)
            .map(|k| {
                let t = k as f64 / fs;
                let f = if t < 4.0 { 2.0 } else { 5.0 };
                1.5 * (TAU * f * t).sin()
            })
            .collect();
        let s = spectrogram(&y, fs, 10.0, 128, 64).unwrap();
        assert_eq!(s.times_s.len(), 7);
        assert!((s.times_s[0] - 11.0).abs() < 1e-12); // centre of the first 2 s segment
        let peak = |i: usize| {
            let fr = s.frame(i);
            let k = (0..fr.len())
                .max_by(|&a, &b| fr[a].total_cmp(&fr[b]))
                .unwrap();
            (s.freq_hz[k], fr[k])
        };
        let (f, a) = peak(0);
        assert!(
            (f - 2.0).abs() < 1e-12 && (a - 1.5).abs() < 1e-12,
            "{f} {a}"
        );
        let (f, a) = peak(6);
        assert!(
            (f - 5.0).abs() < 1e-12 && (a - 1.5).abs() < 1e-12,
            "{f} {a}"
        );
        assert!(
            s.to_csv()
                .starts_with("time_s,freq_hz,amplitude_input\n11,0,")
        );
    }
}
