//! The scene JSON Schema: the committed
//! `verify/scenes/scene.schema.json` is what the types generate, every shipped
//! scene names it and validates against it, and a scene with an unknown key
//! does not.

use std::path::{Path, PathBuf};

use serde_json::{json, Value};

use ipmc3d_verify::scene::json_schema::{is_scene_file, scene_schema};

use crate::reliability_common::root;

fn schema_file() -> PathBuf {
    root().join("verify/scenes/scene.schema.json")
}

fn read(p: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(p).unwrap()).unwrap()
}

/// verify/scenes/*.json and verify/scenes/heavy/*.json (not the schema).
fn shipped_scenes() -> Vec<PathBuf> {
    let mut v = Vec::new();
    for d in ["verify/scenes", "verify/scenes/heavy"] {
        for e in std::fs::read_dir(root().join(d)).unwrap().flatten() {
            if is_scene_file(&e.path()) {
                v.push(e.path());
            }
        }
    }
    v.sort();
    v
}

#[test]
fn scene_schema_committed_is_current() {
    assert_eq!(
        read(&schema_file()),
        scene_schema(),
        "verify/scenes/scene.schema.json is stale: regenerate with \
         `cargo run --release --bin verify -- --print-schema > verify/scenes/scene.schema.json`"
    );
}

#[test]
fn scene_schema_every_shipped_scene_names_it() {
    let scenes = shipped_scenes();
    assert!(scenes.len() >= 15, "{} scenes", scenes.len());
    for f in &scenes {
        let expected = if f.parent().unwrap().ends_with("heavy") {
            "../scene.schema.json"
        } else {
            "scene.schema.json"
        };
        assert_eq!(read(f)["$schema"], json!(expected), "{}", f.display());
    }
}

fn validator() -> jsonschema::Validator {
    jsonschema::draft202012::new(&read(&schema_file())).expect("the schema compiles")
}

#[test]
fn scene_schema_validates_every_shipped_scene() {
    let v = validator();
    for f in shipped_scenes() {
        let scene = read(&f);
        let errors: Vec<String> = v.iter_errors(&scene).map(|e| e.to_string()).collect();
        assert!(errors.is_empty(), "{}: {errors:?}", f.display());
    }
}

#[test]
fn scene_schema_rejects_unknown_keys_and_non_string_schema() {
    let v = validator();
    let good = read(&root().join("verify/scenes/paper-claims.json"));
    assert!(v.is_valid(&good));
    // An unknown top-level key, an unknown key in a section, a wrong enum value.
    for (key, bad) in [
        ("colour", json!("red")),
        ("params", json!({"h_typo": 1.0})),
        ("stages", json!(["claimz"])),
        ("$schema", json!(1)),
        ("model", json!({"preset": "printed", "extra": 1})),
    ] {
        let mut s = good.clone();
        s[key] = bad;
        assert!(!v.is_valid(&s), "{key}: accepted by the schema");
    }
}
