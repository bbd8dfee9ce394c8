//! The analysis of an accelerometer recording (`sulky.signal.analyse`): the report
//! `sulky signal --format json` prints, as JSON text that python/sulky/signal.py reads.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use sulky::signal::{ColumnRef, MAX_HARMONICS, Options, ReadOptions, Scale, SignalError, Window};

use crate::errors;

fn column(text: &str) -> ColumnRef {
    match text.parse() {
        Ok(c) => c,
        Err(never) => match never {},
    }
}

/// The report of `path` (CSV or xlsx) as JSON, with the command line's settings.
#[pyfunction]
#[pyo3(signature = (path, columns, time, sheet, scale, band, harmonics, window))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn analyse_json(
    py: Python<'_>,
    path: std::path::PathBuf,
    columns: Vec<String>,
    time: Option<String>,
    sheet: Option<String>,
    scale: &str,
    band: Option<(f64, f64)>,
    harmonics: usize,
    window: &str,
) -> PyResult<String> {
    let bad = |what: String| PyValueError::new_err(what);
    let scale: Scale = scale
        .parse()
        .map_err(|e| bad(format!("scale={scale:?}: {e}")))?;
    let window: Window = window
        .parse()
        .map_err(|e| bad(format!("window={window:?}: {e}")))?;
    if let Some((low, high)) = band
        && !(low >= 0.0 && high > low && high.is_finite())
    {
        return Err(bad(format!(
            "band=({low}, {high}): give (LOW, HIGH) in Hz with 0 <= LOW < HIGH"
        )));
    }
    if harmonics > MAX_HARMONICS {
        return Err(bad(format!(
            "harmonics={harmonics}: at most {MAX_HARMONICS}"
        )));
    }
    let options = Options {
        scale,
        band_hz: band,
        harmonics,
        window,
        ..Options::default()
    };
    options.validate().map_err(|e| bad(e.to_string()))?;
    let read = ReadOptions {
        time: time.as_deref().map(column),
        columns: columns.iter().map(|c| column(c)).collect(),
        sheet,
        min_samples: None,
    };
    let report = py.detach(|| -> Result<String, SignalError> {
        let recording = sulky::signal::read(&path, &read)?;
        Ok(sulky::signal::analyse(&recording, &options)?.to_json_string())
    });
    report.map_err(|e| match e {
        SignalError::Settings(_) | SignalError::Unit(_) | SignalError::Factor(_) => {
            bad(e.to_string())
        }
        e => errors::SignalError::new_err(e.to_string()),
    })
}
