//! RON's parse errors in a scenario's words where RON's own are misleading
//! (docs/architecture.md, "Errors"): a number with a fraction or an
//! exponent, or a negative one, where an integer belongs (`cells: (4.5,
//! 44)`) reads to RON as an integer followed by something unexpected
//! ("Expected comma"); here it says that an integer was expected, at the
//! number.

use ron::error::{Error, Position, SpannedError};

use crate::error::location_of;

/// The message and position of `e`, raised parsing `text` (positions
/// within `text`).
pub fn reword(text: &str, e: &SpannedError) -> (Position, String) {
    match integer_expected(text, e) {
        Some(found) => found,
        None => (e.span.start, e.code.to_string()),
    }
}

/// The byte offset of a 1-based line and column (in characters) of
/// `text`, if it lies in it.
fn offset_of(text: &str, p: Position) -> Option<usize> {
    let line_start = if p.line <= 1 {
        0
    } else {
        text.match_indices('\n').nth(p.line - 2)?.0 + 1
    };
    let line = &text[line_start..];
    let col = p.col.max(1) - 1;
    line.char_indices()
        .map(|(i, _)| i)
        .chain(std::iter::once(line.len()))
        .nth(col)
        .map(|i| line_start + i)
}

fn in_number(c: char) -> bool {
    c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '+' | '-')
}

/// A number RON stopped reading as an integer: where it starts and a
/// sentence, for the codes RON gives when an integer field meets `4.5`,
/// `2e1` or `-4`.
fn integer_expected(text: &str, e: &SpannedError) -> Option<(Position, String)> {
    let at = offset_of(text, e.span.start)?;
    let (before, after) = text.split_at(at);
    let next = after.chars().next();
    let reading_digits = before
        .chars()
        .next_back()
        .is_some_and(|c| c.is_ascii_digit());
    let applies = match e.code {
        Error::IntegerOutOfBounds | Error::InvalidIntegerDigit { .. } => true,
        // The integer's digits were read and a fraction or exponent is
        // left over.
        Error::ExpectedComma | Error::ExpectedStructLikeEnd | Error::ExpectedArrayEnd => {
            reading_digits && matches!(next, Some('.' | 'e' | 'E'))
        }
        _ => false,
    };
    if !applies {
        return None;
    }
    let start = before
        .char_indices()
        .rev()
        .take_while(|&(_, c)| in_number(c))
        .last()
        .map_or(at, |(i, _)| i);
    let end = at + after.find(|c: char| !in_number(c)).unwrap_or(after.len());
    let found = &text[start..end];
    let value: f64 = found.replace('_', "").parse().ok()?;
    let message = if value < 0.0 {
        format!("expected an integer ≥ 0 here, found `{found}`: a count cannot be negative")
    } else if value.fract() == 0.0 && !found.contains(['.', 'e', 'E']) {
        format!("the integer `{found}` is too large here")
    } else {
        format!(
            "expected an integer here (a whole number such as 4), found `{found}`: \
             write it without a fraction or an exponent"
        )
    };
    let l = location_of(text, start);
    Some((
        Position {
            line: l.line,
            col: l.col,
        },
        message,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error(text: &str) -> (Position, String) {
        #[derive(Debug, serde::Deserialize)]
        #[allow(dead_code)]
        struct Cells {
            cells: (usize, usize),
            size: f64,
        }
        let e = ron::from_str::<Cells>(text).unwrap_err();
        reword(text, &e)
    }

    #[test]
    fn a_fraction_in_an_integer_is_named_at_the_number() {
        let (p, m) = error("(size: 1.5,\n cells: (4.5, 44))");
        assert_eq!((p.line, p.col), (2, 10));
        assert!(
            m.starts_with("expected an integer here") && m.contains("`4.5`"),
            "{m}"
        );
        let (p, m) = error("(size: 1.5, cells: (4, 1e3))");
        assert_eq!((p.line, p.col), (1, 24));
        assert!(m.contains("`1e3`"), "{m}");
        let (_, m) = error("(size: 1.5, cells: (-4, 44))");
        assert!(m.contains("≥ 0") && m.contains("`-4`"), "{m}");
    }

    #[test]
    fn other_errors_keep_ron_s_words() {
        let (p, m) = error("(size: 1.5 cells: (4, 44))");
        assert_eq!(m, "Expected comma");
        assert_eq!((p.line, p.col), (1, 12));
        // A float field with a fraction is fine; a bad one keeps its words.
        let (_, m) = error("(size: 1.5.2, cells: (4, 44))");
        assert!(!m.contains("integer"), "{m}");
    }
}
