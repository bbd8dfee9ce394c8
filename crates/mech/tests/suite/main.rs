//! The integration tests of this package, one binary (each module was a test file of its
//! own: one binary links once, where many took most of the test build's time).

mod compare;
mod contributions;
mod derive;
mod planar;
mod stamp;
mod sympy_golden;
mod thesis_models;

use std::path::{Path, PathBuf};

/// A numeric matrix's dense form ([`sulky_mech::NumericMatrix::dense`]) as rows, to compare
/// with nested arrays.
fn rows(m: &sulky_mech::NumericMatrix) -> Vec<Vec<f64>> {
    let d = m.dense();
    (0..d.nrows())
        .map(|i| (0..d.ncols()).map(|j| d[(i, j)]).collect())
        .collect()
}

/// Every model file under `models/`, sorted.
fn model_files() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
            let p = entry.path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|e| e == "yaml") {
                out.push(p);
            }
        }
    }
    let mut files = Vec::new();
    walk(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models"),
        &mut files,
    );
    files.sort();
    files
}
