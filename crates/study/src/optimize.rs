//! Passive optimisation: the parameter values that minimise a metric inside bounds.
//!
//! Bounds are expressions (`k=10..2000`, `c=0..2*sqrt(k*m)`); a later bound may use the values
//! of earlier variables. Each variable is therefore searched as a fraction s ∈ [0, 1] of its own
//! range, v = lo + s·(hi − lo) with lo and hi evaluated from the values before it, so the
//! search space is always the unit cube even when the box in parameter space is not a box.
//!
//! The method, in two stages, deterministic whatever the thread count:
//!
//! 1. **Grid**: N points per variable (both ends included), every point evaluated in parallel
//!    (rayon), the results collected in grid order.
//! 2. **Bounded Nelder–Mead** from the best few grid points (the grid's local minima first, by
//!    value), in the unit cube: every trial point is projected onto the cube, the first simplex
//!    has edges of one grid step. A run stops when the simplex is smaller than `x_tol` (in
//!    fractions of each range) and its values agree to `f_tol` (relative, with a floor at
//!    1e-12 of the typical size of the objective on the grid); it is then restarted from its
//!    best point with a fresh simplex, and stops for good when a restart no longer improves
//!    the value beyond `f_tol`, because a projected simplex can collapse onto a face of the
//!    cube.
//!
//! A point where the objective fails (an undamped resonance hit exactly, a diverging
//! simulation) counts as +∞ and is reported in the count of failed evaluations; a bound that
//! cannot be evaluated, or an upper bound below the lower one, is an error naming the flag.
//!
//! # References
//!
//! - J. A. Nelder and R. Mead, "A simplex method for function minimization", *The Computer
//!   Journal* 7 (1965) 308–313.
//! - J. C. Lagarias, J. A. Reeds, M. H. Wright and P. E. Wright, "Convergence properties of the
//!   Nelder–Mead simplex method in low dimensions", *SIAM J. Optim.* 9 (1998) 112–147.

use rayon::prelude::*;
use sulky_expr::{Ast, UnitResolver, parse};

mod nelder_mead;
use nelder_mead::Local;

/// The most grid points a search may evaluate.
pub const MAX_GRID_POINTS: usize = 1_000_000;

/// One searched variable: `NAME=LOWER..UPPER`.
#[derive(Clone, Debug, PartialEq)]
pub struct Bound {
    /// The parameter's name.
    pub name: String,
    /// The lower bound, an expression of the parameters and the variables before this one.
    pub lower: Ast,
    /// The upper bound, the same.
    pub upper: Ast,
    /// The text as given.
    pub text: String,
}

/// A bound that cannot be read or evaluated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("'{text}': {message}")]
pub struct BoundError {
    /// The text as given.
    pub text: String,
    /// What is wrong, and the fix.
    pub message: String,
}

impl Bound {
    /// Reads `NAME=LOWER..UPPER`.
    pub fn parse(text: &str) -> Result<Bound, BoundError> {
        let err = |message: String| BoundError {
            text: text.to_string(),
            message,
        };
        let (name, spec) = text.split_once('=').ok_or_else(|| {
            err("expected NAME=LOWER..UPPER, such as k=10..2000 or c=0..2*sqrt(k*m)".into())
        })?;
        let name = name.trim();
        if name.is_empty() || !name.chars().all(|c| c.is_alphanumeric() || c == '_') {
            return Err(err(format!("`{name}` is not a parameter name")));
        }
        let (lo, hi) = spec.split_once("..").ok_or_else(|| {
            let hint = if spec.contains("linspace") || spec.contains("range(") {
                " (a sweep's range; optimize searches a continuous interval)"
            } else {
                ""
            };
            err(format!(
                "expected an interval LOWER..UPPER{hint}, such as {name}=10..2000"
            ))
        })?;
        let expr = |part: &str, which: &str| -> Result<Ast, BoundError> {
            let part = part.trim();
            if part.is_empty() {
                return Err(err(format!("the {which} bound is missing")));
            }
            parse(part).map_err(|d| {
                err(format!(
                    "the {which} bound `{part}` is not an expression: {}",
                    d.0.first()
                        .map(|d| d.message.clone())
                        .unwrap_or_else(|| "invalid".into())
                ))
            })
        };
        Ok(Bound {
            name: name.to_string(),
            lower: expr(lo, "lower")?,
            upper: expr(hi, "upper")?,
            text: text.to_string(),
        })
    }
}

