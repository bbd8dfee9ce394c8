//! Exact discretisation of a linear time-invariant system x' = A x + B g(t) by the matrix
//! exponential, so the step only sets the output grid.
//!
//! When g(t) is a combination of 1, t and sin/cos of fixed frequencies, those basis functions
//! φ(t) become states with their own generator Ω (φ' = Ω φ), and one exponential of the
//! augmented generator
//!
//! ```text
//! 𝒜 = [A  B·P]    (B·P: the basis functions' coefficients in the state equation)
//!     [0   Ω ]
//! ```
//!
//! advances x exactly: x_{k+1} = Φ_xx x_k + Φ_xφ φ(t_k), with φ(t_k) set from t_k each step so
//! the basis never drifts. B·P comes from the system's symbolic split of its forcing
//! ([`System::linear_rhs`]: exact by construction, nothing is sampled), or else from a
//! least-squares fit of g over the frequencies found in the model's input definitions, accepted
//! only if it reproduces g at independent points to 1e-10 relative and at every grid time (a
//! short pulse between sample points must not vanish). Otherwise a first-order hold is used
//! (exact when g is piecewise linear between output points), from the exponential of
//! [[A, B, 0], [0, 0, I], [0, 0, 0]]·h.
//!
//! Dense output between steps is cubic Hermite with x' = A x + B g; with the exact basis that
//! derivative is A x + B·P φ(t), so a step evaluates nothing of the system, and φ at a step's end
//! is the next step's start.
//!
//! A small system with the exact basis (at most 32 states and basis functions that force
//! them) steps over fixed-size arrays (`methods/exact_fixed.rs`): s ← Φ s and nothing else, φ
//! carried by Φ and set afresh from the grid time every 64 steps, the derivative computed only
//! when an output time falls inside a step ([`Exact::fixed_size`] says whether it did). With
//! output at every step it takes up to 4,096 steps per call of the driver
//! ([`Stepper::steps_into`]), writing their rows itself.

use crate::error::SolveError;
use crate::exact_fixed::{self, FixedStep};
use crate::expm::expm_checked;
use crate::rk4::hermite;
use crate::solve::{Options, Output, Solution, Stepper};
use crate::stats::Stats;
use sulky_system::Lti;
use sulky_system::System;
use sulky_system::linalg::{Dense, Rect, dot};

/// The largest relative disagreement between two computations of a step's exponential
/// ([`expm_checked`]) that the exact method accepts: a trustworthy step gives about ε times the
/// balanced generator's norm (10⁻¹⁵ for a slow model, 2·10⁻¹⁰ for a 1 kg mass on 10¹⁸ N/m at a
/// 1 ms step, 10⁶ rad per step), and a disagreement this large means rounding already
/// dominates a single step.
const EXPM_TRUST: f64 = 1e-8;

/// The most output rows [`Stepper::steps_into`] reserves room for at once.
const ROWS_RESERVED: f64 = (1 << 20) as f64;

/// How the input was represented.
#[derive(Clone, Debug, PartialEq)]
pub enum Hold {
    /// Exact: g(t) is a combination of 1, t and sinusoids of these angular frequencies.
    Exact(Vec<f64>),
    /// First-order hold on the step grid.
    FirstOrder,
}

/// The exact (matrix exponential) stepper.
#[derive(Debug, Default)]
pub struct Exact {
    h: f64,
    t0: f64,
    k: u64,
    t: f64,
    t_prev: f64,
    lti: Option<Lti>,
    hold: Option<Hold>,
    /// B·P (states × basis functions) in the exact case.
    bp: Rect,
    /// φ at the current time t, in the exact case.
    basis: Vec<f64>,
    /// Φ for the full step and for the last, shorter one.
    phi: Dense,
    phi_h: f64,
    x: Vec<f64>,
    x_prev: Vec<f64>,
    dx: Vec<f64>,
    dx_prev: Vec<f64>,
    g: Vec<f64>,
    g_next: Vec<f64>,
    s: Vec<f64>,
    s_next: Vec<f64>,
    /// The fixed-size step, for a small system with the exact basis.
    fixed: Option<Box<dyn FixedStep>>,
    stats: Stats,
}

impl Exact {
    /// The exact stepper; its step is `dt`, or the output step.
    pub fn new() -> Self {
        Self::default()
    }

    /// How the input was represented (after `start`).
    pub fn hold(&self) -> Option<&Hold> {
        self.hold.as_ref()
    }

