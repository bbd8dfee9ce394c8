//! The exact method's step over fixed-size arrays, for small systems whose forcing is a
//! combination of 1, t and sinusoids (the exact basis of [`crate::exact`]).
//!
//! With the basis functions φ as states, one step is s ← Φ·s for the augmented state
//! s = [x, φ]: nothing else. The general path also evaluates φ(t) afresh at every step (a
//! `sin_cos` per rate) and the derivative x' = A x + B·P φ for the dense output; here φ is
//! carried by Φ itself (its block exp(Ω h) rotates the sinusoids and advances t), and the
//! derivative is computed only when an output time falls inside a step. Every
//! [`RESYNC`] steps φ is set afresh from the grid time, so the rotation's rounding cannot
//! accumulate.
//!
//! Only the basis functions that reach x are kept (a sinusoidal forcing without a constant or
//! a ramp drops 1 and t; Φ's entries coupling x to a dropped function are exactly zero, since
//! the generator's are and the exponential keeps that block structure), and s is padded with
//! zeros to an even length N ≤ [`MAX_AUGMENTED`], one copy of the step compiled per N: its
//! loops have constant lengths, so they unroll and vectorise. The product Φ·s is compiled
//! twice, for the portable baseline (SSE2) and for AVX2, and pulp picks the one the machine
//! runs at start; both add the same products in the same order (no fused multiply-add), so
//! the results are the same to the bit on every machine. A run of steps with a row written
//! after each ([`FixedStep::steps_into`]) is compiled the same way, whole: its steps call
//! nothing but, every 64 steps, the sinusoids.

use sulky_system::linalg::{Dense, Rect};

/// The longest augmented state (states plus kept basis functions) the fixed step takes.
pub(crate) const MAX_AUGMENTED: usize = 32;

/// Steps between fresh evaluations of φ from the grid time: the rotation by exp(Ω h) is
/// orthogonal to rounding, so φ's error grows by about ε per step, at most 64 ε here, the
/// order of the rounding of ω·t itself once ω t > 64.
pub(crate) const RESYNC: u64 = 64;

/// Whether φ is set afresh from the grid time after step `k` ends at `t_new`: every
/// [`RESYNC`] steps and at the end.
pub(crate) fn fresh(k: u64, t_new: f64, t_end: f64) -> bool {
    k.is_multiple_of(RESYNC) || t_new.to_bits() == t_end.to_bits()
}

/// A run of steps on the grid t0 + k·h ([`FixedStep::steps_into`]): where it stands, which it
/// advances, and where its rows go.
pub(crate) struct Run<'a> {
    /// The grid: its start and step (Φ's), and the end.
    pub t0: f64,
    pub h: f64,
    pub t_end: f64,
    /// Steps taken, the time reached and the time at the last step's start.
    pub k: u64,
    pub t: f64,
    pub t_prev: f64,
    /// The forcing's frequencies, and room for the full basis φ(t).
    pub w: &'a [f64],
    pub basis: &'a mut [f64],
    /// The output: each step's end time, and its state.
    pub times: &'a mut Vec<f64>,
    pub states: &'a mut Vec<f64>,
}

