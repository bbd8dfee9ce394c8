//! From settings to a trajectory: choosing the method, the output grid and the form of the
//! equations, running the solve, and writing the result in the model's coordinates.

use crate::error::SolveError;
use crate::solve::{Options, Output, Stepper, solve_partial};
use crate::stats::Stats;
use sulky_system::Mechanical;
use sulky_system::System;

/// The integration methods, as the command line and `simulate: method:` spell them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Exact for linear models (small enough for a dense exponential), rodas4 for a singular
    /// mass matrix that cannot be reduced, dopri5 otherwise.
    Auto,
    /// Matrix exponential ([`crate::exact`]).
    Exact,
    /// Dormand–Prince 5(4) ([`crate::dopri5`]).
    Dopri5,
    /// Dormand–Prince with MATLAB ode45's error test and defaults.
    Ode45,
    /// Classical Runge–Kutta ([`crate::rk4`]).
    Rk4,
    /// Average-acceleration Newmark ([`crate::newmark`]).
    Newmark,
    /// Linear-acceleration Newmark.
    LinearAcceleration,
    /// HHT-α ([`crate::hht`]).
    Hht,
    /// Chung–Hulbert generalised-α ([`crate::generalized_alpha`]).
    GeneralizedAlpha,
    /// Hairer and Wanner's RODAS4, stiff and DAE ([`crate::rodas4`]).
    Rodas4,
}

/// A method name that is none of [`Method::ALL`].
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown method `{name}`; the methods are {}",
    Method::ALL.map(|(_, n)| n).join(", ")
)]
pub struct UnknownMethod {
    /// The name given.
    pub name: String,
}

impl Method {
    /// Every method with its name.
    pub const ALL: [(Method, &'static str); 10] = [
        (Method::Auto, "auto"),
        (Method::Exact, "exact"),
        (Method::Dopri5, "dopri5"),
        (Method::Ode45, "ode45"),
        (Method::Rk4, "rk4"),
        (Method::Newmark, "newmark"),
        (Method::LinearAcceleration, "linear-acceleration"),
        (Method::Hht, "hht"),
        (Method::GeneralizedAlpha, "generalized-alpha"),
        (Method::Rodas4, "rodas4"),
    ];

    /// The method called `name`.
    pub fn from_name(name: &str) -> Result<Method, UnknownMethod> {
        Method::ALL
            .iter()
            .find(|(_, n)| *n == name)
            .map(|&(m, _)| m)
            .ok_or_else(|| UnknownMethod {
                name: name.to_string(),
            })
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        Method::ALL
            .iter()
            .find(|(m, _)| *m == self)
            .map(|&(_, n)| n)
            .unwrap_or("auto")
    }
}

/// What to simulate and how.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// The method.
    pub method: Method,
    /// End time (start is 0).
    pub t_end: f64,
    /// Fixed step.
    pub dt: Option<f64>,
    /// Output grid step (every step when absent).
    pub output_step: Option<f64>,
    /// Relative tolerance (default 1e-6; ode45: 1e-3).
    pub rtol: Option<f64>,
    /// Absolute tolerance (default 1e-9; ode45: 1e-6).
    pub atol: Option<f64>,
    /// HHT's α in [−⅓, 0].
    pub alpha: f64,
    /// Generalised-α's ρ∞ in [0, 1].
    pub rho_inf: f64,
    /// Step budget.
    pub max_steps: u64,
    /// Whether steps end on the switches of the equations (where abs, sign, min or max
    /// changes formula), rather than stepping across them.
    pub locate_switches: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            method: Method::Auto,
            t_end: 1.0,
            dt: None,
            output_step: None,
            rtol: None,
            atol: None,
            alpha: -0.1,
            rho_inf: 0.8,
            max_steps: 10_000_000,
            locate_switches: true,
        }
    }
}

/// The latest end time a simulation may have (10¹² s, about 31,700 years): beyond it the
/// steps and the output grid are not resolved in double precision against t.
pub const T_END_MAX: f64 = 1e12;

/// The smallest relative tolerance (what double precision can deliver, with a margin).
pub const RTOL_MIN: f64 = 1e-13;

/// The most output rows a simulation may write.
pub const MAX_ROWS: f64 = 1e8;

