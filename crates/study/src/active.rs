//! Active control: the actuator force, within a bound, that minimises a response.
//!
//! The actuator is one of the model's inputs; its definition in the file is the passive value
//! (usually 0) and the force chosen here replaces it. For a linear time-invariant model the
//! response is affine in that force, so minimising a norm of the response under a bound on
//! the force is a convex problem, solved by Clarabel (interior point; `conic.rs`).
//!
//! * **Harmonic** (`Parametrisation::Harmonic`): F(t) = a·sin ωt + b·cos ωt at the excitation
//!   frequency ω. The steady-state complex amplitude of the objective coordinate is
//!   X = X_p + h·F̂ (X_p with the actuator at zero, h the frequency response from the
//!   actuator, F̂ = b − i·a), and the problem is min |X| subject to |F̂| ≤ F_max: two
//!   second-order cones. `peak(abs(x))` is the steady-state amplitude (plus the amplitudes at
//!   the forcing's other frequencies, which the actuator does not touch) and `rms(x)` the
//!   same up to 1/√2; both are minimised by the same F̂. The disk |F̂| ≤ F_max is exactly
//!   |F(t)| ≤ F_max for all t.
//! * **Piecewise linear** (`Parametrisation::PiecewiseLinear`): F is linear between N + 1
//!   nodes over [0, T] (hat functions), so |F(t)| ≤ F_max is exactly a box on the nodal
//!   values. The response at the output points is y = y_p + G·u: y_p the simulation with the
//!   actuator at zero, column j of G the response to hat j from rest, computed by exact
//!   discretisation with a first-order hold (exact for a piecewise-linear input on the output
//!   grid); by time invariance every interior hat's response is one response shifted.
//!   `peak(abs(x))` is a linear program in epigraph form (min s, −s ≤ y ≤ s), `rms(x)` a
//!   quadratic program.
//!
//! Beside the optimum, the thesis's choice is evaluated: the actuator pushing exactly out of
//! phase with the excitation (the horse's x1) at the full bound, and at the best amplitude
//! for that phase.

use sulky_expr::{Ast, Expr, Func, Leaf, NoUnits, Pool, UnitResolver, parse};
use sulky_mech::Equations;
use sulky_model::{Model, UnitSystem};
use sulky_ode::{Method, Settings, simulate};
use sulky_system::{Mechanical, System};

use crate::conic::{Failed, SolverReport};

mod harmonic;
mod phasor;
mod piecewise;

mod about;
pub use about::About;
use phasor::{C, fit_sinusoid, phasor, short, sin_cos, sinusoid, solve3};
use std::ops::{Add, Div, Mul, Sub};
use sulky_modal::c64;

/// How the actuator force is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parametrisation {
    /// a·sin ωt + b·cos ωt at the excitation frequency (steady state).
    Harmonic,
    /// Linear between N + 1 evenly spaced nodes over the simulated window.
    PiecewiseLinear,
}

impl Parametrisation {
    /// "harmonic" or "piecewise-linear".
    pub fn name(self) -> &'static str {
        match self {
            Parametrisation::Harmonic => "harmonic",
            Parametrisation::PiecewiseLinear => "piecewise-linear",
        }
    }
}

/// A problem this module cannot set up or solve: the part of the problem at fault and the fix.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{about}: {message}")]
pub struct ActiveError {
    /// The part of the problem at fault, such as the actuator `F3`.
    pub about: About,
    /// What is wrong, and what to do; settings are named as [`Problem`]'s fields are
    /// (`` `parametrisation` piecewise-linear ``, `` `t_end` ``).
    pub message: String,
}

fn error(about: About, message: impl Into<String>) -> ActiveError {
    ActiveError {
        about,
        message: message.into(),
    }
}

/// How the response is reduced to one number.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reduce {
    /// `peak(abs(x))`: the largest magnitude.
    PeakAbs,
    /// `peak(x)`: the largest value.
    Peak,
    /// `rms(x)`: the root mean square.
    Rms,
}

/// What to minimise: a reduction of one coordinate or its rate.
#[derive(Clone, Debug, PartialEq)]
pub struct Objective {
    /// The text as given.
    pub text: String,
    /// The reduction.
    pub reduce: Reduce,
    /// The coordinate's index.
    pub coordinate: usize,
    /// Whether it is the coordinate's rate (`x'`).
    pub rate: bool,
    /// `x` or `x'`.
    pub signal: String,
}