/// What the exact stepper needs of a fixed-size step, whatever its N.
pub(crate) trait FixedStep: std::fmt::Debug + Send {
    /// The augmented state's length before padding.
    fn len(&self) -> usize;
    /// Sets Φ (the full augmented exponential, as [`crate::exact`] computes it).
    fn set_phi(&mut self, phi: &Dense);
    /// Starts from state `x` and the full basis `basis` = φ(t).
    fn set_state(&mut self, x: &[f64], basis: &[f64]);
    /// One step: s ← Φ s; then, when `basis` is given (φ at the new time, the full basis),
    /// φ is replaced by it.
    fn step(&mut self, basis: Option<&[f64]>);
    /// Up to `limit` steps of length `run.h` along the grid, as many calls of `step` with φ
    /// set afresh where [`fresh`] says, each step's time and state appended to the rows. It
    /// stops before a step of another length (the last, shorter one) and after a step whose
    /// state is not finite, that state not appended. Returns the steps taken.
    fn steps_into(&mut self, run: &mut Run<'_>, limit: u64) -> u64;
    /// The state x at the last step's end.
    fn x(&self) -> &[f64];
    /// The Hermite interpolant of the last step [t0, t1] at t, from the states and the
    /// derivatives [A | B·P]·s at both ends.
    fn interpolate(&self, t0: f64, t1: f64, t: f64, out: &mut [f64]);
}

/// The fixed step for a system of `d` states with A `a`, basis coefficients `bp` (d × full
/// basis length), and whether each basis function is kept; None when the kept augmented
/// state is longer than [`MAX_AUGMENTED`].
pub(crate) fn new(a: &Dense, bp: &Rect) -> Option<Box<dyn FixedStep>> {
    let d = a.n();
    let nb = bp.cols;
    // A sinusoid's pair is kept when it forces x; 1 when 1 or t does (t' = 1), t when it does.
    let forces = |j: usize| (0..d).any(|i| bp.get(i, j) != 0.0);
    let mut kept: Vec<usize> = Vec::with_capacity(nb);
    let ramp = forces(1);
    if ramp || forces(0) {
        kept.push(0);
    }
    if ramp {
        kept.push(1);
    }
    for pair in (2..nb).step_by(2) {
        if forces(pair) || forces(pair + 1) {
            kept.extend([pair, pair + 1]);
        }
    }
    let len = d + kept.len();
    if len > MAX_AUGMENTED {
        return None;
    }
    macro_rules! sized {
        ($($n:literal),*) => {
            match len.next_multiple_of(2) {
                $($n => Some(Box::new(Small::<$n>::new(a, bp, kept)) as Box<dyn FixedStep>),)*
                _ => None,
            }
        };
    }
    sized!(2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30, 32)
}

/// The step over arrays of length N (see the module documentation).
#[derive(Debug)]
struct Small<const N: usize> {
    d: usize,
    /// The full basis index of s[d + j].
    kept: Vec<usize>,
    /// Φ restricted to [x, kept φ], by columns (`phi[j][i]` = Φ_ij), so that a product is a
    /// sum of columns, each a multiply-add across all rows at once; zero past the length.
    phi: [[f64; N]; N],
    /// [A | B·P] restricted likewise, by columns, rows 0..d: x' = slope·s.
    slope: [[f64; N]; N],
    /// The augmented state at the last step's end and start.
    s: [f64; N],
    s_prev: [f64; N],
    /// The instruction set the products run on.
    arch: pulp::Arch,
}

/// m·v as a pulp operation, so that it is compiled for each instruction set.
struct Times<'a, const N: usize> {
    m: &'a [[f64; N]; N],
    v: &'a [f64; N],
}

impl<const N: usize> pulp::WithSimd for Times<'_, N> {
    type Output = [f64; N];

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> [f64; N] {
        times(self.m, self.v)
    }
}

/// [`FixedStep::steps_into`] as a pulp operation: the whole run is compiled for each
/// instruction set, so a step's product is inline in the loop.
struct Steps<'a, 'r, const N: usize> {
    small: &'a mut Small<N>,
    run: &'a mut Run<'r>,
    limit: u64,
}

impl<const N: usize> pulp::WithSimd for Steps<'_, '_, N> {
    type Output = u64;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> u64 {
        let Steps { small, run, limit } = self;
        let d = small.d;
        let mut taken = 0;
        while taken < limit && run.t < run.t_end {
            let (t_new, h) = crate::solve::next_grid_time(run.t0, run.h, run.k, run.t, run.t_end);
            if h.to_bits() != run.h.to_bits() {
                break;
            }
            run.k += 1;
            small.s_prev = small.s;
            small.s = times(&small.phi, &small.s_prev);
            if fresh(run.k, t_new, run.t_end) {
                sulky_system::harmonic::basis(run.w, t_new, run.basis);
                small.set_basis(run.basis);
            }
            run.t_prev = run.t;
            run.t = t_new;
            taken += 1;
            let x = &small.s[..d];
            if !x.iter().all(|v| v.is_finite()) {
                break;
            }
            run.times.push(t_new);
            run.states.extend(x.iter().copied());
        }
        taken
    }
}

