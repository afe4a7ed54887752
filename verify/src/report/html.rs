//! `results/index.html`: one static page of the whole run.
//!
//! Built from the reports in the output directory, not from any scene
//! list: every `<out>/<scene>/report.json` found is a section, so scenes
//! and plots added later appear with no change here. The page has no
//! script and no external resource; every link is relative to the output
//! directory (readable from `file://`), every `<img>` has alt text, and
//! every PNG it shows exists (a report that lists a missing file gets a
//! note instead of a broken link).
//!
//! With `--scene` runs the page still shows every report in the output
//! directory: the scenes of this run are marked "this run", the others
//! "earlier run" with their report's modification time, so the page always
//! describes what is on disk.
//!
//! Written atomically ([`crate::atomic`]).

use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::captions::{caption, GUIDE};
use super::regime::summary_line;
use super::{Check, Comparison, Report};
use crate::atomic::write_atomic;
use crate::error::{Error, Result};

/// The page's file name in the output directory.
pub const INDEX: &str = "index.html";

/// Escapes text for HTML element content and attribute values.
///
/// ```
/// use ipmc3d_verify::report::html::escape;
/// assert_eq!(escape(r#"a<b & "c">'"#), "a&lt;b &amp; &quot;c&quot;&gt;&#39;");
/// ```
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// The anchor of a heading: lower-case letters and digits, spaces and
/// hyphens as `-`, everything else dropped.
///
/// ```
/// use ipmc3d_verify::report::html::slug;
/// assert_eq!(slug("Truncation vs accuracy (lines, log–log)"), "truncation-vs-accuracy-lines-loglog");
/// ```
pub fn slug(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if (c == ' ' || c == '-') && !out.ends_with('-') && !out.is_empty() {
            out.push('-');
        }
    }
    out.trim_end_matches('-').to_string()
}

/// Inline Markdown of escaped text: `code` and **bold** in pairs.
fn inline(text: &str) -> String {
    let e = escape(text);
    let mut out = String::new();
    for (i, part) in e.split('`').enumerate() {
        if i % 2 == 1 {
            let _ = write!(out, "<code>{part}</code>");
        } else {
            let bold: Vec<&str> = part.split("**").collect();
            if bold.len() % 2 == 0 {
                // An unpaired `**`: plain text.
                out.push_str(part);
                continue;
            }
            for (j, b) in bold.iter().enumerate() {
                if j % 2 == 1 {
                    let _ = write!(out, "<strong>{b}</strong>");
                } else {
                    out.push_str(b);
                }
            }
        }
    }
    // An unpaired backtick leaves an odd split: the text stays as it was.
    if e.matches('`').count() % 2 == 1 {
        return e;
    }
    out
}

/// Renders the Markdown subset of [`GUIDE`]: `## ` headings (with
/// anchors), paragraphs, `- ` lists (continuation lines indented).
pub fn markdown(md: &str) -> String {
    let mut out = String::new();
    let mut para: Vec<String> = Vec::new();
    let mut item: Vec<String> = Vec::new();
    let mut in_list = false;
    let flush = |out: &mut String,
                 para: &mut Vec<String>,
                 item: &mut Vec<String>,
                 in_list: &mut bool,
                 end_list: bool| {
        if !item.is_empty() {
            let _ = writeln!(out, "<li>{}</li>", inline(&item.join(" ")));
            item.clear();
        }
        if end_list && *in_list {
            out.push_str("</ul>\n");
            *in_list = false;
        }
        if !para.is_empty() {
            let _ = writeln!(out, "<p>{}</p>", inline(&para.join(" ")));
            para.clear();
        }
    };
    for line in md.lines() {
        let t = line.trim();
        if let Some(h) = t.strip_prefix("## ") {
            flush(&mut out, &mut para, &mut item, &mut in_list, true);
            let _ = writeln!(out, "<h3 id=\"{}\">{}</h3>", slug(h), inline(h));
        } else if let Some(rest) = t.strip_prefix("- ") {
            flush(&mut out, &mut para, &mut item, &mut in_list, false);
            if !in_list {
                out.push_str("<ul>\n");
                in_list = true;
            }
            item.push(rest.to_string());
        } else if t.is_empty() {
            flush(&mut out, &mut para, &mut item, &mut in_list, true);
        } else if in_list && line.starts_with(' ') {
            item.push(t.to_string());
        } else {
            flush(&mut out, &mut para, &mut item, &mut in_list, true);
            para.push(t.to_string());
        }
    }
    flush(&mut out, &mut para, &mut item, &mut in_list, true);
    out
}

