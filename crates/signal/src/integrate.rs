//! Acceleration to velocity and displacement, with the drift kept out.
//!
//! Integrating a measured acceleration twice turns an offset b into ½bt² of displacement and
//! noise into a random walk: after a minute at 100 Hz a 0.1 m/s² offset is 180 m, against a
//! sulky's 0.12 m stroke. That is what the thesis met with `cumtrapz` (Appendix D), available
//! here as [`Integration::Naive`] so that the drift can be shown. Two remedies:
//!
//! - [`Integration::FrequencyDomain`]: remove the offset and linear trend, transform, divide
//!   each bin by i2πf (velocity) and (i2πf)² (displacement), zero every bin outside the band
//!   [low, high] Hz, transform back. Exact for lines inside the band that fill whole periods;
//!   a line between bins leaks a little at the ends of the record.
//! - [`Integration::TimeDomain`]: remove the offset and trend, high-pass (an FFT brick-wall
//!   filter that zeroes the bins below the cut-off), integrate by the cumulative trapezoid,
//!   remove the trend again, high-pass, and repeat for the displacement.
//!
//! Both need uniform samples: uneven ones are first resampled at the median rate by the
//! natural cubic spline ([`resample`](crate::resample)), and the result is on that grid.
//! Neither can recover motion below the band (a slow climb of the track): that is what drifts.
//!
//! Traps:
//!
//! - The ends. The integration constants are unknown and the transform treats the record as
//!   periodic, so the first and last 1/low seconds or so carry transients: read amplitudes
//!   away from the ends (for a minute of a 3.8 Hz line and a 1 Hz low edge they move the
//!   whole-record displacement amplitude by about 0.4 %, the central half by 0.01 %).
//! - The trapezoid's own response. The cumulative trapezoid at step h passes a line at ω with
//!   the gain (ωh/2) / tan(ωh/2) ≈ 1 − (ωh)²/12 against the exact 1: for 3.8 Hz at 100 Hz
//!   that is 0.47 % low per integration, so [`Integration::TimeDomain`] reads a displacement
//!   about 0.9 % low. [`Integration::FrequencyDomain`] divides by the exact iω.

use std::f64::consts::TAU;

use realfft::RealFftPlanner;

use crate::error::SignalError;
use crate::fft::{C64, forward, inverse};
use crate::sampling::{resample, sampling};

/// How to integrate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Integration {
    /// Division by i2πf in the band `[low_hz, high_hz]`, zero outside.
    FrequencyDomain {
        /// The lowest frequency kept, Hz (above 0).
        low_hz: f64,
        /// The highest frequency kept, Hz.
        high_hz: f64,
    },
    /// Detrend, high-pass, cumulative trapezoid, detrend, twice.
    TimeDomain {
        /// The high-pass cut-off, Hz (above 0).
        high_pass_hz: f64,
    },
    /// The cumulative trapezoid twice on the raw samples, as the thesis did: it drifts.
    Naive,
}

/// Acceleration, velocity and displacement at the same times.
#[derive(Clone, Debug, PartialEq)]
pub struct Integrated {
    /// The times, s: the raw ones for [`Integration::Naive`], else the uniform grid.
    pub time_s: Vec<f64>,
    /// The acceleration integrated: the raw samples for [`Integration::Naive`], else the
    /// detrended, band-limited (and, if uneven, resampled) ones.
    pub acceleration: Vec<f64>,
    /// The velocity, in the acceleration's unit × s.
    pub velocity: Vec<f64>,
    /// The displacement, in the acceleration's unit × s².
    pub displacement: Vec<f64>,
}

