//! Finding where a key path is written in a scenario's text, so that a
//! refusal made while building (after the text has parsed) can name its
//! line and column (docs/scenarios.md).
//!
//! A small scanner over RON: it skips white space, `//` and (nested)
//! `/* */` comments, strings (with escapes), raw and byte strings and
//! character literals, `#![enable(…)]` attributes, and follows `( [ {`
//! nesting. Inside a group an entry is a named field (`key: value`) or a
//! positional one (of a list or tuple); a value may carry a struct or
//! variant name before its group (`Scenario(…)`, `Inflow(…)`), and a
//! `Some(…)` is looked through. A path that is not all written (a defaulted
//! field, an entry a silo generates) is found as far as it goes.

use std::fmt;

/// One step of a [`KeyPath`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Key {
    /// The named field `name: value` of a struct or struct-like variant.
    Field(&'static str),
    /// The entry at this 0-based position in a list or tuple.
    Index(usize),
}

impl From<&'static str> for Key {
    fn from(name: &'static str) -> Self {
        Key::Field(name)
    }
}

impl From<usize> for Key {
    fn from(k: usize) -> Self {
        Key::Index(k)
    }
}

/// The keys that lead from the top of a scenario to a value:
/// `solver.density_floor`, `boundaries[2]`, `sources[0].region`.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct KeyPath(Vec<Key>);

impl KeyPath {
    /// The path of the whole scenario.
    pub fn root() -> Self {
        KeyPath(Vec::new())
    }

    pub fn new(keys: impl IntoIterator<Item = Key>) -> Self {
        KeyPath(keys.into_iter().collect())
    }

    pub fn keys(&self) -> &[Key] {
        &self.0
    }

    /// The path one key further down.
    pub fn join(&self, key: impl Into<Key>) -> Self {
        let mut keys = self.0.clone();
        keys.push(key.into());
        KeyPath(keys)
    }
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, k) in self.0.iter().enumerate() {
            match k {
                Key::Field(name) if i == 0 => write!(f, "{name}")?,
                Key::Field(name) => write!(f, ".{name}")?,
                Key::Index(k) => write!(f, "[{k}]")?,
            }
        }
        Ok(())
    }
}

/// `key_path!["sources", k, "region"]`: a [`KeyPath`] of field names
/// (`&'static str`) and positions (`usize`).
#[macro_export]
macro_rules! key_path {
    ($($key:expr),* $(,)?) => {
        $crate::locate::KeyPath::new([$($crate::locate::Key::from($key)),*])
    };
}

/// Where [`locate`] found (the written part of) a key path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Found {
    /// Byte offset in the text of the deepest key found: a named field's
    /// key, a positional entry's value, or the scenario's value for none.
    pub offset: usize,
    /// How many of the path's keys were found: all of them for the path
    /// itself, fewer for its nearest written ancestor.
    pub depth: usize,
}

/// Find `path` in the RON `text`, or its nearest ancestor that is written
/// there; `None` only if the text holds no value at all.
pub fn locate(text: &str, path: &[Key]) -> Option<Found> {
    descend(text, path).map(|(found, _)| found)
}

/// [`locate`], and where the value of the deepest key found starts.
fn descend(text: &str, path: &[Key]) -> Option<(Found, usize)> {
    let mut s = Scanner::new(text);
    s.skip_blank();
    while s.at(b"#!") {
        s.pos += 2;
        s.skip_blank();
        s.skip_group()?;
        s.skip_blank();
    }
    s.peek()?;
    let mut found = Found {
        offset: s.pos,
        depth: 0,
    };
    let mut value = s.pos;
    for (depth, key) in path.iter().enumerate() {
        s.pos = value;
        let Some((_, entries)) = s.entries_of_value() else {
            break;
        };
        let hit = match *key {
            Key::Field(name) => entries
                .iter()
                .find(|e| e.name.is_some_and(|(a, b)| &text[a..b] == name)),
            Key::Index(k) => entries.get(k),
        };
        let Some(e) = hit else {
            break;
        };
        found = Found {
            offset: e.key,
            depth: depth + 1,
        };
        value = e.value;
    }
    Some((found, value))
}

