//! The run's interrupt request: set by the `verify` binary's SIGINT handler
//! ([`request`], one atomic store, async-signal-safe) and polled at the safe
//! points of long stages — once per FD time step (through the library's
//! cancellation hook [`ipmc3d::fd::integrate_cancellable`]), between the
//! items of the Pareto, claims and linearisation loops, and between stages.
//! The library itself knows nothing of signals. A leaf: imports no other
//! module of the harness but the error type.

use std::sync::atomic::{AtomicBool, Ordering};

use crate::error::{Error, Result};

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Asks the run to stop at the next safe point. Only an atomic store, so a
/// signal handler may call it.
pub fn request() {
    REQUESTED.store(true, Ordering::SeqCst);
}

/// Has a stop been asked for?
pub fn requested() -> bool {
    REQUESTED.load(Ordering::SeqCst)
}

/// `Err(Interrupted)` naming `during` and the item index when a stop has
/// been asked for; `Ok(())` otherwise.
pub fn check(during: &str, item: usize) -> Result<()> {
    if requested() {
        Err(Error::Lib(ipmc3d::Error::Interrupted {
            during: during.to_string(),
            step: item,
        }))
    } else {
        Ok(())
    }
}

/// Is `e` an interrupt (rather than a failure)?
pub fn is_interrupt(e: &Error) -> bool {
    matches!(e, Error::Lib(ipmc3d::Error::Interrupted { .. }))
}
