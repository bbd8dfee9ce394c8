//! HHT-α (Hilber, Hughes and Taylor, Earthquake Eng. Struct. Dyn. 5, 1977): second-order
//! accurate, unconditionally stable, with numerical damping of high frequencies controlled by
//! α ∈ [−⅓, 0]; the spectral radius as ωh → ∞ is (1 + α)/(1 − α).

use crate::alpha::{AlphaMethod, AlphaParameters};
use crate::error::SolveError;

/// HHT-α with α in [−⅓, 0] (Hilber's sign convention; α = 0 is average acceleration).
pub fn hht(alpha: f64) -> Result<AlphaMethod, SolveError> {
    if !(-1.0 / 3.0..=0.0).contains(&alpha) {
        return Err(SolveError::Unsupported(format!(
            "HHT alpha must lie in [-1/3, 0], not {alpha}"
        )));
    }
    Ok(AlphaMethod::with_parameters(
        "hht",
        AlphaParameters {
            alpha_m: 0.0,
            alpha_f: -alpha,
            beta: 0.25 * (1.0 - alpha) * (1.0 - alpha),
            gamma: 0.5 - alpha,
        },
    ))
}
