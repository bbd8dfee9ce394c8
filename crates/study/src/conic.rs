//! A small conic problem handed to Clarabel, and its optimality conditions checked again from
//! the solution it returns.
//!
//! Clarabel solves min ½xᵀPx + qᵀx subject to Ax + s = b, s ∈ K, with K a product of cones
//! (here nonnegative orthants and second-order cones). At a solution the KKT conditions hold:
//! primal feasibility Ax + s = b, s ∈ K; dual feasibility Px + q + Aᵀz = 0, z ∈ K* (both cones
//! are self-dual); complementarity sᵀz = 0. [`Conic::solve`] recomputes each residual from x,
//! s and z rather than trusting the solver's own report, so a test can hold both to a
//! tolerance.
//!
//! # References
//!
//! - P. J. Goulart and Y. Chen, "Clarabel: An interior-point solver for conic programs with
//!   quadratic objectives", arXiv:2405.12762 (2024).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SecondOrderConeT, SolverStatus,
    SupportedConeT,
};

/// Clarabel's duality-gap and feasibility tolerances (its default is 1e-8; on a second-order
/// cone the solution's error is about the square root of the gap, so tighter is worth it).
pub(crate) const TOLERANCE: f64 = 1e-10;

/// One block of rows of the constraints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Cone {
    /// Rows with s ≥ 0 (that is, A x ≤ b).
    Nonnegative(usize),
    /// Rows with s₀ ≥ ‖(s₁, …)‖.
    SecondOrder(usize),
}

impl Cone {
    fn rows(self) -> usize {
        match self {
            Cone::Nonnegative(m) | Cone::SecondOrder(m) => m,
        }
    }
}

/// min ½xᵀPx + qᵀx subject to Ax + s = b, s in the cones (rows in the order of `cones`).
#[derive(Clone, Debug, Default)]
pub(crate) struct Conic {
    /// The number of variables.
    pub n: usize,
    /// The linear cost.
    pub q: Vec<f64>,
    /// P's entries (row, column, value) on and above the diagonal.
    pub p: Vec<(usize, usize, f64)>,
    /// A's entries (row, column, value).
    pub a: Vec<(usize, usize, f64)>,
    /// The right-hand side, one per row.
    pub b: Vec<f64>,
    /// The cones, in row order.
    pub cones: Vec<Cone>,
}

/// What the solver returned and how well the optimality conditions hold there.
#[derive(Clone, Debug, PartialEq)]
pub struct SolverReport {
    /// Clarabel's status (`Solved`, `AlmostSolved`, …).
    pub status: String,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Clarabel's primal residual (relative, as it reports it).
    pub primal_residual: f64,
    /// Clarabel's dual residual.
    pub dual_residual: f64,
    /// Clarabel's absolute duality gap.
    pub gap_abs: f64,
    /// Clarabel's relative duality gap.
    pub gap_rel: f64,
    /// Recomputed from the solution: ‖Ax + s − b‖∞ / (1 + ‖b‖∞).
    pub kkt_primal: f64,
    /// Recomputed: ‖Px + q + Aᵀz‖∞ / (1 + ‖q‖∞).
    pub kkt_dual: f64,
    /// Recomputed: |sᵀz| / (1 + |½xᵀPx + qᵀx|).
    pub kkt_complementarity: f64,
    /// Recomputed: how far s and z lie outside their cones (0 inside).
    pub cone_violation: f64,
    /// Solve time in seconds.
    pub solve_time: f64,
}

/// The solution.
#[derive(Clone, Debug)]
pub(crate) struct Solved {
    pub x: Vec<f64>,
    pub report: SolverReport,
}

/// Why no solution came back.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Failed {
    /// The constraints admit no point.
    Infeasible(SolverReport),
    /// The objective decreases without bound.
    Unbounded(SolverReport),
    /// The data were refused before solving.
    BadData(String),
    /// The solver stopped without a solution.
    Stopped(SolverReport),
}

