//! What the end-to-end tests share: running the `sulky` binary and reading what it printed.

#![allow(dead_code)] // each test file uses its own subset

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs the built `sulky` binary with `args`.
pub fn sulky(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sulky"))
        .args(args)
        .output()
        .expect("the sulky binary runs")
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// stdout as JSON.
pub fn json(o: &Output) -> serde_json::Value {
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("not JSON ({e}): {}", stdout(o)))
}

/// A fresh scratch folder for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sulky-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The width and height of a PNG file, read from its header, after checking the signature;
/// and its length, which tells a drawn chart (tens of KiB) from a blank image (about 2 KiB).
pub fn png_size(path: &std::path::Path) -> (u32, u32, usize) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} is not a PNG",
        path.display()
    );
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |i: usize| u32::from_be_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
    (be(16), be(20), bytes.len())
}

/// Writes `text` as `file` in a fresh scratch folder named `name`; the path as a string.
pub fn model_file(name: &str, file: &str, text: &str) -> String {
    let path = scratch(name).join(file);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

/// Asserts that `png` is a drawn 1000×600 chart (not a blank image) and that it is the only
/// file in `dir` (no temporary file left beside it).
pub fn assert_drawn_chart(dir: &std::path::Path, png: &std::path::Path) {
    let (w, h, bytes) = png_size(png);
    assert_eq!((w, h), (1000, 600));
    assert!(bytes > 10_000, "{bytes} bytes: blank?");
    let left: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert_eq!(left.len(), 1, "a temporary file is left: {left:?}");
}
