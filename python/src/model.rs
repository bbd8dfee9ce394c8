//! `sulky.Model`: a model loaded and derived once. Every method releases the interpreter while
//! the engine works; values are SI numbers, as in the facade.

use std::ops::ControlFlow;
use std::path::PathBuf;

use numpy::{AllowTypeChange, PyArray1, PyArrayLike1};
use pyo3::exceptions::{PyKeyError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use sulky::study::Metric;
use sulky::{Method, OptimizeOptions, SimulateOptions, SweepOptions};

use crate::errors::to_py;
use crate::results::{Comparison, Matrices, Modes, Optimum, Simulation, Sweep};

/// A model: the validated file and its equations of motion, derived once.
///
/// Load with `Model.load(path)` or `Model.from_yaml(text)`. Parameters are SI numbers;
/// `with_parameter` returns a new model with one changed (the parameters defined from it
/// follow) without deriving the equations again. The methods may be called from several
/// threads; calls on one model take turns.
#[pyclass(frozen, module = "sulky", name = "Model")]
pub struct Model {
    inner: sulky::Model,
}

/// The solver's keyword arguments, read as the command line reads its flags: given here first,
/// then the model's `simulate:` block, then the defaults.
struct Solver<'a> {
    t_end: Option<f64>,
    method: Option<&'a str>,
    output_step: Option<f64>,
    dt: Option<f64>,
    rtol: Option<f64>,
    atol: Option<f64>,
    max_steps: Option<u64>,
}

impl Solver<'_> {
    /// The settings; `default_t_end` stands in when neither the call nor the model gives an
    /// end time (None: one is required).
    fn options(
        &self,
        file: &sulky::model::Model,
        default_t_end: Option<f64>,
    ) -> PyResult<SimulateOptions> {
        let sim = file.simulate.clone().unwrap_or_default();
        let method = match self.method.or(sim.method.as_deref()) {
            Some(name) => {
                Method::from_name(name).map_err(|e| PyValueError::new_err(e.to_string()))?
            }
            None => Method::Auto,
        };
        let t_end = self.t_end.or(sim.t_end).or(default_t_end).ok_or_else(|| {
            PyValueError::new_err(
                "no end time: give t_end=T (s), or `simulate: {t-end: T}` in the model",
            )
        })?;
        let defaults = SimulateOptions::default();
        Ok(SimulateOptions {
            method,
            t_end,
            dt: self.dt.or(sim.dt),
            output_step: self.output_step.or(sim.output_step),
            rtol: self.rtol.or(sim.rtol),
            atol: self.atol.or(sim.atol),
            max_steps: self.max_steps.unwrap_or(defaults.max_steps),
            ..defaults
        })
    }
}

/// The metrics: one text or a list of them, parsed; and whether any needs a simulation.
fn metrics(metric: &Bound<'_, PyAny>) -> PyResult<(Vec<String>, bool)> {
    let texts: Vec<String> = if metric.is_instance_of::<PyString>() {
        vec![metric.extract()?]
    } else {
        metric.extract().map_err(|_| {
            PyTypeError::new_err(
                "metric must be a text such as 'amplitude(theta)' or a list of them",
            )
        })?
    };
    let mut time_domain = false;
    for t in &texts {
        let m = Metric::parse(t).map_err(|e| PyValueError::new_err(e.to_string()))?;
        time_domain |= m.parts.iter().any(|p| p.is_time_domain());
    }
    Ok((texts, time_domain))
}

/// One entry of `vary`: a range written as on the command line, or SI values.
enum Vary {
    Text(String),
    Values(Vec<f64>),
}

fn vary_entry(name: &str, value: &Bound<'_, PyAny>) -> PyResult<Vary> {
    if value.is_instance_of::<PyString>() {
        return Ok(Vary::Text(format!("{name}={}", value.extract::<String>()?)));
    }
    if let Ok(x) = value.extract::<f64>() {
        return Ok(Vary::Values(vec![x]));
    }
    let array: PyArrayLike1<'_, f64, AllowTypeChange> = value.extract().map_err(|_| {
        PyTypeError::new_err(format!(
            "vary['{name}'] must be SI values (a sequence or 1-D array of numbers) or a range written as on the command line, such as 'linspace(10, 100, 10)'"
        ))
    })?;
    Ok(Vary::Values(array.as_array().to_vec()))
}

fn names_and_values(values: &Bound<'_, PyDict>) -> PyResult<Vec<(String, f64)>> {
    values
        .iter()
        .map(|(k, v)| {
            let name: String = k.extract()?;
            let value: f64 = v.extract().map_err(|_| {
                PyTypeError::new_err(format!("the value of '{name}' must be a number (SI)"))
            })?;
            Ok((name, value))
        })
        .collect()
}

