//! Figures through plotters, SVG or PNG by the output file's extension.

pub mod figure;
mod fonts;
pub mod panels;
pub mod styles;

use crate::error::CliError;
use crate::output::json::Document;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Output format of a figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Scalable vector graphics.
    Svg,
    /// Portable network graphics (RGB, 8 bit).
    Png,
}

/// The format named by the extension of `path`; `arg` names the option, for the error.
pub fn format_of(arg: &str, path: &Path) -> Result<Format, CliError> {
    match crate::atomic::output_extension(arg, path, &["svg", "png"])? {
        "svg" => Ok(Format::Svg),
        _ => Ok(Format::Png),
    }
}

/// Panel size in pixels, and the height of the figure title.
const PANEL: (u32, u32) = (520, 400);
const TITLE: u32 = 44;
/// Narrowest figure: the title (about 80 characters at 22 px) must fit over a single panel.
const MIN_WIDTH: u32 = 900;

fn size(n: usize) -> (u32, u32) {
    let (rows, cols) = panels::grid(n);
    (
        (PANEL.0 * cols as u32).max(MIN_WIDTH),
        PANEL.1 * rows as u32 + TITLE,
    )
}

fn title(doc: &Document) -> String {
    let p = &doc.provenance;
    let what = if p.strut_model.is_some() {
        "Force transmissibility"
    } else {
        "Force/moment transmissibility"
    };
    format!(
        "{what} · {} · H = {}",
        p.model_phrase(),
        p.harmonics.max_harmonic
    )
}

fn draw_all<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    doc: &Document,
    dofs: &[usize],
    linear: bool,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let body = root.titled(&title(doc), (fonts::FAMILY, 22)).map_err(e)?;
    let omega = panels::omega_range(doc, linear);
    let areas = body.split_evenly(panels::grid(dofs.len()));
    for (k, (&d, area)) in dofs.iter().zip(&areas).enumerate() {
        panels::draw(area, doc, d, omega, linear, k == 0).map_err(e)?;
    }
    root.present().map_err(e)
}

/// Something drawn on one drawing area of a fixed size, by any plotters backend.
pub trait Drawing {
    /// Size in pixels.
    fn size(&self) -> (u32, u32);
    /// Draws into `root` (the whole area).
    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), String>;
}

struct TraceDrawing<'a> {
    doc: &'a Document,
    dofs: &'a [usize],
    linear: bool,
}

impl Drawing for TraceDrawing<'_> {
    fn size(&self) -> (u32, u32) {
        size(self.dofs.len())
    }
    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), String> {
        draw_all(root, self.doc, self.dofs, self.linear)
    }
}

/// Renders the figure of `dofs` (indices into `doc.dofs`) to bytes in `format`.
pub fn render(
    doc: &Document,
    dofs: &[usize],
    linear: bool,
    format: Format,
) -> Result<Vec<u8>, CliError> {
    encode(&TraceDrawing { doc, dofs, linear }, format)
}

/// Renders `drawing` to SVG text or PNG bytes (with the shipped font registered).
pub fn encode(drawing: &impl Drawing, format: Format) -> Result<Vec<u8>, CliError> {
    fonts::ensure()?;
    let (w, h) = drawing.size();
    let fail = |e: String| CliError::failure(format!("cannot draw the plot: {e}"));
    match format {
        Format::Svg => {
            let mut text = String::new();
            drawing
                .draw(SVGBackend::with_string(&mut text, (w, h)).into_drawing_area())
                .map_err(fail)?;
            Ok(text.into_bytes())
        }
        Format::Png => {
            let mut rgb = vec![0u8; (w * h * 3) as usize];
            drawing
                .draw(BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area())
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
