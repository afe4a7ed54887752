//! ARCHITECTURE.md's harness layers hold in the code.
//!
//! The `text` block under "### Harness" lists the top-level modules of
//! `verify/src/`, one layer a line, the top layer first. Every `crate::X`
//! path in a file of module M (comments stripped) must name a module X on
//! M's line or below it; every top-level module must be on some line, so a
//! new module has to be placed. Stages are rooms: a file under
//! `stages/<room>/` may use its parent's shared files but no other room,
//! except the uses listed in [`ROOM_EXCEPTIONS`] (ARCHITECTURE.md names them).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::reliability_common::root;

/// (room, room it may use): the crossings between rooms ARCHITECTURE.md names.
const ROOM_EXCEPTIONS: &[(&str, &str)] = &[];

/// Top-level module → layer index (0 = top), read from ARCHITECTURE.md.
fn layers() -> BTreeMap<String, usize> {
    let text = std::fs::read_to_string(root().join("ARCHITECTURE.md")).unwrap();
    let harness = &text[text.find("### Harness").expect("a harness section")..];
    let start = harness.find("```text\n").expect("a text block") + 8;
    let block = &harness[start..start + harness[start..].find("```").unwrap()];
    let mut out = BTreeMap::new();
    for (i, line) in block.lines().enumerate() {
        let names = line.split("  ").next().unwrap_or("");
        for m in names.split_whitespace() {
            let m = m.trim_end_matches('/').trim_end_matches(".rs");
            out.insert(m.to_string(), i);
        }
    }
    out
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The text without `//` comments (doc comments included).
fn strip_comments(text: &str) -> String {
    text.lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The `crate::a::b…` paths of `text`, as segment lists.
fn crate_paths(text: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    for (i, _) in text.match_indices("crate::") {
        if i > 0 && text[..i].ends_with(|c: char| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let rest = &text[i + 7..];
        let path: String = rest
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':')
            .collect();
        let segs: Vec<String> = path
            .split("::")
            .filter(|s| !s.is_empty())
            .map(str::to_string)
            .collect();
        if !segs.is_empty() {
            out.push(segs);
        }
    }
    out
}

#[test]
fn architecture_harness_layers_hold_in_the_imports() {
    let src = root().join("verify/src");
    let layers = layers();
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut wrong = Vec::new();
    for f in &files {
        let rel = f.strip_prefix(&src).unwrap();
        let parts: Vec<String> = rel
            .with_extension("")
            .iter()
            .map(|s| s.to_string_lossy().to_string())
            .collect();
        let top = parts[0].clone();
        if top == "lib" {
            continue;
        }
        let Some(&own) = layers.get(&top) else {
            wrong.push(format!(
                "{}: module `{top}` is on no line of ARCHITECTURE.md's harness layers",
                rel.display()
            ));
            continue;
        };
        let text = strip_comments(&std::fs::read_to_string(f).unwrap());
        for path in crate_paths(&text) {
            let target = &path[0];
            match layers.get(target) {
                Some(&l) if l < own => wrong.push(format!(
                    "{}: `crate::{}` imports layer {l} from layer {own} (a layer above)",
                    rel.display(),
                    path.join("::")
                )),
                Some(_) => {}
                // `crate::Error`, `crate::Result`: the re-exports of lib.rs.
                None => {}
            }
            // Rooms: stages/<room>/… may not use another room.
            if top == "stages" && target == "stages" && parts.len() > 2 && path.len() > 1 {
                let room = &parts[1];
                let other = &path[1];
                let is_room = src.join("stages").join(other).is_dir();
                if is_room
                    && other != room
                    && !ROOM_EXCEPTIONS.contains(&(room.as_str(), other.as_str()))
                {
                    wrong.push(format!(
                        "{}: room `{room}` uses room `{other}` (`crate::{}`)",
                        rel.display(),
                        path.join("::")
                    ));
                }
            }
        }
        // `super::<room>` from a room's mod.rs, `super::super::<room>` from
        // its other files, reaches a sibling room too.
        if top == "stages" && parts.len() > 2 {
            // Module depth below `stages`: `stages/fd/mod.rs` is 1, `stages/fd/gap.rs` 2.
            let up = if parts.last().is_some_and(|p| p == "mod") {
                parts.len() - 1
            } else {
                parts.len()
            } - 1;
            let prefix = "super::".repeat(up);
            for (i, _) in text.match_indices(&prefix) {
                if text[..i].ends_with(':') {
                    continue;
                }
                let rest: String = text[i + prefix.len()..]
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                let room = &parts[1];
                if !rest.is_empty()
                    && src.join("stages").join(&rest).is_dir()
                    && &rest != room
                    && !ROOM_EXCEPTIONS.contains(&(room.as_str(), rest.as_str()))
                {
                    wrong.push(format!(
                        "{}: room `{room}` uses room `{rest}` (`{prefix}{rest}`)",
                        rel.display()
                    ));
                }
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    // The block itself lists every top-level module of verify/src.
    for e in std::fs::read_dir(&src).unwrap().flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        let m = name.trim_end_matches(".rs");
        if m != "lib" {
            assert!(
                layers.contains_key(m),
                "verify/src/{name} is on no line of ARCHITECTURE.md's harness layers"
            );
        }
    }
}

/// The files of one folder that `file` (not a `mod.rs`) names by
/// `super::<sibling>` or `crate::<its module path>::<sibling>`.
fn sibling_edges(src: &Path, file: &Path, text: &str) -> Vec<PathBuf> {
    let dir = file.parent().unwrap();
    let rel: Vec<String> = dir
        .strip_prefix(src)
        .unwrap()
        .iter()
        .map(|s| s.to_string_lossy().to_string())
        .collect();
    let crate_prefix = format!("crate::{}::", rel.join("::"));
    let mut out = Vec::new();
    for prefix in ["super::", crate_prefix.as_str()] {
        if prefix == "crate::::" {
            continue;
        }
        for (i, _) in text.match_indices(prefix) {
            if text[..i].ends_with(':') {
                continue;
            }
            let name: String = text[i + prefix.len()..]
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            let stem = file.file_stem().unwrap().to_string_lossy();
            if name.is_empty() || name == stem {
                continue;
            }
            for target in [
                dir.join(format!("{name}.rs")),
                dir.join(&name).join("mod.rs"),
            ] {
                if target.is_file() && !out.contains(&target) {
                    out.push(target);
                }
            }
        }
    }
    out
}

#[test]
fn architecture_no_two_harness_files_import_each_other() {
    let src = root().join("verify/src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut edges: BTreeMap<PathBuf, Vec<PathBuf>> = BTreeMap::new();
    for f in &files {
        if f.file_name()
            .is_some_and(|n| n == "mod.rs" || n == "lib.rs")
        {
            continue;
        }
        let text = strip_comments(&std::fs::read_to_string(f).unwrap());
        edges.insert(f.clone(), sibling_edges(&src, f, &text));
    }
    // A cycle through files of one folder: depth-first search from each file.
    let mut cycles = Vec::new();
    for start in edges.keys() {
        let mut stack = vec![(start.clone(), vec![start.clone()])];
        while let Some((at, path)) = stack.pop() {
            for next in edges.get(&at).into_iter().flatten() {
                if next == start {
                    let names: Vec<String> = path
                        .iter()
                        .map(|p| p.strip_prefix(&src).unwrap().display().to_string())
                        .collect();
                    cycles.push(names.join(" → "));
                } else if !path.contains(next) && next > start {
                    let mut p = path.clone();
                    p.push(next.clone());
                    stack.push((next.clone(), p));
                }
            }
        }
    }
    assert!(
        cycles.is_empty(),
        "files that import each other:\n{}",
        cycles.join("\n")
    );
}

#[test]
fn architecture_crate_paths_are_read_from_use_lines_and_paths() {
    let text = "use crate::stages::{Ctx, Scene};\nlet x = crate::plot::lines(a); // crate::scene\n";
    let paths = crate_paths(&strip_comments(text));
    assert_eq!(
        paths,
        vec![
            vec!["stages".to_string()],
            vec!["plot".to_string(), "lines".to_string()]
        ]
    );
}
