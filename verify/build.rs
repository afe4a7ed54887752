//! Empty on purpose: cargo reads `[build-dependencies]` only for a crate with
//! a build script, and that table is how this crate unifies the host-side
//! features of `syn` between `cargo test` and `cargo run` (see Cargo.toml;
//! `.ci/run` fails if the main command recompiles anything after the tests).

fn main() {}
