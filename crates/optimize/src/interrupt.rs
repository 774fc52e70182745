//! Ctrl-C: the first SIGINT asks the run to stop and write what it has found
//! so far (marked `"complete": false`); a second one exits at once (code 130).

use std::sync::atomic::{AtomicBool, Ordering};

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Installs the SIGINT handler (once per process).
pub fn install() -> Result<(), ctrlc::Error> {
    ctrlc::set_handler(|| {
        if INTERRUPTED.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
    })
}

/// True once Ctrl-C was pressed: workers stop taking new work.
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::Relaxed)
}

/// The reason written into an incomplete result.
pub const REASON: &str = "interrupted by Ctrl-C (SIGINT): the result holds what was found so far";
