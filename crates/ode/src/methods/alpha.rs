//! The generalised-α family for second-order systems r(t, q, q', q'') = 0, fixed step, of which
//! Newmark-β ([`crate::newmark`]), HHT-α ([`crate::hht`]) and Chung–Hulbert generalised-α
//! ([`crate::generalized_alpha`]) are parameter choices.
//!
//! With the Newmark updates
//!
//! ```text
//! q₁ = q₀ + h v₀ + h² ((½ − β) a₀ + β a₁)        v₁ = v₀ + h ((1 − γ) a₀ + γ a₁)
//! ```
//!
//! the unknown a₁ solves r(t₀ + (1 − α_f) h, q_{α_f}, v_{α_f}, a_{α_m}) = 0, where
//! x_α = (1 − α) x₁ + α x₀ (J. Chung and G. M. Hulbert, J. Appl. Mech. 60, 1993). Newton's
//! method on a₁ uses the symbolic tangents:
//!
//! ```text
//! ∂r/∂a₁ = (1 − α_m) M + (1 − α_f) γ h C + (1 − α_f) β h² K.
//! ```
//!
//! For a linear model that matrix is constant: it is factorised once (again only if the last
//! step is shorter) and one solve per step is exact. A nonlinear step that does not converge in
//! ten iterations is retried with half the step, down to 1/1024 of it, before reporting Newton
//! divergence. A singular M is allowed when the Newton matrix is not (massless coordinates):
//! their initial accelerations are taken as zero.

use crate::error::SolveError;
use crate::rk4::hermite;
use crate::solve::{Options, Stepper};
use crate::stats::Stats;
use sulky_system::factor::Factor;
use sulky_system::sparse::Sparse;
use sulky_system::{SecondOrder, System};

/// The four parameters of the family.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlphaParameters {
    /// α_m, the weight of a₀ in the inertia term.
    pub alpha_m: f64,
    /// α_f, the weight of the old state in the internal and external forces.
    pub alpha_f: f64,
    /// Newmark's β.
    pub beta: f64,
    /// Newmark's γ.
    pub gamma: f64,
}

/// A method of the family.
#[derive(Debug)]
pub struct AlphaMethod {
    name: &'static str,
    p: AlphaParameters,
    h: f64,
    t0: f64,
    /// Grid steps completed (halved steps in between do not count).
    grid: u64,
    rtol: f64,
    atol: f64,
    t: f64,
    t_prev: f64,
    n: usize,
    /// [q, v] now and at the start of the last step, and the accelerations.
    y: Vec<f64>,
    y_prev: Vec<f64>,
    a: Vec<f64>,
    a_prev: Vec<f64>,
    dy: Vec<f64>,
    dy_prev: Vec<f64>,
    // Workspace.
    q1: Vec<f64>,
    v1: Vec<f64>,
    qa: Vec<f64>,
    va: Vec<f64>,
    aa: Vec<f64>,
    r: Vec<f64>,
    /// The tangents and the iteration matrix, all on the system's one pattern.
    m: Sparse,
    c: Sparse,
    k: Sparse,
    jac: Sparse,
    lu: Factor,
    /// The step the factorisation was made for (linear models).
    factored_for: f64,
    stats: Stats,
}

impl AlphaMethod {
    /// A method of the family with these parameters and this name.
    pub fn with_parameters(name: &'static str, p: AlphaParameters) -> Self {
        AlphaMethod {
            name,
            p,
            h: 0.0,
            t0: 0.0,
            grid: 0,
            rtol: 0.0,
            atol: 0.0,
            t: 0.0,
            t_prev: 0.0,
            n: 0,
            y: Vec::new(),
            y_prev: Vec::new(),
            a: Vec::new(),
            a_prev: Vec::new(),
            dy: Vec::new(),
            dy_prev: Vec::new(),
            q1: Vec::new(),
            v1: Vec::new(),
            qa: Vec::new(),
            va: Vec::new(),
            aa: Vec::new(),
            r: Vec::new(),
            m: Sparse::default(),
            c: Sparse::default(),
            k: Sparse::default(),
            jac: Sparse::default(),
            lu: Factor::new(),
            factored_for: f64::NAN,
            stats: Stats::default(),
        }
    }

    /// The parameters.
    pub fn parameters(&self) -> AlphaParameters {
        self.p
    }