    /// The length of the augmented state the fixed-size step carries (states and the basis
    /// functions that force them, before padding), when the last `start` took that step.
    pub fn fixed_size(&self) -> Option<usize> {
        self.fixed.as_ref().map(|f| f.len())
    }

    /// Φ for step h.
    fn discretise(&mut self, h: f64) -> Result<(), SolveError> {
        // Invariant: `start` sets `lti` before `discretise` or `derivative` can run.
        let lti = self.lti.as_ref().expect("started");
        let d = lti.a.n();
        let m = lti.b.cols;
        let generator = match &self.hold {
            Some(Hold::Exact(w)) => {
                let nb = 2 + 2 * w.len();
                let bp = &self.bp;
                let mut g = Dense::zeros(d + nb);
                for i in 0..d {
                    for j in 0..d {
                        g[(i, j)] = lti.a[(i, j)] * h;
                    }
                    for j in 0..nb {
                        g[(i, d + j)] = bp.get(i, j) * h;
                    }
                }
                g[(d + 1, d)] = h; // t' = 1
                for (j, &wj) in w.iter().enumerate() {
                    let (s, c) = (d + 2 + 2 * j, d + 3 + 2 * j);
                    g[(s, c)] = wj * h;
                    g[(c, s)] = -wj * h;
                }
                g
            }
            _ => {
                let mut g = Dense::zeros(d + 2 * m);
                for i in 0..d {
                    for j in 0..d {
                        g[(i, j)] = lti.a[(i, j)] * h;
                    }
                    for j in 0..m {
                        g[(i, d + j)] = lti.b.get(i, j) * h;
                    }
                }
                for j in 0..m {
                    g[(d + j, d + m + j)] = 1.0; // scaled so that E13 multiplies (g₁ − g₀)
                }
                g
            }
        };
        let checked = expm_checked(&generator).map_err(|e| SolveError::Singular {
            t: self.t,
            what: "the Padé denominator of the matrix exponential".into(),
            detail: e.to_string(),
            fix: String::new(),
        })?;
        if checked.discrepancy.is_nan() || checked.discrepancy > EXPM_TRUST {
            return Err(SolveError::Inaccurate {
                method: "exact",
                t: self.t,
                detail: format!(
                    "the matrix exponential of one {h} s step and the cube of the exponential of a third of it disagree by {} (a trustworthy result agrees to about 1e-12): its rounding would swamp the answer",
                    sulky_expr::shortest(checked.discrepancy)
                ),
                fix: "take a shorter step (`dt`), or integrate with rodas4".into(),
            });
        }
        self.phi = checked.value;
        self.phi_h = h;
        if let Some(fixed) = self.fixed.as_mut() {
            fixed.set_phi(&self.phi);
        }
        self.stats.factorisations += 1;
        Ok(())
    }

    /// x' = A x + B g(t) into `self.dx`, for the dense output: with the exact basis from φ(t)
    /// (then in `self.basis`, for the next step's start); with a first-order hold from g(t),
    /// read into `self.g` (the next step's start).
    fn derivative(&mut self, sys: &mut dyn System, t: f64) -> Result<(), SolveError> {
        // Invariant: as in `discretise`.
        let lti = self.lti.as_ref().expect("started");
        lti.a.mul_vec(&self.x, &mut self.dx);
        match &self.hold {
            Some(Hold::Exact(w)) => {
                sulky_system::harmonic::basis(w, t, &mut self.basis);
                for (i, d) in self.dx.iter_mut().enumerate() {
                    *d += dot(self.bp.row(i), &self.basis);
                }
            }
            _ => {
                sys.lti_input(t, &mut self.g)
                    .map_err(|e| SolveError::evaluation(t, e))?;
                for (i, d) in self.dx.iter_mut().enumerate() {
                    *d += dot(lti.b.row(i), &self.g);
                }
            }
        }
        self.stats.rhs_evaluations += 1;
        Ok(())
    }

    /// One step to `t_new` in the fixed-size form, s ← Φ s with the system not read, when the
    /// stepper has it (false, changing nothing, otherwise). Φ must be the step's.
    fn fixed_step(&mut self, t_new: f64, t_end: f64) -> bool {
        let (Some(fixed), Some(Hold::Exact(w))) = (self.fixed.as_mut(), &self.hold) else {
            return false;
        };
        self.k += 1;
        let fresh = exact_fixed::fresh(self.k, t_new, t_end);
        if fresh {
            sulky_system::harmonic::basis(w, t_new, &mut self.basis);
        }
        fixed.step(fresh.then_some(self.basis.as_slice()));
        self.t_prev = self.t;
        self.t = t_new;
        self.stats.steps += 1;
        true
    }

