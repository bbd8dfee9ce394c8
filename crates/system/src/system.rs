//! The problems solvers integrate.
//!
//! Every solver works on a first-order system `E·y' = f(t, y)` ([`System`]), with `E` the
//! identity unless [`System::mass`] gives a constant (possibly singular) matrix. The
//! Newmark family works on the second-order residual form of a mechanical model instead,
//! `r(t, q, q', q'') = 0` ([`SecondOrder`]), which [`System::second_order`] exposes when the
//! problem has one.

use crate::error::{EvalError, ProblemError};
use crate::linear_rhs::LinearRhs;
use crate::sparse::Sparse;

/// A first-order system `E·y' = f(t, y)`.
pub trait System {
    /// The length of y.
    fn dim(&self) -> usize;

    /// dy = f(t, y).
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), EvalError>;

    /// The entries of ∂f/∂y that can be nonzero, the pattern [`System::jacobian`] fills. The
    /// default is every entry; a model whose Jacobian is sparse says so, so that a stiff
    /// method stores and factors only those. An error when the Jacobian would not fit in
    /// memory ([`crate::MEMORY_BUDGET`]).
    fn jacobian_pattern(&mut self) -> Result<Sparse, ProblemError> {
        let n = self.dim();
        let bytes = (n as u64) * (n as u64) * 16;
        if bytes > crate::MEMORY_BUDGET {
            return Err(ProblemError::TooLarge(format!(
                "a dense Jacobian of {n} states needs {}, above the {} budget",
                sulky_mech::bytes_text(bytes),
                sulky_mech::bytes_text(crate::MEMORY_BUDGET)
            )));
        }
        Ok(Sparse::full(n))
    }

    /// jac = ∂f/∂y at (t, y), on the pattern of [`System::jacobian_pattern`]. The default is
    /// forward differences with f0 = f(t, y) given; systems with symbolic derivatives override
    /// it.
    fn jacobian(
        &mut self,
        t: f64,
        y: &[f64],
        f0: &[f64],
        jac: &mut Sparse,
        work: &mut JacobianWork,
    ) -> Result<(), EvalError> {
        let n = self.dim();
        work.y.copy_from_slice(y);
        for j in 0..n {
            let h = f64::EPSILON.sqrt() * y[j].abs().max(1e-5);
            work.y[j] = y[j] + h;
            let h = work.y[j] - y[j];
            self.rhs(t, &work.y, &mut work.f)?;
            work.y[j] = y[j];
            for i in 0..n {
                if let Some(k) = jac.find(i, j) {
                    jac.values_mut()[k] = (work.f[i] - f0[i]) / h;
                }
            }
        }
        Ok(())
    }

    /// How many RHS evaluations one call of [`System::jacobian`] costs (n for differences,
    /// 0 for a symbolic Jacobian).
    fn jacobian_rhs_cost(&self) -> u64 {
        self.dim() as u64
    }

    /// Whether f does not depend on t explicitly. Methods that use ∂f/∂t (`rodas4`) then take
    /// it as zero instead of spending one RHS evaluation per step on a finite difference. The
    /// default, `false`, is always safe.
    fn is_autonomous(&self) -> bool {
        false
    }

    /// The constant matrix E, when it is not the identity.
    fn mass(&self) -> Option<&Sparse> {
        None
    }

    /// The name of component i of y, for diagnostics (`x2`, `theta'`).
    fn label(&self, i: usize) -> String {
        format!("y[{i}]")
    }

    /// The linear time-invariant form x' = A x + B g(t), when the system is one.
    fn lti(&mut self) -> Option<crate::Lti> {
        None
    }

    /// g(t) of the linear time-invariant form.
    fn lti_input(&mut self, t: f64, g: &mut [f64]) -> Result<(), EvalError> {
        let _ = (t, g);
        Err(EvalError(
            "this system has no linear time-invariant form".into(),
        ))
    }

    /// f as a [`LinearRhs`] (A·y plus a constant, a ramp and sinusoids in t), when it is one
    /// and has at most `max_dim` states; it must equal [`System::rhs`] up to rounding. Methods
    /// that specialise small linear systems ask for it once per solve. The default, `None`, is
    /// always safe.
    fn linear_rhs(&mut self, max_dim: usize) -> Option<LinearRhs> {
        let _ = max_dim;
        None
    }

    /// The second-order form, when this system has one.
    fn second_order(&mut self) -> Option<&mut dyn SecondOrder> {
        None
    }

    /// How many switching functions the system has: functions g(t, y) at whose zeros f stops
    /// being smooth (a one-sided spring engaging, a tyre leaving the road). The driver ends a
    /// step where one changes sign, so that no step integrates across the kink. The default,
    /// 0, is a smooth system.
    fn switch_count(&self) -> usize {
        0
    }

    /// g(t, y): [`System::switch_count`] values into `g`.
    fn switches(&mut self, t: f64, y: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        let _ = (t, y, g);
        Ok(())
    }

    /// Switching function i in the model's words (`x - gap`), for what a solve reports.
    fn switch_label(&self, i: usize) -> String {
        format!("switching function {i}")
    }

    /// The times the system is defined at, when they are limited (a tabulated input has
    /// values only between its first and last sample); `None`, the default, for all times.
    fn time_span(&self) -> Option<TimeSpan> {
        None
    }
}

/// The times a [`System`] is defined at, and what limits them.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeSpan {
    /// The first time, s.
    pub start: f64,
    /// The last time, s.
    pub end: f64,
    /// What limits them, in the model's words (`the table of input `x1``).
    pub by: String,
}

impl TimeSpan {
    /// Whether [t0, t_end] lies inside, up to the rounding margin of a table (10⁻⁹ of the
    /// span's length, [`sulky_expr::Table::covers`]).
    pub fn covers(&self, t0: f64, t_end: f64) -> bool {
        let margin = 1e-9 * (self.end - self.start);
        t0 >= self.start - margin && t_end <= self.end + margin
    }
}

/// Scratch space for finite-difference Jacobians.
#[derive(Clone, Debug)]
pub struct JacobianWork {
    y: Vec<f64>,
    f: Vec<f64>,
}

impl JacobianWork {
    /// Space for a system of dimension n.
    pub fn new(n: usize) -> Self {
        JacobianWork {
            y: vec![0.0; n],
            f: vec![0.0; n],
        }
    }
}

/// A mechanical model in residual form, r(t, q, q', q'') = 0, with its tangent matrices.
pub trait SecondOrder {
    /// The number of coordinates.
    fn n(&self) -> usize;

    /// r = r(t, q, v, a).
    fn residual(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        r: &mut [f64],
    ) -> Result<(), EvalError>;

    /// The pattern the three tangents share (the union of theirs), all zero: they combine
    /// entry by entry into an iteration matrix on the same pattern.
    fn pattern(&self) -> Sparse;

    /// The tangents ∂r/∂q'' (m), ∂r/∂q' (c) and ∂r/∂q (k) at (t, q, v, a), each on
    /// [`SecondOrder::pattern`].
    #[allow(clippy::too_many_arguments, reason = "the three tangents of one state")]
    fn tangent(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        m: &mut Sparse,
        c: &mut Sparse,
        k: &mut Sparse,
    ) -> Result<(), EvalError>;

    /// Whether the tangents are constant (a linear model): factorise once.
    fn is_linear(&self) -> bool;

    /// The name of coordinate i.
    fn label(&self, i: usize) -> String {
        format!("q[{i}]")
    }
}