impl Model {
    fn apply<T>(
        &self,
        py: Python<'_>,
        f: impl FnOnce(&sulky::Model) -> sulky::Result<T> + Send,
    ) -> PyResult<T>
    where
        T: Send,
    {
        let inner = &self.inner;
        py.detach(|| f(inner)).map_err(|e| to_py(py, e))
    }
}

#[pymethods]
impl Model {
    /// Reads, validates and derives the model file at `path`.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Model> {
        let inner = py
            .detach(|| sulky::Model::load(&path))
            .map_err(|e| to_py(py, e))?;
        Ok(Model { inner })
    }

    /// Reads, validates and derives a model from YAML text; diagnostics call it `name`.
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>"))]
    fn from_yaml(py: Python<'_>, text: &str, name: &str) -> PyResult<Model> {
        let inner = py
            .detach(|| sulky::Model::from_yaml_named(text, name))
            .map_err(|e| to_py(py, e))?;
        Ok(Model { inner })
    }

    /// The model's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name().to_string()
    }

    /// The generalised coordinates, in the order of every matrix and state.
    #[getter]
    fn coordinates(&self) -> Vec<String> {
        self.inner.coordinates()
    }

    /// The inputs (prescribed motions and forces).
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.inner.inputs()
    }

    /// Every parameter and its current SI value, in the file's dependency order.
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        for (name, value) in self.inner.parameters() {
            out.set_item(name, value)?;
        }
        Ok(out)
    }

    /// The warnings found when the file was validated, each with its location.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.inner.warnings()
    }

    /// The current SI value of parameter `name` (KeyError when there is none).
    fn parameter(&self, name: &str) -> PyResult<f64> {
        self.inner.parameter(name).ok_or_else(|| {
            let known: Vec<String> = self.inner.parameters().into_iter().map(|p| p.0).collect();
            PyKeyError::new_err(format!(
                "`{name}` is not a parameter; the parameters are {}",
                known.join(", ")
            ))
        })
    }

    /// The equations of motion as text, one per coordinate, as `sulky eom` prints them.
    fn equations(&self, py: Python<'_>) -> Vec<String> {
        let inner = &self.inner;
        py.detach(|| inner.equations())
    }

    /// A new model with parameter `name` set to `value` (SI); parameters defined from it
    /// follow. Nothing is derived again.
    fn with_parameter(&self, py: Python<'_>, name: &str, value: f64) -> PyResult<Model> {
        let inner = self.apply(py, |m| m.clone().with_parameter(name, value))?;
        Ok(Model { inner })
    }

    /// A new model with several parameters set at once (`{name: SI value}`).
    fn with_parameters(&self, py: Python<'_>, values: &Bound<'_, PyDict>) -> PyResult<Model> {
        let values = names_and_values(values)?;
        let inner = self.apply(py, |m| {
            let pairs: Vec<(&str, f64)> = values.iter().map(|(n, v)| (n.as_str(), *v)).collect();
            let mut m = m.clone();
            m.set_parameters(&pairs)?;
            Ok(m)
        })?;
        Ok(Model { inner })
    }

    /// A new model starting from other initial values: `{coordinate: value}` or
    /// `{coordinate: (value, rate)}` in SI; the coordinates not named keep theirs (a bare value
    /// starts from rest).
    fn with_initial(&self, py: Python<'_>, values: &Bound<'_, PyDict>) -> PyResult<Model> {
        let mut triples = Vec::new();
        for (k, v) in values.iter() {
            let name: String = k.extract()?;
            let (q, rate) = match v.extract::<(f64, f64)>() {
                Ok(pair) => pair,
                Err(_) => (
                    v.extract::<f64>().map_err(|_| {
                        PyTypeError::new_err(format!(
                            "the initial state of '{name}' must be a number or (value, rate) in SI"
                        ))
                    })?,
                    0.0,
                ),
            };
            triples.push((name, q, rate));
        }
        let inner = self.apply(py, |m| {
            let refs: Vec<(&str, f64, f64)> = triples
                .iter()
                .map(|(n, q, v)| (n.as_str(), *q, *v))
                .collect();
            m.clone().with_initial(&refs)
        })?;
        Ok(Model { inner })
    }

    /// Numeric M, C and K (of the linearisation, for a nonlinear model).
    fn matrices(&self, py: Python<'_>) -> PyResult<Matrices> {
        let mck = self.apply(py, |m| m.matrices())?;
        Matrices::new(py, mck)
    }

    /// Modes and stability, with the diagnosis of anything unstable or undamped.
    fn modes(&self, py: Python<'_>) -> PyResult<Modes> {
        let modes = self.apply(py, |m| m.modes())?;
        Modes::new(py, modes)
    }

    /// The static equilibrium, searched from the initial positions (t and the inputs at 0):
    /// a dict with positions ({coordinate: SI value}), iterations, residual, free (the
    /// coordinates nothing holds) and stiff (whether it is a stable rest).
    fn equilibrium<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let eq = self.apply(py, |m| m.equilibrium())?;
        let out = PyDict::new(py);
        let positions = PyDict::new(py);
        for (name, value) in &eq.positions {
            positions.set_item(name, value)?;
        }
        out.set_item("positions", positions)?;
        out.set_item("iterations", eq.iterations)?;
        out.set_item("residual", eq.residual)?;
        out.set_item("free", &eq.free)?;
        out.set_item("stiff", eq.stiff)?;
        Ok(out)
    }

    /// Simulates from the initial state. Settings not given come from the model's
    /// `simulate:` block, then the defaults (method `auto`, rtol 1e-6, atol 1e-9).
    #[pyo3(signature = (t_end = None, *, method = None, output_step = None, dt = None, rtol = None, atol = None, max_steps = None))]
    #[allow(clippy::too_many_arguments)]
    fn simulate(
        &self,
        py: Python<'_>,
        t_end: Option<f64>,
        method: Option<&str>,
        output_step: Option<f64>,
        dt: Option<f64>,
        rtol: Option<f64>,
        atol: Option<f64>,
        max_steps: Option<u64>,
    ) -> PyResult<Simulation> {
        let solver = Solver {
            t_end,
            method,
            output_step,
            dt,
            rtol,
            atol,
            max_steps,
        };
        let options = solver.options(self.inner.file(), None)?;
        let sim = self.apply(py, |m| m.simulate(&options))?;
        Simulation::new(py, sim)
    }

    /// The frequency response from `input` to `output` at the angular frequencies `omega`
    /// (rad/s): a complex array, per unit input amplitude.
    fn frf<'py>(
        &self,
        py: Python<'py>,
        input: &str,
        output: &str,
        omega: PyArrayLike1<'py, f64, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyArray1<numpy::Complex64>>> {
        let omegas = omega.as_array().to_vec();
        let h = self.apply(py, |m| m.frf(input, output, &omegas))?;
        Ok(PyArray1::from_vec(py, h))
    }

    /// Evaluates metrics over a grid of parameter values. `vary` maps each parameter to SI
    /// values (a sequence or array) or to a range written as on the command line
    /// (`'linspace(10, 2000, 399)'`, `'[40, 60] [N/m]'`; bare numbers in the parameter's
    /// written unit); every combination is a case, the last parameter fastest. `metric` is
    /// one metric or a list (`'amplitude(theta)'`, `'peak(abs(theta))'`). Ctrl-C stops it.
    #[pyo3(signature = (vary, metric, *, t_end = None, settle = 0.0, jobs = 0, method = None, output_step = None, dt = None, rtol = None, atol = None))]
    #[allow(clippy::too_many_arguments)]
    fn sweep(
        &self,
        py: Python<'_>,
        vary: &Bound<'_, PyDict>,
        metric: &Bound<'_, PyAny>,
        t_end: Option<f64>,
        settle: f64,
        jobs: usize,
        method: Option<&str>,
        output_step: Option<f64>,
        dt: Option<f64>,
        rtol: Option<f64>,
        atol: Option<f64>,
    ) -> PyResult<Sweep> {
        let (metric_texts, time_domain) = metrics(metric)?;
        let solver = Solver {
            t_end,
            method,
            output_step,
            dt,
            rtol,
            atol,
            max_steps: None,
        };
        let simulate = solver.options(self.inner.file(), (!time_domain).then_some(1.0))?;
        let options = SweepOptions {
            simulate,
            settle,
            jobs,
        };
        let mut entries = Vec::new();
        for (k, v) in vary.iter() {
            let name: String = k.extract()?;
            let entry = vary_entry(&name, &v)?;
            entries.push((name, entry));
        }
        if entries.is_empty() {
            return Err(PyValueError::new_err(
                "vary names no parameter: give {name: values}",
            ));
        }
        let grid = self.apply(py, |m| grid(m, &entries))?;
        let mut interrupted: Option<PyErr> = None;
        let result = {
            let inner = &self.inner;
            let refs: Vec<&str> = metric_texts.iter().map(String::as_str).collect();
            let interrupted = &mut interrupted;
            py.detach(move || {
                inner
                    .sweep_grid(&grid.0, &refs, &options, &mut |_, _| {
                        // Ctrl-C reaches Python's handler only when the main thread looks.
                        match Python::attach(|py| py.check_signals()) {
                            Ok(()) => ControlFlow::Continue(()),
                            Err(e) => {
                                *interrupted = Some(e);
                                ControlFlow::Break(())
                            }
                        }
                    })
                    .map(|s| (s, grid.1))
            })
        };
        if let Some(e) = interrupted {
            return Err(e);
        }
        let (sweep, notes) = result.map_err(|e| to_py(py, e))?;
        Sweep::new(py, sweep, notes)
    }

    /// Minimises one metric over the box `vary`: `{name: (low, high)}` in SI, or
    /// `{name: 'LOW..HIGH'}` written as on the command line (`'20..80'`,
    /// `'20 [N/m]..80 [N/m]'`; bare numbers in the parameter's written unit; a bound may read
    /// an earlier variable). A grid, then Nelder–Mead from its best points.
    #[pyo3(signature = (vary, objective, *, t_end = None, settle = 0.0, method = None, output_step = None, dt = None, rtol = None, atol = None))]
    #[allow(clippy::too_many_arguments)]
    fn minimize(
        &self,
        py: Python<'_>,
        vary: &Bound<'_, PyDict>,
        objective: &str,
        t_end: Option<f64>,
        settle: f64,
        method: Option<&str>,
        output_step: Option<f64>,
        dt: Option<f64>,
        rtol: Option<f64>,
        atol: Option<f64>,
    ) -> PyResult<Optimum> {
        let (_, time_domain) = metrics(PyString::new(py, objective).as_any())?;
        let solver = Solver {
            t_end,
            method,
            output_step,
            dt,
            rtol,
            atol,
            max_steps: None,
        };
        let simulate = solver.options(self.inner.file(), (!time_domain).then_some(1.0))?;
        let options = OptimizeOptions {
            simulate,
            settle,
            ..Default::default()
        };
        let mut texts = Vec::new();
        let mut values = Vec::new();
        for (k, v) in vary.iter() {
            let name: String = k.extract()?;
            if v.is_instance_of::<PyString>() {
                texts.push(format!("{name}={}", v.extract::<String>()?));
            } else {
                let (low, high): (f64, f64) = v.extract().map_err(|_| {
                    PyTypeError::new_err(format!(
                        "vary['{name}'] must be (low, high) in SI or a range written as on the command line, such as '20..80'"
                    ))
                })?;
                values.push((name, low, high));
            }
        }
        if !texts.is_empty() && !values.is_empty() {
            return Err(PyTypeError::new_err(
                "give every bound as text ('20..80') or every bound as (low, high) in SI, not both",
            ));
        }
        let optimum = self.apply(py, |m| {
            if values.is_empty() {
                let refs: Vec<&str> = texts.iter().map(String::as_str).collect();
                m.minimize(&refs, objective, &options)
            } else {
                let refs: Vec<(&str, f64, f64)> = values
                    .iter()
                    .map(|(n, l, h)| (n.as_str(), *l, *h))
                    .collect();
                m.minimize_si(&refs, objective, &options)
            }
        })?;
        Ok(Optimum::new(optimum))
    }

    /// Compares this model's equations with `other`'s at random states, naming every term
    /// that differs.
    fn compare(&self, py: Python<'_>, other: &Model) -> PyResult<Comparison> {
        let b = &other.inner;
        let comparison = self.apply(py, |a| a.compare(b))?;
        Ok(Comparison::new(comparison))
    }

    fn __repr__(&self) -> String {
        format!(
            "Model(name={:?}, coordinates={:?})",
            self.inner.name(),
            self.inner.coordinates()
        )
    }
}

