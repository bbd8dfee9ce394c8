//! Massless coordinates of a linear model: how the first-order form is reduced ([`Mode`]) and
//! how a reduced state is expanded back to every coordinate.
//!
//! A coordinate with no mass (a zero row and column of M, as the thesis's horse attachment) has
//! no acceleration of its own. When it carries only springs it is condensed statically,
//! q_b = S·q_a + P·F(t), leaving y = [q_a, q_a']; when its damping block C_bb is invertible it
//! becomes a first-order state, q_b' = S·[q_a, q_a', q_b] + P·F(t), y = [q_a, q_a', q_b].
//! Anything else singular is left to the descriptor form E·y' = f. [`Mechanical::expand`]
//! rebuilds [q, q'] from a reduced state, with P·F(t) (and its rate, for a condensed
//! coordinate's q_b') in closed form when the forcing splits into sinusoids ([`SplitTerm`]).

use crate::error::EvalError;
use crate::factor::DENSE_LIMIT;
use crate::linalg::{Dense, Lu, Rect};
use crate::linear_rhs::Wave;
use crate::rows::Rows;
use crate::sparse::Sparse;

use super::{Lti, Mechanical};

/// How the first-order form was built.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Mode {
    /// y = [q, q'], M nonsingular.
    Ordinary,
    /// Massless coordinates eliminated or made first-order (linear models).
    Reduced(Box<Reduction>),
    /// E·y' = f with E = diag(I, M) (constant, singular M).
    Descriptor(Sparse),
}

#[derive(Clone, Debug, PartialEq)]
pub(super) struct Reduction {
    /// Coordinates with mass, and the massless ones.
    pub(super) massive: Vec<usize>,
    pub(super) massless: Vec<usize>,
    /// Whether the massless coordinates are first-order states (dampers) rather than condensed.
    pub(super) first_order: bool,
    pub(super) lti: Lti,
    /// The nonzero entries of A and B, for the right-hand side.
    pub(super) a_rows: Rows,
    pub(super) b_rows: Rows,
    /// Condensed: q_b = S·q_a + P·F. First-order: v_b = S·[q_a, v_a, q_b] + P·F.
    pub(super) s: Rect,
    pub(super) p: Rect,
    /// P·F(t) from the forcing's split, when it has one (set with the parameters).
    pub(super) pf: Option<SplitTerm>,
}

/// A term c + d·t + Σ_r (s_r·sin(ω_r·t) + k_r·cos(ω_r·t)) with vector coefficients, a matrix
/// times the forcing F = −f from its split: B·F(t) for the fixed-size linear form
/// (`System::linear_rhs`), and P·F(t) of a reduction for [`Mechanical::expand`], evaluated and
/// differentiated there in closed form instead of through the forcing (and, for the rate of a
/// condensed coordinate, instead of central differences).
#[derive(Clone, Debug, PartialEq)]
pub(super) struct SplitTerm {
    pub(super) constant: Vec<f64>,
    pub(super) slope: Vec<f64>,
    pub(super) waves: Vec<Wave>,
}

impl SplitTerm {
    /// m·F for F = −f, f = c + d·t + Σ (s sin + k cos) by the residual's rows.
    pub(super) fn new(m: &Rect, (c, d, waves): (Vec<f64>, Vec<f64>, Vec<Wave>)) -> SplitTerm {
        let map = |v: &[f64]| {
            let mut out = vec![0.0; m.rows];
            m.mul_vec(v, &mut out);
            for x in &mut out {
                *x = -*x;
            }
            out
        };
        SplitTerm {
            constant: map(&c),
            slope: map(&d),
            waves: waves
                .iter()
                .map(|w| Wave {
                    rate: w.rate,
                    on_sin: map(&w.on_sin),
                    on_cos: map(&w.on_cos),
                })
                .collect(),
        }
    }

