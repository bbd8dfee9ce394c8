//! The integration methods: each implements [`crate::Stepper`] and runs under the driver.

pub mod alpha;
pub mod dopri5;
pub mod exact;
pub(crate) mod exact_fixed;
pub mod expm;
pub(crate) mod fixed_rhs;
pub mod generalized_alpha;
pub mod hht;
pub mod newmark;
pub mod rk4;
pub mod rodas4;
