//! `results/index.html`: written by every run, references every
//! PNG of the run and only files that exist, well-formed, text escaped.

use std::collections::BTreeSet;
use std::path::Path;

use ipmc3d_verify::report::captions::GUIDE;
use ipmc3d_verify::report::html::markdown;

use super::reliability_common::{fresh_dir, root, run};

/// Tags that have no end tag in HTML.
const VOID: &[&str] = &["meta", "img", "br", "hr", "link", "input"];

/// Checks that every non-void tag is closed in order; returns the tag names seen.
fn balanced(html: &str) -> BTreeSet<String> {
    let mut stack: Vec<String> = Vec::new();
    let mut seen = BTreeSet::new();
    let mut rest = html;
    while let Some(i) = rest.find('<') {
        rest = &rest[i + 1..];
        let end = rest.find('>').expect("unclosed '<'");
        let tag = &rest[..end];
        rest = &rest[end + 1..];
        if tag.starts_with('!') {
            continue;
        }
        assert!(!tag.contains('<'), "'<' inside a tag: {tag}");
        if let Some(name) = tag.strip_prefix('/') {
            let top = stack
                .pop()
                .unwrap_or_else(|| panic!("</{name}> with nothing open"));
            assert_eq!(top, name, "</{name}> closes <{top}>");
        } else {
            let name: String = tag
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric())
                .collect();
            seen.insert(name.clone());
            if !VOID.contains(&name.as_str()) {
                stack.push(name);
            }
        }
    }
    assert!(stack.is_empty(), "unclosed: {stack:?}");
    seen
}

/// Every `attr="…"` value in the page.
fn attrs(html: &str, attr: &str) -> Vec<String> {
    let key = format!(" {attr}=\"");
    html.split(&key)
        .skip(1)
        .map(|s| s[..s.find('"').unwrap()].replace("&amp;", "&"))
        .collect()
}

/// Asserts the page's links are relative and name existing files, every
/// `<img>` has alt text, and every PNG under `out/*/` is shown.
fn check_page(out: &Path) -> String {
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    let tags = balanced(&html);
    assert!(tags.contains("table") && tags.contains("figure"));
    assert!(!html.contains("<script"), "no script");
    for link in attrs(&html, "href").into_iter().chain(attrs(&html, "src")) {
        if let Some(anchor) = link.strip_prefix('#') {
            assert!(
                html.contains(&format!("id=\"{anchor}\"")),
                "anchor #{anchor} missing"
            );
            continue;
        }
        assert!(
            !link.contains("://") && !link.starts_with('/'),
            "not relative: {link}"
        );
        assert!(out.join(&link).is_file(), "{link} does not exist");
    }
    let imgs = html.matches("<img ").count();
    let alts: Vec<String> = attrs(&html, "alt");
    assert_eq!(imgs, alts.len());
    assert!(alts.iter().all(|a| a.len() > 5), "{alts:?}");
    let srcs: BTreeSet<String> = attrs(&html, "src").into_iter().collect();
    for d in std::fs::read_dir(out).unwrap() {
        let d = d.unwrap().path();
        if !d.join("report.json").is_file() {
            continue;
        }
        for f in std::fs::read_dir(&d).unwrap() {
            let f = f.unwrap().path();
            if f.extension().is_some_and(|x| x == "png") {
                let rel = format!(
                    "{}/{}",
                    d.file_name().unwrap().to_str().unwrap(),
                    f.file_name().unwrap().to_str().unwrap()
                );
                assert!(srcs.contains(&rel), "{rel} is not on the page");
            }
        }
    }
    html
}

#[test]
fn index_html_shows_every_png_only_existing_files_escaped() {
    let dir = fresh_dir("index");
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let scene = dir.join("s.json");
    std::fs::write(
        &scene,
        r#"{"name": "idx", "description": "a <b>bold</b> & 'quoted' \"claim\"", "stages": ["beam"],
            "beam": {"cases": [{"kind": "tolerance_sweep", "tolerances": [1e-6, 1e-9]}]}}"#,
    )
    .unwrap();
    // An earlier run's report that lists a plot no longer on disk.
    let old = out.join("old");
    std::fs::create_dir_all(&old).unwrap();
    std::fs::write(
        old.join("report.json"),
        r#"{"scene": "old", "description": "", "checks": [], "seconds": {}, "plots": ["gone.png", "../escape.png"],
            "series": {}, "probes": [], "errors": [], "params": null}"#,
    )
    .unwrap();
    let o = run(&[
        "--scene".as_ref(),
        scene.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let html = check_page(&out);
    assert!(html.contains("idx/beam_tolerance.png"));
    assert!(html.contains("a &lt;b&gt;bold&lt;/b&gt; &amp; &#39;quoted&#39; &quot;claim&quot;"));
    assert!(html.contains("gone.png: listed in the report but not on disk"));
    assert!(!html.contains("src=\"old/../escape.png\""));
    assert!(html.contains(">this run<") && html.contains(">earlier run ("));
    // No temporary file left beside it.
    let names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.contains("ipmc-tmp")), "{names:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn index_html_committed_results_page_is_complete() {
    let html = check_page(&root().join("results"));
    // The ledger table, failures first.
    let ledger = &html[html.find("id=\"ledger\"").unwrap()..html.find("id=\"scenes\"").unwrap()];
    let ledger = &ledger[ledger.find("<table>").unwrap()..];
    let first_fail = ledger.find("\"fail\">fails<").unwrap();
    let last_fail = ledger.rfind("\"fail\">fails<").unwrap();
    let first_hold = ledger.find("\"pass\">holds<").unwrap();
    assert!(first_fail < first_hold && last_fail < first_hold);
}

#[test]
fn index_html_guide_renders_every_caption_anchor() {
    let guide = markdown(GUIDE);
    balanced(&guide);
    for f in [
        "error_map_xz_physical.png",
        "order.png",
        "truncation.png",
        "tip_trajectories.png",
        "pareto.png",
        "stability.png",
        "bode_tip_abs.png",
        "linearisation_step.png",
        "some_new_plot.png",
    ] {
        let (_, anchor) = ipmc3d_verify::report::captions::caption(f);
        assert!(
            guide.contains(&format!("id=\"{anchor}\"")),
            "{f}: #{anchor}"
        );
    }
    assert!(guide.contains("<strong>Axes</strong>") && guide.contains("<code>x_window</code>"));
}
