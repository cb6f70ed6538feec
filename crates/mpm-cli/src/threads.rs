//! `--threads N`: the size of rayon's global pool. `0` means all cores;
//! more than the cores is capped at their number with a warning, because
//! the scatters run over one partial grid per thread (docs/architecture.md
//! §Determinism), so surplus threads only add grids to sum: 1000 threads
//! made a run some 200 times slower.

use anyhow::{Context, Result};

/// The cores this process may use.
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// The thread count `--threads requested` gives on `cores` cores, and the
/// warning to print if it was capped.
pub fn choose(requested: usize, cores: usize) -> (usize, Option<String>) {
    match requested {
        0 => (cores, None),
        n if n > cores => (
            cores,
            Some(format!(
                "--threads {n} is more than the {cores} cores of this machine: using {cores} \
                 (surplus threads only slow the run down)"
            )),
        ),
        n => (n, None),
    }
}

/// Set up the global pool for `--threads requested`; returns the thread
/// count. Without `--threads` rayon's default stands (all cores, or
/// `RAYON_NUM_THREADS`).
pub fn setup(requested: Option<usize>) -> Result<usize> {
    let Some(requested) = requested else {
        return Ok(rayon::current_num_threads());
    };
    let (n, warning) = choose(requested, cores());
    if let Some(w) = warning {
        eprintln!("warning: {w}");
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build_global()
        .context("cannot set up the thread pool")?;
    Ok(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_is_all_cores_and_too_many_are_capped() {
        assert_eq!(choose(0, 8), (8, None));
        assert_eq!(choose(3, 8), (3, None));
        let (n, w) = choose(1000, 8);
        assert_eq!(n, 8);
        assert!(w.unwrap().contains("more than the 8 cores"));
    }
}
