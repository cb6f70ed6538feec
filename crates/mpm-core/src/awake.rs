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
/// work until `f` returns (after [`keep_awake`]; else a plain scope). Each
/// step runs in it; a bench of one phase can too
/// (`mpm_core::with_workers_awake`).
pub fn run<R: Send>(f: impl FnOnce() -> R + Send) -> R {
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
    with_pollers(f)
}

/// [`run`] without its checks: `f` on this pool, the pool's other threads
/// polling until it returns.
fn with_pollers<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    let done = AtomicBool::new(false);
    let started = AtomicUsize::new(0);
    rayon::scope(|s| {
        // Counted here, in the pool the scope runs in.
        let others = rayon::current_num_threads() - 1;
        let me = rayon::current_thread_index();
        let (done, started) = (&done, &started);
        s.spawn_broadcast(move |_, ctx| {
            if Some(ctx.index()) == me {
                return;
            }
            started.fetch_add(1, Ordering::AcqRel);
            let mut idle = 0;
            while !done.load(Ordering::Acquire) {
                if rayon::yield_now() == Some(rayon::Yield::Executed) {
                    idle = 0;
                } else {
                    idle += 1;
                    pause(idle);
                }
            }
        });
        // Every poller must be at the bottom of its thread's stack before
        // the step posts work. A worker that stole a piece of the step
        // first would, waiting inside that piece for a nested join, pick
        // up its poller there (rayon looks at a worker's broadcast queue
        // whenever it waits), and the poller, spinning until the step is
        // done, would sit on top of the piece the step waits for: a
        // deadlock (`tests::no_deadlock_when_a_worker_steals_first`).
        let mut idle = 0;
        while started.load(Ordering::Acquire) < others {
            idle += 1;
            pause(idle);
        }
        let result = f();
        done.store(true, Ordering::Release);
        result
    })
}

/// One idle poll's pause: a spin, and every [`POLLS_PER_OS_YIELD`]th a
/// yield to the operating system.
fn pause(idle: u32) {
    if idle.is_multiple_of(POLLS_PER_OS_YIELD) {
        std::thread::yield_now();
    } else {
        std::hint::spin_loop();
    }
}

#[cfg(test)]
mod tests {
    use rayon::prelude::*;
    use std::sync::mpsc;
    use std::time::Duration;

    /// Steps of a nested parallel reduction (rayon's `max` is a tree of
    /// joins, like the time step's `max_signal_speed`) with the pollers
    /// on, in a two-thread pool. Without the wait for the pollers to
    /// start, this hung within the first 10 000–40 000 of them in each
    /// of four runs (as two-thread filling runs did at t = 5.2 s, 6.7 s
    /// and after 25 s); with it, 100 000 take about 2.5 s.
    #[test]
    fn no_deadlock_when_a_worker_steals_first() {
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(2)
                .build()
                .unwrap();
            for k in 0..100_000u64 {
                let step = || {
                    (0..2048usize)
                        .into_par_iter()
                        .with_min_len(16)
                        .map(|i| i as u64 ^ k)
                        .max()
                };
                let max = pool.install(|| super::with_pollers(step));
                assert_eq!(max, (0..2048u64).map(|i| i ^ k).max());
            }
            tx.send(()).unwrap();
        });
        // A hang leaves the pool's threads behind; the test fails anyway.
        rx.recv_timeout(Duration::from_secs(120))
            .expect("the steps stopped: deadlock");
    }
}
