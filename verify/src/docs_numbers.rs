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

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

use serde_json::Value;

/// Opening of a marker; the spec runs to the next `-->`.
pub const OPEN: &str = "<!-- num ";
/// Closing of a marker.
pub const CLOSE: &str = "<!-- /num -->";

/// The committed results a marker can point at: every `results/*/report.json`,
/// the default scenes `verify/scenes/*.json` and the bad-scene corpus.
#[derive(Debug, Clone, Default)]
pub struct Sources {
    reports: BTreeMap<String, Value>,
    scene_files: BTreeMap<String, Value>,
    bad_scenes: usize,
}

impl Sources {
    /// Reads the sources under the workspace root `root`.
    pub fn load(root: &Path) -> Result<Self, String> {
        let mut sources = Sources::default();
        for dir in sorted_entries(&root.join("results"))? {
            let report = dir.join("report.json");
            if report.is_file() {
                let name = file_name(&dir);
                sources.reports.insert(name, read_json(&report)?);
            }
        }
        for file in sorted_entries(&root.join("verify/scenes"))? {
            let name = file_name(&file);
            if let Some(stem) = name.strip_suffix(".json") {
                if stem != "scene.schema" && file.is_file() {
                    sources
                        .scene_files
                        .insert(stem.to_string(), read_json(&file)?);
                }
            }
        }
        sources.bad_scenes = sorted_entries(&root.join("verify/tests/bad_scenes"))?
            .iter()
            .filter(|p| file_name(p).ends_with(".json"))
            .count();
        Ok(sources)
    }

    fn checks(&self) -> impl Iterator<Item = &Value> {
        self.reports
            .values()
            .filter_map(|r| r.get("checks").and_then(Value::as_array))
            .flatten()
    }

    fn claim_verdicts(&self) -> Vec<&str> {
        self.reports
            .values()
            .filter_map(|r| r.pointer("/series/claims").and_then(Value::as_array))
            .flatten()
            .filter_map(|c| c.get("verdict").and_then(Value::as_str))
            .collect()
    }

    fn aggregate(&self, name: &str) -> Result<f64, String> {
        let n = match name {
            "scenes" => self.reports.len(),
            "checks" => self.checks().count(),
            "checks_passed" => self
                .checks()
                .filter(|c| c.get("pass") == Some(&Value::Bool(true)))
                .count(),
            "claims" => self.claim_verdicts().len(),
            "bad_scenes" => self.bad_scenes,
            other => match other.strip_prefix("claims_") {
                Some(verdict @ ("holds" | "holds_if" | "fails" | "undefined" | "out_of_scope")) => {
                    self.claim_verdicts()
                        .iter()
                        .filter(|v| **v == verdict)
                        .count()
                }
                _ => return Err(format!("unknown aggregate `{other}`")),
            },
        };
        Ok(n as f64)
    }
}

fn sorted_entries(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let read = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut paths: Vec<PathBuf> = read.filter_map(|e| e.ok().map(|e| e.path())).collect();
    paths.sort();
    Ok(paths)
}

fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

fn read_json(path: &Path) -> Result<Value, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// One marker found in a file: where, its spec, and the text it holds.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// 1-based line number.
    pub line: usize,
    /// The spec between `<!-- num ` and `-->`, trimmed.
    pub spec: String,
    /// The committed text between the comments.
    pub text: String,
    /// Byte range of the committed text in the file.
    range: (usize, usize),
}

/// A problem found by [`check`] or [`unmarked`], or a marker [`refresh`] could not render.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// 1-based line number.
    pub line: usize,
    /// What is wrong, naming the marker or the number.
    pub message: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}: {}", self.line, self.message)
    }
}

