//! Ctrl-C (SIGINT) and SIGTERM during `mpm run` (README §What a run
//! writes): the first signal asks the run to stop after its current step
//! ([`mpm_io::RunOptions::stop`]), which then writes a last snapshot,
//! `summary.json` and the figures; a second one ends the process at once,
//! after removing the temporary files in flight
//! ([`mpm_io::output::atomic::abandon_temporaries`]) and the folder's lock
//! file, so that not even a write it cuts off leaves a file behind. The exit status is then
//! 128 + the signal's number (130 for SIGINT, 143 for SIGTERM), as a shell
//! reports a process the signal ended.
//!
//! signal-hook's iterator runs our reaction on a thread of its own rather
//! than inside the signal handler, where taking a lock and removing files
//! would not be allowed, and it says which signal came (ctrlc's handler
//! does not), for the exit status.

use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};
use std::sync::Arc;

use anyhow::Result;

/// The stop flag the signals set, and the signal that set it.
pub struct Interrupt {
    stop: Arc<AtomicBool>,
    signal: Arc<AtomicI32>,
}

impl Interrupt {
    /// Catch SIGINT and SIGTERM from now on (on Unix; elsewhere the flag
    /// is never set and the system's default stands).
    pub fn install() -> Result<Interrupt> {
        let stop = Arc::new(AtomicBool::new(false));
        let signal = Arc::new(AtomicI32::new(0));
        #[cfg(unix)]
        {
            use anyhow::Context;
            use signal_hook::consts::{SIGINT, SIGTERM};
            let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM])
                .context("cannot catch SIGINT and SIGTERM")?;
            let (stop, signal) = (stop.clone(), signal.clone());
            std::thread::spawn(move || {
                for sig in signals.forever() {
                    if stop.swap(true, Ordering::SeqCst) {
                        eprintln!("\ninterrupted again: stopping at once");
                        mpm_io::output::atomic::abandon_temporaries();
                        mpm_io::output::folder::abandon_locks();
                        std::process::exit(128 + sig);
                    }
                    signal.store(sig, Ordering::SeqCst);
                    eprintln!(
                        "\ninterrupted: finishing the step, then writing a last snapshot, \
                         summary.json and the figures (interrupt again to stop at once)"
                    );
                }
            });
        }
        Ok(Interrupt { stop, signal })
    }

    /// The flag for [`mpm_io::RunOptions::stop`].
    pub fn flag(&self) -> &AtomicBool {
        &self.stop
    }

    /// 128 + the number of the signal that came (1 if none did).
    pub fn exit_code(&self) -> ExitCode {
        match self.signal.load(Ordering::SeqCst) {
            0 => ExitCode::FAILURE,
            sig => ExitCode::from(u8::try_from(128 + sig).unwrap_or(1)),
        }
    }
}
