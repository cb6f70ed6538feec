//! The explicit MPM step.