/// One report on disk and whether this run wrote it.
pub struct Entry {
    /// The report.
    pub report: Report,
    /// `<out>/<scene>/`.
    pub dir: PathBuf,
    /// Written by this run (else left by an earlier one).
    pub this_run: bool,
    /// Modification time of report.json (seconds since the Unix epoch), if known.
    pub modified: Option<u64>,
}

/// Every `<out>/*/report.json` that parses as a report, sorted by scene
/// name; `ran` names the scenes of this run. A file that does not parse
/// (another tool's, an older layout) is skipped with its path in the
/// returned list of notes.
pub fn collect(out: &Path, ran: &[String]) -> (Vec<Entry>, Vec<String>) {
    let mut entries = Vec::new();
    let mut notes = Vec::new();
    let Ok(rd) = std::fs::read_dir(out) else {
        return (entries, notes);
    };
    let mut dirs: Vec<PathBuf> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
    dirs.sort();
    for dir in dirs {
        let file = dir.join("report.json");
        let Ok(text) = std::fs::read_to_string(&file) else {
            continue;
        };
        match serde_json::from_str::<Report>(&text) {
            Ok(report) => {
                let modified = std::fs::metadata(&file)
                    .and_then(|m| m.modified())
                    .ok()
                    .and_then(|t| t.duration_since(std::time::UNIX_EPOCH).ok())
                    .map(|d| d.as_secs());
                let this_run = ran.contains(&report.scene);
                entries.push(Entry {
                    report,
                    dir,
                    this_run,
                    modified,
                });
            }
            Err(e) => notes.push(format!(
                "{}: not shown (does not parse as a report: {e})",
                file.display()
            )),
        }
    }
    entries.sort_by(|a, b| a.report.scene.cmp(&b.report.scene));
    (entries, notes)
}

/// `YYYY-MM-DD HH:MM UTC` of a Unix time.
fn utc(secs: u64) -> String {
    // Civil-from-days (H. Hinnant's algorithm).
    let days = (secs / 86400) as i64;
    let rem = secs % 86400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02} UTC",
        rem / 3600,
        (rem % 3600) / 60
    )
}

fn num(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if (1e-3..1e4).contains(&v.abs()) {
        format!("{v:.4}")
    } else {
        format!("{v:.4e}")
    }
}

fn limit_text(c: &Check) -> String {
    match (c.comparison, c.limit) {
        (Comparison::LessEq, Some(l)) => format!("≤ {}", num(l)),
        (Comparison::GreaterEq, Some(l)) => format!("≥ {}", num(l)),
        _ => "—".into(),
    }
}

/// The ledger rows of a report (`series.claims`, a list of objects with an
/// `id` and a `verdict`), failures first.
fn ledger_rows(r: &Report) -> Vec<&serde_json::Map<String, serde_json::Value>> {
    let Some(serde_json::Value::Array(rows)) = r.series.get("claims") else {
        return Vec::new();
    };
    let rank = |v: &str| match v {
        "fails" => 0,
        "undefined" => 1,
        "holds_if" => 2,
        "out_of_scope" => 3,
        "holds" => 4,
        _ => 5,
    };
    let mut out: Vec<_> = rows
        .iter()
        .filter_map(|v| v.as_object())
        .filter(|o| o.get("id").is_some_and(|v| v.is_string()))
        .collect();
    out.sort_by_key(|o| rank(o.get("verdict").and_then(|v| v.as_str()).unwrap_or("")));
    out
}

fn text_of(o: &serde_json::Map<String, serde_json::Value>, k: &str) -> String {
    match o.get(k) {
        Some(serde_json::Value::String(s)) => s.clone(),
        Some(serde_json::Value::Number(n)) => n.as_f64().map_or(String::new(), num),
        Some(serde_json::Value::Null) | None => String::new(),
        Some(other) => other.to_string(),
    }
}

