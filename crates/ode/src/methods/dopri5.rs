//! Dormand–Prince 5(4): the explicit Runge–Kutta pair behind MATLAB's ode45 and Hairer's
//! DOPRI5, with local extrapolation (the 5th-order solution is propagated), FSAL, a PI
//! step-size controller, Hairer's initial-step heuristic, 4th-order dense output, and Hairer's
//! stiffness test.
//!
//! Coefficients: J. R. Dormand and P. J. Prince, "A family of embedded Runge–Kutta formulae",
//! J. Comput. Appl. Math. 6 (1980); dense output and controller constants from Hairer, Nørsett
//! and Wanner, *Solving Ordinary Differential Equations I*, 2nd ed., §II.4–II.6.
//!
//! Two error norms: the weighted RMS norm of Hairer's code (default), and MATLAB's ode45 norm,
//! max_i |e_i| / max(|y_i|, |y_new_i|, atol/rtol) compared with rtol, for the `ode45` preset.
//!
//! As in Hairer's code, the dense output's coefficients are computed only for a step that is
//! interpolated in (output at the steps alone needs none), and the stiffness test runs at every
//! 1000th accepted step, then at every step while one looks stiff.
//!
//! A linear system of up to [`MAX_FIXED`] states with a constant, ramp or sinusoidal forcing
//! ([`System::linear_rhs`]) is stepped over fixed-size arrays (`crate::fixed_rhs`): the
//! stages and the right-hand side then run as loops of compile-time length, inlined into one
//! another, as they would for a right-hand side written by hand over stack vectors, and the
//! forcing's sines and cosines are rotated from stage to stage and step to step instead of
//! evaluated at every stage (`Anchor`). Every other system is evaluated through
//! [`System::rhs`]. Both run one step, `Dopri5::advance`, generic over what the stages evaluate
//! (`Stages`).

use std::cell::{Cell, RefCell};

use crate::error::SolveError;
use crate::fixed_rhs::{self, FixedRhs, MAX_FIXED, Phases, with_fixed};
use crate::solve::{InitialStepWork, Options, Stepper, initial_step, worst};
use crate::stats::Stats;
use sulky_system::EvalError;
use sulky_system::System;

const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// 5th-order solution minus the embedded 4th-order one.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];
/// Shampine's dense output coefficients as used in DOPRI5.
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// Accepted steps between two stiffness tests while none looks stiff (Hairer's NSTIFF).
const STIFF_EVERY: u64 = 1000;

/// Which error norm decides acceptance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Norm {
    /// Hairer's weighted RMS norm: accept when ≤ 1.
    Rms,
    /// MATLAB ode45's: accept when max_i |e_i| / max(|y_i|, |y_new_i|, atol/rtol) ≤ rtol.
    Matlab,
}

/// The Dormand–Prince 5(4) stepper.
#[derive(Debug)]
pub struct Dopri5 {
    norm: Norm,
    name: &'static str,
    /// The system's dimension; the vectors below are longer when `fixed` pads them (with zeros).
    n: usize,
    /// The system's fixed-size linear form, when it has one.
    fixed: Option<FixedRhs>,
    /// Its forcing's phases at the start of the next step.
    anchor: Anchor,
    rtol: f64,
    atol: f64,
    h: f64,
    h_max: f64,
    t: f64,
    t_prev: f64,
    y: Vec<f64>,
    y_new: Vec<f64>,
    k: [Vec<f64>; 7],
    tmp: Vec<f64>,
    /// Stage 6's argument, kept for the stiffness test.
    y_stiff: Vec<f64>,
    err: Vec<f64>,
    /// The dense output's coefficients for the last step, computed when first asked for
    /// (`interpolate`), not at every step: output at the steps alone never needs them.
    rcont: RefCell<[Vec<f64>; 5]>,
    /// Whether `rcont` belongs to the last step.
    rcont_valid: Cell<bool>,
    /// The length of the last step, as its stages used it (t − t_prev may differ by rounding).
    h_last: f64,
    fac_old: f64,
    last_rejected: bool,
    stiff_count: u32,
    nonstiff_count: u32,
    stats: Stats,
}

