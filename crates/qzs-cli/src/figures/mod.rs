//! What each figure shows: a trace or sweep document ([`document`]), a figure file of
//! `qzs-cont figure N` ([`figure_doc`], its schema in [`schema`]), a design map ([`map`]) or a
//! backbone of `qzs-cont nma` ([`modes`]) made a
//! [`Figure`] of the drawing layer (`crate::plot`), with the tool's colours, line classes by
//! stability and markers ([`styles`]) and detail panels over fold bands ([`panels`]); and the
//! interactive HTML page of a trace or sweep document ([`html`]), with every number a hover
//! readout needs.

pub mod document;
pub mod figure_doc;
pub mod html;
pub mod map;
pub mod modes;
pub mod panels;
pub mod schema;
pub mod styles;

use crate::error::CliError;
use crate::plot::Figure;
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
            Format::Png => crate::plot::png(&svg()?),
            Format::Html => Err(CliError::failure(
                "an HTML page is drawn from a trace or sweep document, not from a figure",
            )),
        }
    }
}

/// The bytes of the plot of `dofs` of a trace or sweep document in `format`; `linear` adds the
/// linear counterpart when the document holds it, `backbone` a backbone of `nma` over a model
/// file's amplitudes (not in HTML).
///
/// # Errors
/// When rasterising fails; a backbone asked of an HTML page.
pub fn render_document(
    doc: &qzs_model::response::document::Document,
    dofs: &[usize],
    linear: bool,
    backbone: Option<&qzs_model::response::nonlinear_modes::ModesDocument>,
    format: Format,
) -> Result<Vec<u8>, CliError> {
    match (format, backbone) {
        (Format::Html, None) => Ok(html::page(doc, dofs, linear).into_bytes()),
        (Format::Html, Some(_)) => Err(CliError::arg(
            "--out",
            "a backbone is drawn over the branches in SVG or PNG, not in an HTML page",
        )),
        _ => Figure::of_document(doc, dofs, linear, backbone).render(format),
    }
}
