//! sulky parameter studies: sweeps and optimisation over a model's parameters, its equations
//! derived once and only the parameters changed from case to case.
//!
//! A sweep expands [`Range`]s (`k=linspace(10, 2000, 399)`, `logspace`, `range`, lists; a later
//! range may read the values chosen before it) into a [`Grid`] of cases. An [`Evaluator`]
//! computes the [`Metric`]s of one case: `amplitude(x)`, the steady-state amplitude through the
//! frequency response; `peak(EXPR)`, `rms(EXPR)` and the ISO 2631-1 weighted `rms_wk(...)`
//! ([`comfort`]) over a simulated window; `max_re_eigenvalue` and `min_damping_ratio` from the
//! modes; and expressions combining them. It picks the fastest way to do so once for the whole
//! sweep ([`Path`]). [`run`] evaluates a [`Shard`] of the grid in parallel, results in case
//! order whatever the thread count, and [`csv`] writes them as the rows that [`table`] reads
//! back for `merge` and `--resume`. [`minimize`] finds the passive parameter values that
//! minimise a metric inside [`Bound`]s (a grid, then bounded Nelder–Mead), and
//! [`active::optimise`] the actuator force within a bound that minimises a response (a convex
//! problem, solved by Clarabel).
//!
//! # Example
//!
//! Sweep the stiffness of an undamped mass on a spring whose base moves as
//! Y·sin(ωt): the steady-state amplitude is Y·k / |k − mω²|.
//!
//! ```
//! use sulky_study::{Evaluator, Grid, Metric, Range, Shard};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let text = "
//! sulky: 1
//! name: base-excited oscillator
//! parameters:
//!   m: 1 [kg]
//!   k: 100 [N/m]
//! coordinates:
//!   x: {unit: m}
//! inputs:
//!   y: 0.01 [m] * sin(5 [rad/s] * t)
//! components:
//!   - {type: mass, coordinate: x, value: m}
//!   - {type: spring, between: [x, y], stiffness: k}
//! ";
//! let model = sulky_model::load_str(text, "<doc>", &[])?;
//! let mut eqs = sulky_mech::derive(&model)?;
//! let mut range = Range::parse("k=[10, 100, 400]")?;
//! range.read_units(&model)?; // bare numbers in the unit `k` is written in: N/m
//! let grid = Grid::expand(&[range], &|n| eqs.parameter(n), model.units.resolver())?;
//! let metrics = [Metric::parse("amplitude(x)")?];
//! let settings = sulky_ode::Settings::default();
//! let evaluator = Evaluator::new(&model, &mut eqs, &grid.names, &metrics, settings, 0.0)?;
//! let results = sulky_study::run(&grid, Shard::ALL, &evaluator, 1, &|_| {})?;
//! for (case, result) in results.iter() {
//!     let k = grid.case(case)[0];
//!     let amplitude = result?[0];
//!     assert!((amplitude - 0.01 * k / (k - 25.0_f64).abs()).abs() < 1e-12);
//! }
//! assert_eq!(results.len(), 3);
//! # Ok(())
//! # }
//! ```

pub mod active;
pub mod comfort;
mod conic;
mod error;
pub mod evaluate;
pub mod grid;
pub mod metric;
pub mod optimize;
pub mod quantity;
pub mod range;
pub mod sweep;
pub mod table;

pub use active::{Active, ActiveError, Force, Limit, Objective, Parametrisation, Problem};
pub use conic::SolverReport;
pub use error::{CaseError, SetupError};
pub use evaluate::{Evaluator, Path, Values};
pub use grid::{Grid, MAX_CASES, Shard, ShardError};
pub use metric::{Metric, Part};
pub use optimize::{Bound, BoundError, OptimizeError, Optimum, Side, Space, minimize};
pub use range::{Kind, Range, RangeError};
pub use sweep::{
    BLOCK, Block, Extremes, Results, RunError, ThreadsError, csv, extremes, fingerprint, run,
    run_blocks,
};
pub use table::{NumberProblem, Row, RowError, check_row, check_values, csv_field, parse_row};
