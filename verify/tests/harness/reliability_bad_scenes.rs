//! Bad scene input is refused up front: every file in
//! `tests/bad_scenes/` makes `verify --scene FILE` exit with status 2, print
//! a message naming the file, the JSON path of the key and the allowed range
//! or type, and write nothing.
//!
//! Each `NAME.expect` lists, one per line, substrings the message must
//! contain; its first line is the scene's file name. The scene is
//! `NAME.json` (a file, or for `a_directory` a directory).

use crate::reliability_common;

use std::path::PathBuf;

use reliability_common::{fresh_dir, root, run};

fn bad_dir() -> PathBuf {
    root().join("verify/tests/bad_scenes")
}

/// (scene path, required substrings) for every `.expect` file, sorted.
fn cases() -> Vec<(PathBuf, Vec<String>)> {
    let mut v: Vec<(PathBuf, Vec<String>)> = std::fs::read_dir(bad_dir())
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "expect"))
        .map(|p| {
            let lines = std::fs::read_to_string(&p)
                .unwrap()
                .lines()
                .filter(|l| !l.is_empty())
                .map(str::to_string)
                .collect();
            (p.with_extension("json"), lines)
        })
        .collect();
    v.sort();
    v
}

#[test]
fn bad_scenes_refused_exit_2_message_names_file_key_range() {
    let cases = cases();
    // The issue asks for at least 25; the suite holds 75.
    assert!(cases.len() >= 25, "only {} bad scenes", cases.len());
    eprintln!("{} bad scenes, each refused", cases.len());
    let mut failures = Vec::new();
    for (scene, expect) in &cases {
        let name = scene.file_name().unwrap().to_string_lossy().to_string();
        assert!(scene.exists(), "{name}: the .expect has no scene beside it");
        assert_eq!(expect[0], name, "first line of the .expect names the file");
        assert!(
            expect.len() >= 2,
            "{name}: expect the key and the range too"
        );
        let out = fresh_dir("bad");
        let o = run(&[
            "--scene".as_ref(),
            scene.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
        ]);
        let stderr = String::from_utf8_lossy(&o.stderr);
        if o.status.code() != Some(2) {
            failures.push(format!("{name}: status {:?}: {stderr}", o.status.code()));
        }
        // The message names the file by the path given on the command line.
        if !stderr.contains(&scene.display().to_string()) {
            failures.push(format!("{name}: message lacks the path: {stderr}"));
        }
        for want in expect {
            if !stderr.contains(want.as_str()) {
                failures.push(format!("{name}: message lacks {want:?}: {stderr}"));
            }
        }
        if out.exists() {
            failures.push(format!("{name}: wrote into the out dir: {:?}", out));
            let _ = std::fs::remove_dir_all(&out);
        }
        // One line of message, beginning `error: <file>: at `<key>`:`.
        let first = stderr.lines().next().unwrap_or("");
        if !first.starts_with("error: ") || !first.contains(": at `") {
            failures.push(format!("{name}: message shape: {first}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn bad_scenes_every_scene_has_an_expect() {
    for e in std::fs::read_dir(bad_dir()).unwrap().flatten() {
        let p = e.path();
        if p.extension().is_some_and(|x| x == "json") {
            assert!(p.with_extension("expect").exists(), "{p:?} has no .expect");
        }
    }
}

#[test]
fn bad_scenes_directory_run_refuses_all_and_writes_nothing() {
    // `--scenes DIR` loads every scene before running any: one bad file is
    // enough to refuse the run, and every bad file is reported.
    let out = fresh_dir("bad-dir");
    let o = run(&[
        "--scenes".as_ref(),
        bad_dir().as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr);
    let errors = stderr.lines().filter(|l| l.starts_with("error: ")).count();
    assert_eq!(errors, cases().len(), "{stderr}");
    assert!(!out.exists());
}

#[test]
fn bad_scenes_missing_file_refused() {
    let out = fresh_dir("missing");
    let f = bad_dir().join("no_such_scene.json");
    let o = run(&[
        "--scene".as_ref(),
        f.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("no_such_scene.json") && stderr.contains("cannot read"),
        "{stderr}"
    );
    assert!(!out.exists());
}
