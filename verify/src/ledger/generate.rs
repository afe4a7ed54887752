//! The files generated from the declarations (pure data: no evaluation runs):
//! the `claims_expected` pins of `verify/scenes/paper-claims.json` and the
//! tables of `docs/ledger.md` between their markers.
//!
//! Regenerate with `cargo run --release -p ipmc3d-verify --example
//! write_ledger`; the harness test `claims_ledger::ledger_generated_files_are_current`
//! fails, naming the file and the first differing line, when a committed copy
//! differs.

use std::path::{Path, PathBuf};

use super::{declarations, Declared, Judgement, Verdict, VerdictCounts};
use crate::error::{Error, Result};

/// The scene file holding the pins, relative to the workspace root.
pub const SCENE: &str = "verify/scenes/paper-claims.json";

/// The ledger document, relative to the workspace root.
pub const DOC: &str = "docs/ledger.md";

/// The line that opens the pins in [`SCENE`]; they end at the next line `  }`.
const PINS_OPEN: &str = "  \"claims_expected\": {";
const PINS_CLOSE: &str = "  }";

/// Marker pairs of the generated parts of [`DOC`].
const COUNTS: (&str, &str) = ("<!-- counts:begin -->", "<!-- counts:end -->");
const TABLE: (&str, &str) = ("<!-- ledger:begin -->", "<!-- ledger:end -->");

