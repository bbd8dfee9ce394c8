//! `peak(...)` and `rms(...)` of linear models without a general simulation per case.
//!
//! For a linear model M q'' + C q' + K q = F(t) whose forcing F is a constant plus sinusoids
//! (see [`super::fast_amplitude`]), the response is exactly x(t) = x_p(t) + e(t): the steady state
//! x_p (the constant's static deflection K⁻¹F₀ plus Re[X_j e^{iω_j t}] with
//! X_j = (K − ω_j²M + iω_j C)⁻¹ F̂_j) and the transient e' = A e, e(0) = x(0) − x_p(0), with A the
//! state matrix. On the output grid t_k = k·h the transient is e_k = Φ^k e_0 with Φ = e^{A h},
//! one matrix exponential per case, so each output point costs one matrix–vector product:
//! the same exact discretisation as `--method exact`, written out.
//!
//! A metric of the form `L`, or `abs(L)` for `peak`, with L = g·[q, q'] + g₀ (numbers) reads
//! only the states that L and the equations of those states reach: the closure S of the
//! states L uses under "x_i' depends on x_j" (A_ij ≠ 0 in this case). The transient is
//! stepped in S alone (e_S' = A_SS e_S, exact because no state of S depends on one outside
//! it); the disk model's rotation never reads the body coordinate, so two states instead of
//! four, and with two states Φ is the closed form of the 2×2 exponential.
//!
//! The grid is walked a block of [`BLOCK`] points at a time: with the rows G_j = g_S Φ^j
//! (j < BLOCK) computed once per case, the points of a block are y_{b+j} = G_j·e_b +
//! steady(t_{b+j}), independent of one another, so the loop over a block vectorises and only
//! the block's start state is stepped (e_{b+BLOCK} = Φ^BLOCK e_b). The sines and cosines of
//! the grid are tabulated once per sweep.
//!
//! A `peak` over the grid need not visit every point. In the common case (two states, one
//! frequency) each block is first bounded from the transient's size and the range of the
//! steady oscillation over it ([`Bounds`]), whole and then by sub-blocks of [`SUB`] points,
//! and what cannot exceed the running maximum is passed over ([`walk`]). The answer is
//! still the peak on the output grid, the same to the bit as over every point: a point passed
//! over could not have changed the maximum. Once the transient has decayed, only the few
//! points near each crest of the steady oscillation are evaluated.
//!
//! An `rms` needs no point either where the system is small: its sum of squares over the grid
//! is a quadratic form in the start state of the transient and the forcing's phases, which
//! doubling gives in O(log points) small products ([`square_sum`]), to rounding.
//!
//! A case this does not cover (a singular mass matrix, an undamped resonance, a constant
//! force on a coordinate with no restoring force, a forcing ramp) is handed back to the
//! general simulation.

#![allow(
    clippy::needless_range_loop,
    reason = "matrix and lane arithmetic reads clearest with explicit indices"
)]

use sulky_modal::c64;
use sulky_system::linalg::complex::ComplexLu;
use sulky_system::linalg::{Dense, Lu};

use super::fast_amplitude::Family;
pub(crate) use linear::{LinearPart, linear_part};
use walk::{Bounds, ENDS, SUB, SUBS, Walk2};

mod linear;
mod square_sum;
mod walk;

/// What became of one case.
pub(crate) enum Outcome {
    /// The parts' values, in order.
    Values(smallvec::SmallVec<[f64; 4]>),
    /// The case needs the general simulation.
    General,
}

