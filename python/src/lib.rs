//! The Python package `sulky` (python/sulky): the facade crate `sulky` as the extension module
//! `sulky._sulky`, with NumPy arrays for every vector and matrix.
//!
//! - `model.rs`: `sulky.Model`, one derived model whose methods mirror the facade's
//!   (`with_parameter`, `matrices`, `modes`, `simulate`, `frf`, `sweep`, `minimize`,
//!   `compare`). Every computation runs with the interpreter released, so other Python threads
//!   go on; a sweep listens for Ctrl-C between its blocks of cases.
//! - `results.rs`: what those methods return, with their arrays made once (moved, not copied,
//!   from the engine's vectors).
//! - `errors.rs`: the exception classes and the one mapping from [`sulky::Error`] to them.
//! - `signal.rs`: the analysis of a recording, as the JSON report `sulky signal` prints.
//!
//! The Python side (python/sulky/__init__.py) re-exports these names; python/sulky/_sulky.pyi
//! types them for editors.

use pyo3::prelude::*;

mod errors;
mod model;
mod results;
mod signal;

#[pymodule]
fn _sulky(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<model::Model>()?;
    m.add_class::<results::Matrices>()?;
    m.add_class::<results::Modes>()?;
    m.add_class::<results::Simulation>()?;
    m.add_class::<results::Sweep>()?;
    m.add_class::<results::Comparison>()?;
    m.add_class::<results::Optimum>()?;
    m.add("SulkyError", py.get_type::<errors::SulkyError>())?;
    m.add("ModelError", py.get_type::<errors::ModelError>())?;
    m.add("SolverError", py.get_type::<errors::SolverError>())?;
    m.add("AnalysisError", py.get_type::<errors::AnalysisError>())?;
    m.add("SignalError", py.get_type::<errors::SignalError>())?;
    m.add_function(wrap_pyfunction!(signal::analyse_json, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
