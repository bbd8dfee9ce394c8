//! Why a solve stopped, with where and when.

use sulky_system::{EvalError, ProblemError};

/// A failed solve. Every variant says the time reached and, where it applies, the step size and
/// the state component at fault, in the model's own names (`theta`, `x2'`).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// The step size fell below what floating point can resolve at this time.
    #[error(
        "step size underflow at t = {t}: the step fell to {h:e} (the error in {component} cannot be controlled); the solution may have a singularity here{}",
        if *stiff_method { "" } else { ", or the problem is stiff (a stiff method, rodas4, may get through)" }
    )]
    StepSizeUnderflow {
        /// Time reached.
        t: f64,
        /// The step size at failure.
        h: f64,
        /// The component with the largest error.
        component: String,
        /// Whether the method that failed is already the stiff one (then suggesting it is
        /// no help).
        stiff_method: bool,
    },
    /// The requested times reach beyond where the system is defined (past the end of a
    /// tabulated input).
    #[error(
        "the solve runs from t = {t0} to {t_end} s, but {by} has values only from {start} to {end} s: end it by {end} s, or give a longer table",
        by = span.by, start = span.start, end = span.end
    )]
    OutsideTimeSpan {
        /// The start time asked for.
        t0: f64,
        /// The end time asked for.
        t_end: f64,
        /// Where the system is defined.
        span: sulky_system::TimeSpan,
    },
    /// The state stopped being finite.
    #[error("{component} became {value} at t = {t} (step {h:e}): the solution diverged{hint}")]
    NonFinite {
        /// Time reached.
        t: f64,
        /// The step size at failure.
        h: f64,
        /// The first non-finite component.
        component: String,
        /// Its value (inf or NaN).
        value: f64,
        /// Extra explanation (growth observed before the failure), may be empty.
        hint: String,
    },
    /// Newton's method did not converge even at the smallest allowed step.
    #[error(
        "Newton iterations diverged at t = {t} with step {h:e} after {iterations} iterations (largest correction in {component}); reduce `dt` or check the model's stiffness signs"
    )]
    NewtonDivergence {
        /// Time reached.
        t: f64,
        /// The step size at failure.
        h: f64,
        /// Iterations done in the last attempt.
        iterations: u32,
        /// The component with the largest correction.
        component: String,
    },
    /// A matrix that must be inverted was singular.
    #[error("{what} is singular at t = {t} ({detail}){fix}")]
    Singular {
        /// Time reached.
        t: f64,
        /// Which matrix (`the mass matrix M`, `the Newton matrix`).
        what: String,
        /// The pivot information.
        detail: String,
        /// How to fix it, may be empty.
        fix: String,
    },
    /// An explicit method took so many steps for so little time that the problem is stiff.
    #[error(
        "the problem looks stiff: {method} took {steps} steps to reach t = {t} (step {h:e}, limited by stability, not accuracy, in {component}); use `method` rodas4"
    )]
    LooksStiff {
        /// Which method.
        method: &'static str,
        /// Time reached.
        t: f64,
        /// The step size when it gave up.
        h: f64,
        /// Steps taken.
        steps: u64,
        /// The component driving the step size.
        component: String,
    },
    /// The step budget ran out.
    #[error(
        "gave up after {steps} steps at t = {t} (step {h:e}); raise `max_steps` or loosen the tolerances"
    )]
    TooManySteps {
        /// Time reached.
        t: f64,
        /// The step size.
        h: f64,
        /// Steps taken.
        steps: u64,
    },
    /// The equations switched formula at nearly every step, with the steps collapsing onto
    /// the switch: a motion that would stay on it (a Coulomb friction `sign(v)` sticking).
    #[error(
        "the equations switch back and forth at {switch} = 0 from t = {t}: it was crossed {steps} times in {span:e} s; the motion is trying to stay on the switch, which the equations do not allow (a Coulomb friction sign(v) at a standstill whose other forces are below its limit: sticking). Replace the switch by a smooth law with a small scale, such as tanh(v/v0) with v0 well below the motion's speeds, or end the simulation before it is reached"
    )]
    Chattering {
        /// The first of those crossings.
        t: f64,
        /// The switching function, in the model's words.
        switch: String,
        /// The crossings counted.
        steps: u32,
        /// The time between the first and the last.
        span: f64,
    },
    /// Evaluating the equations failed (a function outside its domain).
    #[error("evaluating the equations at t = {t} failed: {message}")]
    Evaluation {
        /// Time reached.
        t: f64,
        /// What went wrong, naming the expression.
        message: String,
    },
    /// A check on the method's own result showed it cannot be trusted (rather than return a
    /// wrong answer).
    #[error("{method} cannot be trusted at t = {t}: {detail}; {fix}")]
    Inaccurate {
        /// Which method.
        method: &'static str,
        /// Time reached.
        t: f64,
        /// What the check found, with its figure.
        detail: String,
        /// What to do instead.
        fix: String,
    },
    /// The request cannot be met by this method or problem.
    #[error("{0}")]
    Unsupported(String),
    /// The model itself has nothing a solver could integrate (no mass and no damping
    /// anywhere): a fault of the model, not of the solver.
    #[error("{0}")]
    Model(String),
}

impl SolveError {
    /// An evaluation failure at time t.
    pub fn evaluation(t: f64, e: EvalError) -> Self {
        SolveError::Evaluation { t, message: e.0 }
    }
}

/// The problem's own failures, as the solve reports them: an evaluation at time t, or a form
/// too large for memory (which this method then cannot use).
impl From<ProblemError> for SolveError {
    fn from(e: ProblemError) -> Self {
        match e {
            ProblemError::Evaluation { t, failure } => SolveError::evaluation(t, failure),
            ProblemError::TooLarge(message) => SolveError::Unsupported(message),
        }
    }
}