/// Every marker of `text`, in order; a malformed one (no `-->`, no closing
/// comment on the same line) is a problem.
pub fn markers(text: &str) -> (Vec<Marker>, Vec<Problem>) {
    let mut found = Vec::new();
    let mut problems = Vec::new();
    let mut offset = 0;
    for (i, line) in text.split_inclusive('\n').enumerate() {
        let mut at = 0;
        while let Some(start) = line[at..].find(OPEN) {
            let spec_start = at + start + OPEN.len();
            let Some(spec_len) = line[spec_start..].find("-->") else {
                problems.push(Problem {
                    line: i + 1,
                    message: "marker without `-->`".into(),
                });
                break;
            };
            let text_start = spec_start + spec_len + 3;
            let Some(text_len) = line[text_start..].find(CLOSE) else {
                problems.push(Problem {
                    line: i + 1,
                    message: format!(
                        "marker `{}` without `{CLOSE}` on its line",
                        line[spec_start..spec_start + spec_len].trim()
                    ),
                });
                break;
            };
            found.push(Marker {
                line: i + 1,
                spec: line[spec_start..spec_start + spec_len].trim().to_string(),
                text: line[text_start..text_start + text_len].to_string(),
                range: (offset + text_start, offset + text_start + text_len),
            });
            at = text_start + text_len + CLOSE.len();
        }
        offset += line.len();
    }
    (found, problems)
}

/// The text a marker spec renders to from `sources`.
pub fn render(spec: &str, sources: &Sources) -> Result<String, String> {
    let mut keys: BTreeMap<&str, &str> = BTreeMap::new();
    for pair in spec.split_whitespace() {
        let (k, v) = pair.split_once('=').unwrap_or((pair, ""));
        if keys.insert(k, v).is_some() {
            return Err(format!("key `{k}` given twice"));
        }
    }
    for k in keys.keys() {
        if !matches!(
            *k,
            "scene" | "scene_file" | "check" | "field" | "ptr" | "agg" | "scale" | "abs" | "fmt"
        ) {
            return Err(format!("unknown key `{k}`"));
        }
    }
    let (value, is_count) = resolve(&keys, sources)?;
    let mut x = value;
    if let Some(s) = keys.get("scale") {
        x *= s
            .parse::<f64>()
            .map_err(|_| format!("scale `{s}` is not a number"))?;
    }
    if keys.contains_key("abs") {
        x = x.abs();
    }
    let default_fmt = if is_count { "int" } else { "g3" };
    format_number(x, keys.get("fmt").copied().unwrap_or(default_fmt))
}

fn resolve(keys: &BTreeMap<&str, &str>, sources: &Sources) -> Result<(f64, bool), String> {
    let given = ["scene", "scene_file", "agg"]
        .iter()
        .filter(|k| keys.contains_key(**k))
        .count();
    if given != 1 {
        return Err("give exactly one of `scene=`, `scene_file=`, `agg=`".into());
    }
    if let Some(agg) = keys.get("agg") {
        return Ok((sources.aggregate(agg)?, true));
    }
    let (doc, what) = if let Some(scene) = keys.get("scene") {
        let report = sources
            .reports
            .get(*scene)
            .ok_or_else(|| format!("no committed report `results/{scene}/report.json`"))?;
        (report, format!("results/{scene}/report.json"))
    } else {
        let scene = keys["scene_file"];
        let file = sources
            .scene_files
            .get(scene)
            .ok_or_else(|| format!("no default scene `verify/scenes/{scene}.json`"))?;
        (file, format!("verify/scenes/{scene}.json"))
    };
    let pointer = match (keys.get("check"), keys.get("ptr")) {
        (Some(check), None) => {
            let field = keys.get("field").copied().unwrap_or("value");
            if !matches!(field, "value" | "limit") {
                return Err(format!(
                    "field `{field}`: a check quotes its `value` or `limit`"
                ));
            }
            format!("/checks/name={check}/{field}")
        }
        (None, Some(ptr)) => ptr.to_string(),
        _ => return Err("give exactly one of `check=`, `ptr=`".into()),
    };
    let value = lookup(doc, &pointer)
        .ok_or_else(|| format!("`{pointer}` resolves to nothing in {what}"))?;
    if let Some(c) = value.as_i64() {
        // An integer in the JSON (a count, a truncation) renders as one.
        return Ok((c as f64, true));
    }
    let x = value
        .as_f64()
        .ok_or_else(|| format!("`{pointer}` in {what} is not a number: {value}"))?;
    Ok((x, false))
}