/// See the module documentation.
#[derive(Clone, Debug)]
pub(crate) struct Transient {
    n: usize,
    h: f64,
    /// Output points t_0 … t_steps.
    steps: usize,
    /// The first output point with t ≥ settle.
    first: usize,
    x0: Vec<f64>,
    parts: Vec<LinearPart>,
    /// cos ω_j t_k and sin ω_j t_k, `[j][k]` (shared by the evaluator's clones).
    cos: std::sync::Arc<[Vec<f64>]>,
    sin: std::sync::Arc<[Vec<f64>]>,
    /// ω_j·h per forcing frequency, the phase step of [`square_sum`].
    phase_steps: Vec<f64>,
    /// The forcing frequency of the two-state, one-frequency walk, when a sub-block of
    /// [`SUB`] points spans less than half its period so that it can be passed over by its
    /// bounds ([`Walk2`]); None: every point is evaluated.
    omega: Option<f64>,
    /// cos and sin at the ends of each sub-block of the whole blocks when `omega` is set
    /// ([`walk::ends`]; empty otherwise).
    ends: std::sync::Arc<[f64]>,
    /// The instruction set [`Walk2`] runs on (AVX2 where the machine has it).
    arch: pulp::Arch,
}

/// The most output points tabulated (beyond: the general simulation).
const MAX_POINTS: usize = 4_000_000;

/// One case's data for the stepping loop: Φ on S, e_S(0), and per part g_S, the steady
/// state's constant and its cosine and sine coefficients per frequency (refilled case after
/// case).
#[derive(Default)]
struct Prepared {
    s: Vec<usize>,
    phi: Dense,
    e0: Vec<f64>,
    g: Vec<Vec<f64>>,
    constant: Vec<f64>,
    cos: Vec<Vec<f64>>,
    sin: Vec<Vec<f64>>,
}

impl Transient {
    /// The tabulated grid for `frequencies` over [0, t_end] with output step `h`, reducing
    /// over t ≥ `settle`; None when t_end is not a whole number of steps (the last output
    /// point would be off the grid) or the grid is too long to tabulate.
    pub(crate) fn new(
        frequencies: &[f64],
        t_end: f64,
        h: f64,
        settle: f64,
        x0: Vec<f64>,
        parts: Vec<LinearPart>,
    ) -> Option<Transient> {
        if !(h > 0.0 && t_end > 0.0) {
            return None;
        }
        let steps = (t_end / h).round();
        if steps < 1.0 || steps > MAX_POINTS as f64 || (steps * h - t_end).abs() > 1e-12 * t_end {
            return None;
        }
        let steps = steps as usize;
        // The output times of the general path: k·h, and t_end itself last.
        let time = |k: usize| if k == steps { t_end } else { k as f64 * h };
        let first = (0..=steps).find(|&k| time(k) >= settle)?;
        let table = |f: fn(f64) -> f64| -> std::sync::Arc<[Vec<f64>]> {
            frequencies
                .iter()
                .map(|&w| (0..=steps).map(|k| f(w * time(k))).collect())
                .collect()
        };
        let (cos, sin) = (table(f64::cos), table(f64::sin));
        let omega = match frequencies {
            // A sub-block's phase span under 3 < π: at most one turn of the steady
            // oscillation inside it.
            &[w] if (w * h * (SUB - 1) as f64).abs() < 3.0 => Some(w),
            _ => None,
        };
        let ends: std::sync::Arc<[f64]> = match omega {
            Some(_) => walk::ends(&cos[0], &sin[0]).into(),
            None => std::sync::Arc::new([]),
        };
        Some(Transient {
            n: x0.len() / 2,
            h,
            steps,
            first,
            x0,
            parts,
            cos,
            sin,
            phase_steps: frequencies.iter().map(|w| w * h).collect(),
            omega,
            ends,
            arch: pulp::Arch::new(),
        })
    }

    /// The parts' values for lanes `0..count` of `family`'s current evaluation.
    pub(crate) fn evaluate(&self, family: &Family, count: usize, out: &mut Vec<Outcome>) {
        let mut work = Work::default();
        let mut p = Prepared::default();
        for lane in 0..count {
            out.push(
                match self
                    .prepare(family, lane, &mut p, &mut work.scratch)
                    .and_then(|()| self.step(&p, &mut work))
                {
                    Some(values) => Outcome::Values(values),
                    None => Outcome::General,
                },
            );
        }
    }

