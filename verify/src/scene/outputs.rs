//! What a scene writes, predicted before it runs (for `verify --list`).
//!
//! The prediction follows each stage's code (which plots it draws under
//! which settings); the harness test `list_outputs_match_committed_results`
//! compares it with the `plots` of every committed report, so a stage that
//! starts drawing a new plot without a line here fails that test.

use super::schema::{BeamCase, FdBoundary, Scene, Stage};

/// Files `stage` writes into `results/<scene>/` (report excluded).
pub fn stage_files(s: &Scene, stage: Stage) -> Vec<String> {
    let v = |names: &[&str]| names.iter().map(|n| n.to_string()).collect::<Vec<_>>();
    match stage {
        Stage::Claims | Stage::Extremes => Vec::new(),
        Stage::Series => v(&["truncation.png"]),
        // The fd stage's studies replace its per-level comparison plots.
        Stage::Fd if s.fd.boundary == FdBoundary::Physical && s.fd.exact.is_some() => v(&[
            "fd_vs_exact_orders.png",
            "error_map_xz_exact.png",
            "error_map_yz_exact.png",
        ]),
        Stage::Fd if s.fd.boundary == FdBoundary::Physical && s.fd.gap_decomposition => {
            v(&["gap_decomposition_tips.png"])
        }
        Stage::Fd if s.fd.boundary == FdBoundary::Verification && s.fd.series_gap.is_some() => {
            v(&["series_gap.png"])
        }
        Stage::Fd => {
            let mut out = Vec::new();
            let tag = match s.fd.boundary {
                FdBoundary::Verification => "verification",
                FdBoundary::Physical => "physical",
            };
            let runs = match s.fd.boundary {
                FdBoundary::Verification => !s.fd.grids.is_empty(),
                FdBoundary::Physical => !s.fd.grids.is_empty() && s.fd.t_end > 0.0,
            };
            if runs {
                out.push(format!("error_map_xz_{tag}.png"));
                out.push(format!("error_map_yz_{tag}.png"));
                out.push(
                    match s.fd.boundary {
                        FdBoundary::Verification => "order.png",
                        FdBoundary::Physical => "tip_fd_vs_model.png",
                    }
                    .to_string(),
                );
            }
            out
        }
        Stage::Beam => {
            let mut out = Vec::new();
            for c in &s.beam.cases {
                let f = match c {
                    BeamCase::ToleranceSweep { .. } => "beam_tolerance.png",
                    BeamCase::Trajectory { .. } => "tip_trajectories.png",
                    _ => continue,
                };
                if !out.iter().any(|o| o == f) {
                    out.push(f.to_string());
                }
            }
            out
        }
        Stage::Stability => v(&["stability.png"]),
        Stage::Pareto => v(&["pareto.png", "pareto.json"]),
        Stage::Linearisation => v(&["linearisation_ratio.png", "linearisation_step.png"]),
        Stage::Frequency => v(&[
            "bode_impedance_abs.png",
            "bode_impedance_phase.png",
            "bode_tip_abs.png",
            "bode_tip_phase.png",
        ]),
        Stage::CouplingTips => s
            .coupling_tips
            .inputs_or_paper()
            .iter()
            .map(|i| format!("coupling_tips_{}.png", i.kind_name()))
            .collect(),
    }
}

/// Every file the scene writes, `report.json` first.
pub fn scene_files(s: &Scene) -> Vec<String> {
    let mut out = vec!["report.json".to_string()];
    for &st in &s.stages {
        out.extend(stage_files(s, st));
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
