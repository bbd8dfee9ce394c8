//! Newmark-β: average acceleration (β = ¼, γ = ½: unconditionally stable, no numerical
//! damping, period elongation Ω/(2·atan(Ω/2)) at Ω = ωh) and linear acceleration (β = ⅙,
//! γ = ½: conditionally stable, Ω < 2√3). N. M. Newmark, J. Eng. Mech. Div. 85 (1959).

use crate::alpha::{AlphaMethod, AlphaParameters};

/// The average-acceleration (trapezoidal) Newmark method.
pub fn average_acceleration() -> AlphaMethod {
    AlphaMethod::with_parameters(
        "newmark",
        AlphaParameters {
            alpha_m: 0.0,
            alpha_f: 0.0,
            beta: 0.25,
            gamma: 0.5,
        },
    )
}

/// The linear-acceleration Newmark method.
pub fn linear_acceleration() -> AlphaMethod {
    AlphaMethod::with_parameters(
        "linear-acceleration",
        AlphaParameters {
            alpha_m: 0.0,
            alpha_f: 0.0,
            beta: 1.0 / 6.0,
            gamma: 0.5,
        },
    )
}