    /// Φ, e_S(0) and the steady state of one case into `p` (its buffers and `w`'s reused
    /// from case to case); None for the general simulation.
    fn prepare(
        &self,
        family: &Family,
        lane: usize,
        p: &mut Prepared,
        w: &mut Scratch,
    ) -> Option<()> {
        let n = self.n;
        if family.may_ramp() && (0..n).any(|i| family.coefficient(lane, i, 1) != 0.0) {
            return None;
        }
        w.resize(n);
        let Scratch {
            m,
            c,
            k,
            square,
            lu,
            factored_m,
            lu_k,
            a,
            column,
            scratch,
            in_s,
            stack,
            xp0,
            forcing,
            q_static,
            dyn_a,
            responses,
            complex,
            size,
            a_s,
        } = w;
        family.matrices(lane, m, c, k);
        if m.iter().chain(&*c).chain(&*k).any(|v| !v.is_finite()) {
            return None;
        }
        // A = [[0, I], [−M⁻¹K, −M⁻¹C]].
        let fill = |square: &mut Dense, v: &[f64]| {
            for (i, row) in v.chunks(n).enumerate() {
                square.row_mut(i).copy_from_slice(row);
            }
        };
        // M is often the same from case to case (a sweep of stiffness and damping): its
        // factors are kept while it is, bit for bit.
        if factored_m.len() != m.len()
            || m.iter()
                .zip(&*factored_m)
                .any(|(a, b)| a.to_bits() != b.to_bits())
        {
            factored_m.clear();
            fill(square, m);
            lu.factor(square).ok()?;
            factored_m.extend_from_slice(m);
        }
        a.fill_zero();
        for (block, source) in [(0, &*k), (n, &*c)] {
            for j in 0..n {
                for i in 0..n {
                    column[i] = source[i * n + j];
                }
                lu.solve(column, scratch);
                for i in 0..n {
                    a[(n + i, block + j)] = -column[i];
                }
            }
        }
        for i in 0..n {
            a[(i, n + i)] = 1.0;
        }
        // S: the states the parts read, closed under the dependencies of A.
        in_s.fill(false);
        stack.clear();
        for part in &self.parts {
            for (i, &g) in part.g.iter().enumerate() {
                if g != 0.0 && !in_s[i] {
                    in_s[i] = true;
                    stack.push(i);
                }
            }
        }
        while let Some(i) = stack.pop() {
            for j in 0..2 * n {
                if a[(i, j)] != 0.0 && !in_s[j] {
                    in_s[j] = true;
                    stack.push(j);
                }
            }
        }
        p.s.clear();
        p.s.extend((0..2 * n).filter(|&i| in_s[i]));

        // The steady state: static deflection and one complex solve per frequency.
        xp0.fill(0.0);
        q_static.fill(0.0);
        for (i, f) in forcing.iter_mut().enumerate() {
            *f = family.coefficient(lane, i, 0);
        }
        if forcing.iter().any(|&f| f != 0.0) {
            fill(square, k);
            lu_k.factor(square).ok()?;
            q_static.copy_from_slice(forcing);
            lu_k.solve(q_static, scratch);
        }
        xp0[..n].copy_from_slice(q_static);
        let frequencies = family.frequencies();
        responses.clear();
        for (j, &w) in frequencies.iter().enumerate() {
            // K − ω²M + iωC column-major (m, c, k are row-major).
            for r in 0..n {
                for s in 0..n {
                    let e = r * n + s;
                    dyn_a[r + s * n] = c64::new(k[e] - w * w * m[e], w * c[e]);
                }
            }
            // a sin ωt + b cos ωt = Re[(b − i a) e^{iωt}].
            let at = responses.len();
            responses.extend((0..n).map(|i| {
                let (sa, cb) = (
                    family.coefficient(lane, i, 2 + 2 * j),
                    family.coefficient(lane, i, 3 + 2 * j),
                );
                c64::new(cb, -sa)
            }));
            let x = &mut responses[at..];
            complex
                .factor_solve(dyn_a, x, family.scale_in(lane, w, size))
                .ok()?;
            for i in 0..n {
                xp0[i] += x[i].re;
                xp0[n + i] -= w * x[i].im;
            }
        }

        // Each part: g_S, and its steady state L0 + Σ_j α_j cos ω_j t + β_j sin ω_j t, from
        // q_p = Re X cos ωt − Im X sin ωt and q_p' = −ω Im X cos ωt − ω Re X sin ωt.
        let parts = self.parts.len();
        p.g.resize_with(parts, Vec::new);
        p.cos.resize_with(parts, Vec::new);
        p.sin.resize_with(parts, Vec::new);
        p.constant.clear();
        for (o, part) in self.parts.iter().enumerate() {
            p.g[o].clear();
            p.g[o].extend(p.s.iter().map(|&i| part.g[i]));
            p.constant
                .push(part.g0 + (0..n).map(|i| part.g[i] * q_static[i]).sum::<f64>());
            let (alpha, beta) = (&mut p.cos[o], &mut p.sin[o]);
            alpha.clear();
            beta.clear();
            for (x, &w) in responses.chunks(n).zip(frequencies) {
                let (mut al, mut be) = (0.0, 0.0);
                for i in 0..n {
                    let (re, im) = (x[i].re, x[i].im);
                    al += part.g[i] * re - part.g[n + i] * w * im;
                    be += -part.g[i] * im - part.g[n + i] * w * re;
                }
                alpha.push(al);
                beta.push(be);
            }
        }
        p.e0.clear();
        p.e0.extend(p.s.iter().map(|&i| self.x0[i] - xp0[i]));
        let r = p.s.len();
        if a_s.n() != r {
            *a_s = Dense::zeros(r);
        }
        for (pi, &i) in p.s.iter().enumerate() {
            for (q, &j) in p.s.iter().enumerate() {
                a_s[(pi, q)] = a[(i, j)] * self.h;
            }
        }
        match r {
            2 => {
                if p.phi.n() != 2 {
                    p.phi = Dense::zeros(2);
                }
                exp2_into(a_s, &mut p.phi);
            }
            0 => p.phi = Dense::zeros(0),
            _ => p.phi = sulky_ode::expm::expm(a_s).ok()?,
        }
        p.phi.as_slice().iter().all(|v| v.is_finite()).then_some(())
    }