impl Objective {
    /// Reads `peak(abs(x))`, `peak(x)`, `rms(x)` (or `amplitude(x)`, the same as
    /// `peak(abs(x))` in steady state), x a coordinate or a rate `x'`.
    pub fn parse(text: &str, coordinates: &[String]) -> Result<Objective, ActiveError> {
        let flag = About::Objective(text.to_string());
        let usage = "active mode minimises peak(abs(x)), peak(x) or rms(x) of one coordinate x (or its rate x'), such as peak(abs(theta))";
        let t = text.trim();
        let (func, inner) = t
            .split_once('(')
            .and_then(|(f, rest)| rest.strip_suffix(')').map(|r| (f.trim(), r.trim())))
            .ok_or_else(|| error(flag.clone(), usage))?;
        let (reduce, signal) = match func {
            "peak" => match inner.strip_prefix("abs(").and_then(|r| r.strip_suffix(')')) {
                Some(s) => (Reduce::PeakAbs, s.trim()),
                None => (Reduce::Peak, inner),
            },
            "amplitude" => (Reduce::PeakAbs, inner),
            "rms" => (Reduce::Rms, inner),
            _ => return Err(error(flag.clone(), usage)),
        };
        let (name, rate) = match signal.strip_suffix('\'') {
            Some(n) => (n.trim(), true),
            None => (signal, false),
        };
        let coordinate = coordinates.iter().position(|c| c == name).ok_or_else(|| {
            let hint = sulky_expr::diag::suggest(name, coordinates.iter().map(String::as_str))
                .map(|s| format!("did you mean `{s}`? "))
                .unwrap_or_default();
            error(
                flag.clone(),
                format!(
                    "`{name}` is not a coordinate of the model; {hint}the coordinates are {} ({usage})",
                    coordinates.join(", ")
                ),
            )
        })?;
        Ok(Objective {
            text: text.to_string(),
            reduce,
            coordinate,
            rate,
            signal: signal.to_string(),
        })
    }

    /// The reduction of `y` over the rows `rows`.
    fn of(&self, y: &[f64], rows: &[usize]) -> f64 {
        match self.reduce {
            Reduce::PeakAbs => rows.iter().fold(0.0f64, |a, &k| a.max(y[k].abs())),
            Reduce::Peak => rows.iter().fold(f64::NEG_INFINITY, |a, &k| a.max(y[k])),
            Reduce::Rms => {
                (rows.iter().map(|&k| y[k] * y[k]).sum::<f64>() / rows.len() as f64).sqrt()
            }
        }
    }
}

/// The bound on the actuator: `abs(F3) <= FMAX`.
#[derive(Clone, Debug, PartialEq)]
pub struct Limit {
    /// The input it bounds.
    pub input: String,
    /// FMAX, an expression of the parameters (units allowed).
    pub bound: Ast,
    /// The text as given.
    pub text: String,
}

impl Limit {
    /// Reads `abs(NAME) <= FMAX`.
    pub fn parse(text: &str) -> Result<Limit, ActiveError> {
        let flag = About::Limit(text.to_string());
        let usage = "write abs(NAME) <= FMAX, such as 'abs(F3) <= 50' (FMAX an expression of the parameters; units allowed)";
        let (lhs, rhs) = text
            .split_once("<=")
            .or_else(|| text.split_once('<'))
            .ok_or_else(|| error(flag.clone(), usage))?;
        let input = lhs
            .trim()
            .strip_prefix("abs(")
            .and_then(|r| r.strip_suffix(')'))
            .map(str::trim)
            .filter(|n| !n.is_empty())
            .ok_or_else(|| {
                error(
                    flag.clone(),
                    format!("the left side must be abs(NAME); {usage}"),
                )
            })?;
        let bound = parse(rhs.trim()).map_err(|d| {
            error(
                flag.clone(),
                format!(
                    "`{}` is not an expression: {}",
                    rhs.trim(),
                    d.0.first().map(|d| d.message.as_str()).unwrap_or("invalid")
                ),
            )
        })?;
        Ok(Limit {
            input: input.to_string(),
            bound,
            text: text.to_string(),
        })
    }
}