    /// The term at t.
    fn value(&self, t: f64, out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.constant[i] + self.slope[i] * t;
        }
        for w in &self.waves {
            let (sin, cos) = (w.rate * t).sin_cos();
            for (i, o) in out.iter_mut().enumerate() {
                *o += w.on_sin[i] * sin + w.on_cos[i] * cos;
            }
        }
    }

    /// Its derivative in t.
    fn rate(&self, t: f64, out: &mut [f64]) {
        out.copy_from_slice(&self.slope);
        for w in &self.waves {
            let (sin, cos) = (w.rate * t).sin_cos();
            for (i, o) in out.iter_mut().enumerate() {
                *o += w.rate * (w.on_sin[i] * cos - w.on_cos[i] * sin);
            }
        }
    }
}

/// Buffers of [`Mechanical::expand`]: the forcing (at t and t ± dt) and the two parts of the
/// massless coordinates' values.
#[derive(Clone, Debug, Default)]
pub(super) struct ExpandWork {
    f: Vec<f64>,
    fp: Vec<f64>,
    fm: Vec<f64>,
    b: Vec<f64>,
    pf: Vec<f64>,
}

impl Mechanical {
    /// The state [q, q'] of every coordinate from this system's state at time t (the identity
    /// unless massless coordinates were eliminated).
    pub fn expand(&mut self, t: f64, x: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
        if !matches!(self.mode, Mode::Reduced(_)) {
            out.copy_from_slice(x);
            return Ok(());
        }
        // The forcing does not depend on the mode: take the reduction out while evaluating it
        // (no copy of its matrices per output row).
        let mode = std::mem::replace(&mut self.mode, Mode::Ordinary);
        let result = self.expand_reduced(&mode, t, x, out);
        self.mode = mode;
        result
    }

    fn expand_reduced(
        &mut self,
        mode: &Mode,
        t: f64,
        x: &[f64],
        out: &mut [f64],
    ) -> Result<(), EvalError> {
        let n = self.n;
        let Mode::Reduced(red) = mode else {
            unreachable!("called for reduced systems only")
        };
        // Buffers kept between calls (one call per output row).
        let mut work = std::mem::take(&mut self.expand_work);
        let nb = red.massless.len();
        for (v, len) in [(&mut work.f, n), (&mut work.fp, n), (&mut work.fm, n)] {
            v.resize(len, 0.0);
        }
        work.b.resize(nb, 0.0);
        work.pf.resize(nb, 0.0);
        let result = self.expand_with(red, t, x, out, &mut work);
        self.expand_work = work;
        result
    }

    fn expand_with(
        &mut self,
        red: &Reduction,
        t: f64,
        x: &[f64],
        out: &mut [f64],
        work: &mut ExpandWork,
    ) -> Result<(), EvalError> {
        let n = self.n;
        let ExpandWork { f, fp, fm, b, pf } = work;
        let na = red.massive.len();
        for (k, &i) in red.massive.iter().enumerate() {
            out[i] = x[k];
            out[n + i] = x[na + k];
        }
        // P·F(t): in closed form from the forcing's split, else from the forcing itself.
        match &red.pf {
            Some(split) => split.value(t, pf),
            None => {
                self.forcing(t, f)?;
                red.p.mul_vec(f, pf);
            }
        }
        if red.first_order {
            red.s.mul_vec(x, b);
            for (k, &i) in red.massless.iter().enumerate() {
                out[i] = x[2 * na + k];
                out[n + i] = b[k] + pf[k];
            }
            return Ok(());
        }
        red.s.mul_vec(&x[..na], b);
        for (k, &i) in red.massless.iter().enumerate() {
            out[i] = b[k] + pf[k];
        }
        // q_b' = S q_a' + P F'(t), F' in closed form from the split, else by central
        // differences.
        match &red.pf {
            Some(split) => split.rate(t, pf),
            None => {
                let dt = 1e-6 * t.abs().max(1.0);
                self.forcing(t + dt, fp)?;
                self.forcing(t - dt, fm)?;
                for (d, (p, m)) in f.iter_mut().zip(fp.iter().zip(fm.iter())) {
                    *d = (p - m) / (2.0 * dt);
                }
                red.p.mul_vec(f, pf);
            }
        }
        red.s.mul_vec(&x[na..2 * na], b);
        for (k, &i) in red.massless.iter().enumerate() {
            out[n + i] = b[k] + pf[k];
        }
        Ok(())
    }

