//! Snapshots of `sulky eom` for every model in `models/`, so a change in derivation, canonical
//! form or printing shows up as a reviewed diff (`cargo insta review`, or
//! `INSTA_UPDATE=always cargo test --test suite eom_snapshots` to accept). Models with indexed
//! families (thousands of coordinates) are left out; their derivation is tested elsewhere.

use std::path::{Path, PathBuf};
use std::process::Command;

fn models(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            models(&path, out);
        } else if path.extension().is_some_and(|e| e == "yaml") {
            out.push(path);
        }
    }
}

#[test]
fn eom_of_every_model() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    models(&root.join("models"), &mut files);
    files.sort();
    let mut seen = 0;
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
        if text.contains("count:") {
            continue;
        }
        let rel = file
            .strip_prefix(root)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        let out = Command::new(env!("CARGO_BIN_EXE_sulky"))
            .current_dir(root)
            .args(["eom", &rel])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{rel}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let name = rel
            .trim_start_matches("models/")
            .trim_end_matches(".yaml")
            .replace('/', "__");
        insta::assert_snapshot!(name, String::from_utf8_lossy(&out.stdout));
        seen += 1;
    }
    assert!(seen >= 10, "only {seen} models");
}
