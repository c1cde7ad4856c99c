//! SIGINT and SIGTERM: the first asks the run to stop at the end of the current step (checkpoint,
//! outputs flushed, `summary.json` with status `interrupted`, exit `128 + signal`); a second one
//! exits at once with that code. Series rows are flushed as they are written and whole files are
//! renamed into place, so even the abrupt exit leaves every file whole.

use signal_hook::consts::{SIGINT, SIGTERM};
use signal_hook::flag;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

static INTERRUPTED: AtomicBool = AtomicBool::new(false);
static SIGNAL: AtomicUsize = AtomicUsize::new(0);

/// Installs the handlers (once per process).
pub fn install() -> std::io::Result<()> {
    for sig in [SIGINT, SIGTERM] {
        // Order matters: the shutdown checks the flag before the flag is set.
        flag::register_conditional_shutdown(sig, 128 + sig, &INTERRUPTED)?;
        flag::register_usize(sig, &SIGNAL, sig as usize)?;
        flag::register(sig, &INTERRUPTED)?;
    }
    Ok(())
}

/// The signal that asked the run to stop, if one did.
pub fn received() -> Option<i32> {
    INTERRUPTED
        .load(Ordering::SeqCst)
        .then(|| SIGNAL.load(Ordering::SeqCst) as i32)
}

/// The signal's name.
pub fn name(sig: i32) -> &'static str {
    match sig {
        SIGINT => "SIGINT",
        SIGTERM => "SIGTERM",
        _ => "a signal",
    }
}
