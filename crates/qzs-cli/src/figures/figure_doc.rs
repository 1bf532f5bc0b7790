//! A [`FigureDoc`] (`qzs-cont figure N`) as a [`Figure`]: a grid of panels, each with its labelled
//! curves, and one legend for the figure. Branch curves use the line classes of every other plot
//! of the tool ([`styles::split`]: solid where stable, dashed where unstable, dotted where
//! marginal), so a detached branch appended to a panel is drawn like the main one. Time-domain
//! down sweeps are drawn as dots (inside the up sweep's circles where the two agree). Where a
//! panel's branches fold, a detail panel zooms on the fold band ([`panels::with_details`]).

use super::panels;
use super::schema::{CurveDoc, CurveKind, CurveStyle, FigureDoc, PanelDoc};
use super::styles::{self, class_of, Vertex};
use crate::plot::{Axis, Entry, Figure, Layer, LineClass, Look, Marker, Panel, Rgb, Scale};

/// Stroke width of every line.
const WIDTH: u32 = 2;

/// Cell size of a panel in pixels: larger when there are few panels.
fn cell_size(n: usize) -> (u32, u32) {
    if n <= 2 {
        (600, 430)
    } else {
        (500, 360)
    }
}

/// The Ω band from the lowest to the highest fold of the panel's branch curves.
fn fold_band(panel: &PanelDoc) -> Option<(f64, f64)> {
    panel
        .curves
        .iter()
        .filter(|c| c.kind == CurveKind::HarmonicBalance)
        .flat_map(|c| c.key.folds.iter().flatten())
        .map(|f| f.x)
        .filter(|x| x.is_finite() && *x > 0.0)
        .fold(None, |b: Option<(f64, f64)>, w| {
            Some(b.map_or((w, w), |(lo, hi)| (lo.min(w), hi.max(w))))
        })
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
    } else if panel.x_scale == Scale::Log {
        // 1.5 % of the log width on each side: a marker at either end is drawn whole.
        let f = ((xhi / xlo).ln() * 0.015).exp();
        (xlo, xhi) = (xlo / f, xhi * f);
    }
    let pad = 0.06 * (yhi - ylo);
    let pad = if pad > 0.0 { pad } else { 1.0 };
    ((xlo, xhi), (ylo - pad, yhi + pad))
}

/// One panel: a layer per curve; a legend entry per curve, then one per line class other than
/// solid that a curve drawn by stability uses, added to `legend`.
fn panel(p: &PanelDoc, legend: &mut Vec<Entry>) -> Panel {
    let (x_range, y_range) = ranges(p);
    let mut layers = Vec::new();
    let mut used = [false; 3];
    for curve in &p.curves {
        let colour = Rgb::parse(&curve.colour);
        let line = |class| Look::Line {
            class,
            colour,
            width: WIDTH,
        };
        let points = || panels::finite(&curve.x, &curve.y);
        let look = match curve.style {
            CurveStyle::Circles | CurveStyle::Squares => {
                let marker = match (curve.style, curve.direction.as_deref()) {
                    (CurveStyle::Squares, _) => Marker::Square,
                    (_, Some("down")) => Marker::Dot,
                    _ => Marker::Circle,
                };
                let look = Look::Markers { marker, colour };
                layers.push(Layer {
                    look,
                    points: points(),
                });
                look
            }
            CurveStyle::ByStability => {
                let runs = styles::layers(&vertices(curve), colour, WIDTH);
                for run in runs.iter().filter(|r| r.points.len() >= 2) {
                    if let Look::Line { class, .. } = run.look {
                        used[class as usize] = true;
                    }
                }
                layers.extend(runs);
                line(LineClass::Solid)
            }
            style => {
                let class = match style {
                    CurveStyle::Dashed => LineClass::Dashed,
                    _ => LineClass::Solid,
                };
                layers.push(Layer {
                    look: line(class),
                    points: points(),
                });
                line(class)
            }
        };
        panels::add_entry(
            legend,
            Entry {
                label: curve.label.clone(),
                look,
            },
        );
    }
    panels::add_class_entries(legend, [false, used[1], used[2]], WIDTH);
    Panel {
        title: p.title.clone(),
        x_label: p.x_label.clone(),
        y_label: p.y_label.clone(),
        x: Axis {
            scale: p.x_scale,
            range: x_range,
        },
        y: Axis {
            scale: Scale::Linear,
            range: y_range,
        },
        zero_line: p.x_scale == Scale::Log,
        band: fold_band(p),
        layers,
    }
}

impl Figure {
    /// The plot of a figure document: its title and panels, drawn from the document alone.
    pub fn of_figure_doc(doc: &FigureDoc) -> Figure {
        let mut legend = Vec::new();
        let panels = doc.panels.iter().map(|p| panel(p, &mut legend)).collect();
        panels::with_details(Figure {
            title: doc.title.clone(),
            cell: cell_size(doc.panels.len()),
            panels,
            columns: panels::grid(doc.panels.len()).1,
            legend,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sweeps_are_circles_up_dots_down_and_squares_where_not_period_1() {
        use crate::commands::figure::{curve, with_points};
        let sweep = |style, direction: &str| {
            let mut c = with_points(
                curve(
                    format!("{direction} {style:?}"),
                    CurveKind::TimeDomain,
                    style,
                    "#000000",
                ),
                vec![0.1, 1.0],
                vec![-1.0, -2.0],
            );
            c.direction = Some(direction.into());
            c
        };
        let doc = PanelDoc {
            id: "a".into(),
            title: "(a) T(Fz)".into(),
            x_label: "Ω".into(),
            y_label: "T(Fz) [dB]".into(),
            x_scale: Scale::Log,
            legend: super::super::schema::LegendPosition::LowerLeft,
            curves: vec![
                sweep(CurveStyle::Circles, "up"),
                sweep(CurveStyle::Circles, "down"),
                sweep(CurveStyle::Squares, "down"),
            ],
        };
        let mut legend = Vec::new();
        let markers: Vec<Marker> = panel(&doc, &mut legend)
            .layers
            .iter()
            .filter_map(|l| match l.look {
                Look::Markers { marker, .. } => Some(marker),
                Look::Line { .. } | Look::Area { .. } => None,
            })
            .collect();
        assert_eq!(markers, [Marker::Circle, Marker::Dot, Marker::Square]);
        assert_eq!(legend.len(), 3);
    }

    #[test]
    fn colours_parse() {
        assert_eq!(Rgb::parse("#1F77B4"), Rgb(0x1F, 0x77, 0xB4));
        assert_eq!(Rgb::parse("bad"), Rgb(0xBA, 0, 0));
        assert_eq!(Rgb(0x1F, 0x77, 0xB4).hex(), "#1F77B4");
    }
}