impl Dopri5 {
    /// Hairer's DOPRI5 with the weighted RMS error norm.
    pub fn new() -> Self {
        Self::with_norm(Norm::Rms, "dopri5")
    }

    /// MATLAB's ode45 error test (use with rtol 1e-3, atol 1e-6 and Refine 4 for its defaults).
    pub fn ode45() -> Self {
        Self::with_norm(Norm::Matlab, "ode45")
    }

    fn with_norm(norm: Norm, name: &'static str) -> Self {
        Dopri5 {
            norm,
            name,
            n: 0,
            fixed: None,
            anchor: Anchor::NONE,
            rtol: 0.0,
            atol: 0.0,
            h: 0.0,
            h_max: 0.0,
            t: 0.0,
            t_prev: 0.0,
            y: Vec::new(),
            y_new: Vec::new(),
            k: Default::default(),
            tmp: Vec::new(),
            y_stiff: Vec::new(),
            err: Vec::new(),
            rcont: Default::default(),
            rcont_valid: Cell::new(false),
            h_last: 0.0,
            fac_old: 1e-4,
            last_rejected: false,
            stiff_count: 0,
            nonstiff_count: 0,
            stats: Stats::default(),
        }
    }

    /// The padded length N of the fixed-size linear form the last [`Stepper::start`] took
    /// (see the module documentation); None when it steps through [`System::rhs`].
    pub fn fixed_size(&self) -> Option<usize> {
        self.fixed.as_ref().map(FixedRhs::len)
    }

    /// Shampine's dense output coefficients of the last step, from its start and end states
    /// (now in `y_new` and `y`) and its stages (the first now in `k[6]`, the derivative at its
    /// end in `k[0]`).
    fn dense_coefficients(&self) {
        let (n, h) = (self.y.len(), self.h_last);
        let mut rcont = self.rcont.borrow_mut();
        let [r0, r1, r2, r3, r4] = &mut *rcont;
        let (y, y_new) = (&self.y_new[..n], &self.y[..n]);
        let (k0, k6) = (&self.k[6][..n], &self.k[0][..n]);
        let (r0, r1, r2, r3) = (&mut r0[..n], &mut r1[..n], &mut r2[..n], &mut r3[..n]);
        for i in 0..n {
            let dy = y_new[i] - y[i];
            let bspl = h * k0[i] - dy;
            r0[i] = y[i];
            r1[i] = dy;
            r2[i] = bspl;
            r3[i] = dy - h * k6[i] - bspl;
        }
        let k = &self.k;
        let n = r4.len();
        let k = [
            &k[6][..n],
            &k[1][..n],
            &k[2][..n],
            &k[3][..n],
            &k[4][..n],
            &k[5][..n],
            &k[0][..n],
        ];
        combination(r4, h, &D, k);
        self.rcont_valid.set(true);
    }
}