    /// The massless coordinates that carry a damper (their equations fix their rates), for a
    /// model with a constant M: set by `prepare`.
    pub(super) fn find_damped_massless(&mut self) {
        let n = self.n;
        let massive = self.massive();
        let mut damped = vec![false; n];
        for &(_, j, which) in &self.tangent_entries {
            damped[j] |= which == 1;
        }
        self.damped_massless = (0..n).filter(|&i| !massive[i] && damped[i]).collect();
    }

    /// Which coordinates have an entry of M that is not zero (in their row or column).
    fn massive(&self) -> Vec<bool> {
        let mut massive = vec![false; self.n];
        for (i, j, v) in self.m.entries() {
            if v != 0.0 {
                massive[i] = true;
                massive[j] = true;
            }
        }
        massive
    }

    /// Sets the rates of the massless coordinates with dampers in the full state y = [q, q']
    /// from their own equations, which have no inertia term and so fix them: C_bb q_b' =
    /// −r_b(t, q, q' with the rest as given), by Newton's method with the tangent C (one step
    /// for a linear model). The Newmark family's values between and at its steps only
    /// approximate this constraint; `sulky_ode::simulate` applies it at every output time.
    pub fn settle_massless_rates(&mut self, t: f64, y: &mut [f64]) -> Result<(), EvalError> {
        let b = std::mem::take(&mut self.damped_massless);
        let result = self.settle_rates_of(&b, t, y);
        self.damped_massless = b;
        result
    }

    fn settle_rates_of(&mut self, b: &[usize], t: f64, y: &mut [f64]) -> Result<(), EvalError> {
        if b.is_empty() || !self.mass_constant {
            return Ok(());
        }
        let (n, nb) = (self.n, b.len());
        let zero = vec![0.0; n];
        let mut jac = Dense::zeros(nb);
        let mut lu = Lu::new(nb);
        let (mut step, mut scratch) = (vec![0.0; nb], vec![0.0; nb]);
        for _ in 0..8 {
            let (q, v) = y.split_at(n);
            self.slots[..n].copy_from_slice(q);
            self.slots[n..2 * n].copy_from_slice(v);
            self.slots[2 * n..3 * n].fill(0.0);
            self.eval_residual(t)?;
            for (k, &i) in b.iter().enumerate() {
                step[k] = -self.r[i];
            }
            self.fill_tangent(t, q, v, &zero)?;
            for (r, &i) in b.iter().enumerate() {
                for (c, &j) in b.iter().enumerate() {
                    jac[(r, c)] = self.ct.get(i, j);
                }
            }
            if lu.factor(&jac).is_err() {
                // C_bb singular here: the rates stand as the method left them.
                return Ok(());
            }
            lu.solve(&mut step, &mut scratch);
            let mut size = 0.0f64;
            let mut scale = 0.0f64;
            for (k, &i) in b.iter().enumerate() {
                y[n + i] += step[k];
                size = size.max(step[k].abs());
                scale = scale.max(y[n + i].abs());
            }
            if self.linear || size <= 1e-14 * (1.0 + scale) {
                break;
            }
        }
        Ok(())
    }

