//! Plots through plotters, SVG or PNG by the output file's extension. Every plot is a
//! [`Figure`] ([`model`]), made from a trace or sweep document ([`document`]) or a figure
//! document ([`figure`]), and drawn by the one renderer ([`draw`]).

pub mod document;
pub mod draw;
pub mod figure;
mod fonts;
pub mod model;
pub mod styles;

use crate::error::CliError;
pub use model::Figure;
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
