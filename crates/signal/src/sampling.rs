//! Sampling rate and jitter, and resampling of uneven samples onto a uniform grid.
//!
//! Loggers such as the one of the thesis' test sulky sample at an uneven rate (90 to 102 Hz
//! there). An FFT assumes equal intervals, so uneven samples are first resampled at the
//! median rate by a natural cubic spline ([`resample`]); the sine fit always uses the raw
//! samples, and [`lomb_scargle`](crate::lomb_scargle) gives a periodogram of the raw samples
//! without resampling.

use crate::error::SignalError;
use crate::spline::NaturalSpline;

/// Intervals that agree to this relative tolerance count as uniform.
pub const UNIFORM_TOLERANCE: f64 = 1e-3;

/// The sampling of a recording, from its intervals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sampling {
    /// The lowest rate (the longest interval), Hz.
    pub min_hz: f64,
    /// The median rate (the median interval), Hz.
    pub median_hz: f64,
    /// The highest rate (the shortest interval), Hz.
    pub max_hz: f64,
    /// The mean rate, (N − 1) / duration, Hz.
    pub mean_hz: f64,
    /// The standard deviation of the intervals over the median interval.
    pub jitter: f64,
    /// Whether the longest and shortest intervals differ by at most [`UNIFORM_TOLERANCE`]
    /// times the median interval.
    pub uniform: bool,
}

/// The sampling of strictly increasing times (at least two).
pub fn sampling(time_s: &[f64]) -> Result<Sampling, SignalError> {
    if time_s.len() < 2 {
        return Err(SignalError::Settings(format!(
            "the sampling rate needs at least two times, not {}",
            time_s.len()
        )));
    }
    let dt: Vec<f64> = time_s.windows(2).map(|w| w[1] - w[0]).collect();
    if dt.iter().any(|d| !(*d > 0.0 && d.is_finite())) {
        return Err(SignalError::Settings(
            "the times must increase strictly".into(),
        ));
    }
    let med = median(&dt);
    let (lo, hi) = dt.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &d| {
        (lo.min(d), hi.max(d))
    });
    let n = dt.len() as f64;
    let mean = dt.iter().sum::<f64>() / n;
    let var = dt.iter().map(|d| (d - mean) * (d - mean)).sum::<f64>() / n;
    Ok(Sampling {
        min_hz: 1.0 / hi,
        median_hz: 1.0 / med,
        max_hz: 1.0 / lo,
        mean_hz: n / (time_s[time_s.len() - 1] - time_s[0]),
        jitter: var.sqrt() / med,
        uniform: hi - lo <= UNIFORM_TOLERANCE * med,
    })
}

/// The median of finite values (the mean of the two middle ones for an even count); NaN for
/// none.
pub fn median(values: &[f64]) -> f64 {
    let n = values.len();
    if n == 0 {
        return f64::NAN;
    }
    let mut v = values.to_vec();
    let (_, &mut upper, _) = v.select_nth_unstable_by(n / 2, f64::total_cmp);
    if n % 2 == 1 {
        return upper;
    }
    let lower = v[..n / 2].iter().copied().fold(f64::NEG_INFINITY, f64::max);
    0.5 * (lower + upper)
}

/// Samples on the uniform grid `t0 + k / rate_hz`.
#[derive(Clone, Debug, PartialEq)]
pub struct Resampled {
    /// The first time, s (the first raw sample's).
    pub t0: f64,
    /// The rate, Hz.
    pub rate_hz: f64,
    /// One row per channel, one value per grid time.
    pub values: Vec<Vec<f64>>,
}

impl Resampled {
    /// The grid's times, s.
    pub fn times(&self) -> Vec<f64> {
        let n = self.values.first().map_or(0, Vec::len);
        (0..n).map(|k| self.t0 + k as f64 / self.rate_hz).collect()
    }
}

/// Resamples channels sampled at strictly increasing `time_s` onto the grid
/// `t0 + k / rate_hz` (k = 0, 1, … while inside the recording) by the natural cubic spline
/// through the raw samples (zero second derivative at both ends).
///
/// Between samples the spline's error is about h⁴ |a⁗| / 384 for an interval h: for a
/// 3.8 Hz line sampled near 100 Hz, 1e-5 of its amplitude. It does not remove aliasing: the
/// rate should be the median rate or more.
pub fn resample(
    time_s: &[f64],
    channels: &[&[f64]],
    rate_hz: f64,
) -> Result<Resampled, SignalError> {
    if !(rate_hz > 0.0 && rate_hz.is_finite()) {
        return Err(SignalError::Settings(format!(
            "the resampling rate is {rate_hz} Hz"
        )));
    }
    if time_s.len() < 2 || channels.iter().any(|c| c.len() != time_s.len()) {
        return Err(SignalError::Settings(
            "resampling needs at least two samples and one value per time in each channel".into(),
        ));
    }
    let t0 = time_s[0];
    let span = time_s[time_s.len() - 1] - t0;
    // The last grid point may sit a rounding error past the last sample; it is clamped.
    let count = (span * rate_hz * (1.0 + 1e-12)).floor() as usize + 1;
    let values = channels
        .iter()
        .map(|y| {
            let s = NaturalSpline::new(time_s, y);
            s.eval_sorted((0..count).map(|k| t0 + k as f64 / rate_hz))
        })
        .collect();
    Ok(Resampled {
        t0,
        rate_hz,
        values,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rates_come_from_the_intervals() {
        let t = [0.0, 0.01, 0.02, 0.0325, 0.0425];
        let s = sampling(&t).unwrap();
        assert!((s.max_hz - 100.0).abs() < 1e-9);
        assert!((s.min_hz - 80.0).abs() < 1e-9);
        assert!((s.median_hz - 100.0).abs() < 1e-9);
        assert!(!s.uniform);
        // intervals 0.01, 0.01, 0.0125, 0.01: mean 0.010625, std √(3·0.000625² + 0.001875²)/2
        let std = ((3.0 * 0.000625f64.powi(2) + 0.001875f64.powi(2)) / 4.0).sqrt();
        assert!((s.jitter - std / 0.01).abs() < 1e-9);
    }

    #[test]
    fn equal_intervals_are_uniform() {
        let t: Vec<f64> = (0..1000).map(|k| 1.5 + k as f64 * 0.01).collect();
        let s = sampling(&t).unwrap();
        assert!(s.uniform);
        assert!((s.mean_hz - 100.0).abs() < 1e-9);
    }

    #[test]
    fn the_median_of_an_even_count_is_the_middle_mean() {
        assert!((median(&[4.0, 1.0, 3.0, 2.0]) - 2.5).abs() < 1e-15);
        assert!((median(&[5.0, 1.0, 3.0]) - 3.0).abs() < 1e-15);
    }
}
