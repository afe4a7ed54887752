//! Range-check helpers the stages' validations share; every error names the
//! file, the JSON path and the allowed range.

use std::path::Path;

use crate::error::{scene_error, Error, Result};
use ipmc3d::Error as LibError;

/// Most z modes `fd.exact.modes_z` may ask for (memory: one kernel per mode
/// and Talbot node).
pub const MAX_EXACT_MODES: usize = 20_001;

/// Re-keys a parameter error under `prefix` (e.g. `params.h`).
pub fn under(file: &Path, prefix: &str, e: LibError) -> Error {
    match e {
        LibError::InvalidParameter {
            name,
            value,
            allowed,
        } => scene_error(
            file,
            format!("{prefix}{name}"),
            format!("{value} is out of range: allowed {allowed}"),
        ),
        other => scene_error(file, prefix.trim_end_matches('.'), other.to_string()),
    }
}

/// Every entry a relative tolerance in \[1e-13, 0.1\].
pub fn tolerance_list(file: &Path, key: &str, v: &[f64]) -> Result<()> {
    for (i, t) in v.iter().enumerate() {
        if !(t.is_finite() && (1e-13..=0.1).contains(t)) {
            return Err(scene_error(
                file,
                format!("{key}[{i}]"),
                format!("{t:e} is out of range: allowed [1e-13, 0.1]"),
            ));
        }
    }
    Ok(())
}

/// Every entry finite and in (0, max\].
pub fn positive_list(file: &Path, key: &str, v: &[f64], max: f64) -> Result<()> {
    for (i, x) in v.iter().enumerate() {
        if !(x.is_finite() && *x > 0.0 && *x <= max) {
            return Err(scene_error(
                file,
                format!("{key}[{i}]"),
                format!("{x} is out of range: allowed (0, {max:e}]"),
            ));
        }
    }
    Ok(())
}
