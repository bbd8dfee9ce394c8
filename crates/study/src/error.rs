//! Why a sweep or an optimisation cannot be set up on a model ([`SetupError`]), and why one of
//! its cases cannot be evaluated ([`CaseError`]). Each message names the metric, the parameter
//! or the setting at fault, never a command-line flag.

/// An [`Evaluator`](crate::Evaluator) that cannot be made for these metrics, names and
/// settings.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SetupError {
    /// No metric was given.
    #[error("give at least one metric, such as 'amplitude(theta)' or 'peak(abs(theta))'")]
    NoMetric,
    /// A swept or optimised name that is not a parameter of the model.
    #[error("`{0}` is not a parameter of the model")]
    UnknownParameter(String),
    /// The equations were derived from another version of the model (their parameters differ).
    #[error("the model's parameters differ from those of its equations")]
    ParametersDiffer,
    /// A metric that cannot be evaluated on this model: an unknown name, an amplitude of
    /// something that is not a coordinate, a weighted r.m.s. without an even sampling.
    #[error("metric '{metric}': {reason}")]
    Metric {
        /// The metric as written.
        metric: String,
        /// Why, and the fix.
        reason: String,
    },
    /// The model cannot be compiled (sulky-system's reason).
    #[error("{0}")]
    Compile(#[from] sulky_system::CompileError),
    /// The metrics' dense path would need more than `MEMORY_BUDGET`; the message gives the
    /// figure and the sparse alternative.
    #[error("{0}")]
    TooLarge(String),
    /// The metrics do not apply to this kind of model (a frequency response of a nonlinear
    /// one), with what to use instead.
    #[error("{0}")]
    Unsupported(String),
}

/// Why the metrics of one case cannot be evaluated. The sweep records the message as the
/// case's reason; the optimisation counts the point as +∞.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CaseError {
    /// A parameter the model defines from the swept ones cannot be computed for this case.
    #[error("{0} for this case")]
    Derived(#[source] sulky_model::DefinitionError),
    /// The compiled model cannot take the case's parameter values, or give M, C and K at them.
    #[error("{0}")]
    Compile(#[from] sulky_system::CompileError),
    /// The case's simulation failed.
    #[error("{0}")]
    Simulation(#[from] sulky_ode::SolveError),
    /// The equations cannot be evaluated (the accelerations or the forcing at some time).
    #[error("{0}")]
    Evaluation(#[from] sulky_system::EvalError),
    /// The forcing cannot be written as sinusoids over the window.
    #[error("{0}")]
    Forcing(#[from] sulky_system::ProblemError),
    /// A reduced expression (`peak(EXPR)`, `rms(EXPR)`) is NaN or infinite at an output time.
    #[error(
        "`{expression}` is {} at t = {t}{}",
        sulky_expr::shortest(*.value),
        massless_note(.massless.as_deref())
    )]
    NotFinite {
        /// The expression as written.
        expression: String,
        /// Its value.
        value: f64,
        /// The output time.
        t: f64,
        /// When it reads the acceleration of a coordinate with no mass: the massless
        /// coordinates.
        massless: Option<Vec<String>>,
    },
    /// No output point in the window after `settle`.
    #[error("no output point after `settle` {settle} (the window ends at {t_end})")]
    NothingAfterSettle {
        /// The settling time, s.
        settle: f64,
        /// The window's end, s.
        t_end: f64,
    },
    /// `amplitude(...)` of a model whose forcing is not sums of sinusoids and constants.
    #[error(
        "amplitude(...) needs inputs that are sums of A*sin(w*t + phi) and constants; this model's forcing is not (use peak(...) over a simulated window instead)"
    )]
    NotHarmonic,
    /// `amplitude(...)` of a forcing with a ramp.
    #[error("amplitude(...): the forcing grows linearly in t, so there is no steady state")]
    Ramp,
    /// `amplitude(...)` where the dynamic stiffness is singular at a forcing frequency.
    #[error(
        "amplitude(...): K − ω²M + iωC is singular at ω = {omega} rad/s (undamped resonance, or a coordinate with no restoring force): the steady state is unbounded"
    )]
    Singular {
        /// The angular frequency, rad/s.
        omega: f64,
    },
    /// `max_re_eigenvalue` or `min_damping_ratio` of a case whose M, C, K cannot be had.
    #[error("max_re_eigenvalue and min_damping_ratio: {0}")]
    ModalMatrices(#[source] sulky_system::CompileError),
    /// The case's modal analysis failed.
    #[error("{0}")]
    Modal(#[from] sulky_modal::ModalError),
    /// `min_damping_ratio` of a case with no oscillating mode.
    #[error(
        "min_damping_ratio: no mode of this case oscillates (every eigenvalue is real, zero or infinite)"
    )]
    NoOscillatingMode,
    /// A metric's expression cannot be evaluated from its parts and the parameters.
    #[error("metric '{metric}': {reason}")]
    Metric {
        /// The metric as written.
        metric: String,
        /// The evaluator's reason.
        reason: String,
    },
    /// A metric whose value is NaN or infinite (a response at an exact undamped resonance, an
    /// expression outside its domain).
    #[error("the metric `{metric}` is {value}")]
    MetricNotFinite {
        /// The metric as written.
        metric: String,
        /// Its value.
        value: f64,
    },
}

/// The explanation of a non-finite value read from the accelerations of massless coordinates.
fn massless_note(massless: Option<&[String]>) -> String {
    match massless {
        None => String::new(),
        Some(names) => format!(
            " (it reads the acceleration of a coordinate with no mass: {} {} none)",
            names.join(", "),
            if names.len() == 1 { "has" } else { "have" }
        ),
    }
}
