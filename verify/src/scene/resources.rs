//! What a scene will cost, before it runs, and what each stage cost.
//!
//! **Estimates.** For every stage, peak memory ([`Stage::memory`], above
//! the process baseline [`BASELINE_BYTES`]) and work, in the stage's own
//! unit ([`Stage::work`]: FD cell-steps, series harmonic-point products,
//! ledger point-harmonic terms, …), each converted to predicted seconds by
//! a constant measured on this machine ([`crate::stages::cost`] says where
//! each comes from).
//!
//! [`Stage::memory`]: crate::stages::Stage::memory
//! [`Stage::work`]: crate::stages::Stage::work
//!
//! **Budgets.** [`MEMORY_BUDGET`] is always enforced (at load, in
//! [`crate::scene::validate`]); the work budget [`WORK_BUDGET_SECONDS`] is
//! enforced by [`check_work`], which the `verify` binary calls for every
//! scene before running any, unless `--allow-long` is given.
//!
//! **Measurement.** [`PeakRss`] first hands the heap pages the previous
//! stage freed back to the kernel (glibc's `malloc_trim(0)`: without it the
//! allocator keeps them resident, and a stage after the FD reported the
//! FD's 49 MB as its own peak), then resets the kernel's resident
//! high-water mark of the process by writing `5` to `/proc/self/clear_refs`
//! (Linux ≥ 4.0, `Documentation/filesystems/proc.rst`), and reads `VmHWM`
//! from `/proc/self/status` after the stage. What earlier stages still hold
//! beyond the baseline (their report series, the model they left in the
//! context: `VmRSS` at the start less [`BASELINE_BYTES`]) is subtracted, so
//! the figure is the stage's own: the baseline plus its own working set,
//! which is what its estimate predicts. Elsewhere (or if either file is
//! unavailable) the peak is reported as 0.

use std::path::Path;

use crate::error::{scene_error, Result};
pub use crate::report::StageResources;
pub use crate::stages::cost::{BASELINE_BYTES, PLOT_BYTES};
use crate::stages::{Scene, StageId};

/// Memory the run may plan for \[bytes\]: 16 GiB of the machine's 24.
pub const MEMORY_BUDGET: f64 = 16.0 * 1024.0 * 1024.0 * 1024.0;

/// Work the run may plan for without `--allow-long` \[s of predicted wall
/// time\]: one hour.
pub const WORK_BUDGET_SECONDS: f64 = 3600.0;

/// Predicted cost of one stage.
#[derive(Debug, Clone, PartialEq)]
pub struct StageEstimate {
    /// The stage.
    pub stage: StageId,
    /// Peak resident memory of the process during the stage, baseline
    /// included \[bytes\].
    pub memory_bytes: f64,
    /// The setting that needs the memory (JSON path; empty if none).
    pub memory_key: String,
    /// Work in the stage's unit ([`Self::work_unit`]).
    pub work: f64,
    /// What one unit of work is.
    pub work_unit: &'static str,
    /// Predicted wall time \[s\].
    pub seconds: f64,
}

/// Every listed stage's estimate, in run order.
pub fn estimates(s: &Scene) -> Vec<StageEstimate> {
    s.stages
        .iter()
        .map(|&stage| {
            let m = stage.stage().memory(s);
            let w = stage.stage().work(s);
            StageEstimate {
                stage,
                memory_bytes: BASELINE_BYTES + m.bytes,
                memory_key: m.key,
                work: w.units,
                work_unit: w.unit,
                seconds: w.seconds,
            }
        })
        .collect()
}

/// Estimated peak memory of the scene \[bytes\], and the JSON path of the
/// setting that needs it. Stages run one after another, so the peak is the
/// baseline plus the largest single need over the listed stages.
pub fn memory_estimate(s: &Scene) -> (f64, String) {
    let mut worst = (0.0, String::new());
    for &st in &s.stages {
        let m = st.stage().memory(s);
        if m.bytes > worst.0 || worst.1.is_empty() && !m.key.is_empty() {
            worst = (m.bytes, m.key);
        }
    }
    (BASELINE_BYTES + worst.0, worst.1)
}

/// Refuses a scene whose [`memory_estimate`] exceeds [`MEMORY_BUDGET`],
/// before anything (even a grid's node list) is allocated.
pub(super) fn check_memory(file: &Path, s: &Scene) -> Result<()> {
    let (bytes, key) = memory_estimate(s);
    if bytes > MEMORY_BUDGET {
        let gib = 1024f64.powi(3);
        return Err(scene_error(
            file,
            key,
            format!(
                "needs about {:.1} GiB, more than the {:.0} GiB budget: use fewer harmonics or cells",
                bytes / gib,
                MEMORY_BUDGET / gib
            ),
        ));
    }
    Ok(())
}

/// Refuses a scene whose predicted time exceeds [`WORK_BUDGET_SECONDS`]
/// (the message gives each stage's work and seconds); `--allow-long` skips
/// this check, never the memory one.
pub fn check_work(file: &Path, s: &Scene) -> Result<()> {
    let est = estimates(s);
    let total: f64 = est.iter().map(|e| e.seconds).sum();
    if total > WORK_BUDGET_SECONDS {
        let worst = est
            .iter()
            .max_by(|a, b| a.seconds.total_cmp(&b.seconds))
            .map(|e| {
                format!(
                    "stage {}: {:.3e} {} ≈ {:.0} s",
                    e.stage.name(),
                    e.work,
                    e.work_unit,
                    e.seconds
                )
            })
            .unwrap_or_default();
        return Err(scene_error(
            file,
            "stages",
            format!(
                "predicted to take about {:.1} h ({worst}), more than the {:.0} h work budget: lower the cost or pass --allow-long",
                total / 3600.0,
                WORK_BUDGET_SECONDS / 3600.0
            ),
        ));
    }
    Ok(())
}

/// The peak-RSS probe of one stage (see the module docs for the method).
#[derive(Debug)]
pub struct PeakRss {
    /// Resident bytes earlier stages still hold beyond the baseline.
    held: f64,
}

/// A `/proc/self/status` field in bytes (`None` if unavailable).
fn status_bytes(field: &str) -> Option<f64> {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix(field))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
        })
        .map(|kib| kib * 1024.0)
}

impl PeakRss {
    /// Returns freed heap pages to the kernel and resets the process's
    /// high-water mark to its current resident set.
    pub fn start() -> PeakRss {
        #[cfg(all(target_os = "linux", target_env = "gnu"))]
        // SAFETY: malloc_trim only releases free memory of the allocator's
        // own arenas; it takes no pointers and is thread-safe.
        unsafe {
            libc::malloc_trim(0);
        }
        let _ = std::fs::write("/proc/self/clear_refs", "5");
        let held = status_bytes("VmRSS:").map_or(0.0, |r| (r - BASELINE_BYTES).max(0.0));
        PeakRss { held }
    }

    /// The stage's own peak \[bytes\]: VmHWM since [`PeakRss::start`] less
    /// what earlier stages held beyond the baseline (0 if unavailable).
    pub fn peak_bytes(&self) -> f64 {
        status_bytes("VmHWM:").map_or(0.0, |hwm| (hwm - self.held).max(0.0))
    }
}
