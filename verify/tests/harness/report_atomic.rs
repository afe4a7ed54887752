//! Atomic writes: an interrupted write leaves neither a partial target nor a temp file.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use ipmc3d_verify::atomic::{remove_stale_temps, write_atomic, write_atomic_with, PendingFile};
use ipmc3d_verify::Error;

use crate::reliability_common::dead_pid;

/// A fresh directory, removed when dropped.
struct TestDir(PathBuf);

impl std::ops::Deref for TestDir {
    type Target = PathBuf;
    fn deref(&self) -> &PathBuf {
        &self.0
    }
}

impl Drop for TestDir {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

fn fresh_dir(name: &str) -> TestDir {
    let d = std::env::temp_dir().join(format!("ipmc3d-test-{name}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    TestDir(d)
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn atomic_write_leaves_nothing_when_interrupted_midway() {
    let dir = fresh_dir("interrupt");
    let target = dir.join("report.json");
    let err = write_atomic_with(&target, |w| {
        w.write_all(&[b'x'; 10_000])?; // half the "report" is out…
        w.flush()?; // …and on disk in the temp file
        Err(std::io::Error::other("simulated crash mid-write"))
    })
    .unwrap_err();
    match err {
        Error::Io { path, source } => {
            assert_eq!(path, target);
            assert!(source.to_string().contains("simulated crash"));
        }
        e => panic!("expected Error::Io, got {e:?}"),
    }
    assert!(names(&dir).is_empty(), "left behind: {:?}", names(&dir));
}

#[test]
fn atomic_write_keeps_old_target_when_interrupted() {
    let dir = fresh_dir("keep-old");
    let target = dir.join("report.json");
    write_atomic(&target, b"old complete report").unwrap();
    let r = write_atomic_with(&target, |w| {
        w.write_all(b"new half")?;
        Err(std::io::Error::other("boom"))
    });
    assert!(r.is_err());
    assert_eq!(fs::read(&target).unwrap(), b"old complete report");
    assert_eq!(names(&dir), vec!["report.json".to_string()]);
}

#[test]
fn atomic_write_leaves_nothing_when_fill_panics() {
    let dir = fresh_dir("panic");
    let target = dir.join("a.png");
    let r = std::panic::catch_unwind(|| {
        let _ = write_atomic_with(&target, |w| {
            w.write_all(b"partial")?;
            w.flush()?;
            panic!("simulated panic mid-write");
        });
    });
    assert!(r.is_err());
    assert!(names(&dir).is_empty(), "left behind: {:?}", names(&dir));
}

#[test]
fn atomic_write_replaces_target_completely() {
    let dir = fresh_dir("replace");
    let target = dir.join("r.json");
    write_atomic(&target, &[b'a'; 5000]).unwrap();
    write_atomic(&target, b"short").unwrap();
    assert_eq!(fs::read(&target).unwrap(), b"short");
    assert_eq!(names(&dir), vec!["r.json".to_string()]);
}

#[test]
fn pending_file_temp_keeps_extension_and_directory() {
    let dir = fresh_dir("pending");
    let target = dir.join("error_xz.png");
    let p = PendingFile::new(&target).unwrap();
    let t = p.temp_path().to_path_buf();
    assert_eq!(t.parent(), Some(dir.as_path()));
    assert_eq!(t.extension().unwrap(), "png");
    let name = t.file_name().unwrap().to_string_lossy().into_owned();
    assert!(name.starts_with(".error_xz.png."), "{name}");
    // A tool writes the temp, then an error happens before commit: dropped → removed.
    fs::write(&t, b"half a png").unwrap();
    drop(p);
    assert!(names(&dir).is_empty());
    // The committed path ends up with the bytes, and only it.
    let p = PendingFile::new(&target).unwrap();
    fs::write(p.temp_path(), b"whole png").unwrap();
    p.commit().unwrap();
    assert_eq!(fs::read(&target).unwrap(), b"whole png");
    assert_eq!(names(&dir), vec!["error_xz.png".to_string()]);
}

#[test]
fn stale_temps_of_dead_pid_removed_and_counted() {
    let dir = fresh_dir("stale");
    // What a SIGKILL between write and rename would leave: the name carries
    // the killed run's pid.
    let stale = format!(".report.json.ipmc-tmp-{}.AbC123.json", dead_pid());
    fs::write(dir.join(&stale), b"x").unwrap();
    fs::write(dir.join("keep.json"), b"y").unwrap();
    assert_eq!(remove_stale_temps(&dir).unwrap(), 1);
    assert_eq!(names(&dir), vec!["keep.json".to_string()]);
}

#[test]
fn stale_temps_of_live_pid_spared() {
    let dir = fresh_dir("stale-live");
    // Another run writing into the same directory right now: a live child.
    let mut other = std::process::Command::new("sleep")
        .arg("30")
        .spawn()
        .unwrap();
    let live = format!(".report.json.ipmc-tmp-{}.AbC123.json", other.id());
    fs::write(dir.join(&live), b"half").unwrap();
    // This process's own in-flight temp (a PendingFile not yet committed).
    let mine = PendingFile::new(&dir.join("a.png")).unwrap();
    let removed = remove_stale_temps(&dir);
    other.kill().unwrap();
    other.wait().unwrap();
    assert_eq!(removed.unwrap(), 0);
    let mine_name = mine
        .temp_path()
        .file_name()
        .unwrap()
        .to_string_lossy()
        .into_owned();
    let mut expect = vec![live.clone(), mine_name];
    expect.sort();
    assert_eq!(names(&dir), expect);
    // Once its owner has exited the same file is stale and goes.
    drop(mine);
    assert_eq!(remove_stale_temps(&dir).unwrap(), 1);
    assert!(names(&dir).is_empty(), "{:?}", names(&dir));
}

#[test]
fn stale_temps_without_pid_removed() {
    // Decision: a marked name without a parsable pid is not written by any
    // run of this version (every writer puts its pid in the name), so it is
    // stale and removed.
    let dir = fresh_dir("stale-nopid");
    fs::write(dir.join(".report.json.ipmc-tmp-.json"), b"x").unwrap();
    fs::write(dir.join(".report.json.ipmc-tmp-abc.json"), b"x").unwrap();
    assert_eq!(remove_stale_temps(&dir).unwrap(), 2);
    assert!(names(&dir).is_empty());
}

#[test]
fn temp_name_carries_marker_and_own_pid() {
    let dir = fresh_dir("tmp-name");
    let p = PendingFile::new(&dir.join("report.json")).unwrap();
    let name = p
        .temp_path()
        .file_name()
        .unwrap()
        .to_string_lossy()
        .into_owned();
    let prefix = format!(".report.json.ipmc-tmp-{}.", std::process::id());
    assert!(
        name.starts_with(&prefix) && name.ends_with(".json"),
        "{name}"
    );
    // Created on disk (exclusively, by tempfile), empty until the tool writes.
    assert_eq!(fs::read(p.temp_path()).unwrap().len(), 0);
}

#[test]
fn atomic_write_into_missing_directory_is_io_error_naming_target() {
    let dir = fresh_dir("missing");
    let target = dir.join("no/such/dir/r.json");
    match write_atomic(&target, b"x").unwrap_err() {
        Error::Io { path, .. } => assert_eq!(path, target),
        e => panic!("expected Error::Io, got {e:?}"),
    }
}
