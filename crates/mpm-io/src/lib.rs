//! Scenarios and output.
