//! A STREAM-like memory bandwidth for `mpm bench` (McCalpin's copy and
//! triad): three f64 arrays of 64 MiB each (`--stream-mib`), larger than most caches,
//! swept in one contiguous chunk per thread. The bytes counted are those
//! read plus those written (copy `c = a`: 16 per element; triad
//! `a = b + s c`: 24), as STREAM counts them (the write-allocate reads of
//! the stored lines are not counted).

use std::hint::black_box;

use anyhow::Result;
use rayon::prelude::*;
use serde_json::{json, Value};

use crate::bench::{Clock, Timed};

/// The size of each array unless `--stream-mib` says otherwise.
pub const DEFAULT_MIB: usize = 64;
/// Sweeps per timed measurement.
const SWEEPS: usize = 4;

/// One kernel at one thread count.
pub struct Bandwidth {
    pub kernel: &'static str,
    pub threads: usize,
    pub array_bytes: usize,
    pub bytes_per_sweep: usize,
    pub gb_per_s: f64,
    pub baseline_gb_per_s: f64,
    /// Process CPU seconds per wall second over the timed sweeps.
    pub cores_busy: Option<f64>,
}

impl Bandwidth {
    pub fn json(&self) -> Value {
        json!({
            "kernel": self.kernel,
            "threads": self.threads,
            "array_bytes": self.array_bytes,
            "bytes_per_sweep": self.bytes_per_sweep,
            "sweeps": SWEEPS,
            "gb_per_s": self.gb_per_s,
            "baseline_gb_per_s": self.baseline_gb_per_s,
            "speedup": self.gb_per_s / self.baseline_gb_per_s,
            "cores_busy": self.cores_busy,
        })
    }
}

/// One contiguous chunk per thread of the current pool.
fn chunk(len: usize) -> usize {
    len.div_ceil(rayon::current_num_threads()).max(1)
}

/// `c = a`, written as a loop (the compiler may still make it a `memcpy`).
fn copy(c: &mut [f64], a: &[f64]) {
    let n = chunk(c.len());
    c.par_chunks_mut(n)
        .zip(a.par_chunks(n))
        .for_each(|(c, a)| c.iter_mut().zip(a).for_each(|(x, y)| *x = *y));
}

/// `a = b + s c`.
fn triad(a: &mut [f64], b: &[f64], c: &[f64], s: f64) {
    let n = chunk(a.len());
    a.par_chunks_mut(n)
        .zip(b.par_chunks(n).zip(c.par_chunks(n)))
        .for_each(|(a, (b, c))| {
            for ((x, y), z) in a.iter_mut().zip(b).zip(c) {
                *x = y + s * z;
            }
        });
}

/// Copy and triad at each pool's thread count, `rounds` rounds alternating
/// the pools; each figure is the median over the rounds of
/// `bytes × SWEEPS / time`, in GB/s (10⁹ bytes).
pub fn run(pools: &[rayon::ThreadPool], rounds: usize, mib: usize) -> Result<Vec<Bandwidth>> {
    eprintln!("STREAM: 3 arrays of {mib} MiB…");
    const LEN_PER_MIB: usize = (1 << 20) / std::mem::size_of::<f64>();
    let len = mib.max(1) * LEN_PER_MIB;
    let mut a = vec![1.0f64; len];
    let mut b = vec![2.0f64; len];
    let mut c = vec![0.0f64; len];
    let s = 3.0;
    // rates[kernel][pool][round]
    let mut rates = vec![vec![Vec::new(); pools.len()]; 2];
    // [kernel][pool]
    let mut busy = vec![vec![Timed::default(); pools.len()]; 2];
    for _ in 0..rounds {
        for (t, pool) in pools.iter().enumerate() {
            pool.install(|| {
                // Touch the arrays from these threads once, untimed.
                copy(&mut c, &a);
                let clock = Clock::start();
                for _ in 0..SWEEPS {
                    copy(&mut c, &a);
                    black_box(&mut c);
                }
                let time = clock.stop();
                busy[0][t].add(time);
                rates[0][t].push((16 * len * SWEEPS) as f64 / time.0 / 1e9);
                let clock = Clock::start();
                for _ in 0..SWEEPS {
                    triad(&mut a, &b, &c, s);
                    black_box(&mut a);
                }
                let time = clock.stop();
                busy[1][t].add(time);
                rates[1][t].push((24 * len * SWEEPS) as f64 / time.0 / 1e9);
            });
        }
        // Keep the values bounded (a = 2 + 3a would overflow after many
        // rounds, and denormals or infinities could change the timing).
        a.fill(1.0);
        black_box(&mut b);
    }
    let mut out = Vec::new();
    for (k, (kernel, bytes)) in [("copy", 16 * len), ("triad", 24 * len)]
        .into_iter()
        .enumerate()
    {
        let baseline = crate::bench::median(&rates[k][0]);
        for (t, pool) in pools.iter().enumerate() {
            out.push(Bandwidth {
                kernel,
                threads: pool.current_num_threads(),
                array_bytes: 8 * len,
                bytes_per_sweep: bytes,
                gb_per_s: crate::bench::median(&rates[k][t]),
                baseline_gb_per_s: baseline,
                cores_busy: busy[k][t].cores_busy(),
            });
        }
    }
    Ok(out)
}
