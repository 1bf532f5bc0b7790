//! Number formatting shared by the JSON document's phrases, the terminal summary and the figures.

/// A parameter value as given: shortest form, at most 6 decimals, trailing zeros dropped.
pub fn short(v: f64) -> String {
    if v != 0.0 && (v.abs() < 1e-4 || v.abs() >= 1e6) || !v.is_finite() {
        return format!("{v:e}");
    }
    let s = format!("{v:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// Ω or another quantity with 5 significant digits.
pub fn sig(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let e = v.abs().log10().floor() as i32;
    if (-3..5).contains(&e) {
        format!("{:.*}", (4 - e).max(0) as usize, v)
    } else {
        format!("{v:.4e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sig_formats() {
        assert_eq!(sig(10.0), "10.000");
        assert_eq!(sig(0.01), "0.010000");
        assert_eq!(sig(0.7393), "0.73930");
        assert_eq!(sig(1234.5), "1234.5");
        assert_eq!(short(0.01), "0.01");
        assert_eq!(short(0.07 * 100.0), "7");
        assert_eq!(short(10.0), "10");
    }
}
