//! The font of every plot: DejaVu Sans shipped by the `dejavu` crate and registered with plotters'
//! ab_glyph backend, so text renders the same on a machine with no system fonts. Without this
//! registration plotters fails on the first text with "font unavailable".

use crate::error::CliError;
use plotters::style::{register_font, FontStyle};
use std::sync::OnceLock;

/// Family name every style in [`crate::plot`] uses.
pub const FAMILY: &str = "sans-serif";

/// Registers the shipped font once per process.
pub fn ensure() -> Result<(), CliError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        register_font(FAMILY, FontStyle::Normal, dejavu::sans::regular()).is_ok()
            && register_font(FAMILY, FontStyle::Bold, dejavu::sans::bold()).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(CliError::failure(
            "the shipped DejaVu Sans font could not be loaded",
        ))
    }
}