impl Dopri5 {
    /// Attempts steps from (t, y) until one is accepted: Ok(true). Ok(false) when the stages
    /// do not check their values and the error estimate was not finite (nothing is changed:
    /// the caller repeats the attempt through [`System::rhs`]).
    fn advance<S: Stages>(&mut self, stages: &mut S, t_end: f64) -> Result<bool, SolveError> {
        const SAFE: f64 = 0.9;
        const BETA: f64 = 0.04;
        const EXPO1: f64 = 0.2 - BETA * 0.75;
        // The stage vectors' length: a constant for the fixed forms, so that every loop below
        // has a length the compiler knows. Every vector is cut to it once, here.
        let len = stages.len();
        let n = self.n;
        let (y, y_new) = (&self.y[..len], &mut self.y_new[..len]);
        let (tmp, y_stiff) = (&mut self.tmp[..len], &mut self.y_stiff[..len]);
        let err_vec = &mut self.err[..len];
        let [k0, k1, k2, k3, k4, k5, k6] = &mut self.k;
        let (k0, k1, k2, k3) = (
            &mut k0[..len],
            &mut k1[..len],
            &mut k2[..len],
            &mut k3[..len],
        );
        let (k4, k5, k6) = (&mut k4[..len], &mut k5[..len], &mut k6[..len]);
        let (rtol, atol) = (self.rtol, self.atol);
        loop {
            let t = self.t;
            let mut h = self.h.min(self.h_max);
            let last = t + 1.01 * h >= t_end;
            if last {
                h = t_end - t;
            }
            if h.abs() <= 10.0 * f64::EPSILON * t.abs().max(1.0) {
                return Err(SolveError::StepSizeUnderflow {
                    t,
                    h,
                    component: stages.label(worst(&err_vec[..n], &y[..n], rtol, atol)),
                    stiff_method: false,
                });
            }
            let ev = |e| SolveError::evaluation(t, e);
            stages.begin(t, h);
            stage_argument(tmp, y, h, &A[1], [k0]);
            stages.eval(1, t + C[1] * h, tmp, k1).map_err(ev)?;
            stage_argument(tmp, y, h, &A[2], [k0, k1]);
            stages.eval(2, t + C[2] * h, tmp, k2).map_err(ev)?;
            stage_argument(tmp, y, h, &A[3], [k0, k1, k2]);
            stages.eval(3, t + C[3] * h, tmp, k3).map_err(ev)?;
            stage_argument(tmp, y, h, &A[4], [k0, k1, k2, k3]);
            stages.eval(4, t + C[4] * h, tmp, k4).map_err(ev)?;
            stage_argument(y_stiff, y, h, &A[5], [k0, k1, k2, k3, k4]);
            stages.eval(5, t + C[5] * h, y_stiff, k5).map_err(ev)?;
            stage_argument(y_new, y, h, &A[6], [k0, k1, k2, k3, k4, k5]);
            stages.eval(6, t + C[6] * h, y_new, k6).map_err(ev)?;
            self.stats.rhs_evaluations += 6;
            combination(err_vec, h, &E, [k0, k1, k2, k3, k4, k5, k6]);
            let err = error_norm(self.norm, err_vec, y, y_new, (rtol, atol), n);
            if !err.is_finite() {
                if !S::CHECKED {
                    return Ok(false);
                }
                // Overflow in a stage: retry with a much smaller step.
                self.stats.rejected += 1;
                self.h = h * 0.1;
                self.last_rejected = true;
                continue;
            }
            let fac11 = err.powf(EXPO1);
            let fac = (fac11 / self.fac_old.powf(BETA) / SAFE).clamp(0.2, 10.0);
            let mut h_new = h / fac;
            if err <= 1.0 {
                self.fac_old = err.max(1e-4);
                self.stats.steps += 1;
                // Hairer's stiffness test, on the last two stages (which share their abscissa):
                // at every 1000th accepted step, and at every step while a recent one looked
                // stiff.
                if self.stats.steps.is_multiple_of(STIFF_EVERY) || self.stiff_count > 0 {
                    let (mut num, mut den) = (0.0, 0.0);
                    for i in 0..len {
                        num += (k6[i] - k5[i]).powi(2);
                        den += (y_new[i] - y_stiff[i]).powi(2);
                    }
                    if den > 0.0 && h * (num / den).sqrt() > 3.25 {
                        self.nonstiff_count = 0;
                        self.stiff_count += 1;
                        if self.stiff_count >= 15 {
                            let comp = worst(&err_vec[..n], &y_new[..n], rtol, atol);
                            return Err(SolveError::LooksStiff {
                                method: self.name,
                                t,
                                h,
                                steps: self.stats.steps,
                                component: stages.label(comp),
                            });
                        }
                    } else {
                        self.nonstiff_count += 1;
                        if self.nonstiff_count >= 6 {
                            self.stiff_count = 0;
                        }
                    }
                }
                // FSAL: the last stage's derivative starts the next step. The first stage's
                // goes to the last slot, where the dense output finds it (the next step
                // overwrites it only at its last stage).
                stages.accepted(t + C[6] * h);
                self.k.swap(0, 6);
                self.rcont_valid.set(false);
                self.h_last = h;
                std::mem::swap(&mut self.y, &mut self.y_new);
                self.t_prev = t;
                self.t = if last { t_end } else { t + h };
                if self.last_rejected {
                    h_new = h_new.min(h);
                }
                self.last_rejected = false;
                self.h = h_new;
                return Ok(true);
            }
            self.stats.rejected += 1;
            h_new = h / (fac11 / SAFE).min(5.0);
            self.last_rejected = true;
            self.h = h_new;
            if self.stats.rejected > 100_000 {
                return Err(SolveError::StepSizeUnderflow {
                    t,
                    h,
                    component: stages.label(worst(&err_vec[..n], &y[..n], rtol, atol)),
                    stiff_method: false,
                });
            }
        }
    }

