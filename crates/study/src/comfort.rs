//! Ride comfort: the ISO 2631-1:1997 frequency weightings for whole-body vibration, Wk
//! (vertical, z) and Wd (horizontal, x and y), and the frequency-weighted r.m.s. acceleration
//! a_w of a sampled acceleration signal.
//!
//! # The weighting
//!
//! Each weighting is the product of analog second-order sections (ISO 2631-1:1997, Annex A;
//! ISO 8041 tabulates the same constants), with s = j·2πf and ωᵢ = 2πfᵢ:
//!
//! | section | H(s) |
//! |---|---|
//! | band-limiting high-pass | s² / (s² + ω₁s/Q₁ + ω₁²) |
//! | band-limiting low-pass | ω₂² / (s² + ω₂s/Q₂ + ω₂²) |
//! | acceleration–velocity transition | (1 + s/ω₃) / (1 + s/(Q₄ω₄) + s²/ω₄²) |
//! | upward step | (s² + ω₅s/Q₅ + ω₅²) / (s² + ω₆s/Q₆ + ω₆²) |
//!
//! | | f₁ | Q₁ | f₂ | Q₂ | f₃ | f₄ | Q₄ | f₅ | Q₅ | f₆ | Q₆ |
//! |---|---|---|---|---|---|---|---|---|---|---|---|
//! | Wk | 0.4 Hz | 1/√2 | 100 Hz | 1/√2 | 12.5 Hz | 12.5 Hz | 0.63 | 2.37 Hz | 0.91 | 3.35 Hz | 0.91 |
//! | Wd | 0.4 Hz | 1/√2 | 100 Hz | 1/√2 | 2.0 Hz | 2.0 Hz | 0.63 | — | — | — | — |
//!
//! The upward step is normalised to unit gain at high frequency ((f₅/f₆)² ≈ 0.50 at low
//! frequency): that is the normalisation whose product reproduces the weighting factors of
//! ISO 2631-1 Table 3 and ISO 8041-1:2017 Annex B (both checked in the tests). Wd has no
//! upward step.
//!
//! # The time-domain filter
//!
//! [`WeightingFilter`] discretises every section separately by the bilinear transform with
//! frequency prewarping, s → ω₀·cot(ω₀Δt/2)·(1 − z⁻¹)/(1 + z⁻¹), so that each section's
//! digital response equals the analog one exactly at its own characteristic frequency ω₀
//! (f₁, f₂, f₄, and √(f₅f₆) for the upward step), and runs them as a cascade of biquads.
//! Elsewhere the digital filter reads the analog response at the warped frequency
//! ω₀·tan(ωΔt/2)/tan(ω₀Δt/2): the error grows like (fΔt)² and is worst near Nyquist, where
//! the 100 Hz band limit and the transitions crowd the top of the band. The sample rate must
//! therefore be well above the 100 Hz band limit: [`WeightingFilter::new`] refuses a rate below
//! [`MIN_SAMPLE_RATE_HZ`] = 500 Hz (Δt > 2 ms) rather than return a silently distorted a_w.
//! The worst gain error over the comfort band 0.5–80 Hz (at 80 Hz, the digital gain low) is
//! then 5.8 % at 500 Hz, 1.4 % at 1 kHz and 0.35 % at 2 kHz; up to 20 Hz it is 0.5 %, 0.12 %
//! and 0.03 %.
//! The filter does not band-limit its input: content of the sampled signal above Nyquist has
//! already aliased and no weighting can undo that.
//!
//! # References
//!
//! - ISO 2631-1:1997, *Mechanical vibration and shock — Evaluation of human exposure to
//!   whole-body vibration — Part 1: General requirements*, Annex A (definition of the
//!   weightings) and Table 3 (weighting factors in one-third octave bands, 0.1–400 Hz).
//! - ISO 8041-1:2017, *Human response to vibration — Measuring instrumentation — Part 1:
//!   General purpose vibration meters*, Annex B, Tables B.3 (Wd) and B.8 (Wk).
//! - A. V. Oppenheim, R. W. Schafer, *Discrete-Time Signal Processing*, 3rd ed., §7.2
//!   (the bilinear transformation and frequency warping).