    fn so<'a>(&self, sys: &'a mut dyn System) -> Result<&'a mut dyn SecondOrder, SolveError> {
        sys.second_order().ok_or_else(|| {
            SolveError::Unsupported(format!(
                "{} integrates mechanical models (M q'' + ... = F); this problem is first-order only",
                self.name
            ))
        })
    }

    /// Initial accelerations from M a₀ = −r(t₀, q₀, v₀, 0), with massless rows (zero rows and
    /// columns of M) taken as a₀ = 0.
    fn initial_acceleration(&mut self, so: &mut dyn SecondOrder) -> Result<(), SolveError> {
        let n = self.n;
        let t = self.t;
        let (q, v) = self.y.split_at(n);
        self.q1.fill(0.0);
        so.residual(t, q, v, &self.q1, &mut self.r)
            .map_err(|e| SolveError::evaluation(t, e))?;
        so.tangent(t, q, v, &self.q1, &mut self.m, &mut self.c, &mut self.k)
            .map_err(|e| SolveError::evaluation(t, e))?;
        self.stats.rhs_evaluations += 1;
        self.stats.jacobian_evaluations += 1;
        let mut has_mass = vec![false; n];
        for (i, j, v) in self.m.entries() {
            if v != 0.0 {
                has_mass[i] = true;
                has_mass[j] = true;
            }
        }
        let massive: Vec<usize> = (0..n).filter(|&i| has_mass[i]).collect();
        let massless: Vec<usize> = (0..n).filter(|&i| !has_mass[i]).collect();
        if !massless.is_empty() {
            self.consistent_massless(so, &massless)?;
        }
        let (q, v) = self.y.split_at(n);
        so.residual(t, q, v, &self.q1, &mut self.r)
            .map_err(|e| SolveError::evaluation(t, e))?;
        let mut rhs: Vec<f64> = massive.iter().map(|&i| -self.r[i]).collect();
        let mut lu = Factor::new();
        lu.factor(&self.m.submatrix(&massive))
            .map_err(|e| SolveError::Singular {
                t,
                what: "the mass matrix M (on the coordinates that carry mass)".into(),
                detail: e.to_string(),
                fix: String::new(),
            })?;
        self.stats.factorisations += 1;
        lu.solve(&mut rhs);
        self.a.fill(0.0);
        for (ia, &i) in massive.iter().enumerate() {
            self.a[i] = rhs[ia];
        }
        Ok(())
    }

    /// Makes the start values of the massless coordinates consistent with their equations,
    /// which have no inertia term and so constrain the state: a massless coordinate with a
    /// damper is a first-order state whose rate its equation fixes (Newton on q_b' with its
    /// block of C); one without is fixed in position (Newton on q_b with K). A model's start
    /// values for them need not be consistent.
    fn consistent_massless(
        &mut self,
        so: &mut dyn SecondOrder,
        massless: &[usize],
    ) -> Result<(), SolveError> {
        let n = self.n;
        let t = self.t;
        let nb = massless.len();
        let mut lu = Factor::new();
        let mut rhs = vec![0.0; nb];
        let mut damped = vec![false; nb];
        // Each massless column from C (a damper: its rate is the unknown) or K (its position).
        let mut jac = Sparse::default();
        for iteration in 0..20 {
            let (q, v) = self.y.split_at(n);
            so.residual(t, q, v, &self.q1, &mut self.r)
                .map_err(|e| SolveError::evaluation(t, e))?;
            so.tangent(t, q, v, &self.q1, &mut self.m, &mut self.c, &mut self.k)
                .map_err(|e| SolveError::evaluation(t, e))?;
            self.stats.rhs_evaluations += 1;
            self.stats.jacobian_evaluations += 1;
            if iteration == 0 {
                let mut in_c = vec![false; n];
                for (_, j, v) in self.c.entries() {
                    in_c[j] |= v != 0.0;
                }
                for (b, &j) in massless.iter().enumerate() {
                    damped[b] = in_c[j];
                }
            }
            let (cb, kb) = (self.c.submatrix(massless), self.k.submatrix(massless));
            if iteration == 0 {
                jac = Sparse::union(nb, &[&cb, &kb]);
            }
            jac.fill_zero();
            for (from, which) in [(&cb, true), (&kb, false)] {
                for (a, b, v) in from.entries() {
                    if damped[b] == which {
                        jac[(a, b)] = v;
                    }
                }
            }
            for (a, &i) in massless.iter().enumerate() {
                rhs[a] = -self.r[i];
            }
            if lu.factor(&jac).is_err() {
                // Their start values stand; the first step's Newton iteration takes over.
                return Ok(());
            }
            self.stats.factorisations += 1;
            lu.solve(&mut rhs);
            let mut size: f64 = 0.0;
            for (b, &j) in massless.iter().enumerate() {
                let slot = if damped[b] { n + j } else { j };
                self.y[slot] += rhs[b];
                size = size.max(rhs[b].abs() / (self.atol + self.rtol * self.y[slot].abs()));
            }
            if size <= 1e-3 {
                return Ok(());
            }
        }
        Ok(())
    }

    /// J = (1 − α_m) M + (1 − α_f) γ h C + (1 − α_f) β h² K, factored.
    fn factor(&mut self, h: f64, t: f64) -> Result<(), SolveError> {
        let p = self.p;
        let (cm, cc, ck) = (
            1.0 - p.alpha_m,
            (1.0 - p.alpha_f) * p.gamma * h,
            (1.0 - p.alpha_f) * p.beta * h * h,
        );
        for (((j, m), c), k) in self
            .jac
            .values_mut()
            .iter_mut()
            .zip(self.m.values())
            .zip(self.c.values())
            .zip(self.k.values())
        {
            *j = cm * m + cc * c + ck * k;
        }
        self.lu
            .factor(&self.jac)
            .map_err(|e| SolveError::Singular {
                t,
                what: format!("the {} iteration matrix", self.name),
                detail: e.to_string(),
                fix: " (a coordinate with no mass, damping or stiffness has no equation to solve)"
                    .into(),
            })?;
        self.stats.factorisations += 1;
        Ok(())
    }

    /// q₁, v₁ and the α-point state for the current guess of a₁ (in `self.aa` on entry).
    fn stage(&mut self, h: f64, a1: &[f64]) {
        let p = self.p;
        let n = self.n;
        let (q0, v0) = self.y.split_at(n);
        for i in 0..n {
            self.q1[i] = q0[i] + h * v0[i] + h * h * ((0.5 - p.beta) * self.a[i] + p.beta * a1[i]);
            self.v1[i] = v0[i] + h * ((1.0 - p.gamma) * self.a[i] + p.gamma * a1[i]);
            self.qa[i] = (1.0 - p.alpha_f) * self.q1[i] + p.alpha_f * q0[i];
            self.va[i] = (1.0 - p.alpha_f) * self.v1[i] + p.alpha_f * v0[i];
            self.aa[i] = (1.0 - p.alpha_m) * a1[i] + p.alpha_m * self.a[i];
        }
    }

    /// One attempt at a step of size h; Ok(false) when Newton did not converge.
    fn attempt(&mut self, so: &mut dyn SecondOrder, h: f64) -> Result<bool, SolveError> {
        let n = self.n;
        let t = self.t;
        let ta = t + (1.0 - self.p.alpha_f) * h;
        let linear = so.is_linear();
        if linear && h.to_bits() != self.factored_for.to_bits() {
            self.factor(h, t)?;
            self.factored_for = h;
        }
        let mut a1 = std::mem::take(&mut self.dy);
        a1.truncate(0);
        a1.extend_from_slice(&self.a);
        let mut converged = false;
        for iteration in 0..10u32 {
            self.stage(h, &a1);
            so.residual(ta, &self.qa, &self.va, &self.aa, &mut self.r)
                .map_err(|e| SolveError::evaluation(ta, e))?;
            self.stats.rhs_evaluations += 1;
            if !linear {
                so.tangent(
                    ta,
                    &self.qa,
                    &self.va,
                    &self.aa,
                    &mut self.m,
                    &mut self.c,
                    &mut self.k,
                )
                .map_err(|e| SolveError::evaluation(ta, e))?;
                self.stats.jacobian_evaluations += 1;
                if let Err(e) = self.factor(h, t) {
                    if iteration == 0 {
                        return Err(e);
                    }
                    break;
                }
            }
            self.stats.newton_iterations += 1;
            for i in 0..n {
                self.r[i] = -self.r[i];
            }
            self.lu.solve(&mut self.r);
            let mut size: f64 = 0.0;
            for i in 0..n {
                a1[i] += self.r[i];
                let dq = self.p.beta * h * h * self.r[i];
                let w = dq.abs() / (self.atol + self.rtol * self.q1[i].abs());
                size = size.max(w);
            }
            if linear || size <= 1e-3 {
                converged = size.is_finite();
                break;
            }
            if !size.is_finite() {
                break;
            }
        }
        if converged {
            self.stage(h, &a1);
        }
        self.dy = a1;
        Ok(converged)
    }
}