impl Conic {
    /// Solves with Clarabel's defaults, quiet, with the gap and feasibility tolerances at
    /// [`TOLERANCE`].
    pub(crate) fn solve(&self) -> Result<Solved, Failed> {
        let m = self.b.len();
        let rows: usize = self.cones.iter().map(|c| c.rows()).sum();
        if rows != m {
            return Err(Failed::BadData(format!(
                "{m} right-hand sides for {rows} cone rows"
            )));
        }
        let finite = self.q.iter().chain(&self.b).all(|v| v.is_finite())
            && self.p.iter().chain(&self.a).all(|e| e.2.is_finite());
        if !finite {
            return Err(Failed::BadData(
                "the problem data hold a value that is not a finite number".into(),
            ));
        }
        if self.p.iter().any(|&(i, j, _)| i > j || j >= self.n)
            || self.a.iter().any(|&(i, j, _)| i >= m || j >= self.n)
        {
            return Err(Failed::BadData("an entry lies outside the matrices".into()));
        }
        let triplets = |e: &[(usize, usize, f64)], rows: usize| {
            CscMatrix::new_from_triplets(
                rows,
                self.n,
                e.iter().map(|t| t.0).collect(),
                e.iter().map(|t| t.1).collect(),
                e.iter().map(|t| t.2).collect(),
            )
        };
        let p = triplets(&self.p, self.n);
        let a = triplets(&self.a, m);
        let cones: Vec<SupportedConeT<f64>> = self
            .cones
            .iter()
            .map(|c| match *c {
                Cone::Nonnegative(k) => NonnegativeConeT(k),
                Cone::SecondOrder(k) => SecondOrderConeT(k),
            })
            .collect();
        let settings = DefaultSettings {
            verbose: false,
            tol_gap_abs: TOLERANCE,
            tol_gap_rel: TOLERANCE,
            tol_feas: TOLERANCE,
            ..DefaultSettings::default()
        };
        let mut solver = DefaultSolver::new(&p, &self.q, &a, &self.b, &cones, settings)
            .map_err(|e| Failed::BadData(e.to_string()))?;
        solver.solve();
        let sol = &solver.solution;
        let info = &solver.info;
        let (primal, dual, complementarity, violation) = self.kkt(&sol.x, &sol.s, &sol.z);
        let report = SolverReport {
            status: format!("{:?}", sol.status),
            iterations: sol.iterations,
            primal_residual: info.res_primal,
            dual_residual: info.res_dual,
            gap_abs: info.gap_abs,
            gap_rel: info.gap_rel,
            kkt_primal: primal,
            kkt_dual: dual,
            kkt_complementarity: complementarity,
            cone_violation: violation,
            solve_time: sol.solve_time,
        };
        match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(Solved {
                x: sol.x.clone(),
                report,
            }),
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                Err(Failed::Infeasible(report))
            }
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
                Err(Failed::Unbounded(report))
            }
            _ => Err(Failed::Stopped(report)),
        }
    }

    /// The scaled KKT residuals at (x, s, z) and the cone violation.
    fn kkt(&self, x: &[f64], s: &[f64], z: &[f64]) -> (f64, f64, f64, f64) {
        let m = self.b.len();
        let inf = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        let mut r = vec![0.0; m];
        for (ri, (si, bi)) in r.iter_mut().zip(s.iter().zip(&self.b)) {
            *ri = si - bi;
        }
        for &(i, j, v) in &self.a {
            r[i] += v * x[j];
        }
        let primal = inf(&r) / (1.0 + inf(&self.b));
        let mut px = vec![0.0; self.n];
        for &(i, j, v) in &self.p {
            px[i] += v * x[j];
            if i != j {
                px[j] += v * x[i];
            }
        }
        let mut g: Vec<f64> = px.iter().zip(&self.q).map(|(a, b)| a + b).collect();
        for &(i, j, v) in &self.a {
            g[j] += v * z[i];
        }
        let dual = inf(&g) / (1.0 + inf(&self.q));
        let cost = 0.5 * px.iter().zip(x).map(|(a, b)| a * b).sum::<f64>()
            + self.q.iter().zip(x).map(|(a, b)| a * b).sum::<f64>();
        let sz: f64 = s.iter().zip(z).map(|(a, b)| a * b).sum();
        let complementarity = sz.abs() / (1.0 + cost.abs());
        let mut violation = 0.0f64;
        let mut row = 0;
        for c in &self.cones {
            let k = c.rows();
            for v in [&s[row..row + k], &z[row..row + k]] {
                let out = match c {
                    Cone::Nonnegative(_) => v.iter().fold(0.0f64, |a, x| a.max(-x)),
                    Cone::SecondOrder(_) => {
                        let tail = v[1..].iter().map(|x| x * x).sum::<f64>().sqrt();
                        (tail - v[0]).max(0.0)
                    }
                };
                violation = violation.max(out);
            }
            row += k;
        }
        (primal, dual, complementarity, violation)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_small_lp_meets_its_optimality_conditions() {
        // min −x − y subject to x + 2y ≤ 4, 3x + y ≤ 6, x, y ≥ 0: optimum (1.6, 1.2).
        let lp = Conic {
            n: 2,
            q: vec![-1.0, -1.0],
            p: vec![],
            a: vec![
                (0, 0, 1.0),
                (0, 1, 2.0),
                (1, 0, 3.0),
                (1, 1, 1.0),
                (2, 0, -1.0),
                (3, 1, -1.0),
            ],
            b: vec![4.0, 6.0, 0.0, 0.0],
            cones: vec![Cone::Nonnegative(4)],
        };
        let s = lp.solve().unwrap();
        assert!(
            (s.x[0] - 1.6).abs() < 1e-7 && (s.x[1] - 1.2).abs() < 1e-7,
            "{:?}",
            s.x
        );
        let r = &s.report;
        assert_eq!(r.status, "Solved");
        for v in [
            r.kkt_primal,
            r.kkt_dual,
            r.kkt_complementarity,
            r.cone_violation,
        ] {
            assert!(v < 1e-7, "{r:?}");
        }
    }

    #[test]
    fn a_second_order_cone_projects_onto_the_disk() {
        // min ‖(3, 4) − x‖ over ‖x‖ ≤ 1: x = (0.6, 0.8), distance 4.
        let socp = Conic {
            n: 3,
            q: vec![1.0, 0.0, 0.0],
            p: vec![],
            a: vec![
                (0, 0, -1.0),
                (1, 1, 1.0),
                (2, 2, 1.0),
                (4, 1, -1.0),
                (5, 2, -1.0),
            ],
            b: vec![0.0, 3.0, 4.0, 1.0, 0.0, 0.0],
            cones: vec![Cone::SecondOrder(3), Cone::SecondOrder(3)],
        };
        let s = socp.solve().unwrap();
        assert!(
            (s.x[0] - 4.0).abs() < 1e-7 && (s.x[1] - 0.6).abs() < 1e-7,
            "{:?}",
            s.x
        );
        assert!(s.report.kkt_dual < 1e-7 && s.report.kkt_complementarity < 1e-7);
    }

    #[test]
    fn infeasible_and_unbounded_problems_are_named() {
        // x ≥ 1 and x ≤ 0.
        let infeasible = Conic {
            n: 1,
            q: vec![1.0],
            p: vec![],
            a: vec![(0, 0, -1.0), (1, 0, 1.0)],
            b: vec![-1.0, 0.0],
            cones: vec![Cone::Nonnegative(2)],
        };
        assert!(matches!(infeasible.solve(), Err(Failed::Infeasible(_))));
        // min x with x ≤ 0 only.
        let unbounded = Conic {
            n: 1,
            q: vec![1.0],
            p: vec![],
            a: vec![(0, 0, 1.0)],
            b: vec![0.0],
            cones: vec![Cone::Nonnegative(1)],
        };
        assert!(matches!(unbounded.solve(), Err(Failed::Unbounded(_))));
        let bad = Conic {
            n: 1,
            q: vec![f64::NAN],
            b: vec![0.0],
            a: vec![(0, 0, 1.0)],
            cones: vec![Cone::Nonnegative(1)],
            ..Conic::default()
        };
        assert!(matches!(bad.solve(), Err(Failed::BadData(_))));
    }
}
