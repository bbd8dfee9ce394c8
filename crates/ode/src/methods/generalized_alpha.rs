//! Generalised-α (J. Chung and G. M. Hulbert, J. Appl. Mech. 60, 1993): second-order accurate
//! with the high-frequency spectral radius set directly by ρ∞ ∈ [0, 1] and minimal
//! low-frequency damping for that choice.

use crate::alpha::{AlphaMethod, AlphaParameters};
use crate::error::SolveError;

/// Generalised-α with spectral radius ρ∞ at infinite frequency.
pub fn generalized_alpha(rho_inf: f64) -> Result<AlphaMethod, SolveError> {
    if !(0.0..=1.0).contains(&rho_inf) {
        return Err(SolveError::Unsupported(format!(
            "rho-inf must lie in [0, 1], not {rho_inf}"
        )));
    }
    let alpha_m = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0);
    let alpha_f = rho_inf / (rho_inf + 1.0);
    let gamma = 0.5 - alpha_m + alpha_f;
    Ok(AlphaMethod::with_parameters(
        "generalized-alpha",
        AlphaParameters {
            alpha_m,
            alpha_f,
            beta: 0.25 * (1.0 - alpha_m + alpha_f).powi(2),
            gamma,
        },
    ))
}
