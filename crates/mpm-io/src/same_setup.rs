//! What a run that goes on from another run's checkpoint (`mpm run OTHER
//! --from RUN_DIR`, [`crate::RunOptions::from`]) must share with that run
//! (issue 34 item 1): every material's name, density, law and parameters,
//! in order (the particles carry the checkpoint's masses and their laws'
//! states), and every wall's name and law (each wall keeps its contact
//! history). The checkpoint holds the other run's scenario text; the two
//! texts are compared before any state is read, and a difference is
//! refused naming the material or wall, the checkpoint's value and this
//! scenario's. What acts from the checkpoint on (a gate's times, `t_end`,
//! the output) may differ (docs/architecture.md §Checkpoint and restart).
//!
//! A law is compared by its tokens (the texts are scenario files, whose
//! laws are all RON), numbers by value: `1e6` and
//! `1000000.0` are the same modulus, blanks and comments are nothing.

use std::ops::Range;
use std::path::Path;

use mpm_core::{Axisymmetric, PlaneStrain};

use crate::law::split_law;
use crate::scenario::{KinematicsKind, Scenario};

/// What differs between the materials and walls of `this` scenario's text
/// and those of `other`'s (the checkpoint's), in a sentence; `None` if
/// nothing does (or `this` does not parse: its build says why).
pub(crate) fn difference(this: &str, other: &str) -> Option<String> {
    let this = crate::parse::parse(this, Path::new("scenario")).ok()?;
    let other = match crate::parse::parse(other, Path::new("scenario")) {
        Ok(s) => s,
        Err(e) => {
            return Some(format!(
                "the scenario it was written with (which it holds) cannot be read: {}",
                e.message
            ))
        }
    };
    materials(&this, &other).or_else(|| walls(&this, &other))
}

fn names(list: &[String]) -> String {
    list.iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn materials(this: &Scenario, other: &Scenario) -> Option<String> {
    let of = |s: &Scenario| -> Vec<String> { s.materials.iter().map(|m| m.name.clone()).collect() };
    if of(this) != of(other) {
        return Some(format!(
            "its materials are {} and this scenario's {} (the particles' material ids are \
             their order)",
            names(&of(other)),
            names(&of(this))
        ));
    }
    for (m, o) in this.materials.iter().zip(&other.materials) {
        if m.density != o.density {
            return Some(format!(
                "material `{}`: its density is {} kg/m³ in the checkpoint's scenario and {} in \
                 this one (the particles carry the checkpoint's masses)",
                m.name, o.density, m.density
            ));
        }
        if let Some(d) = law_difference(
            o.law.ron().unwrap_or_default(),
            m.law.ron().unwrap_or_default(),
        ) {
            return Some(format!("material `{}`: {d}", m.name));
        }
    }
    None
}

/// The walls a scenario's run has, by name and law, in the solver's
/// order: a silo's (its bin, inserts, partitions, symmetry line), the
/// scenario's own, and a silo's gate.
fn wall_laws<'a>(sc: &Scenario<'a>) -> Vec<(String, &'a str)> {
    let mut out = Vec::new();
    let mut gates = Vec::new();
    if let Some(silo) = &sc.silo {
        let expanded = match sc.kinematics {
            KinematicsKind::PlaneStrain => crate::silo::expand::<PlaneStrain>(silo, None),
            KinematicsKind::Axisymmetric => crate::silo::expand::<Axisymmetric>(silo, None),
        };
        if let Ok(e) = expanded {
            gates = crate::silo::gates(&e.mouths).map(|(n, ..)| n).collect();
            out.extend(
                e.walls
                    .into_iter()
                    .map(|(w, _)| (w.name, w.law.ron().unwrap_or_default())),
            );
        }
    }
    out.extend(
        sc.walls
            .iter()
            .map(|w| (w.name.clone(), w.law.ron().unwrap_or_default())),
    );
    for name in gates {
        out.push((name, "Smooth"));
    }
    out
}

