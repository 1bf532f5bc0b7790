//! Number formatting shared by the document's phrases, the terminal summary, the figures and
//! the error messages.

use qzs_model::response::document::Provenance;

/// A parameter value as given: shortest form, at most 6 decimals, trailing zeros dropped.
pub fn short(v: f64) -> String {
    if v != 0.0 && (v.abs() < 1e-4 || v.abs() >= 1e6) || !v.is_finite() {
        return format!("{v:e}");
    }
    let s = format!("{v:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// `v` as the plots and the map's summary show it: the fewest decimals that show it to 4
/// significant digits, a true minus sign, and no trailing zeros (`0.05`, `10`, `−20`, `0.0625`).
pub fn short4(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let decimals = (3 - v.abs().log10().floor() as i32).clamp(0, 12) as usize;
    let mut s = format!("{v:.decimals$}");
    if s.contains('.') {
        s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    s.replace('-', "−")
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

/// A number as a message shows it: plainly (`0`, `0.01`, `-1`) in the usual range, in exponent
/// form (`1e300`, `1e-12`) outside it, so no value prints as hundreds of digits.
pub fn number(v: f64) -> String {
    if v.is_finite() && v != 0.0 && !(1e-5..1e16).contains(&v.abs()) {
        format!("{v:?}")
    } else {
        format!("{v}")
    }
}

/// The name of a document's continued parameter: Ω, or the key of `trace --vary`.
pub fn continued_name(p: &Provenance) -> &str {
    match p.continuation.omega {
        Some(_) => &p.continuation.parameter,
        None => "Ω",
    }
}

/// The model in one phrase, for headers and titles: "cubic law (γ = 0.067100), ζ = 0.01,
/// η = 1 %" or "strut model k₁ = 0, k₃ = 1, F = 0.05, ζ = 0.01".
pub fn model_phrase(p: &Provenance) -> String {
    if let Some(m) = &p.strut_model {
        return format!(
            "strut model k₁ = {}, k₃ = {}, F = {}, ζ = {}",
            short(m.k1),
            short(m.k3),
            short(m.force),
            short(m.zeta)
        );
    }
    if let Some(file) = &p.model_file {
        return format!("model file \"{}\" ({})", file.name, p.params_source);
    }
    let (Some(params), Some(derived)) = (&p.parameters, &p.derived) else {
        return "hexapod".into();
    };
    let zeta = if params.zeta.iter().all(|z| *z == params.zeta[0]) {
        format!("{}", params.zeta[0])
    } else {
        format!("{:?}", params.zeta)
    };
    let law = match derived.law.as_str() {
        "cubic" => format!("cubic law (γ = {:.6})", derived.gamma),
        other => format!("{other} law"),
    };
    format!(
        "{law}, ζ = {zeta}, η = {} %",
        short(params.excitation.eta * 100.0)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_never_print_hundreds_of_digits() {
        assert_eq!(number(0.0), "0");
        assert_eq!(number(0.01), "0.01");
        assert_eq!(number(-1.0), "-1");
        assert_eq!(number(1e300), "1e300");
        assert_eq!(number(-2.5e-12), "-2.5e-12");
        assert_eq!(number(f64::NAN), "NaN");
    }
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

    #[test]
    fn short4_formats() {
        assert_eq!(short4(0.06250001), "0.0625");
        assert_eq!(short4(10.0), "10");
        assert_eq!(short4(-20.5), "−20.5");
        assert_eq!(short4(0.15812), "0.1581");
    }
}
