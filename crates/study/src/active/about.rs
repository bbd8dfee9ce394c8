//! What an [`ActiveError`](super::ActiveError) is about: the part of the problem at fault.

/// The part of an active-optimisation problem an [`ActiveError`](super::ActiveError) is about.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum About {
    /// The objective, as written (empty: the objective in general).
    Objective(String),
    /// The bound on the actuator, as written.
    Limit(String),
    /// The actuator input.
    Actuator(String),
    /// The input whose phase is the reference.
    Excitation(String),
    /// The excitation frequency.
    Frequency,
    /// The force's parametrisation (`harmonic`, `piecewise-linear`).
    Parametrisation(&'static str),
    /// The number of pieces of a piecewise-linear force.
    Pieces,
    /// The end of the window.
    TEnd,
    /// The output step.
    OutputStep,
    /// The settling time.
    Settle,
    /// The model itself.
    Model,
    /// The convex problem handed to the solver.
    Problem,
    /// The convex solver (Clarabel).
    Solver,
}

impl std::fmt::Display for About {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            About::Objective(t) if t.is_empty() => f.write_str("the objective"),
            About::Objective(t) => write!(f, "objective '{t}'"),
            About::Limit(t) => write!(f, "limit '{t}'"),
            About::Actuator(n) => write!(f, "actuator {n}"),
            About::Excitation(n) => write!(f, "excitation {n}"),
            About::Frequency => f.write_str("frequency"),
            About::Parametrisation(p) => write!(f, "parametrisation {p}"),
            About::Pieces => f.write_str("pieces"),
            About::TEnd => f.write_str("t_end"),
            About::OutputStep => f.write_str("output_step"),
            About::Settle => f.write_str("settle"),
            About::Model => f.write_str("the model"),
            About::Problem => f.write_str("the problem"),
            About::Solver => f.write_str("clarabel"),
        }
    }
}
