//! Writes the files generated from the ledger's declarations
//! (`verify/src/ledger/`): the tables of `docs/ledger.md` and the
//! `claims_expected` pins of `verify/scenes/paper-claims.json`. Pure data,
//! no claim is evaluated:
//! `cargo run --release -p ipmc3d-verify --example write_ledger`.

use std::path::Path;
use std::process::ExitCode;

use ipmc3d_verify::ledger::generate::generated;

fn main() -> ExitCode {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap_or(Path::new("."));
    let files = match generated(root) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("write_ledger: {e}");
            return ExitCode::FAILURE;
        }
    };
    for (path, text) in files {
        let old = std::fs::read_to_string(&path).unwrap_or_default();
        if old == text {
            println!("{}: unchanged", path.display());
        } else if let Err(e) = std::fs::write(&path, text) {
            eprintln!("write_ledger: {}: {e}", path.display());
            return ExitCode::FAILURE;
        } else {
            println!("{}: written", path.display());
        }
    }
    ExitCode::SUCCESS
}
