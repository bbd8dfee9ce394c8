//! The sum of squares of a part over the output grid in closed form, for `rms(...)`, instead of
//! a pass over every point.
//!
//! A point of the grid is y_k = h·z_k, with z_k = A^k z₀ the state of an augmented linear
//! system: the transient e_S (stepped by Φ), for each forcing frequency ω_j the pair
//! (cos ω_j t, sin ω_j t) (stepped by the rotation through ω_j·Δt) and a constant 1, and
//! h = [g_S, α₁, β₁, …, c₀]. The sum over the L points from `first` on is then a quadratic form,
//!
//! Σ_{k<L} y²_{first+k} = wᵀ S_L w,  w = A^first z₀,  S_L = Σ_{k<L} (A^k)ᵀ hᵀh A^k,
//!
//! and doubling gives S_L in O(log L) products of d × d matrices, d = |S| + 2·(frequencies) + 1
//! (5 for the disk), where the pass over the grid takes L steps:
//!
//! S_{2N} = S_N + (A^N)ᵀ S_N A^N,  S_{N+1} = S_N + (h A^N)ᵀ (h A^N).
//!
//! The result agrees with the sum taken point by point to rounding, not to the bit: within a
//! few k·ε relative after k points where an oscillation is undamped (its phase after k steps is
//! known to about that, by either way of summing), far closer where it decays. It treats the
//! last output point as k·Δt although the grid's last time is t_end itself (the two differ by
//! under 1e-12·t_end, which `Transient::new` requires).

use sulky_system::linalg::Dense;

/// One part's data for [`square_sum`].
pub(super) struct Part<'a> {
    /// g_S, the part's weights on the transient's states.
    pub(super) g: &'a [f64],
    /// c₀, and α_j, β_j per frequency.
    pub(super) constant: f64,
    pub(super) cos: &'a [f64],
    pub(super) sin: &'a [f64],
}

/// The largest augmented system [`square_sum`] takes (beyond, the grid is walked: the
/// doubling's d³ per product would cost more than the points' d each).
pub(super) const LARGEST: usize = 16;

/// The size d of the augmented system for `states` transient states and `frequencies`.
pub(super) fn size(states: usize, frequencies: usize) -> usize {
    states + 2 * frequencies + 1
}

/// Σ y_k² over the `count` output points from `first` on, for the transient Φ (on S, from
/// `e0`) and the forcing frequencies' phase steps `steps[j]` = ω_j·Δt.
pub(super) struct Job<'a> {
    pub(super) phi: &'a Dense,
    pub(super) e0: &'a [f64],
    pub(super) steps: &'a [f64],
    pub(super) part: Part<'a>,
    pub(super) first: usize,
    pub(super) count: usize,
}

/// The sum of `job`; None when the augmented system is larger than [`LARGEST`]. Run on the
/// widest instruction set `arch` has (the same operations in the same order on each, so the
/// same bits).
pub(super) fn square_sum(arch: pulp::Arch, job: Job<'_>) -> Option<f64> {
    arch.dispatch(job)
}

impl pulp::WithSimd for Job<'_> {
    type Output = Option<f64>;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> Option<f64> {
        // Fixed sizes, so that the products unroll; above 8 padded to 16 with states that
        // stay 0.
        Some(match size(self.e0.len(), self.steps.len()) {
            1 => fixed::<1>(&self),
            2 => fixed::<2>(&self),
            3 => fixed::<3>(&self),
            4 => fixed::<4>(&self),
            5 => fixed::<5>(&self),
            6 => fixed::<6>(&self),
            7 => fixed::<7>(&self),
            8 => fixed::<8>(&self),
            ..=LARGEST => fixed::<LARGEST>(&self),
            _ => return None,
        })
    }
}

type Square<const D: usize> = [[f64; D]; D];

