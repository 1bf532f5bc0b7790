//! What each figure shows: a trace or sweep document ([`document`]), a figure file of
//! `qzs-cont figure N` ([`figure_doc`], its schema in [`schema`]) or a design map ([`map`]) made a
//! [`Figure`] of the drawing layer (`crate::plot`), with the tool's colours, line classes by
//! stability and markers ([`styles`]) and detail panels over fold bands ([`panels`]); and the
//! interactive HTML page of a trace or sweep document ([`html`]), with every number a hover
//! readout needs.

pub mod document;
pub mod figure_doc;
pub mod html;
pub mod map;
pub mod panels;
pub mod schema;
pub mod styles;

use crate::error::CliError;
use crate::plot::{Figure, Format};

/// The bytes of the plot of `dofs` of a trace or sweep document in `format`; `linear` adds the
/// linear counterpart when the document holds it.
///
/// # Errors
/// When rasterising fails.
pub fn render_document(
    doc: &qzs_model::response::document::Document,
    dofs: &[usize],
    linear: bool,
    format: Format,
) -> Result<Vec<u8>, CliError> {
    match format {
        Format::Html => Ok(html::page(doc, dofs, linear).into_bytes()),
        _ => Figure::of_document(doc, dofs, linear).render(format),
    }
}
