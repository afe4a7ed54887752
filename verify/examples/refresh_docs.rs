//! Rewrites every number marker of `README.md` and `docs/*.md` from the
//! committed `results/*/report.json` (syntax: module
//! `ipmc3d_verify::docs_numbers`):
//! `cargo run --release -p ipmc3d-verify --example refresh_docs`.
//! Run it after a default run moved a number; the harness test
//! `docs_numbers` fails until the docs agree with the reports.

use std::path::Path;
use std::process::ExitCode;

use ipmc3d_verify::docs_numbers::{covered_files, refresh, Sources};

fn main() -> ExitCode {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let run = || -> Result<usize, String> {
        let sources = Sources::load(&root)?;
        let mut changed = 0;
        for file in covered_files(&root)? {
            let text = std::fs::read_to_string(&file).map_err(|e| format!("{}: {e}", file.display()))?;
            let fresh = refresh(&text, &sources).map_err(|problems| {
                let lines: Vec<String> = problems.iter().map(|p| format!("{}: {p}", file.display())).collect();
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
