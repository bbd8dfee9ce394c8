//! The classical fourth-order Runge–Kutta method, fixed step.
//!
//! Dense output is the cubic Hermite interpolant through (y_n, f_n) and (y_{n+1}, f_{n+1}),
//! third-order accurate; f_{n+1} is the next step's first stage, so it costs nothing extra.

use crate::error::SolveError;
use crate::solve::{Options, Stepper};
use crate::stats::Stats;
use sulky_system::System;

/// Fixed-step RK4.
#[derive(Debug, Default)]
pub struct Rk4 {
    h: f64,
    t0: f64,
    t: f64,
    t_prev: f64,
    y: Vec<f64>,
    y_prev: Vec<f64>,
    f: Vec<f64>,
    f_prev: Vec<f64>,
    k: [Vec<f64>; 3],
    tmp: Vec<f64>,
    stats: Stats,
}

impl Rk4 {
    /// RK4 with the step given in the options (`dt`).
    pub fn new() -> Self {
        Self::default()
    }
}

impl Stepper for Rk4 {
    fn name(&self) -> &'static str {
        "rk4"
    }

    fn start(
        &mut self,
        sys: &mut dyn System,
        y0: &[f64],
        options: &Options,
    ) -> Result<(), SolveError> {
        if sys.mass().is_some() {
            return Err(SolveError::Unsupported(
                "rk4 cannot integrate a system with a singular mass matrix; use `method` rodas4"
                    .into(),
            ));
        }
        self.h = options.dt.ok_or_else(|| {
            SolveError::Unsupported("rk4 is a fixed-step method: give `dt`".into())
        })?;
        let n = y0.len();
        self.t0 = options.t0;
        self.t = options.t0;
        self.t_prev = options.t0;
        self.y = y0.to_vec();
        self.y_prev = y0.to_vec();
        self.f = vec![0.0; n];
        self.f_prev = vec![0.0; n];
        self.k = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        self.tmp = vec![0.0; n];
        self.stats = Stats::default();
        sys.rhs(self.t, &self.y, &mut self.f)
            .map_err(|e| SolveError::evaluation(self.t, e))?;
        self.stats.rhs_evaluations += 1;
        Ok(())
    }

    fn step(&mut self, sys: &mut dyn System, t_end: f64) -> Result<(), SolveError> {
        let t = self.t;
        // Steps run on the grid t0 + k·h; one ended early on a switch returns to it.
        let passed = ((t - self.t0) / self.h + 1e-9).floor().max(0.0) as u64;
        let (t_new, h) = crate::solve::next_grid_time(self.t0, self.h, passed, t, t_end);
        let n = self.y.len();
        let ev = |e| SolveError::evaluation(t, e);
        let [k2, k3, k4] = &mut self.k;
        for i in 0..n {
            self.tmp[i] = self.y[i] + 0.5 * h * self.f[i];
        }
        sys.rhs(t + 0.5 * h, &self.tmp, k2).map_err(ev)?;
        for i in 0..n {
            self.tmp[i] = self.y[i] + 0.5 * h * k2[i];
        }
        sys.rhs(t + 0.5 * h, &self.tmp, k3).map_err(ev)?;
        for i in 0..n {
            self.tmp[i] = self.y[i] + h * k3[i];
        }
        sys.rhs(t + h, &self.tmp, k4).map_err(ev)?;
        self.y_prev.copy_from_slice(&self.y);
        self.f_prev.copy_from_slice(&self.f);
        for i in 0..n {
            self.y[i] += h / 6.0 * (self.f[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        self.t_prev = t;
        self.t = t_new;
        sys.rhs(self.t, &self.y, &mut self.f).map_err(ev)?;
        self.stats.rhs_evaluations += 4;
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
        &self.y
    }

    fn rewind(&mut self) -> bool {
        // No step to take back: none taken yet, or this one taken back already.
        if self.t <= self.t_prev {
            return false;
        }
        std::mem::swap(&mut self.y, &mut self.y_prev);
        std::mem::swap(&mut self.f, &mut self.f_prev);
        self.t = self.t_prev;
        self.stats.steps -= 1;
        self.stats.rejected += 1;
        true
    }

    fn interpolate(&self, t: f64, out: &mut [f64]) {
        hermite(
            self.t_prev,
            self.t,
            &self.y_prev,
            &self.f_prev,
            &self.y,
            &self.f,
            t,
            out,
        );
    }

    fn stats(&self) -> Stats {
        self.stats
    }
}

/// The cubic Hermite interpolant through (t0, y0, f0) and (t1, y1, f1), evaluated at t.
#[allow(clippy::too_many_arguments, reason = "two end points and their slopes")]
pub(crate) fn hermite(
    t0: f64,
    t1: f64,
    y0: &[f64],
    f0: &[f64],
    y1: &[f64],
    f1: &[f64],
    t: f64,
    out: &mut [f64],
) {
    let h = t1 - t0;
    if h <= 0.0 {
        out.copy_from_slice(y1);
        return;
    }
    let s = (t - t0) / h;
    let h00 = (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s);
    let h10 = s * (1.0 - s) * (1.0 - s);
    let h01 = s * s * (3.0 - 2.0 * s);
    let h11 = s * s * (s - 1.0);
    for i in 0..out.len() {
        out[i] = h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i];
    }
}
