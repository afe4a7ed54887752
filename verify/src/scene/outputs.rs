//! What a scene writes, predicted before it runs (for `verify --list`).
//!
//! The prediction is each stage's own ([`crate::stages::Stage::files`]:
//! which plots it draws under which settings); the harness test `list_outputs_match_committed_results`
//! compares it with the `plots` of every committed report, so a stage that
//! starts drawing a new plot without a line here fails that test.

use crate::stages::Scene;

/// Every file the scene writes, `report.json` first.
pub fn scene_files(s: &Scene) -> Vec<String> {
    let mut out = vec!["report.json".to_string()];
    for &st in &s.stages {
        out.extend(st.stage().files(s));
    }
    out
}

/// Bytes as MiB or GiB.
fn human_bytes(b: f64) -> String {
    if b >= 1024.0 * 1024.0 * 1024.0 {
        format!("{:.2} GiB", b / (1024.0 * 1024.0 * 1024.0))
    } else {
        format!("{:.0} MiB", b / (1024.0 * 1024.0))
    }
}

/// The `verify --list` entry of one scene: name, file, stages, each stage's
/// estimated peak memory, work and seconds (`resources.rs`), and the files
/// it writes under `out/<name>/`.
pub fn list_entry(file: &std::path::Path, s: &Scene, out: &std::path::Path) -> String {
    let est = super::resources::estimates(s);
    let stages: Vec<&str> = s.stages.iter().map(|st| st.name()).collect();
    let mut text = format!("{}  ({})\n", s.name, file.display());
    text += &format!("  stages:  {}\n", stages.join(", "));
    let total: f64 = est.iter().map(|e| e.seconds).sum();
    for e in &est {
        text += &format!(
            "  cost:    {:<14} memory ≈ {:>9}, work ≈ {:.3e} {}, ≈ {:.3} s\n",
            e.stage.name(),
            human_bytes(e.memory_bytes),
            e.work,
            e.work_unit,
            e.seconds
        );
    }
    text += &format!("  total:   ≈ {total:.3} s (estimate)\n");
    let dir = out.join(&s.name);
    text += &format!(
        "  writes:  {}/{{{}}}\n",
        dir.display(),
        scene_files(s).join(", ")
    );
    text
}
