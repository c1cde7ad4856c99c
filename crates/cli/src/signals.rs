//! SIGINT and SIGTERM. During the set-up (parsing, building, the gas relaxation, opening the
//! outputs: nothing of the run is written yet) either exits at once with `128 + signal`. In the
//! time loop (settling included) the first asks the run to stop at the end of the current step
//! (checkpoint, outputs flushed, `summary.json` with status `interrupted`, exit `128 + signal`); a
//! second one exits at once with that code. While the pictures and plots of the end are drawn
//! (the run's files are all written) a signal exits at once again. Series rows are flushed as they
//! are written and whole files are renamed into place, so even the abrupt exit leaves every file
//! whole.

use signal_hook::consts::{SIGINT, SIGTERM};
use signal_hook::flag;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

static AT_ONCE: AtomicBool = AtomicBool::new(true);
static INTERRUPTED: AtomicBool = AtomicBool::new(false);
static SIGNAL: AtomicUsize = AtomicUsize::new(0);

/// Installs the handlers (once per process), first thing: a signal during the set-up exits.
pub fn install() -> std::io::Result<()> {
    for sig in [SIGINT, SIGTERM] {
        // Order matters: each shutdown checks its flag before the flag is set.
        flag::register_conditional_shutdown(sig, 128 + sig, &AT_ONCE)?;
        flag::register_conditional_shutdown(sig, 128 + sig, &INTERRUPTED)?;
        flag::register_usize(sig, &SIGNAL, sig as usize)?;
        flag::register(sig, &INTERRUPTED)?;
    }
    Ok(())
}

/// The set-up is over: from now a signal asks the time loop to stop.
pub fn set_up_done() {
    AT_ONCE.store(false, Ordering::SeqCst);
}

/// The run's files are written (only pictures follow): from now a signal exits at once again.
pub fn exit_at_once() {
    AT_ONCE.store(true, Ordering::SeqCst);
}

/// The signal that asked the run to stop, if one did.
pub fn received() -> Option<i32> {
    INTERRUPTED
        .load(Ordering::SeqCst)
        .then(|| SIGNAL.load(Ordering::SeqCst) as i32)
}
