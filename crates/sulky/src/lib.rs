//! sulky: a multi-degree-of-freedom Lagrangian modeling engine for lumped mechanical systems,
//! as one library.
//!
//! A model (masses, inertias, springs, dampers, forces, prescribed motions) is written in YAML;
//! [`Model`] reads and validates it, derives its equations of motion symbolically once, and
//! answers from them: numeric M, C, K, modes and stability with the reason for any instability,
//! simulation, frequency responses, sweeps and optimisation. Parameters are SI numbers that can
//! be changed without deriving again.
//!
//! ```
//! # fn main() -> Result<(), sulky::Error> {
//! let text = r#"
//! sulky: 1
//! name: base-excited oscillator
//! parameters:
//!   m: 2 [kg]
//!   k: 50 [N/m]
//!   c: 0.4 [N*s/m]
//! coordinates:
//!   x: {unit: m, initial: 0.01}
//! inputs:
//!   x1: 0.002 [m] * sin(3 [rad/s] * t)
//! components:
//!   - {type: mass, coordinate: x, value: m}
//!   - {type: spring, between: [x, x1], stiffness: k}
//!   - {type: damper, between: [x, x1], coefficient: c}
//! "#;
//! let model = sulky::Model::from_yaml_str(text)?;
//! let model = model.with_parameter("k", 60.0)?; // SI: N/m
//!
//! let mck = model.matrices()?; // dense faer matrices in coordinate order
//! assert_eq!(mck.coordinates, ["x"]);
//! assert_eq!(mck.k[(0, 0)], 60.0);
//!
//! let modes = model.modes()?;
//! let f = modes.freq_hz()[0]; // |λ| / 2π = √(k/m) / 2π
//! assert!((f - (30.0_f64).sqrt() / (2.0 * std::f64::consts::PI)).abs() < 1e-9);
//! assert!(modes.stable());
//!
//! let sim = model.simulate(&sulky::SimulateOptions { t_end: 2.0, ..Default::default() })?;
//! let x: &[f64] = sim.column("x").unwrap();
//! assert_eq!(x.len(), sim.time().len());
//! assert_eq!(sim.columns(), ["x", "x'"]);
//!
//! // X/U = (k + iωc) / (k − ω²m + iωc) for a base motion u.
//! let h = model.frf("x1", "x", &[0.0, 3.0])?;
//! assert!((h[0].re - 1.0).abs() < 1e-12);
//! # Ok(())
//! # }
//! ```
//!
//! Sweeps and optimisation take their ranges, bounds and metrics in the command line's words
//! ([`Model::sweep`], [`Model::minimize`]). Every failure is one [`Error`], whose message names
//! the file position, parameter, coordinate or setting at fault, with its cause as
//! [`source`](std::error::Error::source).
//!
//! The engine's crates stay reachable under short names for work the facade does not cover:
//!
//! | path | crate | what it does |
//! |---|---|---|
//! | [`expr`] | sulky-expr | expressions: parsing, the symbolic DAG, ∂/∂x, d/dt, tapes |
//! | [`units`] | sulky-units | dimensions and units |
//! | [`model`] | sulky-model | YAML model files, validated, with located diagnostics |
//! | [`mech`] | sulky-mech | equations of motion, M, C, K, linearisation, comparison |
//! | [`system`] | sulky-system | the compiled model: numeric M, C, K, forcing, first-order form |
//! | [`ode`] | sulky-ode | time integration |
//! | [`modal`] | sulky-modal | modes, stability, diagnosis, frequency response |
//! | [`study`] | sulky-study | sweeps and optimisation |
//! | [`signal`] | sulky-signal | accelerometer recordings: spectra, sine fits, integration |
//!
//! The command line is the `sulky` binary.

mod compiled;
mod error;
mod results;
mod studies;

pub use compiled::Model;
pub use error::{Error, Result};
pub use results::{Matrices, Mck, Modes, Simulation, SparseMatrices};
pub use studies::{OptimizeOptions, Sweep, SweepGrid, SweepOptions};

/// A complex number, as faer's and num-complex's `Complex<f64>`.
pub use sulky_modal::c64 as Complex64;

/// How a model's equations compare with another's ([`Model::compare`]).
pub use sulky_mech::Comparison;
/// A static equilibrium ([`Model::equilibrium`]).
pub use sulky_mech::Equilibrium;
/// Settings of the modal analysis ([`Model::modes_with`]).
pub use sulky_modal::Settings as ModalOptions;
/// The integration method ([`SimulateOptions::method`]).
pub use sulky_ode::Method;
/// Settings of a simulation: method, end time, step, tolerances ([`Model::simulate`]).
pub use sulky_ode::Settings as SimulateOptions;
/// The result of an optimisation ([`Model::minimize`]).
pub use sulky_study::Optimum;

/// The faer matrix type of [`Matrices`].
pub use faer::Mat;

pub use sulky_expr as expr;
pub use sulky_mech as mech;
pub use sulky_modal as modal;
pub use sulky_model as model;
pub use sulky_ode as ode;
pub use sulky_signal as signal;
pub use sulky_study as study;
pub use sulky_system as system;
pub use sulky_units as units;