    /// Chooses between condensation, first-order massless coordinates and the descriptor form.
    pub(super) fn singular_mode(&mut self) -> Result<Mode, String> {
        let n = self.n;
        let descriptor = |m: &Sparse| {
            let mut e = Sparse::with_pattern(
                2 * n,
                (0..n)
                    .map(|i| (i, i))
                    .chain(m.entries().map(|(i, j, _)| (n + i, n + j))),
            );
            for i in 0..n {
                e[(i, i)] = 1.0;
            }
            for (i, j, v) in m.entries() {
                e[(n + i, n + j)] = v;
            }
            Mode::Descriptor(e)
        };
        let massive = self.massive();
        if !self.linear {
            // The descriptor form is index 1 only when every massless coordinate's equations
            // involve its rate (a damper); a spring-only massless coordinate of a nonlinear
            // model would make it index 2.
            let undamped: Vec<&str> = (0..n)
                .filter(|&b| !massive[b])
                .filter(|&b| {
                    !self
                        .tangent_entries
                        .iter()
                        .any(|&(_, j, which)| which == 1 && j == b)
                })
                .map(|b| self.names[b].as_str())
                .collect();
            if !undamped.is_empty() {
                self.dae_problem = Some(format!(
                    "the massless coordinates {} of this nonlinear model carry no damper, so they are neither condensable (sulky condenses only linear models) nor a first-order state: integrate with `method` newmark (or hht, generalized-alpha) and `dt`, which handle them directly, or give them a small mass",
                    undamped.join(", ")
                ));
            }
            return Ok(descriptor(&self.m));
        }
        let massless: Vec<usize> = (0..n).filter(|&i| !massive[i]).collect();
        let massive: Vec<usize> = (0..n).filter(|&i| massive[i]).collect();
        // The reduction is dense (its state matrix couples everything through K_bb⁻¹ or
        // C_bb⁻¹): a large model keeps the sparse descriptor form instead.
        if massless.is_empty() || 2 * n > DENSE_LIMIT {
            return Ok(descriptor(&self.m));
        }
        let zero = vec![0.0; n];
        self.fill_tangent(0.0, &zero, &zero, &zero)
            .map_err(|e| e.0)?;
        let (m, c, k) = (&self.m.to_dense(), &self.ct.to_dense(), &self.kt.to_dense());
        let (a_, b_) = (&massive[..], &massless[..]);
        let mut maa_lu = Lu::new(a_.len());
        if maa_lu.factor(&Rect::sub(m, a_, a_).square()).is_err() {
            return Ok(descriptor(&self.m));
        }
        let (na, nb) = (a_.len(), b_.len());
        let all: Vec<usize> = (0..n).collect();
        // Selection of F_a and F_b out of F.
        let select = |rows: &[usize]| {
            let mut s = Rect::zeros(rows.len(), n);
            for (r, &i) in rows.iter().enumerate() {
                s.set(r, i, 1.0);
            }
            s
        };
        let (sel_a, sel_b) = (select(a_), select(b_));
        let cbb = Rect::sub(c, b_, b_);
        let damped_b = !cbb.is_zero() || !Rect::sub(c, b_, &all).is_zero();
        let couples_b = !Rect::sub(c, &all, b_).is_zero();
        if !damped_b && !couples_b {
            // Static condensation: q_b = K_bb⁻¹ (F_b − K_ba q_a).
            let mut kbb_lu = Lu::new(nb);
            if kbb_lu.factor(&Rect::sub(k, b_, b_).square()).is_err() {
                return Ok(descriptor(&self.m));
            }
            let mut s = Rect::sub(k, b_, a_);
            kbb_lu.solve_rect(&mut s);
            s.data.iter_mut().for_each(|v| *v = -*v); // S = −K_bb⁻¹ K_ba
            let mut p = sel_b.clone();
            kbb_lu.solve_rect(&mut p); // P = K_bb⁻¹ E_b
            let kab = Rect::sub(k, a_, b_);
            // K̃ = K_aa + K_ab S,  F̃ = E_a F + K_ab... : M_aa a = E_a F − K_ab P F − C_aa v − K̃ q
            let mut ktil = Rect::sub(k, a_, a_);
            let ks = kab.mul(&s);
            ktil.data
                .iter_mut()
                .zip(&ks.data)
                .for_each(|(x, y)| *x += y);
            let mut ftil = sel_a.clone();
            let kp = kab.mul(&p);
            ftil.data
                .iter_mut()
                .zip(&kp.data)
                .for_each(|(x, y)| *x -= y);
            let mut caa = Rect::sub(c, a_, a_);
            maa_lu.solve_rect(&mut ktil);
            maa_lu.solve_rect(&mut caa);
            maa_lu.solve_rect(&mut ftil);
            let mut a = Dense::zeros(2 * na);
            let mut b = Rect::zeros(2 * na, n);
            for i in 0..na {
                a[(i, na + i)] = 1.0;
                for j in 0..na {
                    a[(na + i, j)] = -ktil.get(i, j);
                    a[(na + i, na + j)] = -caa.get(i, j);
                }
                for j in 0..n {
                    b.set(na + i, j, ftil.get(i, j));
                }
            }
            let frequencies = self.frequencies();
            return Ok(Mode::Reduced(Box::new(Reduction {
                massive,
                massless,
                first_order: false,
                a_rows: Rows::from_dense(a.n(), a.n(), a.as_slice()),
                b_rows: Rows::from_dense(b.rows, b.cols, &b.data),
                lti: Lti { a, b, frequencies },
                s,
                p,
                pf: None,
            })));
        }
        let mut cbb_lu = Lu::new(nb);
        if cbb_lu.factor(&cbb.square()).is_err() {
            return Ok(descriptor(&self.m));
        }
        // First order: v_b = C_bb⁻¹ (E_b F − C_ba v_a − K_ba q_a − K_bb q_b) = S x + P F,
        // x = [q_a, v_a, q_b].
        let d = 2 * na + nb;
        let mut s = Rect::zeros(nb, d);
        let (kba, cba, kbb) = (
            Rect::sub(k, b_, a_),
            Rect::sub(c, b_, a_),
            Rect::sub(k, b_, b_),
        );
        for i in 0..nb {
            for j in 0..na {
                s.set(i, j, -kba.get(i, j));
                s.set(i, na + j, -cba.get(i, j));
            }
            for j in 0..nb {
                s.set(i, 2 * na + j, -kbb.get(i, j));
            }
        }
        cbb_lu.solve_rect(&mut s);
        let mut p = sel_b.clone();
        cbb_lu.solve_rect(&mut p);
        // M_aa a_a = E_a F − C_aa v_a − C_ab v_b − K_aa q_a − K_ab q_b.
        let (caa, cab, kaa, kab) = (
            Rect::sub(c, a_, a_),
            Rect::sub(c, a_, b_),
            Rect::sub(k, a_, a_),
            Rect::sub(k, a_, b_),
        );
        let mut rows = Rect::zeros(na, d); // coefficient of x in M_aa a_a
        for i in 0..na {
            for j in 0..na {
                rows.set(i, j, -kaa.get(i, j));
                rows.set(i, na + j, -caa.get(i, j));
            }
            for j in 0..nb {
                rows.set(i, 2 * na + j, -kab.get(i, j));
            }
        }
        let cs = cab.mul(&s);
        rows.data
            .iter_mut()
            .zip(&cs.data)
            .for_each(|(x, y)| *x -= y);
        let mut fa = sel_a.clone();
        let cp = cab.mul(&p);
        fa.data.iter_mut().zip(&cp.data).for_each(|(x, y)| *x -= y);
        maa_lu.solve_rect(&mut rows);
        maa_lu.solve_rect(&mut fa);
        let mut a = Dense::zeros(d);
        let mut b = Rect::zeros(d, n);
        for i in 0..na {
            a[(i, na + i)] = 1.0;
            for j in 0..d {
                a[(na + i, j)] = rows.get(i, j);
            }
            for j in 0..n {
                b.set(na + i, j, fa.get(i, j));
            }
        }
        for i in 0..nb {
            for j in 0..d {
                a[(2 * na + i, j)] = s.get(i, j);
            }
            for j in 0..n {
                b.set(2 * na + i, j, p.get(i, j));
            }
        }
        let frequencies = self.frequencies();
        Ok(Mode::Reduced(Box::new(Reduction {
            massive,
            massless,
            first_order: true,
            a_rows: Rows::from_dense(a.n(), a.n(), a.as_slice()),
            b_rows: Rows::from_dense(b.rows, b.cols, &b.data),
            lti: Lti { a, b, frequencies },
            s,
            p,
            pf: None,
        })))
    }
}