    /// Zeros the components past the system's dimension in every vector (the fixed form's
    /// padding, which the general right-hand side leaves alone).
    fn clear_padding(&mut self) {
        let n = self.n;
        let rcont = self.rcont.get_mut();
        for v in [
            &mut self.y,
            &mut self.y_new,
            &mut self.tmp,
            &mut self.y_stiff,
            &mut self.err,
        ]
        .into_iter()
        .chain(&mut self.k)
        .chain(rcont.iter_mut())
        {
            v[n..].fill(0.0);
        }
        self.rcont_valid.set(false);
    }
}

/// What the stages of a step evaluate: the system through [`System::rhs`] ([`General`]), or its
/// fixed-size linear form ([`Fixed`]).
trait Stages {
    /// Whether every evaluation checks its values. [`System::rhs`] does and explains a value
    /// that is not finite; the fixed form does not (a value that is not finite shows in the
    /// error estimate, and the step is repeated through [`System::rhs`]).
    const CHECKED: bool;

    /// The length of the stage vectors.
    fn len(&self) -> usize;

    /// An attempt from t with step h begins.
    fn begin(&mut self, t: f64, h: f64);

    /// dy = f(t, y) at stage `stage` (t = the attempt's t + C[stage]·h).
    fn eval(&mut self, stage: usize, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), EvalError>;

    /// The attempt was accepted; its last stage is at `t_end` (t + h).
    fn accepted(&mut self, t_end: f64);

    /// The name of state component i.
    fn label(&self, i: usize) -> String;
}

/// The system's own right-hand side, over vectors of its dimension.
struct General<'a> {
    sys: &'a mut dyn System,
    n: usize,
}

impl Stages for General<'_> {
    const CHECKED: bool = true;

    fn len(&self) -> usize {
        self.n
    }

    fn begin(&mut self, _t: f64, _h: f64) {}

    fn accepted(&mut self, _t_end: f64) {}

    fn eval(&mut self, _stage: usize, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), EvalError> {
        self.sys.rhs(t, y, dy)
    }

    fn label(&self, i: usize) -> String {
        self.sys.label(i)
    }
}

/// Steps between two direct evaluations of the forcing's phases (`sin_cos`); in between, a
/// step starts from the phases its predecessor rotated to its end (see [`Anchor`]).
const REANCHOR: u32 = 16;

/// The forcing's phases at time `t`, and how many rotations they are from a direct evaluation.
///
/// A step of the fixed form needs sin(ω·t) and cos(ω·t) at six stage times. It takes them at the
/// step's start t and rotates them by ω·c·h to each stage ([`fixed_rhs::Fixed::phases_after`],
/// a short series), so that `sin_cos` is called once per step, not five times; and the last
/// stage is the next step's start, so the next step starts from those phases instead of
/// calling it at all. Each rotation rounds by about an ulp, so every [`REANCHOR`] steps the
/// phases are evaluated afresh; the error stays near 10 ulp of the forcing's amplitude, where
/// the rounding of the argument ω·t itself is ε·|ω·t|.
#[derive(Clone, Copy, Debug)]
struct Anchor {
    t: f64,
    phases: Phases,
    age: u32,
}

impl Anchor {
    /// Held at no time.
    const NONE: Anchor = Anchor {
        t: f64::NAN,
        phases: [[0.0; 2]; fixed_rhs::MAX_RATES],
        age: 0,
    };
}

/// The system's fixed-size linear form, over vectors of length N.
struct Fixed<'a, const N: usize> {
    rhs: &'a fixed_rhs::Fixed<N>,
    sys: &'a dyn System,
    /// The phases at the current attempt's start.
    anchor: &'a mut Anchor,
    /// The current attempt's step.
    h: f64,
    /// The phases at the stage last evaluated.
    current: Phases,
}

