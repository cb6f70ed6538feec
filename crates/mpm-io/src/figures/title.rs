//! A figure's title.

/// `"{name}: {what}"`, or `what` alone when that would not fit across a
/// figure (long scenario names are cut off otherwise).
pub fn title(name: &str, what: &str) -> String {
    if name.is_empty() || name.chars().count() + what.chars().count() > 56 {
        what.to_string()
    } else {
        format!("{name}: {what}")
    }
}