/// Integrates the acceleration `a` at increasing `time_s` twice.
pub fn integrate(
    time_s: &[f64],
    a: &[f64],
    method: &Integration,
) -> Result<Integrated, SignalError> {
    if time_s.len() != a.len() || time_s.len() < 4 {
        return Err(SignalError::Settings(format!(
            "integration needs at least 4 samples with one time each, not {} times and {} values",
            time_s.len(),
            a.len()
        )));
    }
    if let Integration::Naive = method {
        let velocity = cumtrapz(time_s, a);
        let displacement = cumtrapz(time_s, &velocity);
        return Ok(Integrated {
            time_s: time_s.to_vec(),
            acceleration: a.to_vec(),
            velocity,
            displacement,
        });
    }
    let s = sampling(time_s)?;
    let (t, a, fs) = if s.uniform {
        (time_s.to_vec(), a.to_vec(), s.mean_hz)
    } else {
        let r = resample(time_s, &[a], s.median_hz)?;
        let t = r.times();
        (
            t,
            r.values.into_iter().next().unwrap_or_default(),
            s.median_hz,
        )
    };
    let nyquist = fs / 2.0;
    let mut planner = RealFftPlanner::new();
    let a = detrend(&t, &a);
    match *method {
        Integration::FrequencyDomain { low_hz, high_hz } => {
            if !(low_hz > 0.0 && high_hz > low_hz && low_hz < nyquist) {
                return Err(SignalError::Settings(format!(
                    "the integration band {low_hz}..{high_hz} Hz must have 0 < low < high and low below the Nyquist frequency {nyquist} Hz"
                )));
            }
            let n = a.len();
            let mut buf = a;
            let x = forward(&mut planner, &mut buf);
            let (mut xa, mut xv, mut xd) = (x.clone(), x.clone(), x);
            for k in 0..xa.len() {
                let f = k as f64 * fs / n as f64;
                if f < low_hz || f > high_hz {
                    xa[k] = C64::new(0.0, 0.0);
                    xv[k] = C64::new(0.0, 0.0);
                    xd[k] = C64::new(0.0, 0.0);
                } else {
                    let iw = C64::new(0.0, TAU * f);
                    xv[k] /= iw;
                    xd[k] /= iw * iw;
                }
            }
            Ok(Integrated {
                acceleration: inverse(&mut planner, xa, n),
                velocity: inverse(&mut planner, xv, n),
                displacement: inverse(&mut planner, xd, n),
                time_s: t,
            })
        }
        Integration::TimeDomain { high_pass_hz } => {
            if !(high_pass_hz > 0.0 && high_pass_hz < nyquist) {
                return Err(SignalError::Settings(format!(
                    "the high-pass cut-off {high_pass_hz} Hz must lie between 0 and the Nyquist frequency {nyquist} Hz"
                )));
            }
            let mut hp = |y: Vec<f64>| high_pass(&mut planner, y, fs, high_pass_hz);
            let acceleration = hp(a);
            let velocity = hp(detrend(&t, &cumtrapz(&t, &acceleration)));
            let displacement = hp(detrend(&t, &cumtrapz(&t, &velocity)));
            Ok(Integrated {
                time_s: t,
                acceleration,
                velocity,
                displacement,
            })
        }
        Integration::Naive => unreachable!("handled above"),
    }
}

/// The cumulative trapezoid ∫ y dt from the first time (0 there), MATLAB's `cumtrapz(t, y)`.
pub fn cumtrapz(time_s: &[f64], y: &[f64]) -> Vec<f64> {
    let n = y.len().min(time_s.len());
    let mut out = Vec::with_capacity(n);
    let mut sum = 0.0;
    if n > 0 {
        out.push(0.0);
    }
    for i in 1..n {
        sum += 0.5 * (y[i] + y[i - 1]) * (time_s[i] - time_s[i - 1]);
        out.push(sum);
    }
    out
}

/// `y` less its least-squares straight line in `time_s`.
pub fn detrend(time_s: &[f64], y: &[f64]) -> Vec<f64> {
    let n = y.len() as f64;
    let tm = time_s.iter().sum::<f64>() / n;
    let ym = y.iter().sum::<f64>() / n;
    let (mut stt, mut sty) = (0.0, 0.0);
    for (t, v) in time_s.iter().zip(y) {
        stt += (t - tm) * (t - tm);
        sty += (t - tm) * (v - ym);
    }
    let slope = if stt > 0.0 { sty / stt } else { 0.0 };
    time_s
        .iter()
        .zip(y)
        .map(|(t, v)| v - ym - slope * (t - tm))
        .collect()
}

/// Zeroes the bins below `cut_hz` of uniform samples at `fs`.
fn high_pass(planner: &mut RealFftPlanner<f64>, mut y: Vec<f64>, fs: f64, cut_hz: f64) -> Vec<f64> {
    let n = y.len();
    let mut x = forward(planner, &mut y);
    for (k, b) in x.iter_mut().enumerate() {
        if (k as f64) * fs / (n as f64) < cut_hz {
            *b = C64::new(0.0, 0.0);
        }
    }
    inverse(planner, x, n)
}

/// The displacement amplitude A/(2πf)² of a sinusoidal acceleration of amplitude A at f Hz
/// (m for A in m/s²).
pub fn displacement_amplitude(acceleration_amplitude: f64, freq_hz: f64) -> f64 {
    acceleration_amplitude / (TAU * freq_hz).powi(2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cumtrapz_integrates_a_straight_line_exactly() {
        let t = [0.0, 0.1, 0.25, 0.7, 1.0];
        let v = cumtrapz(&t, &[1.0, 1.2, 1.5, 2.4, 3.0]); // y = 1 + 2t, ∫ = t + t²
        for (t, v) in t.iter().zip(v) {
            assert!((v - (t + t * t)).abs() < 1e-14);
        }
    }

    #[test]
    fn the_thesis_stroke_from_its_acceleration() {
        // 230.23 ft/s² at 3.776 Hz: 0.409 ft (the thesis' input displacement, § 4).
        let x = displacement_amplitude(230.23, 3.776);
        assert!((x - 0.409).abs() < 0.0005, "{x}");
    }
}
