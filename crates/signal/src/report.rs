//! The analysis of a recording, column by column: offset, RMS, spectrum peaks, the fitted
//! fundamental with its harmonics, and the displacement amplitude, as JSON or text.
//!
//! For each column: the offset and linear trend are removed, the samples (resampled at the
//! median rate if uneven) are transformed, the largest peak in the band is the fundamental's
//! start, and [`fit_sines`] refines it on the raw samples. The JSON layout is fixed (it is
//! `sulky signal --format json`):
//!
//! ```text
//! {"samples": N, "duration_s": …, "sample_rate_hz": {"min": …, "median": …, "max": …},
//!  "uniform": bool, "method": "…",
//!  "columns": {"COL": {"offset": …, "rms": …,
//!    "fundamental": {"freq_hz": …, "amplitude": …, "amplitude_si": …, "phase_rad": …,
//!                    "freq_hz_stderr": …, "amplitude_stderr": …},
//!    "harmonics": [{"freq_hz": …, "amplitude": …}], "peaks": [{"freq_hz": …, "amplitude": …}],
//!    "displacement_amplitude_m": …}}}
//! ```

use std::fmt::Write as _;

use realfft::RealFftPlanner;
use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};

use crate::error::SignalError;
use crate::fit::{MAX_HARMONICS, SineFit, fit_sines};
use crate::integrate::{detrend, displacement_amplitude};
use crate::peaks::{Peak, find_peaks};
use crate::read::{Recording, Warning};
use crate::sampling::{Sampling, resample, sampling};
use crate::scale::Scale;
use crate::spectrum::{Spectrum, SpectrumOptions, amplitude_spectrum_with};
use crate::window::Window;

/// Harmonics above the Nyquist frequency times this are not fitted.
const NYQUIST_MARGIN: f64 = 0.98;

/// How to analyse a recording.
///
/// The default: values in m/s², the fundamental searched over the whole spectrum, 2 harmonics
/// (2f₀ and 3f₀), Hann window, no padding, no Welch averaging, 3 peaks listed.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// The recorded unit.
    pub scale: Scale,
    /// Where to look for the fundamental, `(low, high)` Hz; `None` for the whole spectrum.
    /// For a trotting horse the gait band is about 1 to 10 Hz. The fundamental is the largest
    /// peak in the band: when a harmonic is stronger than the stride line, narrow the band.
    pub band_hz: Option<(f64, f64)>,
    /// Harmonics fitted besides the fundamental (at 2f₀, 3f₀, …), at most
    /// [`MAX_HARMONICS`]; those above the Nyquist frequency are left out.
    pub harmonics: usize,
    /// The spectrum's window.
    pub window: Window,
    /// Zero padding of the spectrum to this length.
    pub padded_len: Option<usize>,
    /// Welch averaging with segments of this many samples.
    pub welch_segment: Option<usize>,
    /// How many spectrum peaks to list.
    pub peaks: usize,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            scale: Scale::MetresPerSecondSquared,
            band_hz: None,
            harmonics: 2,
            window: Window::Hann,
            padded_len: None,
            welch_segment: None,
            peaks: 3,
        }
    }
}

impl Options {
    /// Checks the ranges.
    pub fn validate(&self) -> Result<(), SignalError> {
        if let Some((low, high)) = self.band_hz
            && !(low >= 0.0 && high > low && high.is_finite())
        {
            return Err(SignalError::Settings(format!(
                "the band {low}..{high} Hz needs 0 <= low < high"
            )));
        }
        if self.harmonics > MAX_HARMONICS {
            return Err(SignalError::Settings(format!(
                "{} harmonics: at most {MAX_HARMONICS}",
                self.harmonics
            )));
        }
        let k = self.scale.factor();
        if !(k > 0.0 && k.is_finite()) {
            return Err(SignalError::Factor(k));
        }
        Ok(())
    }
}

/// Sample rates, Hz.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Rates {
    /// The lowest (the longest interval).
    pub min: f64,
    /// The median.
    pub median: f64,
    /// The highest (the shortest interval).
    pub max: f64,
}

/// The fitted fundamental.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Fundamental {
    /// f₀, Hz.
    pub freq_hz: f64,
    /// The amplitude, in the recorded unit.
    pub amplitude: f64,
    /// The amplitude in m/s².
    pub amplitude_si: f64,
    /// φ in (−π, π] of a·sin(2πf₀t + φ), t the recording's time.
    pub phase_rad: f64,
    /// The standard error of f₀, Hz.
    pub freq_hz_stderr: f64,
    /// The standard error of the amplitude, in the recorded unit.
    pub amplitude_stderr: f64,
}

