//! The driver every method runs under (`solve`), the plan from settings to a trajectory
//! (`plan`: method choice, output grid, the form of the problem), what a solve cost, why it
//! stopped, and the extra output columns computed from a trajectory.

pub(crate) mod error;
pub(crate) mod outputs;
pub(crate) mod plan;
pub(crate) mod solve;
pub(crate) mod stats;
pub(crate) mod switching;