/// The byte range of the value written at `path` (all of it: a number, a
/// name, `Some(…)`, a struct with its group), if all of the path is
/// written in `text`.
pub fn value_span(text: &str, path: &[Key]) -> Option<std::ops::Range<usize>> {
    let (found, value) = descend(text, path)?;
    if found.depth != path.len() {
        return None;
    }
    let mut s = Scanner::new(text);
    s.pos = value;
    s.skip_value()?;
    Some(value..s.pos)
}

/// Where a new named field of the struct at `path` may be written: just
/// after its opening bracket (inside a `Some(…)`, after a struct or variant
/// name). `None` if `path` is not all written or its value is no struct (a
/// number, a name, a list or tuple: a group with positional entries).
pub fn group_start(text: &str, path: &[Key]) -> Option<usize> {
    let (found, value) = descend(text, path)?;
    if found.depth != path.len() {
        return None;
    }
    let mut s = Scanner::new(text);
    s.pos = value;
    s.entries_of_value()
        .filter(|(_, entries)| entries.iter().all(|e| e.name.is_some()))
        .map(|(open, _)| open)
}

/// The byte offset of `path` in `text` if all of it is written there.
pub fn find(text: &str, path: &[Key]) -> Option<usize> {
    locate(text, path)
        .filter(|f| f.depth == path.len())
        .map(|f| f.offset)
}

/// An entry of a group: its name's range if it is a named field, where
/// its key starts (its value, if positional) and where its value starts.
struct Entry {
    name: Option<(usize, usize)>,
    key: usize,
    value: usize,
}

struct Scanner<'a> {
    b: &'a [u8],
    pos: usize,
}

impl<'a> Scanner<'a> {
    fn new(text: &'a str) -> Self {
        Scanner {
            b: text.as_bytes(),
            pos: 0,
        }
    }

    fn peek(&self) -> Option<u8> {
        self.b.get(self.pos).copied()
    }

    fn peek_at(&self, ahead: usize) -> Option<u8> {
        self.b.get(self.pos + ahead).copied()
    }

    fn at(&self, s: &[u8]) -> bool {
        self.b.get(self.pos..).is_some_and(|r| r.starts_with(s))
    }

    /// Skip white space and comments (block comments nest in RON).
    fn skip_blank(&mut self) {
        loop {
            while self.peek().is_some_and(|c| c.is_ascii_whitespace()) {
                self.pos += 1;
            }
            if self.at(b"//") {
                while self.peek().is_some_and(|c| c != b'\n') {
                    self.pos += 1;
                }
            } else if self.at(b"/*") {
                self.pos += 2;
                let mut depth = 1;
                while depth > 0 && self.pos < self.b.len() {
                    if self.at(b"/*") {
                        depth += 1;
                        self.pos += 2;
                    } else if self.at(b"*/") {
                        depth -= 1;
                        self.pos += 2;
                    } else {
                        self.pos += 1;
                    }
                }
            } else {
                return;
            }
        }
    }

    /// An identifier (`r#name` too) here: its range, past it.
    fn ident(&mut self) -> Option<(usize, usize)> {
        let start_char = |c: u8| c.is_ascii_alphabetic() || c == b'_' || c >= 0x80;
        let raw = self.at(b"r#") && self.peek_at(2).is_some_and(start_char);
        let start = self.pos + if raw { 2 } else { 0 };
        if !self.b.get(start).copied().is_some_and(start_char) {
            return None;
        }
        let mut end = start;
        while self
            .b
            .get(end)
            .is_some_and(|&c| c.is_ascii_alphanumeric() || c == b'_' || c >= 0x80)
        {
            end += 1;
        }
        self.pos = end;
        Some((start, end))
    }

    /// Skip a string or character literal here (`"…"`, `r#"…"#`, `b"…"`,
    /// `br"…"`, `'…'`, `b'…'`); `false` if there is none.
    fn skip_quoted(&mut self) -> bool {
        let mut p = self.pos;
        if self.b.get(p) == Some(&b'b') {
            p += 1;
        }
        let mut hashes = None;
        if self.b.get(p) == Some(&b'r') {
            let mut q = p + 1;
            while self.b.get(q) == Some(&b'#') {
                q += 1;
            }
            if self.b.get(q) == Some(&b'"') {
                hashes = Some(q - p - 1);
                p = q;
            }
        }
        match (self.b.get(p), hashes) {
            (Some(b'"'), Some(n)) => {
                // Raw: up to `"` and as many `#`, no escapes.
                let mut closing = vec![b'#'; n + 1];
                closing[0] = b'"';
                self.pos = p + 1;
                while self.pos < self.b.len() && !self.at(&closing) {
                    self.pos += 1;
                }
                self.pos = (self.pos + closing.len()).min(self.b.len());
                true
            }
            (Some(&q @ (b'"' | b'\'')), None) => {
                self.pos = p + 1;
                while let Some(c) = self.peek() {
                    self.pos += if c == b'\\' { 2 } else { 1 };
                    if c == q {
                        break;
                    }
                }
                self.pos = self.pos.min(self.b.len());
                true
            }
            _ => false,
        }
    }

