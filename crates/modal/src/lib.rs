//! sulky modal analysis: modes, damped eigenvalues, stability classes, blame and frequency
//! response of M q'' + C q' + K q = Σ B_k u⁽ᵏ⁾.
//!
//! [`System::from_model`] takes a model file's M, C, K (its linearisation when it is
//! nonlinear) and the input columns; each component's share of the matrices, a second
//! derivation, is added on demand ([`System::with_components`]). [`analyse`] finds every
//! eigenvalue and puts it in one [`Class`]:
//!
//! - C = 0 with symmetric K and positive definite M: the symmetric generalised problem
//!   Kφ = ω²Mφ by Cholesky reduction ([`undamped_modes`] gives the mass-normalised shapes);
//! - classically damped models (the undamped modes decouple C, as Rayleigh damping does):
//!   the same symmetric problem, and each mode's λ² + (φᵀCφ)λ + ω² = 0;
//! - otherwise the 2n × 2n state matrix, or, when M is singular (massless coordinates), the
//!   generalised pencil by QZ, where massless coordinates give infinite eigenvalues;
//! - above a few thousand coordinates, the lowest modes by shift-invert Lanczos on faer's
//!   sparse Cholesky ([`lowest_undamped_modes`]).
//!
//! The design decision worth knowing: how many eigenvalues are zero (rigid-body) or infinite
//! (massless) is decided from the ranks of K, C and M and their Jordan structure, not from how
//! small a computed eigenvalue is. A free mass has a defective zero eigenvalue whose computed
//! value is ±√(ε‖A‖), eight orders of magnitude above rounding, and no single tolerance tells it
//! from a soft spring. Counting by rank also says which rigid-body modes drift (Jordan blocks)
//! and which inputs push them. The remaining eigenvalues are classed by the sign of Re λ with a
//! tolerance relative to |λ|; every tolerance is relative to norms of the matrices, which are
//! normalised first (see `eigen.rs`).
//!
//! [`diagnose`] explains unstable and rigid-body modes in sentences that name the spring or
//! the matrix entries and the fix; [`Report`] prints the table and the diagnosis as text,
//! Markdown or JSON ([`Report::of_model`] computes the components' shares when a mode is
//! unstable, so that the diagnosis names the spring). [`frequency_response`] evaluates (K − ω²M + iωC)⁻¹ applied to an input's
//! columns over a [`Grid`], with the workspace allocated once ([`FrfSolver`]).
//!
//! # Example
//!
//! A damped mass on a spring has ωₙ = √(k/m) and ζ = c / (2√(km)), and at ωₙ its
//! receptance from a force is X/F = 1/(iωₙc):
//!
//! ```
//! use sulky_modal::{Class, Grid, Settings, System, Verdict, analyse, c64, frequency_response};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let text = "
//! sulky: 1
//! name: damped oscillator
//! parameters:
//!   m: 2 [kg]
//!   k: 50 [N/m]
//!   c: 2 [N*s/m]
//! coordinates:
//!   x: {unit: m}
//! inputs:
//!   F: 1 [N] * sin(5 [rad/s] * t)
//! components:
//!   - {type: mass, coordinate: x, value: m}
//!   - {type: spring, between: [x, 0], stiffness: k}
//!   - {type: damper, between: [x, 0], coefficient: c}
//!   - {type: force, at: x, value: F}
//! ";
//! let model = sulky_model::load_str(text, "<doc>", &[])?;
//! let system = System::from_model(&model, &[])?;
//! let analysis = analyse(&system, &Settings::default())?;
//! assert_eq!(analysis.verdict(), Verdict::AsymptoticallyStable);
//! let mode = &analysis.modes[0];
//! assert_eq!(mode.class, Class::Stable);
//! assert!((mode.natural_frequency.unwrap() - 5.0).abs() < 1e-12); // √(50/2)
//! assert!((mode.damping_ratio.unwrap() - 0.1).abs() < 1e-12); // 2 / (2·√(50·2))
//!
//! let f_n = 5.0 / (2.0 * std::f64::consts::PI);
//! let grid = Grid { from_hz: f_n, to_hz: f_n, points: 1, logarithmic: false };
//! let h = frequency_response(&system, "F", "x", &grid)?.values[0];
//! assert!((h - c64::new(0.0, -0.1)).norm() < 1e-12); // 1 / (i·5·2) m/N
//! # Ok(())
//! # }
//! ```

mod blame;
mod classical;
mod eigen;
mod error;
mod frf;
mod lanczos;
mod linalg;
mod modes;
mod report;
mod shape;
mod structure;
mod system;
mod undamped;
mod words;

pub use blame::{Diagnosis, Severity, diagnose};
pub use error::{InputsError, ModalError};
pub use faer::c64;
pub use frf::{
    BAND_WIDEST, Combination, FrequencyResponse, FrfSolver, Grid, SPARSE_ABOVE, frequency_response,
};
pub use modes::{Analysis, Class, Eigenvalue, Method, Mode, Settings, Verdict, analyse};
pub use report::Report;
pub use sulky_mech::{Chosen, OperatingPoint};
pub use system::{Origin, System};
pub use undamped::{UndampedModes, lowest_undamped_modes, undamped_modes};
pub use words::{describe, dominant};
