//! Numbers in `README.md` and `docs/*.md` that cannot go stale.
//!
//! Every figure the front door or the book quotes is written between two
//! HTML comments that say where it comes from:
//!
//! ```text
//! <!-- num scene=gap-decomposition check=fd_rc_time_s fmt=f4 -->0.1483<!-- /num -->
//! <!-- num scene=linearisation ptr=/validity/v_over_vt fmt=f0 -->91<!-- /num -->
//! <!-- num agg=checks -->320<!-- /num -->
//! ```
//!
//! The opening comment is `num` followed by space-separated `key=value`
//! pairs (a value holds no space; a marker sits on one line):
//!
//! - **source** (exactly one):
//!   - `scene=NAME check=CHECK` — the check named `CHECK` in
//!     `results/NAME/report.json`; `field=value` (default), `limit`;
//!   - `scene=NAME ptr=POINTER` — a JSON pointer (RFC 6901) into that
//!     report, extended for arrays: a segment that is not an index selects
//!     the element whose `name` equals it, and a segment `key=text` the
//!     element whose `key` equals `text` (a number field: within a relative
//!     1e-9), several joined by `&`
//!     (`/gap_decomposition/step=linear/tip_amplitude_ratio`,
//!     `/series/bode/f_hz=0.1&source=fd/z_abs_ohm`); exactly one element
//!     must match;
//!   - `scene_file=NAME ptr=POINTER` — the committed scene
//!     `verify/scenes/NAME.json` (an input of the default run, not a result);
//!   - `agg=NAME` — a count over the committed results: `scenes` (reports
//!     under `results/`), `checks`, `checks_passed`, `claims`,
//!     `claims_<verdict>` (`holds`, `holds_if`, `fails`, `undefined`,
//!     `out_of_scope`), `bad_scenes` (files `verify/tests/bad_scenes/*.json`).
//! - **value transform** (optional): `scale=X` multiplies (units: `1e6` for
//!   µm, `100` for per cent), `abs` takes the magnitude.
//! - **format** (optional, default `g3`): `fN` fixed with N decimals, `eN`
//!   scientific with N mantissa decimals (`2.5e-6`), `gN` N significant
//!   digits (plain for 1e-3 ≤ |x| < 1e5, else scientific), `int` a rounded
//!   integer. Counts (`agg`) and integers of the JSON default to `int`.
//!
//! Wall-clock seconds and peak memory vary from run to run: a pointer into
//! `seconds`, `resources` or any `*_s_best`, `time_s`, `wall_s`, `runtime`
//! field is refused (the same fields the regression test skips).
//!
//! [`refresh`] rewrites the text between the comments from the committed
//! reports (`cargo run --release -p ipmc3d-verify --example refresh_docs`);
//! [`check`] lists every marker whose committed text differs from what the
//! reports give, or whose source resolves to nothing; [`unmarked`] lists the
//! result-like numbers written outside a marker (the rule that decides what
//! is result-like is documented there). The harness test `docs_numbers`
//! runs all three on the committed tree.

mod markers;
mod scan;
mod sources;

use std::path::{Path, PathBuf};

pub use markers::{markers, Marker, Problem, CLOSE, OPEN};
pub use scan::unmarked;
use sources::{file_name, sorted_entries};
pub use sources::{format_number, render, varies_per_run, Sources};

/// `text` with every marker's content rendered from `sources`, or the
/// markers that could not be rendered.
pub fn refresh(text: &str, sources: &Sources) -> Result<String, Vec<Problem>> {
    let (found, mut problems) = markers(text);
    let mut out = String::with_capacity(text.len());
    let mut at = 0;
    for m in &found {
        match render(&m.spec, sources) {
            Ok(rendered) => {
                out.push_str(&text[at..m.range.0]);
                out.push_str(&rendered);
                at = m.range.1;
            }
            Err(e) => problems.push(Problem {
                line: m.line,
                message: format!("marker `{}`: {e}", m.spec),
            }),
        }
    }
    out.push_str(&text[at..]);
    if problems.is_empty() {
        Ok(out)
    } else {
        Err(problems)
    }
}

/// Every marker whose committed text differs from what `sources` give, or
/// whose source resolves to nothing.
pub fn check(text: &str, sources: &Sources) -> Vec<Problem> {
    let (found, mut problems) = markers(text);
    for m in found {
        match render(&m.spec, sources) {
            Ok(r) if r == m.text => {}
            Ok(r) => problems.push(Problem {
                line: m.line,
                message: format!(
                    "marker `{}` holds `{}`, the committed reports give `{r}`",
                    m.spec, m.text
                ),
            }),
            Err(e) => problems.push(Problem {
                line: m.line,
                message: format!("marker `{}`: {e}", m.spec),
            }),
        }
    }
    problems
}

/// The files the rule covers under the workspace root: `README.md` and
/// `docs/*.md`, except `docs/ledger.md` (generated from the claim
/// declarations by its own tool and checked by its own test).
pub fn covered_files(root: &Path) -> Result<Vec<PathBuf>, String> {
    let mut files = vec![root.join("README.md")];
    for path in sorted_entries(&root.join("docs"))? {
        if path.extension().is_some_and(|e| e == "md") && file_name(&path) != "ledger.md" {
            files.push(path);
        }
    }
    Ok(files)
}
