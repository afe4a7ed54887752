//! Where a marker's number comes from: the committed reports and scenes,
//! a JSON pointer into them, and the format it is written in.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde_json::Value;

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

pub(super) fn sorted_entries(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let read = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut paths: Vec<PathBuf> = read.filter_map(|e| e.ok().map(|e| e.path())).collect();
    paths.sort();
    Ok(paths)
}

pub(super) fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

fn read_json(path: &Path) -> Result<Value, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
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

/// Fields measured on the machine (wall-clock, memory): refused as marker
/// sources here, skipped by the regression test's comparison.
pub fn varies_per_run(segment: &str) -> bool {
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