impl Bound {
    /// Applies the rule for values on the command line ([`crate::quantity`]) to both bounds:
    /// each must have the parameter's dimension, and a bare number is read in the unit the
    /// model writes the parameter in. Returns the notes to print.
    pub fn read_units(&mut self, model: &sulky_model::Model) -> Result<Vec<String>, BoundError> {
        let mut notes = Vec::new();
        let name = self.name.clone();
        for (ast, which) in [
            (&mut self.lower, "the lower bound"),
            (&mut self.upper, "the upper bound"),
        ] {
            match crate::quantity::as_parameter(model, &name, ast, which).map_err(|e| {
                BoundError {
                    text: self.text.clone(),
                    message: e.to_string(),
                }
            })? {
                crate::quantity::Reading::AsGiven => {}
                crate::quantity::Reading::InUnit {
                    ast: with_unit,
                    note,
                } => {
                    *ast = with_unit;
                    if !notes.contains(&note) {
                        notes.push(note);
                    }
                }
            }
        }
        Ok(notes)
    }
}

/// A variable's lower and upper bound at one point.
pub type Interval = (f64, f64);

/// A point where the objective failed, and why.
pub type Failure = (Vec<f64>, String);

/// The search space: the bounds in order, with the model's parameters and units to evaluate
/// them.
pub struct Space<'a> {
    /// The variables, outermost first (a bound may use the variables before it).
    pub bounds: &'a [Bound],
    /// The model's parameter values.
    pub parameters: &'a (dyn Fn(&str) -> Option<f64> + Sync),
    /// How unit literals in the bounds are read.
    pub units: &'a (dyn UnitResolver + Sync),
}

impl Space<'_> {
    /// The number of variables.
    pub fn len(&self) -> usize {
        self.bounds.len()
    }

    /// Whether there is no variable.
    pub fn is_empty(&self) -> bool {
        self.bounds.is_empty()
    }

    /// Checks the names (each a parameter, none twice) and that the bounds can be evaluated
    /// (at the middle of the box) before a search.
    pub fn check(&self) -> Result<(), BoundError> {
        for (i, b) in self.bounds.iter().enumerate() {
            if self.bounds[..i].iter().any(|o| o.name == b.name) {
                return Err(BoundError {
                    text: b.text.clone(),
                    message: format!("`{}` is varied twice", b.name),
                });
            }
            if (self.parameters)(&b.name).is_none() {
                return Err(BoundError {
                    text: b.text.clone(),
                    message: format!("`{}` is not a parameter of the model", b.name),
                });
            }
        }
        self.values(&vec![0.5; self.len()])?;
        Ok(())
    }

    /// The values at unit fractions `s`, each with the interval it was taken from.
    pub fn values(&self, s: &[f64]) -> Result<(Vec<f64>, Vec<Interval>), BoundError> {
        let mut values: Vec<f64> = Vec::with_capacity(s.len());
        let mut intervals = Vec::with_capacity(s.len());
        for (i, b) in self.bounds.iter().enumerate() {
            let err = |message: String| BoundError {
                text: b.text.clone(),
                message,
            };
            let earlier = |n: &str| {
                self.bounds[..i]
                    .iter()
                    .position(|o| o.name == n)
                    .map(|k| values[k])
                    .or_else(|| (self.parameters)(n))
            };
            let at = || {
                if i == 0 {
                    String::new()
                } else {
                    let parts: Vec<String> = self.bounds[..i]
                        .iter()
                        .zip(&values)
                        .map(|(o, v)| format!("{} = {v}", o.name))
                        .collect();
                    format!(" at {}", parts.join(", "))
                }
            };
            let eval = |a: &Ast, which: &str| {
                a.eval(&earlier, self.units).map_err(|d| {
                    err(format!(
                        "the {which} bound cannot be evaluated{}: {}",
                        at(),
                        d.0.first()
                            .map(|d| d.message.clone())
                            .unwrap_or_else(|| "invalid".into())
                    ))
                })
            };
            let (lo, hi) = (eval(&b.lower, "lower")?, eval(&b.upper, "upper")?);
            if !lo.is_finite() || !hi.is_finite() {
                return Err(err(format!(
                    "the bounds are not finite numbers{}: {lo}..{hi}",
                    at()
                )));
            }
            if hi < lo {
                return Err(err(format!(
                    "the upper bound {hi} is below the lower bound {lo}{}; write LOWER..UPPER",
                    at()
                )));
            }
            let f = s[i].clamp(0.0, 1.0);
            // The ends exactly, so an optimum on a bound reads as the bound itself.
            let v = if f >= 1.0 { hi } else { lo + f * (hi - lo) };
            values.push(v);
            intervals.push((lo, hi));
        }
        Ok((values, intervals))
    }
}

