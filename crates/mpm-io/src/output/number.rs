//! Text form of `f64` values in the CSV, PVD and VTK headers.

/// Shortest text that parses back to exactly `v` (Rust's round-trip
/// formatting), in plain notation for moderate magnitudes and scientific
/// notation otherwise so that `1e-9` does not print as `0.000000001` and
/// `1e300` not as 301 digits. Non-finite values print as `NaN`, `inf`,
/// `-inf`, which `str::parse::<f64>` (and numpy, pandas) read back.
pub(crate) fn format_f64(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-3..1e7).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::format_f64;

    #[test]
    fn format_f64_round_trips_exactly() {
        for v in [
            0.0,
            -0.0,
            1.0,
            0.1 + 0.2,
            1e-9,
            -2.5e-300,
            6.02214076e23,
            1e7,
            9_999_999.999,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            let s = format_f64(v);
            let back: f64 = s.parse().unwrap();
            assert_eq!(back.to_bits(), v.to_bits(), "{v} printed as {s}");
        }
        assert!(format_f64(f64::NAN).parse::<f64>().unwrap().is_nan());
        assert_eq!(format_f64(1e-9), "1e-9");
        assert_eq!(format_f64(0.25), "0.25");
    }
}
