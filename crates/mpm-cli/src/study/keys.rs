//! `--vary KEY=V1,V2,…`: a scenario value's key path and the values it
//! takes, and writing a value into a scenario's RON text in place of the
//! one written there (or beside the written fields of its parent, for a
//! defaulted field), with [`mpm_io::locate`].

use anyhow::{bail, Result};
use mpm_io::locate::{group_start, locate, value_span, Key, KeyPath};

/// One `--vary`: the key as written, its path, and its values (RON text).
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    pub key: String,
    pub path: KeyPath,
    pub values: Vec<String>,
}

/// `a.b[2].c` as a [`KeyPath`]. Field names are kept for the life of the
/// process ([`Key::Field`] holds `&'static str`): a few short strings per
/// `mpm study`.
pub fn parse_key(key: &str) -> Result<KeyPath> {
    let bad = |why: &str| anyhow::anyhow!("--vary: the key {key:?} {why}");
    let mut keys = Vec::new();
    for (i, part) in key.split('.').enumerate() {
        let (name, mut rest) = match part.find('[') {
            Some(k) => part.split_at(k),
            None => (part, ""),
        };
        let is_ident = |s: &str| {
            s.chars()
                .next()
                .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
                && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        };
        if !is_ident(name) {
            return Err(bad(&format!(
                "has {:?} where a field name should be (write a path such as time.dt or bodies[0].fill)",
                if name.is_empty() && i > 0 { "." } else { name }
            )));
        }
        keys.push(Key::Field(Box::leak(name.to_string().into_boxed_str())));
        while !rest.is_empty() {
            let Some(close) = rest.find(']').filter(|_| rest.starts_with('[')) else {
                return Err(bad("has an unclosed or stray bracket"));
            };
            let index: usize = rest[1..close]
                .parse()
                .map_err(|_| bad(&format!("has [{}], not a position", &rest[1..close])))?;
            keys.push(Key::Index(index));
            rest = &rest[close + 1..];
        }
    }
    Ok(KeyPath::new(keys))
}

