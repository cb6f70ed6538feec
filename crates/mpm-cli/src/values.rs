//! Option values with the range they must lie in (issue 34 items 12, 13,
//! 17): every numeric option takes a negative number as its value (clap
//! otherwise reads `--strain -0.3` as a flag `-0`), and a whole number or
//! a size out of its range is refused with that range, where clap's own
//! parse said "invalid digit found in string" of `-1` and took
//! `--steps 0` for a benchmark of no step.

/// A whole number of at least `min` (`what` says what `min` means).
fn whole(s: &str, min: u64, what: &str) -> Result<u64, String> {
    match s.trim().parse::<i128>() {
        Ok(n) if n >= i128::from(min) => {
            u64::try_from(n).map_err(|_| format!("{n} is too large: give {what}"))
        }
        Ok(_) => Err(format!("give {what}")),
        Err(_) => Err(format!("{s:?} is not a whole number: give {what}")),
    }
}

/// `--threads`: 0 (all cores) or a count.
pub fn threads(s: &str) -> Result<usize, String> {
    whole(s, 0, "a number of threads, or 0 for all the cores").map(|n| n as usize)
}

/// A count of at least one (`--steps`, `--jobs`, `--increments`, …).
pub fn at_least_one(s: &str) -> Result<u64, String> {
    whole(s, 1, "a whole number of at least 1")
}

/// [`at_least_one`] as a `usize`.
pub fn at_least_one_usize(s: &str) -> Result<usize, String> {
    at_least_one(s).map(|n| n as usize)
}

/// [`at_least_one`] as a `u32`.
pub fn at_least_one_u32(s: &str) -> Result<u32, String> {
    at_least_one(s).and_then(|n| u32::try_from(n).map_err(|_| format!("{n} is too large")))
}

/// A whole number of at least 0 (`--warmup`).
pub fn at_least_zero(s: &str) -> Result<u64, String> {
    whole(s, 0, "a whole number of at least 0")
}

/// A positive finite number (`--max-cells`, `--tolerance`, `--rate`).
pub fn positive(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
        Ok(_) => Err("give a positive number".into()),
        Err(_) => Err(format!("{s:?} is not a number: give a positive number")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_out_of_range_say_the_range() {
        assert_eq!(threads("0"), Ok(0));
        assert_eq!(
            threads("-1").unwrap_err(),
            "give a number of threads, or 0 for all the cores"
        );
        assert_eq!(
            at_least_one("0").unwrap_err(),
            "give a whole number of at least 1"
        );
        assert_eq!(
            at_least_one("1.5").unwrap_err(),
            "\"1.5\" is not a whole number: give a whole number of at least 1"
        );
        assert_eq!(at_least_one_u32("5"), Ok(5));
        assert!(at_least_one_u32("5000000000").is_err());
        assert_eq!(positive("-100e3").unwrap_err(), "give a positive number");
        assert_eq!(positive("2e6"), Ok(2e6));
    }
}
