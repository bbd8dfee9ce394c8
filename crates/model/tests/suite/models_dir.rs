//! Every model under `models/` loads (DESIGN: "every model in models/ is loaded by a test").

use std::path::Path;

#[test]
fn every_model_in_the_models_folder_loads() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models");
    let mut files = Vec::new();
    crate::common::yaml_files(&root, &mut files);
    assert!(files.len() >= 2, "no models found under {}", root.display());
    let failures: Vec<String> = files
        .iter()
        .filter_map(|p| sulky_model::load_file(p, &[]).err().map(|e| e.to_string()))
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
