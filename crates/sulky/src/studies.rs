//! Sweeps and optimisation through the facade: [`Model::sweep`](crate::Model::sweep) and
//! [`Model::minimize`](crate::Model::minimize), with the ranges, bounds and metrics written as
//! on the command line.

use sulky_mech::Equations;
use sulky_study::{Bound, Evaluator, Grid, Metric, Range, Shard, Space, optimize};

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
/// fastest).
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// The varied parameters, in the order given.
    pub parameters: Vec<String>,
    /// The metrics, as written.
    pub metrics: Vec<String>,
    /// Per case, the parameter values (SI), in the order of `parameters`.
    pub cases: Vec<Vec<f64>>,
    /// Per case, the metric values, or why the case failed.
    pub values: Vec<Result<Vec<f64>, String>>,
    /// How the metrics were computed (frequency response, simulation, batched).
    pub path: String,
    /// How bare numbers in the ranges were read (in the parameter's written unit).
    pub notes: Vec<String>,
}

impl Sweep {
    /// The values of metric `name` per case (NaN where the case failed).
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.metrics.iter().position(|m| m == name.trim())?;
        let value = |row: &Result<Vec<f64>, String>| row.as_ref().map_or(f64::NAN, |v| v[k]);
        Some(self.values.iter().map(value).collect())
    }
}

fn metrics(texts: &[&str]) -> Result<Vec<Metric>> {
    let parsed = texts.iter().map(|m| Metric::parse(m));
    Ok(parsed.collect::<Result<_, _>>()?)
}

pub(crate) fn sweep(
    file: &sulky_model::Model,
    mut equations: Equations,
    vary: &[&str],
    metric_texts: &[&str],
    options: &SweepOptions,
) -> Result<Sweep> {
    options.simulate.validate()?;
    let mut ranges = vary
        .iter()
        .map(|v| Range::parse(v))
        .collect::<Result<Vec<_>, _>>()?;
    let mut notes = Vec::new();
    for r in &mut ranges {
        notes.extend(r.read_units(file)?);
    }
    let metrics = metrics(metric_texts)?;
    let grid = {
        let params = |n: &str| equations.parameter(n);
        Grid::expand(&ranges, &params, file.units.resolver())?
    };
    let mut evaluator = Evaluator::new(
        file,
        &mut equations,
        &grid.names,
        &metrics,
        options.simulate,
        options.settle,
    )?;
    let path = evaluator.path_description();
    let results = sulky_study::run(&grid, Shard::ALL, &evaluator, options.jobs, &|_| {})
        .map_err(Error::Sweep)?;
    let width = results.width;
    let mut failures = results.errors.iter().peekable();
    let values = (0..results.len())
        .map(|r| match failures.next_if(|(k, _)| *k == r) {
            Some((_, why)) => Err(why.clone()),
            None => Ok(results.values[r * width..(r + 1) * width].to_vec()),
        })
        .collect();
    Ok(Sweep {
        parameters: grid.names.clone(),
        metrics: metric_texts.iter().map(|m| m.trim().to_string()).collect(),
        cases: (0..grid.len()).map(|k| grid.case(k).to_vec()).collect(),
        values,
        path,
        notes,
    })
}

pub(crate) fn minimize(
    file: &sulky_model::Model,
    mut equations: Equations,
    vary: &[&str],
    objective: &str,
    options: &OptimizeOptions,
) -> Result<Optimum> {
    options.simulate.validate()?;
    let mut bounds = vary
        .iter()
        .map(|v| Bound::parse(v))
        .collect::<Result<Vec<_>, _>>()?;
    for b in &mut bounds {
        b.read_units(file)?;
    }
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
