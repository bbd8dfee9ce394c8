//! sulky: a multi-degree-of-freedom Lagrangian modeling engine for lumped mechanical systems.
//!
//! This facade re-exports the workspace's crates under short names, so a user depends on one
//! crate:
//!
//! | path | crate | what it does |
//! |---|---|---|
//! | `sulky::expr` | sulky-expr | expressions: parsing, the symbolic DAG, ∂/∂x, d/dt, tapes |
//! | `sulky::units` | sulky-units | dimensions and units |
//! | `sulky::model` | sulky-model | YAML model files, validated, with located diagnostics |
//! | `sulky::mech` | sulky-mech | equations of motion, M, C, K, linearisation, comparison |
//! | `sulky::ode` | sulky-ode | time integration |
//! | `sulky::modal` | sulky-modal | modes, stability, diagnosis, frequency response |
//! | `sulky::study` | sulky-study | sweeps and optimisation |
//! | `sulky::plot` | sulky-plot | PNG charts |
//!
//! ```
//! let model = sulky::model::load_str(
//!     "sulky: 1\ncoordinates: {x: {unit: m}}\ncomponents:\n  - {type: mass, coordinate: x, value: \"2 [kg]\"}\n  - {type: spring, between: [x, 0], stiffness: \"8 [N/m]\"}\n",
//!     "sdof.yaml",
//!     &[],
//! )
//! .unwrap();
//! let system = sulky::modal::System::from_model(&model, &[]).unwrap();
//! let analysis = sulky::modal::analyse(&system, &sulky::modal::Settings::default()).unwrap();
//! // ω = √(k/m) = 2 rad/s.
//! assert!((analysis.modes[0].natural_frequency.unwrap() - 2.0).abs() < 1e-12);
//! ```
//!
//! The command line is the `sulky` binary.

pub use sulky_expr as expr;
pub use sulky_mech as mech;
pub use sulky_modal as modal;
pub use sulky_model as model;
pub use sulky_ode as ode;
pub use sulky_plot as plot;
pub use sulky_study as study;
pub use sulky_units as units;