/// An active problem.
#[derive(Clone, Debug)]
pub struct Problem {
    /// The input the actuator drives.
    pub actuator: String,
    /// Its bound.
    pub limit: Limit,
    /// What to minimise (see [`Objective::parse`]).
    pub minimize: String,
    /// How the force is written.
    pub parametrisation: Parametrisation,
    /// Pieces of the piecewise-linear force.
    pub pieces: usize,
    /// The simulated window (`t_end`), output step and method, for the piecewise-linear form.
    pub settings: Settings,
    /// Ignore the window before this time in the objective (piecewise linear).
    pub settle: f64,
    /// The input the phase is measured against (default: the first input other than the
    /// actuator that is a sinusoid at the excitation frequency).
    pub excitation: Option<String>,
    /// The actuator's angular frequency (rad/s; default: the passive forcing's only one).
    pub frequency: Option<Ast>,
    /// Simulate the model again with the optimal force (piecewise linear) and report the
    /// objective found.
    pub check: bool,
}

/// a·sin ωt + b·cos ωt = A·sin(ωt + φ).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sinusoid {
    /// The coefficient of sin ωt.
    pub sin: f64,
    /// The coefficient of cos ωt.
    pub cos: f64,
    /// The amplitude A.
    pub amplitude: f64,
    /// φ − φ_excitation in degrees, in (−180, 180] (φ itself when there is no excitation);
    /// NaN when the amplitude is zero (within rounding) and there is no phase.
    pub phase_deg: f64,
}

/// The force the actuator applies.
#[derive(Clone, Debug, PartialEq)]
pub enum Force {
    /// a·sin ωt + b·cos ωt.
    Harmonic {
        /// ω in rad/s.
        omega: f64,
        /// a.
        sin: f64,
        /// b.
        cos: f64,
    },
    /// Linear between the nodes.
    PiecewiseLinear {
        /// Node times, evenly spaced from 0 to T.
        times: Vec<f64>,
        /// Force at each node.
        values: Vec<f64>,
    },
}

impl Force {
    /// The force at time t (the piecewise-linear one is 0 outside its nodes).
    pub fn at(&self, t: f64) -> f64 {
        match self {
            Force::Harmonic { omega, sin, cos } => {
                sin * (omega * t).sin() + cos * (omega * t).cos()
            }
            Force::PiecewiseLinear { times, values } => {
                let h = times.get(1).map(|&t1| t1 - times[0]).unwrap_or(1.0);
                times
                    .iter()
                    .zip(values)
                    .map(|(&tj, &u)| u * (1.0 - (t - tj).abs() / h).max(0.0))
                    .sum()
            }
        }
    }

    /// The force as an expression of t.
    pub fn expression(&self, pool: &mut Pool) -> Expr {
        let t = pool.time();
        match self {
            Force::Harmonic { omega, sin, cos } => {
                let w = pool.num(*omega);
                let wt = pool.mul([w, t]);
                let (s, c) = (pool.call(Func::Sin, &[wt]), pool.call(Func::Cos, &[wt]));
                let (a, b) = (pool.num(*sin), pool.num(*cos));
                let (sa, cb) = (pool.mul([a, s]), pool.mul([b, c]));
                pool.add([sa, cb])
            }
            Force::PiecewiseLinear { times, values } => {
                let h = times.get(1).map(|&t1| t1 - times[0]).unwrap_or(1.0);
                let inv = pool.num(1.0 / h);
                let (zero, one) = (pool.num(0.0), pool.num(1.0));
                let mut terms = Vec::new();
                for (&tj, &u) in times.iter().zip(values) {
                    if u == 0.0 {
                        continue;
                    }
                    let node = pool.num(tj);
                    let d = pool.sub(t, node);
                    let a = pool.call(Func::Abs, &[d]);
                    let f = pool.mul([a, inv]);
                    let hat_arg = pool.sub(one, f);
                    let hat = pool.call(Func::Max, &[zero, hat_arg]);
                    let uj = pool.num(u);
                    terms.push(pool.mul([uj, hat]));
                }
                pool.add(terms)
            }
        }
    }
}

