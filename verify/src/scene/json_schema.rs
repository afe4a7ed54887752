//! The JSON Schema of scene files (`verify/scenes/scene.schema.json`),
//! generated from the [`Scene`] types with `schemars` (draft 2020-12), which
//! follows their serde attributes (`deny_unknown_fields` → no additional
//! properties, `default` → not required, `tag`/`untagged`/`rename_all`).
//!
//! The loader accepts two things the derived types do not spell: the
//! top-level `"$schema"` key (a string, ignored; [`strip_schema_key`]) and
//! the `model` section, read by a hand-written deserializer as a preset with
//! per-reading overrides (its schema is that of the section as written).
//! Deviations (what the schema accepts that the loader refuses): numeric
//! ranges and cross-key rules checked by the validation after typing
//! (`verify/src/scene/validate.rs`), and the `quick` patch, which is any
//! JSON value to the schema (the patched scene is checked when loaded with
//! `--quick`).

use serde_json::Value;

use crate::stages::Scene;

/// The key a scene file may use to name its schema.
pub const SCHEMA_KEY: &str = "$schema";

/// The scene schema as a JSON value (what `verify --print-schema` prints).
pub fn scene_schema() -> Value {
    let mut value = schemars::schema_for!(Scene).to_value();
    if let Some(props) = value.get_mut("properties").and_then(Value::as_object_mut) {
        props.insert(
            SCHEMA_KEY.to_string(),
            serde_json::json!({
                "description": "The schema of this file (ignored by the loader), e.g. \"scene.schema.json\".",
                "type": "string"
            }),
        );
    }
    value
}

/// The schema as committed: pretty-printed with a final newline.
pub fn scene_schema_text() -> String {
    let mut s = serde_json::to_string_pretty(&scene_schema()).expect("a JSON value serializes");
    s.push('\n');
    s
}

/// Removes the top-level `"$schema"` key of a scene object: `Ok` when it is
/// absent or a string, `Err(message)` when it is anything else.
pub fn strip_schema_key(value: &mut Value) -> Result<(), String> {
    let Some(obj) = value.as_object_mut() else {
        return Ok(());
    };
    match obj.get(SCHEMA_KEY) {
        None | Some(Value::String(_)) => {
            obj.remove(SCHEMA_KEY);
            Ok(())
        }
        Some(other) => Err(format!(
            "expected a string (the path or URL of the scene schema, e.g. \"scene.schema.json\"), got {}",
            kind(other)
        )),
    }
}

fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// Is `path` a scene file: `*.json` but not a schema (`*.schema.json`, which
/// sits beside the scenes in `verify/scenes/`).
pub fn is_scene_file(path: &std::path::Path) -> bool {
    path.extension().is_some_and(|x| x == "json")
        && !path
            .file_name()
            .and_then(|n| n.to_str())
            .is_some_and(|n| n.ends_with(".schema.json"))
}
