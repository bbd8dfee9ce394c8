//! Every model under `models/` loads (DESIGN: "every model in models/ is loaded by a test").

use std::path::{Path, PathBuf};

fn yaml_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            yaml_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "yaml" || e == "yml") {
            out.push(path);
        }
    }
}

#[test]
fn every_model_in_the_models_folder_loads() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models");
    let mut files = Vec::new();
    yaml_files(&root, &mut files);
    assert!(files.len() >= 2, "no models found under {}", root.display());
    let failures: Vec<String> = files
        .iter()
        .filter_map(|p| sulky_model::load_file(p, &[]).err().map(|e| e.to_string()))
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
