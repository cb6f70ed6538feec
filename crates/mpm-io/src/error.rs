//! Scenario errors: each names the file and, where it can, the line and
//! column, and says what was expected.

use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::locate::{locate, Key, KeyPath};

/// A position in a scenario file (1-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location {
    pub line: usize,
    pub col: usize,
}

/// A scenario that cannot run, and why: where (`file`, `location`), what
/// kind of error ([`ErrorKind`], for a caller to match on), the sentence
/// (`message`, for a person), and the error it comes from if any (a law's
/// refusal: [`std::error::Error::source`]).
#[derive(Debug, Clone)]
pub struct ScenarioError {
    pub file: PathBuf,
    pub location: Option<Location>,
    pub message: String,
    /// What kind of error it is.
    pub kind: ErrorKind,
    /// The error it comes from (a law's [`LawError`](crate::LawError)).
    pub source: Option<Arc<dyn std::error::Error + Send + Sync>>,
}

/// What kind of error a [`ScenarioError`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The file cannot be read, or is not UTF-8 text.
    Read,
    /// The text is not a scenario: RON syntax, a field unknown or missing,
    /// a value of the wrong type.
    Syntax,
    /// A law name the registries do not know.
    UnknownLaw,
    /// A law's parameters do not parse or are refused (the law's error is
    /// the [`ScenarioError::source`]).
    LawParameters,
    /// A value of this part of the scenario refused: unphysical, out of
    /// range, inconsistent with another, or geometry that does not fit.
    Invalid(Part),
    /// The run would not fit: a mesh or fill over the limits a run is
    /// refused beyond (`--max-cells`, memory).
    TooLarge,
}

/// The part of a scenario an [`ErrorKind::Invalid`] is about: the
/// top-level field it is written under.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Part {
    /// `kinematics`, `gravity`, or the scenario as a whole.
    Scenario,
    /// `mesh`.
    Mesh,
    /// `silo`.
    Silo,
    /// `materials`.
    Materials,
    /// `bodies`.
    Bodies,
    /// `boundaries`.
    Boundaries,
    /// `tractions`.
    Tractions,
    /// `walls`.
    Walls,
    /// `partitions`.
    Partitions,
    /// `outlet`.
    Outlet,
    /// `sources`.
    Sources,
    /// `solver`.
    Solver,
    /// `time`.
    Time,
    /// `output`, `reference`.
    Output,
    /// A saved particle state solved in place of the fills (`mpm init
    /// --from`).
    SavedState,
}

impl Part {
    /// The part a key path is under: its first field.
    pub fn of(path: &KeyPath) -> Part {
        match path.keys().first() {
            Some(Key::Field(name)) => match *name {
                "mesh" => Part::Mesh,
                "silo" => Part::Silo,
                "materials" => Part::Materials,
                "bodies" => Part::Bodies,
                "boundaries" => Part::Boundaries,
                "tractions" => Part::Tractions,
                "walls" => Part::Walls,
                "partitions" => Part::Partitions,
                "outlet" => Part::Outlet,
                "sources" => Part::Sources,
                "solver" => Part::Solver,
                "time" => Part::Time,
                "output" | "reference" => Part::Output,
                _ => Part::Scenario,
            },
            _ => Part::Scenario,
        }
    }
}

impl ScenarioError {
    /// An error of kind `Invalid(Part::Scenario)` (set another with
    /// [`ScenarioError::of_kind`]).
    pub fn new(
        file: impl Into<PathBuf>,
        location: Option<Location>,
        message: impl Into<String>,
    ) -> Self {
        ScenarioError {
            file: file.into(),
            location,
            message: message.into(),
            kind: ErrorKind::Invalid(Part::Scenario),
            source: None,
        }
    }

    /// The same error of kind `kind`.
    pub fn of_kind(self, kind: ErrorKind) -> Self {
        ScenarioError { kind, ..self }
    }

    /// The same error, coming from `source`.
    pub fn from_source(self, source: impl std::error::Error + Send + Sync + 'static) -> Self {
        ScenarioError {
            source: Some(Arc::new(source)),
            ..self
        }
    }
}

/// Two errors are the same if they say the same of the same place and
/// are of the same kind (their sources are not compared).
impl PartialEq for ScenarioError {
    fn eq(&self, other: &Self) -> bool {
        (&self.file, self.location, &self.message, self.kind)
            == (&other.file, other.location, &other.message, other.kind)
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

impl std::error::Error for ScenarioError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.source
            .as_deref()
            .map(|e| e as &(dyn std::error::Error + 'static))
    }
}

/// A refusal made while building a scenario, before it has a place in the
/// file: the key path of what is wrong and the sentence, or an error that
/// already has its place (a law's, from [`crate::registry::resolve`]).
/// [`BuildError::place`] turns it into a [`ScenarioError`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BuildError {
    #[error("{message}")]
    At { path: KeyPath, message: String },
    #[error(transparent)]
    Placed(#[from] ScenarioError),
}

impl BuildError {
    /// `message` about the value at `path`.
    pub fn at(path: KeyPath, message: impl Into<String>) -> Self {
        BuildError::At {
            path,
            message: message.into(),
        }
    }

    /// The same error, its sentence after `prefix: ` (what it is about).
    pub fn about(self, prefix: impl fmt::Display) -> Self {
        match self {
            BuildError::At { path, message } => BuildError::At {
                path,
                message: format!("{prefix}: {message}"),
            },
            BuildError::Placed(mut e) => {
                e.message = format!("{prefix}: {}", e.message);
                BuildError::Placed(e)
            }
        }
    }

    /// The error in `file`, whose text is `text`: at the value of its path,
    /// or of the nearest ancestor written there ([`locate`]).
    pub fn place(self, text: &str, file: &Path) -> ScenarioError {
        match self {
            BuildError::At { path, message } => ScenarioError::new(
                file,
                locate(text, path.keys()).map(|f| location_of(text, f.offset)),
                tidy_numbers(&message),
            )
            .of_kind(ErrorKind::Invalid(Part::of(&path))),
            BuildError::Placed(mut e) => {
                e.message = tidy_numbers(&e.message);
                e
            }
        }
    }
}

/// `message` with every decimal number of more than 17 digits (what `{}`
/// makes of `1e300` or `1e-300`) written with an exponent.
pub fn tidy_numbers(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    let mut rest = message;
    while let Some(start) = rest.find(|c: char| c.is_ascii_digit()) {
        let len = rest[start..]
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap_or(rest.len() - start);
        let number = &rest[start..start + len];
        let digits = number.chars().filter(char::is_ascii_digit).count();
        let after_name = rest[..start]
            .chars()
            .next_back()
            .is_some_and(|c| c.is_alphanumeric() || c == '_');
        out.push_str(&rest[..start]);
        match number.parse::<f64>() {
            Ok(x) if digits > 17 && !after_name => out.push_str(&format!("{x:e}")),
            _ => out.push_str(number),
        }
        rest = &rest[start + len..];
    }
    out.push_str(rest);
    out
}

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
    fn long_numbers_get_an_exponent() {
        let huge = format!("got {} m, {} s", 1e300, -1e-300);
        assert_eq!(tidy_numbers(&huge), "got 1e300 m, -1e-300 s");
        let plain = "walls[12] `w2`: (0.5, 1.25) and 0.1234567890123456";
        assert_eq!(tidy_numbers(plain), plain);
    }

    #[test]
    fn locations_are_one_based() {
        let t = "ab\ncd";
        assert_eq!(location_of(t, 0), Location { line: 1, col: 1 });
        assert_eq!(location_of(t, 4), Location { line: 2, col: 2 });
    }
}