use std::f64::consts::{FRAC_1_SQRT_2, PI};
use std::fmt;

use sulky_modal::c64;

/// The lowest sample rate [`WeightingFilter`] accepts, in Hz (a time step of at most 2 ms):
/// five times the 100 Hz band limit, where the bilinear transform's gain error stays below
/// 6 % up to 80 Hz.
pub const MIN_SAMPLE_RATE_HZ: f64 = 500.0;

/// An ISO 2631-1 frequency weighting for seated ride comfort.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Weighting {
    /// Vertical (z) acceleration at the seat surface; most sensitive between 4 and 8 Hz.
    Wk,
    /// Horizontal (x, y) acceleration at the seat surface; most sensitive between 0.5 and
    /// 2 Hz.
    Wd,
}

impl Weighting {
    /// Both weightings.
    pub const ALL: [Weighting; 2] = [Weighting::Wk, Weighting::Wd];

    /// Reads `wk` or `wd`, in any case.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL
            .into_iter()
            .find(|w| w.name().eq_ignore_ascii_case(name))
    }

    /// The name as the standard writes it: `Wk` or `Wd`.
    pub fn name(self) -> &'static str {
        match self {
            Weighting::Wk => "Wk",
            Weighting::Wd => "Wd",
        }
    }

    /// The analog sections, each normalised to u = s/ω₀ at its prewarp frequency f₀.
    fn sections(self) -> Vec<Analog> {
        const F1: f64 = 0.4;
        const F2: f64 = 100.0;
        const Q4: f64 = 0.63;
        let band = [
            // High-pass: u² / (u² + u/Q + 1).
            Analog {
                f0: F1,
                num: [0.0, 0.0, 1.0],
                den: [1.0, 1.0 / FRAC_1_SQRT_2, 1.0],
            },
            // Low-pass: 1 / (u² + u/Q + 1).
            Analog {
                f0: F2,
                num: [1.0, 0.0, 0.0],
                den: [1.0, 1.0 / FRAC_1_SQRT_2, 1.0],
            },
        ];
        // Acceleration–velocity transition: (1 + u·f₄/f₃) / (1 + u/Q₄ + u²).
        let transition = |f3: f64, f4: f64| Analog {
            f0: f4,
            num: [1.0, f4 / f3, 0.0],
            den: [1.0, 1.0 / Q4, 1.0],
        };
        match self {
            Weighting::Wk => {
                let (f5, q5, f6, q6) = (2.37, 0.91, 3.35, 0.91);
                let f0 = f64::sqrt(f5 * f6);
                let (r5, r6) = (f5 / f0, f6 / f0);
                let mut s = band.to_vec();
                s.push(transition(12.5, 12.5));
                // Upward step: (u² + u·r₅/Q₅ + r₅²) / (u² + u·r₆/Q₆ + r₆²), rᵢ = fᵢ/f₀.
                s.push(Analog {
                    f0,
                    num: [r5 * r5, r5 / q5, 1.0],
                    den: [r6 * r6, r6 / q6, 1.0],
                });
                s
            }
            Weighting::Wd => {
                let mut s = band.to_vec();
                s.push(transition(2.0, 2.0));
                s
            }
        }
    }
}

impl fmt::Display for Weighting {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One analog second-order section (c₀ + c₁u + c₂u²)/(d₀ + d₁u + d₂u²) in u = s/(2πf₀).
#[derive(Clone, Copy, Debug)]
struct Analog {
    f0: f64,
    num: [f64; 3],
    den: [f64; 3],
}

impl Analog {
    /// H(j·2πf).
    fn response(&self, f_hz: f64) -> c64 {
        let x = f_hz / self.f0;
        let at = |c: [f64; 3]| c64::new(c[0] - c[2] * x * x, c[1] * x);
        at(self.num) / at(self.den)
    }

