//! Step arithmetic shared by the `fd` section's validation: whole numbers
//! of steps and the step budget of a run.

/// Most time steps an FD run may take (a run-time guard: 1e8 steps of the
/// smallest grid already take hours).
pub const MAX_STEPS: f64 = 1e8;

/// Is `t` a whole number of steps `dt`?
pub(super) fn on_step(t: f64, dt: f64) -> bool {
    let k = t / dt;
    (k - k.round()).abs() <= 1e-9 * k.max(1.0)
}
