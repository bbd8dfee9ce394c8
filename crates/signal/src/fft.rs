//! Thin wrappers over realfft's real-to-complex transforms.

use realfft::RealFftPlanner;
use realfft::num_complex::Complex;

/// The complex type of the transforms.
pub(crate) type C64 = Complex<f64>;

/// The forward transform of `input` (its length is the transform's), bins 0..=n/2;
/// `input` is used as scratch.
pub(crate) fn forward(planner: &mut RealFftPlanner<f64>, input: &mut [f64]) -> Vec<C64> {
    let plan = planner.plan_fft_forward(input.len());
    let mut out = plan.make_output_vec();
    // The lengths come from the plan, so the transform cannot fail.
    let _ = plan.process(input, &mut out);
    out
}

/// The inverse transform to `n` real samples, scaled by 1/n so that it undoes [`forward`].
/// The imaginary parts of the DC bin (and of the Nyquist bin, for even n) are ignored.
pub(crate) fn inverse(planner: &mut RealFftPlanner<f64>, mut bins: Vec<C64>, n: usize) -> Vec<f64> {
    let plan = planner.plan_fft_inverse(n);
    bins.resize(n / 2 + 1, C64::new(0.0, 0.0));
    bins[0].im = 0.0;
    if n.is_multiple_of(2) {
        bins[n / 2].im = 0.0;
    }
    let mut out = plan.make_output_vec();
    let _ = plan.process(&mut bins, &mut out);
    let scale = 1.0 / n as f64;
    for v in &mut out {
        *v *= scale;
    }
    out
}
