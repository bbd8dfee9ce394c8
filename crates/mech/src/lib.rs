//! sulky mechanics: from a validated model to equations of motion.
//!
//! [`derive()`] turns a [`Model`](sulky_model::Model) into [`Equations`]: one residual per
//! coordinate, `r_i(q, q', q'', u, u', u'', t; p) = 0`, with parameters and inputs kept
//! symbolic. Energy formulations (components and `lagrangian:`) go through the Euler–Lagrange
//! equations with Rayleigh dissipation,
//!
//! ```text
//! d/dt(∂T/∂q_i') − ∂T/∂q_i + ∂V/∂q_i + ∂D/∂q_i' − Q_i = 0,
//! ```
//!
//! hand-derived `equations:` become `lhs − rhs`, and `matrices:` become `M q'' + C q' + K q − F`.
//! All three land in the same form, so every later stage (assembly of M, C, K, comparison,
//! simulation) treats them alike. [`assemble`](Equations::assemble) extracts M, C, K and the
//! forcing when the residuals are linear in the coordinates and their rates.

mod assemble;
mod budget;
pub mod compare;
mod component;
mod contributions;
mod derive;
mod equations;
mod equilibrium;
mod linearise;
mod quantities;
mod stamp;
mod structure;

pub use assemble::{
    Assembled, Dynamics, EvaluationError, InputColumns, InputError, MASS_RTOL, NumericError,
    NumericMatrices, NumericMatrix, SymbolicMatrix, negligible_mass,
};
pub use budget::{MEMORY_BUDGET, bytes_text};
pub use compare::{CompareError, Comparison, Difference, Measure, Variable, compare};
pub use component::planar::planar_diagnostics;
pub use contributions::{ComponentMatrices, ComponentsError, component_matrices};
pub use derive::{derivations_on_this_thread, derive};
pub use equations::{Equations, Formulation};
pub use equilibrium::{
    Chosen, DEFAULT_SEARCH_LIMIT, Equilibrium, EquilibriumError, OperatingPoint,
};
pub use linearise::{LineariseError, Linearised};
pub use quantities::{Quantity, QuantityError};
pub use stamp::{NotStampable, stamp};
pub use structure::{structure_diagnostics, unused_inputs};
