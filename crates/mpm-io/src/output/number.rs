//! Text forms of `f64` values: exact in the CSV, PVD and VTK headers
//! ([`format_f64`]), short on figures and in the report ([`tick_label`],
//! `pa_text`), and durations for people ([`duration`]).

/// Shortest text that parses back to exactly `v` (Rust's round-trip
/// formatting), in plain notation for moderate magnitudes and scientific
/// notation otherwise so that `1e-9` does not print as `0.000000001` and
/// `1e300` not as 301 digits. Non-finite values print as `NaN`, `inf`,
/// `-inf`, which `str::parse::<f64>` (and numpy, pandas) read back.
pub fn format_f64(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-3..1e7).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Tick text: up to four significant digits, no float noise
/// (`0.30000000000000004` → `0.3`), scientific beyond `[1e-3, 1e4)`.
pub fn tick_label(v: f64) -> String {
    let a = v.abs();
    if a < 1e-12 {
        return "0".into();
    }
    if (1e-3..1e4).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{v:.3e}");
        let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        format!("{mantissa}e{exp}")
    }
}

/// Pascals as the seed prints them: whole numbers from 100 Pa up
/// (`32288`), four significant digits below.
pub(crate) fn pa_text(v: f64) -> String {
    if v.is_finite() && v.abs() >= 100.0 {
        format!("{v:.0}")
    } else {
        tick_label(v)
    }
}

/// `s` seconds for people: `2.4 s`, `3.2 min`, `1.5 h`.
pub fn duration(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.1} s")
    } else if s < 7200.0 {
        format!("{:.1} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

#[cfg(test)]
mod tests {
    use super::{format_f64, pa_text, tick_label};

    #[test]
    fn tick_label_drops_float_noise() {
        assert_eq!(tick_label(0.1 + 0.2), "0.3");
        assert_eq!(tick_label(2.0), "2");
        assert_eq!(tick_label(-0.0025), "-0.0025");
        assert_eq!(tick_label(1500.0), "1500");
        assert_eq!(tick_label(2.5e5), "2.5e5");
        assert_eq!(tick_label(1e-14), "0");
    }

    #[test]
    fn pascals_are_whole_from_one_hundred_up() {
        assert_eq!(pa_text(32288.4), "32288");
        assert_eq!(pa_text(12.5), "12.5");
    }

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
