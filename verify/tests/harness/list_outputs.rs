//! `verify --list`: each scene's stages, estimated cost and the
//! files it writes; the predicted files are the ones the committed run wrote.

use ipmc3d_verify::scene::load_scene;
use ipmc3d_verify::scene::outputs::scene_files;

use super::reliability_common::{root, verify};

fn default_scenes() -> Vec<std::path::PathBuf> {
    let mut files: Vec<_> = std::fs::read_dir(root().join("verify/scenes"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| ipmc3d_verify::scene::json_schema::is_scene_file(p))
        .collect();
    files.sort();
    files
}

#[test]
fn list_outputs_match_committed_results() {
    for f in default_scenes() {
        let s = load_scene(&f, false).unwrap();
        let report = root().join("results").join(&s.name).join("report.json");
        let r: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
        let mut wrote: Vec<String> = r["plots"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p.as_str().unwrap().to_string())
            .collect();
        let mut planned: Vec<String> = scene_files(&s)
            .into_iter()
            .filter(|f| f.ends_with(".png"))
            .collect();
        wrote.sort();
        planned.sort();
        assert_eq!(
            planned, wrote,
            "{}: predicted PNGs vs the committed report",
            s.name
        );
        for f in scene_files(&s) {
            let path = root().join("results").join(&s.name).join(&f);
            assert!(
                path.exists(),
                "{}: {} predicted but not in results/",
                s.name,
                f
            );
        }
    }
}

#[test]
fn list_shows_stages_cost_and_files() {
    let out = verify().current_dir(root()).arg("--list").output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    let entry: String = text
        .split_inclusive('\n')
        .skip_while(|l| !l.starts_with("table1-physical "))
        .take(6)
        .collect();
    assert!(entry.contains("stages:  fd, beam"), "{entry}");
    assert!(
        entry.contains("cost:    fd") && entry.contains("cell-steps"),
        "{entry}"
    );
    assert!(entry.contains("memory ≈"), "{entry}");
    assert!(entry.contains("total:   ≈"), "{entry}");
    assert!(
        entry.contains("writes:  results/table1-physical/{report.json, error_map_xz_physical.png"),
        "{entry}"
    );
    // Every default scene is listed once.
    for f in default_scenes() {
        let s = load_scene(&f, false).unwrap();
        let head = format!("{}  (", s.name);
        assert_eq!(
            text.lines().filter(|l| l.starts_with(&head)).count(),
            1,
            "{}",
            s.name
        );
    }
}
