//! The resource guard: `scene::resources::memory_estimate` covers
//! every stage that allocates, grows with each of its knobs, and admits the
//! default scenes; a scene over `MEMORY_BUDGET` is refused before anything is
//! allocated (the refusals themselves are in `tests/bad_scenes/memory_*`).
//!
//! Measured once against the peak RSS of `verify` (GNU time, 2 cores): an FD
//! level of 96³ cells, estimate 218 MiB, peak 116 MiB; the series stage at
//! N = 128 on 128³ points, estimate 158 MiB, peak 119 MiB — conservative by
//! 1.3–1.9×.

use approx::assert_abs_diff_eq;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use ipmc3d_verify::scene::resources::{memory_estimate, MEMORY_BUDGET};
use ipmc3d_verify::scene::{load_scene, Scene};
use serde_json::{json, Value};

fn scene(v: Value) -> Scene {
    // One file per call: the tests of this binary run in parallel.
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!("ipmc3d-rel-mem-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let k = NEXT.fetch_add(1, Ordering::Relaxed);
    let f = dir.join(format!("{}-{k}.json", v["name"].as_str().unwrap()));
    std::fs::write(&f, serde_json::to_vec(&v).unwrap()).unwrap();
    let s = load_scene(&f, false).unwrap();
    std::fs::remove_file(&f).unwrap();
    s
}

const MIB: f64 = 1024.0 * 1024.0;

#[test]
fn memory_estimate_default_scenes_within_budget() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        if !ipmc3d_verify::scene::json_schema::is_scene_file(&e.path()) {
            continue;
        }
        for quick in [false, true] {
            let s = load_scene(&e.path(), quick).unwrap();
            let (bytes, key) = memory_estimate(&s);
            // The largest default need is series-vs-fd's FD level 64×32×32
            // (~30 MiB); every default scene stays far below the budget.
            assert!(
                bytes < MEMORY_BUDGET / 100.0,
                "{}: {bytes} at {key}",
                s.name
            );
            n += 1;
        }
    }
    // The 19 default scene files, each full and quick.
    assert_eq!(n, 38);
}

#[test]
fn memory_estimate_names_each_allocating_stage_and_grows() {
    // (scene with a small and a large setting, expected key)
    let cases: Vec<(Value, Value, &str)> = vec![
        (
            json!({"name": "s", "stages": ["series"], "series": {"grid": [16, 16, 16]}}),
            json!({"name": "s", "stages": ["series"], "series": {"grid": [512, 512, 64]}}),
            "series",
        ),
        (
            json!({"name": "f", "stages": ["fd"], "fd": {"grids": [[8, 8, 8]]}}),
            json!({"name": "f", "stages": ["fd"], "fd": {"grids": [[8, 8, 8], [256, 256, 64]]}}),
            "fd.grids[1]",
        ),
        (
            json!({"name": "c", "stages": ["claims"], "params": {"harmonics": 8}}),
            json!({"name": "c", "stages": ["claims"], "params": {"harmonics": 256}}),
            "params.harmonics",
        ),
        (
            json!({"name": "t", "stages": ["stability"], "stability": {"cells": 32}}),
            json!({"name": "t", "stages": ["stability"], "stability": {"cells": 1000000}}),
            "stability.cells",
        ),
        (
            json!({"name": "p", "stages": ["pareto"], "pareto": {"fd_cells": [8]}}),
            json!({"name": "p", "stages": ["pareto"], "pareto": {"fd_cells": [8, 300]}}),
            "pareto.fd_cells[1]",
        ),
    ];
    for (small, large, key) in cases {
        let (b0, _) = memory_estimate(&scene(small));
        let (b1, k1) = memory_estimate(&scene(large));
        assert_eq!(k1, key);
        assert!(b1 > 10.0 * b0 && b1 > 100.0 * MIB, "{key}: {b0} -> {b1}");
        assert!(b1 < MEMORY_BUDGET, "{key}: {b1}");
    }
}

#[test]
fn memory_estimate_fd_counts_snapshots_and_pcg() {
    let base = json!({"name": "f", "stages": ["fd"], "fd": {"grids": [[64, 64, 64]],
        "boundary": "physical", "dt": 1.0, "t_end": 100.0}});
    let (plain, _) = memory_estimate(&scene(base.clone()));
    let mut many = base.clone();
    many["fd"]["output_times"] = json!((1..=100).map(f64::from).collect::<Vec<_>>());
    let (snap, _) = memory_estimate(&scene(many));
    // 100 more snapshots of φ and ψ: 200 arrays of 65³ f64 ≈ 419 MiB more.
    let per_array = 8.0 * 65f64.powi(3);
    assert_abs_diff_eq!((snap - plain) / per_array, 200.0, epsilon = 1e-9);
    // PCG serves the verification family only (the physical family with a
    // PCG solver is refused at load, see bad_scenes/physical_with_pcg).
    let mut direct = base;
    direct["fd"]["boundary"] = json!("verification");
    direct["fd"]["manufactured"] = json!(false);
    let (separable, _) = memory_estimate(&scene(direct.clone()));
    let mut pcg = direct;
    pcg["fd"]["solver"] = json!({"pcg": {"preconditioner": "line", "tol": 1e-10, "max_iter": 100}});
    let (with_pcg, _) = memory_estimate(&scene(pcg));
    // The assembled 7-point matrix (value + index) and 4 PCG vectors.
    assert_abs_diff_eq!((with_pcg - separable) / per_array, 18.0, epsilon = 1e-9);
}
