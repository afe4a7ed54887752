//! Atomic file output: a result file is either absent, the old version, or
//! the complete new version — never half-written.
//!
//! Every file is first written to a hidden temporary file in the *same
//! directory* (so the final `rename` stays on one file system and is atomic
//! on POSIX), created by [`tempfile::Builder`] (exclusive create, random
//! suffix), flushed to disk with `fsync`, then persisted (renamed) over the
//! target. On any error — or a panic — the temporary file is removed.
//!
//! Temporary names look like `.report.json.ipmc-tmp-<pid>.<random>.json`:
//! hidden, carrying the writing process's id, and ending in the target's own
//! extension (tools such as plotters pick the output format from the
//! extension). A run killed by a signal can leave such a file behind; it
//! never has the target's name, and [`remove_stale_temps`] clears those of
//! runs that are no longer alive.
//!
//! # Test hook
//!
//! With the environment variable `IPMC3D_PAUSE_IN_WRITE=<marker path>` set,
//! [`write_atomic`] writes the first half of the bytes to the temporary file,
//! flushes it, creates the marker file and sleeps (up to
//! [`PAUSE_SECONDS`] s) before writing the rest. A test waits for the marker
//! and kills the process, so the kill is known to land mid-write. Unset, the
//! hook costs one environment lookup per write.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use tempfile::{Builder, TempPath};

use crate::error::{Error, Result};

/// Marker inside every temporary file name (see [`remove_stale_temps`]).
const TEMP_MARKER: &str = ".ipmc-tmp-";

/// The test-hook environment variable (see the module docs).
pub const PAUSE_ENV: &str = "IPMC3D_PAUSE_IN_WRITE";

/// How long the test hook sleeps mid-write before finishing the write.
pub const PAUSE_SECONDS: u64 = 120;

