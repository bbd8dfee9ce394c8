//! RODAS4: Hairer and Wanner's stiffly accurate Rosenbrock method of order 4 with an embedded
//! method of order 3, for stiff problems and for index-1 DAEs `E·y' = f(t, y)` with a constant,
//! possibly singular, mass matrix E.
//!
//! A Rosenbrock method is linearly implicit: each step solves six linear systems with one
//! matrix, `(E/(hγ) − J)·u_i = f(t + c_i h, y + Σ_j a_ij u_j) + E·Σ_j (c_ij/h) u_j + γ_i h ∂f/∂t`,
//! with `J = ∂f/∂y` taken once at the start of the step. So a step costs one Jacobian, one LU
//! factorisation and six right-hand sides, and there is no Newton iteration that can fail to
//! converge. The price is that the Jacobian must be accurate: a poor one costs order, not just
//! speed. Systems with symbolic derivatives should override [`System::jacobian`]; the default
//! forward differences cost n right-hand sides per step.
//!
//! The method is L-stable (its stability function vanishes at infinity) and stiffly accurate
//! (the new solution is the argument of the last stage), which is what makes it converge on
//! index-1 DAEs. The last stage `u_6` is the difference between the order-4 and the embedded
//! order-3 solutions and serves as the error estimate. ∂f/∂t is a forward difference unless the
//! system says it is autonomous ([`System::is_autonomous`]).
//!
//! Step size: the standard controller `h_new = h / clamp(err^(1/4) / 0.9, 1/6, 5)` (so the step
//! grows at most sixfold and shrinks at most fivefold), with Gustafsson's predictive correction
//! after accepted steps and no growth right after a rejection, as in Hairer and Wanner's code.
//! The dense output is the method's own continuous extension of order 3.
//!
//! Trap: a DAE must start from consistent values (the algebraic equations satisfied at t0) and
//! must be of index 1 (each algebraic equation determines an algebraic variable). Otherwise the
//! iteration matrix is singular, or the first steps shrink until the step size underflows.
//!
//! # References
//!
//! - E. Hairer and G. Wanner, *Solving Ordinary Differential Equations II: Stiff and
//!   Differential-Algebraic Problems*, 2nd ed., Springer, 1996: §IV.7 (Rosenbrock methods, the
//!   transformed variables u_i used here) and §VI.3 (Rosenbrock methods for index-1 problems),
//!   the sections the authors' code cites for RODAS.
//! - E. Hairer and G. Wanner, Fortran code RODAS (version of October 28, 1996), which accompanies
//!   the book: the coefficients below are its 16-digit set 1 (`METH=1`, "the method of page 452"
//!   of the book), with its dense output coefficients and its step-size controller constants.
//! - K. Gustafsson, "Control-theoretic techniques for stepsize selection in implicit Runge–Kutta
//!   methods", ACM Trans. Math. Software 20 (1994): the predictive controller.

use crate::error::SolveError;
use crate::solve::{InitialStepWork, Options, Stepper, initial_step, rms_norm, worst};
use crate::stats::Stats;
use sulky_system::factor::Factor;
use sulky_system::sparse::Sparse;
use sulky_system::{JacobianWork, System};

