//! What the end-to-end tests share: running the `sulky` binary and reading what it printed.

#![allow(dead_code)] // each test file uses its own subset

use std::path::{Path, PathBuf};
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

/// A fresh scratch folder for one test, removed when the test is done with it.
///
/// It is kept when the test fails (the guard drops while the thread panics), so that what the
/// failing command wrote can be read afterwards; its path is in the failure's message wherever
/// a test prints it.
pub struct Scratch(PathBuf);

impl Scratch {
    pub fn path(&self) -> &Path {
        &self.0
    }
}

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<std::ffi::OsStr> for Scratch {
    fn as_ref(&self) -> &std::ffi::OsStr {
        self.0.as_os_str()
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

/// A fresh scratch folder named `name` for one test (see [`Scratch`]).
pub fn scratch(name: &str) -> Scratch {
    let dir = std::env::temp_dir().join(format!("sulky-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    Scratch(dir)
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

/// A file written into its own scratch folder; the folder goes with it (see [`Scratch`]).
pub struct ScratchFile {
    _dir: Scratch,
    path: String,
}

impl std::ops::Deref for ScratchFile {
    type Target = str;
    fn deref(&self) -> &str {
        &self.path
    }
}

impl AsRef<Path> for ScratchFile {
    fn as_ref(&self) -> &Path {
        Path::new(&self.path)
    }
}

impl AsRef<std::ffi::OsStr> for ScratchFile {
    fn as_ref(&self) -> &std::ffi::OsStr {
        std::ffi::OsStr::new(&self.path)
    }
}

/// Writes `text` as `file` in a fresh scratch folder named `name`.
pub fn model_file(name: &str, file: &str, text: &str) -> ScratchFile {
    let dir = scratch(name);
    let path = dir.join(file);
    std::fs::write(&path, text).unwrap();
    let path = path.to_str().unwrap().to_string();
    ScratchFile { _dir: dir, path }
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

#[test]
fn a_scratch_folder_goes_with_a_passing_test_and_stays_after_a_failing_one() {
    let passed = scratch("scratch-passes");
    std::fs::write(passed.join("out.csv"), "t\n0\n").unwrap();
    let path = passed.to_path_buf();
    drop(passed);
    assert!(!path.exists(), "{} is left", path.display());

    let failed = std::thread::spawn(|| {
        let dir = scratch("scratch-fails");
        std::fs::write(dir.join("out.csv"), "t\n0\n").unwrap();
        let path = dir.to_path_buf();
        std::panic::panic_any(path);
    })
    .join()
    .expect_err("the thread panics");
    let path = failed
        .downcast::<PathBuf>()
        .expect("the panic carries the path");
    assert!(path.join("out.csv").is_file(), "{} is gone", path.display());
    std::fs::remove_dir_all(*path).unwrap();
}