/// Split `V1,V2,…` at the commas outside brackets and strings, so that a
/// value may be `(0.0, 27.0)` or `Structured(x: (0.0, 1.0), cells: (4, 4))`.
pub fn split_values(list: &str) -> Vec<String> {
    let mut out = Vec::new();
    let (mut depth, mut quoted, mut start) = (0i32, false, 0);
    let mut chars = list.char_indices().peekable();
    while let Some((i, c)) = chars.next() {
        match c {
            '\\' if quoted => {
                chars.next();
            }
            '"' => quoted = !quoted,
            '(' | '[' | '{' if !quoted => depth += 1,
            ')' | ']' | '}' if !quoted => depth -= 1,
            ',' if !quoted && depth == 0 => {
                out.push(list[start..i].trim().to_string());
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(list[start..].trim().to_string());
    out
}

/// `KEY=V1,V2,…` as a [`Vary`].
pub fn parse_vary(arg: &str) -> Result<Vary> {
    let Some((key, list)) = arg.split_once('=') else {
        bail!("--vary {arg:?}: write KEY=V1,V2,… (e.g. --vary time.dt=Courant(0.2),Courant(0.1))");
    };
    let key = key.trim();
    let path = parse_key(key)?;
    let values = split_values(list);
    if values.iter().any(String::is_empty) {
        bail!("--vary {key}: an empty value in {list:?}");
    }
    let blank_free = |v: &str| v.split_whitespace().collect::<String>();
    for (i, v) in values.iter().enumerate() {
        if values[..i].iter().any(|w| blank_free(w) == blank_free(v)) {
            bail!("--vary {key}: the value {v} is listed twice (it would run twice)");
        }
    }
    Ok(Vary {
        key: key.to_string(),
        path,
        values,
    })
}

/// `text` with `value` written at `path`: in place of the value written
/// there, or, for a field not written (a defaulted one), as `name: value,`
/// first in its parent's group. Refused, naming the key, when neither the
/// key nor its parent is written, or when the missing key is a position.
pub fn substitute(text: &str, path: &KeyPath, value: &str) -> Result<String> {
    let keys = path.keys();
    if let Some(span) = value_span(text, keys) {
        return Ok(format!(
            "{}{value}{}",
            &text[..span.start],
            &text[span.end..]
        ));
    }
    let written = locate(text, keys).map_or(0, |f| f.depth);
    let parent = &keys[..keys.len().saturating_sub(1)];
    match keys.last() {
        Some(Key::Field(name)) if written == parent.len() => {
            if let Some(open) = group_start(text, parent) {
                return Ok(format!(
                    "{}{name}: {value}, {}",
                    &text[..open],
                    &text[open..]
                ));
            }
            bail!(
                "--vary {path}: {} is not written as a struct in the scenario, so {name} \
                 cannot be added to it; vary {} itself",
                parent_name(parent),
                parent_name(parent)
            )
        }
        Some(Key::Index(_)) if written == parent.len() => bail!(
            "--vary {path}: the scenario has no such entry in {}",
            parent_name(parent)
        ),
        _ => bail!(
            "--vary {path}: not in the scenario, and neither is {} (only a key whose parent \
             is written can be added; write the parent in the scenario, or vary it whole)",
            parent_name(&keys[..written + 1])
        ),
    }
}

/// A key path's text, "the scenario" for the root.
fn parent_name(keys: &[Key]) -> String {
    if keys.is_empty() {
        "the scenario".into()
    } else {
        KeyPath::new(keys.iter().copied()).to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "// a bar\nScenario(\n    name: \"bar\",\n    bodies: [(material: \"a\", fill: PerElement(2))],\n    silo: Some((size: 0.1)),\n    solver: (flip: 1.0),\n    time: (t_end: 50.0, dt: Courant(0.2)),\n)\n";

    #[test]
    fn key_paths_parse_with_positions() {
        assert_eq!(parse_key("time.dt").unwrap().to_string(), "time.dt");
        let p = parse_key("bodies[0].fill").unwrap();
        assert_eq!(
            p.keys(),
            &[Key::Field("bodies"), Key::Index(0), Key::Field("fill")]
        );
        assert_eq!(parse_key("a[1][2]").unwrap().to_string(), "a[1][2]");
        for bad in ["", "time.", ".dt", "time.d-t", "a[x]", "a[1", "a]"] {
            assert!(parse_key(bad).is_err(), "{bad:?} parsed");
        }
    }

    #[test]
    fn values_split_outside_brackets() {
        assert_eq!(
            split_values("Courant(0.2), (1.0, 2.0),\"a,b\""),
            ["Courant(0.2)", "(1.0, 2.0)", "\"a,b\""]
        );
        let v = parse_vary("time.dt=0.1,0.2").unwrap();
        assert_eq!((v.key.as_str(), v.values.len()), ("time.dt", 2));
        assert!(parse_vary("time.dt").is_err());
        assert!(parse_vary("time.dt=0.1,,0.2").is_err());
        // Issue 34 item 13: a value listed twice would run twice.
        let e = parse_vary("time.dt=Courant(0.1),Courant(0.2), Courant( 0.1)").unwrap_err();
        assert_eq!(
            e.to_string(),
            "--vary time.dt: the value Courant( 0.1) is listed twice (it would run twice)"
        );
    }

    #[test]
    fn a_written_key_is_replaced() {
        let t = substitute(TEXT, &parse_key("time.dt").unwrap(), "Fixed(1e-3)").unwrap();
        assert!(t.contains("time: (t_end: 50.0, dt: Fixed(1e-3)),"), "{t}");
        let t = substitute(TEXT, &parse_key("bodies[0].fill").unwrap(), "PerElement(3)").unwrap();
        assert!(t.contains("fill: PerElement(3))]"), "{t}");
        // Through `Some(…)`.
        let t = substitute(TEXT, &parse_key("silo.size").unwrap(), "0.05").unwrap();
        assert!(t.contains("silo: Some((size: 0.05)),"), "{t}");
        // A whole value, `Some` and all.
        let t = substitute(TEXT, &parse_key("silo").unwrap(), "None").unwrap();
        assert!(t.contains("silo: None,"), "{t}");
    }

    #[test]
    fn a_defaulted_key_is_inserted_into_its_parent() {
        let t = substitute(TEXT, &parse_key("solver.scheme").unwrap(), "Musl").unwrap();
        assert!(t.contains("solver: (scheme: Musl, flip: 1.0),"), "{t}");
        let t = substitute(TEXT, &parse_key("silo.fill").unwrap(), "Some(0.5)").unwrap();
        assert!(
            t.contains("silo: Some((fill: Some(0.5), size: 0.1)),"),
            "{t}"
        );
        let t = substitute(TEXT, &parse_key("output").unwrap(), "(every: 1.0)").unwrap();
        assert!(t.contains("Scenario(output: (every: 1.0), \n"), "{t}");
    }

    #[test]
    fn a_key_without_a_written_parent_is_refused_by_name() {
        let e = substitute(TEXT, &parse_key("nosuch.x").unwrap(), "1").unwrap_err();
        assert!(e.to_string().contains("nosuch.x"), "{e}");
        assert!(e.to_string().contains("neither is nosuch"), "{e}");
        let e = substitute(TEXT, &parse_key("bodies[3].fill").unwrap(), "1").unwrap_err();
        assert!(e.to_string().contains("neither is bodies[3]"), "{e}");
        let e = substitute(TEXT, &parse_key("bodies[3]").unwrap(), "1").unwrap_err();
        assert!(e.to_string().contains("no such entry in bodies"), "{e}");
        let e = substitute(TEXT, &parse_key("time.dt.x").unwrap(), "1").unwrap_err();
        assert!(
            e.to_string().contains("time.dt is not written as a struct"),
            "{e}"
        );
    }
}
