//! What can go wrong in the compiled model: compiling it, evaluating it, and the forms built
//! from it. Each message names the model's coordinates and parameters, never how a caller
//! asked (no command-line flag): the callers add that.

/// A model that could not be compiled, or a parameter change that could not be made.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CompileError {
    /// An expression names something that is neither a coordinate, an input, time nor a
    /// parameter (the derivation normally catches this first).
    #[error("{place} uses `{name}`, which is not {expected}")]
    Undefined {
        /// Which expressions (`the equations`, `an input definition`).
        place: &'static str,
        /// The unknown name.
        name: String,
        /// What it had to be (`defined`, `a parameter`).
        expected: &'static str,
    },
    /// A parameter change that cannot be made: an unknown name, a value that is not finite, or
    /// a derived parameter that cannot be computed from it. Nothing was changed.
    #[error("{0}")]
    Parameter(#[from] sulky_model::ParameterError),
    /// The model cannot be put in a form that can be evaluated at these parameter values: an
    /// entry of M, C or K that is not finite, a singular block of massless coordinates, a
    /// massless coordinate that the first-order form cannot treat. The message says which
    /// coordinates and how to fix it.
    #[error("{0}")]
    Model(String),
    /// M, C and K were asked of a model whose M, C and K depend on its state.
    #[error("the model is nonlinear: M, C, K depend on the state")]
    Nonlinear,
}

/// A right-hand side, residual or tangent that could not be evaluated (a function outside its
/// domain, a singular mass matrix), naming the expression or the matrix.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct EvalError(pub String);

/// A form of the model that could not be built for a computation: its equations failed to
/// evaluate, or the form would not fit in memory.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ProblemError {
    /// Evaluating the equations at time t failed.
    #[error("evaluating the equations at t = {t} failed: {failure}")]
    Evaluation {
        /// The time of the evaluation.
        t: f64,
        /// What failed, naming the expression.
        failure: EvalError,
    },
    /// The form's matrices would need more than [`crate::MEMORY_BUDGET`]; the message gives
    /// the figure and what fits instead.
    #[error("{0}")]
    TooLarge(String),
}

impl ProblemError {
    /// An evaluation failure at time t.
    pub fn evaluation(t: f64, failure: EvalError) -> Self {
        ProblemError::Evaluation { t, failure }
    }
}
