//! Writing outputs so that nothing is lost: every file is written to a temporary file in its
//! target folder and renamed over the final name only when complete and synced, so a full
//! disk, a kill or an error leaves the previous good file (or nothing) under that name, never
//! a truncated one. A report folder is built beside its target and swapped in whole. An output
//! that is one of the command's inputs is refused before any work (exit 2).

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::Failure;

/// Exit code of a usage error (the same as clap's).
pub(crate) const EXIT_USAGE: u8 = 2;

/// Makes temporary names unique within the process.
static SERIAL: AtomicU64 = AtomicU64::new(0);

/// A temporary name beside `path`: `.NAME.sulky-PID-K.tmp` in the same folder, so the
/// rename is within one file system (atomic).
pub(crate) fn temporary_beside(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    let k = SERIAL.fetch_add(1, Ordering::Relaxed);
    path.with_file_name(format!(".{name}.sulky-{}-{k}.tmp", std::process::id()))
}

/// An output file being written under a temporary name; [`Atomic::commit`] renames it into
/// place, and dropping it uncommitted removes it.
pub(crate) struct Atomic {
    path: PathBuf,
    temp: PathBuf,
    file: Option<File>,
}

impl Atomic {
    /// Starts writing `path`.
    pub(crate) fn create(path: &Path) -> Result<Atomic, Failure> {
        if path.is_dir() {
            return Err(Failure::error(format!(
                "error: cannot write {}: it is a folder\n  = help: give a file name",
                path.display()
            )));
        }
        let temp = temporary_beside(path);
        let file = File::options()
            .write(true)
            .create_new(true)
            .open(&temp)
            .map_err(|e| cannot_write(path, &e))?;
        Ok(Atomic {
            path: path.to_path_buf(),
            temp,
            file: Some(file),
        })
    }

    /// Appends bytes.
    pub(crate) fn write_all(&mut self, bytes: &[u8]) -> Result<(), Failure> {
        let Some(file) = self.file.as_mut() else {
            return Ok(());
        };
        file.write_all(bytes)
            .map_err(|e| cannot_write(&self.path, &e))
    }

    /// The error of a failed write, naming the file (and the previous one, which is kept).
    pub(crate) fn failed(&self, e: &std::io::Error) -> Failure {
        cannot_write(&self.path, e)
    }

    /// Syncs the file to disk and renames it over the final name.
    pub(crate) fn commit(mut self) -> Result<(), Failure> {
        if let Some(file) = self.file.take() {
            file.sync_all().map_err(|e| cannot_write(&self.path, &e))?;
        }
        std::fs::rename(&self.temp, &self.path).map_err(|e| cannot_write(&self.path, &e))?;
        sync_folder(&self.path);
        // Committed: nothing left to remove.
        self.temp = PathBuf::new();
        Ok(())
    }
}

/// The file under its temporary name, for a serialiser that writes as it goes (buffer it:
/// each call is a system call).
impl Write for Atomic {
    fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
        match self.file.as_mut() {
            Some(file) => file.write(bytes),
            None => Ok(bytes.len()),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.file.as_mut().map_or(Ok(()), Write::flush)
    }
}

impl Drop for Atomic {
    fn drop(&mut self) {
        self.file = None;
        if !self.temp.as_os_str().is_empty() {
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}

/// Writes `text` to `path` atomically.
pub(crate) fn write_atomic(path: &Path, text: &[u8]) -> Result<(), Failure> {
    let mut out = Atomic::create(path)?;
    out.write_all(text)?;
    out.commit()
}

/// Lets `write` produce `path` under a temporary name (a chart library writing its own file),
/// then renames it into place; the temporary file is removed on failure.
pub(crate) fn write_via<E: std::fmt::Display>(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), Failure> {
    let temp = temporary_beside(path);
    if let Err(e) = write(&temp) {
        let _ = std::fs::remove_file(&temp);
        return Err(Failure::error(format!("error: {e}")));
    }
    let synced = File::open(&temp).and_then(|f| f.sync_all());
    let renamed = synced.and_then(|()| std::fs::rename(&temp, path));
    if let Err(e) = renamed {
        let _ = std::fs::remove_file(&temp);
        return Err(cannot_write(path, &e));
    }
    sync_folder(path);
    Ok(())
}

/// Makes a rename durable: syncs the folder holding `path` (best effort).
fn sync_folder(path: &Path) {
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if let Ok(dir) = File::open(folder) {
        let _ = dir.sync_all();
    }
}

fn cannot_write(path: &Path, e: &std::io::Error) -> Failure {
    let kept = if path.exists() {
        format!("; the previous {} is kept", path.display())
    } else {
        String::new()
    };
    Failure::error(format!("error: cannot write {}: {e}{kept}", path.display()))
}

/// Whether two paths name the same existing file (hard links and symbolic links included).
fn same_file(a: &Path, b: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(x), Ok(y)) = (std::fs::metadata(a), std::fs::metadata(b)) {
            return x.dev() == y.dev() && x.ino() == y.ino();
        }
        false
    }
    #[cfg(not(unix))]
    {
        match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
            (Ok(x), Ok(y)) => x == y,
            _ => false,
        }
    }
}

