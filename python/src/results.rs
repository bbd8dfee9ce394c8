//! What `sulky.Model`'s methods return. Arrays are made once, when the result is, by moving
//! the engine's vectors into NumPy (no copy for 1-D data); the same array object is returned
//! on every access.

use numpy::ndarray::Array2;
use numpy::{Complex64, IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyImportError, PyKeyError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sulky::Mat;

/// A faer matrix as a 2-D NumPy array (row-major).
fn matrix<'py>(py: Python<'py>, m: &Mat<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// `pandas.DataFrame(columns)`, or an ImportError that says how to get pandas.
fn data_frame<'py>(py: Python<'py>, columns: Bound<'py, PyDict>) -> PyResult<Bound<'py, PyAny>> {
    let pandas = py
        .import("pandas")
        .map_err(|_| PyImportError::new_err("to_pandas() needs pandas: pip install pandas"))?;
    pandas.getattr("DataFrame")?.call1((columns,))
}

/// Numeric M, C and K in coordinate order: M q'' + C q' + K q = F.
#[pyclass(frozen, module = "sulky", name = "Matrices")]
pub struct Matrices {
    /// The coordinates: row and column i belong to coordinates[i].
    #[pyo3(get)]
    coordinates: Vec<String>,
    /// The mass matrix (2-D array).
    #[pyo3(get)]
    m: Py<PyArray2<f64>>,
    /// The damping matrix.
    #[pyo3(get)]
    c: Py<PyArray2<f64>>,
    /// The stiffness matrix.
    #[pyo3(get)]
    k: Py<PyArray2<f64>>,
    /// For a nonlinear model, the point it was linearised about: {coordinate: (value, rate)};
    /// None for a linear model.
    linearised_at: Option<Vec<(String, f64, f64)>>,
    /// How the matrices were obtained (the operating point and why).
    #[pyo3(get)]
    notes: Vec<String>,
}

impl Matrices {
    pub(crate) fn new(py: Python<'_>, mck: sulky::Matrices) -> PyResult<Matrices> {
        Ok(Matrices {
            m: matrix(py, &mck.m).unbind(),
            c: matrix(py, &mck.c).unbind(),
            k: matrix(py, &mck.k).unbind(),
            coordinates: mck.coordinates,
            linearised_at: mck.linearised_at,
            notes: mck.notes,
        })
    }
}

#[pymethods]
impl Matrices {
    /// {coordinate: (value, rate)} of the linearisation, or None for a linear model.
    #[getter]
    fn linearised_at<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(at) = &self.linearised_at else {
            return Ok(None);
        };
        let out = PyDict::new(py);
        for (name, q, v) in at {
            out.set_item(name, (q, v))?;
        }
        Ok(Some(out))
    }

    fn __repr__(&self) -> String {
        format!("Matrices(coordinates={:?})", self.coordinates)
    }
}

/// Modes and stability.
///
/// `freq_hz`, `damping_ratio` and the columns of `shapes` belong to the oscillating modes,
/// lowest first (rigid-body modes and modes that do not oscillate are in `modes` only);
/// `eigenvalues` holds every finite eigenvalue, conjugates included.
#[pyclass(frozen, module = "sulky", name = "Modes")]
pub struct Modes {
    /// Every finite eigenvalue λ (1/s), rigid-body modes first, then by natural frequency.
    #[pyo3(get)]
    eigenvalues: Py<PyArray1<Complex64>>,
    /// Natural frequency |λ|/2π (Hz) of each oscillating mode.
    #[pyo3(get)]
    freq_hz: Py<PyArray1<f64>>,
    /// Damping ratio −Re λ/|λ| of each oscillating mode (negative when it grows).
    #[pyo3(get)]
    damping_ratio: Py<PyArray1<f64>>,
    /// The shapes of the oscillating modes as columns (coordinates × modes, complex; the
    /// largest entry of each is 1).
    #[pyo3(get)]
    shapes: Py<PyArray2<Complex64>>,
    /// Whether no mode grows.
    #[pyo3(get)]
    stable: bool,
    report: sulky::Modes,
}