/// The diagonal γ of the method.
const GAMMA: f64 = 0.25;
/// Stage abscissae c_i: stage i evaluates f at t + c_i h.
const C: [f64; 6] = [0.0, 0.386, 0.21, 0.63, 1.0, 1.0];
/// γ_i = Σ_j γ_ij: stage i's weight on h·∂f/∂t.
const D: [f64; 6] = [0.25, -0.1043, 0.1035, -0.03620000000000023, 0.0, 0.0];
/// a_ij: stage i evaluates f at y + Σ_j a_ij u_j. Row 5 (0-based) is the embedded order-3
/// solution; the order-4 solution is that plus u_6.
const A: [[f64; 5]; 6] = [
    [0.0; 5],
    [1.544, 0.0, 0.0, 0.0, 0.0],
    [0.9466785280815826, 0.2557011698983284, 0.0, 0.0, 0.0],
    [
        3.314825187068521,
        2.896124015972201,
        0.9986419139977817,
        0.0,
        0.0,
    ],
    [
        1.221224509226641,
        6.019134481288629,
        12.53708332932087,
        -0.687886036105895,
        0.0,
    ],
    [
        1.221224509226641,
        6.019134481288629,
        12.53708332932087,
        -0.687886036105895,
        1.0,
    ],
];
/// c_ij: stage i adds E·Σ_j (c_ij / h) u_j to its right-hand side.
const CC: [[f64; 5]; 6] = [
    [0.0; 5],
    [-5.6688, 0.0, 0.0, 0.0, 0.0],
    [-2.430093356833875, -0.2063599157091915, 0.0, 0.0, 0.0],
    [
        -0.1073529058151375,
        -9.594562251023355,
        -20.47028614809616,
        0.0,
        0.0,
    ],
    [
        7.496443313967647,
        -10.24680431464352,
        -33.99990352819905,
        11.7089089320616,
        0.0,
    ],
    [
        8.083246795921522,
        -7.981132988064893,
        -31.52159432874371,
        16.31930543123136,
        -6.058818238834054,
    ],
];
/// Dense output: y(t0 + s h) = (1 − s)·y0 + s·(y1 + (1 − s)·(Σ_j d2_j u_j + s·Σ_j d3_j u_j)).
const D2: [f64; 5] = [
    10.12623508344586,
    -7.487995877610167,
    -34.80091861555747,
    -7.992771707568823,
    1.025137723295662,
];
const D3: [f64; 5] = [
    -0.6762803392801253,
    6.087714651680015,
    16.43084320892478,
    24.76722511418386,
    -6.594389125716872,
];

/// Safety factor of the step-size controller.
const SAFE: f64 = 0.9;
/// The step shrinks at most by this factor after a failed error test...
const SHRINK_LIMIT: f64 = 5.0;
/// ...and grows at most by this one after an accepted step.
const GROW_LIMIT: f64 = 6.0;
/// Consecutive singular iteration matrices (each retried at half the step) before giving up.
const MAX_SINGULAR: u32 = 5;

/// The RODAS4 stepper.
#[derive(Debug)]
pub struct Rodas4 {
    rtol: f64,
    atol: f64,
    h: f64,
    h_max: f64,
    t: f64,
    t_prev: f64,
    y: Vec<f64>,
    y_prev: Vec<f64>,
    y_new: Vec<f64>,
    /// f(t, y) at the start of the step; valid when `f0_current`.
    f0: Vec<f64>,
    f0_current: bool,
    /// ∂f/∂t at the start of the step (zero for autonomous systems).
    dfdt: Vec<f64>,
    /// The stages u_1..u_6; u_6 is the error estimate.
    u: [Vec<f64>; 6],
    /// A stage's argument y + Σ a_ij u_j.
    arg: Vec<f64>,
    /// Σ (c_ij/h) u_j, and E times it.
    acc: Vec<f64>,
    e_acc: Vec<f64>,
    scratch: Vec<f64>,
    /// Dense output: Σ d2_j u_j and Σ d3_j u_j of the last step.
    dense: [Vec<f64>; 2],
    /// J on the system's pattern; E/(hγ) − J on the union of J's and E's; where J's and E's
    /// entries are stored in it.
    jac: Sparse,
    iteration: Sparse,
    jac_in_iteration: Vec<usize>,
    mass_in_iteration: Vec<usize>,
    lu: Factor,
    mass: Option<Sparse>,
    jac_work: JacobianWork,
    autonomous: bool,
    /// Gustafsson's controller: the last accepted step and its error.
    h_acc: f64,
    err_acc: f64,
    last_rejected: bool,
    stats: Stats,
}

impl Rodas4 {
    /// A stepper; its workspace is allocated in [`Stepper::start`].
    pub fn new() -> Self {
        Rodas4 {
            rtol: 0.0,
            atol: 0.0,
            h: 0.0,
            h_max: 0.0,
            t: 0.0,
            t_prev: 0.0,
            y: Vec::new(),
            y_prev: Vec::new(),
            y_new: Vec::new(),
            f0: Vec::new(),
            f0_current: false,
            dfdt: Vec::new(),
            u: Default::default(),
            arg: Vec::new(),
            acc: Vec::new(),
            e_acc: Vec::new(),
            scratch: Vec::new(),
            dense: Default::default(),
            jac: Sparse::default(),
            iteration: Sparse::default(),
            jac_in_iteration: Vec::new(),
            mass_in_iteration: Vec::new(),
            lu: Factor::new(),
            mass: None,
            jac_work: JacobianWork::new(0),
            autonomous: false,
            h_acc: 0.0,
            err_acc: 1e-2,
            last_rejected: false,
            stats: Stats::default(),
        }
    }