impl<'a, const N: usize> Fixed<'a, N> {
    fn new(rhs: &'a fixed_rhs::Fixed<N>, sys: &'a dyn System, anchor: &'a mut Anchor) -> Self {
        Fixed {
            rhs,
            sys,
            anchor,
            h: 0.0,
            current: [[0.0; 2]; fixed_rhs::MAX_RATES],
        }
    }
}

impl<const N: usize> Stages for Fixed<'_, N> {
    const CHECKED: bool = false;

    #[inline(always)]
    fn len(&self) -> usize {
        N
    }

    /// The phases at t: the anchor's when it is at t and young enough, else `sin_cos`.
    #[inline(always)]
    fn begin(&mut self, t: f64, h: f64) {
        if !(self.anchor.t.to_bits() == t.to_bits() && self.anchor.age < REANCHOR) {
            *self.anchor = Anchor {
                t,
                phases: self.rhs.phases(t),
                age: 0,
            };
        }
        self.h = h;
    }

    /// The phases rotated from the attempt's start to the stage's time (the last two stages
    /// share theirs), then the right-hand side.
    #[inline(always)]
    fn eval(&mut self, stage: usize, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), EvalError> {
        if stage != 6 {
            self.current = self
                .rhs
                .phases_after(&self.anchor.phases, C[stage] * self.h, t);
        }
        self.rhs.eval(t, &self.current, y, dy);
        Ok(())
    }

    /// The last stage's phases, at t + h, start the next step.
    #[inline(always)]
    fn accepted(&mut self, t_end: f64) {
        *self.anchor = Anchor {
            t: t_end,
            phases: self.current,
            age: self.anchor.age + 1,
        };
    }

    fn label(&self, i: usize) -> String {
        self.sys.label(i)
    }
}

impl Default for Dopri5 {
    fn default() -> Self {
        Self::new()
    }
}