impl Modes {
    pub(crate) fn new(py: Python<'_>, report: sulky::Modes) -> PyResult<Modes> {
        let oscillating: Vec<&sulky::modal::Mode> = report
            .modes()
            .iter()
            .filter(|m| m.class != sulky::modal::Class::RigidBody && m.freq_hz().is_some())
            .collect();
        let n = report.analysis().coordinates.len();
        let shapes = Array2::from_shape_fn((n, oscillating.len()), |(i, j)| {
            oscillating[j].shape.get(i).copied().unwrap_or_default()
        });
        Ok(Modes {
            eigenvalues: PyArray1::from_vec(py, report.eigenvalues()).unbind(),
            freq_hz: PyArray1::from_vec(py, report.freq_hz()).unbind(),
            damping_ratio: PyArray1::from_vec(
                py,
                oscillating
                    .iter()
                    .map(|m| m.damping_ratio.unwrap_or(f64::NAN))
                    .collect(),
            )
            .unbind(),
            shapes: shapes.into_pyarray(py).unbind(),
            stable: report.stable(),
            report,
        })
    }
}

#[pymethods]
impl Modes {
    /// Every mode as a dict: class (`stable`, `undamped`, `unstable`, `rigid-body`,
    /// `infinite`), eigenvalue, natural_frequency (rad/s), freq_hz, damping_ratio,
    /// growth_rate (1/s), doubling_time (s), multiplicity and shape (complex array).
    #[getter]
    fn modes<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.report
            .modes()
            .iter()
            .map(|m| {
                let d = PyDict::new(py);
                d.set_item("class", m.class.as_str())?;
                d.set_item("eigenvalue", m.eigenvalue)?;
                d.set_item("natural_frequency", m.natural_frequency)?;
                d.set_item("freq_hz", m.freq_hz())?;
                d.set_item("damping_ratio", m.damping_ratio)?;
                d.set_item("growth_rate", m.growth_rate)?;
                d.set_item("doubling_time", m.doubling_time)?;
                d.set_item("multiplicity", m.multiplicity)?;
                d.set_item("shape", PyArray1::from_slice(py, &m.shape))?;
                Ok(d)
            })
            .collect()
    }

    /// What makes a mode unstable or undamped, and other findings, most serious first: dicts
    /// with severity (`error`, `warning`, `note`), message, components and coordinates.
    #[getter]
    fn diagnosis<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.report
            .diagnosis()
            .iter()
            .map(|x| {
                let d = PyDict::new(py);
                d.set_item("severity", x.severity.as_str())?;
                d.set_item("message", &x.message)?;
                d.set_item("components", &x.components)?;
                d.set_item("coordinates", &x.coordinates)?;
                Ok(d)
            })
            .collect()
    }

    /// The report `sulky modes` prints.
    fn to_text(&self) -> String {
        self.report.to_text()
    }

    fn __str__(&self) -> String {
        self.report.to_text()
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let f = self.freq_hz.bind(py).to_vec().unwrap_or_default();
        format!(
            "Modes(stable={}, freq_hz={f:?})",
            if self.stable { "True" } else { "False" }
        )
    }
}

/// A simulated trajectory: `time` and, per coordinate x, the columns `x` and `x'`.
#[pyclass(frozen, module = "sulky", name = "Simulation")]
pub struct Simulation {
    /// The output times (s).
    #[pyo3(get)]
    time: Py<PyArray1<f64>>,
    /// The column names: every coordinate, then every rate (`theta'`).
    #[pyo3(get)]
    columns: Vec<String>,
    values: Vec<Py<PyArray1<f64>>>,
    /// The method that ran (`dopri5`, `exact`, ...).
    #[pyo3(get)]
    method: &'static str,
    /// What was chosen and what happened, as sentences.
    #[pyo3(get)]
    notes: Vec<String>,
    stats: sulky::ode::Stats,
}

