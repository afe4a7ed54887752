//! No number in `README.md` or `docs/*.md` is unchecked, the README stays a
//! front door, and its links lead somewhere.
//!
//! Covered files: `README.md` and every `docs/*.md` except `docs/ledger.md`,
//! which is generated from the claim declarations by its own tool and
//! checked by its own test (its numbers are the ledger's pins, not quoted
//! figures). `benches/peer/README.md` is out of scope: its numbers come from
//! `results/peer/results.json` of a manual peer run, not from the default
//! run's reports.
//!
//! The rules, each a test below:
//! - every marker `<!-- num … -->text<!-- /num -->` resolves against the
//!   committed `results/*/report.json` (or a default scene file, or an
//!   aggregate) and holds exactly what
//!   `ipmc3d_verify::docs_numbers::render` gives; the marker syntax is in
//!   that module's doc, and `cargo run --release -p ipmc3d-verify --example
//!   refresh_docs` rewrites the markers after a default run moved a number;
//! - no *result-like* number stands outside a marker. Result-like is defined
//!   precisely on `ipmc3d_verify::docs_numbers::unmarked`: after removing
//!   markers, HTML comments, fenced code blocks (commands, code, and the
//!   ```` ```text ```` blocks that hold formulas and their constants),
//!   inline code, link targets and URLs, every numeral is result-like unless
//!   it is part of a name (`U1`, `3D`, `TR-BDF2`), a paper reference (`Eq
//!   (16)`, `Eqs 22, 27–29`, `Table 1`, `Fig 4`, `§II.B`), an ordered-list
//!   number or a citation year. So "agrees to 2e-6" and "60 s" are flagged,
//!   `cargo test --release` and "Eq (53)" are not. Wall-clock seconds and
//!   peak memory are refused as marker sources (they vary per run): the docs
//!   do not quote them;
//! - `README.md` has at most 200 lines;
//! - every relative link target in the covered files exists (anchors
//!   stripped);
//! - no covered file refers to a tracker issue by number.

use std::path::{Path, PathBuf};

use ipmc3d_verify::docs_numbers::{check, covered_files, format_number, render, unmarked, Sources};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn relative(path: &Path) -> String {
    path.strip_prefix(root())
        .unwrap_or(path)
        .display()
        .to_string()
}

#[test]
fn docs_numbers_markers_match_committed_reports() {
    let sources = Sources::load(&root()).expect("committed results load");
    let mut problems = Vec::new();
    let mut count = 0;
    for file in covered_files(&root()).expect("docs/ is readable") {
        let text = read(&file);
        count += ipmc3d_verify::docs_numbers::markers(&text).0.len();
        for p in check(&text, &sources) {
            problems.push(format!("{}:{p}", relative(&file)));
        }
    }
    assert!(
        count > 0,
        "no markers found: the docs quote no checked number"
    );
    assert!(
        problems.is_empty(),
        "{} stale or unresolved marker(s) — after a default run, refresh with \
         `cargo run --release -p ipmc3d-verify --example refresh_docs`:\n{}",
        problems.len(),
        problems.join("\n")
    );
}

#[test]
fn docs_numbers_no_result_like_number_outside_a_marker() {
    let mut problems = Vec::new();
    for file in covered_files(&root()).expect("docs/ is readable") {
        for p in unmarked(&read(&file)) {
            problems.push(format!("{}:{p}", relative(&file)));
        }
    }
    assert!(
        problems.is_empty(),
        "{} unmarked result-like number(s) (mark it, put it in code, or rephrase):\n{}",
        problems.len(),
        problems.join("\n")
    );
}

#[test]
fn docs_numbers_readme_is_a_front_door_of_at_most_200_lines() {
    let lines = read(&root().join("README.md")).lines().count();
    assert!(
        lines <= 200,
        "README.md has {lines} lines (at most 200: move detail into docs/)"
    );
}

/// Relative link targets `](target)` of a markdown text, with their lines.
fn link_targets(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut fenced = false;
    for (i, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        let mut rest = line;
        while let Some(at) = rest.find("](") {
            let after = &rest[at + 2..];
            let end = after.find(')').unwrap_or(after.len());
            let target = after[..end].split_whitespace().next().unwrap_or("");
            let external =
                target.contains("://") || target.starts_with("mailto:") || target.starts_with('#');
            if !target.is_empty() && !external {
                out.push((i + 1, target.to_string()));
            }
            rest = &after[end..];
        }
    }
    out
}