    /// The output points of one case, a block of [`BLOCK`] points at a time: with the rows
    /// G_j = g_S Φ^j (j < BLOCK) computed once, the points of a block are
    /// y_{b+j} = G_j · e_b + steady(t_{b+j}), independent of one another (the loop over j
    /// vectorises), and only the block's start state is stepped, e_{b+BLOCK} = Φ^BLOCK e_b.
    fn step(&self, p: &Prepared, w: &mut Work) -> Option<smallvec::SmallVec<[f64; 4]>> {
        let r = p.s.len();
        let parts = self.parts.len();
        // An `rms` part's sum of squares is a closed form ([`square_sum`]) where the augmented
        // system is small; when every part's is, no point is visited.
        let small = square_sum::size(r, self.cos.len()) <= square_sum::LARGEST;
        let closed = |o: usize| self.parts[o].rms && small;
        if (0..parts).all(closed) {
            let mut acc = std::mem::take(&mut w.acc);
            acc.clear();
            acc.resize(parts, Accumulator::default());
            let done = self.closed_forms(p, &mut acc, closed);
            let values = done.map(|()| self.finish(&acc));
            w.acc = acc;
            return values;
        }
        // rows[o][s][j] = (g_S Φ^j)_s.
        w.rows.resize(parts * r * BLOCK, 0.0);
        w.row.resize(r, 0.0);
        w.next.resize(r, 0.0);
        w.gamma2.clear();
        if let &[p00, p01, p10, p11] = p.phi.as_slice() {
            // Two states written out, with each sub-block's largest row norm for the bounds.
            let rows = w.rows.as_chunks_mut::<BLOCK>().0.as_chunks_mut::<2>().0;
            for (g, [g0, g1]) in p.g.iter().zip(rows) {
                let phi = [p00, p01, p10, p11];
                w.gamma2.push(walk::rows2([g[0], g[1]], phi, g0, g1));
            }
        } else {
            for o in 0..parts {
                w.row.copy_from_slice(&p.g[o]);
                for j in 0..BLOCK {
                    for s in 0..r {
                        w.rows[(o * r + s) * BLOCK + j] = w.row[s];
                    }
                    // row ← row · Φ.
                    for s in 0..r {
                        w.next[s] = (0..r).map(|q| w.row[q] * p.phi[(q, s)]).sum();
                    }
                    std::mem::swap(&mut w.row, &mut w.next);
                }
            }
        }
        // Φ^BLOCK by squaring (BLOCK is a power of two), in buffers taken from `w` and handed
        // back at the end.
        let (mut jump, mut square) = (std::mem::take(&mut w.jump), std::mem::take(&mut w.square));
        if jump.n() != r {
            (jump, square) = (Dense::zeros(r), Dense::zeros(r));
        }
        jump.copy_from(&p.phi);
        for _ in 0..BLOCK.trailing_zeros() {
            if let &[a00, a01, a10, a11] = jump.as_slice() {
                // Two states written out, summed as `mul_into` sums (from 0, zero factors
                // skipped), so the same bits.
                let dot = |x: f64, y: f64, u: f64, v: f64| {
                    let mut sum = 0.0;
                    if x != 0.0 {
                        sum += x * y;
                    }
                    if u != 0.0 {
                        sum += u * v;
                    }
                    sum
                };
                jump[(0, 0)] = dot(a00, a00, a01, a10);
                jump[(0, 1)] = dot(a00, a01, a01, a11);
                jump[(1, 0)] = dot(a10, a00, a11, a10);
                jump[(1, 1)] = dot(a10, a01, a11, a11);
                continue;
            }
            jump.mul_into(&jump, &mut square);
            std::mem::swap(&mut jump, &mut square);
        }
        let mut acc = std::mem::take(&mut w.acc);
        acc.clear();
        acc.resize(parts, Accumulator::default());
        w.e.clear();
        w.e.extend_from_slice(&p.e0);
        // The other parts' whole blocks inside the window, [lo, hi) counted in blocks, are
        // walked in one fused pass per part wherever the case has two states and one frequency
        // (the common case), and a block at a time for every other part and block.
        let fused = |o: usize| r == 2 && self.cos.len() == 1 && !self.parts[o].rms;
        let alone = |o: usize| !fused(o) && !closed(o);
        let lo = self.first.div_ceil(BLOCK);
        let hi = ((self.steps + 1) / BLOCK).max(lo);
        self.blocks(p, w, &jump, &mut acc, 0..lo, |o| !closed(o));
        if lo < hi {
            // The fused walks start from `w.e` and leave it as it is; the other parts' blocks
            // below step it, or the walks' end state replaces it.
            let mut end = None;
            for o in (0..parts).filter(|&o| fused(o)) {
                let g = |s: usize| block(&w.rows[(2 * o + s) * BLOCK..][..BLOCK]);
                let part = &self.parts[o];
                let (steady, a) = ([p.constant[o], p.cos[o][0], p.sin[o][0]], &mut acc[o]);
                let best = if part.abs { a.peak_abs } else { a.peak };
                let range = lo * BLOCK..hi * BLOCK;
                let bounds = self
                    .omega
                    .map(|omega| Bounds::new(w.gamma2[o], [steady[1], steady[2]], omega));
                let (best, e) = self.arch.dispatch(Walk2 {
                    g: [g(0), g(1)],
                    waves: [&self.cos[0][range.clone()], &self.sin[0][range]],
                    ends: match bounds {
                        Some(_) => &self.ends[lo * ENDS..hi * ENDS],
                        None => &[],
                    },
                    jump: [jump[(0, 0)], jump[(0, 1)], jump[(1, 0)], jump[(1, 1)]],
                    e: [w.e[0], w.e[1]],
                    steady,
                    abs: part.abs,
                    bounds,
                    best,
                });
                if part.abs {
                    a.peak_abs = best;
                } else {
                    a.peak = best;
                }
                a.count += (hi - lo) * BLOCK;
                end = Some(e);
            }
            match end {
                Some(e) if !(0..parts).any(alone) => w.e.copy_from_slice(&e),
                _ => self.blocks(p, w, &jump, &mut acc, lo..hi, alone),
            }
        }
        self.blocks(p, w, &jump, &mut acc, hi..self.steps / BLOCK + 1, |o| {
            !closed(o)
        });
        let done = self.closed_forms(p, &mut acc, closed);
        let values = done.map(|()| self.finish(&acc));
        (w.jump, w.square, w.acc) = (jump, square, acc);
        values.filter(|_| w.e.iter().all(|v| v.is_finite()))
    }