/// Refuses (exit 2) an output that is one of the inputs: `--flag PATH` would overwrite a
/// model or a shard the command reads.
pub(crate) fn refuse_overwriting_inputs(
    outputs: &[(&str, Option<&Path>)],
    inputs: &[&Path],
) -> Result<(), Failure> {
    for &(flag, out) in outputs {
        let Some(out) = out else { continue };
        for &input in inputs {
            if same_file(out, input) {
                return Err(Failure {
                    code: EXIT_USAGE,
                    message: format!(
                        "error: {flag} {} is one of the inputs ({}); writing it would destroy that input\n  = help: choose another output file",
                        out.display(),
                        input.display()
                    ),
                });
            }
        }
    }
    Ok(())
}

/// The files a report folder may hold from an earlier run (what `sulky run` writes), so that
/// replacing the folder destroys nothing else.
fn written_by_run(name: &str) -> bool {
    matches!(
        name,
        "report.md" | "trajectory.csv" | "trajectory.partial.csv"
    ) || name.ends_with(".png")
}

/// A report folder built under a temporary name beside its target and swapped in whole by
/// [`Folder::commit`], so a report never stands beside another run's plots; dropping it
/// uncommitted removes it.
pub(crate) struct Folder {
    path: PathBuf,
    temp: PathBuf,
}

impl Folder {
    /// Starts building `path`. An existing folder must hold only what an earlier `sulky run`
    /// wrote (it will be replaced); anything else is refused before any work.
    pub(crate) fn create(path: &Path) -> Result<Folder, Failure> {
        if path.exists() {
            if !path.is_dir() {
                return Err(Failure::error(format!(
                    "error: the report folder {} is a file\n  = help: give -o a folder name",
                    path.display()
                )));
            }
            let entries = std::fs::read_dir(path).map_err(|e| {
                Failure::error(format!("error: cannot read {}: {e}", path.display()))
            })?;
            let mut foreign = Vec::new();
            for entry in entries.flatten() {
                let name = entry.file_name().to_string_lossy().into_owned();
                let plain = entry.file_type().is_ok_and(|t| t.is_file());
                if !(plain && written_by_run(&name)) {
                    foreign.push(name);
                }
            }
            if !foreign.is_empty() {
                foreign.sort();
                return Err(Failure {
                    code: EXIT_USAGE,
                    message: format!(
                        "error: the report folder {} holds files `sulky run` did not write ({}); it would replace the folder as a whole\n  = help: give -o an empty or new folder, or a previous report folder",
                        path.display(),
                        foreign.join(", ")
                    ),
                });
            }
        }
        let temp = temporary_beside(path);
        std::fs::create_dir_all(&temp).map_err(|e| {
            Failure::error(format!(
                "error: cannot create the report folder {}: {e}",
                path.display()
            ))
        })?;
        Ok(Folder {
            path: path.to_path_buf(),
            temp,
        })
    }

    /// Where the files go while it is built.
    pub(crate) fn dir(&self) -> &Path {
        &self.temp
    }

    /// The final path of a file written into [`Folder::dir`].
    pub(crate) fn final_path(&self, written: &Path) -> PathBuf {
        match written.file_name() {
            Some(name) => self.path.join(name),
            None => self.path.clone(),
        }
    }

    /// Syncs every file and swaps the folder into place (the old one, if any, removed).
    pub(crate) fn commit(mut self) -> Result<(), Failure> {
        let fail = |e: std::io::Error| {
            Failure::error(format!(
                "error: cannot write the report folder {}: {e}",
                self.path.display()
            ))
        };
        for entry in std::fs::read_dir(&self.temp).map_err(fail)?.flatten() {
            File::open(entry.path())
                .and_then(|f| f.sync_all())
                .map_err(fail)?;
        }
        let old = if self.path.exists() {
            let old = temporary_beside(&self.path);
            std::fs::rename(&self.path, &old).map_err(fail)?;
            Some(old)
        } else {
            None
        };
        if let Err(e) = std::fs::rename(&self.temp, &self.path) {
            if let Some(old) = &old {
                let _ = std::fs::rename(old, &self.path);
            }
            return Err(fail(e));
        }
        sync_folder(&self.path);
        if let Some(old) = old {
            let _ = std::fs::remove_dir_all(old);
        }
        self.temp = PathBuf::new();
        Ok(())
    }
}

impl Drop for Folder {
    fn drop(&mut self) {
        if !self.temp.as_os_str().is_empty() {
            let _ = std::fs::remove_dir_all(&self.temp);
        }
    }
}
