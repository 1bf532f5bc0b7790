//! The figure of a backbone (qzs_model::response::nonlinear_modes): the modal frequency ω and
//! the modal damping ratio against the modal amplitude a (log scale), the linearised ω₀ dotted,
//! the turning points in amplitude marked.

use super::document::CELL;
use super::panels::{add_entry, add_markers};
use super::styles::MAIN_COLOUR;
use crate::plot::{Axis, Entry, Figure, Layer, LineClass, Look, Marker, Panel, Rgb, Scale};
use qzs_model::response::nonlinear_modes::{ModePointDoc, ModesDocument};

/// Colour of the linearised frequency's line and of the turning points.
const REFERENCE: Rgb = Rgb(0x55, 0x55, 0x55);

/// The range of `values` padded by 6 % of its width, and at least by 5 % of the largest |value|
/// and by 10⁻³: a conservative mode's damping ratio, zero to round-off, is drawn as zero.
fn padded(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if hi < lo {
        return (0.0, 1.0);
    }
    let pad = (0.06 * (hi - lo))
        .max(0.05 * lo.abs().max(hi.abs()))
        .max(1e-3);
    (lo - pad, hi + pad)
}

/// The panel of `value` against a, with the line `reference` (a constant) when given.
fn panel(
    doc: &ModesDocument,
    (title, y_label): (&str, &str),
    value: fn(&ModePointDoc) -> f64,
    reference: Option<f64>,
    legend: &mut Vec<Entry>,
) -> Panel {
    let line = Look::Line {
        class: LineClass::Solid,
        colour: MAIN_COLOUR,
        width: 2,
    };
    let points: Vec<(f64, f64)> = doc.points.iter().map(|p| (p.amplitude, value(p))).collect();
    let (a_lo, a_hi) = doc
        .points
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), p| {
            (lo.min(p.amplitude), hi.max(p.amplitude))
        });
    let f = ((a_hi / a_lo).ln().max(1e-6) * 0.015).exp();
    let x_range = (a_lo / f, a_hi * f);
    let y_range = padded(points.iter().map(|p| p.1).chain(reference));
    let mut layers = Vec::new();
    if let Some(r) = reference {
        let look = Look::Line {
            class: LineClass::Dotted,
            colour: REFERENCE,
            width: 1,
        };
        layers.push(Layer {
            look,
            points: vec![(x_range.0, r), (x_range.1, r)],
        });
        add_entry(
            legend,
            Entry {
                label: "linearised ω_0".into(),
                look,
            },
        );
    }
    layers.push(Layer { look: line, points });
    add_entry(
        legend,
        Entry {
            label: format!("mode {}", doc.mode),
            look: line,
        },
    );
    let turns = doc
        .turning_points
        .iter()
        .map(|t| (t.amplitude, value(t)))
        .collect();
    let marker = (Marker::Triangle, REFERENCE);
    add_markers(
        &mut layers,
        legend,
        marker,
        turns,
        "turning point in a".into(),
    );
    Panel {
        title: title.into(),
        x_label: "modal amplitude a".into(),
        y_label: y_label.into(),
        x: Axis {
            scale: Scale::Log,
            range: x_range,
        },
        y: Axis {
            scale: Scale::Linear,
            range: y_range,
        },
        zero_line: reference.is_none(),
        band: None,
        layers,
    }
}

impl Figure {
    /// The figure of a backbone (module documentation).
    pub fn of_modes(doc: &ModesDocument) -> Figure {
        let mut legend = Vec::new();
        let panels = vec![
            panel(
                doc,
                ("backbone", "modal frequency ω"),
                |p| p.omega,
                Some(doc.linear.omega),
                &mut legend,
            ),
            panel(
                doc,
                ("modal damping", "modal damping ratio D"),
                |p| p.damping_ratio,
                None,
                &mut legend,
            ),
        ];
        Figure {
            title: format!(
                "Nonlinear mode {} · {} · harmonic balance H = {}",
                doc.mode,
                crate::plot::text::literal(&crate::output::format::model_phrase(&doc.provenance)),
                doc.provenance.harmonics.max_harmonic
            ),
            cell: CELL,
            panels,
            columns: 2,
            legend,
        }
    }
}
