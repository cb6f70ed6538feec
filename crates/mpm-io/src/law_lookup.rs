//! A law as a scenario writes it, `Name(parameters…)`, on its way to a
//! registry: the name split from the parameters ([`split_law`], the
//! schema's, in [`crate::law`]), the parameters parsed into the law's
//! struct with the scenario's RON options (`parse_params`), the name
//! looked up in a registry's `Table`, and the failures turned into errors
//! placed in the file ([`resolve`]).
//! Shared by the material laws ([`crate::registry`]) and the wall laws
//! ([`crate::wall_laws`]), below both.

use std::collections::BTreeMap;
use std::path::Path;

use serde::de::DeserializeOwned;

use crate::error::{location_of, shift, ErrorKind, ScenarioError};
use crate::law::skip_blank;
pub use crate::law::split_law;

/// Why a law could not be built from its RON text.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LawError {
    /// The parameters do not parse; the position is within the text given.
    #[error("{0}")]
    Parse(ron::error::SpannedError),
    /// The parameters parse but are refused (unphysical values).
    #[error("{0}")]
    Invalid(String),
}

/// Names → type-erased entries, sorted by name: what each registry keeps.
pub(crate) struct Table<E: ?Sized> {
    entries: BTreeMap<String, Box<E>>,
}

impl<E: ?Sized> Default for Table<E> {
    fn default() -> Self {
        Table {
            entries: BTreeMap::new(),
        }
    }
}

impl<E: ?Sized> Table<E> {
    /// Add `entry` under `name`, replacing an earlier one of that name.
    pub(crate) fn insert(&mut self, name: &str, entry: Box<E>) {
        self.entries.insert(name.to_string(), entry);
    }

    pub(crate) fn get(&self, name: &str) -> Option<&E> {
        self.entries.get(name).map(|e| &**e)
    }

    pub(crate) fn names(&self) -> impl Iterator<Item = &str> {
        self.entries.keys().map(String::as_str)
    }
}

/// Parse law parameters `(…)` (without the name) into `P`, with the
/// scenario's RON options; blank text reads as `()` (a law written by its
/// name alone). Errors keep their position within `params`.
pub(crate) fn parse_params<P: DeserializeOwned>(params: &str) -> Result<P, LawError> {
    let params = if skip_blank(params).is_empty() {
        "()"
    } else {
        params
    };
    ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str(params)
        .map_err(LawError::Parse)
}

/// What [`resolve`] needs of a registry to word its errors.
pub trait LawNames {
    /// What a law of this registry is called: `"law"`, `"wall law"`.
    const KIND: &'static str;
    /// A `law:` value to show when the name is missing.
    const EXAMPLE: &'static str;
    /// The registered names, sorted.
    fn law_names(&self) -> Vec<&str>;
}