/// The analysis of one column.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ColumnReport {
    /// The column's name (the JSON key).
    #[serde(skip)]
    pub name: String,
    /// The mean, in the recorded unit.
    pub offset: f64,
    /// The root mean square about the offset, in the recorded unit.
    pub rms: f64,
    /// The fitted fundamental.
    pub fundamental: Fundamental,
    /// The fitted harmonics 2f₀, 3f₀, … (frequency and amplitude in the recorded unit).
    pub harmonics: Vec<Peak>,
    /// The largest spectrum peaks (sub-bin), largest first.
    pub peaks: Vec<Peak>,
    /// The fundamental's displacement amplitude A/(2πf₀)², m.
    pub displacement_amplitude_m: f64,
    /// The spectrum the peaks come from, in the recorded unit.
    #[serde(skip)]
    pub spectrum: Spectrum,
    /// The whole fit (offset, trend, every phase and standard error).
    #[serde(skip)]
    pub fit: SineFit,
}

/// The analysis of a recording.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    /// The number of samples.
    pub samples: usize,
    /// Last time − first time, s.
    pub duration_s: f64,
    /// The sample rates.
    pub sample_rate_hz: Rates,
    /// Whether the intervals agree to 1e-3 (relative).
    pub uniform: bool,
    /// How the spectrum was made, such as `fft` or `cubic resampling at 96 Hz, then fft`.
    pub method: String,
    /// One analysis per column, in the recording's order (a JSON object keyed by name).
    #[serde(serialize_with = "by_name")]
    pub columns: Vec<ColumnReport>,
    /// The source's name.
    #[serde(skip)]
    pub source: String,
    /// The recorded unit.
    #[serde(skip)]
    pub scale: Scale,
    /// The jitter and mean rate.
    #[serde(skip)]
    pub sampling: Sampling,
    /// The recording's warnings (gaps).
    #[serde(skip)]
    pub warnings: Vec<Warning>,
}

/// The columns as a JSON object in their order.
fn by_name<S: Serializer>(columns: &[ColumnReport], s: S) -> Result<S::Ok, S::Error> {
    let mut map = s.serialize_map(Some(columns.len()))?;
    for c in columns {
        map.serialize_entry(&c.name, c)?;
    }
    map.end()
}

/// Analyses every column of a recording.
pub fn analyse(recording: &Recording, options: &Options) -> Result<Report, SignalError> {
    options.validate()?;
    let t = &recording.time_s;
    let s = sampling(t)?;
    let p = 3 + 2 * (options.harmonics + 1);
    if t.len() <= 2 * p {
        return Err(SignalError::TooFewSamples {
            path: recording.source.clone(),
            found: t.len(),
            needed: 2 * p + 1,
        });
    }
    let (fs, mut method, uniform_series) = if s.uniform {
        (s.mean_hz, "fft".to_string(), None)
    } else {
        let channels: Vec<&[f64]> = recording
            .channels
            .iter()
            .map(|c| c.values.as_slice())
            .collect();
        let r = resample(t, &channels, s.median_hz)?;
        let m = format!("cubic resampling at {} Hz, then fft", short(s.median_hz));
        (s.median_hz, m, Some(r))
    };
    if let Some(seg) = options.welch_segment {
        method += &format!(
            " (welch, {seg}-sample {} segments, 50 % overlap)",
            options.window
        );
    } else if options.window != Window::Hann {
        method += &format!(" ({} window)", options.window);
    }
    if let Some(len) = options.padded_len {
        method += &format!(", zero-padded to {len}");
    }
    let grid_t = uniform_series.as_ref().map(|r| r.times());
    let mut planner = RealFftPlanner::new();
    let spectrum_options = SpectrumOptions {
        window: options.window,
        padded_len: options.padded_len,
        welch_segment: options.welch_segment,
    };
    let nyquist = fs / 2.0;
    let mut columns = Vec::with_capacity(recording.channels.len());
    for (i, ch) in recording.channels.iter().enumerate() {
        let y = &ch.values;
        let offset = y.iter().sum::<f64>() / y.len() as f64;
        let rms =
            (y.iter().map(|v| (v - offset) * (v - offset)).sum::<f64>() / y.len() as f64).sqrt();
        if !(rms > 0.0 && rms.is_finite()) {
            return Err(SignalError::Flat {
                column: ch.name.clone(),
                why: if rms == 0.0 {
                    format!("every sample is {}", y[0])
                } else {
                    "its values are too large to square (above about 1e150)".to_string()
                },
            });
        }
        let series = match (&uniform_series, &grid_t) {
            (Some(r), Some(gt)) => detrend(gt, &r.values[i]),
            _ => detrend(t, y),
        };
        let mut spectrum = amplitude_spectrum_with(&mut planner, &series, fs, &spectrum_options)?;
        spectrum.unit = options.scale.unit().to_string();
        // The fit's start comes from one full-length transform: Welch segments are too coarse.
        let full = if options.welch_segment.is_some() {
            let o = SpectrumOptions {
                welch_segment: None,
                padded_len: None,
                ..spectrum_options
            };
            Some(amplitude_spectrum_with(&mut planner, &series, fs, &o)?)
        } else {
            None
        };
        let start_spectrum = full.as_ref().unwrap_or(&spectrum);
        let band = options.band_hz.unwrap_or((0.0, nyquist));
        let Some(start) = find_peaks(start_spectrum, Some(band), 1).first().copied() else {
            return Err(SignalError::NoPeak {
                column: ch.name.clone(),
                low_hz: band.0,
                high_hz: band.1,
                nyquist_hz: nyquist,
            });
        };
        let room = ((NYQUIST_MARGIN * nyquist / start.freq_hz).floor() as usize).saturating_sub(1);
        let harmonics = options.harmonics.min(room);
        let fit = fit_sines(t, y, start.freq_hz, harmonics).map_err(|e| match e {
            SignalError::Fit { why, .. } => SignalError::Fit {
                column: ch.name.clone(),
                why,
            },
            other => other,
        })?;
        let f0 = *fit.fundamental();
        let k = options.scale.factor();
        columns.push(ColumnReport {
            name: ch.name.clone(),
            offset,
            rms,
            fundamental: Fundamental {
                freq_hz: f0.freq_hz,
                amplitude: f0.amplitude,
                amplitude_si: f0.amplitude * k,
                phase_rad: f0.phase_rad,
                freq_hz_stderr: fit.freq_hz_stderr,
                amplitude_stderr: f0.amplitude_stderr,
            },
            harmonics: fit.lines[1..]
                .iter()
                .map(|l| Peak {
                    freq_hz: l.freq_hz,
                    amplitude: l.amplitude,
                })
                .collect(),
            peaks: find_peaks(&spectrum, None, options.peaks),
            displacement_amplitude_m: displacement_amplitude(f0.amplitude * k, f0.freq_hz),
            spectrum,
            fit,
        });
    }
    Ok(Report {
        samples: t.len(),
        duration_s: t[t.len() - 1] - t[0],
        sample_rate_hz: Rates {
            min: s.min_hz,
            median: s.median_hz,
            max: s.max_hz,
        },
        uniform: s.uniform,
        method,
        columns,
        source: recording.source.clone(),
        scale: options.scale,
        sampling: s,
        warnings: recording.warnings.clone(),
    })
}

