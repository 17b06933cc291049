//! Ctrl-C: the first one asks every running job to stop after its current time step (each
//! then finishes its MCAP and writes its state so far); a second one exits at once.

use std::sync::atomic::{AtomicBool, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);

/// Installs the SIGINT (Ctrl-C) handler. The binary calls it once; library users that have
/// their own handler call [`request`] from it instead.
///
/// # Errors
/// A message when a handler is already installed or the platform refuses.
pub fn install_handler() -> Result<(), String> {
    ctrlc::set_handler(|| {
        if REQUESTED.swap(true, Ordering::SeqCst) {
            // A second Ctrl-C: the user does not want to wait for the files.
            std::process::exit(i32::from(crate::EXIT_INTERRUPTED));
        }
    })
    .map_err(|e| format!("cannot install the Ctrl-C handler: {e}"))
}

/// Asks running jobs to stop after their current step.
pub fn request() {
    REQUESTED.store(true, Ordering::SeqCst);
}

/// True once a stop has been requested.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::SeqCst)
}
