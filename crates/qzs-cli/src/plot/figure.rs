//! A [`FigureDoc`] (`qzs-cont figure N`) as a [`Figure`]: a grid of panels, each with its labelled
//! curves. Branch curves use the line classes of every other plot of the tool
//! ([`styles::split`]: solid where stable, dashed where unstable, dotted where marginal), so a
//! detached branch appended to a panel is drawn like the main one.

use super::model::{self, Entry, Figure, Layer, Marker, Panel, Sample, Scale};
use super::styles::{class_of, LineClass, Vertex};
use crate::output::figure::{CurveDoc, CurveStyle, FigureDoc, PanelDoc};
use plotters::style::RGBColor;

/// Stroke width of every line.
const WIDTH: u32 = 2;
/// Colour of the legend samples of the line classes.
const CLASS_SAMPLE: RGBColor = RGBColor(0x44, 0x44, 0x44);

/// Panel size in pixels: larger when there are few panels.
fn panel_size(n: usize) -> (u32, u32) {
    if n <= 2 {
        (640, 470)
    } else {
        (520, 400)
    }
}

/// `#RRGGBB` as a colour (black if malformed).
fn colour(text: &str) -> RGBColor {
    let hex = text.trim_start_matches('#');
    let byte = |k: usize| {
        hex.get(k..k + 2)
            .and_then(|h| u8::from_str_radix(h, 16).ok())
            .unwrap_or(0)
    };
    RGBColor(byte(0), byte(2), byte(4))
}

/// Vertices of a curve drawn by stability.
fn vertices(curve: &CurveDoc) -> Vec<Vertex> {
    curve
        .x
        .iter()
        .zip(&curve.y)
        .enumerate()
        .map(|(i, (&x, &y))| Vertex {
            x,
            y,
            class: match curve.stability.get(i) {
                Some(label) => label.map(class_of),
                None => Some(LineClass::Solid),
            },
        })
        .filter(|v| v.x.is_finite() && v.y.is_finite())
        .collect()
}

/// Ranges of both axes over every curve of the panel; the vertical one includes 0 and is padded.
fn ranges(panel: &PanelDoc) -> ((f64, f64), (f64, f64)) {
    let (mut xlo, mut xhi) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut ylo, mut yhi) = (0.0_f64, 0.0_f64);
    for c in &panel.curves {
        for (&x, &y) in c.x.iter().zip(&c.y) {
            let x_ok = x.is_finite() && (panel.x_scale == Scale::Linear || x > 0.0);
            if x_ok && y.is_finite() {
                xlo = xlo.min(x);
                xhi = xhi.max(x);
                ylo = ylo.min(y);
                yhi = yhi.max(y);
            }
        }
    }
    if xhi.partial_cmp(&xlo) != Some(std::cmp::Ordering::Greater) {
        (xlo, xhi) = (1.0, 10.0);
    }
    let pad = 0.06 * (yhi - ylo);
    let pad = if pad > 0.0 { pad } else { 1.0 };
    ((xlo, xhi), (ylo - pad, yhi + pad))
}

/// One panel: a layer and a legend entry per curve, then an entry per line class other than solid
/// that a curve drawn by stability uses.
fn panel(p: &PanelDoc) -> Panel {
    let (x_range, y_range) = ranges(p);
    let mut layers = Vec::new();
    let mut entries = Vec::new();
    let mut used = [false; 3];
    for curve in &p.curves {
        let colour = colour(&curve.colour);
        let line = |class| Sample::Line {
            class,
            colour,
            width: WIDTH,
        };
        let (layer, sample) = match curve.style {
            CurveStyle::Circles => {
                let marker = Marker::Circle;
                let points = curve
                    .x
                    .iter()
                    .zip(&curve.y)
                    .filter(|(x, y)| x.is_finite() && y.is_finite())
                    .map(|(&x, &y)| (x, y))
                    .collect();
                let layer = Layer::Markers {
                    marker,
                    points,
                    colour,
                };
                (layer, Sample::Marker { marker, colour })
            }
            style => {
                let (vertices, sample) = match style {
                    CurveStyle::Dashed => (
                        model::plain(LineClass::Dashed, &curve.x, &curve.y),
                        LineClass::Dashed,
                    ),
                    CurveStyle::ByStability => {
                        let vertices = vertices(curve);
                        for (class, pts) in super::styles::split(&vertices) {
                            used[class as usize] |= pts.len() >= 2;
                        }
                        (vertices, LineClass::Solid)
                    }
                    _ => (
                        model::plain(LineClass::Solid, &curve.x, &curve.y),
                        LineClass::Solid,
                    ),
                };
                let layer = Layer::Line {
                    vertices,
                    colour,
                    width: WIDTH,
                };
                (layer, line(sample))
            }
        };
        layers.push(layer);
        entries.push(Entry {
            label: curve.label.clone(),
            sample,
        });
    }
    for (class, text) in [
        (LineClass::Dashed, "unstable (dashed)"),
        (LineClass::Dotted, "marginal (dotted)"),
    ] {
        if used[class as usize] {
            entries.push(Entry {
                label: text.into(),
                sample: Sample::Line {
                    class,
                    colour: CLASS_SAMPLE,
                    width: WIDTH,
                },
            });
        }
    }
    Panel {
        title: p.title.clone(),
        x_label: p.x_label.clone(),
        y_label: p.y_label.clone(),
        x_scale: p.x_scale,
        x_range,
        y_range,
        legend: Some(p.legend),
        layers,
        entries,
    }
}

impl Figure {
    /// The plot of a figure document: its title and panels, drawn from the document alone.
    pub fn of_figure_doc(doc: &FigureDoc) -> Figure {
        let (rows, cols) = model::grid(doc.panels.len());
        let (w, h) = panel_size(doc.panels.len());
        Figure {
            title: doc.title.clone(),
            size: (w * cols as u32, h * rows as u32 + model::TITLE),
            margin: 12,
            y_label_area: 62,
            panels: doc.panels.iter().map(panel).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_parse() {
        assert_eq!(colour("#1F77B4"), RGBColor(0x1F, 0x77, 0xB4));
        assert_eq!(colour("bad"), RGBColor(0xBA, 0, 0));
    }
}