    /// The sums of squares of the parts `closed` takes, in closed form ([`square_sum`]), into
    /// `acc`; None when one overflows (the general simulation reports it).
    fn closed_forms(
        &self,
        p: &Prepared,
        acc: &mut [Accumulator],
        closed: impl Fn(usize) -> bool,
    ) -> Option<()> {
        let count = self.steps + 1 - self.first;
        for (o, a) in acc.iter_mut().enumerate().filter(|(o, _)| closed(*o)) {
            let job = square_sum::Job {
                phi: &p.phi,
                e0: &p.e0,
                steps: &self.phase_steps,
                part: square_sum::Part {
                    g: &p.g[o],
                    constant: p.constant[o],
                    cos: &p.cos[o],
                    sin: &p.sin[o],
                },
                first: self.first,
                count,
            };
            let squares = square_sum::square_sum(self.arch, job)?;
            if !squares.is_finite() {
                return None;
            }
            (a.squares, a.count) = (squares, count);
        }
        Some(())
    }

    /// The blocks `range` (counted in blocks) for the parts `which` takes, one block at a
    /// time from the transient's state `w.e` at the first, which is left at the state after
    /// the last.
    fn blocks(
        &self,
        p: &Prepared,
        w: &mut Work,
        jump: &Dense,
        acc: &mut [Accumulator],
        range: std::ops::Range<usize>,
        which: impl Fn(usize) -> bool,
    ) {
        let r = p.s.len();
        let mut y = [0.0; BLOCK];
        for start in range.map(|b| b * BLOCK) {
            let len = BLOCK.min(self.steps + 1 - start);
            if start + len > self.first {
                for (o, a) in acc.iter_mut().enumerate().filter(|(o, _)| which(*o)) {
                    let y = &mut y[..len];
                    y.fill(p.constant[o]);
                    for s in 0..r {
                        let e = w.e[s];
                        let g = &w.rows[(o * r + s) * BLOCK..][..len];
                        for (y, g) in y.iter_mut().zip(g) {
                            *y += g * e;
                        }
                    }
                    for j in 0..self.cos.len() {
                        let (al, be) = (p.cos[o][j], p.sin[o][j]);
                        let c = &self.cos[j][start..start + len];
                        let sn = &self.sin[j][start..start + len];
                        for ((y, c), s) in y.iter_mut().zip(c).zip(sn) {
                            *y += al * c + be * s;
                        }
                    }
                    let skip = self.first.saturating_sub(start);
                    a.add_all(&y[skip..], &self.parts[o]);
                }
            }
            advance(jump, &mut w.e, &mut w.next);
        }
    }