    /// f, J and ∂f/∂t at the start of the step; kept when the step is retried.
    fn linearise(&mut self, sys: &mut dyn System) -> Result<(), SolveError> {
        let t = self.t;
        let ev = |e| SolveError::evaluation(t, e);
        if !self.f0_current {
            sys.rhs(t, &self.y, &mut self.f0).map_err(ev)?;
            self.stats.rhs_evaluations += 1;
            self.f0_current = true;
        }
        if let Some(i) = self.f0.iter().position(|v| !v.is_finite()) {
            return Err(self.non_finite(
                t,
                format!("the derivative of {}", sys.label(i)),
                self.f0[i],
                "; its right-hand side is not finite at a finite state",
            ));
        }
        sys.jacobian(t, &self.y, &self.f0, &mut self.jac, &mut self.jac_work)
            .map_err(ev)?;
        self.stats.jacobian_evaluations += 1;
        self.stats.rhs_evaluations += sys.jacobian_rhs_cost();
        if let Some((i, j, value)) = self.jac.entries().find(|e| !e.2.is_finite()) {
            return Err(self.non_finite(
                t,
                format!(
                    "∂f/∂y entry ({}, {}) of the Jacobian",
                    sys.label(i),
                    sys.label(j)
                ),
                value,
                "; the equations are not differentiable at this state",
            ));
        }
        if self.autonomous {
            return Ok(());
        }
        let dt = (f64::EPSILON * t.abs().max(1e-5)).sqrt();
        sys.rhs(t + dt, &self.y, &mut self.dfdt).map_err(ev)?;
        self.stats.rhs_evaluations += 1;
        for (d, f) in self.dfdt.iter_mut().zip(&self.f0) {
            *d = (*d - f) / dt;
        }
        Ok(())
    }

    /// Factors E/(hγ) − J.
    fn factor(&mut self, h: f64) -> Result<(), sulky_system::linalg::Singular> {
        let inv = 1.0 / (h * GAMMA);
        let values = self.iteration.values_mut();
        values.fill(0.0);
        for (&p, j) in self.jac_in_iteration.iter().zip(self.jac.values()) {
            values[p] -= j;
        }
        match &self.mass {
            Some(m) => {
                for (&p, e) in self.mass_in_iteration.iter().zip(m.values()) {
                    values[p] += inv * e;
                }
            }
            None => {
                for &p in &self.mass_in_iteration {
                    values[p] += inv;
                }
            }
        }
        self.lu.factor(&self.iteration)
    }

    /// The six stages for step h from (t, y); leaves the order-4 solution in `y_new` and the
    /// error estimate in `u[5]`.
    fn stages(&mut self, sys: &mut dyn System, h: f64) -> Result<(), SolveError> {
        let n = self.y.len();
        let t = self.t;
        for s in 0..6 {
            let (done, rest) = self.u.split_at_mut(s);
            let us = &mut rest[0];
            if s == 0 {
                us.copy_from_slice(&self.f0);
            } else {
                for i in 0..n {
                    let (mut a, mut c) = (0.0, 0.0);
                    for (j, uj) in done.iter().enumerate() {
                        a += A[s][j] * uj[i];
                        c += CC[s][j] * uj[i];
                    }
                    self.arg[i] = self.y[i] + a;
                    self.acc[i] = c / h;
                }
                sys.rhs(t + C[s] * h, &self.arg, us)
                    .map_err(|e| SolveError::evaluation(t, e))?;
                match &self.mass {
                    Some(m) => {
                        m.mul_vec(&self.acc, &mut self.e_acc);
                        for (u, e) in us.iter_mut().zip(&self.e_acc) {
                            *u += e;
                        }
                    }
                    None => {
                        for (u, e) in us.iter_mut().zip(&self.acc) {
                            *u += e;
                        }
                    }
                }
            }
            if !self.autonomous {
                let hd = h * D[s];
                for (u, d) in us.iter_mut().zip(&self.dfdt) {
                    *u += hd * d;
                }
            }
            self.lu.solve(us);
        }
        self.stats.rhs_evaluations += 5;
        // `arg` holds the last stage's argument, the embedded solution.
        for i in 0..n {
            self.y_new[i] = self.arg[i] + self.u[5][i];
        }
        Ok(())
    }