/// Fields measured on the machine (wall-clock, memory): refused as sources.
fn varies_per_run(segment: &str) -> bool {
    segment.contains("seconds")
        || segment == "resources"
        || segment == "time_s"
        || segment == "wall_s"
        || segment.ends_with("_s_best")
        || segment == "runtime"
}

fn lookup<'a>(doc: &'a Value, pointer: &str) -> Option<&'a Value> {
    let rest = pointer.strip_prefix('/')?;
    let mut at = doc;
    for raw in rest.split('/') {
        let segment = raw.replace("~1", "/").replace("~0", "~");
        if varies_per_run(&segment) {
            return None;
        }
        at = match at {
            Value::Object(map) => map.get(&segment)?,
            Value::Array(items) => match segment.parse::<usize>() {
                Ok(i) => items.get(i)?,
                Err(_) => {
                    let mut hits = items.iter().filter(|item| selects(item, &segment));
                    let hit = hits.next()?;
                    if hits.next().is_some() {
                        return None;
                    }
                    hit
                }
            },
            _ => return None,
        };
    }
    Some(at)
}

/// Whether the array element `item` matches the selector `segment`:
/// `key=value` conditions joined by `&` (a bare `text` is `name=text`); a
/// string field matches exactly, a number field within a relative 1e-9.
fn selects(item: &Value, segment: &str) -> bool {
    segment.split('&').all(|condition| {
        let (key, want) = condition.split_once('=').unwrap_or(("name", condition));
        match item.get(key) {
            Some(Value::String(s)) => s == want,
            Some(Value::Number(n)) => match (n.as_f64(), want.parse::<f64>()) {
                (Some(x), Ok(w)) => (x - w).abs() <= 1e-9 * w.abs().max(f64::MIN_POSITIVE),
                _ => false,
            },
            _ => false,
        }
    })
}

/// Formats `x` by one of the formats listed in the module doc.
pub fn format_number(x: f64, fmt: &str) -> Result<String, String> {
    if !x.is_finite() {
        return Err(format!("value {x} is not finite"));
    }
    let digits = |s: &str| {
        s.parse::<usize>()
            .ok()
            .filter(|n| *n <= 17)
            .ok_or_else(|| format!("format `{fmt}`: digits 0–17"))
    };
    let text = if fmt == "int" {
        format!("{}", x.round())
    } else if let Some(n) = fmt.strip_prefix('f') {
        format!("{x:.*}", digits(n)?)
    } else if let Some(n) = fmt.strip_prefix('e') {
        format!("{x:.*e}", digits(n)?)
    } else if let Some(n) = fmt.strip_prefix('g') {
        let n = digits(n)?.max(1);
        if x == 0.0 {
            "0".to_string()
        } else if (1e-3..1e5).contains(&x.abs()) {
            let magnitude = x.abs().log10().floor() as i32;
            let decimals = (n as i32 - 1 - magnitude).max(0) as usize;
            let plain = format!("{x:.decimals$}");
            // Rounding can carry into a new digit (9.996 → 10.00): re-derive.
            let rounded: f64 = plain.parse().unwrap_or(x);
            let magnitude = rounded.abs().log10().floor() as i32;
            let decimals = (n as i32 - 1 - magnitude).max(0) as usize;
            format!("{x:.decimals$}")
        } else {
            format!("{x:.*e}", n - 1)
        }
    } else {
        return Err(format!("unknown format `{fmt}`"));
    };
    // "-0" and "-0.00" read as a sign that is not there.
    Ok(
        if text
            .trim_start_matches('-')
            .chars()
            .all(|c| c == '0' || c == '.')
        {
            text.trim_start_matches('-').to_string()
        } else {
            text
        },
    )
}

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