const STYLE: &str = "body{font-family:sans-serif;max-width:80em;margin:1em auto;padding:0 1em;color:#222;line-height:1.4}\
table{border-collapse:collapse;margin:0.5em 0;font-size:0.9em}th,td{border:1px solid #bbb;padding:0.2em 0.4em;text-align:left;vertical-align:top}\
th{background:#eee}.pass{color:#176b2c;font-weight:bold}.fail{color:#b00020;font-weight:bold}.warn{background:#fff4d6}\
figure{display:inline-block;margin:0.5em;max-width:46em;vertical-align:top}figure img{max-width:100%;border:1px solid #ccc}\
figcaption{font-size:0.9em}code{background:#f3f3f3;padding:0 0.2em}.note{color:#555;font-size:0.9em}";

/// The page for `entries` (see [`collect`]); `notes` are shown under the summary.
pub fn page(entries: &[Entry], notes: &[String]) -> String {
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>ipmc3d verification results</title>\n<style>{STYLE}</style>\n</head>\n<body>\n"
    );
    let checks: usize = entries.iter().map(|e| e.report.checks.len()).sum();
    let failed: usize = entries
        .iter()
        .map(|e| e.report.checks.iter().filter(|c| !c.pass).count())
        .sum();
    let scenes_failed = entries.iter().filter(|e| !e.report.all_pass()).count();
    let _ = writeln!(h, "<h1>ipmc3d verification results</h1>");
    let _ = writeln!(
        h,
        "<p>{} scenes ({} failing), {} checks: {} passed, {} failed. Written by <code>verify</code>; each scene's numbers are in <code>&lt;scene&gt;/report.json</code>. Contents: <a href=\"#summary\">summary</a>, <a href=\"#validity\">validity</a>, <a href=\"#ledger\">claims ledger</a>, <a href=\"#scenes\">scenes</a>, <a href=\"#reading\">how to read the plots</a>.</p>",
        entries.len(),
        scenes_failed,
        checks,
        checks - failed,
        failed
    );

    // Summary.
    let _ = writeln!(h, "<h2 id=\"summary\">Summary</h2>");
    let _ = writeln!(h, "<table>\n<tr><th>scene</th><th>stages</th><th>checks</th><th>result</th><th>linear validity</th><th>report</th><th>from</th></tr>");
    for e in entries {
        let r = &e.report;
        let fails = r.checks.iter().filter(|c| !c.pass).count();
        let stages: Vec<&str> = r.resources.keys().map(String::as_str).collect();
        let v = &r.validity;
        let validity = match (v.linear_valid, v.expect_invalid) {
            (None, _) => "not computed",
            (Some(true), _) => "valid",
            (Some(false), true) => "outside (declared)",
            (Some(false), false) => "outside",
        }
        .to_string()
            + match v.mechanics.mechanically_valid {
                Some(false) => "; tips beyond 2 % strain",
                _ => "",
            };
        let from = if e.this_run {
            "this run".to_string()
        } else {
            format!(
                "earlier run{}",
                e.modified
                    .map_or(String::new(), |m| format!(" ({})", utc(m)))
            )
        };
        let name = escape(&r.scene);
        let _ = writeln!(
            h,
            "<tr><td><a href=\"#scene-{name}\">{name}</a></td><td>{}</td><td>{}/{}</td><td class=\"{}\">{}</td><td>{}</td><td><a href=\"{name}/report.json\">report.json</a></td><td>{}</td></tr>",
            escape(&stages.join(", ")),
            r.checks.len() - fails,
            r.checks.len(),
            if r.all_pass() { "pass" } else { "fail" },
            if r.all_pass() { "pass" } else { "FAIL" },
            escape(&validity),
            escape(&from)
        );
    }
    h.push_str("</table>\n");
    for n in notes {
        let _ = writeln!(h, "<p class=\"note\">{}</p>", escape(n));
    }

    // Validity.
    let _ = writeln!(
        h,
        "<h2 id=\"validity\">Validity of the linear results and of the tips</h2>"
    );
    let _ = writeln!(h, "<p>Every engine but the nonlinear PNP is linear (Eq 12). A scene whose linear field has a negative concentration C⁺ ran outside the validity of its engine; the check <code>linear_validity</code> fails unless the scene declares it (<code>\"validity\": {{\"expect_invalid\": true, \"reason\": …}}</code>); a scene that computed no linear field says <em>not computed</em>. A tip whose surface strain h·κ exceeds 2 % is beyond the small-strain elastica; the check <code>mechanical_validity</code> fails unless the scene declares it (<code>\"expect_mechanically_invalid\": true, \"mechanical_reason\": …</code>). The PNP is the nonlinear reference of the dilute blocking model: no Stern layer, no steric limit, no electrolysis, unless a scene's <code>validity.regime</code> says otherwise.</p>");
    let lines: Vec<(String, &Entry)> = entries
        .iter()
        .filter_map(|e| summary_line(&e.report.scene, &e.report.validity).map(|l| (l, e)))
        .collect();
    if lines.is_empty() {
        h.push_str("<p>No scene ran outside validity.</p>\n");
    } else {
        h.push_str("<ul>\n");
        for (l, e) in &lines {
            let v = &e.report.validity;
            let why: String = [
                ("linear_validity", v.expect_invalid),
                (
                    "mechanical_validity",
                    v.mechanics.expect_mechanically_invalid,
                ),
            ]
            .iter()
            .filter(|(_, declared)| *declared)
            .filter_map(|(name, _)| e.report.checks.iter().find(|c| c.name == *name))
            .map(|c| format!(" — {}", c.note))
            .collect();
            let _ = writeln!(
                h,
                "<li class=\"warn\">{}<span class=\"note\">{}</span></li>",
                escape(l),
                escape(&why)
            );
        }
        h.push_str("</ul>\n");
    }
    for e in entries {
        for w in &e.report.validity.warnings {
            let _ = writeln!(
                h,
                "<p class=\"note\">{}: {}</p>",
                escape(&e.report.scene),
                escape(w)
            );
        }
    }

    // Ledger.
    let _ = writeln!(h, "<h2 id=\"ledger\">Claims ledger</h2>");
    let mut any = false;
    for e in entries {
        let rows = ledger_rows(&e.report);
        if rows.is_empty() {
            continue;
        }
        any = true;
        let _ = writeln!(
            h,
            "<p>From scene <a href=\"#scene-{0}\">{0}</a>: {1} claims, failures first. Verdicts: <code>holds</code>, <code>holds_if</code> (only under the condition given), <code>fails</code> (in the regime the paper claims), <code>undefined</code> (no real value), <code>out_of_scope</code> (beyond what the paper claims: information, never a fail).</p>",
            escape(&e.report.scene),
            rows.len()
        );
        h.push_str("<table>\n<tr><th>claim</th><th>equations</th><th>scope</th><th>verdict</th><th>residual</th><th>threshold</th></tr>\n");
        for o in rows {
            let verdict = text_of(o, "verdict");
            let cond = text_of(o, "condition");
            let class = match verdict.as_str() {
                "fails" => " class=\"fail\"",
                "holds" => " class=\"pass\"",
                _ => "",
            };
            let _ = writeln!(
                h,
                "<tr><td><code>{}</code><br>{}</td><td>{}</td><td>{}</td><td{class}>{}{}</td><td>{}</td><td>{}</td></tr>",
                escape(&text_of(o, "id")),
                escape(&text_of(o, "statement")),
                escape(&text_of(o, "equation")),
                escape(&text_of(o, "regime")),
                escape(&verdict),
                if cond.is_empty() { String::new() } else { format!("<br><span class=\"note\">{}</span>", escape(&cond)) },
                escape(&text_of(o, "residual")),
                escape(&text_of(o, "threshold"))
            );
        }
        h.push_str("</table>\n");
    }
    if !any {
        h.push_str("<p>No report in this directory carries the ledger (the <code>claims</code> stage did not run).</p>\n");
    }

    // Scenes.
    let _ = writeln!(h, "<h2 id=\"scenes\">Scenes</h2>");
    for e in entries {
        scene_section(&mut h, e);
    }

    // Guide.
    let _ = writeln!(h, "<h2 id=\"reading\">How to read the plots</h2>");
    h.push_str(&markdown(GUIDE));
    h.push_str("</body>\n</html>\n");
    h
}

