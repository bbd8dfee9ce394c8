//! Data windows for the spectrum and the spectrogram.

use std::f64::consts::TAU;
use std::fmt;
use std::str::FromStr;

use crate::error::SignalError;

/// A data window.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Window {
    /// The periodic Hann window w(n) = ½ − ½ cos(2πn/N), n = 0..N (SciPy's
    /// `get_window("hann", N)`): sidelobes fall fast, so a weak line beside a strong one shows;
    /// a line between bins reads up to 15 % low before the sub-bin correction.
    #[default]
    Hann,
    /// No window (all ones): the narrowest peak, but leakage from a line between bins spreads
    /// far; Parseval's identity holds exactly.
    Rectangular,
}

impl Window {
    /// The window's coefficients for `n` samples.
    pub fn coefficients(self, n: usize) -> Vec<f64> {
        match self {
            Window::Rectangular => vec![1.0; n],
            Window::Hann => (0..n)
                .map(|k| 0.5 - 0.5 * (TAU * k as f64 / n as f64).cos())
                .collect(),
        }
    }

    /// The window's name, as parsed.
    pub fn name(self) -> &'static str {
        match self {
            Window::Hann => "hann",
            Window::Rectangular => "rectangular",
        }
    }
}

impl FromStr for Window {
    type Err = SignalError;

    fn from_str(s: &str) -> Result<Window, SignalError> {
        match s.trim().to_ascii_lowercase().as_str() {
            "hann" | "hanning" => Ok(Window::Hann),
            "rectangular" | "rect" | "boxcar" | "none" => Ok(Window::Rectangular),
            other => Err(SignalError::Settings(format!(
                "unknown window `{other}`: use hann or rectangular"
            ))),
        }
    }
}

impl fmt::Display for Window {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