/// Words after which a number is a reference into the paper (or another
/// document), not a result: `Eq (16)`, `Eqs 64–69`, `Table 1`, `Fig 4`, `§3`.
const REFERENCE_WORDS: &[&str] = &[
    "eq",
    "eqs",
    "equation",
    "equations",
    "table",
    "tables",
    "fig",
    "figs",
    "figure",
    "figures",
    "§",
    "section",
    "sections",
    "evidence",
    "appendix",
    "ref",
    "refs",
    "term",
    "terms",
];

/// The result-like numbers of `text` written outside a marker.
///
/// What is scanned: the text with these parts removed — marker contents and
/// every HTML comment, fenced code blocks (```` ``` ```` … ```` ``` ````,
/// any info string: commands, code, and the unicode `text` blocks that hold
/// formulas with their constants), inline code spans (`` `…` ``:
/// identifiers, paths, commands, check names, formulas), link targets
/// (`](…)`) and bare URLs.
///
/// A *numeral* in what remains is a maximal run of ASCII digits with
/// optional `.digits` parts, `,ddd` thousands groups and an exponent
/// (`e-6`, `E+3`). It is **not** result-like when
/// 1. it is part of a name: the character before it is a letter or `_`
///    (`U1`, `α0`, `α̂1` — a combining mark counts as part of its letter —
///    `TR-BDF2`, `k1`), or it is an integer directly followed by
///    a letter (`3D`, `2h`, `4th`) — a measured value is always written
///    with a space before its unit (`60 s`, `2.3 V`);
/// 2. it is a reference: the word before it is one of `Eq`, `Eqs`,
///    `Equation(s)`, `Table(s)`, `Fig(s)`, `Figure(s)`, `§`, `Section(s)`,
///    `Evidence`, `Appendix`, `Ref(s)`, `Term(s)` (a term of a paper
///    equation), case-insensitive, `.` and `(` allowed between; or it
///    continues such a reference through `–`, `-`,
///    `,`, `/`, `(`, `)`, `and` (`Eqs 22, 27–29`, `Eq (16)`);
/// 3. it numbers an ordered-list item or a heading (`1. ` at the start of
///    a line, after any `#`);
/// 4. it is a formula constant: a one-digit integer that touches (spaces
///    allowed) one of `= + − - / × · ^ ( ) [ ] { } < > ≤ ≥ ² ³ ∈ ± ≈ ≠ ≡ →`
///    and is not followed by `%` or `°` (`E = 1 + (a_L − 1)z/L`, `V/2`,
///    `2×2`); a constant of more digits belongs in code or a `text` block;
/// 5. it is a dimension of a grid or shape: an integer joined without
///    spaces by `×` to another integer (`64×64×128`; not `1750×`);
/// 6. it is a year of a citation: four digits 1900–2099 after a
///    capitalised word or `al.` and before `)`, `;`, `,`, `]`, `.` or the
///    end of the line (`(Nemat-Nasser & Li 2000; Chen & Tan 2008)`).
///
/// The section under a heading `References` (to the next heading) is a
/// bibliography — volumes, pages, years — and is not scanned.
///
/// Every other numeral is result-like — a measured figure (`agrees to
/// 2e-6`, `60 s`, `0.550`), a count (`16 scenes`) or an input (`2.3 V`) —
/// and must sit in a marker, in code, or be rephrased.
pub fn unmarked(text: &str) -> Vec<Problem> {
    let mut problems = Vec::new();
    let mut fenced = false;
    let mut bibliography = false;
    for (i, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if let Some(heading) = line.strip_prefix('#') {
            bibliography = heading.trim_start_matches('#').trim() == "References";
        }
        if fenced || bibliography {
            continue;
        }
        let prose = strip_non_prose(line);
        for (token, exempt) in numerals(&prose) {
            if !exempt {
                problems.push(Problem {
                    line: i + 1,
                    message: format!(
                        "result-like number `{token}` outside a marker (in: {})",
                        prose.trim()
                    ),
                });
            }
        }
    }
    problems
}

