//! The JSON data of `qzs-cont figure N` (schema `qzs-cont/figure`, docs/schema.md): the runs that
//! made the figure (each as the `trace` command that reproduces its full document), and per panel
//! the curves as drawn, each with its key numbers (peak, value at the high end, folds, jumps).
//!
//! The figure is drawn from this document alone, so the committed JSON is exactly what the PNG and
//! SVG show. Curve coordinates are rounded to [`SIGNIFICANT`] digits to keep the files small; the
//! key numbers are kept at full precision. Output is deterministic (no timestamps, no timings).

use crate::error::CliError;
use qzs_model::response::document::{BranchKind, Stability};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Significant digits of curve coordinates.
pub const SIGNIFICANT: usize = 7;

/// The whole figure file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FigureDoc {
    /// Always `qzs-cont/figure` (qzs_model::response::document::FIGURE_SCHEMA).
    pub schema: String,
    /// Always qzs_model::response::document::FIGURE_SCHEMA_VERSION.
    pub schema_version: u32,
    /// The paper's figure number (2 to 5).
    pub figure: u32,
    /// Title drawn above the panels.
    pub title: String,
    /// The paper's caption, for comparison.
    pub paper_caption: String,
    /// `qzs-cont`.
    pub tool: String,
    /// The tool's version.
    pub tool_version: String,
    /// `paper` for the built-in parameter set, else the `--params` path as given.
    pub params_source: String,
    /// Figure-wide numbers (e.g. α_QZS and γ for Fig. 2), by name.
    pub facts: BTreeMap<String, f64>,
    /// The computations the curves come from.
    pub runs: Vec<RunDoc>,
    /// Panels (a), (b), … in drawing order.
    pub panels: Vec<PanelDoc>,
}

/// One computation behind the figure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunDoc {
    /// Short identifier curves refer to (`zeta0.01`, …).
    pub id: String,
    /// Label of its curves in the legends.
    pub label: String,
    /// The command that writes this run's full document (`--out F.json`): every point with its
    /// harmonic-balance state and Floquet multipliers. Empty for closed-form curves (Fig. 2).
    pub command: String,
    /// Strut law: `cubic`, `exact` or `linear`.
    pub law: String,
    /// Damping ratio (all six DOFs).
    pub zeta: f64,
    /// Forcing level, fraction of the payload weight.
    pub eta: f64,
    /// Highest harmonic of the balance (1: the paper's first approximation).
    pub harmonics: usize,
    /// Branches traced (1 main; detached branches are appended after it).
    pub branches: usize,
    /// Points over all branches.
    pub points: usize,
}

/// Axis scale of a panel: the drawing layer's own.
pub use crate::plot::Scale;

/// Where a panel's legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LegendPosition {
    /// Upper left corner.
    UpperLeft,
    /// Upper middle.
    UpperMiddle,
    /// Upper right corner.
    UpperRight,
    /// Lower left corner.
    LowerLeft,
}

/// One panel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PanelDoc {
    /// `a`, `b`, … as in the paper.
    pub id: String,
    /// Caption of the panel, e.g. `(a) T(Fz)`.
    pub title: String,
    /// Quantity on the horizontal axis.
    pub x_label: String,
    /// Quantity on the vertical axis.
    pub y_label: String,
    /// Scale of the horizontal axis.
    pub x_scale: Scale,
    /// Legend position hint, kept in the data; the drawn figure has one legend for all its
    /// panels, right of them (`crate::plot::chart`).
    pub legend: LegendPosition,
    /// Curves in drawing order.
    pub curves: Vec<CurveDoc>,
}

/// What a curve shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CurveKind {
    /// A branch of the harmonic balance (`branch`, `branch_kind` say which).
    HarmonicBalance,
    /// The closed-form response of the linear counterpart.
    LinearCounterpart,
    /// A time-domain sweep (paper Eq. 17; `direction` says which).
    TimeDomain,
    /// A strut law or its stiffness (Fig. 2).
    StrutLaw,
}

/// How a curve is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CurveStyle {
    /// Solid where stable (or not classified), dashed where unstable, dotted where marginal,
    /// from `stability`.
    ByStability,
    /// Solid line.
    Solid,
    /// Dashed line.
    Dashed,
    /// Hollow circles (dots for a down sweep).
    Circles,
    /// Hollow squares: time-domain points that are not period-1, drawn over their sweep's markers.
    Squares,
}

/// One curve of a panel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurveDoc {
    /// Legend label.
    pub label: String,
    /// What it shows.
    pub kind: CurveKind,
    /// `id` of the run it comes from (none for the closed-form strut laws of Fig. 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub run: Option<String>,
    /// For `harmonic_balance`: index of the branch in that run's document.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub branch: Option<usize>,
    /// For `harmonic_balance`: `main` or `isola` (a detached branch).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub branch_kind: Option<BranchKind>,
    /// For `time_domain`: `up` or `down`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<String>,
    /// How it is drawn.
    pub style: CurveStyle,
    /// Stroke colour, `#RRGGBB`.
    pub colour: String,
    /// Horizontal coordinates (Ω, or x̄ for Fig. 2), rounded to [`SIGNIFICANT`] digits.
    pub x: Vec<f64>,
    /// Vertical coordinates (T in dB, or f̄ or df̄/dx̄), rounded likewise.
    pub y: Vec<f64>,
    /// For `by_stability`: the label of each vertex; `null` marks a located bifurcation
    /// (fold, branch point, …) between two points, where the line style may change.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub stability: Vec<Option<Stability>>,
    /// Key numbers, from the unrounded data.
    pub key: KeyNumbers,
}