    /// Skip one value (and the name before its group, if any).
    fn skip_value(&mut self) -> Option<()> {
        self.skip_blank();
        if self.skip_quoted() {
            return Some(());
        }
        match self.peek()? {
            b'(' | b'[' | b'{' => self.skip_group(),
            _ if self.ident().is_some() => {
                let after = self.pos;
                self.skip_blank();
                if self.peek() == Some(b'(') {
                    self.skip_group()
                } else {
                    self.pos = after;
                    Some(())
                }
            }
            _ => {
                // A number: digits, signs, points, exponents, `_`, `0x…`.
                let start = self.pos;
                while self
                    .peek()
                    .is_some_and(|c| c.is_ascii_alphanumeric() || b"_.+-".contains(&c))
                {
                    self.pos += 1;
                }
                (self.pos > start).then_some(())
            }
        }
    }

    /// Skip the bracketed group that opens here.
    fn skip_group(&mut self) -> Option<()> {
        self.entries().map(|_| ())
    }

    /// The entries of the bracketed group that opens here, past it.
    fn entries(&mut self) -> Option<Vec<Entry>> {
        let close = match self.peek()? {
            b'(' => b')',
            b'[' => b']',
            b'{' => b'}',
            _ => return None,
        };
        self.pos += 1;
        let mut out = Vec::new();
        loop {
            self.skip_blank();
            if self.peek()? == close {
                self.pos += 1;
                return Some(out);
            }
            let key = self.pos;
            let mut entry = Entry {
                name: None,
                key,
                value: key,
            };
            if let Some(name) = self.ident() {
                self.skip_blank();
                if self.peek() == Some(b':') {
                    self.pos += 1;
                    self.skip_blank();
                    entry.name = Some(name);
                    entry.value = self.pos;
                } else {
                    self.pos = key;
                }
            }
            self.skip_value()?;
            self.skip_blank();
            if self.peek() == Some(b':') {
                // A map's `key: value`, the key not a name.
                self.pos += 1;
                self.skip_value()?;
                self.skip_blank();
            }
            out.push(entry);
            match self.peek()? {
                b',' => self.pos += 1,
                c if c == close => {}
                _ => return None,
            }
        }
    }