/// `line` with comments, markers' contents, code spans, link targets and
/// URLs replaced by a space.
fn strip_non_prose(line: &str) -> String {
    let mut out = String::with_capacity(line.len());
    let mut rest = line;
    while !rest.is_empty() {
        if let Some(after) = rest.strip_prefix(OPEN) {
            // Skip the spec, the committed text and the closing comment.
            rest = match after.find(CLOSE) {
                Some(end) => &after[end + CLOSE.len()..],
                None => "",
            };
            out.push(' ');
        } else if let Some(after) = rest.strip_prefix("<!--") {
            rest = after.find("-->").map_or("", |end| &after[end + 3..]);
            out.push(' ');
        } else if let Some(after) = rest.strip_prefix('`') {
            let ticks = 1 + after.chars().take_while(|c| *c == '`').count();
            let fence = "`".repeat(ticks);
            let body = &rest[ticks..];
            rest = body.find(&fence).map_or("", |end| &body[end + ticks..]);
            out.push(' ');
        } else if let Some(after) = rest.strip_prefix("](") {
            rest = after.find(')').map_or("", |end| &after[end + 1..]);
            out.push_str("] ");
        } else if rest.starts_with("http://") || rest.starts_with("https://") {
            let end = rest
                .find(|c: char| c.is_whitespace() || c == ')' || c == '>')
                .unwrap_or(rest.len());
            rest = &rest[end..];
            out.push(' ');
        } else {
            let c = rest.chars().next().unwrap_or(' ');
            out.push(c);
            rest = &rest[c.len_utf8()..];
        }
    }
    out
}

/// The numerals of `prose` with whether each is exempt (rules of [`unmarked`]).
fn numerals(prose: &str) -> Vec<(String, bool)> {
    let chars: Vec<char> = prose.chars().collect();
    let mut out = Vec::new();
    let mut in_reference = false;
    let mut i = 0;
    while i < chars.len() {
        if !chars[i].is_ascii_digit() {
            i += 1;
            continue;
        }
        let start = i;
        let mut j = i;
        let mut integer = true;
        while j < chars.len() && chars[j].is_ascii_digit() {
            j += 1;
        }
        loop {
            if j + 1 < chars.len() && chars[j] == '.' && chars[j + 1].is_ascii_digit() {
                integer = false;
                j += 1;
            } else if j + 3 < chars.len() + 1
                && chars[j] == ','
                && chars
                    .get(j + 1..j + 4)
                    .is_some_and(|d| d.iter().all(char::is_ascii_digit))
                && !chars.get(j + 4).is_some_and(char::is_ascii_digit)
            {
                j += 1;
            } else {
                break;
            }
            while j < chars.len() && chars[j].is_ascii_digit() {
                j += 1;
            }
        }
        if j < chars.len() && (chars[j] == 'e' || chars[j] == 'E') {
            let mut k = j + 1;
            if k < chars.len() && matches!(chars[k], '-' | '+' | '−') {
                k += 1;
            }
            if k < chars.len() && chars[k].is_ascii_digit() {
                integer = false;
                j = k;
                while j < chars.len() && chars[j].is_ascii_digit() {
                    j += 1;
                }
            }
        }
        let token: String = chars[start..j].iter().collect();
        let before = start.checked_sub(1).map(|k| chars[k]);
        let after = chars.get(j).copied();
        let name_part = before.is_some_and(|c| c.is_alphabetic() || c == '_' || is_combining(c))
            || (integer && after.is_some_and(char::is_alphabetic));
        let (word, separators_only) = preceding_word(&chars[..start]);
        let reference_word = REFERENCE_WORDS.contains(&word.to_lowercase().trim_end_matches('.'))
            || chars[..start].iter().rev().find(|c| !c.is_whitespace()) == Some(&'§');
        let reference = reference_word || (in_reference && separators_only);
        let line_start = chars[..start]
            .iter()
            .all(|c| c.is_whitespace() || *c == '#');
        let list_item = line_start
            && matches!(after, Some('.') | Some(')'))
            && chars.get(j + 1).is_none_or(|c| c.is_whitespace());
        let formula_constant = integer && token.len() == 1 && touches_operator(&chars, start, j);
        let shape = integer
            && ((after == Some('×') && chars.get(j + 1).is_some_and(char::is_ascii_digit))
                || (before == Some('×') && start >= 2 && chars[start - 2].is_ascii_digit()));
        let year = integer
            && token.len() == 4
            && (1900..2100).contains(&token.parse::<u32>().unwrap_or(0))
            && (word.starts_with(|c: char| c.is_uppercase()) || word == "al.")
            && after.is_none_or(|c| matches!(c, ')' | ';' | ',' | ']' | '.'));
        in_reference = reference;
        out.push((
            token,
            name_part || reference || list_item || year || formula_constant || shape,
        ));
        i = j;
    }
    out
}

