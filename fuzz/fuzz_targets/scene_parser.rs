//! Feeds arbitrary bytes, as a scene file, to `ipmc3d_verify::scene::load_scene`
//! (with and without the `--quick` patch). Any panic is a finding; every
//! input must give `Ok` or an `Error::Scene`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let dir = std::env::temp_dir().join(format!("ipmc3d-cargo-fuzz-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    let file = dir.join("scene.json");
    if std::fs::write(&file, data).is_err() {
        return;
    }
    for quick in [false, true] {
        match ipmc3d_verify::scene::load_scene(&file, quick) {
            Ok(_) | Err(ipmc3d_verify::Error::Scene { .. }) => {}
            Err(e) => panic!("not a scene error: {e}"),
        }
    }
});