/// The thesis's choice: the actuator pushing exactly out of phase with the excitation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutOfPhase {
    /// The force at the full bound, phase 180° from the excitation.
    pub force: Sinusoid,
    /// The objective it gives.
    pub value: f64,
    /// 1 − value/passive.
    pub reduction: f64,
    /// The best amplitude at that phase (0 to the bound).
    pub best_amplitude: f64,
    /// The objective at the best amplitude.
    pub best_value: f64,
    /// The objective coordinate's steady state with the full-bound force (harmonic).
    pub response: Option<Sinusoid>,
}

/// The closed-form harmonic optimum: F̂ = −X_p/h, clipped to the disk |F̂| ≤ F_max.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosedForm {
    /// The force.
    pub force: Sinusoid,
    /// The objective it gives.
    pub value: f64,
}

/// The optimum simulated again, by another integrator, with the force written into the model.
#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    /// How it was simulated.
    pub method: String,
    /// The objective of that simulation.
    pub value: f64,
    /// |value − optimal| / optimal (or over 1e-9 × the passive value when the optimum is
    /// nearly zero).
    pub relative_difference: f64,
}

/// Time series on the output grid (piecewise linear).
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Output times.
    pub t: Vec<f64>,
    /// The objective's signal with the actuator as in the model.
    pub passive: Vec<f64>,
    /// With the optimal force.
    pub optimal: Vec<f64>,
    /// The optimal force.
    pub force: Vec<f64>,
    /// The signal with the out-of-phase force, when there is an excitation.
    pub out_of_phase: Option<Vec<f64>>,
}

/// The optimal actuator force and what it achieves.
#[derive(Clone, Debug, PartialEq)]
pub struct Active {
    /// The actuator (an input).
    pub actuator: String,
    /// The bound F_max (SI, or the model's units under `units: none`).
    pub bound: f64,
    /// The objective's text.
    pub objective: String,
    /// How the force is written.
    pub parametrisation: Parametrisation,
    /// The excitation's angular frequency ω (rad/s), when there is one.
    pub frequency: Option<f64>,
    /// The input phases are measured against, and its sinusoid at ω.
    pub excitation: Option<(String, Sinusoid)>,
    /// The objective with the actuator as the model defines it.
    pub passive: f64,
    /// The objective with the optimal force.
    pub optimal: f64,
    /// 1 − optimal/passive.
    pub reduction: f64,
    /// The optimal force.
    pub force: Force,
    /// The force's component at ω (for the harmonic form, the force itself).
    pub fundamental: Option<Sinusoid>,
    /// The objective coordinate's steady state with the optimal force (harmonic).
    pub response: Option<Sinusoid>,
    /// The same with the actuator as in the model (harmonic).
    pub passive_response: Option<Sinusoid>,
    /// Whether the force reaches its bound.
    pub bound_active: bool,
    /// The solver's status and residuals.
    pub solver: SolverReport,
    /// The thesis's out-of-phase force, when there is an excitation.
    pub out_of_phase: Option<OutOfPhase>,
    /// The closed-form harmonic optimum.
    pub closed_form: Option<ClosedForm>,
    /// The time series (piecewise linear).
    pub series: Option<Series>,
    /// The optimum simulated again (piecewise linear, when asked).
    pub check: Option<Check>,
    /// The output step of the piecewise-linear form.
    pub output_step: Option<f64>,
    /// What was done, as sentences.
    pub notes: Vec<String>,
}

/// `eqs` with input `i` defined by `make`.
fn with_definition(eqs: &Equations, i: usize, make: impl FnOnce(&mut Pool) -> Expr) -> Equations {
    let mut e = eqs.clone();
    let def = make(&mut e.pool);
    e.input_definitions[i] = def;
    e
}

/// `eqs` with the actuator's definition replaced by `force` (to simulate the model with it).
pub fn with_force(
    eqs: &Equations,
    actuator: &str,
    force: &Force,
) -> Result<Equations, ActiveError> {
    let i = input_index(eqs, actuator, About::Actuator)?;
    Ok(with_definition(eqs, i, |pool| force.expression(pool)))
}