/// A float as Python's `repr` writes it (the style of the scene files):
/// the shortest round-trip digits, fixed notation for 1e-4 ≤ |x| < 1e16
/// (with at least one decimal), `1.5e-05` otherwise.
pub fn json_number(x: f64) -> String {
    if x == 0.0 {
        return "0.0".into();
    }
    let e = format!("{x:e}"); // "1.41928e-5"
    let (mantissa, exp) = e.split_once('e').unwrap_or((&e, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    if (-4..16).contains(&exp) {
        let s = format!("{x}");
        if s.contains('.') {
            s
        } else {
            format!("{s}.0")
        }
    } else {
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{mantissa}e{sign}{:02}", exp.abs())
    }
}

/// A number to three significant digits, as C's `%.3g`.
pub fn g3(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let exp = x.abs().log10().floor() as i32;
    let e = format!("{x:.2e}"); // rounding may carry into the next decade
    let (mantissa, rexp) = e.split_once('e').unwrap_or((&e, "0"));
    let rexp: i32 = rexp.parse().unwrap_or(exp);
    let trim = |s: &str| {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s.to_string()
        }
    };
    if (-4..3).contains(&rexp) {
        let decimals = (2 - rexp).max(0) as usize;
        trim(&format!("{x:.decimals$}"))
    } else {
        let sign = if rexp < 0 { '-' } else { '+' };
        format!("{}e{sign}{:02}", trim(mantissa), rexp.abs())
    }
}

/// One pin as a line of [`SCENE`] (without the trailing comma).
fn pin_line(d: &Declared) -> String {
    let p = &d.pin;
    let mut s = format!("    \"{}\": {{\"verdict\": \"{}\"", d.id, p.verdict.name());
    for (key, value) in [("residual", p.residual), ("rel", p.rel), ("abs", p.abs)] {
        if let Some(v) = value {
            s += &format!(", \"{key}\": {}", json_number(v));
        }
    }
    s + "}"
}

/// [`SCENE`] with its pins replaced by the declared ones; every other line
/// kept as it is.
pub fn scene_with_pins(scene: &str) -> Result<String> {
    let lines: Vec<&str> = scene.lines().collect();
    let open = lines
        .iter()
        .position(|l| *l == PINS_OPEN)
        .ok_or_else(|| Error::invalid(SCENE, "no pins", "a line `  \"claims_expected\": {`"))?;
    let close = open
        + lines[open..]
            .iter()
            .position(|l| *l == PINS_CLOSE)
            .ok_or_else(|| Error::invalid(SCENE, "unclosed pins", "a line `  }` after the pins"))?;
    let pins: Vec<String> = declarations().iter().map(pin_line).collect();
    let mut out: Vec<String> = lines[..=open].iter().map(|l| l.to_string()).collect();
    out.push(pins.join(",\n"));
    out.extend(lines[close..].iter().map(|l| l.to_string()));
    Ok(out.join("\n") + "\n")
}

/// A table cell: `|` escaped.
fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

/// The verdict cell: the pinned verdict, with the condition or the reason
/// of a `holds_if` or `out_of_scope` claim.
fn verdict_cell(d: &Declared) -> String {
    let v = d.pin.verdict;
    match (v, d.judgement) {
        (Verdict::HoldsIf, Judgement::HoldsIf(why))
        | (Verdict::OutOfScope, Judgement::OutOfScope(why)) => {
            format!("{}: {}", v.name(), cell(why))
        }
        _ => v.name().to_string(),
    }
}

/// The ledger table: one row per declaration, in report order.
pub fn ledger_table() -> String {
    let mut s = String::from(
        "| claim | statement (paper, where) | regime | Eq | verdict | residual | threshold |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for d in declarations() {
        let undefined = d.pin.verdict == Verdict::Undefined;
        s += &format!(
            "| `{}` | {} — {} | {} | {} | {} | {} | {} |\n",
            d.id,
            cell(d.statement),
            cell(d.paper),
            cell(d.regime),
            d.equations,
            verdict_cell(&d),
            d.pin.residual.map(g3).unwrap_or_else(|| "—".into()),
            if undefined {
                "—".into()
            } else {
                g3(d.threshold)
            },
        );
    }
    s
}

/// The pinned verdicts counted.
pub fn counts_table() -> String {
    let n = VerdictCounts::of_verdicts(declarations().iter().map(|d| d.pin.verdict));
    format!(
        "| holds | holds_if | fails | undefined | out_of_scope | total |\n\
         |---|---|---|---|---|---|\n\
         | {} | {} | {} | {} | {} | {} |\n",
        n.holds,
        n.holds_if,
        n.fails,
        n.undefined,
        n.out_of_scope,
        n.total()
    )
}

/// `text` with the part between `markers` replaced by `body`.
fn splice(text: &str, markers: (&str, &str), body: &str) -> Result<String> {
    let (begin, end) = markers;
    let a = text
        .find(begin)
        .ok_or_else(|| Error::invalid(DOC, "no marker", begin))?
        + begin.len();
    let b = a + text[a..]
        .find(end)
        .ok_or_else(|| Error::invalid(DOC, "no marker", end))?;
    Ok(format!("{}\n{}{}", &text[..a], body, &text[b..]))
}

/// [`DOC`] with its generated tables replaced; the prose kept.
pub fn doc_with_tables(doc: &str) -> Result<String> {
    let doc = splice(doc, COUNTS, &counts_table())?;
    splice(&doc, TABLE, &ledger_table())
}

/// Every generated file under `root` (the workspace): its path and the text
/// it should have.
pub fn generated(root: &Path) -> Result<Vec<(PathBuf, String)>> {
    let read = |rel: &str| -> Result<(PathBuf, String)> {
        let path = root.join(rel);
        let text = std::fs::read_to_string(&path)
            .map_err(|e| Error::invalid(rel, e, "a readable file"))?;
        Ok((path, text))
    };
    let (scene, scene_text) = read(SCENE)?;
    let (doc, doc_text) = read(DOC)?;
    Ok(vec![
        (scene, scene_with_pins(&scene_text)?),
        (doc, doc_with_tables(&doc_text)?),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_number_writes_as_python_repr() {
        for (x, want) in [
            (0.0, "0.0"),
            (1.0, "1.0"),
            (0.0109806, "0.0109806"),
            (1.41928e-05, "1.41928e-05"),
            (0.000691426, "0.000691426"),
            (3.4699e-11, "3.4699e-11"),
            (1e-10, "1e-10"),
            (33603000.0, "33603000.0"),
            (99200.2, "99200.2"),
        ] {
            assert_eq!(json_number(x), want);
        }
    }

    #[test]
    fn g3_writes_as_printf() {
        for (x, want) in [
            (0.0, "0"),
            (0.0109806, "0.011"),
            (2.4807, "2.48"),
            (1e-10, "1e-10"),
            (1e-6, "1e-06"),
            (0.000691426, "0.000691"),
            (33603000.0, "3.36e+07"),
            (11249.8, "1.12e+04"),
            (999.0, "999"),
            (999.6, "1e+03"),
            (20.5965, "20.6"),
            (1.0, "1"),
            (0.9, "0.9"),
        ] {
            assert_eq!(g3(x), want, "{x}");
        }
    }
}