    fn finish(&self, acc: &[Accumulator]) -> smallvec::SmallVec<[f64; 4]> {
        acc.iter()
            .zip(&self.parts)
            .map(|(a, p)| {
                if p.rms {
                    (a.squares / a.count as f64).sqrt()
                } else if p.abs {
                    a.peak_abs
                } else {
                    a.peak
                }
            })
            .collect()
    }
}

#[derive(Clone, Debug)]
struct Accumulator {
    peak: f64,
    peak_abs: f64,
    squares: f64,
    count: usize,
}

impl Default for Accumulator {
    fn default() -> Self {
        Accumulator {
            peak: f64::NEG_INFINITY,
            peak_abs: f64::NEG_INFINITY,
            squares: 0.0,
            count: 0,
        }
    }
}

impl Accumulator {
    /// Takes in the values `ys`, only what `part` reduces by. The maxima run four
    /// accumulators side by side (a maximum does not depend on the order, so this vectorises
    /// and gives the sequential result); the sum of squares, whose rounding does depend on the
    /// order, is summed in order.
    fn add_all(&mut self, ys: &[f64], part: &LinearPart) {
        self.count += ys.len();
        if part.rms {
            self.squares += ys.iter().map(|y| y * y).sum::<f64>();
            return;
        }
        let (start, abs) = if part.abs {
            (self.peak_abs, true)
        } else {
            (self.peak, false)
        };
        let mut m = [start; 4];
        let chunks = ys.chunks_exact(4);
        let rest = chunks.remainder();
        if abs {
            for c in chunks {
                for i in 0..4 {
                    m[i] = m[i].max(c[i].abs());
                }
            }
        } else {
            for c in chunks {
                for i in 0..4 {
                    m[i] = m[i].max(c[i]);
                }
            }
        }
        let mut best = m.into_iter().fold(start, f64::max);
        for &v in rest {
            best = best.max(if abs { v.abs() } else { v });
        }
        if abs {
            self.peak_abs = best;
        } else {
            self.peak = best;
        }
    }
}