    /// A non-finite value met at the start of a step.
    fn non_finite(&self, t: f64, component: String, value: f64, hint: &str) -> SolveError {
        SolveError::NonFinite {
            t,
            h: self.h,
            component,
            value,
            hint: hint.to_string(),
        }
    }
}

impl Default for Rodas4 {
    fn default() -> Self {
        Self::new()
    }
}

impl Stepper for Rodas4 {
    fn name(&self) -> &'static str {
        "rodas4"
    }

    fn start(
        &mut self,
        sys: &mut dyn System,
        y0: &[f64],
        options: &Options,
    ) -> Result<(), SolveError> {
        let n = y0.len();
        self.mass = match sys.mass() {
            Some(m) if m.n() != n => {
                return Err(SolveError::Unsupported(format!(
                    "the mass matrix is {0}×{0} for a system of {n} states",
                    m.n()
                )));
            }
            Some(m) if m.values().iter().any(|v| !v.is_finite()) => {
                return Err(SolveError::Unsupported(
                    "the mass matrix has an entry that is not finite".into(),
                ));
            }
            m => m.cloned(),
        };
        self.autonomous = sys.is_autonomous();
        self.rtol = options.rtol;
        self.atol = options.atol;
        self.t = options.t0;
        self.t_prev = options.t0;
        self.h_max = options.max_dt.unwrap_or(options.t_end - options.t0);
        self.y = y0.to_vec();
        self.y_prev = y0.to_vec();
        self.y_new = vec![0.0; n];
        self.f0 = vec![0.0; n];
        self.dfdt = vec![0.0; n];
        self.u = std::array::from_fn(|_| vec![0.0; n]);
        self.arg = vec![0.0; n];
        self.acc = vec![0.0; n];
        self.e_acc = vec![0.0; n];
        self.scratch = vec![0.0; n];
        self.dense = std::array::from_fn(|_| vec![0.0; n]);
        self.jac = sys.jacobian_pattern()?;
        if self.jac.n() != n {
            return Err(SolveError::Unsupported(format!(
                "the Jacobian's pattern is {0}×{0} for a system of {n} states",
                self.jac.n()
            )));
        }
        let shift = match &self.mass {
            Some(m) => m.clone(),
            None => Sparse::identity(n),
        };
        self.iteration = Sparse::union(n, &[&self.jac, &shift]);
        self.jac_in_iteration = self.jac.positions_in(&self.iteration);
        self.mass_in_iteration = shift.positions_in(&self.iteration);
        self.lu = Factor::new();
        self.jac_work = JacobianWork::new(n);
        self.h_acc = 0.0;
        self.err_acc = 1e-2;
        self.last_rejected = false;
        self.stats = Stats::default();
        sys.rhs(self.t, &self.y, &mut self.f0)
            .map_err(|e| SolveError::evaluation(self.t, e))?;
        self.stats.rhs_evaluations += 1;
        self.f0_current = true;
        self.h = match options.dt {
            Some(h) => h.min(self.h_max),
            // With a mass matrix, f0 stands in for y'0.
            None => initial_step(
                sys,
                self.t,
                &self.y,
                &self.f0,
                (self.rtol, self.atol),
                self.h_max,
                options.t_end,
                InitialStepWork {
                    trial: &mut self.arg,
                    f1: &mut self.scratch,
                    diff: &mut self.acc,
                },
                &mut self.stats.rhs_evaluations,
            )?,
        };
        Ok(())
    }

    fn step(&mut self, sys: &mut dyn System, t_end: f64) -> Result<(), SolveError> {
        let t = self.t;
        self.linearise(sys)?;
        let mut singular = 0;
        let mut non_finite: Option<usize> = None;
        loop {
            let mut h = self.h.min(self.h_max);
            let last = t + 1.0001 * h >= t_end;
            if last {
                h = t_end - t;
            }
            if h <= 10.0 * f64::EPSILON * t.abs().max(1.0) {
                if let Some(i) = non_finite {
                    return Err(SolveError::NonFinite {
                        t,
                        h,
                        component: sys.label(i),
                        value: self.y_new[i],
                        hint: " inside a rodas4 step, even at the smallest step size".into(),
                    });
                }
                return Err(SolveError::StepSizeUnderflow {
                    t,
                    h,
                    component: sys.label(worst(&self.u[5], &self.y, self.rtol, self.atol)),
                    stiff_method: true,
                });
            }
            if let Err(e) = self.factor(h) {
                singular += 1;
                if singular >= MAX_SINGULAR {
                    return Err(SolveError::Singular {
                        t,
                        what: "the rodas4 iteration matrix E/(hγ) − J".into(),
                        detail: format!(
                            "pivot {} is {:e} against a norm of {:e}, at step {h:e}, the last of {singular} tries at halved steps",
                            e.column, e.pivot, e.norm
                        ),
                        fix: format!(
                            "; no equation determines {}: with a singular mass matrix every algebraic equation must depend on an algebraic variable (an index-1 DAE)",
                            sys.label(e.column)
                        ),
                    });
                }
                self.h = 0.5 * h;
                self.last_rejected = true;
                continue;
            }
            self.stats.factorisations += 1;
            self.stages(sys, h)?;
            let err = rms_norm(&self.u[5], &self.y, &self.y_new, self.rtol, self.atol);
            if !err.is_finite() {
                // Overflow in a stage: retry with a much smaller step.
                non_finite = self.y_new.iter().position(|v| !v.is_finite()).or(Some(0));
                self.stats.rejected += 1;
                self.h = 0.1 * h;
                self.last_rejected = true;
                continue;
            }
            non_finite = None;
            let fac = (err.powf(0.25) / SAFE).clamp(1.0 / GROW_LIMIT, SHRINK_LIMIT);
            if err > 1.0 {
                self.stats.rejected += 1;
                self.h = h / fac;
                self.last_rejected = true;
                continue;
            }
            // Accepted. Gustafsson's predictive controller, from the second accepted step.
            let mut fac = fac;
            if self.stats.steps > 0 {
                let gus = (self.h_acc / h) * (err * err / self.err_acc).powf(0.25) / SAFE;
                fac = fac.max(gus.clamp(1.0 / GROW_LIMIT, SHRINK_LIMIT));
            }
            self.h_acc = h;
            self.err_acc = err.max(1e-2);
            let n = self.y.len();
            for i in 0..n {
                let (mut d2, mut d3) = (0.0, 0.0);
                for j in 0..5 {
                    d2 += D2[j] * self.u[j][i];
                    d3 += D3[j] * self.u[j][i];
                }
                self.dense[0][i] = d2;
                self.dense[1][i] = d3;
            }
            std::mem::swap(&mut self.y_prev, &mut self.y);
            std::mem::swap(&mut self.y, &mut self.y_new);
            self.f0_current = false;
            self.stats.steps += 1;
            self.t_prev = t;
            self.t = if last { t_end } else { t + h };
            let mut h_new = (h / fac).min(self.h_max);
            if self.last_rejected {
                h_new = h_new.min(h);
            }
            self.last_rejected = false;
            self.h = h_new;
            return Ok(());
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

    /// The step's start state is still in `y_prev`; f and the Jacobian there are evaluated
    /// again by the next step.
    fn rewind(&mut self) -> bool {
        // No step to take back: none taken yet, or this one taken back already.
        if self.t <= self.t_prev {
            return false;
        }
        std::mem::swap(&mut self.y, &mut self.y_prev);
        self.t = self.t_prev;
        self.f0_current = false;
        self.stats.steps -= 1;
        self.stats.rejected += 1;
        true
    }

    fn interpolate(&self, t: f64, out: &mut [f64]) {
        let h = self.t - self.t_prev;
        if h <= 0.0 {
            out.copy_from_slice(&self.y);
            return;
        }
        let s = (t - self.t_prev) / h;
        let s1 = 1.0 - s;
        let (d2, d3) = (&self.dense[0], &self.dense[1]);
        for (i, o) in out.iter_mut().enumerate() {
            *o = s1 * self.y_prev[i] + s * (self.y[i] + s1 * (d2[i] + s * d3[i]));
        }
    }

    fn stats(&self) -> Stats {
        self.stats
    }
}

#[cfg(test)]
mod tests {
    //! The published coefficients are in the transformed form of HW II §IV.7; these tests undo
    //! the transformation (Γ⁻¹ = I/γ − C, α = A·Γ, b = m·Γ) and check the properties the
    //! method is built on, so a mistyped digit cannot pass.
    use super::*;

    const S: usize = 6;
    type Mat = [[f64; S]; S];

    fn square(rows: &[[f64; 5]; 6]) -> Mat {
        let mut m = [[0.0; S]; S];
        for (i, row) in rows.iter().enumerate() {
            m[i][..5].copy_from_slice(row);
        }
        m
    }

    /// Γ (lower triangular, γ on the diagonal), α (strictly lower), and the weights b of the
    /// order-4 and b̂ of the order-3 solutions, in the original Rosenbrock variables.
    fn original() -> (Mat, Mat, [f64; S], [f64; S]) {
        let cc = square(&CC);
        let mut gamma_inv = [[0.0; S]; S];
        for i in 0..S {
            for j in 0..S {
                gamma_inv[i][j] = if i == j { 1.0 / GAMMA } else { -cc[i][j] };
            }
        }
        // Invert the lower-triangular Γ⁻¹ column by column.
        let mut g = [[0.0; S]; S];
        for i in 0..S {
            let row: [f64; S] = std::array::from_fn(|j| {
                if j > i {
                    return 0.0;
                }
                let mut r = if i == j { 1.0 } else { 0.0 };
                for k in j..i {
                    r -= gamma_inv[i][k] * g[k][j];
                }
                r / gamma_inv[i][i]
            });
            g[i] = row;
        }
        let a = square(&A);
        let mut alpha = [[0.0; S]; S];
        for i in 0..S {
            for j in 0..S {
                alpha[i][j] = (0..S).map(|k| a[i][k] * g[k][j]).sum();
            }
        }
        let m: [f64; S] = [A[4][0], A[4][1], A[4][2], A[4][3], 1.0, 1.0];
        let m_hat: [f64; S] = [A[4][0], A[4][1], A[4][2], A[4][3], 1.0, 0.0];
        let weights = |m: &[f64; S]| -> [f64; S] {
            std::array::from_fn(|j| (0..S).map(|k| m[k] * g[k][j]).sum())
        };
        (g, alpha, weights(&m), weights(&m_hat))
    }

    fn mat_vec(m: &Mat, v: &[f64; S]) -> [f64; S] {
        std::array::from_fn(|i| (0..S).map(|j| m[i][j] * v[j]).sum())
    }

    fn dot(a: &[f64; S], b: &[f64; S]) -> f64 {
        a.iter().zip(b).map(|(x, y)| x * y).sum()
    }

    /// The order conditions of HW II Table IV.7.1 up to order p, as (value, target).
    fn conditions(b: &[f64; S], g: &Mat, alpha: &Mat, p: usize) -> Vec<(f64, f64)> {
        let ones = [1.0; S];
        let mut beta = *alpha;
        for i in 0..S {
            for j in 0..i {
                beta[i][j] += g[i][j];
            }
        }
        let gm = GAMMA;
        let a = mat_vec(alpha, &ones);
        let bp = mat_vec(&beta, &ones);
        let sq = |v: &[f64; S]| -> [f64; S] { std::array::from_fn(|i| v[i] * v[i]) };
        let mul = |u: &[f64; S], v: &[f64; S]| -> [f64; S] { std::array::from_fn(|i| u[i] * v[i]) };
        let mut c = vec![(b.iter().sum(), 1.0)];
        if p >= 2 {
            c.push((dot(b, &bp), 0.5 - gm));
        }
        if p >= 3 {
            c.push((dot(b, &sq(&a)), 1.0 / 3.0));
            c.push((dot(b, &mat_vec(&beta, &bp)), 1.0 / 6.0 - gm + gm * gm));
        }
        if p >= 4 {
            c.push((dot(b, &mul(&sq(&a), &a)), 0.25));
            c.push((dot(b, &mul(&a, &mat_vec(alpha, &bp))), 1.0 / 8.0 - gm / 3.0));
            c.push((dot(b, &mat_vec(&beta, &sq(&a))), 1.0 / 12.0 - gm / 3.0));
            c.push((
                dot(b, &mat_vec(&beta, &mat_vec(&beta, &bp))),
                1.0 / 24.0 - gm / 2.0 + 1.5 * gm * gm - gm * gm * gm,
            ));
        }
        c
    }

    #[test]
    fn order_four_solution_satisfies_the_rosenbrock_order_conditions() {
        let (g, alpha, b, _) = original();
        for (k, (value, target)) in conditions(&b, &g, &alpha, 4).into_iter().enumerate() {
            assert!(
                (value - target).abs() < 1e-12,
                "condition {k}: {value} vs {target}"
            );
        }
    }

    #[test]
    fn embedded_solution_has_order_three_but_not_four() {
        let (g, alpha, _, b_hat) = original();
        for (k, (value, target)) in conditions(&b_hat, &g, &alpha, 3).into_iter().enumerate() {
            assert!(
                (value - target).abs() < 1e-12,
                "condition {k}: {value} vs {target}"
            );
        }
        let worst = conditions(&b_hat, &g, &alpha, 4)[4..]
            .iter()
            .map(|(v, t)| (v - t).abs())
            .fold(0.0, f64::max);
        assert!(worst > 1e-6, "the error estimate would vanish: {worst}");
    }

    #[test]
    fn abscissae_and_time_weights_are_the_row_sums() {
        let (g, alpha, _, _) = original();
        for i in 0..S {
            let c: f64 = alpha[i].iter().sum();
            let d: f64 = g[i].iter().sum();
            assert!((c - C[i]).abs() < 1e-12, "c_{i}: {c} vs {}", C[i]);
            assert!((d - D[i]).abs() < 1e-12, "γ_{i}: {d} vs {}", D[i]);
        }
    }

    /// R(z) = 1 + z·bᵀ(I − zB)⁻¹1 with B = α + Γ, for real or imaginary z = x + iy.
    fn stability(x: f64, y: f64) -> (f64, f64) {
        let (g, alpha, b, _) = original();
        // Solve (I − zB) w = 1 by forward substitution in complex arithmetic (B is lower).
        let mut w = [(0.0, 0.0); S];
        for i in 0..S {
            let (mut re, mut im) = (1.0, 0.0);
            for j in 0..i {
                let bij = alpha[i][j] + g[i][j];
                re += bij * (x * w[j].0 - y * w[j].1);
                im += bij * (x * w[j].1 + y * w[j].0);
            }
            let (dr, di) = (1.0 - x * g[i][i], -y * g[i][i]);
            let den = dr * dr + di * di;
            w[i] = ((re * dr + im * di) / den, (im * dr - re * di) / den);
        }
        let (sr, si) = (0..S).fold((0.0, 0.0), |(r, i), j| {
            (r + b[j] * w[j].0, i + b[j] * w[j].1)
        });
        (1.0 + x * sr - y * si, x * si + y * sr)
    }

    #[test]
    fn stability_function_is_l_stable() {
        let (re, im) = stability(-1e12, 0.0);
        assert!(re.hypot(im) < 1e-9, "R(-inf) = {re}");
        for k in 0..200 {
            let y = 10f64.powf(-2.0 + 8.0 * k as f64 / 200.0);
            let (re, im) = stability(0.0, y);
            assert!(re.hypot(im) <= 1.0 + 1e-12, "|R({y}i)| = {}", re.hypot(im));
        }
        let (re, _) = stability(-0.1, 0.0);
        assert!((re - (-0.1f64).exp()).abs() < 1e-6, "R(-0.1) = {re}");
    }
}
