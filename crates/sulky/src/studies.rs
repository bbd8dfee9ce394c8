//! Sweeps and optimisation through the facade: [`Model::sweep`](crate::Model::sweep) and
//! [`Model::minimize`](crate::Model::minimize), with the ranges, bounds and metrics written as
//! on the command line.

use std::ops::ControlFlow;

use sulky_mech::Equations;
use sulky_study::{
    Block, Bound, Evaluator, Grid, MAX_CASES, Metric, Range, RangeError, Results, RunError, Shard,
    Space, optimize, run_blocks,
};

use crate::error::{Error, Result};
use crate::{Optimum, SimulateOptions};

/// How a sweep runs.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepOptions {
    /// The simulation of time-domain metrics (`peak`, `rms`); frequency-response metrics
    /// (`amplitude`) need none. Its `t_end` is the window's end.
    pub simulate: SimulateOptions,
    /// Time-domain metrics ignore the window before this time (s).
    pub settle: f64,
    /// Worker threads (0: one per core).
    pub jobs: usize,
}

impl Default for SweepOptions {
    /// One second of simulation from t = 0, every core.
    fn default() -> Self {
        SweepOptions {
            simulate: SimulateOptions::default(),
            settle: 0.0,
            jobs: 0,
        }
    }
}

/// How an optimisation runs: the search, and the simulation its objective may need.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct OptimizeOptions {
    /// The grid and the local searches.
    pub search: optimize::Settings,
    /// The simulation of a time-domain objective.
    pub simulate: SimulateOptions,
    /// A time-domain objective ignores the window before this time (s).
    pub settle: f64,
}

/// The result of a sweep: one row per case, in grid order (the last varied parameter
/// fastest). Stored flat, as the sweep made it: a million cases are two vectors, not a
/// million small ones.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// The varied parameters, in the order given.
    pub parameters: Vec<String>,
    /// The metrics, as written.
    pub metrics: Vec<String>,
    /// How the metrics were computed (frequency response, simulation, batched).
    pub path: String,
    /// How bare numbers in the ranges were read (in the parameter's written unit).
    pub notes: Vec<String>,
    grid: Grid,
    /// The metric values, case after case (`metrics.len()` per case).
    values: Vec<f64>,
    /// (case, why) for each case that failed, in order.
    errors: Vec<(usize, String)>,
}

impl Sweep {
    /// The number of cases.
    pub fn len(&self) -> usize {
        self.grid.len()
    }

    /// Whether there are no cases.
    pub fn is_empty(&self) -> bool {
        self.grid.len() == 0
    }

    /// The parameter values (SI) of case `k`, in the order of `parameters`.
    pub fn case(&self, k: usize) -> &[f64] {
        self.grid.case(k)
    }

    /// The metric values of case `k`, in the order of `metrics`, or why the case failed.
    pub fn row(&self, k: usize) -> Result<&[f64], &str> {
        match self.errors.binary_search_by_key(&k, |e| e.0) {
            Ok(i) => Err(&self.errors[i].1),
            Err(_) => {
                let w = self.metrics.len();
                Ok(&self.values[k * w..(k + 1) * w])
            }
        }
    }

    /// The cases that failed, `(case, why)`, in order.
    pub fn errors(&self) -> &[(usize, String)] {
        &self.errors
    }

    /// The values per case of a varied parameter (SI) or of a metric (NaN where the case
    /// failed).
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let name = name.trim();
        if let Some(j) = self.parameters.iter().position(|p| p == name) {
            return Some((0..self.len()).map(|k| self.grid.case(k)[j]).collect());
        }
        let j = self.metrics.iter().position(|m| m == name)?;
        let w = self.metrics.len();
        let mut column: Vec<f64> = self.values.iter().skip(j).step_by(w).copied().collect();
        for (k, _) in &self.errors {
            column[*k] = f64::NAN;
        }
        Some(column)
    }
}

fn metrics(texts: &[&str]) -> Result<Vec<Metric>> {
    let parsed = texts.iter().map(|m| Metric::parse(m));
    Ok(parsed.collect::<Result<_, _>>()?)
}