/// Which setting is out of range.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Setting {
    /// The method (a fixed-step one without a step).
    Method,
    /// The end time.
    TEnd,
    /// The fixed step.
    Dt,
    /// The output grid's step.
    OutputStep,
    /// The relative tolerance.
    Rtol,
    /// The absolute tolerance.
    Atol,
    /// The number of fixed steps the step makes (above the step budget).
    Steps,
    /// HHT's α.
    Alpha,
    /// Generalised-α's ρ∞.
    RhoInf,
    /// The step budget.
    MaxSteps,
}

/// A setting out of range, in words (naming the setting, never a command-line flag).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct SettingsError {
    /// The setting at fault.
    pub setting: Setting,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl Settings {
    /// Checks every setting and their combinations before any work: ranges, a step for a
    /// fixed-step method, and budgets (steps, output rows) that the request would exceed.
    pub fn validate(&self) -> Result<(), SettingsError> {
        let bad = |setting: Setting, message: String| Err(SettingsError { setting, message });
        let text = sulky_expr::shortest;
        if !(self.t_end > 0.0 && self.t_end <= T_END_MAX) {
            return bad(
                Setting::TEnd,
                format!(
                    "the end time must be positive and at most 1e12 s (about 31,700 years), not {}",
                    text(self.t_end)
                ),
            );
        }
        if let Some(h) = self.dt
            && !(h > 0.0 && h.is_finite())
        {
            return bad(
                Setting::Dt,
                format!(
                    "the step must be a positive number of seconds, not {}",
                    text(h)
                ),
            );
        }
        if let Some(h) = self.output_step {
            if !(h > 0.0 && h.is_finite()) {
                return bad(
                    Setting::OutputStep,
                    format!(
                        "the output step must be a positive number of seconds, not {}",
                        text(h)
                    ),
                );
            }
            if self.t_end / h > MAX_ROWS {
                return bad(
                    Setting::OutputStep,
                    format!(
                        "an output step of {} s over {} s is more than {} rows",
                        text(h),
                        text(self.t_end),
                        text(MAX_ROWS)
                    ),
                );
            }
        }
        if let Some(r) = self.rtol
            && !(RTOL_MIN..=1.0).contains(&r)
        {
            return bad(
                Setting::Rtol,
                format!(
                    "the relative tolerance must be from {} (what double precision resolves) to 1, not {}",
                    text(RTOL_MIN),
                    text(r)
                ),
            );
        }
        if let Some(a) = self.atol
            && !(a > 0.0 && a.is_finite())
        {
            return bad(
                Setting::Atol,
                format!(
                    "the absolute tolerance must be positive and finite, not {}",
                    text(a)
                ),
            );
        }
        if !(-1.0 / 3.0..=0.0).contains(&self.alpha) {
            return bad(
                Setting::Alpha,
                format!("HHT's alpha must be in [-1/3, 0], not {}", text(self.alpha)),
            );
        }
        if !(0.0..=1.0).contains(&self.rho_inf) {
            return bad(
                Setting::RhoInf,
                format!(
                    "generalised-alpha's rho-inf must be in [0, 1], not {}",
                    text(self.rho_inf)
                ),
            );
        }
        if self.max_steps == 0 {
            return bad(
                Setting::MaxSteps,
                "the step budget must be at least 1".into(),
            );
        }
        let fixed = matches!(
            self.method,
            Method::Rk4
                | Method::Newmark
                | Method::LinearAcceleration
                | Method::Hht
                | Method::GeneralizedAlpha
        );
        match self.dt {
            None if fixed => bad(
                Setting::Method,
                format!(
                    "{} is a fixed-step method: it needs a step",
                    self.method.name()
                ),
            ),
            Some(h) if fixed && (self.t_end / h).ceil() > self.max_steps as f64 => bad(
                Setting::Steps,
                format!(
                    "a step of {} s over {} s is {} steps, above the budget of {}",
                    text(h),
                    text(self.t_end),
                    text((self.t_end / h).ceil()),
                    self.max_steps
                ),
            ),
            _ => Ok(()),
        }
    }
}

pub(crate) use sulky_mech::bytes_text;

/// The largest state the automatic choice integrates exactly (the exponential is dense, O(n³)).
pub const EXACT_AUTO_LIMIT: usize = 400;

/// A trajectory in the model's coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct Simulation {
    /// Coordinate names.
    pub coordinates: Vec<String>,
    /// Output times.
    pub t: Vec<f64>,
    /// Per output time, every coordinate then every rate (2n values).
    pub states: Vec<f64>,
    /// The method used.
    pub method: &'static str,
    /// Work done.
    pub stats: Stats,
    /// What was done and what happened, as sentences.
    pub notes: Vec<String>,
}

