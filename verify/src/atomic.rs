//! Atomic file output: a result file is either absent, the old version, or
//! the complete new version — never half-written.
//!
//! Every file is first written to a hidden temporary name in the *same
//! directory* (so the final `rename` stays on one file system and is atomic
//! on POSIX), flushed to disk with `fsync`, then renamed over the target. On
//! any error the temporary file is removed.
//!
//! Temporary names look like `.report.json.ipmc-tmp-<pid>-<n>.json`: hidden,
//! unique per process and call, and ending in the target's own extension
//! (tools such as plotters pick the output format from the extension).
//! A run killed by a signal can leave such a file behind; it never has the
//! target's name, and [`remove_stale_temps`] clears them.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::{Error, Result};

/// Marker inside every temporary file name (see [`remove_stale_temps`]).
const TEMP_MARKER: &str = ".ipmc-tmp-";

/// Counter that makes temporary names unique within a process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

fn io_err(path: &Path) -> impl FnOnce(io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// The hidden temporary path next to `target`, ending in its extension.
fn temp_path_for(target: &Path) -> Result<PathBuf> {
    let name = target.file_name().ok_or_else(|| Error::Io {
        path: target.to_path_buf(),
        source: io::Error::new(io::ErrorKind::InvalidInput, "target has no file name"),
    })?;
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let mut tmp = format!(
        ".{}{}{}-{}",
        name.to_string_lossy(),
        TEMP_MARKER,
        std::process::id(),
        n
    );
    if let Some(ext) = target.extension() {
        tmp.push('.');
        tmp.push_str(&ext.to_string_lossy());
    }
    Ok(target.with_file_name(tmp))
}

/// Best-effort `fsync` of the directory holding `path`, so the rename itself
/// survives a crash. Some file systems refuse to sync a directory; that is
/// not an error of the write.
fn sync_parent(path: &Path) {
    if let Some(dir) = path.parent() {
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        if let Ok(d) = File::open(dir) {
            let _ = d.sync_all();
        }
    }
}

/// Writes `bytes` to `path` atomically (temp file, fsync, rename).
///
/// ```
/// let dir = std::env::temp_dir().join(format!("ipmc3d-doc-atomic-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let p = dir.join("a.txt");
/// ipmc3d_verify::atomic::write_atomic(&p, b"hello").unwrap();
/// assert_eq!(std::fs::read(&p).unwrap().len(), 5);
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// Writes to `path` atomically through `fill`, which receives a buffered
/// writer on the temporary file. If `fill` (or the flush, fsync or rename)
/// fails, the temporary file is removed and the target is left untouched.
pub fn write_atomic_with<F>(path: &Path, fill: F) -> Result<()>
where
    F: FnOnce(&mut BufWriter<File>) -> io::Result<()>,
{
    let pending = PendingFile::new(path)?;
    let file = File::create(pending.temp_path()).map_err(io_err(path))?;
    let mut w = BufWriter::new(file);
    fill(&mut w).map_err(io_err(path))?;
    w.flush().map_err(io_err(path))?;
    drop(w);
    pending.commit()
}

/// A target path reserved for a tool that writes a file by itself (a
/// plotting backend): the tool writes [`PendingFile::temp_path`], then
/// [`PendingFile::commit`] fsyncs it and renames it over the target.
/// Dropping an uncommitted `PendingFile` removes the temporary file, so an
/// error (or a panic) between the two leaves neither a partial target nor a
/// stray temp.
#[derive(Debug)]
pub struct PendingFile {
    temp: PathBuf,
    target: PathBuf,
    done: bool,
}

impl PendingFile {
    /// Reserves a temporary path next to `target` (same directory, same
    /// extension). Nothing is created on disk yet.
    pub fn new(target: &Path) -> Result<Self> {
        Ok(PendingFile {
            temp: temp_path_for(target)?,
            target: target.to_path_buf(),
            done: false,
        })
    }

    /// Where the tool must write.
    pub fn temp_path(&self) -> &Path {
        &self.temp
    }

    /// The final path.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Fsyncs the temporary file and renames it to the target.
    pub fn commit(mut self) -> Result<()> {
        let f = File::open(&self.temp).map_err(io_err(&self.target))?;
        f.sync_all().map_err(io_err(&self.target))?;
        drop(f);
        fs::rename(&self.temp, &self.target).map_err(io_err(&self.target))?;
        self.done = true;
        sync_parent(&self.target);
        Ok(())
    }
}

impl Drop for PendingFile {
    fn drop(&mut self) {
        if !self.done {
            let _ = fs::remove_file(&self.temp);
        }
    }
}

/// Removes temporary files left in `dir` by a killed run (names carrying
/// this module's marker). Returns how many were removed.
pub fn remove_stale_temps(dir: &Path) -> Result<usize> {
    let mut removed = 0;
    for entry in fs::read_dir(dir).map_err(io_err(dir))? {
        let entry = entry.map_err(io_err(dir))?;
        let name = entry.file_name();
        let name = name.to_string_lossy();
        if name.starts_with('.') && name.contains(TEMP_MARKER) {
            fs::remove_file(entry.path()).map_err(io_err(&entry.path()))?;
            removed += 1;
        }
    }
    Ok(removed)
}
