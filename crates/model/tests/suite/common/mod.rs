//! Helpers shared by the model tests.
#![allow(dead_code)]

use sulky_model::{LoadError, Model, load_str};

/// Loads `yaml` as `model.yaml`, panicking with the rendered diagnostics on failure.
pub fn ok(yaml: &str) -> Model {
    ok_with(yaml, &[])
}

/// [`ok`] with `--set` overrides.
pub fn ok_with(yaml: &str, set: &[(&str, &str)]) -> Model {
    let set: Vec<(String, String)> = set
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
    match load_str(yaml, "model.yaml", &set) {
        Ok(m) => m,
        Err(e) => panic!("expected the model to load:\n{e}"),
    }
}

/// Loads `yaml` expecting failure; returns the rendered diagnostics.
pub fn fails(yaml: &str) -> String {
    fails_with(yaml, &[])
}

/// [`fails`] with `--set` overrides.
pub fn fails_with(yaml: &str, set: &[(&str, &str)]) -> String {
    let set: Vec<(String, String)> = set
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
    match load_str(yaml, "model.yaml", &set) {
        Ok(_) => panic!("expected the model to fail:\n{yaml}"),
        Err(LoadError {
            source,
            diagnostics,
        }) => {
            for d in &diagnostics.0 {
                assert!(d.help.is_some(), "diagnostic without help: {d:?}");
            }
            source.render(&diagnostics)
        }
    }
}

/// Asserts that `rendered` has a diagnostic at `line:col` whose text contains `message`.
#[track_caller]
pub fn has(rendered: &str, line_col: &str, message: &str) {
    let at = format!("model.yaml:{line_col}\n");
    let found = rendered
        .split("\n\n")
        .any(|block| block.contains(&at) && block.contains(message));
    assert!(found, "expected `{message}` at {line_col} in:\n{rendered}");
}

/// A valid preamble: parameters m, k; coordinate x; the rest is appended.
pub const BASE: &str =
    "sulky: 1\nparameters:\n  m: 2 [kg]\n  k: 100 [N/m]\ncoordinates:\n  x: {unit: m}\n";

/// Appends every model file (`.yaml`, `.yml`) under `dir`, recursively.
pub fn yaml_files(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let path = entry.path();
        if path.is_dir() {
            yaml_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "yaml" || e == "yml") {
            out.push(path);
        }
    }
}
