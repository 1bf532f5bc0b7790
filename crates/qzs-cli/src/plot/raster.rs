//! SVG text to an anti-aliased PNG: usvg lays the SVG out (text shaped with the shipped font
//! alone, [`database`]), resvg rasterises it with tiny-skia, and the pixmap is flattened on white
//! and encoded as RGB, 8 bit.

use crate::error::CliError;
use resvg::{tiny_skia, usvg};
use std::sync::{Arc, OnceLock};

/// A font database holding the shipped faces only (DejaVu Sans regular and bold, from the
/// `dejavu` crate's bytes), also as `sans-serif`: no system font is read.
fn database() -> Arc<usvg::fontdb::Database> {
    static DB: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_font_data(dejavu::sans::regular().to_vec());
        db.load_font_data(dejavu::sans::bold().to_vec());
        db.set_sans_serif_family(super::text::FAMILY);
        Arc::new(db)
    })
    .clone()
}

/// The PNG of `svg` at its own size.
///
/// # Errors
/// When the SVG does not parse, the canvas is empty or too large, or the encoder fails.
pub fn png(svg: &str) -> Result<Vec<u8>, CliError> {
    let fail = |e: String| CliError::failure(format!("cannot draw the plot: {e}"));
    let options = usvg::Options {
        fontdb: database(),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &options).map_err(|e| fail(e.to_string()))?;
    let size = tree.size().to_int_size();
    let (w, h) = (size.width(), size.height());
    let mut pixmap =
        tiny_skia::Pixmap::new(w, h).ok_or_else(|| fail(format!("a {w}×{h} canvas")))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    // The background is opaque white, so every pixel is opaque: its premultiplied channels are its
    // colour, and dropping alpha loses nothing.
    let rgb: Vec<u8> = pixmap
        .pixels()
        .iter()
        .flat_map(|p| [p.red(), p.green(), p.blue()])
        .collect();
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
