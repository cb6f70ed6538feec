//! A scenario's text to its [`Scenario`].

use std::path::Path;

use crate::error::{ErrorKind, Location, ScenarioError};
use crate::scenario::Scenario;

/// Parse a scenario's text. Errors carry the line and column.
pub fn parse<'a>(text: &'a str, file: &Path) -> Result<Scenario<'a>, ScenarioError> {
    if text.starts_with('\u{feff}') {
        return Err(ScenarioError::new(
            file,
            Some(Location { line: 1, col: 1 }),
            "the text begins with a byte-order mark (U+FEFF): remove it (a file read with \
             mpm_io::read_text has it skipped)",
        )
        .of_kind(ErrorKind::Read));
    }
    ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str::<Scenario>(text)
        .map_err(|e| {
            let (at, message) = crate::parse_error::reword(text, &e);
            ScenarioError::new(
                file,
                Some(Location {
                    line: at.line,
                    col: at.col,
                }),
                message,
            )
            .of_kind(ErrorKind::Syntax)
            .from_source(e)
        })
}
