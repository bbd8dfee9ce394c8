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

use std::cell::{Cell, RefCell};

use crate::error::SolveError;
use crate::solve::{InitialStepWork, Options, Stepper, initial_step, rms_norm, worst};
use crate::stats::Stats;
use crate::system::System;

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
        combination(r4, h, &D, [&k[6], &k[1], &k[2], &k[3], &k[4], &k[5], &k[0]]);
        self.rcont_valid.set(true);
    }

    fn error_norm(&self) -> f64 {
        match self.norm {
            Norm::Rms => rms_norm(&self.err, &self.y, &self.y_new, self.rtol, self.atol),
            Norm::Matlab => {
                let threshold = self.atol / self.rtol;
                let m = self
                    .err
                    .iter()
                    .zip(self.y.iter().zip(&self.y_new))
                    .map(|(e, (a, b))| e.abs() / a.abs().max(b.abs()).max(threshold))
                    .fold(0.0, f64::max);
                m / self.rtol
            }
        }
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
                "{} cannot integrate a system with a singular mass matrix; use --method rodas4",
                self.name
            )));
        }
        let n = y0.len();
        self.rtol = options.rtol;
        self.atol = options.atol;
        self.t = options.t0;
        self.t_prev = options.t0;
        self.h_max = options.max_dt.unwrap_or(options.t_end - options.t0);
        self.y = y0.to_vec();
        self.y_new = vec![0.0; n];
        self.k = std::array::from_fn(|_| vec![0.0; n]);
        self.tmp = vec![0.0; n];
        self.y_stiff = vec![0.0; n];
        self.err = vec![0.0; n];
        self.rcont = RefCell::new(std::array::from_fn(|_| vec![0.0; n]));
        self.rcont_valid.set(false);
        self.fac_old = 1e-4;
        self.last_rejected = false;
        self.stiff_count = 0;
        self.nonstiff_count = 0;
        self.stats = Stats::default();
        sys.rhs(self.t, &self.y, &mut self.k[0])
            .map_err(|e| SolveError::evaluation(self.t, e))?;
        self.stats.rhs_evaluations += 1;
        self.h = match options.dt {
            Some(h) => h.min(self.h_max),
            None => {
                let (first, rest) = self.k.split_at_mut(1);
                initial_step(
                    sys,
                    self.t,
                    &self.y,
                    &first[0],
                    (self.rtol, self.atol),
                    self.h_max,
                    options.t_end,
                    InitialStepWork {
                        trial: &mut self.tmp,
                        f1: &mut rest[0],
                        diff: &mut self.err,
                    },
                    &mut self.stats.rhs_evaluations,
                )?
            }
        };
        Ok(())
    }

    fn step(&mut self, sys: &mut dyn System, t_end: f64) -> Result<(), SolveError> {
        const SAFE: f64 = 0.9;
        const BETA: f64 = 0.04;
        const EXPO1: f64 = 0.2 - BETA * 0.75;
        let n = self.y.len();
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
                    component: sys_label(sys, worst(&self.err, &self.y, self.rtol, self.atol)),
                });
            }
            let ev = |e| SolveError::evaluation(t, e);
            {
                let (y, tmp) = (&self.y, &mut self.tmp);
                let [k0, k1, k2, k3, k4, k5, k6] = &mut self.k;
                stage_argument(tmp, y, h, &A[1], [k0]);
                sys.rhs(t + C[1] * h, tmp, k1).map_err(ev)?;
                stage_argument(tmp, y, h, &A[2], [k0, k1]);
                sys.rhs(t + C[2] * h, tmp, k2).map_err(ev)?;
                stage_argument(tmp, y, h, &A[3], [k0, k1, k2]);
                sys.rhs(t + C[3] * h, tmp, k3).map_err(ev)?;
                stage_argument(tmp, y, h, &A[4], [k0, k1, k2, k3]);
                sys.rhs(t + C[4] * h, tmp, k4).map_err(ev)?;
                let y_stiff = &mut self.y_stiff;
                stage_argument(y_stiff, y, h, &A[5], [k0, k1, k2, k3, k4]);
                sys.rhs(t + C[5] * h, y_stiff, k5).map_err(ev)?;
                let y_new = &mut self.y_new;
                stage_argument(y_new, y, h, &A[6], [k0, k1, k2, k3, k4, k5]);
                sys.rhs(t + C[6] * h, y_new, k6).map_err(ev)?;
            }
            self.stats.rhs_evaluations += 6;
            combination(&mut self.err, h, &E, self.k.each_ref().map(Vec::as_slice));
            let err = self.error_norm();
            if !err.is_finite() {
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
                    let (k5, k6) = (&self.k[5][..n], &self.k[6][..n]);
                    let (y_new, y_stiff) = (&self.y_new[..n], &self.y_stiff[..n]);
                    for i in 0..n {
                        num += (k6[i] - k5[i]).powi(2);
                        den += (y_new[i] - y_stiff[i]).powi(2);
                    }
                    if den > 0.0 && h * (num / den).sqrt() > 3.25 {
                        self.nonstiff_count = 0;
                        self.stiff_count += 1;
                        if self.stiff_count >= 15 {
                            let comp = worst(&self.err, &self.y_new, self.rtol, self.atol);
                            return Err(SolveError::LooksStiff {
                                method: self.name,
                                t,
                                h,
                                steps: self.stats.steps,
                                component: sys_label(sys, comp),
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
                return Ok(());
            }
            self.stats.rejected += 1;
            h_new = h / (fac11 / SAFE).min(5.0);
            self.last_rejected = true;
            self.h = h_new;
            if self.stats.rejected > 100_000 {
                return Err(SolveError::StepSizeUnderflow {
                    t,
                    h,
                    component: sys_label(sys, worst(&self.err, &self.y, self.rtol, self.atol)),
                });
            }
        }
    }

    fn t(&self) -> f64 {
        self.t
    }

    fn t_prev(&self) -> f64 {
        self.t_prev
    }

    fn y(&self) -> &[f64] {
        &self.y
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
}

/// out = y + h·Σ_j a_j k_j, summed over j in order. The slices are cut to one length first so
/// that the loop runs without bounds checks.
#[inline(always)]
fn stage_argument<const S: usize>(
    out: &mut [f64],
    y: &[f64],
    h: f64,
    a: &[f64; 6],
    k: [&mut Vec<f64>; S],
) {
    let n = out.len();
    let y = &y[..n];
    let k: [&[f64]; S] = k.map(|kj| &kj[..n]);
    for i in 0..n {
        let mut acc = 0.0;
        for j in 0..S {
            acc += a[j] * k[j][i];
        }
        out[i] = y[i] + h * acc;
    }
}

/// out = h·Σ_s c_s k_s, summed over s in order.
#[inline(always)]
fn combination(out: &mut [f64], h: f64, c: &[f64; 7], k: [&[f64]; 7]) {
    let n = out.len();
    let k: [&[f64]; 7] = k.map(|ks| &ks[..n]);
    for i in 0..n {
        let mut acc = 0.0;
        for s in 0..7 {
            acc += c[s] * k[s][i];
        }
        out[i] = h * acc;
    }
}

fn sys_label(sys: &dyn System, i: usize) -> String {
    sys.label(i)
}
