//! JSON merge patch \[RFC7386\]: the `--quick` patch of a scene and the
//! parameter overrides of an extreme case.
//!
//! # References
//!
//! - \[RFC7386\] P. Hoffman, J. Snell, "JSON Merge Patch", RFC 7386 (2014).

use serde_json::Value;

/// JSON merge patch \[RFC7386\]: objects merge key by key, anything else replaces.
pub fn merge_patch(target: &mut Value, patch: &Value) {
    match (target, patch) {
        (Value::Object(t), Value::Object(p)) => {
            for (k, v) in p {
                if v.is_null() {
                    t.remove(k);
                } else {
                    merge_patch(t.entry(k.clone()).or_insert(Value::Null), v);
                }
            }
        }
        (t, p) => *t = p.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merge_patch_follows_rfc7386() {
        let mut a = serde_json::json!({"a": 1, "b": {"c": 2, "d": 3}});
        merge_patch(
            &mut a,
            &serde_json::json!({"b": {"c": 5, "d": null}, "e": [1]}),
        );
        assert_eq!(a, serde_json::json!({"a": 1, "b": {"c": 5}, "e": [1]}));
    }
}