impl Simulation {
    pub(crate) fn new(py: Python<'_>, sim: sulky::Simulation) -> PyResult<Simulation> {
        let method = sim.method;
        let stats = sim.stats;
        let notes = sim.notes.clone();
        let (time, named) = sim.into_columns();
        let (columns, values): (Vec<String>, Vec<Py<PyArray1<f64>>>) = named
            .into_iter()
            .map(|(n, v)| (n, v.into_pyarray(py).unbind()))
            .unzip();
        Ok(Simulation {
            time: time.into_pyarray(py).unbind(),
            columns,
            values,
            method,
            notes,
            stats,
        })
    }
}

#[pymethods]
impl Simulation {
    /// The column `name` (a coordinate, or its rate `x'`); `sim['t']` is the time.
    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        if name == "t" || name == "time" {
            return Ok(self.time.bind(py).clone());
        }
        match self.columns.iter().position(|c| c == name.trim()) {
            Some(i) => Ok(self.values[i].bind(py).clone()),
            None => Err(PyKeyError::new_err(format!(
                "no column `{name}`; the columns are {}",
                self.columns.join(", ")
            ))),
        }
    }

    fn __len__(&self, py: Python<'_>) -> usize {
        self.time.bind(py).len()
    }

    /// Solver statistics: steps, rejected, rhs_evaluations, jacobian_evaluations,
    /// factorisations, newton_iterations.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = &self.stats;
        let d = PyDict::new(py);
        d.set_item("steps", s.steps)?;
        d.set_item("rejected", s.rejected)?;
        d.set_item("rhs_evaluations", s.rhs_evaluations)?;
        d.set_item("jacobian_evaluations", s.jacobian_evaluations)?;
        d.set_item("factorisations", s.factorisations)?;
        d.set_item("newton_iterations", s.newton_iterations)?;
        Ok(d)
    }

    /// A pandas DataFrame with the column `t` and every coordinate and rate.
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let d = PyDict::new(py);
        d.set_item("t", self.time.bind(py))?;
        for (name, v) in self.columns.iter().zip(&self.values) {
            d.set_item(name, v.bind(py))?;
        }
        data_frame(py, d)
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "Simulation(method={:?}, rows={}, columns={:?})",
            self.method,
            self.__len__(py),
            self.columns
        )
    }
}

/// The result of a sweep: per case (in grid order, the last parameter fastest) the parameter
/// values and the metrics; `sweep['k']`, `sweep['amplitude(theta)']` are arrays (NaN where a
/// case failed: `errors` says why).
#[pyclass(frozen, module = "sulky", name = "Sweep")]
pub struct Sweep {
    /// The varied parameters, in order.
    #[pyo3(get)]
    parameters: Vec<String>,
    /// The metrics, as written.
    #[pyo3(get)]
    metrics: Vec<String>,
    columns: Vec<Py<PyArray1<f64>>>,
    /// (case index, why) for each case that failed.
    #[pyo3(get)]
    errors: Vec<(usize, String)>,
    /// How the metrics were computed (frequency response, simulation, batched).
    #[pyo3(get)]
    path: String,
    /// How bare numbers in the ranges were read.
    #[pyo3(get)]
    notes: Vec<String>,
}

impl Sweep {
    pub(crate) fn new(py: Python<'_>, sweep: sulky::Sweep, notes: Vec<String>) -> PyResult<Sweep> {
        let names = sweep.parameters.iter().chain(&sweep.metrics);
        // Every name is the sweep's own: each column exists.
        let columns = names
            .map(|n| {
                sweep
                    .column(n)
                    .unwrap_or_default()
                    .into_pyarray(py)
                    .unbind()
            })
            .collect();
        Ok(Sweep {
            columns,
            errors: sweep.errors().to_vec(),
            parameters: sweep.parameters,
            metrics: sweep.metrics,
            path: sweep.path,
            notes,
        })
    }

    fn names(&self) -> impl Iterator<Item = &String> {
        self.parameters.iter().chain(&self.metrics)
    }
}