/// `v` as a whole block.
fn block(v: &[f64]) -> &[f64; BLOCK] {
    // Invariant: callers pass `chunks_exact(BLOCK)` slices.
    v.try_into().expect("a whole block")
}

/// e ← J e (`next` is scratch), written out for two states, the common case: the same sums
/// as [`Dense::mul_vec`]'s.
fn advance(jump: &Dense, e: &mut Vec<f64>, next: &mut Vec<f64>) {
    if let (&[e0, e1], &[j00, j01, j10, j11]) = (&e[..], jump.as_slice()) {
        e[0] = j00 * e0 + j01 * e1;
        e[1] = j10 * e0 + j11 * e1;
        return;
    }
    next.resize(e.len(), 0.0);
    jump.mul_vec(e, next);
    std::mem::swap(e, next);
}

/// Scratch for [`Transient::step`], reused across cases.
#[derive(Default)]
struct Work {
    rows: Vec<f64>,
    row: Vec<f64>,
    next: Vec<f64>,
    e: Vec<f64>,
    /// Per part with two states, each sub-block's largest ‖g_S Φ^j‖₂² ([`walk::rows2`]).
    gamma2: Vec<[f64; SUBS]>,
    /// Φ^BLOCK and the square it is computed through.
    jump: Dense,
    square: Dense,
    acc: Vec<Accumulator>,
    scratch: Scratch,
}

/// Scratch for [`Transient::prepare`] for n coordinates, reused across cases: M, C and K
/// (row-major), a square matrix, the factors of M and of K, A, the closure's marks and stack, the
/// steady state and its complex solves.
struct Scratch {
    m: Vec<f64>,
    c: Vec<f64>,
    k: Vec<f64>,
    square: Dense,
    /// The factors of M, and the M they are of (empty: none yet, or it was singular).
    lu: Lu,
    factored_m: Vec<f64>,
    /// The factors of K, for the static deflection.
    lu_k: Lu,
    a: Dense,
    column: Vec<f64>,
    scratch: Vec<f64>,
    in_s: Vec<bool>,
    stack: Vec<usize>,
    xp0: Vec<f64>,
    forcing: Vec<f64>,
    q_static: Vec<f64>,
    dyn_a: Vec<c64>,
    /// X_j for each frequency j, n at a time.
    responses: Vec<c64>,
    complex: ComplexLu,
    /// n² entries' sizes for [`Family::scale_in`].
    size: Vec<f64>,
    /// A·h on the states the parts read (resized when their number changes).
    a_s: Dense,
}

impl Default for Scratch {
    fn default() -> Self {
        Scratch::new(0)
    }
}