/// How to search.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Grid points per variable, both ends included (0: the most, up to 21, that keep the grid
    /// within 10,000 points: 21 for up to three variables, 10 for four).
    pub grid: usize,
    /// How many grid points start a local search.
    pub starts: usize,
    /// The most evaluations of each local search.
    pub max_evaluations: usize,
    /// Convergence in the parameters: the simplex's size, as a fraction of each range.
    pub x_tol: f64,
    /// Convergence in the value: the spread of the simplex's values, relative.
    pub f_tol: f64,
    /// Worker threads (0: one per core).
    pub jobs: usize,
}

impl Default for Settings {
    /// Grid chosen from the number of variables, 3 starts, 2,000 evaluations per start,
    /// x_tol 1e-8, f_tol 1e-10, one thread per core.
    fn default() -> Self {
        Settings {
            grid: 0,
            starts: 3,
            max_evaluations: 2000,
            x_tol: 1e-8,
            f_tol: 1e-10,
            jobs: 0,
        }
    }
}

/// Search settings that cannot be used, or a search that has nothing to do or too much.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SettingsError {
    /// A grid of one point per variable.
    #[error("`grid` 1 is a single point: give at least 2 points per variable")]
    SinglePointGrid,
    /// No local search.
    #[error("`starts` 0 runs no local search: give at least 1")]
    NoStarts,
    /// Fewer evaluations than a simplex needs.
    #[error("`max_evaluations` must be at least 4")]
    TooFewEvaluations {
        /// The budget given.
        max_evaluations: usize,
    },
    /// A tolerance at or outside 0 and 1.
    #[error("the tolerances must lie between 0 and 1")]
    Tolerances {
        /// `x_tol` as given.
        x_tol: f64,
        /// `f_tol` as given.
        f_tol: f64,
    },
    /// No variable to search.
    #[error("nothing to vary: give a bound NAME=LOWER..UPPER")]
    NothingToVary,
    /// More grid points than [`MAX_GRID_POINTS`].
    #[error(
        "`grid` {grid} over {variables} variables is {points} points, more than {MAX_GRID_POINTS}: give a smaller `grid`"
    )]
    TooManyPoints {
        /// Grid points per variable.
        grid: usize,
        /// The variables.
        variables: usize,
        /// grid^variables.
        points: f64,
    },
}

impl Settings {
    /// Checks the settings.
    pub fn validate(&self) -> Result<(), SettingsError> {
        if self.grid == 1 {
            return Err(SettingsError::SinglePointGrid);
        }
        if self.starts == 0 {
            return Err(SettingsError::NoStarts);
        }
        if self.max_evaluations < 4 {
            return Err(SettingsError::TooFewEvaluations {
                max_evaluations: self.max_evaluations,
            });
        }
        let inside = |v: f64| v > 0.0 && v < 1.0;
        if !inside(self.x_tol) || !inside(self.f_tol) {
            return Err(SettingsError::Tolerances {
                x_tol: self.x_tol,
                f_tol: self.f_tol,
            });
        }
        Ok(())
    }

