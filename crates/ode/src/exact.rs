//! Exact discretisation of a linear time-invariant system x' = A x + B g(t) by the matrix
//! exponential, so the step only sets the output grid.
//!
//! When g(t) is a combination of 1, t and sin/cos of the frequencies found in the model's
//! input definitions (checked by a least-squares fit that must reproduce g at independent
//! sample points to 1e-10 relative), those basis functions φ(t) become states with their own
//! generator Ω (φ' = Ω φ), and one exponential of the augmented generator
//!
//! ```text
//! 𝒜 = [A  B·P]    (P: the fitted coefficients, g = P φ)
//!     [0   Ω ]
//! ```
//!
//! advances x exactly: x_{k+1} = Φ_xx x_k + Φ_xφ φ(t_k), with φ(t_k) set from t_k each step so
//! the basis never drifts. Otherwise a first-order hold is used (exact when g is piecewise
//! linear between output points), from the exponential of [[A, B, 0], [0, 0, I], [0, 0, 0]]·h.
//! Dense output between steps is cubic Hermite with x' = A x + B g.

use crate::error::SolveError;
use crate::expm::expm;
use crate::linalg::{Dense, Rect, dot};
use crate::mechanical::Lti;
use crate::rk4::hermite;
use crate::solve::{Options, Output, Stepper};
use crate::stats::Stats;
use crate::system::System;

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
    /// The fitted coefficients P (inputs × basis) in the exact case.
    p: Rect,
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
    stats: Stats,
}

impl Exact {
    /// The exact stepper; its step is `--dt`, or the output step.
    pub fn new() -> Self {
        Self::default()
    }

    /// How the input was represented (after `start`).
    pub fn hold(&self) -> Option<&Hold> {
        self.hold.as_ref()
    }

    /// Φ for step h.
    fn discretise(&mut self, h: f64) -> Result<(), SolveError> {
        let lti = self.lti.as_ref().expect("started");
        let d = lti.a.n();
        let m = lti.b.cols;
        let generator = match &self.hold {
            Some(Hold::Exact(w)) => {
                let nb = 2 + 2 * w.len();
                let bp = lti.b.mul(&self.p);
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
        self.phi = expm(&generator).map_err(|e| SolveError::Singular {
            t: self.t,
            what: "the Padé denominator of the matrix exponential".into(),
            detail: e.to_string(),
            fix: String::new(),
        })?;
        self.phi_h = h;
        self.stats.factorisations += 1;
        Ok(())
    }

    /// g(t) into `self.g` and x' = A x + B g into `self.dx`, for the dense output (and, with a
    /// first-order hold, for the next step's start).
    fn derivative(&mut self, sys: &mut dyn System, t: f64) -> Result<(), SolveError> {
        let lti = self.lti.as_ref().expect("started");
        sys.lti_input(t, &mut self.g)
            .map_err(|e| SolveError::evaluation(t, e))?;
        lti.a.mul_vec(&self.x, &mut self.dx);
        for (i, d) in self.dx.iter_mut().enumerate() {
            *d += dot(lti.b.row(i), &self.g);
        }
        self.stats.rhs_evaluations += 1;
        Ok(())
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
        let w = lti.frequencies.clone();
        let fitted = crate::harmonic::fit(
            sys,
            &w,
            m,
            options.t0,
            options.t_end,
            &mut self.stats.rhs_evaluations,
        )?;
        // The fit must also hold at every time the first-order hold would sample, or a short
        // pulse between its sample times would vanish.
        let fitted = match fitted {
            Some(h)
                if crate::harmonic::matches_on_grid(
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
        self.hold = Some(match fitted {
            Some(h) => {
                self.p = h.coefficients;
                Hold::Exact(w)
            }
            None => Hold::FirstOrder,
        });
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
        self.discretise(self.h)?;
        self.s = vec![0.0; self.phi.n()];
        self.s_next = vec![0.0; self.phi.n()];
        self.derivative(sys, self.t)?;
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
        let d = self.x.len();
        self.s[..d].copy_from_slice(&self.x);
        match &self.hold {
            Some(Hold::Exact(w)) => crate::harmonic::basis(w, t, &mut self.s[d..]),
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

    fn t(&self) -> f64 {
        self.t
    }

    fn t_prev(&self) -> f64 {
        self.t_prev
    }

    fn y(&self) -> &[f64] {
        &self.x
    }

    fn interpolate(&self, t: f64, out: &mut [f64]) {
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