fn input_index(
    eqs: &Equations,
    name: &str,
    about: fn(String) -> About,
) -> Result<usize, ActiveError> {
    eqs.inputs.iter().position(|u| u == name).ok_or_else(|| {
        let flag = about(name.to_string());
        if eqs.inputs.is_empty() {
            return error(
                flag,
                "the model has no inputs: declare the actuator under `inputs:` (its definition is the passive value, such as `F: 0`) and let it act through a force component",
            );
        }
        let hint = sulky_expr::diag::suggest(name, eqs.inputs.iter().map(String::as_str))
            .map(|s| format!("did you mean `{s}`? "))
            .unwrap_or_default();
        error(
            flag,
            format!(
                "`{name}` is not an input of the model; {hint}the inputs are {}",
                eqs.inputs.join(", ")
            ),
        )
    })
}

/// The value of input `i`'s definition at time t.
fn input_at(eqs: &Equations, i: usize, t: f64) -> Option<f64> {
    let lookup = |l: Leaf| match l {
        Leaf::Time => Some(t),
        Leaf::Sym(n, 0) => eqs.parameter(eqs.pool.name_str(n)),
        Leaf::Sym(..) => None,
    };
    eqs.pool.eval(eqs.input_definitions[i], &lookup).ok()
}

/// Everything both parametrisations share.
struct Setup<'a> {
    eqs: &'a Equations,
    problem: &'a Problem,
    actuator: usize,
    bound: f64,
    objective: Objective,
    /// ∂F/∂u, ∂F/∂u', ∂F/∂u'' of the actuator.
    columns: [Vec<f64>; 3],
    /// The model with the actuator at zero.
    base_eqs: Equations,
    base: Mechanical,
    /// Whether the model's own definition of the actuator is zero.
    passive_is_base: bool,
    units: &'a dyn UnitResolver,
    notes: Vec<String>,
}