impl Stepper for Dopri5 {
    fn name(&self) -> &'static str {
        self.name
    }

    fn start(
        &mut self,
        sys: &mut dyn System,
        y0: &[f64],
        options: &Options,
    ) -> Result<(), SolveError> {
        if sys.mass().is_some() {
            return Err(SolveError::Unsupported(format!(
                "{} cannot integrate a system with a singular mass matrix; use `method` rodas4",
                self.name
            )));
        }
        let n = y0.len();
        self.n = n;
        self.fixed = sys
            .linear_rhs(MAX_FIXED)
            .filter(|rhs| rhs.dim() == n)
            .and_then(|rhs| FixedRhs::new(&rhs));
        let len = self.fixed.as_ref().map_or(n, FixedRhs::len);
        self.anchor = Anchor::NONE;
        self.rtol = options.rtol;
        self.atol = options.atol;
        self.t = options.t0;
        self.t_prev = options.t0;
        self.h_max = options.max_dt.unwrap_or(options.t_end - options.t0);
        self.y = vec![0.0; len];
        self.y[..n].copy_from_slice(y0);
        self.y_new = vec![0.0; len];
        self.k = std::array::from_fn(|_| vec![0.0; len]);
        self.tmp = vec![0.0; len];
        self.y_stiff = vec![0.0; len];
        self.err = vec![0.0; len];
        self.rcont = RefCell::new(std::array::from_fn(|_| vec![0.0; len]));
        self.rcont_valid.set(false);
        self.fac_old = 1e-4;
        self.last_rejected = false;
        self.stiff_count = 0;
        self.nonstiff_count = 0;
        self.stats = Stats::default();
        sys.rhs(self.t, &self.y[..n], &mut self.k[0][..n])
            .map_err(|e| SolveError::evaluation(self.t, e))?;
        self.stats.rhs_evaluations += 1;
        self.h = match options.dt {
            Some(h) => h.min(self.h_max),
            None => {
                let (first, rest) = self.k.split_at_mut(1);
                initial_step(
                    sys,
                    self.t,
                    &self.y[..n],
                    &first[0][..n],
                    (self.rtol, self.atol),
                    self.h_max,
                    options.t_end,
                    InitialStepWork {
                        trial: &mut self.tmp[..n],
                        f1: &mut rest[0][..n],
                        diff: &mut self.err[..n],
                    },
                    &mut self.stats.rhs_evaluations,
                )?
            }
        };
        Ok(())
    }

    fn step(&mut self, sys: &mut dyn System, t_end: f64) -> Result<(), SolveError> {
        if let Some(fixed) = self.fixed.take() {
            let sys = &*sys;
            let mut anchor = self.anchor;
            let accepted = with_fixed!(&fixed, rhs => {
                self.advance(&mut Fixed::new(rhs, sys, &mut anchor), t_end)
            });
            self.fixed = Some(fixed);
            self.anchor = anchor;
            if accepted? {
                return Ok(());
            }
        }
        // A value that was not finite in the fixed form's step is repeated (same t and h)
        // through System::rhs, which explains it; the padding is cleared of what it left.
        let n = self.n;
        let accepted = self.advance(&mut General { sys, n }, t_end);
        if self.fixed.is_some() {
            self.clear_padding();
        }
        accepted.map(|_| ())
    }

    fn t(&self) -> f64 {
        self.t
    }

    fn t_prev(&self) -> f64 {
        self.t_prev
    }

    fn y(&self) -> &[f64] {
        &self.y[..self.n]
    }

    fn interpolate(&self, t: f64, out: &mut [f64]) {
        let h = self.t - self.t_prev;
        if h <= 0.0 {
            out.copy_from_slice(&self.y);
            return;
        }
        if !self.rcont_valid.get() {
            self.dense_coefficients();
        }
        let s = (t - self.t_prev) / h;
        let s1 = 1.0 - s;
        let r = self.rcont.borrow();
        for (i, o) in out.iter_mut().enumerate() {
            *o = r[0][i] + s * (r[1][i] + s1 * (r[2][i] + s * (r[3][i] + s1 * r[4][i])));
        }
    }

    fn stats(&self) -> Stats {
        self.stats
    }

    /// The step's start state is still in `y_new` and the derivative there in `k[6]` (see
    /// `dense_coefficients`): swapped back, they start the step again. The step
    /// size proposed after it stands.
    fn rewind(&mut self) -> bool {
        // No step to take back: none taken yet, or this one taken back already.
        if self.t <= self.t_prev {
            return false;
        }
        std::mem::swap(&mut self.y, &mut self.y_new);
        self.k.swap(0, 6);
        self.t = self.t_prev;
        self.rcont_valid.set(false);
        self.anchor = Anchor::NONE;
        self.stats.steps -= 1;
        self.stats.rejected += 1;
        true
    }
}

/// The error estimate's norm (`err` against y and y_new, all of one length; the padding past
/// the system's dimension n holds zeros and adds nothing), averaged over n for the RMS norm.
#[inline(always)]
fn error_norm(
    norm: Norm,
    err: &[f64],
    y: &[f64],
    y_new: &[f64],
    (rtol, atol): (f64, f64),
    n: usize,
) -> f64 {
    let len = err.len();
    let (y, y_new) = (&y[..len], &y_new[..len]);
    match norm {
        // Hairer's weighted RMS norm, summed in order (as `solve::rms_norm`).
        Norm::Rms => {
            let mut sum = 0.0;
            for i in 0..len {
                // max(|y|, |y_new|) by comparison (a NaN in y_new is one in err too).
                let (a, b) = (y[i].abs(), y_new[i].abs());
                let w = err[i] / (atol + rtol * if a > b { a } else { b });
                sum += w * w;
            }
            (sum / n.max(1) as f64).sqrt()
        }
        Norm::Matlab => {
            let threshold = atol / rtol;
            // A NaN propagates (f64::max would drop it), so that the step is retried.
            let mut m: f64 = 0.0;
            for i in 0..len {
                let r = err[i].abs() / y[i].abs().max(y_new[i].abs()).max(threshold);
                if r > m || r.is_nan() {
                    m = r;
                }
            }
            m / rtol
        }
    }
}

