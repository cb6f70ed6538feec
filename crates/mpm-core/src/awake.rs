//! Keeping the pool's other threads awake for the length of a step.
//!
//! A step is a dozen parallel loops of 50–500 µs each, with short serial
//! stretches between them (the grid update of a few thousand nodes, the
//! sums of the scatter's partial grids, the sinks). A rayon worker that
//! finds no work for a few tens of microseconds goes to sleep, and waking
//! it costs about 30 µs on this project's 2-core VM (measured: a parallel
//! region after a 20 µs serial stretch took 99 µs for 50 µs of work a
//! thread, 56 µs without the stretch). Worse, the scatters split their
//! particles into one fixed chunk per thread: when the other worker is
//! asleep, the thread that runs the step does both chunks itself.
//!
//! [`run`] gives every other thread of the pool a job that keeps stealing
//! the step's work (`rayon::yield_now`) until the step is done, so no
//! worker sleeps inside a step. Between steps (output, observers) nothing
//! spins.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Steps running [`run`] now, in any pool of this process. Two
/// simulations stepping at once (the test harness runs tests on several
/// threads) must not both keep the workers spinning: each worker would
/// spin inside the other's job, and a silo test that takes 84 s ran for
/// over 10 minutes. Only the first step in keeps them awake; the others
/// run as plain scopes.
static ACTIVE: AtomicUsize = AtomicUsize::new(0);

/// Whether [`run`] keeps the workers awake at all: off unless a program
/// that steps one simulation at a time asks for it ([`keep_awake`]; the
/// `mpm` binary does). Tests step several simulations on the harness's
/// threads at once, where spinning workers slowed a test from 84 s to
/// over 10 minutes in a clean-checkout CI run, even with [`ACTIVE`].
static ENABLED: AtomicBool = AtomicBool::new(false);

/// Keep the pool's workers awake for the length of each step, from now
/// on (module docs). Results do not change (bit-identical); only time.
pub fn keep_awake() {
    ENABLED.store(true, Ordering::Release);
}

/// Idle polls between two yields to the operating system: a spinning
/// worker lets another process have its core now and then.
const POLLS_PER_OS_YIELD: u32 = 256;

/// Run `f` on a thread of the current rayon pool (this one, if it is
/// already a worker), with every other thread of the pool polling for
/// work until `f` returns.
pub(crate) fn run<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    if rayon::current_num_threads() == 1 || !ENABLED.load(Ordering::Acquire) {
        return rayon::scope(|_| f());
    }
    struct Leave;
    impl Drop for Leave {
        fn drop(&mut self) {
            ACTIVE.fetch_sub(1, Ordering::AcqRel);
        }
    }
    let first = ACTIVE.fetch_add(1, Ordering::AcqRel) == 0;
    let _leave = Leave;
    if !first {
        return rayon::scope(|_| f());
    }
    let done = AtomicBool::new(false);
    rayon::scope(|s| {
        let me = rayon::current_thread_index();
        let done = &done;
        s.spawn_broadcast(move |_, ctx| {
            if Some(ctx.index()) == me {
                return;
            }
            let mut idle = 0;
            while !done.load(Ordering::Acquire) {
                if rayon::yield_now() == Some(rayon::Yield::Executed) {
                    idle = 0;
                } else {
                    idle += 1;
                    if idle % POLLS_PER_OS_YIELD == 0 {
                        std::thread::yield_now();
                    } else {
                        std::hint::spin_loop();
                    }
                }
            }
        });
        let result = f();
        done.store(true, Ordering::Release);
        result
    })
}
