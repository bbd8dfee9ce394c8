//! What a solve cost.

use serde::Serialize;

/// Work counters every solver fills in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Stats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (error too large, or a Newton iteration that failed).
    pub rejected: u64,
    /// Right-hand-side (or residual) evaluations.
    pub rhs_evaluations: u64,
    /// Jacobian (or tangent matrix) evaluations.
    pub jacobian_evaluations: u64,
    /// LU factorisations.
    pub factorisations: u64,
    /// Newton iterations, summed over all steps.
    pub newton_iterations: u64,
}

impl std::fmt::Display for Stats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} steps ({} rejected), {} RHS evaluations, {} Jacobians, {} LU factorisations, {} Newton iterations",
            self.steps,
            self.rejected,
            self.rhs_evaluations,
            self.jacobian_evaluations,
            self.factorisations,
            self.newton_iterations
        )
    }
}
