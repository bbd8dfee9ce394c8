//! sulky parameter studies.

pub mod active;
pub mod comfort;
mod conic;
pub mod evaluate;
mod family;
pub mod grid;
pub mod metric;
pub mod optimize;
pub mod quantity;
pub mod range;
pub mod sweep;
pub mod table;
mod transient;

pub use active::{Active, ActiveError, Force, Limit, Objective, Parametrisation, Problem};
pub use conic::SolverReport;
pub use evaluate::{Evaluator, Path, Values};
pub use grid::{Grid, MAX_CASES, Shard};
pub use metric::{Metric, Part};
pub use optimize::{Bound, BoundError, OptimizeError, Optimum, Side, Space, minimize};
pub use range::{Kind, Range, RangeError};
pub use sweep::{BLOCK, Block, Extremes, Results, csv, extremes, fingerprint, run, run_blocks};
pub use table::{Row, check_row, csv_field, parse_row};