    /// B·P and the frequencies from the system's symbolic split of its forcing, when it has
    /// one: the columns are the state equation's coefficients of 1, t, sin ω_j t, cos ω_j t.
    fn split_basis(sys: &mut dyn System, d: usize) -> Option<(Vec<f64>, Rect)> {
        let rhs = sys.linear_rhs(d).filter(|r| r.dim() == d)?;
        let w: Vec<f64> = rhs.waves.iter().map(|w| w.rate).collect();
        let mut bp = Rect::zeros(d, 2 + 2 * w.len());
        for i in 0..d {
            bp.set(i, 0, rhs.constant[i]);
            bp.set(i, 1, rhs.slope[i]);
            for (j, wave) in rhs.waves.iter().enumerate() {
                bp.set(i, 2 + 2 * j, wave.on_sin[i]);
                bp.set(i, 3 + 2 * j, wave.on_cos[i]);
            }
        }
        Some((w, bp))
    }
}

impl Stepper for Exact {
    fn name(&self) -> &'static str {
        "exact"
    }

    fn start(
        &mut self,
        sys: &mut dyn System,
        y0: &[f64],
        options: &Options,
    ) -> Result<(), SolveError> {
        // The exponential is dense: about ten d×d matrices (Padé terms, squarings, the
        // augmented input block). Refused before any of them exists when they would not fit.
        let d = sys.dim() as u64;
        let bytes = 10 * d * d * 8;
        if bytes > crate::MEMORY_BUDGET {
            return Err(SolveError::Unsupported(format!(
                "exact needs about {} for the dense matrix exponential of {d} states, above the {} budget; integrate this model with newmark (`dt`), which works on its sparse M, C and K, or dopri5",
                crate::plan::bytes_text(bytes),
                crate::plan::bytes_text(crate::MEMORY_BUDGET)
            )));
        }
        let lti = sys.lti().ok_or_else(|| {
            SolveError::Unsupported(
                "exact needs a linear model with a constant mass matrix (and no massless coordinate left as an algebraic equation); use dopri5 or rodas4".into(),
            )
        })?;
        self.h = match (options.dt, options.output) {
            (Some(h), _) => h,
            (None, Output::Every(s)) => s,
            _ => (options.t_end - options.t0) / 1000.0,
        };
        let d = lti.a.n();
        let m = lti.b.cols;
        self.stats = Stats::default();
        self.hold = None;
        if let Some((w, bp)) = Self::split_basis(sys, d) {
            self.bp = bp;
            self.hold = Some(Hold::Exact(w));
        }
        let w = lti.frequencies.clone();
        let fitted = if self.hold.is_some() {
            None
        } else {
            sulky_system::harmonic::fit(
                sys,
                &w,
                m,
                options.t0,
                options.t_end,
                &mut self.stats.rhs_evaluations,
            )?
        };
        // The fit must also hold at every time the first-order hold would sample, or a short
        // pulse between its sample times would vanish.
        let fitted = match fitted {
            Some(h)
                if sulky_system::harmonic::matches_on_grid(
                    &h,
                    sys,
                    options.t0,
                    options.t_end,
                    self.h,
                    &mut self.stats.rhs_evaluations,
                )? =>
            {
                Some(h)
            }
            _ => None,
        };
        if self.hold.is_none() {
            self.hold = Some(match fitted {
                Some(h) => {
                    self.bp = lti.b.mul(&h.coefficients);
                    Hold::Exact(w)
                }
                None => Hold::FirstOrder,
            });
        }
        self.lti = Some(lti);
        self.t0 = options.t0;
        self.k = 0;
        self.t = options.t0;
        self.t_prev = options.t0;
        self.x = y0.to_vec();
        self.x_prev = y0.to_vec();
        self.dx = vec![0.0; d];
        self.dx_prev = vec![0.0; d];
        self.g = vec![0.0; m];
        self.g_next = vec![0.0; m];
        self.basis = vec![0.0; self.bp.cols];
        self.fixed = None;
        self.discretise(self.h)?;
        self.s = vec![0.0; self.phi.n()];
        self.s_next = vec![0.0; self.phi.n()];
        self.derivative(sys, self.t)?;
        if let (Some(Hold::Exact(_)), Some(lti)) = (&self.hold, &self.lti) {
            self.fixed = exact_fixed::new(&lti.a, &self.bp);
            if let Some(fixed) = self.fixed.as_mut() {
                fixed.set_phi(&self.phi);
                fixed.set_state(&self.x, &self.basis);
            }
        }
        Ok(())
    }

    fn step(&mut self, sys: &mut dyn System, t_end: f64) -> Result<(), SolveError> {
        let t = self.t;
        // Interior steps are exactly h (the grid times differ from t + h by rounding only), so
        // Φ is computed once, and again only for a shorter last step.
        let (t_new, h) = crate::solve::next_grid_time(self.t0, self.h, self.k, t, t_end);
        if h.to_bits() != self.phi_h.to_bits() {
            self.discretise(h)?;
        }
        if self.fixed_step(t_new, t_end) {
            return Ok(());
        }
        let d = self.x.len();
        self.s[..d].copy_from_slice(&self.x);
        match &self.hold {
            // φ(t), from the last derivative.
            Some(Hold::Exact(_)) => self.s[d..].copy_from_slice(&self.basis),
            _ => {
                let m = self.g.len();
                sys.lti_input(t_new, &mut self.g_next)
                    .map_err(|e| SolveError::evaluation(t_new, e))?;
                self.stats.rhs_evaluations += 1;
                for j in 0..m {
                    self.s[d + j] = self.g[j];
                    self.s[d + m + j] = self.g_next[j] - self.g[j];
                }
            }
        }
        self.phi.mul_vec(&self.s, &mut self.s_next);
        self.x_prev.copy_from_slice(&self.x);
        self.dx_prev.copy_from_slice(&self.dx);
        self.x.copy_from_slice(&self.s_next[..d]);
        self.t_prev = t;
        self.t = t_new;
        self.k += 1;
        self.derivative(sys, t_new)?;
        self.stats.steps += 1;
        Ok(())
    }

    fn steps_into(&mut self, t_end: f64, limit: u64, sol: &mut Solution) -> u64 {
        let (Some(fixed), Some(Hold::Exact(w))) = (self.fixed.as_mut(), &self.hold) else {
            return 0;
        };
        // Φ is the grid step's (not yet the last, shorter one's).
        if self.phi_h.to_bits() != self.h.to_bits() {
            return 0;
        }
        // Room for the rows still to come, so that they are written without copying the
        // rows before them as the output grows (up to a million rows at a time).
        let rows = ((t_end - self.t) / self.h).ceil().min(ROWS_RESERVED) as usize;
        sol.t.reserve(rows);
        sol.y.reserve(rows * fixed.x().len());
        let mut run = exact_fixed::Run {
            t0: self.t0,
            h: self.h,
            t_end,
            k: self.k,
            t: self.t,
            t_prev: self.t_prev,
            w,
            basis: &mut self.basis,
            times: &mut sol.t,
            states: &mut sol.y,
        };
        let taken = fixed.steps_into(&mut run, limit);
        (self.k, self.t, self.t_prev) = (run.k, run.t, run.t_prev);
        self.stats.steps += taken;
        taken
    }

    fn t(&self) -> f64 {
        self.t
    }

    fn t_prev(&self) -> f64 {
        self.t_prev
    }

    fn y(&self) -> &[f64] {
        match &self.fixed {
            Some(fixed) => fixed.x(),
            None => &self.x,
        }
    }

    fn interpolate(&self, t: f64, out: &mut [f64]) {
        if t.to_bits() == self.t.to_bits() {
            // A grid time at the step's end (the usual output): the state itself.
            out.copy_from_slice(self.y());
            return;
        }
        if let Some(fixed) = &self.fixed {
            fixed.interpolate(self.t_prev, self.t, t, out);
            return;
        }
        hermite(
            self.t_prev,
            self.t,
            &self.x_prev,
            &self.dx_prev,
            &self.x,
            &self.dx,
            t,
            out,
        );
    }

    fn stats(&self) -> Stats {
        self.stats
    }

    fn notes(&self) -> Vec<String> {
        let h = self.h;
        match &self.hold {
            Some(Hold::Exact(w)) if w.is_empty() => vec![format!(
                "exact discretisation (matrix exponential, step {h} s): the forcing is constant or linear in t, represented exactly"
            )],
            Some(Hold::Exact(w)) => vec![format!(
                "exact discretisation (matrix exponential, step {h} s): the forcing's sinusoids (ω = {} rad/s) are states of the exponential, so the result is exact at any step",
                w.iter()
                    .map(|w| format!("{w:.6}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )],
            Some(Hold::FirstOrder) => vec![format!(
                "exact discretisation with a first-order hold (step {h} s): the forcing is not a combination of 1, t and sinusoids, so it is taken as piecewise linear between steps (error O(h²) in the forcing only)"
            )],
            None => Vec::new(),
        }
    }
}
