//! Ctrl-C: the first SIGINT asks the run to stop and write what it has found
//! so far (marked `"complete": false`). Another within [`GRACE`] of the
//! first changes nothing (a terminal, `timeout -s INT` and `kill -INT -PGID`
//! deliver one press to the process and to its group: two signals at
//! once); a later one aborts at once (code 130), removing the temporary
//! files being written, so nothing is left behind.

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

static INTERRUPTED: AtomicBool = AtomicBool::new(false);
static FIRST: Mutex<Option<Instant>> = Mutex::new(None);

/// A second SIGINT this soon after the first is the same press.
pub const GRACE: Duration = Duration::from_secs(2);

/// Installs the SIGINT handler (once per process).
pub fn install() -> Result<(), ctrlc::Error> {
    ctrlc::set_handler(|| {
        let mut first = FIRST.lock().unwrap_or_else(|p| p.into_inner());
        match *first {
            None => {
                *first = Some(Instant::now());
                INTERRUPTED.store(true, Ordering::SeqCst);
            }
            Some(t) if t.elapsed() < GRACE => {}
            Some(_) => {
                eprintln!("interrupted again: aborted (its temporary files removed)");
                crate::output::remove_temporary_files_and_exit(130);
            }
        }
    })
}

/// True once Ctrl-C was pressed: workers stop taking new work.
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::Relaxed)
}

/// The reason written into an incomplete result.
pub const REASON: &str = "interrupted by Ctrl-C (SIGINT): the result holds what was found so far";