    /// The bilinear transform prewarped at f₀ for the time step `dt`.
    fn discretise(&self, dt: f64) -> Biquad {
        let k = 1.0 / (PI * self.f0 * dt).tan();
        let z = |c: [f64; 3]| {
            [
                c[0] + c[1] * k + c[2] * k * k,
                2.0 * (c[0] - c[2] * k * k),
                c[0] - c[1] * k + c[2] * k * k,
            ]
        };
        let (b, a) = (z(self.num), z(self.den));
        Biquad {
            b: [b[0] / a[0], b[1] / a[0], b[2] / a[0]],
            a: [a[1] / a[0], a[2] / a[0]],
            s: [0.0; 2],
        }
    }
}

/// The analog weighting W(j·2πf) at `f_hz` (Hz).
///
/// The gain is 0 at 0 Hz (the 0.4 Hz band-limiting high-pass) and symmetric in ±f; a NaN
/// frequency gives NaN.
pub fn response(w: Weighting, f_hz: f64) -> c64 {
    w.sections()
        .iter()
        .fold(c64::new(1.0, 0.0), |h, s| h * s.response(f_hz))
}

/// The weighting factor |W(j·2πf)| at `f_hz` (Hz): for example Wk ≈ 0.482 at 1 Hz and
/// ≈ 1.054 at its 6.3 Hz peak, Wd ≈ 1.011 at 1 Hz.
pub fn gain(w: Weighting, f_hz: f64) -> f64 {
    response(w, f_hz).norm()
}

/// A digital second-order section, transposed direct form II.
#[derive(Clone, Copy, Debug)]
struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
    s: [f64; 2],
}

impl Biquad {
    fn step(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.s[0];
        self.s[0] = self.b[1] * x - self.a[0] * y + self.s[1];
        self.s[1] = self.b[2] * x - self.a[1] * y;
        y
    }
}

/// The weighting as a recursive digital filter for acceleration sampled every `dt` seconds,
/// one sample at a time, so it can run alongside a simulation without storing its output.
///
/// Starts at rest (zero past input). A non-finite input makes every later output NaN until
/// [`reset`](Self::reset).
#[derive(Clone, Debug)]
pub struct WeightingFilter {
    weighting: Weighting,
    dt: f64,
    sections: Vec<Biquad>,
}

/// A time step or a signal that the weighting cannot take.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum WeightingError {
    /// A time step that is zero, negative, NaN or infinite.
    #[error(
        "{weighting} comfort weighting: the time step dt = {dt} s must be a positive finite number"
    )]
    TimeStep {
        /// The weighting.
        weighting: Weighting,
        /// The step given, s.
        dt: f64,
    },
    /// A time step coarser than 1/[`MIN_SAMPLE_RATE_HZ`].
    #[error(
        "{weighting} comfort weighting: the time step dt = {dt} s ({:.4} Hz) is too coarse; the \
         ISO 2631-1 weighting filter needs a sample rate of at least \
         {min} Hz (dt ≤ {max_dt} s), five times its 100 Hz band limit, \
         for the bilinear transform to stay within 6 % of the standard's gain up to 80 Hz; \
         help: write the output at a step of {max_dt} s or finer",
        1.0 / .dt,
        min = MIN_SAMPLE_RATE_HZ,
        max_dt = 1.0 / MIN_SAMPLE_RATE_HZ
    )]
    TooCoarse {
        /// The weighting.
        weighting: Weighting,
        /// The step given, s.
        dt: f64,
    },
    /// An empty signal.
    #[error("{weighting} weighted r.m.s.: there are no samples")]
    NoSamples {
        /// The weighting.
        weighting: Weighting,
    },
    /// A settling window as long as the signal.
    #[error(
        "{weighting} weighted r.m.s.: settle_samples = {settle_samples} leaves nothing to average in \
         a signal of {samples} samples ({} s); help: settle for fewer samples or simulate longer",
        *.samples as f64 * *.dt
    )]
    NothingToAverage {
        /// The weighting.
        weighting: Weighting,
        /// The samples left out at the start.
        settle_samples: usize,
        /// The samples in the signal.
        samples: usize,
        /// The time step, s.
        dt: f64,
    },
    /// A sample that is NaN or infinite.
    #[error("{weighting} weighted r.m.s.: sample {index} (t = {t} s) is {value}")]
    NotFinite {
        /// The weighting.
        weighting: Weighting,
        /// The sample's index.
        index: usize,
        /// Its time, s.
        t: f64,
        /// Its value.
        value: f64,
    },
    /// A mean square too large for f64.
    #[error(
        "{weighting} weighted r.m.s.: the mean square overflows (the samples are too large for f64)"
    )]
    Overflow {
        /// The weighting.
        weighting: Weighting,
    },
}

