//! sulky time integration.
//!
//! Every method implements [`Stepper`] and runs under one driver, [`solve`], which writes
//! output on the requested grid through the method's dense output and checks the state after
//! every step. The problems are those of the compiled model, `sulky-system`: first-order
//! systems `E·y' = f(t, y)` ([`System`]) and, for the Newmark family, the second-order residual
//! form ([`SecondOrder`]), both of which [`Mechanical`] implements. [`simulate`] is the plan
//! from user settings ([`Settings`]) to a trajectory: it picks the method, checks the settings
//! and writes the outputs.
//!
//! | method | file | kind |
//! |---|---|---|
//! | `rk4` | [`rk4`] | explicit, fixed step, order 4 |
//! | `dopri5`, `ode45` | [`dopri5`] | explicit, adaptive 5(4), dense output |
//! | `newmark`, `linear-acceleration` | [`newmark`] | implicit, fixed step, order 2 |
//! | `hht` | [`hht`] | implicit, fixed step, order 2, numerical damping |
//! | `generalized-alpha` | [`generalized_alpha`] | implicit, fixed step, order 2, ρ∞ |
//! | `rodas4` | [`rodas4`] | linearly implicit (Rosenbrock), adaptive 4(3), L-stable, stiff ODEs and index-1 DAEs with a constant mass matrix |
//! | `exact` | [`exact`] | matrix exponential of a linear time-invariant model |
//!
//! # Example
//!
//! A mass on a spring released from x₀ at rest moves as x(t) = x₀·cos(ωt) with ω = √(k/m).
//! Derive its equations, integrate them with Dormand–Prince, then change k (no new
//! derivation) and integrate again:
//!
//! ```
//! use sulky_ode::{Options, dopri5::Dopri5, solve};
//! use sulky_system::Mechanical;
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let text = "
//! sulky: 1
//! name: oscillator
//! parameters:
//!   m: 2 [kg]
//!   k: 50 [N/m]
//! coordinates:
//!   x: {unit: m, initial: 0.01}
//! components:
//!   - {type: mass, coordinate: x, value: m}
//!   - {type: spring, between: [x, 0], stiffness: k}
//! ";
//! let model = sulky_model::load_str(text, "<doc>", &[])?;
//! let mut mech = Mechanical::new(&mut sulky_mech::derive(&model)?)?;
//! let options = Options { t_end: 3.0, rtol: 1e-10, atol: 1e-12, ..Options::default() };
//! for (k, omega) in [(50.0, 5.0_f64), (200.0, 10.0)] {
//!     mech.set_parameter("k", k)?;
//!     let y0 = mech.initial_state(); // [x, x']
//!     let sol = solve(&mut Dopri5::new(), &mut mech, &y0, &options, &mut |_| {})?;
//!     let (x, v) = (sol.last()[0], sol.last()[1]);
//!     assert!((x - 0.01 * (omega * 3.0).cos()).abs() < 1e-9);
//!     assert!((v + 0.01 * omega * (omega * 3.0).sin()).abs() < 1e-8);
//! }
//! # Ok(())
//! # }
//! ```

#![allow(
    clippy::needless_range_loop,
    reason = "index loops over several parallel arrays read clearer in numerical kernels"
)]

// The source is grouped by role: `methods/` (one file per method, and Dormand–Prince's
// fixed-size kernel) and `driver/` (the solve loop and the plan from settings to a
// trajectory). The modules keep their paths at the crate root. The problems and the linear
// algebra under them are `sulky-system`'s.
mod driver;
mod methods;

use driver::{error, outputs, plan, solve, stats, switching};
pub use methods::{alpha, dopri5, exact, expm, generalized_alpha, hht, newmark, rk4, rodas4};
use methods::{exact_fixed, fixed_rhs};

pub use error::SolveError;

pub use fixed_rhs::MAX_FIXED;
pub use outputs::{OutputError, Outputs};
pub use plan::{
    EXACT_AUTO_LIMIT, MAX_ROWS, Method, RTOL_MIN, Setting, Settings, SettingsError, Simulation,
    Stopped, T_END_MAX, UnknownMethod, simulate, simulate_partial,
};
pub use solve::{Options, Output, Solution, Stepper, solve, solve_partial};
pub use stats::Stats;
/// The most memory a solve's matrices may take (1 GiB). A method whose matrices would need more
/// refuses at its start, before allocating, with the figure and the methods that fit.
pub use sulky_mech::MEMORY_BUDGET;
#[doc(no_inline)]
pub use sulky_system::{Mechanical, SecondOrder, System};
