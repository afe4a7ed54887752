//! Every stage's predicted seconds against its measured seconds, on the
//! default scenes and the heavy cost cases of `verify/scenes/heavy/` (the
//! ledger at N = 64 and N = 128 with a full Ψ, the physical FD on the graded
//! 256×64×181 grid): the estimate must lie within [0.5, 3]× the measured
//! time. Minutes long and meaningful only on an idle machine (the estimates
//! are idle 2-core times; a loaded machine stretches the measured ones), so
//! `#[ignore]`d:
//! `cargo test --release -p ipmc3d-verify --test harness cost_estimates -- --ignored --nocapture`.
//! The load average at the start and end is printed with the ratios.
//!
//! `cost_estimates_match_the_committed_default_timings` is the cheap,
//! always-run half: every default scene's estimate against the seconds its
//! committed `results/<scene>/report.json` measured (`resources.<stage>.seconds`),
//! nothing run. It catches an estimate that drifts from what its stage does;
//! results regenerated on a loaded machine stretch the measured side (a
//! ratio falls by the slowdown), which is why the estimates sit at
//! 0.8–1.8× the idle times rather than at the band's edges.

use std::path::Path;

use super::reliability_common::{fresh_dir, report, root, run};

fn load() -> String {
    std::fs::read_to_string("/proc/loadavg").unwrap_or_default()
}

/// (scene, stage, predicted s, measured s) for every stage of `file`.
fn ratios(file: &Path) -> Vec<(String, String, f64, f64)> {
    let scene = ipmc3d_verify::scene::load_scene(file, false).unwrap();
    let out = fresh_dir("cost");
    let o = run(&[
        "--scene".as_ref(),
        file.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    assert!(o.status.code().is_some_and(|c| c <= 1), "{o:?}");
    let r = report(&out, &scene.name);
    let rows = ipmc3d_verify::scene::resources::estimates(&scene)
        .iter()
        .map(|e| {
            let name = e.stage.name();
            let measured = r["resources"][name]["seconds"].as_f64().unwrap();
            (scene.name.clone(), name.to_string(), e.seconds, measured)
        })
        .collect();
    let _ = std::fs::remove_dir_all(&out);
    rows
}

#[test]
#[ignore]
fn cost_estimates_within_half_to_three_times_measured() {
    let root = root();
    let mut files: Vec<_> = ["verify/scenes", "verify/scenes/heavy"]
        .iter()
        .flat_map(|d| std::fs::read_dir(root.join(d)).unwrap().flatten())
        .map(|e| e.path())
        .filter(|p| {
            p.extension().is_some_and(|x| x == "json")
                && !p.ends_with("scene.schema.json")
                && !p.ends_with("series-limit-fine.json")
        })
        .collect();
    files.sort();
    let start = load();
    let mut rows = Vec::new();
    for f in &files {
        rows.extend(ratios(f));
    }
    let end = load();
    eprintln!("load average at start: {start}load average at end:   {end}");
    let mut bad = Vec::new();
    for (scene, stage, predicted, measured) in &rows {
        let ratio = predicted / measured;
        eprintln!("{scene:24} {stage:14} predicted {predicted:8.3} s measured {measured:8.3} s ratio {ratio:5.2}");
        if !(0.5..=3.0).contains(&ratio) {
            bad.push(format!("{scene}/{stage}: {ratio:.2}"));
        }
    }
    assert!(
        bad.is_empty(),
        "estimates outside [0.5, 3]× measured (load {start} … {end}): {bad:?}"
    );
}

/// (scene, stage, predicted s, committed measured s) of every stage of every
/// default scene, the measured seconds read from the committed
/// `results/<scene>/report.json`.
fn committed_rows() -> Vec<(String, String, f64, f64)> {
    let root = root();
    let mut files: Vec<_> = std::fs::read_dir(root.join("verify/scenes"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "json") && !p.ends_with("scene.schema.json"))
        .collect();
    files.sort();
    let mut rows = Vec::new();
    for f in &files {
        let scene = ipmc3d_verify::scene::load_scene(f, false).unwrap();
        let r = report(&root.join("results"), &scene.name);
        for e in ipmc3d_verify::scene::resources::estimates(&scene) {
            let name = e.stage.name();
            let measured = r["resources"][name]["seconds"].as_f64().unwrap();
            rows.push((scene.name.clone(), name.to_string(), e.seconds, measured));
        }
    }
    rows
}

/// Below this the committed seconds are scheduling noise on the shared
/// 2-core machine (the 7 ms of `beam-references`' beam stage moves by its
/// own size between runs): a stage whose estimate and measured time are
/// both under it passes whatever their ratio \[s\].
const NOISE_FLOOR_SECONDS: f64 = 0.02;

#[test]
fn cost_estimates_match_the_committed_default_timings() {
    let rows = committed_rows();
    // 18 default scenes, 20 stages (two scenes run two).
    assert!(rows.len() >= 20, "{rows:?}");
    let mut bad = Vec::new();
    for (scene, stage, predicted, measured) in &rows {
        let ratio = predicted / measured;
        eprintln!("{scene:24} {stage:14} predicted {predicted:8.3} s measured {measured:8.3} s ratio {ratio:5.2}");
        let in_noise = predicted.max(*measured) < NOISE_FLOOR_SECONDS;
        if !(0.5..=3.0).contains(&ratio) && !in_noise {
            bad.push(format!("{scene}/{stage}: {ratio:.2}"));
        }
    }
    assert!(
        bad.is_empty(),
        "estimates outside [0.5, 3]× the committed measured seconds: {bad:?}"
    );
}