/// [`square_sum`] in a D × D augmented system (d ≤ D; the rest is zero).
#[inline(always)]
fn fixed<const D: usize>(job: &Job<'_>) -> f64 {
    let (phi, e0, part, count) = (job.phi, job.e0, &job.part, job.count);
    let r = e0.len();
    // A = blockdiag(Φ, R(ω₁Δt), …, 1), z₀ = [e0, 1, 0, …, 1], h = [g_S, α₁, β₁, …, c₀].
    let mut a = [[0.0; D]; D];
    let (mut z, mut h) = ([0.0; D], [0.0; D]);
    for i in 0..r {
        for j in 0..r {
            a[i][j] = phi[(i, j)];
        }
        (z[i], h[i]) = (e0[i], part.g[i]);
    }
    for (j, &step) in job.steps.iter().enumerate() {
        let (s, c) = step.sin_cos();
        let at = r + 2 * j;
        (a[at][at], a[at][at + 1], a[at + 1][at], a[at + 1][at + 1]) = (c, -s, s, c);
        (z[at], z[at + 1]) = (1.0, 0.0);
        (h[at], h[at + 1]) = (part.cos[j], part.sin[j]);
    }
    let last = r + 2 * job.steps.len();
    (a[last][last], z[last], h[last]) = (1.0, 1.0, part.constant);

    // w = A^first z₀, by squaring.
    let z = apply(&power(&a, job.first), &z);
    // S_count and P = A^N, from the most significant bit of count down.
    let mut sum = [[0.0; D]; D];
    let mut p = identity::<D>();
    for bit in (0..usize::BITS - count.leading_zeros()).rev() {
        // N → 2N: S += Pᵀ S P, P ← P².
        let sp = mul(&sum, &p);
        for (i, row) in sum.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v += (0..D).map(|k| p[k][i] * sp[k][j]).sum::<f64>();
            }
        }
        p = mul(&p, &p);
        if count >> bit & 1 == 1 {
            // N → N + 1: S += (hP)ᵀ(hP), P ← P A.
            let hp: [f64; D] = std::array::from_fn(|j| (0..D).map(|i| h[i] * p[i][j]).sum());
            for (i, row) in sum.iter_mut().enumerate() {
                for (j, v) in row.iter_mut().enumerate() {
                    *v += hp[i] * hp[j];
                }
            }
            p = mul(&p, &a);
        }
    }
    // wᵀ S w.
    let sz = apply(&sum, &z);
    z.iter().zip(&sz).map(|(a, b)| a * b).sum()
}

#[inline(always)]
fn identity<const D: usize>() -> Square<D> {
    std::array::from_fn(|i| std::array::from_fn(|j| if i == j { 1.0 } else { 0.0 }))
}

#[inline(always)]
fn mul<const D: usize>(a: &Square<D>, b: &Square<D>) -> Square<D> {
    let mut out = [[0.0; D]; D];
    for (row, a_row) in out.iter_mut().zip(a) {
        for (&v, b_row) in a_row.iter().zip(b) {
            for (o, &b) in row.iter_mut().zip(b_row) {
                *o += v * b;
            }
        }
    }
    out
}

#[inline(always)]
fn apply<const D: usize>(a: &Square<D>, x: &[f64; D]) -> [f64; D] {
    std::array::from_fn(|i| a[i].iter().zip(x).map(|(a, x)| a * x).sum())
}

