//! Why a sweep or an optimisation cannot be set up on a model ([`SetupError`]). Each message
//! names the metric, the parameter or the setting at fault, never a command-line flag.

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
