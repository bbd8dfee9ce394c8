//! sulky parameter studies.

pub mod evaluate;
mod family;
pub mod grid;
pub mod metric;
pub mod range;
pub mod sweep;
mod transient;

pub use evaluate::{Evaluator, Path, Values};
pub use grid::{Grid, MAX_CASES, Shard};
pub use metric::{Metric, Part};
pub use range::{Kind, Range, RangeError};
pub use sweep::{CaseResult, Extremes, csv, csv_field, extremes, fingerprint, run};