impl Stepper for AlphaMethod {
    fn name(&self) -> &'static str {
        self.name
    }

    fn start(
        &mut self,
        sys: &mut dyn System,
        y0: &[f64],
        options: &Options,
    ) -> Result<(), SolveError> {
        self.h = options.dt.ok_or_else(|| {
            SolveError::Unsupported(format!("{} is a fixed-step method: give `dt`", self.name))
        })?;
        self.rtol = options.rtol;
        self.atol = options.atol;
        let so = self.so(sys)?;
        let n = so.n();
        if y0.len() != 2 * n {
            return Err(SolveError::Unsupported(format!(
                "{} needs the state [q, q'] of {n} coordinates",
                self.name
            )));
        }
        self.n = n;
        self.t0 = options.t0;
        self.grid = 0;
        self.t = options.t0;
        self.t_prev = options.t0;
        self.y = y0.to_vec();
        self.y_prev = y0.to_vec();
        for v in [
            &mut self.a,
            &mut self.a_prev,
            &mut self.q1,
            &mut self.v1,
            &mut self.qa,
            &mut self.va,
            &mut self.aa,
            &mut self.r,
        ] {
            *v = vec![0.0; n];
        }
        self.dy = vec![0.0; n];
        self.dy_prev = vec![0.0; 2 * n];
        let pattern = so.pattern();
        if pattern.n() != n {
            return Err(SolveError::Unsupported(format!(
                "the tangents are {0}×{0} for {n} coordinates",
                pattern.n()
            )));
        }
        self.m = pattern.clone();
        self.c = pattern.clone();
        self.k = pattern.clone();
        self.jac = pattern;
        self.lu = Factor::new();
        self.factored_for = f64::NAN;
        self.stats = Stats::default();
        // Invariant: `start` refused a system without a second-order form before this point.
        let so = sys.second_order().expect("checked above");
        self.initial_acceleration(so)?;
        Ok(())
    }

    fn step(&mut self, sys: &mut dyn System, t_end: f64) -> Result<(), SolveError> {
        let so = self.so(sys)?;
        let t = self.t;
        let (t_grid, full) = crate::solve::next_grid_time(self.t0, self.h, self.grid, t, t_end);
        let mut h = full;
        for attempt in 0..=10 {
            if self.attempt(so, h)? {
                let n = self.n;
                self.y_prev.copy_from_slice(&self.y);
                self.a_prev.copy_from_slice(&self.a);
                self.y[..n].copy_from_slice(&self.q1);
                self.y[n..].copy_from_slice(&self.v1);
                self.a.copy_from_slice(&self.dy);
                self.t_prev = t;
                // A halved step leaves the grid; the next step returns to it.
                if attempt == 0 {
                    self.t = t_grid;
                    self.grid += 1;
                } else {
                    self.t = t + h;
                }
                self.stats.steps += 1;
                return Ok(());
            }
            self.stats.rejected += 1;
            h *= 0.5;
        }
        let n = self.n;
        let worst = (0..n)
            .max_by(|&i, &j| self.r[i].abs().total_cmp(&self.r[j].abs()))
            .unwrap_or(0);
        Err(SolveError::NewtonDivergence {
            t,
            h,
            iterations: 10,
            component: so.label(worst),
        })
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
        // Hermite on q with v as slope, and on v with a as slope.
        let n = self.n;
        let (q0, v0) = self.y_prev.split_at(n);
        let (q1, v1) = self.y.split_at(n);
        let (oq, ov) = out.split_at_mut(n);
        hermite(self.t_prev, self.t, q0, v0, q1, v1, t, oq);
        hermite(self.t_prev, self.t, v0, &self.a_prev, v1, &self.a, t, ov);
    }

    fn stats(&self) -> Stats {
        self.stats
    }
}
