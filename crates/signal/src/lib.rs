//! sulky signal analysis: read an accelerometer recording, find its stride line, and turn the
//! acceleration into the displacement that drives a model.
//!
//! The thesis behind sulky measured a sulky's arm with an accelerometer, took a DFT to find
//! the trotting horse's stride frequency, approximated the acceleration by a sine (230.23
//! ft/s² at 3.776 Hz) and integrated it to an input displacement of 0.409 ft. Its code got
//! three things wrong that this crate gets right:
//!
//! - the frequency axis: `Fs/2*linspace(0,1,L)` instead of f_k = k·Fs/N
//!   ([`rfft_freqs`], [`amplitude_spectrum`]);
//! - the sampling: the logger ran at 90 to 102 Hz, not at the assumed 100 Hz. Here the
//!   [`sampling`] is measured, uneven samples are resampled by a cubic spline for the FFT
//!   ([`resample`]) or analysed raw by [`lomb_scargle`], and the sine is fitted to the raw
//!   samples ([`fit_sines`]);
//! - the integration: `cumtrapz` twice drifts without bound ([`Integration::Naive`]); the
//!   other [`Integration`] methods remove offset and trend and keep only a band.
//!
//! The design decision worth knowing: amplitudes and frequencies come from a nonlinear
//! least-squares fit on the raw samples, not from the spectrum. The spectrum (with sub-bin
//! peak interpolation, [`find_peaks`]) only gives the start; the fit of offset, trend,
//! fundamental and locked harmonics then reaches the noise limit, independent of the window's
//! scalloping, of resampling errors and of the bin width, and gives standard errors.
//!
//! [`read`] takes CSV or a workbook sheet and refuses, with the row and column, any cell it
//! cannot use; [`analyse`] does the rest and gives a [`Report`] (JSON or text).
//!
//! # Example
//!
//! A vertical accelerometer in g: gravity, the stride line of the thesis (7.156 g at
//! 3.776 Hz), sampled unevenly between 90 and 102 Hz:
//!
//! ```
//! use sulky_signal::{Channel, Options, Recording, Scale, analyse};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let mut t = vec![0.0];
//! for k in 1..3000 {
//!     let dt = 1.0 / 90.0 + (1.0 / 102.0 - 1.0 / 90.0) * ((k * 37 % 101) as f64 / 100.0);
//!     t.push(t[k - 1] + dt);
//! }
//! let z: Vec<f64> = t
//!     .iter()
//!     .map(|t| 1.0 + 7.156 * (2.0 * std::f64::consts::PI * 3.776 * t).sin())
//!     .collect();
//! let recording = Recording::new("arm", "t", t, vec![Channel { name: "z".into(), values: z }])?;
//! let options = Options { scale: Scale::G, band_hz: Some((1.0, 10.0)), ..Options::default() };
//! let report = analyse(&recording, &options)?;
//! let f = &report.columns[0].fundamental;
//! assert!(!report.uniform);
//! assert!((f.freq_hz - 3.776).abs() < 1e-9);
//! assert!((f.amplitude - 7.156).abs() < 1e-8);
//! // 7.156 g = 70.18 m/s² at 3.776 Hz moves 0.1247 m (0.409 ft).
//! assert!((report.columns[0].displacement_amplitude_m - 0.1247).abs() < 1e-4);
//! # Ok(())
//! # }
//! ```

mod error;
mod fft;
mod fit;
mod integrate;
mod linalg;
mod lomb_scargle;
mod peaks;
mod read;
mod report;
mod sampling;
mod scale;
mod spectrum;
mod spline;
mod stft;
mod window;
mod xlsx;

pub use error::SignalError;
pub use fit::{Line, MAX_HARMONICS, SineFit, fit_sines};
pub use integrate::{
    Integrated, Integration, cumtrapz, detrend, displacement_amplitude, integrate,
};
pub use lomb_scargle::lomb_scargle;
pub use peaks::{Peak, find_peaks};
pub use read::{
    Channel, ColumnRef, GAP_FACTOR, MIN_SAMPLES, ReadOptions, Recording, Warning, read,
    read_csv_str,
};
pub use report::{ColumnReport, Fundamental, Options, Rates, Report, analyse};
pub use sampling::{Resampled, Sampling, UNIFORM_TOLERANCE, median, resample, sampling};
pub use scale::{FOOT, STANDARD_GRAVITY, Scale};
pub use spectrum::{Spectrum, SpectrumOptions, amplitude_spectrum, mean_square, rfft_freqs};
pub use stft::{Spectrogram, spectrogram};
pub use window::Window;