impl Simulation {
    /// The values of coordinate `i` (or of its rate, for i ≥ n) over time.
    pub fn series(&self, i: usize) -> Vec<f64> {
        let w = 2 * self.coordinates.len();
        (0..self.t.len()).map(|k| self.states[k * w + i]).collect()
    }

    /// Column headers: t, each coordinate, each rate (`theta'`).
    pub fn header(&self) -> Vec<String> {
        std::iter::once("t".to_string())
            .chain(self.coordinates.iter().cloned())
            .chain(self.coordinates.iter().map(|c| format!("{c}'")))
            .collect()
    }
}

/// A simulation that stopped before its end: why, and the trajectory up to the last accepted
/// step (`None` when it failed before the first row, as on a bad request).
#[derive(Clone, Debug, PartialEq)]
pub struct Stopped {
    /// Why it stopped.
    pub error: SolveError,
    /// The rows computed before, in the model's coordinates.
    pub partial: Option<Box<Simulation>>,
}

/// Simulates `mech` from its initial state.
pub fn simulate(
    mech: &mut Mechanical,
    s: &Settings,
    progress: &mut dyn FnMut(f64),
) -> Result<Simulation, SolveError> {
    simulate_partial(mech, s, progress).map_err(|stopped| stopped.error)
}

/// [`simulate`], keeping the trajectory computed before a failure ([`Stopped`]).
pub fn simulate_partial(
    mech: &mut Mechanical,
    s: &Settings,
    progress: &mut dyn FnMut(f64),
) -> Result<Simulation, Stopped> {
    match solve_mechanical(mech, s, progress) {
        Ok((sim, None)) => Ok(sim),
        Ok((sim, Some(error))) => Err(Stopped {
            error,
            partial: (!sim.t.is_empty()).then(|| Box::new(sim)),
        }),
        Err(error) => Err(Stopped {
            error,
            partial: None,
        }),
    }
}

