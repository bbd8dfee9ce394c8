//! sulky time integration.
//!
//! Every method implements [`Stepper`] and runs under one driver, [`solve`], which writes
//! output on the requested grid through the method's dense output and checks the state after
//! every step. Problems are first-order systems `E·y' = f(t, y)` ([`System`]); mechanical
//! models also expose their second-order residual form ([`SecondOrder`]) for the Newmark
//! family. [`Mechanical`] turns derived equations of motion into both.
//!
//! | method | file | kind |
//! |---|---|---|
//! | `rk4` | [`rk4`] | explicit, fixed step, order 4 |
//! | `dopri5`, `ode45` | [`dopri5`] | explicit, adaptive 5(4), dense output |
//! | `newmark`, `linear-acceleration` | [`newmark`] | implicit, fixed step, order 2 |
//! | `hht` | [`hht`] | implicit, fixed step, order 2, numerical damping |
//! | `generalized-alpha` | [`generalized_alpha`] | implicit, fixed step, order 2, ρ∞ |
//! | `rodas4` | [`rodas4`] | linearly implicit (Rosenbrock), adaptive 4(3), L-stable, stiff ODEs and index-1 DAEs with a constant mass matrix |
//! | `exact` | [`exact`] | matrix exponential of a linear time-invariant model |

#![allow(
    clippy::needless_range_loop,
    reason = "index loops over several parallel arrays read clearer in numerical kernels"
)]

mod affine;
pub mod alpha;
pub mod dopri5;
mod error;
pub mod exact;
pub mod expm;
pub mod factor;
pub mod generalized_alpha;
pub mod harmonic;
pub mod hht;
pub mod linalg;
mod linear_rhs;
mod mechanical;
pub mod newmark;
mod outputs;
mod plan;
pub mod rk4;
pub mod rodas4;
mod rows;
mod solve;
pub mod sparse;
mod stats;
mod system;

pub use error::{EvalError, SolveError};

/// The most memory a solve's matrices may take (1 GiB). A method whose matrices would need more
/// refuses at its start, before allocating, with the figure and the methods that fit.
pub const MEMORY_BUDGET: u64 = 1 << 30;
pub use linear_rhs::{LinearRhs, MAX_FIXED, Wave};
pub use mechanical::{Lti, Mechanical};
pub use outputs::Outputs;
pub use plan::{
    EXACT_AUTO_LIMIT, MAX_ROWS, Method, RTOL_MIN, Setting, Settings, SettingsError, Simulation,
    Stopped, T_END_MAX, simulate, simulate_partial,
};
pub use solve::{Options, Output, Solution, Stepper, solve, solve_partial};
pub use stats::Stats;
pub use system::{JacobianWork, SecondOrder, System};
