//! Reading a scene file: bytes → UTF-8 → JSON → (optional `quick` patch) →
//! typed scene, every failure a [`crate::Error::Scene`] naming the file, the JSON
//! path of the key and what is allowed.

use std::path::Path;

use serde::de::DeserializeOwned;
use serde_json::Value;

use crate::error::{scene_error, Result};

/// Reads `file` as a JSON object.
pub fn read_json(file: &Path) -> Result<Value> {
    if file.is_dir() {
        return Err(scene_error(
            file,
            "",
            "is a directory, expected a scene file (JSON)",
        ));
    }
    let bytes =
        std::fs::read(file).map_err(|e| scene_error(file, "", format!("cannot read: {e}")))?;
    if bytes.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(scene_error(file, "", "empty file, expected a JSON object"));
    }
    let text = std::str::from_utf8(&bytes).map_err(|e| {
        scene_error(
            file,
            "",
            format!("not UTF-8 text: invalid byte at offset {}", e.valid_up_to()),
        )
    })?;
    let value: Value = serde_json::from_str(text).map_err(|e| {
        scene_error(
            file,
            "",
            format!(
                "invalid JSON at line {} column {}: {e}",
                e.line(),
                e.column()
            ),
        )
    })?;
    if !value.is_object() {
        return Err(scene_error(
            file,
            "",
            "expected a JSON object at the top level",
        ));
    }
    Ok(value)
}

/// Deserializes `value` into `T`, reporting the JSON path of the first
/// offending key (unknown key, wrong type, missing key).
pub fn typed<T: DeserializeOwned>(file: &Path, value: Value) -> Result<T> {
    serde_path_to_error::deserialize(value).map_err(|e| {
        let path = e.path().to_string();
        let key = if path == "." { String::new() } else { path };
        scene_error(file, key, e.inner().to_string())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Inner {
        h: f64,
    }

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Outer {
        name: String,
        params: Inner,
    }

    #[test]
    fn typed_names_the_json_path() {
        let f = Path::new("x.json");
        let err = typed::<Outer>(f, serde_json::json!({"name": "a", "params": {"h": "thin"}}))
            .unwrap_err();
        let msg = err.to_string();
        assert!(msg.starts_with("x.json: at `params.h`"), "{msg}");
        assert!(msg.contains("expected f64"), "{msg}");
        let err =
            typed::<Outer>(f, serde_json::json!({"name": "a", "params": {"hh": 1.0}})).unwrap_err();
        assert!(
            err.to_string().contains("unknown field `hh`, expected `h`"),
            "{err}"
        );
        let err = typed::<Outer>(f, serde_json::json!({"params": {"h": 1.0}})).unwrap_err();
        assert!(err.to_string().contains("missing field `name`"), "{err}");
    }
}