/// a^m by squaring.
#[inline(always)]
fn power<const D: usize>(a: &Square<D>, m: usize) -> Square<D> {
    let (mut out, mut x, mut m) = (identity::<D>(), *a, m);
    while m > 0 {
        if m & 1 == 1 {
            out = mul(&out, &x);
        }
        m >>= 1;
        if m > 0 {
            x = mul(&x, &x);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::{Job, Part, square_sum};
    use crate::evaluate::fast_transient::uniform;
    use sulky_system::linalg::Dense;

    /// The closed form against a reference sum: each point from e^{kAΔt} e₀ (an exponential
    /// every 64 points, stepped by Φ in between) and the sinusoids evaluated directly, the
    /// squares summed with Neumaier's compensation, to 10·k·ε relative after k points. Damped, undamped and growing oscillators of
    /// one and two coordinates (two and four states), one and two frequencies, a constant,
    /// windows starting at the first point and later, one point to 20,001.
    #[test]
    fn the_closed_form_is_the_sum_point_by_point() {
        let mut state = 11;
        let dt = 1e-3;
        let mut worst = 0.0_f64;
        for trial in 0..60 {
            let mut u = || uniform(&mut state);
            let r = if trial % 2 == 0 { 2 } else { 4 };
            // A·Δt of decoupled oscillators, ζ from −0.02 (growing) to 1.
            let mut a = Dense::zeros(r);
            for b in 0..r / 2 {
                let wn = 2.0 + 80.0 * u();
                let zeta = if trial % 5 == 0 {
                    0.0
                } else {
                    1.02 * u() - 0.02
                };
                let at = 2 * b;
                a[(at, at + 1)] = dt;
                a[(at + 1, at)] = -wn * wn * dt;
                a[(at + 1, at + 1)] = -2.0 * zeta * wn * dt;
            }
            let exp = |k: usize| {
                let mut ka = a.clone();
                for i in 0..r {
                    for j in 0..r {
                        ka[(i, j)] *= k as f64;
                    }
                }
                sulky_ode::expm::expm(&ka).unwrap()
            };
            let phi = exp(1);
            let frequencies: Vec<f64> = (0..1 + trial % 2).map(|_| 100.0 * (u() - 0.3)).collect();
            let e0: Vec<f64> = (0..r).map(|_| u() - 0.5).collect();
            let g: Vec<f64> = (0..r).map(|_| 2.0 * u() - 1.0).collect();
            let cos: Vec<f64> = frequencies.iter().map(|_| u() - 0.5).collect();
            let sin: Vec<f64> = frequencies.iter().map(|_| u() - 0.5).collect();
            let constant = if trial % 3 == 0 { 0.0 } else { u() - 0.5 };
            let count = [1, 2, 63, 1000, 10_001, 20_001][trial % 6];
            let first = [0, 1, 500, 4321][trial % 4];
            let (mut sum, mut compensation) = (0.0_f64, 0.0_f64);
            let mut e = vec![0.0; r];
            for k in first..first + count {
                if (k - first) % 64 == 0 {
                    exp(k).mul_vec(&e0, &mut e);
                } else {
                    let mut next = vec![0.0; r];
                    phi.mul_vec(&e, &mut next);
                    e = next;
                }
                let t = k as f64 * dt;
                let mut y = constant;
                y += g.iter().zip(&e).map(|(a, b)| a * b).sum::<f64>();
                for (j, &wj) in frequencies.iter().enumerate() {
                    y += cos[j] * (wj * t).cos() + sin[j] * (wj * t).sin();
                }
                let term = y * y;
                let total = sum + term;
                compensation += if sum.abs() >= term {
                    (sum - total) + term
                } else {
                    (term - total) + sum
                };
                sum = total;
            }
            let want = sum + compensation;
            let steps: Vec<f64> = frequencies.iter().map(|w| w * dt).collect();
            let part = Part {
                g: &g,
                constant,
                cos: &cos,
                sin: &sin,
            };
            let arch = pulp::Arch::new();
            let job = Job {
                phi: &phi,
                e0: &e0,
                steps: &steps,
                part,
                first,
                count,
            };
            let got = square_sum(arch, job).unwrap();
            // An undamped oscillation's phase after k steps is known to about k·ε (its step is
            // a rounded number), the reference's and the closed form's alike.
            let error = ((got - want) / want).abs() / ((first + count) as f64 * f64::EPSILON);
            worst = worst.max(error);
            assert!(error < 10.0, "trial {trial}: {got} vs {want}");
        }
        eprintln!("largest relative error, in units of (first + count)·ε: {worst}");
    }
}
