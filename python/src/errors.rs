//! The exceptions, and the one place a [`sulky::Error`] becomes one of them.
//!
//! | facade error | Python exception |
//! |---|---|
//! | `Load`, `Derive` | `ModelError` with `.file`, `.line`, `.column`, `.help`, `.diagnostics` |
//! | `Parameter`, `Name`, `Settings` (named by its keyword), `Range`, `Bound`, `Setup` | `ValueError` (a bad argument) |
//! | `Simulate`, `Compile` | `SolverError` |
//! | `Interrupted` | `KeyboardInterrupt` (raised by the signal handler's own error) |
//! | the rest (modes, equilibrium, comparison, memory, threads, optimisation) | `AnalysisError` |

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyKeyboardInterrupt, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sulky::expr::diag::line_col;
use sulky::expr::{Diagnostic, Severity};
use sulky::model::LoadError;

create_exception!(
    sulky,
    SulkyError,
    PyException,
    "Base class of the errors sulky raises about a model or a computation (a bad argument is a ValueError)."
);
create_exception!(
    sulky,
    ModelError,
    SulkyError,
    "A model that cannot be read, validated or derived. `str(e)` is the full report (every problem with its source line); `file`, `line`, `column` (1-based), `message` and `help` describe the first error; `diagnostics` lists them all as dicts."
);
create_exception!(
    sulky,
    SolverError,
    SulkyError,
    "A simulation that failed or cannot run: the solver's reason and what to change."
);
create_exception!(
    sulky,
    AnalysisError,
    SulkyError,
    "Modal analysis, linearisation, equilibrium, comparison or optimisation that failed, or a request above the memory budget."
);
create_exception!(
    sulky,
    SignalError,
    SulkyError,
    "A recording that cannot be read (the file, row and column at fault) or analysed."
);

/// The Python exception for a facade error.
pub(crate) fn to_py(py: Python<'_>, error: sulky::Error) -> PyErr {
    use sulky::Error as E;
    let message = error.to_string();
    match error {
        E::Load(load) | E::Derive(load) => model_error(py, message, &load),
        E::Settings(e) => PyValueError::new_err(setting(&e)),
        E::Parameter(_) | E::Name(_) | E::Range(_) | E::Bound(_) | E::Setup(_) => {
            PyValueError::new_err(message)
        }
        E::Simulate(_) | E::Compile(_) => SolverError::new_err(message),
        E::Interrupted { .. } => PyKeyboardInterrupt::new_err(message),
        _ => AnalysisError::new_err(message),
    }
}

/// A solver setting's fault in the keyword arguments' words: `dt: rk4 is a fixed-step method:
/// it needs a step (give dt=H)`.
fn setting(e: &sulky::ode::SettingsError) -> String {
    use sulky::ode::Setting as S;
    let (keyword, help) = match e.setting {
        S::Method | S::Dt => ("dt", " (give dt=H, in s)"),
        S::Steps => ("dt", " (give a larger dt, or raise max_steps)"),
        S::TEnd => ("t_end", ""),
        S::OutputStep => ("output_step", ""),
        S::Rtol => ("rtol", ""),
        S::Atol => ("atol", ""),
        S::MaxSteps => ("max_steps", ""),
        S::Alpha | S::RhoInf => ("method", ""),
    };
    format!("{keyword}: {}{help}", e.message)
}

/// A `ModelError` carrying the location of the first error (a warning when there is none).
fn model_error(py: Python<'_>, message: String, load: &LoadError) -> PyErr {
    let err = ModelError::new_err(message);
    let diagnostics = &load.diagnostics.0;
    let first = diagnostics
        .iter()
        .find(|d| d.severity == Severity::Error)
        .or(diagnostics.first());
    let filled = (|| -> PyResult<()> {
        let value = err.value(py);
        value.setattr("file", &load.source.path)?;
        let (line, column) = match first {
            Some(d) => {
                let (l, c) = line_col(&load.source.text, d.span.start);
                (Some(l), Some(c))
            }
            None => (None, None),
        };
        value.setattr("line", line)?;
        value.setattr("column", column)?;
        value.setattr("message", first.map(|d| d.message.clone()))?;
        value.setattr("help", first.and_then(|d| d.help.clone()))?;
        let all: Vec<Bound<'_, PyDict>> = diagnostics
            .iter()
            .map(|d| diagnostic(py, &load.source.text, d))
            .collect::<PyResult<_>>()?;
        value.setattr("diagnostics", all)?;
        Ok(())
    })();
    match filled {
        Ok(()) => err,
        Err(e) => e,
    }
}

fn diagnostic<'py>(py: Python<'py>, text: &str, d: &Diagnostic) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    let (line, column) = line_col(text, d.span.start);
    let severity = match d.severity {
        Severity::Error => "error",
        Severity::Warning => "warning",
    };
    out.set_item("severity", severity)?;
    out.set_item("message", &d.message)?;
    out.set_item("line", line)?;
    out.set_item("column", column)?;
    out.set_item("label", &d.label)?;
    out.set_item("help", &d.help)?;
    Ok(out)
}
