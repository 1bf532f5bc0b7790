//! Axis ticks: linear axes get "nice" steps (1, 2 or 5 × 10^k, about five per axis); log axes get
//! labels at 1, 2 and 5 × 10^k when the axis spans at most four decades (at every decade beyond),
//! and unlabelled grid lines at the other integers × 10^k.

/// A tick: its value and, for a labelled one, its text.
#[derive(Debug, Clone, PartialEq)]
pub struct Tick {
    /// Position on the axis (data units).
    pub value: f64,
    /// Label; `None` for a minor (grid-only) tick.
    pub label: Option<String>,
}

/// Largest number of decades a log axis labels at 1, 2 and 5 × 10^k.
const LOG_125_DECADES: f64 = 4.0;

/// `v` with the fewest decimals that show it to 4 significant digits, a true minus sign, and no
/// trailing zeros (`0.05`, `10`, `−20`, `0.0625`).
pub fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v.is_finite() {
            "0".into()
        } else {
            v.to_string()
        };
    }
    let decimals = (3 - v.abs().log10().floor() as i32).clamp(0, 12) as usize;
    let mut s = format!("{v:.decimals$}");
    if s.contains('.') {
        s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    s.replace('-', "−")
}

/// A label for `v` printed with `decimals` decimals.
fn fixed(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    let s = if s
        .trim_start_matches('-')
        .trim_matches(['0', '.'])
        .is_empty()
    {
        "0".to_string()
    } else {
        s
    };
    s.replace('-', "−")
}

/// The nice step (1, 2 or 5 × 10^k) nearest to `span / target` in log scale (the mantissa's
/// thresholds are the geometric means √2, √10, √50).
fn nice_step(span: f64, target: f64) -> f64 {
    let raw = span / target;
    let k = raw.log10().floor();
    let base = 10f64.powf(k);
    let m = raw / base;
    let nice = if m < 2f64.sqrt() {
        1.0
    } else if m < 10f64.sqrt() {
        2.0
    } else if m < 50f64.sqrt() {
        5.0
    } else {
        10.0
    };
    nice * base
}

/// Ticks of a linear axis over `(lo, hi)`, about five, all labelled.
pub fn linear((lo, hi): (f64, f64)) -> Vec<Tick> {
    if !(lo.is_finite()
        && hi.is_finite()
        && hi.partial_cmp(&lo) == Some(std::cmp::Ordering::Greater))
    {
        return Vec::new();
    }
    let step = nice_step(hi - lo, 5.0);
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last)
        .map(|k| {
            let value = k as f64 * step;
            Tick {
                value,
                label: Some(fixed(value, decimals)),
            }
        })
        .collect()
}

/// Ticks of a log axis over `(lo, hi)` (both > 0): m × 10^k for m = 1…9, labelled at m = 1, 2, 5
/// when the axis spans at most [`LOG_125_DECADES`] decades, else at m = 1 only.
pub fn log((lo, hi): (f64, f64)) -> Vec<Tick> {
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return Vec::new();
    }
    let decades = (hi / lo).log10();
    let labelled: &[u32] = if decades <= LOG_125_DECADES {
        &[1, 2, 5]
    } else {
        &[1]
    };
    let (k0, k1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let mut ticks = Vec::new();
    for k in k0..=k1 {
        for m in 1..=9u32 {
            let value = f64::from(m) * 10f64.powi(k);
            // A relative margin so that a range ending exactly on a tick (0.01, 10) keeps it.
            if value < lo * (1.0 - 1e-9) || value > hi * (1.0 + 1e-9) {
                continue;
            }
            let label = labelled
                .contains(&m)
                .then(|| fixed(value, (-k).max(0) as usize));
            ticks.push(Tick { value, label });
        }
    }
    ticks
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(ticks: &[Tick]) -> Vec<String> {
        ticks.iter().filter_map(|t| t.label.clone()).collect()
    }

    #[test]
    fn log_axes_over_three_decades_label_1_2_5() {
        let t = log((0.01, 10.0));
        assert_eq!(
            labels(&t),
            ["0.01", "0.02", "0.05", "0.1", "0.2", "0.5", "1", "2", "5", "10"]
        );
        // 9 per decade over three decades, plus 10 itself.
        assert_eq!(t.len(), 28);
    }

    #[test]
    fn log_axes_over_many_decades_label_decades_only() {
        assert_eq!(
            labels(&log((1e-3, 1e3))),
            ["0.001", "0.01", "0.1", "1", "10", "100", "1000"]
        );
    }

    #[test]
    fn the_strut_range_is_labelled_inside() {
        // Ω 0.2 → 3 (the strut model's range): the labels the old plot lacked.
        assert_eq!(labels(&log((0.2, 3.0))), ["0.2", "0.5", "1", "2"]);
    }

    #[test]
    fn linear_steps_are_nice() {
        assert_eq!(
            labels(&linear((-62.0, 41.0))),
            ["−60", "−40", "−20", "0", "20", "40"]
        );
        assert_eq!(
            labels(&linear((0.055, 0.17))),
            ["0.06", "0.08", "0.10", "0.12", "0.14", "0.16"]
        );
        assert_eq!(
            labels(&linear((-1.0, 1.0))),
            ["−1.0", "−0.5", "0", "0.5", "1.0"]
        );
    }

    #[test]
    fn short_numbers() {
        assert_eq!(short(0.0625), "0.0625");
        assert_eq!(short(0.06250001), "0.0625");
        assert_eq!(short(10.0), "10");
        assert_eq!(short(-20.5), "−20.5");
        assert_eq!(short(0.15812), "0.1581");
    }
}