/// A point (x, y).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Xy {
    /// Horizontal coordinate.
    pub x: f64,
    /// Vertical coordinate.
    pub y: f64,
}

/// A jump of a slow sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JumpKey {
    /// `up` or `down`.
    pub direction: String,
    /// Ω where the sweep leaves (predicted: the exit from the stable segment; time domain: the
    /// last frequency before the jump).
    pub from: f64,
    /// Ω where it lands (predicted: the landing solution, null if none is periodic; time domain:
    /// the first frequency after the jump).
    pub to: Option<f64>,
    /// Predicted: `fold`, `branch_point`, `period_doubling` or `neimark_sacker`; time domain:
    /// `detected`.
    pub cause: String,
}

/// Key numbers of a curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KeyNumbers {
    /// Largest y and where (for branches the parabola-refined peak of the summary).
    pub peak: Xy,
    /// The vertex with the largest x (Ω = 10: the high-frequency asymptote).
    pub last: Xy,
    /// For `harmonic_balance`: every located fold of the branch, in arclength order.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub folds: Option<Vec<Xy>>,
    /// For the main branch (predicted, when stability was computed) and for time-domain sweeps
    /// (detected): the jumps of slow sweeps, in sweep order.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jumps: Option<Vec<JumpKey>>,
}

/// `v` rounded to [`SIGNIFICANT`] significant digits.
pub fn round(v: f64) -> f64 {
    if !v.is_finite() || v == 0.0 {
        return v;
    }
    format!("{v:.*e}", SIGNIFICANT - 1).parse().unwrap_or(v)
}

impl FigureDoc {
    /// The document as JSON with a trailing newline: pretty-printed, but every array of scalars
    /// on one line (curves hold thousands of numbers).
    pub fn to_json(&self) -> Result<String, CliError> {
        let text = serde_json::to_string_pretty(self)
            .map_err(|e| CliError::failure(format!("cannot serialise the figure data: {e}")))?;
        let mut out = collapse_scalar_arrays(&text);
        out.push('\n');
        Ok(out)
    }
}

/// Puts every JSON array that holds no array or object on one line, without spaces.
fn collapse_scalar_arrays(text: &str) -> String {
    let bytes = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    let mut in_string = false;
    let mut start = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if in_string {
            if c == b'\\' {
                i += 1;
            } else if c == b'"' {
                in_string = false;
            }
            i += 1;
            continue;
        }
        match c {
            b'"' => in_string = true,
            b'[' => {
                if let Some(end) = scalar_array_end(bytes, i) {
                    out.push_str(&text[start..i]);
                    out.push_str(&compact(&text[i..=end]));
                    i = end + 1;
                    start = i;
                    continue;
                }
            }
            _ => {}
        }
        i += 1;
    }
    out.push_str(&text[start..]);
    out
}

/// Index of the `]` closing the array opened at `open`, if the array holds only scalars.
fn scalar_array_end(bytes: &[u8], open: usize) -> Option<usize> {
    let mut in_string = false;
    let mut j = open + 1;
    while j < bytes.len() {
        let c = bytes[j];
        if in_string {
            if c == b'\\' {
                j += 1;
            } else if c == b'"' {
                in_string = false;
            }
        } else {
            match c {
                b'"' => in_string = true,
                b'[' | b'{' => return None,
                b']' => return Some(j),
                _ => {}
            }
        }
        j += 1;
    }
    None
}

/// `text` without the whitespace outside strings.
fn compact(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut in_string = false;
    let mut escaped = false;
    for c in text.chars() {
        if in_string {
            out.push(c);
            if escaped {
                escaped = false;
            } else if c == '\\' {
                escaped = true;
            } else if c == '"' {
                in_string = false;
            }
        } else if c == '"' {
            in_string = true;
            out.push(c);
        } else if !c.is_whitespace() {
            out.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_arrays_collapse_and_the_json_is_unchanged() {
        let value = serde_json::json!({
            "a": [1.5, null, "x, [y]", -2e-7],
            "b": [{"c": [1, 2]}, [3, 4]],
            "d": "[not an array]"
        });
        let pretty = serde_json::to_string_pretty(&value).unwrap();
        let collapsed = collapse_scalar_arrays(&pretty);
        assert!(
            collapsed.contains(r#""a": [1.5,null,"x, [y]",-2e-7]"#),
            "{collapsed}"
        );
        assert!(collapsed.contains("\"c\": [1,2]"), "{collapsed}");
        assert!(collapsed.contains("[3,4]"), "{collapsed}");
        let back: serde_json::Value = serde_json::from_str(&collapsed).unwrap();
        assert_eq!(back, value);
    }

    #[test]
    fn rounding_keeps_seven_digits() {
        assert_eq!(round(0.078511234567), 0.07851123);
        assert_eq!(round(-33.98112345), -33.98112);
        assert_eq!(round(0.0), 0.0);
    }
}
