//! Numbers in messages and text outputs: the shortest decimal text that reads back to the same
//! `f64`, positional for ordinary magnitudes and scientific for very large or small ones, so
//! that 1e308 prints as `1e308`, not as a 309-digit integer.

/// `v` in the shortest form that parses back to `v`: positional for 10⁻⁵ ≤ |v| < 10¹⁶ (and
/// 0), scientific otherwise (`1e308`, `2.5e-7`); `NaN`, `inf`, `-inf` as Rust prints them.
pub fn compact(v: f64) -> String {
    if !v.is_finite() || v == 0.0 || (1e-5..1e16).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::compact;

    #[test]
    fn compact_numbers_are_short_and_read_back_exactly() {
        assert_eq!(compact(1e308), "1e308");
        assert_eq!(compact(-2.5e-7), "-2.5e-7");
        assert_eq!(compact(0.1), "0.1");
        assert_eq!(compact(4294967296.0), "4294967296");
        assert_eq!(compact(0.0), "0");
        assert_eq!(compact(f64::INFINITY), "inf");
        for v in [
            1e308,
            5e-324,
            0.1 + 0.2,
            -123456.789,
            1e16_f64.next_down(),
            1e16,
        ] {
            assert_eq!(compact(v).parse::<f64>().unwrap(), v);
            assert!(compact(v).len() <= 24, "{}", compact(v));
        }
    }
}
