//! The fused walk of [`super::Transient`]'s common case, two states and one frequency: a
//! case's whole blocks folded into the running maximum, and the bounds that let it pass over
//! what cannot exceed that maximum (the module documentation of [`super`]).

use super::BLOCK;

/// Points per sub-block of the fused walk's bounds ([`block2`]).
pub(super) const SUB: usize = 8;

/// Sub-blocks per block.
pub(super) const SUBS: usize = BLOCK / SUB;

/// The relative slack on every bound of [`block2`]: far above the few roundings by which a
/// computed point can exceed the exact value its bound holds.
const SLACK: f64 = 1e-12;

/// What lets the fused walk ([`block2`]) pass over a block, or a sub-block of [`SUB`] points, without
/// evaluating it. A point of the block starting at b is y_j = c₀ + G_j·e_b + σ(t_{b+j}), with
/// σ = α cos ωt + β sin ωt the steady oscillation. The transient part is bounded by
/// |G_j·e_b| ≤ ‖G_j‖ ‖e_b‖ (Cauchy–Schwarz, ‖G_j‖ at most `gamma` over the sub-block), and σ
/// over a sub-block lies between its values at the sub-block's ends unless it turns inside
/// (its derivative changes sign; a sub-block spans under half a period, so it turns at most
/// once), where it reaches ±A, A = √(α² + β²) = `amplitude`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Bounds {
    /// max ‖G_j‖₂ over the j of each sub-block.
    gamma: [f64; SUBS],
    /// max ‖G_j‖₂ over the block.
    gamma_block: f64,
    amplitude: f64,
    omega: f64,
}

impl Bounds {
    /// The bounds of one part from `gamma2`, the largest ‖G_j‖₂² over the j of each sub-block
    /// ([`rows2`]), with [α, β] its steady oscillation's cosine and sine coefficients at
    /// frequency `omega`.
    pub(super) fn new(gamma2: [f64; SUBS], [al, be]: [f64; 2], omega: f64) -> Bounds {
        let gamma = gamma2.map(f64::sqrt);
        Bounds {
            gamma,
            gamma_block: gamma.into_iter().fold(0.0, f64::max),
            amplitude: (al * al + be * be).sqrt(),
            omega,
        }
    }
}

/// The rows G_j = g Φ^j (j < [`BLOCK`]) of two states into `g0` and `g1` (`phi` row-major),
/// each summed as the general product sums it (the same bits); returns the largest ‖G_j‖₂² of
/// each sub-block for [`Bounds::new`]. A NaN row gives a NaN bound, which passes nothing over.
pub(super) fn rows2(
    [mut r0, mut r1]: [f64; 2],
    [p00, p01, p10, p11]: [f64; 4],
    g0: &mut [f64; BLOCK],
    g1: &mut [f64; BLOCK],
) -> [f64; SUBS] {
    let mut gamma2 = [0.0; SUBS];
    for (i, (g0, g1)) in g0
        .as_chunks_mut::<SUB>()
        .0
        .iter_mut()
        .zip(g1.as_chunks_mut::<SUB>().0)
        .enumerate()
    {
        let mut largest = 0.0_f64;
        for (a, b) in g0.iter_mut().zip(g1) {
            (*a, *b) = (r0, r1);
            let size = r0 * r0 + r1 * r1;
            largest = if size <= largest { largest } else { size };
            (r0, r1) = (r0 * p00 + r1 * p10, r0 * p01 + r1 * p11);
        }
        gamma2[i] = largest;
    }
    gamma2
}

/// The steady oscillation's tables at each sub-block's ends, for the blocks of a grid whose
/// cos ωt and sin ωt are `cos` and `sin`: per whole block, [`ENDS`] numbers, cos at the
/// sub-blocks' first points, cos at their last, then sin at their first and last ([`block2`]
/// reads them side by side instead of eight points apart).
pub(super) fn ends(cos: &[f64], sin: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(cos.len() / BLOCK * ENDS);
    for (c, s) in cos
        .as_chunks::<BLOCK>()
        .0
        .iter()
        .zip(sin.as_chunks::<BLOCK>().0)
    {
        for table in [c, s] {
            out.extend((0..SUBS).map(|i| table[i * SUB]));
            out.extend((0..SUBS).map(|i| table[i * SUB + SUB - 1]));
        }
    }
    out
}