/// Finds the optimal actuator force for `problem` on `model` (whose equations are `eqs`).
pub fn optimise(model: &Model, eqs: &Equations, problem: &Problem) -> Result<Active, ActiveError> {
    let units: &dyn UnitResolver = if model.units == UnitSystem::Si {
        &sulky_units::SiUnits
    } else {
        &NoUnits
    };
    let actuator = input_index(eqs, &problem.actuator, About::Actuator)?;
    let limit = &problem.limit;
    if limit.input != problem.actuator {
        return Err(error(
            About::Limit(limit.text.clone()),
            format!(
                "it bounds `{}` but the actuator is `{}`: write abs({}) <= FMAX",
                limit.input, problem.actuator, problem.actuator
            ),
        ));
    }
    let params = |n: &str| eqs.parameter(n);
    let bound = limit.bound.eval(&params, units).map_err(|d| {
        error(
            About::Limit(limit.text.clone()),
            format!(
                "the bound cannot be evaluated: {} (it may use the model's parameters: {})",
                d.0.first().map(|d| d.message.as_str()).unwrap_or("invalid"),
                eqs.parameters
                    .iter()
                    .map(|(p, _)| p.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )
    })?;
    if !bound.is_finite() || bound < 0.0 {
        return Err(error(
            About::Limit(limit.text.clone()),
            format!(
                "the bound is {bound}: no force satisfies |{}| <= {bound}, so the problem is infeasible; give a bound of 0 or more",
                problem.actuator
            ),
        ));
    }
    if bound == 0.0 {
        return Err(error(
            About::Limit(limit.text.clone()),
            "the bound is 0: the actuator cannot act, and the optimum is the passive case; give a positive bound",
        ));
    }
    let objective = Objective::parse(&problem.minimize, &eqs.coordinates)?;
    let mut full = eqs.clone();
    let assembled = full.assemble();
    if let Some((i, culprit)) = assembled.nonlinear {
        return Err(error(
            About::Actuator(problem.actuator.clone()),
            format!(
                "active optimisation needs a linear model, whose response is affine in the actuator force so that choosing the force is a convex problem; this model is nonlinear: the equation of `{}` contains `{}`. Linearise it about an operating point and write M, C, K there as a `matrices:` model, or tune its passive parameters instead",
                eqs.coordinates[i],
                full.pool.to_text(culprit)
            ),
        ));
    }
    let columns = full
        .input_matrices(&assembled)
        .map_err(|e| {
            error(
                About::Actuator(problem.actuator.clone()),
                format!("{e}; active optimisation needs every input to enter linearly with constant coefficients"),
            )
        })?
        .into_iter()
        .find(|c| c.input == problem.actuator)
        .map(|c| c.columns)
        .ok_or_else(|| error(About::Actuator(problem.actuator.clone()), "the actuator's input matrix is missing"))?;
    if columns.iter().all(|c| c.iter().all(|&v| v == 0.0)) {
        return Err(error(
            About::Actuator(problem.actuator.clone()),
            format!(
                "`{}` enters no equation of the model, so it cannot move anything: attach it with a force component (`{{type: force, at: ..., value: {}}}`)",
                problem.actuator, problem.actuator
            ),
        ));
    }
    let base_eqs = with_definition(eqs, actuator, |pool| pool.num(0.0));
    let base = Mechanical::new(&mut base_eqs.clone())
        .map_err(|e| error(About::Model, format!("cannot be compiled: {e}")))?;
    if !base.is_linear() {
        return Err(error(
            About::Actuator(problem.actuator.clone()),
            "active optimisation needs a linear time-invariant model, and M, C or K of this one vary with time: make them functions of the parameters alone",
        ));
    }
    let passive_is_base = eqs.pool.is_num(eqs.input_definitions[actuator], 0.0);
    let setup = Setup {
        eqs,
        problem,
        actuator,
        bound,
        objective,
        columns,
        base_eqs,
        base,
        passive_is_base,
        units,
        notes: Vec::new(),
    };
    match problem.parametrisation {
        Parametrisation::Harmonic => setup.harmonic(),
        Parametrisation::PiecewiseLinear => setup.piecewise(),
    }
}

impl Setup<'_> {
    /// The actuator's angular frequency: `--frequency`, or the passive forcing's only one.
    fn frequency(&mut self, required: bool) -> Result<Option<f64>, ActiveError> {
        if let Some(ast) = &self.problem.frequency {
            let params = |n: &str| self.eqs.parameter(n);
            let w = ast.eval(&params, self.units).map_err(|d| {
                error(
                    About::Frequency,
                    format!(
                        "cannot be evaluated: {}",
                        d.0.first().map(|d| d.message.as_str()).unwrap_or("invalid")
                    ),
                )
            })?;
            if !(w.is_finite() && w > 0.0) {
                return Err(error(
                    About::Frequency,
                    format!("{w} rad/s: give a positive angular frequency"),
                ));
            }
            return Ok(Some(w));
        }
        let w = self.base.frequencies();
        match w.len() {
            0 if required => Err(error(
                About::Parametrisation("harmonic"),
                "the forcing without the actuator has no sinusoid, so there is no excitation frequency to act at: give `frequency` W (rad/s), or use `parametrisation` piecewise-linear",
            )),
            0 => Ok(None),
            1 => Ok(Some(w[0])),
            _ if required => Err(error(
                About::Frequency,
                format!(
                    "the forcing has several frequencies ({} rad/s): choose the actuator's with `frequency` W",
                    w.iter()
                        .map(|v| format!("{v}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )),
            _ => {
                self.notes.push(format!(
                    "the forcing has several frequencies ({} rad/s): give `frequency` W to measure the force's phase at one of them",
                    w.iter().map(|v| format!("{v}")).collect::<Vec<_>>().join(", ")
                ));
                Ok(None)
            }
        }
    }

    /// The input phases are measured against, and its phasor at ω.
    fn excitation(&mut self, w: f64) -> Result<Option<(String, C)>, ActiveError> {
        let eqs = self.eqs;
        let fit = |i: usize| fit_sinusoid(&|t| input_at(eqs, i, t), w);
        if let Some(name) = &self.problem.excitation {
            let i = input_index(eqs, name, About::Excitation)?;
            if i == self.actuator {
                return Err(error(
                    About::Excitation(name.clone()),
                    "that is the actuator; name the input that excites the model (such as the horse's motion x1)",
                ));
            }
            return match fit(i) {
                Some((_, a, b)) if a.hypot(b) > 0.0 => Ok(Some((name.clone(), phasor(a, b)))),
                _ => Err(error(
                    About::Excitation(name.clone()),
                    format!(
                        "`{name}` is not a sinusoid at ω = {w} rad/s, so no phase can be measured against it"
                    ),
                )),
            };
        }
        for (i, name) in eqs.inputs.iter().enumerate() {
            if i == self.actuator {
                continue;
            }
            if let Some((_, a, b)) = fit(i)
                && a.hypot(b) > 0.0
            {
                return Ok(Some((name.clone(), phasor(a, b))));
            }
        }
        self.notes.push(format!(
            "no input other than the actuator is a sinusoid at ω = {w} rad/s: phases are measured against sin(ωt), and the out-of-phase comparison is left out"
        ));
        Ok(None)
    }

    fn flag(&self) -> About {
        About::Parametrisation(self.problem.parametrisation.name())
    }
}

fn singular(w: f64) -> ActiveError {
    error(
        About::Parametrisation("harmonic"),
        format!(
            "K − ω²M + iωC is singular at ω = {w} rad/s (an undamped resonance, or a coordinate with no restoring force and no mass): the steady state is unbounded; add damping or use `parametrisation` piecewise-linear"
        ),
    )
}

fn solver_error(f: Failed, limit: &str) -> ActiveError {
    let residuals = |r: &SolverReport| {
        format!(
            "status {} after {} iterations (primal residual {:.1e}, dual residual {:.1e}, gap {:.1e})",
            r.status, r.iterations, r.primal_residual, r.dual_residual, r.gap_abs
        )
    };
    match f {
        Failed::Infeasible(r) => error(
            About::Limit(limit.to_string()),
            format!(
                "the problem is infeasible: no force satisfies the limit ({}); loosen the bound",
                residuals(&r)
            ),
        ),
        Failed::Unbounded(r) => error(
            About::Objective(String::new()),
            format!(
                "the problem is unbounded: the objective decreases without limit ({}); minimise a magnitude, peak(abs(x)) or rms(x)",
                residuals(&r)
            ),
        ),
        Failed::BadData(m) => error(
            About::Problem,
            format!("{m}; check the model's parameters and the bound"),
        ),
        Failed::Stopped(r) => error(
            About::Solver,
            format!(
                "no solution: {}; the data may be badly scaled (very large or very small force or response), try a bound or model units nearer 1",
                residuals(&r)
            ),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn objectives_and_limits_parse() {
        let coords = vec!["theta".to_string(), "x2".to_string()];
        let o = Objective::parse("peak(abs(theta))", &coords).unwrap();
        assert_eq!(
            (o.reduce, o.coordinate, o.rate),
            (Reduce::PeakAbs, 0, false)
        );
        let o = Objective::parse("rms(x2')", &coords).unwrap();
        assert_eq!((o.reduce, o.coordinate, o.rate), (Reduce::Rms, 1, true));
        let o = Objective::parse("peak(x2)", &coords).unwrap();
        assert_eq!(o.reduce, Reduce::Peak);
        let e = Objective::parse("peak(abs(thetta))", &coords)
            .unwrap_err()
            .to_string();
        assert!(e.contains("did you mean `theta`"), "{e}");
        let e = Objective::parse("max(theta)", &coords)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("objective 'max(theta)'") && e.contains("peak(abs(x))"),
            "{e}"
        );
        let l = Limit::parse("abs(F3) <= 2*Fmax").unwrap();
        assert_eq!(l.input, "F3");
        for (t, needle) in [
            ("F3 <= 3", "abs(NAME)"),
            ("abs(F3) = 3", "abs(NAME) <= FMAX"),
            ("abs(F) <= (", "not an expression"),
        ] {
            let e = Limit::parse(t).unwrap_err().to_string();
            assert!(e.contains(needle), "{t}: {e}");
        }
    }

    #[test]
    fn the_piecewise_force_interpolates_its_nodes() {
        let f = Force::PiecewiseLinear {
            times: vec![0.0, 0.5, 1.0],
            values: vec![1.0, -1.0, 3.0],
        };
        assert!((f.at(0.25) - 0.0).abs() < 1e-15 && (f.at(0.75) - 1.0).abs() < 1e-15);
        let mut pool = Pool::new();
        let e = f.expression(&mut pool);
        for t in [0.0, 0.1, 0.5, 0.9, 1.0] {
            let v = pool.eval(e, &|l| (l == Leaf::Time).then_some(t)).unwrap();
            assert!((v - f.at(t)).abs() < 1e-14, "{t}: {v}");
        }
    }
}