#[pymethods]
impl Sweep {
    /// The values of a parameter (SI) or of a metric, per case.
    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        match self.names().position(|n| n == name.trim()) {
            Some(i) => Ok(self.columns[i].bind(py).clone()),
            None => {
                let known: Vec<&str> = self.names().map(String::as_str).collect();
                Err(PyKeyError::new_err(format!(
                    "no column `{name}`; the columns are {}",
                    known.join(", ")
                )))
            }
        }
    }

    fn __len__(&self, py: Python<'_>) -> usize {
        self.columns.first().map_or(0, |c| c.bind(py).len())
    }

    /// A pandas DataFrame: a column per parameter, then per metric.
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let d = PyDict::new(py);
        for (name, v) in self.names().zip(&self.columns) {
            d.set_item(name, v.bind(py))?;
        }
        data_frame(py, d)
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "Sweep(cases={}, parameters={:?}, metrics={:?}, failed={})",
            self.__len__(py),
            self.parameters,
            self.metrics,
            self.errors.len()
        )
    }
}

/// How a model's equations compare with another's.
#[pyclass(frozen, module = "sulky", name = "Comparison")]
pub struct Comparison {
    inner: sulky::Comparison,
}

impl Comparison {
    pub(crate) fn new(inner: sulky::Comparison) -> Comparison {
        Comparison { inner }
    }
}

#[pymethods]
impl Comparison {
    /// Whether the accelerations agree at every state compared.
    #[getter]
    fn equivalent(&self) -> bool {
        self.inner.equivalent
    }

    /// How many random states were compared.
    #[getter]
    fn states(&self) -> usize {
        self.inner.states
    }

    /// The largest relative difference of accelerations seen.
    #[getter]
    fn max_difference(&self) -> f64 {
        self.inner.max_difference
    }

    /// Whether the equations were compared row by row (a singular mass matrix).
    #[getter]
    fn row_by_row(&self) -> bool {
        self.inner.row_by_row
    }

    /// The terms that differ: dicts with coordinate, variable (`x`, `x'`, `u`, `t`, `1`),
    /// values (this model's and the other's) and terms (as text).
    #[getter]
    fn differences<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.inner
            .differences
            .iter()
            .map(|x| {
                let d = PyDict::new(py);
                d.set_item("coordinate", &x.coordinate)?;
                d.set_item("variable", x.variable.text())?;
                d.set_item("values", (x.values[0], x.values[1]))?;
                d.set_item("terms", (&x.terms[0], &x.terms[1]))?;
                Ok(d)
            })
            .collect()
    }

    fn __bool__(&self) -> bool {
        self.inner.equivalent
    }

    fn __repr__(&self) -> String {
        format!(
            "Comparison(equivalent={}, states={}, differences={})",
            if self.inner.equivalent {
                "True"
            } else {
                "False"
            },
            self.inner.states,
            self.inner.differences.len()
        )
    }
}

/// The result of `Model.minimize`.
#[pyclass(frozen, module = "sulky", name = "Optimum")]
pub struct Optimum {
    inner: sulky::Optimum,
}

impl Optimum {
    pub(crate) fn new(inner: sulky::Optimum) -> Optimum {
        Optimum { inner }
    }
}

#[pymethods]
impl Optimum {
    /// The best point found: {parameter: SI value}.
    #[getter]
    fn best<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, v) in self.inner.names.iter().zip(&self.inner.best.values) {
            d.set_item(name, v)?;
        }
        Ok(d)
    }

    /// The objective at the best point.
    #[getter]
    fn value(&self) -> f64 {
        self.inner.best.value
    }

    /// Where each parameter lies in its interval: `interior`, `lower` or `upper`.
    #[getter]
    fn sides(&self) -> Vec<&'static str> {
        self.inner.sides.iter().map(|s| s.name()).collect()
    }

    /// Whether the local search that found the optimum converged.
    #[getter]
    fn converged(&self) -> bool {
        self.inner.converged
    }

    /// Evaluations of the objective in all.
    #[getter]
    fn evaluations(&self) -> usize {
        self.inner.evaluations
    }

    fn __repr__(&self) -> String {
        let best: Vec<String> = self
            .inner
            .names
            .iter()
            .zip(&self.inner.best.values)
            .map(|(n, v)| format!("{n}={v}"))
            .collect();
        format!(
            "Optimum({}, value={})",
            best.join(", "),
            self.inner.best.value
        )
    }
}