/// Numbers per block in the table of [`ends`].
pub(super) const ENDS: usize = 4 * SUBS;

/// The whole blocks of one part in the two-state, one-frequency case, folded into the
/// running maximum `best` (of y_j, or of |y_j|), with the transient stepped from `e` a block
/// at a time (e ← Φ^BLOCK e, `jump` row-major); returns the maximum and the state after the
/// last block. A pulp operation, so that it is compiled for each instruction set and run on
/// the widest the machine has: the same operations in the same order on every one (no fused
/// multiply-add), so the same maxima to the bit.
pub(super) struct Walk2<'a> {
    pub(super) g: [&'a [f64; BLOCK]; 2],
    /// cos ωt and sin ωt over the blocks walked.
    pub(super) waves: [&'a [f64]; 2],
    /// Their values at the sub-blocks' ends over the same blocks ([`ends`]; empty without
    /// `bounds`).
    pub(super) ends: &'a [f64],
    pub(super) jump: [f64; 4],
    pub(super) e: [f64; 2],
    /// The steady state's [c₀, α, β].
    pub(super) steady: [f64; 3],
    pub(super) abs: bool,
    pub(super) bounds: Option<Bounds>,
    pub(super) best: f64,
}

impl pulp::WithSimd for Walk2<'_> {
    type Output = (f64, [f64; 2]);

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> (f64, [f64; 2]) {
        let Walk2 {
            g,
            waves: [cos, sin],
            ends,
            jump: [j00, j01, j10, j11],
            e: [mut e0, mut e1],
            steady: [c0, al, be],
            abs,
            bounds,
            mut best,
        } = self;
        let blocks = cos
            .as_chunks::<BLOCK>()
            .0
            .iter()
            .zip(sin.as_chunks::<BLOCK>().0);
        match &bounds {
            Some(b) => {
                for ((c, s), ends) in blocks.zip(ends.as_chunks::<ENDS>().0) {
                    best = block2(g, [c, s], ends, [c0, e0, e1, al, be], abs, b, best);
                    (e0, e1) = (j00 * e0 + j01 * e1, j10 * e0 + j11 * e1);
                }
            }
            None => {
                for (c, s) in blocks {
                    best = kernel2(g, [c, s], [c0, e0, e1, al, be], abs, best);
                    (e0, e1) = (j00 * e0 + j01 * e1, j10 * e0 + j11 * e1);
                }
            }
        }
        (best, [e0, e1])
    }
}

/// One whole block folded into `best` as [`kernel2`] folds it, passing over what its bounds
/// show cannot exceed `best` ([`Bounds`]): first the block whole, then each sub-block. A point
/// passed over is one whose value could not have changed the maximum, so the result is the
/// maximum over every point, to the bit. Once the transient has decayed only the few points
/// near each crest of the oscillation are evaluated.
#[inline(always)]
fn block2(
    g: [&[f64; BLOCK]; 2],
    [cos, sin]: [&[f64; BLOCK]; 2],
    ends: &[f64; ENDS],
    v: [f64; 5],
    abs: bool,
    b: &Bounds,
    best: f64,
) -> f64 {
    let [c0, e0, e1, al, be] = v;
    let norm = (e0 * e0 + e1 * e1).sqrt();
    // |y| ≤ |c₀| + A + the transient's bound over the block (a NaN or an infinity is never
    // passed over: the comparison fails).
    let reach = c0.abs() + b.amplitude + b.gamma_block * norm;
    if reach + SLACK * reach <= best {
        return best;
    }
    // Each sub-block's bound, the eight side by side (they vectorise).
    let (cos_first, rest) = ends.split_at(SUBS);
    let (cos_last, rest) = rest.split_at(SUBS);
    let (sin_first, sin_last) = rest.split_at(SUBS);
    let mut bound = [0.0; SUBS];
    for i in 0..SUBS {
        let (cf, cl, sf, sl) = (cos_first[i], cos_last[i], sin_first[i], sin_last[i]);
        let at_first = al * cf + be * sf;
        let at_last = al * cl + be * sl;
        let (mut low, mut high) = (at_first.min(at_last), at_first.max(at_last));
        // σ' = ω (β cos ωt − α sin ωt) at the sub-block's ends.
        let rising_first = b.omega * (be * cf - al * sf) > 0.0;
        let rising_last = b.omega * (be * cl - al * sl) > 0.0;
        // σ turns inside when they differ: a crest if it rose first, a trough if it fell.
        if rising_first && !rising_last {
            high = b.amplitude;
        }
        if !rising_first && rising_last {
            low = -b.amplitude;
        }
        let transient = b.gamma[i] * norm;
        let steady = if abs {
            (c0 + low).abs().max((c0 + high).abs())
        } else {
            c0 + high
        };
        let slack = SLACK * (c0.abs() + b.amplitude + transient);
        bound[i] = steady + transient + slack;
    }
    let mut best = best;
    for (i, &bound) in bound.iter().enumerate() {
        if bound <= best {
            continue;
        }
        #[cfg(test)]
        tests::EVALUATED.with(|n| n.set(n.get() + 1));
        let sub = |x| sub_block(x, i * SUB);
        best = kernel2([sub(g[0]), sub(g[1])], [sub(cos), sub(sin)], v, abs, best);
    }
    best
}