/// The grid of `entries` and the notes on how its ranges were read. Ranges written as text
/// keep the command line's meaning (a range may read an earlier swept value) when every entry
/// is text; otherwise each text range is expanded on its own into SI values.
fn grid(
    model: &sulky::Model,
    entries: &[(String, Vary)],
) -> sulky::Result<(sulky::SweepGrid, Vec<String>)> {
    if entries.iter().all(|e| matches!(e.1, Vary::Text(_))) {
        let texts: Vec<&str> = entries
            .iter()
            .filter_map(|e| match &e.1 {
                Vary::Text(t) => Some(t.as_str()),
                Vary::Values(_) => None,
            })
            .collect();
        let grid = model.grid(&texts)?;
        let notes = grid.notes().to_vec();
        return Ok((grid, notes));
    }
    let mut notes = Vec::new();
    let mut lists = Vec::new();
    for (name, entry) in entries {
        let values = match entry {
            Vary::Values(v) => v.clone(),
            Vary::Text(t) => {
                let one = model.grid(&[t.as_str()])?;
                notes.extend(one.notes().iter().cloned());
                (0..one.len()).map(|k| one.case(k)[0]).collect()
            }
        };
        lists.push((name.as_str(), values));
    }
    let refs: Vec<(&str, &[f64])> = lists.iter().map(|(n, v)| (*n, v.as_slice())).collect();
    Ok((model.grid_of_values(&refs)?, notes))
}
