//! What can go wrong redrawing a run's figures.

use crate::output::OutputError;

/// What can go wrong redrawing a run's figures.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// Reading an input file, or drawing or writing a PNG, failed (the
    /// error names the file).
    #[error(transparent)]
    Output(#[from] OutputError),
}