/// The sub-block of `x` starting at `first`.
fn sub_block(x: &[f64; BLOCK], first: usize) -> &[f64; SUB] {
    // Invariant: callers pass a sub-block's start, so it lies inside the block.
    x[first..first + SUB].try_into().expect("a whole sub-block")
}

/// `L` points with two states and one frequency, in one pass the compiler vectorises:
/// y_j = c₀ + G0_j e₀ + G1_j e₁ + α cos_j + β sin_j, with `v` = [c₀, e₀, e₁, α, β], folded
/// into the running maximum `best` of y_j (or |y_j|) through four running maxima. The maxima
/// use a plain comparison (one instruction); a NaN cannot arise from finite Φ, e and
/// coefficients, and an overflow to infinity is caught on the final state.
#[inline(always)]
fn kernel2<const L: usize>(
    [g0, g1]: [&[f64; L]; 2],
    [c, s]: [&[f64; L]; 2],
    [c0, e0, e1, al, be]: [f64; 5],
    abs: bool,
    best: f64,
) -> f64 {
    let value = |j: usize| c0 + g0[j] * e0 + g1[j] * e1 + (al * c[j] + be * s[j]);
    let mut m = [best; 4];
    if abs {
        for j in (0..L).step_by(4) {
            for i in 0..4 {
                let v = value(j + i).abs();
                m[i] = if v > m[i] { v } else { m[i] };
            }
        }
    } else {
        for j in (0..L).step_by(4) {
            for i in 0..4 {
                let v = value(j + i);
                m[i] = if v > m[i] { v } else { m[i] };
            }
        }
    }
    m.into_iter().fold(f64::NEG_INFINITY, f64::max)
}

#[cfg(test)]
mod tests {
    use super::{BLOCK, Bounds, SUB, SUBS, block2, ends, kernel2, rows2};
    use crate::evaluate::fast_transient::{exp2, uniform};
    use sulky_system::linalg::Dense;

    thread_local! {
        /// Sub-blocks [`block2`] evaluated on this thread.
        pub(super) static EVALUATED: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
    }

