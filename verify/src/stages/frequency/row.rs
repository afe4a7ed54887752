//! One row of the report's `frequency_response` table.

use super::config::FrequencySource;
use crate::report::FrequencyRow;
use ipmc3d::exact::C64;

/// One report row of `source` at `f_hz`.
pub(super) fn row(
    source: FrequencySource,
    f_hz: f64,
    z: C64,
    q_abs: f64,
    tip: C64,
) -> FrequencyRow {
    FrequencyRow {
        source: source.name().into(),
        f_hz,
        z_abs_ohm: z.norm(),
        z_phase_deg: z.arg().to_degrees(),
        q_abs,
        tip_abs_m: tip.norm(),
        tip_phase_deg: tip.arg().to_degrees(),
    }
}