/// m·v for m stored by columns: each row's sum is in the order of the columns, as a dot
/// product by rows would add it, but the rows go side by side (SIMD lanes).
#[inline(always)]
fn times<const N: usize>(m: &[[f64; N]; N], v: &[f64; N]) -> [f64; N] {
    let mut out = [0.0; N];
    for (column, &vk) in m.iter().zip(v) {
        for (o, &c) in out.iter_mut().zip(column) {
            *o += c * vk;
        }
    }
    out
}

impl<const N: usize> Small<N> {
    fn new(a: &Dense, bp: &Rect, kept: Vec<usize>) -> Small<N> {
        let d = a.n();
        let mut slope = [[0.0; N]; N];
        for i in 0..d {
            for j in 0..d {
                slope[j][i] = a[(i, j)];
            }
            for (k, &j) in kept.iter().enumerate() {
                slope[d + k][i] = bp.get(i, j);
            }
        }
        Small {
            d,
            kept,
            phi: [[0.0; N]; N],
            slope,
            s: [0.0; N],
            s_prev: [0.0; N],
            arch: pulp::Arch::new(),
        }
    }

    /// m·v on the chosen instruction set.
    fn times(&self, m: &[[f64; N]; N], v: &[f64; N]) -> [f64; N] {
        self.arch.dispatch(Times { m, v })
    }

    /// φ's kept entries of s from the full basis.
    fn set_basis(&mut self, basis: &[f64]) {
        for (k, &j) in self.kept.iter().enumerate() {
            self.s[self.d + k] = basis[j];
        }
    }

    /// Index into the full augmented state of s's entry `i`.
    fn full(&self, i: usize) -> usize {
        if i < self.d {
            i
        } else {
            self.d + self.kept[i - self.d]
        }
    }
}

impl<const N: usize> FixedStep for Small<N> {
    fn len(&self) -> usize {
        self.d + self.kept.len()
    }

    fn set_phi(&mut self, phi: &Dense) {
        let len = self.d + self.kept.len();
        for i in 0..len {
            let fi = self.full(i);
            for j in 0..len {
                self.phi[j][i] = phi[(fi, self.full(j))];
            }
        }
    }

    fn set_state(&mut self, x: &[f64], basis: &[f64]) {
        let mut s = [0.0; N];
        s[..self.d].copy_from_slice(x);
        for (k, &j) in self.kept.iter().enumerate() {
            s[self.d + k] = basis[j];
        }
        (self.s, self.s_prev) = (s, s);
    }

    fn step(&mut self, basis: Option<&[f64]>) {
        self.s_prev = self.s;
        self.s = self.times(&self.phi, &self.s_prev);
        if let Some(basis) = basis {
            self.set_basis(basis);
        }
    }

    fn steps_into(&mut self, run: &mut Run<'_>, limit: u64) -> u64 {
        let arch = self.arch;
        arch.dispatch(Steps {
            small: self,
            run,
            limit,
        })
    }

    fn x(&self) -> &[f64] {
        &self.s[..self.d]
    }

    fn interpolate(&self, t0: f64, t1: f64, t: f64, out: &mut [f64]) {
        let (s, s_prev) = (&self.s, &self.s_prev);
        let (f0, f1) = (self.times(&self.slope, s_prev), self.times(&self.slope, s));
        let d = self.d;
        crate::rk4::hermite(t0, t1, &s_prev[..d], &f0[..d], &s[..d], &f1[..d], t, out);
    }
}
