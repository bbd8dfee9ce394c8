//! [`Error`]: everything the facade can fail with, one variant per stage, each keeping the
//! stage's own error as its [`source`](std::error::Error::source) where it has a type.

/// Why a call of the facade failed. The message says what is wrong in the model's terms
/// (file, line and column for a model file; the parameter, coordinate or setting otherwise)
/// and, where there is one, the fix.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The model file cannot be read or is not a valid model: every problem, located.
    #[error("{0}")]
    Load(#[from] sulky_model::LoadError),
    /// The equations of motion cannot be derived from a valid model: the diagnostics, located
    /// in the file as a load error's are.
    #[error("the equations of motion cannot be derived:\n{0}")]
    Derive(#[source] sulky_model::LoadError),
    /// A parameter that does not exist, or a value it cannot take (or that a parameter defined
    /// from it cannot be computed with).
    #[error("{0}")]
    Parameter(#[from] sulky_model::ParameterError),
    /// The request would take more memory than the budget (the figure and the alternative).
    #[error("{0}")]
    TooLarge(String),
    /// A name or expression the model does not know: a coordinate, input, output or quantity.
    #[error("{0}")]
    Name(String),
    /// The equations cannot be compiled for simulation, or the compiled form cannot take a
    /// parameter's new value.
    #[error("the model cannot be simulated: {0}")]
    Compile(#[source] sulky_system::CompileError),
    /// A simulation setting out of range.
    #[error("{0}")]
    Settings(#[from] sulky_ode::SettingsError),
    /// The simulation failed (the solver's reason and advice).
    #[error("{0}")]
    Simulate(#[from] sulky_ode::SolveError),
    /// Modal analysis, linearisation or frequency response failed.
    #[error("{0}")]
    Modal(#[from] sulky_modal::ModalError),
    /// The static equilibrium cannot be found.
    #[error("{0}")]
    Equilibrium(#[from] sulky_mech::EquilibriumError),
    /// Two models cannot be compared.
    #[error("{0}")]
    Compare(#[from] sulky_mech::CompareError),
    /// A swept range that cannot be read or evaluated.
    #[error("the range {0}")]
    Range(#[from] sulky_study::RangeError),
    /// A bound of an optimisation that cannot be read or evaluated.
    #[error("the bound {0}")]
    Bound(#[from] sulky_study::BoundError),
    /// The sweep could not run (its worker threads could not start).
    #[error("{0}")]
    Sweep(#[from] sulky_study::ThreadsError),
    /// The sweep was stopped by its progress callback ([`Model::sweep_grid`](crate::Model::sweep_grid))
    /// after `done` of its `total` cases.
    #[error("the sweep was interrupted after {done} of {total} cases")]
    Interrupted {
        /// Cases evaluated.
        done: usize,
        /// Cases in the grid.
        total: usize,
    },
    /// A sweep or optimisation that cannot be set up on this model: a metric it cannot
    /// evaluate, a name that is not a parameter, a dense path above the memory budget.
    #[error("{0}")]
    Setup(#[from] sulky_study::SetupError),
    /// The optimisation found no point where its objective can be evaluated, or its settings
    /// are out of range.
    #[error("{0}")]
    Optimize(#[from] sulky_study::OptimizeError),
}

/// What the facade returns.
pub type Result<T, E = Error> = std::result::Result<T, E>;