fn io_err(path: &Path) -> impl FnOnce(io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Creates the hidden temporary file next to `target` (same directory, name
/// `.<file name>.ipmc-tmp-<pid>.<random>.<ext>`).
fn temp_file_for(target: &Path) -> Result<(File, TempPath)> {
    let name = target.file_name().ok_or_else(|| Error::Io {
        path: target.to_path_buf(),
        source: io::Error::new(io::ErrorKind::InvalidInput, "target has no file name"),
    })?;
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let prefix = format!(
        ".{}{}{}.",
        name.to_string_lossy(),
        TEMP_MARKER,
        std::process::id()
    );
    let suffix = target
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    let tmp = Builder::new()
        .prefix(&prefix)
        .suffix(&suffix)
        .rand_bytes(6)
        .tempfile_in(dir)
        .map_err(io_err(target))?;
    Ok(tmp.into_parts())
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

/// Fsyncs `file`, renames `temp` over `target` and fsyncs the directory.
fn persist(file: File, temp: TempPath, target: &Path) -> Result<()> {
    file.sync_all().map_err(io_err(target))?;
    drop(file);
    temp.persist(target).map_err(|e| Error::Io {
        path: target.to_path_buf(),
        source: e.error,
    })?;
    sync_parent(target);
    Ok(())
}

/// The test hook: marker created, then a long sleep (see the module docs).
fn pause_if_asked(w: &mut impl Write) -> io::Result<()> {
    if let Some(marker) = std::env::var_os(PAUSE_ENV) {
        w.flush()?;
        fs::write(&marker, b"mid-write")?;
        std::thread::sleep(std::time::Duration::from_secs(PAUSE_SECONDS));
    }
    Ok(())
}

/// Writes `bytes` to `path` atomically (temp file, fsync, rename).
///
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// let p = dir.path().join("a.txt");
/// ipmc3d_verify::atomic::write_atomic(&p, b"hello").unwrap();
/// assert_eq!(std::fs::read(&p).unwrap().len(), 5);
/// ```
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_with(path, |w| {
        let (head, tail) = bytes.split_at(bytes.len() / 2);
        w.write_all(head)?;
        pause_if_asked(w)?;
        w.write_all(tail)
    })
}

/// Writes to `path` atomically through `fill`, which receives a buffered
/// writer on the temporary file. If `fill` (or the flush, fsync or rename)
/// fails, the temporary file is removed and the target is left untouched.
pub fn write_atomic_with<F>(path: &Path, fill: F) -> Result<()>
where
    F: FnOnce(&mut BufWriter<File>) -> io::Result<()>,
{
    let (file, temp) = temp_file_for(path)?;
    let mut w = BufWriter::new(file);
    fill(&mut w).map_err(io_err(path))?;
    let file = w.into_inner().map_err(|e| Error::Io {
        path: path.to_path_buf(),
        source: e.into_error(),
    })?;
    persist(file, temp, path)
}

/// A target path reserved for a tool that writes a file by itself (a
/// plotting backend): the tool writes [`PendingFile::temp_path`] (an empty
/// file created next to the target), then [`PendingFile::commit`] fsyncs it
/// and renames it over the target. Dropping an uncommitted `PendingFile`
/// removes the temporary file, so an error (or a panic) between the two
/// leaves neither a partial target nor a stray temp.
#[derive(Debug)]
pub struct PendingFile {
    temp: TempPath,
    target: PathBuf,
}

impl PendingFile {
    /// Creates an empty temporary file next to `target` (same directory,
    /// same extension).
    pub fn new(target: &Path) -> Result<Self> {
        let (file, temp) = temp_file_for(target)?;
        drop(file);
        Ok(PendingFile {
            temp,
            target: target.to_path_buf(),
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
    pub fn commit(self) -> Result<()> {
        let f = File::open(&self.temp).map_err(io_err(&self.target))?;
        persist(f, self.temp, &self.target)
    }
}

/// The process id in a temporary name `.<name>.ipmc-tmp-<pid>…` (the digits
/// right after the marker), if there is one.
fn temp_owner(name: &str) -> Option<u32> {
    let rest = &name[name.find(TEMP_MARKER)? + TEMP_MARKER.len()..];
    let digits: &str = &rest[..rest
        .find(|c: char| !c.is_ascii_digit())
        .unwrap_or(rest.len())];
    digits.parse().ok()
}

/// Is process `pid` alive? `kill(pid, 0)` delivers no signal; it succeeds
/// (or fails with `EPERM`, a process of another user) exactly when the
/// process exists. Pids outside `1 ..= i32::MAX` (0 and negative values
/// would address process groups) are treated as not alive.
fn process_alive(pid: u32) -> bool {
    let Ok(pid) = libc::pid_t::try_from(pid) else {
        return false;
    };
    if pid <= 0 {
        return false;
    }
    // SAFETY: signal 0 performs only the existence and permission check.
    let r = unsafe { libc::kill(pid, 0) };
    r == 0 || io::Error::last_os_error().raw_os_error() == Some(libc::EPERM)
}

/// Removes temporary files left in `dir` by a killed run (hidden names
/// carrying this module's marker) and returns how many were removed.
///
/// A temporary file whose owner pid (in its name) is a live process —
/// another `verify` writing into the same directory right now, or this
/// process — is never removed. A marked name with no parsable pid cannot
/// belong to a run of this version (every writer puts its pid in the name),
/// so it is removed as stale. A dead run's pid reused by an unrelated live
/// process keeps its stale file until that process ends: a leak, never a
/// lost write.
pub fn remove_stale_temps(dir: &Path) -> Result<usize> {
    let mut removed = 0;
    for entry in fs::read_dir(dir).map_err(io_err(dir))? {
        let entry = entry.map_err(io_err(dir))?;
        let name = entry.file_name();
        let name = name.to_string_lossy();
        if !(name.starts_with('.') && name.contains(TEMP_MARKER)) {
            continue;
        }
        if temp_owner(&name).is_some_and(process_alive) {
            continue;
        }
        match fs::remove_file(entry.path()) {
            Ok(()) => removed += 1,
            // Its (live) owner renamed or removed it between listing and now.
            Err(e) if e.kind() == io::ErrorKind::NotFound => {}
            Err(e) => return Err(io_err(&entry.path())(e)),
        }
    }
    Ok(removed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temp_owner_parses_the_pid_after_the_marker() {
        assert_eq!(
            temp_owner(".report.json.ipmc-tmp-1234.aB3xYz.json"),
            Some(1234)
        );
        // The earlier format `-<pid>-<n>` parses too.
        assert_eq!(temp_owner(".r.json.ipmc-tmp-999999-0.json"), Some(999_999));
        assert_eq!(temp_owner(".r.json.ipmc-tmp-.json"), None);
        assert_eq!(temp_owner(".r.json.ipmc-tmp-x1.json"), None);
        assert_eq!(temp_owner("plain.json"), None);
    }

    #[test]
    fn process_alive_self_yes_zero_and_huge_no() {
        assert!(process_alive(std::process::id()));
        assert!(!process_alive(0));
        assert!(!process_alive(u32::MAX));
    }
}