/// A number with at most 3 decimals, trailing zeros removed: 100, 96.25.
fn short(x: f64) -> String {
    let s = format!("{x:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

impl Report {
    /// The report as a JSON value. Its objects sort their keys (serde_json's map), columns
    /// included; [`Report::to_json_string`] keeps the documented order.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
    }

    /// The report as indented JSON text, keys in the documented order and the columns in the
    /// recording's. Non-finite numbers (a standard error of an exact fit can be NaN) are
    /// written as `null`.
    pub fn to_json_string(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|_| "null".to_string())
    }

    /// A summary for people.
    pub fn to_text(&self) -> String {
        let s = &self.sampling;
        let u = self.scale.unit();
        let mut out = String::new();
        let _ = writeln!(
            out,
            "{}: {} samples over {:.3} s, {} (median {} Hz{})",
            self.source,
            self.samples,
            self.duration_s,
            if self.uniform {
                format!("uniform at {} Hz", short(s.mean_hz))
            } else {
                format!("uneven, {} to {} Hz", short(s.min_hz), short(s.max_hz))
            },
            short(s.median_hz),
            if self.uniform {
                String::new()
            } else {
                format!(", jitter {:.1} %", 100.0 * s.jitter)
            },
        );
        let _ = writeln!(
            out,
            "spectrum: {}; sine fit on the raw samples",
            self.method
        );
        for w in &self.warnings {
            let _ = writeln!(out, "warning: {w}");
        }
        for c in &self.columns {
            let f = &c.fundamental;
            let _ = writeln!(
                out,
                "\n{}: offset {:.6} {u}, rms {:.6} {u}",
                c.name, c.offset, c.rms
            );
            let _ = writeln!(
                out,
                "  fundamental  {:.6} ± {:.2e} Hz, amplitude {:.6} ± {:.2e} {u} ({:.5} m/s²), phase {:.4} rad",
                f.freq_hz,
                f.freq_hz_stderr,
                f.amplitude,
                f.amplitude_stderr,
                f.amplitude_si,
                f.phase_rad
            );
            let _ = writeln!(
                out,
                "  displacement amplitude {:.6} m ({:.5} ft)",
                c.displacement_amplitude_m,
                c.displacement_amplitude_m / crate::scale::FOOT
            );
            let list = |v: &[Peak]| {
                v.iter()
                    .map(|p| format!("{:.4} Hz {:.5} {u}", p.freq_hz, p.amplitude))
                    .collect::<Vec<_>>()
                    .join("; ")
            };
            if !c.harmonics.is_empty() {
                let _ = writeln!(out, "  harmonics    {}", list(&c.harmonics));
            }
            let _ = writeln!(out, "  peaks        {}", list(&c.peaks));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rates_print_short() {
        assert_eq!(short(100.0), "100");
        assert_eq!(short(96.25), "96.25");
        assert_eq!(short(95.99996), "96");
    }
}