/// Resolve the `law:` value `raw`, a slice of `text` (the whole file
/// `file`), through `op(name, params)` — typically a call to
/// [`MaterialRegistry::group`](crate::registry::MaterialRegistry::group),
/// [`MaterialRegistry::element`](crate::registry::MaterialRegistry::element)
/// or [`WallLawRegistry::wall`](crate::wall_laws::WallLawRegistry::wall) — and turn its failures into
/// [`ScenarioError`]s positioned in the file: an unknown or missing name at
/// the name (with the names `registry` knows), a parse error at its place
/// inside the parameters, a refused value (with the law's sentence) at the
/// name. A `raw` that is not part of `text` (a law the scenario did not
/// write, such as a silo's symmetry line) gives errors without a position.
pub fn resolve<R: LawNames, T>(
    registry: &R,
    text: &str,
    file: &Path,
    raw: &str,
    op: impl FnOnce(&str, &str) -> Option<Result<T, LawError>>,
) -> Result<T, ScenarioError> {
    let range = text.as_ptr() as usize..=text.as_ptr() as usize + text.len();
    let at = |fragment: &str| {
        let p = fragment.as_ptr() as usize;
        range
            .contains(&p)
            .then(|| location_of(text, p - text.as_ptr() as usize))
    };
    let (name, params) = split_law(raw);
    let at_name = at(name);
    let kind = R::KIND;
    let known = || registry.law_names().join(", ");
    if name.is_empty() {
        return Err(ScenarioError::new(
            file,
            at_name,
            format!(
                "expected a {kind} such as `{}`; known {kind}s: {}",
                R::EXAMPLE,
                known()
            ),
        )
        .of_kind(ErrorKind::UnknownLaw));
    }
    match op(name, params) {
        None => Err(ScenarioError::new(
            file,
            at_name,
            format!("unknown {kind} `{name}`; known {kind}s: {}", known()),
        )
        .of_kind(ErrorKind::UnknownLaw)),
        Some(Ok(v)) => Ok(v),
        Some(Err(e @ LawError::Parse(_))) => {
            let LawError::Parse(spanned) = &e else {
                unreachable!()
            };
            let (inner, message) = crate::parse_error::reword(params, spanned);
            Err(ScenarioError::new(
                file,
                at(params).map(|start| shift(start, inner)),
                format!("in `{name}`: {message}"),
            )
            .of_kind(ErrorKind::LawParameters)
            .from_source(e))
        }
        Some(Err(e @ LawError::Invalid(_))) => {
            let m = e.to_string();
            let at_key = refused_key(params, &m).and_then(at);
            Err(
                ScenarioError::new(file, at_key.or(at_name), format!("`{name}`: {m}"))
                    .of_kind(ErrorKind::LawParameters)
                    .from_source(e),
            )
        }
    }
}

/// Where in `params` a refusal whose sentence opens with a key in
/// backticks (`` `h_s` of the hypoplastic law must be …``) is: that key as
/// written there, `h_s:` (not inside another name), so the error points
/// at the value refused; `None` if the sentence names no key or the key
/// is not written.
fn refused_key<'a>(params: &'a str, message: &str) -> Option<&'a str> {
    let key = message.strip_prefix('`')?.split('`').next()?;
    let word = |c: char| c.is_alphanumeric() || c == '_';
    if key.is_empty() || !key.chars().all(word) {
        return None;
    }
    params.match_indices(key).find_map(|(i, k)| {
        let before = params[..i].chars().next_back();
        let after = params[i + k.len()..].trim_start();
        (!before.is_some_and(word) && after.starts_with(':')).then(|| &params[i..i + k.len()])
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_refusal_is_placed_at_the_key_it_opens_with() {
        let params = "(n_h: 1.0, h_s : -1.0, n: 0.3)";
        let at = |m: &str| {
            refused_key(params, m).map(|k| k.as_ptr() as usize - params.as_ptr() as usize)
        };
        assert_eq!(
            at("`h_s` of the hypoplastic law must be positive"),
            Some(11)
        );
        assert_eq!(at("`n` must be in (0, 1]"), Some(23));
        assert_eq!(at("`beta` must be"), None);
        assert_eq!(at("the limit void ratios must satisfy `e_d0`"), None);
        assert_eq!(at("`a b` is"), None);
    }

    #[test]
    fn blank_parameters_read_as_a_unit() {
        #[derive(Debug, serde::Deserialize)]
        struct Unit;
        assert!(parse_params::<Unit>("").is_ok());
        assert!(parse_params::<Unit>(" // none\n").is_ok());
        assert!(parse_params::<Unit>("()").is_ok());
        assert!(parse_params::<Unit>("(a: 1)").is_err());
        #[derive(Debug, serde::Deserialize)]
        struct Optional {
            c: Option<f64>,
        }
        // A bare value for an `Option`, as in the rest of a scenario.
        assert_eq!(parse_params::<Optional>("(c: 2.0)").unwrap().c, Some(2.0));
    }
}