/// out = y + h·Σ_j a_j k_j, summed over j in order, the terms with a_j = 0 left out (as in
/// Hairer's code; the coefficients are constants, so the test costs nothing). Every slice has
/// out's length (the caller cuts them once), so the loop runs without bounds checks and, for
/// the fixed forms, over a length the compiler knows.
#[inline(always)]
fn stage_argument<const S: usize>(
    out: &mut [f64],
    y: &[f64],
    h: f64,
    a: &[f64; 6],
    k: [&[f64]; S],
) {
    let n = out.len();
    let y = &y[..n];
    for i in 0..n {
        let mut acc = 0.0;
        for j in 0..S {
            if a[j] != 0.0 {
                acc += a[j] * k[j][i];
            }
        }
        out[i] = y[i] + h * acc;
    }
}

/// out = h·Σ_s c_s k_s, summed over s in order, the terms with c_s = 0 left out.
#[inline(always)]
fn combination(out: &mut [f64], h: f64, c: &[f64; 7], k: [&[f64]; 7]) {
    let n = out.len();
    for i in 0..n {
        let mut acc = 0.0;
        for s in 0..7 {
            if c[s] != 0.0 {
                acc += c[s] * k[s][i];
            }
        }
        out[i] = h * acc;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sulky_system::linalg::Dense;
    use sulky_system::{LinearRhs, Wave};

    /// A system with nothing but sin(ω·t) and cos(ω·t) in its forcing, as a stand-in for the
    /// solver in [`Stages::label`].
    struct Plain;

    impl System for Plain {
        fn dim(&self) -> usize {
            2
        }

        fn rhs(&mut self, _t: f64, _y: &[f64], _dy: &mut [f64]) -> Result<(), EvalError> {
            Ok(())
        }
    }

    #[test]
    fn rotated_phases_stay_within_a_few_ulp_of_the_direct_ones() {
        // Steps of varying length, accepted and rejected, as the stepper takes them: the
        // phases each stage sees against sin_cos at its time, whose own argument rounds by
        // ε·|ω·t|.
        let w = 23.7;
        let rhs = LinearRhs {
            a: Dense::zeros(2),
            constant: vec![0.0; 2],
            slope: vec![0.0; 2],
            waves: vec![Wave {
                rate: w,
                on_sin: vec![0.0, 1.0],
                on_cos: vec![0.0, 0.0],
            }],
        };
        let Some(FixedRhs::N2(fixed)) = FixedRhs::new(&rhs) else {
            panic!("2 states")
        };
        let mut anchor = Anchor::NONE;
        let mut stages = Fixed::new(&fixed, &Plain, &mut anchor);
        let (mut t, mut worst, mut fresh, mut fresh_at) = (0.0f64, 0.0f64, 0, f64::NAN);
        let (y, mut dy) = ([0.0; 2], [0.0; 2]);
        for k in 0..5000 {
            let h = 1e-3 * (1.0 + (k % 7) as f64);
            stages.begin(t, h);
            if stages.anchor.age == 0 && t.to_bits() != fresh_at.to_bits() {
                fresh += 1;
                fresh_at = t;
            }
            for s in 1..7 {
                let ts = t + C[s] * h;
                stages.eval(s, ts, &y, &mut dy).unwrap();
                let (sin, cos) = (w * ts).sin_cos();
                let allowed = f64::EPSILON * (1.0 + w * ts.abs());
                let e = (stages.current[0][0] - sin)
                    .abs()
                    .max((stages.current[0][1] - cos).abs());
                worst = worst.max(e / allowed);
                let sine = stages.current[0][0];
                assert_eq!(dy[1].to_bits(), sine.to_bits(), "the forcing is the sine");
            }
            if k % 5 != 4 {
                stages.accepted(t + C[6] * h);
                t += h;
            }
        }
        assert!(worst < 8.0, "{worst} units of ε(1 + |ωt|)");
        // Anchored afresh every REANCHOR accepted steps (4000 of them), and not more often.
        let every = 4000 / REANCHOR as usize;
        assert!((every..=every + 1).contains(&fresh), "{fresh}");
    }
}