fn scene_section(h: &mut String, e: &Entry) {
    let r = &e.report;
    let name = escape(&r.scene);
    let _ = writeln!(
        h,
        "<h3 id=\"scene-{name}\">{name} <span class=\"{}\">{}</span></h3>",
        if r.all_pass() { "pass" } else { "fail" },
        if r.all_pass() { "pass" } else { "FAIL" }
    );
    if !r.description.is_empty() {
        let _ = writeln!(h, "<p>{}</p>", escape(&r.description));
    }
    let v = &r.validity;
    let _ = writeln!(
        h,
        "<p class=\"note\">Regime: |V|/(RT/F) = {}{}{}{}; {}.</p>",
        num(v.v_over_vt),
        v.c_plus_min.map_or(
            ", no linear concentration field computed".to_string(),
            |c| format!(", smallest C⁺ = {} mol/m³", num(c))
        ),
        v.debye_resolution
            .map_or(String::new(), |d| format!(", first cell × a = {}", num(d))),
        v.mechanics
            .max_surface_strain
            .map_or(String::new(), |e| format!(
                ", largest surface strain h·κ = {} (limit 0.02)",
                num(e)
            )),
        escape(&v.regime.statement)
    );
    for err in &r.errors {
        let _ = writeln!(
            h,
            "<p class=\"fail\">stage {} failed: {}</p>",
            escape(&err.stage),
            escape(&err.message)
        );
    }
    h.push_str("<table>\n<tr><th>check</th><th>value</th><th>limit</th><th>result</th><th>note</th></tr>\n");
    let mut order: Vec<&Check> = r.checks.iter().collect();
    order.sort_by_key(|c| c.pass);
    for c in order {
        let _ = writeln!(
            h,
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td class=\"{}\">{}</td><td>{}</td></tr>",
            escape(&c.name),
            c.value.map_or("—".into(), num),
            escape(&limit_text(c)),
            if c.pass { "pass" } else { "fail" },
            if c.pass { "ok" } else { "FAIL" },
            escape(&c.note)
        );
    }
    h.push_str("</table>\n");
    let mut seen = BTreeSet::new();
    for plot in &r.plots {
        if !seen.insert(plot) || !plot.ends_with(".png") {
            continue;
        }
        let safe = !plot.contains('/') && !plot.contains('\\') && !plot.starts_with('.');
        if !safe || !e.dir.join(plot).is_file() {
            let _ = writeln!(
                h,
                "<p class=\"note\">{}: listed in the report but not on disk.</p>",
                escape(plot)
            );
            continue;
        }
        let (text, anchor) = caption(plot);
        let stem = plot.trim_end_matches(".png");
        let title = r
            .series
            .get(stem)
            .and_then(|s| s.get("title"))
            .and_then(|t| t.as_str())
            .unwrap_or("");
        let src = format!("{name}/{}", escape(plot));
        let alt = if title.is_empty() {
            format!("{} of scene {}", stem.replace('_', " "), r.scene)
        } else {
            format!("{title} (scene {})", r.scene)
        };
        let _ = writeln!(
            h,
            "<figure><a href=\"{src}\"><img src=\"{src}\" alt=\"{}\" loading=\"lazy\"></a><figcaption><strong>{}</strong>{}: {} <a href=\"#{anchor}\">How to read it</a>.</figcaption></figure>",
            escape(&alt),
            escape(plot),
            if title.is_empty() { String::new() } else { format!(" — {}", escape(title)) },
            inline(text)
        );
    }
}

/// Writes `<out>/index.html` atomically from every report in `out`
/// (`ran`: the scenes of this run); returns its path.
pub fn write_index(out: &Path, ran: &[String]) -> Result<PathBuf> {
    let (entries, notes) = collect(out, ran);
    let path = out.join(INDEX);
    std::fs::create_dir_all(out).map_err(|source| Error::Io {
        path: out.to_path_buf(),
        source,
    })?;
    write_atomic(&path, page(&entries, &notes).as_bytes())?;
    Ok(path)
}