    /// The entries of the value here: of its group, after the struct or
    /// variant name if it has one, and inside a `Some(…)`; with the offset
    /// just past the group's opening bracket. `None` for a value without a
    /// group (a number, a string, a unit variant).
    fn entries_of_value(&mut self) -> Option<(usize, Vec<Entry>)> {
        self.skip_blank();
        let name = self.ident();
        self.skip_blank();
        let open = self.pos + 1;
        let entries = self.entries()?;
        match (name, entries.as_slice()) {
            (Some((a, b)), [only]) if &self.b[a..b] == b"Some" && only.name.is_none() => {
                self.pos = only.value;
                self.entries_of_value()
            }
            _ => Some((open, entries)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::{location_of, Location};

    fn at(text: &str, path: &[Key]) -> Option<(usize, usize)> {
        find(text, path).map(|o| {
            let Location { line, col } = location_of(text, o);
            (line, col)
        })
    }

    const TEXT: &str = r##"// solver: (density_floor: 9.0) in a comment
#![enable(implicit_some)]
Scenario(
    name: "a (tricky) \"name\" with ] and //",
    /* time: (t_end: 1.0), /* nested */ solver: ( */
    solver: (flip_x: 1.0, flip: 0.5, density_floor: 2.0,),
    boundaries: [
        (at: Y(0.0), condition: Fixed),
        (at: Box(min: (0.0, 0.0), max: (1.0, 1.0)), condition: FixX),
        (at: X(r#"raw ) "# , 1.0), condition: FixY), // trailing comma
    ],
    sources: [Inflow(name: 'c', region: ((0.0, 1.0), (2.0, 3.0)))],
    silo: Some((fill: (stress: Janssen(k0: 0.5)))),
    time: (t_end: -1.0, dt: Fixed(1e-3)),
)"##;

    #[test]
    fn named_fields_are_found_at_their_key_not_in_comments() {
        assert_eq!(at(TEXT, &[Key::Field("solver")]), Some((6, 5)));
        assert_eq!(at(TEXT, &["solver".into(), "flip".into()]), Some((6, 27)));
        assert_eq!(at(TEXT, &["solver".into(), "flip_x".into()]), Some((6, 14)));
        assert_eq!(
            at(TEXT, &["solver".into(), "density_floor".into()]),
            Some((6, 38))
        );
        assert_eq!(at(TEXT, &["time".into(), "dt".into()]), Some((14, 25)));
        assert_eq!(at(TEXT, key_path!["time", "t_end"].keys()), Some((14, 12)));
    }

    #[test]
    fn positional_entries_of_lists_and_tuples() {
        let b = |k: usize| key_path!["boundaries", k];
        assert_eq!(at(TEXT, b(0).keys()), Some((8, 9)));
        assert_eq!(at(TEXT, b(1).join("at").join("max").keys()), Some((9, 35)));
        assert_eq!(at(TEXT, b(2).join("condition").keys()), Some((10, 36)));
        assert_eq!(at(TEXT, b(3).keys()), None);
        // Into a tuple: the second corner of a source's region, through
        // the variant's name.
        let r = key_path!["sources", 0, "region", 1];
        assert_eq!(at(TEXT, r.keys()), Some((12, 54)));
        // Through `Some(…)` and a variant with named fields.
        let k0 = key_path!["silo", "fill", "stress", "k0"];
        assert_eq!(at(TEXT, k0.keys()), Some((13, 40)));
    }

    #[test]
    fn a_missing_key_falls_back_to_its_nearest_ancestor() {
        let floor = key_path!["time", "dt", "min"];
        assert_eq!(
            locate(TEXT, floor.keys()),
            Some(Found {
                offset: find(TEXT, key_path!["time", "dt"].keys()).unwrap(),
                depth: 2
            })
        );
        let gone = key_path!["bodies", 0, "shape"];
        let root = TEXT.find("Scenario(").unwrap();
        assert_eq!(
            locate(TEXT, gone.keys()),
            Some(Found {
                offset: root,
                depth: 0
            })
        );
        // A bare tuple at the top level, and nothing at all.
        let bare = "(\n  time: (dt: Courant(0.5)),\n)";
        assert_eq!(at(bare, key_path!["time", "dt"].keys()), Some((2, 10)));
        assert_eq!(locate(" // nothing\n", &[]), None);
    }

    #[test]
    fn value_spans_and_group_starts() {
        let span = |p: KeyPath| value_span(TEXT, p.keys()).map(|r| &TEXT[r]);
        assert_eq!(span(key_path!["solver", "flip"]), Some("0.5"));
        assert_eq!(span(key_path!["time", "dt"]), Some("Fixed(1e-3)"));
        assert_eq!(span(key_path!["time", "t_end"]), Some("-1.0"));
        assert_eq!(
            span(key_path!["silo"]),
            Some("Some((fill: (stress: Janssen(k0: 0.5))))")
        );
        assert_eq!(span(key_path!["silo", "fill", "stress", "k0"]), Some("0.5"));
        assert_eq!(span(key_path!["solver", "scheme"]), None);
        // Inside the group: after `(`, through a variant name and `Some(`.
        let open = |p: KeyPath| group_start(TEXT, p.keys()).map(|o| &TEXT[o..o + 6]);
        assert_eq!(open(key_path!["solver"]), Some("flip_x"));
        assert_eq!(open(key_path!["silo"]), Some("fill: "));
        assert_eq!(open(key_path!["time"]), Some("t_end:"));
        assert_eq!(open(key_path!["time", "dt"]), None);
        assert_eq!(open(key_path!["boundaries"]), None);
        assert_eq!(open(key_path!["solver", "flip"]), None);
        assert_eq!(open(key_path!["nothing"]), None);
    }

    #[test]
    fn key_paths_print_as_written() {
        assert_eq!(
            key_path!["sources", 0, "region"].to_string(),
            "sources[0].region"
        );
        assert_eq!(KeyPath::root().join("solver").to_string(), "solver");
    }
}
