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
//!
//! `mpm study` passes every signal on to its runs in flight
//! ([`forward_to`], issue 34 item 4), each started in a process group of
//! its own so that a Ctrl-C at the terminal reaches it once, through the
//! study: the first lets each finish its step and write its last
//! snapshot while the study waits for them, the second ends them at once.

use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

use anyhow::Result;

/// The processes the signals are passed on to, and the last signal that
/// came (passed on to a process registered after it, too).
struct Forward {
    pids: Vec<u32>,
    signal: Option<i32>,
}

static FORWARD: Mutex<Forward> = Mutex::new(Forward {
    pids: Vec::new(),
    signal: None,
});

fn forward() -> MutexGuard<'static, Forward> {
    FORWARD.lock().unwrap_or_else(|e| e.into_inner())
}

/// Send signal `sig` to process `pid`.
#[cfg(unix)]
fn send(pid: u32, sig: i32) {
    if let Ok(pid) = libc::pid_t::try_from(pid) {
        // SAFETY: kill(2) takes two integers and touches no memory of ours;
        // a process that has ended already is an error it returns.
        unsafe {
            libc::kill(pid, sig);
        }
    }
}

/// While held, the signals this process catches are passed on to a child.
pub struct Forwarding(u32);

/// Pass the signals this process catches on to process `pid` (a child
/// `mpm run`) until the returned guard is dropped; a signal that came
/// before is passed on at once.
pub fn forward_to(pid: u32) -> Forwarding {
    let mut f = forward();
    f.pids.push(pid);
    #[cfg(unix)]
    if let Some(sig) = f.signal {
        send(pid, sig);
    }
    Forwarding(pid)
}

impl Drop for Forwarding {
    fn drop(&mut self) {
        forward().pids.retain(|&p| p != self.0);
    }
}

/// What the first signal does, for its message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// `mpm run`: finish the step and write what is left.
    Run,
    /// `mpm study`: pass it on to the runs in flight and wait for them.
    Study,
    /// `mpm check`: end at once, removing the estimate's scratch folder.
    Check,
}

/// The stop flag the signals set, and the signal that set it.
pub struct Interrupt {
    stop: Arc<AtomicBool>,
    signal: Arc<AtomicI32>,
}

impl Interrupt {
    /// Catch SIGINT and SIGTERM from now on (on Unix; elsewhere the flag
    /// is never set and the system's default stands), for a process of
    /// `role`.
    pub fn install(role: Role) -> Result<Interrupt> {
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
                    {
                        let mut f = forward();
                        f.signal = Some(sig);
                        for &pid in &f.pids {
                            send(pid, sig);
                        }
                    }
                    if role == Role::Check {
                        // The main thread, whose writes now fail, exits
                        // with the signal's status too (main.rs).
                        signal.store(sig, Ordering::SeqCst);
                        stop.store(true, Ordering::SeqCst);
                        eprintln!("\ninterrupted: removing the estimate's scratch folder");
                        // No file written from now on, then the folder.
                        mpm_io::output::atomic::abandon_temporaries();
                        mpm_io::cost::estimate::abandon_scratch();
                        std::process::exit(128 + sig);
                    }
                    if stop.swap(true, Ordering::SeqCst) {
                        eprintln!("\ninterrupted again: stopping at once");
                        mpm_io::output::atomic::abandon_temporaries();
                        mpm_io::output::folder::abandon_locks();
                        std::process::exit(128 + sig);
                    }
                    signal.store(sig, Ordering::SeqCst);
                    match role {
                        Role::Run => eprintln!(
                            "\ninterrupted: finishing the step, then writing a last snapshot, \
                             summary.json and the figures (interrupt again to stop at once)"
                        ),
                        Role::Check => {}
                        Role::Study => eprintln!(
                            "\ninterrupted: passed on to the runs in flight, which finish their \
                             step and write a last snapshot; no other run starts (interrupt \
                             again to stop them at once)"
                        ),
                    }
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