impl Scratch {
    /// Sized for n coordinates (nothing is reallocated when it already is).
    fn resize(&mut self, n: usize) {
        if self.m.len() != n * n || self.xp0.len() != 2 * n {
            *self = Scratch::new(n);
        }
    }

    fn new(n: usize) -> Scratch {
        Scratch {
            m: vec![0.0; n * n],
            c: vec![0.0; n * n],
            k: vec![0.0; n * n],
            square: Dense::zeros(n),
            lu: Lu::new(n),
            factored_m: Vec::new(),
            lu_k: Lu::new(n),
            a: Dense::zeros(2 * n),
            column: vec![0.0; n],
            scratch: vec![0.0; n],
            in_s: vec![false; 2 * n],
            stack: Vec::new(),
            xp0: vec![0.0; 2 * n],
            forcing: vec![0.0; n],
            q_static: vec![0.0; n],
            dyn_a: vec![c64::new(0.0, 0.0); n * n],
            responses: Vec::new(),
            complex: ComplexLu::new(n),
            size: vec![0.0; n * n],
            a_s: Dense::zeros(0),
        }
    }
}

/// Output points per block (a power of two).
const BLOCK: usize = 64;

/// e^B for a 2×2 B into `out` (2×2), in closed form: with s = tr B / 2 and B' = B − s I (so B'² = δ² I,
/// δ² = ((b00 − b11)/2)² + b01 b10), e^B = e^s (cosh δ · I + sinh δ / δ · B'); for δ² < 0 the
/// hyperbolic functions become cos and sin of √(−δ²), and near δ = 0 both come from their
/// series (error below 1e-17 for |δ²| < 1e-3).
fn exp2_into(b: &Dense, out: &mut Dense) {
    let s = 0.5 * (b[(0, 0)] + b[(1, 1)]);
    let d = 0.5 * (b[(0, 0)] - b[(1, 1)]);
    let z = d * d + b[(0, 1)] * b[(1, 0)];
    let (ch, sh) = if z.abs() < 1e-3 {
        (
            1.0 + z * (0.5 + z * (1.0 / 24.0 + z / 720.0)),
            1.0 + z * (1.0 / 6.0 + z * (1.0 / 120.0 + z / 5040.0)),
        )
    } else if z > 0.0 {
        let x = z.sqrt();
        (x.cosh(), x.sinh() / x)
    } else {
        let x = (-z).sqrt();
        (x.cos(), x.sin() / x)
    };
    let es = s.exp();
    out[(0, 0)] = es * (ch + sh * d);
    out[(1, 1)] = es * (ch - sh * d);
    out[(0, 1)] = es * sh * b[(0, 1)];
    out[(1, 0)] = es * sh * b[(1, 0)];
}

/// A uniform number in [0, 1) (splitmix64), for the tests of this module's parts.
#[cfg(test)]
pub(crate) fn uniform(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    (z ^ (z >> 31)) as f64 / 2f64.powi(64)
}

/// [`exp2_into`] into a new matrix.
#[cfg(test)]
pub(crate) fn exp2(b: &Dense) -> Dense {
    let mut out = Dense::zeros(2);
    exp2_into(b, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::exp2;
    use sulky_system::linalg::Dense;

    /// The closed form against the Padé exponential, in each regime (complex, real and nearly
    /// repeated eigenvalues).
    #[test]
    fn exp2_matches_pade() {
        for rows in [
            [[0.0, 1.0], [-4.0, -0.4]],
            [[0.0, 1.0], [-1.0, -5.0]],
            [[-1.0, 1e-5], [1e-5, -1.0]],
            [[0.3, 2.0], [-0.7, 0.1]],
            [[0.0, 1e-2], [-9.0, -60.0]],
        ] {
            let b = Dense::from_rows(&rows.map(|r| r.to_vec()));
            let want = sulky_ode::expm::expm(&b).unwrap();
            let got = exp2(&b);
            let scale = want.norm_1();
            for (g, w) in got.as_slice().iter().zip(want.as_slice()) {
                assert!((g - w).abs() <= 1e-14 * scale, "{rows:?}: {g} vs {w}");
            }
        }
    }
}
