//! Scenario errors: each names the file and, where it can, the line and
//! column, and says what was expected.

use std::fmt;
use std::path::PathBuf;

/// A position in a scenario file (1-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location {
    pub line: usize,
    pub col: usize,
}

/// A scenario that cannot run, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioError {
    pub file: PathBuf,
    pub location: Option<Location>,
    pub message: String,
}

impl ScenarioError {
    pub fn new(
        file: impl Into<PathBuf>,
        location: Option<Location>,
        message: impl Into<String>,
    ) -> Self {
        ScenarioError {
            file: file.into(),
            location,
            message: message.into(),
        }
    }
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.location {
            Some(l) => write!(
                f,
                "{}:{}:{}: {}",
                self.file.display(),
                l.line,
                l.col,
                self.message
            ),
            None => write!(f, "{}: {}", self.file.display(), self.message),
        }
    }
}

impl std::error::Error for ScenarioError {}

/// The 1-based line and column of byte `offset` in `text`.
pub fn location_of(text: &str, offset: usize) -> Location {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before
        .rfind('\n')
        .map_or(before.chars().count(), |i| before[i + 1..].chars().count())
        + 1;
    Location { line, col }
}

/// Shift a position reported inside a fragment that starts at `start` in
/// the whole text.
pub fn shift(start: Location, inner: ron::error::Position) -> Location {
    if inner.line <= 1 {
        Location {
            line: start.line,
            col: start.col + inner.col.saturating_sub(1),
        }
    } else {
        Location {
            line: start.line + inner.line - 1,
            col: inner.col,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locations_are_one_based() {
        let t = "ab\ncd";
        assert_eq!(location_of(t, 0), Location { line: 1, col: 1 });
        assert_eq!(location_of(t, 4), Location { line: 2, col: 2 });
    }
}