/// The method chosen and run, its rows written in the model's coordinates, with why it
/// stopped early if it did; an error when it could not start.
fn solve_mechanical(
    mech: &mut Mechanical,
    s: &Settings,
    progress: &mut dyn FnMut(f64),
) -> Result<(Simulation, Option<SolveError>), SolveError> {
    s.validate()
        .map_err(|e| SolveError::Unsupported(e.message))?;
    if let Some(why) = mech.no_dynamics() {
        return Err(SolveError::Model(why));
    }
    let mut notes: Vec<String> = mech.treatment();
    let method = match s.method {
        Method::Auto => {
            if mech.needs_dae_solver() {
                Method::Rodas4
            } else if mech.is_linear()
                && mech.switch_count() == 0
                && mech.dim() <= EXACT_AUTO_LIMIT
                && mech.linear_form().is_some()
            {
                Method::Exact
            } else {
                Method::Dopri5
            }
        }
        m => m,
    };
    if s.method == Method::Auto {
        notes.push(format!(
            "method {} chosen automatically ({})",
            method.name(),
            if method == Method::Exact {
                "the model is linear"
            } else if method == Method::Rodas4 {
                "the mass matrix is singular: a differential-algebraic system"
            } else if mech.is_linear() && mech.switch_count() > 0 {
                "the model is linear, but its forcing switches formula (abs, sign, min or max in t), which dopri5 ends its steps on and the matrix exponential cannot"
            } else if mech.is_linear() {
                "the model is linear but too large for a dense matrix exponential"
            } else {
                "the model is nonlinear"
            }
        ));
    }
    let second_order = matches!(
        method,
        Method::Newmark | Method::LinearAcceleration | Method::Hht | Method::GeneralizedAlpha
    );
    if !second_order && let Some(problem) = mech.first_order_problem() {
        return Err(SolveError::Unsupported(problem.to_string()));
    }
    let mut stepper: Box<dyn Stepper> = match method {
        Method::Auto | Method::Exact => Box::new(crate::exact::Exact::new()),
        Method::Dopri5 => Box::new(crate::dopri5::Dopri5::new()),
        Method::Ode45 => Box::new(crate::dopri5::Dopri5::ode45()),
        Method::Rk4 => Box::new(crate::rk4::Rk4::new()),
        Method::Newmark => Box::new(crate::newmark::average_acceleration()),
        Method::LinearAcceleration => Box::new(crate::newmark::linear_acceleration()),
        Method::Hht => Box::new(crate::hht::hht(s.alpha)?),
        Method::GeneralizedAlpha => {
            Box::new(crate::generalized_alpha::generalized_alpha(s.rho_inf)?)
        }
        Method::Rodas4 => Box::new(crate::rodas4::Rodas4::new()),
    };
    let ode45 = method == Method::Ode45;
    let output = match (s.output_step, method) {
        (Some(h), _) => Output::Every(h),
        (None, Method::Ode45) => Output::Refine(4),
        (None, _) => Output::Steps,
    };
    let options = Options {
        t0: 0.0,
        t_end: s.t_end,
        rtol: s.rtol.unwrap_or(if ode45 { 1e-3 } else { 1e-6 }),
        atol: s.atol.unwrap_or(if ode45 { 1e-6 } else { 1e-9 }),
        dt: s.dt,
        max_dt: None,
        output,
        max_steps: s.max_steps,
        locate_switches: s.locate_switches,
    };
    // The Newmark family integrates the full second-order form, massless coordinates included.
    let ((mut sol, mut failure), reduced) = if second_order {
        let n = mech.coordinates().len();
        let mut full = FullState(mech);
        let y0 = full.0.full_initial_state();
        debug_assert_eq!(y0.len(), 2 * n);
        (
            solve_partial(stepper.as_mut(), &mut full, &y0, &options, progress),
            false,
        )
    } else {
        let y0 = mech.initial_state();
        (
            solve_partial(stepper.as_mut(), mech, &y0, &options, progress),
            true,
        )
    };
    notes.extend(sol.notes.iter().cloned());
    let n = mech.coordinates().len();
    let mut states = vec![0.0; sol.t.len() * 2 * n];
    for k in 0..sol.t.len() {
        let out = &mut states[k * 2 * n..(k + 1) * 2 * n];
        let expanded = if reduced {
            mech.expand(sol.t[k], sol.state(k), out)
        } else {
            out.copy_from_slice(sol.state(k));
            mech.settle_massless_rates(sol.t[k], out)
        };
        if let Err(e) = expanded {
            // The rows before it stand; the first failure is the one to report.
            failure.get_or_insert(SolveError::evaluation(sol.t[k], e));
            sol.t.truncate(k);
            states.truncate(k * 2 * n);
            break;
        }
    }
    let sim = Simulation {
        coordinates: mech.coordinates().to_vec(),
        t: sol.t,
        states,
        method: sol.method,
        stats: sol.stats,
        notes,
    };
    Ok((sim, failure))
}

/// The mechanical model seen with its full state [q, q'] (for the second-order methods, which
/// handle massless coordinates themselves).
struct FullState<'a>(&'a mut Mechanical);

impl System for FullState<'_> {
    fn dim(&self) -> usize {
        2 * self.0.coordinates().len()
    }

    fn rhs(&mut self, _t: f64, _y: &[f64], _dy: &mut [f64]) -> Result<(), sulky_system::EvalError> {
        Err(sulky_system::EvalError(
            "the second-order methods do not evaluate a first-order right-hand side".into(),
        ))
    }

    fn label(&self, i: usize) -> String {
        let names = self.0.coordinates();
        let n = names.len();
        if i < n {
            names[i].clone()
        } else {
            format!("{}'", names[i - n])
        }
    }

    fn second_order(&mut self) -> Option<&mut dyn sulky_system::SecondOrder> {
        Some(self.0)
    }

    fn time_span(&self) -> Option<sulky_system::TimeSpan> {
        self.0.time_span()
    }

    fn switch_count(&self) -> usize {
        self.0.switch_count()
    }

    fn switches(
        &mut self,
        t: f64,
        y: &[f64],
        g: &mut [f64],
    ) -> Result<(), sulky_system::EvalError> {
        self.0.full_switches(t, y, g)
    }

    fn switch_label(&self, i: usize) -> String {
        self.0.switch_label(i)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unknown_method_is_named_with_the_methods() {
        assert_eq!(Method::from_name("rodas4"), Ok(Method::Rodas4));
        let e = Method::from_name("euler").unwrap_err();
        assert!(matches!(&e, UnknownMethod { name } if name == "euler"));
        assert_eq!(
            e.to_string(),
            "unknown method `euler`; the methods are auto, exact, dopri5, ode45, rk4, newmark, linear-acceleration, hht, generalized-alpha, rodas4"
        );
    }
}