    /// The grid points per variable for `d` variables.
    pub fn grid_for(&self, d: usize) -> usize {
        if self.grid > 0 {
            return self.grid;
        }
        let n = (10_000f64).powf(1.0 / d.max(1) as f64).floor() as usize;
        n.clamp(3, 21)
    }
}

/// Where a variable lies in its range at the optimum.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// Strictly inside.
    Interior,
    /// On the lower bound.
    Lower,
    /// On the upper bound.
    Upper,
}

impl Side {
    /// "interior", "lower" or "upper".
    pub fn name(self) -> &'static str {
        match self {
            Side::Interior => "interior",
            Side::Lower => "lower",
            Side::Upper => "upper",
        }
    }
}

/// A point of the search and its value.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// The unit fractions.
    pub fractions: Vec<f64>,
    /// The parameter values.
    pub values: Vec<f64>,
    /// The objective there.
    pub value: f64,
}

/// One local search.
#[derive(Clone, Debug, PartialEq)]
pub struct Start {
    /// The grid point it started from.
    pub from: Point,
    /// Where it ended.
    pub to: Point,
    /// Evaluations it used.
    pub evaluations: usize,
    /// Restarts with a fresh simplex.
    pub restarts: usize,
    /// Whether it met the convergence criterion (rather than the evaluation budget).
    pub converged: bool,
}

/// The result of a search.
#[derive(Clone, Debug, PartialEq)]
pub struct Optimum {
    /// The variable names.
    pub names: Vec<String>,
    /// The best point found.
    pub best: Point,
    /// Each variable's interval at the optimum (a dependent bound evaluated there).
    pub intervals: Vec<Interval>,
    /// Where each variable lies in its interval.
    pub sides: Vec<Side>,
    /// The best grid point.
    pub grid_best: Point,
    /// Grid points per variable.
    pub grid: usize,
    /// Evaluations in all (grid and local searches).
    pub evaluations: usize,
    /// Evaluations of the grid.
    pub grid_evaluations: usize,
    /// Evaluations where the objective failed (counted as +∞).
    pub failed_evaluations: usize,
    /// The first failure, when there was one.
    pub first_failure: Option<Failure>,
    /// The local searches, in start order.
    pub starts: Vec<Start>,
    /// Whether the local search that found the optimum converged.
    pub converged: bool,
}

impl Optimum {
    /// What was done, as a sentence.
    pub fn method(&self, d: usize) -> String {
        format!(
            "grid of {} point{} per variable ({} points, in parallel), then bounded Nelder–Mead in the unit cube from the {} best grid point{}",
            self.grid,
            if self.grid == 1 { "" } else { "s" },
            self.grid.pow(d as u32),
            self.starts.len(),
            if self.starts.len() == 1 { "" } else { "s" }
        )
    }
}

/// Why a search failed.
#[derive(Debug, thiserror::Error)]
pub enum OptimizeError {
    /// A bound is wrong.
    #[error(transparent)]
    Bound(#[from] BoundError),
    /// The settings are wrong.
    #[error("{0}")]
    Settings(#[from] SettingsError),
    /// The worker threads could not start.
    #[error("cannot start the threads: {0}")]
    Threads(#[source] rayon::ThreadPoolBuildError),
    /// The objective failed everywhere on the grid.
    #[error(
        "the objective could not be evaluated at any of the {points} grid points; at the first ({at}): {message}"
    )]
    Nowhere {
        /// How many points were tried.
        points: usize,
        /// The first point, as text.
        at: String,
        /// Why it failed there.
        message: String,
    },
}

/// Counts of one objective instance.
struct Counted<F> {
    f: F,
    evaluations: usize,
    failed: usize,
    first_failure: Option<Failure>,
}

impl<F: FnMut(&[f64]) -> Result<f64, String>> Counted<F> {
    fn new(f: F) -> Self {
        Counted {
            f,
            evaluations: 0,
            failed: 0,
            first_failure: None,
        }
    }

