//! Rewrites every number marker of `README.md` and `docs/*.md` from the
//! committed `results/*/report.json` (syntax: module
//! `ipmc3d_verify::docs_numbers`):
//! `cargo run --release -p ipmc3d-verify --example refresh_docs`.
//! Run it after a default run moved a number; the harness test
//! `docs_numbers` fails until the docs agree with the reports. With
//! `-- --lint` it changes nothing and lists the result-like numbers written
//! outside a marker (what the test's second rule would report).

use std::path::Path;
use std::process::ExitCode;

use ipmc3d_verify::docs_numbers::{covered_files, refresh, unmarked, Sources};

fn main() -> ExitCode {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    if std::env::args().any(|a| a == "--lint") {
        let mut count = 0;
        for file in covered_files(&root).unwrap_or_default() {
            let text = std::fs::read_to_string(&file).unwrap_or_default();
            for p in unmarked(&text) {
                println!("{}:{p}", file.display());
                count += 1;
            }
        }
        println!("{count} unmarked result-like number(s)");
        return if count == 0 {
            ExitCode::SUCCESS
        } else {
            ExitCode::FAILURE
        };
    }
    let run = || -> Result<usize, String> {
        let sources = Sources::load(&root)?;
        let mut changed = 0;
        for file in covered_files(&root)? {
            let text =
                std::fs::read_to_string(&file).map_err(|e| format!("{}: {e}", file.display()))?;
            let fresh = refresh(&text, &sources).map_err(|problems| {
                let lines: Vec<String> = problems
                    .iter()
                    .map(|p| format!("{}: {p}", file.display()))
                    .collect();
                lines.join("\n")
            })?;
            if fresh != text {
                std::fs::write(&file, fresh).map_err(|e| format!("{}: {e}", file.display()))?;
                println!("refreshed {}", file.display());
                changed += 1;
            }
        }
        Ok(changed)
    };
    match run() {
        Ok(changed) => {
            println!("{changed} file(s) changed");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("{e}");
            ExitCode::FAILURE
        }
    }
}