fn walls(this: &Scenario, other: &Scenario) -> Option<String> {
    let (mine, theirs) = (wall_laws(this), wall_laws(other));
    let of = |w: &[(String, &str)]| -> Vec<String> { w.iter().map(|(n, _)| n.clone()).collect() };
    if of(&mine) != of(&theirs) {
        return Some(format!(
            "its walls are {} and this scenario's {} (each wall keeps its contact history)",
            names(&of(&theirs)),
            names(&of(&mine))
        ));
    }
    mine.iter()
        .zip(&theirs)
        .find_map(|((name, law), (_, other))| {
            law_difference(other, law).map(|d| format!("wall `{name}`: {d}"))
        })
}

/// How law `this` differs from `other` (the checkpoint's): its name, one
/// parameter, or (parameters added or left out) the whole text.
fn law_difference(other: &str, this: &str) -> Option<String> {
    let (a, b) = (tokens(other), tokens(this));
    let i =
        (0..a.len().max(b.len())).find(|&i| a.get(i).map(|t| &t.0) != b.get(i).map(|t| &t.0))?;
    let (name_a, name_b) = (split_law(other).0, split_law(this).0);
    if name_a != name_b {
        return Some(format!(
            "its law is {name_a} in the checkpoint's scenario and {name_b} in this one"
        ));
    }
    let whole = || {
        Some(format!(
            "its law is {} in the checkpoint's scenario and {} in this one",
            collapsed(other),
            collapsed(this)
        ))
    };
    let (Some((key_a, va)), Some((key_b, vb))) = (parameter(&a, other, i), parameter(&b, this, i))
    else {
        return whole();
    };
    let same = |x: &str, y: &str| {
        tokens(x)
            .iter()
            .map(|t| &t.0)
            .eq(tokens(y).iter().map(|t| &t.0))
    };
    if key_a != key_b || same(va, vb) {
        return whole();
    }
    Some(format!(
        "{name_b}'s {key_b} is {va} in the checkpoint's scenario and {vb} in this one"
    ))
}