    /// Passing over what the bounds exclude changes no maximum, to the bit: on random blocks
    /// (a damped oscillation's rows g Φ^j, forcing frequencies of either sign up to the
    /// largest the bounds take, transients from far below to far above the steady amplitude,
    /// offsets either side of zero), for y and |y|, from running maxima below, at and above
    /// the block's own. The bounds must also pass over most sub-blocks once the transient is
    /// small against a maximum the steady oscillation has reached (checked where a block
    /// spans under half a period).
    #[test]
    fn passing_over_bounded_points_keeps_the_maximum_to_the_bit() {
        let mut state = 7;
        let h = 1e-3;
        let (mut small, mut small_evaluated) = (0, 0);
        for trial in 0..4000 {
            let mut u = || uniform(&mut state);
            let largest = if trial % 4 < 2 { 420.0 } else { 20.0 };
            let omega = (if trial % 2 == 0 { 1.0 } else { -1.0 }) * largest * u();
            let start = (u() * 9000.0) as usize;
            let k: Vec<usize> = (start..start + BLOCK).collect();
            let cos: Vec<f64> = k.iter().map(|&k| (omega * (k as f64 * h)).cos()).collect();
            let sin: Vec<f64> = k.iter().map(|&k| (omega * (k as f64 * h)).sin()).collect();
            // Rows g Φ^j of a damped oscillator's exact step.
            let (wn, zeta) = (1.0 + 60.0 * u(), u());
            let phi = exp2(&Dense::from_rows(&[
                vec![0.0, h],
                vec![-wn * wn * h, -2.0 * zeta * wn * h],
            ]));
            let (mut g0, mut g1) = (vec![0.0; BLOCK], vec![0.0; BLOCK]);
            let mut row = [1.0 - 2.0 * u(), u() - 0.5];
            for j in 0..BLOCK {
                (g0[j], g1[j]) = (row[0], row[1]);
                row = [
                    row[0] * phi[(0, 0)] + row[1] * phi[(1, 0)],
                    row[0] * phi[(0, 1)] + row[1] * phi[(1, 1)],
                ];
            }
            let (al, be) = (2.0 * u() - 1.0, 2.0 * u() - 1.0);
            let amplitude = al.hypot(be);
            let size = amplitude * 10f64.powf(-10.0 * u() + 1.0);
            let v = [
                if trial % 3 == 0 {
                    0.0
                } else {
                    amplitude * (4.0 * u() - 2.0)
                },
                size * (2.0 * u() - 1.0),
                size * wn * (2.0 * u() - 1.0),
                al,
                be,
            ];
            // `rows2` writes the same rows, and each sub-block's largest squared norm.
            let (mut r0, mut r1) = ([0.0; BLOCK], [0.0; BLOCK]);
            let p = [phi[(0, 0)], phi[(0, 1)], phi[(1, 0)], phi[(1, 1)]];
            let gamma2 = rows2([g0[0], g1[0]], p, &mut r0, &mut r1);
            for j in 0..BLOCK {
                assert_eq!(r0[j].to_bits(), g0[j].to_bits());
                assert_eq!(r1[j].to_bits(), g1[j].to_bits());
                let size = g0[j] * g0[j] + g1[j] * g1[j];
                assert!(size <= gamma2[j / SUB]);
            }
            for i in 0..SUBS {
                let sizes = (i * SUB..(i + 1) * SUB).map(|j| g0[j] * g0[j] + g1[j] * g1[j]);
                assert_eq!(gamma2[i].to_bits(), sizes.fold(0.0, f64::max).to_bits());
            }
            let g = [block(&g0), block(&g1)];
            let waves = [block(&cos), block(&sin)];
            let ends: [f64; super::ENDS] = ends(&cos, &sin).try_into().unwrap();
            let bounds = Bounds::new(gamma2, [al, be], omega);
            for abs in [false, true] {
                let all = kernel2(g, waves, v, abs, f64::NEG_INFINITY);
                let mut bests = vec![f64::NEG_INFINITY, all, 0.5 * all, 2.0 * all, -all];
                for e in 1..16 {
                    let d = 10f64.powi(-e) * all.abs();
                    bests.extend([all - d, all + d]);
                }
                bests.push(f64::from_bits(all.to_bits() + 1));
                bests.push(f64::from_bits(all.to_bits() - 1));
                for best in bests {
                    let want = kernel2(g, waves, v, abs, best);
                    let before = EVALUATED.with(std::cell::Cell::get);
                    let got = block2(g, waves, &ends, v, abs, &bounds, best);
                    let evaluated = EVALUATED.with(std::cell::Cell::get) - before;
                    assert_eq!(
                        got.to_bits(),
                        want.to_bits(),
                        "trial {trial}, abs {abs}, best {best}: {got} vs {want}"
                    );
                    // A block spanning under half a period holds at most one crest.
                    let one_crest = omega.abs() * (BLOCK as f64 * h) < 1.5;
                    let settled = size < 1e-6 * amplitude && v[0].to_bits() == 0;
                    if abs && best.to_bits() == all.to_bits() && settled && one_crest {
                        small += 1;
                        small_evaluated += evaluated;
                    }
                }
            }
        }
        // Only the sub-blocks that hold the crest or the block's largest point (at most
        // two adjacent ones each) remain.
        assert!(small > 100, "{small}");
        assert!(
            small_evaluated <= 2 * small,
            "{small_evaluated} sub-blocks of {} evaluated",
            small * SUBS
        );
    }

    fn block(v: &[f64]) -> &[f64; BLOCK] {
        v.try_into().unwrap()
    }
}