    /// The value at fractions `s` (+∞ when the objective fails); a bound error is an error.
    fn at(&mut self, space: &Space, s: &[f64]) -> Result<(Vec<f64>, f64), BoundError> {
        let (values, _) = space.values(s)?;
        self.evaluations += 1;
        let v = match (self.f)(&values) {
            Ok(v) if !v.is_nan() => v,
            Ok(_) => {
                self.fail(&values, "the objective is NaN".into());
                f64::INFINITY
            }
            Err(e) => {
                self.fail(&values, e);
                f64::INFINITY
            }
        };
        Ok((values, v))
    }

    fn fail(&mut self, values: &[f64], message: String) {
        self.failed += 1;
        if self.first_failure.is_none() {
            self.first_failure = Some((values.to_vec(), message));
        }
    }
}

/// Minimises the objective made by `make` (one instance per thread; it receives the values
/// in the order of the bounds) over `space`.
pub fn minimize<F>(
    space: &Space,
    settings: &Settings,
    make: &(dyn Fn() -> F + Sync),
) -> Result<Optimum, OptimizeError>
where
    F: FnMut(&[f64]) -> Result<f64, String>,
{
    settings.validate()?;
    space.check()?;
    let d = space.len();
    if d == 0 {
        return Err(SettingsError::NothingToVary.into());
    }
    let n = settings.grid_for(d);
    let points = (n as f64).powi(d as i32);
    if points > MAX_GRID_POINTS as f64 {
        return Err(SettingsError::TooManyPoints {
            grid: n,
            variables: d,
            points,
        }
        .into());
    }
    let points = points as usize;
    let fraction = |k: usize| -> Vec<f64> {
        let mut s = vec![0.0; d];
        let mut rest = k;
        for i in (0..d).rev() {
            s[i] = (rest % n) as f64 / (n - 1) as f64;
            rest /= n;
        }
        s
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(settings.jobs)
        .build()
        .map_err(OptimizeError::Threads)?;

    // 1. The grid, in grid order.
    type GridPoint = (Vec<f64>, Result<f64, String>, usize);
    let grid: Vec<Result<GridPoint, BoundError>> = pool.install(|| {
        (0..points)
            .into_par_iter()
            .map_init(make, |f, k| {
                let (vals, _) = space.values(&fraction(k))?;
                Ok((vals.clone(), f(&vals), k))
            })
            .collect()
    });
    let mut values = Vec::with_capacity(points);
    let mut failed = 0;
    let mut first_failure = None;
    for g in grid {
        let (vals, r, k) = g?;
        let v = match r {
            Ok(v) if !v.is_nan() => v,
            other => {
                failed += 1;
                if first_failure.is_none() {
                    let why = other.err().unwrap_or_else(|| "the objective is NaN".into());
                    first_failure = Some((vals.clone(), why));
                }
                f64::INFINITY
            }
        };
        values.push((vals, v, k));
    }
    if values.iter().all(|(_, v, _)| !v.is_finite()) {
        let (at, message) = first_failure.unwrap_or_else(|| (Vec::new(), "no value".into()));
        return Err(OptimizeError::Nowhere {
            points,
            at: describe(space, &at),
            message,
        });
    }
    // The typical size of the objective, for the absolute floor of the value criterion.
    let mut sizes: Vec<f64> = values
        .iter()
        .filter(|(_, v, _)| v.is_finite())
        .map(|(_, v, _)| v.abs())
        .collect();
    sizes.sort_by(f64::total_cmp);
    let typical = sizes[sizes.len() / 2].max(f64::MIN_POSITIVE);
    let f_floor = 1e-12 * typical;

    // 2. Starts: the grid's local minima by value, then the best remaining points.
    let order = |a: &(Vec<f64>, f64, usize), b: &(Vec<f64>, f64, usize)| {
        a.1.total_cmp(&b.1).then(a.2.cmp(&b.2))
    };
    let index = |idx: &[usize]| idx.iter().fold(0, |acc, &i| acc * n + i);
    let digits = |k: usize| -> Vec<usize> {
        let mut out = vec![0; d];
        let mut rest = k;
        for i in (0..d).rev() {
            out[i] = rest % n;
            rest /= n;
        }
        out
    };
    let is_local_min = |k: usize| {
        let v = values[k].1;
        if !v.is_finite() {
            return false;
        }
        let idx = digits(k);
        (0..d).all(|i| {
            [-1i64, 1].iter().all(|&step| {
                let j = idx[i] as i64 + step;
                if j < 0 || j >= n as i64 {
                    return true;
                }
                let mut other = idx.clone();
                other[i] = j as usize;
                values[index(&other)].1 >= v
            })
        })
    };
    let mut minima: Vec<&(Vec<f64>, f64, usize)> =
        values.iter().filter(|p| is_local_min(p.2)).collect();
    minima.sort_by(|a, b| order(a, b));
    let mut chosen: Vec<usize> = minima.iter().map(|p| p.2).take(settings.starts).collect();
    if chosen.len() < settings.starts {
        let mut rest: Vec<&(Vec<f64>, f64, usize)> = values
            .iter()
            .filter(|p| p.1.is_finite() && !chosen.contains(&p.2))
            .collect();
        rest.sort_by(|a, b| order(a, b));
        for p in rest {
            if chosen.len() >= settings.starts {
                break;
            }
            chosen.push(p.2);
        }
    }
    let grid_best = {
        // Invariant: every range has at least one value, so the grid has at least one point.
        let best = values
            .iter()
            .min_by(|a, b| order(a, b))
            .expect("the grid is not empty");
        Point {
            fractions: fraction(best.2),
            values: best.0.clone(),
            value: best.1,
        }
    };
    let step = 1.0 / (n - 1) as f64;
    let local = Local {
        space,
        step,
        x_tol: settings.x_tol,
        f_tol: settings.f_tol,
        f_floor,
        budget: settings.max_evaluations,
    };
    let starts: Vec<Result<StartRun, BoundError>> = pool.install(|| {
        chosen
            .par_iter()
            .map(|&k| {
                let mut obj = Counted::new(make());
                let from = Point {
                    fractions: fraction(k),
                    values: values[k].0.clone(),
                    value: values[k].1,
                };
                let r = local.run(&mut obj, from)?;
                Ok((r, obj.failed, obj.first_failure))
            })
            .collect()
    });
    let mut runs = Vec::with_capacity(starts.len());
    let mut evaluations = points;
    for r in starts {
        let (start, f, why) = r?;
        evaluations += start.evaluations;
        failed += f;
        if first_failure.is_none() {
            first_failure = why;
        }
        runs.push(start);
    }
    // Invariant: the starts are the best points of a non-empty grid.
    let winner = runs
        .iter()
        .enumerate()
        .min_by(|(i, a), (j, b)| a.to.value.total_cmp(&b.to.value).then(i.cmp(j)))
        .map(|(i, _)| i)
        .expect("at least one start");
    let (best, converged) = if runs[winner].to.value <= grid_best.value {
        (runs[winner].to.clone(), runs[winner].converged)
    } else {
        (grid_best.clone(), runs[winner].converged)
    };
    let (_, intervals) = space.values(&best.fractions)?;
    let near = 10.0 * settings.x_tol;
    let sides = best
        .fractions
        .iter()
        .zip(&intervals)
        .map(|(&s, &(lo, hi))| {
            if s <= near || hi <= lo {
                Side::Lower
            } else if s >= 1.0 - near {
                Side::Upper
            } else {
                Side::Interior
            }
        })
        .collect();
    Ok(Optimum {
        names: space.bounds.iter().map(|b| b.name.clone()).collect(),
        best,
        intervals,
        sides,
        grid_best,
        grid: n,
        evaluations,
        grid_evaluations: points,
        failed_evaluations: failed,
        first_failure,
        starts: runs,
        converged,
    })
}

/// `k = 10, c = 0`.
pub fn describe(space: &Space, values: &[f64]) -> String {
    space
        .bounds
        .iter()
        .zip(values)
        .map(|(b, v)| format!("{} = {v}", b.name))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A local search with its failure count and first failure.
type StartRun = (Start, usize, Option<Failure>);

#[cfg(test)]
mod tests {
    use super::*;
    use sulky_expr::NoUnits;

    fn space<'a>(
        bounds: &'a [Bound],
        params: &'a (dyn Fn(&str) -> Option<f64> + Sync),
    ) -> Space<'a> {
        Space {
            bounds,
            parameters: params,
            units: &NoUnits,
        }
    }

    #[test]
    fn bounds_parse_and_depend_on_earlier_values() {
        let bounds = [
            Bound::parse("k=10..2000").unwrap(),
            Bound::parse("c=0..2*sqrt(k*m)").unwrap(),
        ];
        let params = |n: &str| match n {
            "m" => Some(52.5),
            "k" | "c" => Some(0.0),
            _ => None,
        };
        let s = space(&bounds, &params);
        let (v, iv) = s.values(&[1.0, 0.5]).unwrap();
        assert_eq!(v[0].to_bits(), 2000f64.to_bits());
        let crit = 2.0 * (2000.0f64 * 52.5).sqrt();
        assert!((v[1] - crit / 2.0).abs() < 1e-12);
        assert_eq!(iv[1].1.to_bits(), crit.to_bits());
    }

    #[test]
    fn bound_errors_name_the_flag_and_the_fix() {
        for (text, needle) in [
            ("k", "NAME=LOWER..UPPER"),
            ("k=linspace(1,2,3)", "continuous interval"),
            ("k=..5", "lower bound is missing"),
            ("k=1..", "upper bound is missing"),
            ("k=1..(2", "not an expression"),
            ("=1..2", "not a parameter name"),
        ] {
            let e = Bound::parse(text).unwrap_err().to_string();
            assert!(e.starts_with(&format!("'{text}'")), "{e}");
            assert!(e.contains(needle), "{text}: {e}");
        }
        let params = |n: &str| (n == "k" || n == "c").then_some(1.0);
        for (text, needle) in [
            ("k=5..1", "below the lower bound"),
            ("k=1..q", "cannot be evaluated"),
            ("k=1..sqrt(-1)", "cannot be evaluated"),
        ] {
            let b = [Bound::parse(text).unwrap()];
            let e = space(&b, &params).values(&[0.5]).unwrap_err().to_string();
            assert!(e.contains(needle), "{text}: {e}");
        }
        let b = [Bound::parse("zz=1..2").unwrap()];
        let e = space(&b, &params).check().unwrap_err().to_string();
        assert!(e.contains("not a parameter"), "{e}");
        let b = [
            Bound::parse("k=1..2").unwrap(),
            Bound::parse("k=1..3").unwrap(),
        ];
        let e = space(&b, &params).check().unwrap_err().to_string();
        assert!(e.contains("twice"), "{e}");
    }

    #[test]
    fn a_quadratic_bowl_is_found_to_the_tolerance() {
        // (x − 0.3)² + 10 (y − 0.71)² over [0, 1] × [0, 2]: the minimum is interior.
        let bounds = [
            Bound::parse("x=0..1").unwrap(),
            Bound::parse("y=0..2").unwrap(),
        ];
        let params = |n: &str| matches!(n, "x" | "y").then_some(0.0);
        let s = space(&bounds, &params);
        let make = || |v: &[f64]| Ok((v[0] - 0.3).powi(2) + 10.0 * (v[1] - 0.71).powi(2));
        let o = minimize(&s, &Settings::default(), &make).unwrap();
        assert!((o.best.values[0] - 0.3).abs() < 1e-6, "{:?}", o.best);
        assert!((o.best.values[1] - 0.71).abs() < 1e-6, "{:?}", o.best);
        assert!(o.converged && o.sides.iter().all(|&s| s == Side::Interior));
    }

    #[test]
    fn a_minimum_outside_the_box_lands_on_the_bound() {
        let bounds = [
            Bound::parse("x=0..1").unwrap(),
            Bound::parse("y=0..x").unwrap(),
        ];
        let params = |n: &str| matches!(n, "x" | "y").then_some(0.0);
        let s = space(&bounds, &params);
        // Wants x = 2 (beyond the upper bound) and y as large as allowed (y ≤ x).
        let make = || |v: &[f64]| Ok((v[0] - 2.0).powi(2) - v[1]);
        let o = minimize(&s, &Settings::default(), &make).unwrap();
        assert_eq!(o.sides, vec![Side::Upper, Side::Upper]);
        assert!((o.best.values[0] - 1.0).abs() < 1e-12 && (o.best.values[1] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn failures_count_as_infinite_and_everywhere_is_an_error() {
        let bounds = [Bound::parse("x=-1..1").unwrap()];
        let params = |n: &str| (n == "x").then_some(0.0);
        let s = space(&bounds, &params);
        let make = || {
            |v: &[f64]| {
                if v[0] < 0.0 {
                    Err("negative".to_string())
                } else {
                    Ok((v[0] - 0.25).powi(2))
                }
            }
        };
        let o = minimize(&s, &Settings::default(), &make).unwrap();
        assert!((o.best.values[0] - 0.25).abs() < 1e-6);
        assert!(o.failed_evaluations >= 10);
        assert_eq!(o.first_failure.as_ref().unwrap().1, "negative");
        let never = || |_: &[f64]| -> Result<f64, String> { Err("resonance".into()) };
        let e = minimize(&s, &Settings::default(), &never)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("any of the 21 grid points") && e.contains("resonance"),
            "{e}"
        );
    }

    #[test]
    fn the_result_does_not_depend_on_the_thread_count() {
        let bounds = [
            Bound::parse("x=0..3").unwrap(),
            Bound::parse("y=-1..1").unwrap(),
        ];
        let params = |n: &str| matches!(n, "x" | "y").then_some(0.0);
        let s = space(&bounds, &params);
        // Rosenbrock-like valley with several grid minima.
        let make =
            || |v: &[f64]| Ok((1.0 - v[0]).powi(2) + 5.0 * (v[1] - (v[0] - 1.5).sin()).powi(2));
        let one = minimize(
            &s,
            &Settings {
                jobs: 1,
                ..Settings::default()
            },
            &make,
        )
        .unwrap();
        let two = minimize(
            &s,
            &Settings {
                jobs: 2,
                ..Settings::default()
            },
            &make,
        )
        .unwrap();
        assert_eq!(one, two);
    }

    #[test]
    fn settings_errors_name_the_setting_and_its_value() {
        let e = Settings {
            max_evaluations: 3,
            ..Settings::default()
        }
        .validate()
        .unwrap_err();
        assert!(matches!(
            e,
            SettingsError::TooFewEvaluations { max_evaluations: 3 }
        ));
        assert_eq!(e.to_string(), "`max_evaluations` must be at least 4");
        let e = Settings {
            f_tol: 1.0,
            ..Settings::default()
        }
        .validate()
        .unwrap_err();
        assert!(
            matches!(e, SettingsError::Tolerances { f_tol, .. } if f_tol.to_bits() == 1f64.to_bits())
        );
        assert!(matches!(
            Settings {
                grid: 1,
                ..Settings::default()
            }
            .validate(),
            Err(SettingsError::SinglePointGrid)
        ));
        let bounds = [
            Bound::parse("x=0..1").unwrap(),
            Bound::parse("y=0..1").unwrap(),
        ];
        let params = |n: &str| matches!(n, "x" | "y").then_some(0.0);
        let s = space(&bounds, &params);
        let make = || |v: &[f64]| Ok(v[0]);
        let settings = Settings {
            grid: 1001,
            ..Settings::default()
        };
        let e = minimize(&s, &settings, &make).unwrap_err();
        assert!(
            matches!(
                &e,
                OptimizeError::Settings(SettingsError::TooManyPoints {
                    grid: 1001,
                    variables: 2,
                    ..
                })
            ),
            "{e:?}"
        );
        assert_eq!(
            e.to_string(),
            "`grid` 1001 over 2 variables is 1002001 points, more than 1000000: give a smaller `grid`"
        );
        let none = space(&[], &params);
        let e = minimize(&none, &Settings::default(), &make).unwrap_err();
        assert!(
            matches!(e, OptimizeError::Settings(SettingsError::NothingToVary)),
            "{e:?}"
        );
    }
}
