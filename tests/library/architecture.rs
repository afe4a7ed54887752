//! The library's layer order, read from `ARCHITECTURE.md` and checked against
//! the imports of `src/`.
//!
//! The code-map table of the section "Library `ipmc3d` — `src/`" lists the
//! top-level modules in order; a module may import only modules above it.
//! The imports are every `crate::<module>` path of the module-level text of
//! each file under `src/<module>` (`use crate::…` lines and paths in code;
//! comments, so doc links, are stripped). **Exempt from the order** are test
//! code: the files `tests*.rs` and everything from a `#[cfg(test)] mod …` on
//! (the test modules close their files). **Not exempt** from the second rule:
//! no two library modules import each other, tests included.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The top-level modules in the order of the library code-map table.
fn table_order() -> Vec<String> {
    let text = std::fs::read_to_string(Path::new(ROOT).join("ARCHITECTURE.md")).unwrap();
    let start = text
        .find("### Library `ipmc3d`")
        .expect("ARCHITECTURE.md has a library code map");
    let section = &text[start..];
    let end = section[4..].find("\n### ").map_or(section.len(), |e| e + 4);
    let mut order = vec![];
    for line in section[..end].lines() {
        let Some(cell) = line.strip_prefix("| `") else {
            continue;
        };
        let first = cell.split('|').next().unwrap_or("");
        for name in first.split('`').step_by(2) {
            let name = name.trim().trim_start_matches(", ");
            let module = name.trim_end_matches('/').trim_end_matches(".rs");
            if !module.is_empty()
                && module
                    .chars()
                    .all(|c| c.is_ascii_lowercase() || c == '_' || c.is_ascii_digit())
            {
                order.push(module.to_string());
            }
        }
    }
    order
}

/// The top-level modules present in `src/` (lib.rs excluded).
fn src_modules() -> BTreeSet<String> {
    std::fs::read_dir(Path::new(ROOT).join("src"))
        .unwrap()
        .filter_map(|e| {
            let p = e.ok()?.path();
            let name = p.file_name()?.to_str()?.to_string();
            if p.is_dir() {
                Some(name)
            } else {
                let m = name.strip_suffix(".rs")?;
                (m != "lib").then(|| m.to_string())
            }
        })
        .collect()
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    if dir.is_file() {
        out.push(dir.to_path_buf());
        return;
    }
    for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The files of a module: `src/<m>.rs` or everything under `src/<m>/`.
fn module_files(m: &str) -> Vec<PathBuf> {
    let src = Path::new(ROOT).join("src");
    let mut files = vec![];
    for p in [src.join(format!("{m}.rs")), src.join(m)] {
        if p.exists() {
            rust_files(&p, &mut files);
        }
    }
    files.sort();
    files
}

/// Source with `//` comments removed (the code lines keep their numbers).
fn strip_comments(text: &str) -> Vec<String> {
    text.lines()
        .map(|l| match l.find("//") {
            Some(i) => l[..i].to_string(),
            None => l.to_string(),
        })
        .collect()
}

/// (line number, module) of every `crate::<module>` path in `lines`.
fn crate_paths(lines: &[String]) -> Vec<(usize, String)> {
    let mut out = vec![];
    for (n, l) in lines.iter().enumerate() {
        let mut rest = l.as_str();
        while let Some(i) = rest.find("crate::") {
            let before = rest[..i].chars().last();
            rest = &rest[i + "crate::".len()..];
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                continue; // e.g. `ipmc3d_crate::`
            }
            let m: String = rest
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            if !m.is_empty() {
                out.push((n + 1, m));
            }
        }
    }
    out
}

/// Whether `lines[n]` opens a test module (`#[cfg(test)]` then `mod`).
fn opens_test_module(lines: &[String], n: usize) -> bool {
    lines[n].trim() == "#[cfg(test)]"
        && lines.get(n + 1).is_some_and(|l| {
            l.trim_start().starts_with("mod ") || l.trim_start().starts_with("pub(crate) mod ")
        })
}

/// The table lists every module of `src/` once, and nothing else.
#[test]
fn architecture_table_lists_every_module_once() {
    let order = table_order();
    let mut seen = BTreeSet::new();
    for m in &order {
        assert!(seen.insert(m.clone()), "ARCHITECTURE.md lists `{m}` twice");
    }
    let present = src_modules();
    let missing: Vec<_> = present.difference(&seen).collect();
    let extra: Vec<_> = seen.difference(&present).collect();
    assert!(
        missing.is_empty(),
        "modules of src/ missing from the ARCHITECTURE.md table: {missing:?}"
    );
    assert!(
        extra.is_empty(),
        "ARCHITECTURE.md lists modules src/ does not have: {extra:?}"
    );
}

/// Every import points up the table (test code exempt), and no two modules
/// import each other (test code included).
#[test]
fn architecture_imports_point_up_the_table() {
    let order = table_order();
    let rank: BTreeMap<&str, usize> = order
        .iter()
        .enumerate()
        .map(|(i, m)| (m.as_str(), i))
        .collect();
    let mut violations = vec![];
    let mut edges: BTreeMap<(String, String), String> = BTreeMap::new();
    for (i, m) in order.iter().enumerate() {
        for file in module_files(m) {
            let text = std::fs::read_to_string(&file).unwrap();
            let lines = strip_comments(&text);
            let rel = file
                .strip_prefix(ROOT)
                .unwrap_or(&file)
                .display()
                .to_string();
            let is_test_file = file
                .file_name()
                .and_then(|f| f.to_str())
                .is_some_and(|f| f.starts_with("tests"));
            let test_from = (0..lines.len())
                .find(|&n| opens_test_module(&lines, n))
                .unwrap_or(lines.len());
            for (line, target) in crate_paths(&lines) {
                if target == *m {
                    continue;
                }
                edges
                    .entry((m.clone(), target.clone()))
                    .or_insert_with(|| format!("{rel}:{line}"));
                let in_test = is_test_file || line > test_from;
                match rank.get(target.as_str()) {
                    Some(&j) if j > i && !in_test => violations.push(format!(
                        "{rel}:{line}: `{m}` imports `crate::{target}`, listed below it"
                    )),
                    None if !in_test && target != "Error" && target != "Result" => violations.push(
                        format!("{rel}:{line}: `crate::{target}` is not a module of the table"),
                    ),
                    _ => {}
                }
            }
        }
    }
    for ((a, b), at) in &edges {
        if a < b {
            if let Some(back) = edges.get(&(b.clone(), a.clone())) {
                violations.push(format!("`{a}` and `{b}` import each other ({at}, {back})"));
            }
        }
    }
    assert!(
        violations.is_empty(),
        "layer order of ARCHITECTURE.md broken:\n{}",
        violations.join("\n")
    );
}