/// A combining mark (the hat of `α̂1`) belongs to the letter before it.
fn is_combining(c: char) -> bool {
    ('\u{300}'..='\u{36f}').contains(&c)
}

/// Mathematical operators: a one-digit integer touching one is a formula constant.
const OPERATORS: &[char] = &[
    '=', '+', '−', '-', '/', '×', '·', '^', '(', ')', '[', ']', '{', '}', '<', '>', '≤', '≥', '²',
    '³', '∈', '±', '≈', '≠', '≡', '→',
];

/// Whether the numeral `chars[start..end]` touches an operator (spaces
/// between allowed) and is not followed by `%` or `°`.
fn touches_operator(chars: &[char], start: usize, end: usize) -> bool {
    let next = chars[end..].iter().find(|c| !c.is_whitespace());
    if matches!(next, Some('%') | Some('°')) {
        return false;
    }
    let prev = chars[..start].iter().rev().find(|c| !c.is_whitespace());
    prev.is_some_and(|c| OPERATORS.contains(c)) || next.is_some_and(|c| OPERATORS.contains(c))
}

/// The word before position `end` (skipping spaces, `(`, `~`), and whether
/// only reference separators (`–`, `-`, `,`, `/`, `(`, `)`, `and`, spaces)
/// lie between `end` and the previous numeral.
fn preceding_word(before: &[char]) -> (String, bool) {
    let mut k = before.len();
    while k > 0 && (before[k - 1].is_whitespace() || matches!(before[k - 1], '(' | '~')) {
        k -= 1;
    }
    let end = k;
    while k > 0 && !before[k - 1].is_whitespace() && !matches!(before[k - 1], '(' | ')') {
        k -= 1;
    }
    // Emphasis and brackets around a word do not change it (`**Eq 53`).
    let word: String = before[k..end].iter().collect();
    // … and so does what it is glued to (`t·Eq`).
    let word = word.trim_matches(|c: char| matches!(c, '*' | '_' | '[' | ']'));
    let word = word
        .rsplit(|c: char| !(c.is_alphanumeric() || c == '.' || c == '§'))
        .next()
        .unwrap_or(word)
        .to_string();
    let mut m = before.len();
    let mut separators_only = false;
    while m > 0 {
        let c = before[m - 1];
        if c.is_ascii_digit() {
            separators_only = true;
            break;
        }
        if c.is_whitespace() || matches!(c, '–' | '-' | ',' | '/' | '(' | ')') {
            m -= 1;
        } else if m >= 3 && before[m - 3..m].iter().collect::<String>() == "and" {
            m -= 3;
        } else {
            break;
        }
    }
    (word, separators_only)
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
