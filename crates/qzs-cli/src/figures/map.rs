//! The figure of a design map (qzs_model::response::map): one log–log panel over (ζ, η) with the
//! regions where slow sweeps jump and where isolas may exist shaded, the curves of cusps, isola
//! births and mergers, the codimension-2 brackets, and the paper's cases marked.
//!
//! A region's edge at each η sample is the summary's smallest ζ over all DOFs (the window's
//! upper ζ where folds remain there), joined straight in log–log between samples.

use super::panels::{add_entry, add_markers};
use crate::output::format::short4;
use crate::plot::{Axis, Entry, Figure, Layer, LineClass, Look, Marker, Panel, Rgb, Scale};
use qzs_model::response::map::{MapDocument, MapPointKind, SummaryRow};

/// The paper's cases (ζ, η) with their figures: Figs. 4 and 5 at ζ = 0.01, Fig. 3 at ζ = 0.1.
const PAPER_CASES: [(f64, f64); 3] = [(0.01, 0.01), (0.01, 0.1), (0.1, 0.01)];

/// Colour and legend text of each kind of curve.
fn curve_style(kind: MapPointKind) -> (Rgb, &'static str) {
    match kind {
        MapPointKind::Cusp => (Rgb(0xD6, 0x27, 0x28), "cusp (a fold pair is born)"),
        MapPointKind::IsolaBirth => (Rgb(0x2C, 0xA0, 0x2C), "isola birth"),
        MapPointKind::Merger => (Rgb(0x94, 0x67, 0xBD), "merger (isola joins a branch)"),
    }
}

/// The edge of a region: per grid η, the largest over DOFs of `of` (the window's top where folds
/// remain above it), in % for η.
fn edge(doc: &MapDocument, of: fn(&SummaryRow) -> Option<f64>) -> Vec<(f64, f64)> {
    let top = doc.provenance.zeta[1];
    let grid: Vec<f64> = doc
        .samples
        .iter()
        .filter(|s| s.index < doc.provenance.eta_points)
        .map(|s| s.eta)
        .collect();
    grid.iter()
        .filter_map(|&eta| {
            let rows: Vec<&SummaryRow> = doc.summary.iter().filter(|r| r.eta == eta).collect();
            let zeta = match rows.iter().any(|r| r.above_window) {
                true => Some(top),
                false => rows.iter().filter_map(|r| of(r)).reduce(f64::max),
            };
            zeta.map(|z| (z, 100.0 * eta))
        })
        .collect()
}

/// The polygon between the window's left edge and `edge`.
fn region(edge: &[(f64, f64)], left: f64) -> Vec<(f64, f64)> {
    let mut v: Vec<(f64, f64)> = edge.to_vec();
    if let (Some(first), Some(last)) = (edge.first(), edge.last()) {
        v.push((left, last.1));
        v.push((left, first.1));
    }
    v
}

impl Figure {
    /// The figure of a design map (module documentation).
    pub fn of_map(doc: &MapDocument) -> Figure {
        let p = &doc.provenance;
        let (x_range, y_range) = ((p.zeta[0], p.zeta[1]), (100.0 * p.eta[0], 100.0 * p.eta[1]));
        let mut layers = Vec::new();
        let mut legend: Vec<Entry> = Vec::new();
        let regions = [
            (
                edge(doc, |r| r.zeta_no_jumps),
                Rgb(0xD6, 0x27, 0x28),
                "slow sweeps jump (folds)",
            ),
            (
                edge(doc, |r| r.zeta_no_isolas),
                Rgb(0x2C, 0xA0, 0x2C),
                "isolas possible",
            ),
        ];
        for (edge, colour, label) in regions {
            if edge.len() >= 2 {
                layers.push(Layer {
                    look: Look::Area {
                        colour,
                        opacity: 0.12,
                    },
                    points: region(&edge, x_range.0),
                });
                add_entry(
                    &mut legend,
                    Entry {
                        label: label.into(),
                        look: Look::Area {
                            colour,
                            opacity: 0.25,
                        },
                    },
                );
            }
        }
        add_entry(
            &mut legend,
            Entry {
                label: "single-valued, no isolas (white)".into(),
                look: Look::Area {
                    colour: Rgb(0xFF, 0xFF, 0xFF),
                    opacity: 1.0,
                },
            },
        );
        for curve in &doc.curves {
            let (colour, label) = curve_style(curve.kind);
            let points: Vec<(f64, f64)> = curve
                .points
                .iter()
                .map(|q| (q.zeta, 100.0 * q.eta))
                .collect();
            let look = Look::Line {
                class: LineClass::Solid,
                colour,
                width: 1,
            };
            layers.push(Layer {
                look,
                points: points.clone(),
            });
            layers.push(Layer {
                look: Look::Markers {
                    marker: Marker::Dot,
                    colour,
                },
                points,
            });
            let label = label.into();
            add_entry(&mut legend, Entry { label, look });
        }
        let dark = Rgb(0x22, 0x22, 0x22);
        let codim2: Vec<(f64, f64)> = doc
            .codim2
            .iter()
            .map(|c| {
                (
                    (c.zeta[0] * c.zeta[1]).sqrt(),
                    100.0 * (c.eta[0] * c.eta[1]).sqrt(),
                )
            })
            .collect();
        add_markers(
            &mut layers,
            &mut legend,
            (Marker::Diamond, dark),
            codim2,
            "codimension 2 (curves meet, bracketed in η)".into(),
        );
        let bounds: Vec<(f64, f64)> = doc
            .samples
            .iter()
            .filter(|x| x.index < p.eta_points)
            .filter_map(|x| x.stability.as_ref().map(|b| (b.zeta[1], 100.0 * x.eta)))
            .collect();
        if bounds.len() >= 2 {
            let colour = Rgb(0x1F, 0x77, 0xB4);
            layers.push(Layer {
                look: Look::Area {
                    colour,
                    opacity: 0.10,
                },
                points: region(&bounds, x_range.0),
            });
            let look = Look::Line {
                class: LineClass::Dashed,
                colour,
                width: 2,
            };
            layers.push(Layer {
                look,
                points: bounds,
            });
            let label =
                "stability lost at a branch point, period doubling or Neimark–Sacker point".into();
            add_entry(&mut legend, Entry { label, look });
        }
        let inside = |&(z, e): &(f64, f64)| {
            z >= x_range.0 && z <= x_range.1 && 100.0 * e >= y_range.0 && 100.0 * e <= y_range.1
        };
        let cases: Vec<(f64, f64)> = PAPER_CASES
            .iter()
            .filter(|c| inside(c))
            .map(|&(z, e)| (z, 100.0 * e))
            .collect();
        add_markers(
            &mut layers,
            &mut legend,
            (Marker::Square, dark),
            cases,
            "the paper's cases (ζ = 0.01; η = 1 %, 10 %)".into(),
        );
        Figure {
            title: format!(
                "design map, harmonic balance H = {}, Ω {} to {}",
                p.harmonics,
                short4(p.omega[0]),
                short4(p.omega[1])
            ),
            cell: (620, 480),
            panels: vec![Panel {
                title: "where the main branch folds and where isolas are born".into(),
                x_label: "damping ratio ζ".into(),
                y_label: "excitation level η (%)".into(),
                x: Axis {
                    scale: Scale::Log,
                    range: x_range,
                },
                y: Axis {
                    scale: Scale::Log,
                    range: y_range,
                },
                zero_line: false,
                band: None,
                layers,
            }],
            columns: 1,
            legend,
        }
    }
}