/// The cases of a sweep, made before it runs: from ranges written as on the command line
/// ([`Model::grid`](crate::Model::grid)) or from lists of SI values
/// ([`Model::grid_of_values`](crate::Model::grid_of_values)). Its size is known before any
/// case is evaluated.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepGrid {
    grid: Grid,
    notes: Vec<String>,
}

impl SweepGrid {
    /// The number of cases.
    pub fn len(&self) -> usize {
        self.grid.len()
    }

    /// Whether there are no cases (never, for a grid the model made).
    pub fn is_empty(&self) -> bool {
        self.grid.len() == 0
    }

    /// The varied parameters, in order.
    pub fn parameters(&self) -> &[String] {
        &self.grid.names
    }

    /// The SI values of case `k` (`k < len()`), in the order of [`SweepGrid::parameters`].
    pub fn case(&self, k: usize) -> &[f64] {
        self.grid.case(k)
    }

    /// How bare numbers in the ranges were read (in the parameter's written unit).
    pub fn notes(&self) -> &[String] {
        &self.notes
    }
}

/// The grid of ranges such as `k=linspace(20, 80, 7)` (see [`Model::sweep`](crate::Model::sweep)).
pub(crate) fn grid(
    file: &sulky_model::Model,
    equations: &Equations,
    vary: &[&str],
) -> Result<SweepGrid> {
    let mut ranges = vary
        .iter()
        .map(|v| Range::parse(v))
        .collect::<Result<Vec<_>, _>>()?;
    let mut notes = Vec::new();
    for r in &mut ranges {
        notes.extend(r.read_units(file)?);
    }
    let params = |n: &str| equations.parameter(n);
    let grid = Grid::expand(&ranges, &params, file.units.resolver())?;
    Ok(SweepGrid { grid, notes })
}

/// The Cartesian product of SI value lists, the last parameter fastest (as a grid of ranges).
pub(crate) fn grid_of_values(equations: &Equations, vary: &[(&str, &[f64])]) -> Result<SweepGrid> {
    let fault = |name: &str, message: String| {
        Error::Range(RangeError {
            text: name.to_string(),
            message,
        })
    };
    let mut total: usize = 1;
    for (i, &(name, values)) in vary.iter().enumerate() {
        if equations.parameter(name).is_none() {
            let known: Vec<&str> = equations.parameters.iter().map(|p| p.0.as_str()).collect();
            return Err(fault(
                name,
                format!(
                    "`{name}` is not a parameter of the model; the parameters are {}",
                    known.join(", ")
                ),
            ));
        }
        if vary[..i].iter().any(|v| v.0 == name) {
            return Err(fault(name, format!("`{name}` is swept twice")));
        }
        if values.is_empty() {
            return Err(fault(name, format!("`{name}` is given no values")));
        }
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            return Err(fault(
                name,
                format!("the values of `{name}` must be finite, not {v}"),
            ));
        }
        total = total
            .checked_mul(values.len())
            .filter(|&t| t <= MAX_CASES)
            .ok_or_else(|| {
                fault(
                    name,
                    format!("the sweep would have more than {MAX_CASES} cases: split it"),
                )
            })?;
    }
    let mut grid = Grid {
        names: vary.iter().map(|v| v.0.to_string()).collect(),
        values: Vec::with_capacity(total * vary.len()),
    };
    for k in 0..total {
        // Case k in mixed radix, the last parameter the fastest digit.
        let mut rest = k;
        let start = grid.values.len();
        grid.values.resize(start + vary.len(), 0.0);
        for (j, &(_, values)) in vary.iter().enumerate().rev() {
            grid.values[start + j] = values[rest % values.len()];
            rest /= values.len();
        }
    }
    Ok(SweepGrid {
        grid,
        notes: Vec::new(),
    })
}

