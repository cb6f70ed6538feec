//! What a scenario will cost, before it runs: the checks that refuse a
//! mesh or a fill too large for the machine before anything is allocated
//! ([`preflight()`], [`fits_in_memory`]), and `mpm check`'s estimate of the
//! run from a few of its steps timed on this machine ([`estimate()`]).
//!
//! The memory figures are measured, not derived: peak resident sizes of
//! runs of this code (`/usr/bin/time -v`, 2 threads), divided by their
//! particle and triangle counts ([`memory`]).

pub mod estimate;
pub mod memory;
pub mod preflight;

pub use estimate::{estimate, CostError, Estimate};
pub use memory::{available_memory, bytes, peak_memory};
pub use preflight::{fits_in_memory, preflight, Limits};
