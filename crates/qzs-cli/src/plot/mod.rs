//! The drawing layer: a [`Figure`] ([`scene`]) drawn as SVG by plotters ([`chart`]) and
//! rasterised from that SVG by resvg ([`raster`]), so both formats show the same picture. It
//! knows no document: what each figure shows is built in `crate::figures`.

pub mod chart;
mod raster;
pub mod scene;
pub mod text;
pub mod ticks;

use crate::error::CliError;
pub use scene::{Entry, Figure, Layer, LineClass, Look, Marker, Panel, Rgb, Scale};
use std::path::Path;

/// Output format of a plot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Scalable vector graphics.
    Svg,
    /// Portable network graphics (RGB, 8 bit), the SVG rasterised.
    Png,
    /// One self-contained interactive HTML page (trace and sweep documents only).
    Html,
}

/// The format named by the extension of `path`; `arg` names the option, for the error.
pub fn format_of(arg: &str, path: &Path) -> Result<Format, CliError> {
    match crate::atomic::output_extension(arg, path, &["svg", "png", "html"])? {
        "svg" => Ok(Format::Svg),
        "png" => Ok(Format::Png),
        _ => Ok(Format::Html),
    }
}

impl Figure {
    /// The figure as SVG text or PNG bytes.
    ///
    /// # Errors
    /// When rasterising fails, or for [`Format::Html`], which only documents have.
    pub fn render(&self, format: Format) -> Result<Vec<u8>, CliError> {
        let svg = || {
            self.to_svg()
                .map_err(|e| CliError::failure(format!("cannot draw the plot: {e}")))
        };
        match format {
            Format::Svg => Ok(svg()?.into_bytes()),
            Format::Png => raster::png(&svg()?),
            Format::Html => Err(CliError::failure(
                "an HTML page is drawn from a trace or sweep document, not from a figure",
            )),
        }
    }
}