/// Evaluates `metric_texts` at every case of `grid`; `progress` hears (cases done, cases in
/// all) between blocks of cases and may stop the sweep.
pub(crate) fn sweep(
    file: &sulky_model::Model,
    mut equations: Equations,
    grid: &SweepGrid,
    metric_texts: &[&str],
    options: &SweepOptions,
    progress: &mut dyn FnMut(usize, usize) -> ControlFlow<()>,
) -> Result<Sweep> {
    options.simulate.validate()?;
    let metrics = metrics(metric_texts)?;
    let SweepGrid { grid, notes } = grid;
    let mut evaluator = Evaluator::new(
        file,
        &mut equations,
        &grid.names,
        &metrics,
        options.simulate,
        options.settle,
    )?;
    let path = evaluator.path_description();
    let total = grid.len();
    let mut results = Results {
        shard: Shard::ALL,
        width: evaluator.width(),
        values: Vec::with_capacity(total * evaluator.width()),
        errors: Vec::new(),
    };
    let mut sink = |block: Block<'_>| {
        results.extend(&block);
        match progress(results.len(), total) {
            ControlFlow::Continue(()) => Ok(()),
            ControlFlow::Break(()) => Err(()),
        }
    };
    match run_blocks(
        grid,
        Shard::ALL,
        &evaluator,
        options.jobs,
        0,
        &|_| {},
        &mut sink,
    ) {
        Ok(()) => {}
        Err(RunError::Threads(e)) => return Err(Error::Sweep(e)),
        Err(RunError::Sink(())) => {
            return Err(Error::Interrupted {
                done: results.len(),
                total,
            });
        }
    }
    Ok(Sweep {
        parameters: grid.names.clone(),
        metrics: metric_texts.iter().map(|m| m.trim().to_string()).collect(),
        path,
        notes: notes.clone(),
        grid: grid.clone(),
        values: results.values,
        errors: results.errors,
    })
}

/// The bounds `k=20..80` as the command line reads them (bare numbers in the parameter's
/// written unit).
pub(crate) fn bounds_of_text(file: &sulky_model::Model, vary: &[&str]) -> Result<Vec<Bound>> {
    let mut bounds = vary
        .iter()
        .map(|v| Bound::parse(v))
        .collect::<Result<Vec<_>, _>>()?;
    for b in &mut bounds {
        b.read_units(file)?;
    }
    Ok(bounds)
}

/// Bounds given as SI numbers `(name, low, high)`: written as literals that read back to the
/// same `f64`, and not converted.
pub(crate) fn bounds_of_values(vary: &[(&str, f64, f64)]) -> Result<Vec<Bound>> {
    vary.iter()
        .map(|&(name, low, high)| {
            if !(low.is_finite() && high.is_finite()) {
                return Err(Error::Bound(sulky_study::BoundError {
                    text: name.to_string(),
                    message: format!("the bounds of `{name}` must be finite, not {low} and {high}"),
                }));
            }
            Ok(Bound::parse(&format!("{name}={low:?}..{high:?}"))?)
        })
        .collect()
}

pub(crate) fn minimize(
    file: &sulky_model::Model,
    mut equations: Equations,
    bounds: Vec<Bound>,
    objective: &str,
    options: &OptimizeOptions,
) -> Result<Optimum> {
    options.simulate.validate()?;
    let metric = metrics(&[objective])?.remove(0);
    let values = equations.parameters.clone();
    let params = |n: &str| values.iter().find(|(p, _)| p == n).map(|p| p.1);
    let space = Space {
        bounds: &bounds,
        parameters: &params,
        units: file.units.resolver(),
    };
    space.check()?;
    let names: Vec<String> = bounds.iter().map(|b| b.name.clone()).collect();
    let evaluator = Evaluator::new(
        file,
        &mut equations,
        &names,
        &[metric],
        options.simulate,
        options.settle,
    )?;
    let make = || {
        let mut e = evaluator.clone();
        move |v: &[f64]| e.evaluate(v).map(|m| m[0]).map_err(|e| e.to_string())
    };
    Ok(optimize::minimize(&space, &options.search, &make)?)
}
