//! Complex amplitudes and phases: a steady-state sinusoid as a phasor, its phase relative to a
//! reference, the least-squares fit of a sampled sinusoid, and the small solves they need.

use super::*;

/// A complex amplitude: the crate's one complex type.
pub(super) type C = c64;

/// The phasor of a·sin ωt + b·cos ωt = Re[(b − i a) e^{iωt}].
pub(super) fn phasor(sin: f64, cos: f64) -> C {
    C::new(cos, -sin)
}

/// (a, b) of the phasor.
pub(super) fn sin_cos(z: C) -> (f64, f64) {
    (-z.im, z.re)
}

/// The phase φ of a·sin ωt + b·cos ωt = A·sin(ωt + φ), in degrees.
fn phase(sin: f64, cos: f64) -> f64 {
    cos.atan2(sin).to_degrees()
}

/// Wraps an angle in degrees into (−180, 180].
fn wrap(deg: f64) -> f64 {
    let mut d = deg % 360.0;
    if d <= -180.0 {
        d += 360.0;
    } else if d > 180.0 {
        d -= 360.0;
    }
    // No −0.
    d + 0.0
}

/// A time or step for a note, to six decimals.
pub(super) fn short(v: f64) -> String {
    let s = format!("{v:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The sinusoid of phasor z, its phase relative to `reference`; no phase (NaN) when its
/// amplitude is below 1e-12 of `scale`, where the phase is rounding noise.
pub(super) fn sinusoid(z: C, reference: Option<C>, scale: f64) -> Sinusoid {
    let (a, b) = sin_cos(z);
    let own = phase(a, b);
    let phase_deg = match reference {
        _ if z.norm() <= 1e-12 * scale => f64::NAN,
        Some(r) => {
            let (ra, rb) = sin_cos(r);
            wrap(own - phase(ra, rb))
        }
        None => wrap(own),
    };
    Sinusoid {
        sin: a,
        cos: b,
        amplitude: z.norm(),
        phase_deg,
    }
}

/// Least-squares fit of samples to [1, sin ωt, cos ωt]; None when the fit does not reproduce
/// the samples (the signal is not such a sinusoid) or a sample fails.
pub(super) fn fit_sinusoid(f: &dyn Fn(f64) -> Option<f64>, w: f64) -> Option<(f64, f64, f64)> {
    let span = 10.0 * std::f64::consts::TAU / w;
    let golden = 0.618_033_988_749_894_9;
    let times: Vec<f64> = (0..32)
        .map(|k| span * ((k as f64 + 0.5) * golden).fract())
        .collect();
    let samples: Vec<f64> = times.iter().map(|&t| f(t)).collect::<Option<_>>()?;
    let basis = |t: f64| [1.0, (w * t).sin(), (w * t).cos()];
    // Normal equations, 3 × 3.
    let mut m = [[0.0; 3]; 3];
    let mut r = [0.0; 3];
    for (&t, &y) in times.iter().zip(&samples) {
        let phi = basis(t);
        for i in 0..3 {
            r[i] += phi[i] * y;
            for j in 0..3 {
                m[i][j] += phi[i] * phi[j];
            }
        }
    }
    let c = solve3(m, r)?;
    let scale = samples.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let ok = times.iter().zip(&samples).all(|(&t, &y)| {
        let phi = basis(t);
        (c[0] * phi[0] + c[1] * phi[1] + c[2] * phi[2] - y).abs() <= 1e-9 * scale.max(1e-300)
    });
    ok.then_some((c[0], c[1], c[2]))
}

pub(super) fn solve3(mut m: [[f64; 3]; 3], mut r: [f64; 3]) -> Option<[f64; 3]> {
    for col in 0..3 {
        let p = (col..3).max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))?;
        if m[p][col].abs() < 1e-300 {
            return None;
        }
        m.swap(p, col);
        r.swap(p, col);
        let pivot = m[col];
        for row in col + 1..3 {
            let f = m[row][col] / pivot[col];
            for (x, y) in m[row].iter_mut().zip(&pivot).skip(col) {
                *x -= f * y;
            }
            r[row] -= f * r[col];
        }
    }
    let mut x = [0.0; 3];
    for i in (0..3).rev() {
        let s: f64 = (i + 1..3).map(|k| m[i][k] * x[k]).sum();
        x[i] = (r[i] - s) / m[i][i];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phases_are_measured_as_sin_with_a_shift() {
        // −X sin ωt is sin shifted by 180°; cos ωt is sin shifted by 90°.
        assert!((phase(-1.0, 0.0) - 180.0).abs() < 1e-12);
        assert!((phase(0.0, 1.0) - 90.0).abs() < 1e-12);
        let r = phasor(-0.4, 0.0);
        let s = sinusoid(phasor(1.0, 0.0), Some(r), 1.0);
        assert!((s.phase_deg.abs() - 180.0).abs() < 1e-12, "{s:?}");
        assert!((wrap(-190.0) - 170.0).abs() < 1e-12 && (wrap(540.0) - 180.0).abs() < 1e-12);
    }
}