#[test]
fn docs_numbers_links_point_to_files_that_exist() {
    let mut missing = Vec::new();
    let mut count = 0;
    for file in covered_files(&root()).expect("docs/ is readable") {
        let dir = file.parent().expect("a file has a directory").to_path_buf();
        for (line, target) in link_targets(&read(&file)) {
            count += 1;
            let path = target.split('#').next().unwrap_or("");
            let resolved = dir.join(path);
            let in_workspace = resolved.canonicalize().ok().and_then(|p| {
                p.strip_prefix(root().canonicalize().ok()?)
                    .ok()
                    .map(Path::to_path_buf)
            });
            if in_workspace.is_some() {
                continue;
            }
            missing.push(format!(
                "{}:{line}: link `{target}` → `{}` does not exist",
                relative(&file),
                normalise(&resolved)
            ));
        }
    }
    assert!(count > 0, "no links found");
    assert!(missing.is_empty(), "broken links:\n{}", missing.join("\n"));
}

/// `path` relative to the workspace root with `.` and `..` folded, as text.
fn normalise(path: &Path) -> String {
    let rel = path.strip_prefix(root()).unwrap_or(path);
    let mut parts: Vec<String> = Vec::new();
    for c in rel.components() {
        match c {
            std::path::Component::ParentDir => {
                parts.pop();
            }
            std::path::Component::CurDir => {}
            other => parts.push(other.as_os_str().to_string_lossy().into_owned()),
        }
    }
    parts.join("/")
}

#[test]
fn docs_numbers_no_tracker_issue_numbers() {
    let mut hits = Vec::new();
    for file in covered_files(&root()).expect("docs/ is readable") {
        for (i, line) in read(&file).lines().enumerate() {
            let lower = line.to_lowercase();
            let mut rest = lower.as_str();
            while let Some(at) = rest.find("issue") {
                let after = rest[at + 5..].trim_start_matches([' ', '#']);
                if after.starts_with(|c: char| c.is_ascii_digit()) {
                    hits.push(format!("{}:{}: {}", relative(&file), i + 1, line.trim()));
                }
                rest = &rest[at + 5..];
            }
        }
    }
    assert!(
        hits.is_empty(),
        "name what the code does, not the issue:\n{}",
        hits.join("\n")
    );
}

/// The rule of `unmarked` on the cases its doc names.
#[test]
fn docs_numbers_result_like_rule_on_examples() {
    let flagged = |s: &str| unmarked(s).len();
    // References into the paper, names, list numbers, citation years, code.
    for quiet in [
        "Eq (16) and Eqs 22, 27–29, Table 1, Fig 4, §II.B, Evidence 3.",
        "U1, U2, α0, TR-BDF2, 3D, 1D, k1e^{−λt}, the 4th axis.",
        "1. first item",
        "(Nemat-Nasser & Li 2000; Chen & Tan 2008)",
        "run `cargo test --release -p x -- --ignored` and see [the plot](results/a/b2.png)",
        "```text\nI = W(2h)³/12, 0.72461 L\n```",
        "<!-- num agg=scenes -->16<!-- /num --> scenes",
        "see <https://example.org/v1.2/x>",
    ] {
        assert_eq!(
            flagged(quiet),
            0,
            "flagged: {quiet:?} → {:?}",
            unmarked(quiet)
        );
    }
    // Measured figures, counts and inputs written by hand.
    for loud in [
        "agrees to 2e-6",
        "a run takes 60 s",
        "the ratio is 0.550",
        "16 scenes",
        "at 2.3 V",
        "rate N^1.75",
    ] {
        assert_eq!(
            flagged(loud),
            1,
            "not flagged exactly once: {loud:?} → {:?}",
            unmarked(loud)
        );
    }
}

#[test]
fn docs_numbers_render_formats_and_refuses_run_dependent_fields() {
    assert_eq!(format_number(0.148291578, "f4").unwrap(), "0.1483");
    assert_eq!(format_number(2.48e-6, "e1").unwrap(), "2.5e-6");
    assert_eq!(format_number(0.0109806, "g3").unwrap(), "0.0110");
    assert_eq!(format_number(9.996, "g3").unwrap(), "10.0");
    assert_eq!(format_number(3.7e-11, "g2").unwrap(), "3.7e-11");
    assert_eq!(format_number(-0.00001, "f2").unwrap(), "0.00");
    assert_eq!(format_number(319.6, "int").unwrap(), "320");
    let sources = Sources::load(&root()).expect("committed results load");
    assert!(render("agg=scenes", &sources).is_ok());
    let seconds = render("scene=paper-claims ptr=/seconds/total", &sources);
    assert!(
        seconds.is_err(),
        "wall-clock seconds must be refused: {seconds:?}"
    );
    let missing = render("scene=paper-claims check=no_such_check", &sources);
    assert!(missing.unwrap_err().contains("resolves to nothing"));
}