/// `s` on one line, runs of blanks one space.
fn collapsed(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// One token of a law's text.
#[derive(Debug, PartialEq)]
enum Token<'a> {
    Name(&'a str),
    /// A number, by value.
    Number(f64),
    /// A string's text, quotes included.
    Text(&'a str),
    Mark(char),
}

/// The tokens of `s` with their byte ranges: blanks and comments skipped, a
/// comma before a closing bracket dropped.
fn tokens(s: &str) -> Vec<(Token<'_>, Range<usize>)> {
    let b = s.as_bytes();
    let mut out: Vec<(Token, Range<usize>)> = Vec::new();
    let mut i = 0;
    let number_char = |c: u8| c.is_ascii_alphanumeric() || matches!(c, b'.' | b'_');
    while i < b.len() {
        let c = b[i];
        let start = i;
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        if s[i..].starts_with("//") {
            i = s[i..].find('\n').map_or(b.len(), |k| i + k);
            continue;
        }
        if s[i..].starts_with("/*") {
            i = s[i + 2..].find("*/").map_or(b.len(), |k| i + 2 + k + 2);
            continue;
        }
        let token = if c == b'"' {
            i += 1;
            while i < b.len() && b[i] != b'"' {
                i += if b[i] == b'\\' { 2 } else { 1 };
            }
            i = (i + 1).min(b.len());
            Token::Text(&s[start..i])
        } else if c.is_ascii_digit()
            || (matches!(c, b'-' | b'+' | b'.') && b.get(i + 1).is_some_and(u8::is_ascii_digit))
        {
            i += 1;
            while i < b.len()
                && (number_char(b[i])
                    || (matches!(b[i], b'-' | b'+') && matches!(b[i - 1], b'e' | b'E')))
            {
                i += 1;
            }
            let text = &s[start..i];
            text.replace('_', "")
                .parse()
                .map_or(Token::Name(text), Token::Number)
        } else if c.is_ascii_alphabetic() || c == b'_' {
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            Token::Name(&s[start..i])
        } else {
            let ch = s[i..].chars().next().expect("within the text");
            i += ch.len_utf8();
            Token::Mark(ch)
        };
        if matches!(token, Token::Mark(')' | ']' | '}'))
            && out.last().is_some_and(|(t, _)| *t == Token::Mark(','))
        {
            out.pop();
        }
        out.push((token, start..i));
    }
    out
}

/// The parameter whose value holds token `i`: its key and its value's
/// text (from after the `:` to the `,` or closing bracket that ends it).
fn parameter<'a>(
    t: &[(Token<'a>, Range<usize>)],
    s: &'a str,
    i: usize,
) -> Option<(&'a str, &'a str)> {
    let i = i.min(t.len().checked_sub(1)?);
    // Back to the `key:` at the value's own depth.
    let mut depth = 0i32;
    let mut k = i;
    let key = loop {
        match t[k].0 {
            Token::Mark(')' | ']' | '}') if k != i => depth += 1,
            Token::Mark('(' | '[' | '{') if k != i => {
                if depth == 0 {
                    return None;
                }
                depth -= 1;
            }
            Token::Mark(':') if depth == 0 && k > 0 && k != i => match t[k - 1].0 {
                Token::Name(n) => break (n, k + 1),
                _ => return None,
            },
            _ => {}
        }
        k = k.checked_sub(1)?;
    };
    let (name, from) = key;
    let mut depth = 0i32;
    let mut end = from;
    while end < t.len() {
        match t[end].0 {
            Token::Mark('(' | '[' | '{') => depth += 1,
            Token::Mark(')' | ']' | '}') if depth == 0 => break,
            Token::Mark(')' | ']' | '}') => depth -= 1,
            Token::Mark(',') if depth == 0 => break,
            _ => {}
        }
        end += 1;
    }
    let range = t.get(from)?.1.start..t[end.max(from + 1) - 1].1.end;
    Some((name, s[range].trim()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn laws_differ_by_name_by_one_parameter_or_whole() {
        let dp = "DruckerPrager(young: 1.0e6, poisson: 0.3, friction_angle: 29.38)";
        assert_eq!(law_difference(dp, dp), None);
        assert_eq!(
            law_difference(
                dp,
                "DruckerPrager( young: 1000000 , poisson:0.3, // note\n friction_angle: 29.38,)"
            ),
            None
        );
        assert_eq!(
            law_difference(dp, &dp.replace("1.0e6", "1e9")).as_deref(),
            Some("DruckerPrager's young is 1.0e6 in the checkpoint's scenario and 1e9 in this one")
        );
        assert_eq!(
            law_difference("Smooth", "Rough").as_deref(),
            Some("its law is Smooth in the checkpoint's scenario and Rough in this one")
        );
        assert_eq!(
            law_difference(
                "PenaltyCoulomb(friction_angle: 20.0)",
                "PenaltyCoulomb(friction_angle: 20.0, penalty: Some(3.0))"
            )
            .as_deref(),
            Some(
                "its law is PenaltyCoulomb(friction_angle: 20.0) in the checkpoint's scenario \
                 and PenaltyCoulomb(friction_angle: 20.0, penalty: Some(3.0)) in this one"
            )
        );
        assert_eq!(
            law_difference("A(h: Linear(k: 1.0), m: 2)", "A(h: Linear(k: 1.5), m: 2)").as_deref(),
            Some("A's k is 1.0 in the checkpoint's scenario and 1.5 in this one")
        );
        assert_eq!(
            law_difference("A(h: Linear(k: 1.0))", "A(h: Cubic(k: 1.0))").as_deref(),
            Some("A's h is Linear(k: 1.0) in the checkpoint's scenario and Cubic(k: 1.0) in this one")
        );
    }
}