impl WeightingFilter {
    /// The filter for time step `dt` (s); an error when `dt` is not a positive finite number
    /// or is coarser than 1/[`MIN_SAMPLE_RATE_HZ`] (2 ms).
    pub fn new(w: Weighting, dt: f64) -> Result<Self, WeightingError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(WeightingError::TimeStep { weighting: w, dt });
        }
        if dt > 1.0 / MIN_SAMPLE_RATE_HZ {
            return Err(WeightingError::TooCoarse { weighting: w, dt });
        }
        Ok(WeightingFilter {
            weighting: w,
            dt,
            sections: w.sections().iter().map(|s| s.discretise(dt)).collect(),
        })
    }

    /// The weighting it applies.
    pub fn weighting(&self) -> Weighting {
        self.weighting
    }

    /// Its time step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Back to rest, as after [`new`](Self::new).
    pub fn reset(&mut self) {
        for s in &mut self.sections {
            s.s = [0.0; 2];
        }
    }

    /// Takes the next acceleration sample and returns the next weighted sample, in the same
    /// unit (the filter is linear).
    pub fn step(&mut self, a: f64) -> f64 {
        self.sections.iter_mut().fold(a, |x, s| s.step(x))
    }
}

/// The frequency-weighted r.m.s. acceleration a_w of `samples` (taken every `dt` seconds,
/// starting at rest): the filter runs through every sample, and the mean square is taken over
/// those after the first `settle_samples`, so the filter's start-up transient can be left
/// out (the 0.4 Hz high-pass takes about 10 s to settle to 10⁻⁶).
///
/// An error for a bad `dt` (see [`WeightingFilter::new`]), no samples, no samples left after
/// `settle_samples`, a non-finite sample, or a result that overflows.
pub fn weighted_rms(
    w: Weighting,
    dt: f64,
    samples: &[f64],
    settle_samples: usize,
) -> Result<f64, WeightingError> {
    let mut filter = WeightingFilter::new(w, dt)?;
    if samples.is_empty() {
        return Err(WeightingError::NoSamples { weighting: w });
    }
    if settle_samples >= samples.len() {
        return Err(WeightingError::NothingToAverage {
            weighting: w,
            settle_samples,
            samples: samples.len(),
            dt,
        });
    }
    let mut sum = 0.0;
    for (k, &a) in samples.iter().enumerate() {
        if !a.is_finite() {
            return Err(WeightingError::NotFinite {
                weighting: w,
                index: k,
                t: k as f64 * dt,
                value: a,
            });
        }
        let y = filter.step(a);
        if k >= settle_samples {
            sum += y * y;
        }
    }
    let rms = (sum / (samples.len() - settle_samples) as f64).sqrt();
    if !rms.is_finite() {
        return Err(WeightingError::Overflow { weighting: w });
    }
    Ok(rms)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Nominal one-third octave frequencies of ISO 2631-1 Table 3, 0.1 … 400 Hz.
    const NOMINAL_HZ: [f64; 37] = [
        0.1, 0.125, 0.16, 0.2, 0.25, 0.315, 0.4, 0.5, 0.63, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5, 3.15,
        4.0, 5.0, 6.3, 8.0, 10.0, 12.5, 16.0, 20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0, 100.0,
        125.0, 160.0, 200.0, 250.0, 315.0, 400.0,
    ];

    /// ISO 2631-1:1997 Table 3, Wk factors × 1000, as printed (the digits set the rounding).
    const TABLE_3_WK: [&str; 37] = [
        "31.2", "48.6", "79.0", "121", "182", "263", "352", "418", "459", "477", "482", "484",
        "494", "531", "631", "804", "967", "1039", "1054", "1036", "988", "902", "768", "636",
        "513", "405", "314", "246", "186", "132", "88.7", "54.0", "28.5", "15.2", "7.90", "3.98",
        "1.95",
    ];

    /// ISO 2631-1:1997 Table 3, Wd factors × 1000, as printed.
    const TABLE_3_WD: [&str; 37] = [
        "62.4", "97.3", "158", "243", "365", "530", "713", "853", "944", "992", "1011", "1008",
        "968", "890", "776", "642", "512", "409", "323", "253", "212", "161", "125", "100", "80.0",
        "63.2", "49.4", "38.8", "29.5", "21.1", "14.1", "8.63", "4.55", "2.43", "1.26", "0.64",
        "0.31",
    ];

    /// ISO 8041-1:2017 Annex B design-goal factors at the exact band centres 10^(n/10) Hz,
    /// n = −10 … 26, four significant figures: Table B.8 (Wk).
    const ANNEX_B_WK: [f64; 37] = [
        0.03121, 0.04931, 0.07756, 0.1207, 0.1832, 0.2644, 0.3504, 0.4188, 0.4588, 0.4767, 0.4825,
        0.4846, 0.4935, 0.5308, 0.6335, 0.8071, 0.9648, 1.039, 1.054, 1.037, 0.9884, 0.8989,
        0.7743, 0.6373, 0.5103, 0.4031, 0.3160, 0.2451, 0.1857, 0.1339, 0.08873, 0.05311, 0.02922,
        0.01528, 0.007795, 0.003935, 0.001978,
    ];

    /// Table B.3 (Wd), as [`ANNEX_B_WK`].
    const ANNEX_B_WD: [f64; 37] = [
        0.06242, 0.09867, 0.1553, 0.2420, 0.3682, 0.5330, 0.7097, 0.8540, 0.9443, 0.9914, 1.011,
        1.007, 0.9707, 0.8913, 0.7733, 0.6398, 0.5143, 0.4081, 0.3226, 0.2550, 0.2017, 0.1597,
        0.1266, 0.1004, 0.07958, 0.06299, 0.04965, 0.03872, 0.02946, 0.02130, 0.01414, 0.008478,
        0.004668, 0.002442, 0.001246, 0.0006293, 0.0003164,
    ];

    /// The value of a printed number and the unit of its last digit.
    fn printed(s: &str) -> (f64, f64) {
        let decimals = s.split_once('.').map_or(0, |(_, d)| d.len());
        (s.parse().unwrap(), 10f64.powi(-(decimals as i32)))
    }

    /// Checks a printed ×1000 table at the nominal frequencies: every entry within half a unit
    /// of its last digit, except the `off_by_one` frequencies, allowed one unit.
    fn check_table_3(w: Weighting, table: &[&str; 37], off_by_one: &[f64], skip: &[f64]) {
        for (&f, &s) in NOMINAL_HZ.iter().zip(table) {
            if skip.iter().any(|&g| (g - f).abs() < 1e-9) {
                continue;
            }
            let (value, unit) = printed(s);
            let got = 1000.0 * gain(w, f);
            let units = (got - value) / unit;
            let allowed = if off_by_one.iter().any(|&g| (g - f).abs() < 1e-9) {
                1.0
            } else {
                0.5
            };
            assert!(
                units.abs() <= allowed,
                "{w} at {f} Hz: {got:.4} vs Table 3's {s} ({units:+.3} units of its last digit)"
            );
        }
    }

    #[test]
    fn comfort_wk_matches_iso_2631_1_table_3() {
        // 34 of 37 entries round to the printed digits. At 1.25 Hz (484.55 → printed 484)
        // and 16 Hz (768.70 → printed 768) the table's last digit is one below the rounding
        // of the standard's own formula; ISO 8041-1 Annex B (below) agrees with the formula.
        check_table_3(Weighting::Wk, &TABLE_3_WK, &[1.25, 16.0], &[]);
    }

    #[test]
    fn comfort_wd_matches_iso_2631_1_table_3() {
        check_table_3(Weighting::Wd, &TABLE_3_WD, &[], &[10.0]);
    }

    #[test]
    fn comfort_table_3_wd_10hz_is_a_misprint() {
        // Table 3 prints 212 for Wd at 10 Hz; the formula gives 201.7, as does ISO 8041-1
        // Table B.3 (0.2017 at 10 Hz), and Wd falls as 1/f there: √(253·161) = 201.8.
        let got = 1000.0 * gain(Weighting::Wd, 10.0);
        assert!((got - 201.7).abs() < 0.05, "{got}");
        assert!((got - (253.0f64 * 161.0).sqrt()).abs() < 0.5, "{got}");
        assert!((got - 212.0).abs() > 10.0, "{got}");
    }

    #[test]
    fn comfort_matches_iso_8041_1_annex_b() {
        // Table 3 of ISO 2631-1 is evaluated at the nominal frequencies (0.125 Hz: 48.6);
        // Annex B of ISO 8041-1 at the exact band centres (0.1259 Hz: 0.04931), to four
        // significant figures: every entry within half a unit of the fourth figure.
        for (w, table) in [(Weighting::Wk, ANNEX_B_WK), (Weighting::Wd, ANNEX_B_WD)] {
            for (i, &value) in table.iter().enumerate() {
                let n = i as i32 - 10;
                let f = 10f64.powf(f64::from(n) / 10.0);
                let unit = 10f64.powi(value.log10().floor() as i32 - 3);
                let got = gain(w, f);
                assert!(
                    (got - value).abs() <= 0.5 * unit,
                    "{w} at band {n} ({f:.4} Hz): {got:.6} vs Annex B's {value}"
                );
            }
        }
    }

    #[test]
    fn comfort_response_phase_and_limits() {
        // A filter with real coefficients: W(−f) is the conjugate of W(f); the gain vanishes at
        // 0 Hz and is symmetric in ±f.
        for w in Weighting::ALL {
            let (plus, minus) = (response(w, 3.0), response(w, -3.0));
            assert!((plus - minus.conj()).norm() < 1e-15 * plus.norm());
            assert!(gain(w, 0.0).abs() < 1e-300);
            assert!((gain(w, -7.0) - gain(w, 7.0)).abs() < 1e-15);
            assert!(gain(w, f64::NAN).is_nan());
        }
    }

    #[test]
    fn comfort_names() {
        for w in Weighting::ALL {
            assert_eq!(Weighting::from_name(w.name()), Some(w));
            assert_eq!(w.to_string(), w.name());
        }
        assert_eq!(Weighting::from_name("WK"), Some(Weighting::Wk));
        assert_eq!(Weighting::from_name("wd"), Some(Weighting::Wd));
        assert_eq!(Weighting::from_name("wf"), None);
        assert_eq!(Weighting::from_name(""), None);
    }

    /// The steady-state output/input r.m.s. ratio of the digital filter for a sine at `f`
    /// sampled at `fs`: 20 s to settle, then 10 s, a whole number of periods (10·f is an
    /// integer for every f used), over which the sampled sine's r.m.s. is exactly 1/√2.
    fn digital_gain(w: Weighting, f: f64, fs: f64) -> f64 {
        assert!((10.0 * f - (10.0 * f).round()).abs() < 1e-9);
        let mut filter = WeightingFilter::new(w, 1.0 / fs).unwrap();
        let settle = (20.0 * fs) as usize;
        let n = settle + (10.0 * fs) as usize;
        let mut sum = 0.0;
        for k in 0..n {
            let y = filter.step((2.0 * PI * f * k as f64 / fs).sin());
            if k >= settle {
                sum += y * y;
            }
        }
        (sum / (n - settle) as f64).sqrt() * 2f64.sqrt()
    }

    #[test]
    fn comfort_digital_matches_analog_at_1khz() {
        // Bilinear transform with prewarping: relative gain error at fs = 1 kHz measured
        // ≤ 3e-5 up to 8 Hz and −6.4e-4 (Wk) / −1.2e-3 (Wd) at 20 Hz, the (fΔt)² warping;
        // tolerance 2e-3.
        for w in Weighting::ALL {
            for f in [0.5, 1.0, 4.0, 8.0, 20.0] {
                let (d, a) = (digital_gain(w, f, 1000.0), gain(w, f));
                let err = d / a - 1.0;
                assert!(
                    err.abs() < 2e-3,
                    "{w} at {f} Hz: digital {d:.6}, analog {a:.6}"
                );
            }
        }
    }

    #[test]
    fn comfort_digital_error_at_the_top_of_the_band() {
        // At 80 Hz the documented bounds, measured −1.40 % (Wk) / −1.42 % (Wd) at 1 kHz,
        // −5.68 % / −5.79 % at the 500 Hz minimum, −0.35 % / −0.35 % at 2 kHz.
        for w in Weighting::ALL {
            for (fs, bound) in [(1000.0, 0.015), (500.0, 0.06), (2000.0, 0.004)] {
                let (d, a) = (digital_gain(w, 80.0, fs), gain(w, 80.0));
                let err = d / a - 1.0;
                assert!(err.abs() < bound, "{w} at 80 Hz, fs {fs}: error {err:+.4}");
            }
        }
    }

    #[test]
    fn comfort_digital_at_a_high_sample_rate() {
        // 20 kHz puts the 0.4 Hz high-pass poles within 2e-4 of z = 1: still accurate.
        for w in Weighting::ALL {
            let (d, a) = (digital_gain(w, 1.0, 20_000.0), gain(w, 1.0));
            assert!((d / a - 1.0).abs() < 1e-5, "{w}: {d} vs {a}");
        }
    }

    #[test]
    fn comfort_weighted_rms_of_a_sine() {
        let (fs, amp) = (1000.0, 2.5);
        for w in Weighting::ALL {
            for f in [1.0, 4.0, 8.0] {
                let settle = (20.0 * fs) as usize;
                let samples: Vec<f64> = (0..settle + 10_000)
                    .map(|k| amp * (2.0 * PI * f * k as f64 / fs).sin())
                    .collect();
                let got = weighted_rms(w, 1.0 / fs, &samples, settle).unwrap();
                let want = gain(w, f) * amp / 2f64.sqrt();
                assert!(
                    (got / want - 1.0).abs() < 1e-3,
                    "{w} at {f} Hz: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn comfort_filter_reset_and_stream() {
        // Stepping a stream equals the batch r.m.s.; reset() returns to rest.
        let dt = 1e-3;
        let samples: Vec<f64> = (0..5000).map(|k| (k as f64 * 0.037).sin()).collect();
        let mut filter = WeightingFilter::new(Weighting::Wk, dt).unwrap();
        let first: Vec<f64> = samples.iter().map(|&a| filter.step(a)).collect();
        filter.reset();
        let again: Vec<f64> = samples.iter().map(|&a| filter.step(a)).collect();
        assert!(
            first
                .iter()
                .zip(&again)
                .all(|(a, b)| a.to_bits() == b.to_bits())
        );
        let ms = first[1000..].iter().map(|y| y * y).sum::<f64>() / 4000.0;
        let batch = weighted_rms(Weighting::Wk, dt, &samples, 1000).unwrap();
        assert!((ms.sqrt() - batch).abs() <= 1e-15 * batch);
        assert_eq!(filter.weighting(), Weighting::Wk);
        assert!(filter.dt().to_bits() == dt.to_bits());
    }

    #[test]
    fn comfort_rejects_bad_time_steps() {
        for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let e = WeightingFilter::new(Weighting::Wk, dt)
                .unwrap_err()
                .to_string();
            assert!(e.contains("positive finite"), "{e}");
            let e = weighted_rms(Weighting::Wd, dt, &[1.0, 2.0], 0)
                .unwrap_err()
                .to_string();
            assert!(e.contains("positive finite"), "{e}");
        }
        // 400 Hz is below the 500 Hz minimum; exactly 500 Hz (dt = 2 ms) is accepted.
        let e = WeightingFilter::new(Weighting::Wd, 1.0 / 400.0)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("at least 500 Hz") && e.contains("400.0000 Hz"),
            "{e}"
        );
        assert!(WeightingFilter::new(Weighting::Wd, 0.002).is_ok());
        assert!(WeightingFilter::new(Weighting::Wd, 0.002 * (1.0 + 1e-12)).is_err());
    }

    #[test]
    fn comfort_rejects_bad_samples() {
        let (w, dt) = (Weighting::Wk, 1e-3);
        let e = weighted_rms(w, dt, &[], 0).unwrap_err().to_string();
        assert!(e.contains("no samples"), "{e}");
        for settle in [3, 4, usize::MAX] {
            let e = weighted_rms(w, dt, &[1.0, 2.0, 3.0], settle)
                .unwrap_err()
                .to_string();
            assert!(e.contains("leaves nothing to average"), "{e}");
        }
        for bad in [f64::NAN, f64::INFINITY] {
            let e = weighted_rms(w, dt, &[1.0, bad, 3.0], 0)
                .unwrap_err()
                .to_string();
            assert!(e.contains("sample 1"), "{e}");
        }
        let e = weighted_rms(w, dt, &[1e300; 10], 0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("overflows"), "{e}");
        // The last sample alone is averaged: a finite number.
        assert!(
            weighted_rms(w, dt, &[1.0, 2.0, 3.0], 2)
                .unwrap()
                .is_finite()
        );
    }

    #[test]
    fn weighting_errors_carry_the_step_and_the_sample() {
        let e = WeightingFilter::new(Weighting::Wd, 0.004).unwrap_err();
        assert!(
            matches!(e, WeightingError::TooCoarse { weighting: Weighting::Wd, dt } if dt.to_bits() == 0.004f64.to_bits()),
            "{e:?}"
        );
        assert_eq!(
            e.to_string(),
            "Wd comfort weighting: the time step dt = 0.004 s (250.0000 Hz) is too coarse; the ISO 2631-1 weighting filter needs a sample rate of at least 500 Hz (dt ≤ 0.002 s), five times its 100 Hz band limit, for the bilinear transform to stay within 6 % of the standard's gain up to 80 Hz; help: write the output at a step of 0.002 s or finer"
        );
        let e = WeightingFilter::new(Weighting::Wk, -1.0).unwrap_err();
        assert!(matches!(
            e,
            WeightingError::TimeStep {
                weighting: Weighting::Wk,
                ..
            }
        ));
        let e = weighted_rms(Weighting::Wk, 1e-3, &[1.0, f64::NAN], 0).unwrap_err();
        assert!(
            matches!(e, WeightingError::NotFinite { index: 1, t, value, .. } if t.to_bits() == 1e-3f64.to_bits() && value.is_nan()),
            "{e:?}"
        );
        assert_eq!(
            e.to_string(),
            "Wk weighted r.m.s.: sample 1 (t = 0.001 s) is NaN"
        );
        let e = weighted_rms(Weighting::Wk, 1e-3, &[1.0, 2.0], 2).unwrap_err();
        assert!(matches!(
            e,
            WeightingError::NothingToAverage {
                settle_samples: 2,
                samples: 2,
                ..
            }
        ));
        assert_eq!(
            e.to_string(),
            "Wk weighted r.m.s.: settle_samples = 2 leaves nothing to average in a signal of 2 samples (0.002 s); help: settle for fewer samples or simulate longer"
        );
        assert!(matches!(
            weighted_rms(Weighting::Wk, 1e-3, &[], 0),
            Err(WeightingError::NoSamples {
                weighting: Weighting::Wk
            })
        ));
        assert!(matches!(
            weighted_rms(Weighting::Wk, 1e-3, &[1e300; 10], 0),
            Err(WeightingError::Overflow { .. })
        ));
    }
}
