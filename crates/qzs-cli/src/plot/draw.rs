//! The renderer: a [`Figure`] to SVG text or PNG bytes through plotters.

use super::fonts::{self, FAMILY};
use super::model::{grid, Entry, Figure, Layer, LegendPosition, Marker, Panel, Sample, Scale};
use super::styles::{self, LineClass};
use super::Format;
use crate::error::CliError;
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

/// Size in the chart, size in the legend, and stroke width of a marker, pixels.
fn marker_sizes(marker: Marker) -> (i32, i32, u32) {
    match marker {
        Marker::Circle => (styles::SWEEP_RADIUS, styles::SWEEP_RADIUS, 1),
        Marker::Cross => (6, 5, 2),
        Marker::Triangle => (5, 5, 2),
    }
}

/// `marker` of `size` at `at` (chart or pixel coordinates).
fn marker_element<DB: DrawingBackend, C: Clone + 'static>(
    marker: Marker,
    at: C,
    size: i32,
    style: ShapeStyle,
) -> DynElement<'static, DB, C> {
    match marker {
        Marker::Circle => Circle::new(at, size, style).into_dyn(),
        Marker::Cross => Cross::new(at, size, style).into_dyn(),
        Marker::Triangle => TriangleMarker::new(at, size, style).into_dyn(),
    }
}

/// The legend sample of `sample`, its left end at `(x, y)`.
fn sample_element<DB: DrawingBackend>(
    sample: Sample,
    (x, y): (i32, i32),
) -> DynElement<'static, DB, (i32, i32)> {
    match sample {
        Sample::Line {
            class,
            colour,
            width,
        } => {
            let (pts, style) = ([(x, y), (x + 24, y)], colour.stroke_width(width));
            match class {
                LineClass::Solid => PathElement::new(pts, style).into_dyn(),
                LineClass::Dashed => DashedPathElement::new(pts, 7, 4, style).into_dyn(),
                LineClass::Dotted => DashedPathElement::new(pts, 2, 3, style).into_dyn(),
            }
        }
        Sample::Marker { marker, colour } => {
            let (_, size, width) = marker_sizes(marker);
            marker_element(marker, (x + 12, y), size, colour.stroke_width(width))
        }
    }
}

/// Mesh, reference line, layers and legend of one panel, for either scale of the x axis.
fn body<'a, DB, X>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, RangedCoordf64>>,
    panel: &Panel,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    styles::mesh_and_reference(
        chart,
        (panel.x_label.as_str(), panel.y_label.as_str()),
        panel.x_range,
    )?;
    for layer in &panel.layers {
        match layer {
            Layer::Line {
                vertices,
                colour,
                width,
            } => {
                let style = colour.stroke_width(*width);
                for (class, pts) in styles::split(vertices) {
                    if pts.len() >= 2 {
                        styles::draw_run(chart, pts, class, style)?;
                    }
                }
            }
            Layer::Markers {
                marker,
                points,
                colour,
            } => {
                let (size, _, width) = marker_sizes(*marker);
                let style = colour.stroke_width(width);
                chart.draw_series(
                    points
                        .iter()
                        .map(|&p| marker_element::<DB, _>(*marker, p, size, style)),
                )?;
            }
        }
    }
    let Some(position) = panel.legend else {
        return Ok(());
    };
    for &Entry { ref label, sample } in &panel.entries {
        chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
            .label(label.as_str())
            .legend(move |p| sample_element::<DB>(sample, p));
    }
    chart
        .configure_series_labels()
        .position(match position {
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
    figure: &Figure,
    panel: &Panel,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (x, y) = (panel.x_range, panel.y_range);
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(panel.title.as_str(), (FAMILY, 20))
        .margin(figure.margin)
        .x_label_area_size(42)
        .y_label_area_size(figure.y_label_area);
    match panel.x_scale {
        Scale::Log => body(
            &mut builder.build_cartesian_2d((x.0..x.1).log_scale(), y.0..y.1)?,
            panel,
        ),
        Scale::Linear => body(&mut builder.build_cartesian_2d(x.0..x.1, y.0..y.1)?, panel),
    }
}

fn draw_figure<DB: DrawingBackend>(
    figure: &Figure,
    root: DrawingArea<DB, Shift>,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let body = root.titled(&figure.title, (FAMILY, 22)).map_err(e)?;
    let areas = body.split_evenly(grid(figure.panels.len()));
    for (panel, area) in figure.panels.iter().zip(&areas) {
        draw_panel(area, figure, panel).map_err(e)?;
    }
    root.present().map_err(e)
}

impl Figure {
    /// The figure as SVG text or PNG bytes (RGB, 8 bit), with the shipped font registered.
    ///
    /// # Errors
    /// When the font cannot be loaded or plotters or the PNG encoder fail.
    pub fn render(&self, format: Format) -> Result<Vec<u8>, CliError> {
        fonts::ensure()?;
        let (w, h) = self.size;
        let fail = |e: String| CliError::failure(format!("cannot draw the plot: {e}"));
        match format {
            Format::Svg => {
                let mut text = String::new();
                draw_figure(
                    self,
                    SVGBackend::with_string(&mut text, (w, h)).into_drawing_area(),
                )
                .map_err(fail)?;
                Ok(text.into_bytes())
            }
            Format::Png => {
                let mut rgb = vec![0u8; (w * h * 3) as usize];
                draw_figure(
                    self,
                    BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area(),
                )
                .map_err(fail)?;
                let mut out = Vec::new();
                let mut encoder = png::Encoder::new(&mut out, w, h);
                encoder.set_color(png::ColorType::Rgb);
                encoder.set_depth(png::BitDepth::Eight);
                let mut writer = encoder.write_header().map_err(|e| fail(e.to_string()))?;
                writer
                    .write_image_data(&rgb)
                    .map_err(|e| fail(e.to_string()))?;
                writer.finish().map_err(|e| fail(e.to_string()))?;
                Ok(out)
            }
        }
    }
}
