//! Why an analysis could not be done, in words that name the coordinate and the fix.

/// Errors of the modal analysis and the frequency response.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ModalError {
    /// The model's equations could not be derived (the text holds the rendered diagnostics).
    #[error("the equations cannot be derived:\n{0}")]
    Derive(String),
    /// The matrices cannot be used: not constant of the parameters, or singular where the
    /// analysis needs them regular (the text says which coordinates and the fix).
    #[error("{0}")]
    Matrices(String),
    /// An entry of M, C or K of a linear model that cannot be evaluated.
    #[error(
        "{matrix}[{row}][{column}] cannot be evaluated: {source}\n  = help: check the parameters in the equation of `{row}` (a division by zero?)"
    )]
    Entry {
        /// `M`, `C` or `K`.
        matrix: &'static str,
        /// The row's coordinate.
        row: String,
        /// The column's coordinate.
        column: String,
        /// Why.
        #[source]
        source: sulky_mech::EvaluationError,
    },
    /// A nonlinear model cannot be linearised about its operating point.
    #[error("{0}")]
    Linearise(#[from] sulky_mech::LineariseError),
    /// The components' shares of M, C and K cannot be had at the operating point.
    #[error("{0}")]
    Components(#[from] sulky_mech::ComponentsError),
    /// A model without coordinates.
    #[error("the model has no coordinates, so it has no modes")]
    Empty,
    /// Matrices of different sizes, or labels that do not match them.
    #[error("{0}")]
    Shape(String),
    /// An entry that is NaN or infinite.
    #[error(
        "{matrix}[{row}][{column}] is {value}, not a finite number\n  = help: check the parameters that enter the equation of `{row}` (a division by zero?)"
    )]
    NotFinite {
        /// `M`, `C` or `K`.
        matrix: &'static str,
        /// The row's coordinate.
        row: String,
        /// The column's coordinate.
        column: String,
        /// The value.
        value: f64,
    },
    /// The equations do not determine some coordinates (a singular matrix pencil).
    #[error("{0}")]
    Undetermined(String),
    /// An eigenvalue iteration did not converge.
    #[error(
        "the {0} did not converge\n  = help: this is rare; check the matrices for entries that differ by many orders of magnitude (mixed units?)"
    )]
    NoConvergence(&'static str),
    /// The model is too large for the requested analysis.
    #[error("{0}")]
    TooLarge(String),
    /// An unknown or unusable input or output of a frequency response.
    #[error("{0}")]
    Port(String),
    /// An output quantity (such as `force(NAME)`) that cannot be read or linearised.
    #[error("{0}")]
    Quantity(#[from] sulky_mech::QuantityError),
    /// The dynamic stiffness K − ω²M + iωC is singular at a frequency of the grid.
    #[error(
        "K − ω²M + iωC is singular at {freq_hz} Hz (ω = {omega} rad/s): {why}\n  = help: {help}"
    )]
    Singular {
        /// The frequency in Hz.
        freq_hz: f64,
        /// The angular frequency in rad/s.
        omega: f64,
        /// The likely cause.
        why: String,
        /// What to do.
        help: String,
    },
    /// Settings out of range.
    #[error("invalid settings: {0}")]
    Settings(String),
}

/// Why the inputs of a [`System`](crate::System) cannot drive a frequency response.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum InputsError {
    /// A nonlinear model whose linearisation was not taken (its inputs enter with coefficients
    /// that depend on the state).
    #[error(
        "the inputs do not enter with constant coefficients; a frequency response needs them to"
    )]
    NotConstant,
    /// An input of a linear model that does not enter linearly with constant coefficients.
    #[error("{0}")]
    Input(#[from] sulky_mech::InputError),
}
