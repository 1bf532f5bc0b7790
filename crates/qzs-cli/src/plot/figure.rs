//! Drawing of a [`FigureDoc`] (`qzs-cont figure N`): a grid of panels, each with its labelled
//! curves. Branch curves use the line classes of every other plot of the tool
//! ([`styles::split`]: solid where stable, dashed where unstable, dotted where marginal), so a
//! detached branch appended to a panel is drawn like the main one.

use super::fonts::FAMILY;
use super::styles::{self, class_of, LineClass, Vertex};
use super::{panels, Drawing, Format};
use crate::error::CliError;
use crate::output::figure::{CurveDoc, CurveStyle, FigureDoc, LegendPosition, PanelDoc, Scale};
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

/// Title height in pixels.
const TITLE: u32 = 44;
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

fn legend_sample<DB: DrawingBackend>(
    class: LineClass,
    style: ShapeStyle,
    (x, y): (i32, i32),
) -> DynElement<'static, DB, (i32, i32)> {
    let pts = [(x, y), (x + 24, y)];
    match class {
        LineClass::Solid => PathElement::new(pts, style).into_dyn(),
        LineClass::Dashed => DashedPathElement::new(pts, 7, 4, style).into_dyn(),
        LineClass::Dotted => DashedPathElement::new(pts, 2, 3, style).into_dyn(),
    }
}

/// Curves, legend and reference line of one panel, for either scale of the Ω axis.
fn body<'a, DB, X>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, RangedCoordf64>>,
    panel: &PanelDoc,
    (xlo, xhi): (f64, f64),
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    styles::mesh_and_reference(
        chart,
        (panel.x_label.as_str(), panel.y_label.as_str()),
        (xlo, xhi),
    )?;
    let mut used = [false; 3];
    for curve in &panel.curves {
        let style = colour(&curve.colour).stroke_width(WIDTH);
        let line = |class: LineClass| -> Vec<(LineClass, Vec<(f64, f64)>)> {
            let pts = curve
                .x
                .iter()
                .zip(&curve.y)
                .map(|(&x, &y)| (x, y))
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect();
            vec![(class, pts)]
        };
        let runs = match curve.style {
            CurveStyle::ByStability => styles::split(&vertices(curve)),
            CurveStyle::Solid => line(LineClass::Solid),
            CurveStyle::Dashed => line(LineClass::Dashed),
            CurveStyle::Circles => {
                let marker = colour(&curve.colour).stroke_width(1);
                let circles = curve
                    .x
                    .iter()
                    .zip(&curve.y)
                    .filter(|(x, y)| x.is_finite() && y.is_finite())
                    .map(|(&x, &y)| Circle::new((x, y), styles::SWEEP_RADIUS, marker));
                chart
                    .draw_series(circles)?
                    .label(curve.label.as_str())
                    .legend(move |(x, y)| Circle::new((x + 12, y), styles::SWEEP_RADIUS, marker));
                continue;
            }
        };
        for (class, pts) in runs {
            if pts.len() < 2 {
                continue;
            }
            if curve.style == CurveStyle::ByStability {
                used[class as usize] = true;
            }
            styles::draw_run(chart, pts, class, style)?;
        }
        let sample = match curve.style {
            CurveStyle::Dashed => LineClass::Dashed,
            _ => LineClass::Solid,
        };
        chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
            .label(curve.label.as_str())
            .legend(move |p| legend_sample::<DB>(sample, style, p));
    }
    for (class, text) in [
        (LineClass::Dashed, "unstable (dashed)"),
        (LineClass::Dotted, "marginal (dotted)"),
    ] {
        if used[class as usize] {
            let style = CLASS_SAMPLE.stroke_width(WIDTH);
            chart
                .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
                .label(text)
                .legend(move |p| legend_sample::<DB>(class, style, p));
        }
    }
    chart
        .configure_series_labels()
        .position(match panel.legend {
            LegendPosition::UpperLeft => SeriesLabelPosition::UpperLeft,
            LegendPosition::UpperMiddle => SeriesLabelPosition::UpperMiddle,
            LegendPosition::UpperRight => SeriesLabelPosition::UpperRight,
            LegendPosition::LowerLeft => SeriesLabelPosition::LowerLeft,
        })
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(0x88, 0x88, 0x88))
        .label_font((FAMILY, 13))
        .draw()?;
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &PanelDoc,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (x, y) = ranges(panel);
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(panel.title.as_str(), (FAMILY, 20))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(62);
    match panel.x_scale {
        Scale::Log => {
            let mut chart = builder.build_cartesian_2d((x.0..x.1).log_scale(), y.0..y.1)?;
            body(&mut chart, panel, x)
        }
        Scale::Linear => {
            let mut chart = builder.build_cartesian_2d(x.0..x.1, y.0..y.1)?;
            body(&mut chart, panel, x)
        }
    }
}

impl Drawing for FigureDoc {
    fn size(&self) -> (u32, u32) {
        let (rows, cols) = panels::grid(self.panels.len());
        let (w, h) = panel_size(self.panels.len());
        (w * cols as u32, h * rows as u32 + TITLE)
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), String> {
        let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        root.fill(&WHITE).map_err(e)?;
        let body = root.titled(&self.title, (FAMILY, 22)).map_err(e)?;
        let areas = body.split_evenly(panels::grid(self.panels.len()));
        for (panel, area) in self.panels.iter().zip(&areas) {
            draw_panel(area, panel).map_err(e)?;
        }
        root.present().map_err(e)
    }
}

/// Renders the figure to bytes in `format`.
pub fn render(figure: &FigureDoc, format: Format) -> Result<Vec<u8>, CliError> {
    super::encode(figure, format)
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
