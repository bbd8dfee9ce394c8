//! sulky's compiled model: derived equations of motion as numbers a computation can use.
//!
//! [`Mechanical`] compiles a model's [`sulky_mech::Equations`] once, with the parameters as
//! the tapes' inputs, into everything its consumers evaluate: the residual
//! r(t, q, q', q'') and its tangents (numeric M, C, K), the forcing split into a constant, a
//! ramp and sinusoids ([`harmonic`], [`LinearRhs`]), the massless reduction, the first-order
//! form and its linear time-invariant form ([`Lti`]). Changing a parameter
//! ([`Mechanical::set_parameter`]) updates it in place, without deriving again.
//!
//! The time integrators (`sulky-ode`) work on the two problem traits defined here, [`System`]
//! (first order, `E·y' = f(t, y)`) and [`SecondOrder`] (the residual form); the studies
//! (`sulky-study`) read the forcing split and the matrices for their fast paths. The linear
//! algebra under it ([`linalg`]: small dense LU; [`sparse`] and [`factor`]: fixed-pattern
//! sparse matrices and their factorisation) is shared by those crates, and
//! [`linalg::complex`] solves the complex systems K − ω²M + iωC of steady states and
//! frequency responses.
//!
//! | module | what |
//! |---|---|
//! | [`mechanical`](Mechanical) | the compiled model and its massless reduction |
//! | [`System`], [`SecondOrder`] | the problems the methods integrate |
//! | [`harmonic`] | the forcing on the basis 1, t, sin ω t, cos ω t |
//! | [`LinearRhs`] | the numeric first-order form y' = A y + c + d t + Σ waves |
//! | [`linalg`], [`sparse`], [`factor`] | the linear algebra |
//!
//! # Example
//!
//! The numeric M, C, K of a mass on a spring and damper, before and after changing k:
//!
//! ```
//! use sulky_system::Mechanical;
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let text = "
//! sulky: 1
//! name: oscillator
//! parameters:
//!   m: 2 [kg]
//!   c: 3 [N*s/m]
//!   k: 50 [N/m]
//! coordinates:
//!   x: {unit: m}
//! components:
//!   - {type: mass, coordinate: x, value: m}
//!   - {type: damper, between: [x, 0], coefficient: c}
//!   - {type: spring, between: [x, 0], stiffness: k}
//! ";
//! let model = sulky_model::load_str(text, "<doc>", &[])?;
//! let mut mech = Mechanical::new(&mut sulky_mech::derive(&model)?)?;
//! let (m, c, k) = mech.matrices()?;
//! assert_eq!((m[(0, 0)], c[(0, 0)], k[(0, 0)]), (2.0, 3.0, 50.0));
//! mech.set_parameter("k", 80.0)?;
//! assert_eq!(mech.matrices()?.2[(0, 0)], 80.0);
//! # Ok(())
//! # }
//! ```

#![allow(
    clippy::needless_range_loop,
    reason = "index loops over several parallel arrays read clearer in numerical kernels"
)]

mod affine;
mod error;
pub mod factor;
pub mod harmonic;
pub mod linalg;
mod linear_rhs;
mod mechanical;
mod rows;
pub mod sparse;
mod system;

pub use error::{CompileError, EvalError, ProblemError};
pub use linear_rhs::{LinearRhs, Wave};
pub use mechanical::{DenseMatrices, Lti, Mechanical};
/// The most memory one computation's matrices may take (1 GiB): a form whose matrices would
/// need more is refused before it allocates, with the figure.
pub use sulky_mech::MEMORY_BUDGET;
pub use system::{JacobianWork, SecondOrder, System, TimeSpan};
